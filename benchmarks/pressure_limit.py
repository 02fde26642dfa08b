"""Where the step's ceiling makes a layer at rest unstable, in units of the
pressure limit dt <= C h / sqrt(p / rho0) (docs/theory.md, "The pressure
limit of the step"), and what the default C does there.

    python benchmarks/pressure_limit.py [--jobs 2]
    python benchmarks/pressure_limit.py --defaults [--jobs 2]

`bingham_incline` starts at rest and is run for TF seconds, with the
pressure limit off (`--pressure-cfl 0`) and the step's ceiling fixed
(`--timestep`), at each ceiling of CEILINGS, in these series:

- the scene's defaults at h / dx = 24, 36, 48 and 72 (depth 0.05 m);
- depth 0.025 and 0.1 m at h / dx = 48 of the 0.05 m layer;
- eta_p = 5 and 500 Pa s there;
- a Newtonian fluid of water's viscosity there;

and, a scene of another kind, `water_at_rest` in a 0.25 m tank at
H / dx = 80.

Each run is put at C = dt sqrt(p_floor / rho0) / h, p_floor the
hydrostatic pressure at the floor (rho0 g H cos(angle) on the incline,
rho0 g H in the tank). A run is unstable when it fails (particles leave
the box) or when its largest speed over the second half of the run
exceeds GROWTH times that of the smallest ceiling of its series and the
stop rule's speed (a layer below yield whose noise stays under that
speed is at rest by the code's own measure). Over the first half the
start's own transient dominates a layer below yield: its first steps,
before the pressure holds it, set it moving at a speed that grows with
dt and then decays. Then each series' case runs with the defaults (the
limit on) and the scenes' 2 ms ceiling for the same time. Writes
benchmarks/results/pressure_limit.json and
docs/figures/pressure_limit.png.

With --defaults: every scene at its defaults for STEPS steps, with the
limit and without it (`--pressure-cfl 0`), and whether the two end in the
same state to the bit (positions and velocities of every fluid
particle): where they do, the limit never bound. Writes
benchmarks/results/pressure_limit_defaults.json.
"""
import argparse
import os
import tempfile

import numpy as np
from common import failure, run_many, save_figure, scene, write_result
from isph_bingham.app import ISPHApp
from isph_bingham.observables import STOP_SPEED

H = 0.05
TF = 0.2
CEILINGS = (0.5e-3, 0.75e-3, 1e-3, 1.25e-3, 1.5e-3, 2e-3, 2.5e-3, 3e-3)
#: a speed this many times the smallest ceiling's is a growing mode
GROWTH = 2.0
#: the scenes' ceiling [s]
DEFAULT = 2e-3
#: the tank's depth and width [m] and H / dx
TANK, TANK_RES = 0.25, 80


def series(g_n, g):
    """[(label, scene, args, dx, sqrt(p_floor / rho0))]; ``g_n`` the
    incline's floor-normal body force, ``g`` the tank's gravity."""
    out = []
    for label, depth, k, extra in (
            [('h/dx = %d' % k, H, k, []) for k in (24, 36, 48, 72)] +
            [('depth %g m' % d, d, 48, []) for d in (0.025, 0.1)] +
            [('eta_p = %g Pa s' % e, H, 48, ['--eta-p', repr(e)])
             for e in (5.0, 500.0)] +
            [('water (tau_y = 0, eta_p = 1e-3)', H, 48,
              ['--tau-y', '0', '--eta-p', '0.001'])]):
        out.append((label, 'bingham_incline',
                    ['--depth-h', repr(depth), '--dx', repr(H / k)] + extra,
                    H / k, float(np.sqrt(g_n * depth))))
    # a scene of another kind: water at rest in a tank, H / dx = 80
    out.append(('tank at rest, H = %g m, H/dx = %d' % (TANK, TANK_RES),
                'water_at_rest', ['--height', repr(TANK), '--width',
                                  repr(TANK), '--dx', repr(TANK / TANK_RES)],
                TANK / TANK_RES, float(np.sqrt(g * TANK))))
    return out


def speeds(out, name):
    """(t, dt, largest speed) at each step of the run of scene ``name`` in
    ``out`` (its monitor)."""
    import json
    path = os.path.join(out, name + '_history.jsonl')
    if not os.path.exists(path):
        return np.zeros(0), np.zeros(0), np.zeros(0)
    rows = []
    for line in open(path):
        rows += json.loads(line)['rows']['monitor']
    rows = np.array(rows).reshape(-1, 4)
    return rows[:, 0], rows[:, 1], rows[:, 2]


