"""Shared base of the examples: a PySPH Application around our scheme.

Every example is an :class:`ISPHApp`; all of PySPH's command-line options
work. The application composes small parts, each owning its state and
handed what it needs:

- the scheme (:mod:`scheme`): physics and numerics, its own options;
- a :class:`guard.RunGuard`: NaN and escape checks after every step, the
  last good state, written after a fault;
- a :class:`record.RunRecord`: the per-step monitor, the histories that
  survive a restart, results.json with the resolved scheme parameters;
- a :class:`front.FrontTracker` for scenes whose front stops
  (``tracks_front``): the front history and the stop rule;
- an :class:`output.VTKWriter`: a .vtp per dump and array, one .pvd.

A scene subclasses ISPHApp, sets ``dim``, ``gravity``,
``scheme_defaults`` and ``solver_defaults`` and implements
``add_scene_options``, ``consume_scene_options``, ``create_particles``,
``observe`` (per step) and ``post_process``. Bad input raises
:class:`errors.InputError`; :func:`main` turns it into one line on stderr
and exit status 2.
"""
import json
import os
import sys

import numpy as np
from pysph.solver.application import Application
from pysph.sph.scheme import add_bool_argument

from .errors import (InputError, ISPHError, PPESolverError, SimulationFault,
                     StrideOverflowError)
from .front import FrontTracker
from .guard import RunGuard
from .parallel import mpi_rank, wait_for_all
from .ppe import whole
from .record import RunRecord
from .scheme import ISPHBinghamScheme


def require_min(flag, value, lo, unit='', strict=True):
    """InputError unless ``value`` > lo (``strict``) or >= lo, and finite."""
    ok = np.isfinite(value) and (value > lo if strict else value >= lo)
    if not ok:
        raise InputError('%s = %r%s is outside the allowed range %s%s, inf)'
                         % (flag, value, ' ' + unit if unit else '',
                            '(' if strict else '[', lo))


def matching(path, saved, name, n):
    """The dumped array ``name`` of ``saved`` (a restart file's arrays),
    InputError unless it holds ``n`` particles."""
    src = saved.get(name)
    if src is None or len(src.x) != n:
        raise InputError(
            '--restart-file %s does not match this run: array %r has %s '
            'particles there and %d here (same example and options needed)'
            % (path, name, 'no' if src is None else len(src.x), n))
    return src


