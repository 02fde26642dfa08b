"""The run guard: stop a run that went wrong, and keep its last good state.

After every step :meth:`RunGuard.check` stops the run with
:class:`errors.SimulationFault` on a NaN or on a moving particle that left
the domain (the box of the solid particles grown by 2h, open on the side
gravity points away from, where a splash may rise), naming the particles
and the step. :meth:`RunGuard.keep` then copies the dumped properties of
every array (a few arrays of N numbers: small beside a step); after a
fault :meth:`RunGuard.restore` puts that state back into the particles and
the solver, so that it can be dumped like any output and restarted from.

Works for any dimension and any array names: it is handed the names of
the moving arrays and the solid ones.
"""
import numpy as np

from .errors import SimulationFault
from .ppe import whole

AXES = 'xyz'


def domain_box(solids, dim, pad, gravity=(0.0, 0.0, 0.0), ranks=None):
    """(lo, hi) of the solid particles' box grown by ``pad`` in ``dim``
    dimensions (on several ranks, :class:`parallel.Ranks` ``ranks``, the
    box of all ranks' solids); the side opposite to gravity's largest
    component is open (inf) so a splash may rise. With no solids the box
    is unbounded."""
    lo, hi = np.full(dim, np.inf), np.full(dim, -np.inf)
    for pa in solids:
        # serial: periodic copies of the walls widen the box; on ranks the
        # remote copies are others' own particles
        n = pa.get_number_of_particles(real=ranks is not None)
        for k in range(dim):
            if n:
                c = getattr(pa, AXES[k])[:n]
                lo[k], hi[k] = min(lo[k], c.min()), max(hi[k], c.max())
    if ranks is not None:
        lo, hi = -ranks.max(-lo), ranks.max(hi)
    if not np.isfinite(lo[0]):
        return np.full(dim, -np.inf), np.full(dim, np.inf)
    lo, hi = lo - pad, hi + pad
    g = np.asarray(gravity, dtype=float)[:dim]
    if np.any(g != 0):
        k = int(np.argmax(np.abs(g)))
        if g[k] < 0:
            hi[k] = np.inf
        else:
            lo[k] = -np.inf
    return lo, hi


class RunGuard:
    """Checks every step of a run and keeps the last state that passed."""

    def __init__(self, moving, solids, dim, pad, gravity=(0.0, 0.0, 0.0)):
        self.moving = list(moving)
        self.solids = list(solids)
        self.dim = dim
        self.pad = float(pad)
        self.gravity = tuple(gravity)
        self.bounds = None
        self.good = None          # (t, dt, count, {array: {prop: values}})
        self.checked = 0

    def bind(self, particles, ranks=None):
        """Fix the domain from the solid arrays (they do not move)."""
        by_name = {pa.name: pa for pa in particles}
        self.bounds = domain_box([by_name[n] for n in self.solids], self.dim,
                                 self.pad, self.gravity, ranks)

    def check(self, particles, t, step):
        """Raise SimulationFault on a NaN or an escaped particle of the
        moving arrays; ``t`` and ``step`` are those of the step just done."""
        lo, hi = self.bounds
        for pa in particles:
            if pa.name not in self.moving:
                continue
            n = pa.get_number_of_particles(real=True)
            if n == 0:
                continue
            fields = [getattr(pa, k)[:n] for k in ('x', 'y', 'z', 'u', 'v',
                                                    'w', 'p')]
            # one sum and one test for the usual case: a NaN or inf in any
            # field makes the sum non-finite (a sum of finite values
            # overflows only near 1e308: then the field-by-field test
            # below finds nothing and the step passes)
            if not np.isfinite(np.sum(fields, axis=0)).all():
                bad = ~np.logical_and.reduce([np.isfinite(f) for f in fields])
                if bad.any():
                    ids = np.where(bad)[0]
                    raise SimulationFault(
                        'NaN in %s particle(s) %s at step %d (t = %.6g s)'
                        % (pa.name, list(pa.uid[ids[:5]]), step, t))
            pos = [getattr(pa, AXES[k])[:n] for k in range(self.dim)]
            if all(lo[k] <= c.min() and c.max() <= hi[k]
                   for k, c in enumerate(pos)):
                continue
            out = np.logical_or.reduce(
                [(c < lo[k]) | (c > hi[k]) for k, c in enumerate(pos)])
            if out.any():
                ids = np.where(out)[0]
                i = ids[0]
                where = ', '.join('%.4g' % c[i] for c in pos)
                box = '; '.join('%s in [%.4g, %.4g]' % (AXES[k], lo[k], hi[k])
                                for k in range(self.dim))
                raise SimulationFault(
                    '%d %s particle(s) left the domain at step %d (t = %.6g '
                    's), first: particle %d at (%s) m; domain %s'
                    % (len(ids), pa.name, step, t, pa.uid[i], where, box))
        self.checked += 1

    def keep(self, particles, t, dt, count):
        """Copy the dumped properties of every array after a good step."""
        state = {}
        for pa in particles:
            n = pa.get_number_of_particles(real=True)
            props = pa.output_property_arrays
            # one get() for all: half the time of one call per property
            vals = pa.get(*props) if len(props) > 1 else [pa.get(*props)]
            state[pa.name] = {k: v[:n * pa.stride.get(k, 1)].copy()
                              for k, v in zip(props, vals)}
        self.good = (t, dt, count, state)

    def restore(self, particles, solver):
        """Put the last good state back into the particles and the solver;
        return its step count, or None when no step passed the checks."""
        if self.good is None:
            return None
        t, dt, count, state = self.good
        for pa in particles:
            kept = state[pa.name]
            n = len(kept['x']) if 'x' in kept else None
            moved = n is not None and n != pa.get_number_of_particles(
                real=True)
            if moved:
                # on several ranks particles have moved between ranks
                # since: the rank's own particles of then, no copies
                pa.resize(n)
            for k, v in kept.items():
                whole(pa, k)[:len(v)] = v
            if moved:
                pa.align_particles()
        solver.t, solver.dt, solver.count = t, dt, count
        return count

    def summary(self):
        lo, hi = self.bounds if self.bounds is not None else ([], [])
        # JSON has no inf: an open side is null
        return dict(steps_checked=self.checked,
                    domain_lo=[float(v) if np.isfinite(v) else None
                               for v in lo],
                    domain_hi=[float(v) if np.isfinite(v) else None
                               for v in hi])
