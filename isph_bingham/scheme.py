"""ISPHBinghamScheme: the only place equations are wired into named Groups.

Each parameter is declared once, in :data:`PARAMETERS`; that one table
drives ``__init__`` defaults, the command-line options (same names with
dashes) and ``consume_user_options``, and the validation of values.
"""
import numpy as np
from pysph.sph.equation import Group, MultiStageEquations
from pysph.sph.scheme import Scheme

from . import equations as eq
from .errors import InputError
from .integrator import (ProjectionIntegrator, ProjectionSolver,
                         ProjectionStep, StepSettings)
from .ppe import PPESystem, ppe_stride
from .viscous import ViscousSystem
from .rheology import LAWS, max_viscosity

# name: (type, default, unit, help, check) -- check is (lo, hi, lo_open) or
# a tuple of choices; None means any value of that type.
PARAMETERS = {
    'rho0': (float, 1000.0, 'kg/m^3', 'reference density', (0, None, True)),
    'dx': (float, 0.0, 'm', 'particle spacing', (0, None, True)),
    'hdx': (float, 1.2, '-', 'smoothing length over dx (cubic spline)',
            (1.0, 2.0, False)),
    'gx': (float, 0.0, 'm/s^2', 'body force per unit mass, x', None),
    'gy': (float, 0.0, 'm/s^2', 'body force per unit mass, y', None),
    'gz': (float, 0.0, 'm/s^2', 'body force per unit mass, z', None),
    'tau_y': (float, 0.0, 'Pa', 'yield stress (0: Newtonian)',
              (0, None, False)),
    'eta_p': (float, 1e-3, 'Pa s', 'plastic (Newtonian) viscosity',
              (0, None, True)),
    'beta': (float, 0.5, '-', 'bi-viscosity parameter, eq. (16)',
             (0, None, True)),
    'rheology': (str, 'biviscosity', '-', 'viscosity law', tuple(LAWS)),
    'm_reg': (float, 1000.0, 's', 'Papanastasiou regularisation m',
              (0, None, True)),
    'viscous_step': (str, 'explicit', '-',
                     'viscous operator: explicit (paper), implicit '
                     '(semi-implicit, no viscous dt limit), none (inviscid)',
                     ('explicit', 'implicit', 'none')),
    'viscous_operator': (str, 'auto', '-',
                         'form of the viscous term. Explicit step: stress '
                         '(the paper: strain rate, eta_eff, divergence of '
                         'the stress, two passes), laplacian (Morris et al., '
                         'one pass, constant viscosity only), auto (laplacian '
                         'when tau_y = 0). Implicit step: laplacian '
                         '(div(eta grad u), each component alone), stress '
                         '(div(2 eta D), the components coupled in one '
                         'solve), auto (laplacian)',
                         ('auto', 'stress', 'laplacian')),
    'viscous_transpose': (bool, False, '-',
                          'with --viscous-step implicit, add the transpose '
                          'part of div(2 eta D), (grad u)^T grad eta, from '
                          'the current velocities (without it the step is '
                          'div(eta grad u) only)', None),
    'viscous_pressure': (bool, True, '-',
                         'with --viscous-step implicit, load the viscous '
                         'solve with the last step\'s pressure acceleration '
                         'as well as the body force (incremental projection: '
                         'at rest under gravity the load is zero; without it '
                         'the no-slip walls hold back the weight near them '
                         'and the projection leaves a circulation)', None),
    'outer_correctors': (int, 1, '-',
                         'with --viscous-step implicit, repeat the viscous '
                         'solve, the predictor, the PPE and the pressure '
                         'gradient this many times per step from the same '
                         'state, each viscous solve loaded with the latest '
                         'pressure acceleration (a Picard iteration of the '
                         'coupled step; experimental, its effect is in '
                         'docs/validation.md)', (1, None, False)),
    'outer_tol': (float, 0.0, '-',
                  'with --outer-correctors, stop the passes once one finds '
                  'the pressure acceleration it was loaded with, to this '
                  'fraction of the largest (0: always all the passes)',
                  (0, None, False)),
    'outer_anderson': (int, 0, '-',
                       'with --outer-correctors, Anderson mixing of this '
                       'depth for what each pass starts from (the pressure '
                       'load, and with --outer-viscosity the velocities '
                       'eta_eff is taken from; 0: the last pass\'s as they '
                       'are)',
                       (0, None, False)),
    'outer_viscosity': (bool, False, '-',
                        'with --outer-correctors, each pass after the '
                        'first takes eta_eff (and the walls\' ghost '
                        'velocities) from the last pass\'s end of step, '
                        'not from the step\'s start (the step then solved '
                        'implicitly in the viscosity too)', None),
    'viscosity_iterations': (int, 1, '-',
                             'with --viscous-step implicit, at most this many '
                             'viscous solves per step, eta_eff taken again '
                             'each time from the velocities of the solve '
                             'before (a Picard iteration of the viscosity; '
                             '1: eta_eff lagged from the step\'s start)',
                             (1, None, False)),
    'viscosity_tol': (float, 1e-3, '-',
                      'the Picard iteration of the viscosity stops once a '
                      'solve changes the velocities by less than this '
                      'fraction of the largest speed', (0, None, False)),
    'viscosity_anderson': (int, 0, '-',
                           'with --viscosity-iterations, Anderson mixing of '
                           'this depth for the Picard iteration of eta_eff '
                           '(0: plain Picard, each solve taken as it is)',
                           (0, None, False)),
    'wall_velocity': (str, 'mirror', '-',
                      'no-slip ghost velocity of the solid particles: mirror '
                      '(Adami et al. 2012, the Shepard-averaged fluid '
                      'velocity, negated) or extrapolate (linear through the '
                      'wall surface, Morris et al. 1997)',
                      ('mirror', 'extrapolate')),
    'wall_viscosity': (str, 'ghost', '-',
                       'viscosity of a fluid particle\'s pair with a solid '
                       'one in its viscous terms: ghost (the harmonic mean '
                       'with the law at the strain rate of the ghost '
                       'velocities, which near yield is the plug\'s) or '
                       'fluid (the fluid particle\'s own, so that the wall '
                       'passes on the stress the fluid\'s law gives the '
                       'shear; docs/theory.md, "Wall viscosity")',
                       ('ghost', 'fluid')),
    'wall_reference': (str, 'initial', '-',
                       'reference number density of a boundary particle in '
                       'the PPE source: initial (its own at the start if '
                       'the fluid touches it then, else n0; fixed) or '
                       'covered (that, raised to min(n*, n0) whenever the '
                       'fluid covers it more, so that a wall the flow covers '
                       'later does not read its cover as a compression; '
                       'docs/theory.md, "Boundary rows")',
                       ('initial', 'covered')),
    'beta_s': (float, 0.97, '-', 'free surface if n* < beta_s n0',
               (0, 1, True)),
    'surface_ramp': (float, 0.0, '-',
                     'width in n*/n0 of a blended free surface below '
                     'beta_s: a fluid particle with beta_s - width <= '
                     'n*/n0 < beta_s keeps its PPE row, with a penalty on p '
                     'that grows from none at beta_s to Dirichlet (p = 0) '
                     'at beta_s - width, so that the PPE changes '
                     'continuously with the positions (0: the sharp flag; '
                     'docs/theory.md, "Free-surface test")', (0, 1, False)),
    'surface_test': (str, 'density', '-',
                     'free-surface test: density (n* < beta_s n0, the '
                     "paper's) or cut (that, and a kernel support cut at "
                     'least as much as that of a particle at the depth '
                     'where a flat free surface gives n* = beta_s n0, so '
                     'that a dilated interior particle stays interior; '
                     'docs/theory.md)', ('density', 'cut')),
    'ppe_solver': (str, 'auto', '-', 'PPE solver (auto: mdiccg below 5e4 '
                   'unknowns in 2D and 1e6 in 3D, amg above)', None),
    'ppe_order': (str, 'rcm', '-',
                  'numbering of the PPE unknowns: rcm (reverse Cuthill-'
                  'McKee, SciPy) or particles (particle-array order)',
                  ('rcm', 'particles')),
    'ppe_tol': (float, 1e-6, '-', 'PPE relative residual tolerance',
                (0, 1, True)),
    'ppe_maxiter': (int, 2000, '-', 'PPE iteration limit', (0, None, True)),
    'ppe_source': (str, 'mixed', '-',
                   'PPE source: density (paper, eq. 12) or mixed '
                   '(divergence + relaxed density)', ('density', 'mixed')),
    'ppe_relax': (float, 0.3, '-', 'weight gamma of the density source',
                  (0, 1, True)),
    'ppe_relax_time': (float, 6.6e-3, 's',
                       'density-error relaxation time t_c: the density source '
                       'weight is min(ppe_relax, dt / t_c) (0: ppe_relax at '
                       'any dt)', (0, None, False)),
    'ppe_stride': (int, 0, '-', 'PPE row storage per particle (0: auto)',
                   (0, None, False)),
    'amg_reuse': (int, 10, '-',
                  'PPE and implicit viscous matrices an AMG hierarchy '
                  'serves after its full '
                  'set-up, with only its Galerkin products made anew (0: a '
                  'full set-up for every matrix; docs/performance.md)',
                  (0, None, False)),
    'surface_correction': (bool, True, '-',
                           'kernel-corrected pressure gradient on free-'
                           'surface particles (symmetric elsewhere)', None),
    'correction_floor': (float, -1.0, '-',
                         'smallest eigenvalue of the corrected gradient\'s '
                         'matrix L = sum_j V_j x_ji (x) grad W_ij used in its '
                         'inverse, smaller ones raised to it (negative: that '
                         'of a right-angle corner of the initial lattice, '
                         'docs/theory.md S6b; 0: none, L inverted as it is)',
                         (-1, 1, False)),
    'shift': (float, 0.0, '-',
              'particle shifting coefficient A (0: off), dr = -A h |u| dt '
              'grad C', (0, None, False)),
    'nnps_skin': (float, 0.05, '-',
                  'neighbour lists are searched to (1 + skin) times the '
                  'kernel radius and kept until a particle has moved half '
                  'the extra radius (0: search again at every set of '
                  'positions)', (0, 1, False)),
    'clamp_negative': (bool, False, '-', 'clamp negative pressure to 0',
                       None),
    'pressure_cfl': (float, 0.4, '-',
                     'the adaptive step keeps dt <= C h / sqrt(p_max / '
                     'rho0), p_max the largest fluid pressure: the '
                     'symmetric pressure gradient holds the particles in '
                     'place with a stiffness p / (rho0 dx^2), which the '
                     'step integrates explicitly (docs/theory.md, "The '
                     'pressure limit of the step"; 0: off)',
                     (0, None, False)),
}


