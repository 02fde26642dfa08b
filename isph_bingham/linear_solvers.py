"""Solvers for the symmetric positive definite PPE system ``A p = b``.

A solver is picked by name from :data:`SOLVERS` (``iccg`` is the paper's).
Every solver returns the same :class:`SolveInfo` with the relative residual
``||b - A x|| / ||b||`` computed here, not by the backend, and raises
:class:`PPESolverError` when it does not reach the tolerance.

Optional back-ends (pyamg) are imported only when their solver is used.
"""
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._assembly import permute, rcm_order
from ._krylov import (FactorizationError, ichol0, lower_triangle, mdic, mic0,
                      pcg_eisenstat, pcg_ic0)
from .errors import PPESolverError


@dataclass
class SolveInfo:
    """What one solve did: iterations, relative residual and seconds."""
    solver: str
    iterations: int
    residual: float
    setup_time: float
    solve_time: float
    n: int


def relative_residual(A, x, b):
    """||b - A x|| / ||b|| (0 when b = 0 and x solves it)."""
    nb = np.linalg.norm(b)
    r = np.linalg.norm(b - A @ x)
    return r / nb if nb > 0 else r


def pcg(A, b, x0, apply_prec, tol, maxiter):
    """Preconditioned conjugate gradients; returns (x, iterations, converged).

    The stopping test is on the true relative residual definition used by
    every solver here, ``||r|| <= tol ||b||``.
    """
    x = np.array(x0, dtype=float, copy=True)
    r = b - A @ x
    nb = np.linalg.norm(b)
    if nb == 0.0:
        return np.zeros_like(b), 0, True
    target = tol * nb
    if np.linalg.norm(r) <= target:
        return x, 0, True
    z = apply_prec(r)
    p = z.copy()
    rz = r @ z
    for it in range(1, maxiter + 1):
        Ap = A @ p
        pAp = p @ Ap
        if not pAp > 0.0:
            return x, it, False
        alpha = rz / pAp
        x += alpha * p
        r -= alpha * Ap
        if np.linalg.norm(r) <= target:
            return x, it, True
        z = apply_prec(r)
        rz_new = r @ z
        p *= rz_new / rz
        p += z
        rz = rz_new
    return x, maxiter, False


def compiled_csr(A):
    """``(A, (indptr, indices, data))``: A in canonical CSR (sorted, no
    repeated columns) and its arrays as int32, int32, float64 for the
    compiled loops; no copies for the PPE's own matrix, which is built
    that way."""
    if not (sp.isspmatrix_csr(A) and A.has_canonical_format):
        A = sp.csr_matrix(A)
        A.sum_duplicates()
    return A, (A.indptr.astype(np.int32, copy=False),
               A.indices.astype(np.int32, copy=False),
               np.ascontiguousarray(A.data, dtype=np.float64))


class LinearSolver:
    """Base class: ``setup(A)`` once per matrix, then ``solve(b, x0)``."""
    name = 'base'

    def __init__(self, tol=1e-6, maxiter=2000, ordered=False):
        self.tol = float(tol)
        self.maxiter = int(maxiter)
        # the caller has already put the unknowns in a bandwidth-reducing
        # order (the PPE does, see ppe.PPESystem): do not reorder again
        self.ordered = bool(ordered)
        self.A = None

    def setup(self, A):
        self.A = A

    def _solve(self, b, x0):
        raise NotImplementedError

    def solve(self, A, b, x0=None):
        """Set up for ``A`` and solve; returns (x, SolveInfo)."""
        return self.solve_columns(A, [b], [x0])[0]

    def solve_columns(self, A, bs, x0s, pool=None):
        """Set up for ``A`` once and solve for each right-hand side of
        ``bs`` (initial guesses ``x0s``, None for zero); [(x, SolveInfo)].
        With a ``pool`` (concurrent.futures executor) the solves run in its
        threads: the compiled Krylov loops release the GIL, and each column
        is solved exactly as alone (the same results to the bit)."""
        bs = [np.asarray(b, dtype=float) for b in bs]
        x0s = [np.zeros_like(b) if x0 is None else np.asarray(x0, dtype=float)
               for b, x0 in zip(bs, x0s)]
        t0 = time.perf_counter()
        self.setup(A)
        setup = time.perf_counter() - t0
        name = getattr(self, 'chosen', self).name    # auto: the one it chose

        def one(k):
            t1 = time.perf_counter()
            x, its, ok = self._solve(bs[k], x0s[k])
            return x, its, ok, time.perf_counter() - t1
        runs = list(pool.map(one, range(len(bs)))) if pool is not None \
            else [one(k) for k in range(len(bs))]
        out = []
        for b, (x, its, ok, dt) in zip(bs, runs):
            res = relative_residual(A, x, b)
            info = SolveInfo(name, its, float(res), setup, dt, len(b))
            if not ok or not np.isfinite(res) or \
                    res > max(self.tol, 1e-12) * 10:
                raise PPESolverError(
                    '%s did not converge: relative residual %.3e after %d '
                    'iterations (tolerance %.1e, %d unknowns)'
                    % (name, res, its, self.tol, len(b)), info=info)
            out.append((x, info))
            setup = 0.0             # counted once, with the first column
        return out


