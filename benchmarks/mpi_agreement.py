"""The default L-flow run to rest on two MPI ranks against the serial run.

    python benchmarks/mpi_agreement.py [--ranks 2]

Runs the default L-flow (Bingham, the implicit viscous step; `bash run.sh
setup-mpi` for the MPI extra) to rest three times:

- serial, with its default solvers (``auto``: MDIC-CG at this size) for
  the pressure and the viscous systems;
- serial with ``--ppe-solver amg`` (pyamg's CG + smoothed aggregation for
  both systems, to the same tolerances): the yardstick. Two runs whose
  solves differ only within the tolerance drift apart over the ten
  thousand steps to rest, by as much as the tolerance allows;
- on ``--ranks`` ranks (``mpirun``), both systems solved by PETSc's CG +
  BoomerAMG.

For each run: the steps, when it stopped, the arrested value (the rest
position from the fit of the late history) and its band, the time to 500
mm, the time loop, the solvers and their iterations; for the two others,
the largest difference of the front from the serial run's over their
common steps. Writes benchmarks/results/mpi_agreement.json and
docs/figures/mpi_agreement.png.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from common import save_figure, scene, write_result

SCENE = 'isph_bingham.examples.l_flow'


def fronts(out):
    rows = []
    with open(os.path.join(out, 'l_flow_history.jsonl')) as f:
        for line in f:
            rows += json.loads(line)['rows'].get('front', [])
    return np.array(rows)


def run(label, ranks, extra, out):
    args = ['--no-vtk', '--pfreq', '100000'] + extra
    cmd = [sys.executable, '-m', SCENE] + args + ['-d', out]
    if ranks > 1:
        cmd = ['mpirun', '-n', str(ranks), '--oversubscribe'] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1',
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMP_NUM_THREADS='1')
    print('$', ' '.join(cmd), flush=True)
    q = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if q.returncode != 0:
        raise RuntimeError('%s failed: %s' % (' '.join(cmd),
                                               q.stderr[-1500:]))
    with open(os.path.join(out, 'results.json')) as f:
        r = json.load(f)
    row = dict(label=label, ranks=ranks, command=' '.join(
        ['mpirun -n %d' % ranks] * (ranks > 1) + ['python -m', SCENE] +
        args), steps=r['steps'], stop_time=r['stop_time'],
        t_final=r['t_final'], l_flow_final=r['l_flow_final'],
        l_flow_final_band=r['l_flow_final_band'],
        time_to_500=r['time_to_500'], run_time=r['monitor']['run_time'],
        particles=sum(r['particles'].values()))
    for part in ('ppe', 'viscous'):
        row[part] = dict(solver=r[part].get('solver_used_last',
                                            r[part]['solver']),
                         iterations_mean=r[part]['iterations_mean'])
    return row, fronts(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--ranks', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_mpi_agreement_')
    runs = [('serial', 1, []), ('serial, amg', 1, ['--ppe-solver', 'amg']),
            ('%d ranks' % a.ranks, a.ranks, [])]
    rows, hist = [], []
    for k, (label, ranks, extra) in enumerate(runs):
        row, h = run(label, ranks, extra, os.path.join(tmp, 'r%d' % k))
        rows.append(row)
        hist.append(h)
    base = hist[0]
    for row, h in zip(rows[1:], hist[1:]):
        n = min(len(base), len(h))
        if np.abs(base[:n, 0] - h[:n, 0]).max() > 1e-9:
            raise RuntimeError('%s: the steps fall at other times than the '
                               'serial run\'s' % row['label'])
        row['common_steps'] = int(n)
        row['front_max_difference'] = float(
            np.abs(base[:n, 1] - h[:n, 1]).max())
        row['l_flow_final_difference'] = abs(row['l_flow_final'] -
                                             rows[0]['l_flow_final'])
    for r in rows:
        print('%-12s %6d steps, stopped at %.2f s, L-flow %.5f m [%.5f, '
              '%.5f], %s, time loop %.1f s' % (
                  r['label'], r['steps'], r['stop_time'] or r['t_final'],
                  r['l_flow_final'], *r['l_flow_final_band'],
                  'front within %.2g m, final within %.2g m of serial' % (
                      r['front_max_difference'],
                      r['l_flow_final_difference'])
                  if 'front_max_difference' in r else 'the reference',
                  r['run_time']))
    app = scene('l_flow')
    write_result('mpi_agreement', dict(dx=app.dx, gate=app.wh,
                                       cores=os.cpu_count(), runs=rows))
    plot(rows, hist, app.wh)


def plot(rows, hist, gate):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for r, h in zip(rows, hist):
        axes[0].plot(h[:, 0], h[:, 1] - gate, label=r['label'])
    axes[0].set_xlabel('t [s]')
    axes[0].set_ylabel('L-flow value [m]')
    axes[0].legend(fontsize=8)
    base = hist[0]
    for r, h in zip(rows[1:], hist[1:]):
        n = r['common_steps']
        axes[1].semilogy(h[:n, 0], np.abs(h[:n, 1] - base[:n, 1]) + 1e-12,
                         label='%s - serial' % r['label'], lw=0.8)
    axes[1].set_xlabel('t [s]')
    axes[1].set_ylabel('|front difference| [m]')
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'mpi_agreement.png')


if __name__ == '__main__':
    main()
