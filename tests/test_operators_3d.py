"""The SPH operators on a fixed cubic lattice in 3D: the patch tests of
test_operators.py with fields that vary along all three axes.

Given a cubic lattice and a field with a known derivative, when an operator
is evaluated by PySPH (compiled, dim = 3), then the interior particles
(farther than 3h from the block's faces) reproduce the exact value within
the measured lattice error of the 3D cubic spline at h = 1.2 dx, rounded
up.
"""
import numpy as np
import pytest
from pysph.base.kernels import CubicSpline
from pysph.sph.equation import Group
from pysph.tools.sph_evaluator import SPHEvaluator

from conftest import apply_rows, row_stride, rows_matrix

from isph_bingham import equations as eq
from isph_bingham.geometry import lattice, make_array
from isph_bingham.scheme import ISPHBinghamScheme

DX, HDX, RHO, N, DIM = 0.1, 1.2, 1000.0, 12, 3


@pytest.fixture(scope='module')
def block():
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=DIM, dx=DX, hdx=HDX,
                               rho0=RHO, viscous_operator='stress')
    coords = lattice([0.0] * DIM, [N * DX] * DIM, DX)
    pa = make_array('fluid', coords, DX, RHO, HDX, DIM)
    scheme.setup_properties([pa])
    h = HDX * DX
    inner = np.all([(c > 3 * h) & (c < N * DX - 3 * h) for c in coords],
                   axis=0)
    kernel = CubicSpline(dim=DIM)
    rows = SPHEvaluator([pa], [
        Group(name='t3_rows', equations=[
            eq.NumberDensity('fluid', ['fluid']),
            eq.ZeroDivergence('fluid', None),
            eq.PPERows('fluid', ['fluid'], rho0=RHO, stride=scheme.stride()),
            eq.StrainRateStress('fluid', ['fluid'], tau_y=0.0, eta_p=2.0,
                                dim=DIM)]),
        Group(name='t3_divtau', equations=[
            eq.StressDivergence('fluid', ['fluid'], dim=DIM)])],
        dim=DIM, kernel=kernel)
    gradp = SPHEvaluator([pa], [
        Group(name='t3_gradp', equations=[
            eq.PressureGradient('fluid', ['fluid'], surface_correction=1,
                                dim=DIM)])],
        dim=DIM, kernel=kernel)
    viscous_rows = SPHEvaluator([pa], [
        Group(name='t3_viscous_rows', equations=[
            eq.StrainRateStress('fluid', ['fluid'], tau_y=0.0, eta_p=2.0,
                                dim=DIM),
            eq.ViscousRows('fluid', ['fluid'], stride=scheme.stride())])],
        dim=DIM, kernel=kernel)
    return dict(pa=pa, inner=inner, rows=rows, gradp=gradp,
                viscous_rows=viscous_rows, scheme=scheme)


def cubic_spline_3d(r, h):
    """The 3D cubic spline written out here (Monaghan 1992), not PySPH's:
    sigma = 1 / (pi h^3), q = r / h."""
    q = np.asarray(r) / h
    w = np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3,
                 np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    return w / (np.pi * h ** 3)


def test_number_density_interior_equals_the_hand_summed_cubic_lattice_n0(
        block):
    pa, inner = block['pa'], block['inner']
    block['rows'].evaluate(0.0, 1e-3)
    k = np.arange(-3, 4) * DX
    g = np.meshgrid(k, k, k)
    n0 = cubic_spline_3d(np.sqrt(sum(c * c for c in g)), HDX * DX).sum()
    assert pa.n0[0] == pytest.approx(n0, rel=1e-12)
    assert np.allclose(pa.n[inner], n0, rtol=1e-12)
    assert pa.n[~inner].min() < 0.9 * pa.n0[0]


def test_velocity_gradient_of_a_linear_field_in_3d(block):
    pa, inner = block['pa'], block['inner']
    A = np.array([[0.3, -1.2, 0.4], [0.7, 0.5, -0.9], [-0.2, 1.1, -0.8]])
    X = np.column_stack([pa.x, pa.y, pa.z])
    U = X @ A.T
    pa.u[:], pa.v[:], pa.w[:] = U[:, 0], U[:, 1], U[:, 2]
    block['rows'].evaluate(0.0, 1e-3)
    g = pa.gradv.reshape(-1, 9)[inner]
    # lattice sum of x (x) grad W is 0.982 I for h = 1.2 dx in 3D
    assert np.allclose(g, 0.9817 * A.ravel()[None, :], rtol=1e-3,
                       atol=1e-9)
    D = 0.5 * (A + A.T)
    assert np.allclose(pa.Pi[inner], 2 * np.sum(D * D), rtol=0.04)


