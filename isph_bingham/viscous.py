"""The semi-implicit viscous step: ``(I - dt L_eta) u* = u + dt g``.

:class:`equations.ViscousRows` writes, for every real fluid particle, the
coefficients of Morris' variable-viscosity Laplacian (eta_eff lagged from
the current velocities) into the strided PPE storage; here they are
gathered into one sparse matrix, solid neighbours entering with their
no-slip ghost velocity as known values, and each velocity component is
solved for by a solver of :mod:`linear_solvers`. The matrix ``I + dt C``
is SPD and well conditioned.
"""
import numpy as np
import scipy.sparse as sp

from .linear_solvers import describe, get_solver
from ._assembly import viscous_rows
from .ppe import (gather_on_ranks, gather_rows, overflow, seen, whole,
                  whole_of)


def velocities(pa):
    """(n, 3) velocities of the real particles of ``pa``."""
    n = pa.get_number_of_particles(real=True)
    return np.column_stack([pa.u[:n], pa.v[:n], pa.w[:n]])


class ViscousSystem:
    """Assemble and solve the implicit viscous update of the fluids."""

    def __init__(self, solver='iccg', tol=1e-8, maxiter=500, stride=64,
                 pressure_load=True, coupled=False, reuse=0, dim=2):
        self.pressure_load = bool(pressure_load)
        # coupled: the rows of eq.StressRows, one solve for all components
        self.coupled = bool(coupled)
        # the unknowns are the fluid particles (and their components) in
        # array order, which labels them from step to step for a kept AMG
        # hierarchy (``reuse``, linear_solvers.AMGCG)
        self.solver = get_solver(solver, tol=tol, maxiter=maxiter,
                                 reuse=reuse, dim=dim)
        self.stride = int(stride)
        self.tol, self.maxiter = float(tol), int(maxiter)
        # on several ranks: petsc_system.PETScCG, made at the first solve
        self.distributed = None
        self.history = []
        self.setup_time = self.solve_time = 0.0     # summed over the run
        # viscous solves per step (the Picard iteration of the viscosity)
        self.passes = []
        # the velocity components share the matrix: one set-up, then one
        # solve after another, in the main thread: with --openmp the
        # equations' loops already hold every core, and columns solved in
        # threads beside them measured slower (docs/performance.md, "The
        # main job", the run against a baseline)

    def solve(self, fluids, solids, dt, dim, ranks=None):
        """Solve for the fluids' new velocities and leave the viscous
        acceleration in ``au, av, aw``; returns the solution w, (n, 3),
        the velocities at the end of the step as far as this solve knows
        them (with the last pressure acceleration's part). On several
        ranks (:class:`parallel.Ranks` ``ranks``) each rank's rows go to
        PETSc (:meth:`_solve_on_ranks`)."""
        counts = [f.get_number_of_particles(real=True) for f in fluids]
        un = np.concatenate([velocities(f) for f in fluids])
        acc = np.concatenate([np.column_stack([f.au[:n], f.av[:n], f.aw[:n]])
                              for f, n in zip(fluids, counts)])
        if self.pressure_load:
            # the last step's pressure acceleration joins the load and is
            # taken off again after the solve (incremental projection)
            ap = np.concatenate([f.ap.reshape(-1, 3)[:n]
                                 for f, n in zip(fluids, counts)])
            acc = acc + ap
        rhs = un + dt * acc
        new = rhs.copy()          # components beyond dim keep the load
        if ranks is not None:
            its = self._solve_on_ranks(fluids, solids, dt, dim, ranks, un,
                                       rhs, new)
        else:
            ghost = np.concatenate(
                [velocities(s) for s in solids] or [np.zeros((0, 3))])
            if self.coupled:
                rows, cols, vals, diag, counts = gather_rows(fluids,
                                                             self.stride)
                its = self._solve_coupled(fluids, counts, rows, cols, vals,
                                          ghost, dt, dim, un, rhs, new)
            else:
                its = self._solve_components(fluids, counts, ghost, dt, dim,
                                             un, rhs, new)
        # u* leaves the last pressure acceleration's part to the projection
        ustar = new - dt * ap if self.pressure_load else new
        self.history.append(its)
        start = 0
        for f, n in zip(fluids, counts):
            a = (ustar[start:start + n] - un[start:start + n]) / dt
            f.au[:n], f.av[:n], f.aw[:n] = a[:, 0], a[:, 1], a[:, 2]
            start += n
        return new

    def _solve_on_ranks(self, fluids, solids, dt, dim, ranks, un, rhs, new):
        """The components' solves of :meth:`_solve_components` on several
        ranks, in the pressure system's numbering (``prow``,
        parallel.Ranks.number): this rank's rows of that system are its
        fluid particles, then its boundary particles, which here get
        identity rows (zero load) so that the matrix keeps the PPE's row
        blocks. A solid column, local or remote, enters the load with its
        no-slip ghost velocity (whose group runs on the remote copies
        too), as in the serial solve."""
        if self.distributed is None:
            from .petsc_system import PETScCG
            self.distributed = PETScCG(ranks.comm, tol=self.tol,
                                       maxiter=self.maxiter)
        r, c, v, diag, counts = gather_on_ranks(fluids, self.stride, ranks)
        nf, N, start = len(diag), ranks.members_local, ranks.members_start
        arrays = list(fluids) + list(solids)
        found, at = seen(arrays, c)
        fluid = np.concatenate([np.full(len(whole(pa, 'prow')),
                                        i < len(fluids))
                                for i, pa in enumerate(arrays)])
        inner = found & fluid[at]
        outer = found & ~fluid[at]
        if outer.any():
            ghost = np.column_stack([whole_of(arrays, k)
                                     for k in ('u', 'v', 'w')])
            np.add.at(rhs, r[outer], dt * v[outer, None] * ghost[at[outer]])
        rest = np.zeros(N - nf)
        A = sp.csr_matrix(
            (np.concatenate([-dt * v[inner], 1.0 + dt * diag,
                             np.ones(N - nf)]),
             (np.concatenate([r[inner], np.arange(N)]),
              np.concatenate([c[inner], start + np.arange(N)]))),
            shape=(N, ranks.members_total))
        A.sum_duplicates()
        A.sort_indices()
        solved = self.distributed.solve_columns(
            start, ranks.members_total, A.indptr, A.indices, A.data,
            [np.concatenate([rhs[:, k], rest]) for k in range(dim)],
            [np.concatenate([un[:, k], rest]) for k in range(dim)])
        its = 0
        for k, (x, info) in enumerate(solved):
            new[:, k] = x[:nf]
            its += info.iterations
            self._time(info)
        return its

    def _solve_components(self, fluids, counts, ghost, dt, dim, un, rhs,
                          new):
        """(I + dt C) w = rhs for each component with one matrix (S8),
        assembled in compiled code (``_assembly.viscous_rows``), the solid
        columns moved into ``rhs`` with their ghost velocities."""
        S = self.stride
        blocks = [(f.ppe_col[:n * S], f.ppe_val[:n * S], f.ppe_nnz[:n],
                   f.ppe_diag[:n]) for f, n in zip(fluids, counts)]
        ip, ix, data, over = viscous_rows(
            blocks, S, dt, np.ascontiguousarray(ghost, dtype=np.float64), rhs)
        if over >= 0:
            overflow(fluids, counts, over, S)
        nf = len(ip) - 1
        A = sp.csr_matrix((data, ix, ip), shape=(nf, nf))
        A.has_canonical_format = True       # sorted, repeats summed
        its = 0
        solved = self.solver.solve_columns(
            A, [rhs[:, c] for c in range(dim)], [un[:, c] for c in range(dim)],
            labels=np.arange(nf))
        for c, (x, info) in enumerate(solved):
            new[:, c] = x
            its += info.iterations
            self._time(info)
        return its

    def _time(self, info):
        self.setup_time += info.setup_time
        self.solve_time += info.solve_time

    def _solve_coupled(self, fluids, counts, rows, cols, vals, ghost, dt,
                       dim, un, rhs, new):
        """One solve for all components: (M + dt M K) w = M (rhs + dt b)
        with K, b of :func:`stress_operator` and M the particle masses,
        which makes the matrix symmetric (S8c)."""
        m = np.concatenate([f.m[:n] for f, n in zip(fluids, counts)])
        K, b = stress_operator(fluids, counts, self.stride, rows, cols, vals,
                               ghost, dim)
        M = sp.diags(np.repeat(m, dim), format='csr')
        A = M + dt * (M @ K)
        A = (0.5 * (A + A.T)).tocsr()        # symmetric to round-off
        x, info = self.solver.solve(
            A, M @ (rhs[:, :dim].ravel() + dt * b), un[:, :dim].ravel(),
            labels=np.arange(A.shape[0]))
        new[:, :dim] = x.reshape(-1, dim)
        self._time(info)
        return info.iterations

    def summary(self):
        """Iterations of the implicit viscous solves ({} before any)."""
        if not self.history:
            return {}
        it = np.array(self.history)
        out = describe(self.distributed or self.solver)
        out.update(solves=len(it),
                   iterations_mean=float(it.mean()),
                   iterations_max=int(it.max()),
                   setup_time=self.setup_time, solve_time=self.solve_time)
        if self.passes:
            passes = np.array(self.passes)
            out.update(passes_mean=float(passes.mean()),
                       passes_max=int(passes.max()))
        return out


