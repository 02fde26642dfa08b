"""The 3D column collapse in a channel with side walls against the
side-wall arrested state (docs/theory.md S12), over the width and in dx.

    python benchmarks/channel_collapse.py [--jobs 2]

Each run is `isph-bingham run channel_collapse --width W --dx DX --no-vtk`
(the collapse's column 0.1 x 0.1 m against a symmetry plane, tau_y 50 Pa,
eta_p 2 Pa s, rho 2300). Widths 0.05, 0.1 and 0.2 m at dx = 10 mm; dx =
20 and 10 mm at W = 0.1 m (dx divides the column and the width, so the
lattice holds exactly the column's volume). Writes
benchmarks/results/channel_collapse.json and docs/figures/channel_collapse.png.
"""
import argparse
import sys
import tempfile

import numpy as np
from common import run_many, save_figure, scene_command, write_result

CASES = ((0.05, 0.01), (0.1, 0.01), (0.2, 0.01), (0.1, 0.02))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_chc_')
    argv = [['--width', repr(w), '--dx', repr(dx), '--no-vtk', '--pfreq',
             '100000'] for w, dx in CASES]
    rows = []
    for (w, dx), args, (r, _) in zip(CASES, argv, run_many(
            'channel_collapse', argv, tmp, a.jobs)):
        rows.append(dict(width=w, dx=dx,
                         command=scene_command('channel_collapse', args),
                         runout=r['runout'], runout_final=r['runout_final'],
                         runout_band=r['runout_band'],
                         runout_exact=r['runout_exact'],
                         runout_error=r['runout_error'],
                         runout_2d=r['runout_2d'], stopped=r['stopped'],
                         t_final=r['t_final'],
                         steps=r['monitor']['steps'],
                         run_time=r['monitor']['run_time'],
                         time=list(r['time']), front=list(r['front'])))
    command = ' '.join(['python benchmarks/channel_collapse.py'] +
                       sys.argv[1:])
    write_result('channel_collapse', dict(rows=rows), command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    at = [r for r in rows if r['dx'] == 0.01]
    W = np.array([r['width'] for r in at])
    ax.plot(W, [r['runout'] for r in at], 'ko-', label='ISPH, dx = 10 mm')
    ax.plot(W, [r['runout_exact'] for r in at], 'r--',
            label='arrested, side walls (S12)')
    ax.axhline(at[0]['runout_2d'], color='b', ls=':',
               label='arrested, 2D (no side walls)')
    for r in rows:
        if r['dx'] != 0.01:
            ax.plot(r['width'], r['runout'], 's', mfc='none', mec='k',
                    label='ISPH, dx = %g mm' % (1000 * r['dx']))
    ax.set_xlabel('channel width W [m]')
    ax.set_ylabel('runout from the symmetry plane [m]')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, 'channel_collapse.png')


if __name__ == '__main__':
    main()
