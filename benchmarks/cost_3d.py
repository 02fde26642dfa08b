"""Cost per particle and step in 2D and 3D, serial and with OpenMP, beside
PySPH's own 3D dam break (WCSPH).

    python benchmarks/cost_3d.py [--repeats 2]
    python benchmarks/cost_3d.py --baseline REV [--repeats 3]

Each case runs a fixed number of steps (`--max-steps`) with output off but
for the first and last dumps; the time loop is PySPH's (the info file's
cpu_time, which our runs also report as monitor.run_time). Cases:

- ours, 2D: `isph-bingham run l_flow` at its default dx;
- ours, 3D: `isph-bingham run slump_flow` and `isph-bingham run l_box` at
  their default dx;
- PySPH: `pysph run dam_break_3d --dx DX` (WCSPH, the SPHERIC dam break),
  at the slump flow's default dx, 20 steps (its dt is an acoustic one, so
  only the cost per step compares).

each serial and with `--openmp` (OMP_NUM_THREADS=2), `--repeats` times,
interleaved; the medians are kept. microseconds per particle and step
counts every particle (fluid and solid); per fluid particle is given too.
Writes benchmarks/results/cost_3d.json and docs/figures/cost_3d.png.

With ``--baseline REV`` it runs instead our three cases at commit REV and
at this checkout in turns (serial and with ``--openmp``, ``--repeats``
pairs each, ``BASELINE_STEPS`` times the steps above, as a run of 1-2 s
varies by 20 % here): the machine's speed drifts over minutes, so the
ratio within each pair measures a change; it checks that the last dump's fluid
positions and velocities are the same to the bit at both. Writes
benchmarks/results/cost_3d_baseline.json and
docs/figures/cost_3d_baseline.png.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from common import (ROOT, code_of, commit_tree, save_figure, scene,
                    scene_command, write_result)

OMP_THREADS = 2
#: --baseline runs this many times the steps of each case
BASELINE_STEPS = 3


def cases():
    dx3 = scene('slump_flow').dx
    return [
        ('ours 2D l_flow', 'l_flow', ['--max-steps', '300'], 2),
        ('ours 3D slump_flow', 'slump_flow', ['--max-steps', '100'], 3),
        ('ours 3D l_box', 'l_box', ['--max-steps', '100'], 3),
        ('PySPH dam_break_3d (WCSPH)', None,
         ['--dx', repr(dx3), '--max-steps', '20'], 3),
    ]


def run(name, args, out, openmp, tree=ROOT):
    """One case, run with the code of the checkout ``tree``."""
    code = code_of(tree, OMP_NUM_THREADS=str(OMP_THREADS))
    extra = ['--openmp'] if openmp else []
    if name is None:
        cmd = [sys.executable, '-m', 'pysph.tools.cli', 'run',
               'dam_break_3d'] + args + extra + ['-d', out, '-q',
                                                '--pfreq', '1000000']
        shown = 'pysph run dam_break_3d ' + ' '.join(args + extra)
    else:
        cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', name] + \
            args + extra + ['--no-vtk', '--pfreq', '1000000', '-d', out, '-q']
        shown = scene_command(name, args + extra)
    print('$', shown, flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, **code)
    if p.returncode != 0:
        raise RuntimeError('%s failed: %s' % (shown, p.stderr.strip()[-500:]))
    info = glob.glob(os.path.join(out, '*.info'))[0]
    with open(info) as f:
        meta = json.load(f)
    n_all, n_fluid = particle_counts(out, name)
    steps = int(args[args.index('--max-steps') + 1])
    return dict(command=shown, time_loop=meta['cpu_time'], steps=steps,
                particles=n_all, fluid=n_fluid)


def particle_counts(out, name):
    """(all particles, fluid particles) of the run in ``out``."""
    if name is not None:
        with open(os.path.join(out, 'results.json')) as f:
            r = json.load(f)
        parts = r.get('particles')
        if parts:
            return sum(parts.values()), parts['fluid']
    from pysph.solver.utils import get_files, load
    arrays = load(get_files(out)[0])['arrays']
    return sum(len(a.x) for a in arrays.values()), len(arrays['fluid'].x)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeats', type=int, default=None,
                    help='repeats (pairs with --baseline): 2 (3)')
    ap.add_argument('--baseline', metavar='REV',
                    help='our cases at commit REV and here, in turns')
    a = ap.parse_args()
    if a.baseline:
        return against_baseline(a.baseline, a.repeats or 3)
    a.repeats = a.repeats or 2
    tmp = tempfile.mkdtemp(prefix='isph_cost3d_')
    rows = []
    for label, name, args, dim in cases():
        rows.append(dict(label=label, dim=dim, serial=[], openmp=[]))
    for rep in range(a.repeats):
        for row, (label, name, args, dim) in zip(rows, cases()):
            for mode in ('serial', 'openmp'):
                out = os.path.join(tmp, '%s_%s_%d' % (
                    label.split()[1] + label.split()[2], mode, rep))
                row[mode].append(run(name, args, out, mode == 'openmp'))
    for row in rows:
        for mode in ('serial', 'openmp'):
            runs = row[mode]
            t = float(np.median([r['time_loop'] for r in runs]))
            r0 = runs[0]
            row[mode + '_time_loop'] = t
            row[mode + '_us_per_particle_step'] = (
                1e6 * t / (r0['steps'] * r0['particles'])
                if r0['particles'] else None)
            row[mode + '_us_per_fluid_particle_step'] = (
                1e6 * t / (r0['steps'] * r0['fluid']) if r0['fluid'] else None)
        row['openmp_speedup'] = row['serial_time_loop'] / row['openmp_time_loop']
        row['particles'] = row['serial'][0]['particles']
        row['fluid'] = row['serial'][0]['fluid']
    two = rows[0]['serial_us_per_particle_step']
    for row in rows:
        row['over_2d'] = row['serial_us_per_particle_step'] / two
    command = ' '.join(['python benchmarks/cost_3d.py'] + sys.argv[1:])
    write_result('cost_3d', dict(rows=rows, omp_threads=OMP_THREADS),
                 command=command)
    plot(rows)


def last_state(out):
    """The fluid's positions and velocities in the run's last dump."""
    from pysph.solver.utils import get_files, load
    fluid = load(get_files(out)[-1])['arrays']['fluid']
    return np.concatenate([fluid.get(k) for k in 'xyzuvw'])


def against_baseline(rev, repeats):
    """Our cases at commit ``rev`` and at this checkout in turns."""
    import statistics
    tmp = tempfile.mkdtemp(prefix='isph_cost3d_base_')
    ours = []
    for label, name, args, dim in cases():
        if name is not None:
            k = args.index('--max-steps') + 1
            args = args[:k] + [str(BASELINE_STEPS * int(args[k]))] + \
                args[k + 1:]
            ours.append((label, name, args, dim))
    rows = []
    with commit_tree(rev, tmp) as (path, full):
        for label, name, args, dim in ours:
            for mode in ('serial', 'openmp'):
                row = dict(label=label, mode=mode, baseline=[], current=[],
                           identical=True)
                for k in range(repeats):
                    states = []
                    for tree, where in (('baseline', path), ('current', ROOT)):
                        out = os.path.join(tmp, '%s_%s_%s_%d' % (
                            name, mode, tree, k))
                        r = run(name, args, out, mode == 'openmp', where)
                        row[tree].append(r['time_loop'])
                        states.append(last_state(out))
                    row['identical'] &= bool(np.array_equal(*states))
                row['ratios'] = [c / b for b, c in zip(row['baseline'],
                                                       row['current'])]
                row['median_ratio'] = statistics.median(row['ratios'])
                row['steps'] = int(args[args.index('--max-steps') + 1])
                rows.append(row)
    command = ' '.join(['python benchmarks/cost_3d.py'] + sys.argv[1:])
    write_result('cost_3d_baseline', dict(baseline=full, repeats=repeats,
                                          rows=rows, omp_threads=OMP_THREADS),
                 command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for k, row in enumerate(rows):
        ax.plot([k] * len(row['ratios']), row['ratios'], 'o', color='C0',
                alpha=0.6)
        ax.plot([k - 0.25, k + 0.25], [row['median_ratio']] * 2, '-',
                color='C3')
    ax.axhline(1.0, color='k', lw=0.8)
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels(['%s\n%s' % (r['label'].replace('ours ', ''),
                                     r['mode']) for r in rows], fontsize=7)
    ax.set_ylabel('time loop, this commit / %s' % full[:10])
    ax.set_title('each pair (dots) and the median (line)', fontsize=9)
    ax.grid(alpha=0.3, axis='y')
    fig.tight_layout()
    save_figure(fig, 'cost_3d_baseline.png')
    for row in rows:
        print('%-20s %-6s ratios %s median %.3f identical %s' % (
            row['label'], row['mode'],
            ' '.join('%.3f' % x for x in row['ratios']), row['median_ratio'],
            row['identical']))


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    y = np.arange(len(rows))
    ax.barh(y + 0.2, [r['serial_us_per_particle_step'] for r in rows], 0.4,
            label='serial')
    ax.barh(y - 0.2, [r['openmp_us_per_particle_step'] for r in rows], 0.4,
            label='--openmp, %d threads' % OMP_THREADS)
    ax.set_yticks(y)
    ax.set_yticklabels(['%s\n(%d particles)' % (r['label'], r['particles'])
                        for r in rows], fontsize=8)
    ax.set_xlabel('microseconds per particle and step (all particles)')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis='x')
    fig.tight_layout()
    save_figure(fig, 'cost_3d.png')


if __name__ == '__main__':
    main()
