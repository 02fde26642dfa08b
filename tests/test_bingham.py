"""Verification of the Bingham scenes against exact solutions.

Poiseuille: exact bi-viscosity profile, >= 20 particles across H, steady
state; limits from the issues (1 % L2 relative to the centre-line speed,
yield surface within one dx). Collapse: lubrication-theory runout within
10 %, front speed below 1 mm/s. The implicit viscous step runs a stiff plug
(beta = 0.01, eta_0 = 51 eta_p) at the paper's dt = 1e-4 s, which the
explicit step refuses.
"""
import numpy as np
import pytest

from conftest import results, run_example


def test_poiseuille_matches_the_exact_biviscosity_profile(tmp_path):
    run_example('bingham_poiseuille', tmp_path)
    r = results(tmp_path)
    assert r['H_over_dx'] >= 20 and r['parameters']['beta'] == 0.5
    # 0.54 % with the extrapolated wall velocity, 1.04 % with the mirror
    # (--wall-velocity mirror), whose Shepard average lies too deep
    assert r['parameters']['wall_velocity'] == 'extrapolate'
    assert r['profile_error_biviscosity'] < 0.01, r['profile_error_biviscosity']
    assert r['yield_surface_error_over_dx'] < 1.0, r
    # the pseudo-plug is not the ideal plug: the error against ideal
    # Bingham must be large at beta = 0.5 (tau_c = 2 tau_y)
    assert r['profile_error_bingham'] > 0.1


def test_incline_flows_as_a_plug_above_yield_and_stops_below_it(tmp_path):
    # above yield (15 degrees: a plug about half the depth) the steady
    # profile is exact; 12 across h, at 1 s: plug speed -3.8 %, RMS 6.8 %
    # of it (docs/validation.md, "Bingham layer on an incline", charts the
    # same in dx and dt)
    run_example('bingham_incline', tmp_path / 'flow', '--tf', 1.0,
                '--pfreq', 100)
    r = results(tmp_path / 'flow')
    assert abs(r['u_max'] / r['u_surface_exact'] - 1) < 0.06, r['u_max']
    assert r['profile_rms'] / r['u_surface_exact'] < 0.1, r['profile_rms']
    # below yield (the plug twice the depth) a layer set moving at 50 mm/s
    # must stop: the exact state is rest
    run_example('bingham_incline', tmp_path / 'stop', '--angle', 3.81,
                '--u0', 0.05, '--tf', 0.5, '--pfreq', 50)
    r = results(tmp_path / 'stop')
    assert r['plug_depth'] > r['h']
    assert r['u_max'] < 1e-3, r['u_max']


def test_the_floor_holds_no_more_than_the_yield_stress(tmp_path):
    # a layer on an incline whose plug is 0.7 of its depth: the floor
    # stress is 1.43 tau_y, and the yielded layer under the plug is 3.6 dx
    # thick at the scene's 12 particles across h. With the pair of a fluid
    # and a solid particle at the fluid's own viscosity, measured at 1 s:
    # plug speed +1.3 %. With the harmonic mean against the wall's own
    # (--wall-viscosity ghost, the default), whose mirrored velocities read
    # almost no strain rate and so the plug viscosity, the floor holds the
    # layer back: -24 %.
    h = 0.05
    angle = np.degrees(np.arcsin(150.0 / (2300.0 * 9.81 * 0.7 * h)))
    run_example('bingham_incline', tmp_path, '--angle', angle, '--tf', 1.0,
                '--pfreq', 100, '--wall-viscosity', 'fluid')
    r = results(tmp_path)
    assert abs(r['plug_depth'] / r['h'] - 0.7) < 1e-3, r['plug_depth']
    assert r['parameters']['wall_viscosity'] == 'fluid'
    assert abs(r['u_max'] / r['u_surface_exact'] - 1) < 0.1, r['u_max']


def test_a_finely_resolved_layer_starts_without_blowing_up(tmp_path):
    # the incline's layer from rest at 48 particles across its depth: at
    # the 2 ms ceiling the symmetric pressure gradient's hold on the
    # particles (stiffness p / (rho0 dx^2)) is integrated past its limit,
    # and with --pressure-cfl 0 the run fails before t = 0.02 s, particles
    # thrown through the floor. The pressure limit keeps the step below
    # C h / sqrt(p_max / rho0); the layer then starts to slide, slower than
    # its steady surface speed and along the slope
    run_example('bingham_incline', tmp_path, '--dx', 0.05 / 48, '--tf',
                0.05, '--pfreq', 1000)
    r = results(tmp_path)
    assert r['t_final'] >= 0.05 - 1e-9
    assert r['u_max'] < r['u_surface_exact'], r['u_max']
    assert abs(r['v_max']) < 0.05 * r['u_surface_exact'], r['v_max']


