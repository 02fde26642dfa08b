"""Serial speed before and after a change: the dam break at two commits.

    python benchmarks/serial_regression.py --base COMMIT [--dx 0.0075]
        [--tf 0.3] [--repeat 3] [--name NAME]

Checks out ``--base`` into a temporary git worktree, builds its compiled
modules there, and runs the water dam break (`python -m
isph_bingham.examples.water_dam_break --dx DX --tf TF --no-vtk`) with
that tree and with this one, alternately, ``--repeat`` times each, in one
run on one machine, so that both meet the same load. Records each run's
time loop (PySPH's run time) and steps, the medians and their ratio
(this tree / base), and the front against the converged reference of
both, which must agree: the same answer, in how long.

Writes benchmarks/results/NAME.json (default serial_regression).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from common import ROOT, code_of, commit_tree, write_result

SCENE = 'isph_bingham.examples.water_dam_break'


def run(tree, args, out):
    cmd = [sys.executable, '-m', SCENE] + args + ['-d', out]
    q = subprocess.run(cmd, capture_output=True, text=True,
                       **code_of(tree, OMP_NUM_THREADS='1'))
    if q.returncode != 0:
        raise RuntimeError('%s in %s failed: %s' % (' '.join(cmd), tree,
                                                     q.stderr[-1500:]))
    with open(os.path.join(out, 'results.json')) as f:
        r = json.load(f)
    return dict(run_time=r['monitor']['run_time'], steps=r['steps'],
                front_rms_vs_reference=r['front_rms_vs_reference'])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--base', required=True)
    ap.add_argument('--dx', type=float, default=0.0075)
    ap.add_argument('--tf', type=float, default=0.3)
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--name', default='serial_regression')
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_serial_regression_')
    try:
        with commit_tree(a.base, tmp) as (wt, base):
            rows, args = runs(wt, a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    med = {name: float(np.median([r['run_time'] for r in rs]))
           for name, rs in rows.items()}
    out = dict(base=base, dx=a.dx, tf=a.tf, repeat=a.repeat,
               command='python -m %s %s' % (SCENE, ' '.join(args)),
               runs=rows, median_run_time=med,
               ratio_head_over_base=med['head'] / med['base'],
               front_rms_base=rows['base'][0]['front_rms_vs_reference'],
               front_rms_head=rows['head'][0]['front_rms_vs_reference'])
    print('median time loop: base %.2f s, this tree %.2f s, ratio %.3f'
          % (med['base'], med['head'], out['ratio_head_over_base']))
    write_result(a.name, out)


def runs(wt, a, tmp):
    """The dam break with the base tree ``wt`` and this one in turns:
    ({'base': [...], 'head': [...]}, the runs' arguments)."""
    args = ['--dx', repr(a.dx), '--tf', repr(a.tf), '--no-vtk']
    trees = dict(base=wt, head=ROOT)
    for name, tree in trees.items():      # compile, untimed
        run(tree, ['--dx', repr(a.dx), '--max-steps', '2', '--no-vtk'],
            os.path.join(tmp, 'compile_' + name))
    rows = {name: [] for name in trees}
    for k in range(a.repeat):
        for name, tree in trees.items():
            r = run(tree, args, os.path.join(tmp, '%s%d' % (name, k)))
            print('%s run %d: %.2f s, %d steps' % (name, k, r['run_time'],
                                                   r['steps']))
            rows[name].append(r)
    return rows, args


if __name__ == '__main__':
    main()
