"""Rheology from a measured test: tau_y (and eta_p) from an L-flow or a
slump-flow result.

    isph-bingham fit l_flow --l-flow-value 0.56 [--time-to-500 2.1]
                 [--rho0 2300] [--tolerance 0.005] [--time-tolerance 0.1]
                 [--eta-p 50] [--exact] [--output fit.json]
    isph-bingham fit slump_flow --spread 0.62 [--t500 3.4] [...]

The answer comes from the scene's *surrogate*: forward runs of the scene at
its default settings over a grid of (tau_y / rho0, eta_p / rho0), shipped
as package data (``isph_bingham/data/fit_<scene>.json``, made by
``benchmarks/fit_surrogate.py``, which records its commit): the final
value as a smooth surface through them with their scatter about it, the
time interpolated (:class:`Surrogate`). The flow of a Bingham material
under gravity depends on tau_y and eta_p only through tau_y / rho0 and
eta_p / rho0 (divide the momentum equation by rho0), so one grid serves
every density (docs/theory.md, "Rheology from a measured test").

- A final value alone gives tau_y: a bracketing root find (Brent) of the
  final value against tau_y, a monotone curve, at ``--eta-p`` (default:
  the scene's); the interval spans every tau_y whose final value is within
  the tolerance, twice the runs' scatter and their own band, for every
  eta_p of the grid's range (the final value depends on eta_p through
  inertia).
- A final value and a time give (tau_y, eta_p): least squares (SciPy) of
  both residuals, each over its uncertainty; the intervals span every
  (tau_y, eta_p) whose final value (as above) and time (within its
  tolerance) both fit.
- ``--exact`` refines the answer with one forward run at it (kept in the
  forward-run cache, :mod:`isph_bingham.forward`): the run joins the
  surface's runs (it moves the surface as far as one more run with the
  runs' scatter can), the time is scaled by the run's own time over the
  surrogate's there, and the fit is solved again.

The surrogate records the fingerprint of the model that made its runs
(``forward.model_fingerprint``: the package's version and the source its
numbers come from). A fit in another version of the model says so on
stderr and in the JSON (``surrogate.made_by_this_model``): the
surrogate's answer is then that other model's, which ``--exact`` checks.

Writes the estimate as JSON (``--output``, SI units: tau_y, eta_p,
tau_y_interval, eta_p_interval, ...) and a PNG of the measured point on
the model's curves beside it (``--plot``, default: the JSON's name with
.png).
"""
import json
import os
import sys
from time import perf_counter as clock

import numpy as np

from . import forward
from .errors import InputError

HERE = os.path.dirname(os.path.abspath(__file__))


def gravity(facts):
    """|g| [m/s^2] of the scene the surrogate was made for (surrogates
    made before it was recorded ran at the scenes' 9.81)."""
    return float(facts.get('g', 9.81))


