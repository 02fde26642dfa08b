"""The application's parts on their own, in 2D and 3D: the run guard, the
front tracker, the run record's restartable histories, the geometry."""
import json

import numpy as np
import pytest

from isph_bingham.errors import InputError, SimulationFault
from isph_bingham.front import FrontTracker
from isph_bingham.geometry import cone, l_box, tank
from isph_bingham.guard import RunGuard
from isph_bingham.integrator import Anderson
from isph_bingham.record import RunRecord, read_history


def props(pa):
    for name in ('pid', 'uid'):
        pa.add_property(name, type='int', data=np.arange(len(pa.x)))
    pa.set_output_arrays(['x', 'y', 'z', 'u', 'v', 'w', 'p'])
    return pa


@pytest.mark.parametrize('dim', [2, 3])
def test_tank_walls_enclose_the_fluid_on_every_side_but_the_top(dim):
    fluid, boundary, wall = tank(0.2, 0.2, 0.4, 0.3, 0.05, 1000.0, 1.2, dim,
                                 depth=0.2 if dim == 3 else None)
    assert len(fluid.x) == 4 * 4 * (4 if dim == 3 else 1)
    solids = np.concatenate([boundary.x, wall.x]), \
        np.concatenate([boundary.y, wall.y]), \
        np.concatenate([boundary.z, wall.z])
    axes = (0, 1, 2)[:dim]
    for k in axes:
        c = solids[k]
        f = (fluid.x, fluid.y, fluid.z)[k]
        assert c.min() < f.min()                 # a wall below / behind
        if k != 1:
            assert c.max() > f.max()             # and beyond (not the top)
    assert fluid.m[0] == pytest.approx(1000.0 * 0.05 ** dim)


def test_a_3d_scene_needs_a_width():
    with pytest.raises(InputError, match='width along z'):
        l_box(0.1, 0.6, 0.5, 0.15, 0.7, 0.025, 2300.0, 1.2, dim=3)


def test_a_cone_larger_than_its_plate_is_refused():
    with pytest.raises(InputError, match='larger than the plate'):
        cone(0.1, 0.05, 0.3, 0.1, 0.02, 2300.0, 1.2)


def test_cone_volume_is_the_frustum_volume():
    dx = 0.01
    fluid, _, _ = cone(0.1, 0.05, 0.3, 0.4, dx, 2300.0, 1.2, dim=3)
    exact = np.pi * 0.3 / 3 * (0.1 ** 2 + 0.1 * 0.05 + 0.05 ** 2)
    assert len(fluid.x) * dx ** 3 == pytest.approx(exact, rel=0.03)


@pytest.mark.parametrize('dim', [2, 3])
def test_guard_stops_an_escape_along_every_axis_and_keeps_the_open_top(dim):
    fluid, boundary, wall = tank(0.2, 0.2, 0.4, 0.3, 0.05, 1000.0, 1.2, dim,
                                 depth=0.2 if dim == 3 else None)
    arrays = [props(fluid), boundary, wall]
    guard = RunGuard(['fluid'], ['boundary', 'wall'], dim, 0.12,
                     gravity=(0.0, -9.81, 0.0))
    guard.bind(arrays)
    guard.check(arrays, 0.1, 1)
    fluid.y[0] = 50.0                        # up through the open top: fine
    guard.check(arrays, 0.1, 1)
    for axis in 'xyz'[:dim]:
        if axis == 'y':
            continue
        getattr(fluid, axis)[1] = -5.0
        with pytest.raises(SimulationFault, match='left the domain at step 7'):
            guard.check(arrays, 0.1, 7)
        getattr(fluid, axis)[1] = 0.05
    fluid.w[2] = np.nan
    with pytest.raises(SimulationFault, match='NaN in fluid'):
        guard.check(arrays, 0.1, 8)


def test_guard_restores_the_last_good_state():
    class Solver:
        t, dt, count = 0.0, 0.0, 0
    fluid, boundary, wall = tank(0.2, 0.2, 0.4, 0.3, 0.05, 1000.0, 1.2)
    arrays = [props(fluid), boundary, wall]
    guard = RunGuard(['fluid'], ['boundary', 'wall'], 2, 0.12)
    guard.bind(arrays)
    x0 = fluid.x.copy()
    guard.keep(arrays, 0.5, 0.01, 50)
    fluid.x[:] = np.nan
    s = Solver()
    assert guard.restore(arrays, s) == 50
    assert np.array_equal(fluid.x, x0) and (s.t, s.dt, s.count) == \
        (0.5, 0.01, 50)


def test_front_tracker_stops_at_rest_and_at_an_end_wall():
    # a front at 0.5 m/s, then at rest: stops once the fit of its late
    # history places the rest position within 1 %, before a whole window
    # of stillness has passed
    f = FrontTracker(window=0.2, check_every=1)
    for k in range(100):
        t = 0.01 * k
        f.record(t, min(0.5 * t, 0.25))
        if f.should_stop(k):
            break
    assert 0.5 < t <= 0.7, t            # at rest from t = 0.5
    # at an end wall: stops a window after reaching it, even while its
    # leading particle still creeps (5 mm/s, faster than the speed rule)
    g = FrontTracker(window=0.2, end=0.3, check_every=1)
    for k in range(200):
        t = 0.01 * k
        g.record(t, 0.6 * t if t < 0.5 else 0.3 + 0.005 * (t - 0.5))
        if g.should_stop(k):
            break
    assert g.t_at_end == pytest.approx(0.5) and t == pytest.approx(0.7)
    assert not FrontTracker(until_stop=False).should_stop(0)


