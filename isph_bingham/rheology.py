"""Viscosity laws of fresh concrete, pure Python/NumPy.

Each law is one entry of :data:`LAWS`: a :class:`Law` holding its
effective viscosity, its yielded test, the scheme parameters it reads and
its largest viscosity. The compiled equations, the command line
(``--rheology``), the explicit time-step limit and the exact solutions all
read that entry. The scalar functions are plain Python on purpose: PySPH
transpiles them into the generated Cython (``equations.StrainRateStress``
calls :func:`effective_viscosity` and :func:`is_yielded`, which branch on
the law's ``code``).

Notation (docs/theory.md):

    Pi      = 2 D_ij D_ij             second invariant of the strain rate (eq. 17)
    gamma   = sqrt(Pi)                equivalent shear rate (simple shear: du/dy)
    pi_c    = beta tau_y / eta_p      critical strain rate                (eq. 16)
    bi-viscosity (the paper):
    eta_eff = eta_p + tau_y / gamma               if gamma >= 2 pi_c  (yielded, eq. 14)
            = eta_0 = eta_p (1 + 1/(2 beta))      otherwise           (plug,    eq. 15)
    Papanastasiou:
    eta_eff = eta_p + tau_y (1 - exp(-m gamma)) / gamma

A material is *yielded* where the law says so: for the bi-viscosity law
where gamma >= 2 pi_c (the branch of eq. 14); for Papanastasiou's, which
has no sharp switch, where the shear stress eta_eff gamma reaches tau_y.
``tau_y = 0`` is Newtonian (``eta_p``) and yielded everywhere, for every
law.

To add a law: write its two scalar functions below, add a branch for its
code to :func:`effective_viscosity` and :func:`is_yielded`, and one
:class:`Law` to :data:`LAWS`.
"""
from dataclasses import dataclass
from math import exp, sqrt
from typing import Callable, Tuple

import numpy as np


# Bi-viscosity, eqs. (14)-(16): sqrt(Pi_c) = 2 pi_c = 2 beta tau_y / eta_p.
def biviscosity_viscosity(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5,
                          m_reg=1000.0):
    sPi = sqrt(max(Pi, 0.0))
    sPi_c = 2.0 * beta * tau_y / eta_p
    if sPi >= sPi_c:
        return eta_p + tau_y / sPi
    return eta_p + tau_y / sPi_c


def biviscosity_yielded(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5,
                        m_reg=1000.0):
    sPi_c = 2.0 * beta * tau_y / eta_p
    if sqrt(max(Pi, 0.0)) >= sPi_c:
        return 1.0
    return 0.0


def papanastasiou_viscosity(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5,
                            m_reg=1000.0):
    sPi = sqrt(max(Pi, 0.0))
    # the limit sPi -> 0 is eta_p + tau_y m
    if sPi * m_reg < 1e-8:
        return eta_p + tau_y * m_reg
    return eta_p + tau_y * (1.0 - exp(-m_reg * sPi)) / sPi


def papanastasiou_yielded(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5,
                          m_reg=1000.0):
    # stress eta_p g + tau_y (1 - exp(-m g)) >= tau_y
    sPi = sqrt(max(Pi, 0.0))
    if eta_p * sPi >= tau_y * exp(-m_reg * sPi):
        return 1.0
    return 0.0


def effective_viscosity(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5, law=0,
                        m_reg=1000.0):
    """Effective viscosity [Pa s] of law number ``law`` at ``Pi`` [1/s^2]."""
    if tau_y <= 0.0:
        return eta_p
    if law == 1:
        return papanastasiou_viscosity(Pi, tau_y, eta_p, beta, m_reg)
    return biviscosity_viscosity(Pi, tau_y, eta_p, beta, m_reg)


def is_yielded(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5, law=0,
               m_reg=1000.0):
    """1.0 where law number ``law`` is yielded at ``Pi``, else 0.0."""
    if tau_y <= 0.0:
        return 1.0
    if law == 1:
        return papanastasiou_yielded(Pi, tau_y, eta_p, beta, m_reg)
    return biviscosity_yielded(Pi, tau_y, eta_p, beta, m_reg)