class FitScene:
    """What a fit needs to know about a scene: the names of its observables
    in results.json, its flags, and the facts of its geometry (recorded in
    the surrogate when it is made, so that a fit needs no scene set-up)."""

    def __init__(self, name, final, last, band, time, value_flag, time_flag,
                 value_label, time_label, time_at, limit_label):
        self.name, self.final, self.band, self.time = name, final, band, time
        #: the last value, where a run still moving has no rest estimate
        self.last = last
        self.value_flag, self.time_flag = value_flag, time_flag
        self.value_label, self.time_label = value_label, time_label
        #: the value [m] the time is read at (its passage)
        self.time_at = time_at
        self.limit_label = limit_label

    def facts(self, results):
        """The scene's defaults and geometry, from its configured app and
        one run's ``results``: the longest value it can give (limit), the
        default eta_p and rho0, and what the analytical state needs (the
        2D area and the hopper width, or the 3D volume)."""
        from .examples import configured
        app = configured(self.name)
        s = app.scheme
        f = dict(eta_p=float(s.eta_p), rho0=float(s.rho0),
                 g=float(np.sqrt(s.gx ** 2 + s.gy ** 2 + s.gz ** 2)))
        if self.name == 'l_flow':
            f.update(limit=float(app.lc), area=float(app.wh * app.hf),
                     offset=float(app.wh))
        else:
            f.update(limit=float(app.plate), volume=float(results['volume']),
                     offset=0.0)
        return f

    def analytic(self, value, rho0, facts):
        """tau_y [Pa] of the scene's analytical arrested state at the
        measured value [m]: the 2D lubrication runout from the back wall
        (L-flow) or the Roussel-Coussot pancake (slump flow)."""
        from . import exact
        if self.name == 'l_flow':
            return exact.lubrication_yield_stress(
                facts['area'], value + facts['offset'], rho0, gravity(facts))
        return exact.slump_yield_stress(facts['volume'], value, rho0,
                                        gravity(facts))

    def analytic_value(self, tau_y, rho0, facts):
        """The analytical arrested value [m] at tau_y."""
        from . import exact
        if self.name == 'l_flow':
            return exact.lubrication_runout(
                facts['area'], tau_y, rho0, gravity(facts)) - facts['offset']
        return exact.slump_spread(facts['volume'], tau_y, rho0,
                                  gravity(facts))


SCENES = {
    'l_flow': FitScene('l_flow', 'l_flow_final', 'l_flow_last',
                       'l_flow_final_band',
                       'time_to_500', '--l-flow-value', '--time-to-500',
                       'L-flow value', 'time to 500 mm', 0.5,
                       'the channel'),
    'slump_flow': FitScene('slump_flow', 'spread_final', 'spread_last',
                           'spread_final_band',
                           't500', '--spread', '--t500', 'spread',
                           't500', 0.5, 'the plate'),
}


def half_band(final, band):
    """The half-width [m] of a run's arrested-estimate band about its
    final value (0 without a band)."""
    lo, hi = band if band else (final, final)
    return max(hi - final, final - lo)


def data_path(scene):
    return os.path.join(HERE, 'data', 'fit_%s.json' % scene)