def test_a_layer_at_rest_stays_at_rest_to_an_end_time_off_the_steps(tmp_path):
    # the incline below yield (delta / h = 2), set moving at 50 mm/s: it
    # stops within the first steps and then creeps at about the
    # regularisation's bound (0.1 mm/s). An end time 0.1 ms past a whole
    # number of 2 ms steps: with PySPH's last step cut to 0.1 ms the layer
    # ends at 10.7 mm/s; the last steps sharing the time left keep it at
    # rest (measured 0.03 mm/s)
    angle = np.degrees(np.arcsin(150.0 / (2300.0 * 9.81 * 2.0 * 0.05)))
    run_example('bingham_incline', tmp_path, '--angle', angle, '--u0', 0.05,
                '--tf', 1.0001, '--pfreq', 1000)
    r = results(tmp_path)
    assert abs(r['t_final'] - 1.0001) < 1e-9
    assert r['u_max'] < 1e-3, r['u_max']


def test_a_heap_below_yield_stays_where_it_is(tmp_path):
    # the L-flow's material in a heap loaded to 0.8 tau_y all along its
    # floor: the exact state is rest. Measured at 4 s (default dx): the
    # largest displacement 0.60 mm, the front where it was; the heap's body
    # stands at the load it was built with (0.83 as measured on the
    # lattice, 0.826 at 4 s). With the paper's plug (--beta 0.5, a fluid
    # of 2 eta_p) the same heap slumps: largest displacement 80 mm, the
    # front 9 % further out, the body at 0.26
    run_example('bingham_heap', tmp_path, '--tf', 4.0, '--no-until-stop',
                '--no-vtk')
    r = results(tmp_path)
    assert r['load'] == 0.8 and r['t_final'] >= 4.0 - 1e-9
    assert r['displacement_max'] < 1e-3, r['displacement_max']
    assert abs(r['runout_error']) < 0.002, r['runout_error']
    assert abs(r['load_final'] - r['load_initial']) < 0.01, r


def test_collapse_with_a_stiff_plug_arrests_at_the_lubrication_runout(tmp_path):
    run_example('bingham_collapse', tmp_path)
    r = results(tmp_path)
    assert r['parameters']['beta'] <= 0.01
    assert r['stopped'], r['front_speed_final']
    assert abs(r['runout_error']) < 0.10, r['runout_error']


def test_implicit_step_runs_a_stiff_plug_at_the_paper_time_step(tmp_path):
    run_example('bingham_collapse', tmp_path, '--beta', 0.01, '--eta-p', 50,
                '--timestep', 1e-4, '--tf', 0.05, '--pfreq', 250)
    r = results(tmp_path)
    assert np.isfinite(r['runout']) and r['runout'] < 0.2
    assert r['ppe']['dt_max'] == pytest.approx(1e-4)


def test_explicit_step_refuses_the_stiff_plug_at_that_time_step(tmp_path):
    p = run_example('bingham_collapse', tmp_path, '--beta', 0.01, '--eta-p',
                    50, '--viscous-step', 'explicit', '--timestep', 1e-4,
                    check=False)
    assert p.returncode == 2
    assert 'exceeds the explicit viscous limit' in p.stderr
    assert 'eta_max = 2.55e+03 Pa s' in p.stderr


def test_l_flow_start_is_clean_and_led_by_the_lower_layer(tmp_path):
    run_example('l_flow', tmp_path, '--tf', 0.3, '--no-vtk', '--pfreq', 1000)
    r = results(tmp_path)
    assert r['n_fluid'] == 720            # dx = 100/12 mm: 12 x 60
    assert r['escaped'] == 0
    assert r['arrival_order'][0] == 'lower'
    assert 0.05 < r['l_flow_final'] < r['lubrication_l_flow']


def test_l_flow_comes_to_rest_short_of_the_end_wall(tmp_path):
    # the defaults (implicit step, regularisation from the scene's depth,
    # adaptive dt, until the front rests) at dx = 12.5 mm and tau_y = 300
    # Pa, a concrete that stops in the channel. Measured: at rest at 438
    # mm (band 437.6-442.9 mm) at t = 16.4 s, 8201 steps; the 2D arrested
    # estimate is 496 mm. With --no-viscous-pressure it creeps on to --tf
    run_example('l_flow', tmp_path, '--dx', 0.0125, '--tau-y', 300,
                '--no-vtk', '--pfreq', 100000)
    r = results(tmp_path)
    assert r['escaped'] == 0 and r['guard']['steps_checked'] == r['steps']
    assert r['arrival_order'][0] == 'lower'
    reg = r['parameters']['regularisation']
    assert reg['rule'].startswith('scene scales')
    # a plug of the fill's depth creeps at most at 1/10 of the stop speed
    assert reg['critical_shear_rate'] * 0.5 == pytest.approx(1e-4)
    assert r['stopped'] and r['end_wall_reached_time'] is None
    assert r['t_final'] < 29.0 and r['arrest_law'] != 'creeping'
    lo, hi = r['l_flow_final_band']
    assert lo == r['l_flow_last'] and lo <= r['l_flow_final'] <= hi
    # the stop rule's tolerance is relative to the front's position (the
    # L-flow value plus the hopper's width)
    assert hi - lo <= 0.01 * r['front_tracker']['arrest']['final']
    assert 0.8 * r['lubrication_l_flow'] < r['l_flow_final'] < \
        r['lubrication_l_flow']


