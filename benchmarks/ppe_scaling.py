"""PPE solve scaling: every registered solver on real PPE matrices.

The matrices are the pressure Poisson systems of our dam break (column
L = 1 x 2L in a 4L tank, walls and free surface) at its third step,
assembled by the scheme itself at dx from 0.045 to 0.0032 m, i.e. 1e3 to
2e5 unknowns, in the order the scheme gives them to the solver (reverse
Cuthill-McKee, the default --ppe-order). Each solver (isph_bingham.linear_solvers.SOLVERS) solves each
system from a zero initial guess to ||b - Ax|| / ||b|| <= 1e-6; setup and
solve times are the median of --repeat runs, one process, serial.

Writes benchmarks/results/ppe_scaling.json and docs/figures/ppe_scaling.png
(time per unknown against unknowns), and with --test-matrix the smallest
matrix to tests/data/ppe_dam_break.npz (the real PPE matrix of the solver
test).

    python benchmarks/ppe_scaling.py [--dx 0.045 ...] [--repeat 3]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp
from common import write_result  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

RES = os.path.join(HERE, 'results')
FIG = os.path.join(ROOT, 'docs', 'figures')
TEST_MATRIX = os.path.join(ROOT, 'tests', 'data', 'ppe_dam_break.npz')
DXS = [0.045, 0.026, 0.014, 0.0082, 0.0045, 0.0032]


def save_system(path, A, b, **meta):
    A = sp.csr_matrix(A)
    np.savez_compressed(path, data=A.data, indices=A.indices,
                        indptr=A.indptr, shape=A.shape, b=b,
                        meta=json.dumps(meta))


def load_system(path):
    z = np.load(path)
    A = sp.csr_matrix((z['data'], z['indices'], z['indptr']),
                      shape=tuple(z['shape']))
    return A, z['b'], json.loads(str(z['meta']))


def dump(dx, path, steps=3):
    """Run our dam break for ``steps`` steps and save its last PPE."""
    from isph_bingham.examples import app_class
    out = tempfile.mkdtemp(prefix='isph_ppe_dump_')
    app = app_class('water_dam_break')(fname='water_dam_break')
    app.run(['--dx', str(dx), '--max-steps', str(steps), '--disable-output',
             '--no-vtk', '-q', '-d', out])
    A, b = app.solver.integrator.last_ppe_system()
    save_system(path, A, b, scene='water_dam_break', dx=dx, step=steps,
                t=float(app.solver.t))


def measure(A, b, name, repeat):
    from isph_bingham.linear_solvers import get_solver
    setups, solves = [], []
    for _ in range(repeat):
        # the dumped matrices are in the PPE's own (reverse Cuthill-McKee)
        # order, as a run hands them to the solver
        s = get_solver(name, tol=1e-6, maxiter=5000, ordered=True)
        x, info = s.solve(A, b)
        setups.append(info.setup_time)
        solves.append(info.solve_time)
    n = len(b)
    setup, solve = float(np.median(setups)), float(np.median(solves))
    return dict(solver=name, unknowns=n, nnz=int(A.nnz), setup_time=setup,
                solve_time=solve, iterations=info.iterations,
                residual=info.residual,
                us_per_unknown=1e6 * (setup + solve) / n)


def plot(rows, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for name in sorted({r['solver'] for r in rows}):
        rr = sorted((r['unknowns'], r['us_per_unknown'], r['iterations'])
                    for r in rows if r['solver'] == name)
        n, us, it = zip(*rr)
        ax[0].loglog(n, us, 'o-', label=name)
        ax[1].semilogx(n, it, 'o-', label=name)
    ax[0].set_xlabel('unknowns')
    ax[0].set_ylabel('setup + solve time per unknown [us]')
    ax[1].set_xlabel('unknowns')
    ax[1].set_ylabel('iterations to 1e-6')
    for a in ax:
        a.grid(alpha=0.3, which='both')
        a.legend(fontsize=8)
    fig.suptitle('PPE of the dam break (step 3), from zero initial guess')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, nargs='+', default=DXS)
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--solvers', nargs='+', default=None)
    ap.add_argument('--test-matrix', action='store_true',
                    help='also write the smallest system to ' + TEST_MATRIX)
    ap.add_argument('--dump', nargs=2, metavar=('DX', 'PATH'),
                    help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.dump:
        return dump(float(a.dump[0]), a.dump[1])
    from isph_bingham.linear_solvers import SOLVERS
    names = a.solvers or sorted(SOLVERS)
    tmp = tempfile.mkdtemp(prefix='isph_ppe_')
    rows = []
    for dx in a.dx:
        path = os.path.join(tmp, 'ppe_%g.npz' % dx)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, __file__, '--dump', str(dx), path],
                       check=True, stdout=subprocess.DEVNULL)
        A, b, meta = load_system(path)
        print('dx %g: %d unknowns (%.0f s to make)' % (
            dx, len(b), time.perf_counter() - t0), flush=True)
        if a.test_matrix and dx == max(a.dx):
            os.makedirs(os.path.dirname(TEST_MATRIX), exist_ok=True)
            save_system(TEST_MATRIX, A, b, **meta)
        for name in names:
            r = measure(A, b, name, a.repeat)
            r['dx'] = dx
            rows.append(r)
            print(json.dumps(r), flush=True)
    growth = {}
    for name in names:
        rr = sorted((r['unknowns'], r['us_per_unknown']) for r in rows
                    if r['solver'] == name)
        if len(rr) > 1:
            growth[name] = dict(n_small=rr[0][0], n_large=rr[-1][0],
                                us_small=rr[0][1], us_large=rr[-1][1],
                                growth=rr[-1][1] / rr[0][1])
    res = dict(rows=rows, growth_of_time_per_unknown=growth)
    write_result('ppe_scaling', res)
    plot(rows, os.path.join(FIG, 'ppe_scaling.png'))
    print(json.dumps(growth, indent=2))


if __name__ == '__main__':
    main()