class Surrogate:
    """The scene's forward runs over a grid of (tau_y, eta_p) at the
    reference density, as functions of (tau_y, eta_p) at any density
    (through tau_y / rho0, eta_p / rho0):

    - the final value: a weighted least-squares quadratic in (log tau_y,
      log eta_p) through the runs that did not reach the geometry's limit,
      capped at the limit (:meth:`_surface`). The runs' final values
      scatter about any smooth surface (neighbouring parameters end some
      dx apart); interpolating them would make that scatter a wavy,
      non-monotone curve, so the surface smooths it and the scatter
      (``scatter``, a standard deviation) is carried into the intervals;
    - the runs' own bands and the time: linear in (log tau_y, log eta_p),
      the time in log (a passage time scatters little; it is NaN where a
      corner run never got there).
    """

    @staticmethod
    def _design(u, v):
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        return np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], -1)

    def __init__(self, data):
        self.data = data
        self.scene = SCENES[data['scene']]
        self.facts = data['facts']
        self.rho_ref = float(data['rho0'])
        #: the forward runs' options beyond the material ({'tf': 60.0}):
        #: --exact's run is made with the same
        self.run_options = dict(data.get('run_options', {}))
        self.tau = np.asarray(data['tau_y'], float)
        self.eta = np.asarray(data['eta_p'], float)
        nt, ne = len(self.tau), len(self.eta)
        grid = {(r['tau_y'], r['eta_p']): r for r in data['runs']}
        self.F = np.full((nt, ne), np.nan)
        self.B = np.full((nt, ne), np.nan)
        self.T = np.full((nt, ne), np.nan)
        #: the node's run came to rest (or to the end wall) before --tf
        self.rest = np.zeros((nt, ne), bool)
        for i, a in enumerate(self.tau):
            for j, b in enumerate(self.eta):
                r = grid[(a, b)]
                self.F[i, j] = r['final']
                self.B[i, j] = half_band(r['final'], r['band'])
                if r['time'] is not None:
                    self.T[i, j] = r['time']
                self.rest[i, j] = bool(r.get('stopped'))
        #: runs off the grid (--exact's), at the reference density:
        #: (log tau_y, log eta_p, final, band)
        self.extra = []
        self.coef, self.scatter = self._surface()

    def add_run(self, tau, eta, rho0, final, band):
        """Take a forward run at (tau, eta, rho0) into the surface, as one
        more run with its own band (the runs' scatter is found again)."""
        self.extra.append(self._uv(tau, eta, rho0) + (final, band))
        self.coef, self.scatter = self._surface()

    def _uv(self, tau, eta, rho0):
        """(log tau_y, log eta_p) at the reference density: the one place
        where another density is mapped onto the grid's."""
        s = self.rho_ref / rho0
        return (np.log(np.asarray(tau, float) * s),
                np.log(np.asarray(eta, float) * s))

    def _surface(self):
        """The quadratic surface of the final value and the runs' scatter
        about it. Each run counts with weight 1 / (scatter^2 + band^2),
        its band the arrested estimate's (wide for a front still creeping
        at --tf), and the scatter is the one whose weighted residuals have
        a reduced chi-square of 1 (found by bisection, alternately with
        the weighted fit)."""
        U, V = np.meshgrid(np.log(self.tau), np.log(self.eta), indexing='ij')
        u, v, y, b = U.ravel(), V.ravel(), self.F.ravel(), self.B.ravel()
        if self.extra:
            eu, ev, ey, eb = map(np.array, zip(*self.extra))
            u, v = np.r_[u, eu], np.r_[v, ev]
            y, b = np.r_[y, ey], np.r_[b, eb]
        free = y < self.facts['limit'] - 0.01
        A, y, b = self._design(u[free], v[free]), y[free], b[free]
        dof = max(len(y) - A.shape[1], 1)
        sd = float(np.std(y))
        for _ in range(20):
            w = 1.0 / np.sqrt(sd ** 2 + b ** 2)
            coef = np.linalg.lstsq(A * w[:, None], y * w, rcond=None)[0]
            r2 = (A @ coef - y) ** 2
            lo, hi = 0.0, float(np.sqrt(r2.max())) + 1e-12
            if np.sum(r2 / (1e-24 + b ** 2)) <= dof:
                new = 0.0
            else:
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if np.sum(r2 / (mid ** 2 + b ** 2)) > dof:
                        lo = mid
                    else:
                        hi = mid
                new = hi
            if abs(new - sd) < 1e-6:
                sd = new
                break
            sd = new
        return coef, sd

    @classmethod
    def load(cls, scene):
        path = data_path(scene)
        if not os.path.exists(path):
            raise InputError('no surrogate for %s yet (%s is missing; in '
                             'a checkout, python benchmarks/fit_surrogate.py '
                             '--scene %s makes it)' % (scene, path, scene))
        try:
            with open(path) as f:
                return cls(json.load(f))
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise InputError('the surrogate %s is unreadable (%s: %s)'
                             % (path, type(e).__name__, e))

    def made_by_this_model(self):
        """Whether the surrogate's runs were made by this version of the
        model: the fingerprint of its source that the build recorded
        (forward.model_fingerprint) is this one's. A surrogate without one
        predates the record and counts as made by another."""
        return self.data.get('model') == forward.model_fingerprint()

    def range(self, rho0):
        """(tau_y, eta_p) ranges [Pa], [Pa s] at density rho0."""
        s = rho0 / self.rho_ref
        return ((self.tau[0] * s, self.tau[-1] * s),
                (self.eta[0] * s, self.eta[-1] * s))

    def _interp(self, table, tau, eta, rho0):
        u, v = self._uv(tau, eta, rho0)
        lu, lv = np.log(self.tau), np.log(self.eta)
        i = np.clip(np.searchsorted(lu, u) - 1, 0, len(lu) - 2)
        j = np.clip(np.searchsorted(lv, v) - 1, 0, len(lv) - 2)
        a = (u - lu[i]) / (lu[i + 1] - lu[i])
        b = (v - lv[j]) / (lv[j + 1] - lv[j])
        return ((1 - a) * (1 - b) * table[i, j] + a * (1 - b) * table[i + 1, j]
                + (1 - a) * b * table[i, j + 1] + a * b * table[i + 1, j + 1])

    def final(self, tau, eta, rho0):
        return np.minimum(self._design(*self._uv(tau, eta, rho0)) @ self.coef,
                          self.facts['limit'])

    def at_rest(self, tau, eta, rho0):
        """Whether the runs at the four nodes around (tau, eta) all came
        to rest: otherwise the final value there is a creeping front's
        estimate at --tf."""
        return bool(self._interp(self.rest.astype(float), tau, eta, rho0)
                    > 1 - 1e-9) if np.isscalar(tau) else None

    def band(self, tau, eta, rho0):
        return self._interp(self.B, tau, eta, rho0)

    def time(self, tau, eta, rho0):
        """The time [s], in log so that it stays positive; NaN where a
        corner run never reached the value."""
        return np.exp(self._interp(np.log(self.T), tau, eta, rho0))


