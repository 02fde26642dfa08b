"""Every example runs from the command line; bad input is one line, exit 2."""
import os
import subprocess
import sys

import pytest

import imageio.v2 as imageio

from isph_bingham.cli import example_names
from isph_bingham.examples import configured
from conftest import results, run_example

SMOKE = {'water_at_rest': ['--tf', 0.02], 'water_dam_break': ['--tf', 0.02],
         'bingham_poiseuille': ['--tf', 0.05], 'bingham_collapse': ['--tf', 0.02],
         'bingham_incline': ['--tf', 0.02],
         'bingham_heap': ['--tf', 0.02],
         'l_flow': ['--tf', 0.03, '--tracer-every', 2],
         'slump_flow': ['--tf', 0.02, '--dx', 0.025],
         'l_box': ['--tf', 0.02, '--dx', 0.025, '--tracer-every', 2],
         'channel_collapse': ['--tf', 0.02, '--dx', 0.02]}


def test_every_example_has_a_smoke_run():
    assert set(example_names()) == set(SMOKE)


@pytest.mark.parametrize('name', sorted(SMOKE))
def test_example_smoke(name, tmp_path):
    run_example(name, tmp_path, *SMOKE[name])
    r = results(tmp_path)
    # the short run is physical: every step checked, nothing lost, the
    # fluid no faster than the scene's own velocity scale (free fall from
    # the top of the fluid, sqrt(g H), or the exact steady speed), the
    # PPE converged to the tolerance the run recorded
    U = configured(name).velocity_scale()
    mon = r['monitor']
    assert mon['steps'] >= 2 and r['guard']['steps_checked'] == mon['steps']
    assert 0.0 <= mon['u_max'] <= U, (mon['u_max'], U)
    assert r['ppe']['residual_max'] <= r['parameters']['ppe_tol']
    pngs = [f for f in os.listdir(tmp_path) if f.endswith('.png')]
    assert pngs and all(imageio.imread(tmp_path / f).std() > 0 for f in pngs)


def test_module_entry_point_runs(tmp_path):
    p = subprocess.run([sys.executable, '-m',
                        'isph_bingham.examples.water_at_rest', '--tf',
                        '0.01', '-q', '-d', str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert os.path.exists(tmp_path / 'results.json')


def test_list_names_every_example():
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'list'],
                       capture_output=True, text=True)
    assert p.returncode == 0
    for name in SMOKE:
        assert name in p.stdout


@pytest.mark.parametrize('args, message', [
    (['--dx', '-0.01'], '--dx = -0.01 m is outside the allowed range (0, inf)'),
    (['--rho0', '0'], '--rho0 = 0.0 kg/m^3 is outside'),
    (['--eta-p', '-1'], '--eta-p = -1.0 Pa s is outside'),
    (['--beta', '0'], '--beta = 0.0 is outside'),
    (['--tau-y', '-5'], '--tau-y = -5.0 Pa is outside'),
    (['--hdx', '3'], '--hdx = 3.0 is outside the allowed range [1.0, 2.0]'),
    (['--height', '0.01', '--dx', '0.025'], 'holds fewer than 2 particles'),
    (['--eta-p', '50', '--timestep', '0.002'],
     'exceeds the explicit viscous limit'),
    (['--ppe-solver', 'gauss'], "--ppe-solver 'gauss' is not one of"),
    (['--gravity', '0', 'nan'], '--gravity 0.0 nan: every component must be'),
    (['--tf', '-1'], '--tf = -1.0 s is outside the allowed range (0, inf)'),
    (['--timestep', '0.02', '--no-adaptive-timestep'],
     'exceeds the CFL limit h / U = 0.00958 s'),
    (['--timestep', '-1'], '--timestep = -1.0 s is outside the allowed range'),
    (['--cfl', '0'], '--cfl = 0.0 is outside the allowed range (0, 1]'),
    (['--outer-correctors', '0'],
     '--outer-correctors = 0 is outside the allowed range [1, inf)'),
    (['--viscous-operator', 'laplacian', '--tau-y', '10'],
     '--viscous-operator laplacian holds for a constant viscosity only'),
    (['--viscous-step', 'implicit', '--viscous-operator', 'stress',
      '--viscous-transpose'],
     '--viscous-transpose adds the transpose part that --viscous-operator '
     'stress already solves for'),
])
def test_bad_input_is_one_line_and_exit_2(args, message, tmp_path):
    p = run_example('water_at_rest', tmp_path, *args, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('error: '), p.stderr
    assert message in lines[0], lines[0]


def test_unknown_example_is_refused():
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'run',
                        'nope'], capture_output=True, text=True)
    assert p.returncode == 2 and 'no example' in p.stderr


