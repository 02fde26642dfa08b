"""Regenerate docs/performance.md and docs/validation.md from the
benchmark JSON files.

Every number in those two files comes from benchmarks/results/*.json,
written by the script named in each section, which ends with the commit,
command and machine its JSON records (or says it is stale); nothing is
typed in by hand. Running it twice changes nothing.

    python benchmarks/report.py
"""
import os

import report_validation
import scaling as scaling_bench
from common import ROOT, read_result

OUT = os.path.join(ROOT, 'docs', 'performance.md')
VALIDATION = os.path.join(ROOT, 'docs', 'validation.md')
SCRIPTS = {'speed_accuracy': 'speed_accuracy.py',
           'ppe_scaling': 'ppe_scaling.py',
           'profile_step': 'profile_step.py',
           'profile_step_dx0.06': 'profile_step.py --label dx0.06',
           'profile_step_n1e4': 'profile_step.py --label n1e4',
           'lflow_timing': 'lflow_timing.py', 'bingham_cost': 'bingham_cost.py',
           'stability_map': 'stability_map.py',
           'vtk_overhead': 'vtk_overhead.py',
           'serial_regression': 'serial_regression.py --base BASE'}
LOADED = []


def load(name):
    LOADED.append(name)
    return read_result(name)


def f3(x):
    return '-' if x is None else ('%.3g' % x)


def provenance_lines(names):
    """One line per JSON a section read: its commit, command, machine."""
    out = []
    for name in dict.fromkeys(names):
        d = read_result(name)
        if d is not None:
            out.append('- `%s.json`: %s' % (name, report_validation.prov(
                d, 'python benchmarks/' + SCRIPTS.get(name, name + '.py'))))
    return out


def summary(out):
    sa, pp = load('speed_accuracy'), load('ppe_scaling')
    prof = load('profile_step_n1e4')
    if not (sa and pp and prof):
        return
    out.append('## Against the targets\n')
    out.append('| target | measured |')
    out.append('|---|---|')
    cells = []
    for dx, e in sa['ratios'].items():
        if 'ratio' in e:
            cells.append('dx %s: %.1fx (against %s)' % (
                dx, e['ratio'], e['fastest_no_better_peer']))
        else:
            cells.append('dx %s: no PySPH run with an error no better than '
                         'ours finished' % dx)
    out.append('| dam break, same dx: our wall time >= 3x shorter than the '
               'fastest PySPH scheme with an error no better than ours | %s |'
               % '; '.join(cells))
    eq = []
    for dx, e in sa['ratios'].items():
        for k, v in sorted(e['at_equal_error'].items()):
            eq.append('dx %s: %s %s' % (dx, k, 'never reaches it' if
                                         v.get('never_reached') else
                                         '%.1fx' % v['ratio']))
    out.append('| at equal front error on the chart, same ratio or better | '
               '%s |' % '; '.join(eq))
    g = pp['growth_of_time_per_unknown']
    out.append('| AMG time per unknown grows < 2x from 1e3 to 2e5 unknowns '
               '(ICCG beside it) | amg %.2fx (%d to %d unknowns); iccg %.1fx; '
               'auto (the default) %.1fx |' % (
                   g['amg']['growth'], g['amg']['n_small'], g['amg']['n_large'],
                   g['iccg']['growth'], g['auto']['growth']))
    out.append('| PPE under half the step at 1e4 particles | %.0f %% (%d fluid '
               'particles) |' % (100 * prof['ppe_fraction'], prof['n_fluid']))
    sc, ar = load('scaling'), load('amg_reuse')
    if sc:
        for dim in sorted(sc['summary']):
            rs = [r for r in sc['rows'] if str(r['dim']) == dim and r['ok']]
            big = max(rs, key=lambda r: r['particles'])
            growth, n = scaling_bench.amg_growth(sc['rows'], int(dim))
            where = 'over the AMG runs'
            if len(n) < 2:       # no solver switch within the sweep
                growth = sc['summary'][dim]['growth_exponent']
                where = 'from 1e4 particles'
            worst = max((v, k) for k, v in growth.items()
                        if v is not None and k != 'total')
            out.append('| %sD: 1e6 particles on one machine (or the largest '
                       'that fits), nothing in a step growing faster than '
                       'N log N (slope 1.09 over 1e4-1e6) | largest run %d '
                       'particles (%d fluid), %.3g GB peak, %.3g s per step; '
                       '%s the steepest part is %s, slope %.2f, the step '
                       '%.2f (from 1e4 particles: %.2f) |' % (
                           dim, big['particles'], big['fluid'],
                           big['peak_memory'] / 1e9, big['ms_total'] / 1e3,
                           where, worst[1], worst[0], growth['total'],
                           sc['summary'][dim]['growth_exponent']['total']))
    mj = load('main_job')
    if mj:
        o = mj['summary']['openmp']
        out.append('| main job (`bash run.sh main`) time loop <= %.0f s '
                   '(stretch %.0f s) | %.1f s (median of %d, %d steps; '
                   'serial %.1f s): %s |' % (
                       mj['target'], mj['stretch'], o['median_time_loop'],
                       mj['repeats'], o['steps'],
                       mj['summary']['serial']['median_time_loop'],
                       'met' if mj['target_met'] else 'not met'))
    c3 = load('cost_3d')
    if c3:
        rows3 = [r for r in c3['rows'] if r['label'].startswith('ours 3D')]
        out.append('| 3D: OpenMP at 2 threads >= 1.6x on the 3D scenes; the '
                   '3D time per particle per step within 2x of the 2D '
                   'figure | %s |' % '; '.join(
                       '%s: %.2fx (%s), %.2f of 2D per particle-step' % (
                           r['label'][len('ours 3D '):], r['openmp_speedup'],
                           'met' if r['openmp_speedup'] >= 1.6 else
                           'not met', r['over_2d']) for r in rows3))
    ms, reg = load('mpi_scaling'), load('serial_regression')
    if ms:
        two = [r for r in ms['strong'] if r['ranks'] == 2][0]
        out.append('| MPI: two ranks give the serial dam-break front; strong '
                   'and weak scaling on 1, 2, 4 ranks | front after %d steps '
                   'within %.2g of the serial run (Z/L); strong efficiency '
                   '%s; weak %s (on %d cores: below 1, not met as speed) |'
                   % (ms['steps'], two['front_difference'], ', '.join(
                       '%d: %.2f' % (r['ranks'], r['efficiency'])
                       for r in ms['strong']), ', '.join(
                       '%d: %.2f' % (r['ranks'], r['efficiency'])
                       for r in ms['weak']), ms['cores']))
    ag = load('mpi_agreement')
    if ag:
        r, y = ag['runs'][-1], ag['runs'][1]
        out.append('| MPI: two ranks give the L-flow history of the serial '
                   'run and the same arrested value | front within %.2g m, '
                   'arrested value %.4f m against %.4f m serial (within %.2g '
                   'm; a serial run with other solvers at the same tolerance: '
                   '%.2g m and %.2g m) |' % (
                       r['front_max_difference'], r['l_flow_final'],
                       ag['runs'][0]['l_flow_final'],
                       r['l_flow_final_difference'],
                       y['front_max_difference'],
                       y['l_flow_final_difference']))
    if reg:
        out.append('| serial speed does not regress (dam break before and '
                   'after, one run) | median time loop ratio %.3f (after / '
                   'before %s) |' % (reg['ratio_head_over_base'],
                                     reg['base'][:7]))
    if ar:
        best = min(ar['rows'], key=lambda r: r['run_ratio'])
        out.append('| AMG hierarchy reused across steps, the set-up saved '
                   'shown | --amg-reuse %d: set-up %.2fx, time loop %.2fx of '
                   'a full set-up per step |' % (
                       best['reuse'], best['setup_ratio'], best['run_ratio']))
    out.append('')