def holding(estimate, accepted):
    """[low, high] of the lattice points the measurement accepts, widened
    to hold the estimate: the optimum of a piecewise-linear surrogate
    often sits on a grid node between two lattice points, one accepted
    and one not, so the accepted set alone can end just short of it."""
    return [float(min(accepted.min(), estimate)),
            float(max(accepted.max(), estimate))]


class Fit:
    """One fit: the measurement, the surrogate, what ``--exact`` adds."""

    #: points per axis of the lattice the intervals are read on
    LATTICE = 241

    def __init__(self, surrogate, value, tol, rho0, time=None, time_tol=0.1,
                 eta_p=None):
        self.s, self.value, self.tol, self.rho0 = surrogate, value, tol, rho0
        self.t, self.time_tol = time, time_tol
        (self.tlo, self.thi), (self.elo, self.ehi) = surrogate.range(rho0)
        self.eta_p = float(eta_p if eta_p is not None
                           else surrogate.facts['eta_p'])
        self.shift_time = 1.0
        #: the band of --exact's forward run [m]
        self.run_band = 0.0
        self.check()

    @property
    def reach(self):
        """How far the final value may be from the surface [m]: the
        measurement's tolerance and twice the runs' scatter about it."""
        return self.tol + 2 * self.s.scatter

    @property
    def sd_final(self):
        """The final value's standard uncertainty in the least squares."""
        return float(np.hypot(self.tol, self.s.scatter))

    # the model, with the time's shift that --exact measured ------------
    def final(self, tau, eta):
        return self.s.final(tau, eta, self.rho0)

    def time(self, tau, eta):
        return self.s.time(tau, eta, self.rho0) * self.shift_time

    def band(self, tau, eta):
        return np.maximum(self.s.band(tau, eta, self.rho0), self.run_band)

    def lattice(self):
        u = np.exp(np.linspace(np.log(self.tlo), np.log(self.thi),
                               self.LATTICE))
        v = np.exp(np.linspace(np.log(self.elo), np.log(self.ehi),
                               self.LATTICE))
        return np.meshgrid(u, v, indexing='ij')

    # input checks: one line naming the model's range -------------------
    def check(self):
        sc = self.s.scene
        limit = self.s.facts['limit']
        if not np.isfinite(self.value) or self.value <= 0:
            raise InputError('%s %r m: a length must be positive'
                             % (sc.value_flag, self.value))
        if self.value > limit:
            raise InputError('%s %g m is longer than %s (%g m)'
                             % (sc.value_flag, self.value, sc.limit_label,
                                limit))
        if not np.isfinite(self.tol) or self.tol <= 0:
            raise InputError('--tolerance %r m must be positive' % self.tol)
        if self.t is not None:
            if not np.isfinite(self.t) or self.t <= 0:
                raise InputError('%s %r s: a time must be positive'
                                 % (sc.time_flag, self.t))
            if self.value < sc.time_at:
                raise InputError('%s %g s with %s %g m: the flow never '
                                 'reaches %g m' % (
                                     sc.time_flag, self.t, sc.value_flag,
                                     self.value, sc.time_at))
            if not np.isfinite(self.time_tol) or self.time_tol <= 0:
                raise InputError('--time-tolerance %r s must be positive'
                                 % self.time_tol)
        tau, eta = self.lattice()
        F = self.final(tau, eta)
        lo, hi = float(np.nanmin(F)), float(np.nanmax(F))
        if not lo - self.reach <= self.value <= hi + self.reach:
            raise InputError(
                '%s %g m is outside the model\'s range %.3f-%.3f m (tau_y '
                '%.4g-%.4g Pa, eta_p %.4g-%.4g Pa s at rho0 %g)'
                % (sc.value_flag, self.value, lo, hi, self.tlo, self.thi,
                   self.elo, self.ehi, self.rho0))
        if not self.elo <= self.eta_p <= self.ehi:
            raise InputError('--eta-p %g Pa s is outside the model\'s range '
                             '%.4g-%.4g Pa s' % (self.eta_p, self.elo,
                                                 self.ehi))

    # the estimates -----------------------------------------------------
    def tau_at(self, eta):
        """tau_y [Pa] whose final value is the measured one at ``eta``: a
        bracketing (Brent) root find on the final value against log tau_y;
        None if the curve does not cross the value in range."""
        from scipy.optimize import brentq
        u = np.linspace(np.log(self.tlo), np.log(self.thi), self.LATTICE)
        r = self.final(np.exp(u), eta) - self.value
        cross = np.where(np.sign(r[:-1]) * np.sign(r[1:]) <= 0)[0]
        if not len(cross):
            return None
        k = int(cross[0])
        f = lambda x: float(self.final(np.exp(x), eta) - self.value)  # noqa
        if r[k] == 0:
            return float(np.exp(u[k]))
        return float(np.exp(brentq(f, u[k], u[k + 1], xtol=1e-12)))

    def solve_tau(self):
        """tau_y from the final value alone."""
        tau0 = self.tau_at(self.eta_p)
        tau, eta = self.lattice()
        ok = (np.abs(self.final(tau, eta) - self.value) <=
              self.reach + self.band(tau, eta))
        if tau0 is None or not ok.any():
            sc = self.s.scene
            raise InputError('%s %g m is outside the model\'s range at '
                             'eta_p %g Pa s' % (sc.value_flag, self.value,
                                                self.eta_p))
        return dict(tau_y=tau0, eta_p=None,
                    tau_y_interval=holding(tau0, tau[ok]),
                    eta_p_interval=None)

    def solve_both(self):
        """(tau_y, eta_p) from the final value and the time: least squares
        of both residuals over their tolerances, in log parameters."""
        from scipy.optimize import least_squares
        sc = self.s.scene
        tau, eta = self.lattice()
        F, T, B = self.final(tau, eta), self.time(tau, eta), self.band(tau, eta)
        ok = ((np.abs(F - self.value) <= self.reach + B) &
              (np.abs(T - self.t) <= self.time_tol))
        # the times the model gives at this final value, for the error
        near = np.abs(F - self.value) <= self.reach + B
        if not ok.any():
            tt = T[near & np.isfinite(T)]
            span = ('%.3g-%.3g s' % (tt.min(), tt.max()) if len(tt) else
                    'no time')
            raise InputError(
                '%s %g s is impossible for eta_p in %.4g-%.4g Pa s at %s '
                '%g m: the model gives %s' % (
                    sc.time_flag, self.t, self.elo, self.ehi,
                    sc.value_flag, self.value, span))

        def res(x):
            # beyond where the model's time exists (a run that never got
            # there): a large residual keeps the search out
            a, b = np.exp(x)
            r = np.array([(self.final(a, b) - self.value) / self.sd_final,
                          (np.log(self.time(a, b)) - np.log(self.t)) /
                          (self.time_tol / self.t)])
            return np.where(np.isfinite(r), r, 1e6)
        # start from the lattice point that fits best
        cost = (((F - self.value) / self.sd_final) ** 2 +
                ((T - self.t) / self.time_tol) ** 2)
        cost[~np.isfinite(cost)] = np.inf
        k = np.unravel_index(np.argmin(cost), cost.shape)
        lo = np.log([self.tlo, self.elo])
        hi = np.log([self.thi, self.ehi])
        x0 = np.clip(np.log([tau[k], eta[k]]), lo + 1e-9, hi - 1e-9)
        sol = least_squares(res, x0, bounds=(lo, hi), xtol=1e-12,
                            ftol=1e-12, gtol=1e-12)
        a, b = np.exp(sol.x)
        return dict(tau_y=float(a), eta_p=float(b),
                    tau_y_interval=holding(a, tau[ok]),
                    eta_p_interval=holding(b, eta[ok]),
                    residual=[float(r) for r in sol.fun])

    def solve(self):
        return self.solve_tau() if self.t is None else self.solve_both()


