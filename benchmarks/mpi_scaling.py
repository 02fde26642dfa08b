"""Strong and weak scaling of the dam break on 1, 2 and 4 MPI ranks.

    python benchmarks/mpi_scaling.py [--dx 0.0075] [--steps 40] [--ranks 1 2 4]

Runs the water dam break (`mpirun -n P python -m
isph_bingham.examples.water_dam_break`, the MPI extra of `bash run.sh
setup-mpi`) for ``--steps`` steps from rest:

- strong scaling: the same ``--dx`` on each number of ranks P;
- weak scaling: the particles per rank of the one-rank run at ``--dx``,
  dx / sqrt(P) on P ranks (2D).

P = 1 is the serial run (its default PPE solver); P > 1 solves the PPE
with PETSc's CG and BoomerAMG. Each row records the time loop per step,
the PPE's assembly, set-up and solve seconds per step on rank 0 (the
solve is collective, so every rank waits for the slowest), the CG
iterations, and the front after the last step against the serial run's
(strong scaling), which shows that the ranks compute the same flow. This
machine has 2 cores: 4 ranks are oversubscribed and measure correctness,
not speed.

Writes benchmarks/results/mpi_scaling.json and
docs/figures/mpi_scaling.png.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from common import save_figure, write_result

SCENE = 'isph_bingham.examples.water_dam_break'


def command(P, args):
    cmd = [sys.executable, '-m', SCENE] + args
    return (['mpirun', '-n', str(P), '--oversubscribe'] + cmd) if P > 1 \
        else cmd


def run(P, dx, steps, out):
    args = ['--dx', repr(dx), '--max-steps', str(steps), '--no-vtk',
            '-d', out]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1',
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMP_NUM_THREADS='1')
    cmd = command(P, args)
    print('$', ' '.join(cmd), flush=True)
    q = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if q.returncode != 0:
        raise RuntimeError('%s failed: %s' % (' '.join(cmd),
                                               q.stderr[-1500:]))
    with open(os.path.join(out, 'results.json')) as f:
        r = json.load(f)
    n = r['monitor']['steps']
    p = r['ppe']
    return dict(ranks=P, dx=dx, command=' '.join(
        ['mpirun -n %d' % P] * (P > 1) + ['python -m', SCENE] + args[:-2]),
        particles=sum(r['particles'].values()),
        fluid=r['particles']['fluid'], steps=n,
        step_time=r['monitor']['run_time'] / n,
        assembly_time=p['assembly_time'] / n,
        setup_time=p['setup_time'] / n, solve_time=p['solve_time'] / n,
        iterations_mean=p['iterations_mean'], solver=p['solver'],
        front=r['Z_over_L'][-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, default=0.0075)
    ap.add_argument('--steps', type=int, default=40)
    ap.add_argument('--ranks', type=int, nargs='+', default=[1, 2, 4])
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_mpi_scaling_')
    # compile once for the serial and the parallel variants
    for P in sorted(set(min(P, 2) for P in a.ranks)):
        run(P, 0.03, 2, os.path.join(tmp, 'compile%d' % P))
    strong, weak = [], []
    for P in a.ranks:
        strong.append(run(P, a.dx, a.steps, os.path.join(tmp, 's%d' % P)))
        weak.append(strong[-1] if P == 1 else
                    run(P, float(a.dx / np.sqrt(P)), a.steps,
                        os.path.join(tmp, 'w%d' % P)))
    base = strong[0]
    for row in strong:
        row['speedup'] = base['step_time'] / row['step_time']
        row['efficiency'] = row['speedup'] / row['ranks']
        row['front_difference'] = abs(row['front'] - base['front'])
    for row in weak:
        row['efficiency'] = base['step_time'] / row['step_time']
        row['particles_per_rank'] = row['particles'] / row['ranks']
    for name, rows in (('strong', strong), ('weak', weak)):
        for r in rows:
            print('%s P=%d: %d particles, %.4f s/step (PPE assembly %.4f, '
                  'set-up %.4f, solve %.4f), %.1f iterations, efficiency '
                  '%.2f' % (name, r['ranks'], r['particles'], r['step_time'],
                            r['assembly_time'], r['setup_time'],
                            r['solve_time'], r['iterations_mean'],
                            r['efficiency']))
    write_result('mpi_scaling', dict(dx=a.dx, steps=a.steps, cores=os.cpu_count(),
                                     strong=strong, weak=weak))
    plot(strong, weak, a)


def plot(strong, weak, a):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, rows, title in ((axes[0], strong, 'strong: dx = %g m' % a.dx),
                            (axes[1], weak, 'weak: %d particles a rank'
                             % weak[0]['particles'])):
        P = [str(r['ranks']) for r in rows]
        parts = [('assembly_time', 'PPE assembly'),
                 ('setup_time', 'PPE set-up'), ('solve_time', 'PPE solve')]
        bottom = np.zeros(len(rows))
        for key, label in parts:
            v = np.array([r[key] for r in rows])
            ax.bar(P, v, bottom=bottom, label=label)
            bottom += v
        rest = np.array([r['step_time'] for r in rows]) - bottom
        ax.bar(P, rest, bottom=bottom, label='rest of the step')
        ax.set_xlabel('MPI ranks (%d cores; 4 oversubscribed)'
                      % os.cpu_count())
        ax.set_ylabel('seconds per step')
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'mpi_scaling.png')


if __name__ == '__main__':
    main()