def speed_accuracy(out):
    d = load('speed_accuracy')
    if not d:
        return
    out.append('## Dam break: speed against accuracy, against PySPH\'s schemes\n')
    out.append('`python benchmarks/speed_accuracy.py` (one run, one scheme at a '
               'time, to t = %.2f s, T = 2.83). Wall time is the time loop '
               '(compilation and set-up excluded), the same clock for every '
               'scheme. Front error: RMS of Z/L for T <= 2.8 against the '
               'converged front (%s) and against Martin & Moyce (1952). '
               'PySPH\'s runs go through `benchmarks/pysph_dam_break.py`, '
               'which gives them h = 1.3 dx and m = rho dx^2 at every dx '
               '(PySPH\'s example keeps its dx = 0.03 values) and SISPH its '
               'intended dt = 0.125 h / sqrt(2 g H) (the example falls back '
               'to 1e-3 s); the others use the time step of PySPH\'s '
               'example. Every peer that runs is timed twice, with PySPH\'s '
               'default neighbour search and with its neighbour cache '
               '(`--cache-nnps`, on by default in isph_bingham), and its '
               'row is the faster run (both times in the table). A run '
               'under 5 s is repeated and its time is the median of 5, one under '
               '20 s the median of 3. The '
               'converged front is an EDAC run, which favours EDAC in the '
               'first error column. Its dx divides the 1 x 2 m column: the '
               'lattice holds floor(L / dx) cells, so at dx = 0.06 and 0.03 '
               'every scheme\'s column is 0.96 and 0.99 m wide, and 1 m at '
               'dx = 0.02 and in the reference.\n' % (d['tf'], d['reference']))
    out.append('| scheme | dx | fluid particles | steps | mean dt [ms] | '
               'wall time [s] | peer: default / cached neighbours [s] | '
               'us / particle / step | error vs converged | '
               'error vs M&M | notes |')
    out.append('|---|---|---|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        if r.get('failed') and 'wall_time' not in r:
            out.append('| %s | %g | | | | | | | | | failed: %s |'
                       % (r['scheme'], r['dx'], r['reason']))
            continue
        note = ('**failed**: ' + r['reason']) if r.get('failed') else (
            '%d particles ended in a wall' % r['n_outside']
            if r.get('n_outside') else '')
        both = ('%s / %s' % (f3(r['wall_time_default_nnps']),
                             f3(r['wall_time_cache_nnps']))
                if 'wall_time_default_nnps' in r else '')
        out.append('| %s | %g | %d | %d | %.3g | %.3g | %s | %.3g | %.3g | %.3g '
                   '| %s |'
                   % (r['scheme'], r['dx'], r['n_fluid'], r['steps'],
                      1e3 * r['dt_mean'], r['wall_time'], both,
                      r['us_per_particle_step'],
                      r['front_rms_vs_reference'],
                      r['front_rms_vs_martin_moyce'], note))
    out.append('')
    out.append('Ratios (same dx): our wall time against the fastest PySPH '
               'scheme whose error against the converged front is no better '
               'than ours, and, on the chart, the time each PySPH scheme '
               'needs to reach our error (log-log interpolation between its '
               'resolutions; "never" when its best error is worse):\n')
    out.append('| dx | ours [s] | our error | fastest no-better peer | its time [s] | ratio | at equal error |')
    out.append('|---|---|---|---|---|---|---|')
    for dx, e in d['ratios'].items():
        eq = ', '.join('%s %s' % (k, ('never (best %.3g)' % v['best_error'])
                                  if v.get('never_reached') else
                                  '%.1fx' % v['ratio'])
                       for k, v in sorted(e['at_equal_error'].items()))
        out.append('| %s | %.3g | %.3g | %s | %s | %s | %s |' % (
            dx, e['ours_wall_time'], e['ours_error'],
            e.get('fastest_no_better_peer', '-'), f3(e.get('peer_wall_time')),
            ('**%.1fx**' % e['ratio']) if 'ratio' in e else '-', eq or '-'))
    out.append('\n![speed against accuracy](figures/speed_accuracy.png)\n')


def ppe_scaling(out):
    d = load('ppe_scaling')
    if not d:
        return
    out.append('## PPE solvers: scaling with the number of unknowns\n')
    out.append('`python benchmarks/ppe_scaling.py`: the PPE of our dam break '
               '(step 3) at dx = 0.045 ... 0.0032 m, in the order a run gives '
               'it to the solver (reverse Cuthill-McKee, `--ppe-order rcm`), '
               'each registered solver from a zero initial guess to '
               '||b - Ax|| / ||b|| <= 1e-6, median of 3 runs in one '
               'process.\n')
    names = sorted({r['solver'] for r in d['rows']})
    ns = sorted({r['unknowns'] for r in d['rows']})
    out.append('| unknowns | ' + ' | '.join(
        '%s: setup + solve [ms] (iterations)' % n for n in names) + ' |')
    out.append('|---|' + '---|' * len(names))
    for n in ns:
        cells = []
        for name in names:
            r = [x for x in d['rows'] if x['solver'] == name and
                 x['unknowns'] == n]
            cells.append('%.3g + %.3g (%d)' % (1e3 * r[0]['setup_time'],
                                               1e3 * r[0]['solve_time'],
                                               r[0]['iterations'])
                         if r else '-')
        out.append('| %d | %s |' % (n, ' | '.join(cells)))
    out.append('')
    out.append('Time per unknown, smallest to largest system:\n')
    out.append('| solver | us / unknown at %d | at %d | growth |' % (ns[0], ns[-1]))
    out.append('|---|---|---|---|')
    for name, g in sorted(d['growth_of_time_per_unknown'].items()):
        out.append('| %s | %.3g | %.3g | %.2fx |' % (name, g['us_small'],
                                                    g['us_large'], g['growth']))
    best = {}
    for n in ns:
        rr = [x for x in d['rows'] if x['unknowns'] == n]
        b = min(rr, key=lambda x: x['setup_time'] + x['solve_time'])
        best[n] = b['solver']
    out.append('\nFastest per system (setup + solve, one solve per matrix as '
               'in a run): ' + ', '.join('%d: %s' % kv for kv in best.items())
               + '.\n')
    out.append('![PPE scaling](figures/ppe_scaling.png)\n')


def profiles(out):
    rows = []
    for name, label in (('profile_step_dx0.06', 'dam break dx = 0.06'),
                        ('profile_step', 'dam break dx = 0.03'),
                        ('profile_step_n1e4', 'dam break dx = 0.014')):
        d = load(name)
        if d:
            rows.append((label, d))
    if not rows:
        return
    out.append('## Where a step goes\n')
    out.append('From PySPH\'s own profiler (ms per step); the commands: %s.\n'
               % ', '.join('`%s`' % d['command'] for _, d in rows))
    parts = []
    for _, d in rows:
        for k in d['ms_per_step']:
            if k not in parts:
                parts.append(k)
    out.append('| part | ' + ' | '.join('%s (%d fluid)' % (l, d['n_fluid'])
                                         for l, d in rows) + ' |')
    out.append('|---|' + '---|' * len(rows))
    for k in parts:
        out.append('| %s | %s |' % (k, ' | '.join(
            f3(d['ms_per_step'].get(k)) for _, d in rows)))
    out.append('| **total** | %s |' % ' | '.join(
        '**%.3g**' % (1e3 * d['run_time'] / d['steps']) for _, d in rows))
    out.append('| PPE share of the step | %s |' % ' | '.join(
        '%.0f %%' % (100 * d['ppe_fraction']) for _, d in rows))
    out.append('| mean PPE iterations (solver) | %s |' % ' | '.join(
        '%.1f (%s)' % (d['ppe']['iterations_mean'],
                       d['ppe'].get('solver_used_last', '?'))
        for _, d in rows))
    out.append('')


def solver_crossover_3d(out):
    d = load('solver_crossover_3d')
    if not d:
        return
    out.append('## 3D: MDIC-CG against AMG-CG\n')
    out.append('`python benchmarks/solver_crossover_3d.py`: the slump flow\'s '
               'own PPE (tolerance 1e-6) and implicit viscous system (three '
               'velocity components, 1e-8) at its second step, solved as a '
               'run solves them (one set-up, then each column), from zero, '
               'AMG with a full set-up; median of the repeats. auto takes '
               'AMG from 5e4 unknowns in 2D and from 1e6 in 3D.\n')
    out.append('| system | unknowns (entries / row) | mdiccg [s] (iterations) '
               '| amg [s] (iterations) | amg / mdiccg |')
    out.append('|---|---|---|---|---|')
    keys = sorted({(r['system'], r['unknowns']) for r in d['rows']})
    for kind, n in keys:
        rr = {r['solver']: r for r in d['rows']
              if r['system'] == kind and r['unknowns'] == n}
        m, a = rr.get('mdiccg'), rr.get('amg')
        if not (m and a):
            continue
        out.append('| %s | %d (%.1f) | %.3g (%s) | %.3g (%s) | %.2f |' % (
            kind, n, m['nnz_per_row'], m['time'],
            '+'.join(map(str, m['iterations'])), a['time'],
            '+'.join(map(str, a['iterations'])), a['time'] / m['time']))
    out.append('\n![3D solver crossover](figures/solver_crossover_3d.png)\n')


def amg_reuse(out):
    d = load('amg_reuse')
    if not d:
        return
    out.append('## AMG: the hierarchy kept across steps\n')
    out.append('`python benchmarks/amg_reuse.py`: the dam break at dx = %g m '
               'to t = %g s with `--ppe-solver amg`, once per `--amg-reuse R` '
               '(R = 0: a full Ruge-Stuben set-up for every PPE matrix; R > '
               '0: the coarse grids and interpolation of a full set-up serve '
               'up to R further matrices, only the Galerkin products made '
               'anew), one run at a time. Seconds are summed over the run; '
               'ratios are against R = 0 in the same sweep; the front column '
               'is the largest difference in Z/L from the run with R = 0.\n'
               % (d['dx'], d['tf']))
    out.append('| R | steps | set-ups full + kept | AMG set-up [s] | CG solve '
               '[s] | set-up ratio | set-up + solve ratio | CG iterations '
               'mean (max) | time loop [s] (ratio) | front: rms vs reference '
               '/ max diff. vs R = 0 |')
    out.append('|---|---|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %d | %d | %d + %d | %.3g | %.3g | %.2f | %.2f | %.2f '
                   '(%d) | %.4g (%.2f) | %.4f / %.2g |' % (
                       r['reuse'], r['steps'], r['full_setups'],
                       r['kept_setups'], r['setup_time'], r['solve_time'],
                       r['setup_ratio'], r['ppe_ratio'], r['iterations_mean'],
                       r['iterations_max'], r['run_time'], r['run_ratio'],
                       r['front_rms_vs_reference'],
                       r['front_max_difference']))
    out.append('\n![AMG reuse](figures/amg_reuse.png)\n')


def ppe_part(row):
    """Seconds a step in the PPE's assembly, set-up and solve."""
    return row['assembly_time'] + row['setup_time'] + row['solve_time']


def mpi_scaling(out):
    d = load('mpi_scaling')
    if not d:
        return
    out.append('## Several MPI ranks: strong and weak scaling\n')
    out.append('`python benchmarks/mpi_scaling.py` (the MPI extra of `bash '
               'run.sh setup-mpi`): the dam break for %d steps from rest on '
               '1, 2 and 4 ranks of this %d-core machine (4 oversubscribed: '
               'correctness, not speed). Strong: dx = %g m on every count; '
               'weak: dx / sqrt(P) on P ranks, the particles a rank of the '
               'one-rank run. One rank is the serial run with its default '
               'PPE solver; more solve the PPE with PETSc CG + BoomerAMG. '
               'Seconds a step are rank 0\'s; the front column is Z/L after '
               'the last step, minus the one-rank run\'s.\n'
               % (d['steps'], d['cores'], d['dx']))
    out.append('| scaling | ranks | particles | PPE solver | s / step | PPE '
               'assembly / set-up / solve [s / step] | CG iterations | '
               'efficiency | front diff. |')
    out.append('|---|---|---|---|---|---|---|---|---|')
    for name in ('strong', 'weak'):
        for r in d[name]:
            out.append('| %s | %d | %d | %s | %.4g | %.3g / %.3g / %.3g | '
                       '%.1f | %.2f | %s |' % (
                           name, r['ranks'], r['particles'], r['solver'],
                           r['step_time'], r['assembly_time'],
                           r['setup_time'], r['solve_time'],
                           r['iterations_mean'], r['efficiency'],
                           '%.2g' % r['front_difference']
                           if 'front_difference' in r else '-'))
    out.append('\n![MPI scaling](figures/mpi_scaling.png)\n')
    w1, w2 = d['weak'][0], d['weak'][1]
    n_rank = w1['particles']
    out.append('On paper, to 1e8 particles: at the weak-scaling load of '
               '%d particles a rank that takes %.0f ranks. If the weak '
               'efficiency measured from 1 to 2 ranks here (%.2f, where the '
               'second rank shares two cores with other work) held to '
               'there, a step would take %.3g s; BoomerAMG\'s CG iterations '
               'went from %.1f to %.1f between 2 and %d ranks, which is '
               'the property that published hypre scaling rests on. The '
               'anchor is Guo et al. (2018, docs/theory.md references), '
               'ISPH with PETSc and BoomerAMG on 1e8 particles. From one '
               'rank to two at the same load a rank, the PPE\'s parts grow '
               'by %.3g s a step (BoomerAMG\'s set-up, made anew each step, '
               'by %.3g s of it) and the rest of the step, which holds '
               'PySPH\'s manager (migration, remote copies, Zoltan) and the '
               'equations, by %.3g s (chart above): these are what such a '
               'run would first have to cut.\n'
               % (n_rank, 1e8 / n_rank, w2['efficiency'],
                  w1['step_time'] / w2['efficiency'],
                  d['weak'][1]['iterations_mean'],
                  d['weak'][-1]['iterations_mean'], d['weak'][-1]['ranks'],
                  ppe_part(w2) - ppe_part(w1),
                  w2['setup_time'] - w1['setup_time'],
                  (w2['step_time'] - ppe_part(w2)) -
                  (w1['step_time'] - ppe_part(w1))))
    reg = load('serial_regression')
    if reg:
        out.append('Serial speed across the change that brought the ranks '
                   '(`python benchmarks/serial_regression.py --base %s`, '
                   'both trees in one run, alternately, %d times each): the '
                   'dam break at dx = %g m to t = %g s, median time loop %.3g '
                   's before and %.3g s after, ratio %.3f; the front\'s rms '
                   'against the reference %.5f before and %.5f after.\n' % (
                       reg['base'][:7], reg['repeat'], reg['dx'], reg['tf'],
                       reg['median_run_time']['base'],
                       reg['median_run_time']['head'],
                       reg['ratio_head_over_base'], reg['front_rms_base'],
                       reg['front_rms_head']))


def amg_interpolation(out):
    d = load('amg_interpolation')
    if not d:
        return
    out.append('## AMG: classical against direct interpolation\n')
    out.append('`python benchmarks/amg_interpolation.py`: the systems a run '
               'hands its solvers (the dam-break PPE in 2D; the slump flow\'s '
               'implicit viscous matrix and PPE in 3D), set up by pyamg\'s '
               'Ruge-Stuben solver with each interpolation and solved by '
               'AMG-preconditioned CG from zero to the run\'s tolerance, '
               'median of %d. `amg` uses direct interpolation.\n'
               % d['repeat'])
    out.append('| system | unknowns (entries / row) | interpolation | set-up '
               '[s] | solve [s] | iterations | operator complexity |')
    out.append('|---|---|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %dD %s, dx = %g m | %d (%.1f) | %s | %.3g | %.3g | %d | '
                   '%.2f |' % (r['dim'], r['system'], r['dx'], r['unknowns'],
                               r['nnz_per_row'], r['interpolation'],
                               r['setup_time'], r['solve_time'],
                               r['iterations'], r['operator_complexity']))
    out.append('')


def scaling(out):
    d = load('scaling')
    if not d:
        return
    out.append('## One machine: memory and time per step against N\n')
    out.append('`python benchmarks/scaling.py`: %d steps from release of the '
               'dam break (2D) and the slump flow (3D, semi-implicit viscous '
               'step) at dx for a target number of fluid particles, serial, '
               'one run at a time. Particles count fluid and solid; memory is '
               'the process\'s peak resident set; parts are per step, from '
               'PySPH\'s profile and the PPE\'s own timers.\n' % d['steps'])
    out.append('| dim | particles (fluid) | peak memory [GB] | bytes / '
               'particle | ms / step | us / particle-step | PPE unknowns | '
               'PPE iterations (solver) |')
    out.append('|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        if not r['ok']:
            out.append('| %d | target %.3g fluid: failed | %.3g | | | | | '
                       '%s |' % (r['dim'], r['target'],
                                 r['peak_memory'] / 1e9, r['error']))
            continue
        out.append('| %d | %d (%d) | %.3g | %.0f | %.4g | %.3g | %d | %.1f '
                   '(%s) |' % (r['dim'], r['particles'], r['fluid'],
                               r['peak_memory'] / 1e9,
                               r['bytes_per_particle'], r['ms_total'],
                               r['us_per_particle_step'], r['ppe_unknowns'],
                               r['ppe_iterations'], r['ppe_solver']))
    out.append('')
    dims = sorted(d['summary'])
    names = sorted({k for dim in dims
                    for k in d['summary'][dim]['growth_exponent']})
    amg = {dim: scaling_bench.amg_growth(d['rows'], int(dim))
           for dim in dims}
    out.append('Growth exponent of each part (slope of log time per step '
               'against log particles; N log N is 1.09 over 1e4-1e6): fitted '
               'from 1e4 particles up, and over the runs whose PPE took AMG '
               '(a fit across the switch from MDIC-CG, whose set-up is almost '
               'free, overstates the PPE\'s growth); the marginal memory is the '
               'slope of peak memory against particles:\n')
    out.append('| part | ' + ' | '.join(
        '%sD from 1e4 | %sD AMG runs (%s particles)' % (
            k, k, ', '.join('%d' % n for n in amg[k][1]) or 'none')
        for k in dims)
        + ' |')
    out.append('|---|' + '---|' * (2 * len(dims)))
    for k in names:
        out.append('| %s | %s |' % (k, ' | '.join(
            '%s | %s' % (f3(d['summary'][dim]['growth_exponent'].get(k)),
                         f3(amg[dim][0].get(k))) for dim in dims)))
    out.append('| marginal bytes per particle | %s |' % ' | '.join(
        '%s | ' % f3(d['summary'][dim]['marginal_bytes_per_particle'])
        for dim in dims))
    for dim, p in sorted((d.get('kept_rows_provenance') or {}).items()):
        out.append('\nThe %sD rows were kept from an earlier sweep: %s' % (
            dim, report_validation.prov(dict(provenance=p),
                                        'python benchmarks/scaling.py')))
    out.append('\n![scaling](figures/scaling.png)\n')


def main_job(out):
    d = load('main_job')
    if not d:
        return
    out.append('## The main job: time loop against its target\n')
    out.append('`%s`: what `bash run.sh main` runs (`%s`, VTK written) and '
               'the same serially, %d times each, alternating; medians. '
               'The target is a time loop of at most %.0f s (stretch %.0f '
               's).\n' % (d['command'], d['summary']['openmp']['command'],
                          d['repeats'], d['target'], d['stretch']))
    out.append('| run | steps | simulated [s] | arrested value [m] | time '
               'loops [s] | median [s] | ms / step |')
    out.append('|---|---|---|---|---|---|---|')
    for mode, s in d['summary'].items():
        out.append('| `%s` | %d | %.3g | %.6f | %s | %.1f | %.2f |' % (
            s['command'], s['steps'], s['t_final'], s['l_flow_final'],
            ', '.join('%.1f' % x for x in s['time_loops']),
            s['median_time_loop'], s['ms_per_step']))
    out.append('\nOpenMP against serial: %.2fx; the two give %s. The target '
               'is %s: the median is %.2fx the %.0f s.\n' % (
                   d['openmp_speedup'],
                   'the same steps and arrested value to the bit'
                   if d['identical'] else 'DIFFERENT results',
                   'met' if d['target_met'] else 'not met',
                   d['summary']['openmp']['median_time_loop'] / d['target'],
                   d['target']))
    out.append('Where a step goes (ms per step, the last run of each):\n')
    keys = sorted(d['summary']['openmp']['parts_ms_per_step'],
                  key=lambda k: -d['summary']['openmp'][
                      'parts_ms_per_step'][k])
    out.append('| part | ' + ' | '.join(d['summary']) + ' |')
    out.append('|---|' + '---|' * len(d['summary']))
    for k in keys:
        out.append('| %s | %s |' % (k, ' | '.join(
            '%.3f' % s['parts_ms_per_step'].get(k, 0.0)
            for s in d['summary'].values())))
    # what PySPH's profile does not cover: its own loop between the parts
    out.append('| PySPH\'s loop between these parts (the rest of that run) '
               '| %s |' % ' | '.join(
                   '%.3f' % (1e3 * d['runs'][m][-1]['run_time'] / s['steps'] -
                             sum(s['parts_ms_per_step'].values()))
                   for m, s in d['summary'].items()))
    out.append('\n![main job](figures/main_job.png)\n')
    b = load('main_job_baseline')
    if b:
        out.append('`%s`: `%s` of commit %s and of the commit named below, '
                   'in %d pairs, one after the other; the machine\'s speed '
                   'drifts over minutes, so the ratio within each pair '
                   'measures the change. Time loops [s]: baseline %s; '
                   'current %s. Ratios current / baseline: %s, median %.3f '
                   '(%s).\n' % (
                       b['command'], b['run'], b['baseline'][:10],
                       b['repeats'], ', '.join(
                           '%.1f' % x['run_time'] for x in
                           b['runs']['baseline']),
                       ', '.join('%.1f' % x['run_time'] for x in
                                 b['runs']['current']),
                       ', '.join('%.3f' % r for r in b['ratios']),
                       b['median_ratio'],
                       'the same steps and arrested value to the bit'
                       if b['identical'] else 'different results'))
        out.append('![main job against a baseline](figures/'
                   'main_job_baseline.png)\n')


def lflow(out):
    d = load('lflow_timing')
    if not d:
        return
    out.append('## The L-flow with the paper\'s settings: wall time\n')
    out.append('`%s`%s:\n' % (
        d.get('command', 'python benchmarks/lflow_timing.py'),
        ' (the serial run to the stop read from its directory)'
        if '--serial-run' in d.get('command', '') else ''))
    out.append('| run | steps | simulated [s] | wall time of the time loop [s] | ms / step |')
    out.append('|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %s | %d | %.3g | %.4g | %.3g |' % (
            r['label'], r['steps'], r['t_end'], r['run_time'],
            1e3 * r['run_time'] / r['steps']))
    if 'openmp_speedup' in d:
        out.append('\nOpenMP (%s threads) against serial on the same segment: '
                   '%.2fx.\n' % (d.get('threads', '?'), d['openmp_speedup']))


def cost_3d(out):
    d = load('cost_3d')
    if not d:
        return
    out.append('## 2D and 3D: cost per particle and step, serial and OpenMP\n')
    out.append('`%s`: a fixed number of steps of each case, serial and with '
               '`--openmp` (%d threads), medians of the repeats. Per particle '
               'counts every particle, fluid and solid; PySPH\'s WCSPH dam '
               'break takes an acoustic time step, so only its cost per step '
               'compares.\n' % (d['provenance']['command'], d['omp_threads']))
    out.append('| case | particles (fluid) | time loop [s] serial / OpenMP | '
               'us per particle-step serial / OpenMP | OpenMP speed-up | '
               'serial cost over ours 2D |')
    out.append('|---|---|---|---|---|---|')
    for r in d['rows']:
        out.append('| %s | %d (%d) | %.3g / %.3g | %.3g / %.3g | %.2fx | '
                   '%.2f |' % (
                       r['label'], r['particles'], r['fluid'],
                       r['serial_time_loop'], r['openmp_time_loop'],
                       r['serial_us_per_particle_step'],
                       r['openmp_us_per_particle_step'], r['openmp_speedup'],
                       r['over_2d']))
    out.append('\n![cost per particle and step](figures/cost_3d.png)\n')
    b = load('cost_3d_baseline')
    if b:
        out.append('`%s`: our cases at commit %s and at the commit named '
                   'below, in %d pairs, one after the other (the ratio '
                   'within each pair measures the change; the machine\'s '
                   'speed drifts over minutes).\n' % (
                       b['provenance']['command'], b['baseline'][:10],
                       b['repeats']))
        out.append('| case | mode | time loops [s] baseline | current | '
                   'ratios current / baseline | median ratio | last dump '
                   'the same to the bit |')
        out.append('|---|---|---|---|---|---|---|')
        for r in b['rows']:
            out.append('| %s | %s | %s | %s | %s | %.3f | %s |' % (
                r['label'], r['mode'],
                ', '.join('%.2f' % x for x in r['baseline']),
                ', '.join('%.2f' % x for x in r['current']),
                ', '.join('%.3f' % x for x in r['ratios']),
                r['median_ratio'], 'yes' if r['identical'] else 'no'))
        out.append('\n![cost against a baseline](figures/'
                   'cost_3d_baseline.png)\n')


def bingham(out):
    d = load('bingham_cost')
    if not d:
        return
    out.append('## Bingham scenes: error against cost\n')
    out.append('`python benchmarks/bingham_cost.py` (serial, --no-vtk, one '
               'dump at the end; run time of the time loop)%s:\n'
               % (', measured at commit %s' % d['commit']
                  if d.get('commit') else ''))
    out.append('| scene | resolution | beta | viscous step | steps | run time [s] | error | note |')
    out.append('|---|---|---|---|---|---|---|---|')
    for r in d['rows']:
        res = ('H/dx = %d' % r['H_over_dx']) if 'H_over_dx' in r else \
            'dx = %g mm' % (1000 * r['dx'])
        if r.get('skipped'):
            out.append('| %s | %s | %g | %s | | | | not run: %s |' % (
                r['scene'], res, r['beta'], r['viscous_step'], r['skipped']))
            continue
        note = ''
        if r['scene'] == 'bingham_collapse':
            note = 'runout %+.1f %%, %s' % (
                100 * r['runout_error'], 'stopped at %.2f s' % r['stop_time']
                if r.get('stop_time') else 'not stopped')
        else:
            note = 'yield surface off by %.2f dx' % r[
                'yield_surface_error_over_dx']
        out.append('| %s | %s | %g | %s | %d | %.3g | %.3g | %s |' % (
            r['scene'], res, r['beta'], r['viscous_step'], r['steps'],
            r['run_time'], r['error'], note))
    out.append('\n![Bingham cost](figures/bingham_cost.png)\n')


def resolution(out):
    """Each example's default resolution against its accuracy target, and
    the work a scene skips, from the charts' JSON."""
    sa, bc = load('speed_accuracy'), load('bingham_cost')
    if not (sa and bc):
        return
    out.append('## Resolution and work per scene\n')
    out.append('The default resolution of each example is the coarsest on its '
               'chart whose error meets the scene\'s target:\n')
    out.append('| example | target | resolution: error (chart) | default |')
    out.append('|---|---|---|---|')
    ours = sorted((r['dx'], r['front_rms_vs_reference']) for r in sa['rows']
                  if r['scheme'] == 'isph_bingham' and not r.get('failed'))
    from common import scene
    apps = {k: scene(k) for k in ('water_dam_break', 'bingham_poiseuille',
                                  'bingham_collapse', 'l_flow',
                                  'water_at_rest')}
    dx_of = {k: a.dx for k, a in apps.items()}
    out.append('| water_dam_break | front RMS vs converged <= 0.05 | %s | dx = %g |'
               % (', '.join('dx %g: %.3f' % p for p in sorted(ours, reverse=True)),
                  dx_of['water_dam_break']))
    po = sorted((r['H_over_dx'], r['error']) for r in bc['rows']
                if r['scene'] == 'bingham_poiseuille' and r['beta'] == 0.5
                and r['viscous_step'] == 'implicit' and 'error' in r)
    out.append('| bingham_poiseuille | profile L2 <= 2 %% with >= 20 particles '
               'across H (the issue\'s floor) | %s | H/dx = %g |'
               % (', '.join('H/dx %d: %.2f %%' % (n, 100 * e) for n, e in po),
                  apps['bingham_poiseuille'].H / dx_of['bingham_poiseuille']))
    co = sorted(((r['dx'], r['error'], r['stopped']) for r in bc['rows']
                 if r['scene'] == 'bingham_collapse'), reverse=True)
    out.append('| bingham_collapse | runout within 10 %% and stopped | %s | dx = %g mm |'
               % (', '.join('dx %g mm: %.1f %%%s' % (1000 * d, 100 * e,
                                                     '' if st else ' (not stopped)')
                            for d, e, st in co),
                  1000 * dx_of['bingham_collapse']))
    out.append('| l_flow | the paper\'s particle count | - | dx = %g mm |'
               % (1000 * dx_of['l_flow']))
    out.append('| water_at_rest | p RMS <= 1 %%, max\\|u\\| <= 1 %% sqrt(gH) | '
               '(docs/validation.md) | H/dx = %g |'
               % (apps['water_at_rest'].H / dx_of['water_at_rest']))
    out.append('')
    inv = {r['dx']: r['front_rms_vs_reference'] for r in sa['rows']
           if r['scheme'] == 'isph_bingham_inviscid' and not r.get('failed')}
    vis = {r['dx']: (r['front_rms_vs_reference'], r['wall_time'])
           for r in sa['rows'] if r['scheme'] == 'isph_bingham'
           and not r.get('failed')}
    tinv = {r['dx']: r['wall_time'] for r in sa['rows']
            if r['scheme'] == 'isph_bingham_inviscid' and not r.get('failed')}
    out.append('Skipping the viscous operator for water (`--viscous-step '
               'none`; Re ~ 1e6) on the dam break: ' + ', '.join(
                   'dx %g: error %.3f instead of %.3f, %.2fx faster'
                   % (d, inv[d], vis[d][0], vis[d][1] / tinv[d])
                   for d in sorted(inv, reverse=True) if d in vis) +
               '. %s the default keeps it; the option is there for users who '
               'need the speed. Skipped where it costs '
               'nothing: the yield-stress branch of the viscosity when '
               'tau_y = 0 (the compiled function returns eta_p at once) and '
               'the kernel-gradient correction on particles off the free '
               'surface (only surface particles use it; bit-identical '
               'output).\n' % verdict(inv, vis, apps['water_dam_break']))
    st = {r['dx']: (r['front_rms_vs_reference'], r['wall_time'])
          for r in sa['rows'] if r['scheme'] == 'isph_bingham_stress'
          and not r.get('failed')}
    if st:
        out.append('For water (tau_y = 0) the default explicit viscous term is '
                   'the one-pass Laplacian (S4b) instead of the paper\'s '
                   'two-pass stress operator (S3)-(S4) '
                   '(`--viscous-operator stress`): ' + ', '.join(
                       'dx %g: error %.4f instead of %.4f, %.2fx faster'
                       % (d, vis[d][0], st[d][0], st[d][1] / vis[d][1])
                       for d in sorted(st, reverse=True) if d in vis) +
                   '. Bingham scenes (tau_y > 0) keep the stress operator.\n')


def verdict(inv, vis, app):
    """Why the dam break keeps its viscous term, from the chart: a loss
    at its default dx decides; a gain at another dx is named beside it."""
    d0 = app.dx
    # differences under 1 % count as none
    worse = [d for d in sorted(inv, reverse=True) if d in vis and
             inv[d] > 1.01 * vis[d][0]]
    better = [d for d in sorted(inv, reverse=True) if d in vis and
              inv[d] < 0.99 * vis[d][0]]
    if d0 not in worse:
        return ('The chart shows no loss at the default dx = %g; yet' % d0)
    text = ('The chart shows a loss against the converged front at dx %s, '
            'including the default dx = %g' % (
                ', '.join('%g' % d for d in worse), d0))
    if better:
        text += (' (and a gain at dx %s: the front error of one run moves '
                 'by tens of per cent when only the CFL number changes)'
                 % ', '.join('%g' % d for d in better))
    return text + ', so'


def vtk(out):
    d = load('vtk_overhead')
    if not d:
        return
    m = d['median']
    out.append('## Cost of VTK output\n')
    out.append('`python benchmarks/vtk_overhead.py` (dam break, %d dumps, %d '
               'runs each way, alternating; medians):\n' % (d['dumps'],
                                                            d['repeat']))
    out.append('| | wall time |')
    out.append('|---|---|')
    out.append('| run without VTK (`--no-vtk`) | %.3g s |' % m['without_vtk'])
    out.append('| run writing VTK at every dump (default) | %.3g s (+%.0f %%) |'
               % (m['with_vtk'], 100 * d['overhead_during_run']))
    out.append('| `isph-bingham vtk` on the finished run (a new process, '
               'PyVista import included) | %.3g s (%.0f %% of the run) |'
               % (m['convert'], 100 * d['convert_over_run']))
    out.append('\nFiles are uncompressed binary XML: zlib compression made '
               'each write several times slower.\n')
    out.append('![vtk overhead](figures/vtk_overhead.png)\n')


README = os.path.join(ROOT, 'README.md')
EXAMPLES = (  # name, scene, reference, (JSON, entry) of its default run
    ('l_flow', 'the paper\'s L-box, a concrete column released into a '
     'channel, to rest', 'the paper\'s findings; 2D arrested '
     'runout', ('main_job', 'serial')),
    ('bingham_poiseuille', 'periodic channel, body force', 'exact ideal-'
     'Bingham and bi-viscosity profiles', ('validation_bingham',
                                          'poiseuille_beta0.5')),
    ('bingham_incline', 'a layer on a slope, periodic along it, free '
     'surface', 'exact Bingham plug flow above yield, rest below',
     ('incline', 'scene_default')),
    ('bingham_heap', 'a yield-stress heap at a given load on its floor, '
     'at rest or slumping to rest', 'exact statics: rest below yield, the '
     'critical profile above it', ('heap', 'scene_default')),
    ('bingham_collapse', 'yield-stress column slumps and arrests (until the '
     'front stops)', 'lubrication-theory runout and shape',
     ('validation_bingham', 'collapse_stiff')),
    ('water_at_rest', 'water at rest in an open tank, 2 s', 'p = rho g (H - '
     'y), u = 0', ('validation_core', 'water_at_rest')),
    ('water_dam_break', 'water column L x 2L in a 4L tank', 'Martin & Moyce '
     '(1952), converged PySPH EDAC front', ('validation_core',
                                           'water_dam_break')),
    ('slump_flow', 'the Abrams cone lifted off a plate, in 3D, to rest',
     'Roussel-Coussot spread', ('slump_flow', 'default')),
    ('l_box', 'the EN 12350-10 L-box in 3D, to rest or the end wall',
     'arrested state with side walls (upper bound)', ('l_box', 'default')),
    ('channel_collapse', 'yield-stress column collapse between side walls, '
     'in 3D', 'arrested state with side walls', ('channel_collapse',
                                                  'default')),
)


def default_entry(d, key, name):
    """The entry ``key`` of a benchmark JSON: from its ``cases``, from its
    ``summary`` (main_job: the median of the repeats as run_time), or
    ('default') the row of its ``rows`` run at the scene's defaults (the
    scene's tau_y and dx)."""
    if 'rows' in d and key == 'default':
        from common import scene
        app = scene(name)
        s = app.scheme
        for r in d['rows']:
            if r.get('tau_y', s.tau_y) == s.tau_y and \
                    abs(r['dx'] - s.dx) < 1e-12 and \
                    r.get('width', getattr(app, 'depth', None)) == \
                    getattr(app, 'depth', None):
                return r
        return {}
    if 'summary' in d:          # main_job: the median of its repeats
        r = d['summary'].get(key) or {}
        return dict(r, run_time=r.get('median_time_loop'))
    return d.get('cases', d).get(key) or {}


def duration(s):
    return '-' if s is None else ('%.0f s' % s if s < 120 else
                                  '%.1f min' % (s / 60.0))


def readme_blocks():
    """The README's generated blocks: the examples table, the L-flow run."""
    rows = ['| example | scene | reference | time loop of the default run |',
            '|---|---|---|---|']
    for name, what, ref, (js, key) in EXAMPLES:
        r = default_entry(read_result(js) or {}, key, name)
        rows.append('| `%s` | %s | %s | %s |' % (name, what, ref,
                                                 duration(r.get('run_time'))))
    rows.append('\n(Serial, on the machine and at the commit that '
                'docs/validation.md names for each run, the L-flow\'s in '
                'docs/performance.md (the main job); the first run of a '
                'new equation set also compiles it.)')
    # the default run and the paper's settings of validation.md's L-flow
    # section (validation_bingham.py l_flow, l_flow_paper)
    vb = read_result('validation_bingham') or {}
    lf, pp = vb.get('l_flow'), vb.get('l_flow_paper')
    text = []
    mj = read_result('main_job')
    if lf:
        end = lf.get('end_wall_reached_time')
        if end is not None:
            where = 'reaches the end of the channel at t = %.1f s' % end
        elif lf.get('stopped'):
            lo, hi = lf['l_flow_final_band']
            where = ('comes to rest at %.0f mm (band %.0f-%.0f mm; the run '
                     'ends at t = %.1f s)' % (1000 * lf['l_flow_final'],
                                               1000 * lo, 1000 * hi,
                                               lf['t_final']))
        else:
            where = 'runs to %.0f mm at t = %.3g s, still moving' % (
                1000 * lf['l_flow_last'], lf['t_final'])
        # the main job's own benchmark gives its time loop, when there is one
        text.append('At tau_y = 150 Pa, eta_p = 50 Pa s and dx = %.3g mm it '
                    '%s, %d steps%s%s (docs/validation.md).'
                    % (1000 * lf['parameters']['dx'], where,
                       lf['steps'],
                       '' if mj else ' in a %s time loop'
                       % duration(lf.get('run_time')),
                       '; the paper\'s settings (`--paper`) take %d steps '
                       'and %s to the end wall at t = %.2f s' % (
                           pp['steps'], duration(pp['run_time']),
                           pp['end_wall_reached_time'])
                       if pp and pp.get('end_wall_reached_time') else ''))
    if mj:
        o, se = mj['summary']['openmp'], mj['summary']['serial']
        text.append('`bash run.sh main` runs it with `--openmp` (%d cores): '
                    '%d steps in a %.0f s time loop, serially %.0f s (medians '
                    'of %d; the target of %.0f s is %s; docs/performance.md, '
                    '"The main job").' % (
                        mj['cores'], o['steps'], o['median_time_loop'],
                        se['median_time_loop'], mj['repeats'], mj['target'],
                        'met' if mj['target_met'] else 'not met'))
    return dict(examples=rows, l_flow=text)


def fill_readme(s):
    """README text ``s`` with its generated blocks filled in."""
    for key, lines in readme_blocks().items():
        a = s.index('<!-- begin %s' % key)
        a = s.index('-->', a) + 3
        b = s.index('<!-- end %s -->' % key)
        s = s[:a] + '\n' + '\n'.join(lines) + '\n' + s[b:]
    return s


def performance():
    out = ['# Performance', '',
           '<!-- generated by `python benchmarks/report.py` from '
           'benchmarks/results/*.json; edit that script, not this file -->',
           '', 'Times from different sections were taken at different '
           'moments on a shared machine: compare the ratios and medians '
           'within a table. Each section names the command that reproduces '
           'it and ends with the commit and machine that made its numbers.',
           '']
    for part in (summary, main_job, speed_accuracy, ppe_scaling,
                 solver_crossover_3d, amg_interpolation, amg_reuse, scaling,
                 mpi_scaling, profiles, lflow, cost_3d, bingham, resolution,
                 vtk):
        del LOADED[:]
        n = len(out)
        part(out)
        if len(out) > n:
            out.extend(provenance_lines(LOADED) + [''])
    return out


def render():
    """{path: text} of every generated document, from the JSON as it is."""
    text = {OUT: '\n'.join(performance()).rstrip() + '\n',
            VALIDATION: '\n'.join(report_validation.build()).rstrip() + '\n'}
    with open(README) as f:
        text[README] = fill_readme(f.read())
    return text


def main():
    for path, text in render().items():
        with open(path, 'w') as f:
            f.write(text)
        print('wrote', os.path.relpath(path, ROOT))

if __name__ == '__main__':
    main()
