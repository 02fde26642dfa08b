"""The projection time step (the paper's Fig. 3, docs/theory.md).

``one_timestep`` is pasted by PySPH into generated Cython; the global PPE
solve is Python, reached through ``self.integrator`` (this object).
"""
from collections import deque
from dataclasses import dataclass
from math import sqrt  # noqa: F401 (compiled code uses libc's sqrt)

import numpy as np
from compyle.profile import profile_ctx
from pysph.solver.solver import Solver
from pysph.sph.integrator import Integrator
from pysph.sph.integrator_step import IntegratorStep

from .parallel import ranks_of
from .ppe import number_rows

#: the pressure limit reads the largest fluid pressure of this many steps:
#: the PPE's pressure carries a part that scales as 1 / dt (the correction
#: of the step's own divergence), so a limit on the present pressure alone
#: makes the steps alternate between short and long ones
#: (docs/theory.md, "The pressure limit of the step")
PRESSURE_WINDOW = 10
#: the last steps of a run share the time left to tf equally once it is
#: within this many steps: each is then within 1 / END_STEPS of the step
#: the rules allow
END_STEPS = 50


@dataclass
class StepSettings:
    """Everything the projection step is handed by the scheme, once.

    ``ppe``: the :class:`ppe.PPESystem`; ``viscous``: the
    :class:`viscous.ViscousSystem` of the implicit step, or None;
    ``fluids``, ``solids``: array names; ``ppe_arrays``: the arrays in the
    PPE, fluid first; ``all_arrays``: every array, in global numbering
    order; ``dim``; ``h``: smoothing length [m]; ``dt_force``: the body-
    force limit 0.25 sqrt(h / |g|) [s] (inf without one); ``dt_visc``: explicit
    viscous limit [s] (inf when implicit); ``dt_max``: the largest time
    step [s]; ``pressure_cfl``: C of the pressure limit C h / sqrt(p_max /
    rho0) (0: none) and ``rho0`` its density [kg/m^3]; ``skin``: keep the
    neighbour lists with this skin (0: no);
    ``outer``: passes of the viscous solve and the projection per step;
    ``picard``: at most this many viscous solves per pass, eta_eff taken
    again from each solve's velocities, until a solve changes them by
    less than ``picard_tol`` of the largest speed.
    """
    ppe: object
    viscous: object
    fluids: list
    solids: list
    ppe_arrays: list
    all_arrays: list
    dim: int
    h: float
    dt_visc: float
    dt_force: float
    dt_max: float
    skin: float
    pressure_cfl: float = 0.0
    rho0: float = 1.0
    outer: int = 1
    outer_tol: float = 0.0
    outer_anderson: int = 0
    outer_viscosity: bool = False
    picard: int = 1
    picard_tol: float = 1e-3
    anderson: int = 0


class Anderson:
    """Anderson mixing of depth ``m`` for the fixed point x = S(x) (m = 0:
    plain Picard, x_{k+1} = S(x_k)): the next x is S(x_k) less the
    combination of the last m differences of S that best cancels the
    residual S(x_k) - x_k in least squares (Walker and Ni 2011). x and
    S(x) are arrays of any one shape."""

    def __init__(self, m):
        self.m = int(m)
        self.dg, self.df = [], []
        self.last = None

    def next(self, x, g):
        if self.m <= 0:
            return g
        gv, fv = g.ravel(), (g - x).ravel()
        if self.last is not None:
            self.dg.append(gv - self.last[0])
            self.df.append(fv - self.last[1])
            del self.dg[:-self.m], self.df[:-self.m]
        self.last = (gv, fv)
        if not self.df:
            return g
        c = np.linalg.lstsq(np.column_stack(self.df), fv, rcond=None)[0]
        return (gv - np.column_stack(self.dg) @ c).reshape(g.shape)


