"""SPH equations of the ISPH-Bingham projection method (docs/theory.md, "Discretisation").

Sections, in the order a time step uses them:

1. no-slip ghost velocity of the solid particles
2. velocity gradient -> strain rate -> Pi -> eta_eff -> stress -> divergence
3. particle number density
4. PPE rows (strided) and source
5. solid pressure and the symmetric pressure gradient

Conventions (PySPH): ``XIJ = x_i - x_j``, ``DWIJ = grad_i W_ij``; a 3x3
tensor ``T`` is stored with stride 9 as ``T[9*i + 3*a + b] = T_ab``. Particle
volume is ``V_j = m_j / rho_j``. Solid (``boundary`` and ``wall``) arrays hold
their no-slip *ghost* velocity in ``u, v, w``; the walls themselves are at
rest.
"""
from math import acos, cos, fabs, sqrt  # noqa: F401 (compiled: libc's)

from compyle.api import declare
from pysph.sph.equation import Equation

from .rheology import (biviscosity_viscosity, biviscosity_yielded,
                       effective_viscosity, is_yielded,
                       papanastasiou_viscosity, papanastasiou_yielded)


# ---------------------------------------------------------------------------
# 1. No-slip ghost velocity
# ---------------------------------------------------------------------------
class GhostVelocity(Equation):
    r"""**No-slip ghost velocity of a solid particle**

    The velocity of the fluid, Shepard-interpolated to the solid particle,
    :math:`\tilde{\mathbf{u}}_w = \sum_f \mathbf{u}_f W_{wf} / \sum_f
    W_{wf}`, is mirrored so that the velocity vanishes on the wall surface
    (Eq. (22) in [Adami2012], wall at rest): :math:`\mathbf{u}_w =
    -\tilde{\mathbf{u}}_w`.

    That mirror assumes the interpolated fluid velocity sits as far inside
    the fluid as the solid particle sits inside the wall; it sits deeper
    (the Shepard-weighted fluid position :math:`\tilde{\mathbf{x}}_w` is at
    least dx/2 from the surface), so the mirror overstates the wall shear
    by a first-order error. With ``extrapolate = 1`` the velocity is
    extrapolated linearly through the surface instead (Morris et al. 1997,
    with the solid particle's own distance to the surface ``wdist`` from
    the geometry):

    .. math::
        \mathbf{u}_w = -\frac{d_w}{\tilde{d}_f}\tilde{\mathbf{u}}_w,
        \qquad \tilde{d}_f = \max(|\tilde{\mathbf{x}}_w - \mathbf{x}_w|
        - d_w,\ d_w / \mathrm{cap})

    (``cap`` bounds the factor where fluid touches the wall). Solid
    particles with no fluid neighbour get zero velocity. Requires
    ``wsum``, ``xf`` (stride 3) and ``wdist`` on the destination.
    """

    def __init__(self, dest, sources, extrapolate=0, cap=4.0):
        self.extrapolate = extrapolate
        self.cap = cap
        super().__init__(dest, sources)

    def initialize(self, d_idx, d_u, d_v, d_w, d_wsum, d_xf):
        d_u[d_idx] = 0.0
        d_v[d_idx] = 0.0
        d_w[d_idx] = 0.0
        d_wsum[d_idx] = 0.0
        d_xf[3 * d_idx] = 0.0
        d_xf[3 * d_idx + 1] = 0.0
        d_xf[3 * d_idx + 2] = 0.0

    def loop(self, d_idx, s_idx, d_u, d_v, d_w, d_wsum, d_xf, s_u, s_v, s_w,
             XIJ, WIJ):
        d_u[d_idx] += s_u[s_idx] * WIJ
        d_v[d_idx] += s_v[s_idx] * WIJ
        d_w[d_idx] += s_w[s_idx] * WIJ
        d_wsum[d_idx] += WIJ
        if self.extrapolate == 1:
            # x_f - x_w = -XIJ
            d_xf[3 * d_idx] -= XIJ[0] * WIJ
            d_xf[3 * d_idx + 1] -= XIJ[1] * WIJ
            d_xf[3 * d_idx + 2] -= XIJ[2] * WIJ

    def post_loop(self, d_idx, d_u, d_v, d_w, d_wsum, d_xf, d_wdist):
        fac = 1.0
        if d_wsum[d_idx] > 1e-12:
            if self.extrapolate == 1 and d_wdist[d_idx] > 0.0:
                dx = d_xf[3 * d_idx] / d_wsum[d_idx]
                dy = d_xf[3 * d_idx + 1] / d_wsum[d_idx]
                dz = d_xf[3 * d_idx + 2] / d_wsum[d_idx]
                dfl = sqrt(dx * dx + dy * dy + dz * dz) - d_wdist[d_idx]
                if dfl < d_wdist[d_idx] / self.cap:
                    dfl = d_wdist[d_idx] / self.cap
                fac = d_wdist[d_idx] / dfl
            d_u[d_idx] = -fac * d_u[d_idx] / d_wsum[d_idx]
            d_v[d_idx] = -fac * d_v[d_idx] / d_wsum[d_idx]
            d_w[d_idx] = -fac * d_w[d_idx] / d_wsum[d_idx]


# ---------------------------------------------------------------------------
# 2. Viscous term from first derivatives only (Sakai's two-stage operator)
# ---------------------------------------------------------------------------
def separation(xi=0.0, yi=0.0, zi=0.0, xj=0.0, yj=0.0, zj=0.0,
               xij=[0.0, 0.0, 0.0]):
    """x_i - x_j into ``xij`` and |x_i - x_j|^2 returned, formed as PySPH
    forms ``XIJ`` and ``R2IJ`` in its pair loops, so that the equations
    with their own neighbour loop (``loop_all``) give the pair loop's sums
    to the bit; the defaults only type the arguments."""
    xij[0] = xi - xj
    xij[1] = yi - yj
    xij[2] = zi - zj
    return xij[0] * xij[0] + xij[1] * xij[1] + xij[2] * xij[2]


