"""Faults during a run keep a readable, restartable last good state, and a
restart from an output file continues exactly (serial)."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from conftest import assert_same_state, results, run_example
from isph_bingham.output import read_pvd


@pytest.mark.parametrize('name, args, at', [
    # water (explicit Newtonian viscosity), fixed dt
    ('water_at_rest', ['--tf', 0.2, '--pfreq', 50], 50),
    # Bingham, implicit viscous step, adaptive dt; neighbour lists searched
    # at every set of positions, so that both runs sum in the same order
    # (user guide, Restarting)
    ('bingham_collapse', ['--tf', 0.06, '--pfreq', 20, '--nnps-skin', 0],
     20),
    # periodic: the dump holds the real particles, the run their copies too
    ('bingham_incline', ['--tf', 0.06, '--pfreq', 10, '--nnps-skin', 0], 10),
])
def test_restart_gives_the_uninterrupted_result(name, args, at, tmp_path):
    a, b = tmp_path / 'a', tmp_path / 'b'
    run_example(name, a, *args)
    files = get_files(str(a))
    start = [f for f in files if load(f)['solver_data']['count'] == at][0]
    run_example(name, b, *(args + ['--restart-file', start]))
    fb = get_files(str(b))
    assert load(fb[0])['solver_data']['count'] == at
    assert_same_state(files[-1], fb[-1])
    # and results.json describes the whole run, not the segment after the
    # restart: the histories before it were read back from the first run
    ra, rb = results(a), results(b)
    assert rb['monitor']['steps'] == ra['monitor']['steps']
    assert rb['monitor']['pooled_u_max'] == ra['monitor']['pooled_u_max']
    if 'front' in ra:
        assert rb['front'] == ra['front'] and rb['time'] == ra['time']
    assert rb['restart']['count'] == at and rb['restart']['history']
    # the restarted VTK series starts at the restart time
    times = sorted({t for t, _, _ in read_pvd(str(b / 'vtk' / (name + '.pvd')))})
    assert times[0] == pytest.approx(load(start)['solver_data']['t'])


def test_fault_writes_the_last_good_state(tmp_path):
    # a fixed dt of 20 ms (5x the default) throws particles through the
    # floor at step 2; step 1 is the last good state
    p = run_example('water_dam_break', tmp_path, '--timestep', 0.02, '--no-dt-check',
                    '--no-adaptive-timestep', '--tf', 1, check=False)
    assert p.returncode == 2
    line = p.stderr.strip()
    assert len(line.splitlines()) == 1
    assert 'left the domain at step 2' in line
    assert 'last good state (step 1) written to' in line
    files = get_files(str(tmp_path))
    counts = [load(f)['solver_data']['count'] for f in files]
    assert counts == [0, 1]
    good = load(files[-1])['arrays']['fluid']
    assert np.isfinite(good.x).all() and (good.y > -0.05).all()
    pvd = read_pvd(str(tmp_path / 'vtk' / 'water_dam_break.pvd'))
    assert sorted({t for t, _, _ in pvd}) == pytest.approx([0.0, 0.02])
    # and the run restarts from it (it fails again at the same step)
    q = run_example('water_dam_break', tmp_path / 'again', '--timestep', 0.02,
                    '--no-dt-check', '--no-adaptive-timestep', '--tf', 1,
                    '--restart-file', files[-1], check=False)
    assert 'left the domain at step 2' in q.stderr, q.stderr


def test_ppe_non_convergence_names_step_time_residual_and_solver(tmp_path):
    p = run_example('water_at_rest', tmp_path, '--ppe-maxiter', 2,
                    '--tf', 0.1, check=False)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    msg = lines[0]
    assert msg.startswith('error: step 1 (t = 0 s): mdiccg did not converge: '
                          'relative residual'), msg
    assert 'after 2 iterations' in msg and 'tolerance 1.0e-06' in msg


def test_restart_file_must_match(tmp_path):
    a = tmp_path / 'a'
    run_example('water_at_rest', a, '--tf', 0.004)
    p = run_example('water_at_rest', tmp_path / 'b', '--dx', 0.05,
                    '--restart-file', get_files(str(a))[-1], check=False)
    assert p.returncode == 2
    assert 'does not match this run' in p.stderr
    p = run_example('water_at_rest', tmp_path / 'c', '--restart-file',
                    str(tmp_path / 'none.npz'), check=False)
    assert p.returncode == 2 and 'no such file' in p.stderr
