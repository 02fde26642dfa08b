"""The 3D L-box against the side-wall arrested state, in dx, and the
paper's L-flow box in 3D beside the 2D L-flow.

    python benchmarks/l_box.py [--jobs 2] [--tf 20]

- `isph-bingham run l_box --tau-y 300 --dx DX --tf TF --no-vtk` (EN
  12350-10: 12 L, a 200 mm wide trough) at dx = 25, 17.7 and 12.5 mm: the
  front's rest position from the gate against `exact.channel_runout` (the
  yield stress on the floor and both walls) and the 2D estimate;
- `isph-bingham run l_box --fill-height 0.5 --channel-length 0.7 --width
  0.2 --dx 0.0125 --tf TF --no-vtk`: the paper's L-flow box and material in
  3D, beside `isph-bingham run l_flow --dx 0.0125 --tf TF --no-vtk` (2D, no
  side walls) at the same dx;
- `isph-bingham run l_box --no-vtk`: the default run.

Writes benchmarks/results/l_box.json and docs/figures/l_box.png.
"""
import argparse
import sys
import tempfile

import numpy as np
from common import run_scene, save_figure, scene_command, write_result

DXS = (0.025, 0.025 / 2 ** 0.5, 0.0125)
TAU = 300.0
PAPER_BOX = ['--fill-height', '0.5', '--channel-length', '0.7', '--width',
             '0.2']


def row(name, args, r, key):
    mon = r['monitor']
    out = dict(command=scene_command(name, args), n_fluid=r['n_fluid'],
               t_final=r['t_final'], stopped=r['stopped'],
               steps=mon['steps'], run_time=mon['run_time'],
               time=list(r['time']) + [r['t_final']],
               front=list(r[key]) + [r[key + '_last']])
    out['final'] = r[key + '_final']
    out['final_band'] = r[key + '_final_band']
    out['last'] = r[key + '_last']
    for k in ('channel_estimate', 'lubrication_estimate', 'channel_error',
              't200', 't400', 'H1', 'H2', 'H2_over_H1', 'escaped',
              'end_wall_reached_time', 'lubrication_l_flow',
              'arrival_order'):
        if k in r:
            out[k] = r[k]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--tf', type=float, default=20.0)
    ap.add_argument('--replot', action='store_true',
                    help='only redraw the figure from the stored JSON')
    a = ap.parse_args()
    if a.replot:
        from common import read_result
        d = read_result('l_box')
        plot(d['cases'], [d['cases']['dx %.1f mm' % (1000 * dx)]
                          for dx in DXS])
        return
    tmp = tempfile.mkdtemp(prefix='isph_lbox_')
    tail = ['--tf', repr(a.tf), '--no-vtk', '--pfreq', '100000']
    jobs = [('l_box', ['--tau-y', repr(TAU), '--dx', repr(dx)] + tail,
             'l_box', 'dx %.1f mm' % (1000 * dx)) for dx in DXS]
    jobs.append(('l_box', PAPER_BOX + ['--dx', '0.0125'] + tail, 'l_box',
                 'paper box, 3D'))
    jobs.append(('l_flow', ['--dx', '0.0125'] + tail, 'l_flow',
                 'paper box, 2D'))
    jobs.append(('l_box', ['--no-vtk', '--pfreq', '100000'], 'l_box',
                 'default'))
    # the slowest first, so the workers finish together
    order = [3, 2, 5, 4, 1, 0]
    from concurrent.futures import ThreadPoolExecutor

    def one(k):
        name, args, key, label = jobs[k]
        r, _ = run_scene(name, args, '%s/c%d' % (tmp, k))
        return label, row(name, args, r, key)
    with ThreadPoolExecutor(a.jobs) as pool:
        done = dict(pool.map(one, order))
    conv = [done['dx %.1f mm' % (1000 * dx)] for dx in DXS]
    finals = [c['final'] for c in conv]
    d1, d2 = finals[0] - finals[1], finals[1] - finals[2]
    p = (float(np.log(abs(d1) / abs(d2)) / np.log(2 ** 0.5))
         if d1 * d2 > 0 else None)
    command = ' '.join(['python benchmarks/l_box.py'] + sys.argv[1:])
    write_result('l_box', dict(cases=done, tau_y=TAU, dx=list(DXS),
                               order=p, tf=a.tf), command=command)
    plot(done, conv)


def plot(done, conv):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
    for c, col, dx in zip(conv, ('tab:orange', 'tab:green', 'tab:blue'),
                          DXS):
        ax[0].plot(c['time'], 1e3 * np.array(c['front']), '-', color=col,
                   label='dx = %.1f mm' % (1000 * dx))
        # the estimate of each run's own (lattice) volume
        ax[0].axhline(1e3 * c['channel_estimate'], color=col, ls='--', lw=1)
    ax[0].plot([], [], 'k--', lw=1, label='arrested, side walls (each dx)')
    ax[0].axhline(1e3 * conv[0]['lubrication_estimate'], color='b', ls=':',
                  label='arrested, 2D (dx = 25 mm)')
    ax[0].set_xlabel('t [s]')
    ax[0].set_ylabel('front from the gate [mm]')
    ax[0].set_title('EN L-box, tau_y = %g Pa' % TAU, fontsize=9)
    ax[0].legend(fontsize=8)
    three, two = done['paper box, 3D'], done['paper box, 2D']
    ax[1].plot(three['time'], 1e3 * np.array(three['front']), 'k-',
               label='3D, 200 mm wide')
    ax[1].plot(two['time'], 1e3 * np.array(two['front']), 'k--',
               label='2D (no side walls)')
    ax[1].axhline(1e3 * three['channel_estimate'], color='r', ls='--',
                  label='arrested, side walls')
    ax[1].axhline(1e3 * three['lubrication_estimate'], color='b', ls=':',
                  label='arrested, 2D')
    ax[1].set_xlabel('t [s]')
    ax[1].set_ylabel('L-flow value [mm]')
    ax[1].set_title('the paper\'s box and material, dx = 12.5 mm', fontsize=9)
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, 'l_box.png')


if __name__ == '__main__':
    main()