class StrainRateLaw(Equation):
    """The part of :class:`StrainRateStress` and :class:`WetStrainRateStress`
    that is not the neighbour loop: the law and the stress from ``gradv``."""

    def __init__(self, dest, sources, tau_y=0.0, eta_p=1e-3, beta=0.5,
                 law=0, m_reg=1000.0, dim=3):
        self.dim = dim
        self.tau_y = tau_y
        self.eta_p = eta_p
        self.beta = beta
        self.law = law
        self.m_reg = m_reg
        super().__init__(dest, sources)

    def _get_helpers_(self):
        # callees first: the generated code defines them in this order
        return [biviscosity_viscosity, biviscosity_yielded,
                papanastasiou_viscosity, papanastasiou_yielded,
                effective_viscosity, is_yielded]

    def initialize(self, d_idx, d_gradv):
        i = declare('int')
        for i in range(9):
            d_gradv[9 * d_idx + i] = 0.0

    def post_loop(self, d_idx, d_gradv, d_tau, d_Pi, d_eta_eff, d_yielded):
        a, b = declare('int', 2)
        Dab = 0.0
        Pi = 0.0
        for a in range(3):
            for b in range(3):
                Dab = 0.5 * (d_gradv[9 * d_idx + 3 * a + b] +
                             d_gradv[9 * d_idx + 3 * b + a])
                Pi += 2.0 * Dab * Dab
        eta = effective_viscosity(Pi, self.tau_y, self.eta_p, self.beta,
                                  self.law, self.m_reg)
        d_Pi[d_idx] = Pi
        d_eta_eff[d_idx] = eta
        d_yielded[d_idx] = is_yielded(Pi, self.tau_y, self.eta_p, self.beta,
                                      self.law, self.m_reg)
        for a in range(3):
            for b in range(3):
                d_tau[9 * d_idx + 3 * a + b] = eta * (
                    d_gradv[9 * d_idx + 3 * a + b] +
                    d_gradv[9 * d_idx + 3 * b + a])


class StrainRateStress(StrainRateLaw):
    r"""**Velocity gradient, strain rate, Pi, effective viscosity and stress**

    Step 1 of the projection (docs/theory.md) and eq. (17):

    .. math::
        L_i = \sum_j V_j (\mathbf{u}_j - \mathbf{u}_i)\otimes\nabla_i W_{ij},
        \quad D = \tfrac12 (L + L^T), \quad \Pi = 2 D:D,

    .. math::
        \tau_i = 2\,\eta_\mathrm{eff}(\Pi_i)\, D_i

    with :math:`\eta_\mathrm{eff}` from :func:`rheology.effective_viscosity`
    (eqs. (14)-(16)). Writes ``gradv`` (stride 9), ``tau`` (stride 9),
    ``Pi``, ``eta_eff`` and ``yielded`` (1 yielded, 0 plug).
    """

    def loop(self, d_idx, s_idx, s_m, s_rho, d_u, d_v, d_w, s_u, s_v, s_w,
             d_gradv, DWIJ):
        a, b = declare('int', 2)
        uji = declare('matrix(3)')
        Vj = s_m[s_idx] / s_rho[s_idx]
        uji[0] = s_u[s_idx] - d_u[d_idx]
        uji[1] = s_v[s_idx] - d_v[d_idx]
        uji[2] = s_w[s_idx] - d_w[d_idx]
        # the leading dim x dim block only: the rest is zero in 2D
        for a in range(self.dim):
            for b in range(self.dim):
                d_gradv[9 * d_idx + 3 * a + b] += Vj * uji[a] * DWIJ[b]


class WetStrainRateStress(StrainRateLaw):
    r"""**:class:`StrainRateStress` of the solid particles that touch fluid**

    A solid particle with no fluid within its kernel support (``wsum`` of
    :class:`GhostVelocity` zero: a *dry* one) is nobody's neighbour in a
    fluid equation, so its stress and viscosity are never read; it keeps
    a zero gradient. In 3D most of a plate is dry, and a pair loop would
    still visit every one of its neighbours and evaluate the kernel
    gradient for each. Here the neighbour loop is the equation's own
    (``loop_all``) and a dry particle leaves at once; a wet one sums the
    same terms in the same order as :class:`StrainRateStress`, its pair
    quantities formed as PySPH forms ``XIJ``, ``RIJ``, ``HIJ`` and ``DWIJ``,
    so the result is the same to the bit.
    """

    def _get_helpers_(self):
        return StrainRateLaw._get_helpers_(self) + [separation]

    def loop_all(self, d_idx, d_x, d_y, d_z, d_h, d_u, d_v, d_w, d_gradv,
                 d_wsum, s_x, s_y, s_z, s_h, s_m, s_rho, s_u, s_v, s_w,
                 SPH_KERNEL, NBRS, N_NBRS):
        a, b, k, s_idx = declare('int', 4)
        xij = declare('matrix(3)')
        dwij = declare('matrix(3)')
        uji = declare('matrix(3)')
        if d_wsum[d_idx] > 0.0:
            for k in range(N_NBRS):
                s_idx = NBRS[k]
                rij = sqrt(separation(d_x[d_idx], d_y[d_idx], d_z[d_idx],
                                      s_x[s_idx], s_y[s_idx], s_z[s_idx],
                                      xij))
                hij = 0.5 * (d_h[d_idx] + s_h[s_idx])
                SPH_KERNEL.gradient(xij, rij, hij, dwij)
                Vj = s_m[s_idx] / s_rho[s_idx]
                uji[0] = s_u[s_idx] - d_u[d_idx]
                uji[1] = s_v[s_idx] - d_v[d_idx]
                uji[2] = s_w[s_idx] - d_w[d_idx]
                for a in range(self.dim):
                    for b in range(self.dim):
                        d_gradv[9 * d_idx + 3 * a + b] += \
                            Vj * uji[a] * dwij[b]


class BodyForce(Equation):
    """**Gravity only**: ``au = gx`` etc., for runs without a viscous term."""

    def __init__(self, dest, sources=None, gx=0.0, gy=0.0, gz=0.0):
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super().__init__(dest, sources)

    def initialize(self, d_idx, d_au, d_av, d_aw):
        d_au[d_idx] = self.gx
        d_av[d_idx] = self.gy
        d_aw[d_idx] = self.gz


class StressDivergence(BodyForce):
    r"""**Divergence of the deviatoric stress, plus gravity**

    Momentum-conserving symmetric first derivative of the stress (the
    viscous part of eq. (2)):

    .. math::
        \left(\frac{\nabla\cdot\tau}{\rho}\right)_i = \sum_j m_j
        \left(\frac{\tau_i}{\rho_i^2} + \frac{\tau_j}{\rho_j^2}\right)
        \cdot\nabla_i W_{ij}

    Sets ``au, av, aw`` to this plus the body force ``(gx, gy, gz)``
    (``initialize`` from :class:`BodyForce`). Only the leading ``dim``
    components are summed (the others are zero in 2D). With ``wall = 1``
    (solid sources, the scheme's ``wall_viscosity = 'fluid'``) a source
    carries the destination's own stress, :math:`\tau_j = \tau_i`: the
    fluid's stress continued through the wall (docs/theory.md, "Wall
    viscosity").
    """

    def __init__(self, dest, sources=None, gx=0.0, gy=0.0, gz=0.0, dim=3,
                 wall=0):
        self.dim = dim
        self.wall = wall
        super().__init__(dest, sources, gx, gy, gz)

    def loop(self, d_idx, s_idx, d_rho, s_rho, s_m, d_tau, s_tau, d_au, d_av,
             d_aw, DWIJ):
        a, b = declare('int', 2)
        acc = declare('matrix(3)')
        ri = 1.0 / (d_rho[d_idx] * d_rho[d_idx])
        rj = 1.0 / (s_rho[s_idx] * s_rho[s_idx])
        for a in range(3):
            acc[a] = 0.0
        for a in range(self.dim):
            for b in range(self.dim):
                if self.wall == 1:
                    acc[a] += d_tau[9 * d_idx + 3 * a + b] * (ri + rj) * \
                        DWIJ[b]
                else:
                    acc[a] += (d_tau[9 * d_idx + 3 * a + b] * ri +
                               s_tau[9 * s_idx + 3 * a + b] * rj) * DWIJ[b]
        d_au[d_idx] += s_m[s_idx] * acc[0]
        d_av[d_idx] += s_m[s_idx] * acc[1]
        d_aw[d_idx] += s_m[s_idx] * acc[2]


