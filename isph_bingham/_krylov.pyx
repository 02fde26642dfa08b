# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True
"""Incomplete factorisations and preconditioned CG loops in compiled code.

SciPy has no incomplete Cholesky, so the paper's ICCG preconditioner is
written here: zero fill-in IC(0) (:func:`ichol0`), its modified variant
MIC(0) (:func:`mic0`) and the ICCG loop (:func:`pcg_ic0`), which work on
the lower triangle of a symmetric CSR matrix with sorted columns and the
diagonal last in each row (:func:`lower_triangle`); and the modified
diagonal incomplete Cholesky (:func:`mdic`) with its CG loop by
Eisenstat's trick (:func:`pcg_eisenstat`). The factor ``L`` keeps the
sparsity of ``tril(A)`` so that ``A ~ L L^T``. The assembly and the
orderings are in ``_assembly.pyx``.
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


def mic0(int n, int[::1] indptr, int[::1] indices, double[::1] data,
         int[::1] lp, int[::1] lx, double omega, double shift=0.0):
    """Modified incomplete Cholesky, MIC(0) (Gustafsson 1978), on the
    lower-triangle pattern ``(lp, lx)`` of a symmetric CSR matrix with
    sorted columns and a symmetric pattern.

    Row by row (IKJ elimination on the upper factor U = D L^T), the fill-in
    that IC(0) drops is summed, and ``omega`` times that sum is taken off the
    row's pivot, so that the row sums of L L^T match those of A for
    ``omega = 1``: on a Poisson matrix this takes the preconditioned
    condition number from O(h^-2) to O(h^-1). Returns the values of L on the
    ``(lp, lx)`` pattern (diagonal last), as :func:`ichol0` does; with
    ``shift`` s it factors A + s diag(A) (the retries of a breakdown).
    Raises FactorizationError on a pivot <= 0 or an unsymmetric pattern.
    """
    cdef double[::1] w = np.zeros(n)
    cdef int[::1] mark = np.full(n, -1, dtype=np.int32)
    cdef int[::1] dpos = np.empty(n, dtype=np.int32)
    cdef double[::1] u = np.zeros(indptr[n])      # U on A's upper positions
    cdef double[::1] L = np.empty(lp[n])
    cdef int[::1] nxt = np.array(lp[:n], dtype=np.int32)
    cdef int i, k, p, q, j
    cdef double l, dropped, piv, s
    for i in range(n):
        p = indptr[i]
        while p < indptr[i + 1] and indices[p] < i:
            p += 1
        if p == indptr[i + 1] or indices[p] != i:
            raise FactorizationError('row %d has no diagonal entry' % i)
        dpos[i] = p
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            w[indices[p]] = data[p]
            mark[indices[p]] = i
        w[i] *= 1.0 + shift
        dropped = 0.0
        for p in range(indptr[i], dpos[i]):
            k = indices[p]
            l = w[k] / u[dpos[k]]
            for q in range(dpos[k] + 1, indptr[k + 1]):
                j = indices[q]
                if mark[j] == i:
                    w[j] -= l * u[q]
                else:
                    dropped += l * u[q]
        piv = w[i] - omega * dropped
        if not piv > 0.0:
            raise FactorizationError(
                'non-positive pivot %.3e in row %d' % (piv, i))
        for p in range(dpos[i], indptr[i + 1]):
            u[p] = w[indices[p]]
        u[dpos[i]] = piv
    # L = U^T D^-1/2 on the lower pattern: row j of L is column j of U
    for k in range(n):
        s = sqrt(u[dpos[k]])
        for q in range(dpos[k] + 1, indptr[k + 1]):
            j = indices[q]
            if nxt[j] >= lp[j + 1] - 1 or lx[nxt[j]] != k:
                raise FactorizationError('pattern not symmetric at row %d'
                                         % j)
            L[nxt[j]] = u[q] / s
            nxt[j] += 1
        L[lp[k + 1] - 1] = s
    return np.asarray(L)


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


cdef inline double _residual(int n, int[::1] ip, int[::1] ix, double[::1] a,
                             double[::1] b, double[::1] x,
                             double[::1] r) noexcept nogil:
    """r = b - A x; returns ||r||^2."""
    cdef int i
    cdef double rr = 0.0
    _matvec(n, ip, ix, a, x, r)
    for i in range(n):
        r[i] = b[i] - r[i]
        rr += r[i] * r[i]
    return rr


def relative_residual_csr(int n, int[::1] ip, int[::1] ix, double[::1] a,
                          double[::1] b, double[::1] x):
    """||b - A x|| / ||b|| for the CSR matrix (ip, ix, a); ||b - A x||
    when b = 0. The solvers' own check of every solution, in one sweep
    (:func:`_residual`) instead of SciPy's product and two norms."""
    cdef double[::1] r = np.empty(n)
    cdef int i
    cdef double rr, bb = 0.0
    with nogil:
        rr = _residual(n, ip, ix, a, b, x, r)
        for i in range(n):
            bb += b[i] * b[i]
    if bb > 0.0:
        return sqrt(rr / bb)
    return sqrt(rr)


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
        rr = _residual(n, ip, ix, a, b, x, r)
    if sqrt(rr) <= target:
        return 0, True
    with nogil:
        _icsolve(n, lp, lx, L, r, z)
        rz = 0.0
        for i in range(n):
            p[i] = z[i]
            rz += r[i] * z[i]
    # the whole iteration without the GIL: the velocity components'
    # solves run side by side in threads (viscous.py) without handing the
    # GIL back and forth several times an iteration
    cdef int status = 0, done = maxiter
    with nogil:
        for it in range(1, maxiter + 1):
            _matvec(n, ip, ix, a, p, q)
            pq = 0.0
            for i in range(n):
                pq += p[i] * q[i]
            if not pq > 0.0:
                status = 2
                done = it
                break
            alpha = rz / pq
            rr = 0.0
            for i in range(n):
                x[i] += alpha * p[i]
                r[i] -= alpha * q[i]
                rr += r[i] * r[i]
            if sqrt(rr) <= target:
                status = 1
                done = it
                break
            _icsolve(n, lp, lx, L, r, z)
            rz_new = 0.0
            for i in range(n):
                rz_new += r[i] * z[i]
            beta_ = rz_new / rz
            for i in range(n):
                p[i] = z[i] + beta_ * p[i]
            rz = rz_new
    # converged, broken down (a non-positive p.Ap) or out of iterations
    return done, status == 1


