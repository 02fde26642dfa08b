"""Convergence of the SPH operators on smooth fields (PyClaw's style:
errors at three resolutions, the fitted order asserted within a band).

The exact values are the analytic derivatives (isph_bingham.verify); the
lattice deficit of the symmetric gradient is summed here by hand.
"""
import numpy as np
import pytest

from isph_bingham.verify import convergence, fitted_order

HDX = 1.2


@pytest.fixture(scope='module')
def conv():
    return convergence((16, 32, 64), HDX)


def lattice_deficit(hdx):
    """1 - sum_j V_j (x_j - x_i) dW_ij/dx_i over a unit lattice: the
    factor by which a lattice's symmetric SPH gradient misses a linear
    field, with the 2D cubic spline written out (Monaghan 1992)."""
    h = hdx
    k = np.arange(-4, 5, dtype=float)
    X, Y = np.meshgrid(k, k)
    r = np.hypot(X, Y)
    q = r / h
    dwdq = np.where(q < 1, -3 * q + 2.25 * q ** 2,
                    np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    sigma = 10.0 / (7.0 * np.pi * h * h)
    # grad_i W_ij points along x_i - x_j = -X
    with np.errstate(invalid='ignore', divide='ignore'):
        dWdxi = np.where(r > 0, sigma * dwdq / h * (-X) / r, 0.0)
    return 1.0 - float(np.sum(X * dWdxi))


def test_corrected_gradient_converges_at_second_order(conv):
    order = conv['order']['corrected_gradient']
    assert 1.8 < order < 2.2, (order, conv['errors']['corrected_gradient'])


@pytest.mark.parametrize('op', ['velocity_gradient', 'pressure_gradient'])
def test_symmetric_gradient_is_its_lattice_deficit_plus_a_second_order_error(
        conv, op):
    deficit = lattice_deficit(HDX)
    assert 0.005 < deficit < 0.015          # h = 1.2 dx: about 0.9 %
    err = np.array(conv['errors'][op])
    assert np.all(err > deficit)
    order = fitted_order(conv['dx'], err - deficit)
    assert 1.6 < order < 2.4, (order, err, deficit)


@pytest.mark.parametrize('op', ['ppe_laplacian', 'stress_divergence',
                                'laplacian_viscous'])
def test_second_derivatives_fall_to_a_lattice_plateau(conv, op):
    err = conv['errors'][op]
    assert err[0] > err[1] > err[2], err
    assert err[2] < 0.03, err
    # not converging to zero: the fitted order is below one
    assert conv['order'][op] < 1.0, conv['order'][op]


def test_full_viscous_operator_matches_the_manufactured_solution(conv):
    """The implicit step's operator (rows + transpose part) on a flow with
    a spatially varying viscosity: it falls to the lattice plateau of the
    second derivatives; without the transpose part (ViscousTranspose off)
    it stays an order of magnitude off, so this fails if the term is
    dropped or wrong."""
    full = conv['errors']['full_viscous']
    bare = conv['errors']['implicit_no_transpose']
    assert full[0] > full[1] > full[2], full
    assert full[2] < 0.02, full
    assert min(bare) > 0.1, bare
    assert conv['order']['full_viscous'] > 0.9, conv['order']['full_viscous']


def test_explicit_stress_operator_converges_on_the_manufactured_solution(conv):
    err = conv['errors']['explicit_stress']
    assert err[0] > err[1] > err[2], err
    assert err[2] < 0.04, err


def test_coupled_stress_operator_converges_on_the_manufactured_solution(conv):
    """The matrix that --viscous-operator stress solves with (S8c) applied
    to the manufactured flow: it converges at first order (eta_t, the
    smallest pair mean of the viscosity, is eta - O(h |grad eta|)), and
    far below the rows alone, which miss the transpose part."""
    err = conv['errors']['coupled_stress']
    bare = conv['errors']['implicit_no_transpose']
    assert err[0] > err[1] > err[2], err
    assert err[2] < 0.04, err
    assert err[2] < 0.25 * bare[2], (err, bare)
    assert 0.8 < conv['order']['coupled_stress'] < 1.3, conv['order']


@pytest.mark.parametrize('jump', [10.0, 1e5])
def test_coupled_stress_operator_stays_positive_where_eta_jumps(jump):
    """A yield surface's jump in eta across a block with free edges: the
    coupled operator's energy matrix has no negative eigenvalue, and a
    rigid rotation costs next to nothing. With the transpose part weighted
    by the particle's own eta_eff instead of eta_t the same matrix is
    indefinite (checked here too), which is why eta_t exists."""
    from isph_bingham.verify import coupled_energy_matrix

    def eta(x, y):
        return np.where(x + 0.3 * y > 0.55, jump, 1.0)
    A, rot = coupled_energy_matrix(12, eta)
    w = np.linalg.eigvalsh(A)
    assert w.min() > -1e-12 * w.max(), w.min() / w.max()
    assert rot @ A @ rot < 2e-3 * w.max() * (rot @ rot)
    B, _ = coupled_energy_matrix(12, eta, lower_pair_mean=False)
    assert np.linalg.eigvalsh(B).min() < -1e-4 * w.max()
