"""A Bingham layer on an incline: periodic along the slope, a no-slip
floor, a free surface.

What:      a layer of depth h (default 50 mm) of the paper's material
           on a plane inclined at ``--angle`` degrees (default 15: a plug
           about half the depth; gravity tilted: g sin(angle) along x,
           -g cos(angle) along y), periodic along x, started with a
           uniform speed ``--u0`` along the slope (default 0: at rest).
Reference: the shear stress is exactly rho g sin(angle) (h - y), so the
           material yields where it exceeds tau_y: a rigid plug of depth
           delta = tau_y / (rho g sin(angle)) rides on a sheared layer of
           depth h - delta. Below yield (delta >= h) the exact steady state
           is rest, and a layer set moving stops in a finite time; above
           it the steady profile is
           u(y) = rho g sin(angle) (y_c y - y^2 / 2) / eta_p for y < y_c
           = h - delta, and the plug's speed above.
Cost:      12 particles across h and along the periodic length, the
           semi-implicit viscous step, 5 s (the viscous time rho0 h^2 /
           eta_p is 0.115 s); measured in docs/validation.md.
Run:       isph-bingham run bingham_incline [--angle 3.81 --u0 0.05]
Results:   results.json (u_max, u_surface_exact, profile_rms, plug_depth,
           speed_history: (t, largest speed, mean u) of each dump, ...)
           and bingham_incline.png (the last profile against the exact
           one).
"""
import numpy as np

from isph_bingham.app import ISPHApp, PeriodicAlongX, require_min
from isph_bingham.errors import InputError
from isph_bingham.geometry import (check_fits, lattice, make_array,
                                   wall_layers)


def incline_profile(y, h, G, tau_y, eta_p):
    """The exact steady Bingham speed at heights ``y`` of a layer of depth
    h on a slope with driving stress gradient G = rho g sin(angle)."""
    yc = max(h - tau_y / G, 0.0) if G > 0 else 0.0
    y = np.minimum(np.asarray(y, dtype=float), yc)
    return G * (yc * y - 0.5 * y * y) / eta_p


class BinghamIncline(PeriodicAlongX):
    gravity = None
    scheme_defaults = dict(dx=0.05 / 12, rho0=2300.0, tau_y=150.0,
                           eta_p=50.0, viscous_step='implicit',
                           ppe_relax=0.015)
    solver_defaults = dict(dt=0.002, tf=5.0, pfreq=500)

    def add_scene_options(self, group):
        group.add_argument('--depth-h', type=float, default=0.05,
                           help='layer depth h [m]')
        group.add_argument('--angle', type=float, default=15.0,
                           help='slope angle [degrees] (the default puts '
                           'the plug about half the depth deep)')
        group.add_argument('--u0', type=float, default=0.0,
                           help='initial speed along the slope [m/s]')
        super().add_scene_options(group)

    def consume_scene_options(self):
        o = self.options
        self.h, self.angle, self.u0 = o.depth_h, o.angle, o.u0
        super().consume_scene_options()
        # before the default regularisation reads h (height_scale)
        require_min('--depth-h', self.h, 0, 'm')
        if not 0.0 <= self.angle < 90.0:
            raise InputError('--angle %r must be in [0, 90) degrees'
                             % self.angle)
        if not np.isfinite(self.u0):
            raise InputError('--u0 %r m/s must be finite' % self.u0)
        a = np.radians(self.angle)
        g = -ISPHApp.gravity[1]
        # the body force, and the guard's open side (away from gravity)
        self.g_vector = np.array([g * np.sin(a), -g * np.cos(a), 0.0])

    @property
    def driving_gradient(self):
        """G = rho0 g sin(angle) [Pa/m]: the shear stress is G (h - y)."""
        return self.scheme.rho0 * float(self.g_vector[0])

    def create_particles(self):
        dx, L = self.dx, self.length
        check_fits('--depth-h', self.h, dx, minimum=4)
        nl = wall_layers(self.hdx)
        fc = lattice([0.0, 0.0], [L, self.h], dx)
        sc = lattice([0.0, -nl * dx], [L, 0.0], dx)
        first = sc[1] > -dx
        wd = -sc[1]
        fluid = make_array('fluid', fc, dx, self.rho0, self.hdx, self.dim)
        arrays = [fluid,
                  make_array('boundary', [c[first] for c in sc], dx,
                             self.rho0, self.hdx, self.dim, wdist=wd[first]),
                  make_array('wall', [c[~first] for c in sc], dx, self.rho0,
                             self.hdx, self.dim, wdist=wd[~first])]
        self.scheme.setup_properties(arrays)
        fluid.u[:] = self.u0
        return arrays

    def velocity_scale(self):
        s = self.scheme
        return max(self.u0, float(incline_profile(
            self.h, self.h, self.driving_gradient, s.tau_y, s.eta_p)), 1e-3)

    def height_scale(self):
        return self.h

    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files:
            return
        s = self.scheme
        G = self.driving_gradient
        hist = []
        for f in self.output_files:
            d = load(f)
            fl = d['arrays']['fluid']
            hist.append((float(d['solver_data']['t']),
                         float(np.max(np.hypot(fl.u, fl.v))),
                         float(np.mean(fl.u))))
        d = load(self.output_files[-1])
        fl = d['arrays']['fluid']
        ue = incline_profile(fl.y, self.h, G, s.tau_y, s.eta_p)
        us = float(incline_profile(self.h, self.h, G, s.tau_y, s.eta_p))
        res = dict(scene='bingham_incline', h=self.h, angle=self.angle,
                   u0=self.u0, plug_depth=s.tau_y / G if G > 0 else None,
                   t_final=hist[-1][0], steps=d['solver_data']['count'],
                   u_surface_exact=us,
                   u_max=hist[-1][1], u_mean=hist[-1][2],
                   profile_rms=float(np.sqrt(np.mean((fl.u - ue) ** 2))),
                   yielded=float(np.mean(fl.yielded)),
                   v_max=float(np.abs(fl.v).max()),
                   speed_history=hist)
        self.write_results(res)
        self._plot(fl, G)

    def _plot(self, fl, G):
        import os

        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        s = self.scheme
        yy = np.linspace(0.0, self.h, 201)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot(fl.u, fl.y / self.h, '.', ms=3, label='ISPH-Bingham')
        ax.plot(incline_profile(yy, self.h, G, s.tau_y, s.eta_p),
                yy / self.h, 'k-', label='exact Bingham')
        ax.set_xlabel('u [m/s]')
        ax.set_ylabel('y / h')
        ax.set_title('layer on a %g degree slope, tau_y %g Pa'
                     % (self.angle, s.tau_y), fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'bingham_incline.png'),
                    dpi=100)
        plt.close(fig)
