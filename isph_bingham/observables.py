"""Reduced observables shared by the examples and the benchmarks.

Dam break: front Z, the largest x of a fluid particle plus dx/2 (the
particle's own extent), measured from the inner face of the left wall, so
that Z/L = 1 at T = 0; time T = t sqrt(2 g / L).
Arrest (collapse, L-flow): the speed of a front history and the time it
stops.
"""
import numpy as np


def front(x, dx, x_wall=0.0):
    """Surge front position [m] of fluid particles at ``x``."""
    return float(np.max(x)) + 0.5 * dx - x_wall


def rms_difference(T, Z, T_ref, Z_ref, T_max=2.8):
    """RMS of Z(T) - Z_ref(T) at the reference times T_ref <= T_max.

    ``Z`` is interpolated linearly onto the reference times; reference
    points beyond the computed time range are left out.
    """
    T, Z = np.asarray(T, float), np.asarray(Z, float)
    T_ref, Z_ref = np.asarray(T_ref, float), np.asarray(Z_ref, float)
    sel = (T_ref <= T_max) & (T_ref >= T.min()) & (T_ref <= T.max())
    if not sel.any():
        return float('nan')
    Zi = np.interp(T_ref[sel], T, Z)
    return float(np.sqrt(np.mean((Zi - Z_ref[sel]) ** 2)))


def experiment():
    """Martin & Moyce (1952, n^2 = 2, a = 2.25 in) and Koshizuka & Oka (1996)
    surge fronts, (T, Z/L), as shipped in ``pysph.examples.db_exp_data``."""
    from pysph.examples import db_exp_data as dbd
    return dict(martin_moyce=dbd.get_martin_moyce_2(),
                koshizuka_oka=dbd.get_koshizuka_oka_data())


STOP_SPEED = 1e-3      # m/s


def front_speed(t, z, window):
    """Least-squares slope of z(t) over the last ``window`` seconds."""
    t, z = np.asarray(t), np.asarray(z)
    sel = t >= t[-1] - window
    if sel.sum() < 3:
        return float('nan')
    return float(np.polyfit(t[sel], z[sel], 1)[0])


def stop_time(t, z, window, speed=STOP_SPEED):
    """First time after which the windowed front speed stays below ``speed``."""
    t, z = np.asarray(t), np.asarray(z)
    stops = None
    for k in range(len(t) - 1, -1, -1):
        if t[k] - t[0] < window:
            break
        v = front_speed(t[:k + 1], z[:k + 1], window)
        if abs(v) >= speed:
            break
        stops = t[k]
    return stops


def heap_load(x, y, dx, B, body=0.8):
    """The shear stress a heap's body stands at on its floor, over tau_y.

    In lubrication theory a heap h(x) puts rho0 g h |h'| on its floor, so
    a heap at a uniform load s has h^2 = 2 s B (x_f - x), B = tau_y /
    (rho0 g). Its surface is the top of each column of particles (2 dx
    wide) plus dx/2; the load is the slope of h^2 against x fitted over
    the body (columns nearer the symmetry plane than ``body`` x the front,
    and deeper than two particles, where the surface is resolved), over
    -2B. ``x``: distances from the symmetry plane (or the back wall);
    None where fewer than three columns qualify."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    xf = float(x.max()) + 0.5 * dx
    edges = np.arange(0.0, xf + 2 * dx, 2 * dx)
    k = np.digitize(x, edges) - 1
    xc, hc = [], []
    for i in range(len(edges) - 1):
        sel = k == i
        if sel.any():
            xc.append(edges[i] + dx)
            hc.append(float(y[sel].max()) + 0.5 * dx)
    xc, hc = np.array(xc), np.array(hc)
    use = (xc < body * xf) & (hc > 2 * dx)
    if use.sum() < 3:
        return None
    slope = np.polyfit(xc[use], hc[use] ** 2, 1)[0]
    return float(-slope / (2 * B))
