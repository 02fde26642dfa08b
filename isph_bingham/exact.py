"""Exact solutions the Bingham scenes are checked against.

Plane Poiseuille flow of half-width H driven by G = rho f [Pa/m]: the shear
stress is tau(y) = G |y| (y from the centre line) whatever the law, so the
velocity follows by integrating the shear rate of the law from the wall
(no slip at |y| = H).
"""
import numpy as np

from .rheology import eta_0


def bingham_poiseuille(y, H, G, tau_y, eta_p):
    """Ideal Bingham: plug |y| < y0 = tau_y/G, else
    u = [G (H^2 - y^2) - 2 tau_y (H - |y|)] / (2 eta_p)."""
    a = np.minimum(np.abs(np.asarray(y, float)), H)
    y0 = min(tau_y / G, H)
    a = np.maximum(a, y0)
    return (G * (H * H - a * a) - 2 * tau_y * (H - a)) / (2 * eta_p)


def biviscosity_yield_surface(H, G, tau_y, eta_p, beta):
    """|y| where the bi-viscosity fluid switches: tau = tau_y (1 + 2 beta)."""
    return min(tau_y * (1 + 2 * beta) / G, H)


def biviscosity_poiseuille(y, H, G, tau_y, eta_p, beta):
    """Bi-viscosity law (SPEC eqs. 14-16): yielded (Bingham) for
    |y| >= yc, Newtonian with eta_0 in the pseudo-plug |y| < yc."""
    a = np.minimum(np.abs(np.asarray(y, float)), H)
    yc = biviscosity_yield_surface(H, G, tau_y, eta_p, beta)
    e0 = eta_0(eta_p, beta) if tau_y > 0 else eta_p
    outer = (G * (H * H - a * a) - 2 * tau_y * (H - a)) / (2 * eta_p)
    if tau_y <= 0:
        return outer
    u_c = (G * (H * H - yc * yc) - 2 * tau_y * (H - yc)) / (2 * eta_p)
    inner = u_c + G * (yc * yc - a * a) / (2 * e0)
    return np.where(a >= yc, outer, inner)


def lubrication_runout(area, tau_y, rho, g):
    """Arrested 2D runout x_N = (3 A / (2 sqrt(2 B)))^(2/3), B = tau_y/(rho g),
    of a yield-stress column of area A released against a back wall."""
    B = tau_y / (rho * g)
    return (3.0 * area / (2.0 * np.sqrt(2.0 * B))) ** (2.0 / 3.0)


def lubrication_profile(x, x_f, tau_y, rho, g):
    """Arrested height h = sqrt(2 B (x_f - x)) for x <= x_f."""
    B = tau_y / (rho * g)
    return np.sqrt(2.0 * B * np.clip(x_f - np.asarray(x, float), 0, None))
