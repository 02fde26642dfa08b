"""The L-flow to rest with each step solved to convergence in the pressure,
against the default step, at the same fixed dt.

    python benchmarks/lflow_converged_step.py [--dt 1e-3 5e-4] [--jobs 2]

`isph-bingham run l_flow --timestep DT --tf 40` with the options of
``small_dt.COUPLED`` (the outer passes Anderson-mixed until a pass finds
the pressure acceleration it was loaded with; eta_eff lagged) and
without them, at each DT: does the final L-flow value, not only the value
at 3 s (`small_dt.py --coupled`), stop moving with dt once the step is
converged? Reports the final value and its band, whether the stop rule
fired, the time to 500 mm, the value at 2, 5 and 10 s, the steps, the
viscous solves per step and the time loop. Writes
benchmarks/results/lflow_converged_step.json.
"""
import argparse
import sys

from common import rest_rows, write_result
from small_dt import COUPLED

TIMES = (2.0, 5.0, 10.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dt', type=float, nargs='+', default=[1e-3, 5e-4])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    # the costliest first, so that two jobs end together
    cases = [(dict(dt=dt, step=step),
              ['--timestep', repr(dt), '--tf', '40', '--no-vtk', '--pfreq',
               '1000000'] + extra)
             for step, extra in (('converged', COUPLED), ('default', []))
             for dt in sorted(a.dt)]
    rows = rest_rows(cases, TIMES, 'isph_converged_step_', a.jobs,
                     lambda r: dict(solves_per_step=r['viscous']['solves'] /
                                    r['monitor']['steps']))
    command = ' '.join(['python benchmarks/lflow_converged_step.py'] +
                       sys.argv[1:])
    write_result('lflow_converged_step', dict(
        rows=rows, times=list(TIMES), coupled_options=' '.join(COUPLED)),
        command=command)


if __name__ == '__main__':
    main()
