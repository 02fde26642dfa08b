"""PPE solvers: IC(0) itself, every registered solver on a manufactured SPD
system, and the failure path."""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg  # noqa: F401  (sp.linalg)

from isph_bingham._krylov import ichol0
from isph_bingham.errors import PPESolverError
from isph_bingham.linear_solvers import SOLVERS, get_solver, relative_residual


def poisson2d(n):
    """5-point -Laplacian with Dirichlet ends: SPD, condition ~ n^2."""
    T = sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(n, n))
    I = sp.identity(n)
    return (sp.kron(T, I) + sp.kron(I, T)).tocsr()


def test_the_compiled_residual_check_is_scipys():
    # the solvers' own check of every solution: one compiled sweep on a
    # canonical CSR matrix, SciPy's product otherwise; the same number
    A = poisson2d(9)
    k = np.arange(A.shape[0], dtype=float)
    x, b = np.cos(k), 1.0 + np.sin(0.7 * k)
    want = np.linalg.norm(b - A @ x) / np.linalg.norm(b)
    assert relative_residual(A, x, b) == pytest.approx(want, rel=1e-13)
    assert relative_residual(A.tocoo(), x, b) == pytest.approx(want,
                                                               rel=1e-13)
    zero = np.zeros_like(b)              # b = 0: the residual's norm
    assert relative_residual(A, x, zero) == pytest.approx(
        np.linalg.norm(A @ x), rel=1e-13)
    assert relative_residual(A, zero, zero) == 0.0


def test_ic0_of_tridiagonal_matrix_is_the_exact_cholesky_factor():
    # Given a tridiagonal SPD matrix (IC(0) has no fill to drop)
    n = 12
    A = sp.diags([-1.0, 4.0, -1.0], [-1, 0, 1], shape=(n, n)).tocsr()
    Lw = sp.tril(A, format='csr')
    Lw.sort_indices()
    # When factorised by IC(0)
    vals = ichol0(n, Lw.indptr.astype(np.int32), Lw.indices.astype(np.int32),
                  Lw.data.copy())
    L = sp.csr_matrix((vals, Lw.indices, Lw.indptr), shape=(n, n)).toarray()
    # Then it equals the exact Cholesky factor
    assert np.allclose(L, np.linalg.cholesky(A.toarray()), rtol=1e-13)


def test_ic0_refuses_an_indefinite_matrix():
    A = sp.csr_matrix(np.array([[1.0, 2.0], [2.0, 1.0]]))
    with pytest.raises(PPESolverError, match='incomplete Cholesky'):
        get_solver('iccg').solve(A, np.ones(2))


@pytest.mark.parametrize('name', sorted(SOLVERS))
def test_every_solver_solves_a_manufactured_system(name):
    A = poisson2d(40)
    x_true = np.sin(0.1 * np.arange(A.shape[0])) + 1.0
    b = A @ x_true
    x, info = get_solver(name, tol=1e-8).solve(A, b)
    # the reported residual is the true one, computed here by NumPy
    true = np.linalg.norm(b - A @ x) / np.linalg.norm(b)
    assert info.residual == pytest.approx(true, rel=1e-6, abs=1e-15)
    assert info.residual <= 1e-8
    assert np.abs(x - x_true).max() < 1e-5
    assert info.solver == (name if name != 'auto' else 'mdiccg')
    assert info.n == len(b)


def test_iccg_needs_fewer_iterations_than_jacobi_cg():
    A = poisson2d(40)
    b = A @ np.ones(A.shape[0])
    _, ic = get_solver('iccg', tol=1e-8).solve(A, b)
    _, jac = get_solver('cg', tol=1e-8).solve(A, b)
    assert ic.iterations < 0.6 * jac.iterations, (ic, jac)


