"""Slump flow of fresh concrete in 3D: the Abrams cone lifted off a plate.

What:      the cone of JIS A 1101 / EN 12350-8 (--cone-top-diameter 100
           mm, --cone-bottom-diameter 200 mm, --cone-height 300 mm: 5.5 L)
           full of bi-viscosity Bingham concrete on a no-slip plate
           (--plate-width 900 mm square, the EN plate's minimum), the cone
           removed at t = 0; run until the spread stops.
           Concrete: tau_y 150 Pa, eta_p 50 Pa s, rho0 2300 kg/m^3.
Reference: the thin-pancake arrested state of Roussel and Coussot (2005):
           h(r) = sqrt(2 tau_y (R - r) / (rho g)), whose volume gives the
           spread D = 2 R, R = (225 rho g V^2 / (128 pi^2 tau_y))^(1/5)
           (isph_bingham.exact.slump_spread), with V the particles' volume
           N dx^3. It holds where the layer is thin, h(0) << R.
Settings:  dx = 17.7 mm (970 particles), the semi-implicit viscous step,
           the critical strain rate from the cone height (docs/theory.md),
           dt up to a 2 ms ceiling from the CFL and body-force limits, until
           the spread stops (at most --tf 30 s).
Run:       isph-bingham run slump_flow [--tau-y 150 --eta-p 50 --dx 0.0125]
Results:   results.json (spread_final and spread_final_band [m]: where the
           spread comes to rest, from a fit of its late history; spread_last,
           stopped, stop_rule, t500 [s], thickness_final [m], spread_exact,
           spread_error, the spread series, regularisation, ...; the
           thickness is the mean over the central disc of radius 2 dx),
           slump_flow.png (top view with the measured and the reference
           circles, the profile h(r) against the reference, the spread in
           time) and slump_flow_3d.png (the reconstructed free surface,
           coloured by pressure).

The spread is the standard's: the mean of diameters measured across the
centre, here the 4 diameters through 8 sectors of 45 degrees. In each
sector the radius is that of the farthest particle that is not isolated
(particles beyond a gap wider than 2 dx are dropped, from outside in), plus
dx/2.
t500 is the first time the spread reaches 500 mm.
"""
import os

import numpy as np

from isph_bingham.app import ISPHApp, main, require_min
from isph_bingham.errors import InputError
from isph_bingham.exact import slump_profile, slump_spread
from isph_bingham.geometry import cone

#: sectors of the spread measurement (diameters: half as many)
SECTORS = 8
#: the spread at which t500 is read [m]
D500 = 0.5


def sector_radii(x, z, dx, sectors=SECTORS):
    """The radius of the material in each of ``sectors`` equal sectors
    around the axis x = z = 0 (a sector with no particle: 0): the farthest
    particle once those isolated beyond a gap wider than 2 dx are dropped
    (a thin sheet may tear behind the front, so the front is found from
    outside in)."""
    r = np.hypot(x, z)
    k = ((np.arctan2(z, x) + np.pi) / (2 * np.pi) * sectors).astype(int)
    k = np.minimum(k, sectors - 1)
    out = np.zeros(sectors)
    for s in range(sectors):
        rs = np.sort(r[k == s])
        if len(rs) == 0:
            continue
        j = len(rs) - 1
        while j > 0 and rs[j] - rs[j - 1] > 2 * dx:
            j -= 1
        out[s] = rs[j] + 0.5 * dx
    return out


def spread_of(x, z, dx, sectors=SECTORS):
    """The mean diameter through opposite sectors [m]."""
    r = sector_radii(x, z, dx, sectors)
    half = sectors // 2
    return float(np.mean(r[:half] + r[half:]))