def lattice_stiffness(hdx, dim=2):
    """The largest eigenvalue lambda of the symmetric pressure gradient's
    restoring stiffness on the square lattice, in units of p / (rho0
    dx^2): a particle pattern displaced by delta exp(i k.x) in a uniform
    pressure p is pulled back at (p / rho0) 2 V sum_j (1 - cos k.x_ij)
    Hess W(x_ij) delta, maximised over k. With that pressure frozen, an
    explicit (symplectic Euler) step is stable for dt < 2 / omega, omega^2
    = lambda p / (rho0 dx^2), that is C < 2 / (hdx sqrt(lambda))."""
    from pysph.base.kernels import CubicSpline
    kern = CubicSpline(dim=dim)
    h, e = hdx, 1e-5
    reach = int(np.ceil(2 * h)) + 1

    def grad(x, y):
        out = [0.0, 0.0, 0.0]
        kern.gradient([x, y, 0.0], float(np.hypot(x, y)), h, out)
        return np.array(out[:2])
    pairs = []
    for i in range(-reach, reach + 1):
        for j in range(-reach, reach + 1):
            if (i, j) != (0, 0) and np.hypot(i, j) < 2 * h:
                hess = np.column_stack([
                    (grad(i + e, j) - grad(i - e, j)) / (2 * e),
                    (grad(i, j + e) - grad(i, j - e)) / (2 * e)])
                pairs.append((i, j, hess))
    best = 0.0
    for kx in np.linspace(0, np.pi, 61):
        for ky in np.linspace(0, np.pi, 61):
            D = sum((1 - np.cos(kx * i + ky * j)) * hs for i, j, hs in pairs)
            best = max(best, float(np.linalg.eigvalsh(2 * D).max()))
    return best


SCENES = ('water_at_rest', 'water_dam_break', 'bingham_poiseuille',
          'bingham_incline', 'bingham_heap', 'bingham_collapse',
          'channel_collapse', 'l_flow', 'l_box', 'slump_flow')
STEPS = 400


def last_state(out, name):
    """{array: (x, y, z, u, v, w) stacked} of the last output in ``out``."""
    from common import dumps
    from pysph.solver.utils import load
    files = dumps(out, name)
    if not files:
        return None, None
    d = load(files[-1])
    return d['solver_data'], {
        k: np.vstack([getattr(pa, c) for c in ('x', 'y', 'z', 'u', 'v', 'w')])
        for k, pa in d['arrays'].items()}


def defaults(jobs):
    tmp = tempfile.mkdtemp(prefix='pressure_limit_defaults_')
    rows = []
    base = ['--max-steps', str(STEPS), '--no-vtk', '--pfreq', '100000']
    for name in SCENES:
        runs = run_many(name, [base + ['--pressure-cfl', '0'], base],
                        os.path.join(tmp, name), jobs=jobs, check=False)
        states = [last_state(os.path.join(tmp, name, 'c%d' % k), name)
                  for k in range(2)]
        (sd0, a0), (sd1, a1) = states
        same = bool(a0 is not None and a1 is not None and sd0 == sd1 and
                    a0.keys() == a1.keys() and
                    all(np.array_equal(a0[k], a1[k]) for k in a0))
        rows.append(dict(scene=name, steps=STEPS, same_to_the_bit=same,
                         returncodes=[p.returncode for _, p in runs],
                         t_without=sd0 and sd0['t'], t_with=sd1 and sd1['t'],
                         count_without=sd0 and sd0['count'],
                         count_with=sd1 and sd1['count']))
        print(rows[-1], flush=True)
    write_result('pressure_limit_defaults', dict(rows=rows, steps=STEPS))