def test_mic0_keeps_the_row_sums_and_needs_fewer_iterations_than_ic0():
    # Given the 5-point Poisson matrix on 50 x 50 points
    A = poisson2d(50)
    b = A @ np.ones(A.shape[0])
    mic = get_solver('miccg', tol=1e-8)
    mic.omega = 1.0
    mic.setup(A)
    n = A.shape[0]
    L = sp.csr_matrix((mic._L, mic._ix, mic._ip), shape=(n, n))
    # Then with omega = 1 L L^T has the row sums of A (the fill IC(0)
    # drops is moved to the diagonal), which IC(0) does not keep
    e = np.ones(n)
    assert np.allclose(L @ (L.T @ e), A @ e, atol=1e-12)
    ic = get_solver('iccg', tol=1e-8)
    ic.setup(A)
    Lic = sp.csr_matrix((ic._L, ic._ix, ic._ip), shape=(n, n))
    assert np.abs(Lic @ (Lic.T @ e) - A @ e).max() > 0.1
    # And the default omega = 0.95 takes at most 0.7 x IC(0)'s iterations
    _, im = get_solver('miccg', tol=1e-8).solve(A, b)
    _, ii = get_solver('iccg', tol=1e-8).solve(A, b)
    assert im.iterations <= 0.7 * ii.iterations, (im, ii)


def mdic_preconditioner(solver, n):
    """M = (D + L) D^-1 (D + L^T) of a set-up mdiccg, in its own order."""
    ip, ix, a = solver._a
    P = sp.csr_matrix((a, ix, ip), shape=(n, n))
    L = sp.tril(P, k=-1)
    DL = L + sp.diags(solver._d)
    return (DL @ sp.diags(1.0 / solver._d) @ DL.T).toarray(), P


def test_mdic_keeps_the_diagonal_or_the_row_sums_of_the_reordered_matrix():
    # Given the 5-point Poisson matrix, set up by mdiccg
    A = poisson2d(12)
    n = A.shape[0]
    e = np.ones(n)
    for omega, kept in ((0.0, 'diagonal'), (1.0, 'row sums')):
        s = get_solver('mdiccg')
        s.omega = omega
        s.setup(A)
        M, P = mdic_preconditioner(s, n)
        o = s._order
        # Then its matrix is A in the reverse Cuthill-McKee order
        assert sorted(o) == list(range(n))
        assert abs(P - A[o][:, o]).max() == 0.0
        # And M = (D + L) D^-1 (D + L^T), L the strict lower part of that
        # matrix, keeps by omega its diagonal (DIC) or its row sums (MDIC)
        if kept == 'diagonal':
            assert np.allclose(np.diag(M), P.diagonal(), rtol=1e-13)
        else:
            assert np.allclose(M @ e, P @ e, atol=1e-12)


def test_mdiccg_reorders_a_scrambled_matrix_and_then_needs_fewer_iterations():
    # Given the Poisson matrix with its unknowns scrambled (a fixed
    # golden-ratio permutation, no random numbers)
    A0 = poisson2d(30)
    n = A0.shape[0]
    scramble = np.argsort(np.modf(np.arange(n) * 0.6180339887498949)[0])
    A = A0[scramble][:, scramble].tocsr()
    b = A @ np.ones(n)
    # When solved by mdiccg, which reorders it (reverse Cuthill-McKee), and
    # by mdiccg told the matrix is already ordered
    _, own = get_solver('mdiccg', tol=1e-8).solve(A, b)
    x, kept = get_solver('mdiccg', tol=1e-8, ordered=True).solve(A, b)
    # Then both solve it, and the reordered one needs clearly fewer
    # iterations
    assert kept.residual <= 1e-8 and np.allclose(x, 1.0)
    assert own.iterations < 0.8 * kept.iterations, (own, kept)


def test_mdiccg_on_the_real_ppe_takes_about_as_many_iterations_as_iccg():
    A, b = real_ppe()
    _, ic = get_solver('iccg', tol=1e-8).solve(A, b)
    _, im = get_solver('mdiccg', tol=1e-8).solve(A, b)
    # MDIC needs at most 1.1 x IC(0)'s iterations, and each costs two
    # sweeps over A instead of a product with A and two sweeps over L
    assert im.iterations <= 1.1 * ic.iterations, (im, ic)


