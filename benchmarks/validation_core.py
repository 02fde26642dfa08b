"""Validation of the Newtonian core (issue: incompressible SPH core).

Runs the hydrostatic tank (H/dx = 40, 2 s), our dam break and PySPH's WCSPH
dam break at the same dx (both to T > 2.8), compares the fronts with Martin &
Moyce (1952) and with the converged reference in isph_bingham/data, and
writes benchmarks/results/validation_core.json and the figures
docs/figures/water_at_rest.png and docs/figures/dam_break_front.png that
docs/validation.md shows.

    python benchmarks/validation_core.py [--dx 0.03]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile


HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
from isph_bingham.observables import experiment, rms_difference  # noqa: E402

FIG = os.path.join(ROOT, 'docs', 'figures')
RES = os.path.join(HERE, 'results')


def run(args, out):
    cmd = [sys.executable] + args + ['-d', out, '-q']
    print('$', ' '.join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return cmd


def load(path):
    with open(path) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, default=0.03)
    a = ap.parse_args()
    os.makedirs(FIG, exist_ok=True)
    os.makedirs(RES, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix='isph_validation_')
    out = {}

    d = os.path.join(tmp, 'tank')
    cmd = run(['-m', 'isph_bingham.cli', 'run', 'water_at_rest'], d)
    r = load(os.path.join(d, 'results.json'))
    out['water_at_rest'] = dict(
        command=' '.join(cmd[1:-3]), **{k: r[k] for k in (
            'H_over_dx', 'n_fluid', 't_final', 'steps', 'p_rms_error',
            'p_rms_error_all', 'u_max', 'u_max_over_sqrt_gH', 'escaped')})
    shutil.copy(os.path.join(d, 'water_at_rest.png'), FIG)

    d = os.path.join(tmp, 'db')
    cmd = run(['-m', 'isph_bingham.cli', 'run', 'water_dam_break', '--dx',
               str(a.dx), '--tf', '0.7', '--disable-output'], d)
    r = load(os.path.join(d, 'results.json'))
    shutil.copy(os.path.join(d, 'dam_break_front.png'), FIG)
    out['water_dam_break'] = dict(command=' '.join(cmd[1:-3]), **{k: r[k] for k in (
        'dx', 'n_fluid', 'steps', 'dt_min', 'dt_max', 'dt_mean', 'wall_time',
        'front_rms_vs_martin_moyce', 'front_rms_vs_reference', 'reference')})

    d = os.path.join(tmp, 'wcsph')
    cmd = run([os.path.join(HERE, 'pysph_dam_break.py'), '--scheme', 'wcsph',
               '--dx', str(a.dx), '--tf', '0.64', '--disable-output'], d)
    w = load(os.path.join(d, 'front.json'))
    Tm, Zm = experiment()['martin_moyce']
    ref = load(os.path.join(ROOT, 'isph_bingham', 'data',
                            'dam_break_reference.json'))
    out['pysph_wcsph'] = dict(
        command=' '.join(cmd[1:-3]), dx=a.dx, steps=w['steps'],
        dt_mean=w['dt_mean'], wall_time=w['wall_time'],
        front_rms_vs_martin_moyce=rms_difference(w['T'], w['Z_over_L'], Tm, Zm),
        front_rms_vs_reference=rms_difference(w['T'], w['Z_over_L'],
                                              ref['T'], ref['Z_over_L']))
    out['water_dam_break']['wall_time_ratio_wcsph_over_ours'] = (
        w['wall_time'] / out['water_dam_break']['wall_time'])
    with open(os.path.join(RES, 'validation_core.json'), 'w') as f:
        json.dump(out, f, indent=2)
    print(json.dumps(out, indent=2))
    shutil.rmtree(tmp)


if __name__ == '__main__':
    main()
