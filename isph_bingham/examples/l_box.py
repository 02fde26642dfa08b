"""L-box of fresh concrete in 3D (EN 12350-10), or the paper's L-flow box
at a stated width.

What:      a vertical hopper (--hopper-width 100 mm along the flow,
           --width 200 mm across, --hopper-height 600 mm) full of
           bi-viscosity Bingham concrete (--fill-height 600 mm: 12 L), a
           gate at its foot lifted instantly at t = 0, and a trough
           (--channel-height 150 mm, --channel-length 600 mm from the gate:
           the box is 700 mm long) of the same width, every wall no-slip.
           Concrete: tau_y 150 Pa, eta_p 50 Pa s, rho0 2300 kg/m^3. The
           standard's bars at the gate are not modelled. The paper's 2D
           L-flow box at a width W is ``--fill-height 0.5 --channel-length
           0.7 --width W``.
Reference: the arrested state of a channel with side walls, where the
           yield stress acts on the floor and on both walls: x_N - x =
           (rho g W / (2 tau_y)) [h - (W/2) ln(1 + 2h/W)], filled with the
           material's volume from the back wall
           (isph_bingham.exact.channel_runout), beside the 2D (no side
           walls) estimate of the same section (exact.lubrication_runout).
Settings:  the L-flow's (isph_bingham.examples.l_flow) at dx = 17.7 mm:
           the semi-implicit viscous step, the regularisation from the fill
           height, dt up to a 2 ms ceiling, until the front stops (at most
           --tf 30 s).
Run:       isph-bingham run l_box [--tau-y 150 --width 0.2 --dx 0.0125]
Results:   results.json (l_box_final and l_box_final_band [m]: the front's
           rest position from the gate, from a fit of its late history, or
           the end wall; l_box_last, stopped, stop_rule, t200 and t400 [s]
           when the front passes 200 and 400 mm, H1 and H2 [m] the mean
           depth in the hopper and over the last 2 dx of the trough, H2/H1,
           channel_estimate and lubrication_estimate [m] from the gate,
           escaped, ...), l_box.png (side view coloured by layer, top view,
           the front in time with both estimates) and l_box_3d.png.

The front is the L-flow's (the main body's front along x, whatever z).
"""
import os

import numpy as np

from isph_bingham.app import main, require_min
from isph_bingham.errors import InputError
from isph_bingham.exact import channel_runout, lubrication_runout
from isph_bingham.examples.l_flow import LFlow
from isph_bingham.geometry import check_fits


class LBox(LFlow):
    dim = 3
    # the slump flow's 25 / sqrt(2) mm: 11 particles across the trough
    scheme_defaults = dict(LFlow.scheme_defaults, dx=0.025 / 2 ** 0.5)
    #: EN 12350-10 where it differs from the paper's L-flow box
    EN = dict(fill_height=0.6, channel_length=0.6)

    def add_scene_options(self, group):
        super().add_scene_options(group)
        group.add_argument('--width', type=float, default=0.2,
                           help='width of the hopper and the trough across '
                           'the flow (along z) [m]')
        self.arg_parse.set_defaults(**self.EN)

    def consume_scene_options(self):
        o = self.options
        if o.paper:
            raise InputError('--paper is the paper\'s 2D L-flow setting; '
                             'l_box is 3D (run l_flow --paper)')
        require_min('--width', o.width, 0.0, 'm')
        super().consume_scene_options()
        self.depth = o.width

    def create_particles(self):
        check_fits('--width', self.depth, self.dx, minimum=3)
        return super().create_particles()

    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files or not self.front.history:
            return
        s = self.scheme
        arrays = load(self.output_files[-1])['arrays']
        last = arrays['fluid']
        t, z, flayer = self.front.series()
        lf = z - self.wh
        fs = self.front.summary()
        arrest = fs['arrest'] or {}
        final, band = self.rest_value(arrest, lf)
        W, dx = self.depth, self.dx
        V = len(last.x) * dx ** 3
        L = self.wh + self.lc
        # mean depths from the volume: in the hopper, and over the last
        # 2 dx of the trough
        in_hopper = last.x < self.wh
        H1 = float(in_hopper.sum() * dx ** 3 / (self.wh * W))
        end = (last.x > L - 2 * dx) & (last.y < self.hc)
        H2 = float(end.sum() * dx ** 3 / (2 * dx * W))
        est, est2d = None, None
        if s.tau_y > 0:
            est = channel_runout(V, W, s.tau_y, s.rho0, self.g)[0] - self.wh
            est2d = lubrication_runout(V / W, s.tau_y, s.rho0, self.g) - \
                self.wh
        escaped = self.escaped(last)
        order = self.arrival(t, lf, flayer)[0]
        res = dict(
            scene='l_box', width=W, volume=V, n_fluid=len(last.x),
            particles={k: len(pa.x) for k, pa in arrays.items()},
            t_final=float(t[-1]), l_box_final=float(final),
            l_box_final_band=band, l_box_last=float(lf[-1]),
            arrest_law=arrest.get('law'), stopped=fs['stopped'],
            stop_rule=fs['stop_rule'],
            front_speed_final=fs['front_speed_final'],
            t200=self.passage_time(t, lf, 0.2),
            t400=self.passage_time(t, lf, 0.4),
            time_to_500=self.passage_time(t, lf, 0.5),
            H1=H1, H2=H2, H2_over_H1=H2 / H1 if H1 > 0 else None,
            channel_estimate=est, lubrication_estimate=est2d,
            channel_error=(None if est is None or est >= self.lc else
                           float(final / est - 1)),
            arrival_order=order, escaped=escaped,
            regularisation=s.regularisation(),
            time=t[::50], l_box=lf[::50])
        self.write_results(res)
        self._plot_l_box(last, t, lf, res)
        self.render_last('l_box_3d.png', scalar='layer', view='iso',
                         solids=False)

    def _plot_l_box(self, last, t, lf, res):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        colors = np.array(['tab:red', 'tab:green', 'tab:blue'])
        c = colors[last.layer.astype(int)]
        fig, ax = plt.subplots(1, 3, figsize=(16, 4.2),
                               gridspec_kw=dict(width_ratios=[1.3, 1.3, 1]))
        ax[0].scatter(last.x, last.y, s=2, c=c)
        self._outline(ax[0])
        ax[0].set_aspect('equal')
        ax[0].set_title('side view (x-y), by starting layer, t = %.2f s'
                        % t[-1], fontsize=9)
        ax[1].scatter(last.x, last.z, s=2, c=c)
        L = self.wh + self.lc
        ax[1].plot([0, L, L, 0, 0], [0, 0, self.depth, self.depth, 0], 'k-')
        ax[1].set_aspect('equal')
        ax[1].set_title('top view (x-z)', fontsize=9)
        ax[2].plot(t, 1e3 * lf, 'k-')
        for key, style, label in (
                ('channel_estimate', 'r--', 'arrested, side walls'),
                ('lubrication_estimate', 'b:', 'arrested, 2D')):
            if res[key] is not None and res[key] < self.lc:
                ax[2].axhline(1e3 * res[key], color=style[0], ls=style[1:],
                              label=label)
        ax[2].axhline(1e3 * self.lc, color='k', lw=1)
        ax[2].set_xlabel('t [s]')
        ax[2].set_ylabel('front from the gate [mm]')
        ax[2].legend(fontsize=8)
        ax[2].set_title('H2/H1 = %s' % ('%.2f' % res['H2_over_H1']
                                        if res['H2_over_H1'] is not None
                                        else '-'), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_box.png'), dpi=100)
        plt.close(fig)


if __name__ == '__main__':
    main(LBox)
