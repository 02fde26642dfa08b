# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True
"""PPE assembly and ordering in compiled code.

At a few thousand unknowns the per-call overhead of SciPy's sparse
operations (a dozen to assemble, more to reorder) was most of the PPE
time, so the path from the equations' strided rows to the reduced,
reordered CSR matrix is written here: :func:`assemble_rows` (strided
rows -> CSR with sorted columns, Dirichlet rows eliminated, optionally in
reverse Cuthill-McKee order), :func:`viscous_rows` (the same for the
implicit viscous matrix), :func:`rcm_order` and :func:`permute`
(``A[order][:, order]`` by two counting transposes), and the neighbour
skin's test of how far the particles have moved (:func:`moved_beyond`).
The factorisations and CG loops are in ``_krylov.pyx``.
"""
import numpy as np
cimport numpy as cnp

cnp.import_array()


cdef void _transpose(int nr, int nc, int[::1] ip, int[::1] ix,
                     double[::1] a, int[::1] tp, int[::1] tx,
                     double[::1] ta) noexcept nogil:
    """CSR transpose by counting (``tp`` has nc + 1 entries, zeroed):
    the rows of the result have their column indices in increasing order."""
    cdef int i, p, c, q
    for p in range(ip[nr]):
        tp[ix[p] + 1] += 1
    for c in range(nc):
        tp[c + 1] += tp[c]
    for i in range(nr):
        for p in range(ip[i], ip[i + 1]):
            c = ix[p]
            q = tp[c]
            tx[q] = i
            ta[q] = a[p]
            tp[c] = q + 1
    for c in range(nc, 0, -1):
        tp[c] = tp[c - 1]
    tp[0] = 0


cdef void _transpose_renumbered(int n, int[::1] ip, int[::1] ix,
                               double[::1] a, int[::1] order, int[::1] inv,
                               int[::1] tp, int[::1] tx,
                               double[::1] ta) noexcept nogil:
    """Transpose of the n x n CSR matrix with rows and columns renumbered
    (old index ``order[k]`` becomes ``k``, ``inv`` its inverse), by
    counting, visiting the rows in the new order: the rows of the result
    have their column indices in increasing order."""
    cdef int k, i, p, c, q
    for p in range(ip[n]):
        tp[inv[ix[p]] + 1] += 1
    for c in range(n):
        tp[c + 1] += tp[c]
    for k in range(n):
        i = order[k]
        for p in range(ip[i], ip[i + 1]):
            c = inv[ix[p]]
            q = tp[c]
            tx[q] = k
            ta[q] = a[p]
            tp[c] = q + 1
    for c in range(n, 0, -1):
        tp[c] = tp[c - 1]
    tp[0] = 0


cdef int _sum_repeats(int n, int[::1] ip, int[::1] ix,
                      double[::1] a) noexcept nogil:
    """Sum the repeated columns of each row of a CSR matrix whose rows
    are sorted, compacting it in place; returns the new entry count."""
    cdef int r, k, start, last, q = 0
    for r in range(n):
        start = ip[r]
        last = -1
        ip[r] = q
        for k in range(start, ip[r + 1]):
            if ix[k] == last:
                a[q - 1] += a[k]
            else:
                ix[q] = ix[k]
                a[q] = a[k]
                last = ix[k]
                q += 1
    ip[n] = q
    return q

