"""Neighbour lists kept over several position sets (a Verlet skin).

A projection step evaluates its neighbour loops at two sets of positions,
x^n and x* (docs/theory.md, "Discretisation"), and PySPH's neighbour cache builds the
neighbour lists of every pair of arrays again for each set. With a skin the
lists are built with a search radius (1 + skin) times the kernel's; they
then hold every pair closer than the kernel radius for as long as no
particle has moved more than half the extra radius since they were built
(two particles approach by at most twice that). Until then the loops run
on the old lists: the extra pairs beyond the kernel radius have W = 0 and
grad W = 0 exactly and change no sum (equations.StridedRows stores no zero
coefficient), so the result is that of fresh lists up to the order of the
floating-point sums.

In a step the predictor moves a particle by dt u* (up to the CFL number
times h) and the corrector by dt u' = dt^2 a_p, far less: the lists built
at x* usually serve the viscous loops at the next step's x^n, and slow
flows (a tank at rest, an arrested Bingham front) reuse them for many
steps.

When the lists are rebuilt, a pair of arrays neither of which has moved
at all since its list was built (walls at rest: every position bitwise
the same, the same particle count) keeps its list: it is the list a new
search would find. Only the pairs with a moved array are searched again.
"""
import numpy as np
from compyle.config import get_config
from pysph.base.nnps_base import get_number_of_threads, set_number_of_threads

from ._assembly import moved_beyond


class NeighbourSkin:
    """Decides, before each neighbour update, whether the lists still hold.

    ``nnps``: PySPH's CPU NNPS with its neighbour cache on; ``pairs``: the
    (destination, source) array indices the equations loop over; ``skin``:
    the extra search radius as a fraction of the kernel radius.
    """

    def __init__(self, nnps, pairs, skin):
        self.nnps = nnps
        self.pairs = sorted(set(pairs))
        self.skin = skin
        R = nnps.radius_scale
        nnps.radius_scale = R * (1.0 + skin)
        nnps.domain.set_radius_scale(R * (1.0 + skin))
        nnps.update_domain()          # the cell size follows the radius
        hmin = min((float(pa.h[:pa.get_number_of_particles()].min())
                    for pa in nnps.particles
                    if pa.get_number_of_particles()), default=0.0)
        # the largest displacement that keeps every pair closer than R h
        self.limit2 = (0.5 * skin * R * hmin) ** 2
        self._saved = None
        # PySPH builds a cache with OpenMP threads; a serial run (no
        # --openmp) builds it lazily, inside its serial loops. Built here
        # it stays on one thread unless the run asked for --openmp.
        self.threads = None if get_config().use_openmp else 1
        # asking OpenMP for its thread count opens a parallel region: once
        self._restore = get_number_of_threads() if self.threads else None
        self.builds = 0
        self.reuses = 0
        self.pairs_kept = 0      # pair lists a rebuild did not redo
        self.last_built = []

    def stale(self):
        """True when the lists must be built again at these positions."""
        saved = self._saved
        if saved is None:
            return True
        for pa, (n, x, y, z) in zip(self.nnps.particles, saved):
            if pa.get_number_of_particles() != n:
                return True
            if n == 0:
                continue
            if moved_beyond(pa.x[:n], pa.y[:n], pa.z[:n], x, y, z,
                            self.limit2):
                return True
        return False

    def update(self):
        """Bin the particles again (``nnps.update()``) and build, at these
        positions, the list of every pair with an array that has moved
        since its list was built; the others keep theirs. Remember the
        positions."""
        nnps = self.nnps
        narrays = len(nnps.particles)
        now = [positions(pa) for pa in nnps.particles]
        saved = self._saved or [None] * narrays
        moved = [old is None or
                 not all(np.array_equal(a, b) for a, b in zip(old, new))
                 for old, new in zip(saved, now)]
        build = [(d, s) for d, s in self.pairs if moved[d] or moved[s]]
        keep = set(d * narrays + s for d, s in self.pairs
                   if not (moved[d] or moved[s]))
        # nnps.update() empties every cache it holds: hold back the kept
        caches = nnps.cache
        nnps.cache = [c for k, c in enumerate(caches) if k not in keep]
        try:
            nnps.update()
        finally:
            nnps.cache = caches
        if self.threads:
            set_number_of_threads(self.threads)
        try:
            for d, s in build:
                nnps.set_context(s, d)
                caches[d * narrays + s].find_all_neighbors()
        finally:
            if self.threads:
                set_number_of_threads(self._restore)
        self._saved = now
        self.last_built = build
        self.pairs_kept += len(self.pairs) - len(build)
        self.builds += 1

    def summary(self):
        """How often the lists were built and kept (for results.json)."""
        return dict(skin=self.skin, kept=True, builds=self.builds,
                    reuses=self.reuses, pair_lists_kept=self.pairs_kept)


def positions(pa):
    """``(n, x, y, z)``: a copy of the positions of ``pa``'s particles."""
    n = pa.get_number_of_particles()
    return (n, pa.x[:n].copy(), pa.y[:n].copy(), pa.z[:n].copy())


def equation_pairs(acceleration_evals, names):
    """(destination, source) indices into ``names`` of every equation."""
    index = {n: i for i, n in enumerate(names)}
    pairs = []

    def visit(groups):
        for g in groups:
            if g.has_subgroups:
                visit(g.equations)
                continue
            for e in g.equations:
                for s in e.sources or ():
                    pairs.append((index[e.dest], index[s]))
    for a_eval in acceleration_evals:
        visit(a_eval.equation_groups)
    return pairs