@pytest.mark.slow
def test_l_flow_paper_settings_run_to_the_stop(tmp_path):
    # the paper's settings: until the front stops (here: at the end wall)
    run_example('l_flow', tmp_path, '--paper', '--no-vtk')
    r = results(tmp_path)
    assert r['escaped'] == 0
    assert r['arrival_order'][:2] == ['lower', 'middle']
    # measured: the front reaches the end of the 700 mm channel at 7.1-7.5
    # s (docs/validation.md), beyond the 651 mm arrested estimate
    assert r['end_wall_reached_time'] is not None
    assert r['l_flow_final'] > r['lubrication_l_flow']
    assert r['t_final'] < 9.0


def test_outer_correctors_repeat_the_step_from_the_same_state(tmp_path):
    # K = 2 passes: the second starts again from the step's x, u (a pass
    # that did not would move the particles twice: the front would run
    # ahead of K = 1 by about the distance covered, not by a few mm)
    a, b = tmp_path / 'a', tmp_path / 'b'
    for d, k in ((a, 1), (b, 2)):
        run_example('l_flow', d, '--tf', 0.3, '--no-vtk', '--pfreq', 1000,
                    '--outer-correctors', k)
    ra, rb = results(a), results(b)
    assert rb['parameters']['outer_correctors'] == 2
    # the same steps but for the last few: the time left to tf is shared
    # among the steps it needs (integrator.END_STEPS), and the passes'
    # pressures may set a step's pressure limit apart
    assert rb['escaped'] == 0 and abs(rb['steps'] - ra['steps']) <= 1
    assert rb['l_flow_last'] != ra['l_flow_last']
    assert abs(rb['l_flow_last'] - ra['l_flow_last']) < 0.1 * ra['l_flow_last']


def test_picard_viscosity_removes_the_lag_of_a_large_step(tmp_path):
    # start-up of the stiff-plug channel (beta 0.01) over 0.3 s: with
    # eta_eff lagged from the step's start, dt = 10 ms leaves the centre
    # line 10 % behind the small-dt run (measured 0.0438 against 0.0488
    # m/s), the plug's viscosity held one step too long; iterated, 1.2 %
    # (0.0482). With the iteration disabled (one pass) the first
    # assertion fails.
    speeds, passes = {}, {}
    for name, dt, k in (('lagged', 0.01, 1), ('picard', 0.01, 30),
                        ('small_dt', 0.001, 30)):
        out = tmp_path / name
        run_example('bingham_poiseuille', out, '--beta', 0.01, '--tf', 0.3,
                    '--timestep', dt, '--viscosity-iterations', k,
                    '--viscosity-tol', 1e-5, '--no-vtk')
        r = results(out)
        speeds[name] = r['u_centre']
        passes[name] = r['viscous']['passes_mean']
    ref = speeds['small_dt']
    assert abs(speeds['picard'] - ref) < 0.03 * ref, speeds
    assert abs(speeds['lagged'] - ref) > 0.05 * ref, speeds
    assert passes['lagged'] == 1 and passes['picard'] > 2, passes


def test_coupled_step_removes_the_lag_of_a_large_step(tmp_path):
    # the same start-up, with eta_eff taken again in each outer pass from
    # the pass before (--outer-viscosity) and the passes Anderson-mixed
    # until the step is converged: at dt = 10 ms within 3 % of the small-dt
    # run. Without --outer-viscosity the passes keep the lagged eta_eff and
    # the first assertion fails (the lagged run is 10 % behind).
    speeds = {}
    for name, dt in (('coupled', 0.01), ('small_dt', 0.001)):
        out = tmp_path / name
        run_example('bingham_poiseuille', out, '--beta', 0.01, '--tf', 0.3,
                    '--timestep', dt, '--outer-correctors', 30,
                    '--outer-tol', 1e-5, '--outer-anderson', 5,
                    '--outer-viscosity', '--no-vtk')
        r = results(out)
        speeds[name] = r['u_centre']
        solves = r['viscous']['solves'] / r['steps']
    ref = speeds['small_dt']
    assert abs(speeds['coupled'] - ref) < 0.03 * ref, speeds
    # the small-dt run converges in fewer than the 30 passes allowed
    assert solves < 30, solves



def test_adaptive_step_keeps_below_the_body_force_limit(tmp_path):
    # a ceiling far above every limit: at rest the CFL limit is infinite,
    # and the first steps are set by 0.25 sqrt(h / g) alone (tf far enough
    # that they are not among the last steps, which share the time left)
    run_example('bingham_collapse', tmp_path, '--timestep', 0.05,
                '--no-dt-check', '--tf', 0.5, '--no-vtk', '--pfreq', 1000)
    r = results(tmp_path)
    h = 1.2 * 0.01                                 # hdx dx of the scene
    assert r['monitor']['dt_max'] == pytest.approx(0.25 * (h / 9.81) ** 0.5)
