"""Pressure Poisson equation: strided rows -> CSR -> reduced SPD system -> p.

:class:`equations.PPERows` writes, for every real fluid and boundary
particle, its off-diagonal coefficients into the strided properties
``ppe_col``/``ppe_val``, the diagonal into ``ppe_diag``, the source into
``ppe_rhs`` and the free-surface flag into ``surf``. Here the rows of all
arrays are gathered with vectorised NumPy, the Dirichlet (``surf = 1``,
p = 0) unknowns are eliminated, which leaves a symmetric positive definite
matrix, and the system is solved by a solver from :mod:`linear_solvers`.
"""
import time

import numpy as np
import scipy.sparse as sp

from .errors import StrideOverflowError
from .linear_solvers import get_solver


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


def set_offsets(arrays):
    """Global PPE numbering: array k's particles start at ``ppe_off[0]``."""
    off = 0
    for pa in arrays:
        pa.ppe_off[0] = off
        off += pa.get_number_of_particles(real=True)
    return off


class PPESystem:
    """Assemble and solve the PPE of the given particle arrays each step."""

    def __init__(self, solver='iccg', tol=1e-6, maxiter=2000, stride=64,
                 clamp_negative=False):
        self.solver = get_solver(solver, tol=tol, maxiter=maxiter)
        self.stride = int(stride)
        self.clamp_negative = bool(clamp_negative)
        self.history = []      # one row per solve, see `stats`
        self.last_matrix = None

    def assemble(self, arrays):
        """Return ``(A, b, unknown, counts)`` for the real particles."""
        S = self.stride
        counts = [pa.get_number_of_particles(real=True) for pa in arrays]
        nnz = np.concatenate([pa.ppe_nnz[:n] for pa, n in zip(arrays, counts)])
        if len(nnz) and nnz.max() > S:
            k = int(np.argmax(nnz))
            off = np.cumsum([0] + counts)
            a = int(np.searchsorted(off, k, side='right') - 1)
            raise StrideOverflowError(
                'particle %d of array %r has %d PPE neighbours, more than the '
                'row stride %d: particles are clustering; reduce the time '
                'step or raise --ppe-stride'
                % (k - off[a], arrays[a].name, nnz[k], S))
        col = np.concatenate([pa.ppe_col[:n * S].reshape(n, S)
                              for pa, n in zip(arrays, counts)])
        val = np.concatenate([pa.ppe_val[:n * S].reshape(n, S)
                              for pa, n in zip(arrays, counts)])
        diag = np.concatenate([pa.ppe_diag[:n] for pa, n in zip(arrays, counts)])
        rhs = np.concatenate([pa.ppe_rhs[:n] for pa, n in zip(arrays, counts)])
        surf = np.concatenate([pa.surf[:n] for pa, n in zip(arrays, counts)])
        N = len(diag)
        unknown = surf < 0.5
        nu = int(unknown.sum())
        mask = np.arange(S)[None, :] < nnz[:, None]
        rows = np.repeat(np.arange(N), nnz)
        cols = col[mask]
        vals = val[mask]
        newidx = np.full(N, -1, dtype=np.int64)
        newidx[unknown] = np.arange(nu)
        keep = unknown[rows] & unknown[cols]
        A = sp.csr_matrix((-vals[keep], (newidx[rows[keep]],
                                         newidx[cols[keep]])), shape=(nu, nu))
        A = A + sp.diags(diag[unknown], format='csr')
        return A.tocsr(), rhs[unknown], unknown, counts

    def solve(self, arrays, t=0.0, dt=0.0):
        """Assemble, solve and write ``p`` on every array (ghosts included)."""
        t0 = time.perf_counter()
        A, b, unknown, counts = self.assemble(arrays)
        t1 = time.perf_counter()
        p_old = np.concatenate([pa.p[:n] for pa, n in zip(arrays, counts)])
        x0 = p_old[unknown]
        p = np.zeros(len(unknown))
        info = None
        if len(b):
            x, info = self.solver.solve(A, b, x0)
            p[unknown] = x
        if self.clamp_negative:
            np.maximum(p, 0.0, out=p)
        start = 0
        for pa, n in zip(arrays, counts):
            pa.p[:n] = p[start:start + n]
            if pa.get_number_of_particles() > n:   # periodic ghosts
                pa.p[n:] = pa.p[pa.pid[n:]]
            start += n
        self.last_matrix = (A, b)
        self.history.append((
            t, dt, len(b), info.iterations if info else 0,
            info.residual if info else 0.0, t1 - t0,
            info.setup_time if info else 0.0,
            info.solve_time if info else 0.0))
        return info

    def stats(self):
        """Per-solve history as a dict of lists (JSON-ready)."""
        keys = ('t', 'dt', 'unknowns', 'iterations', 'residual',
                'assembly_time', 'setup_time', 'solve_time')
        cols = list(zip(*self.history)) if self.history else [[]] * len(keys)
        return {k: list(map(float, c)) for k, c in zip(keys, cols)}
