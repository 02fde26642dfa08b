"""L-flow test of fresh concrete: the paper's scene.

What:      a 2D L-box: a hopper (inner width --hopper-width, 100 mm) filled
           with concrete to --fill-height (500 mm), a gate at its foot lifted
           instantly at t = 0, and a horizontal channel (--channel-height
           150 mm, --channel-length 700 mm from the gate) with no-slip walls.
           Concrete: bi-viscosity Bingham, tau_y 150 Pa, eta_p 50 Pa s,
           beta 0.5, rho0 2300 kg/m^3; dx = 6.25 mm gives the paper's 1280
           particles (16 x 80); dt = 1e-4 s as in the paper.
Reference: the paper's qualitative findings (little vertical motion near the
           back wall, a stagnation zone at the lower corner of the hopper,
           the front fed by the lower, then middle, then upper layer), and
           the 2D arrested runout of lubrication theory for the same tau_y
           and volume (isph_bingham.exact.lubrication_runout).
Cost:      defaults: 1280 particles at dt = 1e-4 s until the front stops
           (the README's table and docs/validation.md give the steps and
           the time loop); --tf 3 --no-until-stop for a look at the first
           3 s (30 000 steps).
Run:       isph-bingham run l_flow [--tau-y 150 --eta-p 50 --tf 10]
Results:   results.json (l_flow_final, stop_time, time_to_500, l_flow series, layer
           arrival order, stagnation_area, ...), l_flow_snapshots.png
           (coloured by layer, like the paper's Fig. 11),
           l_flow_pathlines.png (tracers of the upper, middle and lower
           layers, like Fig. 13), l_flow_value.png (L-flow value in time),
           tracers.npz and tracer_pathlines.vtp (tracer positions, every
           --tracer-every steps; polylines for ParaView).

The L-flow value is the front of the main body (walking along x from the
back wall, the body ends at the first gap wider than 2 dx, so splashes and
particles thrown over the walls do not count), plus dx/2, minus the gate
position; the front has stopped when its speed, the slope of a
least-squares line over the last --speed-window seconds, is below 1 mm/s.
With --until-stop (the default) the run ends then, or once the front has
been at the end wall of the channel for a whole window (it is blocked; its
leading particle only jitters there by about 1 mm), or at --tf.
"""
import os

import numpy as np

from isph_bingham.app import ISPHApp, main, require_min
from isph_bingham.errors import InputError
from isph_bingham.exact import lubrication_runout
from isph_bingham.geometry import l_box
from isph_bingham.observables import STOP_SPEED, front_speed, stop_time

LAYERS = ('lower', 'middle', 'upper')