class ICCG(LinearSolver):
    """CG preconditioned by IC(0), the paper's solver.

    If IC(0) breaks down (a non-positive pivot, e.g. two particles that
    coincide give two equal rows), the factorisation is retried on
    ``A + s diag(A)`` for s = 1e-3, 1e-2, 1e-1 (Manteuffel's shifted
    incomplete Cholesky); CG still solves the unshifted system.
    """
    name = 'iccg'
    shifts = (0.0, 1e-3, 1e-2, 1e-1)
    omega = None            # MIC(0) relaxation; None: plain IC(0)

    def _factor(self, n, lower, shift):
        """L of A + shift diag(A): IC(0) from the lower triangle ``lower``
        of A, or, with ``omega``, MIC(0) from all of A."""
        if self.omega is not None:
            return mic0(n, *self._a, self._ip, self._ix, self.omega, shift)
        if shift:                          # (ichol0 works on its own copy)
            lower = lower.copy()
            lower[self._ip[1:] - 1] *= 1.0 + shift
        return ichol0(n, self._ip, self._ix, lower)

    def setup(self, A):
        self.A, self._a = compiled_csr(A)
        self._ip, self._ix, lower = lower_triangle(A.shape[0], *self._a)
        self.shift = None
        for s in self.shifts:
            try:
                self._L = self._factor(A.shape[0], lower, s)
                self.shift = s
                return
            except FactorizationError as e:
                err = e
        raise PPESolverError('iccg: incomplete Cholesky failed: %s' % err)

    def _solve(self, b, x0):
        # the loop of pcg() in compiled code (same algorithm and test)
        x = np.array(x0, dtype=np.float64, copy=True)
        its, ok = pcg_ic0(len(b), *self._a, self._ip, self._ix, self._L,
                          np.ascontiguousarray(b, dtype=np.float64), x,
                          self.tol, self.maxiter)
        return x, its, ok


class MICCG(ICCG):
    """CG preconditioned by modified incomplete Cholesky, MIC(0)
    (Gustafsson 1978): the fill-in IC(0) drops is taken off the pivot
    (times ``omega``), which keeps the row sums of the factorisation. On
    a 5-point Poisson matrix that roughly halves the CG iterations (tested
    at 2500 unknowns). On the dam-break PPE it saves 10-15 % of them in
    particle order and about half in reverse Cuthill-McKee order
    (benchmarks/ppe_scaling.py); there MDIC-CG is still faster, so
    ``auto`` does not use it. Same shifted retries as :class:`ICCG`."""
    name = 'miccg'
    omega = 0.95


class MDICCG(LinearSolver):
    """CG preconditioned by modified diagonal incomplete Cholesky (MDIC),
    applied with Eisenstat's trick, on the matrix reordered by reverse
    Cuthill-McKee (``_assembly.rcm_order``).

    M = (D + L) D^-1 (D + L^T) keeps A's own off-diagonals (L is A's strict
    lower part); only the diagonal D is computed, with ``omega`` of the
    dropped fill taken off it as in MIC(0). Eisenstat's trick then makes a
    preconditioned product cost two triangular sweeps over A, where ICCG
    needs a product with A and two sweeps over its factor. The ordering
    matters: in the particle order (fluid first, then the wall particles)
    MDIC needs about 1.4x IC(0)'s iterations, after reverse Cuthill-McKee
    about as many (55 against 61-67 on a dam-break PPE of 10 115 unknowns
    at omega = 0.97). omega = 0.995 was the best of 0.95 ... 1 in the dam
    break (mean iterations per step at 5000 / 1e4 unknowns: 42 / - at
    0.95, 38 / 51 at 0.97, 31 / 38 at 0.995, 32 / 37 at 0.999, 40 / - at
    1; at 1 the pivots of rows with zero row sum vanish). Needs a
    symmetric A (the PPE's). Breakdown (a pivot <= 0) is retried with plain
    DIC and then with shifts, as in :class:`ICCG`.
    """
    name = 'mdiccg'
    omega = 0.995
    retries = ((None, 0.0), (0.0, 0.0), (0.0, 1e-2), (0.0, 1e-1))

    def setup(self, A):
        A, a = compiled_csr(A)
        self.A = A
        n = A.shape[0]
        if self.ordered:
            self._order, self._a = None, a
        else:
            self._order = rcm_order(n, a[0], a[1])
            self._a = permute(n, *a, self._order)
        for omega, shift in self.retries:
            try:
                self._dpos, self._d = mdic(
                    n, *self._a, self.omega if omega is None else omega,
                    shift)
                return
            except FactorizationError as e:
                err = e
        raise PPESolverError('mdiccg: diagonal factorisation failed: %s'
                             % err)

    def _solve(self, b, x0):
        o = self._order                    # None: A is in its own order
        xp = np.array(x0 if o is None else x0[o], dtype=np.float64)
        bp = np.ascontiguousarray(b if o is None else b[o], dtype=np.float64)
        its, ok = pcg_eisenstat(len(b), *self._a, self._dpos, self._d, bp,
                                xp, self.tol, self.maxiter)
        if o is None:
            return xp, its, ok
        x = np.empty_like(xp)
        x[o] = xp
        return x, its, ok


