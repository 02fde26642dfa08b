"""Front tracking and the stop rule of the scenes whose material arrests.

A :class:`FrontTracker` owns the history of a front, one row
``(t, z, extra...)`` per step, and decides when the run may end: with
``until_stop`` it ends once the front has moved slower than ``speed``
(the slope of a least-squares line, :func:`observables.front_speed`)
over the last ``window`` seconds, or, with an end wall at ``end``, once
the front has stayed at that wall for a whole window (blocked there, its
leading particle only jitters). The speed is fitted every
``check_every`` steps, on the last window only, so the check costs
nothing beside a step.

The scene measures the front; the tracker never looks at particles, so
it works for any dimension and any array.
"""
import numpy as np

from .errors import InputError
from .observables import STOP_SPEED, front_speed, stop_time


class FrontTracker:
    """History of a front position and the rule that ends the run."""

    name = 'front'

    def __init__(self, window=0.2, until_stop=True, end=None,
                 speed=STOP_SPEED, check_every=100):
        if not (np.isfinite(window) and window > 0):
            raise InputError('--speed-window = %r s is outside the allowed '
                             'range (0, inf)' % (window,))
        self.window = float(window)
        self.until_stop = bool(until_stop)
        self.end = end
        self.speed = float(speed)
        self.check_every = int(check_every)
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
        return abs(front_speed(tt, zz, self.window)) < self.speed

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
        return dict(front_final=float(z[-1]), front_speed_final=v,
                    stopped=bool(abs(v) < self.speed),
                    stop_time=stop_time(t, z, self.window, self.speed),
                    end_wall_reached_time=self.t_at_end,
                    speed_window=self.window, stop_speed=self.speed)