class LFlow(ISPHApp):
    # gamma = 0.015: at the paper's dt = 1e-4 s the density part of the PPE
    # source, gamma rho0/dt^2 (n* - n0)/n0, is 2.3e11 gamma Pa per unit
    # density error; with the tank's gamma = 0.3 it made pressure spikes of
    # 0.2-0.6 MPa near the hopper walls that threw particles out of the box
    # (8.8 m/s at t = 0.09 s). 0.015 keeps the tank's correction time
    # dt / gamma = 6.7 ms (max speed 1.1 m/s over the first 0.25 s).
    scheme_defaults = dict(dx=0.00625, rho0=2300.0, tau_y=150.0, eta_p=50.0,
                           beta=0.5, ppe_relax=0.015)
    solver_defaults = dict(dt=1e-4, tf=10.0, pfreq=2000)
    tracks_front = True
    front_end_wall = True

    def add_scene_options(self, group):
        add = group.add_argument
        add('--hopper-width', type=float, default=0.1, help='hopper inner width [m]')
        add('--fill-height', type=float, default=0.5, help='concrete height in the hopper [m]')
        add('--hopper-height', type=float, default=0.6, help='hopper wall height [m]')
        add('--channel-height', type=float, default=0.15, help='channel height [m]')
        add('--channel-length', type=float, default=0.7, help='channel length from the gate [m]')
        add('--tracers', type=int, default=4, help='tracer columns per layer')
        add('--tracer-every', type=int, default=100, help='record tracers every N steps')

    def consume_scene_options(self):
        o = self.options
        self.wh, self.hf, self.hh = o.hopper_width, o.fill_height, o.hopper_height
        self.hc, self.lc = o.channel_height, o.channel_length
        self.ntr, self.tr_every = o.tracers, o.tracer_every
        if self.hf > self.hh:
            raise InputError('--fill-height %g m is above the hopper wall '
                             '(--hopper-height %g m)' % (self.hf, self.hh))
        if self.hc >= self.hh:
            raise InputError('--channel-height %g m must be below the hopper '
                             'height %g m' % (self.hc, self.hh))
        require_min('--tracer-every', self.tr_every, 1, strict=False)
        require_min('--tracers', self.ntr, 0, strict=False)
        # blocked at the end wall: the front particle's centre is there
        self.front.end = self.wh + self.lc - 0.5 * self.dx
        self.tracers = []         # (t, pid..., x..., y...) rows

    def keep_histories(self, record):
        record.keep_history('tracers', self.tracers)

    def velocity_scale(self):
        """Free fall from the top of the fill, sqrt(2 g H_fill)."""
        return float(np.sqrt(2 * self.g * self.hf))

    def create_particles(self):
        fluid, boundary, wall = l_box(self.wh, self.hh, self.hf, self.hc,
                                      self.lc, self.dx, self.rho0, self.hdx,
                                      self.dim)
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
        order = inside[np.argsort(x[inside])]
        gaps = np.where(np.diff(x[order]) > 2 * self.dx)[0]
        k = order[gaps[0]] if len(gaps) else order[-1]
        self.front.record(t, float(f.x[k]) + 0.5 * self.dx,
                          int(f.layer[k]))
        if solver.count % self.tr_every == 0 or not self.tracers:
            sel = np.where(f.tracer[:n] > 0.5)[0]
            self.tracers.append((t, f.pid[sel].tolist(),
                                 f.x[sel].tolist(), f.y[sel].tolist()))

    # Post-processing -----------------------------------------------------
    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files or not self.front.history:
            return
        s = self.scheme
        t, z, flayer = self.front.series()
        window = self.front.window
        lf = z - self.wh
        data = [load(f)['arrays']['fluid'] for f in self.output_files]
        times = [load(f)['solver_data']['t'] for f in self.output_files]
        last = data[-1]
        v_end = front_speed(t, lf, window)
        ts = stop_time(t, lf, window)
        at_end = lf >= self.lc - 0.5 * self.dx
        t_end_wall = float(t[np.argmax(at_end)]) if at_end.any() else None
        # the test's second observable: when the front passes 500 mm
        past500 = lf >= 0.5
        t500 = float(t[np.argmax(past500)]) if past500.any() else None
        # Layer arrival order: the layers of the front particle, in the
        # order in which each first leads the front after the gate.
        order, first_lead = [], {}
        past = lf > 2 * self.dx          # the front has left the gate
        for tt, lay in zip(t[past], flayer[past]):
            name = LAYERS[int(lay)]
            if name not in first_lead:
                first_lead[name] = float(tt)
                order.append(name)
        lead_fraction = {LAYERS[k]: float(np.mean(flayer[past] == k))
                         if past.any() else 0.0 for k in range(3)}
        L = self.wh + self.lc
        escaped = int(np.sum((last.x < -self.dx) | (last.x > L + self.dx) |
                             (last.y < -self.dx) |
                             ((last.x > self.wh + self.dx) &
                              (last.y > self.hc + self.dx))))
        # Stagnation zone: particles in the hopper's lower corner region
        # (below the channel roof, behind the gate) that moved less than dx.
        x0 = self._initial_positions(last)
        disp = np.hypot(last.x - x0[:, 0], last.y - x0[:, 1])
        corner = (x0[:, 0] < self.wh) & (x0[:, 1] < self.hc)
        still = corner & (disp < self.dx)
        area = float(still.sum() * self.dx ** 2)
        # Vertical motion near the back wall vs. the hopper's centre line.
        x_back = x0[:, 0] < 2 * self.dx
        A = self.wh * self.hf
        xN = lubrication_runout(A, s.tau_y, s.rho0, self.g)
        trt, trx, try_, trid = self._tracer_arrays()
        res = dict(scene='l_flow', n_fluid=len(last.x),
                   t_final=float(t[-1]), steps=len(t),
                   l_flow_final=float(lf[-1]), front_speed_final=v_end,
                   stopped=bool(abs(v_end) < STOP_SPEED), stop_time=ts,
                   end_wall_reached_time=t_end_wall, time_to_500=t500,
                   arrival_order=order, first_lead_time=first_lead,
                   front_lead_fraction=lead_fraction, escaped=escaped,
                   stagnation_area=area,
                   stagnation_fraction_of_corner=float(still.sum() / max(corner.sum(), 1)),
                   back_wall_mean_drop=float(np.mean(x0[x_back, 1] - last.y[x_back])),
                   mean_drop=float(np.mean(x0[:, 1] - last.y)),
                   lubrication_runout_from_back_wall=float(xN),
                   lubrication_l_flow=float(xN - self.wh),
                   time=t[::50], l_flow=lf[::50])
        self.write_results(res)
        tr_layer = last.layer[np.searchsorted(last.pid, trid)]
        np.savez(os.path.join(self.output_dir, 'tracers.npz'), t=trt, x=trx,
                 y=try_, pid=trid, layer=tr_layer)
        if len(trid) and len(trt) > 1:
            from isph_bingham.output import write_pathlines
            write_pathlines(os.path.join(self.output_dir,
                                         'tracer_pathlines.vtp'),
                            trx, try_, trid, layer=tr_layer)
        self._plots(data, times, t, lf, trx, try_, trid, last, res)

    def _initial_positions(self, arr):
        """Initial positions of the particles of ``arr``, matched by pid."""
        from pysph.solver.utils import load
        first = load(self.output_files[0])['arrays']['fluid']
        pos = {int(p): (x, y) for p, x, y in zip(first.pid, first.x, first.y)}
        return np.array([pos[int(p)] for p in arr.pid])

    def _tracer_arrays(self):
        if not self.tracers:
            return [np.zeros(0)] * 4
        rows = [[np.asarray(c) for c in r] for r in self.tracers]
        t = np.array([r[0] for r in rows])
        pid = rows[0][1]
        x = np.array([r[2][np.argsort(r[1])] for r in rows])
        y = np.array([r[3][np.argsort(r[1])] for r in rows])
        return t, x, y, np.sort(pid)

    def _outline(self, ax):
        wh, hh, hc, L = self.wh, self.hh, self.hc, self.wh + self.lc
        ax.plot([0, 0, L, L, wh, wh], [hh, 0, 0, hc, hc, hh], 'k-', lw=1.5)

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

        lay = last.layer[np.searchsorted(last.pid, trid)] if len(trid) else []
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
        ax.axhline(res['lubrication_l_flow'] * 1000, color='r', ls='--',
                   label='2D arrested estimate (lubrication)')
        ax.set_xlabel('t [s]')
        ax.set_ylabel('L-flow value [mm]')
        ax.set_title('final %.0f mm, stop %s' % (
            res['l_flow_final'] * 1000,
            'at %.2f s' % res['stop_time'] if res['stop_time'] else 'not reached'),
            fontsize=9)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'l_flow_value.png'), dpi=100)
        plt.close(fig)


if __name__ == '__main__':
    main(LFlow)
