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

from .errors import (InputError, ISPHError, PPESolverError, SimulationFault,
                     StrideOverflowError)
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

    def velocity_scale(self):
        """The scene's velocity scale U [m/s] for the CFL refusal
        dt > h / U (None: no such check). Called after create_particles."""
        return None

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
        self.arg_parse.add_argument(
            '--no-dt-check', action='store_false', dest='dt_check',
            default=True, help='run a --timestep above the explicit viscous '
            'or CFL limit instead of refusing it (stability studies)')
        # A step runs 6 neighbour loops at 2 sets of positions: PySPH's
        # neighbour cache finds each pair's neighbours once per set
        # (benchmarks/profile_step.py: 1.3x faster, bit-identical output).
        self.arg_parse.set_defaults(cache_nnps=True)
        self.arg_parse.add_argument(
            '--no-cache-nnps', action='store_false', dest='cache_nnps',
            help='do not cache the neighbours (PySPH\'s own default): '
            'search them again in every equation group; less memory')

    # Restart --------------------------------------------------------------
    def _create_particles(self, particle_factory, *args, **kw):
        """PySPH's own ``--restart-file`` loads only the dumped properties
        (and is marked untested there); here the particles are made by
        the example as usual and the dumped properties, time, dt and step
        count of the file are then copied in, so the run continues
        exactly where the file was written."""
        restart = self.options.restart_file
        if restart is None:
            return super()._create_particles(particle_factory, *args, **kw)
        self.options.restart_file = None
        try:
            super()._create_particles(particle_factory, *args, **kw)
        finally:
            self.options.restart_file = restart
        self.restore(restart)

    def restore(self, path):
        """Copy the state dumped in ``path`` into the particles and solver."""
        from pysph.solver.utils import load
        if not os.path.isfile(path):
            raise InputError('--restart-file %s: no such file' % path)
        try:
            data = load(path)
        except Exception as e:
            raise InputError('--restart-file %s is not a PySPH output file '
                             '(%s)' % (path, e))
        saved = data['arrays']
        for pa in self.particles:
            src = saved.get(pa.name)
            n = pa.get_number_of_particles()
            if src is None or len(src.x) != n:
                raise InputError(
                    '--restart-file %s does not match this run: array %r '
                    'has %s particles there and %d here (same example and '
                    'options needed)' % (path, pa.name, 'no' if src is None
                                         else len(src.x), n))
            # load() gives every property, zeros for those not dumped
            for prop in src.output_property_arrays or src.properties:
                if prop in pa.properties:
                    pa.get(prop)[:] = src.get(prop)
        sd = data['solver_data']
        self.solver.t, self.solver.dt = float(sd['t']), float(sd['dt'])
        self.solver.count = int(sd['count'])
        self.restarted_from = (path, self.solver.t, self.solver.count)

    def _configure_solver(self):
        opts = self.options
        # the example's dt (not the restored one, which a CFL may have cut)
        dt = opts.time_step if opts.time_step is not None else \
            self.solver_kwargs().get('dt', self.solver.dt)
        cfl = opts.cfl if opts.cfl is not None else self.solver.cfl
        if not (np.isfinite(cfl) and 0 < cfl <= 1):
            raise InputError('--cfl = %r is outside the allowed range (0, 1]'
                             % cfl)
        U = self.velocity_scale()
        if opts.time_step is None:
            # the example's default dt follows the limits of the chosen dx
            # and material; a --timestep the user gives is checked instead
            dt = min(dt, self.scheme.viscous_dt_limit(),
                     self.scheme.h / U if U else np.inf)
            self.solver.dt = dt
        self.scheme.check_time_step(dt, U, check=opts.dt_check)
        super()._configure_solver()
        # the neighbour lists are kept only where they stay valid
        why = [text for off, text in (
            (self.scheme.nnps_skin == 0, '--nnps-skin 0'),
            (not opts.cache_nnps, '--no-cache-nnps'),
            (self.periodic, 'periodic ghosts are made anew at every update'),
            (self.num_procs > 1, 'MPI'),
            (opts.with_opencl or opts.with_cuda, 'GPU backend'),
            (self.solver.reorder_freq, '--reorder-freq')) if off]
        self.skin_off = '; '.join(why)
        if not why:
            self.scheme.integrator.use_skin(self.nnps, self.scheme.nnps_skin)
        if opts.vtk and not opts.disable_output:
            self._hook_vtk()

    def _hook_vtk(self):
        """Write VTK right after every PySPH dump (same times, same count)."""
        from .output import VTKWriter
        solver = self.solver
        stem = os.path.basename(self.fname)
        restart = getattr(self, 'restarted_from', None)
        self.vtk_writer = VTKWriter(self.output_dir, stem,
                                    keep_until=restart[1] if restart else None)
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
        self.keep_good_state(solver)
        u2 = f.u[:n] ** 2 + f.v[:n] ** 2 + f.w[:n] ** 2
        mon = self.__dict__.setdefault('monitor', [])
        mon.append((solver.t + solver.dt, solver.dt,
                    float(np.sqrt(u2.max())) if n else 0.0,
                    volume_error(f, n)))
        self.observe(solver)

    def observe(self, solver):
        """Per-step hook for subclasses (called after every step)."""

    # Runs that end when a front stops ------------------------------------
    def add_front_options(self, group, end_wall=False):
        """``--speed-window`` and ``--until-stop`` of the scenes with a
        front (the collapse, the L-flow)."""
        from pysph.sph.scheme import add_bool_argument
        group.add_argument('--speed-window', type=float, default=0.2,
                           help='window for the front speed [s]')
        add_bool_argument(
            group, 'until-stop', dest='until_stop', default=True,
            help='end the run when the front has stopped (speed < 1 mm/s '
            'over --speed-window)%s, at the latest at --tf'
            % (' or has been at the end wall for that long' if end_wall
               else ''))

    def consume_front_options(self):
        self.window = self.options.speed_window
        require_min('--speed-window', self.window, 0, 's')
        self._front = getattr(self, '_front', [])

    def end_if_stopped(self, solver, end=None):
        """With ``--until-stop``, end the run after this step once the front
        (``self._front``: one (t, z, ...) per step) has moved slower than
        STOP_SPEED over the last window, or, with ``end`` (the position of
        an end wall), has been at that wall for a whole window. Called
        every step; the speed is fitted every 100 steps, on the last window
        only."""
        from .observables import STOP_SPEED, front_speed
        front = self._front
        t, z = front[-1][0], front[-1][1]
        if end is not None and z >= end and \
                self.__dict__.get('_t_at_end') is None:
            self._t_at_end = t
        if not self.options.until_stop or solver.count % 100 or \
                t - front[0][0] < self.window:
            return
        t_end = self.__dict__.get('_t_at_end')
        if t_end is not None and t - t_end >= self.window:
            # blocked by the end wall: its leading particle only jitters
            solver.tf = solver.t + solver.dt
            return
        k = len(front) - 1
        while k > 0 and front[k - 1][0] >= t - self.window:
            k -= 1
        tt = np.array([r[0] for r in front[k:]])
        zz = np.array([r[1] for r in front[k:]])
        if abs(front_speed(tt, zz, self.window)) < STOP_SPEED:
            solver.tf = solver.t + solver.dt

    # Last good state -------------------------------------------------------
    def keep_good_state(self, solver):
        """Copy of the dumped properties after a step that passed the
        checks (a few arrays of N numbers: small beside the step)."""
        state = {}
        for pa in self.particles:
            n = pa.get_number_of_particles(real=True)
            props = pa.output_property_arrays
            # one get() for all: half the time of one call per property
            vals = pa.get(*props) if len(props) > 1 else [pa.get(*props)]
            state[pa.name] = dict(zip(props, [v[:n].copy() for v in vals]))
        self._good = (solver.t + solver.dt, solver.dt, solver.count + 1,
                      state)

    def write_last_good(self):
        """After a fault: put the last state that passed the checks back
        into the particles and dump it like any output (npz and VTK), so a
        run can be inspected and restarted from it. Returns the file name,
        or None when no step passed (the initial dump is the last good)."""
        good = getattr(self, '_good', None)
        solver = self.solver
        if good is None or solver is None or solver.disable_output:
            return None
        t, dt, count, state = good
        for pa in self.particles:
            for k, v in state[pa.name].items():
                pa.get(k)[:len(v)] = v
        solver.t, solver.dt, solver.count = t, dt, count
        solver.dump_output()
        import glob
        found = glob.glob(os.path.join(solver.output_directory, '%s_%05d.*'
                                       % (solver.fname, count)))
        return found[0] if found else None

    def monitor_series(self, volume=False):
        """(t, dt, umax[, volume error]) arrays of this run's steps, t at
        the end of each step (empty if not run here)."""
        mon = self.__dict__.get('monitor', [])
        k = 4 if volume else 3
        if not mon:
            return tuple(np.zeros(0) for _ in range(k))
        return tuple(np.array(c) for c in list(zip(*mon))[:k])

    def monitor_summary(self):
        """Every step of this run in a few numbers (for results.json)."""
        t, dt, umax, vol = self.monitor_series(volume=True)
        if not len(t):
            return {}
        k = int(np.argmax(np.abs(vol)))
        run_time = None
        try:              # PySPH's info file: wall time of the time loop
            with open(self.info_filename) as f:
                run_time = json.load(f).get('cpu_time')
        except (OSError, ValueError, TypeError):
            pass
        # max-pooled over at most 200 blocks of steps, so no spike is lost
        blocks = np.array_split(np.arange(len(t)), min(200, len(t)))
        pooled = [(float(t[b[-1]]), float(umax[b].max()),
                   float(np.abs(vol[b]).max())) for b in blocks]
        j = int(np.argmax(umax))
        return dict(steps=len(t), t_end=float(t[-1]), run_time=run_time,
                    dt_min=float(dt.min()),
                    dt_max=float(dt.max()), u_max=float(umax.max()),
                    u_max_time=float(t[j]),
                    pooled_time=[p[0] for p in pooled],
                    pooled_u_max=[p[1] for p in pooled],
                    pooled_volume_error=[p[2] for p in pooled],
                    volume_error_max=float(abs(vol[k])),
                    volume_error_max_time=float(t[k]),
                    volume_error_final=float(vol[-1]))

    # Results -------------------------------------------------------------
    def results_path(self):
        return os.path.join(self.output_dir, 'results.json')

    def write_results(self, results):
        """Write named observables to results.json (atomic rename)."""
        path = self.results_path()
        results = dict(results)
        results.setdefault('monitor', self.monitor_summary())
        results.setdefault('neighbour_lists', self.neighbour_stats())
        tmp = path + '.tmp'
        with open(tmp, 'w') as f:
            json.dump(_jsonable(results), f, indent=2, sort_keys=True)
        os.replace(tmp, path)
        return path

    def neighbour_stats(self):
        """How often the neighbour lists were built and kept."""
        integ = getattr(self.solver, 'integrator', None)
        skin = getattr(integ, 'skin', None)
        if skin is None:
            return dict(skin=self.scheme.nnps_skin, kept=False,
                        why=getattr(self, 'skin_off', ''))
        return dict(skin=skin.skin, kept=True, builds=skin.builds,
                    reuses=skin.reuses, pair_lists_kept=skin.pairs_kept)

    def ppe_stats(self):
        """Summary of the PPE solves of this run (empty when not run here)."""
        integ = getattr(self.solver, 'integrator', None)
        if integ is None or not getattr(integ, 'ppe', None) or \
                not integ.ppe.history:
            return {}
        s = integ.ppe.stats()
        it = np.array(s['iterations'])
        used = getattr(integ.ppe.solver, 'chosen', integ.ppe.solver).name
        return dict(solver=integ.ppe.solver.name, solver_used_last=used,
                    solves=len(it),
                    iterations_mean=float(it.mean()),
                    iterations_max=int(it.max()),
                    residual_max=float(np.max(s['residual'])),
                    unknowns_mean=float(np.mean(s['unknowns'])),
                    dt_min=float(np.min(s['dt'])),
                    dt_max=float(np.max(s['dt'])),
                    free_pieces_pinned=int(integ.ppe.pinned))


