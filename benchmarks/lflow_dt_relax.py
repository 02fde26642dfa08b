"""The L-flow's dependence on dt, with the density relaxation held per step
or per unit of time.

    python benchmarks/lflow_dt_relax.py [--jobs 2]

The L-flow's default weight of the density part of the PPE source,
gamma = 0.015, is below dt / t_c at every dt it runs, so the density error
is corrected over dt / gamma: a time that shrinks with the step. This runs
the default L-flow for 10 s at dt ceilings of 0.25, 0.5, 1, 2 and 5 ms with
that weight (`per step`), and with the weight set by a fixed relaxation
time instead (`--ppe-relax 1 --ppe-relax-time T`, gamma_eff = dt / T): T =
6.6 ms (the scheme's default t_c) and T = 0.133 s (what gamma = 0.015
gives at the default 2 ms ceiling). For each: the L-flow value at 2, 5
and 10 s and the time to 500 mm. Writes
benchmarks/results/lflow_dt_relax.json and docs/figures/lflow_dt_relax.png.
"""
import argparse
import sys
import tempfile

from common import l_flow_at, run_many, save_figure, write_result

CEILINGS = (2.5e-4, 5e-4, 1e-3, 2e-3, 5e-3)
RELAX = (('per step, gamma = 0.015', []),
         ('t_c = 6.6 ms', ['--ppe-relax', '1', '--ppe-relax-time', '0.0066']),
         ('t_c = 0.133 s', ['--ppe-relax', '1', '--ppe-relax-time',
                            '0.1333']))
TIMES = (2.0, 5.0, 10.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = [(label, c, ['--tf', '10.05', '--no-vtk', '--pfreq', '100000',
                        '--timestep', repr(c)] + extra)
            for label, extra in RELAX for c in CEILINGS]
    # the smallest steps (the longest runs) first
    order = sorted(range(len(todo)), key=lambda k: todo[k][1])
    tmp = tempfile.mkdtemp(prefix='isph_lflow_dt_')
    runs = run_many('l_flow', [todo[k][2] for k in order], tmp, a.jobs)
    done = {}
    for k, (r, _) in zip(order, runs):
        label, c, args = todo[k]
        done[k] = dict(relaxation=label, ceiling=c, dt_max=r['ppe']['dt_max'],
                       command='isph-bingham run l_flow ' + ' '.join(args),
                       l_flow_at=l_flow_at(r, TIMES),
                       time_to_500=r['time_to_500'], steps=r['monitor']
                       ['steps'], run_time=r['monitor']['run_time'],
                       escaped=r['escaped'])
    rows = [done[k] for k in range(len(todo))]
    command = ' '.join(['python benchmarks/lflow_dt_relax.py'] + sys.argv[1:])
    write_result('lflow_dt_relax', dict(rows=rows, times=list(TIMES)),
                 command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, _ in RELAX:
        rs = [r for r in rows if r['relaxation'] == label]
        ax.semilogx([1000 * r['dt_max'] for r in rs],
                    [1000 * r['l_flow_at']['10.0'] for r in rs], 'o-',
                    label=label)
    ax.set_xlabel('dt ceiling [ms]')
    ax.set_ylabel('L-flow value at 10 s [mm]')
    ax.set_title('L-flow at 10 s against dt, by density relaxation',
                 fontsize=10)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'lflow_dt_relax.png')


if __name__ == '__main__':
    main()
