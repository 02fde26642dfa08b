"""The L-flow at the paper's material with the default settings: the
answer against dx, the regularisation and the dt ceiling, and its cost
against the paper's settings, in one run of the cases.

    python benchmarks/lflow_convergence.py [--tf TF] [--no-paper] [--jobs 2]
    python benchmarks/lflow_convergence.py --surface-test cut --no-paper
    python benchmarks/lflow_convergence.py --no-paper --label NAME --with="OPTIONS"

(the second: every case with that free-surface test, docs/theory.md,
into lflow_convergence_surfacecut.json and .png; the third: every case
with OPTIONS added, into lflow_convergence_NAME.json and .png)

Cases (each `isph-bingham run l_flow ... --no-vtk`, to rest or to --tf,
by default the scene's):
- dx = 12.5, 8.33 (the default), 6.25 and 5 mm with the defaults
  (implicit viscous step, regularisation from the fill height, adaptive
  dt up to the default ceiling);
- the same dx other than the default with the dt ceiling scaled with dx
  (the default's ceiling times dx / 8.33 mm), so that every resolution
  takes the default's step in units of dx: whether the trend in dx is one
  in the step's Courant number;
- at the default dx: the critical strain rate ten times smaller (stiffer)
  and ten times larger (softer) than the default;
- at the default dx: dt ceilings of 0.25, 0.5 and 1 ms (for 10 s only: to
  rest they would cost 40 000-120 000 steps), 5 and 10 ms (the body-force
  limit binds above about 8 ms);
- --paper (explicit step, beta = 0.5, dt = 1e-4 s, dx = 6.25 mm), to its
  own end (the end wall).
For each: the L-flow value at 2, 5 and 10 s, the time to 500 mm, the
L-flow speed (100 to 300 mm), where and when it comes to rest, steps and
the time loop, and its difference from its family's reference (the finest
dx of each dx family; the default regularisation; the smallest dt). Writes
benchmarks/results/lflow_convergence.json and
docs/figures/lflow_convergence.png.
"""
import argparse
import tempfile

from common import (add_variant_options, failure, l_flow_at, run_many,
                    save_figure, scene, variant, write_result)

DX = (0.0125, 0.1 / 12, 0.00625, 0.005)
DX_DEFAULT = 0.1 / 12
TIMES = (2.0, 5.0, 10.0)
CEILINGS = (2.5e-4, 5e-4, 1e-3, 5e-3, 1e-2)
#: the dt ceilings below the default run this long only
SHORT_TF = 10.05


def cases(tf, paper, extra=()):
    app = scene('l_flow')
    # the default beta at the paper's material (rheology.scale_rate, S15)
    beta = app.scheme.beta
    tf = app.solver_defaults['tf'] if tf is None else tf
    ceiling = app.solver_defaults['dt']
    base = ['--tf', str(tf), '--no-vtk', '--pfreq', '100000'] + list(extra)
    out = [('dx %.3g mm' % (1000 * dx), dict(dx=dx, kind='dx'),
            base + ['--dx', repr(dx)]) for dx in DX]
    for dx in DX:
        if dx != DX_DEFAULT:
            c = round(ceiling * dx / DX_DEFAULT, 12)
            out.append(('dx %.3g mm, dt ceiling %.3g ms' % (1000 * dx,
                                                            1000 * c),
                        dict(dx=dx, kind='dx_dt', ceiling=c),
                        base + ['--dx', repr(dx), '--timestep', repr(c)]))
    for label, factor in (('stiffer x10', 0.1), ('softer x10', 10.0)):
        out.append(('gamma_c %s' % label,
                    dict(dx=DX_DEFAULT, kind='regularisation', factor=factor),
                    base + ['--beta', repr(beta * factor)]))
    for c in CEILINGS:
        args = base + ['--timestep', repr(c)]
        if c < ceiling:
            args[1] = str(min(tf, SHORT_TF))
        out.append(('dt ceiling %g s' % c, dict(dx=DX_DEFAULT, kind='dt',
                                                ceiling=c), args))
    if paper:
        out.append(('paper settings', dict(dx=0.00625, kind='paper'),
                    ['--paper', '--no-vtk', '--pfreq', '100000'] +
                    list(extra)))
    return out


