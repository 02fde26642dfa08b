"""The default collapse against its exact arrested state in dx and dt
together, with each free-surface test (docs/theory.md, "Free-surface
test").

    python benchmarks/collapse_dx_dt.py [--jobs 2]

`isph-bingham run bingham_collapse --dx DX --timestep DT --surface-test T
--no-vtk` at DX = 10, 5 and 2.5 mm, DT = 1, 0.5 and 0.25 ms (the ceiling
of the adaptive step) and T = density (the default) and cut, each run to
the stop rule: the rest position against the lubrication arrested state
x_N, the surface's RMS against h(x), and the order in dx fitted through
the three resolutions at each DT.

Writes benchmarks/results/collapse_dx_dt.json and
docs/figures/collapse_dx_dt.png.
"""
import argparse
import itertools
import sys
import tempfile

from common import run_many, save_figure, scene_command, write_result

DX = (0.01, 0.005, 0.0025)
DT = (1e-3, 5e-4, 2.5e-4)
TESTS = ('density', 'cut')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    cases = list(itertools.product(TESTS, DX, DT))
    arg_lists = [['--dx', repr(dx), '--timestep', repr(dt), '--surface-test',
                  t, '--no-vtk', '--pfreq', '1000000'] for t, dx, dt in cases]
    # the largest runs first, so that the pool's two workers end together
    order = sorted(range(len(cases)), key=lambda k: (cases[k][1],
                                                     -cases[k][2]))
    runs = run_many('bingham_collapse', [arg_lists[k] for k in order],
                    tempfile.mkdtemp(prefix='isph_collapse_dx_dt_'), a.jobs)
    rows = [None] * len(cases)
    for k, (r, _) in zip(order, runs):
        t, dx, dt = cases[k]
        final = r['runout_final']
        rows[k] = dict(surface_test=t, dx=dx, dt=dt,
                       command=scene_command('bingham_collapse',
                                             arg_lists[k]),
                       runout=final, runout_exact=r['runout_exact'],
                       runout_error=final / r['runout_exact'] - 1.0,
                       shape_rms=r['shape_rms'], stopped=r['stopped'],
                       t_final=r['t_final'], steps=r['monitor']['steps'],
                       run_time=r['monitor']['run_time'])
    command = ' '.join(['python benchmarks/collapse_dx_dt.py'] + sys.argv[1:])
    write_result('collapse_dx_dt', dict(runs=rows, dx=list(DX), dt=list(DT),
                                        tests=list(TESTS)), command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, t in zip(axes, TESTS):
        for dt, m in zip(DT, 'os^'):
            pts = [(r['dx'], 100 * r['runout_error']) for r in rows
                   if r['surface_test'] == t and r['dt'] == dt]
            ax.semilogx(*zip(*pts), '-' + m, label='dt ceiling %g s' % dt)
        ax.axhline(0.0, color='0.5', lw=0.8)
        ax.set_xlabel('dx [m]')
        ax.set_title('--surface-test %s' % t, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel('runout against lubrication x_N [%]')
    axes[0].legend(fontsize=8)
    fig.suptitle('Collapse (tau_y 50 Pa, eta_p 2 Pa s) in dx and dt',
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'collapse_dx_dt.png')


if __name__ == '__main__':
    main()
