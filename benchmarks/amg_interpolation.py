"""AMG interpolation: classical against direct, on real 2D and 3D systems.

    python benchmarks/amg_interpolation.py [--dx2 0.0045] [--dx3 0.0038]

The matrices are those a run hands its solvers: the PPE of the dam break
(2D, dx = --dx2) at its third step, and the implicit viscous matrix and
the PPE of the slump flow (3D, dx = --dx3) at its second step, taken from
the runs themselves. Each is set up by pyamg's Ruge-Stuben solver with
classical and with direct interpolation (the strength of connection and
the splitting are the same) and solved by CG preconditioned by one
V-cycle from a zero guess to the run's tolerance (1e-6 for the PPE, 1e-8
for the viscous step), median of --repeat set-ups and solves, serial.

Writes benchmarks/results/amg_interpolation.json.
"""
import argparse
import tempfile
import time

import numpy as np
import scipy.sparse as sp
from common import write_result


def systems(scene, dx, steps):
    """[(kind, A, bs, tol)]: the systems the run's solvers were handed
    at its last step (``kind``: ppe or viscous; ``bs`` the right-hand
    sides, one for the PPE, one per velocity component for the viscous
    step; ``tol`` the run's tolerance)."""
    from isph_bingham import linear_solvers as L
    from isph_bingham.examples import app_class
    seen = []
    orig = L.LinearSolver.solve_columns

    def keep(self, A, bs, x0s, labels=None):
        seen.append((A.copy(), [np.array(b) for b in bs],
                     getattr(self, 'tol', 0)))
        return orig(self, A, bs, x0s, labels)
    L.LinearSolver.solve_columns = keep
    try:
        app = app_class(scene)(fname=scene)
        app.run(['--dx', repr(dx), '--max-steps', str(steps), '--no-vtk',
                 '--pfreq', '1000000', '-q', '-d', tempfile.mkdtemp()])
    finally:
        L.LinearSolver.solve_columns = orig
    viscous = app.scheme.viscous_step == 'implicit'
    last = seen[-2:] if viscous else seen[-1:]
    kinds = ['viscous', 'ppe'] if viscous else ['ppe']
    return [(k, sp.csr_matrix(A), bs, tol)
            for k, (A, bs, tol) in zip(kinds, last)]


def measure(A, b, tol, interpolation, repeat):
    import pyamg
    from isph_bingham.linear_solvers import pcg
    setups, solves = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        ml = pyamg.ruge_stuben_solver(A, interpolation=interpolation)
        setups.append(time.perf_counter() - t)
        M = ml.aspreconditioner(cycle='V')
        t = time.perf_counter()
        x, its, ok = pcg(A, b, np.zeros_like(b), lambda r: M @ r, tol, 500)
        solves.append(time.perf_counter() - t)
    return dict(interpolation=interpolation, setup_time=float(np.median(setups)),
                solve_time=float(np.median(solves)), iterations=int(its),
                converged=bool(ok),
                operator_complexity=float(ml.operator_complexity()),
                levels=len(ml.levels))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx2', type=float, default=0.0045)
    ap.add_argument('--dx3', type=float, default=0.0038)
    ap.add_argument('--repeat', type=int, default=3)
    a = ap.parse_args()
    rows = []
    for dim, scene, dx, steps in ((2, 'water_dam_break', a.dx2, 3),
                                  (3, 'slump_flow', a.dx3, 2)):
        for kind, A, bs, tol in systems(scene, dx, steps):
            for interp in ('classical', 'direct'):
                r = measure(A, bs[0], tol, interp, a.repeat)
                r.update(dim=dim, scene=scene, dx=dx, system=kind,
                         unknowns=A.shape[0], nnz_per_row=A.nnz / A.shape[0],
                         tol=tol)
                rows.append(r)
                print('%dD %-8s %7d unknowns %-9s set-up %.3f s, solve %.3f '
                      's, %d iterations, complexity %.2f' % (
                          dim, kind, r['unknowns'], interp, r['setup_time'],
                          r['solve_time'], r['iterations'],
                          r['operator_complexity']), flush=True)
    write_result('amg_interpolation', dict(rows=rows, repeat=a.repeat))


if __name__ == '__main__':
    main()
