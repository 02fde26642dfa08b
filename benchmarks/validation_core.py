"""Validation of the Newtonian core: water at rest and the dam break.

Runs the tank at rest (H/dx = 40, 2 s), our dam break and PySPH's WCSPH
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

from common import FIGURES, HERE, ROOT, run_scene, scene_command, write_result

from isph_bingham.observables import experiment, rms_difference

TANK_KEYS = ('H_over_dx', 'n_fluid', 't_final', 'steps', 'p_rms_error',
             'p_rms_error_all', 'u_max', 'u_max_over_sqrt_gH',
             'escaped')
DAM_KEYS = ('n_fluid', 'steps', 'dt_min', 'dt_max', 'dt_mean', 'wall_time',
            'front_rms_vs_martin_moyce', 'front_rms_vs_reference',
            'reference', 'L_over_dx')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, default=0.03)
    a = ap.parse_args()
    os.makedirs(FIGURES, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix='isph_validation_')
    out = {}

    d = os.path.join(tmp, 'tank')
    r, _ = run_scene('water_at_rest', [], d)
    out['water_at_rest'] = dict(command=scene_command('water_at_rest'),
                                parameters=r['parameters'],
                                u_max_time=r['monitor']['u_max_time'],
                                run_time=r['monitor']['run_time'],
                                **{k: r.get(k) for k in TANK_KEYS})
    shutil.copy(os.path.join(d, 'water_at_rest.png'), FIGURES)

    d = os.path.join(tmp, 'db')
    args = ['--dx', a.dx, '--tf', 0.7, '--disable-output']
    r, _ = run_scene('water_dam_break', args, d)
    shutil.copy(os.path.join(d, 'dam_break_front.png'), FIGURES)
    out['water_dam_break'] = dict(command=scene_command('water_dam_break',
                                                        args),
                                  parameters=r['parameters'],
                                  run_time=r['monitor']['run_time'],
                                  **{k: r.get(k) for k in DAM_KEYS})

    d = os.path.join(tmp, 'wcsph')
    cmd = [os.path.join(HERE, 'pysph_dam_break.py'), '--scheme', 'wcsph',
           '--dx', str(a.dx), '--tf', '0.64', '--disable-output']
    subprocess.run([sys.executable] + cmd + ['-d', d, '-q'], check=True)
    with open(os.path.join(d, 'front.json')) as f:
        w = json.load(f)
    Tm, Zm = experiment()['martin_moyce']
    with open(os.path.join(ROOT, 'isph_bingham', 'data',
                           'dam_break_reference.json')) as f:
        ref = json.load(f)
    out['pysph_wcsph'] = dict(
        command='python benchmarks/' + ' '.join(
            [os.path.basename(cmd[0])] + cmd[1:]), dx=a.dx, steps=w['steps'],
        dt_mean=w['dt_mean'], wall_time=w['wall_time'],
        front_rms_vs_martin_moyce=rms_difference(w['T'], w['Z_over_L'], Tm, Zm),
        front_rms_vs_reference=rms_difference(w['T'], w['Z_over_L'],
                                              ref['T'], ref['Z_over_L']))
    out['water_dam_break']['wall_time_ratio_wcsph_over_ours'] = (
        w['wall_time'] / out['water_dam_break']['wall_time'])
    write_result('validation_core', out)
    shutil.rmtree(tmp)


if __name__ == '__main__':
    main()