def test_ppe_laplacian_of_a_quadratic_field_in_3d(block):
    pa, inner = block['pa'], block['inner']
    block['rows'].evaluate(0.0, 1e-3)
    p = pa.x ** 2 + 3.0 * pa.y ** 2 + 2.0 * pa.z ** 2   # lap p = 12
    err = np.abs(apply_rows(pa, p)[inner] + 12.0).max() / 12.0
    assert err < 0.02, err


def test_ppe_rows_are_symmetric_in_3d(block):
    pa = block['pa']
    block['rows'].evaluate(0.0, 1e-3)
    assert pa.ppe_nnz.max() <= row_stride(pa)
    M = rows_matrix(pa)
    assert np.allclose(M, M.T, rtol=1e-12, atol=0)


def test_pressure_gradient_of_a_field_along_every_axis(block):
    pa, inner = block['pa'], block['inner']
    G = np.array([50.0, -9810.0, 30.0])              # grad p [Pa/m]
    pa.p[:] = 5e3 + G[0] * pa.x + G[1] * pa.y + G[2] * pa.z
    pa.surf[:] = 0.0                                  # symmetric form
    block['gradp'].evaluate(0.0, 1e-3)
    a = np.column_stack([pa.au, pa.av, pa.aw])[inner]
    assert np.allclose(a, -G / RHO, rtol=0.012, atol=0.012 * 9810 / RHO)
    pa.surf[:] = 1.0                                  # corrected: exact
    block['gradp'].evaluate(0.0, 1e-3)
    a = np.column_stack([pa.au, pa.av, pa.aw])
    assert np.allclose(a, -G / RHO, rtol=1e-9, atol=1e-9)


def test_stress_divergence_of_a_shear_field_vanishes_in_3d(block):
    pa, inner = block['pa'], block['inner']
    pa.u[:] = 1.5 * pa.y - 0.5 * pa.z
    pa.v[:] = 0.0
    pa.w[:] = 0.8 * pa.x
    block['rows'].evaluate(0.0, 1e-3)
    tau = pa.tau.reshape(-1, 9)[inner]
    assert np.allclose(tau[:, 1], 2.0 * 1.5, rtol=0.02)      # eta du/dy
    a = np.column_stack([pa.au, pa.av, pa.aw])[inner]
    assert np.abs(a).max() < 1e-9


def test_stress_divergence_of_a_duct_flow_field(block):
    """u(y, z) = U (1 - eta^2)(1 - zeta^2): div(2 eta D) / rho = eta lap u
    / rho, a second derivative along two axes at once. Two first-derivative
    passes each carry the 3D lattice factor 0.982: measured 0.940 of the
    exact value at h = 1.2 dx (0.981 at h = 1.5 dx)."""
    pa, inner = block['pa'], block['inner']
    U, c, eta = 0.8, N * DX / 2, 2.0
    yy, zz = (pa.y - c) / c, (pa.z - c) / c
    pa.u[:] = U * (1 - yy ** 2) * (1 - zz ** 2)
    pa.v[:] = 0.0
    pa.w[:] = 0.0
    block['rows'].evaluate(0.0, 1e-3)
    exact = -2 * eta * U / (RHO * c ** 2) * ((1 - zz ** 2) + (1 - yy ** 2))
    scale = np.abs(exact[inner]).max()
    assert np.abs(pa.au[inner] - exact[inner]).max() < 0.07 * scale
    assert np.abs(pa.av[inner]).max() < 1e-6 * scale
    assert np.abs(pa.aw[inner]).max() < 1e-6 * scale


def test_implicit_viscous_rows_apply_eta_laplacian_in_3d(block):
    """The rows of the semi-implicit step (Morris form with the harmonic
    mean of eta) on the duct field: sum_j c_ij (u_j - u_i) = eta lap u /
    rho, which is what the step's matrix I - dt C is built from. Measured:
    0.976 of the exact value at h = 1.2 dx (1.000 at h = 1.5 dx)."""
    pa, inner = block['pa'], block['inner']
    U, c, eta = 0.8, N * DX / 2, 2.0
    yy, zz = (pa.y - c) / c, (pa.z - c) / c
    u = U * (1 - yy ** 2) * (1 - zz ** 2)
    pa.u[:], pa.v[:], pa.w[:] = u, 0.0, 0.0
    pa.prow[:] = np.arange(len(pa.prow))
    block['viscous_rows'].evaluate(0.0, 1e-3)
    exact = -2 * eta * U / (RHO * c ** 2) * ((1 - zz ** 2) + (1 - yy ** 2))
    got = -apply_rows(pa, u)
    scale = np.abs(exact[inner]).max()
    assert np.abs(got[inner] - exact[inner]).max() < 0.03 * scale
