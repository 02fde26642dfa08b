"""Bingham heap: a heap of yield-stress material at a given load, at rest or
slumping to rest.

What:      a heap h(x) = sqrt(s 2 B (x0 - |x|)), B = tau_y / (rho0 g), on a
           no-slip floor, symmetric about x = 0 (a symmetry plane, as the
           collapse's back wall), at rest at t = 0. Its shear stress on the
           floor, rho0 g h |h'| in lubrication theory, is s tau_y all
           along it: s = --load.
Reference: exact statics. Below yield (s < 1) the lubrication stress field
           is admissible everywhere: the heap must not move, and its front
           stays at x0. Above yield (s > 1) the floor yields all along the
           heap; in lubrication it slumps until it reaches the critical
           profile s = 1 (h h' = B) with the same area, whose front is
           x_N = s^(1/3) x0 (isph_bingham.exact.lubrication_runout). The
           load the final heap stands at, fitted to its body
           (observables.heap_load), is 1 there.
           The L-flow's material by default (tau_y 150 Pa, eta_p 50 Pa s,
           rho0 2300): the slump is viscous (Re << 1), so inertia carries
           no heap beyond the critical profile.
Settings:  --load 0.8, --heap-length x0 = 0.4 m, dx = 8.33 mm, dt <= 2 ms,
           the regularisation from the heap's height (docs/theory.md, S15).
Run:       isph-bingham run bingham_heap [--load 0.8 | --load 2]
Results:   results.json (runout, runout_exact (x0 below yield, x_N above),
           runout_error, runout_final and band, load, load_final,
           displacement_max, displacement_median, stopped, ...) and
           bingham_heap.png (final shape against the reference, front in
           time).
"""
import numpy as np

from isph_bingham.app import main, require_min
from isph_bingham.errors import InputError
from isph_bingham.exact import lubrication_profile, lubrication_runout
from isph_bingham.examples.bingham_collapse import BinghamCollapse
from isph_bingham.observables import heap_load


class BinghamHeap(BinghamCollapse):
    scheme_defaults = dict(dx=0.025 / 3, rho0=2300.0, tau_y=150.0,
                           eta_p=50.0, viscous_step='implicit',
                           ppe_relax=0.015)
    solver_defaults = dict(dt=2e-3, tf=30.0, pfreq=500)
    reference_name = 'exact statics'
    picture = 'bingham_heap.png'
    scene_name = 'bingham_heap'

    def add_scene_options(self, group):
        group.add_argument('--load', type=float, default=0.8,
                           help='shear stress on the floor over tau_y, '
                           'the same all along the heap (< 1: below '
                           'yield, the heap stays at rest) [-]')
        group.add_argument('--heap-length', type=float, default=0.4,
                           help='half length x0 of the heap [m]')
        group.add_argument('--tank-width', type=float, default=1.0,
                           help='floor length from the symmetry plane [m]')

    def consume_scene_options(self):
        o = self.options
        require_min('--load', o.load, 0.0, '')
        require_min('--heap-length', o.heap_length, 0.0, 'm')
        require_min('--tank-width', o.tank_width, 0.0, 'm')
        self.load, self.x0, self.W = o.load, o.heap_length, o.tank_width
        self.symmetric = True
        front = max(self.load, 1.0) ** (1 / 3) * self.x0
        if front >= self.W:
            raise InputError(
                '--tank-width %g m must exceed the heap\'s arrested front '
                'max(1, load)^(1/3) x0 = %g m' % (self.W, front))

    @property
    def B(self):
        s = self.scheme
        return s.tau_y / (s.rho0 * self.g) if s.tau_y > 0 else 0.0

    def height(self, x):
        """The initial heap's height at x [m]."""
        return np.sqrt(np.maximum(
            self.load * 2 * self.B * (self.x0 - np.abs(x)), 0.0))

    def height_scale(self):
        return float(self.height(0.0))

    def velocity_scale(self):
        """Free fall from the top of the heap."""
        return float(np.sqrt(2 * self.g * max(self.height_scale(), 1e-3)))

    def create_particles(self):
        if self.B <= 0:
            raise InputError('bingham_heap needs a yield stress '
                             '(--tau-y > 0): its reference is the statics '
                             'of a yield-stress heap')
        dx = self.dx
        # the column the heap is cut from, whole lattice cells
        self.a = round(self.x0 / dx) * dx
        self.b = max(np.ceil(self.height_scale() / dx), 1) * dx
        arrays = super().create_particles()
        f = arrays[0]
        f.remove_particles(np.flatnonzero(f.y > self.height(f.x)))
        if f.get_number_of_particles() == 0:
            raise InputError('the heap holds no particle at dx = %g m' % dx)
        return arrays

    def half_area(self):
        """The area of the heap's half x >= 0 [m^2], from its particles
        (a whole-cell lattice holds a little less than the curve)."""
        from pysph.solver.utils import load
        f = self.particles[0] if self.particles else \
            load(self.output_files[0])['arrays']['fluid']
        return 0.5 * f.get_number_of_particles() * self.dx * self.dx

    def arrested_runout(self):
        """x0 below yield; the critical heap of the same (lattice) area
        above it."""
        s = self.scheme
        if self.load <= 1.0:
            return float(self.x0)
        return lubrication_runout(self.half_area(), s.tau_y, s.rho0,
                                  self.g)

    def arrested_profile(self, x, x_front):
        if self.load <= 1.0:
            return self.height(x)
        s = self.scheme
        return lubrication_profile(x, x_front, s.tau_y, s.rho0, self.g)

    def reference_results(self):
        from pysph.solver.utils import load
        first = load(self.output_files[0])['arrays']['fluid']
        last = load(self.output_files[-1])['arrays']['fluid']
        moved = np.hypot(last.x - first.x, last.y - first.y)
        return dict(load=self.load, heap_length=self.x0,
                    heap_height=self.height_scale(),
                    load_final=heap_load(np.abs(last.x), last.y, self.dx,
                                         self.B),
                    load_initial=heap_load(np.abs(first.x), first.y,
                                           self.dx, self.B),
                    displacement_max=float(moved.max()),
                    displacement_median=float(np.median(moved)))


if __name__ == '__main__':
    main(BinghamHeap)
