"""Round trip of the rheology fit: forward runs at known (tau_y, eta_p) off
the surrogate's grid (midway between its nodes, where linear interpolation
errs most), their outputs fed to the fit, the recovered parameters against
the known ones; the surrogate's own error there; the fit's time from the
surrogate and with --exact; the analytical inversions against the full
model; the density scaling checked by a run at another rho0.

    python benchmarks/fit_roundtrip.py [--scene l_flow|slump_flow] [--jobs 2]
    python benchmarks/fit_roundtrip.py --replot [--scene ...]

Writes benchmarks/results/fit_roundtrip_SCENE.json,
docs/figures/fit_roundtrip_SCENE.png (recovered against known) and
docs/figures/fit_analytic_SCENE.png (the final value against tau_y: the
model's curves, the analytical arrested state, and the yield stress each
inversion gives).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from common import read_result, save_figure, write_result  # noqa: E402

from isph_bingham import fit, forward  # noqa: E402
from isph_bingham.errors import InputError  # noqa: E402

#: per scene: (tau_y, eta_p) off the grid, midway in tau_y between nodes
#: and at the geometric middle of eta_p's nodes: PAIRS where the time (to
#: 500 mm) exists, TAU_ONLY beyond its reach; and a grid node run again
#: at another density (through tau/rho, eta/rho)
CASES = {
    'l_flow': dict(
        pairs=[(112.5, 28.3), (137.5, 14.1), (162.5, 56.6), (187.5, 28.3),
               (137.5, 113.0)],
        tau_only=[(225.0, 28.3), (350.0, 56.6), (450.0, 14.1)],
        rho_check=dict(node=(150.0, 40.0), rho0=2000.0)),
    'slump_flow': dict(
        pairs=[(28.3, 14.1), (28.3, 56.6), (56.6, 28.3), (56.6, 113.0),
               (28.3, 113.0)],
        tau_only=[(113.0, 28.3), (226.0, 56.6)],
        rho_check=dict(node=(40.0, 40.0), rho0=2000.0)),
}
TOL, TIME_TOL = 0.005, 0.1


def cli_time(scene, value, t, out):
    """Wall times [s] of `isph-bingham fit` from the surrogate in a fresh
    Python: to the estimate (printed, JSON written) and to the end (its
    PNG drawn)."""
    sc = fit.SCENES[scene]
    cmd = [sys.executable, '-m', 'isph_bingham.cli', 'fit', scene,
           sc.value_flag, repr(float(value)), '--output', out]
    if t is not None:
        cmd += [sc.time_flag, repr(float(t))]
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    answered = None
    for line in p.stdout:
        if answered is None and line.startswith('wrote ' + out):
            answered = time.time() - t0
    p.stderr.read()
    if p.wait() != 0 or answered is None:
        return None, None           # the fit's one-line error, recorded
    return answered, time.time() - t0


def attempt(*args, **kw):
    """fit.fit's estimate, or {'error': its one-line message}."""
    try:
        return fit.fit(*args, **kw)[0]
    except InputError as e:
        return dict(error=str(e), tau_y=None, eta_p=None)