def row_of(m, args, p, out, hdx):
    """The JSON row of one run of case ``m`` into ``out``."""
    t, dts, v = speeds(out, m['scene'])
    if len(t):
        v = v[t >= 0.5 * t[-1]]
    h = hdx * m['dx']
    row = dict(m, command='isph-bingham run %s %s' % (m['scene'],
                                                      ' '.join(args)),
               returncode=p.returncode, steps=int(len(dts)), h=h,
               v_max=float(v.max()) if len(v) else None,
               dt_min=float(dts.min()) if len(dts) else None,
               dt_max=float(dts.max()) if len(dts) else None)
    if p.returncode != 0:
        row['error'] = failure(p)
    if len(dts):
        # a fixed ceiling: that step; with the limit: the median step
        # (the first takes the ceiling, before there is any pressure, and
        # the last is cut to end at TF)
        row['C'] = float((np.median(dts) if m['limit'] else m['ceiling']) *
                         m['pressure_speed'] / h)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--defaults', action='store_true')
    a = ap.parse_args()
    if a.defaults:
        return defaults(a.jobs)
    app = scene('bingham_incline')
    s = app.scheme
    # the floor-normal body force: p_floor = rho0 g_n H
    g_n = -float(app.g_vector[1])
    g = -float(ISPHApp.gravity[1])      # the tank's, as the incline's
    tmp = tempfile.mkdtemp(prefix='pressure_limit_')
    cases = []
    for label, name, args, dx, c_p in series(g_n, g):
        base = args + ['--tf', repr(TF), '--no-vtk', '--pfreq', '100000']
        for dt in CEILINGS:
            cases.append((dict(series=label, scene=name, ceiling=dt,
                               limit=False, dx=dx, pressure_speed=c_p),
                          base + ['--pressure-cfl', '0', '--timestep',
                                  repr(dt), '--no-dt-check']))
        # the scene's own ceiling, given: a Newtonian layer's velocity
        # scale (its steady surface speed) would otherwise cap it far lower
        cases.append((dict(series=label, scene=name, ceiling=None,
                           limit=True, dx=dx, pressure_speed=c_p),
                      base + ['--timestep', repr(DEFAULT)]))
    rows = []
    for name in dict.fromkeys(m['scene'] for m, _ in cases):
        mine = [(m, a) for m, a in cases if m['scene'] == name]
        sub = os.path.join(tmp, name)
        done = run_many(name, [a for _, a in mine], sub, jobs=a.jobs,
                        check=False)
        for i, ((m, args), (r, p)) in enumerate(zip(mine, done)):
            rows.append(row_of(m, args, p, os.path.join(sub, 'c%d' % i),
                               s.hdx))
    for label in {r['series'] for r in rows}:
        grp = [r for r in rows if r['series'] == label]
        ref = min((r for r in grp if not r['limit']),
                  key=lambda r: r['ceiling'])
        for r in grp:
            r['v_over_smallest_ceiling'] = (
                r['v_max'] / ref['v_max'] if r['v_max'] and ref['v_max']
                else None)
            r['stable'] = bool(r['returncode'] == 0 and
                               r['v_max'] is not None and
                               r['v_max'] <= max(GROWTH * ref['v_max'],
                                                 STOP_SPEED))
    summary = []
    for label, *_ in series(g_n, g):
        grp = [r for r in rows if r['series'] == label and not r['limit']]
        ok = [r['C'] for r in grp if r['stable'] and 'C' in r]
        bad = [r['C'] for r in grp if not r['stable'] and 'C' in r]
        dflt = [r for r in rows if r['series'] == label and r['limit']][0]
        summary.append(dict(series=label, largest_stable_C=max(ok, default=None),
                            smallest_unstable_C=min(bad, default=None),
                            default_stable=dflt['stable'],
                            default_C=dflt.get('C'),
                            default_steps=dflt['steps']))
    unstable = [x['smallest_unstable_C'] for x in summary
                if x['smallest_unstable_C'] is not None]
    lam = lattice_stiffness(s.hdx)
    data = dict(rows=rows, summary=summary, tf=TF, growth=GROWTH,
                stop_speed=STOP_SPEED,
                lattice_stiffness=lam, hdx=s.hdx,
                frozen_pressure_C=2.0 / (s.hdx * np.sqrt(lam)),
                ceilings=list(CEILINGS), default_pressure_cfl=s.pressure_cfl,
                smallest_unstable_C=min(unstable, default=None),
                defaults_all_stable=all(x['default_stable'] for x in summary))
    write_result('pressure_limit', data)
    figure(data)


def figure(data):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    labels = [x['series'] for x in data['summary']]
    from matplotlib.ticker import FixedLocator, NullLocator
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(labels) + 1.8))
    seen = set()

    def mark(x, y, label, **kw):
        ax.plot(x, y, label=None if label in seen else label, **kw)
        seen.add(label)
    for y, label in enumerate(labels):
        for r in data['rows']:
            if r['series'] != label or 'C' not in r:
                continue
            if r['limit']:
                mark(r['C'], y, 'defaults (limit on), median step',
                     marker='D', ls='', mfc='none', mec='C0', ms=10)
            elif r['stable']:
                mark(r['C'], y, 'stable (limit off)', marker='o', ls='',
                     color='C2')
            else:
                mark(r['C'], y, 'unstable (limit off)', marker='x', ls='',
                     color='C3', ms=8)
    ax.axvline(data['default_pressure_cfl'], color='k', ls='--', lw=1,
               label='default C = %g' % data['default_pressure_cfl'])
    ax.set_yticks(range(len(labels)), labels)
    ax.set_xscale('log')
    ticks = [0.1, 0.2, 0.4, 0.8, 1.6, 3.2]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticklabels(['%g' % x for x in ticks])
    ax.set_xlabel('C = dt sqrt(p_floor / rho0) / h')
    ax.set_title('bingham_incline from rest, %g s' % data['tf'])
    ax.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    save_figure(fig, 'pressure_limit.png')


if __name__ == '__main__':
    main()
