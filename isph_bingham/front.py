"""Front tracking and the stop rule of the scenes whose material arrests.

A :class:`FrontTracker` owns the history of a front, one row
``(t, z, extra...)`` per step, and decides when the run may end: with
``until_stop`` it ends once the front is slower than ``speed`` over the
last ``window`` seconds and the arrested estimate of the history so far
(:func:`arrest_estimate`, a fit of the late approach to rest) places the
rest position within ``tol`` (1 %) of the final position, or, with an end
wall at ``end``, once the front has stayed at that wall for a whole
window (blocked there, its leading particle only jitters). A fixed speed
threshold would fire early: the late approach to rest is algebraic. The
fit is made every ``check_every`` steps on at most ``FIT_POINTS`` points.

The scene measures the front; the tracker never looks at particles, so
it works for any dimension and any array.
"""
import numpy as np

from .errors import InputError
from .observables import STOP_SPEED, front_speed, stop_time

#: the late approach starts where the windowed speed falls below this
#: fraction of its peak
LATE_FRACTION = 0.1
#: a front whose mean speed over the last quarter of its history is above
#: this fraction of the speed over the quarter before is creeping, not
#: coming to rest: an algebraic approach z_inf - c t^-n (n >= 0.2) slows
#: between those quarters by (7/5)^-(n+1) <= 0.67, an exponential one by
#: more, a steady creep not at all. (A window of fixed length cannot tell:
#: late in a slow algebraic approach the speed hardly changes over it.)
CREEP_RATIO = 0.8
#: the run may stop once the arrested estimate's band is narrower than
#: this fraction of the final position
ARREST_TOL = 0.01
#: the fits use at most this many points of the history, evenly in time
FIT_POINTS = 400
#: the smallest exponent n of the algebraic approach z_inf - c t^-n
N_MIN = 0.2
#: the present speed of a front is its mean over this last fraction of
#: the history
RECENT = 0.1


