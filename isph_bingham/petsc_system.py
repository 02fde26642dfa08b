"""A distributed SPD solve with PETSc: CG preconditioned by AMG.

Each rank hands its block of rows (``start`` .. ``start + n``) of a
global matrix, in CSR with global column numbers; PETSc (petsc4py) makes
the MPI AIJ matrix and solves with its conjugate gradients, preconditioned
by hypre's BoomerAMG where PETSc was built with hypre (Debian's is) and by
PETSc's own smoothed-aggregation AMG (GAMG) otherwise. Convergence is the
serial solvers' rule: the true (unpreconditioned) residual below ``tol``
times the norm of the right-hand side.

Only a run on several ranks uses this (:mod:`isph_bingham.parallel`); the
serial solvers of :mod:`isph_bingham.linear_solvers` stay the default.
"""
import time

import numpy as np

from .errors import PPESolverError
from .linear_solvers import SolveInfo


def petsc():
    """petsc4py's PETSc, initialised; an ImportError naming the set-up
    command where it is missing."""
    try:
        import petsc4py
    except ImportError:
        raise ImportError('petsc4py is not installed: a run on several '
                          'ranks needs it (bash run.sh setup-mpi)')
    petsc4py.init()
    from petsc4py import PETSc
    return PETSc


class PETScCG:
    """CG + AMG on a row-distributed matrix; one per system and run.

    ``pc``: 'hypre' (BoomerAMG), 'gamg', or 'auto' (hypre where PETSc has
    it). The matrix and its preconditioner are made anew at each solve:
    the particles move, and so does the pattern.
    """

    def __init__(self, comm, tol=1e-6, maxiter=2000, pc='auto'):
        self.PETSc = petsc()
        self.comm = comm
        self.tol = float(tol)
        self.maxiter = int(maxiter)
        if pc == 'auto':
            pc = 'hypre' if self._hypre() else 'gamg'
        self.pc = pc
        self.name = 'petsc-cg-%s' % pc
        # AMG set-ups made and kept (linear_solvers.describe): one per
        # matrix, none kept
        self.setups = self.reuses = 0

    def _hypre(self):
        try:
            pc = self.PETSc.PC().create(comm=self.PETSc.COMM_SELF)
            pc.setType('hypre')
            pc.destroy()
            return True
        except self.PETSc.Error:
            return False

    def solve(self, start, total, indptr, cols, vals, b, x0):
        """x on this rank's rows for the global system whose rows
        ``start`` .. ``start + len(b)`` are ``(indptr, cols, vals)``.
        Collective. Raises PPESolverError when CG does not converge."""
        return self.solve_columns(start, total, indptr, cols, vals, [b],
                                  [x0])[0]

    def solve_columns(self, start, total, indptr, cols, vals, bs, x0s):
        """:meth:`solve` for several right-hand sides ``bs`` (initial
        guesses ``x0s``) with one matrix and one AMG set-up; a list of
        ``(x, info)``, the set-up time in the first."""
        PETSc = self.PETSc
        n = len(bs[0])
        t0 = time.perf_counter()
        comm = PETSc.Comm(self.comm)
        A = PETSc.Mat().createAIJWithArrays(
            ((n, total), (n, total)),
            (indptr.astype(PETSc.IntType), cols.astype(PETSc.IntType),
             vals.astype(PETSc.ScalarType)), comm=comm)
        A.assemble()
        ksp = PETSc.KSP().create(comm=comm)
        ksp.setOperators(A)
        ksp.setType('cg')
        ksp.getPC().setType(self.pc)
        if self.pc == 'hypre':
            ksp.getPC().setHYPREType('boomeramg')
        ksp.setNormType(PETSc.KSP.NormType.UNPRECONDITIONED)
        ksp.setTolerances(rtol=self.tol, atol=0.0, max_it=self.maxiter)
        ksp.setInitialGuessNonzero(True)
        # PETSc's options (PETSC_OPTIONS, e.g. -pc_hypre_boomeramg_*) have
        # the last word, as in any PETSc code
        ksp.setFromOptions()
        ksp.setUp()
        # named for what runs, which the options may have changed
        self.name = 'petsc-%s-%s' % (ksp.getType(), ksp.getPC().getType())
        self.setups += 1
        setup = time.perf_counter() - t0
        bv, xv, r = A.createVecLeft(), A.createVecRight(), A.createVecLeft()
        out, failed = [], None
        for b, x0 in zip(bs, x0s):
            t1 = time.perf_counter()
            bv.setArray(np.ascontiguousarray(b, dtype=float))
            xv.setArray(np.ascontiguousarray(x0, dtype=float))
            ksp.solve(bv, xv)
            t2 = time.perf_counter()
            its = ksp.getIterationNumber()
            bnorm = bv.norm()
            A.mult(xv, r)
            r.aypx(-1.0, bv)
            res = r.norm() / bnorm if bnorm > 0 else 0.0
            reason = ksp.getConvergedReason()
            if reason < 0 and failed is None:
                failed = (reason, its, res)
            out.append((xv.getArray().copy(), SolveInfo(
                solver=self.name, iterations=int(its),
                residual=float(res), setup_time=setup if not out else 0.0,
                solve_time=t2 - t1, n=n)))
        for obj in (ksp, A, bv, xv, r):
            obj.destroy()
        if failed is not None:
            raise PPESolverError(
                '%s did not converge: reason %d after %d '
                'iterations, relative residual %.3g' % ((self.name,) + failed))
        return out
