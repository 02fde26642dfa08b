"""Bingham plane Poiseuille flow: a periodic channel driven by a body force.

What:      channel |y| < H (half-width), periodic in x, no-slip walls, body
           force per unit mass fx along x, bi-viscosity Bingham fluid
           (defaults rho0 2300, tau_y 20 Pa, eta_p 5 Pa s, beta 0.5,
           fx 0.4348 m/s^2 so that the ideal plug is |y| < 0.4 H), run from
           rest to steady state.
Reference: exact ideal-Bingham profile (plug y0 = tau_y/G, G = rho0 fx)
           u = [G(H^2-y^2) - 2 tau_y (H-|y|)]/(2 eta_p), and the exact
           bi-viscosity profile (pseudo-plug |y| < yc = tau_y(1+2 beta)/G with
           viscosity eta_0), isph_bingham.exact.
Cost:      defaults: 20 particles across H, semi-implicit viscous step,
           5 s of flow; the time loop is in the README's table.
           The density part of the PPE source is weighted 0.01 here: in a
           shear flow the lattice's number density flickers as layers slide
           past each other, and a stronger density correction turns that
           into velocity noise; Fickian particle shifting (--shift 2) keeps
           the lattice regular (without it the velocity noise grows).
           The wall velocity is extrapolated through the wall surface
           (--wall-velocity extrapolate): the mirror that the other scenes
           use overstates the wall shear by a first-order error.
           Measured in docs/validation.md.
Run:       isph-bingham run bingham_poiseuille [--beta 0.01] [--viscous-step explicit]
Results:   results.json (profile_error_biviscosity, profile_error_bingham,
           yield_surface, yield_surface_exact, ...) and
           bingham_poiseuille.png.

Errors are L2 over the fluid particles, relative to the exact centre-line
speed. The yield surface is the |y| that separates unyielded (inside) from
yielded particles with the fewest misclassified particles.
"""
import os

import numpy as np

from isph_bingham.app import PeriodicAlongX, main, require_min
from isph_bingham.exact import (bingham_poiseuille, biviscosity_poiseuille,
                                biviscosity_yield_surface)
from isph_bingham.geometry import channel


def yield_surface(ay, yielded):
    """The |y| that best separates plug (inside) from yielded (outside):
    the threshold with the fewest misclassified particles (midpoint of the
    best gap between sorted |y|)."""
    order = np.argsort(ay)
    a, yl = ay[order], yielded[order]
    # errors if the threshold lies after position k: yielded before it,
    # plug after it
    wrong = np.concatenate([[0], np.cumsum(yl)]) + \
        np.concatenate([np.cumsum((~yl)[::-1])[::-1], [0]])
    k = int(np.argmin(wrong))
    if k == 0:
        return 0.0
    if k == len(a):
        return float(a[-1])
    return float(0.5 * (a[k - 1] + a[k]))


class BinghamPoiseuille(PeriodicAlongX):
    gravity = None
    scheme_defaults = dict(dx=0.0025, rho0=2300.0, tau_y=20.0, eta_p=5.0,
                           beta=0.5, viscous_step='implicit', ppe_relax=0.01,
                           shift=2.0, wall_velocity='extrapolate')
    solver_defaults = dict(dt=0.01, tf=5.0, pfreq=100)

    def add_scene_options(self, group):
        group.add_argument('--half-width', type=float, default=0.05,
                           help='channel half-width H [m]')
        group.add_argument('--fx', type=float, default=0.4348,
                           help='body force per unit mass along x [m/s^2]')
        super().add_scene_options(group)

    def consume_scene_options(self):
        o = self.options
        self.H, self.fx = o.half_width, o.fx
        require_min('--fx', self.fx, 0, 'm/s^2')
        super().consume_scene_options()

    def scheme_overrides(self):
        return dict(gx=self.fx)

    def create_particles(self):
        arrays = list(channel(self.H, self.length, self.dx,
                              self.rho0, self.hdx, self.dim))
        self.scheme.setup_properties(arrays)
        return arrays

    def velocity_scale(self):
        """The exact centre-line speed of the steady flow."""
        s = self.scheme
        return float(biviscosity_poiseuille(0.0, self.H, s.rho0 * self.fx,
                                            s.tau_y, s.eta_p, s.beta))

    def exact(self, y):
        s = self.scheme
        G = s.rho0 * self.fx
        return (biviscosity_poiseuille(y, self.H, G, s.tau_y, s.eta_p, s.beta),
                bingham_poiseuille(y, self.H, G, s.tau_y, s.eta_p))

    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files:
            return
        data = load(self.output_files[-1])
        f = data['arrays']['fluid']
        s = self.scheme
        G = s.rho0 * self.fx
        u_bv, u_b = self.exact(f.y)
        uc_bv = float(biviscosity_poiseuille(0.0, self.H, G, s.tau_y, s.eta_p,
                                             s.beta))
        uc_b = float(bingham_poiseuille(0.0, self.H, G, s.tau_y, s.eta_p))
        err_bv = np.sqrt(np.mean((f.u - u_bv) ** 2)) / uc_bv
        err_b = np.sqrt(np.mean((f.u - u_b) ** 2)) / uc_b
        yc = biviscosity_yield_surface(self.H, G, s.tau_y, s.eta_p, s.beta)
        ay = np.abs(f.y)
        ys = yield_surface(ay, f.yielded > 0.5)
        t = data['solver_data']['t']
        res = dict(scene='bingham_poiseuille', H=self.H,
                   H_over_dx=self.H / self.dx, fx=self.fx, G=G, t_final=t,
                   steps=data['solver_data']['count'],
                   u_centre=float(f.u[np.argmin(ay)]), u_centre_exact=uc_bv,
                   profile_error_biviscosity=err_bv,
                   profile_error_bingham=err_b,
                   yield_surface=ys, yield_surface_exact=yc,
                   yield_surface_error_over_dx=abs(ys - yc) / self.dx,
                   plug_half_width_bingham=min(s.tau_y / G, self.H),
                   v_max=float(np.abs(f.v).max()))
        self.write_results(res)
        self._plot(f, res)

    def _plot(self, f, res):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        yy = np.linspace(-self.H, self.H, 201)
        u_bv, u_b = self.exact(yy)
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(f.u, f.y / self.H, '.', ms=3, label='ISPH-Bingham')
        ax.plot(u_bv, yy / self.H, 'k-', label=r'exact bi-viscosity, $\beta$ = %g'
                % self.scheme.beta)
        ax.plot(u_b, yy / self.H, 'r--', label='exact ideal Bingham')
        for sgn in (-1, 1):
            ax.axhline(sgn * res['yield_surface_exact'] / self.H, color='k',
                       ls=':', lw=0.8)
        ax.set_xlabel('u [m/s]')
        ax.set_ylabel('y / H')
        ax.set_title('L2 error %.2f %% (bi-viscosity), %.2f %% (Bingham)'
                     % (100 * res['profile_error_biviscosity'],
                        100 * res['profile_error_bingham']), fontsize=9)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'bingham_poiseuille.png'),
                    dpi=110)
        plt.close(fig)


if __name__ == '__main__':
    main(BinghamPoiseuille)