class ProjectionSolver(Solver):
    """PySPH's Solver, telling ``dump_listeners`` (callables taking the
    solver) after every dump: the VTK writer and the run record's
    history follow PySPH's own output times and files.

    Within ``END_STEPS`` steps of ``tf`` the time left is shared equally
    among the steps it needs, instead of PySPH's last step cut to land
    on ``tf``: a step much shorter than the one before it sets material
    at rest moving (docs/theory.md, "The pressure limit of the step").
    A dt that divides the time left takes the same steps as before."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.dump_listeners = []

    def _get_timestep(self):
        dt = super()._get_timestep()
        left = self.tf - self.t
        if dt <= 0 or left <= dt + self._epsilon:
            return dt
        n = int(np.ceil(left / dt - 1e-9))
        if n <= END_STEPS and n * dt - left > 1e-6 * dt:
            dt = left / n
        return dt

    def dump_output(self):
        super().dump_output()
        for listener in self.dump_listeners:
            listener(self)


class ProjectionStep(IntegratorStep):
    """Fluid update of the projection method.

    stage1 (predict, eq. (11)): ``u* = u + dt a_visc``, ``x* = x + dt u*``.
    stage2 (correct): ``u' = dt a_p``; ``u = u* + u'``, ``x = x* + dt u'``,
    then, with ``shift = A > 0``, the particle shift ``-A h |u| dt grad C``
    (off by default). The pressure acceleration ``a_p`` is kept in ``ap``
    (stride 3) for the next step's implicit viscous solve.
    """

    def stage1(self, d_idx, d_x, d_y, d_z, d_u, d_v, d_w, d_au, d_av, d_aw,
               dt):
        d_u[d_idx] += dt * d_au[d_idx]
        d_v[d_idx] += dt * d_av[d_idx]
        d_w[d_idx] += dt * d_aw[d_idx]
        d_x[d_idx] += dt * d_u[d_idx]
        d_y[d_idx] += dt * d_v[d_idx]
        d_z[d_idx] += dt * d_w[d_idx]

    def __init__(self, shift=0.0, h=0.0):
        self.shift = shift
        self.h = h

    def stage2(self, d_idx, d_x, d_y, d_z, d_u, d_v, d_w, d_au, d_av, d_aw,
               d_gc, d_surf, d_ap, dt):
        d_ap[3 * d_idx] = d_au[d_idx]
        d_ap[3 * d_idx + 1] = d_av[d_idx]
        d_ap[3 * d_idx + 2] = d_aw[d_idx]
        d_u[d_idx] += dt * d_au[d_idx]
        d_v[d_idx] += dt * d_av[d_idx]
        d_w[d_idx] += dt * d_aw[d_idx]
        d_x[d_idx] += dt * dt * d_au[d_idx]
        d_y[d_idx] += dt * dt * d_av[d_idx]
        d_z[d_idx] += dt * dt * d_aw[d_idx]
        # Fickian particle shifting (Lind et al. 2012), away from the free
        # surface only: dr = -A h |u| dt grad C.
        if self.shift > 0.0 and d_surf[d_idx] < 0.5:
            umag = sqrt(d_u[d_idx] * d_u[d_idx] + d_v[d_idx] * d_v[d_idx] +
                        d_w[d_idx] * d_w[d_idx])
            D = self.shift * self.h * umag * dt
            d_x[d_idx] -= D * d_gc[3 * d_idx]
            d_y[d_idx] -= D * d_gc[3 * d_idx + 1]
            d_z[d_idx] -= D * d_gc[3 * d_idx + 2]


class ProjectionIntegrator(Integrator):
    """Viscous predictor, number density, PPE solve, pressure corrector.

    Configured once by the scheme with :meth:`configure` (a
    :class:`StepSettings`); reports with :meth:`summary`.
    """

    settings = None
    skin = None
    ranks = None     # parallel.Ranks on several MPI ranks, else None

    def configure(self, settings):
        self.settings = settings
        # the largest fluid pressure of each of the last PRESSURE_WINDOW
        # steps
        self.recent_pressure = deque(maxlen=PRESSURE_WINDOW)

    def set_parallel_manager(self, pm):
        super().set_parallel_manager(pm)
        self.ranks = ranks_of(pm)

    def set_nnps(self, nnps):
        super().set_nnps(nnps)
        if self.settings.skin > 0:
            self.use_skin(nnps, self.settings.skin)

    def one_timestep(self, t, dt):
        # 1. viscous term + gravity from the current velocities
        self.integrator.number_arrays()
        self.integrator.save_state()
        eta_from = None
        for k in range(self.integrator.outer_passes()):
            if k > 0:
                # again from x, u, loaded with the pressure just found,
                # unless the load and what it gave agree already
                if self.integrator.outer_converged(dt):
                    break
                eta_from = self.integrator.restore_state(dt)
            if eta_from is not None:
                # eta_eff (and the walls' ghost velocities) from the last
                # pass's end of step; the solve itself starts from u^n
                self.integrator.set_fluid_velocities(eta_from)
                self.compute_accelerations(0)
                self.integrator.set_fluid_velocities(None)
            else:
                self.compute_accelerations(0)
            self.integrator.implicit_viscous_step(dt)
            # 2. predict u*, x*
            self.stage1()
            self.update_domain()
            self.do_post_stage(dt, 1)
            # 3. number density n* and PPE rows at x*
            self.compute_accelerations(1)
            # 4. solve the PPE (Python: CSR assembly and ICCG)
            self.integrator.solve_pressure(t, dt)
            # 5. pressure gradient at x*, then correct u and x
            self.compute_accelerations(2, update_nnps=False)
        self.stage2()
        self.update_domain()
        self.do_post_stage(dt, 2)

    def initial_acceleration(self, t, dt):
        """Nothing to do: every step computes its own accelerations."""

    # Neighbour lists -----------------------------------------------------
    def use_skin(self, nnps, skin):
        """Keep the neighbour lists while they hold (neighbours.py)."""
        from .neighbours import NeighbourSkin, equation_pairs
        names = [pa.name for pa in nnps.particles]
        self.skin = NeighbourSkin(
            nnps, equation_pairs(self.acceleration_evals, names), skin)

    def compute_accelerations(self, index=0, update_nnps=True):
        skin = self.skin
        if update_nnps and self.ranks is not None:
            if index == 0:
                # the start of the step: the manager migrates particles
                # and makes new remote copies; the rows are numbered
                # again before any equation writes one
                with profile_ctx('parallel_manager.update'):
                    self.parallel_manager.update()
                self.number_on_ranks()
            else:
                # after the predictor: the same particles on each rank,
                # the copies given their owners' new positions and
                # velocities (a step moves a particle by a fraction of h,
                # well inside the halo of two kernel supports)
                with profile_ctx('parallel.refresh'):
                    self.ranks.refresh(
                        [self._arrays()[n] for n in self.settings.fluids],
                        ['x', 'y', 'z', 'u', 'v', 'w'])
            with profile_ctx('nnps.update'):
                self.nnps.update()
            update_nnps = False
        if update_nnps and skin is not None:
            if skin.stale():
                with profile_ctx('nnps.update'):
                    skin.update()
            else:
                skin.reuses += 1
            update_nnps = False
        super().compute_accelerations(index, update_nnps)

    # Python side of the step -------------------------------------------
    def _arrays(self):
        return {pa.name: pa for pa in self.acceleration_evals[0].particle_arrays}

    def number_arrays(self):
        """Global row/column numbers ``prow`` at the start of a step:
        fluids, boundaries, then walls. On several ranks nothing: the
        numbering follows every update of the manager there
        (:meth:`number_on_ranks`), which reorders the particles."""
        if self.ranks is None:
            arrays = self._arrays()
            number_rows([arrays[n] for n in self.settings.all_arrays])

    def number_on_ranks(self):
        """Each rank's members of the PPE, then all the others
        (parallel.Ranks.number)."""
        arrays = self._arrays()
        st = self.settings
        self.ranks.number(
            [arrays[n] for n in st.ppe_arrays],
            [arrays[n] for n in st.all_arrays if n not in st.ppe_arrays])

    def implicit_viscous_step(self, dt):
        """Replace a_visc by the semi-implicit update (no-op if explicit)."""
        st = self.settings
        if st.viscous is None:
            return
        arrays = self._arrays()
        fluids = [arrays[n] for n in st.fluids]
        solids = [arrays[n] for n in st.solids]
        ranks = self.ranks
        with profile_ctx('viscous_solve'):
            w = st.viscous.solve(fluids, solids, dt, st.dim, ranks)
        passes = 1
        # the fixed point sought is w = S(w), S the solve with eta_eff (and
        # the ghost velocities) taken from w; x is where S is evaluated next
        x, mixer = w, Anderson(st.anderson)
        while passes < st.picard:
            saved = [{k: f.get(k).copy() for k in ('u', 'v', 'w')}
                     for f in fluids]
            start = 0
            for f in fluids:
                n = f.get_number_of_particles(real=True)
                f.u[:n], f.v[:n], f.w[:n] = x[start:start + n].T
                start += n
            self._refresh_velocities(fluids)
            self.compute_accelerations(0, update_nnps=False)
            for f, old in zip(fluids, saved):
                for k, v in old.items():
                    f.get(k)[:] = v
            self._refresh_velocities(fluids)
            with profile_ctx('viscous_solve'):
                new = st.viscous.solve(fluids, solids, dt, st.dim, ranks)
            passes += 1
            change, scale = self._global_max(np.abs(new - x)), \
                self._global_max(np.abs(new))
            w = new
            # every rank takes the same decision
            if change <= st.picard_tol * max(scale, 1e-300):
                break
            x = mixer.next(x, new)
        st.viscous.passes.append(passes)

    def _refresh_velocities(self, fluids):
        """On several ranks, the local velocities sent again to their
        remote copies (nothing in a serial run)."""
        if self.ranks is not None:
            self.ranks.refresh(fluids, ['u', 'v', 'w'])

    def _global_max(self, values):
        """Largest of ``values`` over every rank (0 where there are none)."""
        local = float(values.max()) if values.size else 0.0
        return local if self.ranks is None else self.ranks.max(local)

    def outer_passes(self):
        return self.settings.outer

    def save_state(self):
        """Keep the fluids' positions and velocities at the start of the
        step, for the outer passes after the first (none: nothing kept)."""
        self._saved = None
        st = self.settings
        if st.outer > 1:
            arrays = self._arrays()
            self._saved = [(arrays[n], {k: arrays[n].get(k).copy() for k in
                                        ('x', 'y', 'z', 'u', 'v', 'w')})
                           for n in st.fluids]
            self._mixer = Anderson(st.outer_anderson)
            # the first pass takes eta_eff from the step's start
            self._eta_from = self._start_velocities() \
                if st.outer_viscosity else None

    def _start_velocities(self):
        """(n, 3) velocities of the fluids at the step's start."""
        return np.concatenate([
            np.column_stack([kept[k][:pa.get_number_of_particles(real=True)]
                             for k in ('u', 'v', 'w')])
            for pa, kept in self._saved])

    def _passes_state(self, dt):
        """(what the last pass started from, what it found), each (n, 3)
        over the fluids, or (n, 6) with ``outer_viscosity``: the pressure
        acceleration of the viscous load against the one the pass found,
        and the velocities eta_eff came from against the pass's end of
        step u* + dt a_p."""
        load, found, ends = [], [], []
        for pa, _ in self._saved:
            n = pa.get_number_of_particles(real=True)
            a = np.column_stack([pa.au[:n], pa.av[:n], pa.aw[:n]])
            load.append(pa.ap[:3 * n].reshape(n, 3))
            found.append(a)
            ends.append(np.column_stack([pa.u[:n], pa.v[:n], pa.w[:n]])
                        + dt * a)
        load, found = np.concatenate(load), np.concatenate(found)
        if not self.settings.outer_viscosity:
            return load, found
        return (np.hstack([load, self._eta_from]),
                np.hstack([found, np.concatenate(ends)]))

    def outer_converged(self, dt):
        """Whether the last pass found what it started from (the pressure
        acceleration of its load and, with ``outer_viscosity``, the
        velocities of its eta_eff), each to ``outer_tol`` of its largest
        (never with 0)."""
        st = self.settings
        if st.outer_tol <= 0:
            return False
        start, found = self._passes_state(dt)
        for c in ((slice(0, 3), slice(3, 6)) if st.outer_viscosity
                  else (slice(0, 3),)):
            change = self._global_max(np.abs(found[:, c] - start[:, c]))
            if change > st.outer_tol * max(
                    self._global_max(np.abs(found[:, c])), 1e-300):
                return False
        return True

    def restore_state(self, dt):
        """Back to the start of the step, with the pressure acceleration of
        the pass just done (Anderson-mixed with those before, with
        ``outer_anderson`` > 0) as the viscous load's ``ap``. With
        ``outer_viscosity`` the velocities the next pass takes eta_eff
        from, mixed the same way, are returned (else None)."""
        start, found = self._passes_state(dt)
        nxt = self._mixer.next(start, found)
        at = 0
        for pa, saved in self._saved:
            n = pa.get_number_of_particles(real=True)
            pa.ap[:3 * n] = nxt[at:at + n, :3].ravel()
            at += n
            for k, v in saved.items():
                pa.get(k)[:] = v
        if self.settings.outer_viscosity:
            self._eta_from = nxt[:, 3:].copy()
            return self._eta_from
        return None

    def set_fluid_velocities(self, U):
        """The fluids' velocities set to U (n, 3), or back to the step's
        start with None."""
        at = 0
        for pa, saved in self._saved:
            n = pa.get_number_of_particles(real=True)
            if U is None:
                for k in ('u', 'v', 'w'):
                    pa.get(k)[:] = saved[k]
            else:
                pa.u[:n], pa.v[:n], pa.w[:n] = U[at:at + n].T
            at += n
        self._refresh_velocities([pa for pa, _ in self._saved])

    def solve_pressure(self, t, dt):
        arrays = self._arrays()
        with profile_ctx('ppe_solve'):
            self.settings.ppe.solve(
                [arrays[n] for n in self.settings.ppe_arrays], t, dt,
                ranks=self.ranks)

    def compute_time_step(self, dt, cfl):
        """dt = min(dt_max, cfl h / max|u|, explicit viscous limit,
        body-force limit, pressure limit C h / sqrt(p_max / rho0)), p_max
        the largest fluid pressure of the last PRESSURE_WINDOW steps."""
        st = self.settings
        umax = pmax = 0.0
        arrays = self._arrays()
        for name in st.fluids:
            pa = arrays[name]
            n = pa.get_number_of_particles(real=True)
            if n:
                u2 = pa.u[:n] ** 2 + pa.v[:n] ** 2 + pa.w[:n] ** 2
                umax = max(umax, float(np.sqrt(u2.max())))
                pmax = max(pmax, float(pa.p[:n].max()))
        dt_cfl = cfl * st.h / umax if umax > 0 else np.inf
        self.recent_pressure.append(pmax)
        pmax = max(self.recent_pressure)
        dt_p = (st.pressure_cfl * st.h / np.sqrt(pmax / st.rho0)
                if st.pressure_cfl > 0 and pmax > 0 else np.inf)
        return float(min(st.dt_max, dt_cfl, st.dt_visc, st.dt_force, dt_p))

    # Report ----------------------------------------------------------------
    def last_ppe_system(self):
        """(A, b) of the last PPE solved (benchmarks time solvers on it)."""
        return self.settings.ppe.last_matrix

    def summary(self):
        """The PPE solves, the implicit viscous solves and, where they were
        kept, the neighbour lists of this run (for results.json)."""
        st = self.settings
        out = dict(ppe=st.ppe.summary())
        if st.viscous is not None:
            out['viscous'] = st.viscous.summary()
        if self.skin is not None:
            out['neighbour_lists'] = self.skin.summary()
        return out
