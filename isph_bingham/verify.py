"""The SPH operators against smooth analytic fields at several resolutions.

On the unit square, a lattice of ``n x n`` particles (dx = 1/n, h = hdx
dx, cubic spline) carries smooth fields of wavenumber k = 2 pi; each
operator, compiled by PySPH exactly as a run uses it, is compared with the
exact derivative on the particles farther than 3h from the edges:

- ``velocity_gradient`` (StrainRateStress, eq. S3) of
  u = sin(kx) cos(ky) / k: exact du/dx = cos(kx) cos(ky);
- ``ppe_laplacian`` (PPERows, eq. 13) of p = sin(kx) sin(ky): the rows
  give -<lap p>, exact 2 k^2 p;
- ``pressure_gradient`` (PressureGradient, eqs. 8-9, symmetric) and
  ``corrected_gradient`` (the kernel-corrected form, S6) of the same p;
- ``stress_divergence`` (StrainRateStress + StressDivergence, S3-S4) and
  ``laplacian_viscous`` (ViscousLaplacian, S4b) of the shear flow
  u = sin(ky): exact (eta / rho) d2u/dy2 = -(eta / rho) k^2 sin(ky).

- ``full_viscous``, ``implicit_no_transpose`` and ``explicit_stress``:
  the manufactured variable-viscosity case. The cellular flow
  u = sin(kx) cos(ky) / k, v = -cos(kx) sin(ky) / k (divergence-free)
  with the prescribed viscosity eta = ETA (2 + sin(kx + ky)); exact
  div(2 eta D(u)) / rho from SymPy. ``full_viscous`` is the implicit
  step's operator, its rows (ViscousRows, S8) applied to u plus the
  transpose part (ViscousTranspose, S8b); ``implicit_no_transpose`` the
  rows alone (div(eta grad u), which this flow tells apart: its transpose
  part is as large as the rest); ``explicit_stress`` Sakai's explicit
  operator (StrainRateStress + StressDivergence) with the same eta.

The error of each is max |computed - exact| / max |exact|. Operators that
are not first-order consistent on a lattice (the symmetric ones) keep a
lattice error that does not vanish at fixed hdx: their error falls as
h^2 at coarse resolution and levels off; the corrected gradient converges
at second order. :func:`fitted_order` is the slope of log(error) against
log(dx) (scikit-fem's and PyClaw's convention).
"""
import numpy as np

K = 2.0 * np.pi
RHO = 1000.0
ETA = 2.0
OPERATORS = ('velocity_gradient', 'ppe_laplacian', 'pressure_gradient',
             'corrected_gradient', 'stress_divergence', 'laplacian_viscous',
             'full_viscous', 'implicit_no_transpose', 'explicit_stress',
             'coupled_stress')


def fitted_order(dx, err):
    """Least-squares slope of log(err) against log(dx)."""
    return float(np.polyfit(np.log(dx), np.log(err), 1)[0])


def _block(n, hdx):
    from .geometry import lattice, make_array
    from .scheme import ISPHBinghamScheme
    dx = 1.0 / n
    scheme = ISPHBinghamScheme(['fluid'], [], [], dim=2, dx=dx, hdx=hdx,
                               rho0=RHO, viscous_operator='stress')
    x, y = lattice([0.0, 0.0], [1.0, 1.0], dx)
    pa = make_array('fluid', [x, y], dx, RHO, hdx, 2)
    scheme.setup_properties([pa])
    h = hdx * dx
    inner = ((x > 3 * h) & (x < 1 - 3 * h) & (y > 3 * h) & (y < 1 - 3 * h))
    return scheme, pa, inner


def _evaluators(pa, scheme):
    from pysph.base.kernels import CubicSpline
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from . import equations as eq
    kernel = CubicSpline(dim=2)

    def ev(name, groups):
        return SPHEvaluator([pa], groups, dim=2, kernel=kernel)
    first = ev('first', [
        Group(name='v_rows', equations=[
            eq.NumberDensity('fluid', ['fluid']),
            eq.ZeroDivergence('fluid', None),
            eq.PPERows('fluid', ['fluid'], rho0=RHO, stride=scheme.stride()),
            eq.StrainRateStress('fluid', ['fluid'], tau_y=0.0, eta_p=ETA)]),
        Group(name='v_divtau', equations=[
            eq.StressDivergence('fluid', ['fluid'])])])
    grad = ev('grad', [Group(name='v_gradp', equations=[
        eq.PressureGradient('fluid', ['fluid'], surface_correction=1,
                            dim=2)])])
    lap = ev('lap', [Group(name='v_lap', equations=[
        eq.ViscousLaplacian('fluid', ['fluid'], eta=ETA)])])
    return first, grad, lap


