"""Shared base of the examples: a PySPH Application around our scheme.

Every example is a :class:`ISPHApp`; all of PySPH's command-line options
work. Added here: the scheme's options, the time-step check before
compiling, ``results.json`` and a one-line error with exit status 2 for bad
input (:func:`main`).
"""
import json
import os
import sys

import numpy as np
from pysph.solver.application import Application

from .errors import InputError, ISPHError, SimulationFault
from .scheme import ISPHBinghamScheme


def require_min(flag, value, lo, unit='', strict=True):
    """InputError unless ``value`` > lo (``strict``) or >= lo, and finite."""
    ok = np.isfinite(value) and (value > lo if strict else value >= lo)
    if not ok:
        raise InputError('%s = %r%s is outside the allowed range %s%s, inf)'
                         % (flag, value, ' ' + unit if unit else '',
                            '(' if strict else '[', lo))


class ISPHApp(Application):
    """Base Application. Subclasses set ``dim``, ``scheme_defaults`` and
    ``solver_defaults`` and implement ``create_particles``."""

    dim = 2
    uses_gravity = True      # adds --g [m/s^2], gravity along -y
    scheme_defaults = {}
    solver_defaults = dict(dt=1e-3, tf=1.0)
    periodic = False

    def create_scheme(self):
        return ISPHBinghamScheme(
            fluids=['fluid'], boundaries=['boundary'], walls=['wall'],
            dim=self.dim, periodic=self.periodic, **self.scheme_defaults)

    def configure_scheme(self):
        if self.uses_gravity:
            self.g = self.options.g
            require_min('--g', self.g, 0, 'm/s^2')
            self.scheme.configure(gy=-self.g)
        self.scheme.configure(**self.scheme_overrides())
        self.scheme.configure_solver(**self.solver_kwargs())

    @property
    def dx(self):
        return self.scheme.dx

    @property
    def hdx(self):
        return self.scheme.hdx

    @property
    def rho0(self):
        return self.scheme.rho0

    def scheme_overrides(self):
        """Values the example derives from its own options (e.g. gy = -g)."""
        return {}

    def solver_kwargs(self):
        return dict(self.solver_defaults)

    def _setup_argparse(self):
        super()._setup_argparse()
        if self.uses_gravity:
            self.arg_parse.add_argument('--g', type=float, default=9.81,
                                        help='gravity along -y [m/s^2]')
        self.arg_parse.add_argument(
            '--no-vtk', action='store_false', dest='vtk', default=True,
            help='do not write VTK (.vtp per dump and a .pvd series) into '
            'OUTPUT_DIR/vtk during the run')

    def _configure_solver(self):
        opts = self.options
        dt = opts.time_step if opts.time_step is not None else self.solver.dt
        self.scheme.check_time_step(dt)
        super()._configure_solver()
        if opts.vtk and not opts.disable_output:
            self._hook_vtk()

    def _hook_vtk(self):
        """Write VTK right after every PySPH dump (same times, same count)."""
        from .output import VTKWriter
        solver = self.solver
        stem = os.path.basename(self.fname)
        self.vtk_writer = VTKWriter(self.output_dir, stem)
        dump = solver.dump_output

        def dump_with_vtk():
            dump()
            self.vtk_writer.write(solver.particles, solver.t, solver.count)

        solver.dump_output = dump_with_vtk

    # Per-step monitor ----------------------------------------------------
    def domain_bounds(self):
        """(lo, hi) that no fluid particle may leave: the box of the solid
        particles grown by 2h, open at the top (a splash may rise)."""
        if getattr(self, '_bounds', None) is None:
            solids = [pa for pa in self.particles if pa.name != 'fluid']
            x = np.concatenate([pa.x for pa in solids] or [np.zeros(1)])
            y = np.concatenate([pa.y for pa in solids] or [np.zeros(1)])
            pad = 2 * self.hdx * self.dx
            self._bounds = (np.array([x.min() - pad, y.min() - pad]),
                            np.array([x.max() + pad, np.inf]))
        return self._bounds

    def check_particles(self, solver, f, n):
        """Stop with SimulationFault on a NaN or a particle out of the
        domain, naming the particles and the step; the output files
        written so far stay as they are."""
        bad = ~(np.isfinite(f.x[:n]) & np.isfinite(f.y[:n]) &
                np.isfinite(f.u[:n]) & np.isfinite(f.v[:n]) &
                np.isfinite(f.p[:n]))
        step, t = solver.count + 1, solver.t + solver.dt   # the step just done
        if bad.any():
            ids = np.where(bad)[0]
            raise SimulationFault(
                'NaN in fluid particle(s) %s at step %d (t = %.6g s)'
                % (list(f.pid[ids[:5]]), step, t))
        lo, hi = self.domain_bounds()
        out = (f.x[:n] < lo[0]) | (f.x[:n] > hi[0]) | (f.y[:n] < lo[1])
        if out.any():
            ids = np.where(out)[0]
            raise SimulationFault(
                '%d fluid particle(s) left the domain at step %d (t = %.6g '
                's), first: pid %d at (%.4g, %.4g) m; domain x in [%.4g, '
                '%.4g], y >= %.4g' % (len(ids), step, t,
                                      f.pid[ids[0]], f.x[ids[0]],
                                      f.y[ids[0]], lo[0], hi[0], lo[1]))

    def post_step(self, solver):
        """Check for NaN and escaped particles, record t, dt and max|u| of
        the fluid every step, then :meth:`observe` (the example's own
        per-step observables)."""
        f = self.particles[0]
        n = f.get_number_of_particles(real=True)
        self.check_particles(solver, f, n)
        u2 = f.u[:n] ** 2 + f.v[:n] ** 2 + f.w[:n] ** 2
        mon = self.__dict__.setdefault('monitor', [])
        mon.append((solver.t, solver.dt, float(np.sqrt(u2.max())) if n else 0.0))
        self.observe(solver)

    def observe(self, solver):
        """Per-step hook for subclasses (called after every step)."""

    def monitor_series(self):
        """(t, dt, umax) arrays of this run's steps (empty if not run)."""
        mon = self.__dict__.get('monitor', [])
        if not mon:
            return np.zeros(0), np.zeros(0), np.zeros(0)
        return tuple(np.array(c) for c in zip(*mon))

    # Results -------------------------------------------------------------
    def results_path(self):
        return os.path.join(self.output_dir, 'results.json')

    def write_results(self, results):
        """Write named observables to results.json (atomic rename)."""
        path = self.results_path()
        tmp = path + '.tmp'
        with open(tmp, 'w') as f:
            json.dump(_jsonable(results), f, indent=2, sort_keys=True)
        os.replace(tmp, path)
        return path

    def ppe_stats(self):
        """Summary of the PPE solves of this run (empty when not run here)."""
        integ = getattr(self.solver, 'integrator', None)
        if integ is None or not getattr(integ, 'ppe', None) or \
                not integ.ppe.history:
            return {}
        s = integ.ppe.stats()
        it = np.array(s['iterations'])
        return dict(solver=integ.ppe.solver.name, solves=len(it),
                    iterations_mean=float(it.mean()),
                    iterations_max=int(it.max()),
                    residual_max=float(np.max(s['residual'])),
                    unknowns_mean=float(np.mean(s['unknowns'])),
                    dt_min=float(np.min(s['dt'])),
                    dt_max=float(np.max(s['dt'])))


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    return obj


def main(app_cls, argv=None, fname=None):
    """Run an example and its post_process; bad input -> one line, exit 2."""
    try:
        app = app_cls(fname=fname)
        app.run(argv)
        app.post_process(app.info_filename)
    except ISPHError as e:
        print('error: %s' % e, file=sys.stderr)
        sys.exit(2)
    return app