class ViscousLaplacian(BodyForce):
    r"""**Viscous term of a Newtonian fluid in one pass, plus gravity**
    (Morris et al. 1997)

    For a constant viscosity :math:`\eta` (``tau_y = 0``) the divergence of
    the stress is :math:`\eta\nabla^2\mathbf{u}` (incompressible flow),
    taken with the Laplacian of the PPE (eq. (13)) in one neighbour loop:

    .. math::
        \left(\frac{\eta}{\rho}\nabla^2\mathbf{u}\right)_i = \sum_j
        \frac{2\eta}{\rho_i} V_j \frac{|\mathbf{x}_{ij}\cdot\nabla_i
        W_{ij}|}{|\mathbf{x}_{ij}|^2 + \epsilon^2}(\mathbf{u}_j -
        \mathbf{u}_i),\qquad \epsilon = 0.01 h

    the explicit form of the rows of the implicit step
    (:class:`ViscousRows`, whose harmonic mean of equal viscosities is
    :math:`\eta`). Solid neighbours enter with their no-slip ghost velocity.
    Sets ``au, av, aw`` to this plus ``(gx, gy, gz)`` and ``eta_eff`` to
    :math:`\eta`. Replaces :class:`StrainRateStress` +
    :class:`StressDivergence` (two loops, the solids' strain rate included)
    where the viscosity is constant.
    """

    def __init__(self, dest, sources=None, eta=1e-3, gx=0.0, gy=0.0, gz=0.0):
        self.eta = eta
        super().__init__(dest, sources, gx, gy, gz)

    def initialize(self, d_idx, d_au, d_av, d_aw, d_eta_eff):
        d_au[d_idx] = self.gx
        d_av[d_idx] = self.gy
        d_aw[d_idx] = self.gz
        d_eta_eff[d_idx] = self.eta

    def loop(self, d_idx, s_idx, s_m, s_rho, d_rho, d_u, d_v, d_w, s_u, s_v,
             s_w, d_au, d_av, d_aw, XIJ, DWIJ, R2IJ, HIJ):
        if R2IJ > 1e-24:
            xdw = XIJ[0] * DWIJ[0] + XIJ[1] * DWIJ[1] + XIJ[2] * DWIJ[2]
            c = 2.0 * self.eta / d_rho[d_idx] * s_m[s_idx] / s_rho[s_idx] * \
                fabs(xdw) / (R2IJ + 1e-4 * HIJ * HIJ)
            d_au[d_idx] += c * (s_u[s_idx] - d_u[d_idx])
            d_av[d_idx] += c * (s_v[s_idx] - d_v[d_idx])
            d_aw[d_idx] += c * (s_w[s_idx] - d_w[d_idx])


class ViscousTranspose(Equation):
    r"""**The transpose part of the variable-viscosity stress**, explicit

    The implicit rows (:class:`ViscousRows`) are
    :math:`\nabla\cdot(\eta\nabla\mathbf{u})/\rho`; the divergence of
    the full stress :math:`2\eta D` adds the divergence of
    :math:`S = \eta(\nabla\mathbf{u})^T`, taken here from the current
    velocities (lagged, as eta_eff is) in the symmetric form of
    :class:`StressDivergence`:

    .. math::
        \left(\frac{\nabla\cdot S}{\rho}\right)_i = \sum_j m_j
        \left(\frac{S_i}{\rho_i^2} + \frac{S_j}{\rho_j^2}\right)
        \cdot\nabla_i W_{ij},\qquad S_i = \eta_i L_i^T

    with ``gradv`` (L) and ``eta_eff`` of :class:`StrainRateStress`. Adds
    to ``au, av, aw`` (after the body force). Explicit, it is not stable
    at a stiff regularisation (a velocity perturbation in a plug changes
    S by eta_0 |grad du|), so the scheme leaves it off unless asked
    (``--viscous-transpose``, docs/theory.md S8b).
    """

    def __init__(self, dest, sources, dim=3):
        self.dim = dim
        super().__init__(dest, sources)

    def loop(self, d_idx, s_idx, s_m, d_rho, s_rho, d_eta_eff, s_eta_eff,
             d_gradv, s_gradv, d_au, d_av, d_aw, DWIJ):
        a, b = declare('int', 2)
        acc = declare('matrix(3)')
        ci = d_eta_eff[d_idx] / (d_rho[d_idx] * d_rho[d_idx])
        cj = s_eta_eff[s_idx] / (s_rho[s_idx] * s_rho[s_idx])
        for a in range(3):
            acc[a] = 0.0
        # S_ab = eta L_ba, L_ba = gradv[3 b + a]
        for a in range(self.dim):
            for b in range(self.dim):
                acc[a] += (ci * d_gradv[9 * d_idx + 3 * b + a] +
                           cj * s_gradv[9 * s_idx + 3 * b + a]) * DWIJ[b]
        d_au[d_idx] += s_m[s_idx] * acc[0]
        d_av[d_idx] += s_m[s_idx] * acc[1]
        d_aw[d_idx] += s_m[s_idx] * acc[2]


def row_coefficient(viscous=0, eta_i=0.0, eta_j=0.0, rho_i=0.0, m_j=0.0,
                    rho_j=0.0, xdw=0.0, r2=0.0, hij=0.0):
    """c_ij of :class:`StridedRows` (0 beyond the kernel support); the
    defaults only type the arguments for the compiled code."""
    w = 2.0
    if viscous == 1:
        # 2 x the harmonic mean of the viscosities: the stress, not the
        # viscosity, is continuous where eta jumps at a yield surface
        w = 4.0 * eta_i * eta_j / ((eta_i + eta_j) * rho_i)
    return w * m_j / rho_j * fabs(xdw) / (r2 + 1e-4 * hij * hij)


