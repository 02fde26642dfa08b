"""Hydrostatic tank: water at rest in an open tank, run for a long time.

What:      a column of water of height H and width W at rest in a tank with
           no-slip walls, under gravity g.
Reference: p = rho0 g (H - y) (exact), u = 0, no particle crosses a wall.
Cost:      defaults: H/dx = 40, 2 s at dt = 2 ms (1000 steps); the time
           loop is in the README's table.
Run:       isph-bingham run water_at_rest [--height 1 --width 1 --dx 0.025]
           python -m isph_bingham.examples.water_at_rest --tf 2
Results:   results.json (p_rms_error, p_rms_error_all, u_max over every
           step, escaped, ...) and water_at_rest.png (pressure against
           depth; max |u| in time).

The pressure error is RMS(p - rho0 g (H - y)) / (rho0 g H) over the interior
fluid particles (farther than 2h from the free surface and the walls);
``p_rms_error_all`` is the same over every fluid particle.
"""
import os

import numpy as np

from isph_bingham.app import ISPHApp, main
from isph_bingham.geometry import tank


class HydrostaticTank(ISPHApp):
    scheme_defaults = dict(dx=0.025, rho0=1000.0, eta_p=1e-3)
    solver_defaults = dict(dt=2e-3, tf=2.0, pfreq=100)

    def add_scene_options(self, group):
        group.add_argument('--height', type=float, default=1.0,
                           help='water depth H [m]')
        group.add_argument('--width', type=float, default=1.0,
                           help='tank (and water) width W [m]')

    def consume_scene_options(self):
        o = self.options
        self.H, self.W = o.height, o.width

    def velocity_scale(self):
        """Long-wave speed sqrt(g H): what a disturbance of the rest state
        travels at."""
        return float(np.sqrt(self.g * self.H))

    def create_particles(self):
        fluid, boundary, wall = tank(self.W, self.H, self.W, 1.2 * self.H,
                                     self.dx, self.rho0, self.hdx, self.dim)
        arrays = [fluid, boundary, wall]
        self.scheme.setup_properties(arrays)
        return arrays

    def post_process(self, info_fname):
        from pysph.solver.utils import iter_output, load
        self.load_run(info_fname)
        files = self.output_files
        if not files:
            return
        rho, g, H, W = self.rho0, self.g, self.H, self.W
        t_series, _, umax_series = self.monitor_series()
        if len(t_series) == 0:          # --post-only: from the dumps
            t_series, umax_series = [], []
            for sd, fluid in iter_output(files, 'fluid'):
                t_series.append(sd['t'])
                umax_series.append(float(np.sqrt(
                    fluid.u ** 2 + fluid.v ** 2).max()))
            t_series, umax_series = np.array(t_series), np.array(umax_series)
        h = self.hdx * self.dx
        scale = rho * g * H

        def p_errors(f):
            p_ex = rho * g * (H - f.y)
            interior = ((f.x > 2 * h) & (f.x < W - 2 * h) & (f.y > 2 * h) &
                        (f.y < H - 2 * h))
            return (p_ex, interior,
                    np.sqrt(np.mean((f.p[interior] - p_ex[interior]) ** 2)),
                    np.sqrt(np.mean((f.p - p_ex) ** 2)))

        # the interior pressure error at every dump (long runs)
        p_t, p_err = [], []
        for sd, fl in iter_output(files[1:], 'fluid'):
            p_t.append(sd['t'])
            p_err.append(p_errors(fl)[2] / scale)
        data = load(files[-1])
        f = data['arrays']['fluid']
        p_ex, interior, err_int, err_all = p_errors(f)
        _, _, _, vol = self.monitor_series(volume=True)
        tol = 1e-9
        escaped = int(np.sum((f.x < -tol) | (f.x > W + tol) | (f.y < -tol)))
        u_ref = np.sqrt(g * H)
        res = dict(
            scene='water_at_rest', H=H, W=W,
            H_over_dx=H / self.dx, n_fluid=len(f.x), t_final=data['solver_data']['t'],
            steps=data['solver_data']['count'],
            p_rms_error=err_int / scale, p_rms_error_all=err_all / scale,
            u_max=float(umax_series.max()),
            u_max_over_sqrt_gH=float(umax_series.max()) / u_ref,
            u_max_final=float(umax_series[-1]), escaped=escaped,
            p_rms_error_max_over_dumps=float(max(p_err)) if p_err else None,
            time=t_series[::10], u_max_series=umax_series[::10],
            volume_error_series=vol[::10], dump_time=p_t,
            p_rms_error_series=p_err)
        self.write_results(res)
        self._plot(f, p_ex, interior, t_series, umax_series, u_ref)

    def _plot(self, f, p_ex, interior, t, umax, u_ref):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        ax[0].plot(f.p / 1e3, f.y, '.', ms=2, label='ISPH (all fluid)')
        ax[0].plot(f.p[interior] / 1e3, f.y[interior], '.', ms=2,
                   label='ISPH (interior)')
        yy = np.linspace(0, self.H, 50)
        ax[0].plot(self.rho0 * self.g * (self.H - yy) / 1e3, yy, 'k-',
                   label=r'$\rho g (H - y)$')
        ax[0].set_xlabel('p [kPa]')
        ax[0].set_ylabel('y [m]')
        ax[0].legend()
        ax[1].semilogy(t, np.maximum(np.array(umax) / u_ref, 1e-12), '-')
        ax[1].axhline(0.01, color='r', ls='--', label='1 % limit')
        ax[1].set_xlabel('t [s]')
        ax[1].set_ylabel(r'max $|u| / \sqrt{gH}$')
        ax[1].legend()
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'water_at_rest.png'),
                    dpi=100)
        plt.close(fig)


if __name__ == '__main__':
    main(HydrostaticTank)
