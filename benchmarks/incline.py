"""A Bingham layer on an incline against its exact solution: the steady
plug flow above yield, and arrest below it, in dx.

    python benchmarks/incline.py [--jobs 2]

`isph-bingham run bingham_incline` (the paper's material, h = 50 mm,
periodic along the slope, no-slip floor, free surface) on slopes set by
the depth of the rigid plug, delta / h = tau_y / (rho0 g sin(angle) h):

- above yield, delta / h = 0.5 and 0.25, from rest, 2 s (the viscous time
  rho0 h^2 / eta_p is 0.115 s): the largest speed (the plug's) against the
  exact plug speed, and the RMS of u - u_exact over the particles relative
  to it, with the walls' mirror ghost velocity (the default) and with
  `--wall-velocity extrapolate`;
- below yield, delta / h = 2 and 1.25, set moving at 50 mm/s: the exact
  state is rest, reached in a finite time; the largest speed at 2 s
  against the regularisation's own creep bound gamma_c h (docs/theory.md,
  S15), and the largest speed at the first dump (the lagged viscosity of
  a layer that starts rigid stops it within the first steps, faster than
  the exact Bingham layer, which must yield at the floor to slow);

each at h / dx = 6, 12 and 24, with the order of the errors fitted
through the three; the flowing layer at h / dx = 12 (delta / h = 0.5)
continued from its last dump on the first slope below yield for 4 s more
(a layer that has flowed, its lattice sheared, must stop too); at
h / dx = 12 the first of each against the dt
ceiling (0.5 to 10 ms; the adaptive step keeps below the CFL limit), with
the largest ceiling whose plug speed stays within 1 % of the smallest's
(and every smaller one too); and the scene at its own defaults (its cost,
for the README). Writes benchmarks/results/incline.json and
docs/figures/incline.png.
"""
import argparse
import tempfile

import numpy as np
from common import run_many, save_figure, scene, write_result

H = 0.05
RESOLUTIONS = (6, 12, 24)
FLOWING = (0.5, 0.25)
ARRESTED = (2.0, 1.25)
U0 = 0.05
TF = 2.0
#: how long the flowing layer runs on once put below yield [s]
SHEARED_TF = 4.0
WALLS = ('mirror', 'extrapolate')
#: dt ceilings [s] of the sweep at h / dx = 12 (the scene's default dx)
CEILINGS = (5e-4, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 1e-2)
DT_RESOLUTION = 12


def angle(delta_over_h, tau_y, rho0, g):
    """The slope [degrees] whose rigid plug is delta_over_h deep."""
    return float(np.degrees(np.arcsin(tau_y / (rho0 * g * delta_over_h * H))))


def cases():
    app = scene('bingham_incline')
    s = app.scheme
    out = []
    for k in RESOLUTIONS:
        base = ['--depth-h', repr(H), '--dx', repr(H / k), '--tf', repr(TF),
                '--no-vtk', '--pfreq', '25']
        for d in FLOWING:
            for wall in WALLS:
                extra = [] if wall == 'mirror' else ['--wall-velocity',
                                                     'extrapolate']
                out.append((dict(kind='flowing', delta_over_h=d, wall=wall,
                                 h_over_dx=k),
                            base + ['--angle', repr(angle(
                                d, s.tau_y, s.rho0, app.g))] + extra))
        for d in ARRESTED:
            out.append((dict(kind='arrest', delta_over_h=d, wall='mirror',
                             h_over_dx=k),
                        base + ['--angle', repr(angle(d, s.tau_y, s.rho0,
                                                      app.g)),
                                '--u0', repr(U0)]))
    base = ['--depth-h', repr(H), '--dx', repr(H / DT_RESOLUTION), '--tf',
            repr(TF), '--no-vtk', '--pfreq', '25']
    for c in CEILINGS:
        for kind, d, extra in (('flowing', FLOWING[0], []),
                               ('arrest', ARRESTED[0], ['--u0', repr(U0)])):
            out.append((dict(kind=kind, delta_over_h=d, wall='mirror',
                             h_over_dx=DT_RESOLUTION, ceiling=c, sweep='dt'),
                        base + ['--angle', repr(angle(d, s.tau_y, s.rho0,
                                                      app.g)),
                                '--timestep', repr(c)] + extra))
    return out