@dataclass(frozen=True)
class Law:
    """One viscosity law: ``code`` is the number the compiled equations
    branch on; ``parameters`` the scheme parameters it reads beside
    ``tau_y`` and ``eta_p``; ``max_viscosity(tau_y, eta_p, beta, m_reg)``
    its largest viscosity (the explicit time-step limit uses it)."""
    name: str
    code: int
    viscosity: Callable
    yielded: Callable
    parameters: Tuple[str, ...]
    max_viscosity: Callable
    description: str
    #: (tau_y, eta_p, gamma_c) -> {parameter: value} giving the critical
    #: strain rate gamma_c, below which the law is a plug of viscosity
    #: about tau_y / gamma_c
    from_rate: Callable = None


def eta_0(eta_p, beta):
    """Unyielded (plug) viscosity of the bi-viscosity law, eq. (15)."""
    return eta_p * (1.0 + 1.0 / (2.0 * beta))


LAWS = {law.name: law for law in (
    Law('biviscosity', 0, biviscosity_viscosity, biviscosity_yielded,
        ('beta',), lambda tau_y, eta_p, beta, m_reg: eta_0(eta_p, beta),
        'bi-viscosity (the paper, eqs. 14-16): eta_0 below the critical '
        'rate 2 beta tau_y / eta_p',
        lambda tau_y, eta_p, gamma_c: dict(beta=gamma_c * eta_p /
                                           (2.0 * tau_y))),
    Law('papanastasiou', 1, papanastasiou_viscosity, papanastasiou_yielded,
        ('m_reg',), lambda tau_y, eta_p, beta, m_reg: eta_p + tau_y * m_reg,
        'Papanastasiou: eta_p + tau_y (1 - exp(-m gamma)) / gamma',
        lambda tau_y, eta_p, gamma_c: dict(m_reg=1.0 / gamma_c)),
)}


def get_law(name_or_code):
    """The :class:`Law` of a name or a code."""
    if isinstance(name_or_code, Law):
        return name_or_code
    if isinstance(name_or_code, str):
        return LAWS[name_or_code]
    return [v for v in LAWS.values() if v.code == int(name_or_code)][0]


_eta_vec = np.vectorize(effective_viscosity, otypes=[float])
_yield_vec = np.vectorize(is_yielded, otypes=[float])


def eta_eff(Pi, tau_y, eta_p, beta=0.5, law='biviscosity', m_reg=1000.0):
    """:func:`effective_viscosity` on arrays; ``law`` by name or number."""
    code = get_law(law).code
    return _eta_vec(np.asarray(Pi, dtype=float), tau_y, eta_p, beta, code,
                    m_reg)


def yielded(Pi, tau_y, eta_p, beta=0.5, law='biviscosity', m_reg=1000.0):
    """:func:`is_yielded` on arrays; ``law`` by name or number."""
    code = get_law(law).code
    return _yield_vec(np.asarray(Pi, dtype=float), tau_y, eta_p, beta, code,
                      m_reg)


def critical_shear_rate(tau_y, eta_p, beta):
    """gamma_c = sqrt(Pi_c) = 2 beta tau_y / eta_p [1/s]."""
    return 2.0 * beta * tau_y / eta_p


#: the default regularisation bounds the creep of the unyielded material,
#: gamma_c H, by this fraction of the stop speed (docs/theory.md)
CREEP_FRACTION = 0.1


def scale_rate(stop_speed, height, fraction=CREEP_FRACTION):
    """The critical strain rate gamma_c = fraction stop_speed / height
    [1/s]: a plug of depth ``height`` [m] that is held at its yield stress
    creeps, at most, at gamma_c height = fraction x the speed at which a
    front counts as stopped."""
    return fraction * stop_speed / height


def regularise(law, tau_y, eta_p, gamma_c):
    """{parameter: value} of ``law`` for the critical strain rate
    ``gamma_c`` [1/s] (beta for bi-viscosity, m for Papanastasiou)."""
    return get_law(law).from_rate(tau_y, eta_p, gamma_c)


def max_viscosity(tau_y, eta_p, beta, law='biviscosity', m_reg=1000.0):
    """Largest viscosity the law can return (the explicit-step limit uses it)."""
    if tau_y <= 0.0:
        return eta_p
    return get_law(law).max_viscosity(tau_y, eta_p, beta, m_reg)


def shear_stress(gamma_dot, tau_y, eta_p, beta=0.5, law='biviscosity',
                 m_reg=1000.0):
    """Shear stress tau = eta_eff(gamma_dot^2) gamma_dot in simple shear."""
    g = np.abs(np.asarray(gamma_dot, dtype=float))
    return eta_eff(g * g, tau_y, eta_p, beta, law, m_reg) * g
