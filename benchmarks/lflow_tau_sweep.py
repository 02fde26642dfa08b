"""The L-flow at the paper's eta_p and rho over a sweep of the yield
stress, with the defaults, against the 2D arrested estimate for the same
area.

    python benchmarks/lflow_tau_sweep.py [--tau-y 50 100 150 200 300 400]

Each is `isph-bingham run l_flow --tau-y T --no-vtk` (10 s). Writes
benchmarks/results/lflow_tau_sweep.json and docs/figures/lflow_tau_sweep.png
(the L-flow value in time for each tau_y, with its arrested estimate).
"""
import argparse
import sys
import tempfile

import numpy as np
from common import run_many, save_figure, write_result


def summarise(tau, args, r):
    """The row of one tau_y, with its L-flow series."""
    return dict(tau_y=tau, command='isph-bingham run l_flow ' +
                ' '.join(args), t_final=r['t_final'],
                l_flow_last=r['l_flow_last'], l_flow_final=r['l_flow_final'],
                l_flow_final_band=r['l_flow_final_band'],
                arrest_law=r['arrest_law'], stopped=r['stopped'],
                end_wall_reached_time=r['end_wall_reached_time'],
                lubrication_l_flow=r['lubrication_l_flow'],
                front_speed_final=r['front_speed_final'],
                escaped=r['escaped'], arrival_order=r['arrival_order'],
                time=list(r['time']) + [r['t_final']],
                l_flow=list(r['l_flow']) + [r['l_flow_last']],
                steps=r['monitor']['steps'],
                run_time=r['monitor']['run_time'])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--tau-y', type=float, nargs='+',
                    default=[50.0, 100.0, 150.0, 200.0, 300.0, 400.0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_lflow_tau_')

    argv = [['--tau-y', repr(tau), '--no-vtk', '--pfreq', '100000']
            for tau in a.tau_y]
    rows = [summarise(tau, args, r) for tau, args, (r, _) in zip(
        a.tau_y, argv, run_many('l_flow', argv, tmp, a.jobs))]
    command = ' '.join(['python benchmarks/lflow_tau_sweep.py'] + sys.argv[1:])
    write_result('lflow_tau_sweep', dict(rows=rows, channel_length=0.7),
                 command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(rows)))
    for r, c in zip(rows, colors):
        ax.plot(r['time'], 1000 * np.array(r['l_flow']), '-', color=c,
                label='tau_y = %g Pa' % r['tau_y'])
        ax.axhline(1000 * r['lubrication_l_flow'], color=c, ls=':', lw=1)
    ax.axhline(700, color='k', lw=1)
    ax.set_xlabel('t [s]')
    ax.set_ylabel('L-flow value [mm]')
    ax.set_ylim(0, 760)
    ax.set_title('L-flow, eta_p 50 Pa s, rho 2300: dotted, the 2D arrested '
                 'estimate; black, the end wall', fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, 'lflow_tau_sweep.png')


if __name__ == '__main__':
    main()
