"""Bingham column collapse: a yield-stress column slumps against a back wall
and arrests.

What:      a column (--column-width x --column-height) of bi-viscosity
           Bingham material (semi-implicit viscous step) released at t = 0 against
           the back wall x = 0 on a no-slip floor; run until it stops.
Reference: 2D lubrication theory of an arrested yield-stress layer:
           h = sqrt(2 B (x_f - x)), B = tau_y / (rho0 g), runout
           x_N = (3 A / (2 sqrt(2 B)))^(2/3) for the column area A
           (isph_bingham.exact).
           By default the back wall is a symmetry plane, as the theory has
           it: a column twice as wide on an open floor (--back-wall no-slip
           for a solid wall, which holds a film of material up the wall).
           Defaults: tau_y 50 Pa, eta_p 2 Pa s, beta 0.0002 (plug viscosity
           eta_0 = 2501 eta_p = 5000 Pa s), so that the creep of the
           bi-viscosity plug, at most 2 beta tau_y h / eta_p, is below
           1 mm/s, and the slump arrests within a second.
Cost:      defaults: dx = 10 mm, dt <= 1 ms, until the front stops
           (--until-stop, at most --tf 16 s); the time loop is in the
           README's table. dx = 10 mm is the coarsest resolution whose
           runout meets the 10 % target on the chart of
           benchmarks/bingham_cost.py (docs/validation.md: the error does
           not shrink with dx, it approaches the lubrication
           approximation's own error at this aspect ratio).
Run:       isph-bingham run bingham_collapse [--beta 0.5] [--tau-y 50]
Results:   results.json (runout, runout_exact, runout_error, stopped,
           stop_time, front_speed_final, shape_rms, creep_speed) and
           bingham_collapse.png (final shape against theory, front in time).

The front is max x + dx/2 of the material; its speed is the slope of a
least-squares line through the front over the last --speed-window seconds;
the front has stopped when that speed is below 1 mm/s.
"""
import os

import numpy as np

from isph_bingham.app import ISPHApp, main
from isph_bingham.errors import InputError
from isph_bingham.exact import lubrication_profile, lubrication_runout
from isph_bingham.geometry import tank


