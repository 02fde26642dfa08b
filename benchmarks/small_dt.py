"""The default L-flow and collapse down to the small time steps: does the
answer converge as dt shrinks, and does the step stay stable?

    python benchmarks/small_dt.py [--jobs 2]

- `isph-bingham run l_flow --timestep DT --tf 3 --no-until-stop --no-vtk`
  at DT = 2.1, 2, 1.9, 1, 0.5, 0.25 and 0.1 ms (the ceiling of the adaptive step;
  the CFL limit is above it here): the L-flow value at 1, 2 and 3 s and
  the velocity noise at 3 s, the RMS of each particle's velocity minus
  the mean over its neighbours within 2h, over the mean of that smoothed
  speed;
- `isph-bingham run bingham_collapse --timestep DT --no-vtk` at DT = 1,
  0.25 and 0.125 ms: the runout, or the one-line error of a run that
  fails.

Writes benchmarks/results/small_dt.json and docs/figures/small_dt.png.

    python benchmarks/small_dt.py --operator stress [--lflow-dt ...]
        [--collapse-dt ...]

runs the same with `--viscous-operator stress` (the coupled full stress,
S8c) added to every run, at the dt given, into small_dt_stress.json and
small_dt_stress.png.

    python benchmarks/small_dt.py --picard K [--lflow-dt ...]
        [--collapse-dt ...]

runs the same with `--viscosity-iterations K` (eta_eff iterated within
the step, docs/theory.md) into small_dt_picard.json and
small_dt_picard.png, and

    python benchmarks/small_dt.py --tau-y 0 [--lflow-dt ...]

the L-flow runs alone with that yield stress (0: a Newtonian fluid of
viscosity eta_p, the control) into small_dt_tau0.json, and

    python benchmarks/small_dt.py --ppe-tol TOL [--lflow-dt ...]

the same with the PPE solved to TOL (default 1e-6) into
small_dt_ppetol.json: whether the solver's tolerance is what moves the
front as dt shrinks, and

    python benchmarks/small_dt.py --beta B [--lflow-dt ...]

the same with the bi-viscosity ratio B (plug viscosity eta_p / B) into
small_dt_betaB.json: whether the dependence belongs to a stiff plug, and

    python benchmarks/small_dt.py --shift A [--lflow-dt ...]

the same with particle shifting of coefficient A (`--shift A`) into
small_dt_shiftA.json: whether the particles' disorder carries it, and

    python benchmarks/small_dt.py --surface-test cut [--lflow-dt ...]

the same with the free-surface test that keeps dilated interior particles
interior (docs/theory.md, "Free-surface test") into
small_dt_surfacecut.json, and

    python benchmarks/small_dt.py --tau-y 0 --eta-p 500 [--lflow-dt ...]

a Newtonian fluid at the effective viscosity of the default runs at 3 s
(tau_y over their median strain rate, plus eta_p) into
small_dt_tau0_eta500.json: whether the stiffness of the viscous step,
rather than the yield stress, carries the dependence, and

    python benchmarks/small_dt.py --label below --lflow-dt 1.5e-4 1e-4
        7.5e-5 5e-5 --collapse-dt

the default settings at steps below the one where the projection stops
feeding the strain-rate floor (benchmarks/step_increments.py) into
small_dt_below.json, and

    python benchmarks/small_dt.py --coupled [--coupled-viscosity]
        [--lflow-dt ...] [--collapse-dt ...]

the same with each step's viscous solve and projection iterated to
convergence (`--outer-correctors 30 --outer-tol 1e-4 --outer-anderson 5`:
up to 30 passes, Anderson-mixed, until a pass finds the pressure
acceleration it was loaded with to 1e-4 of its largest), and with
`--coupled-viscosity` eta_eff taken in each pass from the last pass's end
of step (`--outer-viscosity`), so that the step is solved implicitly in
the pressure, the viscosity and the walls' ghost velocities, into
small_dt_coupled.json or small_dt_coupledeta.json: whether the split of
the step carries the dependence.
"""
import argparse
import glob
import os
import sys
import tempfile

import numpy as np
from common import (failure, l_flow_at, run_many, save_figure, scene,
                    scene_command, write_result)

#: the converged step of --coupled: passes, tolerance, Anderson depth
COUPLED = ['--outer-correctors', '30', '--outer-tol', '1e-4',
           '--outer-anderson', '5']