def _check(name, value):
    typ, _, unit, _, check = PARAMETERS[name]
    if check is None:
        return
    if isinstance(check, tuple) and check and isinstance(check[0], str):
        if value not in check:
            raise InputError('--%s %r is not one of %s' % (
                name.replace('_', '-'), value, ', '.join(check)))
        return
    lo, hi, lo_open = check
    bad = (lo is not None and (value <= lo if lo_open else value < lo)) or \
        (hi is not None and value > hi)
    if bad or not np.isfinite(value):
        rng = '%s%s, %s]' % ('(' if lo_open else '[', lo,
                             'inf)' if hi is None else hi)
        unit = '' if unit == '-' else ' ' + unit
        raise InputError('--%s = %r%s is outside the allowed range %s' % (
            name.replace('_', '-'), value, unit, rng.replace('inf)]', 'inf)')))


class ISPHBinghamScheme(Scheme):
    """Incompressible SPH projection with a bi-viscosity Bingham fluid.

    Particle arrays: ``fluids`` move; ``boundaries`` (inner wall layer) take
    part in the PPE; ``walls`` (outer dummy layers) only fill the kernel
    support. ``periodic`` must be True when a DomainManager makes periodic
    ghosts (the stress is then refreshed on the ghosts). ``parallel``: a
    run on several MPI ranks (:mod:`parallel`), whose remote copies of the
    other ranks' particles then compute for themselves what they lend to
    the local particles (the walls' ghost velocity and pressure, the
    stress), as periodic ghosts do.
    """

    def __init__(self, fluids, boundaries, walls, dim, periodic=False,
                 parallel=False, **kw):
        self.fluids = list(fluids)
        self.boundaries = list(boundaries)
        self.walls = list(walls)
        self.solids = self.boundaries + self.walls
        self.dim = dim
        self.periodic = periodic
        self.parallel = parallel
        self.solver = None
        #: how the regularising parameter was chosen (the app may set it
        #: from the scene's scales, rheology.scale_rate)
        self.regularisation_rule = 'given'
        for name, spec in PARAMETERS.items():
            setattr(self, name, spec[1])
        self.configure(**kw)

    # Options -------------------------------------------------------------
    def add_user_options(self, group):
        for name, (typ, default, unit, hlp, check) in PARAMETERS.items():
            flag = '--' + name.replace('_', '-')
            # argparse's default is None (an option not given leaves the
            # scheme's value); PySPH's ArgumentDefaultsHelpFormatter would
            # print that None after the scheme's own default unless the
            # text names '%(default)', here formatted to nothing
            text = '%s [%s] (default: %s)%%(default).0s' % (
                hlp.replace('%', '%%'), unit, getattr(self, name))
            if typ is bool:
                group.add_argument(flag, action='store_true', dest=name,
                                   default=None, help=text)
                group.add_argument('--no-' + name.replace('_', '-'),
                                   action='store_false', dest=name,
                                   default=None,
                                   help='off: %s%%(default).0s'
                                   % hlp.replace('%', '%%'))
                continue
            kw = {}
            if isinstance(check, tuple) and check and isinstance(check[0], str):
                kw['choices'] = check
            group.add_argument(flag, type=typ, dest=name, default=None,
                               help=text, **kw)

    def consume_user_options(self, options):
        data = {k: getattr(options, k) for k in PARAMETERS
                if getattr(options, k, None) is not None}
        self.configure(**data)

    def attributes_changed(self):
        self.validate()

    def validate(self):
        """Raise InputError naming the first non-physical parameter."""
        for name in PARAMETERS:
            if name == 'dx' and self.dx == 0.0:
                continue   # set by the example before particles are made
            _check(name, getattr(self, name))
        if self.viscous_step == 'explicit' and \
                self.viscous_operator == 'laplacian' and self.tau_y > 0:
            raise InputError('--viscous-operator laplacian holds for a '
                             'constant viscosity only (--tau-y 0); with '
                             'tau_y = %g Pa use stress or auto' % self.tau_y)
        if self.coupled and self.viscous_transpose:
            raise InputError('--viscous-transpose adds the transpose part '
                             'that --viscous-operator stress already solves '
                             'for; use one of them')
        from .linear_solvers import SOLVERS
        if self.ppe_solver not in SOLVERS:
            raise InputError('--ppe-solver %r is not one of %s' % (
                self.ppe_solver, ', '.join(sorted(SOLVERS))))

    # Derived quantities ----------------------------------------------------
    @property
    def h(self):
        return self.hdx * self.dx

    @property
    def eta_max(self):
        return max_viscosity(self.tau_y, self.eta_p, self.beta, self.rheology,
                             self.m_reg)

    @property
    def laplacian(self):
        """True when the explicit viscous term is the one-pass Laplacian
        (eq. (S4b)): explicit step and a constant viscosity."""
        return self.viscous_step == 'explicit' and (
            self.viscous_operator == 'laplacian' or
            (self.viscous_operator == 'auto' and self.tau_y == 0.0))

    @property
    def coupled(self):
        """True when the implicit step solves div(2 eta D) with the
        velocity components coupled (eq. (S8c), :class:`eq.StressRows`)."""
        return self.viscous_step == 'implicit' and \
            self.viscous_operator == 'stress'

    def regularisation(self):
        """What stands in for the rigid plug of an ideal Bingham material:
        the law, its regularising parameter and the largest viscosity it
        gives, as a multiple of eta_p (None for a Newtonian fluid)."""
        if self.tau_y <= 0:
            return None
        from .rheology import critical_shear_rate
        out = dict(law=self.rheology, eta_max_over_eta_p=self.eta_max /
                   self.eta_p, rule=self.regularisation_rule)
        if self.rheology == 'biviscosity':
            out.update(beta=self.beta, critical_shear_rate=critical_shear_rate(
                self.tau_y, self.eta_p, self.beta))
        else:
            out.update(m_reg=self.m_reg, critical_shear_rate=1.0 / self.m_reg)
        return out

    def body_force_dt_limit(self):
        """0.25 sqrt(h / |g|): a particle starting at rest moves by at most
        h / 32 in a step under the body force (the force condition of
        Monaghan 1992 and Morris et al. 1997); inf without a body force.
        The adaptive step keeps below it, which matters once a flow has
        slowed and the CFL limit no longer binds."""
        g = float(np.sqrt(self.gx ** 2 + self.gy ** 2 + self.gz ** 2))
        return 0.25 * np.sqrt(self.h / g) if g > 0 else np.inf

    def viscous_dt_limit(self):
        """Explicit viscous limit 0.125 rho0 dx^2 / eta_max (inf if off)."""
        if self.viscous_step != 'explicit':
            return np.inf
        return 0.125 * self.rho0 * self.dx ** 2 / self.eta_max

    def stride(self):
        return self.ppe_stride or ppe_stride(self.hdx, self.dim)

    # Solver ----------------------------------------------------------------
    def configure_solver(self, kernel=None, integrator_cls=None,
                         extra_steppers=None, dt_max=np.inf,
                         keep_neighbours=False, **kw):
        """Make the integrator, handed everything it needs at once (its
        :class:`integrator.StepSettings`), and the solver. ``dt_max``: the
        largest time step (already checked by :meth:`check_time_step`);
        ``keep_neighbours``: keep the neighbour lists while the skin
        covers the motion (neighbours.py)."""
        from pysph.base.kernels import CubicSpline
        if self.dx <= 0:
            raise InputError('--dx = %r m must be > 0' % self.dx)
        kernel = kernel or CubicSpline(dim=self.dim)
        steppers = dict(extra_steppers or {})
        for f in self.fluids:
            steppers.setdefault(f, ProjectionStep(shift=self.shift, h=self.h))
        cls = integrator_cls or ProjectionIntegrator
        self.integrator = cls(**steppers)
        self.integrator.configure(self.step_settings(dt_max, keep_neighbours))
        kw.setdefault('adaptive_timestep', True)
        kw.setdefault('cfl', 0.3)        # PySPH's --cfl default
        self.solver = ProjectionSolver(dim=self.dim,
                                       integrator=self.integrator,
                                       kernel=kernel, **kw)

    def step_settings(self, dt_max=np.inf, keep_neighbours=False):
        """What the projection step needs from the scheme, in one object."""
        viscous = None
        if self.viscous_step == 'implicit':
            viscous = ViscousSystem(solver=self.ppe_solver,
                                    stride=self.stride(),
                                    pressure_load=self.viscous_pressure,
                                    coupled=self.coupled,
                                    reuse=self.amg_reuse, dim=self.dim)
        return StepSettings(
            ppe=PPESystem(solver=self.ppe_solver, tol=self.ppe_tol,
                          maxiter=self.ppe_maxiter, stride=self.stride(),
                          clamp_negative=self.clamp_negative,
                          order=self.ppe_order, reuse=self.amg_reuse,
                          dim=self.dim),
            viscous=viscous, fluids=list(self.fluids),
            ppe_arrays=self.fluids + self.boundaries,
            all_arrays=self.fluids + self.boundaries + self.walls,
            solids=list(self.solids), dim=self.dim, h=self.h,
            dt_visc=self.viscous_dt_limit(), dt_max=float(dt_max),
            dt_force=self.body_force_dt_limit(),
            pressure_cfl=self.pressure_cfl, rho0=self.rho0,
            skin=self.nnps_skin if keep_neighbours else 0.0,
            outer=self.outer_correctors if viscous is not None else 1,
            outer_tol=self.outer_tol, outer_anderson=self.outer_anderson,
            outer_viscosity=self.outer_viscosity,
            picard=self.viscosity_iterations if viscous is not None else 1,
            picard_tol=self.viscosity_tol,
            anderson=self.viscosity_anderson)

    def resolved_parameters(self):
        """Every scheme parameter as the run uses it, and the derived
        scales (for results.json)."""
        out = {name: getattr(self, name) for name in PARAMETERS}
        out.update(regularisation=self.regularisation())
        if self.surface_test == 'cut':
            out.update(surface_cut=self.surface_cut_thresholds())
        out.update(correction_floor_used=self.correction_floor_used())
        out.update(dim=self.dim, h=self.h, eta_max=self.eta_max,
                   viscous_dt_limit=self.viscous_dt_limit(),
                   body_force_dt_limit=self.body_force_dt_limit(),
                   ppe_stride_used=self.stride(), fluids=self.fluids,
                   boundaries=self.boundaries, walls=self.walls)
        return {k: (None if isinstance(v, float) and not np.isfinite(v)
                    else v) for k, v in out.items()}

    def check_time_step(self, dt, u_scale=None, check=True):
        """Refuse a dt above the explicit viscous limit or above the CFL
        limit h / u_scale on the scene's velocity scale (named numbers);
        ``check=False`` (``--no-dt-check``, for stability studies) lets
        such a dt run. A dt <= 0 is always refused."""
        if not np.isfinite(dt) or dt <= 0:
            raise InputError('--timestep = %r s is outside the allowed range '
                             '(0, inf)' % dt)
        lim = self.viscous_dt_limit()
        if check and dt > lim:
            raise InputError(
                'time step %.3g s exceeds the explicit viscous limit '
                '0.125 rho0 dx^2 / eta_max = %.3g s (eta_max = %.3g Pa s); '
                'lower --timestep, or use --viscous-step implicit'
                % (dt, lim, self.eta_max))
        if check and u_scale and dt > self.h / u_scale:
            raise InputError(
                'time step %.3g s exceeds the CFL limit h / U = %.3g s '
                '(h = %.3g m, U = %.3g m/s, the scene\'s velocity scale); '
                'lower --timestep' % (dt, self.h / u_scale, self.h, u_scale))

    @property
    def copies(self):
        """Copies of particles (periodic ghosts, remote copies) compute
        too what their neighbours read off them."""
        return self.periodic or self.parallel

    def viscous_sources(self):
        """[(sources, wall)] of the fluid's viscous terms: one source list
        (wall = 0), or with ``wall_viscosity = 'fluid'`` the fluids and,
        apart, the solids with wall = 1 (the pair takes the fluid
        particle's own viscosity; docs/theory.md, "Wall viscosity")."""
        if self.wall_viscosity == 'fluid' and self.solids:
            return [(self.fluids, 0), (self.solids, 1)]
        return [(self.fluids + self.solids, 0)]

    # Equations -------------------------------------------------------------
    def get_equations(self):
        everything = self.fluids + self.solids
        g = dict(gx=self.gx, gy=self.gy, gz=self.gz)

        viscous = []
        if self.viscous_step != 'none' and self.solids:
            viscous.append(Group(
                name='ghost_velocity', real=not self.copies,
                equations=[eq.GhostVelocity(
                    dest=s, sources=self.fluids,
                    extrapolate=int(self.wall_velocity == 'extrapolate'))
                    for s in self.solids]))
        if self.laplacian:
            # constant viscosity: one pass gives viscous term + gravity
            viscous.append(Group(name='viscous_laplacian', equations=[
                eq.ViscousLaplacian(dest=f, sources=everything,
                                    eta=self.eta_p, **g)
                for f in self.fluids]))
        else:
            if self.viscous_step != 'none':
                law = LAWS[self.rheology].code
                viscous.append(Group(
                    name='strain_rate_stress', update_nnps=self.periodic,
                    real=not self.parallel,
                    equations=[
                        (eq.WetStrainRateStress if d in self.solids else
                         eq.StrainRateStress)(
                            dest=d, sources=everything, tau_y=self.tau_y,
                            eta_p=self.eta_p, beta=self.beta, law=law,
                            m_reg=self.m_reg, dim=self.dim)
                        for d in everything]))
            if self.viscous_step == 'explicit':
                viscous.append(Group(name='stress_divergence', equations=[
                    eq.StressDivergence(dest=f, sources=srcs, dim=self.dim,
                                        wall=wall, **g)
                    for f in self.fluids
                    for srcs, wall in self.viscous_sources()]))
            else:
                body = [eq.BodyForce(dest=f, sources=None, **g)
                        for f in self.fluids]
                if self.viscous_step == 'implicit' and self.viscous_transpose:
                    body += [eq.ViscousTranspose(dest=f, sources=everything,
                                                 dim=self.dim)
                             for f in self.fluids]
                viscous.append(Group(name='body_force', equations=body))
        if self.viscous_step == 'implicit':
            rows = eq.StressRows if self.coupled else eq.ViscousRows
            viscous.append(Group(name='viscous_rows', equations=[
                rows(dest=f, sources=srcs, stride=self.stride(), wall=wall)
                for f in self.fluids
                for srcs, wall in self.viscous_sources()]))

        ppe_members = self.fluids + self.boundaries
        rows = []
        mixed = int(self.ppe_source == 'mixed')
        cut = self.surface_cut_thresholds() if self.surface_test == 'cut' \
            else dict(cut=0.0, n_top=0.0)
        for d in ppe_members:
            solid = int(d in self.solids)
            # a solid's solid sources: eq.WetSolidRows, after its fluid ones
            near = self.fluids if solid else everything
            rows.append(eq.NumberDensity(dest=d, sources=near))
            # the concentration gradient, where the cut test or shifting
            # reads it
            if (cut['cut'] > 0 or self.shift > 0) and not solid:
                rows.append(eq.SupportCut(dest=d, sources=near))
            rows.append(eq.ZeroDivergence(dest=d, sources=None))
            if mixed:
                rows.append(eq.VelocityDivergence(
                    dest=d, sources=self.fluids, rest=solid))
                if self.solids and not solid:
                    rows.append(eq.VelocityDivergence(
                        dest=d, sources=self.solids, solid_source=1))
            if solid:
                rows.append(eq.FluidNumberDensity(dest=d, sources=self.fluids))
            rows.append(eq.PPERows(dest=d, sources=(self.fluids if solid else
                                                    ppe_members),
                                   rho0=self.rho0, beta_s=self.beta_s,
                                   relax=self.ppe_relax, mixed=mixed,
                                   solid=solid, stride=self.stride(),
                                   relax_time=self.ppe_relax_time,
                                   surface_cut=cut['cut'],
                                   n_top=cut['n_top'],
                                   ramp=self.surface_ramp,
                                   cover=int(solid and self.wall_reference
                                             == 'covered')))
            if solid:
                rows.append(eq.WetSolidRows(dest=d, sources=self.boundaries,
                                            stride=self.stride()))
                if self.walls:
                    rows.append(eq.WetSolidRows(dest=d, sources=self.walls,
                                                entries=0))
        ppe = [Group(name='ppe_rows', equations=rows)]

        correct = []
        floor = self.correction_floor_used()
        if self.walls:
            # a wall's boundary sources: eq.WetWallSources, after its fluid
            # ones
            walls = [eq.WallPressure(dest=w, sources=self.fluids, **g)
                     for w in self.walls]
            if self.boundaries:
                walls += [eq.WetWallSources(dest=w, sources=self.boundaries,
                                            **g) for w in self.walls]
            correct.append(Group(name='wall_pressure',
                                 real=not self.copies, equations=walls))
        correct.append(Group(name='pressure_gradient', equations=[
            eq.PressureGradient(dest=f, sources=everything,
                                surface_correction=int(
                                    self.surface_correction), dim=self.dim,
                                floor=floor)
            for f in self.fluids]))
        return MultiStageEquations([viscous, ppe, correct])

    # Properties ------------------------------------------------------------
    def lattice_n0(self, kernel=None):
        """n0: number density of an interior particle of the initial lattice.

        The lattice sum of W over a square (cubic) lattice of spacing dx,
        self term included -- exactly what NumberDensity gives a particle
        whose support is full.
        """
        return self._lattice_sum(kernel)

    def _lattice_offsets(self, kernel):
        """The square (cubic) lattice points x_j - x_i of spacing dx, a
        box two supports wide around x_i, as tuples (dim components)."""
        k = int(np.ceil(kernel.radius_scale * self.hdx)) + 1
        r1 = np.arange(-k, k + 1) * self.dx
        grids = np.meshgrid(*([r1] * self.dim), indexing='ij')
        return zip(*[gr.ravel() for gr in grids])

    def _lattice_sum(self, kernel=None, top_only=False):
        """The sum of W over the square (cubic) lattice points x_j - x_i
        within the support, or (``top_only``) over those not above x_i in
        the last axis: a particle of the top row under a flat surface."""
        from pysph.base.kernels import CubicSpline
        kernel = kernel or CubicSpline(dim=self.dim)
        total = 0.0
        for pt in self._lattice_offsets(kernel):
            if top_only and pt[-1] > 0.0:
                continue
            xij = list(pt) + [0.0] * (3 - self.dim)
            rij = float(np.sqrt(sum(c * c for c in xij)))
            total += kernel.kernel(xij, rij, self.h)
        return total

    def lattice_corner_floor(self, kernel=None):
        """The smallest eigenvalue of L = sum_j V_j (x_j - x_i) (x)
        grad_i W_ij (the matrix the corrected pressure gradient inverts,
        eq.PressureGradient) at a right-angle corner (2D) or vertex (3D)
        of the initial lattice: the particle whose lattice neighbours are
        those with no coordinate above its own."""
        from pysph.base.kernels import CubicSpline
        kernel = kernel or CubicSpline(dim=self.dim)
        L = np.zeros((self.dim, self.dim))
        grad = np.zeros(3)
        for pt in self._lattice_offsets(kernel):
            if max(pt) > 0.0:
                continue
            xij = [-c for c in pt] + [0.0] * (3 - self.dim)   # x_i - x_j
            rij = float(np.sqrt(sum(c * c for c in xij)))
            if rij == 0.0:
                continue
            kernel.gradient(xij, rij, self.h, grad)
            L -= self.dx ** self.dim * np.outer(xij[:self.dim],
                                                grad[:self.dim])
        return float(np.linalg.eigvalsh(0.5 * (L + L.T))[0])

    def correction_floor_used(self):
        """The floor of eq.PressureGradient's eigenvalues: the option's, or
        (negative) :meth:`lattice_corner_floor`; 0 without the correction."""
        if not self.surface_correction:
            return 0.0
        if self.correction_floor < 0:
            return self.lattice_corner_floor()
        return float(self.correction_floor)

    def surface_cut_thresholds(self, kernel=None, points=201):
        """The two numbers of the ``cut`` free-surface test, from the
        kernel, ``hdx`` and ``beta_s`` alone (docs/theory.md, "Free-surface
        test"):

        - ``cut``: |sum_j V_j grad W_ij| h of a particle at the depth d_s
          below a flat free surface where the half-space leaves it exactly
          the deficit n* = beta_s n0 (continuum sums): no particle that
          the density test flags under a flat surface has a support cut
          less than this;
        - ``n_top``: n* / n0 of the top row of the initial lattice under a
          flat free surface (its particles lie dx/2 below it): a particle
          with less is on the surface whatever its support's symmetry
          (drops, films, jets);
        - ``depth``: d_s / h.
        """
        from pysph.base.kernels import CubicSpline
        kernel = kernel or CubicSpline(dim=self.dim)
        h = self.h
        R = kernel.radius_scale * h
        t = np.linspace(0.0, R, points)

        def w(r):
            return kernel.kernel([float(r), 0.0, 0.0], float(r), h)

        # the kernel integrated over the (dim-1)-plane at distance s
        def plane(s):
            if self.dim == 2:
                return 2.0 * np.trapezoid([w(np.hypot(s, y)) for y in t], t)
            return np.trapezoid([2.0 * np.pi * r * w(np.hypot(s, r))
                             for r in t], t)
        m = np.array([plane(s) for s in t])
        # deficit of a particle at depth d: the part of the support above
        # the surface, the integral of m from d to R (m is even in s)
        tail = np.concatenate([[0.0], np.cumsum(
            0.5 * (m[1:] + m[:-1])[::-1] * np.diff(t)[::-1])])[::-1]
        tail /= 2.0 * tail[0]
        d = float(np.interp(1.0 - self.beta_s, tail[::-1], t[::-1]))
        return dict(cut=float(h * np.interp(d, t, m)),
                    n_top=float(self._lattice_sum(kernel, top_only=True) /
                                self.lattice_n0(kernel)),
                    depth=d / h)

    def setup_properties(self, particles, clean=False):
        n0 = self.lattice_n0()
        S = self.stride()
        # the one-pass Laplacian computes no strain rate and no stress
        strain = not self.laplacian
        common = ['x', 'y', 'z', 'u', 'v', 'w', 'm', 'rho', 'h', 'p', 'gid',
                  'tag', {'name': 'pid', 'type': 'int'},
                  {'name': 'uid', 'type': 'int'},
                  {'name': 'prow', 'type': 'int'}, 'n'] + (
            [{'name': 'gradv', 'stride': 9}, {'name': 'tau', 'stride': 9},
             'Pi', 'eta_eff', 'yielded', 'wsum'] if strain else
            ['eta_eff', 'wsum'])
        ppe_props = ['surf', 'ppe_diag', 'ppe_rhs', 'divu', 'n_ref', 'nf',
                     {'name': 'gc', 'stride': 3},
                     {'name': 'ppe_nnz', 'type': 'int'},
                     {'name': 'ppe_col', 'stride': S, 'type': 'int'},
                     {'name': 'ppe_val', 'stride': S}]
        for pa in particles:
            props = list(common)
            if pa.name in self.fluids:
                props += ['au', 'av', 'aw', {'name': 'gcm', 'stride': 9},
                          {'name': 'ap', 'stride': 3}]
                if self.coupled:
                    props += [{'name': 'ppe_grad', 'stride': 3 * S}, 'eta_t']
                props += ppe_props
            elif pa.name in self.boundaries:
                props += ppe_props
            if pa.name in self.solids:
                props += [{'name': 'xf', 'stride': 3}, 'wdist']
            self._ensure_properties(pa, props, clean)
            if 'n_ref' in pa.properties:
                # fluid: n0; solids: recorded at the first evaluation
                pa.n_ref[:] = n0 if pa.name in self.fluids else -1.0
            # pid: the particle's index, which periodic copies keep (under
            # MPI PySPH's parallel manager makes it the owning rank); uid:
            # the same index, which nothing changes (it names a particle
            # in messages and matches the particles of a restart on ranks)
            pa.pid[:] = np.arange(pa.get_number_of_particles())
            pa.uid[:] = pa.pid
            pa.prow[:] = pa.pid
            if 'n0' not in pa.constants:
                pa.add_constant('n0', float(n0))
            else:
                pa.get_carray('n0')[0] = float(n0)
            out = ['x', 'y', 'z', 'u', 'v', 'w', 'p', 'm', 'rho', 'h', 'n',
                   'pid', 'uid', 'gid', 'tag']
            if pa.name in self.boundaries:
                out += ['n_ref', 'surf']
            if pa.name in self.fluids:
                out += (['Pi', 'eta_eff', 'yielded', 'surf'] if strain else
                        ['eta_eff', 'surf'])
                if self.viscous_step == 'implicit':
                    out.append('ap')    # the next step's viscous load
                for extra in ('layer', 'tracer'):
                    if extra in pa.properties:
                        out.append(extra)
            pa.set_output_arrays(out)
