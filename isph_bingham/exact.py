"""Exact solutions the Bingham scenes are checked against.

Plane Poiseuille flow of half-width H driven by G = rho f [Pa/m]: the shear
stress is tau(y) = G |y| (y from the centre line) whatever the law, so the
velocity follows by integrating the shear rate of the law from the wall
(no slip at |y| = H).
"""
import numpy as np

from .rheology import eta_0, get_law, shear_stress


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
    """Bi-viscosity law (eqs. 14-16 of docs/theory.md): yielded (Bingham) for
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


def shear_rate(tau, tau_y, eta_p, beta=0.5, law='biviscosity',
               m_reg=1000.0, iterations=80):
    """The shear rate at which the law's simple-shear stress is ``tau``
    [Pa] (bisection: every law's stress rises with the rate, and
    eta_eff >= eta_p bounds the rate by tau / eta_p)."""
    tau = np.abs(np.asarray(tau, dtype=float))
    lo, hi = np.zeros_like(tau), tau / eta_p
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        below = shear_stress(mid, tau_y, eta_p, beta, law, m_reg) < tau
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def poiseuille(y, H, G, tau_y, eta_p, beta=0.5, law='biviscosity',
               m_reg=1000.0, n=2001):
    """Steady plane Poiseuille velocity of any law of rheology.LAWS: the
    closed form for the bi-viscosity law, otherwise
    :func:`poiseuille_by_quadrature`."""
    if get_law(law).name == 'biviscosity':
        return biviscosity_poiseuille(y, H, G, tau_y, eta_p, beta)
    return poiseuille_by_quadrature(y, H, G, tau_y, eta_p, beta, law, m_reg,
                                    n)


def poiseuille_by_quadrature(y, H, G, tau_y, eta_p, beta=0.5,
                             law='biviscosity', m_reg=1000.0, n=2001):
    """u(|y|) = integral from |y| to H of the law's shear rate at the
    stress tau = G s (the rate by :func:`shear_rate`; trapezoid rule on
    ``n`` points with one Richardson step)."""
    s = np.linspace(0.0, H, n)
    rate = shear_rate(G * s, tau_y, eta_p, beta, law, m_reg)
    # cumulative integral from the wall inwards, trapezoid + Richardson
    # on the halved grid (Simpson-accurate for a smooth rate)
    def from_wall(x, f):
        seg = 0.5 * (f[1:] + f[:-1]) * np.diff(x)
        return np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    u_fine = from_wall(s, rate)
    u_coarse = from_wall(s[::2], rate[::2])
    u = u_fine[::2] + (u_fine[::2] - u_coarse) / 3.0
    a = np.minimum(np.abs(np.asarray(y, float)), H)
    return np.interp(a, s[::2], u)


def lubrication_runout(area, tau_y, rho, g):
    """Arrested 2D runout x_N = (3 A / (2 sqrt(2 B)))^(2/3), B = tau_y/(rho g),
    of a yield-stress column of area A released against a back wall."""
    B = tau_y / (rho * g)
    return (3.0 * area / (2.0 * np.sqrt(2.0 * B))) ** (2.0 / 3.0)


def lubrication_yield_stress(area, x_N, rho, g):
    """The yield stress whose arrested 2D runout (:func:`lubrication_runout`)
    is x_N: tau_y = 9 rho g A^2 / (8 x_N^3)."""
    return 9.0 * rho * g * area ** 2 / (8.0 * np.asarray(x_N, float) ** 3)


def lubrication_profile(x, x_f, tau_y, rho, g):
    """Arrested height h = sqrt(2 B (x_f - x)) for x <= x_f."""
    B = tau_y / (rho * g)
    return np.sqrt(2.0 * B * np.clip(x_f - np.asarray(x, float), 0, None))


def slump_spread(volume, tau_y, rho, g):
    """Arrested spread diameter D = 2 R of a yield-stress volume V on a
    plane in 3D, thin-pancake limit (Roussel and Coussot 2005):
    R = (225 rho g V^2 / (128 pi^2 tau_y))^(1/5). From h(r) =
    sqrt(2 B (R - r)) (:func:`slump_profile`) and V = int 2 pi r h dr =
    (16 pi / 15) sqrt(2 B) R^(5/2)."""
    return 2.0 * (225.0 * rho * g * volume ** 2 /
                  (128.0 * np.pi ** 2 * tau_y)) ** 0.2


def slump_yield_stress(volume, D, rho, g):
    """The yield stress whose thin-pancake spread (:func:`slump_spread`) is
    D: tau_y = 225 rho g V^2 / (128 pi^2 (D/2)^5)."""
    R = 0.5 * np.asarray(D, float)
    return 225.0 * rho * g * volume ** 2 / (128.0 * np.pi ** 2 * R ** 5)


def slump_profile(r, R, tau_y, rho, g):
    """Arrested height h = sqrt(2 B (R - r)) of the thin pancake, r <= R,
    B = tau_y / (rho g): the radial force balance rho g h dh/dr = -tau_y."""
    return lubrication_profile(r, R, tau_y, rho, g)


def channel_distance(h, width, tau_y, rho, g):
    """Distance behind the front [m] at which an arrested yield-stress
    layer in a channel of ``width`` with no-slip side walls is ``h`` deep:
    the yield stress acts on the floor and on both walls, rho g h W dh/dx
    = -tau_y (W + 2 h), so x_N - x = (rho g W / (2 tau_y)) [h - (W/2)
    ln(1 + 2h/W)]. Tends to the 2D h^2 rho g / (2 tau_y) as W -> inf."""
    h = np.asarray(h, float)
    W = float(width)
    return rho * g * W / (2.0 * tau_y) * (h - 0.5 * W * np.log1p(2.0 * h / W))


def channel_runout(volume, width, tau_y, rho, g):
    """Arrested runout x_N [m] from a back wall of a volume V in a channel
    of ``width`` with no-slip side walls (:func:`channel_distance`), from
    V = W int_0^{x_N} h dx. Also returns h(0) at the back wall:
    ``(x_N, h_0)``."""
    from scipy.optimize import brentq
    W = float(width)
    k = rho * g / tau_y

    def volume_of(h0):
        # int h dx = int_0^h0 h dS/dh dh, dS/dh = k W h / (W + 2 h)
        hh = np.linspace(0.0, h0, 401)
        f = hh * k * W * hh / (W + 2.0 * hh)
        return W * float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(hh)))

    hi = 1.0
    while volume_of(hi) < volume:
        hi *= 2.0
    h0 = brentq(lambda h: volume_of(h) - volume, 0.0, hi, xtol=1e-12)
    return float(channel_distance(h0, W, tau_y, rho, g)), float(h0)


def channel_profile(x, x_front, width, tau_y, rho, g):
    """Arrested depth h(x) [m] for x <= x_front (inverse of
    :func:`channel_distance`)."""
    from scipy.optimize import brentq
    s = np.clip(x_front - np.asarray(x, float), 0.0, None)
    out = np.zeros(np.shape(s))
    for i, si in np.ndenumerate(s):
        if si > 0:
            hi = 1.0
            while channel_distance(hi, width, tau_y, rho, g) < si:
                hi *= 2.0
            out[i] = brentq(lambda h: channel_distance(h, width, tau_y, rho,
                                                       g) - si, 0.0, hi,
                            xtol=1e-12)
    return out