class StridedRows(Equation):
    r"""Base of the equations that write matrix rows into the strided
    properties ``ppe_col``/``ppe_val`` (``stride`` entries per row),
    ``ppe_diag`` and the neighbour count ``ppe_nnz``.

    The coefficient of neighbour j is

    .. math::
        c_{ij} = w_{ij}\,V_j \frac{|\mathbf{x}_{ij}\cdot\nabla_i W_{ij}|}
                 {|\mathbf{x}_{ij}|^2 + \epsilon^2},\qquad \epsilon = 0.01 h

    with ``w = 2`` for the PPE (eq. (13)) and
    ``w = 4 eta_i eta_j / ((eta_i + eta_j) rho_i)`` for the viscous rows
    (``viscous = 1``); with ``wall = 1`` (solid sources, the scheme's
    ``wall_viscosity = 'fluid'``) eta_j is the destination's own eta_i,
    so that the pair's viscosity is the fluid particle's (docs/theory.md,
    "Wall viscosity").
    """

    def __init__(self, dest, sources, stride=64, viscous=0, wall=0):
        self.stride = stride
        self.viscous = viscous
        self.wall = wall
        super().__init__(dest, sources)

    def _get_helpers_(self):
        return [row_coefficient]

    def initialize(self, d_idx, d_ppe_nnz, d_ppe_diag):
        d_ppe_nnz[d_idx] = 0
        d_ppe_diag[d_idx] = 0.0

    def loop(self, d_idx, s_idx, s_m, s_rho, d_rho, d_eta_eff, s_eta_eff,
             s_prow, d_ppe_nnz, d_ppe_diag, d_ppe_col, d_ppe_val,
             XIJ, DWIJ, R2IJ, HIJ):
        k = declare('int')
        if R2IJ > 1e-24:
            xdw = XIJ[0] * DWIJ[0] + XIJ[1] * DWIJ[1] + XIJ[2] * DWIJ[2]
            ej = d_eta_eff[d_idx] if self.wall == 1 else s_eta_eff[s_idx]
            c = row_coefficient(self.viscous, d_eta_eff[d_idx], ej,
                                d_rho[d_idx], s_m[s_idx], s_rho[s_idx], xdw,
                                R2IJ, HIJ)
            # c = 0 beyond the kernel support (neighbours.py lists pairs
            # out to a skin): no entry, as if the pair were not listed
            if c != 0.0:
                d_ppe_diag[d_idx] += c
                k = d_ppe_nnz[d_idx]
                if k < self.stride:
                    d_ppe_col[d_idx * self.stride + k] = s_prow[s_idx]
                    d_ppe_val[d_idx * self.stride + k] = c
                d_ppe_nnz[d_idx] = k + 1


class ViscousRows(StridedRows):
    r"""**Rows of the semi-implicit viscous operator** (Morris et al. 1997)

    .. math::
        \left(\frac{\nabla\cdot(\eta\nabla\mathbf{u})}{\rho}\right)_i
        = \sum_j c_{ij}(\mathbf{u}_j - \mathbf{u}_i),\quad
        c_{ij} = \frac{V_j}{\rho_i}\frac{4\eta_i\eta_j}{\eta_i + \eta_j}
        \frac{|\mathbf{x}_{ij}\cdot\nabla_i W_{ij}|}{|\mathbf{x}_{ij}|^2
        + \epsilon^2}

    with ``eta_eff`` from :class:`StrainRateStress` (lagged); the harmonic
    mean (instead of Morris' arithmetic mean) keeps the shear stress
    continuous across a yield surface where eta jumps. Written into
    the same strided row storage as :class:`PPERows` (the viscous solve of
    stage 0 is done before the PPE rows of stage 1 overwrite it); columns
    are global numbers over fluid, boundary and wall arrays.
    """

    def __init__(self, dest, sources, stride=64, wall=0):
        super().__init__(dest, sources, stride, viscous=1, wall=wall)


class StressRows(ViscousRows):
    r"""**Rows of the coupled full-stress viscous operator** (S8c)

    The rows of :class:`ViscousRows` and, per entry, the kernel-gradient
    coefficient :math:`\mathbf{g}_{ij} = V_j\nabla_i W_{ij}` of the
    velocity gradient (S3), :math:`L_i = \sum_j (\mathbf{u}_j -
    \mathbf{u}_i)\otimes\mathbf{g}_{ij}`, in ``ppe_grad`` (3 per slot);
    :class:`viscous.ViscousSystem` builds from them the transpose part
    div(eta (grad u)^T) / rho as the adjoint of that gradient, so that the
    velocity components are solved for together. ``eta_t``, the viscosity
    of the transpose part, is the smallest of eta_i and the pair means
    2 eta_i eta_j / (eta_i + eta_j) over the neighbours: that keeps the
    operator positive where eta jumps (docs/theory.md, S8c).
    """

    def initialize(self, d_idx, d_ppe_nnz, d_ppe_diag, d_eta_t, d_eta_eff):
        d_ppe_nnz[d_idx] = 0
        d_ppe_diag[d_idx] = 0.0
        d_eta_t[d_idx] = d_eta_eff[d_idx]

    def loop(self, d_idx, s_idx, s_m, s_rho, d_rho, d_eta_eff, s_eta_eff,
             s_prow, d_ppe_nnz, d_ppe_diag, d_ppe_col, d_ppe_val,
             d_ppe_grad, d_eta_t, XIJ, DWIJ, R2IJ, HIJ):
        k, a = declare('int', 2)
        if R2IJ > 1e-24:
            xdw = XIJ[0] * DWIJ[0] + XIJ[1] * DWIJ[1] + XIJ[2] * DWIJ[2]
            ei = d_eta_eff[d_idx]
            ej = ei if self.wall == 1 else s_eta_eff[s_idx]
            c = row_coefficient(1, ei, ej, d_rho[d_idx], s_m[s_idx],
                                s_rho[s_idx], xdw, R2IJ, HIJ)
            if c != 0.0:
                d_eta_t[d_idx] = min(d_eta_t[d_idx], 2.0 * ei * ej / (ei + ej))
                d_ppe_diag[d_idx] += c
                k = d_ppe_nnz[d_idx]
                if k < self.stride:
                    d_ppe_col[d_idx * self.stride + k] = s_prow[s_idx]
                    d_ppe_val[d_idx * self.stride + k] = c
                    for a in range(3):
                        d_ppe_grad[3 * (d_idx * self.stride + k) + a] = \
                            s_m[s_idx] / s_rho[s_idx] * DWIJ[a]
                d_ppe_nnz[d_idx] = k + 1


# ---------------------------------------------------------------------------
# 3. Particle number density
# ---------------------------------------------------------------------------
class FluidNumberDensity(Equation):
    """**Fluid part of the number density**, ``nf`` (wet/dry solid test)."""

    def initialize(self, d_idx, d_nf):
        d_nf[d_idx] = 0.0

    def loop(self, d_idx, d_nf, WIJ):
        d_nf[d_idx] += WIJ