def manufactured():
    """(u, v, eta, ax, ay) of the manufactured variable-viscosity case as
    NumPy functions of (x, y); (ax, ay) = div(2 eta D(u)) / rho, exact."""
    import sympy as sy
    x, y = sy.symbols('x y')
    k = sy.Symbol('k')
    u = sy.sin(k * x) * sy.cos(k * y) / k
    v = -sy.cos(k * x) * sy.sin(k * y) / k
    eta = ETA * (2 + sy.sin(k * x + k * y))
    vel, X = (u, v), (x, y)
    D = [[(sy.diff(vel[a], X[b]) + sy.diff(vel[b], X[a])) / 2
          for b in range(2)] for a in range(2)]
    acc = [sum(sy.diff(2 * eta * D[a][b], X[b]) for b in range(2)) / RHO
           for a in range(2)]
    return [sy.lambdify((x, y), e.subs(k, K), 'numpy')
            for e in (u, v, eta) + tuple(acc)]


def _viscous_evaluators(pa, scheme):
    """(gradient, explicit divergence, implicit rows + transpose) of
    the variable-viscosity case; eta_eff and tau are set between them."""
    from pysph.base.kernels import CubicSpline
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from . import equations as eq
    kernel = CubicSpline(dim=2)
    src = ['fluid']

    def ev(groups):
        return SPHEvaluator([pa], groups, dim=2, kernel=kernel)
    grad = ev([Group(name='m_grad', equations=[
        eq.StrainRateStress('fluid', src, tau_y=0.0, eta_p=ETA, dim=2)])])
    div = ev([Group(name='m_divtau', equations=[
        eq.StressDivergence('fluid', src, dim=2)])])
    rows = ev([Group(name='m_rows', equations=[
        eq.BodyForce('fluid', None),
        eq.ViscousRows('fluid', src, stride=scheme.stride()),
        eq.ViscousTranspose('fluid', src, dim=2)])])
    stress = ev([Group(name='m_stress_rows', equations=[
        eq.StressRows('fluid', src, stride=scheme.stride())])])
    return grad, div, rows, stress


def apply_rows(pa, stride, f):
    """sum_j c_ij (f_j - f_i) of the strided rows of ``pa``."""
    col = pa.ppe_col.reshape(-1, stride)
    val = pa.ppe_val.reshape(-1, stride)
    used = np.arange(stride)[None, :] < pa.ppe_nnz[:, None]
    off = np.where(used, val * f[np.where(used, col, 0)], 0.0).sum(axis=1)
    return off - pa.ppe_diag * f


def coupled_acceleration(pa, stride):
    """(ax, ay) of the implicit step's coupled operator (S8c), the matrix
    a run solves with (viscous.stress_operator), applied to u, v of
    ``pa``."""
    from .ppe import gather_rows
    from .viscous import stress_operator
    rows, cols, vals, _, counts = gather_rows([pa], stride)
    K, b = stress_operator([pa], counts, stride, rows, cols, vals,
                           np.zeros((0, 3)), 2)
    a = (b - K @ np.column_stack([pa.u, pa.v]).ravel()).reshape(-1, 2)
    return a[:, 0], a[:, 1]


def coupled_energy_matrix(n, eta, hdx=1.2, lower_pair_mean=True):
    """M K of the coupled operator (S8c) on the ``n x n`` block, dense,
    with the viscosity ``eta(x, y)`` and a rigid rotation as the velocity
    (it has no strain: its energy must be zero). ``lower_pair_mean=False``
    gives the transpose part eta_eff instead of eta_t."""
    from pysph.base.kernels import CubicSpline
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from . import equations as eq
    from .ppe import gather_rows
    from .viscous import stress_operator
    scheme, pa, _ = _block(n, hdx)
    S = scheme.stride()
    pa.add_property('ppe_grad', stride=3 * S)
    pa.add_property('eta_t')
    pa.eta_eff[:] = eta(pa.x, pa.y)
    SPHEvaluator([pa], [Group(name='e_stress_rows', equations=[
        eq.StressRows('fluid', ['fluid'], stride=S)])], dim=2,
        kernel=CubicSpline(dim=2)).evaluate(0.0, 1e-3)
    if not lower_pair_mean:
        pa.eta_t[:] = pa.eta_eff
    rows, cols, vals, _, counts = gather_rows([pa], S)
    K, _ = stress_operator([pa], counts, S, rows, cols, vals,
                           np.zeros((0, 3)), 2)
    MK = (np.repeat(pa.m, 2)[:, None] * K.toarray())
    return 0.5 * (MK + MK.T), np.column_stack([-pa.y, pa.x]).ravel()


