"""Patch tests of the SPH operators on a fixed square lattice.

Given a lattice and a field with a known derivative, when an operator is
evaluated by PySPH (compiled), then the interior particles (farther than 3h
from the block's edges) reproduce the exact value within a tolerance that
is the measured lattice error of the cubic spline at h = 1.2 dx, rounded up.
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

DX, HDX, RHO, N = 0.1, 1.2, 1000.0, 24


@pytest.fixture(scope='module')
def block():
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO, viscous_operator='stress')
    x, y = lattice([0.0, 0.0], [N * DX, N * DX], DX)
    pa = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    scheme.setup_properties([pa])
    h = HDX * DX
    inner = ((x > 3 * h) & (x < N * DX - 3 * h) & (y > 3 * h) &
             (y < N * DX - 3 * h))
    kernel = CubicSpline(dim=2)
    first = SPHEvaluator([pa], [
        Group(name='t_rows', equations=[
            eq.NumberDensity('fluid', ['fluid']),
            eq.ZeroDivergence('fluid', None),
            eq.PPERows('fluid', ['fluid'], rho0=RHO,
                       stride=scheme.stride()),
            eq.StrainRateStress('fluid', ['fluid'], tau_y=0.0, eta_p=2.0)]),
        Group(name='t_divtau', equations=[
            eq.StressDivergence('fluid', ['fluid'])])],
        dim=2, kernel=kernel)
    second = SPHEvaluator([pa], [
        Group(name='t_gradp', equations=[
            eq.PressureGradient('fluid', ['fluid'], surface_correction=1,
                               dim=2)])],
        dim=2, kernel=kernel)
    laplacian = SPHEvaluator([pa], [
        Group(name='t_lap', equations=[
            eq.ViscousLaplacian('fluid', ['fluid'], eta=2.0)])],
        dim=2, kernel=kernel)
    return dict(pa=pa, inner=inner, first=first, second=second,
                laplacian=laplacian, scheme=scheme)


def cubic_spline_2d(r, h):
    """The 2D cubic spline written out here (Monaghan 1992), not PySPH's:
    sigma = 10 / (7 pi h^2), q = r / h."""
    q = np.asarray(r) / h
    w = np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3,
                 np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    return 10.0 / (7.0 * np.pi * h * h) * w


def test_number_density_interior_equals_the_hand_summed_lattice_n0(block):
    pa, inner = block['pa'], block['inner']
    block['first'].evaluate(0.0, 1e-3)
    # n0 summed by hand over the square lattice within 2h
    k = np.arange(-3, 4) * DX
    gx, gy = np.meshgrid(k, k)
    n0 = cubic_spline_2d(np.hypot(gx, gy), HDX * DX).sum()
    assert pa.n0[0] == pytest.approx(n0, rel=1e-12)
    assert np.allclose(pa.n[inner], n0, rtol=1e-12)
    assert pa.n[~inner].min() < 0.9 * pa.n0[0]   # edges really are cut


def test_velocity_gradient_of_linear_field(block):
    pa, inner = block['pa'], block['inner']
    A = np.array([[0.3, -1.2], [0.7, 0.5]])
    pa.u[:] = A[0, 0] * pa.x + A[0, 1] * pa.y
    pa.v[:] = A[1, 0] * pa.x + A[1, 1] * pa.y
    block['first'].evaluate(0.0, 1e-3)
    g = pa.gradv.reshape(-1, 9)[inner]
    for a in range(2):
        for b in range(2):
            # lattice sum of x (x) grad W is 0.991 I for h = 1.2 dx
            assert np.allclose(g[:, 3 * a + b], A[a, b], rtol=0.012), \
                (a, b, np.abs(g[:, 3 * a + b] - A[a, b]).max())
    # Pi = 2 D:D with D the symmetric part
    D = 0.5 * (A + A.T)
    assert np.allclose(pa.Pi[inner], 2 * np.sum(D * D), rtol=0.02)


def test_ppe_laplacian_of_quadratic_field(block):
    pa, inner = block['pa'], block['inner']
    block['first'].evaluate(0.0, 1e-3)
    p = pa.x ** 2 + 3.0 * pa.y ** 2           # lap p = 8
    Ap = apply_rows(pa, p)                    # A = -<lap>
    err = np.abs(Ap[inner] + 8.0).max() / 8.0
    assert err < 0.02, err
    assert pa.ppe_nnz.max() <= row_stride(pa)


def test_ppe_rows_are_symmetric(block):
    pa = block['pa']
    block['first'].evaluate(0.0, 1e-3)
    M = rows_matrix(pa)
    assert np.allclose(M, M.T, rtol=1e-12, atol=0)


def test_symmetric_pressure_gradient_of_hydrostatic_field(block):
    pa, inner = block['pa'], block['inner']
    g, H = 9.81, 3.0
    pa.p[:] = RHO * g * (H - pa.y)
    pa.surf[:] = 0.0
    block['second'].evaluate(0.0, 1e-3)
    assert np.allclose(pa.av[inner], g, rtol=0.012)
    assert np.allclose(pa.au[inner], 0.0, atol=1e-3 * g)


def test_corrected_gradient_is_exact_for_linear_field_at_cut_support(block):
    pa = block['pa']
    g, H = 9.81, 3.0
    pa.p[:] = RHO * g * (H - pa.y) + 50.0 * pa.x
    pa.surf[:] = 1.0                       # every particle uses the correction
    block['second'].evaluate(0.0, 1e-3)
    assert np.allclose(pa.av, g, rtol=1e-9)        # edges and corners too
    assert np.allclose(pa.au, -50.0 / RHO, rtol=1e-9)


def test_corrected_gradient_with_the_lattice_floor_stays_exact_on_it():
    """The scheme's floor of the correction's eigenvalues is that of the
    lattice's own right-angle corner: on the block, corners included, the
    corrected gradient of a linear field stays exact with it."""
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO)
    floor = scheme.correction_floor_used()
    assert 0.25 < floor < 0.35
    x, y = lattice([0.0, 0.0], [N * DX, N * DX], DX)
    pa = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    scheme.setup_properties([pa])
    g, H = 9.81, 3.0
    pa.p[:] = RHO * g * (H - pa.y) + 50.0 * pa.x
    pa.surf[:] = 1.0
    SPHEvaluator([pa], [Group(name='t_gradp_floor', equations=[
        eq.PressureGradient('fluid', ['fluid'], surface_correction=1, dim=2,
                            floor=floor)])],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    assert np.allclose(pa.av, g, rtol=1e-9)
    assert np.allclose(pa.au, -50.0 / RHO, rtol=1e-9)


@pytest.mark.parametrize('floor', [None, 0.0])
def test_corrected_gradient_of_a_filament_is_bounded_by_the_floor(floor):
    """A filament one particle wide (a column whose particles sit dx / 200
    left and right of its axis, in turn), all on the surface, in a
    hydrostatic pressure (linear: the correction gets it exactly) plus 1 %
    of rho g dx, in turn up and down the column, where the exact lateral
    acceleration is zero. L's lateral eigenvalue is nearly zero, so its plain inverse
    (floor 0) multiplies the lateral part of that departure into
    accelerations above g; with the scheme's floor they stay a small
    fraction of g, and the supported, vertical direction keeps its
    correction."""
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO)
    floor = scheme.correction_floor_used() if floor is None else floor
    k = np.arange(16)
    x = DX * 0.005 * (-1.0) ** k
    y = DX * (k + 0.5)
    pa = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    scheme.setup_properties([pa])
    g, H = 9.81, 2.0
    pa.p[:] = RHO * g * (H - pa.y) + 0.01 * RHO * g * DX * (-1.0) ** k
    pa.surf[:] = 1.0
    SPHEvaluator([pa], [Group(name='t_gradp_filament', equations=[
        eq.PressureGradient('fluid', ['fluid'], surface_correction=1, dim=2,
                            floor=floor)])],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    middle = (k > 2) & (k < 13)          # a full support along the column
    if floor > 0:
        assert np.abs(pa.au).max() < 0.05 * g
        assert np.allclose(pa.av[middle], g, rtol=0.01)
    else:
        assert np.abs(pa.au).max() > g


@pytest.mark.parametrize('dim', [2, 3])
def test_floored_inverse_is_the_clipped_eigendecomposition(dim):
    """PressureGradient.post_loop, run as Python (the source PySPH
    compiles), against NumPy's eigendecomposition with the eigenvalues
    raised to the floor: matrices above it, straddling it, and one with a
    near-zero eigenvalue, in 2D and 3D."""
    floor = 0.292
    mats = {2: [[[0.5, 0.1], [0.1, 0.45]], [[0.2, 0.05], [0.05, 0.6]],
                [[0.00197, -0.0311], [-0.0311, 0.4937]]],
            3: [[[0.5, 0.1, 0.0], [0.1, 0.45, 0.05], [0.0, 0.05, 0.6]],
                [[0.29, 0.01, 0.02], [0.01, 0.5, 0.03], [0.02, 0.03, 0.1]],
                [[1e-5, 0.0, 0.002], [0.0, 0.49, 0.0], [0.002, 0.0, 0.3]]]}
    g = np.array([0.3, -0.7, 0.2])
    for L in map(np.array, mats[dim]):
        lam, V = np.linalg.eigh(L)
        want = V @ np.diag(1.0 / np.maximum(lam, floor)) @ V.T @ g[:dim]
        gcm = np.zeros(9)
        gcm.reshape(3, 3)[:dim, :dim] = L
        a = [np.array([c]) for c in g]
        eq.PressureGradient('fluid', ['fluid'], surface_correction=1,
                            dim=dim, floor=floor).post_loop(
            0, a[0], a[1], a[2], np.array([1.0]), gcm)
        got = np.array([c[0] for c in a])
        assert np.allclose(got[:dim], want, rtol=1e-10, atol=1e-12)


def test_stress_divergence_of_couette_field_vanishes(block):
    pa, inner = block['pa'], block['inner']
    pa.u[:] = 1.5 * pa.y
    pa.v[:] = 0.0
    block['first'].evaluate(0.0, 1e-3)
    tau_xy = pa.tau.reshape(-1, 9)[inner, 1]
    assert np.allclose(tau_xy, 2.0 * 1.5, rtol=0.012)      # eta du/dy
    assert np.abs(pa.au[inner]).max() < 1e-9
    assert np.abs(pa.av[inner]).max() < 1e-9


def test_stress_divergence_of_poiseuille_field(block):
    pa, inner = block['pa'], block['inner']
    U, Hc, eta = 0.8, N * DX / 2, 2.0
    pa.u[:] = U * (1 - ((pa.y - Hc) / Hc) ** 2)
    pa.v[:] = 0.0
    block['first'].evaluate(0.0, 1e-3)
    exact = -2 * eta * U / (RHO * Hc ** 2)     # (1/rho) d/dy (eta du/dy)
    assert np.allclose(pa.au[inner], exact, rtol=0.02), \
        np.abs(pa.au[inner] / exact - 1).max()
    assert np.abs(pa.av[inner]).max() < 1e-6 * abs(exact) + 1e-12


def test_one_pass_laplacian_of_poiseuille_and_couette_fields(block):
    """The Newtonian one-pass viscous term (eq. S4b) on the fields the
    stress operator is tested on: the same exact values."""
    pa, inner = block['pa'], block['inner']
    U, Hc, eta = 0.8, N * DX / 2, 2.0
    pa.u[:] = U * (1 - ((pa.y - Hc) / Hc) ** 2)
    pa.v[:] = 0.0
    block['laplacian'].evaluate(0.0, 1e-3)
    exact = -2 * eta * U / (RHO * Hc ** 2)
    assert np.allclose(pa.au[inner], exact, rtol=0.02), \
        np.abs(pa.au[inner] / exact - 1).max()
    assert np.abs(pa.av[inner]).max() < 1e-6 * abs(exact) + 1e-12
    pa.u[:] = 1.5 * pa.y                    # Couette: no net force
    block['laplacian'].evaluate(0.0, 1e-3)
    assert np.abs(pa.au[inner]).max() < 1e-9



def strip_under_block(kind, tau_y=10.0):
    """A fluid block with a velocity field over a strip of solid particles
    that runs far beyond it, twice (arrays 'pair' and 'own', the same
    particles), as ``kind`` ('walls' or 'boundaries') of a scheme."""
    names = ['pair', 'own']
    scheme = ISPHBinghamScheme(
        ['fluid'], names if kind == 'boundaries' else [],
        names if kind == 'walls' else [], dim=2, dx=DX, hdx=HDX, rho0=RHO,
        tau_y=tau_y)
    x, y = lattice([0.0, 0.0], [8 * DX, 6 * DX], DX)
    fluid = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    fluid.u[:] = 0.3 * y + 0.1 * x * x
    fluid.v[:] = -0.2 * x * y
    xw, yw = lattice([-4 * DX, -3 * DX], [24 * DX, 0.0], DX)
    solids = [make_array(name, [xw, yw], DX, RHO, HDX, 2) for name in names]
    scheme.setup_properties([fluid] + solids)
    return scheme, fluid, solids


def test_wet_strain_rate_of_solids_is_the_pair_loop_and_dry_ones_stay_zero():
    """A wall strip under a fluid block and running far beyond it: the
    solids' own neighbour loop (eq.WetStrainRateStress) gives each wet
    solid particle the pair loop's gradient to the bit and leaves the dry
    ones at zero, where the pair loop gives the dry neighbours of wet
    particles a gradient (so the test tells the two apart)."""
    scheme, fluid, walls = strip_under_block('walls')
    SPHEvaluator([fluid] + walls, [
        Group(name='t_wet_ghost', equations=[
            eq.GhostVelocity(w.name, ['fluid']) for w in walls]),
        Group(name='t_wet_strain', equations=[
            eq.StrainRateStress('pair', ['fluid', 'pair'], tau_y=10.0,
                                eta_p=2.0, dim=2),
            eq.WetStrainRateStress('own', ['fluid', 'own'], tau_y=10.0,
                                   eta_p=2.0, dim=2)])],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    pair, own = walls
    wet = pair.wsum > 0.0
    assert 0 < wet.sum() < len(wet)
    g_pair, g_own = pair.gradv.reshape(-1, 9), own.gradv.reshape(-1, 9)
    assert np.array_equal(g_own[wet], g_pair[wet])
    assert np.abs(g_own[wet]).max() > 0.0
    assert not g_own[~wet].any()
    assert np.abs(g_pair[~wet]).max() > 0.0
    assert np.array_equal(own.eta_eff[wet], pair.eta_eff[wet])


def test_wet_solid_rows_are_the_pair_loop_and_dry_boundaries_are_skipped():
    """The same strip as boundary particles: the PPE rows with the solid
    sources in their own neighbour loop (eq.WetSolidRows, as the scheme
    builds them) equal the pair loop's to the bit on every wet boundary
    particle, with the same free-surface and dry flags everywhere; a dry
    one is not looped over its solid neighbours (its n keeps only its
    fluid part, here zero)."""
    scheme, fluid, (pair, own) = strip_under_block('boundaries')
    S = scheme.stride()
    every = ['fluid', 'pair']

    def rows(d, sources, own_loop):
        near = ['fluid'] if own_loop else sources
        out = [eq.NumberDensity(d, near), eq.ZeroDivergence(d, None),
               eq.VelocityDivergence(d, ['fluid'], rest=1),
               eq.FluidNumberDensity(d, ['fluid']),
               eq.PPERows(d, near, rho0=RHO, mixed=1, solid=1, stride=S)]
        if own_loop:
            out.append(eq.WetSolidRows(d, [d], stride=S))
        return out
    SPHEvaluator([fluid, pair, own], [
        Group(name='t_wet_rows', equations=rows('pair', every, False) +
              rows('own', ['fluid', 'own'], True))],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    wet = pair.nf >= 1e-6 * pair.n_ref
    assert 0 < wet.sum() < len(wet)
    assert np.array_equal(own.surf, pair.surf)
    for name in ('n', 'ppe_nnz', 'ppe_diag', 'ppe_rhs', 'divu', 'n_ref'):
        assert np.array_equal(own.get(name)[wet], pair.get(name)[wet]), name
    nnz = pair.ppe_nnz
    for i in np.flatnonzero(wet):
        for name in ('ppe_col', 'ppe_val'):
            a = own.get(name)[i * S:i * S + nnz[i]]
            assert np.array_equal(a, pair.get(name)[i * S:i * S + nnz[i]])
    assert not own.n[~wet].any() and pair.n[~wet].min() > 0.0


def test_a_boundary_the_flow_covers_later_reads_no_compression_when_covered():
    """A boundary strip under a fluid block that covers its left half at
    the start (its particles near the block's edge record a cut reference
    density) and then, the block's right half moved in, all of it. With
    the reference kept from the start (``wall_reference = 'initial'``)
    the particles covered later read their cover as a compression (a
    large positive source, the gate's foot of the L-flow); with
    ``'covered'`` their source is that of the particles covered from the
    start: zero, the lattice being at rest and unstrained."""
    names = ['initial', 'covered']
    scheme = ISPHBinghamScheme(['fluid'], names, [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO)
    S = scheme.stride()
    x, y = lattice([0.0, 0.0], [16 * DX, 6 * DX], DX)
    later = x > 8 * DX
    fluid = make_array('fluid', [x, np.where(later, y + 100.0, y)], DX, RHO,
                       HDX, 2)
    xb, yb = lattice([-4 * DX, -3 * DX], [20 * DX, 0.0], DX)
    solids = [make_array(name, [xb, yb], DX, RHO, HDX, 2) for name in names]
    scheme.setup_properties([fluid] + solids)

    def rows(d, cover):
        return [eq.NumberDensity(d, ['fluid']), eq.ZeroDivergence(d, None),
                eq.VelocityDivergence(d, ['fluid'], rest=1),
                eq.FluidNumberDensity(d, ['fluid']),
                eq.PPERows(d, ['fluid'], rho0=RHO, mixed=1, solid=1,
                           stride=S, cover=cover),
                eq.WetSolidRows(d, [d], stride=S)]
    ev = SPHEvaluator([fluid] + solids, [
        Group(name='t_cover_rows', equations=rows('initial', 0) +
              rows('covered', 1))], dim=2, kernel=CubicSpline(dim=2))
    ev.evaluate(0.0, 1e-3)
    initial, covered = solids
    cut = initial.n_ref < (1.0 - 1e-9) * initial.n_ref.max()
    assert np.array_equal(initial.n_ref, covered.n_ref) and cut.sum() >= 3
    fluid.y[later] -= 100.0
    ev.update()
    ev.evaluate(0.0, 1e-3)
    # the top row under the whole block, away from its far edges
    under = (yb > -DX) & (xb > 3 * DX) & (xb < 13 * DX)
    rise = under & cut
    assert rise.sum() >= 2
    scale = RHO / 1e-3 ** 2
    # measured: compressions of 2e-4, 0.046, 0.21 and 0.27 (the source
    # over rho0 / dt^2)
    assert initial.ppe_rhs[rise].min() > 1e-4 * scale and \
        initial.ppe_rhs[rise].max() > 0.2 * scale, \
        initial.ppe_rhs[rise] / scale
    assert np.abs(covered.ppe_rhs[under]).max() < 1e-9 * scale, \
        covered.ppe_rhs[under] / scale
    assert np.array_equal(covered.ppe_rhs[under & ~cut],
                          initial.ppe_rhs[under & ~cut])


def test_wet_wall_pressure_is_the_pair_loop_and_dry_walls_keep_zero():
    """Dummy walls under a boundary strip under a fluid block: the walls'
    boundary sources in their own neighbour loop (eq.WetWallSources after
    eq.WallPressure's fluid sources, as the scheme builds them) give every
    wall particle with fluid in its support the pair loop's pressure to
    the bit, and the others p = 0, where the pair loop gives some of them
    a pressure from their wet boundary neighbours."""
    names = ['b', 'pair', 'own']
    scheme = ISPHBinghamScheme(['fluid'], ['b'], ['pair', 'own'], dim=2,
                               dx=DX, hdx=HDX, rho0=RHO, tau_y=10.0)
    x, y = lattice([0.0, 0.0], [8 * DX, 6 * DX], DX)
    fluid = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    fluid.p[:] = RHO * 9.81 * (6 * DX - y)
    xb, yb = lattice([-4 * DX, -DX], [24 * DX, 0.0], DX)
    xw, yw = lattice([-4 * DX, -3 * DX], [24 * DX, -DX], DX)
    solids = [make_array('b', [xb, yb], DX, RHO, HDX, 2)] + [
        make_array(name, [xw, yw], DX, RHO, HDX, 2) for name in names[1:]]
    solids[0].p[:] = 100.0 + 50.0 * xb
    scheme.setup_properties([fluid] + solids)
    g = dict(gy=-9.81)
    SPHEvaluator([fluid] + solids, [Group(name='t_wet_walls', equations=[
        eq.WallPressure('pair', ['fluid', 'b'], **g),
        eq.WallPressure('own', ['fluid'], **g),
        eq.WetWallSources('own', ['b'], **g)])],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    pair, own = solids[1:]
    r2 = (xw[:, None] - x[None, :]) ** 2 + (yw[:, None] - y[None, :]) ** 2
    wet = (r2 < (2 * HDX * DX) ** 2).any(axis=1)
    assert 0 < wet.sum() < len(wet)
    assert np.array_equal(own.p[wet], pair.p[wet])
    assert own.p[wet].max() > 0.0
    assert not own.p[~wet].any() and pair.p[~wet].max() > 0.0


def flagged_surface(pa, scheme, cut):
    """surf of every particle of ``pa`` after the PPE rows, with the
    ``cut`` free-surface test's thresholds or (None) the density test."""
    thresholds = scheme.surface_cut_thresholds() if cut else \
        dict(cut=0.0, n_top=0.0)
    SPHEvaluator([pa], [
        Group(name='t_surface_cut' if cut else 't_surface_density',
              equations=[
                  eq.NumberDensity('fluid', ['fluid']),
                  eq.SupportCut('fluid', ['fluid']),
                  eq.ZeroDivergence('fluid', None),
                  eq.PPERows('fluid', ['fluid'], rho0=RHO,
                             stride=scheme.stride(),
                             surface_cut=thresholds['cut'],
                             n_top=thresholds['n_top'])])],
        dim=2, kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    return pa.surf.copy()


def test_cut_surface_test_keeps_a_dilated_interior_particle_interior():
    """A lattice block whose neighbours of one central particle are moved
    2.5 % outwards: the density test reads that particle's deficit as a
    free surface (a p = 0 row inside the fluid), the cut test keeps it
    interior, as its support is still full; both flag the top row and
    nothing else far from the edges and the dilation."""
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO, surface_test='cut')
    x, y = lattice([0.0, 0.0], [N * DX, N * DX], DX)
    c = int(np.argmin(np.hypot(x - N * DX / 2, y - N * DX / 2)))
    h = HDX * DX
    r = np.hypot(x - x[c], y - y[c])
    near = (r > 0) & (r < 2 * h)
    x[near] = x[c] + 1.025 * (x[near] - x[c])
    y[near] = y[c] + 1.025 * (y[near] - y[c])
    pa = make_array('fluid', [x, y], DX, RHO, HDX, 2)
    scheme.setup_properties([pa])
    by_density = flagged_surface(pa, scheme, cut=False)
    assert pa.n[c] < 0.97 * pa.n0[0]
    by_cut = flagged_surface(pa, scheme, cut=True)
    cut = np.hypot(*pa.gc.reshape(-1, 3)[c, :2]) * h
    assert cut < 1e-9
    assert by_density[c] == 1.0 and by_cut[c] == 0.0
    top = y > N * DX - DX
    assert by_density[top].all() and by_cut[top].all()
    far = ((x > 3 * h) & (x < N * DX - 3 * h) & (y > 3 * h) &
           (y < N * DX - 3 * h) & (r > 3 * h))
    assert far.sum() > 100
    assert not by_density[far].any() and not by_cut[far].any()


def central_pressure(ramp, stretches, n=12):
    """p of the central particle of an n x n lattice block (its top rows
    a free surface) whose neighbours within 2h are moved outwards by each
    factor of ``stretches``, from the PPE of the density source, with the
    free-surface band ``ramp`` (0: the sharp flag); and n*/n0 there."""
    from isph_bingham.ppe import PPESystem
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=DX, hdx=HDX,
                               rho0=RHO)
    x0, y0 = lattice([0.0, 0.0], [n * DX, n * DX], DX)
    c = int(np.argmin(np.hypot(x0 - n * DX / 2, y0 - n * DX / 2)))
    r = np.hypot(x0 - x0[c], y0 - y0[c])
    near = (r > 0) & (r < 2 * HDX * DX)
    pa = make_array('fluid', [x0, y0], DX, RHO, HDX, 2)
    scheme.setup_properties([pa])
    rows = SPHEvaluator([pa], [Group(name='t_ramp', equations=[
        eq.NumberDensity('fluid', ['fluid']),
        eq.ZeroDivergence('fluid', None),
        eq.PPERows('fluid', ['fluid'], rho0=RHO, stride=scheme.stride(),
                   ramp=ramp)])], dim=2, kernel=CubicSpline(dim=2))
    ppe = PPESystem(solver='direct', stride=scheme.stride())
    p, ratio = [], []
    for s in stretches:
        pa.x[near] = x0[c] + s * (x0[near] - x0[c])
        pa.y[near] = y0[c] + s * (y0[near] - y0[c])
        rows.update()
        rows.evaluate(0.0, 1e-3)
        ppe.solve([pa], 0.0, 1e-3)
        p.append(pa.p[c])
        ratio.append(pa.n[c] / pa.n0[0])
    return np.array(p), np.array(ratio)


def test_blended_free_surface_makes_the_pressure_continuous_in_n():
    """A particle whose neighbourhood dilates step by step through the
    free-surface threshold n* = beta_s n0 and the band below it: with the
    sharp flag its pressure jumps to 0 between two of the steps (the
    PPE's boundary moves), with the blended band (``ramp``) it goes to 0
    across the band, no step changing it by more than a fifth of its
    size; beyond the band both give p = 0, and before it the same
    pressure."""
    stretches = np.linspace(1.005, 1.035, 49)
    sharp, ratio = central_pressure(0.0, stretches)
    blend, same = central_pressure(0.03, stretches)
    assert np.array_equal(ratio, same)
    assert ratio[0] > 0.97 and ratio[-1] < 0.94      # spans the band
    size = np.abs(sharp).max()
    assert size > 0.0
    assert np.abs(np.diff(sharp)).max() > 0.5 * size
    assert np.abs(np.diff(blend)).max() < 0.2 * size
    assert sharp[-1] == 0.0 and blend[-1] == 0.0
    assert blend[0] == pytest.approx(sharp[0], rel=1e-9)


@pytest.mark.parametrize('dim', [2, 3])
def test_surface_cut_thresholds_follow_from_the_kernel_and_beta_s(dim):
    """The cut test's numbers, from an independent integration of the
    cubic spline written out here (SciPy's quad): the depth below a flat
    free surface where the half-space leaves n = beta_s n0, the support's
    cut |sum V grad W| h there, and the lattice's top row n / n0."""
    from scipy.integrate import quad
    from scipy.optimize import brentq
    h = HDX * DX
    sigma = 10 / (7 * np.pi * h ** 2) if dim == 2 else 1 / (np.pi * h ** 3)

    def w(r):
        q = r / h
        return sigma * (1 - 1.5 * q * q + 0.75 * q ** 3 if q < 1 else
                        0.25 * (2 - q) ** 3 if q < 2 else 0.0)

    def plane(s):
        if dim == 2:
            return 2 * quad(lambda t: w(np.hypot(s, t)), 0, 2 * h)[0]
        return quad(lambda t: 2 * np.pi * t * w(np.hypot(s, t)), 0, 2 * h)[0]
    beta_s = 0.97
    depth = brentq(lambda d: quad(plane, d, 2 * h)[0] - (1 - beta_s),
                   0.0, 2 * h)
    k = np.arange(-3, 4) * DX
    grid = np.meshgrid(*([k] * dim), indexing='ij')
    r = np.sqrt(sum(g ** 2 for g in grid))
    weights = np.vectorize(w)(r)
    n_top = weights[grid[-1] <= 0].sum() / weights.sum()
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=dim, dx=DX, hdx=HDX,
                               rho0=RHO, beta_s=beta_s, surface_test='cut')
    got = scheme.surface_cut_thresholds()
    assert got['depth'] == pytest.approx(depth / h, rel=2e-3)
    assert got['cut'] == pytest.approx(plane(depth) * h, rel=2e-3)
    assert got['n_top'] == pytest.approx(n_top, rel=1e-12)