def model_point(results, scene):
    """(final, band, time) of a forward run's results.json: where it comes
    to rest, or its last value if it has no rest estimate."""
    final = results[scene.final]
    if final is None:
        final = results[scene.last]
    band = results.get(scene.band) or [final, final]
    return final, band, results.get(scene.time)


def refine(fit, est, cache):
    """--exact: one forward run at the surrogate's estimate, taken into
    the surface; the time scaled by the run's over the surrogate's there.
    Returns the run's parameters, final value, band and time."""
    sc = fit.s.scene
    eta = est['eta_p'] if est['eta_p'] is not None else fit.eta_p
    params = dict(fit.s.run_options, tau_y=est['tau_y'], eta_p=eta,
                  rho0=fit.rho0)
    res = forward.run(sc.name, params, cache)
    final, band, t = model_point(res, sc)
    half = half_band(final, band)
    fit.s.add_run(est['tau_y'], eta, fit.rho0, final, half)
    fit.run_band = half
    if fit.t is not None and t is not None:
        fit.shift_time = t / float(fit.s.time(est['tau_y'], eta, fit.rho0))
    return dict(params=params, final=final, band=band, time=t,
                command=res.get('command'), run_time=res.get('run_time'))


def plot(fit, out, png):
    """The measured point on the model's curves: final value against
    tau_y at several eta_p (and the analytical arrested state); time
    against eta_p at the estimated tau_y."""
    # matplotlib's Figure and its Agg canvas, without pyplot: half the
    # import time, which is most of a fit's
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    sc = fit.s.scene
    both = fit.t is not None
    fig = Figure(figsize=(11 if both else 6, 4.2))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2 if both else 1)
    ax = axes[0] if both else axes
    tau = np.exp(np.linspace(np.log(fit.tlo), np.log(fit.thi), 200))
    etas = np.exp(np.linspace(np.log(fit.elo), np.log(fit.ehi), 5))
    cmap = colormaps['viridis']
    for k, e in enumerate(etas):
        ax.plot(tau, fit.final(tau, e) * 1e3, color=cmap(k / 4.0), lw=1.2,
                label='model, eta_p %.3g Pa s' % e)
    ax.plot(tau, sc.analytic_value(tau, fit.rho0, fit.s.facts) * 1e3, 'r--', lw=1,
            label='analytical arrested state')
    lo, hi = out['tau_y_interval']
    ax.axvspan(lo, hi, color='tab:orange', alpha=0.25, label='interval')
    ax.errorbar([out['tau_y']], [fit.value * 1e3], yerr=[fit.tol * 1e3],
                fmt='ko', ms=5, capsize=3, label='measured')
    ax.set_xscale('log')
    ax.set_xlabel('tau_y [Pa]')
    ax.set_ylabel('%s [mm]' % sc.value_label)
    ax.set_title('%s, rho0 %g: tau_y %.4g Pa [%.4g, %.4g]'
                 % (sc.name, fit.rho0, out['tau_y'], lo, hi), fontsize=9)
    ax.legend(fontsize=7)
    if both:
        ax = axes[1]
        eta = np.exp(np.linspace(np.log(fit.elo), np.log(fit.ehi), 200))
        for k, f in enumerate((0.95, 1.0, 1.05)):
            ax.plot(eta, fit.time(out['tau_y'] * f, eta), lw=1.2,
                    color=('tab:blue', 'k', 'tab:green')[k],
                    label='model, tau_y %.4g Pa' % (out['tau_y'] * f))
        lo, hi = out['eta_p_interval']
        ax.axvspan(lo, hi, color='tab:orange', alpha=0.25, label='interval')
        ax.errorbar([out['eta_p']], [fit.t], yerr=[fit.time_tol], fmt='ko',
                    ms=5, capsize=3, label='measured')
        ax.set_xscale('log')
        ax.set_yscale('log')
        ax.set_xlabel('eta_p [Pa s]')
        ax.set_ylabel('%s [s]' % sc.time_label)
        ax.set_title('eta_p %.4g Pa s [%.4g, %.4g]' % (out['eta_p'], lo, hi),
                     fontsize=9)
        ax.legend(fontsize=7)
    fig.subplots_adjust(left=0.08 if both else 0.13, right=0.98,
                        bottom=0.12, top=0.92, wspace=0.25)
    fig.savefig(png, dpi=100)


