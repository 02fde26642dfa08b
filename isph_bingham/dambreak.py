"""Dam-break observables shared by the example, the tests and benchmarks.

Front Z: the largest x of a fluid particle plus dx/2 (the particle's own
extent), measured from the inner face of the left wall, so that Z/L = 1 at
T = 0. Time T = t sqrt(2 g / L).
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
