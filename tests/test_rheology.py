"""The viscosity laws (docs/theory.md, rheology.LAWS) on arrays."""
import numpy as np
import pytest

from isph_bingham import rheology as rh


def test_zero_yield_stress_is_newtonian_for_both_laws():
    Pi = np.logspace(-6, 4, 30)
    for law in ('biviscosity', 'papanastasiou'):
        assert np.all(rh.eta_eff(Pi, 0.0, 1e-3, 0.5, law) == 1e-3)
    assert np.all(rh.yielded(Pi, 0.0, 1e-3) == 1.0)


def test_biviscosity_switches_at_the_critical_rate_with_continuous_stress():
    tau_y, eta_p, beta = 150.0, 50.0, 0.5
    gc = rh.critical_shear_rate(tau_y, eta_p, beta)   # 2 beta tau_y / eta_p
    assert gc == pytest.approx(3.0)
    below, above = gc * (1 - 1e-9), gc * (1 + 1e-9)
    s_below = rh.shear_stress(below, tau_y, eta_p, beta)
    s_above = rh.shear_stress(above, tau_y, eta_p, beta)
    assert s_below == pytest.approx(s_above, rel=1e-7)
    assert rh.yielded(below ** 2, tau_y, eta_p, beta) == 0.0
    assert rh.yielded(above ** 2, tau_y, eta_p, beta) == 1.0
    # plug viscosity, eq. (15)
    assert rh.eta_eff(0.0, tau_y, eta_p, beta) == pytest.approx(
        eta_p * (1 + 1 / (2 * beta)))
    assert rh.eta_0(eta_p, beta) == pytest.approx(100.0)


def test_yielded_branch_is_the_bingham_law():
    tau_y, eta_p = 150.0, 50.0
    g = np.array([5.0, 10.0, 100.0])
    tau = rh.shear_stress(g, tau_y, eta_p, 0.5)
    assert np.allclose(tau, tau_y + eta_p * g, rtol=1e-14)


def test_papanastasiou_tends_to_bingham_at_high_rate_and_is_finite_at_rest():
    tau_y, eta_p, m = 150.0, 50.0, 1000.0
    assert rh.eta_eff(0.0, tau_y, eta_p, law='papanastasiou', m_reg=m) == \
        pytest.approx(eta_p + tau_y * m)
    g = 50.0
    assert rh.shear_stress(g, tau_y, eta_p, law='papanastasiou', m_reg=m) == \
        pytest.approx(tau_y + eta_p * g, rel=1e-12)
    assert rh.max_viscosity(tau_y, eta_p, 0.5, 'papanastasiou', m) == \
        pytest.approx(eta_p + tau_y * m)