def test_escaping_particles_stop_the_run_with_one_line_and_keep_output(tmp_path):
    # a fixed dt = 50 s at rest: the fluid falls through the floor in the
    # first step (an adaptive dt would keep below the body-force limit)
    p = run_example('water_at_rest', tmp_path, '--timestep', 50, '--tf',
                    1000, '--no-dt-check', '--no-adaptive-timestep',
                    check=False)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert 'fluid particle(s) left the domain at step 1 (t = 50 s)' in lines[0]
    from pysph.solver.utils import get_files, load
    files = get_files(str(tmp_path))
    assert files and load(files[0])['solver_data']['count'] == 0


@pytest.mark.parametrize('name, args, message', [
    ('bingham_poiseuille', ['--fx', '0'], '--fx = 0.0 m/s^2 is outside'),
    ('bingham_poiseuille', ['--length-cells', '1'],
     '--length-cells = 1 is outside the allowed range [6, inf)'),
    ('bingham_incline', ['--angle', '90'], '--angle 90.0 must be in [0, 90) '
     'degrees'),
    ('bingham_incline', ['--depth-h', '0.005'], '--depth-h = 0.005 m holds '
     'fewer than 4 particles'),
    ('bingham_incline', ['--depth-h', 'nan'], '--depth-h = nan m is outside'),
    ('bingham_collapse', ['--column-width', '1'],
     '--column-width 1 m must be smaller than --tank-width 0.6 m'),
    ('bingham_collapse', ['--speed-window', '0'], '--speed-window = 0.0 s'),
    ('bingham_heap', ['--load', 'nan'], '--load = nan is outside'),
    ('bingham_heap', ['--load', '20'], "--tank-width 1 m must exceed the "
     "heap's arrested front"),
    ('bingham_heap', ['--tau-y', '0'], 'bingham_heap needs a yield stress'),
    ('l_flow', ['--fill-height', '0.7'], '--fill-height 0.7 m is above'),
    ('l_flow', ['--tracers', '-1'], '--tracers = -1 is outside'),
    ('water_dam_break', ['--tank-width', '0.5'], 'does not fit in the tank'),
    ('slump_flow', ['--plate-width', '0.2'], 'the cone (bottom radius 0.1 m) '
     'is larger than the plate'),
    ('slump_flow', ['--plate-width', '0'], '--plate-width = 0.0 m is outside'),
    ('l_box', ['--paper'], "--paper is the paper's 2D L-flow setting"),
    ('channel_collapse', ['--width', '0.02'],
     '--width = 0.02 m holds fewer than 3'),
    ('l_box', ['--width', '0'], '--width = 0.0 m is outside'),
    ('l_box', ['--width', '0.03'], '--width = 0.03 m holds fewer than 3'),
    ('slump_flow', ['--cone-top-diameter', '0.3'],
     '--cone-top-diameter 0.3 m is larger than --cone-bottom-diameter'),
])
def test_bad_example_input_is_one_line_and_exit_2(name, args, message,
                                                  tmp_path):
    p = run_example(name, tmp_path, *args, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], p.stderr


def test_old_names_run_the_renamed_scene_with_a_warning(tmp_path):
    # PySPH ships its own dam_break and hydrostatic_tank; ours were renamed
    p = run_example('hydrostatic_tank', tmp_path, '--tf', 0.004, '--no-vtk')
    assert "the example 'hydrostatic_tank' is now 'water_at_rest'" in p.stderr
    assert (tmp_path / 'water_at_rest.info').exists()


def test_a_given_beta_wins_over_the_scene_regularisation(tmp_path):
    run_example('l_flow', tmp_path, '--tf', 0.03, '--beta', 0.01, '--no-vtk')
    reg = results(tmp_path)['parameters']['regularisation']
    assert reg['beta'] == 0.01 and reg['rule'] == 'given'
