"""The compiled PPE assembly against a plain SciPy assembly of the same rows.

Given strided rows of two particle arrays (scattered neighbours, repeated
columns as a periodic image gives them, dummy-wall columns outside the PPE
and free-surface rows), when :meth:`ppe.PPESystem.assemble` builds the
reduced matrix, then it equals the matrix SciPy builds from COO triplets
with the Dirichlet rows and columns removed, with sorted columns; a row
with more neighbours than the stride raises StrideOverflowError.
"""
import numpy as np
import pytest
import scipy.sparse as sp

from isph_bingham.errors import StrideOverflowError
from isph_bingham.ppe import PPESystem, gather_rows

S = 8


class Rows:
    """The PPE properties of one particle array, as the equations leave
    them (only what :class:`ppe.PPESystem` reads)."""

    def __init__(self, name, n, N, first, seq):
        self.name = name
        self.n = n
        self.ppe_col = np.full(n * S, -7, dtype=np.int32)
        self.ppe_val = np.zeros(n * S)
        self.ppe_nnz = np.zeros(n, dtype=np.int32)
        for i in range(n):
            k = 1 + int(S * seq(1)[0])
            cols = (seq(k) * (N + 5)).astype(int)     # >= N: a dummy wall
            if k > 2:
                cols[1] = cols[0]                     # a periodic image
            self.ppe_col[i * S:i * S + k] = cols
            self.ppe_val[i * S:i * S + k] = 0.1 + 0.9 * seq(k)
            self.ppe_nnz[i] = k
        self.ppe_diag = 10.0 + seq(n)
        self.ppe_rhs = 2.0 * seq(n) - 1.0
        self.surf = (seq(n) < 0.2).astype(float)
        self.ppe_diag[0] = 0.0 if first else self.ppe_diag[0]  # empty row
        self.p = np.zeros(n)
        self.pid = np.arange(n)

    def get_number_of_particles(self, real=False):
        return self.n


def arrays(start=3):
    """Two arrays of rows filled from the fractional parts of k x the golden
    ratio (a fixed, evenly spread sequence: no random numbers)."""
    state = [start]

    def seq(k):
        i = np.arange(state[0], state[0] + k)
        state[0] += k
        return np.modf(i * 0.6180339887498949)[0]
    return [Rows('fluid', 37, 60, True, seq), Rows('boundary', 23, 60, False,
                                                   seq)]


def reference(arrs):
    rows, cols, vals, diag, counts = gather_rows(arrs, S)
    N = len(diag)
    surf = np.concatenate([a.surf for a in arrs])
    rhs = np.concatenate([a.ppe_rhs for a in arrs])
    keep = cols < N
    M = sp.csr_matrix((-vals[keep], (rows[keep], cols[keep])), shape=(N, N))
    M = M + sp.diags(diag)
    unknown = (surf < 0.5) & (diag > 0)
    return M[unknown][:, unknown].tocsr(), rhs[unknown], unknown


def test_compiled_assembly_equals_scipy():
    arrs = arrays()
    A, b, rows, counts = PPESystem(stride=S, order='particles').assemble(
        arrs)
    R, rb, ru = reference(arrs)
    unknown = np.zeros(len(ru), dtype=bool)
    unknown[rows] = True
    assert np.array_equal(rows, np.flatnonzero(ru))     # particle order
    assert counts == [37, 23]
    assert np.array_equal(unknown, ru) and 0 < unknown.sum() < 60
    assert np.array_equal(b, rb)
    for i in range(A.shape[0]):          # sorted, no repeated column
        cols = A.indices[A.indptr[i]:A.indptr[i + 1]]
        assert np.all(np.diff(cols) > 0), i
    assert abs(A - R).max() < 1e-14 and A.nnz == R.nnz
    # the rows did hold repeated unknown columns (so summing them is tested)
    rows, cols, _, diag, _ = gather_rows(arrs, S)
    inner = (cols < len(diag))
    inner[inner] &= unknown[cols[inner]] & unknown[rows[inner]]
    pairs = rows[inner] * 1000 + cols[inner]
    assert len(np.unique(pairs)) < len(pairs)


def test_rcm_assembly_is_the_same_system_renumbered():
    # Given the same rows, assembled in reverse Cuthill-McKee order
    arrs = arrays()
    A, b, rows, _ = PPESystem(stride=S).assemble(arrs)
    R, rb, ru = reference(arrs)
    # Then unknown k is particle rows[k]: A and b are the reference's
    # renumbered, with sorted columns, and the order is not the identity
    perm = np.searchsorted(np.flatnonzero(ru), rows)
    assert sorted(perm) == list(range(len(rb)))
    assert not np.array_equal(perm, np.arange(len(rb)))
    assert np.array_equal(b, rb[perm])
    assert abs(A - R[perm][:, perm]).max() < 1e-14
    assert all(np.all(np.diff(A.indices[A.indptr[i]:A.indptr[i + 1]]) > 0)
               for i in range(A.shape[0]))
    # And its bandwidth is smaller than in particle order
    def bandwidth(M):
        C = M.tocoo()
        return np.abs(C.row - C.col).max()
    assert bandwidth(A) < bandwidth(R)


def test_closed_domain_pins_row_zero():
    arrs = arrays(5)
    for a in arrs:
        a.surf[:] = 0.0
        a.ppe_diag[:] = 10.0
    A, b, rows, _ = PPESystem(stride=S).assemble(arrs)
    assert 0 not in rows and sorted(rows) == list(range(1, 60))
    assert A.shape == (59, 59)


