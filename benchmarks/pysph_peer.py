"""PySPH's WCSPH or EDAC on one of our Bingham scenes, as a Newtonian fluid.

PySPH has no yield-stress viscosity, so the peer runs the scene's geometry
(built by our example itself: same lattice, same solid layers, which are
merged into one PySPH boundary array) as a Newtonian fluid of viscosity
--eta [Pa s] (the stability study passes the bi-viscosity eta_0, the
largest viscosity of the Bingham run). WCSPH: Tait equation, c0 = 10 U
with U the scene's velocity scale, alpha = 0.1; EDAC: same c0, no
artificial viscosity; both with the cubic spline at h = 1.2 dx like ours.
Fixed --timestep (no adaptive step): the stability study sets it.

Writes peer.json (steps, t, the largest volume error
|sum(m/rho)/V0 - 1| over the steps, and why it failed: NaN, a particle
out of the domain, or a volume error above 5 %).

    python benchmarks/pysph_peer.py --scene bingham_collapse --peer wcsph \
        --eta 100 --timestep 1e-4 --tf 0.2 -d out
"""
import json
import os
import sys

import numpy as np
from pysph.base.kernels import CubicSpline
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.scheme import SchemeChooser, WCSPHScheme
from pysph.sph.wc.edac import EDACScheme

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

VOLUME_LIMIT = 0.05
# our scheme's default h / dx (the scenes keep it)
from isph_bingham.scheme import PARAMETERS  # noqa: E402
HDX = PARAMETERS['hdx'][1]


def scene_app(name, argv):
    """Our example app with its options parsed (nothing compiled)."""
    from common import scene
    return scene(name, argv)


class Peer(Application):

    def add_user_options(self, group):
        group.add_argument('--scene', default='bingham_collapse',
                           choices=('bingham_collapse', 'l_flow'))
        group.add_argument('--eta', type=float, default=100.0,
                           help='Newtonian viscosity [Pa s]')
        group.add_argument('--scene-args', default='',
                           help='options passed to our example (geometry)')

    def consume_user_options(self):
        o = self.options
        self.ex = scene_app(o.scene, o.scene_args.split())
        self.dx, self.rho0 = self.ex.dx, self.ex.rho0
        self.h = self.ex.scheme.h       # h = hdx dx, as in our run
        self.U = self.ex.velocity_scale()
        self.c0 = 10 * self.U
        self.nu = o.eta / self.rho0

    def create_scheme(self):
        kw = dict(fluids=['fluid'], solids=['boundary'], dim=2, rho0=1.0,
                  c0=1.0)
        wcsph = WCSPHScheme(h0=1.0, hdx=HDX, alpha=0.1, **kw)
        edac = EDACScheme(nu=0.0, h=1.0, pb=0.0, clamp_p=True, **kw)
        return SchemeChooser(default='wcsph', wcsph=wcsph, edac=edac)

    def configure_scheme(self):
        s = self.scheme
        g = -self.ex.g
        if self.options.scheme == 'wcsph':
            s.configure(rho0=self.rho0, c0=self.c0, h0=self.h, nu=self.nu,
                        gy=g)
        else:
            s.configure(rho0=self.rho0, c0=self.c0, h=self.h, nu=self.nu,
                        gy=g)
        s.configure_solver(kernel=CubicSpline(dim=2), dt=1e-4, tf=0.2,
                           adaptive_timestep=False, pfreq=10 ** 9)

    def create_particles(self):
        arrays = {pa.name: pa for pa in self.ex.create_particles()}
        dx, rho = self.dx, self.rho0
        f = arrays['fluid']
        sx = np.concatenate([arrays[n].x for n in ('boundary', 'wall')])
        sy = np.concatenate([arrays[n].y for n in ('boundary', 'wall')])
        kw = dict(h=self.h, m=rho * dx * dx, rho=rho)
        fluid = get_particle_array(name='fluid', x=f.x.copy(), y=f.y.copy(),
                                   **kw)
        solid = get_particle_array(name='boundary', x=sx, y=sy, **kw)
        self.scheme.setup_properties([fluid, solid])
        self.V0 = float(np.sum(fluid.m / fluid.rho))
        self.lo = np.array([sx.min(), sy.min()]) - 2 * self.h
        self.hi = np.array([sx.max(), np.inf]) + 2 * self.h
        self.vol_max, self.fail = 0.0, None
        return [fluid, solid]

    def post_step(self, solver):
        f = self.particles[0]
        bad = ~(np.isfinite(f.x) & np.isfinite(f.y) & np.isfinite(f.rho))
        if bad.any():
            self.fail = 'NaN at step %d' % (solver.count + 1)
        else:
            out = ((f.x < self.lo[0]) | (f.x > self.hi[0]) | (f.y < self.lo[1]))
            vol = abs(float(np.sum(f.m / f.rho)) / self.V0 - 1)
            self.vol_max = max(self.vol_max, vol)
            if out.any():
                self.fail = '%d particle(s) left the domain at step %d' % (
                    out.sum(), solver.count + 1)
            elif vol > VOLUME_LIMIT:
                self.fail = 'volume error %.1f %% at step %d' % (
                    100 * vol, solver.count + 1)
        if self.fail:
            solver.tf = solver.t          # end the run after this step
        self._steps = solver.count + 1

    def write(self):
        res = dict(scheme=self.options.scheme, scene=self.options.scene,
                   eta=self.options.eta, dt=self.solver.dt,
                   steps=getattr(self, '_steps', 0), t=float(self.solver.t),
                   c0=self.c0, volume_error_max=self.vol_max,
                   failed=self.fail is not None, reason=self.fail)
        with open(os.path.join(self.output_dir, 'peer.json'), 'w') as f:
            json.dump(res, f, indent=2)


if __name__ == '__main__':
    app = Peer()
    app.run()
    app.write()