def arrest_estimate(t, z, window, late_fraction=LATE_FRACTION):
    """Where a decelerating front comes to rest, from its late history.

    A yield-stress front approaches rest algebraically (about as 1/t), so
    its position when a speed threshold fires is short of where it stops.
    On the late part of the history (from where the speed over ``window``
    falls below ``late_fraction`` of its peak) it fits both the
    algebraic approach ``z_inf - c t^-n`` (c >= 0, 0.2 <= n <= 6) and the
    exponential one ``z_inf - c exp(-t / tau)`` by least squares and keeps
    the one with the smaller residual; it does so again on the last half
    of that part. It returns ``dict(final=z_inf, band=[low, high],
    law=..., exponent=n or None, fit_from=t_a, residual=rms)``: ``low`` is
    the last position (the front does not go back), ``high`` the larger of
    the two windows' z_inf plus twice its fitted standard error.

    A front that creeps at a steady speed (a regularised plug is a very
    viscous fluid) has no rest position: when the mean speed over the last
    quarter of the history is more than ``CREEP_RATIO`` of the speed over
    the quarter before, the result is ``dict(final=None, band=None, law='creeping',
    creep_speed=v)``. None when the history is too short to judge.
    """
    from scipy.optimize import curve_fit
    t, z = np.asarray(t, float), np.asarray(z, float)
    if len(t) < 20 or t[-1] - t[0] < 2 * window or t[-1] <= 0:
        return None
    if len(t) > FIT_POINTS:
        keep = np.unique(np.searchsorted(t, np.linspace(t[0], t[-1],
                                                        FIT_POINTS)))
        keep[-1] = len(t) - 1
        t, z = t[keep], z[keep]
        # a window holds a few of the kept points
        window = max(window, 4.0 * (t[-1] - t[0]) / FIT_POINTS)
    # windowed speed at a few dozen points, to find the late approach
    probe = np.unique(np.searchsorted(t, np.linspace(t[0] + window, t[-1],
                                                     50)))
    speed = np.array([abs(front_speed(t[:k + 1], z[:k + 1], window))
                      for k in probe])
    if not np.isfinite(speed).any():
        return None
    peak = int(np.nanargmax(speed))
    late = np.where(speed[peak:] < late_fraction * speed[peak])[0]
    start = probe[peak + late[0]] if len(late) else probe[-1]
    start = min(start, len(t) - 20)
    start = max(start, int(np.searchsorted(t, 1e-12)))

    def power(tt, z_inf, c, n):
        return z_inf - c * tt ** -n

    def power_jac(tt, z_inf, c, n):
        q = tt ** -n
        return np.column_stack([np.ones_like(tt), -q, c * q * np.log(tt)])

    def expo(tt, z_inf, c, tau):
        return z_inf - c * np.exp(-tt / tau)

    def expo_jac(tt, z_inf, c, tau):
        e = np.exp(-tt / tau)
        return np.column_stack([np.ones_like(tt), -e,
                                -c * e * tt / tau ** 2])

    quarter = 0.25 * (t[-1] - t[0])
    v_last = abs(front_speed(t, z, quarter))
    k = int(np.searchsorted(t, t[-1] - quarter))
    v_prev = abs(front_speed(t[:k + 1], z[:k + 1], quarter))
    if v_last > CREEP_RATIO * v_prev and v_last > 0:
        return dict(final=None, band=None, law='creeping', exponent=None,
                    fit_from=None, residual=None, creep_speed=v_last)
    fits = []
    for a in (start, start + (len(t) - start) // 2):
        tt, zz = t[a:], z[a:]
        if len(tt) < 10 or tt[0] <= 0:
            continue
        gap = max(zz[-1] - zz[0], 1e-9)
        best = None
        for law, f, jac, p0, hi3 in (
                ('power', power, power_jac, (zz[-1], gap * tt[0], 1.0), 6.0),
                ('exponential', expo, expo_jac,
                 (zz[-1], gap * np.exp(1.0), tt[-1] - tt[0]), np.inf)):
            try:
                # the exact Jacobian: a third of the time of SciPy's
                # differences, at every check of the stop rule
                par, cov = curve_fit(f, tt, zz, p0=p0, jac=jac, bounds=(
                    (zz[-1], 0.0, N_MIN if law == 'power' else 1e-6),
                    (np.inf, np.inf, hi3)), maxfev=5000)
            except (RuntimeError, ValueError):
                continue
            rms = float(np.sqrt(np.mean((f(tt, *par) - zz) ** 2)))
            err = float(np.sqrt(max(cov[0, 0], 0.0))) if np.all(
                np.isfinite(cov)) else 0.0
            if best is None or rms < best[3]:
                best = (law, par, err, rms, float(tt[0]))
        if best is not None:
            fits.append(best)
    if not fits:
        return None
    law, par, err, rms, t_a = fits[0]
    high = max(f[1][0] + 2 * f[2] for f in fits)
    # what an algebraic approach (n >= N_MIN) can still travel at its
    # present speed: z_inf - z = c t^-n = v t / n, with v the mean speed
    # over the last tenth of the history (more than the present speed of a
    # decelerating front). It bounds a front that stopped after a long slow
    # phase, which neither fit window follows (both start inside it)
    v_now = abs(front_speed(t, z, max(window, RECENT * t[-1])))
    high = min(high, z[-1] + v_now * t[-1] / N_MIN)
    final = min(float(par[0]), high)
    return dict(final=final, band=[float(z[-1]), float(high)],
                law=law, exponent=float(par[2]) if law == 'power' else None,
                fit_from=t_a, residual=rms, creep_speed=None)

class FrontTracker:
    """History of a front position and the rule that ends the run."""

    name = 'front'

    def __init__(self, window=0.2, until_stop=True, end=None,
                 speed=STOP_SPEED, check_every=100, tol=ARREST_TOL):
        if not (np.isfinite(window) and window > 0):
            raise InputError('--speed-window = %r s is outside the allowed '
                             'range (0, inf)' % (window,))
        self.window = float(window)
        self.until_stop = bool(until_stop)
        self.end = end
        self.speed = float(speed)
        self.check_every = int(check_every)
        self.tol = float(tol)
        self.history = []
        self.t_at_end = None

    def restored(self):
        """Recompute what is derived from the history (after a restart
        put the earlier rows back)."""
        self.t_at_end = None
        if self.end is not None:
            for row in self.history:
                if row[1] >= self.end:
                    self.t_at_end = row[0]
                    break

    def record(self, t, z, *extra):
        """Add the front ``z`` [m] at time ``t`` [s] (and scene extras)."""
        self.history.append((float(t), float(z)) + tuple(extra))
        if self.end is not None and z >= self.end and self.t_at_end is None:
            self.t_at_end = float(t)

    def should_stop(self, count):
        """True when the run may end after this step (step ``count``)."""
        hist = self.history
        if not self.until_stop or not hist or count % self.check_every:
            return False
        t = hist[-1][0]
        if t - hist[0][0] < self.window:
            return False
        if self.t_at_end is not None and t - self.t_at_end >= self.window:
            return True
        k = len(hist) - 1
        while k > 0 and hist[k - 1][0] >= t - self.window:
            k -= 1
        tt = np.array([r[0] for r in hist[k:]])
        zz = np.array([r[1] for r in hist[k:]])
        # both: slower than the stop speed (a fit alone can be fooled by a
        # jittering front) and the rest position known to tol
        if abs(front_speed(tt, zz, self.window)) >= self.speed:
            return False
        return self.arrested()

    def arrested(self, estimate=None):
        """True when the arrested estimate of the history so far has a
        band narrower than ``tol`` x its final position: what is left of
        the motion is known to that accuracy."""
        if estimate is None:
            t, z = self.series()[:2]
            estimate = arrest_estimate(t, z, self.window)
        if not estimate or estimate.get('final') is None:
            return False
        lo, hi = estimate['band']
        return hi - lo <= self.tol * abs(estimate['final'])

    def series(self):
        """Columns of the history as arrays: (t, z, extra...)."""
        if not self.history:
            return np.zeros(0), np.zeros(0)
        return tuple(np.array(c) for c in zip(*self.history))

    def summary(self):
        """The front's end state for results.json."""
        if not self.history:
            return {}
        t, z = self.series()[:2]
        v = front_speed(t, z, self.window)
        arrest = None
        if self.t_at_end is None:
            arrest = arrest_estimate(t, z, self.window)
        elif self.end is not None:       # blocked: the wall is the answer
            arrest = dict(final=float(self.end), band=[float(self.end)] * 2,
                          law='end wall', exponent=None, fit_from=None,
                          residual=None)
        at_wall = self.t_at_end is not None and self.end is not None
        return dict(front_final=float(z[-1]), front_speed_final=v,
                    stopped=bool(at_wall or (abs(v) < self.speed and
                                             self.arrested(arrest))),
                    stop_time=stop_time(t, z, self.window, self.speed),
                    stop_rule='speed below %g m/s over %g s and the band of '
                    'the arrested estimate (a fit of the late history) '
                    'narrower than %g of the final position%s' % (
                        self.speed, self.window, self.tol,
                        ', or the front at the end wall for %g s'
                        % self.window if self.end is not None else ''),
                    end_wall_reached_time=self.t_at_end,
                    arrest=arrest, speed_window=self.window,
                    stop_speed=self.speed)