def summarise(meta, args, r, p):
    row = dict(meta, command='isph-bingham run bingham_incline ' +
               ' '.join(args), returncode=p.returncode)
    if p.returncode != 0 or not r:
        row['error'] = (p.stderr or '').strip().splitlines()[-1:] or ['?']
        return row
    hist = np.array(r['speed_history'])
    row.update(angle=r['angle'], steps=r['steps'], t_final=r['t_final'],
               dt_max=r['ppe']['dt_max'],
               u_max=r['u_max'], yielded=r['yielded'],
               gamma_c=r['parameters']['regularisation'][
                   'critical_shear_rate'],
               run_time=r['monitor']['run_time'])
    if meta['kind'] == 'flowing':
        us = r['u_surface_exact']
        row.update(u_exact=us, surface_error=r['u_max'] / us - 1,
                   profile_error=r['profile_rms'] / us,
                   yielded_exact=max(0.0, 1.0 - meta['delta_over_h']))
    else:
        # the first dump after the start: how fast the layer stopped; and
        # the median of the largest speed over the dumps of the run's
        # second half (a single dump can catch one particle's spike)
        late = hist[hist[:, 0] >= 0.5 * hist[-1, 0], 1]
        row.update(creep_bound=row['gamma_c'] * H,
                   first_sample=[float(hist[1, 0]), float(hist[1, 1])],
                   u_max_late_median=float(np.median(late)))
    return row


def sheared_arrest(todo, tmp):
    """The flowing run at the default dx (delta / h = FLOWING[0], mirror
    walls), continued from its last dump (`--restart-file`) on the slope
    of delta / h = ARRESTED[0] for SHEARED_TF more seconds: a layer that
    has flowed, put below yield, must stop."""
    import glob
    import os
    from common import run_scene
    k = next(i for i, (m, _) in enumerate(todo) if m['kind'] == 'flowing' and
             m.get('sweep') is None and m['delta_over_h'] == FLOWING[0] and
             m['wall'] == 'mirror' and m['h_over_dx'] == DT_RESOLUTION)
    last = sorted(glob.glob(os.path.join(tmp, 'c%d' % k,
                                         'bingham_incline_*.npz')))[-1]
    app = scene('bingham_incline')
    s = app.scheme
    args = todo[k][1][:]
    args[args.index('--angle') + 1] = repr(angle(ARRESTED[0], s.tau_y,
                                                 s.rho0, app.g))
    args[args.index('--tf') + 1] = repr(TF + SHEARED_TF)
    args += ['--restart-file', last]
    r, p = run_scene('bingham_incline', args, os.path.join(tmp, 'sheared'),
                     check=False)
    meta = dict(kind='sheared_arrest', delta_over_h=ARRESTED[0],
                wall='mirror', h_over_dx=DT_RESOLUTION,
                after=FLOWING[0])
    row = summarise(meta, args[:-1] + ['THE_FLOWING_RUNS_LAST_DUMP'], r, p)
    if p.returncode == 0 and r:
        row['u_start'] = r['speed_history'][0][1]
    return [row]