def run(scene, jobs):
    case = CASES[scene]
    PAIRS, TAU_ONLY, RHO_CHECK = (case['pairs'], case['tau_only'],
                                  case['rho_check'])
    sc = fit.SCENES[scene]
    s = fit.Surrogate.load(scene)
    rho = s.rho_ref
    scale = RHO_CHECK['rho0'] / rho
    node = RHO_CHECK['node']
    # the surrogate's run options (its --tf): the same model as its runs
    opt = s.run_options
    points = ([dict(opt, tau_y=a, eta_p=b, rho0=rho)
               for a, b in PAIRS + TAU_ONLY]
              + [dict(opt, tau_y=node[0] * scale, eta_p=node[1] * scale,
                      rho0=RHO_CHECK['rho0'])])
    cache = forward.Cache(forward.default_path())
    measured = forward.run_many(scene, points, cache, jobs=jobs)
    rows = []
    tmp = tempfile.mkdtemp(prefix='fit_roundtrip_')
    for k, (p, r) in enumerate(zip(points[:-1], measured[:-1])):
        final, band, t = fit.model_point(r, sc)
        with_time = k < len(PAIRS)
        row = dict(tau_y=p['tau_y'], eta_p=p['eta_p'], rho0=rho,
                   final=final, band=band, time=t, command=r['command'],
                   stopped=r.get('stopped'), with_time=with_time)
        # the surrogate's own error here
        row['surrogate_final'] = float(s.final(p['tau_y'], p['eta_p'], rho))
        row['surrogate_time'] = (float(s.time(p['tau_y'], p['eta_p'], rho))
                                 if t is not None else None)
        est = attempt(scene, final, TOL, rho, t if with_time else None,
                      TIME_TOL)
        row['fit'] = est
        # tau alone, eta_p known (what a rheometer's eta_p gives)
        est_eta = attempt(scene, final, TOL, rho, None, TIME_TOL,
                          eta_p=p['eta_p'])
        row['fit_known_eta'] = dict(
            tau_y=est_eta['tau_y'], error=est_eta.get('error'),
            tau_y_interval=est_eta.get('tau_y_interval'))
        row['cli_answer_time'], row['cli_time'] = cli_time(
            scene, final, t if with_time else None,
            os.path.join(tmp, 'f%d.json' % k))
        rows.append(row)
        print('%6.1f %6.1f -> %s' % (p['tau_y'], p['eta_p'],
                                      (est['tau_y'], est['eta_p'])),
              flush=True)
    # --exact: one forward run each, into a fresh cache so that it runs;
    # then the same fit again, from the cache
    exact_cache = forward.Cache(os.path.join(tmp, 'exact.sqlite'))
    for row in rows:
        t0 = time.time()
        est = attempt(scene, row['final'], TOL, rho,
                      row['time'] if row['with_time'] else None, TIME_TOL,
                      exact=True, cache=exact_cache)
        row['exact'] = est
        row['exact_time'] = time.time() - t0
        print('exact %6.1f %6.1f -> %s in %.0f s' % (
            row['tau_y'], row['eta_p'], (est['tau_y'], est['eta_p']),
            row['exact_time']), flush=True)
    again = [r for r in rows if 'error' not in r['exact']][0]
    t0 = time.time()
    attempt(scene, again['final'], TOL, rho,
            again['time'] if again['with_time'] else None, TIME_TOL,
            exact=True, cache=exact_cache)
    repeat = time.time() - t0
    # the density scaling: the node's run at rho, again at RHO_CHECK's rho0
    grid = {(g['tau_y'], g['eta_p']): g for g in s.data['runs']}
    g, r2 = grid[node], measured[-1]
    f2, _, t2 = fit.model_point(r2, sc)
    rho_check = dict(node=list(node), rho0=RHO_CHECK['rho0'],
                     params=points[-1], final_ref=g['final'], final=f2,
                     time_ref=g['time'], time=t2, command=r2['command'])
    # the analytical inversion of every grid run and every round-trip run
    analytic = [dict(tau_y=g['tau_y'], eta_p=g['eta_p'], final=g['final'],
                     analytic_tau_y=float(sc.analytic(g['final'], rho,
                                                      s.facts)))
                for g in s.data['runs'] if g['final'] < s.facts['limit'] -
                0.01]
    return dict(scene=scene, tolerance=TOL, time_tolerance=TIME_TOL,
                rows=rows, exact_repeat_time=repeat, rho_check=rho_check,
                analytic=analytic, grid=dict(tau_y=s.data['tau_y'],
                                             eta_p=s.data['eta_p']),
                scatter=s.scatter,
                surrogate_commit=s.data['provenance']['commit'])


