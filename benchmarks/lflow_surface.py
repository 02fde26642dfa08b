"""The L-flow to rest with the free surface blended (`--surface-ramp`) and
with the walls' ghost velocity extrapolated, against the defaults, at
several fixed dt.

    python benchmarks/lflow_surface.py [--dt 2e-3 1e-3 5e-4] [--jobs 2]

`isph-bingham run l_flow --timestep DT --tf 40` for each variant of
``VARIANTS`` at each DT: does the final L-flow value stop moving with dt
once the PPE no longer jumps with the free-surface flags, and where does
it come to rest? Reports for each run the final value and its band,
whether the stop rule fired, the time to 500 mm, the value at 3, 5 and
10 s, the steps and the time loop. Writes
benchmarks/results/lflow_surface.json and docs/figures/lflow_surface.png.
"""
import argparse
import sys

from common import rest_rows, save_figure, write_result

TIMES = (3.0, 5.0, 10.0)
#: name: the options that make it (the ramp's width is 1 - beta_s)
VARIANTS = (('default', []),
            ('surface ramp 0.03', ['--surface-ramp', '0.03']),
            ('wall velocity extrapolated', ['--wall-velocity',
                                            'extrapolate']),
            ('both', ['--surface-ramp', '0.03', '--wall-velocity',
                      'extrapolate']))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dt', type=float, nargs='+',
                    default=[2e-3, 1e-3, 5e-4])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    # the costliest first, so that two jobs end together
    cases = [(dict(dt=dt, variant=name),
              ['--timestep', repr(dt), '--tf', '40', '--no-vtk', '--pfreq',
               '1000000'] + extra)
             for dt in sorted(a.dt) for name, extra in VARIANTS]
    rows = rest_rows(cases, TIMES, 'isph_lflow_surface_', a.jobs,
                     lambda r: dict(l_flow_last=r['l_flow_last'],
                                    stop_time=r['stop_time'],
                                    arrival_order=r['arrival_order']))
    command = ' '.join(['python benchmarks/lflow_surface.py'] + sys.argv[1:])
    res = dict(rows=rows, times=list(TIMES),
               variants={k: ' '.join(v) for k, v in VARIANTS})
    write_result('lflow_surface', res, command=command)
    chart(res)


def chart(res):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for (name, _), m in zip(VARIANTS, 'osd^'):
        rows = [r for r in res['rows'] if r['variant'] == name and
                not r['returncode']]
        dt = [r['dt'] for r in rows]
        ax[0].semilogx(dt, [1e3 * r['l_flow_final'] for r in rows],
                       '-' + m, label=name)
        ax[1].semilogx(dt, [1e3 * r['l_flow_at']['3.0'] for r in rows],
                       '-' + m, label=name)
    ax[0].set_ylabel('L-flow value at rest (or at 40 s) [mm]')
    ax[1].set_ylabel('L-flow value at 3 s [mm]')
    for x in ax:
        x.set_xlabel('dt [s]')
        x.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle('L-flow (paper material): free surface and wall velocity '
                 'against dt', fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'lflow_surface.png')


if __name__ == '__main__':
    main()
