"""docs/validation.md, generated from the benchmark JSON files.

Every number in docs/validation.md comes from benchmarks/results/*.json,
each section names the script and command that made it and the commit
the JSON records; a JSON that records no commit is flagged as stale.
Called by ``python benchmarks/report.py``.
"""
import numpy as np
from common import read_result, three_point_order

from isph_bingham.verify import fitted_order

STALE = ('**Stale:** this JSON records no commit (it was made before '
         'the benchmarks recorded their provenance); rerun `%s`.')


def prov(d, script):
    """One line: which commit, command and machine made ``d``."""
    p = (d or {}).get('provenance')
    if not p or not p.get('commit'):
        return STALE % script
    m = p['machine']
    return ('Made by `%s` at commit %s%s on %s (%d cores), Python %s, '
            'PySPH %s, %s.' % (p['command'], p['commit'][:10],
                               ' (with local changes)' if p['code_modified']
                               else '', m['cpu'], m['cores'], m['python'],
                               m['pysph'], p['date']))


def pct(x, digits=2):
    return '-' if x is None else '%.*f %%' % (digits, 100 * x)


def g3(x):
    return '-' if x is None else '%.3g' % x


def tank(out):
    vc = read_result('validation_core')
    r = (vc or {}).get('water_at_rest')
    out.append('## Water at rest\n')
    if not r or 'parameters' not in r:
        out.append('(no result: run `python benchmarks/validation_core.py`)\n')
        return
    p = r['parameters']
    out.append('`%s` — water at rest in an open tank, dx = %g m (H/dx = %g, '
               '%d fluid particles), %g s of physical time (%d steps). '
               'Reference: p = rho g (H - y), u = 0.\n'
               % (r['command'], p['dx'], r['H_over_dx'], r['n_fluid'],
                  r['t_final'], r['steps']))
    out.append('| quantity | measured | limit |')
    out.append('|---|---|---|')
    out.append('| RMS(p - rho g (H-y)) / (rho g H), interior (farther than '
               '2h from surface and walls) | %s | 1 %% |'
               % pct(r['p_rms_error']))
    out.append('| same over every fluid particle | %s | |'
               % pct(r['p_rms_error_all']))
    out.append('| max \\|u\\| over every step / sqrt(gH) | %s (at t = %s s) '
               '| 1 %% |' % (pct(r['u_max_over_sqrt_gH']),
                             g3(r['u_max_time'])))
    out.append('| particles through a wall | %d | 0 |\n' % r['escaped'])
    out.append('Most of the pressure error is a constant offset: p = 0 is '
               'imposed on the surface particles, whose centres lie dx/2 '
               'below the surface. The test `tests/test_scenes.py` asserts '
               'the limits on the same run.\n')
    out.append('![water at rest](figures/water_at_rest.png)\n')
    out.append(prov(vc, 'python benchmarks/validation_core.py') + '\n')


def dam_break(out):
    vc = read_result('validation_core')
    if not vc or 'water_dam_break' not in vc:
        out.append('## Dam break\n')
        out.append(STALE % 'python benchmarks/validation_core.py')
        return
    r, w = vc['water_dam_break'], vc['pysph_wcsph']
    p = r['parameters']
    out.append('## Dam break\n')
    out.append('`%s` — PySPH\'s `dam_break_2d` scene: a water column L = 1 m '
               'wide and 2 m high in a tank 4 m wide, dx = %g m (L/dx = %.1f, '
               '%d fluid particles). The time step follows the fluid speed: '
               'dt = min(the example\'s 4 ms, 0.3 h / max|u|) (0.3 is '
               'PySPH\'s `--cfl` default): %d steps, dt from %s to %s s. '
               'Front Z = max x + dx/2 from the left wall, T = t sqrt(2g/L); '
               'errors are RMS over the reference points with T <= 2.8. The '
               'converged reference is %s (isph_bingham/data/'
               'dam_break_reference.json, with the command that made it).\n'
               % (r['command'], p['dx'], r['L_over_dx'], r['n_fluid'],
                  r['steps'], g3(r['dt_min']), g3(r['dt_max']),
                  r['reference']))
    out.append('| scheme, dx = %g m | RMS vs converged | RMS vs Martin & '
               'Moyce | steps | wall time |' % p['dx'])
    out.append('|---|---|---|---|---|')
    out.append('| ISPH-Bingham (ours) | **%.4f** (limit 0.05) | %.3f | %d | '
               '%.3g s |' % (r['front_rms_vs_reference'],
                             r['front_rms_vs_martin_moyce'], r['steps'],
                             r['wall_time']))
    out.append('| PySPH WCSPH (its example\'s settings) | %.4f | %.3f | %d | '
               '%.3g s |\n' % (w['front_rms_vs_reference'],
                               w['front_rms_vs_martin_moyce'], w['steps'],
                               w['wall_time']))
    out.append('The raw error against the experiment does not rank schemes: '
               'every stable scheme runs ahead of Martin & Moyce (a time '
               'offset of the experiment\'s release). The three-resolution '
               'comparison with every PySPH scheme is in '
               'docs/performance.md.\n')
    out.append('![dam break front](figures/dam_break_front.png)\n')
    out.append(prov(vc, 'python benchmarks/validation_core.py') + '\n')


OPERATOR_TEXT = {
    'velocity_gradient': 'velocity gradient (S3), du/dx',
    'ppe_laplacian': 'PPE Laplacian (13)',
    'pressure_gradient': 'symmetric pressure gradient (8)-(9)',
    'corrected_gradient': 'kernel-corrected gradient (S6)',
    'stress_divergence': 'stress divergence (S3)-(S4), shear flow',
    'laplacian_viscous': 'one-pass viscous Laplacian (S4b), shear flow',
    'full_viscous': 'implicit rows + transpose part (S8, S8b), manufactured '
                    'variable viscosity',
    'implicit_no_transpose': 'implicit rows alone (S8), same case',
    'explicit_stress': 'explicit stress divergence (S3)-(S4), same case',
    'coupled_stress': 'coupled full stress, the matrix of (S8c), same case',
}


def operators(out):
    oc = section(out, 'operator_convergence', 'Operators on smooth fields',
                 'operator_convergence.py')
    if not oc:
        return
    out.append('Each operator, compiled as a run uses it, on a lattice of n '
               'x n particles on the unit square (h = %g dx), against the '
               'analytic derivative of a smooth field of wavenumber 2 pi '
               '(isph_bingham/verify.py); max relative error over the '
               'particles farther than 3h from the edges, and the order '
               'fitted to log(error) against log(dx). `tests/'
               'test_convergence.py` asserts the orders on n = 16, 32, 64; '
               '`tests/test_operators.py` checks each operator on fields it '
               'must reproduce (linear, quadratic, hydrostatic, Couette, '
               'Poiseuille).\n' % oc['hdx'])
    out.append('| operator | %s | fitted order |' % ' | '.join(
        'n = %d' % n for n in oc['n']))
    out.append('|---|%s---|' % ('---|' * len(oc['n'])))
    for op, err in oc['errors'].items():
        out.append('| %s | %s | %.2f |' % (OPERATOR_TEXT.get(op, op),
                                           ' | '.join(pct(e) for e in err),
                                           oc['order'][op]))
    out.append('\nOnly the kernel-corrected gradient converges: it is exact '
               'for linear fields. The symmetric operators keep the lattice '
               'error of the cubic spline at fixed h/dx (the lattice sum of '
               'x (x) grad W is not the identity), so their error falls as '
               'h^2 at coarse resolution and then levels off; convergence '
               'to zero would need h/dx to grow as well.\n')
    out.append('![operator convergence](figures/operator_convergence.png)\n')
    out.append(prov(oc, 'python benchmarks/operator_convergence.py') + '\n')


def poiseuille_operators(out):
    d = section(out, 'poiseuille_operators',
                'Viscous operators on the Poiseuille channel',
                'poiseuille_operators.py')
    if not d:
        return
    out.append('The Bingham Poiseuille channel (above) with each viscous '
               'operator of the implicit step at three resolutions: '
               '`laplacian`, div(eta grad u) per component (S8, the '
               'default), and `stress`, div(2 eta D) with the components '
               'coupled (S8c); and Sakai\'s explicit stress operator at '
               'beta = 0.5, at its own stable dt. L2 profile error against '
               'the exact bi-viscosity profile over the centre-line speed; '
               'run time of the whole run (serial). The flow is '
               'unidirectional, so the transpose part that `stress` adds '
               'vanishes in the continuum: `stress` must give the rows\' '
               'answer.\n')
    out.append('| operator | beta | H/dx | steps | profile error | u_centre '
               '/ exact | viscous CG iterations (mean) | run time [s] |')
    out.append('|---|---|---|---|---|---|---|---|')
    for x in d['rows']:
        v = x.get('viscous') or {}
        out.append('| %s | %g | %g | %d | %s | %.4f | %s | %s |' % (
            x['operator'], x['beta'], x['H_over_dx'], x['steps'],
            pct(x['error']), x['u_centre'] / x['u_centre_exact'],
            g3(v.get('iterations_mean')), g3(x['run_time'])))
    out.append('\nFitted order of the profile error in dx: %s.\n' % ', '.join(
        '%s %.2f' % (k.replace('_beta', ' at beta '), o)
        for k, o in sorted(d['orders'].items())))
    diff = [abs(a['error'] - b['error'])
            for a in d['rows'] if a['operator'] == 'stress'
            for b in d['rows'] if b['operator'] == 'laplacian' and
            (b['beta'], b['dx']) == (a['beta'], a['dx'])]
    if diff:
        out.append('The two implicit operators give the same profile to '
                   'within %.3f percentage points at every beta and dx, as '
                   'they must here. Neither converges to zero: at beta 0.5 '
                   'the error is the lattice plateau of the Laplacian rows '
                   '(above), and at the smaller beta the yield surface, '
                   'a jump of eta_0 / eta_p over a dx, adds an error that '
                   'falls with dx.\n' % (100 * max(diff)))
    rel = [(a['run_time'] / b['run_time'])
           for a in d['rows'] if a['operator'] == 'stress'
           for b in d['rows'] if b['operator'] == 'laplacian' and
           (b['beta'], b['dx']) == (a['beta'], a['dx'])]
    if rel:
        out.append('The coupled solve costs %.1f to %.1f times the run time '
                   'of the per-component one (median %.1f); the matrix is '
                   'assembled in SciPy at every step.\n'
                   % (min(rel), max(rel), float(np.median(rel))))
    out.append('![Poiseuille operators](figures/poiseuille_operators.png)\n')
    out.append(prov(d, 'python benchmarks/poiseuille_operators.py') + '\n')


def bingham_cases(prefix, title, out):
    """(validation_bingham.json, [(label, case)] of the cases whose label
    starts with ``prefix`` and that record their parameters); writes the
    section title."""
    vb = read_result('validation_bingham') or {}
    out.append('## %s\n' % title)
    return vb, [(k, v) for k, v in vb.items() if k.startswith(prefix) and
                'parameters' in v]