class ISPHApp(Application):
    """Base Application of the scenes (see the module docstring)."""

    dim = 2
    #: default gravity vector [m/s^2] (--gravity); None: the scene has none
    gravity = (0.0, -9.81, 0.0)
    #: array names: moving, in the PPE as walls, dummy walls
    fluids, boundaries, walls = ('fluid',), ('boundary',), ('wall',)
    scheme_defaults = {}
    solver_defaults = dict(dt=1e-3, tf=1.0)
    periodic = False
    #: scenes whose front arrests get --speed-window and --until-stop
    tracks_front = False
    front_end_wall = False

    def __init__(self, fname=None, **kw):
        self.guard = None
        self.record = None
        self.front = None
        self.vtk = None
        self.restart_file = None
        self.ranks = None         # parallel.Ranks on several MPI ranks
        self.totals = None        # there: {array: particles on all ranks}
        self.g_vector = np.zeros(3)
        self.skin_off = ''
        super().__init__(fname=fname, **kw)

    # Options ---------------------------------------------------------------
    def create_scheme(self):
        return ISPHBinghamScheme(
            fluids=list(self.fluids), boundaries=list(self.boundaries),
            walls=list(self.walls), dim=self.dim, periodic=self.periodic,
            parallel=self.num_procs > 1, **self.scheme_defaults)

    def add_user_options(self, group):
        if self.gravity is not None:
            group.add_argument(
                '--gravity', type=float, nargs=self.dim,
                default=list(self.gravity[:self.dim]),
                metavar='G', help='gravity vector, %d components [m/s^2] '
                '(default: %s)' % (self.dim, ' '.join(
                    '%g' % c for c in self.gravity[:self.dim])))
        group.add_argument(
            '--no-vtk', action='store_false', dest='vtk', default=True,
            help='do not write VTK (.vtp per dump and a .pvd series) into '
            'OUTPUT_DIR/vtk during the run')
        group.add_argument(
            '--no-dt-check', action='store_false', dest='dt_check',
            default=True, help='run a --timestep above the explicit viscous '
            'or CFL limit instead of refusing it (stability studies)')
        # A step runs 6 neighbour loops at 2 sets of positions: PySPH's
        # neighbour cache finds each pair's neighbours once per set
        # (benchmarks/profile_step.py: 1.3x faster, bit-identical output).
        self.arg_parse.set_defaults(cache_nnps=True)
        group.add_argument(
            '--no-cache-nnps', action='store_false', dest='cache_nnps',
            help='do not cache the neighbours (PySPH\'s own default): '
            'search them again in every equation group; less memory')
        if self.tracks_front:
            group.add_argument('--speed-window', type=float, default=0.2,
                               help='window for the front speed [s]')
            add_bool_argument(
                group, 'until-stop', dest='until_stop', default=True,
                help='end the run when the front has stopped (speed < 1 '
                'mm/s over --speed-window)%s, at the latest at --tf'
                % (' or has been at the end wall for that long'
                   if self.front_end_wall else ''))
        self.add_scene_options(group)

    def add_scene_options(self, group):
        """The scene's own options (geometry, ...)."""

    def consume_user_options(self):
        o = self.options
        if o.final_time is not None:
            require_min('--tf', o.final_time, 0, 's')
        if o.cfl is not None and not (np.isfinite(o.cfl) and 0 < o.cfl <= 1):
            raise InputError('--cfl = %r is outside the allowed range (0, 1]'
                             % o.cfl)
        if o.max_steps is not None and o.max_steps < 0:
            raise InputError('--max-steps = %r is outside the allowed range '
                             '[0, inf)' % o.max_steps)
        if self.gravity is not None:
            g = np.zeros(3)
            g[:self.dim] = o.gravity
            if not np.isfinite(g).all():
                raise InputError('--gravity %s: every component must be '
                                 'finite' % ' '.join(map(str, o.gravity)))
            self.g_vector = g
        # the restart is ours: PySPH's own loads the dumped arrays only
        self.restart_file = o.restart_file
        o.restart_file = None
        if self.tracks_front:
            self.front = FrontTracker(o.speed_window, o.until_stop)
        self.consume_scene_options()

    def consume_scene_options(self):
        """Read the scene's options into attributes; check them."""

    @property
    def g(self):
        """|gravity| [m/s^2]."""
        return float(np.linalg.norm(self.g_vector))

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
        dt > h / U (None: no such check), from its options."""
        return None

    def scheme_overrides(self):
        """Values the example derives from its own options."""
        return {}

    def height_scale(self):
        """The depth [m] of the material at rest, for the default
        regularisation (None: the scene keeps its given beta or m)."""
        return None

    def default_regularisation(self):
        """Set the law's regularising parameter from the scene's scales
        (rheology.scale_rate) unless the command line gives it: a plug of
        the scene's depth creeps at most at CREEP_FRACTION x the stop
        speed. Recorded in results.json as parameters.regularisation."""
        from .observables import STOP_SPEED
        from .rheology import CREEP_FRACTION, get_law, regularise, scale_rate
        s, H = self.scheme, self.height_scale()
        law = get_law(s.rheology)
        given = [p for p in law.parameters
                 if getattr(self.options, p, None) is not None]
        if H is None or s.tau_y <= 0 or given:
            return
        rate = scale_rate(STOP_SPEED, H)
        s.configure(**regularise(law, s.tau_y, s.eta_p, rate))
        s.regularisation_rule = (
            'scene scales: gamma_c = %g x %g m/s / H, H = %g m'
            % (CREEP_FRACTION, STOP_SPEED, H))

    def configure_scheme(self):
        body = dict(zip(('gx', 'gy', 'gz'), map(float, self.g_vector)))
        body.update(self.scheme_overrides())
        self.scheme.configure(**body)
        self.default_regularisation()
        o = self.options
        kw = dict(self.solver_defaults)
        # with the adaptive step (the default) dt is the ceiling and the
        # step keeps below the CFL limit on the actual speeds; a fixed dt
        # is checked against the CFL limit on the scene's velocity scale
        adaptive = kw.get('adaptive_timestep', True) \
            if o.adaptive_timestep is None else o.adaptive_timestep
        scale = self.velocity_scale()
        U = None if adaptive else scale
        if o.time_step is None:
            # the example's default dt follows the limits of the chosen dx
            # and material; a --timestep the user gives is checked instead.
            # The adaptive ceiling keeps below h / U too: the CFL limit on
            # the actual speeds acts only once a speed exists, and a flow
            # released from rest at a step above h / U makes spurious
            # speeds at the walls first (docs/theory.md, the time step of
            # "Discretisation"; tests/test_scenes.py checks it)
            kw['dt'] = min(kw.get('dt', np.inf),
                           self.scheme.viscous_dt_limit(),
                           self.scheme.h / scale if scale else np.inf)
        dt = o.time_step if o.time_step is not None else kw['dt']
        self.scheme.check_time_step(dt, U, check=o.dt_check)
        # the neighbour lists are kept only where they stay valid
        why = [text for off, text in (
            (self.scheme.nnps_skin == 0, '--nnps-skin 0'),
            (not o.cache_nnps, '--no-cache-nnps'),
            (self.periodic, 'periodic ghosts are made anew at every update'),
            (self.num_procs > 1, 'MPI'),
            (o.with_opencl or o.with_cuda, 'GPU backend'),
            (o.reorder_freq, '--reorder-freq')) if off]
        self.skin_off = '; '.join(why)
        self.scheme.configure_solver(dt_max=dt, keep_neighbours=not why, **kw)

    # Set-up of the parts -----------------------------------------------
    def setup(self, argv=None):
        first = self.solver is None
        super().setup(argv)
        if first:
            self._start_parts()

    def _start_parts(self):
        s, solver = self.scheme, self.solver
        self.ranks = solver.integrator.ranks
        if self.ranks is not None:
            self._check_ranks()
            self.totals = {pa.name: int(self.ranks.sum(
                pa.get_number_of_particles(real=True)))
                for pa in self.particles}
        self.guard = RunGuard(s.fluids, s.solids, self.dim, 2 * s.h,
                              self.g_vector)
        self.guard.bind(self.particles, self.ranks)
        self.record = self._new_record()
        self.record.parameters = s.resolved_parameters()
        t0, count0 = 0.0, 0
        if self.restart_file is not None:
            self.restore(self.restart_file)
            t0, count0 = solver.t, solver.count
        if not self.options.disable_output:
            self.record.start(self.restart_file, count0, t0)
            if self.front is not None:
                self.front.restored()
            listeners = [lambda sv: self.record.flush(sv.count)]
            if self.options.vtk:
                from .output import VTKWriter
                self.vtk = VTKWriter(self.output_dir,
                                     os.path.basename(self.fname),
                                     keep_until=t0 if self.restart_file
                                     else None)
                listeners.insert(0, lambda sv: self.vtk.write(
                    self.output_arrays(sv.particles), sv.t, sv.count))
            solver.dump_listeners.extend(listeners)

    def output_arrays(self, particles):
        """The arrays to write: ``particles``; on several ranks every
        rank's particles gathered on rank 0 (None on the others, which
        write nothing), as PySPH's own collected output does."""
        return particles if self.ranks is None else \
            self.ranks.gather(particles)

    def _parse_command_line(self, force=False):
        """PySPH's parse; under mpirun every rank parses the same command
        line, so only rank 0 prints its usage and errors."""
        import contextlib
        try:
            if mpi_rank() == 0:
                return super()._parse_command_line(force)
            with open(os.devnull, 'w') as quiet, \
                    contextlib.redirect_stderr(quiet), \
                    contextlib.redirect_stdout(quiet):
                return super()._parse_command_line(force)
        except SystemExit:
            # a bad option or --help, on every rank alike
            wait_for_all()
            raise

    def _check_ranks(self):
        """What a run on several ranks cannot do yet, refused in one line
        (every rank raises the same error)."""
        from .petsc_system import petsc
        try:
            petsc()
        except ImportError as e:
            raise InputError(str(e))
        why = [text for off, text in (
            (self.scheme.coupled,
             'the coupled viscous step (--viscous-operator stress)'),
            (self.scheme.outer_correctors > 1,
             'outer correctors (--outer-correctors), whose passes would '
             'start from particles the manager has moved between ranks'),
            (self.scheme.viscosity_anderson > 0,
             'Anderson mixing of the viscosity passes '
             '(--viscosity-anderson), whose least squares would be each '
             'rank\'s own'),
            (self.periodic, 'periodic scenes')) if off]
        if why:
            raise InputError('a run on several MPI ranks does not do %s '
                             'yet: run it serially' % ' or '.join(why))

    def _new_record(self):
        """A run record holding every history of this run: the front's
        and the scene's own (:meth:`keep_histories`)."""
        record = RunRecord(self.output_dir, self.fname, self.scheme.fluids,
                           self.ranks)
        if self.front is not None:
            record.keep_history('front', self.front.history)
        self.keep_histories(record)
        return record

    def keep_histories(self, record):
        """Hand the record the scene's own per-step histories (lists of
        rows) that must survive a restart: ``record.keep_history(name,
        rows)``."""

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
        if self.ranks is not None:
            self._restore_on_ranks(path, saved)
            return self._restore_solver(data)
        for pa in self.particles:
            # the dump holds the real particles; a periodic scene's copies
            # beyond them are made again from these at the first step
            src = matching(path, saved, pa.name,
                           pa.get_number_of_particles(real=True))
            # load() gives every property, zeros for those not dumped
            for prop in src.output_property_arrays or src.properties:
                if prop in pa.properties:
                    v = src.get(prop)
                    pa.get(prop)[:len(v)] = v
        if self.periodic:
            # the copies made at the start are of the initial state; a
            # step updates them only at its end
            self.solver.integrator.nnps.update_domain()
        self._restore_solver(data)

    def _restore_solver(self, data):
        sd = data['solver_data']
        self.solver.t, self.solver.dt = float(sd['t']), float(sd['dt'])
        self.solver.count = int(sd['count'])

    def _restore_on_ranks(self, path, saved):
        """Each rank takes its own particles' state from the dump, matched
        by ``uid`` (the dump may come from any number of ranks); the
        rank's id, PySPH's global ids and the tags stay this run's."""
        for pa in self.particles:
            total = self.totals[pa.name]
            src = matching(path, saved, pa.name, total)
            if 'uid' not in (src.output_property_arrays or []):
                raise InputError('--restart-file %s has no particle ids '
                                 '(uid): a run on several ranks restarts '
                                 'from dumps that have them' % path)
            n = pa.get_number_of_particles(real=True)
            order = np.argsort(src.uid, kind='stable')
            idx = order[np.searchsorted(src.uid[order], pa.uid[:n])]
            for prop in src.output_property_arrays:
                if prop in pa.properties and prop not in (
                        'pid', 'gid', 'tag', 'uid'):
                    values = np.asarray(src.get(prop))
                    st = len(values) // total
                    whole(pa, prop)[:n * st] = \
                        values.reshape(total, st)[idx].ravel()

    # Every step ------------------------------------------------------------
    def post_step(self, solver):
        """Check the step, keep it as the last good state, record the
        monitor row, then the scene's :meth:`observe` and the stop rule."""
        t = solver.t + solver.dt          # the end of the step just done
        self.check_step(t, solver.count + 1)
        self.guard.keep(self.particles, t, solver.dt, solver.count + 1)
        self.record.step(self.particles, t, solver.dt)
        self.observe(solver, t)
        if self.front is not None and self.front.should_stop(solver.count):
            solver.tf = solver.t + solver.dt

    def check_step(self, t, step):
        """The guard's checks; on several ranks every rank learns of a
        fault on any of them and stops with the same error, naming the
        first rank that found one."""
        if self.ranks is None:
            self.guard.check(self.particles, t, step)
            return
        fault = None
        try:
            self.guard.check(self.particles, t, step)
        except SimulationFault as e:
            fault = e
        self.ranks.agree(fault)

    def global_max(self, values):
        """max of ``values`` over every rank (-inf where there are none)."""
        local = float(np.max(values)) if len(values) else -np.inf
        return local if self.ranks is None else self.ranks.max(local)

    def join(self, *columns):
        """The ``columns`` (1D arrays of one row per local particle) of
        every rank's particles, joined in rank order (serial: as given),
        for an observable that needs all particles at once."""
        if self.ranks is None:
            return columns
        return tuple(self.ranks.join(c) for c in columns)

    def observe(self, solver, t):
        """Per-step hook of the scene, after the checks: the particles are
        those at the end of the step, time ``t`` (PySPH advances
        ``solver.t`` after the post-step callbacks)."""

    # After a fault -----------------------------------------------------
    def write_last_good(self):
        """Put the last state that passed the checks back and dump it like
        any output (npz and VTK); return ``(step, file)``, or None when no
        step passed (the initial dump is then the last good state)."""
        solver = self.solver
        if self.guard is None or solver is None or solver.disable_output:
            return None
        if self.ranks is None:
            count = self.guard.restore(self.particles, solver)
        else:
            # the dump is collective: every rank restores, or none dumps
            count, error = None, None
            try:
                count = self.guard.restore(self.particles, solver)
            except Exception as e:
                error = e
            self.ranks.agree(error)
        if count is None:
            return None
        solver.dump_output()
        import glob
        found = glob.glob(os.path.join(solver.output_directory, '%s_%05d.*'
                                       % (solver.fname, count)))
        return (count, found[0]) if found else None

    # After the run -------------------------------------------------------
    def load_run(self, info_fname):
        """For ``post_process``: when this process did not run the case
        (PySPH's --post-process), read its options from the info file and
        its histories from the history file; a run made here is already
        in memory, its options consumed once."""
        if self.solver is not None:
            return
        self.read_info(info_fname)
        from .record import read_history
        self.record = self._new_record()
        old = read_history(self.record.history_path, np.inf) or {}
        for name, rows in self.record.histories.items():
            rows[:] = old.get(name, [])
        if self.front is not None:
            self.front.restored()

    def run_time(self):
        """Wall time of the time loop from PySPH's info file [s]."""
        try:
            with open(self.info_filename) as f:
                return json.load(f).get('cpu_time')
        except (OSError, ValueError, TypeError):
            return None

    def parts_summary(self):
        """Each part's own summary, keyed as in results.json."""
        parts = dict(monitor=self.record.summary(self.run_time()))
        parts['particles'] = {pa.name: self.real_count(pa.name)
                              for pa in self.particles or []}
        integ = getattr(self.solver, 'integrator', None)
        if integ is not None:
            parts.update(integ.summary())
        # the integrator reports kept lists; why they were not is ours
        parts.setdefault('neighbour_lists', dict(
            skin=self.scheme.nnps_skin, kept=False, why=self.skin_off))
        if self.guard is not None:
            parts['guard'] = self.guard.summary()
        if self.front is not None:
            parts['front_tracker'] = self.front.summary()
        return parts

    def real_count(self, name):
        """Particles of array ``name`` (on several ranks: of all ranks, at
        the start of the run)."""
        if self.totals is not None:
            return self.totals[name]
        pa = {p.name: p for p in self.particles}[name]
        return int(pa.get_number_of_particles(real=True))

    def write_results(self, results):
        """results.json: the scene's observables and every part's summary."""
        return self.record.write_results(results, self.parts_summary())

    def render_last(self, png, **view):
        """OUTPUT_DIR/``png``: the viewer's picture of the last dump (keyword
        arguments of :func:`viewer.snapshot`), where VTK was written."""
        import glob
        pvd = sorted(glob.glob(os.path.join(self.output_dir, 'vtk', '*.pvd')))
        if pvd:
            from .viewer import snapshot
            snapshot(pvd[0], os.path.join(self.output_dir, png), **view)

    def monitor_series(self, volume=False):
        return self.record.monitor_series(volume)