def fit(scene, value, tol=0.005, rho0=None, time=None, time_tol=0.1,
        eta_p=None, exact=False, cache=None):
    """The estimate as a dict (the JSON that ``isph-bingham fit`` writes)."""
    t0 = clock()
    s = Surrogate.load(scene)
    rho0 = float(rho0 if rho0 is not None else s.rho_ref)
    if not np.isfinite(rho0) or rho0 <= 0:
        raise InputError('--rho0 %r kg/m^3 must be positive' % rho0)
    f = Fit(s, value, tol, rho0, time, time_tol, eta_p)
    est = f.solve()
    # said once the input has passed (bad input keeps its one line)
    same = s.made_by_this_model()
    if not same:
        forward.warn('the surrogate %s was made by another version of the '
                     'model (commit %s): its answer may be off; --exact '
                     'checks it with a forward run of this version, and (in '
                     'a checkout) python benchmarks/fit_surrogate.py --scene '
                     '%s makes it again'
                     % (os.path.basename(data_path(scene)),
                        s.data['provenance']['commit'][:10], scene))
    out = dict(scene=scene, method='surrogate', rho0=rho0,
               measured={'value': value, 'tolerance': tol, 'time': time,
                         'time_tolerance': time_tol if time else None},
               surrogate=dict(path=os.path.relpath(data_path(scene), HERE),
                              commit=s.data['provenance']['commit'],
                              model=s.data.get('model'),
                              made_by_this_model=same))
    out['surrogate_estimate'] = dict(est)
    if exact:
        run = refine(f, est, cache)
        est = f.solve()
        out.update(method='surrogate with a forward run at its estimate '
                   '(--exact)',
                   forward_run=run)
    out.update(est)
    out['model_at_rest'] = s.at_rest(est['tau_y'], est['eta_p'] or f.eta_p,
                                     rho0)
    if time is None:
        out['eta_p_assumed'] = f.eta_p
    out['analytic_tau_y'] = float(f.s.scene.analytic(value, rho0, s.facts))
    (tl, th), (el, eh) = s.range(rho0)
    out['model_range'] = dict(tau_y=[tl, th], eta_p=[el, eh])
    out['fit_time'] = clock() - t0
    return out, f