def test_warm_start_from_the_solution_takes_no_iteration():
    A = poisson2d(20)
    x_true = np.linspace(0, 1, A.shape[0])
    _, info = get_solver('iccg', tol=1e-8).solve(A, A @ x_true, x0=x_true)
    assert info.iterations == 0


def test_non_convergence_is_a_named_error_with_the_numbers():
    A = poisson2d(30)
    with pytest.raises(PPESolverError, match=r'iccg did not converge: '
                       r'relative residual .* after 2 iterations'):
        get_solver('iccg', tol=1e-12, maxiter=2).solve(A, np.ones(900))


def test_auto_picks_mdiccg_for_small_and_amg_for_large_systems():
    s = get_solver('auto')
    s.setup(poisson2d(10))
    assert s.chosen.name == 'mdiccg'
    s.switch = 50
    s.setup(poisson2d(10))
    assert s.chosen.name == 'amg'


def test_unknown_solver_name_lists_the_choices():
    with pytest.raises(ValueError, match='amg, auto, cg, direct, iccg'):
        get_solver('gauss')


def real_ppe():
    """The PPE of our dam break at its third step (dx = 0.045, about 1000
    unknowns), dumped by ``python benchmarks/ppe_scaling.py --test-matrix``
    (the smallest system of that benchmark)."""
    import os
    z = np.load(os.path.join(os.path.dirname(__file__), 'data',
                             'ppe_dam_break.npz'))
    A = sp.csr_matrix((z['data'], z['indices'], z['indptr']),
                      shape=tuple(z['shape']))
    return A, z['b']


@pytest.mark.parametrize('name', sorted(SOLVERS))
def test_every_solver_solves_a_real_ppe_matrix(name):
    A, b = real_ppe()
    assert A.shape[0] > 500 and abs(A - A.T).max() < 1e-9 * abs(A).max()
    x_ref = sp.linalg.spsolve(A.tocsc(), b)
    x, info = get_solver(name, tol=1e-8).solve(A, b)
    assert info.residual <= 1e-8
    assert np.abs(x - x_ref).max() <= 1e-6 * np.abs(x_ref).max()


def test_compiled_rcm_order_reduces_the_bandwidth_like_scipys():
    from scipy.sparse.csgraph import reverse_cuthill_mckee
    from isph_bingham._assembly import rcm_order
    # Given a scrambled 2D Poisson matrix (fixed golden-ratio permutation)
    # with the columns of each row in scrambled order too, and a second
    # piece of two isolated nodes
    A0 = poisson2d(20)
    n0 = A0.shape[0]
    scramble = np.argsort(np.modf(np.arange(n0) * 0.6180339887498949)[0])
    A = sp.block_diag([A0[scramble][:, scramble], sp.eye(2)]).tocsr()
    n = A.shape[0]
    ip, ix = A.indptr.astype(np.int32), A.indices.astype(np.int32)
    rev = ix.copy()
    for i in range(n):
        rev[ip[i]:ip[i + 1]] = ix[ip[i]:ip[i + 1]][::-1]

    def bandwidth(o):
        C = A[o][:, o].tocoo()
        return np.abs(C.row - C.col).max()
    # When ordered by the compiled reverse Cuthill-McKee
    o = rcm_order(n, ip, ix)
    # Then it is a permutation that does not depend on the column order,
    # with SciPy's bandwidth or better, far below the scrambled one
    assert sorted(o) == list(range(n))
    assert np.array_equal(o, rcm_order(n, ip, rev))
    ref = bandwidth(reverse_cuthill_mckee(A, symmetric_mode=True))
    assert bandwidth(o) <= ref < 0.2 * bandwidth(np.arange(n))
    assert len(rcm_order(0, np.zeros(1, np.int32), ix[:0])) == 0


