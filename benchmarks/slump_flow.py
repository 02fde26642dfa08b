"""The 3D slump flow against the Roussel-Coussot spread: a yield-stress
sweep at one resolution and a convergence study in dx at two yield
stresses.

    python benchmarks/slump_flow.py [--jobs 2] [--tf 10]

Each run is `isph-bingham run slump_flow --tau-y T --dx DX --tf TF
--no-vtk` (the defaults otherwise: eta_p 50 Pa s, rho 2300, the cone of JIS
A 1101 on a 900 mm plate). dx = 25, 17.7 and 12.5 mm (a ratio of sqrt(2)),
so the order of convergence of the spread follows from three values:
p = ln(|D1 - D2| / |D2 - D3|) / ln(sqrt(2)). The sweep is at dx = 17.7 mm.
Writes benchmarks/results/slump_flow.json and docs/figures/slump_flow.png
(the spread against tau_y with the formula; the spread against dx).
"""
import argparse
import sys
import tempfile

import numpy as np
from common import run_many, save_figure, scene_command, write_result

DXS = (0.025, 0.025 / 2 ** 0.5, 0.0125)
SWEEP_DX = DXS[1]
SWEEP = (20.0, 40.0, 60.0, 100.0, 150.0, 200.0, 300.0, 500.0)
CONVERGENCE = (60.0, 150.0)


def summarise(tau, dx, args, r):
    mon = r['monitor']
    n_all = sum(r['particles'].values()) if 'particles' in r else None
    D = r['spread_final'] if r['spread_final'] is not None \
        else r['spread_last']
    return dict(
        tau_y=tau, dx=dx, command=scene_command('slump_flow', args),
        n_fluid=r['n_fluid'], volume=r['volume'], spread=D,
        spread_last=r['spread_last'], spread_final=r['spread_final'],
        spread_final_band=r['spread_final_band'],
        spread_exact=r['spread_exact'], spread_error=D / r['spread_exact'] - 1,
        thickness_final=r['thickness_final'],
        thickness_exact=r['thickness_exact'],
        # the thin-pancake parameter h(0) / R of the formula's own state
        aspect_exact=r['thickness_exact'] / (0.5 * r['spread_exact']),
        t500=r['t500'], stopped=r['stopped'], stop_rule=r['stop_rule'],
        t_final=r['t_final'], escaped=r['escaped'],
        steps=mon['steps'], run_time=mon['run_time'], particles=n_all,
        time=list(r['time']) + [r['t_final']],
        spread_series=list(r['spread']) + [r['spread_last']])


def order(values):
    """Observed order from three values at a constant refinement ratio
    sqrt(2) (None where the differences change sign or vanish)."""
    d1, d2 = values[0] - values[1], values[1] - values[2]
    if d1 * d2 <= 0:
        return None
    return float(np.log(abs(d1) / abs(d2)) / np.log(np.sqrt(2.0)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--tf', type=float, default=10.0)
    ap.add_argument('--replot', action='store_true',
                    help='only redraw the figure from the stored JSON')
    a = ap.parse_args()
    if a.replot:
        from common import read_result
        d = read_result('slump_flow')
        plot(sorted([r for r in d['rows'] if r['dx'] == d['sweep_dx']],
                    key=lambda r: r['tau_y']), d['convergence'])
        return
    tmp = tempfile.mkdtemp(prefix='isph_slump_')
    cases = [(tau, SWEEP_DX) for tau in SWEEP]
    cases += [(tau, dx) for tau in CONVERGENCE for dx in DXS
              if (tau, dx) not in cases]
    # the slowest (finest) first, so the two workers finish together
    cases.sort(key=lambda c: c[1])
    argv = [['--tau-y', repr(tau), '--dx', repr(dx), '--tf', repr(a.tf),
             '--no-vtk', '--pfreq', '100000'] for tau, dx in cases]
    rows = []
    for (tau, dx), args, (r, _) in zip(cases, argv,
                                       run_many('slump_flow', argv, tmp,
                                                a.jobs)):
        rows.append(summarise(tau, dx, args, r))
    sweep = sorted([r for r in rows if r['dx'] == SWEEP_DX],
                   key=lambda r: r['tau_y'])
    conv = []
    for tau in CONVERGENCE:
        rr = sorted([r for r in rows if r['tau_y'] == tau],
                    key=lambda r: -r['dx'])
        D = [r['spread'] for r in rr]
        conv.append(dict(tau_y=tau, dx=[r['dx'] for r in rr], spread=D,
                         spread_exact=[r['spread_exact'] for r in rr],
                         spread_error=[r['spread_error'] for r in rr],
                         order=order(D),
                         finest_two_change=abs(D[2] / D[1] - 1)))
    command = ' '.join(['python benchmarks/slump_flow.py'] + sys.argv[1:])
    write_result('slump_flow', dict(rows=rows, sweep_dx=SWEEP_DX,
                                    convergence=conv, tf=a.tf),
                 command=command)
    plot(sweep, conv)


def plot(sweep, conv):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    tau = np.array([r['tau_y'] for r in sweep])
    ax[0].plot(tau, [1e3 * r['spread'] for r in sweep], 'ko-',
               label='ISPH, dx = %.1f mm' % (1e3 * SWEEP_DX))
    ax[0].plot(tau, [1e3 * r['spread_exact'] for r in sweep], 'r--',
               label='Roussel-Coussot (same volume)')
    moving = [r for r in sweep if not r['stopped']]
    if moving:
        ax[0].plot([r['tau_y'] for r in moving],
                   [1e3 * r['spread'] for r in moving], 'o', mfc='none',
                   mec='orange', ms=11, label='still moving at the end')
    ax[0].set_xscale('log')
    ax[0].set_xticks(tau)
    ax[0].set_xticks([], minor=True)
    ax[0].set_xticklabels(['%g' % t for t in tau])
    ax[0].set_xlabel('tau_y [Pa]')
    ax[0].set_ylabel('final spread [mm]')
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    ax[1].plot([r['aspect_exact'] for r in sweep],
               [100 * r['spread_error'] for r in sweep], 'ko-')
    for r in sweep:
        ax[1].annotate('%g Pa' % r['tau_y'], (r['aspect_exact'],
                                              100 * r['spread_error']),
                       fontsize=7, xytext=(3, 3), textcoords='offset points')
    ax[1].axhspan(-5, 5, color='g', alpha=0.1, label='5 % target')
    ax[1].set_xlabel('h(0) / R of the formula (thin pancake: << 1)')
    ax[1].set_ylabel('spread error [%]')
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    for c, m in zip(conv, 'os'):
        ax[2].plot(1e3 * np.array(c['dx']), 1e3 * np.array(c['spread']),
                   'k-' + m, label='tau_y = %g Pa' % c['tau_y'])
        ax[2].plot(1e3 * np.array(c['dx']),
                   1e3 * np.array(c['spread_exact']), 'r:' + m)
    ax[2].set_xlabel('dx [mm]')
    ax[2].set_ylabel('spread [mm] (dotted: the formula)')
    ax[2].legend(fontsize=8)
    ax[2].grid(alpha=0.3)
    fig.suptitle('Slump flow, eta_p 50 Pa s, rho 2300 kg/m^3', fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'slump_flow.png')


if __name__ == '__main__':
    main()