def stress_operator(fluids, counts, stride, rows, cols, vals, ghost, dim):
    """The coupled viscous operator of eq. (S8c) on the fluids' velocities
    w (interleaved: w[d i + a] is component a of particle i):
    div(2 eta D(w)) / rho = -K w + b, b from the solids' ghost velocities.

    K is Morris' rows (S8, ``rows, cols, vals`` from :func:`gather_rows`)
    for each component plus the transpose part div(eta (grad w)^T) / rho,
    built as the adjoint of the velocity gradient (S3) over the fluid,
    (G w)_i = sum_j (w_j - w_i) (x) g_ij with the ``g_ij = V_j grad_i W_ij``
    of :class:`equations.StressRows`: the symmetric divergence of
    S_i = eta_i (G w)_i^T, sum_j V_j (S_i + S_j) . g_ij / rho_i, is
    -(1 / m_i) (G^T diag(V eta) T G w)_i with T the transpose. eta is
    ``eta_t`` of :class:`equations.StressRows`, and zero for a particle
    with a solid neighbour: at a no-slip wall the transpose part,
    (grad u)^T grad eta, vanishes (docs/theory.md, S8c), while a gradient
    through the walls' ghost velocities does not."""
    nf = int(sum(counts))
    d = dim
    nnz = np.concatenate([f.ppe_nnz[:n] for f, n in zip(fluids, counts)])
    g = np.concatenate([f.ppe_grad[:3 * n * stride].reshape(n, stride, 3)
                        for f, n in zip(fluids, counts)])
    g = g[np.arange(stride)[None, :] < nnz[:, None]][:, :d]
    V, eta, m = (np.concatenate([p[:n] for p, n in zip(arr, counts)])
                 for arr in ([f.m / f.rho for f in fluids],
                             [f.eta_t for f in fluids],
                             [f.m for f in fluids]))
    inner = cols < nf
    outer = ~inner
    # Morris' rows, one copy per component
    diag = np.bincount(rows, weights=vals, minlength=nf)
    Lm = sp.csr_matrix((-vals[inner], (rows[inner], cols[inner])),
                       shape=(nf, nf)) + sp.diags(diag)
    K = sp.kron(Lm, sp.identity(d), format='csr')
    b = np.zeros((nf, d))
    np.add.at(b, rows[outer], vals[outer, None] * ghost[cols[outer] - nf, :d])
    eta = eta.copy()
    eta[rows[outer]] = 0.0
    # the velocity gradient G over fluid pairs: row (i, a, c) = d^2 i + d a + c
    r, q, g = rows[inner], cols[inner], g[inner]
    ra, rc = np.meshgrid(np.arange(d), np.arange(d), indexing='ij')
    ra, rc = ra.ravel(), rc.ravel()
    R = (d * d * r[:, None] + d * ra + rc).ravel()
    gv = g[:, rc].ravel()                              # g_ij,c
    G = sp.csr_matrix((np.concatenate([gv, -gv]),
                       (np.concatenate([R, R]),
                        np.concatenate([(d * q[:, None] + ra).ravel(),
                                        (d * r[:, None] + ra).ravel()]))),
                      shape=(d * d * nf, d * nf))
    # diag(V eta) T with T: (i, a, c) -> (i, c, a)
    perm = (d * d * np.arange(nf)[:, None] + d * rc + ra).ravel()
    Wt = sp.csr_matrix((np.repeat(V * eta, d * d),
                        (np.arange(d * d * nf), perm)),
                       shape=(d * d * nf, d * d * nf))
    K = K + sp.diags(1.0 / np.repeat(m, d)) @ (G.T @ (Wt @ G))
    return K.tocsr(), b.ravel()
