"""The surrogate of a rheology fit: forward runs of a scene at its default
settings over a grid of (tau_y, eta_p) at its density, written as package
data (isph_bingham/data/fit_<scene>.json) with the commit, command and
machine that made it.

    python benchmarks/fit_surrogate.py [--scene l_flow] [--jobs 2] [--tf 60]

The runs go through the forward-run cache (isph_bingham.forward), so an
interrupted build resumes where it stopped. The L-flow grid: tau_y from
where the front just reaches the end wall (100 Pa at 2300 kg/m^3) to where
it barely leaves the hopper's foot (500 Pa); the slump flow's from a 600
mm spread (20 Pa) to a stiff 350 mm one (320 Pa); eta_p over 10-160 Pa s
(fresh concrete's plastic viscosity, self-compacting to stiff) for both.
The time to 500 mm exists where the final value passes 500 mm.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from common import provenance  # noqa: E402

from isph_bingham import fit, forward  # noqa: E402

GRIDS = {
    'l_flow': dict(tau_y=[100.0, 125.0, 150.0, 175.0, 200.0, 250.0, 300.0,
                          400.0, 500.0],
                   eta_p=[10.0, 20.0, 40.0, 80.0, 160.0]),
    # the spread passes 500 mm below about 80 Pa; 20 Pa spreads to 600 mm
    'slump_flow': dict(tau_y=[20.0, 40.0, 80.0, 160.0, 320.0],
                       eta_p=[10.0, 20.0, 40.0, 80.0, 160.0]),
}


def build(scene, jobs, cache, tf=None):
    from isph_bingham.examples import configured
    sc = fit.SCENES[scene]
    rho0 = float(configured(scene).scheme.rho0)
    grid = GRIDS[scene]
    options = {} if tf is None else dict(tf=float(tf))
    points = [dict(options, tau_y=a, eta_p=b, rho0=rho0)
              for a in grid['tau_y'] for b in grid['eta_p']]
    results = forward.run_many(scene, points, cache, jobs=jobs)
    runs = []
    for p, r in zip(points, results):
        final, band, t = fit.model_point(r, sc)
        runs.append(dict(tau_y=p['tau_y'], eta_p=p['eta_p'], final=final,
                         band=band, time=t, stopped=r.get('stopped'),
                         t_final=r.get('t_final'), command=r['command'],
                         run_time=r.get('run_time')))
    # the fingerprint of the model that made the runs: a fit warns when
    # the model it runs in is another (fit.Surrogate.made_by_this_model)
    return dict(scene=scene, rho0=rho0, facts=sc.facts(results[0]),
                model=forward.model_fingerprint(),
                run_options=options, tau_y=grid['tau_y'],
                eta_p=grid['eta_p'], observables=dict(
                    final=sc.final, band=sc.band, time=sc.time),
                runs=runs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--scene', default='l_flow', choices=sorted(GRIDS))
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--tf', type=float, default=None,
                    help='end time of every forward run [s] (default: the '
                         'scene\'s); recorded, and --exact runs with it')
    ap.add_argument('--cache', default=None,
                    help='forward-run cache (default: the user\'s)')
    a = ap.parse_args()
    cache = forward.Cache(a.cache or forward.default_path())
    data = build(a.scene, a.jobs, cache, a.tf)
    data['provenance'] = provenance()
    path = fit.data_path(a.scene)
    with open(path + '.tmp', 'w') as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write('\n')
    os.replace(path + '.tmp', path)
    print('wrote', path)


if __name__ == '__main__':
    main()