def summarise(d):
    rows = d['rows']

    def err(e, r, key):
        return None if e.get(key) is None else e[key] / r[key] - 1.0

    def worst(key, what, sel):
        v = [abs(err(r[what], r, key)) for r in rows if sel(r)
             and err(r[what], r, key) is not None]
        return max(v) if v else None

    def failed(what, sel):
        return sum(1 for r in rows if sel(r) and 'error' in r[what]
                   and r[what]['error'])

    def inside(r):
        e = r['fit']
        if e.get('error'):
            return False
        ok = e['tau_y_interval'][0] <= r['tau_y'] <= e['tau_y_interval'][1]
        if r['with_time']:
            ok = ok and (e['eta_p_interval'][0] <= r['eta_p'] <=
                         e['eta_p_interval'][1])
        return ok
    both = lambda r: r['with_time']       # noqa: E731
    alone = lambda r: not r['with_time']  # noqa: E731
    every = lambda r: True                # noqa: E731
    cli = [r['cli_answer_time'] for r in rows if r['cli_answer_time']]
    ends = [r['cli_time'] for r in rows if r['cli_time']]
    fits = [r['fit']['fit_time'] for r in rows if 'fit_time' in r['fit']]
    rc = d['rho_check']
    d['summary'] = dict(
        pairs=sum(map(both, rows)), fits=len(rows),
        tau_error_max=worst('tau_y', 'fit', both),
        eta_error_max=worst('eta_p', 'fit', both),
        failed=failed('fit', both),
        exact_tau_error_max=worst('tau_y', 'exact', both),
        exact_eta_error_max=worst('eta_p', 'exact', both),
        exact_failed=failed('exact', both),
        tau_only_error_max=worst('tau_y', 'fit', alone),
        tau_only_failed=failed('fit', alone),
        known_eta_tau_error_max=worst('tau_y', 'fit_known_eta', every),
        known_eta_failed=failed('fit_known_eta', every),
        intervals_hold=sum(map(inside, rows)),
        surrogate_final_error_max=max(abs(r['surrogate_final'] - r['final'])
                                      for r in rows),
        surrogate_final_error_rms=float(np.sqrt(np.mean(
            [(r['surrogate_final'] - r['final']) ** 2 for r in rows]))),
        surrogate_time_error_max=max(abs(r['surrogate_time'] / r['time'] - 1)
                                     for r in rows if r['time'] is not None),
        scatter=d.get('scatter'),
        cli_answer_time_median=float(np.median(cli)),
        cli_answer_time_max=max(cli),
        cli_time_median=float(np.median(ends)), cli_time_max=max(ends),
        surrogate_fit_time_max=max(fits),
        exact_time_median=float(np.median([r['exact_time'] for r in rows])),
        exact_time_max=max(r['exact_time'] for r in rows),
        exact_repeat_time=d['exact_repeat_time'],
        rho_final_change=rc['final'] - rc['final_ref'],
        rho_time_change=(rc['time'] / rc['time_ref'] - 1.0
                         if rc['time'] else None),
        analytic_ratio_range=[min(a['analytic_tau_y'] / a['tau_y']
                                  for a in d['analytic']),
                              max(a['analytic_tau_y'] / a['tau_y']
                                  for a in d['analytic'])])
    return d


