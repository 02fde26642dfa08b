# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True
"""Zero fill-in incomplete Cholesky factorisation, IC(0), and the ICCG loop.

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


# ---------------------------------------------------------------------------
# The rest of the PPE path in compiled code: at a few thousand unknowns the
# per-call overhead of SciPy's sparse operations (a dozen per CG iteration,
# a dozen more to assemble) was most of the solve time.
# ---------------------------------------------------------------------------
def assemble_csr(int[::1] col, double[::1] val, int[::1] nnz,
                 double[::1] diag, int S, int[::1] newidx):
    """CSR of the reduced PPE matrix from the strided rows.

    Row ``i`` of the strided storage (``nnz[i]`` entries from ``i * S`` in
    ``col``/``val``) becomes row ``newidx[i]`` when that is >= 0; entry
    ``-val`` goes to column ``newidx[col]`` when the column is an unknown
    (Dirichlet columns are eliminated, p = 0 there), the diagonal is
    ``diag[i]``. Columns are sorted within each row and repeated columns
    summed. Returns (indptr, indices, data) with int32 indices.
    """
    cdef Py_ssize_t N = diag.shape[0], i, k, m, r, nu = 0, pos, start, pos2
    cdef int c, cj
    for i in range(N):
        if newidx[i] >= 0:
            nu += 1
    indptr_np = np.zeros(nu + 1, dtype=np.int32)
    cdef int[::1] indptr = indptr_np
    # upper bound of the storage: all entries plus the diagonals
    cdef Py_ssize_t cap = nu
    for i in range(N):
        if newidx[i] >= 0:
            cap += nnz[i]
    indices_np = np.empty(cap, dtype=np.int32)
    data_np = np.empty(cap, dtype=np.float64)
    cdef int[::1] ind = indices_np
    cdef double[::1] dat = data_np
    pos = 0
    for i in range(N):
        r = newidx[i]
        if r < 0:
            continue
        start = pos
        ind[pos] = <int>r
        dat[pos] = diag[i]
        pos += 1
        for k in range(i * S, i * S + nnz[i]):
            c = col[k]
            if c < 0 or c >= N:
                continue                 # a dummy wall: not in the PPE
            cj = newidx[c]
            if cj < 0:
                continue                 # Dirichlet column (p = 0)
            # insertion into the sorted row, summing a repeated column
            m = pos - 1
            while m >= start and ind[m] > cj:
                m -= 1
            if m >= start and ind[m] == cj:
                dat[m] -= val[k]
                continue
            m += 1
            for pos2 in range(pos, m, -1):
                ind[pos2] = ind[pos2 - 1]
                dat[pos2] = dat[pos2 - 1]
            ind[m] = <int>cj
            dat[m] = -val[k]
            pos += 1
        indptr[r + 1] = <int>pos
    return indptr_np, indices_np[:pos].copy(), data_np[:pos].copy()


def lower_triangle(int n, int[::1] indptr, int[::1] indices,
                   double[::1] data):
    """Lower triangle (diagonal last in each row) of a CSR matrix with
    sorted column indices: the input of :func:`ichol0`."""
    cdef Py_ssize_t i, p, pos = 0
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            if indices[p] <= i:
                pos += 1
    lp_np = np.zeros(n + 1, dtype=np.int32)
    li_np = np.empty(pos, dtype=np.int32)
    ld_np = np.empty(pos, dtype=np.float64)
    cdef int[::1] lp = lp_np, li = li_np
    cdef double[::1] ld = ld_np
    pos = 0
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            if indices[p] <= i:
                li[pos] = indices[p]
                ld[pos] = data[p]
                pos += 1
        lp[i + 1] = <int>pos
    return lp_np, li_np, ld_np


cdef inline void _matvec(int n, int[::1] ip, int[::1] ix, double[::1] a,
                         double[::1] x, double[::1] y) noexcept nogil:
    cdef int i, p
    cdef double s
    for i in range(n):
        s = 0.0
        for p in range(ip[i], ip[i + 1]):
            s += a[p] * x[ix[p]]
        y[i] = s


cdef inline void _icsolve(int n, int[::1] ip, int[::1] ix, double[::1] L,
                          double[::1] b, double[::1] x) noexcept nogil:
    cdef int i, p, pe
    cdef double s
    for i in range(n):
        s = b[i]
        pe = ip[i + 1] - 1
        for p in range(ip[i], pe):
            s -= L[p] * x[ix[p]]
        x[i] = s / L[pe]
    for i in range(n - 1, -1, -1):
        pe = ip[i + 1] - 1
        x[i] = x[i] / L[pe]
        s = x[i]
        for p in range(ip[i], pe):
            x[ix[p]] -= L[p] * s


def pcg_ic0(int n, int[::1] ip, int[::1] ix, double[::1] a,
            int[::1] lp, int[::1] lx, double[::1] L,
            double[::1] b, double[::1] x, double tol, int maxiter):
    """CG on A x = b preconditioned by (L L^T)^-1, in place of ``x``.

    Same algorithm and stopping test as ``linear_solvers.pcg``
    (||r|| <= tol ||b||). Returns (iterations, converged).
    """
    cdef double[::1] r = np.empty(n), z = np.empty(n), p = np.empty(n)
    cdef double[::1] q = np.empty(n)
    cdef int i, it
    cdef double nb = 0.0, rr, rz, rz_new, pq, alpha, beta_, target
    for i in range(n):
        nb += b[i] * b[i]
    nb = sqrt(nb)
    if nb == 0.0:
        for i in range(n):
            x[i] = 0.0
        return 0, True
    target = tol * nb
    with nogil:
        _matvec(n, ip, ix, a, x, q)
        rr = 0.0
        for i in range(n):
            r[i] = b[i] - q[i]
            rr += r[i] * r[i]
    if sqrt(rr) <= target:
        return 0, True
    with nogil:
        _icsolve(n, lp, lx, L, r, z)
        rz = 0.0
        for i in range(n):
            p[i] = z[i]
            rz += r[i] * z[i]
    for it in range(1, maxiter + 1):
        with nogil:
            _matvec(n, ip, ix, a, p, q)
            pq = 0.0
            for i in range(n):
                pq += p[i] * q[i]
        if not pq > 0.0:
            return it, False
        alpha = rz / pq
        rr = 0.0
        with nogil:
            for i in range(n):
                x[i] += alpha * p[i]
                r[i] -= alpha * q[i]
                rr += r[i] * r[i]
        if sqrt(rr) <= target:
            return it, True
        with nogil:
            _icsolve(n, lp, lx, L, r, z)
            rz_new = 0.0
            for i in range(n):
                rz_new += r[i] * z[i]
            beta_ = rz_new / rz
            for i in range(n):
                p[i] = z[i] + beta_ * p[i]
        rz = rz_new
    return maxiter, False