def test_record_histories_survive_a_restart(tmp_path):
    a = RunRecord(str(tmp_path / 'a'), 'case', ['fluid'])
    (tmp_path / 'a').mkdir()
    rows = []
    a.keep_history('front', rows)
    a.start()
    for count in range(1, 7):
        rows.append((0.1 * count, float(count)))
        a.monitor.append((0.1 * count, 0.1, 1.0, 0.0))
        if count % 2 == 0:
            a.flush(count)
    # restarted from the dump of step 4 into another directory
    (tmp_path / 'b').mkdir()
    b = RunRecord(str(tmp_path / 'b'), 'case', ['fluid'])
    rows_b = []
    b.keep_history('front', rows_b)
    b.start(str(tmp_path / 'a' / 'case_00004.npz'), count=4, t=0.4)
    assert rows_b == rows[:4] and len(b.monitor) == 4
    assert b.restart['history'] is True
    # the new directory's history holds exactly those rows
    again = read_history(b.history_path, np.inf)
    assert [tuple(r) for r in again['front']] == rows[:4]
    # a line cut short by a kill is ignored
    with open(a.history_path, 'a') as fh:
        fh.write(json.dumps(dict(count=8, rows={'front': [[0.8, 8.0]]}))[:20])
    assert len(read_history(a.history_path, np.inf)['front']) == 6


@pytest.mark.parametrize('truth, decay', [
    (0.50, lambda t: 0.02 / t),              # the algebraic 1/t approach
    (0.50, lambda t: 0.01 / t ** 2),
    (0.40, lambda t: 0.1 * np.exp(-2 * t)),  # faster than any power law
])
def test_arrest_estimate_brackets_where_the_front_comes_to_rest(truth, decay):
    from isph_bingham.front import arrest_estimate
    # a front that runs out at 1 m/s and then decays to rest at `truth`;
    # the history ends early, where a 1 mm/s rule would have stopped it
    t = np.arange(1, 3001) * 1e-3
    z = np.where(t < 0.3, truth * t / 0.3, truth - decay(t) + decay(0.3))
    z = np.minimum(z, truth - decay(t))
    a = arrest_estimate(t, z, window=0.2)
    assert a is not None
    lo, hi = a['band']
    assert lo == z[-1] and lo <= truth <= hi, (a, truth)
    # and the band is narrower than the distance still to go
    assert hi - lo < 2 * (truth - z[-1]) + 1e-6


def test_a_creeping_front_has_no_rest_position():
    from isph_bingham.front import arrest_estimate
    t = np.arange(1, 8001) * 1e-3
    z = 0.5 - 0.02 / np.maximum(t, 0.3) + 2e-3 * t     # 2 mm/s for ever
    a = arrest_estimate(t, z, window=0.2)
    assert a['law'] == 'creeping' and a['final'] is None
    assert a['creep_speed'] == pytest.approx(2e-3 + 0.02 / 7.0 ** 2, rel=0.2)


def test_a_slow_algebraic_approach_is_not_taken_for_creep():
    # late in a slow approach (n = 0.3) the speed hardly changes over a
    # fixed window (by 2 % over 0.2 s at t = 10 s): the quarters of the
    # history tell it from a creep
    from isph_bingham.front import arrest_estimate
    t = np.arange(1, 10001) * 1e-3
    z = 0.65 - 0.2 * np.maximum(t, 0.5) ** -0.3
    a = arrest_estimate(t, z, window=0.2)
    assert a['law'] != 'creeping', a
    lo, hi = a['band']
    assert lo <= 0.65 <= hi + 1e-6, a


def test_a_front_that_stops_after_a_slow_phase_gets_a_closed_band():
    # a slow algebraic approach cut short at 18 s (the material arrests),
    # then a settling of 0.2 mm: both fit windows start in the slow phase,
    # and the fits alone leave a band of 0.2 % (measured with the
    # kinematic bound v t / N_MIN switched off); the bound closes it
    from isph_bingham.front import arrest_estimate
    t = np.arange(1, 26001) * 1e-3
    z18 = 0.7 - 0.12 * 18 ** -0.5
    z = np.where(t < 18, 0.7 - 0.12 * np.maximum(t, 1.0) ** -0.5,
                 z18 + 2e-4 * (1 - np.exp(-(t - 18) / 0.5)))
    a = arrest_estimate(t, z, window=0.2)
    lo, hi = a['band']
    assert lo == z[-1] and lo <= a['final'] <= hi
    assert hi - lo < 1e-4 * z[-1], a


@pytest.mark.parametrize('depth', [0, 6])
def test_anderson_mixing_solves_a_slow_linear_fixed_point(depth):
    # x = S(x) = A x + b with A's eigenvalues up to 0.99: plain Picard
    # (depth 0) is still far off after 200 passes; Anderson mixing of depth
    # 6 on this 6-unknown map converges in a few more passes than that
    A = np.diag([0.99, 0.9, 0.5, -0.3, 0.95, 0.1])
    b = np.arange(1.0, 7.0)
    exact = np.linalg.solve(np.eye(6) - A, b).reshape(3, 2)
    mixer, x = Anderson(depth), np.zeros((3, 2))
    for passes in range(1, 201):
        g = (A @ x.ravel() + b).reshape(3, 2)
        if np.abs(g - x).max() < 1e-10:
            break
        x = mixer.next(x, g)
    error = np.abs(x - exact).max()
    if depth:
        assert error < 1e-6 and passes <= 10, (error, passes)
    else:
        assert error > 1.0, error
