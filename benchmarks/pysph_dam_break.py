"""PySPH's own dam_break_2d, made physically consistent at every --dx.

PySPH's example keeps the particle h and mass at their dx = 0.03 values when
--dx changes, and its SISPH branch runs at dt = 1e-3 unless --timestep is
given. This subclass builds the particles itself (h = hdx dx, m = rho dx^2,
the same fluid lattice as isph_bingham's water_dam_break: cell centres in
[0, 1] x [0, 2]), gives SISPH dt = 0.125 h / sqrt(2 g H) as its example
intends, and records the surge front every step (front.json), with the same
definition as isph_bingham.observables.front.

    python benchmarks/pysph_dam_break.py --scheme edac --dx 0.02 --tf 0.64 \
        -d out/edac_dx0.02
"""
import json
import os
import time

import numpy as np
from pysph.base.utils import get_particle_array
from pysph.examples import dam_break_2d as db
from pysph.tools.geometry import get_2d_tank

from isph_bingham.observables import front
from isph_bingham.geometry import lattice


class PeerDamBreak(db.DamBreak2D):

    def create_scheme(self):
        # PySPH's ISPHScheme is not among dam_break_2d's choices; added here
        # with the example's constants and a time step from the same
        # velocity scale as SISPH's, to see whether it runs this scene.
        from pysph.sph.isph.isph import ISPHScheme
        s = super().create_scheme()
        s.schemes['isph'] = ISPHScheme(
            ['fluid'], ['boundary'], dim=2, nu=db.nu, rho0=db.ro, c0=db.co,
            alpha=db.alpha, gy=-db.g)
        return s

    def configure_scheme(self):
        if self.options.scheme == 'isph':
            self.scheme.configure_solver(dt=0.125 * self.h / db.vref, tf=2.5,
                                         adaptive_timestep=False, pfreq=10)
            self._front, self._t0 = [], None
            return
        super().configure_scheme()
        if self.options.scheme == 'sisph':
            dt = 0.125 * self.h / db.vref
            self.scheme.configure_solver(dt=dt, tf=2.5, adaptive_timestep=False,
                                         pfreq=10)
        if self.options.scheme == 'iisph':
            self.scheme.configure_solver(dt=0.125 * 10 * self.h / db.co,
                                         tf=2.5, adaptive_timestep=True)
        self._front = []
        self._t0 = None

    def create_particles(self):
        dx, h, ro = self.dx, self.h, db.ro
        xt, yt = get_2d_tank(dx=dx, length=db.container_width,
                             height=db.container_height, base_center=[2, 0],
                             num_layers=4)
        xf, yf = lattice([0.0, 0.0], [db.fluid_column_width,
                                      db.fluid_column_height], dx)
        m = ro * dx * dx
        fluid = get_particle_array(name='fluid', x=xf, y=yf, h=h, m=m, rho=ro)
        boundary = get_particle_array(name='boundary', x=xt, y=yt, h=h, m=m,
                                      rho=ro)
        self.scheme.setup_properties([fluid, boundary])
        if self.options.scheme == 'iisph':
            fluid.x += dx / 4
        return [fluid, boundary]

    def pre_step(self, solver):
        if self._t0 is None:
            self._t0 = time.perf_counter()

    def post_step(self, solver):
        f = self.particles[0]
        self._front.append((solver.t, front(f.x, self.dx), solver.dt))

    def post_process(self, info_fname):
        if not self._front:
            return
        t, z, dt = map(np.array, zip(*self._front))
        L, g = db.fluid_column_width, 9.81
        out = dict(scheme=self.options.scheme, dx=self.dx, hdx=self.hdx,
                   h=self.h, n_fluid=int(self.particles[0].get_number_of_particles()),
                   steps=len(t), dt_mean=float(dt.mean()),
                   wall_time=time.perf_counter() - self._t0,
                   fluid_y_min=float(self.particles[0].y.min()),
                   # fluid particles more than 2 dx into or through a wall
                   # of the tank (inner box [0, 4] x [0, 4])
                   n_outside=int(np.sum(
                       (self.particles[0].y < -2 * self.dx) |
                       (self.particles[0].x < -2 * self.dx) |
                       (self.particles[0].x > db.container_width +
                        2 * self.dx))),
                   T=(t * np.sqrt(2 * g / L)).tolist(), Z_over_L=(z / L).tolist())
        with open(os.path.join(self.output_dir, 'front.json'), 'w') as fp:
            json.dump(out, fp)


if __name__ == '__main__':
    app = PeerDamBreak()
    app.run()
    app.post_process(app.info_filename)