#: 2.1 and 1.9 ms beside 2 ms: how far neighbouring steps scatter, against
#: the trend over the decades below
LFLOW_DT = (2.1e-3, 2e-3, 1.9e-3, 1e-3, 5e-4, 2.5e-4, 1e-4)
COLLAPSE_DT = (1e-3, 2.5e-4, 1.25e-4)
TIMES = (1.0, 2.0, 3.0)
#: scene options passed to every run as given: (flag, attribute, suffix of
#: the result's name, what it is)
PASSED = (('--ppe-tol', 'ppe_tol', '_ppetol', 'the PPE\'s tolerance'),
          ('--beta', 'beta', '_beta%g', 'the plug is eta_p / beta'),
          ('--shift', 'shift', '_shift%g', 'particle shifting'),
          ('--eta-p', 'eta_p', '_eta%g', 'the plastic viscosity'),
          ('--surface-ramp', 'surface_ramp', '_ramp%g',
           'the blended free surface'))


def noise(out):
    """(RMS of u - <u>_2h, mean |<u>_2h|, the yield state) of the last
    dump's fluid; the yield state is the yielded fraction and the 10th, 50th
    and 90th percentiles of the strain rate sqrt(Pi) [1/s], against which
    the regularisation's critical rate gamma_c is read."""
    from pysph.solver.utils import load
    from scipy.spatial import cKDTree
    f = sorted(glob.glob(os.path.join(out, '*_[0-9]*.npz')))[-1]
    a = load(f)['arrays']['fluid']
    X = np.column_stack([a.x, a.y])
    U = np.column_stack([a.u, a.v])
    nb = cKDTree(X).query_ball_point(X, 2 * float(a.h[0]))
    smooth = np.array([U[j].mean(axis=0) for j in nb])
    dev = np.linalg.norm(U - smooth, axis=1)
    rate = np.sqrt(np.maximum(a.Pi, 0.0))
    state = dict(yielded_fraction=float(np.mean(a.yielded > 0.5)),
                 strain_rate_percentiles=[
                     float(v) for v in np.percentile(rate, [10, 50, 90])])
    return float(np.sqrt(np.mean(dev ** 2))), \
        float(np.linalg.norm(smooth, axis=1).mean()), state


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--operator', default='laplacian',
                    choices=('laplacian', 'stress'),
                    help='the implicit step\'s --viscous-operator')
    ap.add_argument('--lflow-dt', type=float, nargs='+', default=LFLOW_DT)
    ap.add_argument('--collapse-dt', type=float, nargs='*',
                    default=COLLAPSE_DT)
    ap.add_argument('--label', default=None,
                    help='the default settings at the dt given, into '
                    'small_dt_LABEL.json (a range of dt apart from the '
                    'default chart)')
    ap.add_argument('--picard', type=int, default=1,
                    help='--viscosity-iterations of every run')
    ap.add_argument('--tau-y', type=float, default=None,
                    help='--tau-y of every L-flow run (0: the Newtonian '
                    'control; no collapse runs then)')
    for flag, _, _, what in PASSED:
        ap.add_argument(flag, type=float, default=None,
                        help='%s of every run (%s)' % (flag, what))
    ap.add_argument('--surface-test', default=None, choices=('cut',),
                    help='--surface-test of every run')
    ap.add_argument('--coupled', action='store_true',
                    help='each step iterated to convergence (%s)'
                    % ' '.join(COUPLED))
    ap.add_argument('--coupled-viscosity', action='store_true',
                    help='with --coupled, eta_eff from each pass\'s end of '
                    'step too (--outer-viscosity)')
    a = ap.parse_args()
    if a.coupled_viscosity and not a.coupled:
        ap.error('--coupled-viscosity needs --coupled')
    extra = [] if a.operator == 'laplacian' else ['--viscous-operator',
                                                   a.operator]
    name = 'small_dt' + ('' if a.operator == 'laplacian' else
                         '_' + a.operator)
    if a.picard > 1:
        extra += ['--viscosity-iterations', str(a.picard)]
        name += '_picard'
    if a.tau_y is not None:
        extra += ['--tau-y', repr(a.tau_y)]
        name += '_tau%g' % a.tau_y
        a.collapse_dt = []
    for flag, key, suffix, _ in PASSED:
        value = getattr(a, key)
        if value is not None:
            extra += [flag, repr(value)]
            name += suffix % value if '%' in suffix else suffix
    if a.surface_test is not None:
        extra += ['--surface-test', a.surface_test]
        name += '_surface' + a.surface_test
    if a.coupled:
        extra += COUPLED + (['--outer-viscosity'] if a.coupled_viscosity
                            else [])
        name += '_coupledeta' if a.coupled_viscosity else '_coupled'
    if a.label:
        name += '_' + a.label
    tmp = tempfile.mkdtemp(prefix='isph_small_dt_')
    largs = [['--timestep', repr(dt), '--tf', '3', '--no-until-stop',
              '--no-vtk', '--pfreq', '1000000'] + extra for dt in a.lflow_dt]
    cargs = [['--timestep', repr(dt), '--no-vtk', '--pfreq', '1000000'] +
             extra for dt in a.collapse_dt]
    lflow = []
    for k, (dt, args, (r, p)) in enumerate(zip(
            a.lflow_dt, largs, run_many('l_flow', largs, tmp + '/l',
                                        a.jobs, check=False))):
        if p.returncode:
            # a run that fails is a result too: its one-line error
            lflow.append(dict(dt=dt, command=scene_command('l_flow', args),
                              returncode=p.returncode, error=failure(p)))
            continue
        rms, mean, state = noise(os.path.join(tmp + '/l', 'c%d' % k))
        at = l_flow_at(r, TIMES)
        lflow.append(dict(dt=dt, command=scene_command('l_flow', args),
                          returncode=0, l_flow_at=at,
                          noise_rms=rms, smoothed_speed=mean,
                          noise_ratio=rms / mean if mean > 0 else None,
                          # None for a Newtonian fluid: no regularisation
                          gamma_c=(r['regularisation'] or {}).get(
                              'critical_shear_rate'),
                          **state,
                          steps=r['monitor']['steps'],
                          run_time=r['monitor']['run_time'],
                          viscous_passes=r['viscous'].get('passes_mean'),
                          viscous_solves_per_step=r['viscous']['solves'] /
                          r['monitor']['steps']))
    collapse = []
    for dt, args, (r, p) in zip(a.collapse_dt, cargs, run_many(
            'bingham_collapse', cargs, tmp + '/c', a.jobs, check=False)):
        row = dict(dt=dt, command=scene_command('bingham_collapse', args),
                   returncode=p.returncode)
        if p.returncode == 0:
            row.update(runout=r['runout'], runout_error=r['runout_error'],
                       stopped=r['stopped'], t_final=r['t_final'])
        else:
            row.update(error=failure(p))
        collapse.append(row)
    command = ' '.join(['python benchmarks/small_dt.py'] + sys.argv[1:])
    write_result(name, dict(l_flow=lflow, collapse=collapse,
                            times=list(TIMES), operator=a.operator,
                            viscosity_iterations=a.picard, tau_y=a.tau_y,
                            ppe_tol=a.ppe_tol, beta=a.beta,
                            shift=a.shift, eta_p=a.eta_p,
                            surface_ramp=a.surface_ramp,
                            surface_test=a.surface_test,
                            coupled=a.coupled,
                            coupled_viscosity=a.coupled_viscosity),
                 command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    lflow = [r for r in lflow if r.get('returncode', 0) == 0]
    dts = np.array([r['dt'] for r in lflow])
    for t, m in zip(TIMES, 'os^'):
        ax[0].semilogx(dts, [1000 * r['l_flow_at'][str(t)] for r in lflow],
                       'k-' + m, label='t = %g s' % t)
    ax[0].set_xlabel('dt ceiling [s]')
    ax[0].set_ylabel('L-flow value [mm]')
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    ax[1].semilogx(dts, [r['noise_ratio'] for r in lflow], 'ko-')
    ax[1].set_xlabel('dt ceiling [s]')
    ax[1].set_ylabel('velocity noise / smoothed speed at 3 s')
    ax[1].grid(alpha=0.3)
    lf = scene('l_flow').scheme
    fig.suptitle('L-flow (tau_y %g Pa, eta_p %g Pa s%s) against the time '
                 'step, implicit operator %s, %d viscosity pass(es), PPE tol %g'
                 % (lf.tau_y if a.tau_y is None else a.tau_y,
                    lf.eta_p if a.eta_p is None else a.eta_p,
                    ('' if a.beta is None else ', beta %g' % a.beta) +
                    ('' if a.shift is None else ', shift %g' % a.shift) +
                    ('' if a.surface_ramp is None else
                     ', surface ramp %g' % a.surface_ramp) +
                    ('' if a.surface_test is None else
                     ', surface test ' + a.surface_test) +
                    ('' if not a.coupled else ', step converged' +
                     (' in eta_eff too' if a.coupled_viscosity else '')),
                    a.operator, a.picard,
                    lf.ppe_tol if a.ppe_tol is None else a.ppe_tol),
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, name + '.png')


if __name__ == '__main__':
    main()