class NumberDensity(Equation):
    r"""**Particle number density** (docs/theory.md, eq. (S2), self term included)

    .. math:: n_i = \sum_j W(|\mathbf{x}_i - \mathbf{x}_j|, h)

    over fluid, boundary and wall particles. Incompressibility is
    :math:`n = n_0` with ``n0`` the interior value of the initial lattice.
    """

    def initialize(self, d_idx, d_n):
        d_n[d_idx] = 0.0

    def loop(self, d_idx, d_n, WIJ):
        d_n[d_idx] += WIJ


class SupportCut(Equation):
    r"""**How far the kernel support is cut**: the concentration gradient

    .. math:: \mathbf{g}_i = \sum_j V_j \nabla_i W_{ij}

    over fluid, boundary and wall particles at the predicted positions,
    into ``gc`` (stride 3). It vanishes where the support is full,
    whatever the spacing (a uniformly dilated neighbourhood reads as a
    number-density deficit, not as a cut), and reaches about 0.6 / h on a
    flat free surface. :class:`PPERows` reads :math:`|\mathbf{g}_i| h`
    when the scheme's ``surface_test`` is ``cut`` (docs/theory.md,
    "Free-surface test"), and :class:`integrator.ProjectionStep` shifts
    the particles along it (``--shift``); the scheme adds it only where
    one of them reads it.
    """

    def initialize(self, d_idx, d_gc):
        d_gc[3 * d_idx] = 0.0
        d_gc[3 * d_idx + 1] = 0.0
        d_gc[3 * d_idx + 2] = 0.0

    def loop(self, d_idx, s_idx, d_gc, s_m, s_rho, DWIJ):
        Vj = s_m[s_idx] / s_rho[s_idx]
        d_gc[3 * d_idx] += Vj * DWIJ[0]
        d_gc[3 * d_idx + 1] += Vj * DWIJ[1]
        d_gc[3 * d_idx + 2] += Vj * DWIJ[2]


class VelocityDivergence(Equation):
    r"""**Divergence of the predicted velocity** (for the mixed PPE source)

    .. math::
        (\nabla\cdot\mathbf{u}^*)_i = \sum_j V_j (\mathbf{u}^*_j -
        \mathbf{u}^*_i)\cdot\nabla_i W_{ij}

    ``solid_source = 1`` for solid sources (at rest: ``u_j = 0``, their
    ghost velocity is not used); ``rest = 1`` for a solid destination.
    Requires ``divu``; initialise it with :class:`ZeroDivergence`.
    """

    def __init__(self, dest, sources, rest=0, solid_source=0):
        self.rest = rest
        self.solid_source = solid_source
        super().__init__(dest, sources)

    def loop(self, d_idx, s_idx, s_m, s_rho, d_u, d_v, d_w, s_u, s_v, s_w,
             d_divu, DWIJ):
        fi = 1.0 - self.rest
        fj = 1.0 - self.solid_source
        du = fj * s_u[s_idx] - fi * d_u[d_idx]
        dv = fj * s_v[s_idx] - fi * d_v[d_idx]
        dw = fj * s_w[s_idx] - fi * d_w[d_idx]
        d_divu[d_idx] += s_m[s_idx] / s_rho[s_idx] * (
            du * DWIJ[0] + dv * DWIJ[1] + dw * DWIJ[2])


class ZeroDivergence(Equation):
    """Sets ``divu = 0`` before the :class:`VelocityDivergence` sums."""

    def initialize(self, d_idx, d_divu):
        d_divu[d_idx] = 0.0


