"""The L-flow with outer correctors: does repeating the viscous solve and the
projection within a step give the answer of a smaller step?

    python benchmarks/lflow_outer.py [--jobs 2]

Each case is the default L-flow for 5 s (`isph-bingham run l_flow --tf
5.05 --no-until-stop --no-vtk`) at a dt ceiling and a number K of outer
passes (`--outer-correctors K`): K = 1, 2, 3 and 6 at the default 2 ms,
K = 3 at 1 ms, and K = 1 at 1, 0.5 and 0.25 ms for comparison. For each:
the L-flow value at 1, 2, 3, 4 and 5 s, steps and the time loop, or how
the run failed. Writes benchmarks/results/lflow_outer.json.
"""
import argparse
import sys
import tempfile

from common import failure, l_flow_at, run_many, write_result

CASES = ((2e-3, 1), (2e-3, 2), (2e-3, 3), (2e-3, 6), (1e-3, 3), (1e-3, 1),
         (5e-4, 1), (2.5e-4, 1))
TIMES = (1.0, 2.0, 3.0, 4.0, 5.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = [(dt, k, ['--tf', '5.05', '--no-until-stop', '--no-vtk',
                     '--pfreq', '100000', '--timestep', repr(dt),
                     '--outer-correctors', str(k)]) for dt, k in CASES]
    tmp = tempfile.mkdtemp(prefix='isph_lflow_outer_')
    runs = run_many('l_flow', [c[2] for c in todo], tmp, a.jobs, check=False)
    rows = []
    for (dt, k, args), (r, p) in zip(todo, runs):
        row = dict(ceiling=dt, outer=k, returncode=p.returncode,
                   command='isph-bingham run l_flow ' + ' '.join(args))
        if p.returncode == 0 and r:
            row.update(l_flow_at=l_flow_at(r, TIMES),
                       steps=r['monitor']['steps'],
                       run_time=r['monitor']['run_time'],
                       escaped=r['escaped'])
        else:
            row['error'] = failure(p)
        rows.append(row)
    command = ' '.join(['python benchmarks/lflow_outer.py'] + sys.argv[1:])
    write_result('lflow_outer', dict(rows=rows, times=list(TIMES)),
                 command=command)


if __name__ == '__main__':
    main()
