"""Per-step profile of the projection step, from PySPH's own profiler.

Runs a scene (default: the dam break, dx = 0.03) and prints the time per
step of each part -- neighbour search, each named equation Group, the PPE
(assembly + solve, Python) and the rest (Python overhead of the step) --
from the run's profile_info.csv. Writes benchmarks/results/profile_step.json
and docs/figures/profile_step.png.

    python benchmarks/profile_step.py [--label NAME] [water_dam_break --dx 0.03 --tf 0.7]

With --label NAME the files are profile_step_NAME.json / .png.
"""
import csv
import json
import os
import re
import sys
import tempfile
import time
from common import run_scene, write_result  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main(args):
    label = ''
    if args[:1] == ['--label']:
        label, args = '_' + args[1], args[2:]
    args = args or ['water_dam_break', '--dx', '0.03', '--tf', '0.7']
    d = tempfile.mkdtemp(prefix='isph_profile_')
    opts = args[1:] + ['--no-vtk', '--disable-output']
    run_scene(args[0], opts + ['--max-steps', '2'], d)       # compile first
    t0 = time.perf_counter()
    run_scene(args[0], opts, d)
    wall = time.perf_counter() - t0
    rows = list(csv.DictReader(open(os.path.join(d, 'profile_info.csv'))))
    res = json.load(open(os.path.join(d, 'results.json')))
    steps = res.get('steps') or int(max(float(r['calls']) for r in rows
                                        if r['function'] == 'ppe_solve'))
    top = {r['function']: float(r['time']) for r in rows if r['level'] == '0'}
    groups = {re.sub('^AccelerationEval.', '', r['function']): float(r['time'])
              for r in rows if r['level'] == '1'}
    log = open(os.path.join(d, [f for f in os.listdir(d)
                                if f.endswith('.log')][0])).read()
    run_time = float(re.findall(r'Run took: ([0-9.]+)', log)[-1])
    # with a skin (--nnps-skin > 0) nnps.update also builds every list; with
    # none each list is built by the first group that uses it
    parts = {'neighbour search (nnps.update)': top.get('nnps.update', 0.0)}
    parts.update({'group %s' % k: v for k, v in groups.items()})
    parts['PPE assembly + solve (Python, ppe_solve)'] = top.get('ppe_solve', 0.0)
    if 'viscous_solve' in top:
        parts['implicit viscous solve'] = top['viscous_solve']
    accounted = sum(parts.values())
    parts['rest (integrator stages, callbacks, Python overhead)'] = \
        run_time - accounted
    n = res.get('n_fluid')
    per_step = {k: 1e3 * v / steps for k, v in parts.items()}
    out = dict(command=' '.join(['python benchmarks/profile_step.py'] +
                                (['--label', label[1:]] if label else []) +
                                args),
               steps=steps, run_time=run_time, wall_time_process=wall,
               n_fluid=n, ms_per_step=per_step,
               ppe_fraction=top.get('ppe_solve', 0.0) / run_time,
               ppe=res.get('ppe'))
    write_result('profile_step' + label, out, command=out['command'])
    print('%-55s %10s' % ('part', 'ms/step'))
    for k, v in sorted(per_step.items(), key=lambda kv: -kv[1]):
        print('%-55s %10.3f' % (k, v))
    print('%-55s %10.3f' % ('total', 1e3 * run_time / steps))
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    items = sorted(per_step.items(), key=lambda kv: kv[1])
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.barh([k for k, _ in items], [v for _, v in items])
    ax.set_xlabel('ms per step')
    ax.set_title('%s: %d steps, %.1f ms/step' % (' '.join(args), steps,
                                                 1e3 * run_time / steps),
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, 'docs', 'figures',
                             'profile_step%s.png' % label), dpi=100)


if __name__ == '__main__':
    main(sys.argv[1:])
