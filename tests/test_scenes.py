"""Verification of the Newtonian scenes against their references.

Hydrostatic tank (exact): H/dx = 40, 2 s of physical time; the L-flow's
concrete at rest in a tank under the semi-implicit viscous step stays at
rest.
Dam break (regression on reduced observables): the front Z/L(T), T <= 2.8,
against the converged EDAC front shipped in isph_bingham/data.
Tolerances are those of the issue; the measured values are in
docs/validation.md.
"""
from conftest import results, run_example


def test_hydrostatic_tank_matches_rho_g_depth_for_two_seconds(tmp_path):
    run_example('water_at_rest', tmp_path, '--tf', 2.0)
    r = results(tmp_path)
    assert r['H_over_dx'] >= 40 and r['t_final'] >= 2.0 - 1e-9
    assert r['p_rms_error'] < 0.01, r['p_rms_error']
    assert r['u_max_over_sqrt_gH'] < 0.01, r['u_max_over_sqrt_gH']
    assert r['escaped'] == 0
    assert r['ppe']['residual_max'] <= 1e-6


def test_bingham_material_at_rest_stays_at_rest(tmp_path):
    # the L-flow's concrete (tau_y 150 Pa, eta_p 50 Pa s, its beta and PPE
    # weight) in a 0.1 x 0.2 m tank, 2 s at dt = 2 ms. Measured u_max at
    # 2 s: 6.9e-6 m/s; with --no-viscous-pressure (the viscous solve loaded
    # by gravity alone) 7.8e-3 m/s, a circulation up the walls
    run_example('water_at_rest', tmp_path, '--height', 0.2, '--width', 0.1,
                '--dx', 0.1 / 12, '--rho0', 2300, '--tau-y', 150, '--eta-p',
                50, '--beta', 1 / 30000, '--ppe-relax', 0.015,
                '--viscous-step', 'implicit', '--timestep', 2e-3, '--tf', 2,
                '--no-vtk')
    r = results(tmp_path)
    assert r['parameters']['viscous_pressure']
    assert r['escaped'] == 0 and r['t_final'] >= 2.0 - 1e-9
    assert r['u_max_final'] < 1e-4, r['u_max_final']


def test_dam_break_front_follows_the_converged_reference(tmp_path):
    run_example('water_dam_break', tmp_path, '--tf', 0.7, '--disable-output')
    r = results(tmp_path)
    assert r['L_over_dx'] >= 33
    assert r['T_max'] >= 2.8
    assert r['front_rms_vs_reference'] < 0.05, r['front_rms_vs_reference']
    # every stable scheme runs ahead of the experiment by 0.2-0.3 in Z/L
    assert 0.1 < r['front_rms_vs_martin_moyce'] < 0.4
    # the time step follows the fluid speed, not a sound speed
    assert r['dt_min'] < r['dt_max'] and r['steps'] < 1000


def test_a_fine_dam_break_released_from_rest_keeps_its_step(tmp_path):
    """At dx = 4 mm in a 0.25 x 0.5 m column the scene's 4 ms ceiling is
    2.6 h / U; the default ceiling is capped at h / U (app.py). With the
    cap removed (``--timestep 4e-3``, checked by hand) the first steps
    throw the bottom layer off the floor and the adaptive step falls to
    1e-6 s within 20 steps."""
    run_example('water_dam_break', tmp_path, '--dx', 0.004,
                '--column-width', 0.25, '--column-height', 0.5,
                '--tank-width', 1.0, '--tank-height', 1.0,
                '--max-steps', 20, '--disable-output')
    r = results(tmp_path)
    h, U = 1.2 * 0.004, (2 * 9.81 * 0.5) ** 0.5
    assert r['dt_max'] <= h / U * (1 + 1e-9)
    # no speed beyond cfl h / dt_max appeared, so the step never dropped
    assert r['dt_min'] > 0.5 * r['dt_max'], (r['dt_min'], r['dt_max'])
