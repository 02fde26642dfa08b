"""Dam break: a water column L x 2L collapses in a tank 4L wide.

What:      the scene of PySPH's dam_break_2d (L = 1 m, H = 2 m, tank 4 m),
           water rho0 = 1000 kg/m^3, eta = 1e-3 Pa s, released at t = 0.
Reference: surge front Z/L against T = t sqrt(2 g / L): Martin & Moyce (1952,
           n^2 = 2) and Koshizuka & Oka (1996) experiments, from
           pysph.examples.db_exp_data; and the converged front of PySPH's
           EDAC scheme (isph_bingham/data/dam_break_reference.json, made by
           benchmarks/pysph_dam_break.py, command inside the file).
Cost:      defaults: dx = 0.03 m, T <= 3; the time loop is in the README's
           table.
Run:       isph-bingham run water_dam_break [--dx 0.03 --tf 0.7]
           python -m isph_bingham.examples.water_dam_break
Results:   results.json (front_rms_vs_reference, front_rms_vs_martin_moyce,
           T, Z_over_L, steps, dt) and dam_break_front.png.
"""
import json
import os
import time

import numpy as np

from isph_bingham.app import ISPHApp, main
from isph_bingham.observables import experiment, front, rms_difference
from isph_bingham.geometry import tank

REFERENCE = os.path.join(os.path.dirname(os.path.dirname(__file__)), 'data',
                         'dam_break_reference.json')


class DamBreak(ISPHApp):
    scheme_defaults = dict(dx=0.03, rho0=1000.0, eta_p=1e-3)
    solver_defaults = dict(dt=4e-3, tf=0.7, pfreq=40)

    def add_scene_options(self, group):
        group.add_argument('--column-width', type=float, default=1.0,
                           help='water column width L [m]')
        group.add_argument('--column-height', type=float, default=2.0,
                           help='water column height [m]')
        group.add_argument('--tank-width', type=float, default=4.0,
                           help='tank width [m]')
        group.add_argument('--tank-height', type=float, default=4.0,
                           help='tank wall height [m]')

    def consume_scene_options(self):
        o = self.options
        self.L, self.Hc = o.column_width, o.column_height
        self.tank_w, self.tank_h = o.tank_width, o.tank_height
        self.fronts = []          # (t, front, dt) rows, the first at t = 0
        self._t0 = None

    def keep_histories(self, record):
        record.keep_history('front', self.fronts)

    def velocity_scale(self):
        """Free fall from the top of the column, sqrt(2 g H)."""
        return float(np.sqrt(2 * self.g * self.Hc))

    def create_particles(self):
        arrays = list(tank(self.L, self.Hc, self.tank_w, self.tank_h,
                           self.dx, self.rho0, self.hdx, self.dim))
        self.scheme.setup_properties(arrays)
        return arrays

    def pre_step(self, solver):
        if self._t0 is None:
            self._t0 = time.perf_counter()
        if not self.fronts:
            self.observe(solver, solver.t)

    def observe(self, solver, t):
        f = self.particles[0]
        n = f.get_number_of_particles(real=True)
        # on several ranks the front of all of them
        self.fronts.append((t, front([self.global_max(f.x[:n])], self.dx),
                            solver.dt))

    def front_curve(self):
        """(T, Z/L) from this run, or from the dumps after --post-only."""
        g, L = self.g, self.L
        if self.fronts:
            t, z, _ = map(np.array, zip(*self.fronts))
        else:
            from pysph.solver.utils import iter_output
            t, z = [], []
            for sd, fl in iter_output(self.output_files, 'fluid'):
                t.append(sd['t'])
                z.append(front(fl.x, self.dx))
            t, z = np.array(t), np.array(z)
        return t * np.sqrt(2 * g / L), z / L

    def post_process(self, info_fname):
        self.load_run(info_fname)
        T, Z = self.front_curve()
        if len(T) < 2:
            return
        exp = experiment()
        Tm, Zm = exp['martin_moyce']
        res = dict(scene='water_dam_break',
                   L_over_dx=self.L / self.dx,
                   n_fluid=self.real_count('fluid')
                   if self.particles else None,
                   T=T, Z_over_L=Z, T_max=float(T.max()),
                   front_rms_vs_martin_moyce=rms_difference(T, Z, Tm, Zm))
        if len(self.fronts) > 1:
            dts = np.array([r[2] for r in self.fronts[1:]])
            res.update(steps=len(dts), dt_min=float(dts.min()),
                       dt_max=float(dts.max()), dt_mean=float(dts.mean()))
            if self._t0 is not None:
                res['wall_time'] = time.perf_counter() - self._t0
        ref = None
        if os.path.exists(REFERENCE):
            with open(REFERENCE) as fp:
                ref = json.load(fp)
            res['front_rms_vs_reference'] = rms_difference(
                T, Z, ref['T'], ref['Z_over_L'])
            res['reference'] = ref['label']
        self.write_results(res)
        self._plot(T, Z, exp, ref)

    def _plot(self, T, Z, exp, ref):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(T, Z, 'k-', lw=2, label='ISPH-Bingham, dx = %g m' % self.dx)
        if ref is not None:
            ax.plot(ref['T'], ref['Z_over_L'], 'b--', label=ref['label'])
        ax.plot(*exp['martin_moyce'], 'o', mfc='none',
                label='Martin & Moyce (1952), $n^2=2$')
        ax.plot(*exp['koshizuka_oka'], 's', mfc='none',
                label='Koshizuka & Oka (1996)')
        ax.set_xlabel(r'$T = t\sqrt{2g/L}$')
        ax.set_ylabel('$Z/L$')
        ax.set_xlim(0, 3.2)
        ax.set_ylim(0.8, 4.2)
        ax.legend(loc='upper left', fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'dam_break_front.png'),
                    dpi=110)
        plt.close(fig)


if __name__ == '__main__':
    main(DamBreak)
