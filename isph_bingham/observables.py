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