# ---------------------------------------------------------------------------
# 4. PPE rows and source
# ---------------------------------------------------------------------------
class PPERows(StridedRows):
    r"""**Rows of the pressure Poisson equation** (eqs. (12)-(13))

    The Laplacian of Sakai et al. in matrix form, ``A = -<lap>``:

    .. math::
        c_{ij} = \frac{2 V_j |\mathbf{x}_{ij}\cdot\nabla_i W_{ij}|}
                 {|\mathbf{x}_{ij}|^2 + \epsilon^2},\qquad
        A_{ii} = \sum_j c_{ij},\quad A_{ij} = -c_{ij}

    and the source :math:`b_i = \gamma\,(\rho_0/\Delta t^2)(n^*_i - n_0)/n_0`
    so that :math:`A p = b` is eq. (12) (``gamma`` is 1 in the paper; here
    :math:`\gamma = \min(\text{relax}, \Delta t / t_c)` with
    ``relax_time`` :math:`t_c`, so that a small step does not make the
    density correction stiffer: its time scale stays :math:`\ge t_c`). A solid (boundary) row, ``solid = 1``, is Dirichlet when it is
    dry (``nf``, the fluid part of its number density, is zero). Its
    reference number density is its own initial value if the fluid touches
    it at the start (beside a free surface at rest its support is cut, and
    n0 would read that as a deficit and suck the contact line into the
    wall), and n0 if it is dry at the start (a floor wetted later would
    otherwise read the arriving fluid as a compression and lift it off).
    With ``cover = 1`` (the scheme's ``wall_reference = 'covered'``) that
    reference then rises to :math:`\min(n^*_i, n_0)` whenever the fluid
    covers the particle more than it did: a solid particle cut at the
    start beside the fluid's edge (a gate's foot, a column's corner) that
    the flow later covers would otherwise read its cover as a compression
    of up to a quarter for as long as the run lasts. With ``mixed = 1`` the source is the stabilised mix
    :math:`b_i = -(\rho_0/\Delta t)(\nabla\cdot\mathbf{u}^*)_i +
    \gamma(\rho_0/\Delta t^2)(n^*_i - n_0)/n_0` (divergence-free projection
    plus a relaxed density correction, as in Asai et al. 2012). A particle with :math:`n^*_i < \beta_s n_0` is on the free surface
    (``surf = 1``, Dirichlet p = 0). With ``surface_cut`` > 0 (the
    scheme's ``surface_test = 'cut'``) a fluid particle so flagged stays
    interior when its support is cut less than that, :math:`|g_i| h <`
    ``surface_cut`` (``gc`` of :class:`SupportCut`), unless
    :math:`n^*_i <` ``n_top`` :math:`n_0`: its deficit is a dilation, not
    a surface. With ``ramp`` > 0 (``--surface-ramp``) a fluid particle
    with :math:`\beta_s - r \le n^*_i/n_0 < \beta_s` stays an unknown
    with the weight :math:`w = (\beta_s - n^*_i/n_0)/r`: its diagonal
    gains :math:`w/(1-w)\,A_{ii}` (symmetric, so the matrix stays SPD)
    and its source is scaled by :math:`1 - w`, so that :math:`p_i` goes
    from the interior row's value at :math:`\beta_s` to 0 continuously;
    below the band it is Dirichlet.

    Off-diagonal entries go to the strided properties ``ppe_col`` (global
    column: the source's ``prow``, :func:`ppe.number_rows`) and
    ``ppe_val``, ``stride`` per row;
    ``ppe_nnz`` counts *all* neighbours, so a count above ``stride`` reveals
    an overflow (checked in :mod:`ppe`, never silent).
    """

    def __init__(self, dest, sources, rho0=1000.0, beta_s=0.97, relax=1.0,
                 mixed=0, solid=0, stride=64, relax_time=0.0,
                 surface_cut=0.0, n_top=0.0, ramp=0.0, cover=0):
        self.cover = cover
        self.ramp = ramp
        self.surface_cut = surface_cut
        self.n_top = n_top
        self.solid = solid
        self.rho0 = rho0
        self.beta_s = beta_s
        self.relax = relax
        self.relax_time = relax_time
        self.mixed = mixed
        super().__init__(dest, sources, stride)

    def post_loop(self, d_idx, d_n, d_n0, d_n_ref, d_nf, d_surf, d_ppe_rhs,
                  d_divu, d_gc, d_h, d_ppe_diag, dt):
        # Reference number density: n0 for fluid (set at start). A solid
        # particle records it at the first evaluation (d_n_ref < 0 until
        # then): its own value if the fluid touches it at the start (its
        # support may be cut by the free surface), else n0, the value of a
        # wall fully covered by the fluid lattice.
        if d_n_ref[d_idx] < 0.0:
            if d_nf[d_idx] > 1e-6 * d_n0[0]:
                d_n_ref[d_idx] = d_n[d_idx]
            else:
                d_n_ref[d_idx] = d_n0[0]
        # cover = 1: a solid particle that the fluid covers more than it
        # did when its reference was recorded (a floor beyond a gate or a
        # column's edge, cut at the start, later under the flow) takes that
        # cover as its reference, up to n0; only a density above n0 then
        # reads as a compression
        if self.cover == 1 and d_n[d_idx] > d_n_ref[d_idx]:
            d_n_ref[d_idx] = min(d_n[d_idx], d_n0[0])
        nref = d_n_ref[d_idx]
        d_surf[d_idx] = 0.0
        # with a ramp, the blended surface's weight: 0 interior, 1 p = 0
        wsurf = 0.0
        if d_n[d_idx] < self.beta_s * nref:
            d_surf[d_idx] = 1.0
            if self.surface_cut > 0.0 and self.solid == 0 and \
                    d_n[d_idx] >= self.n_top * nref:
                cut = sqrt(d_gc[3 * d_idx] * d_gc[3 * d_idx] +
                           d_gc[3 * d_idx + 1] * d_gc[3 * d_idx + 1] +
                           d_gc[3 * d_idx + 2] * d_gc[3 * d_idx + 2])
                if cut * d_h[d_idx] < self.surface_cut:
                    d_surf[d_idx] = 0.0
            if d_surf[d_idx] > 0.5 and self.ramp > 0.0 and self.solid == 0:
                wsurf = (self.beta_s - d_n[d_idx] / nref) / self.ramp
                if wsurf < 1.0:
                    d_surf[d_idx] = 0.0
        if self.solid == 1 and d_nf[d_idx] < 1e-6 * nref:
            d_surf[d_idx] = 1.0      # a dry solid particle: p = 0
        # Eq. (12): <lap p> = -(rho0/dt^2)(n* - n0)/n0, and A = -<lap>;
        # gamma = min(relax, dt / relax_time): the density error is
        # corrected over at least relax_time whatever the step
        g = self.relax
        if self.relax_time > 0.0:
            if dt < g * self.relax_time:
                g = dt / self.relax_time
        d_ppe_rhs[d_idx] = g * self.rho0 / (dt * dt) * (
            d_n[d_idx] - nref) / nref
        if self.mixed == 1:
            d_ppe_rhs[d_idx] -= self.rho0 / dt * d_divu[d_idx]
        if d_surf[d_idx] < 0.5 and wsurf > 0.0:
            # a penalty w / (1 - w) A_ii on p_i and the source faded by
            # 1 - w: p_i goes to 0 continuously as w goes to 1
            d_ppe_diag[d_idx] += wsurf / (1.0 - wsurf) * d_ppe_diag[d_idx]
            d_ppe_rhs[d_idx] *= 1.0 - wsurf


class WetSolidRows(Equation):
    r"""**The solid sources of a boundary particle's PPE row, where it is
    wet**

    What :class:`NumberDensity` and, with ``entries = 1``,
    :class:`PPERows` add for the solid sources of a boundary particle (its
    fluid sources stay with those equations, which run first), in the
    equation's own neighbour loop (``loop_all``). A boundary particle that
    its fluid sources leave dry (``nf < 1e-6 n_ref``, the test of
    :meth:`PPERows.post_loop`) is a Dirichlet row (p = 0) whatever its
    solid neighbours add, so it leaves at once: in 3D most of a plate is
    dry, and a pair loop would visit all its solid neighbours. A wet one
    gets the same terms in the same order as in the pair loop, its pair
    quantities formed as PySPH forms ``XIJ``, ``R2IJ``, ``HIJ``, ``WIJ``
    and ``DWIJ``, so its row is the same to the bit. (A dry particle's
    ``n`` then holds only its fluid part; nothing reads it.) The velocity
    divergence of a boundary particle has no solid part: both are at rest.
    """

    def __init__(self, dest, sources, stride=64, entries=1):
        self.stride = stride
        self.entries = entries
        super().__init__(dest, sources)

    def _get_helpers_(self):
        return [row_coefficient, separation]

    def loop_all(self, d_idx, d_x, d_y, d_z, d_h, d_rho, d_n, d_nf, d_n_ref,
                 d_n0, d_eta_eff, d_ppe_nnz, d_ppe_diag, d_ppe_col,
                 d_ppe_val, s_x, s_y, s_z, s_h, s_m, s_rho, s_eta_eff,
                 s_prow, SPH_KERNEL, NBRS, N_NBRS):
        i, j, s_idx = declare('int', 3)
        xij = declare('matrix(3)')
        dwij = declare('matrix(3)')
        nref = d_n_ref[d_idx]
        if nref < 0.0:
            nref = d_n0[0]      # not recorded yet: PPERows would take n0
        if d_nf[d_idx] >= 1e-6 * nref:
            for j in range(N_NBRS):
                s_idx = NBRS[j]
                r2ij = separation(d_x[d_idx], d_y[d_idx], d_z[d_idx],
                                  s_x[s_idx], s_y[s_idx], s_z[s_idx], xij)
                rij = sqrt(r2ij)
                hij = 0.5 * (d_h[d_idx] + s_h[s_idx])
                d_n[d_idx] += SPH_KERNEL.kernel(xij, rij, hij)
                if self.entries == 1 and r2ij > 1e-24:
                    SPH_KERNEL.gradient(xij, rij, hij, dwij)
                    xdw = xij[0] * dwij[0] + xij[1] * dwij[1] + \
                        xij[2] * dwij[2]
                    c = row_coefficient(0, d_eta_eff[d_idx],
                                        s_eta_eff[s_idx], d_rho[d_idx],
                                        s_m[s_idx], s_rho[s_idx], xdw, r2ij,
                                        hij)
                    if c != 0.0:
                        d_ppe_diag[d_idx] += c
                        i = d_ppe_nnz[d_idx]
                        if i < self.stride:
                            d_ppe_col[d_idx * self.stride + i] = \
                                s_prow[s_idx]
                            d_ppe_val[d_idx * self.stride + i] = c
                        d_ppe_nnz[d_idx] = i + 1