class PeriodicAlongX(ISPHApp):
    """A scene periodic along x over ``--length-cells`` particle spacings
    (the channel and the incline): the option, its check and the domain.
    A subclass adds its own options and checks after these (``super()``)."""
    periodic = True

    def add_scene_options(self, group):
        group.add_argument('--length-cells', type=int, default=12,
                           help='periodic length in particle spacings')

    def consume_scene_options(self):
        from .geometry import wall_layers
        self.ncell = self.options.length_cells
        # the periodic length must hold two kernel supports
        require_min('--length-cells', self.ncell, 2 * wall_layers(self.hdx),
                    strict=False)

    @property
    def length(self):
        """The periodic length [m]."""
        return self.ncell * self.dx

    def create_domain(self):
        from pysph.base.nnps import DomainManager
        return DomainManager(xmin=0.0, xmax=self.length, periodic_in_x=True)


def main(app_cls, argv=None, fname=None):
    """Run an example and its post_process; bad input -> one line, exit 2."""
    app = None
    try:
        app = app_cls(fname=fname)
        app.run(argv)
        if app.ranks is not None and app.ranks.rank > 0:
            return app       # rank 0 reads the collected dumps
        app.post_process(app.info_filename)
        if not os.path.exists(os.path.join(app.output_dir, 'results.json')):
            # the scenes that read their answer from the last dump
            print('note: no results.json: this scene reads its results '
                  'from the dumps%s' % (', which --disable-output turns off'
                                         if app.options.disable_output
                                         else ''), file=sys.stderr)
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
                msg += '; last good state (step %d) written to %s' % good
        # every rank stops with the same error (app.check_step, or bad
        # input, which every rank reads alike): one line, from rank 0
        if mpi_rank() == 0:
            print('error: %s' % msg, file=sys.stderr, flush=True)
        wait_for_all()
        sys.exit(2)
    except Exception as e:
        ranks = getattr(app, 'ranks', None)
        if ranks is None:
            raise
        # a failure of this rank alone: the others wait for it in a
        # collective, so it names itself and stops them all; the dumps
        # written so far stay
        print('error: rank %d: %s: %s' % (ranks.rank, type(e).__name__, e),
              file=sys.stderr, flush=True)
        ranks.comm.Abort(3)
    return app
