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
                      pcg_eisenstat, pcg_ic0, relative_residual_csr)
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
    if sp.isspmatrix_csr(A) and A.has_canonical_format:
        A, arrays = compiled_csr(A)
        return relative_residual_csr(
            A.shape[0], *arrays, np.ascontiguousarray(b, dtype=np.float64),
            np.ascontiguousarray(x, dtype=np.float64))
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

    def prepare(self, A, labels=None):
        """Set up for ``A``, whose unknown k is the thing ``labels[k]``
        (a particle; None: unknown). Solvers that keep work from one matrix
        to the next (:class:`AMGCG`) use the labels to match unknowns;
        the rest set up anew."""
        self.setup(A)

    def _solve(self, b, x0):
        raise NotImplementedError

    def renew(self):
        """After a failed solve: set up in full if the set-up was carried
        over from an earlier matrix, and say so (then the solves are
        repeated); False for the solvers that always set up in full."""
        return False

    def observe(self, iterations):
        """The iterations of the columns just solved (a reusing solver
        judges its kept set-up by them)."""

    def solve(self, A, b, x0=None, labels=None):
        """Set up for ``A`` and solve; returns (x, SolveInfo)."""
        return self.solve_columns(A, [b], [x0], labels=labels)[0]

    def solve_columns(self, A, bs, x0s, labels=None):
        """Set up for ``A`` once and solve for each right-hand side of
        ``bs`` (initial guesses ``x0s``, None for zero); [(x, SolveInfo)].
        Each column is solved exactly as alone. ``labels``: see
        :meth:`prepare`."""
        bs = [np.asarray(b, dtype=float) for b in bs]
        x0s = [np.zeros_like(b) if x0 is None else np.asarray(x0, dtype=float)
               for b, x0 in zip(bs, x0s)]
        t0 = time.perf_counter()
        self.prepare(A, labels)
        setup = time.perf_counter() - t0
        name = getattr(self, 'chosen', self).name    # auto: the one it chose

        def one(k):
            t1 = time.perf_counter()
            x, its, ok = self._solve(bs[k], x0s[k])
            return x, its, ok, time.perf_counter() - t1

        def all_columns():
            return [one(k) for k in range(len(bs))]
        runs = all_columns()
        if not all(r[2] for r in runs) and self.renew():
            t0 = time.perf_counter()
            self.prepare(A, labels)
            setup += time.perf_counter() - t0
            runs = all_columns()
        self.observe([r[1] for r in runs])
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

    Reuse (``reuse`` > 0, given ``labels``): the coarse grids and the
    interpolation P of a full set-up are kept for up to ``reuse`` further
    matrices, while the particles move little from step to step; each new
    matrix gets only its Galerkin products P^T A P and smoothers. P's
    rows follow the unknowns by label: an unknown new to the system gets
    no coarse correction (the smoother alone), and coarse points left with
    no fine point are dropped. The hierarchy is set up anew after
    ``reuse`` matrices, when the CG iterations grow past ``growth`` times
    those after the last full set-up, when more than ``unmatched`` of the
    unknowns are new, and, with the solve then repeated, when a reused
    hierarchy does not converge (benchmarks/amg_reuse.py).
    """
    name = 'amg'
    growth = 1.5
    unmatched = 0.05
    #: direct interpolation (from the strong C-neighbours only): on the 3D
    #: PPE and viscous matrices of about 1e5 unknowns (50-55 entries a row)
    #: pyamg's classical interpolation costs 4-7x its set-up time for one
    #: CG iteration less; on the 2D PPE the iterations are the same
    #: (benchmarks/amg_interpolation.py)
    interpolation = 'direct'

    def __init__(self, tol=1e-6, maxiter=2000, ordered=False, reuse=0):
        super().__init__(tol, maxiter, ordered)
        self.reuse = int(reuse)
        self._kept = None            # (labels per level, P per level)
        self._age = 0
        self.setups = 0              # full set-ups done
        self.reuses = 0              # set-ups from a kept hierarchy

    def setup(self, A):
        try:
            import pyamg
        except ImportError:
            raise PPESolverError('amg needs pyamg: pip install pyamg')
        self.A = A
        ml = pyamg.ruge_stuben_solver(sp.csr_matrix(A),
                                      interpolation=self.interpolation)
        self._use(ml)
        self.setups += 1
        self._age = 0
        self._fresh_its = None
        return ml

    def _use(self, ml):
        self._ml = ml
        self._M = ml.aspreconditioner(cycle='V')

    def prepare(self, A, labels=None):
        if self.reuse <= 0 or labels is None:
            self.setup(A)
            return
        if self._kept is not None and self._age < self.reuse and \
                self._from_kept(A, labels):
            return
        ml = self.setup(A)
        lab = [np.asarray(labels)]
        for lv in ml.levels[:-1]:
            lab.append(lab[-1][np.flatnonzero(lv.splitting)])
        self._kept = (lab, [sp.csr_matrix(lv.P) for lv in ml.levels[:-1]])

    def _from_kept(self, A, labels):
        """Set up from the kept coarse grids and P; False where too many
        unknowns are new or no coarse level is left."""
        from pyamg.multilevel import MultilevelSolver
        from pyamg.relaxation.smoothing import change_smoothers
        lab, Ps = self._kept
        labels = np.asarray(labels)
        where = np.full(max(lab[0].max(initial=-1), labels.max(initial=-1))
                        + 1, -1)
        where[lab[0]] = np.arange(len(lab[0]))
        idx = where[labels]
        if np.count_nonzero(idx < 0) > self.unmatched * len(idx):
            return False
        levels = [MultilevelSolver.Level()]
        levels[0].A = sp.csr_matrix(A)
        for P in Ps:
            # a row of zeros at the end stands for the unknowns P lacks
            rows = np.where(idx >= 0, idx, P.shape[0])
            Pn = sp.vstack([P, sp.csr_matrix((1, P.shape[1]))],
                           format='csr')[rows]
            keep = np.flatnonzero(Pn.getnnz(axis=0) > 0)
            if len(keep) == 0:
                break
            Pn = Pn[:, keep].tocsr()
            levels[-1].P, levels[-1].R = Pn, Pn.T.tocsr()
            levels.append(MultilevelSolver.Level())
            levels[-1].A = (levels[-2].R @ levels[-2].A @ Pn).tocsr()
            idx = keep
        if len(levels) < 2:
            return False
        ml = MultilevelSolver(levels)
        change_smoothers(ml, ('gauss_seidel', {'sweep': 'symmetric'}),
                         ('gauss_seidel', {'sweep': 'symmetric'}))
        self.A = A
        self._use(ml)
        self._age += 1
        self.reuses += 1
        return True

    def _solve(self, b, x0):
        return pcg(self.A, b, x0, lambda r: self._M @ r, self.tol,
                   self.maxiter)

    def renew(self):
        if not self._age:
            return False
        self._age = self.reuse               # the next prepare is full
        return True

    def observe(self, iterations):
        its = max(iterations)
        if self._age == 0:
            if self._fresh_its is None:
                self._fresh_its = max(its, 1)
        elif its > self.growth * self._fresh_its:
            self._age = self.reuse           # set up in full next time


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
    from there on: on the dam-break PPE, MDIC-CG (omega 0.995) is the
    fastest up to 29 409 unknowns and AMG from 98 574 (docs/performance.md,
    "PPE solvers: scaling with the number of unknowns"). In 3D a row has
    about 2.5 times the entries, which makes an AMG V-cycle dearer, and
    MDIC-CG's iterations grow more slowly with the unknowns (as N^(1/3),
    against N^(1/2) in 2D): on the slump flow's own PPE and viscous
    systems MDIC-CG was the faster at every size charted, up to 1e6
    unknowns, where the two come close on the viscous step
    (benchmarks/solver_crossover_3d.py, docs/performance.md), so in 3D
    AMG is taken only beyond the chart, from 1e6 unknowns."""
    name = 'auto'
    #: unknowns from which AMG is taken, by dimension
    switches = {1: 50000, 2: 50000, 3: 1000000}

    switch = switches[2]          # get_solver sets it from the dimension

    def __init__(self, tol=1e-6, maxiter=2000, ordered=False, reuse=0):
        super().__init__(tol, maxiter, ordered)
        self.reuse = int(reuse)
        self.chosen = None

    def prepare(self, A, labels=None):
        cls = AMGCG if A.shape[0] >= self.switch else MDICCG
        if type(self.chosen) is not cls:     # kept while it stays chosen
            self.chosen = cls(tol=self.tol, maxiter=self.maxiter,
                              ordered=self.ordered)
            if cls is AMGCG:
                self.chosen.reuse = self.reuse
        self.chosen.prepare(A, labels)
        self.A = A

    def setup(self, A):
        self.prepare(A)

    def renew(self):
        return self.chosen.renew()

    def observe(self, iterations):
        self.chosen.observe(iterations)

    def _solve(self, b, x0):
        return self.chosen._solve(b, x0)


