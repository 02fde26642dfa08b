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

from .linear_solvers import get_solver
from .ppe import gather_rows


def velocities(pa):
    """(n, 3) velocities of the real particles of ``pa``."""
    n = pa.get_number_of_particles(real=True)
    return np.column_stack([pa.u[:n], pa.v[:n], pa.w[:n]])


class ViscousSystem:
    """Assemble and solve the implicit viscous update of the fluids."""

    def __init__(self, solver='iccg', tol=1e-8, maxiter=500, stride=64,
                 pressure_load=True, threads=1):
        self.pressure_load = bool(pressure_load)
        self.solver = get_solver(solver, tol=tol, maxiter=maxiter)
        self.stride = int(stride)
        self.history = []
        # the velocity components share the matrix: one set-up, and with
        # threads > 1 (an --openmp run) the components solved side by side
        self.pool = None
        self.threads = int(threads)
        if threads > 1:
            from concurrent.futures import ThreadPoolExecutor
            self.pool = ThreadPoolExecutor(threads)

    def solve(self, fluids, solids, dt, dim):
        rows, cols, vals, diag, counts = gather_rows(fluids, self.stride)
        nf = len(diag)
        ghost = np.concatenate(
            [velocities(s) for s in solids] or [np.zeros((0, 3))])
        inner = cols < nf
        A = sp.csr_matrix((-dt * vals[inner], (rows[inner], cols[inner])),
                          shape=(nf, nf))
        A = A + sp.diags(1.0 + dt * diag, format='csr')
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
        outer = ~inner
        if outer.any():
            contrib = dt * vals[outer, None] * ghost[cols[outer] - nf]
            np.add.at(rhs, rows[outer], contrib)
        new = np.empty_like(un)
        its = 0
        solved = self.solver.solve_columns(
            A, [rhs[:, c] for c in range(dim)], [un[:, c] for c in range(dim)],
            self.pool)
        for c, (x, info) in enumerate(solved):
            new[:, c] = x
            its += info.iterations
        new[:, dim:] = rhs[:, dim:]
        if self.pressure_load:
            new -= dt * ap
        self.history.append(its)
        start = 0
        for f, n in zip(fluids, counts):
            a = (new[start:start + n] - un[start:start + n]) / dt
            f.au[:n], f.av[:n], f.aw[:n] = a[:, 0], a[:, 1], a[:, 2]
            start += n

    def summary(self):
        """Iterations of the implicit viscous solves ({} before any)."""
        if not self.history:
            return {}
        it = np.array(self.history)
        return dict(solver=self.solver.name, solves=len(it),
                    threads=self.threads,
                    iterations_mean=float(it.mean()),
                    iterations_max=int(it.max()))