def assemble_rows(list blocks, int S, bint reorder=False):
    """CSR of the reduced PPE matrix, its source and the unknowns, straight
    from the strided rows of each particle array (no concatenation).

    ``blocks``: one ``(col, val, nnz, diag, rhs, surf)`` per array, real
    particles only; rows are numbered in that order (global row ``k`` of
    array ``a`` is ``offset_a + k``, the numbering of the ``col`` entries).
    Row ``i`` holds ``nnz[i]`` entries from ``i * S``. A row is an unknown
    when ``surf < 0.5`` and ``diag > 0`` (a particle with no PPE neighbour
    has an empty row: p = 0 there, not a zero pivot); if every row is, the
    domain is closed and row 0 is fixed (p = 0) to pin the constant.
    Dirichlet columns (p = 0) and columns outside ``[0, N)`` (dummy walls)
    are dropped, the entries are ``-val``, the diagonal ``diag``; columns
    are sorted in each row (two counting transposes) and repeated columns
    summed.

    With ``reorder`` the unknowns are renumbered in reverse Cuthill-McKee
    order (SciPy, on the unsorted rows; the renumbering is done by the
    first of the two transposes, so it costs only the ordering itself).

    Returns ``(indptr, indices, data, b, rows, overflow)``: int32 indices,
    ``b`` the source of the unknowns, ``rows`` the global row (int32) of
    each unknown in matrix order, ``overflow`` the first row with more
    than ``S`` neighbours (-1 if none; the matrix is then not built).
    When a piece of the unknowns (connected through the matrix) has no
    row held by a Dirichlet neighbour or a dominant diagonal, its matrix
    is singular: then nothing is built and ``(None, None, None, None,
    pins, -1)`` is returned, ``pins`` the global row of the particle of
    least diagonal in each such piece, for the caller to make Dirichlet
    (p = 0) before assembling again.
    """
    cdef Py_ssize_t nb = len(blocks), a, i, k, N = 0, off, n
    cdef int r, c, cj, nu = 0, pos, q
    cdef int[::1] col, nnz
    cdef double[::1] val, diag, rhs, surf
    for a in range(nb):
        N += blocks[a][2].shape[0]
    newidx_np = np.full(N, -1, dtype=np.int32)
    unknown_np = np.zeros(N, dtype=np.uint8)
    cdef int[::1] newidx = newidx_np
    cdef unsigned char[::1] unknown = unknown_np
    cdef Py_ssize_t cap = 0
    off = 0
    for a in range(nb):
        nnz = blocks[a][2]
        diag = blocks[a][3]
        surf = blocks[a][5]
        n = nnz.shape[0]
        for i in range(n):
            if nnz[i] > S:
                return None, None, None, None, None, off + i
            if surf[i] < 0.5 and diag[i] > 0.0:
                newidx[off + i] = nu
                unknown[off + i] = 1
                nu += 1
                cap += nnz[i] + 1
        off += n
    if N > 0 and nu == N:
        # closed domain (no free surface, every wall wet): p = 0 at row 0
        unknown[0] = 0
        newidx[0] = -1
        for i in range(1, N):
            newidx[i] -= 1
        nu -= 1
    ip_np = np.zeros(nu + 1, dtype=np.int32)
    ix_np = np.empty(cap, dtype=np.int32)
    a_np = np.empty(cap, dtype=np.float64)
    b_np = np.empty(nu, dtype=np.float64)
    anch_np = np.zeros(nu, dtype=np.uint8)
    dg_np = np.empty(nu, dtype=np.float64)
    cdef int[::1] ip = ip_np, ix = ix_np
    cdef double[::1] dat = a_np, b = b_np, dg = dg_np
    cdef unsigned char[::1] anch = anch_np
    cdef double rowsum
    # rows in particle order, columns unsorted, the diagonal first
    pos = 0
    off = 0
    for a in range(nb):
        col = blocks[a][0]
        val = blocks[a][1]
        nnz = blocks[a][2]
        diag = blocks[a][3]
        rhs = blocks[a][4]
        n = nnz.shape[0]
        with nogil:
            for i in range(n):
                r = newidx[off + i]
                if r < 0:
                    continue
                b[r] = rhs[i]
                ix[pos] = r
                dat[pos] = diag[i]
                dg[r] = diag[i]
                pos += 1
                rowsum = diag[i]
                for k in range(i * S, i * S + nnz[i]):
                    c = col[k]
                    if c < 0 or c >= N:
                        continue         # a dummy wall: not in the PPE
                    cj = newidx[c]
                    if cj < 0:
                        continue         # Dirichlet column (p = 0)
                    ix[pos] = cj
                    dat[pos] = -val[k]
                    rowsum -= val[k]
                    pos += 1
                ip[r + 1] = pos
                # held by a Dirichlet neighbour or a dominant diagonal
                anch[r] = rowsum > 1e-8 * diag[i]
        off += n
    # a piece of the unknowns that no row holds (a few particles squeezed
    # together in a splash, none at the surface) has a singular block:
    # its rows sum to zero. Its least-weight particle becomes a Dirichlet
    # row (the caller marks it and assembles again)
    order_np, pins_np = rcm_order(nu, ip_np, ix_np, anch_np, dg_np)
    if len(pins_np):
        return (None, None, None, None,
                np.flatnonzero(unknown_np)[pins_np].astype(np.int32), -1)
    # unknown k (particle order) is row inv[k] of the matrix
    if not reorder:
        order_np = np.arange(nu, dtype=np.int32)
    inv_np = np.empty(nu, dtype=np.int32)
    cdef int[::1] order = order_np, inv = inv_np
    for r in range(nu):
        inv[order[r]] = r
    # sort the columns: transpose twice (each leaves its rows sorted; the
    # neighbour lists come cell by cell, far from sorted); the first one
    # visits the rows in matrix order and renumbers the columns
    tp_np = np.zeros(nu + 1, dtype=np.int32)
    tx_np = np.empty(pos, dtype=np.int32)
    ta_np = np.empty(pos, dtype=np.float64)
    cdef int[::1] tp = tp_np, tx = tx_np
    cdef double[::1] ta = ta_np
    with nogil:
        _transpose_renumbered(nu, ip, ix, dat, order, inv, tp, tx, ta)
        for r in range(nu + 1):
            ip[r] = 0
        _transpose(nu, nu, tp, tx, ta, ip, ix, dat)
        # a neighbour seen twice, e.g. through a periodic image
        q = _sum_repeats(nu, ip, ix, dat)
    rows_np = np.flatnonzero(unknown_np).astype(np.int32)
    if reorder:
        rows_np, b_np = rows_np[order_np], b_np[order_np]
    # views, not copies: the unused tail (Dirichlet and wall columns) is
    # small beside a copy of the whole matrix
    return ip_np, ix_np[:q], a_np[:q], b_np, rows_np, -1