# ---------------------------------------------------------------------------
# CG with a modified diagonal incomplete Cholesky preconditioner applied by
# Eisenstat's trick: M = P D^-1 P^T with P = D + (strict lower part of A),
# so the preconditioned operator P^-1 A P^-T costs two triangular sweeps
# over A's own entries and no product with A (Eisenstat 1981).
# ---------------------------------------------------------------------------
def mdic(int n, int[::1] ip, int[::1] ix, double[::1] a, double omega,
         double shift=0.0):
    """Modified diagonal incomplete Cholesky of a symmetric CSR matrix with
    sorted columns: the diagonal D of M = (D + L) D^-1 (D + L^T), L the
    strict lower part of A (its off-diagonals are A's own).

    d_i = (1 + shift) a_ii - sum_{j<i} a_ij [(1 - omega) a_ij
    + omega sum_{k>j} a_jk] / d_j: omega = 0 matches the diagonal of A
    (DIC), omega = 1 its row sums (MDIC). Returns (dpos, d): the position
    of each diagonal entry in ``ix`` and D. Raises FactorizationError on a
    pivot <= 0 or a missing diagonal.
    """
    dpos_np = np.empty(n, dtype=np.int32)
    d_np = np.empty(n)
    cdef int[::1] dpos = dpos_np
    cdef double[::1] d = d_np
    cdef double[::1] up = np.empty(n)
    cdef int i, p, j
    cdef double s
    for i in range(n):
        p = ip[i]
        while p < ip[i + 1] and ix[p] < i:
            p += 1
        if p == ip[i + 1] or ix[p] != i:
            raise FactorizationError('row %d has no diagonal entry' % i)
        dpos[i] = p
        s = 0.0
        for p in range(dpos[i] + 1, ip[i + 1]):
            s += a[p]
        up[i] = s                # row sum of the strict upper part
    for i in range(n):
        s = (1.0 + shift) * a[dpos[i]]
        for p in range(ip[i], dpos[i]):
            j = ix[p]
            s -= a[p] * ((1.0 - omega) * a[p] + omega * up[j]) / d[j]
        if not s > 0.0:
            raise FactorizationError(
                'non-positive pivot %.3e in row %d' % (s, i))
        d[i] = s
    return dpos_np, d_np