def test_stride_overflow_is_an_error_naming_the_particle():
    arrs = arrays()
    arrs[1].ppe_nnz[4] = S + 3
    with pytest.raises(StrideOverflowError,
                       match=r"particle 4 of array 'boundary' has 11 "
                             r"neighbours, more than the row stride 8"):
        PPESystem(stride=S).assemble(arrs)


class Explicit:
    """PPE rows of one array written out by hand: ``links`` maps each
    pair (i, j) to its coefficient, rows are symmetric and every diagonal
    is the sum of its row (a Laplacian: a row is held only by a Dirichlet
    neighbour)."""

    def __init__(self, n, links, surf):
        self.name = 'fluid'
        self.n = n
        self.ppe_col = np.full(n * S, -1, dtype=np.int32)
        self.ppe_val = np.zeros(n * S)
        self.ppe_nnz = np.zeros(n, dtype=np.int32)
        self.ppe_diag = np.zeros(n)
        for (i, j), c in links.items():
            for a, b in ((i, j), (j, i)):
                k = a * S + self.ppe_nnz[a]
                self.ppe_col[k], self.ppe_val[k] = b, c
                self.ppe_nnz[a] += 1
                self.ppe_diag[a] += c
        self.ppe_rhs = np.linspace(1.0, 2.0, n)
        self.surf = np.array(surf, dtype=float)
        self.p = np.zeros(n)
        self.pid = np.arange(n)

    def get_number_of_particles(self, real=False):
        return self.n


def test_a_piece_held_by_no_surface_particle_gets_one_dirichlet_row():
    from isph_bingham.linear_solvers import get_solver
    # Given particles 0-1-2 held by the surface particle 3, and a piece
    # 4-5-6 touching nothing (a clump thrown off in a splash): its rows
    # sum to zero, so its block of A is singular
    links = {(0, 1): 0.4, (1, 2): 0.6, (2, 3): 0.5, (4, 5): 0.3,
             (5, 6): 0.5}
    arr = Explicit(7, links, [0, 0, 0, 1, 0, 0, 0])
    system = PPESystem(stride=S)
    # When the PPE is assembled
    A, b, rows, _ = system.assemble([arr])
    # Then the particle of least diagonal in the free piece (4: 0.3) is
    # made a surface row, and the rest is a regular system MDIC-CG solves
    assert sorted(rows) == [0, 1, 2, 5, 6]
    assert arr.surf[4] == 1.0 and system.pinned == 1
    assert np.linalg.eigvalsh(A.toarray()).min() > 0.05
    x, info = get_solver('mdiccg', tol=1e-10, ordered=True).solve(A, b)
    assert info.residual <= 1e-10
    # and the pressure solves every row left, written out here from the
    # links: diag_i p_i - sum_j c_ij p_j = rhs_i, with p = 0 at 3 and 4
    p = np.zeros(7)
    p[rows] = x
    for i in (0, 1, 2, 5, 6):
        lhs = sum(c for (a, b_), c in links.items() if i in (a, b_)) * p[i]
        lhs -= sum(c * p[b_ if a == i else a]
                   for (a, b_), c in links.items() if i in (a, b_))
        assert lhs == pytest.approx(arr.ppe_rhs[i], rel=1e-8)


def test_compiled_viscous_rows_equal_scipy():
    # Given strided rows of two fluid arrays (60 rows) whose columns 60-64
    # are solid particles with known ghost velocities
    from isph_bingham._assembly import viscous_rows
    arrs = arrays(7)
    dt = 0.01
    ghost = np.column_stack([np.linspace(-1.0, 1.0, 5), np.linspace(2, 3, 5),
                             np.zeros(5)])
    load = np.outer(np.linspace(0.5, 1.5, 60), [1.0, -2.0, 0.25])
    # When the compiled assembly builds I + dt C and moves the solid
    # columns into the load
    blocks = [(a.ppe_col, a.ppe_val, a.ppe_nnz, a.ppe_diag) for a in arrs]
    rhs = load.copy()
    ip, ix, data, over = viscous_rows(blocks, S, dt, ghost, rhs)
    A = sp.csr_matrix((data, ix, ip), shape=(60, 60))
    # Then they equal the COO triplets summed by SciPy (the serial
    # assembly before the compiled one), with sorted unique columns
    rows, cols, vals, diag, _ = gather_rows(arrs, S)
    inner = cols < 60
    R = sp.csr_matrix((-dt * vals[inner], (rows[inner], cols[inner])),
                      shape=(60, 60)) + sp.diags(1.0 + dt * diag)
    ref = load.copy()
    np.add.at(ref, rows[~inner], dt * vals[~inner, None] *
              ghost[cols[~inner] - 60])
    assert over == -1 and (~inner).sum() > 10
    assert abs(A - R).max() < 1e-15 and A.nnz == R.tocsr().nnz
    assert np.array_equal(rhs, ref)
    assert all(np.all(np.diff(ix[ip[i]:ip[i + 1]]) > 0) for i in range(60))
    # And a row over the stride is reported, a column beyond the solids
    # refused
    arrs[1].ppe_nnz[2] = S + 1
    blocks = [(a.ppe_col, a.ppe_val, a.ppe_nnz, a.ppe_diag) for a in arrs]
    assert viscous_rows(blocks, S, dt, ghost, load.copy())[3] == 39
    arrs[1].ppe_nnz[2] = 1
    blocks = [(a.ppe_col, a.ppe_val, a.ppe_nnz, a.ppe_diag) for a in arrs]
    with pytest.raises(ValueError, match='outside the 60 fluid and 4 solid'):
        viscous_rows(blocks, S, dt, ghost[:4], load.copy())