def viscous_rows(list blocks, int S, double dt, double[:, ::1] ghost,
                 double[:, ::1] rhs):
    """CSR of the implicit viscous matrix ``I + dt C`` of the fluids,
    straight from their strided rows (S8; the compiled counterpart of
    ``A = I + dt diag - dt vals`` built from COO triplets, whose dozen
    SciPy calls cost more than the solve at a few thousand unknowns).

    ``blocks``: one ``(col, val, nnz, diag)`` per fluid array, real
    particles only, rows numbered in that order; a column ``c`` below the
    number of rows N is an unknown, one at or above it is solid particle
    ``c - N`` (global numbering: the fluids, then the solids), known at its
    ghost velocity ``ghost[c - N]``: ``dt val ghost`` joins row r of
    ``rhs`` (N x 3, in place) in the order of the row's entries, and the
    column leaves the matrix. The entries are ``-dt val``, the diagonal
    ``1 + dt diag``; columns are sorted in each row (two counting
    transposes) and repeated columns summed.

    Returns ``(indptr, indices, data, overflow)``: int32 indices,
    ``overflow`` the first row with more than ``S`` neighbours (-1 if
    none; then nothing is built).
    """
    cdef Py_ssize_t nb = len(blocks), a, i, k, n, off
    cdef int N = 0, r, c, pos, q, cap = 0, j, bad = -1
    cdef int ns = ghost.shape[0]
    cdef int[::1] col, nnz
    cdef double[::1] val, diag
    cdef double w
    for a in range(nb):
        nnz = blocks[a][2]
        n = nnz.shape[0]
        for i in range(n):
            if nnz[i] > S:
                return None, None, None, N + i
            cap += nnz[i] + 1
        N += n
    ip_np = np.zeros(N + 1, dtype=np.int32)
    ix_np = np.empty(cap, dtype=np.int32)
    a_np = np.empty(cap, dtype=np.float64)
    cdef int[::1] ip = ip_np, ix = ix_np
    cdef double[::1] dat = a_np
    pos = 0
    off = 0
    for a in range(nb):
        col = blocks[a][0]
        val = blocks[a][1]
        nnz = blocks[a][2]
        diag = blocks[a][3]
        n = nnz.shape[0]
        with nogil:
            for i in range(n):
                r = off + i
                ix[pos] = r
                dat[pos] = 1.0 + dt * diag[i]
                pos += 1
                for k in range(i * S, i * S + nnz[i]):
                    c = col[k]
                    if c < 0 or c >= N + ns:
                        bad = r          # not a particle of these arrays
                        continue
                    if c >= N:
                        w = dt * val[k]
                        for j in range(3):
                            rhs[r, j] += w * ghost[c - N, j]
                        continue
                    ix[pos] = c
                    dat[pos] = -dt * val[k]
                    pos += 1
                ip[r + 1] = pos
        off += n
    if bad >= 0:
        raise ValueError('viscous row %d has a column outside the %d fluid '
                         'and %d solid particles' % (bad, N, ns))
    tp_np = np.zeros(N + 1, dtype=np.int32)
    tx_np = np.empty(pos, dtype=np.int32)
    ta_np = np.empty(pos, dtype=np.float64)
    cdef int[::1] tp = tp_np, tx = tx_np
    cdef double[::1] ta = ta_np
    with nogil:
        _transpose(N, N, ip, ix, dat, tp, tx, ta)
        for r in range(N + 1):
            ip[r] = 0
        _transpose(N, N, tp, tx, ta, ip, ix, dat)
        q = _sum_repeats(N, ip, ix, dat)
    return ip_np, ix_np[:q], a_np[:q], -1