def parser(scene):
    from .cli import OneLineParser
    sc = SCENES[scene]
    ap = OneLineParser(prog='isph-bingham fit ' + scene)
    ap.add_argument(sc.value_flag, type=float, required=True,
                    dest='value', help='measured %s [m]' % sc.value_label)
    ap.add_argument(sc.time_flag, type=float, default=None, dest='time',
                    help='measured %s [s]: then eta_p is fitted too'
                    % sc.time_label)
    ap.add_argument('--rho0', type=float, default=None,
                    help='density [kg/m^3] (default: the scene\'s)')
    ap.add_argument('--tolerance', type=float, default=0.005,
                    help='measurement tolerance of the value [m]')
    ap.add_argument('--time-tolerance', type=float, default=0.1,
                    help='measurement tolerance of the time [s]')
    ap.add_argument('--eta-p', type=float, default=None,
                    help='eta_p [Pa s] assumed when no time is given '
                    '(default: the scene\'s)')
    ap.add_argument('--exact', action='store_true',
                    help='refine with a forward run (kept in the cache)')
    ap.add_argument('--cache', default=None,
                    help='forward-run cache file (default: %s)'
                    % '$ISPH_BINGHAM_CACHE or ~/.cache/isph_bingham/'
                    'forward_runs.sqlite')
    ap.add_argument('--no-cache', action='store_true',
                    help='neither read nor keep forward runs')
    ap.add_argument('--output', default='fit.json',
                    help='JSON of the estimate (default fit.json)')
    ap.add_argument('--plot', default=None,
                    help='PNG of the fit (default: the JSON\'s name, .png)')
    return ap


