"""L-flow test of fresh concrete: the paper's scene.

What:      a 2D L-box: a hopper (inner width --hopper-width, 100 mm) filled
           with concrete to --fill-height (500 mm), a gate at its foot lifted
           instantly at t = 0, and a horizontal channel (--channel-height
           150 mm, --channel-length 700 mm from the gate) with no-slip walls.
           Concrete: bi-viscosity Bingham, tau_y 150 Pa, eta_p 50 Pa s,
           rho0 2300 kg/m^3.
Settings:  by default dx = 8.33 mm (720 particles), the semi-implicit
           viscous step, the critical strain rate from the fill height (a
           plug that deep creeps at most at a tenth of the 1 mm/s stop
           speed: beta = 3.3e-5 at this material; docs/theory.md) and an
           adaptive dt that follows the CFL and body-force limits up to a
           2 ms ceiling, until the front comes to rest (at most 120 s, a
           cap that every concrete of docs/validation.md's grid ends
           before). --paper gives the paper's
           own settings: dx = 6.25 mm (its 1280 particles, 16 x 80),
           explicit step, beta = 0.5 (a "plug" of viscosity 2 eta_p that
           never stops), dt = 1e-4 s.
Reference: the paper's qualitative findings (little vertical motion near the
           back wall, a stagnation zone at the lower corner of the hopper,
           the front fed by the lower, then middle, then upper layer), and
           the 2D arrested runout of lubrication theory for the same tau_y
           and volume (isph_bingham.exact.lubrication_runout).
Cost:      the README's table and docs/validation.md give the steps and the
           time loop of the default and of --paper.
Run:       isph-bingham run l_flow [--tau-y 150 --eta-p 50] [--paper]
Results:   results.json (l_flow_final and l_flow_final_band [m]: where the
           front comes to rest, from a fit of its late history, or the end
           wall; l_flow_last, stopped, stop_rule, time_to_500, l_flow_speed,
           the l_flow series, layer arrival order, stagnation_area,
           regularisation, ...), l_flow_snapshots.png (coloured by layer,
           like the paper's Fig. 11), l_flow_pathlines.png (tracers of the
           upper, middle and lower layers, like Fig. 13), l_flow_value.png
           (L-flow value in time), l_flow_displacement.png (start positions
           by displacement, the stagnation zone ringed; end positions by
           starting layer), tracers.npz and tracer_pathlines.vtp
           (tracer positions, every --tracer-every steps; polylines for
           ParaView).

The L-flow value is the front of the main body (walking along x from the
back wall, the body ends at the first gap wider than 2 dx, so splashes and
particles thrown over the walls do not count), plus dx/2, minus the gate
position. The L-flow speed is the mean speed of the front from 100 to 300
mm. With --until-stop (the default) the run ends once the front is slower
than 1 mm/s over --speed-window and the fit of its late history
(isph_bingham.front.arrest_estimate) places its rest position within 1 %,
or once the front has been at the end wall of the channel for a whole
window (it is blocked; its leading particle only jitters there by about
1 mm), or at --tf.
"""
import os

import numpy as np

from isph_bingham.app import ISPHApp, main, require_min
from isph_bingham.errors import InputError
from isph_bingham.exact import lubrication_runout
from isph_bingham.geometry import l_box
from isph_bingham.observables import heap_load

LAYERS = ('lower', 'middle', 'upper')


def by_uid(arr, uids):
    """Indices in particle array ``arr`` of the particles ``uids``."""
    order = np.argsort(arr.uid, kind='stable')
    return order[np.searchsorted(arr.uid[order], uids)]