def summarise(label, meta, args, r, p):
    """A case's row; a run that failed keeps its error line and no
    values (its partial results are not an answer)."""
    if p.returncode != 0:
        return dict(label=label, command='isph-bingham run l_flow ' +
                    ' '.join(args), **meta, returncode=p.returncode,
                    error=failure(p))
    at = l_flow_at(r, TIMES)
    m = r['monitor']
    return dict(label=label, command='isph-bingham run l_flow ' +
                ' '.join(args), **meta, steps=m['steps'],
                run_time=m['run_time'], t_final=r['t_final'],
                l_flow_at=at, time_to_500=r['time_to_500'],
                l_flow_speed=r['l_flow_speed'],
                end_wall_reached_time=r['end_wall_reached_time'],
                l_flow_final=r['l_flow_final'], l_flow_last=r['l_flow_last'],
                l_flow_final_band=r['l_flow_final_band'],
                stop_time=r['stop_time'],
                arrest=r['front_tracker']['arrest'], stopped=r['stopped'],
                escaped=r['escaped'], beta=r['parameters']['beta'],
                regularisation=r['parameters']['regularisation'],
                dt_max=r['ppe']['dt_max'], dt_min=r['ppe']['dt_min'],
                returncode=0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--tf', type=float, default=None)
    ap.add_argument('--no-paper', action='store_false', dest='paper')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--surface-test', default=None, choices=('cut',),
                    help='--surface-test of every case')
    add_variant_options(ap, 'case')
    a = ap.parse_args()
    name, command = variant(ap, a, 'lflow_convergence' + (
        '' if a.surface_test is None else '_surface' + a.surface_test),
        'without --surface-test' if a.surface_test else '')
    tmp = tempfile.mkdtemp(prefix='isph_lflow_conv_')
    extra = ([] if a.surface_test is None else
             ['--surface-test', a.surface_test]) + a.extra.split()
    todo = cases(a.tf, a.paper, extra)
    # the longest (the paper's, then the finest) first, so that the
    # others share the other core
    order = sorted(range(len(todo)), key=lambda k: (
        todo[k][1]['kind'] != 'paper', todo[k][1]['dx']))
    runs = run_many('l_flow', [todo[k][2] for k in order], tmp, a.jobs,
                    check=False)
    done = {k: summarise(*todo[k], r, p) for k, (r, p) in zip(order, runs)}
    every = [done[k] for k in range(len(todo))]
    rows = [r for r in every if r['returncode'] == 0]
    default = [r for r in rows if r['kind'] == 'dx' and
               r['dx'] == DX_DEFAULT][0]
    res = dict(rows=rows, failed=[r for r in every if r['returncode']],
               cases={r['label']: r for r in rows},
               times=list(TIMES), beta_default_at_paper=default['beta'],
               surface_test=a.surface_test, options=a.extra)
    finest = [r for r in rows if r['kind'] == 'dx'][-1]
    scaled = [r for r in rows if r['kind'] == 'dx_dt']
    dts = [r for r in rows if r['kind'] == 'dt'] + [default]
    smallest = min(dts, key=lambda r: r['dt_max'])
    refs = dict(dx=finest, regularisation=default, dt=smallest,
                dx_dt=min(scaled, key=lambda r: r['dx']) if scaled
                else finest)
    for r in rows:
        ref = refs.get(r['kind'], finest)
        r['reference'] = ref['label']
        r['diff'] = {T: (r['l_flow_at'][T] / ref['l_flow_at'][T] - 1
                         if r['l_flow_at'][T] and ref['l_flow_at'][T]
                         else None) for T in r['l_flow_at']}
        both = r['stopped'] and ref['stopped']
        r['diff_final'] = (r['l_flow_final'] / ref['l_flow_final'] - 1
                           if both else None)
    res['default'] = default['label']
    paper = [r for r in rows if r['kind'] == 'paper']
    if paper:
        p, d = paper[0], default
        res['steps_per_second_ratio'] = (p['steps'] / p['t_final']) / (
            d['steps'] / d['t_final'])
    write_result(name, res, command=command)
    plot(rows, name)


def plot(rows, name):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for r in rows:
        ts = [float(T) for T in r['l_flow_at'] if r['l_flow_at'][T]]
        vs = [1000 * r['l_flow_at'][T] for T in r['l_flow_at']
              if r['l_flow_at'][T]]
        ax[0].plot(ts, vs, 'o-', label=r['label'], ms=4)
        ax[1].loglog(r['run_time'], r['steps'], 'o', label=r['label'])
    ax[0].set_xlabel('t [s]')
    ax[0].set_ylabel('L-flow value [mm]')
    ax[0].set_title('L-flow, tau_y 150 Pa, eta_p 50 Pa s', fontsize=10)
    ax[0].legend(fontsize=7)
    ax[0].grid(alpha=0.3)
    ax[1].set_xlabel('time loop [s]')
    ax[1].set_ylabel('steps')
    ax[1].set_title('cost of each case', fontsize=10)
    ax[1].grid(alpha=0.3, which='both')
    fig.tight_layout()
    save_figure(fig, name + '.png')


if __name__ == '__main__':
    main()
