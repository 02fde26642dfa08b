"""Where the L-flow's late creep lives: strain rate and speed by depth
below the free surface, once the front has slowed, with the sharp
free-surface flag (the default) and with the blended one.

    python benchmarks/lflow_surface_layers.py [--t0 12] [--steps 20]
    python benchmarks/lflow_surface_layers.py --plot-only

Each variant (the default; `--surface-ramp 0.03`, docs/theory.md
"Free-surface test") runs the L-flow at the paper's material to t0
(`isph-bingham run l_flow --tf T0 --no-vtk`), then on from that state
(`--restart-file`) for ``steps`` steps with a dump at every step. Over
those steps it measures, for the fluid particles of the channel
(past the gate: x beyond the hopper's width) in classes of depth (the distance to the
nearest particle the free-surface test flags, in dx; class 0 is the
flagged layer itself):

- the median strain rate sqrt(Pi) of the scheme (what eta_eff is taken
  from) and the median speed |u| at the last step;
- the median net speed: the distance moved over the window divided by
  its length (what survives of |u| once the back-and-forth from step to
  step cancels);

and for all fluid particles the fluid particles whose flag each step
changed (median over the steps) and the correlation, over the particles,
of the change of velocity over one step with that over the step before
(median over the steps; near -1 an oscillation from step to step, near 1
a smooth evolution). Writes benchmarks/results/lflow_surface_layers.json
and docs/figures/lflow_surface_layers.png.
"""
import argparse
import glob
import os
import tempfile

import numpy as np
from common import correlation, run_scene, save_figure, scene, write_result

VARIANTS = (('default', []), ('surface ramp 0.03', ['--surface-ramp', '0.03']))
#: depth classes [dx]: the flagged layer, then one dx at a time, then the rest
DEPTHS = ((0.0, 0.5), (0.5, 1.5), (1.5, 2.5), (2.5, 4.0), (4.0, None))


def dumps(folder):
    from pysph.solver.utils import load
    return [load(f) for f in sorted(glob.glob(os.path.join(
        folder, 'l_flow_*.npz')))]


def measure(states, dx, gate):
    """The row of one variant from its consecutive dumps ``states``."""
    from scipy.spatial import cKDTree
    fl = [s['arrays']['fluid'] for s in states]
    t = [float(s['solver_data']['t']) for s in states]
    last, first = fl[-1], fl[0]
    window = t[-1] - t[0]
    P = np.column_stack([last.x, last.y])
    surf = last.surf > 0.5
    depth = cKDTree(P[surf]).query(P)[0] / dx
    rate = np.sqrt(np.maximum(last.Pi, 0.0))
    speed = np.hypot(last.u, last.v)
    net = np.hypot(last.x - first.x, last.y - first.y) / window
    channel = last.x > gate
    classes = []
    for lo, hi in DEPTHS:
        m = channel & (depth >= lo) & (depth < (np.inf if hi is None
                                                 else hi))
        classes.append(dict(
            depth=[lo, hi], particles=int(m.sum()),
            strain_rate=float(np.median(rate[m])) if m.any() else None,
            speed=float(np.median(speed[m])) if m.any() else None,
            net_speed=float(np.median(net[m])) if m.any() else None))
    toggles = [int((b.surf != a.surf).sum()) for a, b in zip(fl[:-1], fl[1:])]
    corr = [correlation(np.r_[b.u - a.u, b.v - a.v],
                        np.r_[c.u - b.u, c.v - b.v])
            for a, b, c in zip(fl[:-2], fl[1:-1], fl[2:])]
    return dict(t0=t[0], t1=t[-1], steps=len(states) - 1, classes=classes,
                flag_changes_per_step=float(np.median(toggles)),
                increment_correlation=float(np.median(corr)) if corr
                else None, yielded=float(np.mean(last.yielded)),
                fluid=int(len(last.x)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--t0', type=float, default=12.0)
    ap.add_argument('--steps', type=int, default=20)
    ap.add_argument('--plot-only', action='store_true',
                    help='redraw the figure from the JSON')
    a = ap.parse_args()
    if a.plot_only:
        from common import read_result
        plot(read_result('lflow_surface_layers')['rows'])
        return
    app = scene('l_flow')
    dx, ceiling = app.dx, app.solver_defaults['dt']
    tmp = tempfile.mkdtemp(prefix='isph_layers_')
    rows = []
    for name, extra in VARIANTS:
        first = os.path.join(tmp, name.replace(' ', '_') + '_to_t0')
        args = ['--tf', repr(a.t0), '--no-vtk', '--pfreq', '100000'] + extra
        r, _ = run_scene('l_flow', args, first)
        if r['t_final'] < a.t0:
            raise SystemExit('%s ended at %.3g s, before t0 = %.3g s'
                             % (name, r['t_final'], a.t0))
        start = sorted(glob.glob(os.path.join(first, 'l_flow_*.npz')))[-1]
        on = os.path.join(tmp, name.replace(' ', '_') + '_steps')
        more = ['--tf', repr(a.t0 + (a.steps + 0.5) * ceiling), '--no-vtk',
                '--pfreq', '1', '--restart-file', start] + extra
        run_scene('l_flow', more, on)
        states = dumps(on)[:a.steps + 1]
        row = dict(variant=name, command='isph-bingham run l_flow ' +
                   ' '.join(args), then='isph-bingham run l_flow ' +
                   ' '.join(more[:-(len(extra) + 2)] +
                            ['--restart-file', 'THAT_STATE'] + extra),
                   l_flow_at_t0=r['l_flow_last'], **measure(states, dx, app.wh))
        rows.append(row)
    write_result('lflow_surface_layers', dict(
        rows=rows, dx=dx, t0=a.t0, gate=app.wh,
        depths=[list(d) for d in DEPTHS]))
    plot(rows)


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for k, r in enumerate(rows):
        x = [c['depth'][0] if c['depth'][1] is None else
             0.5 * (c['depth'][0] + c['depth'][1]) for c in r['classes']]
        colour = 'C%d' % k
        ax[0].semilogy(x, [c['strain_rate'] for c in r['classes']], 'o-',
                       color=colour, label=r['variant'])
        ax[1].semilogy(x, [1000 * c['speed'] for c in r['classes']], 'o-',
                       color=colour, label=r['variant'] + ', |u|')
        ax[1].semilogy(x, [1000 * c['net_speed'] for c in r['classes']],
                       's--', color=colour, label=r['variant'] + ', net')
    ax[0].set_xlabel('depth below the flagged layer [dx]')
    ax[0].set_ylabel('median sqrt(Pi) [1/s]')
    ax[1].set_xlabel('depth below the flagged layer [dx]')
    ax[1].set_ylabel('median speed [mm/s]')
    for x in ax:
        x.grid(alpha=0.3, which='both')
        x.legend(fontsize=7)
    fig.suptitle('L-flow at t = %.3g s, channel particles' % rows[0]['t0'],
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'lflow_surface_layers.png')


if __name__ == '__main__':
    main()
