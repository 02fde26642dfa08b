"""MDIC-CG against AMG-CG on the 3D systems, to place auto's switch.

    python benchmarks/solver_crossover_3d.py [--fluid 1e3 1e4 3e4 1e5 3e5]

The systems are those the slump flow (`isph-bingham run slump_flow`, 3D,
semi-implicit viscous step) hands its solvers at its second step, at the
dx that gives each number of fluid particles (dx = (V / N)^(1/3), V the
cone's 5.50 L): the PPE (in its reverse Cuthill-McKee order, tolerance
1e-6) and the viscous matrix with its three velocity components
(tolerance 1e-8), solved as a run solves them (one set-up, then each
column, serial), from a zero guess, by `mdiccg` and by `amg` (a full
set-up: no kept hierarchy); median of --repeat. The switch of the 2D PPE
(auto: AMG from 5e4 unknowns, benchmarks/ppe_scaling.py) is drawn beside.

Writes benchmarks/results/solver_crossover_3d.json and
docs/figures/solver_crossover_3d.png.
"""
import argparse
import time

import numpy as np
from amg_interpolation import systems
from common import save_figure, write_result
from scaling import spacing


def measure(A, bs, tol, name, kind, repeat):
    from isph_bingham.linear_solvers import get_solver
    times, its = [], None
    for _ in range(repeat):
        s = get_solver(name, tol=tol, maxiter=5000, ordered=kind == 'ppe')
        t = time.perf_counter()
        out = s.solve_columns(A, bs, [None] * len(bs))
        times.append(time.perf_counter() - t)
        its = [info.iterations for _, info in out]
    return dict(solver=name, time=float(np.median(times)), iterations=its,
                us_per_unknown=1e6 * float(np.median(times)) / A.shape[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--fluid', type=float, nargs='+',
                    default=[1e3, 1e4, 3e4, 1e5, 3e5])
    ap.add_argument('--repeat', type=int, default=3)
    a = ap.parse_args()
    rows = []
    for n in a.fluid:
        dx = spacing(3, n)
        for kind, A, bs, tol in systems('slump_flow', dx, 2):
            for name in ('mdiccg', 'amg'):
                r = measure(A, bs, tol, name, kind, a.repeat)
                r.update(system=kind, fluid_target=n, dx=dx,
                         unknowns=A.shape[0], nnz_per_row=A.nnz / A.shape[0],
                         columns=len(bs))
                rows.append(r)
                print('%-8s %7d unknowns %-7s %.3f s (%s iterations)' % (
                    kind, r['unknowns'], name, r['time'], r['iterations']),
                    flush=True)
        write_result('solver_crossover_3d', dict(rows=rows))
    plot(rows)


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for ax, kind in zip(axes, ('ppe', 'viscous')):
        for name in ('mdiccg', 'amg'):
            rr = sorted((r['unknowns'], r['us_per_unknown']) for r in rows
                        if r['solver'] == name and r['system'] == kind)
            if rr:
                ax.loglog(*zip(*rr), 'o-', label=name)
        ax.axvline(5e4, color='k', ls=':', lw=1, label='2D switch (5e4)')
        ax.set_xlabel('unknowns')
        ax.set_ylabel('set-up + solves per unknown [us]')
        ax.set_title('slump flow (3D): %s' % kind, fontsize=10)
        ax.grid(alpha=0.3, which='both')
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'solver_crossover_3d.png')


if __name__ == '__main__':
    main()