def ring_profile(x, z, dx, width=2.0):
    """Mean thickness h(r) of the material [m]: the particles' volume
    (dx^3 each) in rings of ``width`` dx around the axis, over the ring's
    area (the highest particle of a ring would read the roughness of the
    surface, not its mean height). Returns ring centres and thicknesses."""
    r = np.hypot(x, z)
    edges = np.arange(0.0, r.max() + width * dx, width * dx)
    counts = np.histogram(r, edges)[0]
    area = np.pi * (edges[1:] ** 2 - edges[:-1] ** 2)
    keep = counts > 0
    return (0.5 * (edges[1:] + edges[:-1]))[keep], \
        (counts * dx ** 3 / area)[keep]


class SlumpFlow(ISPHApp):
    dim = 3
    # dx = 25 / sqrt(2) mm (docs/validation.md, "Slump flow"): at tau_y =
    # 150 Pa it is within 2 % of the formula and at rest in 1.6 s, with 3
    # particles over the formula's depth h(0); 25 mm meets the 5 % target
    # too with 2, and 12.5 mm is still creeping at 10 s
    scheme_defaults = dict(dx=0.025 / 2 ** 0.5, rho0=2300.0, tau_y=150.0,
                           eta_p=50.0, viscous_step='implicit')
    solver_defaults = dict(dt=2e-3, tf=30.0, pfreq=250)
    tracks_front = True

    def add_scene_options(self, group):
        add = group.add_argument
        add('--cone-top-diameter', type=float, default=0.1,
            help='inner diameter of the cone at its top [m]')
        add('--cone-bottom-diameter', type=float, default=0.2,
            help='inner diameter of the cone at the plate [m]')
        add('--cone-height', type=float, default=0.3, help='cone height [m]')
        add('--plate-width', type=float, default=0.9,
            help='side of the square plate [m]')

    def consume_scene_options(self):
        o = self.options
        for flag, val in (('--cone-top-diameter', o.cone_top_diameter),
                          ('--cone-bottom-diameter', o.cone_bottom_diameter),
                          ('--cone-height', o.cone_height),
                          ('--plate-width', o.plate_width)):
            require_min(flag, val, 0.0, 'm')
        if o.cone_top_diameter > o.cone_bottom_diameter:
            raise InputError('--cone-top-diameter %g m is larger than '
                             '--cone-bottom-diameter %g m' % (
                                 o.cone_top_diameter, o.cone_bottom_diameter))
        self.r_top = 0.5 * o.cone_top_diameter
        self.r_bot = 0.5 * o.cone_bottom_diameter
        self.hcone = o.cone_height
        self.plate = o.plate_width

    def height_scale(self):
        """The cone height: the deepest the material is at rest."""
        return self.hcone

    def velocity_scale(self):
        """Free fall from the top of the cone, sqrt(2 g H)."""
        return float(np.sqrt(2 * self.g * self.hcone))

    def create_particles(self):
        fluid, boundary, wall = cone(self.r_bot, self.r_top, self.hcone,
                                     0.5 * self.plate, self.dx, self.rho0,
                                     self.hdx, self.dim)
        arrays = [fluid, boundary, wall]
        self.scheme.setup_properties(arrays)
        return arrays

    def volume(self):
        """The material's volume as the lattice holds it: N dx^dim."""
        return self.particles[0].get_number_of_particles() * \
            self.dx ** self.dim

    def observe(self, solver, t):
        f = self.particles[0]
        n = f.get_number_of_particles(real=True)
        self.front.record(t, spread_of(f.x[:n], f.z[:n], self.dx))

    # Post-processing -----------------------------------------------------
    def post_process(self, info_fname):
        from pysph.solver.utils import load
        self.load_run(info_fname)
        if not self.output_files or not self.front.history:
            return
        s = self.scheme
        arrays = load(self.output_files[-1])['arrays']
        last = arrays['fluid']
        t, D = self.front.series()
        V = len(last.x) * self.dx ** 3
        # no arrested state without a yield stress
        D_ref = slump_spread(V, s.tau_y, s.rho0, self.g) if s.tau_y > 0 \
            else None
        fs = self.front.summary()
        arrest = fs['arrest'] or {}
        final = arrest.get('final')
        rc, hc = ring_profile(last.x, last.z, self.dx)
        above = np.where(D >= D500)[0]
        # off the plate: below its surface or beyond its edge
        P = 0.5 * self.plate
        escaped = int(np.sum((last.y < -self.dx) | (np.abs(last.x) > P) |
                             (np.abs(last.z) > P)))
        res = dict(
            scene='slump_flow', volume=V, n_fluid=len(last.x),
            particles={k: len(pa.x) for k, pa in arrays.items()},
            cone=dict(top_diameter=2 * self.r_top,
                      bottom_diameter=2 * self.r_bot, height=self.hcone),
            plate_width=self.plate, t_final=float(t[-1]),
            spread_last=float(D[-1]), spread_final=final,
            spread_final_band=arrest.get('band'),
            arrest_law=arrest.get('law'),
            spread_exact=D_ref,
            spread_error=(None if D_ref is None else float(
                (final if final is not None else D[-1]) / D_ref - 1)),
            thickness_final=float(hc[0]) if len(hc) else None,
            thickness_exact=None if D_ref is None else float(slump_profile(
                0.0, 0.5 * D_ref, s.tau_y, s.rho0, self.g)),
            t500=float(t[above[0]]) if len(above) else None,
            sector_radii=sector_radii(last.x, last.z, self.dx).tolist(),
            escaped=escaped,
            stopped=fs['stopped'], stop_rule=fs['stop_rule'],
            front_speed_final=fs['front_speed_final'],
            time=t[::20], spread=D[::20])
        self.write_results(res)
        self._plot(last, rc, hc, t, D, res)
        self.render_last('slump_flow_3d.png', scalar='p', view='iso',
                         solids=False, surface=True)

    def _plot(self, f, rc, hc, t, D, res):
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        s = self.scheme
        R_ref = 0.5 * (res['spread_exact'] or 0.0)
        D_run = res['spread_final'] or res['spread_last']
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
        sc = ax[0].scatter(f.x, f.z, s=3, c=f.y, cmap='viridis')
        th = np.linspace(0, 2 * np.pi, 200)
        ax[0].plot(0.5 * D_run * np.cos(th), 0.5 * D_run * np.sin(th), 'k-',
                   label='spread %.0f mm' % (1e3 * D_run))
        if R_ref:
            ax[0].plot(R_ref * np.cos(th), R_ref * np.sin(th), 'r--',
                       label='Roussel-Coussot %.0f mm' % (2e3 * R_ref))
        ax[0].set_aspect('equal')
        ax[0].set_xlabel('x [m]')
        ax[0].set_ylabel('z [m]')
        ax[0].legend(fontsize=8, loc='upper right')
        fig.colorbar(sc, ax=ax[0], label='height y [m]')
        ax[0].set_title('top view, t = %.2f s' % t[-1], fontsize=9)
        if R_ref:
            rr = np.linspace(0, R_ref, 200)
            ax[1].plot(rr, slump_profile(rr, R_ref, s.tau_y, s.rho0, self.g),
                       'r--', label='Roussel-Coussot')
        ax[1].plot(rc, hc, 'k.-', label='computed (volume per ring area)')
        ax[1].set_xlabel('r [m]')
        ax[1].set_ylabel('h [m]')
        ax[1].legend(fontsize=8)
        ax[1].set_title('profile', fontsize=9)
        ax[2].plot(t, D, 'k-')
        if R_ref:
            ax[2].axhline(2 * R_ref, color='r', ls='--',
                          label='Roussel-Coussot')
            ax[2].legend(fontsize=8)
        ax[2].axhline(D500, color='gray', ls=':', lw=1)
        ax[2].set_xlabel('t [s]')
        ax[2].set_ylabel('spread [m]')
        ax[2].set_title(r'$\tau_y$ = %g Pa, $\eta_p$ = %g Pa s' % (
            s.tau_y, s.eta_p), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'slump_flow.png'), dpi=100)
        plt.close(fig)


if __name__ == '__main__':
    main(SlumpFlow)
