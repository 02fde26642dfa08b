"""The L-flow's time step from the speeds: the CFL limit instead of a fixed
ceiling, against the default run.

    python benchmarks/lflow_cfl.py [--cfl 0.1 0.05 0.03 0.02] [--jobs 2]

The default run (`isph-bingham run l_flow --tf 40`: dt adaptive up to the
2 ms ceiling, PySPH's CFL number 0.3) against runs whose ceiling is the
body-force limit 0.25 sqrt(h / g) (`--timestep 0.008`, which that limit
caps) and whose step therefore follows cfl h / max|u| wherever that is
smaller: large while the material creeps, small while it runs. Each runs
to rest (the stop rule) or to 40 s. Reports the final L-flow value and its
band, the time to 500 mm, the value at 2, 5 and 10 s, the steps and the
time loop, and the smallest and largest dt taken. Writes
benchmarks/results/lflow_cfl.json and docs/figures/lflow_cfl.png.
"""
import argparse
import sys

from common import rest_rows, save_figure, write_result

TIMES = (2.0, 5.0, 10.0)
BASE = ['--tf', '40', '--no-vtk', '--pfreq', '1000000']


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--cfl', type=float, nargs='+',
                    default=[0.1, 0.05, 0.03, 0.02])
    ap.add_argument('--ceiling', type=float, default=0.008,
                    help='--timestep of the CFL runs (the body-force limit '
                    'caps it)')
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    cases = [(dict(label=label), BASE + args) for label, args in
             [('default (2 ms ceiling, cfl 0.3)', [])] +
             [('cfl %g' % c, ['--timestep', repr(a.ceiling), '--cfl',
                              repr(c)]) for c in a.cfl]]
    rows = rest_rows(cases, TIMES, 'isph_lflow_cfl_', a.jobs,
                     lambda r: dict(dt_min=r['monitor']['dt_min'],
                                    dt_max=r['monitor']['dt_max'],
                                    volume_error_max=r['monitor'][
                                        'volume_error_max']))
    base = rows[0]
    for row in rows[1:]:
        if row['returncode'] == 0 and base['returncode'] == 0 and \
                row['l_flow_final'] and base['l_flow_final']:
            row['final_against_default'] = \
                row['l_flow_final'] / base['l_flow_final'] - 1
            row['steps_against_default'] = row['steps'] / base['steps']
    command = ' '.join(['python benchmarks/lflow_cfl.py'] + sys.argv[1:])
    write_result('lflow_cfl', dict(rows=rows, times=list(TIMES),
                                   ceiling=a.ceiling), command=command)
    plot(rows)


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r['returncode'] == 0 and r['l_flow_final']]
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in ok:
        lo, hi = r['band'] or (r['l_flow_final'],) * 2
        ax.errorbar([r['steps']], [1000 * r['l_flow_final']],
                    yerr=[[1000 * (r['l_flow_final'] - lo)],
                          [1000 * (hi - r['l_flow_final'])]], fmt='o',
                    capsize=3, label=r['label'])
    ax.set_xscale('log')
    ax.set_xlabel('steps to rest')
    ax.set_ylabel('final L-flow value [mm]')
    ax.set_title('L-flow: dt from the CFL limit against the 2 ms ceiling',
                 fontsize=9)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'lflow_cfl.png')


if __name__ == '__main__':
    main()