# ---------------------------------------------------------------------------
# 5. Pressure of the dummy walls and the pressure gradient
# ---------------------------------------------------------------------------
class WallPressure(Equation):
    r"""**Pressure of the outer (dummy) wall particles**

    The wall layers outside the PPE need a pressure so that the symmetric
    gradient near a wall sees a full kernel support. It is extrapolated from
    the fluid with the hydrostatic correction of Eq. (27) in [Adami2012]
    (walls at rest):

    .. math::
        p_w = \frac{\sum_f p_f W_{wf} + \mathbf{g}\cdot\sum_f \rho_f
        \mathbf{x}_{wf} W_{wf}}{\sum_f W_{wf}}

    clamped at zero (a wall pushes, it does not pull). The scheme gives it
    the fluid sources and :class:`WetWallSources` the boundary ones, so a
    wall with no fluid in its support keeps p = 0.
    """

    def __init__(self, dest, sources, gx=0.0, gy=0.0, gz=0.0):
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super().__init__(dest, sources)

    def initialize(self, d_idx, d_p, d_wsum):
        d_p[d_idx] = 0.0
        d_wsum[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_p, d_wsum, s_p, s_rho, XIJ, WIJ):
        gdotx = self.gx * XIJ[0] + self.gy * XIJ[1] + self.gz * XIJ[2]
        d_p[d_idx] += (s_p[s_idx] + s_rho[s_idx] * gdotx) * WIJ
        d_wsum[d_idx] += WIJ

    def post_loop(self, d_idx, d_p, d_wsum):
        if d_wsum[d_idx] > 1e-12:
            d_p[d_idx] /= d_wsum[d_idx]
        # A wall pushes, it does not pull: above a free surface the
        # hydrostatic correction would give p_w < 0 and suck fluid in.
        if d_p[d_idx] < 0.0:
            d_p[d_idx] = 0.0


class WetWallSources(Equation):
    r"""**The boundary sources of :class:`WallPressure`, for wet walls**

    What :class:`WallPressure` adds for the boundary particles, in the
    equation's own neighbour loop (``loop_all``), after its fluid sources
    (which it sums first, in the same group). A wall particle whose fluid
    sum is zero (``wsum`` at that point holds only it) has no fluid within
    its kernel support, so no fluid particle reads its pressure in the
    gradient that follows; it keeps p = 0 and leaves at once, where a pair
    loop would visit all its boundary neighbours (in 3D most of a plate's
    walls are dry). A wet one gets the same terms in the same order, its
    pair quantities formed as PySPH forms ``XIJ``, ``RIJ``, ``HIJ`` and
    ``WIJ``, so its pressure is the same to the bit.
    """

    def __init__(self, dest, sources, gx=0.0, gy=0.0, gz=0.0):
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super().__init__(dest, sources)

    def _get_helpers_(self):
        return [separation]

    def loop_all(self, d_idx, d_x, d_y, d_z, d_h, d_p, d_wsum, s_x, s_y, s_z,
                 s_h, s_p, s_rho, SPH_KERNEL, NBRS, N_NBRS):
        j, s_idx = declare('int', 2)
        xij = declare('matrix(3)')
        if d_wsum[d_idx] > 0.0:
            for j in range(N_NBRS):
                s_idx = NBRS[j]
                rij = sqrt(separation(d_x[d_idx], d_y[d_idx], d_z[d_idx],
                                      s_x[s_idx], s_y[s_idx], s_z[s_idx],
                                      xij))
                hij = 0.5 * (d_h[d_idx] + s_h[s_idx])
                wij = SPH_KERNEL.kernel(xij, rij, hij)
                gdotx = self.gx * xij[0] + self.gy * xij[1] + \
                    self.gz * xij[2]
                d_p[d_idx] += (s_p[s_idx] + s_rho[s_idx] * gdotx) * wij
                d_wsum[d_idx] += wij