def rcm_order(int n, int[::1] ip, int[::1] ix,
              unsigned char[::1] anchored=None, double[::1] weight=None):
    """Reverse Cuthill-McKee order of the graph of a structurally
    symmetric n x n CSR matrix (columns in any order, the diagonal
    anywhere in its row): ``order[k]`` is the old index of new unknown k.

    With ``anchored`` (one flag per node) and ``weight``, returns
    ``(order, pins)``: ``pins`` holds, for every piece of the graph
    without an anchored node, its node of least weight (the first such
    by index). The search that orders the pieces finds them.

    Cuthill & McKee (1969), reversed (George & Liu 1981): a breadth-first
    search from a node of least degree; the unvisited neighbours of each
    node join the queue in increasing degree, a tie in increasing index,
    so the order depends on the graph only, not on the order of the
    columns in a row. A graph in several pieces is searched piece by
    piece, each from its unvisited node of least degree. Degrees do not
    count the diagonal. Compiled: SciPy's reverse_cuthill_mckee took
    0.4-0.7 ms of a 2.8 ms PPE assembly at 5000 unknowns.
    """
    order_np = np.empty(n, dtype=np.int32)
    deg_np = np.zeros(n, dtype=np.int32)
    seen_np = np.zeros(n, dtype=np.uint8)
    cdef int[::1] order = order_np, deg = deg_np
    cdef unsigned char[::1] seen = seen_np
    cdef int i, j, k, p, d, maxdeg = 0, head, tail, first, t, best
    cdef int npins = 0
    cdef bint track = anchored is not None, held
    pins_np = np.empty(n if track else 0, dtype=np.int32)
    cdef int[::1] pins = pins_np
    if n == 0:
        return (order_np, pins_np) if track else order_np
    for i in range(n):
        d = 0
        for p in range(ip[i], ip[i + 1]):
            if ix[p] != i:
                d += 1
        deg[i] = d
        if d > maxdeg:
            maxdeg = d
    # nodes by (degree, index): a counting sort, the seeds of the pieces
    count_np = np.zeros(maxdeg + 2, dtype=np.int32)
    byd_np = np.empty(n, dtype=np.int32)
    cdef int[::1] count = count_np, byd = byd_np
    with nogil:
        for i in range(n):
            count[deg[i] + 1] += 1
        for d in range(maxdeg + 1):
            count[d + 1] += count[d]
        for i in range(n):
            byd[count[deg[i]]] = i
            count[deg[i]] += 1
        tail = 0
        for k in range(n):
            if seen[byd[k]]:
                continue
            seen[byd[k]] = 1
            order[tail] = byd[k]
            tail += 1
            head = tail - 1
            held = False
            best = byd[k]
            while head < tail:
                i = order[head]
                head += 1
                if track:
                    held = held or anchored[i] != 0
                    if weight[i] < weight[best] or (
                            weight[i] == weight[best] and i < best):
                        best = i
                first = tail
                for p in range(ip[i], ip[i + 1]):
                    j = ix[p]
                    if not seen[j]:
                        seen[j] = 1
                        # insertion by (degree, index) among this node's
                        # new neighbours (a few tens at most)
                        t = tail
                        while t > first and (
                                deg[order[t - 1]] > deg[j] or
                                (deg[order[t - 1]] == deg[j] and
                                 order[t - 1] > j)):
                            order[t] = order[t - 1]
                            t -= 1
                        order[t] = j
                        tail += 1
            if track and not held:
                pins[npins] = best
                npins += 1
            if tail == n:
                break
        # reverse
        i, j = 0, n - 1
        while i < j:
            t = order[i]
            order[i] = order[j]
            order[j] = t
            i += 1
            j -= 1
    if track:
        return order_np, pins_np[:npins]
    return order_np




