"""The main job's time loop against its target: the default L-flow to rest.

    python benchmarks/main_job.py [--repeats 3]
    python benchmarks/main_job.py --chart    # redraw from the JSON
    python benchmarks/main_job.py --baseline REV [--repeats 3]

Runs what `bash run.sh main` runs, `isph-bingham run l_flow --openmp`
(VTK written, OpenMP on every core), and the same serially, `--repeats`
times each, alternating (the machine is shared: medians, and the serial
run beside it). Both must give the same history: the OpenMP loops sum
each particle's neighbours in the same order, so the arrested value and
the step count are compared for equality. From the last run of each it
takes the time per step of each part of the step (PySPH's
profile_info.csv). Writes benchmarks/results/main_job.json and
docs/figures/main_job.png.

With ``--baseline REV`` it instead runs the main job of commit REV
(common.commit_tree) and of this checkout, in turns, ``--repeats`` pairs: on a shared machine
whose speed drifts over minutes, the ratio within each pair is what a
change's speed-up can be read from. Writes
benchmarks/results/main_job_baseline.json and
docs/figures/main_job_baseline.png.
"""
import argparse
import csv
import os
import statistics
import sys
import tempfile

from common import (ROOT, code_of, commit_tree, run_scene, save_figure,
                    write_result)

#: the issue's targets for the main job's time loop [s]
TARGET, STRETCH = 30.0, 15.0
MODES = (('openmp', ['--openmp']), ('serial', []))


def parts(out, steps):
    """ms per step of the top-level parts of the step (profile_info.csv)."""
    with open(os.path.join(out, 'profile_info.csv')) as f:
        rows = [r for r in csv.DictReader(f) if r['level'] == '0']
    names = {'viscous_solve': 'implicit viscous solve',
             'ppe_solve': 'PPE assembly + solve',
             'acceleration_eval_0': 'equations, stage 0 (viscous rows)',
             'acceleration_eval_1': 'equations, stage 1 (PPE rows)',
             'acceleration_eval_2': 'equations, stage 2 (pressure gradient)',
             'nnps.update': 'neighbour search',
             'Solver.post_step_callback': 'checks, monitor, front, stop rule'}
    out = {}
    for r in rows:
        key = names.get(r['function'], 'other (integrator, dumps)')
        out[key] = out.get(key, 0.0) + 1e3 * float(r['time']) / steps
    return out


def same_history(runs):
    """True when every run of ``runs`` ({label: [run, ...]}) took the same
    steps to the same arrested value, to the bit."""
    every = [x for rs in runs.values() for x in rs]
    return all(x['l_flow_final'] == every[0]['l_flow_final'] and
               x['steps'] == every[0]['steps'] for x in every)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeats', type=int, default=3)
    ap.add_argument('--chart', action='store_true')
    ap.add_argument('--baseline', metavar='REV',
                    help='compare with the main job of commit REV, in turns')
    a = ap.parse_args()
    if a.chart:
        from common import read_result
        return chart(read_result('main_job'))
    if a.baseline:
        return against_baseline(a.baseline, a.repeats)
    tmp = tempfile.mkdtemp(prefix='isph_main_job_')
    runs = {m: [] for m, _ in MODES}
    last = {}
    for k in range(a.repeats):
        for mode, extra in MODES:
            out = os.path.join(tmp, '%s_%d' % (mode, k))
            r = run_scene('l_flow', extra, out)[0]
            m = r['monitor']
            runs[mode].append(dict(run_time=m['run_time'], steps=r['steps'],
                                   t_final=r['t_final'],
                                   l_flow_final=r.get('l_flow_final'),
                                   stopped=r.get('stopped')))
            last[mode] = (out, r['steps'])
    summary = {}
    for mode, _ in MODES:
        times = [x['run_time'] for x in runs[mode]]
        summary[mode] = dict(
            command='isph-bingham run l_flow' +
            (' --openmp' if mode == 'openmp' else ''),
            median_time_loop=statistics.median(times),
            time_loops=times, steps=runs[mode][0]['steps'],
            t_final=runs[mode][0]['t_final'],
            l_flow_final=runs[mode][0]['l_flow_final'],
            stopped=runs[mode][0]['stopped'],
            ms_per_step=1e3 * statistics.median(times) /
            runs[mode][0]['steps'],
            parts_ms_per_step=parts(*last[mode]))
    res = dict(
        command=' '.join(['python benchmarks/main_job.py'] + sys.argv[1:]),
        repeats=a.repeats, cores=os.cpu_count(), target=TARGET,
        stretch=STRETCH, runs=runs, summary=summary,
        identical=same_history(runs),
        openmp_speedup=summary['serial']['median_time_loop'] /
        summary['openmp']['median_time_loop'],
        target_met=summary['openmp']['median_time_loop'] <= TARGET)
    write_result('main_job', res, command=res['command'])
    chart(res)
    for mode, s in summary.items():
        print('%-7s median time loop %.1f s over %s, %d steps, %.2f ms/step'
              % (mode, s['median_time_loop'], s['time_loops'], s['steps'],
                 s['ms_per_step']))
    print('identical:', res['identical'], ' target met:', res['target_met'])