def pcg_eisenstat(int n, int[::1] ip, int[::1] ix, double[::1] a,
                  int[::1] dpos, double[::1] d, double[::1] b, double[::1] x,
                  double tol, int maxiter):
    """CG on A x = b preconditioned by M = (D + L) D^-1 (D + L^T), in place
    of ``x``; (dpos, d) from :func:`mdic`.

    CG runs on P^-1 A P^-T (P = D + L), whose product is two sweeps:
    w = P^-T v, then P^-1 (v + (diag A - 2 D) w) + w. The stopping test is
    the true relative residual ||b - A x|| <= tol ||b|| of every solver
    here: it is computed (one product with A) whenever the transformed
    residual has fallen by the factor the true one needs, and the target
    of the transformed residual is lowered until the true one passes.
    Returns (iterations, converged).
    """
    cdef double[::1] rh = np.empty(n), ph = np.empty(n), w = np.empty(n)
    cdef double[::1] t = np.empty(n), y = np.empty(n)
    cdef double[::1] dinv = np.empty(n), K = np.empty(n)
    cdef int i, it, p
    cdef double nb = 0.0, rr, rz, rz_new, pq, alpha, beta_, target, th, s
    for i in range(n):
        nb += b[i] * b[i]
        dinv[i] = 1.0 / d[i]
        K[i] = a[dpos[i]] - 2.0 * d[i]
    nb = sqrt(nb)
    if nb == 0.0:
        for i in range(n):
            x[i] = 0.0
        return 0, True
    target = tol * nb
    with nogil:
        rr = _residual(n, ip, ix, a, b, x, t)
    if sqrt(rr) <= target:
        return 0, True
    with nogil:
        # rh = P^-1 r, ph = D rh
        th = 0.0
        rz = 0.0
        for i in range(n):
            s = t[i]
            for p in range(ip[i], dpos[i]):
                s -= a[p] * rh[ix[p]]
            rh[i] = s * dinv[i]
            ph[i] = d[i] * rh[i]
            th += rh[i] * rh[i]
            rz += rh[i] * ph[i]
    th = sqrt(th) * target / sqrt(rr)
    # the whole iteration without the GIL (as pcg_ic0's)
    cdef int status = 0, done = maxiter
    with nogil:
        for it in range(1, maxiter + 1):
            # w = P^-T ph, t = ph + K w
            for i in range(n - 1, -1, -1):
                s = ph[i]
                for p in range(dpos[i] + 1, ip[i + 1]):
                    s -= a[p] * w[ix[p]]
                w[i] = s * dinv[i]
                t[i] = ph[i] + K[i] * w[i]
            # y = P^-1 t; q = y + w = P^-1 A P^-T ph
            pq = 0.0
            for i in range(n):
                s = t[i]
                for p in range(ip[i], dpos[i]):
                    s -= a[p] * y[ix[p]]
                y[i] = s * dinv[i]
                pq += ph[i] * (y[i] + w[i])
            if not pq > 0.0:
                status = 2
                done = it
                break
            alpha = rz / pq
            rr = 0.0
            rz_new = 0.0
            for i in range(n):
                x[i] += alpha * w[i]          # x = x0 + P^-T (sum alpha ph)
                rh[i] -= alpha * (y[i] + w[i])
                rr += rh[i] * rh[i]
                rz_new += d[i] * rh[i] * rh[i]
            if sqrt(rr) <= th:
                rr = _residual(n, ip, ix, a, b, x, t)
                if sqrt(rr) <= target:
                    status = 1
                    done = it
                    break
                th *= 0.5 * target / sqrt(rr)
            beta_ = rz_new / rz
            for i in range(n):
                ph[i] = d[i] * rh[i] + beta_ * ph[i]
            rz = rz_new
    # converged, broken down (a non-positive p.Ap) or out of iterations
    return done, status == 1