class JacobiCG(LinearSolver):
    """CG with the diagonal (Jacobi) preconditioner; the plain baseline."""
    name = 'cg'

    def setup(self, A):
        self.A = A
        self._dinv = 1.0 / A.diagonal()

    def _solve(self, b, x0):
        return pcg(self.A, b, x0, lambda r: self._dinv * r, self.tol,
                   self.maxiter)


class AMGCG(LinearSolver):
    """CG preconditioned by one classical (Ruge-Stuben) AMG V-cycle (pyamg).

    Classical AMG, not smoothed aggregation: the PPE matrix is an M-matrix
    (positive diagonal, non-positive off-diagonals), for which Ruge-Stuben
    coarsening is made. On the dam-break PPE from 1e3 to 2e5 unknowns it
    takes 5 CG iterations at every size (benchmarks/ppe_scaling.py);
    smoothed aggregation, this class up to commit 313285a, took 10 to 20
    there (the same script at that commit).
    """
    name = 'amg'

    def setup(self, A):
        try:
            import pyamg
        except ImportError:
            raise PPESolverError('amg needs pyamg: pip install pyamg')
        self.A = A
        self._ml = pyamg.ruge_stuben_solver(sp.csr_matrix(A))
        self._M = self._ml.aspreconditioner(cycle='V')

    def _solve(self, b, x0):
        return pcg(self.A, b, x0, lambda r: self._M @ r, self.tol,
                   self.maxiter)


class Direct(LinearSolver):
    """Sparse LU (SuperLU) with a symmetric ordering; exact up to round-off."""
    name = 'direct'

    def setup(self, A):
        from scipy.sparse.linalg import splu
        self.A = A
        self._lu = splu(A.tocsc(), permc_spec='MMD_AT_PLUS_A',
                        options=dict(SymmetricMode=True))

    def _solve(self, b, x0):
        return self._lu.solve(b), 1, True


class Auto(LinearSolver):
    """The default, chosen by measurement (benchmarks/ppe_scaling.py,
    benchmarks/results/ppe_scaling.json, matrices in reverse Cuthill-McKee
    order as a run gives them): MDIC-CG below ``switch`` unknowns, AMG-CG
    from there on. In two runs MDIC-CG (omega 0.995) was the fastest from
    974 to 29 409 unknowns, the two were about equal at 98 574 (AMG 2.3
    and 2.6, MDIC-CG 2.5 and 2.6 us per unknown) and AMG clearly faster at
    195 006 (3.1-3.3 against 5.2-5.4). With omega 0.97, MIC(0)-CG had been
    faster at 29 409; at 0.995 it is not (1.65-1.75 against 1.46-1.55)."""
    name = 'auto'
    switch = 50000

    def setup(self, A):
        cls = AMGCG if A.shape[0] >= self.switch else MDICCG
        self.chosen = cls(tol=self.tol, maxiter=self.maxiter,
                          ordered=self.ordered)
        self.chosen.setup(A)
        self.A = A

    def _solve(self, b, x0):
        return self.chosen._solve(b, x0)


SOLVERS = {cls.name: cls for cls in (ICCG, MICCG, MDICCG, JacobiCG, AMGCG,
                                      Direct, Auto)}


def get_solver(name, tol=1e-6, maxiter=2000, ordered=False):
    """Solver instance by registry name; unknown names are a ValueError.
    ``ordered``: the matrices will come in a bandwidth-reducing order."""
    try:
        cls = SOLVERS[name]
    except KeyError:
        raise ValueError('unknown PPE solver %r; choose one of %s'
                         % (name, ', '.join(sorted(SOLVERS))))
    return cls(tol=tol, maxiter=maxiter, ordered=ordered)
