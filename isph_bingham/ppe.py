"""Pressure Poisson equation: strided rows -> CSR -> reduced SPD system -> p.

:class:`equations.PPERows` writes, for every real fluid and boundary
particle, its off-diagonal coefficients into the strided properties
``ppe_col``/``ppe_val``, the diagonal into ``ppe_diag``, the source into
``ppe_rhs`` and the free-surface flag into ``surf``. Here the rows of all
arrays are gathered in compiled code, the Dirichlet (``surf = 1``, p = 0)
unknowns are eliminated, which leaves a symmetric positive definite
matrix, the unknowns are numbered in reverse Cuthill-McKee order
(compiled, :func:`isph_bingham._assembly.rcm_order`; an incomplete
factorisation in that order is a better preconditioner than in the
particle order, where the wall particles come after all the fluid),
and the system is solved by a solver from :mod:`linear_solvers`.
"""
import time

import numpy as np
import scipy.sparse as sp

from ._assembly import assemble_rows
from .errors import StrideOverflowError
from .linear_solvers import describe, get_solver


def ppe_stride(hdx, dim, safety=2.0):
    """Row storage per particle: ``safety`` x the lattice neighbours in 2h.

    The number of lattice points within a kernel support of radius
    ``2 hdx dx`` is about pi (2 hdx)^2 in 2D and 4/3 pi (2 hdx)^3 in 3D;
    the safety factor leaves room for compression before
    :class:`StrideOverflowError` is raised.
    """
    r = 2.0 * hdx
    count = {1: 2.0 * r, 2: np.pi * r * r, 3: 4.0 / 3.0 * np.pi * r ** 3}[dim]
    return int(8 * np.ceil(safety * (count + 1) / 8.0))


def whole(pa, name):
    """Property ``name`` of every particle of ``pa``, periodic ghosts and
    remote copies included (``pa.name`` gives the real particles only)."""
    return pa.get_carray(name).get_npy_array()


def number_rows(arrays):
    """Global row numbers ``prow`` of a serial run: the real particles of
    the arrays in order, the periodic ghosts (after the real particles)
    those of the particles they copy (``pid``, the index of the copied
    particle). The equations write a neighbour's ``prow`` as its column;
    a run on several ranks numbers them with :meth:`parallel.Ranks.number`
    instead. Returns the number of rows."""
    off = 0
    for pa in arrays:
        n = pa.get_number_of_particles(real=True)
        prow = whole(pa, 'prow')
        prow[:n] = off + np.arange(n)
        prow[n:] = off + whole(pa, 'pid')[n:]
        off += n
    return off


def seen(arrays, cols):
    """Where the global rows ``cols`` are among every particle of
    ``arrays`` (local, remote copies and periodic ghosts: all a rank
    sees): ``(found, at)``, ``at[k]`` the index of column k's particle in
    the arrays' whole properties concatenated in order, valid where
    ``found[k]``."""
    ids = np.concatenate([whole(pa, 'prow') for pa in arrays])
    order = np.argsort(ids, kind='stable')
    if not len(ids):
        return np.zeros(len(cols), bool), np.zeros(len(cols), np.int64)
    k = np.searchsorted(ids[order], cols).clip(0, len(ids) - 1)
    return ids[order][k] == cols, order[k]


def whole_of(arrays, name):
    """:func:`whole` of ``name`` over ``arrays``, concatenated in order."""
    return np.concatenate([whole(pa, name) for pa in arrays])


def locate(counts, k):
    """``(a, i)``: global row ``k`` (rows numbered over arrays of
    ``counts`` particles, in order) is particle ``i`` of array ``a``."""
    off = np.cumsum([0] + counts)
    a = int(np.searchsorted(off, k, side='right') - 1)
    return a, int(k - off[a])


def overflow(arrays, counts, k, S):
    """Raise StrideOverflowError for global row ``k`` (numbered over
    ``arrays`` in order), naming the array, the particle and its count."""
    a, i = locate(counts, k)
    raise StrideOverflowError(
        'particle %d of array %r has %d neighbours, more than the '
        'row stride %d: particles are clustering; reduce the time '
        'step or raise --ppe-stride'
        % (i, arrays[a].name, arrays[a].ppe_nnz[i], S))


def strided_rows(arrays, S):
    """The strided rows of the real particles of ``arrays``, concatenated:
    ``(col, val, nnz, diag, counts)`` with ``S`` slots per row in ``col``
    (global column numbers written by the equations: ``prow``)
    and ``val``. Raises StrideOverflowError when a particle has more
    neighbours than the stride holds."""
    counts = [pa.get_number_of_particles(real=True) for pa in arrays]
    nnz = np.concatenate([pa.ppe_nnz[:n] for pa, n in zip(arrays, counts)])
    if len(nnz) and nnz.max() > S:
        overflow(arrays, counts, int(np.argmax(nnz)), S)
    col = np.concatenate([pa.ppe_col[:n * S] for pa, n in zip(arrays, counts)])
    val = np.concatenate([pa.ppe_val[:n * S] for pa, n in zip(arrays, counts)])
    diag = np.concatenate([pa.ppe_diag[:n] for pa, n in zip(arrays, counts)])
    return col, val, nnz, diag, counts