class LFlow(ISPHApp):
    # gamma = 0.015: at the paper's dt = 1e-4 s the density part of the PPE
    # source, gamma rho0/dt^2 (n* - n0)/n0, is 2.3e11 gamma Pa per unit
    # density error; with the tank's gamma = 0.3 it made pressure spikes of
    # 0.2-0.6 MPa near the hopper walls that threw particles out of the box
    # (8.8 m/s at t = 0.09 s). 0.015 keeps the tank's correction time
    # dt / gamma = 6.7 ms (max speed 1.1 m/s over the first 0.25 s).
    # the default settings (docs/validation.md, "L-flow test: convergence
    # of the default settings"): dx = 100/12 mm, an implicit viscous step
    # whose dt follows the CFL and body-force limits up to a 2 ms ceiling,
    # the regularisation from the scene's depth (height_scale). The chart
    # there shows the answer converged in the regularisation but not in dx
    # or dt: no ceiling that a run to rest can afford is within 1 % of the
    # smallest dt (docs/theory.md, after S7a)
    scheme_defaults = dict(dx=0.1 / 12, rho0=2300.0, tau_y=150.0,
                           eta_p=50.0, ppe_relax=0.015,
                           viscous_step='implicit')
    # tf caps the cost of a run that never comes to rest; the stop rule
    # ends the others, the same to the bit under any larger cap. Every
    # concrete of the material grid rests or reaches the end wall before
    # 120 s (benchmarks/lflow_materials.py); the slowest are the viscous
    # ones that stop just short of the end wall
    # (docs/theory.md, "Arrest")
    solver_defaults = dict(dt=2e-3, tf=120.0, pfreq=250)
    #: --paper: the paper's explicit step, beta = 0.5, dt = 1e-4 s and its
    #: 1280 particles
    PAPER = dict(viscous_step='explicit', beta=0.5, dx=0.00625)
    PAPER_SOLVER = dict(dt=1e-4, tf=10.0, pfreq=2000)
    tracks_front = True
    front_end_wall = True
    #: the box's width along z in 3D [m] (None: 2D)
    depth = None

    def add_scene_options(self, group):
        add = group.add_argument
        add('--hopper-width', type=float, default=0.1, help='hopper inner width [m]')
        add('--fill-height', type=float, default=0.5, help='concrete height in the hopper [m]')
        add('--hopper-height', type=float, default=0.6, help='hopper wall height [m]')
        add('--channel-height', type=float, default=0.15, help='channel height [m]')
        add('--channel-length', type=float, default=0.7, help='channel length from the gate [m]')
        add('--tracers', type=int, default=4, help='tracer columns per layer')
        add('--tracer-every', type=int, default=None, help='record tracers '
            'every N steps (default: 100 at the paper\'s dt, else 1)')
        add('--paper', action='store_true', default=False,
            help='the paper\'s settings: explicit viscous step, beta = 0.5, '
            'dt = 1e-4 s, --tf 10 (its plug is a fluid of viscosity 2 eta_p '
            'that does not stop); each can still be given')

    def consume_scene_options(self):
        o = self.options
        self.wh, self.hf, self.hh = o.hopper_width, o.fill_height, o.hopper_height
        self.hc, self.lc = o.channel_height, o.channel_length
        self.paper = o.paper
        if self.paper:
            self.solver_defaults = dict(self.PAPER_SOLVER)
        self.ntr = o.tracers
        self.tr_every = o.tracer_every if o.tracer_every is not None else (
            100 if self.paper else 1)
        if self.hf > self.hh:
            raise InputError('--fill-height %g m is above the hopper wall '
                             '(--hopper-height %g m)' % (self.hf, self.hh))
        if self.hc >= self.hh:
            raise InputError('--channel-height %g m must be below the hopper '
                             'height %g m' % (self.hc, self.hh))
        require_min('--tracer-every', self.tr_every, 1, strict=False)
        require_min('--tracers', self.ntr, 0, strict=False)
        self.tracers = []         # (t, uid..., x..., y...) rows

    def scheme_overrides(self):
        if not self.paper:
            return {}
        self.scheme.regularisation_rule = "--paper: the paper's beta = 0.5"
        return {k: v for k, v in self.PAPER.items()
                if getattr(self.options, k, None) is None}

    def height_scale(self):
        """The fill height: the deepest the material is at rest (None
        with --paper, which keeps beta = 0.5)."""
        return None if self.paper else self.hf

    def keep_histories(self, record):
        record.keep_history('tracers', self.tracers)

    def velocity_scale(self):
        """Free fall from the top of the fill, sqrt(2 g H_fill)."""
        return float(np.sqrt(2 * self.g * self.hf))

    def create_particles(self):
        # blocked at the end wall: the front particle's centre is there
        # (here: dx is final once the scheme is configured, --paper's too)
        self.front.end = self.wh + self.lc - 0.5 * self.dx
        fluid, boundary, wall = l_box(self.wh, self.hh, self.hf, self.hc,
                                      self.lc, self.dx, self.rho0, self.hdx,
                                      self.dim, self.depth)
        # Tracers: evenly spaced columns at the middle height of each layer.
        fx, fy = fluid.x, fluid.y
        tracer = np.zeros(len(fx))
        cols = np.linspace(0, self.wh, self.ntr + 2)[1:-1]
        for k in range(3):
            yk = (k + 0.5) * self.hf / 3
            for c in cols:
                d = (fx - c) ** 2 + (fy - yk) ** 2
                tracer[np.argmin(d)] = 1.0
        fluid.add_property('tracer', data=tracer)
        arrays = [fluid, boundary, wall]
        self.scheme.setup_properties(arrays)
        return arrays

    def observe(self, solver, t):
        f = self.particles[0]
        n = f.get_number_of_particles(real=True)
        # the front of the main body: walking along x from the back wall,
        # the body ends at the first gap wider than 2 dx, so splashes and
        # particles thrown over the walls do not count
        x, y = f.x[:n], f.y[:n]
        inside = np.where((x > 0) & (x < self.wh + self.lc) & (y > 0) &
                          ((x < self.wh) | (y < self.hc)))[0]
        # on several ranks the body spans them: every rank walks it all,
        # equal x in uid order (whatever rank holds the particles)
        x, layer, uid = self.join(x[inside], f.layer[:n][inside],
                                  f.uid[:n][inside])
        order = np.lexsort((uid, x))
        gaps = np.where(np.diff(x[order]) > 2 * self.dx)[0]
        k = order[gaps[0]] if len(gaps) else order[-1]
        self.front.record(t, float(x[k]) + 0.5 * self.dx, int(layer[k]))
        if solver.count % self.tr_every == 0 or not self.tracers:
            sel = np.where(f.tracer[:n] > 0.5)[0]
            uid, tx, ty = self.join(f.uid[sel], f.x[sel], f.y[sel])
            self.tracers.append((t, uid.tolist(), tx.tolist(), ty.tolist()))

    # Post-processing -----------------------------------------------------
    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files or not self.front.history:
            return
        s = self.scheme
        t, z, flayer = self.front.series()
        lf = z - self.wh
        data = [load(f)['arrays']['fluid'] for f in self.output_files]
        times = [load(f)['solver_data']['t'] for f in self.output_files]
        last = data[-1]
        fs = self.front.summary()
        v_end, ts = fs['front_speed_final'], fs['stop_time']
        arrest = fs['arrest'] or {}
        final, band = self.rest_value(arrest, lf)
        at_end = lf >= self.lc - 0.5 * self.dx
        t_end_wall = float(t[np.argmax(at_end)]) if at_end.any() else None
        # the test's second observable: when the front passes 500 mm
        t500 = self.passage_time(t, lf, 0.5)
        # L-flow speed: the mean front speed from 100 to 300 mm
        t100, t300 = (self.passage_time(t, lf, d) for d in (0.1, 0.3))
        speed = 0.2 / (t300 - t100) if t300 is not None else None
        order, first_lead = self.arrival(t, lf, flayer)
        past = lf > 2 * self.dx          # the front has left the gate
        lead_fraction = {LAYERS[k]: float(np.mean(flayer[past] == k))
                         if past.any() else 0.0 for k in range(3)}
        escaped = self.escaped(last)
        # Stagnation zone: particles in the hopper's lower corner region
        # (below the channel roof, behind the gate) that moved less than dx.
        x0 = self._initial_positions(last)
        disp = np.hypot(last.x - x0[:, 0], last.y - x0[:, 1])
        corner = (x0[:, 0] < self.wh) & (x0[:, 1] < self.hc)
        still = corner & (disp < self.dx)
        area = float(still.sum() * self.dx ** 2)
        # Vertical motion near the back wall vs. the hopper's centre line.
        x_back = x0[:, 0] < 2 * self.dx
        x_mid = np.abs(x0[:, 0] - 0.5 * self.wh) < self.dx
        A = self.wh * self.hf
        # without a yield stress nothing arrests: no estimate
        xN = (lubrication_runout(A, s.tau_y, s.rho0, self.g)
              if s.tau_y > 0 else None)
        trt, trx, try_, trid = self._tracer_arrays()
        res = dict(scene='l_flow', n_fluid=len(last.x),
                   load_final=self.channel_load(last.x, last.y, self.dx),
                   t_final=float(t[-1]), steps=len(t),
                   l_flow_final=float(final), l_flow_final_band=band,
                   l_flow_last=float(lf[-1]), l_flow_speed=speed,
                   arrest_law=arrest.get('law'),
                   front_speed_final=v_end, stopped=fs['stopped'],
                   stop_rule=fs['stop_rule'], stop_time=ts,
                   regularisation=s.regularisation(),
                   end_wall_reached_time=t_end_wall, time_to_500=t500,
                   arrival_order=order, first_lead_time=first_lead,
                   front_lead_fraction=lead_fraction, escaped=escaped,
                   stagnation_area=area,
                   stagnation_fraction_of_corner=float(still.sum() / max(corner.sum(), 1)),
                   back_wall_mean_drop=float(np.mean(x0[x_back, 1] - last.y[x_back])),
                   centre_line_mean_drop=float(np.mean(x0[x_mid, 1] -
                                                       last.y[x_mid])),
                   mean_drop=float(np.mean(x0[:, 1] - last.y)),
                   lubrication_runout_from_back_wall=(
                       None if xN is None else float(xN)),
                   lubrication_l_flow=(None if xN is None else
                                       float(xN - self.wh)),
                   time=t[::50], l_flow=lf[::50])
        self.write_results(res)
        tr_layer = last.layer[by_uid(last, trid)]
        np.savez(os.path.join(self.output_dir, 'tracers.npz'), t=trt, x=trx,
                 y=try_, uid=trid, layer=tr_layer)
        if len(trid) and len(trt) > 1:
            from isph_bingham.output import write_pathlines
            write_pathlines(os.path.join(self.output_dir,
                                         'tracer_pathlines.vtp'),
                            trx, try_, trid, layer=tr_layer)
        self._plots(data, times, t, lf, trx, try_, trid, last, res)
        self._displacement_plot(x0, disp, still, last)

    def channel_load(self, x, y, dx):
        """The load the channel's heap stands at on its floor, rho0 g h |h'|
        / tau_y fitted to its surface (observables.heap_load; 1 for a heap
        that slowly spread to rest), of the material at ``x, y`` beyond
        the gate and under the roof; None without a yield stress or a
        heap."""
        s = self.scheme
        inside = (x > self.wh) & (y < self.hc)
        if s.tau_y <= 0 or inside.sum() <= 2:
            return None
        return heap_load(x[inside], y[inside], dx,
                         s.tau_y / (s.rho0 * self.g))

    def rest_value(self, arrest, lf):
        """(final, band) from the gate [m]: where the front comes to rest
        (the arrest estimate of its late history), bounded by the end wall
        (a fit that would pass it), or the last value with no band."""
        if arrest.get('final') is None:
            return float(lf[-1]), None
        return (min(arrest['final'] - self.wh, self.lc),
                [min(b - self.wh, self.lc) for b in arrest['band']])

    def arrival(self, t, lf, flayer):
        """Layer arrival order: the layers of the front particle in the
        order in which each first leads the front after the gate, and the
        time each first leads."""
        order, first_lead = [], {}
        past = lf > 2 * self.dx          # the front has left the gate
        for tt, lay in zip(t[past], flayer[past]):
            name = LAYERS[int(lay)]
            if name not in first_lead:
                first_lead[name] = float(tt)
                order.append(name)
        return order, first_lead

    def escaped(self, last):
        """Particles outside the box (and, in 3D, beyond its side walls)
        by more than dx."""
        dx, L = self.dx, self.wh + self.lc
        out = ((last.x < -dx) | (last.x > L + dx) | (last.y < -dx) |
               ((last.x > self.wh + dx) & (last.y > self.hc + dx)))
        if self.depth is not None:
            out |= (last.z < -dx) | (last.z > self.depth + dx)
        return int(np.sum(out))

    @staticmethod
    def passage_time(t, lf, value):
        """First time [s] the L-flow value reaches ``value`` [m], linear
        between steps (None if it never does)."""
        past = np.where(lf >= value)[0]
        if not len(past):
            return None
        k = int(past[0])
        if k == 0:
            return float(t[0])
        return float(np.interp(value, lf[k - 1:k + 1], t[k - 1:k + 1]))

    def _initial_positions(self, arr):
        """Initial positions of the particles of ``arr``, matched by uid
        (on several ranks the dumps hold the ranks' particles in rank
        order, which changes as they migrate)."""
        from pysph.solver.utils import load
        first = load(self.output_files[0])['arrays']['fluid']
        k = by_uid(first, arr.uid)
        return np.column_stack([first.x[k], first.y[k]])

    def _tracer_arrays(self):
        if not self.tracers:
            return [np.zeros(0)] * 4
        rows = [[np.asarray(c) for c in r] for r in self.tracers]
        t = np.array([r[0] for r in rows])
        uid = rows[0][1]
        x = np.array([r[2][np.argsort(r[1])] for r in rows])
        y = np.array([r[3][np.argsort(r[1])] for r in rows])
        return t, x, y, np.sort(uid)

    def _outline(self, ax):
        wh, hh, hc, L = self.wh, self.hh, self.hc, self.wh + self.lc
        ax.plot([0, 0, L, L, wh, wh], [hh, 0, 0, hc, hc, hh], 'k-', lw=1.5)

    def _displacement_plot(self, x0, disp, still, last):
        """l_flow_displacement.png: each particle at its start, coloured by
        how far it has moved, the stagnation zone (moved less than dx)
        ringed; and where each starting layer ends up."""
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        colors = np.array(['tab:red', 'tab:green', 'tab:blue'])
        fig, ax = plt.subplots(1, 2, figsize=(13, 4.5))
        sc = ax[0].scatter(x0[:, 0], x0[:, 1], s=6, cmap='viridis',
                           c=np.log10(np.maximum(disp, 1e-4)), vmin=-3,
                           vmax=0)
        ax[0].scatter(x0[still, 0], x0[still, 1], s=14, facecolors='none',
                      edgecolors='r', lw=0.7)
        fig.colorbar(sc, ax=ax[0], label='log10 displacement [m]')
        ax[0].set_title('start positions, by displacement (ringed: moved '
                        'less than dx)', fontsize=9)
        ax[1].scatter(last.x, last.y, s=4, c=colors[last.layer.astype(int)])
        ax[1].set_title('end positions by starting layer: lower (red), '
                        'middle (green), upper (blue)', fontsize=9)
        for a in ax:
            self._outline(a)
            a.set_aspect('equal')
            a.set_xlim(-0.02, self.wh + self.lc + 0.02)
            a.set_ylim(-0.02, self.hh + 0.02)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_flow_displacement.png'),
                    dpi=90)
        plt.close(fig)

    def _plots(self, data, times, t, lf, trx, try_, trid, last, res):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        colors = np.array(['tab:red', 'tab:green', 'tab:blue'])
        picks = np.unique(np.linspace(0, len(data) - 1, 6).astype(int))
        fig, axes = plt.subplots(2, 3, figsize=(13, 6))
        for ax, k in zip(axes.ravel(), picks):
            arr = data[k]
            ax.scatter(arr.x, arr.y, s=3, c=colors[arr.layer.astype(int)])
            self._outline(ax)
            ax.set_title('t = %.2f s' % times[k], fontsize=9)
            ax.set_aspect('equal')
            ax.set_xlim(-0.02, self.wh + self.lc + 0.02)
            ax.set_ylim(-0.02, self.hh + 0.02)
        fig.suptitle('L-flow, layers: lower (red), middle (green), upper (blue)')
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_flow_snapshots.png'), dpi=90)
        plt.close(fig)

        lay = last.layer[by_uid(last, trid)] if len(trid) else []
        fig, axes = plt.subplots(1, 4, figsize=(15, 4))
        for j, ax in enumerate(axes):
            for i in range(len(trid)):
                if j < 3 and int(lay[i]) != 2 - j:
                    continue
                ax.plot(trx[:, i], try_[:, i], '-', color=colors[int(lay[i])], lw=1)
                ax.plot(trx[0, i], try_[0, i], 'k.', ms=4)
            self._outline(ax)
            ax.set_aspect('equal')
            ax.set_xlim(-0.02, self.wh + self.lc + 0.02)
            ax.set_ylim(-0.02, self.hh + 0.02)
            ax.set_title(['(a) upper', '(b) middle', '(c) lower', '(d) all'][j])
        out = ((trx < -self.dx) | (try_ < -self.dx)).any(axis=0).sum() \
            if len(trid) else 0
        fig.suptitle('tracer pathlines (%d of %d tracers left the box)'
                     % (out, len(trid)))
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_flow_pathlines.png'), dpi=90)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(t, lf * 1000, 'k-')
        if res['lubrication_l_flow'] is not None:
            ax.axhline(res['lubrication_l_flow'] * 1000, color='r', ls='--',
                       label='2D arrested estimate (lubrication)')
        ax.set_xlabel('t [s]')
        ax.set_ylabel('L-flow value [mm]')
        band = res['l_flow_final_band']
        if band:
            ax.axhspan(band[0] * 1000, band[1] * 1000, color='tab:blue',
                       alpha=0.2, label='arrested estimate, band')
        ax.set_title('final %.0f mm%s, %s' % (
            res['l_flow_final'] * 1000,
            ' [%.0f, %.0f]' % (band[0] * 1000, band[1] * 1000) if band else '',
            'stopped' if res['stopped'] else 'not stopped'), fontsize=9)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_flow_value.png'), dpi=100)
        plt.close(fig)


if __name__ == '__main__':
    main(LFlow)