def scrambled(A, b, scale=0.0):
    """A (and b) with its unknowns in another fixed order, the diagonal
    raised by ``scale`` times itself on a smooth band of rows (a matrix
    of the next step, particles moved a little); (A', b', q) with unknown
    k of A' being unknown q[k] of A."""
    n = A.shape[0]
    q = np.argsort((np.arange(n) * 0.6180339887) % 1.0)
    d = 1.0 + scale * np.sin(np.linspace(0.0, np.pi, n)) ** 2
    A = A + sp.diags((d - 1.0) * A.diagonal())
    return A[q][:, q].tocsr(), b[q], q


def test_amg_reuse_follows_the_unknowns_by_their_labels():
    """The kept interpolation serves a reordered, changed matrix as well
    as a full set-up when its unknowns are matched by label; matched by
    position instead (the labels of the first matrix) it does not."""
    A, b = real_ppe()
    n = A.shape[0]
    ref = get_solver('amg', tol=1e-8)
    A2, b2, q = scrambled(A, b, scale=0.05)
    fresh = ref.solve(A2, b2)[1].iterations
    s = get_solver('amg', tol=1e-8, reuse=5)
    s.solve(A, b, labels=np.arange(n))
    x, info = s.solve(A2, b2, labels=q)
    assert (s.setups, s.reuses) == (1, 1)
    assert info.residual <= 1e-8 and info.iterations <= fresh + 1
    wrong = get_solver('amg', tol=1e-8, reuse=5)
    wrong.solve(A, b, labels=np.arange(n))
    wrong.growth = np.inf                     # keep the wrong hierarchy
    its = wrong.solve(A2, b2, labels=np.arange(n))[1].iterations
    assert wrong.reuses == 1 and its >= 2 * fresh, (its, fresh)


def test_amg_reuse_sets_up_anew_when_the_hierarchy_is_old_or_unmatched():
    A, b = real_ppe()
    n = A.shape[0]
    s = get_solver('amg', tol=1e-8, reuse=2)
    for k in range(4):                      # full, kept, kept, full
        s.solve(A, b, labels=np.arange(n))
    assert (s.setups, s.reuses) == (2, 2)
    # a tenth of the unknowns new (labels never seen): a full set-up
    lab = np.arange(n)
    lab[::10] += n
    s.solve(A, b, labels=lab)
    assert s.setups == 3
    # a few unknowns gone: kept, and the rest solved to the tolerance
    keep = np.arange(n)[np.arange(n) % 50 != 7]
    x, info = s.solve(A[keep][:, keep].tocsr(), b[keep], labels=lab[keep])
    assert s.reuses == 3 and info.residual <= 1e-8
    # no labels: a full set-up each time
    s.solve(A, b)
    assert s.setups == 4


def test_a_kept_amg_hierarchy_that_does_not_converge_is_set_up_anew():
    """Matched by position, the kept hierarchy needs more iterations than
    maxiter allows: the solve is repeated after a full set-up and
    converges, with no error."""
    A, b = real_ppe()
    n = A.shape[0]
    A2, b2, _ = scrambled(A, b, scale=0.05)
    s = get_solver('amg', tol=1e-8, maxiter=12, reuse=5)
    s.solve(A, b, labels=np.arange(n))
    x, info = s.solve(A2, b2, labels=np.arange(n))
    assert (s.setups, s.reuses) == (2, 1)
    assert info.residual <= 1e-8 and info.iterations <= 12


def test_auto_takes_amg_later_in_3d():
    """The switch follows the dimension of the particles (2D: from 5e4
    unknowns, benchmarks/ppe_scaling.py; 3D: MDIC-CG was the faster at
    every size of benchmarks/solver_crossover_3d.py)."""
    A = poisson2d(320)                      # 102 400 unknowns
    s2, s3 = get_solver('auto', dim=2), get_solver('auto', dim=3)
    s2.setup(A)
    s3.setup(A)
    assert (s2.chosen.name, s3.chosen.name) == ('amg', 'mdiccg')
