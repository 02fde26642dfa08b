"""The two free-surface tests side by side: the paper's density test and
the cut test that keeps dilated interior particles interior
(docs/theory.md, "Free-surface test").

    python benchmarks/surface_test.py [--jobs 2]

Each case runs with `--surface-test density` (the default) and
`--surface-test cut`:

- `isph-bingham run l_flow --tf 40 --no-vtk`: the default L-flow to rest,
  its history and its yield state at the end;
- `isph-bingham run bingham_collapse --no-vtk`: the runout against the
  lubrication arrested state;
- `isph-bingham run water_dam_break --tf 0.7 --disable-output`: the front
  against the converged reference (the validated water scene);
- `isph-bingham run water_at_rest`: the hydrostatic pressure and the
  spurious speed;
- the mechanism: the density-test L-flow's dump at 10 s continued for
  0.2 s (100 steps, every one written) under each test. A pressure drop is
  a fluid particle whose p falls below half its value of the step before
  from above rho0 |g| dx (the hydrostatic pressure of one particle
  layer); the largest fluid speed over those steps and the mean number
  of surface particles go with it.

Writes benchmarks/results/surface_test.json and
docs/figures/surface_test.png (the L-flow histories).
"""
import argparse
import glob
import os
import sys
import tempfile

import numpy as np
from common import l_flow_at, run_many, run_scene, save_figure, scene, \
    scene_command, write_result

TESTS = ('density', 'cut')
TIMES = (1.0, 2.0, 3.0, 5.0, 10.0)
#: the L-flow dump the mechanism runs start from [s], and how long they run
MECHANISM_FROM, MECHANISM_FOR = 10.0, 0.2


def yield_state(out):
    """Yielded fraction and the median strain rate sqrt(Pi) [1/s] of the
    last dump's fluid."""
    from pysph.solver.utils import load
    f = sorted(glob.glob(os.path.join(out, '*_[0-9]*.npz')))[-1]
    a = load(f)['arrays']['fluid']
    return dict(yielded_fraction=float(np.mean(a.yielded > 0.5)),
                strain_rate_median=float(np.median(np.sqrt(np.maximum(
                    a.Pi, 0.0)))))


def mechanism(out, p_min):
    """Pressure drops, the largest speed and the mean surface count over
    the dumps of a continued run in ``out``."""
    from pysph.solver.utils import load
    files = sorted(glob.glob(os.path.join(out, 'l_flow_[0-9]*.npz')))
    fluid = [load(f)['arrays']['fluid'] for f in files]
    p = np.array([a.p for a in fluid])
    speed = np.array([np.sqrt(a.u ** 2 + a.v ** 2) for a in fluid])
    drops = (p[1:] < 0.5 * p[:-1]) & (p[:-1] > p_min)
    return dict(steps=len(files) - 1, pressure_drops=int(drops.sum()),
                steps_with_drops=int(drops.any(axis=1).sum()),
                speed_max=float(speed[1:].max()),
                speed_p99=float(np.percentile(speed[1:], 99)),
                surface_mean=float(np.mean([a.surf.sum() for a in
                                            fluid[1:]])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_surface_test_')
    cases = {
        'l_flow': ['--tf', '40', '--no-vtk'],
        'bingham_collapse': ['--no-vtk', '--pfreq', '1000000'],
        'water_dam_break': ['--tf', '0.7', '--disable-output'],
        'water_at_rest': ['--no-vtk', '--pfreq', '1000000'],
    }
    out = {}
    for name, args in cases.items():
        arg_lists = [args + ['--surface-test', t] for t in TESTS]
        runs = run_many(name, arg_lists, os.path.join(tmp, name), a.jobs)
        rows = {}
        for k, (t, argv, (r, _)) in enumerate(zip(TESTS, arg_lists, runs)):
            row = dict(command=scene_command(name, argv),
                       steps=r['monitor']['steps'],
                       run_time=r['monitor']['run_time'])
            if name == 'l_flow':
                row.update(
                    l_flow_at=l_flow_at(r, TIMES),
                    l_flow_final=r['l_flow_final'],
                    l_flow_final_band=r['l_flow_final_band'],
                    l_flow_last=r['l_flow_last'], stopped=r['stopped'],
                    t_final=r['t_final'], time_to_500=r['time_to_500'],
                    lubrication_l_flow=r['lubrication_l_flow'],
                    escaped=r['escaped'],
                    thresholds=r['parameters'].get('surface_cut'),
                    history=[r['time'], r['l_flow']],
                    **yield_state(os.path.join(tmp, name, 'c%d' % k)))
            elif name == 'bingham_collapse':
                row.update(runout=r['runout_final'],
                           runout_exact=r['runout_exact'],
                           runout_error=r['runout_final'] /
                           r['runout_exact'] - 1.0,
                           stopped=r['stopped'], t_final=r['t_final'])
            elif name == 'water_dam_break':
                row.update(front_rms=r['front_rms_vs_reference'])
            else:
                row.update(p_rms_error=r['p_rms_error'],
                           u_max_over_sqrt_gH=r['u_max_over_sqrt_gH'])
            rows[t] = row
        out[name] = rows
    # the mechanism, from the density-test L-flow at MECHANISM_FROM
    from pysph.solver.utils import load
    dumps = sorted(glob.glob(os.path.join(tmp, 'l_flow', 'c0',
                                          'l_flow_[0-9]*.npz')))
    times = [float(load(f)['solver_data']['t']) for f in dumps]
    k = int(np.argmin(np.abs(np.array(times) - MECHANISM_FROM)))
    start, t0 = dumps[k], times[k]
    lf = scene('l_flow').scheme
    p_min = lf.rho0 * abs(lf.gy) * lf.dx
    mech = {}
    for t in TESTS:
        argv = ['--restart-file', start, '--tf',
                repr(t0 + MECHANISM_FOR), '--no-until-stop',
                '--no-vtk', '--pfreq', '1', '--surface-test', t]
        d = os.path.join(tmp, 'mechanism_' + t)
        run_scene('l_flow', argv, d)
        mech[t] = dict(command=scene_command('l_flow', argv),
                       **mechanism(d, p_min))
    out['mechanism'] = dict(start=t0, duration=MECHANISM_FOR,
                            p_min=p_min, runs=mech)
    command = ' '.join(['python benchmarks/surface_test.py'] + sys.argv[1:])
    write_result('surface_test', dict(out, times=list(TIMES)),
                 command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for t, style in zip(TESTS, ('k-', 'r-')):
        tt, z = out['l_flow'][t]['history']
        ax.plot(tt, 1000 * np.asarray(z), style, label='--surface-test ' + t)
    ax.axhline(1000 * out['l_flow']['density']['lubrication_l_flow'],
               color='0.5', ls=':', label='2D arrested estimate')
    ax.set_xlabel('t [s]')
    ax.set_ylabel('L-flow value [mm]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title('Default L-flow to rest with each free-surface test',
                 fontsize=10)
    fig.tight_layout()
    save_figure(fig, 'surface_test.png')


if __name__ == '__main__':
    main()