def main(argv):
    if not argv or argv[0] not in SCENES:
        print('error: fit needs a scene: one of %s'
              % ', '.join(sorted(SCENES)), file=sys.stderr)
        return 2
    scene, rest = argv[0], argv[1:]
    a = parser(scene).parse_args(rest)
    try:
        cache = None
        if a.exact and not a.no_cache:
            cache = forward.Cache(a.cache or forward.default_path())
        out, f = fit(scene, a.value, a.tolerance, a.rho0, a.time,
                     a.time_tolerance, a.eta_p, a.exact, cache)
    except InputError as e:
        print('error: %s' % e, file=sys.stderr)
        return 2
    png = a.plot or os.path.splitext(a.output)[0] + '.png'
    out['plot'] = png
    try:
        d = os.path.dirname(os.path.abspath(a.output))
        os.makedirs(d, exist_ok=True)
        with open(a.output, 'w') as fh:
            json.dump(out, fh, indent=2, sort_keys=True)
            fh.write('\n')
    except OSError as e:
        print('error: cannot write %s (%s)' % (a.output, e.strerror),
              file=sys.stderr)
        return 2
    lo, hi = out['tau_y_interval']
    print('tau_y = %.4g Pa  [%.4g, %.4g]' % (out['tau_y'], lo, hi))
    if out['eta_p'] is not None:
        lo, hi = out['eta_p_interval']
        print('eta_p = %.4g Pa s  [%.4g, %.4g]' % (out['eta_p'], lo, hi))
    else:
        print('eta_p: not fitted (give %s); tau_y at eta_p = %g Pa s, its '
              'interval over %g-%g Pa s' % (
                  SCENES[scene].time_flag, f.eta_p, f.elo, f.ehi))
    print('analytical arrested state: tau_y = %.4g Pa'
          % out['analytic_tau_y'])
    if not out['model_at_rest']:
        print('note: some of the model\'s runs around this estimate were '
              'still moving at their end (a creeping front); there the '
              'final value is their arrested estimate')
    print('wrote %s' % a.output, flush=True)
    plot(f, out, png)
    print('wrote %s' % png)
    return 0