def poiseuille(out):
    vb, cases = bingham_cases('poiseuille', 'Bingham plane Poiseuille', out)
    if not cases:
        return
    c0 = cases[0][1]
    p = c0['parameters']
    out.append('`isph-bingham run bingham_poiseuille` — a channel periodic '
               'in x, no-slip walls, driven by a body force, started from '
               'rest; %g particles across the half-width, tau_y = %g Pa, '
               'eta_p = %g Pa s, rho0 = %g. Errors: L2 over the particles of '
               'u - u_exact relative to the exact centre-line speed; the '
               'yield surface is the |y| that best separates plug from '
               'yielded particles.\n' % (c0['H_over_dx'], p['tau_y'],
                                         p['eta_p'], p['rho0']))
    out.append('| run | beta | step | t [s] | steps | L2 vs exact '
               'bi-viscosity | L2 vs ideal Bingham | yield surface: computed '
               '/ exact [mm] | error [dx] |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    for k, r in cases:
        q = r['parameters']
        out.append('| `%s` | %g | %s | %g | %d | %s | %s | %.2f / %.2f | '
                   '%.2f |' % (r['command'], q['beta'], q['viscous_step'],
                               r['t_final'], r['steps'],
                               pct(r['profile_error_biviscosity']),
                               pct(r['profile_error_bingham'], 1),
                               1000 * r['yield_surface'],
                               1000 * r['yield_surface_exact'],
                               r['yield_surface_error_over_dx']))
    out.append('\nThe bi-viscosity law switches at tau = tau_y (1 + 2 beta): '
               'at beta = 0.5 the pseudo-plug is wide and the profile far '
               'from the ideal Bingham one; as beta falls the two exact '
               'profiles approach each other. The scene extrapolates the '
               'wall velocity through the wall surface (`--wall-velocity '
               'extrapolate`, docs/theory.md S11). The tests assert the '
               'limits of the default run (1 % L2, yield surface within one '
               'dx).\n')
    for k in ('poiseuille_beta0.5', 'poiseuille_beta0.01'):
        if k in vb:
            out.append('![%s](figures/bingham_poiseuille_%s.png)' % (k, k))
    out.append('')
    out.append(prov(vb.get(cases[0][0]), 'python benchmarks/'
                    'validation_bingham.py') + '\n')
    bc = read_result('bingham_cost')
    rows = [r for r in (bc or {}).get('rows', [])
            if r.get('scene') == 'bingham_poiseuille' and
            r.get('viscous_step') == 'implicit' and 'error' in r]
    if rows:
        out.append('Resolution (`python benchmarks/bingham_cost.py`, '
                   'semi-implicit; L2 against the exact bi-viscosity '
                   'profile):\n')
        res = sorted({r['H_over_dx'] for r in rows})
        out.append('| beta | %s |' % ' | '.join('H/dx = %g' % h for h in res))
        out.append('|---|%s' % ('---|' * len(res)))
        out[-2] = out[-2] + ' fitted order |'
        out[-1] = out[-1] + '---|'
        for beta in sorted({r['beta'] for r in rows}, reverse=True):
            cell = {r['H_over_dx']: r['error'] for r in rows
                    if r['beta'] == beta}
            hs = [h for h in res if cell.get(h)]
            order = (fitted_order([1.0 / h for h in hs],
                                  [cell[h] for h in hs])
                     if len(hs) >= 3 else None)
            out.append('| %g | %s | %s |' % (beta, ' | '.join(
                pct(cell.get(h)) for h in res),
                '%.2f' % order if order is not None else '-'))
        out.append('\n' + prov(bc, 'python benchmarks/bingham_cost.py') +
                   '\n')


def incline(out):
    d = section(out, 'incline', 'Bingham layer on an incline',
                'incline.py')
    if not d:
        return
    out.append('`python benchmarks/incline.py`: `isph-bingham run '
               'bingham_incline`, a layer of the paper\'s material h = %g mm '
               'deep on a slope (periodic along it, no-slip floor, free '
               'surface), against the exact Bingham solution: the shear '
               'stress is rho0 g sin(angle) (h - y), so a rigid plug of '
               'depth delta = tau_y / (rho0 g sin(angle)) rides on a sheared '
               'layer; below yield (delta >= h) the exact state is rest. '
               'The slopes are set by delta / h. Above yield from rest for '
               '%g s: the largest speed against the exact plug speed, and '
               'RMS(u - u_exact) over the particles relative to it, with the '
               'walls\' mirror ghost velocity (the default) and with '
               '`--wall-velocity extrapolate`. Below yield set moving at %g '
               'mm/s: the largest speed at the first dump and at the end, '
               'against gamma_c h, the creep the regularisation allows '
               '(docs/theory.md, S15).\n' % (1000 * d['h'], d['tf'],
                                             1000 * d['u0']))
    out.append('| delta / h | walls | h / dx | slope [deg] | largest speed '
               '[m/s] | exact plug speed [m/s] | its error | profile RMS / '
               'plug speed | yielded (exact) |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    ok = [r for r in d['rows'] if r['returncode'] == 0 and
          r.get('sweep') is None]
    for r in ok:
        if r['kind'] != 'flowing':
            continue
        out.append('| %g | %s | %d | %.3g | %.4g | %.4g | %s | %s | %.0f %% '
                   '(%.0f %%) |' % (
                       r['delta_over_h'], r['wall'], r['h_over_dx'],
                       r['angle'], r['u_max'], r['u_exact'],
                       pct(r['surface_error'], 1),
                       pct(r['profile_error'], 1), 100 * r['yielded'],
                       100 * r['yielded_exact']))
    out.append('')
    out.append('Orders fitted through the three resolutions: ' + '; '.join(
        'delta / h = %g, %s walls: plug speed %s, profile %s' % (
            o['delta_over_h'], o['wall'],
            '-' if o['surface'] is None else '%.2f' % o['surface'],
            '-' if o['profile'] is None else '%.2f' % o['profile'])
        for o in d['orders']) + '.\n')
    out.append('| delta / h | h / dx | slope [deg] | largest speed at %s s '
               '[mm/s] | largest speed at %g s [mm/s] | its median over the '
               'second half [mm/s] | gamma_c h [mm/s] | yielded at the end |'
               % (
                   g3(next(r['first_sample'][0] for r in ok
                           if r['kind'] == 'arrest')), d['tf']))
    out.append('|---|---|---|---|---|---|---|---|')
    for r in ok:
        if r['kind'] != 'arrest':
            continue
        out.append('| %g | %d | %.3g | %.2g | %.2g | %.2g | %.2g | %.0f %% |'
                   % (r['delta_over_h'], r['h_over_dx'], r['angle'],
                      1000 * r['first_sample'][1], 1000 * r['u_max'],
                      1000 * r['u_max_late_median'],
                      1000 * r['creep_bound'], 100 * r['yielded']))
    for r in ok:
        if r['kind'] != 'sheared_arrest':
            continue
        out.append('\nThe flowing layer (delta / h = %g, h / dx = %d, mirror '
                   'walls) continued from its last dump on the slope of '
                   'delta / h = %g (`--restart-file`): from %.3g mm/s, its '
                   'largest speed is %.2g mm/s at %s s and %.2g mm/s at %s s '
                   '(gamma_c h = %.2g mm/s); %.0f %% yielded at the end.' % (
                       r['after'], r['h_over_dx'], r['delta_over_h'],
                       1000 * r['u_start'], 1000 * r['first_sample'][1],
                       g3(r['first_sample'][0]), 1000 * r['u_max'],
                       g3(r['t_final']), 1000 * r['creep_bound'],
                       100 * r['yielded']))
    sweep = [r for r in d['rows'] if r.get('sweep') == 'dt']
    if sweep:
        res = sweep[0]['h_over_dx']
        out.append('\nAgainst the dt ceiling at h / dx = %d (mirror walls; '
                   'the adaptive step keeps below the CFL and body-force '
                   'limits): above yield (delta / h = %g) the plug speed and '
                   'its difference from the smallest dt\'s, below yield '
                   '(delta / h = %g, set moving) the largest speed at %g s.\n'
                   % (res, next(r['delta_over_h'] for r in sweep
                                if r['kind'] == 'flowing'),
                      next(r['delta_over_h'] for r in sweep
                           if r['kind'] == 'arrest'), d['tf']))
        out.append('| dt ceiling [s] | largest dt taken [s] | plug speed '
                   '[m/s] | vs the smallest dt | profile RMS / plug speed | '
                   'below yield: largest speed at the end [mm/s] | below '
                   'yield: its median over the second half [mm/s] |')
        out.append('|---|---|---|---|---|---|---|')
        for c in sorted(set(r['ceiling'] for r in sweep)):
            f = [r for r in sweep if r['ceiling'] == c and
                 r['kind'] == 'flowing']
            a = [r for r in sweep if r['ceiling'] == c and
                 r['kind'] == 'arrest']
            f = f[0] if f else None
            a = a[0] if a else None

            def failed(r):
                return r is None or r['returncode'] != 0
            out.append('| %g | %s | %s | %s | %s | %s | %s |' % (
                c, '-' if failed(f) else g3(f['dt_max']),
                'failed' if failed(f) else '%.4g' % f['u_max'],
                '-' if failed(f) else pct(f['diff_from_smallest'], 1),
                '-' if failed(f) else pct(f['profile_error'], 1),
                ('failed: ' + a['error'][0].split('; last good')[0])
                if a is not None and failed(a)
                else '-' if a is None else '%.2g' % (1000 * a['u_max']),
                '-' if failed(a) else
                '%.2g' % (1000 * a['u_max_late_median'])))
        rule = d['dt_rule']['largest_within_1pct']
        if rule is not None:
            out.append('\nThe largest ceiling whose plug speed, and every '
                       'smaller one\'s, is within 1 %% of the smallest '
                       'dt\'s: %g s.' % rule)
    for r in d['rows']:
        if r['returncode'] != 0 and r.get('sweep') is None:
            out.append('\nFailed: `%s`: %s' % (r['command'], r['error']))
    rule = d.get('dt_rule', {}).get('largest_within_1pct')
    out.append('')
    out.append('A layer whose free surface stays flat stops below yield '
               'within the first dump and then creeps at about the '
               'regularisation\'s own bound, set moving from rest or after '
               'it has flowed above yield; the '
               'lagged viscosity of a layer that starts rigid stops it faster '
               'than the exact Bingham layer, which must yield at the floor '
               'to slow, so the time to rest is not checked here.%s Below '
               'yield a single dump can catch one particle\'s spike, which '
               'the median over the run\'s second half leaves out.\n'
               % ('' if rule is None else ' Above the %g ms ceiling the '
                  'steady plug speed moves with dt (the dt table).'
                  % (1000 * rule)))
    out.append('![incline](figures/incline.png)\n')
    out.append(prov(d, 'python benchmarks/incline.py') + '\n')


def heap(out):
    d = section(out, 'heap', 'Bingham heap: at rest below yield, slumping '
                'to the critical profile above it', 'heap.py')
    if not d:
        return
    ok = [r for r in d['rows'] if r['returncode'] == 0]
    out.append('`python benchmarks/heap.py`: `isph-bingham run bingham_heap`, '
               'the L-flow\'s material in a heap h = sqrt(s 2B (x0 - |x|)) '
               '(x0 = %g m, B = tau_y / (rho0 g), symmetric about x = 0) '
               'whose floor carries s tau_y all along it in lubrication '
               'theory (s = `--load`), at rest at t = 0. Below yield (s = '
               '%g, %g s without the stop rule) the exact state is rest. '
               'Above it (s = %g and %g, %g s without the stop rule, which '
               'reads the front alone: the thin tip of a slumping heap '
               'stalls while its body still moves) the heap slumps to the '
               'critical profile of the same area: front x_N = '
               's^(1/3) x0, load 1. The load is fitted to the body\'s '
               'surface (`observables.heap_load`: the top of each column of '
               'particles, over the inner four fifths of the heap); on the '
               'lattice it reads the initial heap a little above its '
               'nominal load (the "at the start" column). The largest speed '
               'is the median over the dumps of the run\'s second half of '
               'the fastest particle\'s.\n'
               % (d['x0'], d['below'], d['below_tf'], d['above'],
                  d['strong'], d['above_tf']))
    out.append('| load | tau_y [Pa] | h(0) / x0 | free surface | wall reference | dx [mm] | h(0) / dx | load at the '
               'start | load at the end | front at the end / reference - 1 '
               '| median speed at the end [mm/s] | largest / median displacement '
               '[mm] | largest speed, second half [mm/s] | gamma_c h(0) '
               '[mm/s] | run ends [s] | steps | time loop [s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    order = {'below': 0, 'above': 1, 'strong': 2, 'above_flat': 3}
    for r in sorted(ok, key=lambda r: (order[r['kind']], r['surface'],
                                       r['wall_reference'], -r['dx'])):
        out.append('| %g | %g | %.3f | %s | %s | %.3g | %.1f | %.3f | %.3f | %s | %s | %.3g / '
                   '%.3g | %.3g | %.2g | %.3g | %d | %.0f |' % (
                       r['load'], r['tau_y'], r['aspect'], r['surface'],
                       r['wall_reference'], 1000 * r['dx'],
                       r['h_over_dx'], r['load_initial'],
                       r['load_final'], pct(r['runout_error'], 1),
                       '%.3g' % (1000 * r['history'][-1][3]),
                       1000 * r['displacement_max'],
                       1000 * r['displacement_median'],
                       1000 * r['u_max_late_median'],
                       1000 * r['creep_bound'], r['t_final'], r['steps'],
                       r['run_time']))
    out.append('')
    words = []
    for o in d['orders']:
        words.append('%s reference, %s: %s' % (
            o['wall_reference'],
            'final load - 1' if o['quantity'] == 'load_final'
            else 'front error', 'no order (not monotone or a zero)'
            if o['order'] is None else 'order %.2f' % o['order']))
    out.append('Above yield, fitted through the three finest dx: '
               + '; '.join(words) + '.\n')
    below = [r for r in ok if r['kind'] == 'below']
    above = [r for r in ok if r['kind'] == 'above']
    flat = [r for r in ok if r['kind'] == 'above_flat']
    above = [r for r in above if r['surface'] == 'density']
    if below:
        out.append('Below yield the heap stays: at every dx the largest '
                   'displacement over %g s is at most %.2g mm, and its body '
                   'ends at the load it started at within %.3f.' % (
                       d['below_tf'],
                       1000 * max(r['displacement_max'] for r in below),
                       max(abs(r['load_final'] - r['load_initial'])
                           for r in below)))
    if above:
        by = {ref: sorted((r for r in above if r['wall_reference'] == ref),
                          key=lambda r: -r['dx']) for ref in
              ('initial', 'covered')}
        for ref in ('covered', 'initial'):
            grp = by[ref]
            if len(grp) < 2:
                continue
            falls = all(abs(b['load_final'] - 1) < abs(a['load_final'] - 1)
                        for a, b in zip(grp, grp[1:]))
            out.append(' Above yield, with the reference %s, the body is '
                       'at load %s at dx = %s mm after %g s, where '
                       'lubrication theory has 1 at rest: %s, and the front '
                       'is %s from x_N.'
                       % ({'covered': 'raised', 'initial': 'kept'}[ref],
                          ', '.join('%.2f' % r['load_final'] for r in grp),
                          ', '.join('%.3g' % (1000 * r['dx']) for r in grp),
                          d['above_tf'],
                          'steeper than the yield stress holds, by less at '
                          'every finer dx' if falls and
                          grp[-1]['load_final'] > 1 else
                          'not monotone in dx',
                          ', '.join(pct(r['runout_error'], 1)
                                    for r in grp)))
        if all(by.values()):
            out.append(' The largest speed over the second half of the run '
                       'is %.3g-%.3g mm/s with the reference kept and '
                       '%.3g-%.3g mm/s with it raised.' % (
                           1000 * min(r['u_max_late_median']
                                      for r in by['initial']),
                           1000 * max(r['u_max_late_median']
                                      for r in by['initial']),
                           1000 * min(r['u_max_late_median']
                                      for r in by['covered']),
                           1000 * max(r['u_max_late_median']
                                      for r in by['covered'])))
    strong = sorted((r for r in ok if r['kind'] == 'strong' and
                     r['surface'] == 'density'),
                    key=lambda r: (r['wall_reference'], -r['dx']))
    others = sorted((r for r in ok if r['kind'] == 'strong' and
                     r['surface'] != 'density'),
                    key=lambda r: (r['surface'], -r['dx']))
    words = []
    for r in strong:
        h = [q for q in r['history'] if q[1] is not None]
        first = next((q for q in h if q[1] <= 1.0), None)
        words.append('reference %s, dx = %.3g mm: load %.2f at %g s%s' % (
            {'covered': 'raised', 'initial': 'kept'}[r['wall_reference']],
            1000 * r['dx'], r['load_final'], d['above_tf'],
            '' if first is None else ', passing 1 at t = %.3g s with the '
            'median particle speed then %.2g mm/s, the front %s from x_N at '
            'the end' % (first[0], 1000 * first[3],
                         pct(r['runout_error'], 1))))
    if words:
        out.append(' Loaded to %g, the heap slumps fast and far before it '
                   'slows: %s.' % (d['strong'], '; '.join(words)))
        def late_pass(r):
            h = [q for q in r['history'] if q[1] is not None]
            first = next((q for q in h if q[1] <= 1.0), None)
            return (r['load_final'] < 0.97 and first is not None and
                    first[0] > 5.0 and first[3] < 5e-3)
        if any(late_pass(r) for r in strong):
            out.append(' Where it ends below load 1 it passed 1 long after '
                       'its fast slump, at slow speeds, and went on '
                       'flattening: its material, sheared as far as the '
                       'L-flow\'s, creeps below yield, as the L-flow\'s '
                       'heap does ("Boundary rows: the reference density"), '
                       'with no hopper, gate or roof.')
    if others:
        out.append(' With the free-surface tests that do not change flags '
                   'from step to step, the same heap ends at load %s: '
                   'steeper than critical at every dx charted, where the '
                   'density test\'s heap goes below 1 at the finer dx.' % (
                       '; '.join('%s %.2f at %.3g mm (front %s)' % (
                           r['surface'], r['load_final'], 1000 * r['dx'],
                           pct(r['runout_error'], 1)) for r in others))
                   if all(r['load_final'] > 1.05 for r in others) else
                   ' With the free-surface tests that do not change flags '
                   'from step to step, the same heap ends at load %s.' % (
                       '; '.join('%s %.2f at %.3g mm (front %s)' % (
                           r['surface'], r['load_final'], 1000 * r['dx'],
                           pct(r['runout_error'], 1)) for r in others)))
    for r in flat:
        same = [q for q in above if q['dx'] == r['dx'] and
                q['wall_reference'] == r['wall_reference']]
        if not same:
            continue
        q = same[0]
        ref = {'covered': 'raised', 'initial': 'kept'}[r['wall_reference']]
        if r['stopped'] and r['displacement_max'] < r['dx']:
            out.append(' The flatter heap at the same load and dx (tau_y = '
                       '%g Pa, h(0) / x0 = %.3f against %.3f; reference %s) '
                       'was ended by the stop rule at t = %.3g s with its '
                       'largest displacement %.2g mm, less than dx: its '
                       'front had not started to move, which the rule, '
                       'reading the front alone, takes for rest; not '
                       'compared.' % (r['tau_y'], r['aspect'], q['aspect'],
                                      ref, r['t_final'],
                                      1000 * r['displacement_max']))
            continue
        moving = r['history'][-1][3] > 1e-4 and \
            r['history'][-1][3] > q['history'][-1][3]
        if moving and r['load_final'] >= 0.97:
            why = ('but it is still moving at the end, faster than the '
                   'other (median speed %.2g against %.2g mm/s), so the two '
                   'are not at the same stage: not compared' % (
                       1000 * r['history'][-1][3],
                       1000 * q['history'][-1][3]))
        elif r['load_final'] < 0.97:
            why = ('below 1%s: it went on flowing below yield, which no '
                   'departure from lubrication theory explains (that '
                   'shrinks as the heap flattens)' % (
                       ', still moving at the end (median speed %.2g mm/s)'
                       % (1000 * r['history'][-1][3])
                       if r['history'][-1][3] > 1e-4 else ''))
        elif r['load_final'] > q['load_final']:
            why = ('steeper still, so the excess does not follow the '
                   'aspect ratio, as a departure from lubrication theory '
                   'would')
        else:
            why = ('closer to 1, as a departure from lubrication theory, '
                   'which shrinks as the heap flattens, would be')
        out.append(' The flatter heap at the same load and dx (tau_y = %g '
                   'Pa, h(0) / x0 = %.3f against %.3f, h(0) / dx = %.1f '
                   'against %.1f; reference %s) ends at load %.2f against '
                   '%.2f: %s.' % (r['tau_y'], r['aspect'], q['aspect'],
                                  r['h_over_dx'], q['h_over_dx'], ref,
                                  r['load_final'], q['load_final'], why))
    out.append('\n')
    out.append('![heap](figures/heap.png)\n')
    out.append(prov(d, 'python benchmarks/heap.py') + '\n')


def wall_reference(out):
    d = section(out, 'wall_reference', 'Boundary rows: the reference density',
                'wall_reference.py')
    if not d:
        return
    out.append('`python benchmarks/wall_reference.py`: each scene with the '
               'boundary rows\' reference density kept from the start '
               '(`--wall-reference initial`, the default) and raised as the '
               'flow covers the wall (`covered`; docs/theory.md, "Boundary '
               'rows: the reference density", S7b). "Below n0": the '
               'boundary particles whose reference is below n0 at the first '
               'dump after the start, with the smallest reference over n0: '
               'with the reference kept, the particles cut at the start; '
               'raised, those the fluid has not covered more by then.\n')
    out.append('| scene | dx [mm] | wall reference | below n0 | '
               'smallest reference / n0 | measure | value | run ends [s] | '
               'steps | time loop [s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        if r['returncode'] != 0:
            out.append('| %s | %s | %s | failed: %s | | | | | | |' % (
                r['scene'], g3(1000 * r['dx']) if 'dx' in r else '-',
                r['wall_reference'], r['error'][0]))
            continue
        s = r['scene']
        if s == 'water_at_rest':
            what = ('largest speed / sqrt(gH)',
                    '%.2g' % r['u_max_over_sqrt_gH'])
        elif s == 'water_dam_break':
            what = ('front RMS against the converged reference',
                    '%.3g' % r['front_rms_vs_reference'])
        elif s == 'bingham_collapse':
            what = ('rest position / lubrication - 1',
                    pct(r['rest'] / r['reference'] - 1, 1)
                    if r['stopped'] and r['rest'] else
                    'not at rest (front %s)' % pct(r['error'], 1))
        else:
            what = ('rest position [mm] (band); the heap\'s load at the end',
                    ('%.0f (%.0f-%.0f)' % (1000 * r['rest'],
                                           1000 * r['band'][0],
                                           1000 * r['band'][1])
                     if r['stopped'] and r['rest'] else
                     'not at rest (last %.0f)' % (1000 * r['last'])) +
                    '; %s' % g3(r['load_final']))
        out.append('| %s | %s | %s | %s | %s | %s | %s | %.3g | %d | %.0f |'
                   % (s, g3(1000 * r['dx']) if 'dx' in r else 'default',
                      r['wall_reference'], r['cut_at_start'],
                      g3(r['smallest_reference']), what[0], what[1],
                      r['t_final'], r['steps'], r['run_time']))
    out.append('')
    for ref in ('initial', 'covered'):
        lf = sorted((r for r in d['rows'] if r['scene'] == 'l_flow' and
                     r['returncode'] == 0 and r['wall_reference'] == ref and
                     r.get('load_final') is not None),
                    key=lambda r: -r['dx'])
        if len(lf) < 2:
            continue
        under = [r for r in lf if r['load_final'] < 0.97]
        out.append('L-flow, reference %s: the channel\'s heap ends at load '
                   '%s at dx = %s mm (1: a heap that spread slowly to the '
                   'yield stress and stopped there)%s' % (
                       {'initial': 'kept', 'covered': 'raised'}[ref],
                       ', '.join('%.2f' % r['load_final'] for r in lf),
                       ', '.join('%.3g' % (1000 * r['dx']) for r in lf),
                       '; below 1 at dx = %s mm: there the heap spread '
                       'flatter than the yield stress holds, so its '
                       'material went on flowing below yield (or was '
                       'carried there by inertia).' % ', '.join(
                           '%.3g' % (1000 * r['dx']) for r in under)
                       if under else '.'))
        passes = []
        for r in lf:
            h = [(t, v) for t, v in r.get('load_history') or []
                 if v is not None]
            first = next((t for t, v in h if v <= 1.0), None)
            if first is not None and h[-1][1] < 1.0:
                t, z = (np.array(a) for a in r['front'])
                near = np.abs(t - first) <= 1.0
                v = np.polyfit(t[near], z[near], 1)[0] if near.sum() > 2 \
                    else None
                passes.append('at dx = %.3g mm it passes 1 at t = %.3g s, '
                              'the front then moving at %s mm/s, and is '
                              '%.2f at %.3g s, the run\'s end' % (
                                  1000 * r['dx'], first, g3(
                                      None if v is None else 1000 * v),
                                  h[-1][1], h[-1][0]))
        if passes:
            out.append(' Its history (the load at every dump): ' +
                       '; '.join(passes) + '. The heap goes on spreading '
                       'below yield long after the fast flow.')
        out.append('')
    out.append('')
    out.append(prov(d, 'python benchmarks/wall_reference.py') + '\n')


def wall_viscosity(out):
    d = section(out, 'wall_viscosity', 'Wall viscosity',
                'wall_viscosity.py')
    if not d:
        return
    rows = d['rows']
    out.append('`python benchmarks/wall_viscosity.py`: each case with the '
               'viscosity of a fluid particle\'s pair with a solid one the '
               'harmonic mean with the law at the strain rate of the ghost '
               'velocities (`--wall-viscosity ghost`, the default) and the '
               'fluid particle\'s own (`fluid`; docs/theory.md, "Wall '
               'viscosity", S11b). The incline (the '
               'L-flow\'s material, h = 50 mm, periodic along the slope, '
               'from rest for 2 s) has the exact plug speed; its plug delta '
               '/ h sets the floor stress, h / delta times tau_y, and the '
               'yielded layer under the plug is (1 - delta / h) h / dx '
               'particles thick.\n')
    out.append('| delta / h | floor stress / tau_y | h / dx | yielded layer '
               '/ dx | ghost: plug speed error | ghost: profile RMS / plug '
               'speed | fluid: plug speed error | fluid: profile RMS / plug '
               'speed |')
    out.append('|---|---|---|---|---|---|---|---|')
    inc = [r for r in rows if r['scene'] == 'bingham_incline']
    keys = sorted({(r['delta_over_h'], r['h_over_dx']) for r in inc},
                  key=lambda k: (-k[0], k[1]))

    def cell(r, key):
        if r is None:
            return '-'
        if r['returncode'] != 0:
            return 'failed'
        return pct(r[key], 1)
    for dh, k in keys:
        pair = {r['wall_viscosity']: r for r in inc
                if r['delta_over_h'] == dh and r['h_over_dx'] == k}
        g, f = pair.get('ghost'), pair.get('fluid')
        out.append('| %g | %.3g | %d | %.3g | %s | %s | %s | %s |' % (
            dh, 1 / dh, k, (1 - dh) * k, cell(g, 'surface_error'),
            cell(g, 'profile_error'), cell(f, 'surface_error'),
            cell(f, 'profile_error')))
    out.append('')
    if d.get('orders'):
        out.append('Orders fitted through the three resolutions: ' +
                   '; '.join('delta / h = %g, %s: plug speed %s, profile %s'
                             % (o['delta_over_h'], o['wall_viscosity'],
                                g3(o['surface_error']),
                                g3(o['profile_error']))
                             for o in d['orders']) + '.\n')
    out.append('| scene | case | dx [mm] | measure | ghost | fluid |')
    out.append('|---|---|---|---|---|---|')

    def pair_of(scene, match):
        return {r['wall_viscosity']: r for r in rows
                if r['scene'] == scene and match(r)}

    def show(r, fmt):
        if r is None:
            return '-'
        if r['returncode'] != 0:
            return 'failed: %s' % r['error'][0]
        return fmt(r)
    for r0 in [r for r in rows if r['scene'] == 'bingham_poiseuille' and
               r['wall_viscosity'] == 'ghost']:
        pr = pair_of('bingham_poiseuille', lambda r: True)
        out.append('| bingham_poiseuille | defaults, H / dx = %s | %s | '
                   'profile RMS against the bi-viscosity solution | %s | '
                   '%s |' % (g3(r0.get('H_over_dx')), '-', *(
                       show(pr.get(w), lambda r: pct(r['profile_error']))
                       for w in ('ghost', 'fluid'))))
    for load, dx in sorted({(r['load'], r['dx']) for r in rows
                            if r['scene'] == 'bingham_heap'},
                           key=lambda k: (k[0], -k[1])):
        pr = pair_of('bingham_heap', lambda r: r['load'] == load and
                     r['dx'] == dx)
        out.append('| bingham_heap | load %g, %g s | %.3g | load at the '
                   'end; front / critical heap\'s - 1 | %s | %s |' % (
                       load, pr['ghost']['t_final'] if 'ghost' in pr and
                       pr['ghost']['returncode'] == 0 else 0, 1000 * dx, *(
                           show(pr.get(w), lambda r: '%.3f; %s' % (
                               r['load_final'], pct(r['runout_error'], 1)))
                           for w in ('ghost', 'fluid'))))
    for dx in sorted({r['dx'] for r in rows
                      if r['scene'] == 'bingham_collapse'}, reverse=True):
        pr = pair_of('bingham_collapse', lambda r: r['dx'] == dx)
        out.append('| bingham_collapse | defaults, to rest | %.3g | rest '
                   'position / lubrication - 1 | %s | %s |' % (
                       1000 * dx, *(show(pr.get(w), lambda r: pct(
                           r['rest'] / r['reference'] - 1, 1)
                           if r['stopped'] and r['rest'] else
                           'not at rest (front %s)' % pct(r['error'], 1))
                                   for w in ('ghost', 'fluid'))))
    for dx in sorted({r['dx'] for r in rows if r['scene'] == 'l_flow'},
                     reverse=True):
        pr = pair_of('l_flow', lambda r: r['dx'] == dx)
        out.append('| l_flow | defaults, to rest | %.3g | rest position '
                   '[mm]; the channel heap\'s load at the end | %s | %s |' % (
                       1000 * dx, *(show(pr.get(w), lambda r: (
                           '%.0f' % (1000 * r['rest'])
                           if r['stopped'] and r['rest'] else
                           'not at rest (last %.0f)' % (1000 * r['last'])) +
                           '; %s' % g3(r['load_final']))
                                    for w in ('ghost', 'fluid'))))
    out.append('')
    notes = []
    for w in ('ghost', 'fluid'):
        col = sorted((r for r in rows if r['scene'] == 'bingham_collapse' and
                      r['wall_viscosity'] == w and r['returncode'] == 0 and
                      r['stopped'] and r['rest']), key=lambda r: -r['dx'])
        if col:
            e = [r['rest'] / r['reference'] - 1 for r in col]
            notes.append('the collapse at rest, %s: %s to %s of lubrication '
                         'over dx = %s mm' % (
                             w, pct(min(e), 1), pct(max(e), 1), ', '.join(
                                 '%.3g' % (1000 * r['dx']) for r in col)))
        lf = sorted((r for r in rows if r['scene'] == 'l_flow' and
                     r['wall_viscosity'] == w and r['returncode'] == 0),
                    key=lambda r: -r['dx'])
        if lf:
            notes.append('the L-flow\'s rest position, %s: %s mm at dx = '
                         '%s mm' % (w, ', '.join(
                             '%.0f' % (1000 * r['rest'])
                             if r['stopped'] and r['rest'] else
                             'not at rest (%.0f at the end)'
                             % (1000 * r['last']) for r in lf),
                             ', '.join('%.3g' % (1000 * r['dx'])
                                       for r in lf)))
    if notes:
        out.append('In sum: ' + '; '.join(notes) + '. The floor holds a '
                   'layer near yield back with the wall\'s own viscosity '
                   '(the incline\'s plug at 0.85 and 0.7 of the depth); '
                   'with the fluid\'s, the plug speed overshoots by a few '
                   'per cent where the yielded layer is resolved (0.5 of '
                   'the depth), converging more slowly there.\n')
    out.append('![wall viscosity](figures/wall_viscosity.png)\n')
    out.append(prov(d, 'python benchmarks/wall_viscosity.py') + '\n')


def collapse(out):
    vb, cases = bingham_cases('collapse', 'Bingham column collapse', out)
    if not cases:
        return
    p = cases[0][1]['parameters']
    out.append('`isph-bingham run bingham_collapse` — a square column against '
               'a back wall that is a symmetry plane, on a no-slip floor, '
               'rho0 = %g, tau_y = %g Pa, eta_p = %g Pa s, semi-implicit '
               'viscous step, run until the front stops (speed below 1 mm/s '
               'over 0.2 s). Reference: 2D lubrication theory of the '
               'arrested layer, x_N = (3A / (2 sqrt(2B)))^(2/3), h = '
               'sqrt(2B (x_N - x)), B = tau_y / (rho0 g).\n'
               % (p['rho0'], p['tau_y'], p['eta_p']))
    out.append('| run | beta | dx [mm] | runout [m] | x_N [m] | vs x_N | '
               'stopped at [s] | surface RMS vs h(x) [mm] | height at the '
               'wall: computed / theory [mm] |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    for k, r in cases:
        q = r['parameters']
        out.append('| `%s` | %g | %g | %.3f | %.3f | %+.1f %% | %s | %.1f | '
                   '%.1f / %.1f |' % (
                       r['command'], q['beta'], 1000 * q['dx'], r['runout'],
                       r['runout_exact'], 100 * r['runout_error'],
                       g3(r['stop_time']) if r['stopped'] else 'not stopped',
                       1000 * r['shape_rms'], 1000 * r['height_at_wall'],
                       1000 * r['height_at_wall_exact']))
    bc = read_result('bingham_cost')
    rows = sorted((r for r in (bc or {}).get('rows', [])
                   if r.get('scene') == 'bingham_collapse' and 'error' in r),
                  key=lambda r: -r['dx'])
    if rows:
        out.append('\nResolution (`python benchmarks/bingham_cost.py`, the '
                   'default stiff plug):\n')
        out.append('| dx [mm] | runout error | stopped | time loop [s] |')
        out.append('|---|---|---|---|')
        for r in rows:
            out.append('| %g | %+.1f %% | %s | %.3g |' % (
                1000 * r['dx'], 100 * r['runout_error'], r.get('stopped'),
                r['run_time']))
        out.append('\n' + prov(bc, 'python benchmarks/bingham_cost.py'))
    out.append('\nLubrication theory is itself an approximation of order '
               'h / x_N here, so agreement within a few per cent at one '
               'resolution is no proof of convergence; the dx study above '
               'is the evidence. With beta = 0.5 the bi-viscosity "plug" is '
               'a fluid twice as viscous as the yielded material and the '
               'layer creeps on: the model at the paper\'s beta does not '
               'arrest.\n')
    out.append('![collapse stiff](figures/bingham_collapse_collapse_stiff.png)'
               '\n')
    out.append(prov(vb.get(cases[0][0]), 'python benchmarks/'
                    'validation_bingham.py') + '\n')


def collapse_dx_dt(out):
    d = section(out, 'collapse_dx_dt', 'Collapse in dx and dt together',
                'collapse_dx_dt.py')
    if not d:
        return
    out.append('`python benchmarks/collapse_dx_dt.py`: `isph-bingham run '
               'bingham_collapse --dx DX --timestep DT --surface-test T` '
               '(the collapse above, to the stop rule) at each dx, dt ceiling '
               'and free-surface test (docs/theory.md, "Free-surface test"); '
               'the rest position against the lubrication arrested state '
               'x_N.\n')
    runs = d['runs']
    out.append('| test | dx [mm] | %s | surface RMS vs h(x) at the smallest '
               'dt [mm] |' % ' | '.join('dt %g s' % t for t in d['dt']))
    out.append('|---' * (len(d['dt']) + 3) + '|')

    def at(t, dx, dt):
        return next(r for r in runs if r['surface_test'] == t and
                    r['dx'] == dx and r['dt'] == dt)
    for t in d['tests']:
        for dx in d['dx']:
            out.append('| %s | %g | %s | %.1f |' % (
                t, 1000 * dx, ' | '.join(
                    pct(at(t, dx, dt)['runout_error'], 1) +
                    ('' if at(t, dx, dt)['stopped'] else ' (not stopped)')
                    for dt in d['dt']),
                1000 * at(t, dx, d['dt'][-1])['shape_rms']))
    out.append('')
    lines = []
    for t in d['tests']:
        for dt in d['dt']:
            v = [at(t, dx, dt)['runout'] for dx in d['dx']]
            p = three_point_order(d['dx'], v)
            lines.append('%s test, dt %g s: %s; the two finest dx differ by '
                         '%.1f %% of x_N' % (
                             t, dt, 'order %.2f in dx' % p if p else
                             'no order in dx (not monotone)',
                             100 * abs(at(t, d['dx'][-1], dt)['runout_error'] -
                                       at(t, d['dx'][-2], dt)['runout_error'])))
        finest = [at(t, d['dx'][-1], q)['runout_error'] for q in d['dt']]
        lines.append('%s test at dx %g mm: the dt ceilings span %.1f %% of x_N'
                     % (t, 1000 * d['dx'][-1],
                        100 * (max(finest) - min(finest))))
    out.append('. '.join(lines) + '.\n')
    small, large = d['dt'][-1], d['dt'][0]
    out.append('At the smallest dt ceiling (%g s) the runout at dx = %g mm '
               'differs from x_N by %s with the density test and %s with the '
               'cut test; '
               'at the largest (%g s) the error goes from %s to %s (density) '
               'and from %s to %s (cut) as dx falls from %g to %g mm: a dt '
               'that serves a coarse dx is too large for a fine one.\n' % (
                   small, 1000 * d['dx'][-1],
                   pct(at('density', d['dx'][-1], small)['runout_error'], 1),
                   pct(at('cut', d['dx'][-1], small)['runout_error'], 1),
                   large,
                   pct(at('density', d['dx'][0], large)['runout_error'], 1),
                   pct(at('density', d['dx'][-1], large)['runout_error'], 1),
                   pct(at('cut', d['dx'][0], large)['runout_error'], 1),
                   pct(at('cut', d['dx'][-1], large)['runout_error'], 1),
                   1000 * d['dx'][0], 1000 * d['dx'][-1]))
    out.append('![collapse in dx and dt](figures/collapse_dx_dt.png)\n')
    out.append(prov(d, 'python benchmarks/collapse_dx_dt.py') + '\n')


def lubrication_rows(out, lubd, command):
    """The lubrication table of a collapse_lubrication JSON ``lubd`` (the
    default runs or a labelled variant) and what its finest dx shows."""
    lub = lubd['rows'] if lubd else []
    if lub:
        out.append('| set | tau_y, eta_p, rho0 | column a x b [m] | Re | h_N(0)/'
                   'x_N | t_N [s] | dx [mm] | h_N(0)/dx | particles | front at '
                   'the end / x_N - 1 | rest / x_N - 1 | band [mm] | shape | '
                   'at rest at [s] | steps | time loop [s] |')
        out.append('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|'
                   '---|---|')
    for r in lub:
        p = lubd['lubrication_sets'][r['set']]
        if r['returncode'] != 0:
            out.append('| %s | | | | | | %.3g | | | | failed: %s | | | | | |'
                       % (r['set'], 1000 * r['dx'], r['error']))
            continue
        band = r['runout_band']
        out.append('| %s | %g Pa, %g Pa s, %g | %g x %g | %.2f | %.3f | '
                   '%.3g | %.3g | %.1f | %s | %s | %s | %s | %s | %s | %d | '
                   '%.0f |'
                   % (r['set'], p['tau_y'], p['eta_p'], p['rho0'], p['a'],
                       p['b'], r['Re'], r['aspect'], r['t_N'], 1000 * r['dx'],
                       r['h_N0'] / r['dx'], r.get('n_fluid') or '-',
                       pct(r['runout_last'] / r['x_N'] - 1, 1),
                       pct(r['rest_error'], 1) if r['rest_error'] is not None
                       else 'moving at %.3g s' % r['t_final'],
                       '%.1f-%.1f' % (1000 * band[0], 1000 * band[1])
                       if band and r['stopped'] else '-',
                       pct(r['shape_error'], 1), g3(r['t_final']
                                                    if r['stopped'] else None),
                       r['steps'], r['run_time']))
    if not lub:
        out.append('(Not run yet: `python benchmarks/collapse_references.py '
                   '--only lubrication`.)\n')
    else:
        out.append('')
        out.append(prov(lubd, command) + '\n')
    finest = []
    for name in (lubd or {}).get('lubrication_sets', ()):
        rs = sorted((r for r in lub if r['set'] == name and
                     r['returncode'] == 0), key=lambda r: -r['dx'])
        if not rs:
            continue
        f = rs[-1]
        t, z = np.array(f['time']), np.array(f['front'])
        late = t >= t[-1] - 5.0
        speed = (z[-1] - z[late][0]) / max(t[-1] - t[late][0], 1e-12)
        order = three_point_order([r['dx'] for r in rs],
                                  [r['runout_last'] for r in rs]) \
            if len(rs) == 3 else None
        finest.append('%s %s (%s, %s; %s)' % (
            name, pct(f['runout_last'] / f['x_N'] - 1, 1),
            'at rest' if f['stopped'] else 'moving at %.2g mm/s over its '
            'last 5 s' % (1000 * speed),
            'h_N(0)/dx = %.1f' % (f['h_N0'] / f['dx']),
            'the last positions of the three dx converging at order %.2f'
            % order if order is not None else 'no power law of dx, of order '
            '0.1 to 8, through the last positions of the three dx'))
    if finest:
        out.append('At the finest dx the fronts end at ' + '; '.join(finest)
                   + ' of x_N.\n')
    text = []
    for name in (lubd or {}).get('lubrication_sets', ()):
        rs = sorted((r for r in lub if r['set'] == name and
                     r.get('rest_error') is not None), key=lambda r: -r['dx'])
        if len(rs) == 3:
            p = three_point_order([r['dx'] for r in rs],
                                  [r['runout_rest'] for r in rs])
            text.append('%s: %s at the finest dx%s' % (
                name, pct(rs[-1]['rest_error']),
                ', the rest position converging at order %.2f' % p
                if p is not None else ' (the three rest positions are not '
                'monotone in dx: no order)'))
    if text:
        out.append('; '.join(text) + '.\n')


def collapse_references(out):
    # two JSONs, so that either family can be rerun alone
    out.append('## Collapse against references it was not tuned to\n')
    lubd = read_result('collapse_lubrication')
    d = read_result('collapse_references')
    if not (lubd or d):
        out.append(STALE % 'python benchmarks/collapse_references.py')
        return
    out.append('`python benchmarks/collapse_references.py`. **Shallow '
               'viscous collapses against lubrication theory**: three '
               'materials and columns picked by the theory\'s conditions '
               '(Re = rho U H / eta_p < 1 with U = rho g H^2 / (3 eta_p); '
               'arrested height over runout h_N(0) / x_N < 0.1) and by one of '
               'cost, that they come to rest within the run (t_N = 3 eta_p '
               'x_N^2 / (2 rho g h_N(0)^3), the time a viscous current of the '
               'arrested thickness takes to spread to x_N, of some seconds: '
               'the script\'s docstring), the scene\'s defaults (symmetric '
               'back wall), each run to rest at three dx. "rest" is the rest '
               'position of the stop rule; "shape" the RMS of the final '
               'surface against sqrt(2 B (x_f - x)) over h_N(0).\n')
    lubrication_rows(out, lubd, 'python benchmarks/collapse_references.py')
    if not d:
        out.append(STALE % 'python benchmarks/collapse_references.py '
                   '--only openfoam')
        return
    out.append('**Where inertia matters: OpenFOAM interFoam** '
               '(benchmarks/reference/openfoam_collapse: Herschel-Bulkley n '
               '= 1, no-slip back wall, rho 2000, tau_y 100 Pa; case A eta_p '
               '2 Pa s, column 0.1 x 0.2 m, whose front stops at %.3f-%.3f m; '
               'case B eta_p 40 Pa s, column 0.1 x 0.1 m, not mesh-converged '
               'there). Ours with `--back-wall no-slip --tank-width 0.8`, '
               'front positions in m:\n' % tuple(d['openfoam_stop_A']))
    times = ('0.5', '1.0', '2.0', '4.0', '15.0')
    out.append('| case | run | %s | at rest (band) |'
               % ' | '.join('t = %s s' % T for T in times))
    out.append('|---|---|%s---|' % ('---|' * len(times)))
    for name in d['openfoam_sets']:
        for k, v in sorted(d['openfoam'].items()):
            if k.startswith(name + '_') and k.endswith('1e3k'):
                out.append('| %s | OpenFOAM %s | %s | - |' % (
                    name, k, ' | '.join(
                        '%.3f' % v['front_at'][T] if v['front_at'][T]
                        is not None else '-' for T in times)))
        for r in d['rows']:
            if r['family'] != 'openfoam' or r['set'] != name:
                continue
            if r['returncode'] != 0:
                out.append('| %s | ours dx %g mm | failed: %s |%s' % (
                    name, 1000 * r['dx'], r['error'], ' |' * len(times)))
                continue
            band = r['runout_band']
            out.append('| %s | ours dx %g mm | %s | %s |' % (
                name, 1000 * r['dx'], ' | '.join(
                    '%.3f' % r['front_at'][T] if r['front_at'][T]
                    is not None else '-' for T in times),
                '%.3f (%.3f-%.3f)' % (r['runout_final'], band[0], band[1])
                if r['stopped'] and band else 'moving at %.3g s'
                % r['t_final']))
    out.append('')
    out.append('![collapse references](figures/collapse_references.png)\n')
    out.append(prov(d, 'python benchmarks/collapse_references.py') + '\n')


def l_flow(out):
    vb = read_result('validation_bingham') or {}
    runs = [(k, vb.get(k)) for k in ('l_flow', 'l_flow_paper',
                                     'l_flow_newtonian')]
    runs = [(k, r) for k, r in runs if r and 'parameters' in r]
    out.append('## L-flow test: the default run and the paper\'s settings\n')
    if not runs:
        out.append(STALE % 'python benchmarks/validation_bingham.py l_flow '
                   'l_flow_paper l_flow_newtonian')
        return
    out.append('The paper\'s L-box: a hopper 100 mm wide filled to 500 mm, '
               'the gate at its foot removed at t = 0, a channel 150 mm high '
               'and 700 mm long, no-slip walls, the paper\'s material. Each '
               'column is one run; each runs until its front comes to rest or '
               'has stayed at the end wall for 0.2 s (docs/theory.md, '
               '"Arrest"), at the latest to its --tf. The third is the '
               'control: the default with no yield stress (`--tau-y 0`, a '
               'Newtonian fluid of viscosity eta_p), so that what the no-'
               'slip walls hold back alone is seen apart from what the yield '
               'stress holds.\n')
    out.append('| quantity | %s |' % ' | '.join('`%s`' % r['command']
                                                 for _, r in runs))
    out.append('|---|%s' % ('---|' * len(runs)))

    def line(name, f):
        out.append('| %s | %s |' % (name, ' | '.join(f(r) for _, r in runs)))
    line('particles, dx', lambda r: '%d, %.3g mm' % (
        r['n_fluid'], 1000 * r['parameters']['dx']))
    line('viscous step, beta', lambda r: '%s, %.3g' % (
        r['parameters']['viscous_step'], r['parameters']['beta']))
    line('dt [s]', lambda r: '%s to %s' % (g3(r['dt_min']), g3(r['dt_max'])))
    line('steps, time loop', lambda r: '%d, %.0f s' % (r['steps'],
                                                       r['run_time'] or 0))
    line('simulated time [s]', lambda r: '%.3g' % r['t_final'])
    line('front reaches the end of the channel', lambda r: (
        't = %.2f s' % r['end_wall_reached_time']
        if r['end_wall_reached_time'] is not None else 'no'))
    line('last L-flow value [mm]', lambda r: '%.0f' % (
        1000 * r.get('l_flow_last', r['l_flow_final'])))
    line('comes to rest at [mm] (band)', lambda r: '%.0f (%.0f-%.0f)' % (
        1000 * r['l_flow_final'], 1000 * r['l_flow_final_band'][0],
        1000 * r['l_flow_final_band'][1]) if r.get('stopped') and
        r['end_wall_reached_time'] is None else 'no')
    line('time to 500 mm [s]', lambda r: g3(r.get('time_to_500')))
    line('L-flow speed, 100 to 300 mm [m/s]', lambda r: g3(
        r.get('l_flow_speed')))
    line('2D arrested estimate (lubrication, same tau_y and area) [mm]',
         lambda r: '%.0f' % (1000 * r['lubrication_l_flow'])
         if r['lubrication_l_flow'] is not None else '- (no yield stress)')
    line('layers leading the front, in order of arrival',
         lambda r: ', then '.join(r['arrival_order']))
    line('share of the run each layer leads', lambda r: ', '.join(
        '%s %.0f %%' % (k, 100 * v)
        for k, v in r['front_lead_fraction'].items()))
    line('stagnation zone: particles of the hopper\'s lower corner that '
         'moved less than dx', lambda r: '%.2g m^2, %.1f %% of that region'
         % (r['stagnation_area'], 100 * r['stagnation_fraction_of_corner']))
    line('mean downward displacement, within 2 dx of the back wall / within '
         'dx of the hopper\'s centre line / all', lambda r: '%s / %s / %.0f '
         'mm' % ('%.0f mm' % (1000 * r['back_wall_mean_drop']),
                 '%.0f mm' % (1000 * r['centre_line_mean_drop'])
                 if r.get('centre_line_mean_drop') is not None else '-',
                 1000 * r['mean_drop']))
    line('particles outside the box', lambda r: '%d' % r['escaped'])
    out.append('')
    out.append('![L-flow snapshots](figures/l_flow_snapshots.png)')
    out.append('![L-flow pathlines](figures/l_flow_pathlines.png)')
    out.append('![L-flow value](figures/l_flow_value.png)\n')
    out.append('Displacement map (start positions by how far each particle '
               'moved; ringed: the stagnation zone) and end positions by '
               'starting layer, of the default run and of the Newtonian '
               'control:\n')
    out.append('![L-flow displacement](figures/l_flow_displacement.png)')
    out.append('![L-flow displacement, Newtonian control]'
               '(figures/l_flow_displacement_l_flow_newtonian.png)\n')
    out.append('The pictures are of the default run. The arrested estimate '
               'assumes a rigid plug; with the paper\'s beta = 0.5 the bi-'
               'viscosity plug is a fluid of twice the plastic viscosity and '
               'keeps flowing. '
               'The estimate ignores the channel roof, the material left on '
               'the hopper walls and inertia. The front position of a single '
               'run early on is chaotic (a change of p within the solver '
               'tolerance moves it), so early values are no robust '
               'observable.\n')
    for k, r in runs:
        out.append(prov(r, 'python benchmarks/validation_bingham.py %s' % k)
                   + '\n')


def l_flow_orders(d):
    """Sentences giving the order of the L-flow value at the last time
    in dx (the three finest resolutions), how the rest position moves
    over each refinement, the same with the dt ceiling scaled with dx,
    and the order in the dt ceiling (differences from the smallest)."""
    T = str(d['times'][-1])
    dxr = sorted((r for r in d['rows'] if r['kind'] == 'dx'),
                 key=lambda r: -r['dx'])
    text = []
    fine = dxr[-3:]
    if len(fine) == 3 and all(r['l_flow_at'][T] for r in fine):
        p = three_point_order([r['dx'] for r in fine],
                              [r['l_flow_at'][T] for r in fine])
        text.append('In dx the value at %s s %s (fitted through the %s).'
                    % (T, 'converges at order %.2f' % p if p is not None
                       else 'fits no order', 'three resolutions'
                       if len(dxr) == 3 else 'three finest resolutions'))
    if len(dxr) >= 3 and all(r['stopped'] for r in dxr):
        text.append(rest_trend(dxr, 'The rest position'))
        scaled = {r['dx']: r for r in d['rows'] if r['kind'] == 'dx_dt'}
        pairs = [(r, scaled[r['dx']]) for r in dxr if r['dx'] in scaled]
        if pairs and all(q['stopped'] for _, q in pairs):
            text.append(
                'With the dt ceiling scaled with dx (the same step in units '
                'of dx at every resolution) the run ends at %s, against %s '
                'with the fixed ceiling, at dx = %s mm.'
                % (' / '.join(end(q) for _, q in pairs),
                   ' / '.join(end(r) for r, _ in pairs),
                   ' / '.join(g3(1000 * r['dx']) for r, _ in pairs)))
    dtr = [r for r in d['rows'] if r['kind'] == 'dt' and r['diff'][T]]
    dtr += [d['cases'][d['default']]]
    ref = [r for r in d['rows'] if r['kind'] == 'dt' and
           r['label'] == dtr[0]['reference']]
    if ref:
        pts = [(r['dt_max'], abs(r['l_flow_at'][T] /
                                 ref[0]['l_flow_at'][T] - 1))
               for r in dtr if r['dt_max'] > ref[0]['dt_max']]
        if len(pts) >= 2:
            text.append('In the dt ceiling its difference from the smallest '
                        'dt grows at order %.2f.' % fitted_order(
                            [q[0] for q in pts], [q[1] for q in pts]))
    return ' '.join(text)


def end(r):
    """Where a run ended: its rest position in mm, or 'the end wall'."""
    if r.get('end_wall_reached_time') is not None:
        return 'the end wall'
    return '%.0f mm' % (1000 * r['l_flow_final'])


def rest_trend(dxr, what):
    """One sentence: how the end of runs at decreasing dx (``dxr``, all
    ended) moves over each refinement, and the order through the three
    finest if all three came to rest short of the end wall."""
    steps = []
    for a, b in zip(dxr[:-1], dxr[1:]):
        if b.get('end_wall_reached_time') is not None:
            how = 'to the end wall'
        else:
            how = 'by %+.1f %%' % (100 * (b['l_flow_final'] /
                                          a['l_flow_final'] - 1))
        steps.append('from %s to %s mm %s' % (g3(1000 * a['dx']),
                                               g3(1000 * b['dx']), how))
    fine = dxr[-3:]
    out = '%s, over each refinement: %s' % (what, ', '.join(steps))
    if any(r.get('end_wall_reached_time') is not None for r in fine):
        return out + '; the finest reaches the end wall: it is not ' \
            'converging in dx at these resolutions.'
    p = three_point_order([r['dx'] for r in fine],
                          [r['l_flow_final'] for r in fine])
    return out + ('; that is order %.2f through the three finest.' % p
                  if p is not None else '; no order fits (a converging '
                  'series moves less over the smaller refinement): it is '
                  'not converging in dx at these resolutions.')


def l_flow_converged(out):
    d = section(out, 'lflow_convergence',
                'L-flow test: convergence of the default settings',
                'lflow_convergence.py')
    if not d:
        return
    convergence_table(out, d)
    out.append('\nThe time to 500 mm converges worst: the front passes 500 '
               'mm slowly, so a small change of its position is a large '
               'change of that time. Early front positions of single runs '
               'scatter by about a percent (a change of p within the solver '
               'tolerance moves them), so differences of that size at 2 s '
               'are not a trend. The dt ceilings below the default run for '
               '%s s only, for their cost.\n'
               % g3(min(r['t_final'] for r in d['rows']
                        if r['kind'] == 'dt')))
    creep(out)
    out.append('![L-flow convergence](figures/lflow_convergence.png)\n')
    out.append(prov(d, 'python benchmarks/lflow_convergence.py') + '\n')
    c = read_result('lflow_convergence_surfacecut')
    if c:
        out.append('### Convergence with the cut free-surface test\n')
        out.append('`python benchmarks/lflow_convergence.py --surface-test '
                   'cut --no-paper`: every case above with `--surface-test '
                   'cut` (docs/theory.md, "Free-surface test").\n')
        convergence_table(out, c)
        out.append('')
        out.append(rest_comparison(d, 'the density test') + ' ' +
                   rest_comparison(c, 'the cut test') + '\n')
        out.append('![L-flow convergence, cut test](figures/'
                   'lflow_convergence_surfacecut.png)\n')
        out.append(prov(c, 'python benchmarks/lflow_convergence.py '
                        '--surface-test cut') + '\n')
    v = read_result('lflow_convergence_ramp_extrapolate')
    if v:
        out.append('### Convergence with the free surface blended and the '
                   'walls\' velocity extrapolated\n')
        out.append('`%s`: every case above with `%s` (docs/theory.md, '
                   '"Blended free surface").\n'
                   % (v['provenance']['command'], v['options']))
        convergence_table(out, v)
        out.append('')
        out.append(rest_comparison(d, 'the defaults') + ' ' +
                   rest_comparison(v, 'the blend and the extrapolated '
                                   'walls') + '\n')
        out.append('![L-flow convergence, blend and extrapolated walls]'
                   '(figures/lflow_convergence_ramp_extrapolate.png)\n')
        out.append(prov(v, v['provenance']['command']) + '\n')


def rest_comparison(d, name):
    """One sentence: which of an lflow_convergence result's dx and
    regularisation runs came to rest, and how far apart those at rest are
    (the targets: 2 % between the two finest dx and the two stiffest
    regularisations)."""
    rows = d['rows']
    dx = [r for r in rows if r['kind'] == 'dx']
    stiff = [r for r in rows if r['kind'] == 'regularisation' and
             r['factor'] < 1]
    def resting(r):
        return r['stopped'] and r.get('end_wall_reached_time') is None
    at_rest = [r['label'] for r in dx + stiff if resting(r)]
    out = 'With %s, at rest by the end: %s' % (
        name, ', '.join(at_rest) if at_rest else 'none of these')
    default = next(r for r in dx if r['label'] == d['default'])
    pairs = [(dx[-2], dx[-1], 'the two finest dx'),
             (default, stiff[0] if stiff else None,
              'the two stiffest gamma_c')]
    parts = []
    for one, other, what in pairs:
        if other is None:
            continue
        wall = [r['label'] for r in (one, other)
                if r.get('end_wall_reached_time') is not None]
        if wall:
            parts.append('of %s, %s reaches the end wall' % (
                what, ' and '.join(wall)))
        elif resting(other) and resting(one):
            parts.append('%s differ by %.1f %%' % (what, 100 * abs(
                one['l_flow_final'] / other['l_flow_final'] - 1)))
    return out + ('; ' + ', '.join(parts) if parts else '') + '.'


def convergence_table(out, d):
    """The table of an lflow_convergence result, and the orders it
    gives."""
    out.append('The default run (`isph-bingham run l_flow`: implicit viscous '
               'step, the regularisation from the fill height (docs/'
               'theory.md, S15), dt adaptive up to a ceiling) at the paper\'s '
               'material, against dx, the critical strain rate gamma_c and '
               'the dt ceiling, and the paper\'s settings (`--paper`). '
               'L-flow values in mm; "diff" is relative to the reference '
               'named (the finest dx, the default regularisation, the '
               'smallest dt) at the same time. The default is `%s`.\n'
               % d['default'])
    times = [str(t) for t in d['times']]
    out.append('| case | beta | largest dt [s] | %s | to 500 mm [s] | '
               'L-flow speed [m/s] | at rest [mm] (band) | run ends [s] | '
               'steps | time loop [s] | reference | %s | diff, at rest |'
               % (' | '.join('t = %s s' % t for t in times),
                  ' | '.join('diff, %s s' % t for t in times)))
    out.append('|---|---|---|%s---|---|---|---|---|---|---|%s---|' % (
        '---|' * len(times), '---|' * len(times)))
    for r in d['rows']:
        at = r['l_flow_at']
        own = r['reference'] == r['label']
        out.append('| %s | %.3g | %s | %s | %s | %s | %s | %.3g | %d | %.0f '
                   '| %s | %s | %s |'
                   % (r['label'], r['beta'], g3(r['dt_max']), ' | '.join(
                       '%.0f' % (1000 * at[t]) if at[t] is not None else '-'
                       for t in times), g3(r['time_to_500']),
                      g3(r['l_flow_speed']), rest(r), r['t_final'],
                      r['steps'], r['run_time'], '-' if own else
                      r['reference'], ' | '.join(
                          pct(r['diff'][t]) if r['diff'][t] is not None and
                          not own else '-' for t in times),
                      pct(r['diff_final']) if r.get('diff_final') is not None
                      and not own else '-'))
    for r in d.get('failed', ()):
        cells = ([r['label'], '', ''] + [''] * len(times) +
                 ['', '', 'failed: ' + r['error']] + [''] * 4 +
                 [''] * len(times) + [''])
        out.append('| ' + ' | '.join(cells) + ' |')
    if 'steps_per_second_ratio' in d:
        out.append('\nThe paper\'s settings take %.1fx more steps per '
                   'simulated second than the default.'
                   % d['steps_per_second_ratio'])
    orders = l_flow_orders(d)
    if orders:
        out.append('\n' + orders)


def rest(r):
    """'final (low-high)' in mm for a run that came to rest, 'end wall'
    or '-' (still moving at its --tf)."""
    if r.get('end_wall_reached_time') is not None:
        return 'end wall at %.2f s' % r['end_wall_reached_time']
    if not r.get('stopped') or not r.get('l_flow_final_band'):
        return '-'
    lo, hi = r['l_flow_final_band']
    return '%.0f (%.0f-%.0f)' % (1000 * r['l_flow_final'], 1000 * lo,
                                 1000 * hi)


def dt_relax(out):
    d = section(out, 'lflow_dt_relax',
                'L-flow against dt and the density relaxation',
                'lflow_dt_relax.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_dt_relax.py`: the default L-flow for '
               '10 s at each dt ceiling, with the density part of the PPE '
               'source weighted per step (the L-flow\'s gamma = 0.015: a '
               'correction time dt / gamma) or by a fixed relaxation time '
               't_c (gamma_eff = dt / t_c; docs/theory.md, S7a). L-flow '
               'values in mm.\n')
    times = [str(t) for t in d['times']]
    out.append('| density relaxation | largest dt [s] | %s | to 500 mm [s] | '
               'steps | time loop [s] | particles outside |'
               % ' | '.join('t = %s s' % t for t in times))
    out.append('|---|---|%s---|---|---|---|' % ('---|' * len(times)))
    for r in d['rows']:
        out.append('| %s | %s | %s | %s | %d | %.0f | %d |' % (
            r['relaxation'], g3(r['dt_max']), ' | '.join(
                '%.0f' % (1000 * r['l_flow_at'][t]) for t in times),
            g3(r['time_to_500']), r['steps'], r['run_time'], r['escaped']))
    out.append('')
    out.append('![L-flow against dt](figures/lflow_dt_relax.png)\n')
    out.append(prov(d, 'python benchmarks/lflow_dt_relax.py') + '\n')


def late_dt(out):
    d = section(out, 'lflow_late_dt', 'L-flow: a larger step once the front '
                'has slowed', 'lflow_late_dt.py')
    if not d:
        return
    late_dt_one(out, d, 'lflow_late_dt')
    for start in (3, 5):
        name = 'lflow_late_dt_from%g' % start
        e = read_result(name)
        if e:
            out.append('### The same from %g s\n' % start)
            late_dt_one(out, e, name)


def late_dt_one(out, d, name):
    """The table of one lflow_late_dt result (``name``: its figure's)."""
    out.append('`python benchmarks/lflow_late_dt.py`: the default L-flow run '
               'to %g s (`%s`, %d steps, the front at %.0f mm), then '
               'continued from that state (`--restart-file`) at each dt '
               'ceiling to rest or to --tf. The 2 ms row is the default run '
               'itself: a restart reproduces it to the bit. L-flow values '
               'in mm; the band is that of the arrested estimate.\n' % (
                   d['start'], d['base_command'], d['base_steps'],
                   1000 * d['l_flow_at_start']))
    times = [str(t) for t in d['times']]
    out.append('| dt ceiling after %g s [s] | %s | final (band) | at rest '
               '| t_final [s] | steps after %g s |'
               % (d['start'], ' | '.join('t = %s s' % t for t in times),
                  d['start']))
    out.append('|---|%s---|---|---|---|' % ('---|' * len(times)))
    for r in d['rows']:
        at = ['-' if r['l_flow_at'][t] is None else
              '%.0f' % (1000 * r['l_flow_at'][t]) for t in times]
        final = 'none: %s' % r['arrest_law'] if not r['l_flow_band'] \
            else '%.0f (%.0f-%.0f)' % ((1000 * r['l_flow_final'],) + tuple(
                1000 * v for v in r['l_flow_band']))
        cap = '' if r['dt_max'] >= 0.999 * r['ceiling'] else \
            ' (%.3g: the body-force limit)' % r['dt_max']
        out.append('| %g%s | %s | %s | %s | %.1f | %d |'
                   % (r['ceiling'], cap, ' | '.join(at), final,
                      'yes' if r['stopped'] else 'no',
                      r['t_final'], r['steps_after']))
    ref = d['rows'][0]
    for r in d['rows'][1:]:
        change = r['l_flow_last'] / ref['l_flow_last'] - 1
        out.append('\nWith the ceiling at %g ms after %g s the front ends %s '
                   '%s the default run\'s (%.0f against %.0f mm), %s.'
                   % (1000 * r['ceiling'], d['start'], pct(abs(change), 1),
                      'beyond' if change >= 0 else 'short of',
                      1000 * r['l_flow_last'], 1000 * ref['l_flow_last'],
                      'at rest after %d steps against %d' % (
                          r['steps_after'], ref['steps_after'])
                      if r['stopped'] else 'still moving at %.1f s'
                      % r['t_final']))
    out.append('')
    out.append('![L-flow continued at larger steps](figures/%s.png)\n'
               % name)
    out.append(prov(d, 'python benchmarks/lflow_late_dt.py') + '\n')


def small_dt(out):
    d = section(out, 'small_dt', 'L-flow and collapse down to small time '
                'steps', 'small_dt.py')
    if not d:
        return
    out.append('`python benchmarks/small_dt.py`: the default L-flow for 3 s '
               'at each dt ceiling (the adaptive step stays at the ceiling '
               'here), and the default collapse. The velocity noise is the '
               'RMS of each particle\'s velocity minus the mean over its '
               'neighbours within 2h, over the mean of that smoothed speed, '
               'at 3 s.\n')
    small_dt_tables(d, out)
    out.append('![small dt](figures/small_dt.png)\n')
    out.append(prov(d, 'python benchmarks/small_dt.py') + '\n')
    base = {r['dt']: r for r in d['l_flow']}
    for name, title, flag, what, conclusion in SMALL_DT_VARIANTS:
        v = read_result(name)
        if v:
            small_dt_variant(out, v, base, name, title, flag, what,
                             conclusion)
    below = read_result('small_dt_below')
    if below:
        small_dt_below(out, below)


def small_dt_below(out, d):
    """The default L-flow at the steps below the one where the projection
    stops feeding the strain-rate floor (section "L-flow: the strain rate
    one step adds"): its spread over those dt at each time."""
    out.append('### Below the step where the projection stops feeding the '
               'floor\n')
    dts = [r['dt'] for r in d['l_flow']]
    out.append('`python benchmarks/small_dt.py --label below`: the default '
               'L-flow at dt = %s s, all below the steepest fall of what the '
               'projection adds in "L-flow: the strain rate one step adds".'
               '\n' % ', '.join('%g' % t for t in dts))
    small_dt_tables(d, out)
    text = []
    for T in d['times']:
        z = np.array([r['l_flow_at'][str(T)] for r in d['l_flow']])
        steps = np.diff(z)
        trend = 'falling at every smaller dt' if (steps < 0).all() else \
            'rising at every smaller dt' if (steps > 0).all() else \
            'with no monotone trend'
        text.append('at %s s %.0f-%.0f mm, a spread of %.1f %% of their mean, '
                    '%s' % (T, 1000 * z.min(), 1000 * z.max(),
                            100 * (z.max() - z.min()) / z.mean(), trend))
    out.append('Over these dt the L-flow value lies ' + '; '.join(text) +
               '.\n')
    out.append('![below](figures/small_dt_below.png)\n')
    out.append(prov(d, 'python benchmarks/small_dt.py --label below') + '\n')


#: the small_dt runs repeated with one option added: (result, title, the
#: benchmark's flag, what it adds to every run, what the comparison shows)
SMALL_DT_VARIANTS = (
    ('small_dt_stress', 'The same with the coupled full stress',
     '--operator stress', '`--viscous-operator stress` (S8c)',
     'The full stress moves the front by about as much as a fourfold '
     'change of dt does, and leaves the dt dependence in place.'),
    ('small_dt_picard', 'The same with the viscosity iterated within the '
     'step', '--picard %(viscosity_iterations)d',
     '`--viscosity-iterations %(viscosity_iterations)d` (eta_eff taken '
     'again from each viscous solve\'s velocities, docs/theory.md)',
     'Iterating the viscosity moves the front by a few mm and leaves the '
     'dt dependence in place. Near the yield stress the iteration '
     'contracts slowly (docs/theory.md): where the mean number of solves '
     'is close to the cap, most steps ended at the cap, not at the '
     'tolerance, so this bounds what a partial iteration does.'),
    ('small_dt_ppetol', 'The same with the PPE solved tighter',
     '--ppe-tol %(ppe_tol)g', '`--ppe-tol %(ppe_tol)g` (the default is '
     '1e-6)', 'The PPE\'s tolerance is not what moves the L-flow front '
     'as dt shrinks. In the collapse (the default runs in the table '
     'above) a tighter PPE leaves the runout where it was at both steps: '
     'there too it does not remove the dependence.'),
    ('small_dt_beta0.5', 'A soft plug: beta = 0.5',
     '--beta %(beta)g', '`--beta %(beta)g` (a plug of viscosity eta_p / '
     'beta = 2 eta_p, the paper\'s ratio, instead of the regularisation '
     'from the scene\'s scales)', None),
    ('small_dt_beta0.01', 'A stiffer plug: beta = 0.01',
     '--beta %(beta)g', '`--beta %(beta)g` (a plug of viscosity 100 eta_p)',
     None),
    ('small_dt_shift6', 'With particle shifting',
     '--shift %(shift)g', '`--shift %(shift)g` (Fickian particle shifting, '
     'dr = -A h |u| dt grad C, docs/theory.md; off by default)',
     'Shifting moves the L-flow front, leaves its spread over dt at 2 s '
     'about as it was and cuts it at 3 s to less than half, and sends the '
     'collapse far beyond its arrested state: it is no fix, but the '
     'particles\' arrangement takes part in the dependence.'),
    ('small_dt_surfacecut', 'The same with the cut free-surface test',
     '--surface-test cut', '`--surface-test cut` (a particle whose kernel '
     'support is not cut stays interior, docs/theory.md "Free-surface '
     'test")', None),
    ('small_dt_ramp0.03', 'The same with the free surface blended',
     '--surface-ramp %(surface_ramp)g', '`--surface-ramp %(surface_ramp)g` '
     '(a flagged fluid particle keeps its PPE row with a penalty that '
     'takes p to 0 across n*/n0 from beta_s to beta_s - %(surface_ramp)g, '
     'docs/theory.md "Blended free surface")', None),
    ('small_dt_coupled', 'The step solved to convergence in the pressure',
     '--coupled', '`%(coupled_options)s` (the viscous solve and the '
     'projection repeated from the step\'s state, each viscous solve loaded '
     'with the pressure acceleration the pass before found, Anderson-mixed, '
     'until a pass finds the load it was given; eta_eff lagged from the '
     'step\'s start)', None),
    ('small_dt_coupledeta', 'The step solved to convergence',
     '--coupled --coupled-viscosity', '`%(coupled_options)s` (as in the '
     'section before, with eta_eff and the walls\' ghost velocities taken '
     'in each pass from the last pass\'s end of step: the step implicit in '
     'the pressure, the viscosity and the walls together)', None),
    ('small_dt_tau0', 'The Newtonian control: no yield stress',
     '--tau-y 0', '`--tau-y 0` (a Newtonian fluid of viscosity eta_p in the '
     'same box)', None),
    ('small_dt_tau0_eta500', 'A Newtonian fluid as stiff as the Bingham '
     'runs', '--tau-y 0 --eta-p %(eta_p)g', '`--tau-y 0 --eta-p %(eta_p)g` '
     '(a Newtonian fluid of about the default runs\' effective viscosity '
     'at 3 s, eta_p + tau_y over their median strain rate in the first '
     'table: the same diffusion number of the implicit step, without a '
     'yield stress)', None),
)


def lflow_cfl(out):
    d = section(out, 'lflow_cfl', 'L-flow: the time step from the speeds',
                'lflow_cfl.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_cfl.py`: the default L-flow (dt '
               'adaptive up to the 2 ms ceiling) against runs whose ceiling '
               'is the body-force limit (`--timestep %g`, which that limit '
               'caps) and whose step follows `--cfl C` h / max|u| wherever '
               'that is smaller, each to rest or to 40 s. L-flow values in '
               'mm.\n' % d['ceiling'])
    out.append('| run | %s | time to 500 mm [s] | final [mm] (band) | at '
               'rest | run ends [s] | steps | time loop [s] | dt [s] | '
               'largest volume error |' % ' | '.join(
                   't = %g s' % t for t in d['times']))
    out.append('|---|%s---|---|---|---|---|---|---|---|' %
               ('---|' * len(d['times'])))
    for r in d['rows']:
        if r['returncode'] != 0:
            out.append('| %s | %s | - | failed: %s | %s |' % (
                r['label'], ' | '.join('-' for _ in d['times']), r['error'],
                ' | '.join('-' for _ in range(6))))
            continue
        band = r['band']
        out.append('| %s | %s | %s | %.0f%s | %s | %.3g | %d | %.0f | %.2g '
                   'to %.2g | %s |' % (
                       r['label'], ' | '.join(
                           '%.0f' % (1000 * r['l_flow_at'][str(t)])
                           if r['l_flow_at'].get(str(t)) is not None else '-'
                           for t in d['times']),
                       g3(r['time_to_500']), 1000 * r['l_flow_final'],
                       ' (%.0f-%.0f)' % (1000 * band[0], 1000 * band[1])
                       if band else '', 'yes' if r['stopped'] else 'no',
                       r['t_final'], r['steps'], r['run_time'], r['dt_min'],
                       r['dt_max'], pct(r['volume_error_max'], 1)))
    failed = [r['label'] for r in d['rows'] if r['returncode'] != 0]
    moving = [r for r in d['rows'][1:]
              if r['returncode'] == 0 and not r['stopped']]
    out.append('')
    if failed or moving:
        out.append('With the step from the speeds %s. The largest speeds '
                   'once the flow has slowed are loose particles dropping '
                   'through the emptied hopper at most of the free-fall '
                   'speed ("L-flow: the largest speeds"), and a step that '
                   'follows them falls with each drop; the 2 ms ceiling '
                   'stays the default.\n' % '; '.join(
                       (['%s fail%s' % (', '.join(failed),
                                        's' if len(failed) == 1 else '')]
                        if failed else []) +
                       ['%s does not come to rest (its front at %.0f mm at '
                        '%.3g s, its step down to %.2g s, its volume error '
                        'up to %s)' % (r['label'], 1000 * r['l_flow_final'],
                                       r['t_final'], r['dt_min'],
                                       pct(r['volume_error_max'], 1))
                        for r in moving]))
    out.append('![L-flow, step from the speeds](figures/lflow_cfl.png)\n')
    out.append(prov(d, 'python benchmarks/lflow_cfl.py') + '\n')


def lflow_spikes(out):
    d = section(out, 'lflow_spikes', 'L-flow: the largest speeds',
                'lflow_spikes.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_spikes.py`: `%s`, with a hook at '
               'the start of every step. From t = %g s a step whose fastest '
               'particle moves faster than %g m/s and %g times the median '
               'speed is a spike; %d of the %d steps from %g to %g s are. '
               'Each particle that carries spikes, with its fewest fluid '
               'neighbours and most solid neighbours within 2h over them, '
               'and its peak speed against the free-fall speed sqrt(u0^2 + '
               '2 g dy) from its first spike over the drop dy since:\n' % (
                   d['run'], d['t0'], d['speed_threshold'],
                   d['median_ratio'], d['spike_steps'], d['steps_after_t0'],
                   d['t0'], d['tf']))
    out.append('| particle | spikes | from t [s] | to t [s] | x [mm] | y, '
               'first to lowest [mm] | peak speed [m/s] | free fall [m/s] | '
               'fewest fluid neighbours | most solid neighbours | on the '
               'free surface | %s |' % ' | '.join(
                   '%g s before: x, y [mm]; fluid / solid neighbours' % b
                   for b in d['before']))
    out.append('|---|---|---|---|---|---|---|---|---|---|---|%s' %
               ('---|' * len(d['before'])))
    for c in d['carriers']:
        out.append('| %d | %d | %.3f | %.3f | %.0f | %.0f to %.0f | %.2f | '
                   '%.2f | %d | %d | %s | %s |' % (
                       c['uid'], c['spikes'], c['t_first'], c['t_last'],
                       1000 * c['x'], 1000 * c['y_first'],
                       1000 * c['y_lowest'], c['peak_speed'],
                       c['free_fall_speed'], c['fewest_fluid_neighbours'],
                       c['most_solid_neighbours'],
                       'always' if c['all_on_surface'] else 'not always',
                       ' | '.join('-' if b is None else
                                  '%.0f, %.0f; %d / %d' % (
                                      1000 * b['x'], 1000 * b['y'],
                                      b['fluid'], b['solid'])
                                  for b in c['before'])))
    out.append('\nThe yield stress holds a strand hanging under its own '
               'weight up to tau_y / (rho0 g) = %.1f mm long; the particle '
               'spacing is dx = %.2f mm.\n' % (1000 * d['yield_film'],
                                               1000 * d['dx']))
    out.append(prov(d, 'python benchmarks/lflow_spikes.py') + '\n')
    others = [e for e in (read_result('lflow_spikes_dx%g' % mm)
                          for mm in (6.25, 12.5)) if e]
    if not others:
        return
    out.append('The same at other dx (`--dx`), against tau_y / (rho0 g):\n')
    out.append('| dx [mm] | dx / (tau_y / (rho0 g)) | spike steps, %g to '
               '%g s | particles carrying them | largest peak speed over '
               'its free-fall speed |' % (d['t0'], d['tf']))
    out.append('|---|---|---|---|---|')
    for e in sorted([d] + others, key=lambda e: e['dx']):
        ratio = max((c['peak_speed'] / c['free_fall_speed']
                     for c in e['carriers']), default=None)
        out.append('| %.2f | %.2f | %d of %d | %d | %s |' % (
            1000 * e['dx'], e['dx'] / e['yield_film'], e['spike_steps'],
            e['steps_after_t0'], len(e['carriers']), g3(ratio)))
    out.append('')
    for e in others:
        out.append(prov(e, e['provenance']['command']) + '\n')


def converged_step(out):
    d = section(out, 'lflow_converged_step', 'L-flow to rest with the step '
                'solved to convergence', 'lflow_converged_step.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_converged_step.py`: the default '
               'L-flow at a fixed dt to rest or to 40 s, with each step '
               'solved to convergence in the pressure (`%s`, eta_eff lagged; '
               'section "The step solved to convergence in the pressure") '
               'and with the default step. L-flow values in mm.\n'
               % d['coupled_options'])
    out.append('| dt [s] | step | %s | time to 500 mm [s] | final [mm] '
               '(band) | at rest | run ends [s] | steps | viscous solves '
               'per step | time loop [s] |' % ' | '.join(
                   't = %g s' % t for t in d['times']))
    out.append('|---|---|%s---|---|---|---|---|---|---|' %
               ('---|' * len(d['times'])))
    for r in d['rows']:
        if r['returncode'] != 0:
            out.append('| %g | %s | %s | - | failed: %s | - | - | - | - | '
                       '- |' % (r['dt'], r['step'], ' | '.join(
                           '-' for _ in d['times']), r['error']))
            continue
        band = r['band']
        out.append('| %g | %s | %s | %s | %.0f%s | %s | %.3g | %d | %.1f | '
                   '%.0f |' % (
                       r['dt'], r['step'], ' | '.join(
                           '-' if r['l_flow_at'].get(str(t)) is None else
                           '%.0f' % (1000 * r['l_flow_at'][str(t)])
                           for t in d['times']),
                       g3(r['time_to_500']), 1000 * r['l_flow_final'],
                       ' (%.0f-%.0f)' % (1000 * band[0], 1000 * band[1])
                       if band else '', 'yes' if r['stopped'] else 'no',
                       r['t_final'], r['steps'], r['solves_per_step'],
                       r['run_time']))
    by = {(r['dt'], r['step']): r for r in d['rows']
          if r['returncode'] == 0}
    dts = sorted({r['dt'] for r in d['rows']})
    lines = []
    for step in ('converged', 'default'):
        got = [by[(dt, step)] for dt in dts if (dt, step) in by]
        if got and not any(r['stopped'] for r in got):
            lines.append('with the %s step no run comes to rest by the end '
                         'of the run' % step)
        if len(got) >= 2 and all(r['stopped'] for r in got):
            lines.append('with the %s step the final value moves by %+.1f %% '
                         'from dt = %g to %g s' % (
                             step, 100 * (got[0]['l_flow_final'] /
                                          got[-1]['l_flow_final'] - 1),
                             got[-1]['dt'], got[0]['dt']))
    if lines:
        out.append('\n' + '; '.join(lines).capitalize() + '.')
    out.append('')
    out.append(prov(d, 'python benchmarks/lflow_converged_step.py') + '\n')


def lflow_surface(out):
    d = section(out, 'lflow_surface', 'L-flow: the free surface blended, '
                'the wall velocity extrapolated', 'lflow_surface.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_surface.py`: the L-flow at the '
               'paper\'s material at a fixed dt, to rest or to 40 s, with '
               'the defaults and with each of: the free surface blended over '
               'a band of n*/n0 below beta_s (`--surface-ramp`, '
               'docs/theory.md "Blended free surface"), the walls\' ghost '
               'velocity extrapolated through the wall surface '
               '(`--wall-velocity extrapolate`), and both. L-flow values in '
               'mm.\n')
    out.append('| variant | options | dt [s] | %s | final [mm] (band) | at '
               'rest | run ends [s] | steps | arrival order |' % ' | '.join(
                   't = %g s' % t for t in d['times']))
    out.append('|---|---|---|%s---|---|---|---|---|' %
               ('---|' * len(d['times'])))
    for r in d['rows']:
        opts = '`%s`' % d['variants'][r['variant']] \
            if d['variants'][r['variant']] else '-'
        if r['returncode'] != 0:
            out.append('| %s | %s | %g | %s | failed: %s | - | - | - | - |'
                       % (r['variant'], opts, r['dt'], ' | '.join(
                           '-' for _ in d['times']), r['error']))
            continue
        band = r['band']
        out.append('| %s | %s | %g | %s | %.0f%s | %s | %.3g | %d | %s |' % (
            r['variant'], opts, r['dt'], ' | '.join(
                '-' if r['l_flow_at'].get(str(t)) is None else
                '%.0f' % (1000 * r['l_flow_at'][str(t)]) for t in d['times']),
            1000 * r['l_flow_final'],
            ' (%.0f-%.0f)' % (1000 * band[0], 1000 * band[1]) if band else '',
            'yes' if r['stopped'] else 'no', r['t_final'], r['steps'],
            ', '.join(r['arrival_order'])))
    lines = []
    for name in dict.fromkeys(r['variant'] for r in d['rows']):
        got = sorted((r for r in d['rows'] if r['variant'] == name and
                      r['returncode'] == 0), key=lambda r: r['dt'])
        if len(got) < 2:
            continue
        fin = [r['l_flow_final'] for r in got]
        at3 = [r['l_flow_at']['3.0'] for r in got]
        lines.append('%s: the final values span %s and the values at 3 s '
                     '%s of the smallest dt\'s over dt = %g-%g s' % (
                         name, pct(max(fin) / fin[0] - min(fin) / fin[0], 1),
                         pct(max(at3) / at3[0] - min(at3) / at3[0], 1),
                         got[0]['dt'], got[-1]['dt']))
    if lines:
        out.append('\n' + '; '.join(lines) + '.')
    out.append('')
    out.append('![L-flow surface variants](figures/lflow_surface.png)\n')
    out.append(prov(d, 'python benchmarks/lflow_surface.py') + '\n')
    for label, what, options in (
            ('ramp_extrapolate', 'both',
             '--surface-ramp 0.03 --wall-velocity extrapolate'),
            ('ramp', 'the blend alone', '--surface-ramp 0.03')):
        lubd = read_result('collapse_lubrication_' + label)
        command = ('python benchmarks/collapse_references.py --only '
                   'lubrication --label %s --with="%s"' % (
                       label, (lubd or {}).get('options') or options))
        out.append('**The shallow collapses of lubrication theory with %s** '
                   '(`%s`; the sets and columns of "Collapse against '
                   'references it was not tuned to"):\n' % (what, command))
        if not lubd:
            out.append('(Not run yet.)\n')
            continue
        lubrication_rows(out, lubd, command)


def surface_layers(out):
    d = section(out, 'lflow_surface_layers', 'L-flow: where the late creep '
                'lives', 'lflow_surface_layers.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_surface_layers.py`: the L-flow at '
               'the paper\'s material (dx = %s mm) run to t = %g s, then on '
               'for a few steps with a dump at each, with the sharp free-'
               'surface flag (the default) and with the blended one '
               '(`--surface-ramp 0.03`). Channel particles (past the gate) '
               'by depth below the free surface: the distance to the nearest '
               'particle the free-surface test flags, in dx (0: that layer '
               'itself). Median strain rate sqrt(Pi) [1/s], median speed '
               '|u| and median net speed (the distance moved over the '
               'window over its length) [mm/s].\n'
               % (g3(1000 * d['dx']), d['t0']))
    heads = ['%s dx' % ('%g-%g' % (lo, hi) if hi is not None else
                        '>= %g' % lo) for lo, hi in d['depths']]
    out.append('| variant | L-flow at t0 [mm] | quantity | %s |'
               % ' | '.join(heads))
    out.append('|---|---|---|%s' % ('---|' * len(heads)))
    for r in d['rows']:
        for i, (what, key, scale, fmt) in enumerate((
                ('sqrt(Pi) [1/s]', 'strain_rate', 1.0, '%.2g'),
                ('speed [mm/s]', 'speed', 1000.0, '%.2g'),
                ('net speed [mm/s]', 'net_speed', 1000.0, '%.2g'),
                ('particles', 'particles', 1, '%d'))):
            out.append('| %s | %s | %s | %s |' % (
                r['variant'] if i == 0 else '',
                '%.0f' % (1000 * r['l_flow_at_t0']) if i == 0 else '', what,
                ' | '.join('-' if c[key] is None else fmt % (scale * c[key])
                           for c in r['classes'])))
    out.append('')
    out.append('| variant | steps | fluid particles whose flag a step '
               'changed (median) | correlation of successive velocity '
               'changes (median) | yielded |')
    out.append('|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %s | %d | %g | %s | %.0f %% |' % (
            r['variant'], r['steps'], r['flag_changes_per_step'],
            '-' if r['increment_correlation'] is None else
            '%.2f' % r['increment_correlation'], 100 * r['yielded']))
    out.append('')
    out.append('![L-flow surface layers](figures/lflow_surface_layers.png)\n')
    for r in d['rows']:
        out.append('`%s`, then `%s`.\n' % (r['command'], r['then']))
    out.append(prov(d, 'python benchmarks/lflow_surface_layers.py') + '\n')


def lag_model(out):
    d = section(out, 'lag_model', 'The lagged viscosity alone, in one '
                'dimension', 'lag_model.py')
    if not d:
        return
    small = read_result('small_dt')
    r0 = d['rows'][0]
    out.append('`python benchmarks/lag_model.py`: the implicit viscous step '
               'alone (backward Euler with eta_eff taken from the step\'s '
               'start, docs/theory.md S8), in a Bingham layer %.0f mm deep '
               'in %d cells of the L-flow\'s dx, with the L-flow\'s critical '
               'strain rate. It starts in its steady flow at %g times the '
               'yield slope tau_y / (rho0 g H) and the slope falls to %g '
               'times it over %g s, so that the flow slows through the yield '
               'stress and stops. No projection, free surface or particles: '
               'what is left is the time discretisation of the rheology.\n'
               % (1000 * r0['depth'], r0['cells'], r0['slopes'][0],
                  r0['slopes'][1], r0['ramp']))
    last = str(d['times'][-1])
    out.append('| material | tau_y [Pa] | eta_p [Pa s] | steady top speed '
               '(exact) [mm/s] | diffusion number at 2 ms | travel at %s s, '
               'dt = %s s [mm] | 2 ms against the smallest dt | order |'
               % (last, ' / '.join('%g' % t for t in d['dts'])))
    out.append('|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %s | %.0f | %.3g | %.2f (%.2f) | %.1f | %s | %+.2f %% | '
                   '%s |' % (
                       r['material'], r['tau_y'], r['eta_p'],
                       1000 * r['steady_top_speed'],
                       1000 * r['exact_top_speed'],
                       r['diffusion_number_2ms'],
                       ' / '.join('%.1f' % (1000 * x['travel_at'][last])
                                  for x in r['runs']),
                       100 * r['spread_2ms_to_smallest'],
                       '-' if r['order'] is None else '%.2f' % r['order']))
    if small:
        z = {x['dt']: x['l_flow_at'][last] for x in small['l_flow']}
        lo = min(z)
        if 2e-3 in z:
            out.append('\nThe diffusion number is dt (eta_p + tau_y / the '
                       'mean strain rate of the steady start) / (rho0 dy^2), as '
                       'the L-flow\'s D of "L-flow: the strain rate one '
                       'step adds" (there at the median rate). In the L-flow the value at %s s moves '
                       'by %+.1f %% from dt = %g s to 2 ms (section "L-flow '
                       'and collapse down to small time steps"); the lag of '
                       'eta_eff alone moves this layer\'s travel by %+.2f '
                       '%%%s.\n'
                       % (last, 100 * (z[2e-3] / z[lo] - 1), lo,
                          100 * r0['spread_2ms_to_smallest'],
                          '' if r0['order'] is None else
                          ', at order %.2f in dt' % r0['order']))
    out.append('![lag model](figures/lag_model.png)\n')
    out.append(prov(d, 'python benchmarks/lag_model.py') + '\n')


def step_increments(out):
    d = section(out, 'step_increments',
                'L-flow: the strain rate one step adds',
                'step_increments.py')
    if not d:
        return
    out.append('`python benchmarks/step_increments.py`: the default L-flow at '
               'each dt from t = %g to %g s, at dt = %g s with other '
               'yield stresses and a coarser dx, and without the pressure '
               'load of the viscous solve. At about 40 steps of that '
               'window: the strain rate sqrt(2 D:D) of the velocities at the '
               'step\'s start u^n (what eta_eff is taken from), of what the '
               'implicit viscous solve adds (w - u^n), of what the projection '
               'adds (u^{n+1} - w: dt times the change of the pressure '
               'acceleration) and of the whole step, D from a least-squares '
               'velocity gradient over the fluid within 2h (not the '
               'scheme\'s operator); medians over the particles, in 1/s (10 '
               'and 90 %% in the JSON). "scale" is dt tau_y / (rho0 h^2); D = '
               'dt eta / (rho0 h^2) is the viscous diffusion number of one '
               'step at eta = eta_p + tau_y / (the median strain rate of '
               'u^n). "div u^n" is the median |div u| of the same gradient '
               '(what the last projection left); at every step of the window, '
               'the correlation over the particles of the change of velocity '
               '(of pressure) over a step with that over the step before '
               '(-1: an oscillation from step to step), and the RMS of the '
               'change of p over a step over the RMS of p (medians over the '
               'window).\n'
               % (d['t0'], d['t0'] + d['window'],
                  [r for r in d['rows'] if r['options']][0]['dt']))
    alt = 'alternation' in d['rows'][0]
    out.append('| dt [s] | options | u^n | viscous solve adds | projection '
               'adds | the whole step adds | scale [1/s] | projection / '
               'scale | D |%s' % (
                   ' div u^n | corr. of successive du | corr. of successive '
                   'dp | rms dp / rms p | surface flags changed per step | '
                   'rms dp / rms p, steps with / without a change | L-flow '
                   'at the end [mm] |' if alt else ''))
    out.append('|---|---|---|---|---|---|---|---|---|%s' % (
        '---|---|---|---|---|---|---|' if alt else ''))
    for r in d['rows']:
        a = r.get('alternation')
        out.append('| %g | %s | %.3g | %.3g | %.3g | %.3g | %.3g | %.2g | '
                   '%.2f |%s' % (
                       r['dt'], '`%s`' % r['options'] if r['options']
                       else 'default', r['u^n']['p50'],
                       r['viscous increment']['p50'],
                       r['projection increment']['p50'], r['step']['p50'],
                       r['scale'], r['ratio'], r['diffusion_number'],
                       ' %.3g | %.2f | %.2f | %.3f | %s | %s / %s | %.0f |'
                       % (r['divergence of u^n']['p50'], a['corr_du'],
                          a['corr_dp'], a['dp_over_p'],
                          g3(a.get('flips')), g3(a.get('dp_over_p_flips')),
                          g3(a.get('dp_over_p_no_flips')),
                          1000 * r['l_flow_end']) if a else ''))
    sweep = sorted((r for r in d['rows'] if not r['options']),
                   key=lambda r: -r['dt'])
    proj = [r['projection increment']['p50'] for r in sweep]
    dts = [r['dt'] for r in sweep]
    # the steepest fall between neighbouring dt, and the slope above it
    local = [np.log(proj[k] / proj[k + 1]) / np.log(dts[k] / dts[k + 1])
             for k in range(len(sweep) - 1)]
    k = int(np.argmax(local))
    above = sweep[:k + 1]
    big = sweep[0]
    slope = np.polyfit(np.log(dts[:k + 1]), np.log(proj[:k + 1]), 1)[0] \
        if k >= 1 else None
    var = [r for r in d['rows'] if r['options'] and
           'viscous-pressure' not in r['options']]
    ratios = [r['ratio'] for r in above] + [r['ratio'] for r in var]
    out.append('\nAt dt = %g s a single step\'s projection adds a median '
               'strain rate of %.3g 1/s to a flow whose own is %.3g 1/s.%s '
               'The steepest fall is between dt = %g and %g s: there the '
               'projection\'s median falls %.0f-fold for a %.2g-fold smaller '
               'step, and below it the whole step adds %.2g 1/s, %.2g of '
               'the strain rate of u^n there. Over the runs '
               'above that fall, with tau_y and h varied too, the '
               'projection\'s median over dt tau_y / (rho0 h^2) lies between '
               '%.2f and %.2f.\n' % (
                   big['dt'], big['projection increment']['p50'],
                   big['u^n']['p50'],
                   ' From dt = %g to %g s it goes as dt^%.2f.' % (
                       dts[0], dts[k], slope) if slope is not None else '',
                   dts[k], dts[k + 1], proj[k] / proj[k + 1],
                   dts[k] / dts[k + 1], sweep[k + 1]['step']['p50'],
                   sweep[k + 1]['step']['p50'] / sweep[k + 1]['u^n']['p50'],
                   min(ratios), max(ratios)))
    if var:
        base = [r for r in sweep if r['dt'] == var[0]['dt']]
        out.append('At dt = %g s the projection adds %s%s.\n' % (
            var[0]['dt'], '; '.join(
                '%.3g 1/s with `%s` (tau_y %g Pa, h %g mm)' % (
                    r['projection increment']['p50'], r['options'],
                    r['tau_y'], 1000 * r['h']) for r in var),
            ', against %.3g 1/s with the defaults (tau_y %g Pa, h %g mm)' % (
                base[0]['projection increment']['p50'], base[0]['tau_y'],
                1000 * base[0]['h']) if base else ''))
    load_off(out, d['rows'])
    out.append('![step increments](figures/step_increments.png)\n')
    out.append(prov(d, 'python benchmarks/step_increments.py') + '\n')


def load_pairs(rows):
    """step_increments' (default, without the pressure load) rows at each
    dt that has both, largest dt first."""
    off = sorted((r for r in rows if 'viscous-pressure' in r['options']
                  and r.get('alternation')), key=lambda r: -r['dt'])
    on = {r['dt']: r for r in rows if not r['options'] and
          r.get('alternation')}
    return [(on[r['dt']], r) for r in off if r['dt'] in on]


def load_off(out, rows):
    """Sentences on the runs without the pressure load against the
    default ones at the same dt: how the pressure alternates from step to
    step, and how the L-flow at the window's end moves with dt."""
    pairs = load_pairs(rows)
    if not pairs:
        return
    parts = ['at dt = %g s the change of p over one step is %.2f of the '
             'RMS of p with the load and %.3f without it (the correlation '
             'of successive changes %.2f and %.2f; of successive velocity '
             'changes %.2f and %.2f)' % (
                 a['dt'], a['alternation']['dp_over_p'],
                 b['alternation']['dp_over_p'], a['alternation']['corr_dp'],
                 b['alternation']['corr_dp'], a['alternation']['corr_du'],
                 b['alternation']['corr_du']) for a, b in pairs]
    text = ('With the last pressure acceleration in the viscous load (the '
            'default) and without it (`--no-viscous-pressure`): %s.'
            % '; '.join(parts))
    if len(pairs) >= 2:
        (a1, b1), (a2, b2) = pairs[0], pairs[-1]
        text += (' The L-flow at %.3g s changes from dt = %g to %g s by '
                 '%s with the load and by %s without it (%.0f to %.0f mm '
                 'and %.0f to %.0f mm).' % (
                     a1['t_end'], a1['dt'], a2['dt'],
                     pct(a2['l_flow_end'] / a1['l_flow_end'] - 1, 1),
                     pct(b2['l_flow_end'] / b1['l_flow_end'] - 1, 1),
                     1000 * a1['l_flow_end'], 1000 * a2['l_flow_end'],
                     1000 * b1['l_flow_end'], 1000 * b2['l_flow_end']))
    out.append(text + '\n')


def surface_test(out):
    d = section(out, 'surface_test', 'Free-surface test: density against '
                'cut', 'surface_test.py')
    if not d:
        return
    out.append('`python benchmarks/surface_test.py`: each scene with the '
               'paper\'s free-surface test (`--surface-test density`, the '
               'default: n* < beta_s n0) and with the cut test '
               '(`--surface-test cut`: a particle so flagged stays interior '
               'when its kernel support is cut less than c_s, unless n* < '
               'n_top n0; docs/theory.md, S16).\n')
    lf = d['l_flow']
    th = lf['cut'].get('thresholds')
    if th:
        out.append('The L-flow\'s thresholds (its h/dx and beta_s, from the '
                   'kernel alone): the density test flags particles down to '
                   'a depth %.3f h under a flat surface, where the support\'s '
                   'cut is c_s = %.4f; n_top = %.4f.\n'
                   % (th['depth'], th['cut'], th['n_top']))
    times = [str(t) for t in d['times']]
    out.append('The default L-flow to rest (`isph-bingham run l_flow --tf 40'
               '`), L-flow values in mm:\n')
    out.append('| test | %s | comes to rest at [mm] (band) | run ends [s] | '
               'time to 500 mm [s] | steps | time loop [s] | yielded '
               'fraction at the end | median sqrt(Pi) at the end [1/s] | '
               'particles outside |' % ' | '.join('t = %s s' % t
                                                    for t in times))
    out.append('|---' * (len(times) + 9) + '|')
    for t in ('density', 'cut'):
        r = lf[t]
        at = r['l_flow_at']
        final = '-' if r['l_flow_final'] is None else '%.0f (%.0f-%.0f)' % (
            1000 * r['l_flow_final'], 1000 * r['l_flow_final_band'][0],
            1000 * r['l_flow_final_band'][1])
        out.append('| %s | %s | %s | %.3g | %s | %d | %.0f | %.2f | %.3g | '
                   '%d |' % (t, ' | '.join(
                       '-' if at.get(k) is None else '%.0f' % (1000 * at[k])
                       for k in times), final, r['t_final'],
                       g3(r['time_to_500']), r['steps'], r['run_time'],
                       r['yielded_fraction'], r['strain_rate_median'],
                       r['escaped']))
    out.append('')
    out.append('The 2D arrested estimate for the same area (lubrication) is '
               '%.0f mm.\n' % (1000 * lf['density']['lubrication_l_flow']))
    c, w, t0 = d['bingham_collapse'], d['water_dam_break'], \
        d['water_at_rest']
    out.append('The other scenes, with their defaults:\n')
    out.append('| test | collapse runout against lubrication | dam-break '
               'front RMS against the converged reference (limit 0.05) | '
               'water at rest: pressure error (limit 1 %) | water at rest: '
               'max \\|u\\| / sqrt(gH) (limit 1 %) |')
    out.append('|---|---|---|---|---|')
    for t in ('density', 'cut'):
        out.append('| %s | %s | %.4f | %s | %s |' % (
            t, pct(c[t]['runout_error'], 1), w[t]['front_rms'],
            pct(t0[t]['p_rms_error']), pct(t0[t]['u_max_over_sqrt_gH'])))
    out.append('')
    m = d['mechanism']
    out.append('The mechanism: the density-test L-flow\'s state at t = %.3g '
               's continued for %.3g s under each test, every step written. '
               'A pressure drop is a fluid particle whose p falls below half '
               'its value of the step before, from above rho0 |g| dx = %.0f '
               'Pa.\n' % (m['start'], m['duration'], m['p_min']))
    out.append('| test | steps | pressure drops | steps with a drop | '
               'largest fluid speed [mm/s] | 99 % of the fluid speeds below '
               '[mm/s] | surface particles, mean |')
    out.append('|---|---|---|---|---|---|---|')
    for t in ('density', 'cut'):
        r = m['runs'][t]
        out.append('| %s | %d | %d | %d | %.3g | %.3g | %.0f |' % (
            t, r['steps'], r['pressure_drops'], r['steps_with_drops'],
            1000 * r['speed_max'], 1000 * r['speed_p99'],
            r['surface_mean']))
    out.append('')
    a, b = m['runs']['density'], m['runs']['cut']
    out.append('Over the same %d steps the cut test leaves %d of the density '
               'test\'s %d pressure drops (%d of its %d steps with one). At '
               'rest, the default L-flow ends at %.0f mm with the cut test '
               'and %.0f mm with the density test.\n' % (
                   a['steps'], b['pressure_drops'], a['pressure_drops'],
                   b['steps_with_drops'], a['steps_with_drops'],
                   1000 * (lf['cut']['l_flow_final'] or
                           lf['cut']['l_flow_last']),
                   1000 * (lf['density']['l_flow_final'] or
                           lf['density']['l_flow_last'])))
    out.append('![free-surface tests](figures/surface_test.png)\n')
    out.append(prov(d, 'python benchmarks/surface_test.py') + '\n')


def small_dt_variant(out, d, base, name, title, flag, what, conclusion):
    """A small_dt result with one option added, against the default runs
    at the same dt."""
    if d.get('coupled'):
        from small_dt import COUPLED
        d = dict(d, coupled_options=' '.join(COUPLED + (
            ['--outer-viscosity'] if d.get('coupled_viscosity') else [])))
    flag, what = flag % d, what % d
    # runs that failed are in the table, not in the comparisons
    ok = dict(d, l_flow=[r for r in d['l_flow']
                         if r.get('returncode', 0) == 0])
    out.append('### %s\n' % title)
    out.append('`python benchmarks/small_dt.py %s`: every run with %s, at '
               'the dt listed.\n' % (flag, what))
    last = str(d['times'][-1])
    pairs = [(r['dt'], r['l_flow_at'][last], base[r['dt']]['l_flow_at'][last])
             for r in ok['l_flow'] if r['dt'] in base]
    small_dt_tables(d, out)
    passes = [r.get('viscous_passes') for r in ok['l_flow']]
    if d.get('coupled'):
        out.append('Viscous solves (passes) per step: %s.\n' % ', '.join(
            '%.1f at dt %g s' % (r['viscous_solves_per_step'], r['dt'])
            for r in ok['l_flow']))
    elif any(p and p > 1 for p in passes):
        out.append('Viscous solves per step: %s.\n' % ', '.join(
            '%.1f at dt %g s' % (p, r['dt'])
            for p, r in zip(passes, ok['l_flow'])))
    other = d.get('tau_y') is not None or d.get('beta') is not None
    if other or d.get('shift') is not None or d.get('surface_test') or \
            d.get('coupled'):
        # another material or plug (or particles moved otherwise): compare
        # the spread over dt
        z = [r['l_flow_at'][last] for r in ok['l_flow']]
        zb = [base[r['dt']]['l_flow_at'][last] for r in ok['l_flow']
              if r['dt'] in base]
        out.append('From dt = %g to %g s the value at %s s changes by %+.1f '
                   '%% here, and by %+.1f %% with the default settings over '
                   'the same steps.\n' % (
                       ok['l_flow'][0]['dt'], ok['l_flow'][-1]['dt'], last,
                       100 * (z[-1] / z[0] - 1), 100 * (zb[-1] / zb[0] - 1)))
    if pairs and not other:
        out.append('Against the default runs at the same dt, at %s s: %s.%s\n'
                   % (last, '; '.join(
                       '%g s: %.0f against %.0f mm (%+d mm)'
                       % (dt, 1000 * a, 1000 * b, round(1000 * (a - b)))
                       for dt, a, b in pairs),
                      ' ' + conclusion if conclusion else ''))
    out.append('![%s](figures/%s.png)\n' % (title, name))
    out.append(prov(d, 'python benchmarks/small_dt.py ' + flag) + '\n')


def small_dt_tables(d, out):
    """The L-flow and collapse tables of a small_dt result, and what they
    show."""
    # the yield state at the end (results made before it was recorded
    # have none)
    state = all('yielded_fraction' in r for r in d['l_flow']
                if r.get('returncode', 0) == 0)
    out.append('| dt ceiling [s] | %s | velocity noise / speed |%s steps | '
               'time loop [s] |' % (' | '.join(
                   'L-flow at %g s [mm]' % t for t in d['times']),
                   ' yielded fraction | sqrt(Pi) 10 / 50 / 90 % [1/s] | '
                   'gamma_c [1/s] |' if state else ''))
    out.append('|---|%s---|%s---|---|' % ('---|' * len(d['times']),
                                         '---|---|---|' if state else ''))
    for r in d['l_flow']:
        if r.get('returncode', 0) != 0:
            out.append('| %g | %s | failed: %s |%s - | - |' % (
                r['dt'], ' | '.join('-' for _ in d['times']), r['error'],
                ' - | - | - |' if state else ''))
            continue
        out.append('| %g | %s | %.2f |%s %d | %.0f |' % (
            r['dt'], ' | '.join('%.0f' % (1000 * r['l_flow_at'][str(t)])
                                for t in d['times']),
            r['noise_ratio'],
            ' %.2f | %s | %s |' % (
                r['yielded_fraction'], ' / '.join(
                    '%.2g' % v for v in r['strain_rate_percentiles']),
                '-' if r['gamma_c'] is None else '%.2g' % r['gamma_c'])
            if state else '',
            r['steps'], r['run_time']))
    if d['collapse']:
        out.append('\n| collapse dt ceiling [s] | runout [m] | error against '
                   'lubrication | run |')
        out.append('|---|---|---|---|')
    for r in d['collapse']:
        if r['returncode'] == 0:
            out.append('| %g | %.3f | %s | to t = %.3g s |' % (
                r['dt'], r['runout'], pct(r['runout_error'], 1),
                r['t_final']))
        else:
            out.append('| %g | - | - | failed: %s |' % (r['dt'], r['error']))
    last = str(d['times'][-1])
    done = [r for r in d['l_flow'] if r.get('returncode', 0) == 0]
    z = [r['l_flow_at'][last] for r in done]      # dt falling
    steps = [a - b for a, b in zip(z[:-1], z[1:])]
    failed = [r['dt'] for r in d['collapse'] if r['returncode'] != 0]
    collapse = '' if not d['collapse'] else ' The collapse %s.' % (
        'runs at every dt' if not failed else 'fails at dt = ' +
        ', '.join('%g s' % x for x in failed))
    out.append('\nAt %s s the L-flow value %s as dt falls from %g to %g s '
               '(%.0f to %.0f mm; the last halving-or-more moves it by %.0f '
               'mm).%s\n' % (
                   last, 'falls at every step' if all(x > 0 for x in steps)
                   else 'does not change monotonically',
                   done[0]['dt'], done[-1]['dt'],
                   1000 * z[0], 1000 * z[-1], 1000 * steps[-1], collapse))


def openfoam_lflow(out):
    d = section(out, 'openfoam_lflow', 'L-flow against OpenFOAM\'s interFoam',
                'openfoam_lflow.py')
    if not d:
        return
    m = d['material']
    out.append('`python benchmarks/openfoam_lflow.py` (OpenFOAM %s, installed '
               'by `bash run.sh setup-openfoam`): the L-flow box and material '
               'of the scene\'s defaults (tau_y %g Pa, eta_p %g Pa s, rho %g '
               'kg/m^3) in %s, a 2D volume-of-fluid run with air above, '
               'Herschel-Bulkley n = 1 capped at nu0, square cells of side '
               'dx, no-slip walls, the channel\'s ceiling a wall over its '
               'first half and open beyond (the air leaves there), an '
               'adaptive step (maxCo 0.5) up to maxDeltaT. The front is '
               'where the concrete in a column of cells first falls below '
               'half a cell walking from the gate, in mm. The area column is '
               'the smallest concrete area over the run, over the initial '
               'one. Ours: the default L-flow at each dt ceiling.\n'
               % (d['openfoam'], m['tau_y'], m['eta_p'], m['rho'],
                  d['solver']))
    times = [t for t in (1.0, 2.0, 3.0, 5.0, 10.0) if t <= d['tf'] + 1e-9]
    runs = d['runs']
    ours = our_lflow_by_dt()
    openfoam_table(out, runs, ours, times)
    default = ours.get(0.002, {})
    spans = []
    for t in times:
        zs = [np.interp(t, r['t'], r['l_flow']) for r in runs]
        z = default.get(str(t))
        where = '' if z is None else ', ours at the 2 ms ceiling %.0f (%s)' % (
            1000 * z, 'inside' if min(zs) <= z <= max(zs) else
            'below' if z < min(zs) else 'above')
        spans.append('%g s: %.0f-%.0f%s' % (t, 1000 * min(zs),
                                            1000 * max(zs), where))
    out.append('The interFoam runs span, in mm, at %s.' % '; '.join(spans))
    fine = min(runs, key=lambda r: (r['dx'], -r['max_dt'], r['nu0_factor']))
    for t in times:
        ref = np.interp(t, fine['t'], fine['l_flow'])
        row = [(dt, v[str(t)]) for dt, v in sorted(ours.items())
               if str(t) in v]
        if row:
            out.append('At %g s, ours against interFoam at dx = %g mm: %s.'
                       % (t, 1000 * fine['dx'], ', '.join(
                           '%+.1f %% (dt %g s)' % (100 * (z / ref - 1), dt)
                           for dt, z in row)))
    out.append('')
    out.append(prov(d, 'python benchmarks/openfoam_lflow.py') + ' Ours: ' +
               prov(read_result('small_dt'), 'python benchmarks/small_dt.py')
               + ' ' + prov(read_result('lflow_dt_relax'),
                            'python benchmarks/lflow_dt_relax.py') + '\n')
    control(out)


def control(out):
    """The Newtonian control in both codes, if it was run."""
    d = read_result('openfoam_lflow_tau0')
    o = read_result('small_dt_tau0')
    if not d or not o:
        return
    out.append('### The Newtonian control in both codes\n')
    out.append('`python benchmarks/openfoam_lflow.py --tau-y 0` and '
               '`python benchmarks/small_dt.py --tau-y 0`: the same box with '
               'no yield stress (a Newtonian fluid of viscosity eta_p).\n')
    times = [t for t in (1.0, 2.0, 3.0, 5.0, 10.0) if t <= d['tf'] + 1e-9]
    ours = {round(r['dt'], 7): r['l_flow_at'] for r in o['l_flow']}
    openfoam_table(out, d['runs'], ours, times)
    # the same fourfold cut of the largest step in both codes, with and
    # without the yield stress, at the last time of the control
    t = times[-1]

    def cut(runs, a, b):
        z = {r['max_dt']: np.interp(t, r['t'], r['l_flow']) for r in runs
             if r['dx'] == runs[0]['dx'] and
             r['nu0_factor'] == runs[0]['nu0_factor']}
        return z[b] / z[a] - 1 if a in z and b in z else None
    bingham = read_result('openfoam_lflow')
    base = {round(r['dt'], 7): r['l_flow_at'] for r in
            read_result('small_dt')['l_flow']}
    changes = [cut(d['runs'], 2e-3, 5e-4),
               cut(bingham['runs'], 2e-3, 5e-4) if bingham else None]
    ours_changes = [ours[5e-4][str(t)] / ours[2e-3][str(t)] - 1
                    if 5e-4 in ours and 2e-3 in ours else None,
                    base[5e-4][str(t)] / base[2e-3][str(t)] - 1
                    if 5e-4 in base and 2e-3 in base else None]
    if None not in changes + ours_changes:
        out.append('\nFrom a 2 ms to a 0.5 ms largest step, at %g s: interFoam '
                   '%+.1f %% without the yield stress and %+.1f %% with it; '
                   'ours %+.1f %% and %+.1f %%.' % (
                       t, 100 * changes[0], 100 * changes[1],
                       100 * ours_changes[0], 100 * ours_changes[1]))
    out.append('')
    out.append(prov(d, 'python benchmarks/openfoam_lflow.py --tau-y 0') +
               '\n')


def openfoam_table(out, runs, ours, times):
    """The interFoam runs and ours ({dt: {str(t): value}}) at ``times``,
    and each interFoam run against the first, changing one setting."""
    head = ' | '.join('t = %g s' % t for t in times)
    out.append('| run | dx [mm] | nu0 / (eta_p / rho) | dt [s] | %s | '
               'area kept | wall time [s] |' % head)
    out.append('|---|---|---|---|%s---|---|' % ('---|' * len(times)))
    for r in runs:
        at = [np.interp(t, r['t'], r['l_flow']) for t in times]
        out.append('| interFoam | %g | %g | up to %g | %s | %.4f | %.0f |' % (
            1000 * r['dx'], r['nu0_factor'], r['max_dt'],
            ' | '.join('%.0f' % (1000 * z) for z in at),
            min(r['area']) / r['area_initial'], r['wall_s']))
    for dt in sorted(ours, reverse=True):
        out.append('| ours | default | - | up to %g | %s | - | - |' % (
            dt, ' | '.join(
                '%.0f' % (1000 * ours[dt][str(t)]) if str(t) in ours[dt]
                else '-' for t in times)))
    out.append('')
    base = runs[0]
    for r in runs[1:]:
        changed = [(k, label) for k, label in (
            ('dx', 'dx'), ('nu0_factor', 'nu0'), ('max_dt', 'maxDeltaT'))
            if r[k] != base[k]]
        out.append('interFoam with %s: %s.' % (', '.join(
            '%s %g instead of %g' % (label, r[k], base[k])
            for k, label in changed), ', '.join(
                '%+.1f %% at %g s' % (100 * (np.interp(t, r['t'], r['l_flow'])
                                             / np.interp(t, base['t'],
                                                         base['l_flow']) - 1),
                                      t) for t in times)))


def our_lflow_by_dt():
    """{dt ceiling: {str(t): L-flow value}} of the default L-flow
    (small_dt to 3 s, lflow_dt_relax's per-step rows to 10 s)."""
    out = {}
    for r in (read_result('small_dt') or {}).get('l_flow', []):
        out.setdefault(round(r['dt'], 7), {}).update(r['l_flow_at'])
    for r in (read_result('lflow_dt_relax') or {}).get('rows', []):
        if r['relaxation'].startswith('per step'):
            out.setdefault(round(r['dt_max'], 7), {}).update(r['l_flow_at'])
    return out


def outer(out):
    d = section(out, 'lflow_outer', 'L-flow with outer correctors',
                'lflow_outer.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_outer.py`: the default L-flow for 5 '
               's with the viscous solve and the projection repeated K times '
               'per step from the same state (`--outer-correctors K`, '
               'docs/theory.md, "Semi-implicit viscous step"), against '
               'single passes at smaller dt. L-flow values in mm.\n')
    times = [str(t) for t in d['times']]
    out.append('| dt ceiling [s] | K | %s | steps | time loop [s] |'
               % ' | '.join('t = %s s' % t for t in times))
    out.append('|---|---|%s---|---|' % ('---|' * len(times)))
    for r in d['rows']:
        if r['returncode'] != 0:
            out.append('| %g | %d | failed: %s |%s |' % (
                r['ceiling'], r['outer'], r['error'],
                ' |' * (len(times) - 1)))
            continue
        out.append('| %g | %d | %s | %d | %.0f |' % (
            r['ceiling'], r['outer'], ' | '.join(
                '%.0f' % (1000 * r['l_flow_at'][t]) for t in times),
            r['steps'], r['run_time']))
    one = {r['ceiling']: r for r in d['rows']
           if r['outer'] == 1 and r['returncode'] == 0}
    bad = [r for r in d['rows'] if r['outer'] > 1 and r['returncode'] == 0
           and r['ceiling'] in one and abs(
               r['l_flow_at'][times[0]] / one[r['ceiling']]['l_flow_at'][
                   times[0]] - 1) > 0.2]
    for r in bad:
        out.append('\nAt K = %d (dt %g s) the plain repetition does not '
                   'converge: by %s s the front has jumped to %.0f mm '
                   'against %.0f mm with one pass.' % (
                       r['outer'], r['ceiling'], times[0],
                       1000 * r['l_flow_at'][times[0]],
                       1000 * one[r['ceiling']]['l_flow_at'][times[0]]))
    out.append('')
    out.append(prov(d, 'python benchmarks/lflow_outer.py') + '\n')


def section(out, result, title, script):
    """Append the title of a section made from one JSON; that JSON, or
    None after a note to run ``script``."""
    d = read_result(result)
    out.append('## %s\n' % title)
    if not d:
        out.append(STALE % ('python benchmarks/' + script))
    return d


def tau_sweep(out):
    d = section(out, 'lflow_tau_sweep', 'L-flow: a sweep of the yield stress',
                'lflow_tau_sweep.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_tau_sweep.py`: the default L-flow '
               '(eta_p = 50 Pa s, rho0 = 2300) at each tau_y, against the 2D '
               'arrested estimate for the same area (lubrication; the '
               'channel ends at %.0f mm).\n' % (1000 * d['channel_length']))
    out.append('| tau_y [Pa] | run ends [s] | last L-flow value [mm] | at '
               'rest [mm] (band) | arrested estimate [mm] | last / estimate '
               '| front speed at the end [mm/s] | particles outside |')
    out.append('|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %g | %.3g | %.0f | %s | %.0f | %.2f | %.2g | %d |' % (
            r['tau_y'], r['t_final'], 1000 * r['l_flow_last'], rest(r),
            1000 * r['lubrication_l_flow'],
            r['l_flow_last'] / r['lubrication_l_flow'],
            1000 * r['front_speed_final'], r['escaped']))
    stopped = [r for r in d['rows'] if r['stopped'] and
               r['end_wall_reached_time'] is None]
    wall = [r for r in d['rows'] if r['end_wall_reached_time'] is not None]
    text = '\n%d of %d fronts come to rest in the channel' % (
        len(stopped), len(d['rows']))
    if stopped:
        q = [r['l_flow_final'] / r['lubrication_l_flow'] for r in stopped]
        text += (', at %.2f to %.2f of the arrested estimate'
                 % (min(q), max(q)))
    text += '; %d reach the end wall.\n' % len(wall)
    out.append(text)
    out.append('![tau_y sweep](figures/lflow_tau_sweep.png)\n')
    out.append(prov(d, 'python benchmarks/lflow_tau_sweep.py') + '\n')


def material_table(out, d, command):
    """The grid of lflow_materials.json (or a variant's) ``d`` as a table,
    then how many cells ended in which way."""
    out.append('| tau_y [Pa] | eta_p [Pa s] | rho0 [kg/m^3] | ended | t [s] '
               '| last L-flow value [mm] | 2D arrested estimate [mm] | '
               'last / estimate | particles outside | steps | time loop '
               '[s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        if r['returncode'] != 0:
            out.append('| %g | %g | %g | failed: %s | | | | | | | |' % (
                r['tau_y'], r['eta_p'], r['rho0'], ' '.join(r['error'])))
            continue
        out.append('| %g | %g | %g | %s | %.3g | %.0f | %.0f | %.2f | %d | '
                   '%d | %.0f |' % (
                       r['tau_y'], r['eta_p'], r['rho0'], r['ended'],
                       r['t_final'], 1000 * r['l_flow_last'],
                       1000 * r['lubrication_l_flow'],
                       r['l_flow_last'] / r['lubrication_l_flow'],
                       r['escaped'], r['steps'], r['run_time']))
    n = len(d['rows'])
    ok = sum(r['returncode'] == 0 and r['escaped'] == 0 for r in d['rows'])
    wall = sum(r.get('ended') == 'end wall' for r in d['rows'])
    rest = sum(r.get('ended') == 'arrested' for r in d['rows'])
    out.append('\n%d of %d cells run to their end without losing a '
               'particle; %d reach the end wall, %d arrest, and %d are still '
               'moving at --tf.\n' % (ok, n, wall, rest, n - wall - rest))
    out.append(prov(d, command) + '\n')


#: variants of the material grid charted beside the defaults' (label: what)
MATERIAL_VARIANTS = (
    ('ramp_extrapolate', 'the free surface blended and the walls\' '
     'velocity extrapolated'),)


def materials(out):
    d = section(out, 'lflow_materials',
                'L-flow over a grid of concretes, with the defaults',
                'lflow_materials.py')
    if not d:
        return
    out.append('`python benchmarks/lflow_materials.py`: every cell is '
               '`isph-bingham run l_flow --tau-y T --eta-p E --rho0 R` with '
               'all else at its default. "ended": at the end wall, '
               'arrested (the stop rule), or at --tf (still moving).\n')
    material_table(out, d, 'python benchmarks/lflow_materials.py')
    for label, what in MATERIAL_VARIANTS:
        v = read_result('lflow_materials_' + label)
        if not v:
            continue
        out.append('### The same grid with %s\n' % what)
        capped = [r['t_final'] for r in v['rows']
                  if r.get('ended') == 'at --tf']
        out.append('`%s`: every cell with `%s` added%s.\n'
                   % (v['provenance']['command'], v['options'],
                      ', the cells still moving ended at the --tf of its '
                      'commit, %g s' % max(capped) if capped else ''))
        material_table(out, v, v['provenance']['command'])
        out.append(arrest_ratios(d, 'With the defaults') + ' ' +
                   arrest_ratios(v, 'With ' + what) + '\n')


def arrest_ratios(d, name):
    """One sentence: at the largest tau_y of a material grid ``d``, how
    many cells arrest and the span of last value / arrested estimate."""
    top = max(r['tau_y'] for r in d['rows'])
    rows = [r for r in d['rows'] if r['tau_y'] == top and
            r['returncode'] == 0]
    ratio = [r['l_flow_last'] / r['lubrication_l_flow'] for r in rows]
    rest = sum(r['ended'] == 'arrested' for r in rows)
    return ('%s, %d of the %d cells at tau_y = %g Pa arrest, and their last '
            'values lie at %.2f-%.2f of the arrested estimate.'
            % (name, rest, len(rows), top, min(ratio), max(ratio)))


def creep(out):
    d = read_result('lflow_creep')
    if not d:
        out.append(STALE % 'python benchmarks/lflow_creep.py')
        return
    out.append('`python benchmarks/lflow_creep.py` runs the L-flow at dx = '
               '%.3g mm to %g s (without the stop rule) and looks at the '
               'material in its second half:\n' % (1000 * d['dx'], d['tf']))
    out.append('| case | gamma_c [1/s] | yielded fraction | median sqrt(Pi) '
               '[1/s] | median speed [mm/s] | front speed, last quarter '
               '[mm/s] |')
    out.append('|---|---|---|---|---|---|')
    for c in d['cases']:
        late = c['late']
        rng = (lambda k, f=1.0: '%.3g to %.3g' % (
            f * min(r[k] for r in late), f * max(r[k] for r in late)))
        out.append('| %s | %.3g | %s | %s | %s | %.2g |' % (
            c['label'], c['gamma_c'], rng('yielded_fraction'),
            rng('median_strain_rate'), rng('median_speed', 1e3),
            1e3 * c['front_speed_last_quarter']))
    out.append('\nA material at rest would be unyielded nearly everywhere '
               '(sqrt(Pi) < gamma_c). A yielded fraction near 1 with median '
               'strain rates above gamma_c means that the particles\' '
               'velocity noise, not the regularisation, sets how slowly the '
               'arrested material still creeps.')
    cases = {c['label']: c for c in d['cases']}
    base, off = cases.get('default regularisation'), cases.get(
        'without the pressure load')
    pairs = [q for q in load_pairs((read_result('step_increments') or {})
                                   .get('rows', ())) if q[0]['dt'] == 2e-3]
    if base and off and pairs:
        on_, off_ = pairs[0]
        out.append('Without the pressure load the front creeps at %.2g mm/s '
                   'over the last quarter against %.2g mm/s with it, and its '
                   'yielded fraction stays at %.3g to %.3g, although at dt = '
                   '2 ms and the default dx the pressure\'s change over one '
                   'step is then %.2g of its RMS against %.2g with the load '
                   '("L-flow: the strain rate one step adds"): the '
                   'step-to-step alternation of the pressure that the load '
                   'brings is not what keeps the material yielded.'
                   % (1e3 * off['front_speed_last_quarter'],
                      1e3 * base['front_speed_last_quarter'],
                      min(r['yielded_fraction'] for r in off['late']),
                      max(r['yielded_fraction'] for r in off['late']),
                      off_['alternation']['dp_over_p'],
                      on_['alternation']['dp_over_p']))
    out.append('')
    out.append(prov(d, 'python benchmarks/lflow_creep.py') + '\n')


def rest_state(out):
    d = section(out, 'rest_state', 'Bingham material at rest',
                'rest_state.py')
    if not d:
        return
    out.append('`python benchmarks/rest_state.py`: the L-flow\'s concrete '
               '(and the Newtonian fluid of its plastic viscosity) at rest in '
               'a 0.1 m wide tank filled to 0.2 m, dx = 8.33 mm, the implicit '
               'viscous step, 4 s at a fixed dt, with the viscous solve '
               'loaded by gravity and the last step\'s pressure acceleration '
               '(the default, docs/theory.md "Semi-implicit viscous step") '
               'and by gravity alone (`--no-viscous-pressure`). The pressure '
               'error is RMS(p - rho g (H - y)) / (rho g H) inside; a '
               'yield-stress material at rest need not follow it (its stress '
               'can carry part of the weight).\n')
    out.append('| material | dt [s] | viscous load | largest speed at 4 s '
               '[m/s] | largest speed in the run [m/s] | pressure error | '
               'particles outside |')
    out.append('|---|---|---|---|---|---|---|')
    for r in d['rows']:
        load = 'g + a_p' if r['pressure_load'] else 'g alone'
        if r['returncode'] != 0:
            out.append('| %s | %g | %s | failed: %s | | | |' % (
                r['material'], r['dt'], load, r['error']))
            continue
        out.append('| %s | %g | %s | %.2g | %.2g | %s | %d |' % (
            r['material'], r['dt'], load, r['u_max_final'], r['u_max'],
            pct(r['p_rms_error'], 1), r['escaped']))
    out.append('')
    out.append(prov(d, 'python benchmarks/rest_state.py') + '\n')


def slump(out):
    d = section(out, 'slump_flow', 'Slump flow (3D) against Roussel-Coussot',
                'slump_flow.py')
    if not d:
        return
    out.append('`python benchmarks/slump_flow.py`: `isph-bingham run '
               'slump_flow --tau-y T --dx DX --tf %g` (the Abrams cone, '
               'eta_p = 50 Pa s, rho0 = 2300, a 900 mm plate), against the '
               'thin-pancake spread D = 2 (225 rho g V^2 / (128 pi^2 '
               'tau_y))^(1/5) for the particles\' volume V. h(0)/R is the '
               'formula\'s own aspect ratio (the thin-pancake limit needs it '
               'small), h(0)/dx how many particles resolve its depth; the '
               'thickness is the mean over the central disc of '
               'radius 2 dx. The spread is the rest position from the late '
               'history where the stop rule fired, else the last value.\n'
               % d['tf'])
    out.append('| tau_y [Pa] | dx [mm] | h(0)/R | h(0)/dx | spread [mm] (band) | '
               'formula [mm] | error | thickness [mm] | formula [mm] | '
               't500 [s] | stopped | run ends [s] | steps | time loop [s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    rows = sorted(d['rows'], key=lambda r: (r['tau_y'], -r['dx']))
    for r in rows:
        band = r['spread_final_band']
        out.append('| %g | %.1f | %.2f | %.1f | %.0f%s | %.0f | %s | %.0f | '
                   '%.0f | %s | %s | %.3g | %d | %.0f |' % (
                       r['tau_y'], 1000 * r['dx'], r['aspect_exact'],
                       r['thickness_exact'] / r['dx'],
                       1000 * r['spread'],
                       ' (%.0f-%.0f)' % (1000 * band[0], 1000 * band[1])
                       if band else '', 1000 * r['spread_exact'],
                       pct(r['spread_error'], 1),
                       1000 * r['thickness_final'],
                       1000 * r['thickness_exact'], g3(r['t500']),
                       'yes' if r['stopped'] else 'no', r['t_final'],
                       r['steps'], r['run_time']))
    out.append('\nConvergence in dx (refinement ratio sqrt(2)):\n')
    out.append('| tau_y [Pa] | spread at dx = %s mm [mm] | error | observed '
               'order | change between the two finest |' % ', '.join(
                   '%.1f' % (1000 * h) for h in d['convergence'][0]['dx']))
    out.append('|---|---|---|---|---|')
    for c in d['convergence']:
        out.append('| %g | %s | %s | %s | %s |' % (
            c['tau_y'], ', '.join('%.0f' % (1000 * v) for v in c['spread']),
            ', '.join(pct(e, 1) for e in c['spread_error']),
            '-' if c['order'] is None else '%.2f' % c['order'],
            pct(c['finest_two_change'], 1)))
    sweep = [r for r in rows if r['dx'] == d['sweep_dx']]
    inside = [r['tau_y'] for r in sweep if abs(r['spread_error']) <= 0.05]
    out.append('\nAt dx = %.1f mm the spread is within 5 %% of the formula '
               'at tau_y = %s Pa, of the %d yield stresses swept.\n' % (
                   1000 * d['sweep_dx'],
                   ', '.join('%g' % t for t in inside) or 'none', len(sweep)))
    out.append('![slump flow](figures/slump_flow.png)\n')
    out.append(prov(d, 'python benchmarks/slump_flow.py') + '\n')


def channel_collapse(out):
    d = section(out, 'channel_collapse', 'Column collapse (3D) between side '
                'walls against S12', 'channel_collapse.py')
    if not d:
        return
    out.append('`python benchmarks/channel_collapse.py`: the collapse\'s '
               'column (0.1 x 0.1 m against a symmetry plane, tau_y 50 Pa, '
               'eta_p 2 Pa s) in a channel of width W with no-slip floor and '
               'side walls, against the arrested state with the yield stress '
               'on the floor and both walls (`exact.channel_runout`, S12) '
               'and the 2D lubrication runout (no side walls).\n')
    out.append('| W [m] | dx [mm] | runout [m] (band) | side walls [m] | '
               'error | 2D [m] | stopped | run ends [s] | steps | time loop '
               '[s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        band = r['runout_band']
        out.append('| %g | %g | %.3f%s | %.3f | %s | %.3f | %s | %.3g | %d | '
                   '%.0f |' % (r['width'], 1000 * r['dx'], r['runout'],
                               ' (%.3f-%.3f)' % tuple(band) if band else '',
                               r['runout_exact'], pct(r['runout_error'], 1),
                               r['runout_2d'],
                               'yes' if r['stopped'] else 'no', r['t_final'],
                               r['steps'], r['run_time']))
    out.append('')
    out.append('![channel collapse](figures/channel_collapse.png)\n')
    out.append(prov(d, 'python benchmarks/channel_collapse.py') + '\n')


def l_box(out):
    d = section(out, 'l_box', 'L-box (3D) against the side-wall arrested '
                'state', 'l_box.py')
    if not d:
        return
    c = d['cases']
    out.append('`python benchmarks/l_box.py`: the EN 12350-10 L-box (12 L, '
               'a 200 mm wide trough, 600 mm from the gate) at tau_y = %g Pa '
               'in dx, against the arrested state with the yield stress on '
               'the floor and both walls (`exact.channel_runout`, S12) and '
               'the 2D estimate of the same section; the paper\'s L-flow '
               'box and material in 3D (200 mm wide) beside the 2D L-flow at '
               'the same dx; and the default run. Fronts from the gate, in '
               'mm. The rest estimate is the fit of the late history '
               '(front.arrest_estimate); where the run has not stopped it is '
               'an extrapolation. Each run\'s estimates use its own lattice '
               'volume (a dx that does not divide the hopper holds less).\n'
               % d['tau_y'])
    out.append('| run | fluid particles | front at the end [mm] | rest '
               'estimate [mm] (band) | side walls [mm] | 2D [mm] | front at '
               'the end / side walls | H2/H1 | t200 [s] | t400 [s] | stopped '
               '| run ends [s] | steps | time loop [s] |')
    out.append('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    for label, r in c.items():
        band = r.get('final_band')
        est = r.get('channel_estimate')
        two = r.get('lubrication_estimate', r.get('lubrication_l_flow'))
        out.append('| %s | %d | %.0f | %s | %s | %s | %s | %s | %s | %s | '
                   '%s | %.3g | %d | %.0f |' % (
                       label, r['n_fluid'], 1000 * r['last'],
                       '%.0f (%.0f-%.0f)' % (1000 * r['final'],
                                             1000 * band[0], 1000 * band[1])
                       if band else '-',
                       '-' if est is None else '%.0f' % (1000 * est),
                       '-' if two is None else '%.0f' % (1000 * two),
                       '-' if not est else '%.2f' % (r['last'] / est),
                       g3(r.get('H2_over_H1')), g3(r.get('t200')),
                       g3(r.get('t400')), 'yes' if r['stopped'] else 'no',
                       r['t_final'], r['steps'], r['run_time']))
    three, two = c.get('paper box, 3D'), c.get('paper box, 2D')
    if three and two:
        out.append('\nThe paper\'s box at t = %.3g s: 3D %.0f mm, 2D %.0f mm, '
                   '%.0f mm shorter with the side walls; the arrested '
                   'estimates differ by %.0f mm.\n' % (
                       three['t_final'], 1000 * three['last'],
                       1000 * two['last'], 1000 * (two['last'] -
                                                   three['last']),
                       1000 * (three['lubrication_estimate'] -
                               three['channel_estimate'])))
    conv = [c['dx %.1f mm' % (1000 * h)] for h in d['dx']]
    q = [r['last'] / r['channel_estimate'] for r in conv]
    out.append('At tau_y = %g Pa the front at the end over the side-wall '
               'estimate is %s at dx = %s mm: %s.\n' % (
                   d['tau_y'], ', '.join('%.2f' % v for v in q),
                   ', '.join('%.1f' % (1000 * h) for h in d['dx']),
                   'not monotone in dx, no observed order'
                   if (q[0] - q[1]) * (q[1] - q[2]) <= 0 else
                   'observed order %.2f' % (np.log(abs(q[0] - q[1]) /
                                                   abs(q[1] - q[2])) /
                                            np.log(d['dx'][0] / d['dx'][1]))))
    out.append('![L-box](figures/l_box.png)\n')
    out.append(prov(d, 'python benchmarks/l_box.py') + '\n')


def rheology_fit(out):
    for scene, title in (('l_flow', 'Rheology from a measured L-flow test'),
                         ('slump_flow', 'Rheology from a measured slump '
                          'flow')):
        fit_section(out, scene, title)


def fit_section(out, scene, title):
    import json
    import os
    from isph_bingham import fit
    d = read_result('fit_roundtrip_' + scene)
    if not d and not os.path.exists(fit.data_path(scene)):
        return
    out.append('## %s\n' % title)
    if not d:
        out.append(STALE % ('python benchmarks/fit_roundtrip.py --scene '
                            + scene) + '\n')
        return
    sc = fit.SCENES[scene]
    with open(fit.data_path(scene)) as f:
        sur = json.load(f)
    sm = d['summary']
    runs = {(r['tau_y'], r['eta_p']): r for r in sur['runs']}
    opts = ' '.join('--%s %g' % kv for kv in
                    sorted(sur.get('run_options', {}).items()))
    out.append('`isph-bingham fit %s` (docs/user_guide.md) reads tau_y '
               'and eta_p off a surrogate: `python benchmarks/'
               'fit_surrogate.py --scene %s%s` ran the default scene%s at '
               'each node of the grid below (rho0 = %g kg/m^3), and the fit '
               'reads a smooth surface through it (docs/theory.md, '
               '"Rheology from a measured test"). Each cell: the final %s [mm] and the %s [s]; * '
               'marks a run still moving at --tf (its value is the arrested '
               'estimate or, creeping, its last), "wall" one at the end '
               'wall.\n' % (scene, scene, ' ' + opts if opts else '',
                            ' with ' + opts if opts else '', sur['rho0'],
                            sc.value_label, sc.time_label))
    out.append('| tau_y [Pa] \\ eta_p [Pa s] | %s |' % ' | '.join(
        '%g' % e for e in sur['eta_p']))
    out.append('|---|%s' % ('---|' * len(sur['eta_p'])))
    for a in sur['tau_y']:
        cells = []
        for e in sur['eta_p']:
            r = runs[(a, e)]
            v = ('wall' if r['final'] >= sur['facts']['limit'] - 0.01 else
                 '%.0f' % (1000 * r['final']))
            cells.append('%s%s%s' % (v, '' if r['stopped'] else '*',
                                     '' if r['time'] is None else
                                     ' (%.3g s)' % r['time']))
        out.append('| %g | %s |' % (a, ' | '.join(cells)))
    out.append('')
    out.append('`python benchmarks/fit_roundtrip.py --scene %s` runs the '
               'default scene at known (tau_y, eta_p) midway between the '
               'grid\'s nodes (where linear interpolation errs most), feeds '
               'each run\'s final value and time to the fit (tolerances %g '
               'mm and %g s), and compares. Pairs without a time are beyond '
               '500 mm\'s reach: tau_y alone, at the assumed %g Pa s; "eta_p '
               'known" gives the true eta_p (`--eta-p`).\n'
               % (scene, 1000 * d['tolerance'], d['time_tolerance'],
                  sur['facts']['eta_p']))
    out.append('| known tau_y, eta_p | run: value [mm], time [s] | '
               'surrogate there: value, time | fit: tau_y [Pa] (interval) | '
               'eta_p [Pa s] (interval) | tau_y, eta_p error | eta_p known: '
               'tau_y error | --exact: tau_y, eta_p error | --exact wall '
               'time [s] |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    def estimate(e, key):
        if e.get('error'):
            return 'no fit'
        if e.get(key) is None:
            return '-'
        lo, hi = e[key + '_interval']
        return '%.3g (%.3g-%.3g)' % (e[key], lo, hi)

    def error(e, r, key):
        return pct(None if e.get(key) is None else e[key] / r[key] - 1, 1)
    errors = []
    for r in d['rows']:
        e, x, k = r['fit'], r['exact'], r['fit_known_eta']
        for what, v in (('fit', e), ('eta_p known', k), ('--exact', x)):
            if v.get('error'):
                errors.append('%g, %g (%s): %s' % (r['tau_y'], r['eta_p'],
                                                   what, v['error']))
        out.append('| %g, %g | %.0f, %s | %.0f, %s | %s | %s | %s, %s | %s | '
                   '%s, %s | %.0f |' % (
                       r['tau_y'], r['eta_p'], 1000 * r['final'],
                       g3(r['time']), 1000 * r['surrogate_final'],
                       g3(r['surrogate_time']), estimate(e, 'tau_y'),
                       estimate(e, 'eta_p'), error(e, r, 'tau_y'),
                       error(e, r, 'eta_p'), error(k, r, 'tau_y'),
                       error(x, r, 'tau_y'), error(x, r, 'eta_p'),
                       r['exact_time']))
    if errors:
        out.append('\n"no fit": the fit\'s one-line error, for ' +
                   '; '.join(errors) + '.')
    rc = d['rho_check']
    out.append('\nOn the %d pairs with a time the fit recovers tau_y within '
               '%s and eta_p within %s where it answers (targets 5 %% and 15 '
               '%%; %d gave no fit); with --exact within %s and %s (%d no '
               'fit). tau_y alone is within %s (%d no fit; %s with eta_p '
               'known, %d no fit). %d of %d intervals hold the known values. '
               'The grid\'s runs scatter about the surrogate\'s surface by '
               '%.1f mm (SD); its error against these direct runs, off its '
               'grid: %.1f mm RMS, up to %.1f mm in the final value and %s in '
               'the time. A fit '
               'from the surrogate, as the command `isph-bingham fit` in a '
               'fresh Python, prints its estimate and writes its JSON in '
               '%.2f s (median; at most %.2f s; the computation itself at '
               'most %.3f s) and ends, its PNG drawn, in %.2f s (median; at '
               'most %.2f s); with --exact it takes %.0f s (median; at most '
               '%.0f s), and the same --exact fit again, from the cache, '
               '%.2f s.\n' % (
                   sm['pairs'], pct(sm['tau_error_max'], 1),
                   pct(sm['eta_error_max'], 1), sm['failed'],
                   pct(sm['exact_tau_error_max'], 1),
                   pct(sm['exact_eta_error_max'], 1), sm['exact_failed'],
                   pct(sm['tau_only_error_max'], 1), sm['tau_only_failed'],
                   pct(sm['known_eta_tau_error_max'], 1),
                   sm['known_eta_failed'],
                   sm['intervals_hold'], sm['fits'], 1000 * sm['scatter'],
                   1000 * sm['surrogate_final_error_rms'],
                   1000 * sm['surrogate_final_error_max'],
                   pct(sm['surrogate_time_error_max'], 1),
                   sm['cli_answer_time_median'], sm['cli_answer_time_max'],
                   sm['surrogate_fit_time_max'], sm['cli_time_median'],
                   sm['cli_time_max'], sm['exact_time_median'],
                   sm['exact_time_max'], sm['exact_repeat_time']))
    out.append('Density: the node tau_y = %g Pa, eta_p = %g Pa s at %g '
               'kg/m^3 run again at rho0 = %g with both scaled by %.4f '
               '(docs/theory.md) ends at %.1f mm against %.1f mm (%+.1f mm), '
               'its time to 500 mm %s against %s.\n' % (
                   rc['node'][0], rc['node'][1], sur['rho0'], rc['rho0'],
                   rc['rho0'] / sur['rho0'], 1000 * rc['final'],
                   1000 * rc['final_ref'],
                   1000 * (rc['final'] - rc['final_ref']), g3(rc['time']),
                   g3(rc['time_ref'])))
    lo, hi = sm['analytic_ratio_range']
    out.append('Against the analytical arrested state (%s), the yield '
               'stress it infers from each grid run\'s final value is %.2f '
               'to %.2f times the run\'s own (right; the grid\'s runs at '
               'the end wall left out).\n' % (
                   'S13' if scene == 'l_flow' else 'S14', lo, hi))
    sc_d = read_result('lflow_scatter') if scene == 'l_flow' else None
    if sc_d:
        variants = [sc_d] + [read_result(n) for n in
                             ('lflow_scatter_tf60', 'lflow_scatter_dx0.00625')]
        variants = [v for v in variants if v]
        out.append('Reproducibility (`python benchmarks/lflow_scatter.py`): '
                   'the default L-flow at tau_y = %g to %g Pa (a %.1f %% span, '
                   'below any measurement\'s resolution), eta_p = %g Pa s. '
                   'Against the surface\'s slope there, %.2f mm/Pa, the final '
                   'value\'s standard deviation places tau_y within the last '
                   'column\'s standard deviation. The surface\'s scatter over '
                   'the grid is %.1f mm.\n' % (
                       sc_d['rows'][0]['tau_y'], sc_d['rows'][-1]['tau_y'],
                       100 * sc_d['tau_span'], sc_d['rows'][0]['eta_p'],
                       -1000 * sc_d['surface_slope'],
                       1000 * sc_d['surface_scatter']))
        out.append('| settings | at rest | final values [mm] | SD [mm] | '
                   'times to 500 mm [s] | SD [s] | tau_y SD from a final '
                   'value [Pa] |')
        out.append('|---|---|---|---|---|---|---|')
        for v in variants:
            st = v.get('settings') or {}
            label = ('the defaults (dx 8.33 mm, --tf 30)' if not st else
                     ', '.join('--%s %g' % kv for kv in sorted(st.items())))
            out.append('| %s | %d of %d | %s | %.1f | %s | %.3f | %.0f |' % (
                label, sum(bool(r['stopped']) for r in v['rows']),
                len(v['rows']),
                ', '.join('%.0f' % (1000 * r['final']) for r in v['rows']),
                1000 * v['final_sd'],
                ', '.join(g3(r['time']) for r in v['rows']), v['time_sd'],
                v['tau_sd_from_final']))
        out.append('')
        out.append('A front still creeping at --tf gets an extrapolated rest '
                   'position (the band of its arrested estimate is wide); a '
                   'run long enough for every front to rest leaves the '
                   'scatter of the resting fronts, whose leading particle '
                   'stops a dx or two apart. The passage time is read early '
                   'and does not depend on the run\'s length.\n')
        for v in variants:
            out.append(prov(v, 'python benchmarks/lflow_scatter.py'))
            out.append('')
    met = (sm['tau_error_max'] is not None and sm['tau_error_max'] <= 0.05
           and sm['eta_error_max'] <= 0.15 and not sm['failed'])
    out.append('**Round-trip targets (tau_y within 5 %%, eta_p within 15 %% '
               'on every pair with a time): %s.**%s\n' % (
                   'met' if met else 'not met',
                   '' if met or not sc_d else
                   ' The fit inverts its surrogate faithfully where the '
                   'model is smooth (the synthetic surrogates of '
                   '`tests/test_fit.py`); what it cannot undo is the forward '
                   'model\'s own scatter in the final value, above, which '
                   'the round trip\'s known runs carry into the value fed '
                   'to the fit: the surrogate\'s runs and the round '
                   'trip\'s end at the same --tf (%s), and %d of the grid\'s '
                   '%d runs were at rest by then.' % (
                       opts or 'the scene\'s', sum(bool(r['stopped'])
                                                   for r in sur['runs']),
                       len(sur['runs']))))
    out.append('![fit round trip](figures/fit_roundtrip_%s.png)\n' % scene)
    out.append('![model against analytical](figures/fit_analytic_%s.png)\n'
               % scene)
    out.append('Surrogate: ' + prov(sur, 'python benchmarks/fit_surrogate.py'))
    out.append('')
    out.append('Round trip: ' + prov(d, 'python benchmarks/fit_roundtrip.py')
               + '\n')


def long_runs(out):
    lr = read_result('long_runs')
    out.append('## Long runs\n')
    if not lr:
        return
    tk, lf = lr['tank_long'], lr['lflow10']
    out.append('`python benchmarks/long_runs.py` runs `%s` and `%s`. Volume '
               'error: n0 / mean(n*) - 1 over the particles off the free '
               'surface, every step.\n' % (tk['command'], lf['command']))
    out.append('| run | steps | particles through a wall | largest volume '
               'error | max \\|u\\| | pressure error |')
    out.append('|---|---|---|---|---|---|')
    out.append('| water at rest, %g s | %d | %d | %s | %.3g m/s = %s of '
               'sqrt(gH) | %s at the end, at most %s |' % (
                   tk['t_end'], tk['steps'], tk['escaped'],
                   pct(tk['volume_error_max_every_step'], 3),
                   tk['u_max_every_step'],
                   pct(tk['u_max_every_step'] / tk['u_scale'], 1),
                   pct(tk['p_rms_error_final']), pct(tk['p_rms_error_max'])))
    out.append('| L-flow, paper settings, %g s | %d | %d | %s | %.3g m/s | '
               '(no exact pressure) |\n' % (
                   lf['t_end'], lf['steps'], lf['escaped'],
                   pct(lf['volume_error_max_every_step'], 3),
                   lf['u_max_every_step']))
    out.append('![long runs](figures/long_runs.png)\n')
    out.append(prov(lr, 'python benchmarks/long_runs.py') + '\n')


def stability(out):
    sm = read_result('stability_map')
    out.append('## Stability map: where methods fail\n')
    if not sm:
        return
    out.append('`python benchmarks/stability_map.py`: every cell is one run '
               'at a fixed time step (`--no-adaptive-timestep`; ours also '
               '`--no-dt-check`) of the Bingham collapse or the L-flow, for '
               'several beta, with our explicit and semi-implicit viscous '
               'steps and with PySPH\'s WCSPH and EDAC as Newtonian fluids of '
               'viscosity eta_0 (PySPH has no yield-stress viscosity; the '
               'same particles). Failed: NaN, a particle out of the domain, '
               'a PPE that does not converge, or a volume error above %s at '
               'any step.\n' % pct(sm['volume_limit'], 0))
    out.append('| scene | method | beta | largest stable dt [s] | smallest '
               'failed dt [s] | explicit viscous limit [s] | CFL limit h/U '
               '[s] |')
    out.append('|---|---|---|---|---|---|---|')
    for scene, methods in sm['boundary'].items():
        for method, betas in methods.items():
            for beta, b in betas.items():
                lim = sm['limits'][scene][beta]
                out.append('| %s | %s | %s | %s | %s | %.2g | %.2g |' % (
                    scene, method, beta, g3(b['largest_stable_dt']),
                    g3(b['smallest_failed_dt']), lim['explicit_viscous'],
                    lim['cfl']))
    out.append('\n![stability map](figures/stability_map.png)\n')
    out.append(prov(sm, 'python benchmarks/stability_map.py') + '\n')


def pressure_limit(out):
    d = section(out, 'pressure_limit', 'The pressure limit of the step',
                'pressure_limit.py')
    if not d:
        return
    out.append('`python benchmarks/pressure_limit.py`: `bingham_incline` '
               '(and a tank of water) from rest for %g s, with the pressure limit off '
               '(`--pressure-cfl 0`) and the step\'s ceiling fixed, and then '
               'with the limit at its default C = %g and the scene\'s ceiling '
               '(docs/theory.md, "The pressure limit of the step"). Each run '
               'is placed at C = dt sqrt(p_floor / rho0) / h, p_floor the '
               'hydrostatic pressure at the floor (rho0 g H cos(angle) on '
               'the incline, rho0 g H in the tank); a run '
               'is unstable when it fails or its largest speed over the second '
               'half of the run is more than %g times that of the smallest '
               'ceiling of its series and more than the stop rule\'s %g '
               'm/s. The '
               'layer is 50 mm deep unless named; the depths and '
               'viscosities are at h / dx = 48 of the 50 mm layer. The '
               'last series is a scene of another kind, `water_at_rest` '
               '(water in a square tank).\n'
               % (d['tf'], d['default_pressure_cfl'], d['growth'],
                  d['stop_speed']))
    out.append('| series | largest stable C | smallest unstable C | with '
               'the limit: stable | steps | C of its median step |')
    out.append('|---|---|---|---|---|---|')
    for x in d['summary']:
        out.append('| %s | %s | %s | %s | %d | %s |' % (
            x['series'], g3(x['largest_stable_C']),
            g3(x['smallest_unstable_C']),
            'yes' if x['default_stable'] else 'no', x['default_steps'],
            g3(x['default_C'])))
    out.append('')
    out.append('The smallest unstable C of the map is %s; with the limit '
               'every case is %s. A frozen pressure would allow C up to '
               '2 / (hdx sqrt(lambda)) = %s, lambda = %s the largest '
               'eigenvalue of the symmetric gradient\'s stiffness on the '
               'lattice (in units of p / (rho0 dx^2), hdx = %g): the step '
               'fails below it.\n' % (
                   g3(d['smallest_unstable_C']),
                   'stable' if d['defaults_all_stable'] else
                   'not stable', g3(d['frozen_pressure_C']),
                   g3(d['lattice_stiffness']), d['hdx']))
    out.append('![pressure limit](figures/pressure_limit.png)\n')
    out.append(prov(d, 'python benchmarks/pressure_limit.py') + '\n')
    dd = read_result('pressure_limit_defaults')
    if not dd:
        out.append(STALE % 'python benchmarks/pressure_limit.py --defaults')
        return
    out.append('`python benchmarks/pressure_limit.py --defaults`: every '
               'scene at its defaults for %d steps with the limit and '
               'without it; where the two end in the same state to the bit '
               '(positions and velocities), the limit never bound.\n'
               % dd['steps'])
    out.append('| scene | same to the bit | time reached, without / with '
               '[s] |')
    out.append('|---|---|---|')
    for r in dd['rows']:
        out.append('| %s | %s | %s / %s |' % (
            r['scene'], 'yes' if r['same_to_the_bit'] else 'no',
            g3(r['t_without']), g3(r['t_with'])))
    out.append('')
    out.append(prov(dd, 'python benchmarks/pressure_limit.py --defaults') +
               '\n')


def f4(x):
    return '-' if x is None else '%.4f' % x


def rest_time(r):
    """When a run stopped, or its last time where it did not."""
    return r['stop_time'] if r['stop_time'] is not None else r['t_final']


def mpi_agreement(out):
    d = section(out, 'mpi_agreement', 'L-flow on two MPI ranks against '
                'the serial run', 'mpi_agreement.py')
    if not d:
        return
    runs = d['runs']
    out.append('`python benchmarks/mpi_agreement.py` (the MPI extra of `bash '
               'run.sh setup-mpi`): the default L-flow (dx = %.4g m, the '
               'implicit viscous step) run to rest serially with its default '
               'solvers, serially with pyamg\'s CG + smoothed aggregation '
               'for both systems (`--ppe-solver amg`, the same tolerances), '
               'and on %d ranks, where PETSc\'s CG + BoomerAMG solves both. '
               'The second serial run is the yardstick: its solves differ '
               'from the first only within the tolerance, as those on ranks '
               'do. "Front diff." is the largest difference of the front from '
               'the first run\'s over their common steps (the steps fall at '
               'the same times); the arrested value is the rest position '
               'from the fit of the late history, with its band. '
               '`tests/test_mpi.py` (`bash run.sh test-mpi`) checks the '
               'run on two ranks against the serial one.\n'
               % (d['dx'], runs[-1]['ranks']))
    out.append('| run | PPE / viscous solver (mean iterations) | steps | '
               'stopped at [s] | arrested L-flow [m] (band) | time to 500 '
               'mm [s] | front diff. [m] | arrested diff. [m] | time loop '
               '[s] |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    for r in runs:
        band = r['l_flow_final_band'] or [None, None]
        out.append('| %s | %s (%.1f) / %s (%.1f) | %d | %s | %.4f (%s-%s) | '
                   '%s | %s | %s | %.0f |' % (
                       r['label'], r['ppe']['solver'],
                       r['ppe']['iterations_mean'], r['viscous']['solver'],
                       r['viscous']['iterations_mean'], r['steps'],
                       g3(rest_time(r)), r['l_flow_final'], f4(band[0]),
                       f4(band[1]), g3(r['time_to_500']),
                       g3(r.get('front_max_difference')),
                       g3(r.get('l_flow_final_difference')), r['run_time']))
    ranks, amg = runs[-1], runs[1]
    closer = (ranks['front_max_difference'] <= amg['front_max_difference']
              and ranks['l_flow_final_difference'] <=
              amg['l_flow_final_difference'])
    out.append('\nOn ranks the front stays within %.2g dx of the serial '
               'run\'s and the arrested value within %.2g dx, against %.2g '
               'dx and %.2g dx for the serial run with the other solvers: '
               'the ranks are %s the serial run than a serial run with '
               'other solvers at the same tolerance. The stop times differ '
               'by up to %.2g s: the stop rule reads a threshold on a speed '
               'that decays to zero, which a small change crosses at another '
               'time.\n' % (
                   ranks['front_max_difference'] / d['dx'],
                   ranks['l_flow_final_difference'] / d['dx'],
                   amg['front_max_difference'] / d['dx'],
                   amg['l_flow_final_difference'] / d['dx'],
                   'no further from' if closer else 'further from',
                   max(abs(rest_time(r) - rest_time(runs[0]))
                       for r in runs[1:])))
    out.append('![L-flow on ranks](figures/mpi_agreement.png)\n')
    out.append(prov(d, 'python benchmarks/mpi_agreement.py') + '\n')


def faults(out):
    out.append('## Bad input, faults, restart and determinism\n')
    out.append('Tests: `tests/test_cli.py`, `tests/test_faults.py`, '
               '`tests/test_determinism.py` (all in the default suite).\n')
    out.append('- Bad input: each parametrised case asserts exit status 2, '
               'one line on stderr and the message naming the parameter, the '
               'value and the allowed range; everything is refused before '
               'anything is compiled.')
    out.append('- A PPE that does not converge names the step, the time, '
               'the solver, the residual, the iterations and the tolerance.')
    out.append('- A particle leaving the domain: the run stops with one line '
               'naming the step and the particle, and writes its last good '
               'state (npz and VTK), from which it restarts.')
    out.append('- Restart: a run restarted from an output file ends with '
               'output files identical, bit for bit, to the uninterrupted '
               'run\'s, and its results.json covers the whole run (the '
               'histories before the restart are read back).')
    out.append('- Determinism: two serial runs write identical files.\n')


def build():
    out = ['# Validation', '',
           '<!-- generated by `python benchmarks/report.py` from '
           'benchmarks/results/*.json; edit benchmarks/report_validation.py, '
           'not this file -->', '',
           'Every number here comes from a JSON file written by a script in '
           'benchmarks/; each section names the command and the commit '
           'that made it. All runs are serial but those of the section on '
           'MPI ranks.', '']
    for part in (tank, rest_state, dam_break, operators, poiseuille,
                 poiseuille_operators, incline, heap, wall_reference,
                 wall_viscosity,
                 collapse, collapse_dx_dt,
                 collapse_references, l_flow,
                 l_flow_converged, dt_relax, late_dt, lflow_cfl, small_dt,
                 step_increments, lflow_spikes, converged_step, lflow_surface,
                 surface_layers, lag_model, surface_test, openfoam_lflow,
                 outer, tau_sweep, materials,
                 slump, channel_collapse, l_box, rheology_fit, long_runs,
                 stability, pressure_limit, mpi_agreement, faults):
        part(out)
    return out