class PressureGradient(Equation):
    r"""**Pressure gradient of the correction step**

    The symmetric form of eqs. (8)-(9) conserves linear and angular
    momentum:

    .. math::
        \left(\frac{\nabla p}{\rho}\right)_i = \sum_j m_j
        \left(\frac{p_i}{\rho_i^2} + \frac{p_j}{\rho_j^2}\right)
        \nabla_i W_{ij}

    On a free-surface particle (``surf = 1``, p = 0) its kernel support is
    cut and this sum gives only about half of the true gradient, so the
    surface layer is not held up against gravity and falls into the fluid.
    With ``surface_correction = 1`` a surface particle uses instead the
    kernel-corrected form (Bonet & Lok 1999)

    .. math::
        \left(\frac{\nabla p}{\rho}\right)_i = \frac{M_i}{\rho_i}
        \sum_j V_j (p_j - p_i)\nabla_i W_{ij},\qquad
        M_i = \left(\sum_j V_j (\mathbf{x}_j - \mathbf{x}_i)\otimes
        \nabla_i W_{ij}\right)^{-1},

    exact for a linear pressure even where the support is cut. Both sums
    are taken in the same neighbour loop (the sum of :math:`M_i^{-1}` goes
    to ``gcm``, stride 9); only the leading ``dim`` x ``dim`` block of
    :math:`M_i^{-1}` is inverted (the rest is the identity).

    :math:`M_i^{-1} = L_i` is symmetric (a radial kernel's gradient lies
    along :math:`\mathbf{x}_{ij}`), and where the support is one-sided in
    some direction -- a filament one particle wide, a particle ahead of the
    front -- its eigenvalue in that direction goes to zero and the inverse
    multiplies the sum's noise without bound. With ``floor`` > 0 an
    eigenvalue below ``floor`` is raised to it (:math:`L_i = V \Lambda
    V^T`, :math:`M_i = V \max(\Lambda, \lambda_c)^{-1} V^T`): directions
    supported at least as well as that keep the exact correction, the
    others are amplified at most ``1 / floor`` times. The scheme's floor
    is the smallest eigenvalue of :math:`L` at a right-angle corner of the
    initial lattice (docs/theory.md, S6b). With ``floor`` = 0 a block whose
    determinant is below 1e-6 keeps the uncorrected sum.

    Sets ``au, av, aw`` to :math:`-(\nabla p/\rho)_i`.
    """

    def __init__(self, dest, sources, surface_correction=0, dim=3,
                 floor=0.0):
        self.surface_correction = surface_correction
        self.dim = dim
        self.floor = floor
        super().__init__(dest, sources)

    def initialize(self, d_idx, d_au, d_av, d_aw, d_gcm):
        i = declare('int')
        d_au[d_idx] = 0.0
        d_av[d_idx] = 0.0
        d_aw[d_idx] = 0.0
        for i in range(9):
            d_gcm[9 * d_idx + i] = 0.0

    def loop(self, d_idx, s_idx, d_p, s_p, d_rho, s_rho, s_m, d_au, d_av,
             d_aw, d_surf, d_gcm, XIJ, DWIJ):
        a, b = declare('int', 2)
        Vj = s_m[s_idx] / s_rho[s_idx]
        if self.surface_correction == 1 and d_surf[d_idx] > 0.5:
            fac = -s_m[s_idx] / s_rho[s_idx] * (s_p[s_idx] - d_p[d_idx]) / \
                d_rho[d_idx]
            for a in range(self.dim):
                for b in range(self.dim):
                    d_gcm[9 * d_idx + 3 * a + b] -= Vj * XIJ[a] * DWIJ[b]
        else:
            fac = -s_m[s_idx] * (
                d_p[d_idx] / (d_rho[d_idx] * d_rho[d_idx]) +
                s_p[s_idx] / (s_rho[s_idx] * s_rho[s_idx]))
        d_au[d_idx] += fac * DWIJ[0]
        d_av[d_idx] += fac * DWIJ[1]
        d_aw[d_idx] += fac * DWIJ[2]

    def post_loop(self, d_idx, d_au, d_av, d_aw, d_surf, d_gcm):
        a, b, k, sweep, p, q, ok = declare('int', 7)
        m = declare('matrix(9)')
        inv = declare('matrix(9)')
        sym = declare('matrix(9)')
        vec = declare('matrix(9)')
        g = declare('matrix(3)')
        if self.surface_correction == 1 and d_surf[d_idx] > 0.5:
            for a in range(3):
                for b in range(3):
                    if a >= self.dim or b >= self.dim:
                        m[3 * a + b] = 1.0 if a == b else 0.0
                    else:
                        m[3 * a + b] = d_gcm[9 * d_idx + 3 * a + b]
            det = (m[0] * (m[4] * m[8] - m[5] * m[7]) -
                   m[1] * (m[3] * m[8] - m[5] * m[6]) +
                   m[2] * (m[3] * m[7] - m[4] * m[6]))
            ok = 0
            lo = 1.0
            if self.floor > 0.0:
                # smallest eigenvalue of the symmetric part, in closed form
                s01 = 0.5 * (m[1] + m[3])
                s02 = 0.5 * (m[2] + m[6])
                s12 = 0.5 * (m[5] + m[7])
                off = s01 * s01 + s02 * s02 + s12 * s12
                tr = (m[0] + m[4] + m[8]) / 3.0
                if off == 0.0:
                    lo = min(m[0], min(m[4], m[8]))
                else:
                    b0 = m[0] - tr
                    b4 = m[4] - tr
                    b8 = m[8] - tr
                    pp = sqrt((b0 * b0 + b4 * b4 + b8 * b8 + 2.0 * off) / 6.0)
                    r = (b0 * (b4 * b8 - s12 * s12) -
                         s01 * (s01 * b8 - s12 * s02) +
                         s02 * (s01 * s12 - b4 * s02)) / (2.0 * pp * pp * pp)
                    r = max(-1.0, min(1.0, r))
                    lo = tr + 2.0 * pp * cos(acos(r) / 3.0 +
                                             2.0943951023931957)
            if self.floor > 0.0 and lo < self.floor:
                # L = V diag(lambda) V^T by Jacobi rotations, then the
                # inverse with each eigenvalue raised to the floor
                for a in range(9):
                    sym[a] = 0.5 * (m[a] + m[3 * (a % 3) + a // 3])
                    vec[a] = 1.0 if a % 4 == 0 else 0.0
                for sweep in range(16):
                    for k in range(3):
                        p = 0 if k < 2 else 1
                        q = 1 if k == 0 else 2
                        apq = sym[3 * p + q]
                        if fabs(apq) <= 1e-15 * (fabs(sym[4 * p]) +
                                                 fabs(sym[4 * q])):
                            continue
                        theta = (sym[4 * q] - sym[4 * p]) / (2.0 * apq)
                        t = 1.0 / (fabs(theta) + sqrt(theta * theta + 1.0))
                        if theta < 0.0:
                            t = -t
                        c = 1.0 / sqrt(t * t + 1.0)
                        sn = t * c
                        # L J and V J (columns p, q), then J^T (L J) (rows)
                        for a in range(3):
                            x1 = sym[3 * a + p]
                            x2 = sym[3 * a + q]
                            sym[3 * a + p] = c * x1 - sn * x2
                            sym[3 * a + q] = sn * x1 + c * x2
                            x1 = vec[3 * a + p]
                            x2 = vec[3 * a + q]
                            vec[3 * a + p] = c * x1 - sn * x2
                            vec[3 * a + q] = sn * x1 + c * x2
                        for a in range(3):
                            x1 = sym[3 * p + a]
                            x2 = sym[3 * q + a]
                            sym[3 * p + a] = c * x1 - sn * x2
                            sym[3 * q + a] = sn * x1 + c * x2
                for a in range(3):
                    for b in range(3):
                        inv[3 * a + b] = 0.0
                        for k in range(3):
                            inv[3 * a + b] += vec[3 * a + k] * vec[
                                3 * b + k] / max(sym[4 * k], self.floor)
                ok = 1
            elif fabs(det) >= 1e-6:
                # (with no floor: too few neighbours to correct below this,
                # and the uncorrected sum is kept)
                inv[0] = (m[4] * m[8] - m[5] * m[7]) / det
                inv[1] = (m[2] * m[7] - m[1] * m[8]) / det
                inv[2] = (m[1] * m[5] - m[2] * m[4]) / det
                inv[3] = (m[5] * m[6] - m[3] * m[8]) / det
                inv[4] = (m[0] * m[8] - m[2] * m[6]) / det
                inv[5] = (m[2] * m[3] - m[0] * m[5]) / det
                inv[6] = (m[3] * m[7] - m[4] * m[6]) / det
                inv[7] = (m[1] * m[6] - m[0] * m[7]) / det
                inv[8] = (m[0] * m[4] - m[1] * m[3]) / det
                ok = 1
            if ok == 1:
                g[0] = d_au[d_idx]
                g[1] = d_av[d_idx]
                g[2] = d_aw[d_idx]
                d_au[d_idx] = inv[0] * g[0] + inv[1] * g[1] + inv[2] * g[2]
                d_av[d_idx] = inv[3] * g[0] + inv[4] * g[1] + inv[5] * g[2]
                d_aw[d_idx] = inv[6] * g[0] + inv[7] * g[1] + inv[8] * g[2]
