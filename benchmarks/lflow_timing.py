"""Wall time of the L-flow with the paper's settings (--paper): to the
stop, serial; and serial against --openmp on the same segment.

    python benchmarks/lflow_timing.py [--serial-run DIR] [--segment 1.0]
        [--full-openmp]

--serial-run DIR takes the serial run to the stop from DIR/results.json (a
default `isph-bingham run l_flow --paper -d DIR`) instead of running it again.
The segment runs are
`isph-bingham run l_flow --paper --tf SEGMENT --no-until-stop --no-vtk`, serial
and with --openmp (all cores); --full-openmp also runs the whole case with
--openmp. Writes benchmarks/results/lflow_timing.json.
"""
import argparse
import json
import os
import sys
import tempfile

from common import run_scene, write_result


def run(args, out, env=None):
    return run_scene('l_flow', ['--paper'] + args, out, env=env)[0]


def row(label, r, command):
    m = r['monitor']
    return dict(label=label, command=command, steps=m['steps'],
                t_end=m['t_end'], run_time=m['run_time'],
                l_flow_final=r.get('l_flow_final'))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--serial-run', default=None)
    ap.add_argument('--segment', type=float, default=1.0)
    ap.add_argument('--full-openmp', action='store_true')
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_lflow_time_')
    rows = []
    if a.serial_run:
        r = json.load(open(os.path.join(a.serial_run, 'results.json')))
    else:
        r = run(['--no-vtk'], os.path.join(tmp, 'serial'))
    rows.append(row('to the stop, serial' + (
        ' (the main job, writing VTK)' if a.serial_run else ', --no-vtk'), r,
        'isph-bingham run l_flow --paper' + ('' if a.serial_run else
                                             ' --no-vtk')))
    seg = ['--tf', str(a.segment), '--no-until-stop', '--no-vtk']
    s = run(seg, os.path.join(tmp, 'seg_serial'))
    rows.append(row('%g s segment, serial' % a.segment, s,
                    'isph-bingham run l_flow --paper ' + ' '.join(seg)))
    env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count()))
    o = run(seg + ['--openmp'], os.path.join(tmp, 'seg_omp'), env)
    rows.append(row('%g s segment, --openmp' % a.segment, o,
                    'isph-bingham run l_flow --paper %s --openmp'
                    % ' '.join(seg)))
    res = dict(command=' '.join(['python benchmarks/lflow_timing.py'] +
                                sys.argv[1:]), rows=rows,
               threads=os.cpu_count(),
               openmp_speedup=s['monitor']['run_time'] / o['monitor']['run_time'])
    if a.full_openmp:
        f = run(['--no-vtk', '--openmp'], os.path.join(tmp, 'omp'), env)
        rows.append(row('to the stop, --openmp', f,
                        'isph-bingham run l_flow --paper --openmp'))
    write_result('lflow_timing', res, command=res['command'])
    print(json.dumps(res, indent=2))


if __name__ == '__main__':
    main()