class BinghamCollapse(ISPHApp):
    scheme_defaults = dict(dx=0.01, rho0=2300.0, tau_y=50.0, eta_p=2.0,
                           beta=0.0002, viscous_step='implicit')
    solver_defaults = dict(dt=1e-3, tf=16.0, pfreq=500)
    tracks_front = True
    #: the channel's width along z in 3D [m] (None: 2D)
    depth = None

    def add_scene_options(self, group):
        group.add_argument('--column-width', type=float, default=0.1,
                           help='column width [m]')
        group.add_argument('--column-height', type=float, default=0.1,
                           help='column height [m]')
        group.add_argument('--tank-width', type=float, default=0.6,
                           help='floor length from the back wall [m]')
        group.add_argument('--back-wall', default='symmetric',
                           choices=('symmetric', 'no-slip'),
                           help='symmetric: the back wall is a symmetry plane '
                           '(a column of twice the width on an open floor, '
                           'as lubrication theory assumes); no-slip: a solid '
                           'wall, which holds a film of material')

    def consume_scene_options(self):
        o = self.options
        self.a, self.b, self.W = o.column_width, o.column_height, o.tank_width
        if not self.a < self.W:
            raise InputError('--column-width %g m must be smaller than '
                             '--tank-width %g m' % (self.a, self.W))
        self.symmetric = o.back_wall == 'symmetric'

    def velocity_scale(self):
        """Free fall from the top of the column, sqrt(2 g b)."""
        return float(np.sqrt(2 * self.g * self.b))

    def create_particles(self):
        if self.symmetric:
            arrays = list(tank(2 * self.a, self.b, 2 * self.W, 1.5 * self.b,
                               self.dx, self.rho0, self.hdx, self.dim,
                               self.depth))
            for pa in arrays:
                pa.x -= self.W       # column centred on the symmetry plane
            arrays[0].x += self.W - self.a
        else:
            arrays = list(tank(self.a, self.b, self.W, 1.5 * self.b, self.dx,
                               self.rho0, self.hdx, self.dim, self.depth))
        self.scheme.setup_properties(arrays)
        return arrays

    #: what the arrested state is called in the picture, and its file
    reference_name = 'lubrication theory'
    picture = 'bingham_collapse.png'
    scene_name = 'bingham_collapse'

    def arrested_runout(self):
        """The arrested runout of the reference [m] (2D lubrication for the
        column's area)."""
        s = self.scheme
        return lubrication_runout(self.half_area(), s.tau_y, s.rho0, self.g)

    def half_area(self):
        """The material's area on the side x >= 0 [m^2] (the column's)."""
        return self.a * self.b

    def arrested_profile(self, x, x_front):
        """The reference's arrested height at x [m]."""
        s = self.scheme
        return lubrication_profile(x, x_front, s.tau_y, s.rho0, self.g)

    def reference_results(self):
        """results.json entries the scene's reference adds (none here)."""
        return {}

    def runout_of(self, x):
        """Front distance from the back wall (or symmetry plane)."""
        if self.symmetric:
            return 0.5 * (float(x.max()) - float(x.min())) + 0.5 * self.dx
        return float(x.max()) + 0.5 * self.dx

    def observe(self, solver, t):
        f = self.particles[0]
        n = f.get_number_of_particles(real=True)
        self.front.record(t, self.runout_of(f.x[:n]))

    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files or not self.front.history:
            return
        f = load(self.output_files[-1])['arrays']['fluid']
        if self.symmetric:        # fold the two halves onto x >= 0
            f.x[:] = np.abs(f.x)
        s = self.scheme
        t, z = self.front.series()
        A = self.half_area()
        xN = self.arrested_runout()
        xf = z[-1]
        fs = self.front.summary()
        v_end, ts = fs['front_speed_final'], fs['stop_time']
        arrest = fs['arrest'] or {}
        # Final free surface: highest particle of each dx-wide column.
        edges = np.arange(0.0, xf + self.dx, self.dx)
        idx = np.digitize(f.x, edges) - 1
        xc, hc = [], []
        for k in range(len(edges) - 1):
            sel = idx == k
            if sel.any():
                xc.append(0.5 * (edges[k] + edges[k + 1]))
                hc.append(f.y[sel].max() + 0.5 * self.dx)
        xc, hc = np.array(xc), np.array(hc)
        h_th = self.arrested_profile(xc, xf)
        inner = xc < xf - 2 * self.dx
        res = dict(scene=self.scene_name, **self.reference_results(),
                   column_width=self.a,
                   column_height=self.b, area=A,
                   B=s.tau_y / (s.rho0 * self.g), t_final=float(t[-1]),
                   runout=float(xf), runout_exact=float(xN),
                   runout_error=float(xf / xN - 1),
                   runout_final=arrest.get('final'),
                   runout_band=arrest.get('band'),
                   arrest_law=arrest.get('law'),
                   front_speed_final=v_end, stopped=fs['stopped'],
                   stop_rule=fs['stop_rule'],
                   stop_time=ts, creep_speed=v_end,
                   shape_rms=float(np.sqrt(np.mean((hc - h_th)[inner] ** 2))),
                   height_at_wall=float(hc[0]),
                   height_at_wall_exact=float(self.arrested_profile(
                       0.0, xN)),
                   time=t[::20], front=z[::20])
        self.write_results(res)
        self._plot(f, xc, hc, t, z, xN, res)

    def _plot(self, f, xc, hc, t, z, xN, res):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        s = self.scheme
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        ax[0].scatter(f.x, f.y, s=4, c=f.yielded, cmap='coolwarm', vmin=0,
                      vmax=1)
        xx = np.linspace(0, xN, 200)
        ax[0].plot(xx, self.arrested_profile(xx, xN),
                   'k-', label='%s, $x_N$ = %.3f m' % (self.reference_name,
                                                       xN))
        ax[0].plot(xc, hc, 'g.', label='computed surface')
        ax[0].set_aspect('equal')
        ax[0].set_xlabel('x [m]')
        ax[0].set_ylabel('y [m]')
        ax[0].set_title(r'$\beta$ = %g: runout %.3f m (%+.1f %%)' % (
            s.beta, res['runout'], 100 * res['runout_error']), fontsize=9)
        ax[0].legend(fontsize=8)
        ax[1].plot(t, z, 'k-')
        ax[1].axhline(xN, color='r', ls='--', label='$x_N$')
        ax[1].set_xlabel('t [s]')
        ax[1].set_ylabel('front x [m]')
        ax[1].legend()
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, self.picture),
                    dpi=110)
        plt.close(fig)


if __name__ == '__main__':
    main(BinghamCollapse)