def permute(int n, int[::1] ip, int[::1] ix, double[::1] a,
            int[::1] order):
    """CSR of ``A[order][:, order]`` with sorted columns (``order[k]`` is
    the old index of new row k): two counting transposes, the first of
    which renumbers. Returns (indptr, indices, data) as int32, int32,
    float64."""
    inv_np = np.empty(n, dtype=np.int32)
    cdef int[::1] inv = inv_np
    cdef int k
    for k in range(n):
        inv[order[k]] = k
    tp_np = np.zeros(n + 1, dtype=np.int32)
    tx_np = np.empty(ip[n], dtype=np.int32)
    ta_np = np.empty(ip[n], dtype=np.float64)
    pp_np = np.zeros(n + 1, dtype=np.int32)
    px_np = np.empty(ip[n], dtype=np.int32)
    pa_np = np.empty(ip[n], dtype=np.float64)
    cdef int[::1] tp = tp_np, tx = tx_np, pp = pp_np, px = px_np
    cdef double[::1] ta = ta_np, pa = pa_np
    with nogil:
        _transpose_renumbered(n, ip, ix, a, order, inv, tp, tx, ta)
        _transpose(n, n, tp, tx, ta, pp, px, pa)
    return pp_np, px_np, pa_np


def moved_beyond(double[::1] x, double[::1] y, double[::1] z,
                 double[::1] x0, double[::1] y0, double[::1] z0,
                 double limit2):
    """True when some particle is farther than sqrt(limit2) from where it
    was, (x0, y0, z0): the neighbour skin's test, twice a step, in one
    pass that stops at the first such particle."""
    cdef Py_ssize_t i, n = x.shape[0]
    cdef double dx, dy, dz
    cdef bint far = False
    with nogil:
        for i in range(n):
            dx = x[i] - x0[i]
            dy = y[i] - y0[i]
            dz = z[i] - z0[i]
            if dx * dx + dy * dy + dz * dz > limit2:
                far = True
                break
    return far
