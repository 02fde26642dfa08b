"""Viscosity laws of fresh concrete (SPEC.md section 2), pure Python/NumPy.

One scalar function, :func:`effective_viscosity`, is the single source of the
rheology: the compiled SPH equations call it (PySPH transpiles it into the
generated Cython, see ``equations.StrainRateStress``), and the tests and the
exact solutions call it through :func:`eta_eff` on NumPy arrays.

Notation (docs/theory.md):

    Pi      = 2 D_ij D_ij             second invariant of the strain rate (eq. 17)
    pi_c    = beta tau_y / eta_p      critical strain rate                (eq. 16)
    Pi_c    = (2 pi_c)^2
    eta_eff = eta_p + tau_y/sqrt(Pi)      if Pi >= Pi_c  (yielded,   eq. 14)
            = eta_0 = eta_p (1 + 1/(2 beta)) otherwise   (unyielded, eq. 15)

``law`` selects the model: 0 bi-viscosity (the paper), 1 Papanastasiou
regularisation ``eta_p + tau_y (1 - exp(-m sqrt(Pi)))/sqrt(Pi)``.
"""
from math import exp, sqrt

import numpy as np

BIVISCOSITY = 0
PAPANASTASIOU = 1
LAWS = {'biviscosity': BIVISCOSITY, 'papanastasiou': PAPANASTASIOU}


def effective_viscosity(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5, law=0,
                        m_reg=1000.0):
    """Effective viscosity [Pa s] for the second invariant ``Pi`` [1/s^2].

    Scalar code on purpose: PySPH compiles it into the equations.
    ``tau_y = 0`` gives ``eta_p`` (Newtonian) for both laws.
    """
    sPi = sqrt(max(Pi, 0.0))
    if tau_y <= 0.0:
        return eta_p
    if law == 1:
        # Papanastasiou: the limit sPi -> 0 is eta_p + tau_y m.
        if sPi * m_reg < 1e-8:
            return eta_p + tau_y * m_reg
        return eta_p + tau_y * (1.0 - exp(-m_reg * sPi)) / sPi
    # Bi-viscosity, eqs. (14)-(16): sqrt(Pi_c) = 2 pi_c = 2 beta tau_y / eta_p.
    sPi_c = 2.0 * beta * tau_y / eta_p
    if sPi >= sPi_c:
        return eta_p + tau_y / sPi
    return eta_p + tau_y / sPi_c


def is_yielded(Pi=0.0, tau_y=0.0, eta_p=1.0, beta=0.5):
    """1.0 where the bi-viscosity material is yielded (Pi >= Pi_c), else 0.0.

    With ``tau_y = 0`` everything is yielded.
    """
    if tau_y <= 0.0:
        return 1.0
    sPi_c = 2.0 * beta * tau_y / eta_p
    if sqrt(max(Pi, 0.0)) >= sPi_c:
        return 1.0
    return 0.0


_eta_vec = np.vectorize(effective_viscosity, otypes=[float])
_yield_vec = np.vectorize(is_yielded, otypes=[float])


def eta_eff(Pi, tau_y, eta_p, beta=0.5, law='biviscosity', m_reg=1000.0):
    """:func:`effective_viscosity` on arrays; ``law`` by name or number."""
    code = LAWS[law] if isinstance(law, str) else int(law)
    return _eta_vec(np.asarray(Pi, dtype=float), tau_y, eta_p, beta, code,
                    m_reg)


def yielded(Pi, tau_y, eta_p, beta=0.5):
    """:func:`is_yielded` on arrays."""
    return _yield_vec(np.asarray(Pi, dtype=float), tau_y, eta_p, beta)


def eta_0(eta_p, beta):
    """Unyielded (plug) viscosity of the bi-viscosity law, eq. (15)."""
    return eta_p * (1.0 + 1.0 / (2.0 * beta))


def critical_shear_rate(tau_y, eta_p, beta):
    """gamma_c = sqrt(Pi_c) = 2 beta tau_y / eta_p [1/s]."""
    return 2.0 * beta * tau_y / eta_p


def max_viscosity(tau_y, eta_p, beta, law='biviscosity', m_reg=1000.0):
    """Largest viscosity the law can return (the explicit-step limit uses it)."""
    if tau_y <= 0.0:
        return eta_p
    code = LAWS[law] if isinstance(law, str) else int(law)
    if code == PAPANASTASIOU:
        return eta_p + tau_y * m_reg
    return eta_0(eta_p, beta)


def shear_stress(gamma_dot, tau_y, eta_p, beta=0.5, law='biviscosity',
                 m_reg=1000.0):
    """Shear stress tau = eta_eff(gamma_dot^2) gamma_dot in simple shear."""
    g = np.abs(np.asarray(gamma_dot, dtype=float))
    return eta_eff(g * g, tau_y, eta_p, beta, law, m_reg) * g
