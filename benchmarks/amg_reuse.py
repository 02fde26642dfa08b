"""AMG hierarchy reuse across steps: the set-up it saves, what it costs.

    python benchmarks/amg_reuse.py [--dx 0.006] [--tf 0.7] [--reuse 0 5 20 50]

Runs the dam break (`isph-bingham run water_dam_break`) at ``--dx`` to
``--tf`` with the AMG-preconditioned PPE solver (`--ppe-solver amg`) once
for each ``--amg-reuse R`` (0: a full Ruge-Stuben set-up for every
matrix; R > 0: the coarse grids and interpolation of a full set-up serve
up to R further matrices, linear_solvers.AMGCG), one run at a time. Each
row records the PPE's set-up, solve and assembly seconds summed over the
run, the CG iterations, how many set-ups were full and how many kept, the
time loop, and the front against the converged reference
(front_rms_vs_reference) and against the run without reuse, which shows
that the answer is the same within the solver tolerance.

Writes benchmarks/results/amg_reuse.json and docs/figures/amg_reuse.png.
"""
import argparse
import os
import tempfile

import numpy as np
from common import run_scene, save_figure, scene_command, write_result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, default=0.006)
    ap.add_argument('--tf', type=float, default=0.7)
    ap.add_argument('--reuse', type=int, nargs='+', default=[0, 5, 20, 50])
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_amg_reuse_')
    base = ['--dx', repr(a.dx), '--tf', repr(a.tf), '--ppe-solver', 'amg',
            '--no-vtk', '--disable-output']
    run_scene('water_dam_break', base + ['--max-steps', '2'],
              os.path.join(tmp, 'compile'))
    rows = []
    for R in a.reuse:
        args = base + ['--amg-reuse', str(R)]
        r, _ = run_scene('water_dam_break', args, os.path.join(tmp, str(R)))
        p = r['ppe']
        rows.append(dict(
            reuse=R, command=scene_command('water_dam_break', args),
            steps=r['steps'], unknowns_mean=p['unknowns_mean'],
            setup_time=p['setup_time'], solve_time=p['solve_time'],
            assembly_time=p['assembly_time'],
            iterations_mean=p['iterations_mean'],
            iterations_max=p['iterations_max'],
            full_setups=p['amg_setups'], kept_setups=p['amg_reuses'],
            run_time=r['monitor']['run_time'],
            front_rms_vs_reference=r['front_rms_vs_reference'],
            Z_over_L=r['Z_over_L'], T=r['T']))
    ref = rows[0]
    for row in rows:
        row['setup_ratio'] = row['setup_time'] / ref['setup_time']
        row['ppe_ratio'] = ((row['setup_time'] + row['solve_time']) /
                            (ref['setup_time'] + ref['solve_time']))
        row['run_ratio'] = row['run_time'] / ref['run_time']
        T = np.asarray(ref['T'])
        z = np.interp(T, row['T'], row['Z_over_L'])
        row['front_max_difference'] = float(
            np.max(np.abs(z - np.asarray(ref['Z_over_L']))))
        print('reuse %3d: %d full + %d kept set-ups, set-up %.1f s (x%.2f), '
              'solve %.1f s, iterations %.2f (max %d), time loop %.0f s '
              '(x%.2f), front rms %.4f' % (
                  row['reuse'], row['full_setups'], row['kept_setups'],
                  row['setup_time'], row['setup_ratio'], row['solve_time'],
                  row['iterations_mean'], row['iterations_max'],
                  row['run_time'], row['run_ratio'],
                  row['front_rms_vs_reference']))
    write_result('amg_reuse', dict(dx=a.dx, tf=a.tf, rows=rows))
    plot(rows, a)


def plot(rows, a):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    R = [str(r['reuse']) for r in rows]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    setup = [r['setup_time'] for r in rows]
    solve = [r['solve_time'] for r in rows]
    asm = [r['assembly_time'] for r in rows]
    ax.bar(R, asm, label='assembly')
    ax.bar(R, setup, bottom=asm, label='AMG set-up')
    ax.bar(R, solve, bottom=np.add(asm, setup), label='CG solve')
    ax.set_xlabel('--amg-reuse R (matrices a hierarchy serves)')
    ax.set_ylabel('PPE seconds over the run')
    ax.set_title('dam break, dx = %g m, %d steps, %.0f unknowns'
                 % (a.dx, rows[0]['steps'], rows[0]['unknowns_mean']),
                 fontsize=9)
    ax.legend(fontsize=8)
    bx.plot(R, [r['iterations_mean'] for r in rows], 'o-', label='mean')
    bx.plot(R, [r['iterations_max'] for r in rows], 's--', label='max')
    bx.set_xlabel('--amg-reuse R')
    bx.set_ylabel('CG iterations per PPE solve')
    bx.set_ylim(bottom=0)
    bx.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'amg_reuse.png')


if __name__ == '__main__':
    main()
