"""Cost of VTK output: a 100-dump dam break with and without it.

Runs `isph-bingham run water_dam_break` three times each way (alternating, same
machine, same run), with --pfreq chosen for 100 dumps, and also times the
conversion of the finished run by `isph-bingham vtk`. Writes
benchmarks/results/vtk_overhead.json and docs/figures/vtk_overhead.png.

    python benchmarks/vtk_overhead.py
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from common import run_scene, write_result  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(args, d):
    """Wall time of a whole process: a run of a scene, or `vtk` on one."""
    t0 = time.perf_counter()
    if args[0] == 'run':
        run_scene(args[1], args[2:], d)
    else:
        subprocess.run([sys.executable, '-m', 'isph_bingham.cli'] + args +
                       [d], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(repeat=3):
    tmp = tempfile.mkdtemp(prefix='isph_vtk_')
    base = ['run', 'water_dam_break', '--tf', '0.7', '--pfreq', '3']
    run(base + ['--max-steps', '3'], os.path.join(tmp, 'warm'))   # compile
    t_with, t_without, t_convert, dumps = [], [], [], None
    for k in range(repeat):
        d0 = os.path.join(tmp, 'novtk%d' % k)
        t_without.append(run(base + ['--no-vtk'], d0))
        d1 = os.path.join(tmp, 'vtk%d' % k)
        t_with.append(run(base, d1))
        shutil.rmtree(os.path.join(d0, 'vtk'), ignore_errors=True)
        t_convert.append(run(['vtk'], d0))
        dumps = len([f for f in os.listdir(d1) if f.endswith('.npz')])
    med = {k: float(np.median(v)) for k, v in
           (('with_vtk', t_with), ('without_vtk', t_without),
            ('convert', t_convert))}
    res = dict(command='python benchmarks/vtk_overhead.py', dumps=dumps,
               repeat=repeat, wall_time_with_vtk=t_with,
               wall_time_without_vtk=t_without, convert_time=t_convert,
               median=med,
               overhead_during_run=med['with_vtk'] / med['without_vtk'] - 1,
               convert_over_run=med['convert'] / med['without_vtk'])
    write_result('vtk_overhead', res, command=res['command'])
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.bar(['run, no VTK', 'run with VTK', 'convert after'],
           [med['without_vtk'], med['with_vtk'], med['convert']],
           color=['gray', 'tab:blue', 'tab:orange'])
    ax.set_ylabel('wall time [s] (median of %d)' % repeat)
    ax.set_title('dam break, %d dumps: VTK adds %.0f %%' % (
        dumps, 100 * res['overhead_during_run']), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, 'docs', 'figures', 'vtk_overhead.png'),
                dpi=100)
    print(json.dumps(res, indent=2))
    shutil.rmtree(tmp)


if __name__ == '__main__':
    main()