def plot(d):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = d['rows']
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in rows:
        for a, key, what in ((ax[0], 'tau_y', 'fit'), (ax[1], 'eta_p', 'fit')):
            e = r[what]
            if e.get(key) is None:
                continue
            lo, hi = e[key + '_interval']
            a.errorbar([r[key]], [e[key]], yerr=[[e[key] - lo], [hi - e[key]]],
                       fmt='o', color='tab:blue' if r['with_time'] else
                       'tab:gray', ms=5, capsize=3)
            if r['exact'].get(key) is not None:
                a.plot([r[key]], [r['exact'][key]], 'rx', ms=7)
    for a, key, band, unit in ((ax[0], 'tau_y', 0.05, 'Pa'),
                               (ax[1], 'eta_p', 0.15, 'Pa s')):
        lim = [min(r[key] for r in rows) * 0.8, max(r[key] for r in rows) * 1.2]
        x = np.array(lim)
        a.plot(x, x, 'k-', lw=0.8)
        a.fill_between(x, x * (1 - band), x * (1 + band), color='k',
                       alpha=0.08, label='target +-%d %%' % (band * 100))
        a.set_xscale('log')
        a.set_yscale('log')
        a.set_xlabel('known %s [%s]' % (key, unit))
        a.set_ylabel('recovered %s [%s]' % (key, unit))
    ax[0].plot([], [], 'o', color='tab:blue', label='from value and time')
    ax[0].plot([], [], 'o', color='tab:gray', label='from the value alone')
    ax[0].plot([], [], 'rx', label='--exact')
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=8)
    sm = d['summary']
    fig.suptitle('%s fit round trip, off the grid, %d pairs with a time: '
                 'tau_y within %.1f %%, eta_p within %.1f %% (%d fits failed)'
                 % (d['scene'], sm['pairs'], sm['tau_error_max'] * 100,
                    sm['eta_error_max'] * 100, sm['failed']), fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'fit_roundtrip_%s.png' % d['scene'])

    s = fit.Surrogate.load(d['scene'])
    sc = s.scene
    rho = s.rho_ref
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    tau = np.exp(np.linspace(np.log(s.tau[0]), np.log(s.tau[-1]), 200))
    cmap = plt.get_cmap('viridis')
    for j, e in enumerate(s.eta):
        c = cmap(j / (len(s.eta) - 1.0))
        ax[0].plot(s.tau, s.F[:, j] * 1e3, 'o', ms=3.5, color=c,
                   label='runs, eta_p %g Pa s' % e)
        ax[0].plot(tau, s.final(tau, e, rho) * 1e3, '-', lw=1, color=c)
    ax[0].plot([], [], 'k-', lw=1, label='surrogate surface (scatter %.0f '
               'mm SD)' % (1000 * s.scatter))
    ax[0].plot(tau, sc.analytic_value(tau, rho, s.facts) * 1e3, 'r--',
               label='analytical arrested state')
    ax[0].axhline(s.facts['limit'] * 1e3, color='k', lw=0.6, ls=':')
    ax[0].set_xscale('log')
    ax[0].set_xlabel('tau_y [Pa]')
    ax[0].set_ylabel('%s [mm]' % sc.value_label)
    ax[0].legend(fontsize=7)
    for j, e in enumerate(s.eta):
        pts = [(a['tau_y'], a['analytic_tau_y'] / a['tau_y'])
               for a in d['analytic'] if a['eta_p'] == e]
        if pts:
            x, y = zip(*pts)
            ax[1].plot(x, y, 'o-', ms=3, lw=1,
                       color=cmap(j / (len(s.eta) - 1.0)),
                       label='eta_p %g Pa s' % e)
    ax[1].axhline(1.0, color='k', lw=0.6)
    ax[1].set_xscale('log')
    ax[1].set_xlabel('tau_y of the forward run [Pa]')
    ax[1].set_ylabel('analytical tau_y from its final value / tau_y')
    ax[1].legend(fontsize=7)
    fig.suptitle('%s: the full model against the analytical arrested state'
                 % d['scene'], fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'fit_analytic_%s.png' % d['scene'])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--scene', default='l_flow', choices=sorted(CASES))
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--replot', action='store_true')
    a = ap.parse_args()
    if a.replot:
        d = read_result('fit_roundtrip_' + a.scene)
        plot(summarise(d))
        return
    d = summarise(run(a.scene, a.jobs))
    write_result('fit_roundtrip_' + a.scene, d)
    plot(d)


if __name__ == '__main__':
    main()