SOLVERS = {cls.name: cls for cls in (ICCG, MICCG, MDICCG, JacobiCG, AMGCG,
                                      Direct, Auto)}


def describe(solver):
    """What a solver is, for a summary: its name, the one it used last
    (auto's choice) and, for AMG, its full and kept set-ups."""
    used = getattr(solver, 'chosen', None) or solver
    out = dict(solver=solver.name, solver_used_last=used.name)
    if hasattr(used, 'setups'):
        out.update(amg_setups=used.setups, amg_reuses=used.reuses)
    return out


def get_solver(name, tol=1e-6, maxiter=2000, ordered=False, reuse=0,
               dim=2):
    """Solver instance by registry name; unknown names are a ValueError.
    ``ordered``: the matrices will come in a bandwidth-reducing order;
    ``reuse``: matrices an AMG hierarchy may serve after its set-up
    (:class:`AMGCG`; the other solvers set up anew for each); ``dim``: of
    the particles whose system it solves (:class:`Auto`'s switch)."""
    try:
        cls = SOLVERS[name]
    except KeyError:
        raise ValueError('unknown PPE solver %r; choose one of %s'
                         % (name, ', '.join(sorted(SOLVERS))))
    solver = cls(tol=tol, maxiter=maxiter, ordered=ordered)
    if cls is Auto:
        solver.switch = Auto.switches[dim]
    if hasattr(solver, 'reuse'):
        solver.reuse = int(reuse)
    return solver