def against_baseline(rev, repeats):
    """The main job of commit ``rev`` and of this checkout in turns."""
    tmp = tempfile.mkdtemp(prefix='isph_main_job_')
    with commit_tree(rev, tmp) as (path, full):
        trees = (('baseline', code_of(path)), ('current', code_of(ROOT)))
        runs = {name: [] for name, _ in trees}
        for k in range(repeats):
            for name, code in trees:
                r = run_scene('l_flow', ['--openmp'], os.path.join(
                    tmp, '%s_%d' % (name, k)), **code)[0]
                runs[name].append(dict(run_time=r['monitor']['run_time'],
                                       steps=r['steps'],
                                       l_flow_final=r.get('l_flow_final')))
    ratios = [c['run_time'] / b['run_time']
              for b, c in zip(runs['baseline'], runs['current'])]
    res = dict(
        command=' '.join(['python benchmarks/main_job.py'] + sys.argv[1:]),
        baseline=full, repeats=repeats, cores=os.cpu_count(),
        run='isph-bingham run l_flow --openmp', runs=runs,
        ratios=ratios, median_ratio=statistics.median(ratios),
        medians={name: statistics.median(x['run_time'] for x in runs[name])
                 for name in runs},
        identical=same_history(runs))
    write_result('main_job_baseline', res, command=res['command'])
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 3.6))
    pairs = range(1, repeats + 1)
    for name, _ in trees:
        ax.plot(pairs, [x['run_time'] for x in runs[name]], 'o-',
                label='%s (%s)' % (name, full[:10] if name == 'baseline'
                                   else 'this commit'))
    ax.set_xlabel('pair (baseline, then current)')
    ax.set_ylabel('time loop [s]')
    ax.set_xticks(list(pairs))
    ax.set_title('main job against commit %s: median ratio %.3f'
                 % (full[:10], res['median_ratio']), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'main_job_baseline.png')
    print('ratios current / baseline:', ' '.join('%.3f' % r for r in ratios),
          ' median %.3f' % res['median_ratio'], ' identical:',
          res['identical'])


def chart(res):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.4))
    modes = list(res['summary'])
    keys = sorted({k for s in res['summary'].values()
                   for k in s['parts_ms_per_step']})
    left = [0.0] * len(modes)
    for k in keys:
        # each part's share of the median time loop, in seconds
        w = [res['summary'][m]['parts_ms_per_step'].get(k, 0.0) *
             res['summary'][m]['steps'] / 1e3 for m in modes]
        ax.barh(modes, w, left=left, label=k)
        left = [a + b for a, b in zip(left, w)]
    for x, name in ((res['target'], 'target'), (res['stretch'], 'stretch')):
        ax.axvline(x, color='k', ls='--' if name == 'target' else ':')
        ax.text(x, 1.45, ' ' + name, fontsize=8)
    ax.set_xlabel('time loop [s] (parts from the last run of each, '
                  'scaled to its steps)')
    ax.set_title('main job: default L-flow to rest, %d steps; medians %s'
                 % (res['summary']['openmp']['steps'], ', '.join(
                     '%s %.1f s' % (m, res['summary'][m]['median_time_loop'])
                     for m in modes)), fontsize=9)
    ax.legend(fontsize=7, loc='upper center', bbox_to_anchor=(0.5, -0.22),
              ncol=3)
    fig.tight_layout()
    save_figure(fig, 'main_job.png')


if __name__ == '__main__':
    main()
