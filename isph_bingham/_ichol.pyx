# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True
"""Zero fill-in incomplete Cholesky factorisation, IC(0), and its solves.

SciPy has no incomplete Cholesky, so the paper's ICCG preconditioner is
written here. Everything works on the lower triangle of a symmetric matrix in
CSR form with sorted column indices and the diagonal as the last entry of each
row (``scipy.sparse.tril(A, format='csr')`` after ``sort_indices()``).

The factor ``L`` keeps the sparsity of ``tril(A)`` so that ``A ~ L L^T``.
"""
import numpy as np
cimport numpy as cnp
from libc.math cimport sqrt

cnp.import_array()


class FactorizationError(ArithmeticError):
    """A pivot of the incomplete factorisation was not positive."""


def ichol0(int n, int[::1] indptr, int[::1] indices, double[::1] data):
    """Return the values of L (same pattern as the input lower triangle).

    Raises FactorizationError with the row number when a pivot is <= 0
    (the matrix is not positive definite, or IC(0) broke down).
    """
    cdef double[::1] L = np.array(data, dtype=np.float64, copy=True)
    cdef int i, k, p, q, pe, qe, col
    cdef double s, piv
    for i in range(n):
        pe = indptr[i + 1] - 1          # position of the diagonal in row i
        if pe < indptr[i] or indices[pe] != i:
            raise FactorizationError('row %d has no diagonal entry' % i)
        for p in range(indptr[i], pe):
            k = indices[p]
            # s = sum_{j<k} L_ij L_kj over the common pattern of rows i, k.
            s = 0.0
            q = indptr[k]
            qe = indptr[k + 1] - 1
            col = indptr[i]
            while col < p and q < qe:
                if indices[col] == indices[q]:
                    s += L[col] * L[q]
                    col += 1
                    q += 1
                elif indices[col] < indices[q]:
                    col += 1
                else:
                    q += 1
            L[p] = (L[p] - s) / L[qe]
        s = 0.0
        for p in range(indptr[i], pe):
            s += L[p] * L[p]
        piv = L[pe] - s
        if not piv > 0.0:
            raise FactorizationError(
                'non-positive pivot %.3e in row %d' % (piv, i))
        L[pe] = sqrt(piv)
    return np.asarray(L)


def ichol_solve(int n, int[::1] indptr, int[::1] indices, double[::1] L,
                double[::1] b, double[::1] x):
    """Solve (L L^T) x = b in place of ``x`` (forward, then backward)."""
    cdef int i, p, pe
    cdef double s
    # Forward: L y = b, y stored in x.
    for i in range(n):
        s = b[i]
        pe = indptr[i + 1] - 1
        for p in range(indptr[i], pe):
            s -= L[p] * x[indices[p]]
        x[i] = s / L[pe]
    # Backward: L^T x = y, column-oriented sweep over the rows of L.
    for i in range(n - 1, -1, -1):
        pe = indptr[i + 1] - 1
        x[i] = x[i] / L[pe]
        s = x[i]
        for p in range(indptr[i], pe):
            x[indices[p]] -= L[p] * s