def variable_viscosity_errors(n, hdx=1.2):
    """{operator: relative error} of the manufactured variable-viscosity
    case on an ``n x n`` lattice."""
    scheme, pa, inner = _block(n, hdx)
    pa.add_property('ppe_grad', stride=3 * scheme.stride())
    pa.add_property('eta_t')
    grad, div, rows, stress = _viscous_evaluators(pa, scheme)
    fu, fv, feta, fax, fay = manufactured()
    x, y = pa.x, pa.y
    pa.u[:], pa.v[:], pa.w[:] = fu(x, y), fv(x, y), 0.0
    ex = np.column_stack([fax(x, y), fay(x, y)])[inner]

    def rel(ax, ay):
        err = np.column_stack([ax, ay])[inner] - ex
        return float(np.abs(err).max() / np.abs(ex).max())
    grad.evaluate(0.0, 1e-3)
    eta = feta(x, y)
    pa.eta_eff[:] = eta
    L = pa.gradv.reshape(-1, 9)
    pa.tau[:] = (eta[:, None] * (L + L.reshape(-1, 3, 3).transpose(
        0, 2, 1).reshape(-1, 9))).ravel()
    div.evaluate(0.0, 1e-3)
    out = dict(explicit_stress=rel(pa.au, pa.av))
    rows.evaluate(0.0, 1e-3)
    S = scheme.stride()
    lu, lv = apply_rows(pa, S, pa.u), apply_rows(pa, S, pa.v)
    out['implicit_no_transpose'] = rel(lu, lv)
    out['full_viscous'] = rel(lu + pa.au, lv + pa.av)
    stress.evaluate(0.0, 1e-3)
    out['coupled_stress'] = rel(*coupled_acceleration(pa, S))
    return out


def _rel(computed, exact):
    return float(np.abs(computed - exact).max() / np.abs(exact).max())


def operator_errors(n, hdx=1.2):
    """{operator: relative error} on an ``n x n`` lattice."""
    scheme, pa, inner = _block(n, hdx)
    first, grad, lap = _evaluators(pa, scheme)
    x, y = pa.x, pa.y
    out = {}
    # velocity gradient and PPE rows
    pa.u[:] = np.sin(K * x) * np.cos(K * y) / K
    pa.v[:] = 0.0
    first.evaluate(0.0, 1e-3)
    g = pa.gradv.reshape(-1, 9)
    out['velocity_gradient'] = _rel(g[inner, 0],
                                    (np.cos(K * x) * np.cos(K * y))[inner])
    p = np.sin(K * x) * np.sin(K * y)
    S = scheme.stride()
    Ap = -apply_rows(pa, S, p)                  # -<lap p>
    out['ppe_laplacian'] = _rel(Ap[inner], (2 * K * K * p)[inner])
    # pressure gradients: a = -(1/rho) grad p
    exact_ax = -(K * np.cos(K * x) * np.sin(K * y)) / RHO
    for name, surf in (('pressure_gradient', 0.0), ('corrected_gradient',
                                                    1.0)):
        pa.p[:] = p
        pa.surf[:] = surf
        grad.evaluate(0.0, 1e-3)
        out[name] = _rel(pa.au[inner], exact_ax[inner])
    pa.surf[:] = 0.0
    # viscous terms of a shear flow u = sin(ky)
    pa.u[:] = np.sin(K * y)
    exact_visc = -(ETA / RHO) * K * K * np.sin(K * y)
    first.evaluate(0.0, 1e-3)
    out['stress_divergence'] = _rel(pa.au[inner], exact_visc[inner])
    lap.evaluate(0.0, 1e-3)
    out['laplacian_viscous'] = _rel(pa.au[inner], exact_visc[inner])
    out.update(variable_viscosity_errors(n, hdx))
    return out


def convergence(ns=(16, 32, 64), hdx=1.2):
    """Errors of every operator at each ``n`` and the fitted orders."""
    rows = {n: operator_errors(n, hdx) for n in ns}
    dx = [1.0 / n for n in ns]
    return dict(n=list(ns), dx=dx, hdx=hdx,
                errors={op: [rows[n][op] for n in ns] for op in OPERATORS},
                order={op: fitted_order(dx, [rows[n][op] for n in ns])
                       for op in OPERATORS})