def order(rows, key):
    """The order fitted (least squares in log-log) to |key| against dx."""
    from isph_bingham.verify import fitted_order
    pts = [(H / r['h_over_dx'], abs(r[key])) for r in rows
           if r.get(key) is not None and r[key] != 0]
    if len(pts) < 3:
        return None
    return fitted_order([q[0] for q in pts], [q[1] for q in pts])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = cases()
    tmp = tempfile.mkdtemp(prefix='isph_incline_')
    # the scene's own defaults last, for the README's table
    runs = run_many('bingham_incline', [c[1] for c in todo] + [['--no-vtk']],
                    tmp, a.jobs, check=False)
    rows = [summarise(*c, *rp) for c, rp in zip(todo, runs)]
    rows += sheared_arrest(todo, tmp)
    r, p = runs[-1]
    default = dict(command='isph-bingham run bingham_incline --no-vtk',
                   returncode=p.returncode)
    if p.returncode == 0 and r:
        default.update(angle=r['angle'], run_time=r['monitor']['run_time'],
                       steps=r['steps'], u_max=r['u_max'],
                       u_exact=r['u_surface_exact'],
                       profile_error=r['profile_rms'] / r['u_surface_exact'])
    ok = [r for r in rows if r['returncode'] == 0]
    sweep = sorted((r for r in ok if r.get('sweep') == 'dt' and
                    r['kind'] == 'flowing'), key=lambda r: r['ceiling'])
    for r in sweep:
        r['diff_from_smallest'] = r['u_max'] / sweep[0]['u_max'] - 1
    within = [r['ceiling'] for r in sweep
              if abs(r['diff_from_smallest']) <= 0.01]
    dt_rule = dict(largest_within_1pct=max(
        c for c in within if all(abs(q['diff_from_smallest']) <= 0.01
                                 for q in sweep if q['ceiling'] <= c))
        if within else None)
    ok = [r for r in ok if r.get('sweep') != 'dt'] + [
        r for r in ok if r.get('sweep') == 'dt']
    orders = []
    for d in FLOWING:
        for wall in WALLS:
            grp = sorted((r for r in ok if r['kind'] == 'flowing' and
                          r.get('sweep') is None and
                          r['delta_over_h'] == d and r['wall'] == wall),
                         key=lambda r: r['h_over_dx'])
            orders.append(dict(delta_over_h=d, wall=wall,
                               surface=order(grp, 'surface_error'),
                               profile=order(grp, 'profile_error')))
    write_result('incline', dict(rows=rows, orders=orders, h=H, u0=U0,
                                 tf=TF, resolutions=list(RESOLUTIONS),
                                 dt_rule=dt_rule,
                                 cases=dict(scene_default=default)))
    plot(ok)


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 3.8))
    sweep = [r for r in rows if r.get('sweep') == 'dt']
    rows = [r for r in rows if r.get('sweep') is None]
    for kind, what in (('flowing', 'above yield: plug speed / exact'),
                       ('arrest', 'below yield: largest speed at the end '
                        '/ gamma_c h')):
        grp = sorted((r for r in sweep if r['kind'] == kind),
                     key=lambda r: r['ceiling'])
        ax[2].semilogx([r['dt_max'] for r in grp],
                       [r['u_max'] / (r['u_exact'] if kind == 'flowing'
                                      else r['creep_bound']) for r in grp],
                       'o-', label=what)
    ax[2].set_xlabel('largest dt taken [s]')
    ax[2].set_ylabel('ratio')
    ax[2].set_title('h / dx = %d against dt' % DT_RESOLUTION, fontsize=10)
    for d in FLOWING:
        for wall, mark in zip(WALLS, ('o-', 's--')):
            grp = sorted((r for r in rows if r['kind'] == 'flowing' and
                          r['delta_over_h'] == d and r['wall'] == wall),
                         key=lambda r: r['h_over_dx'])
            ax[0].loglog([r['h_over_dx'] for r in grp],
                         [abs(r['profile_error']) for r in grp], mark,
                         label='delta/h %g, %s walls' % (d, wall))
    for d in ARRESTED:
        grp = sorted((r for r in rows if r['kind'] == 'arrest' and
                      r['delta_over_h'] == d), key=lambda r: r['h_over_dx'])
        ax[1].loglog([r['h_over_dx'] for r in grp],
                     [1000 * r['u_max'] for r in grp], 'o-',
                     label='delta/h %g: largest speed at %g s' % (d, TF))
        ax[1].loglog([r['h_over_dx'] for r in grp],
                     [1000 * r['creep_bound'] for r in grp], 'k:',
                     label='gamma_c h' if d == ARRESTED[0] else None)
    ax[0].set_xlabel('h / dx')
    ax[0].set_ylabel('RMS(u - u_exact) / u_plug')
    ax[0].set_title('above yield: steady plug flow', fontsize=10)
    ax[1].set_xlabel('h / dx')
    ax[1].set_ylabel('speed [mm/s]')
    ax[1].set_title('below yield: set moving at %g mm/s' % (1000 * U0),
                    fontsize=10)
    for x in ax:
        x.grid(alpha=0.3, which='both')
        x.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'incline.png')


if __name__ == '__main__':
    main()