def gather_rows(arrays, S):
    """Strided rows of the real particles of ``arrays`` as COO triplets.

    Returns ``(rows, cols, vals, diag, counts)``; row numbers follow the
    order of ``arrays`` (see :func:`strided_rows`).
    """
    col, val, nnz, diag, counts = strided_rows(arrays, S)
    N = len(diag)
    mask = np.arange(S)[None, :] < nnz[:, None]
    rows = np.repeat(np.arange(N), nnz)
    return (rows, col.reshape(N, S)[mask], val.reshape(N, S)[mask], diag,
            counts)


def gather_on_ranks(arrays, S, ranks):
    """:func:`gather_rows` on several ranks (columns as int64): a stride
    overflow on any rank stops every rank (parallel.Ranks.agree)."""
    error = out = None
    try:
        out = gather_rows(arrays, S)
    except StrideOverflowError as e:
        error = e
    ranks.agree(error)
    rows, cols, vals, diag, counts = out
    return rows, cols.astype(np.int64), vals, diag, counts


class PPESystem:
    """Assemble and solve the PPE of the given particle arrays each step."""

    def __init__(self, solver='iccg', tol=1e-6, maxiter=2000, stride=64,
                 clamp_negative=False, order='rcm', reuse=0, dim=2):
        if order not in ('rcm', 'particles'):
            raise ValueError('PPE order must be rcm or particles, not %r'
                             % (order,))
        self.reorder = order == 'rcm'
        # the unknowns are labelled by their particle (global row), so that
        # an AMG hierarchy can follow them from one step to the next
        self.solver = get_solver(solver, tol=tol, maxiter=maxiter,
                                 ordered=self.reorder, reuse=reuse,
                                 dim=dim)
        # on several ranks: petsc_system.PETScCG, made at the first solve
        self.distributed = None
        self.tol, self.maxiter = float(tol), int(maxiter)
        self.stride = int(stride)
        self.clamp_negative = bool(clamp_negative)
        self.history = []      # one row per solve, see `stats`
        self.last_matrix = None
        self.pinned = 0        # particles made p = 0 to hold a free piece

    def assemble(self, arrays):
        """Return ``(A, b, rows, counts)`` for the real particles: A in CSR
        with sorted columns, built in compiled code straight from the
        strided rows (:func:`isph_bingham._assembly.assemble_rows`), its
        unknowns in reverse Cuthill-McKee order (``order='rcm'``) or in
        particle order; ``rows[k]`` is the global row (particle) of
        unknown k."""
        S = self.stride
        counts = [pa.get_number_of_particles(real=True) for pa in arrays]
        blocks = [(pa.ppe_col[:n * S], pa.ppe_val[:n * S], pa.ppe_nnz[:n],
                   pa.ppe_diag[:n], pa.ppe_rhs[:n], pa.surf[:n])
                  for pa, n in zip(arrays, counts)]
        ip, ix, data, b, rows, over = assemble_rows(blocks, S, self.reorder)
        if over >= 0:
            overflow(arrays, counts, over, S)
        while ip is None:
            # pieces of the unknowns held by nothing (a few particles
            # squeezed together in a splash, none flagged as surface): one
            # particle of each becomes a free-surface (p = 0) row; each
            # pass removes unknowns, so this ends (after one pass, as a
            # pinned particle holds the rest of its piece)
            self.pinned += len(rows)
            for g in rows:
                a, i = locate(counts, g)
                arrays[a].surf[i] = 1.0
            ip, ix, data, b, rows, over = assemble_rows(blocks, S,
                                                        self.reorder)
        nu = len(b)
        A = sp.csr_matrix((data, ix, ip), shape=(nu, nu))
        A.has_canonical_format = True       # sorted, repeats summed
        return A, b, rows, counts

    def solve(self, arrays, t=0.0, dt=0.0, ranks=None):
        """Assemble, solve and write ``p`` on every array (ghosts included;
        on several ranks, :class:`parallel.Ranks` ``ranks``, the remote
        copies too)."""
        if ranks is not None:
            return self.solve_on_ranks(arrays, t, dt, ranks)
        t0 = time.perf_counter()
        A, b, rows, counts = self.assemble(arrays)
        t1 = time.perf_counter()
        p_old = np.concatenate([pa.p[:n] for pa, n in zip(arrays, counts)])
        p = np.zeros(len(p_old))
        info = None
        if len(b):
            x, info = self.solver.solve(A, b, p_old[rows], labels=rows)
            p[rows] = x
        if self.clamp_negative:
            np.maximum(p, 0.0, out=p)
        start = 0
        for pa, n in zip(arrays, counts):
            pa.p[:n] = p[start:start + n]
            if pa.get_number_of_particles() > n:
                # periodic ghosts: their particle's new pressure (pid
                # is the index of the particle a ghost copies)
                pw = whole(pa, 'p')
                pw[n:] = pw[whole(pa, 'pid')[n:]]
            start += n
        self.last_matrix = (A, b)
        self.history.append((
            t, dt, len(b), info.iterations if info else 0,
            info.residual if info else 0.0, t1 - t0,
            info.setup_time if info else 0.0,
            info.solve_time if info else 0.0))
        return info

    def rows_on_ranks(self, arrays, ranks):
        """This rank's block of the distributed PPE: ``(indptr, cols,
        vals, b, counts)`` over the local particles of ``arrays`` in
        order (global rows ``ranks.members_start`` on), global columns.

        The serial reduction, without renumbering: a Dirichlet row (``surf
        = 1``, or no neighbour in the PPE) is an identity row with zero
        source, the other rows drop their Dirichlet columns and those
        outside the PPE (dummy walls), so the matrix stays symmetric. A
        column's flag is its owner's: the flags and diagonals are first
        sent again to the remote copies.
        """
        S = self.stride
        ranks.refresh(arrays, ['surf', 'ppe_diag'])
        r, c, v, diag, counts = gather_on_ranks(arrays, S, ranks)
        v = -v
        rhs = np.concatenate([pa.ppe_rhs[:n] for pa, n in zip(arrays, counts)])
        surf = np.concatenate([pa.surf[:n] for pa, n in zip(arrays, counts)])
        known_row = (surf >= 0.5) | (diag <= 0.0)
        N = len(diag)
        # a column's flag, local or remote, by its global row
        found, at = seen(arrays, c)
        known = (whole_of(arrays, 'surf') >= 0.5) | \
            (whole_of(arrays, 'ppe_diag') <= 0.0)
        inside = (c >= 0) & (c < ranks.members_total)
        keep = inside & found & ~known[at] & ~known_row[r]
        start = ranks.members_start
        rows = np.concatenate([r[keep], np.arange(N)])
        cols = np.concatenate([c[keep], start + np.arange(N)])
        vals = np.concatenate([v[keep], np.where(known_row, 1.0, diag)])
        b = np.where(known_row, 0.0, rhs)
        # a closed domain (no Dirichlet row on any rank): p = 0 at the
        # first row, as in the serial reduction
        if ranks.sum(int(known_row.sum())) == 0 and ranks.rank == 0 and N:
            pin = (rows == 0) | (cols == start)
            rows, cols, vals = rows[~pin], cols[~pin], vals[~pin]
            rows = np.append(rows, 0)
            cols = np.append(cols, start)
            vals = np.append(vals, 1.0)
            b[0] = 0.0
        A = sp.csr_matrix((vals, (rows, cols)),
                          shape=(N, ranks.members_total))
        A.sum_duplicates()
        A.sort_indices()
        return A.indptr, A.indices, A.data, b, counts

    def solve_on_ranks(self, arrays, t, dt, ranks):
        """:meth:`solve` on several ranks: this rank's rows, PETSc's CG
        with AMG (:mod:`petsc_system`), ``p`` on the local particles and
        then, from their owners, on the remote copies."""
        if self.distributed is None:
            from .petsc_system import PETScCG
            self.distributed = PETScCG(ranks.comm, tol=self.tol,
                                       maxiter=self.maxiter)
        t0 = time.perf_counter()
        indptr, cols, vals, b, counts = self.rows_on_ranks(arrays, ranks)
        t1 = time.perf_counter()
        p_old = np.concatenate([pa.p[:n] for pa, n in zip(arrays, counts)])
        p, info = self.distributed.solve(
            ranks.members_start, ranks.members_total, indptr, cols, vals,
            b, p_old)
        if self.clamp_negative:
            np.maximum(p, 0.0, out=p)
        start = 0
        for pa, n in zip(arrays, counts):
            pa.p[:n] = p[start:start + n]
            start += n
        ranks.refresh(arrays, ['p'])
        self.history.append((t, dt, ranks.members_total, info.iterations,
                             info.residual, t1 - t0, info.setup_time,
                             info.solve_time))
        return info

    def stats(self):
        """Per-solve history as a dict of lists (JSON-ready)."""
        keys = ('t', 'dt', 'unknowns', 'iterations', 'residual',
                'assembly_time', 'setup_time', 'solve_time')
        cols = list(zip(*self.history)) if self.history else [[]] * len(keys)
        return {k: list(map(float, c)) for k, c in zip(keys, cols)}

    def summary(self):
        """The solves of this run in a few numbers ({} before any)."""
        if not self.history:
            return {}
        s = self.stats()
        it = np.array(s['iterations'])
        out = describe(self.distributed or self.solver)
        out.update(solves=len(it), iterations_mean=float(it.mean()),
                   iterations_max=int(it.max()),
                   residual_max=float(np.max(s['residual'])),
                   unknowns_mean=float(np.mean(s['unknowns'])),
                   dt_min=float(np.min(s['dt'])),
                   dt_max=float(np.max(s['dt'])),
                   free_pieces_pinned=int(self.pinned),
                   assembly_time=float(np.sum(s['assembly_time'])),
                   setup_time=float(np.sum(s['setup_time'])),
                   solve_time=float(np.sum(s['solve_time'])))
        return out