def volume_error(f, n):
    """Volume error of the fluid array ``f`` (``n`` real particles):
    n0 / mean(n*) - 1 over the particles not at the free surface, where
    n* is the number density at the predicted positions (the quantity the
    PPE drives to n0) and n0 the reference of each particle. 0 when every
    particle is at the surface."""
    if not n or 'surf' not in f.properties:
        return 0.0
    inner = f.surf[:n] < 0.5
    if not inner.any():
        return 0.0
    return float(1.0 / np.mean(f.n[:n][inner] / f.n_ref[:n][inner]) - 1.0)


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
    app = None
    try:
        app = app_cls(fname=fname)
        app.run(argv)
        app.post_process(app.info_filename)
    except ISPHError as e:
        msg = str(e)
        solver = getattr(app, 'solver', None)
        running = isinstance(e, (SimulationFault, PPESolverError,
                                 StrideOverflowError)) and solver is not None
        if running and not isinstance(e, SimulationFault):
            msg = 'step %d (t = %.6g s): %s' % (solver.count + 1, solver.t,
                                                msg)
        if running:
            try:
                good = app.write_last_good()
            except Exception as e2:      # never hide the first error
                good, msg = None, msg + ' (last good state not written: %s)' % e2
            if good:
                msg += '; last good state (step %d) written to %s' % (
                    app._good[2], good)
        print('error: %s' % msg, file=sys.stderr)
        sys.exit(2)
    return app
