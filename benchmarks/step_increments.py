"""Where the L-flow's strain-rate floor comes from: the strain rate that one
step's viscous solve and one step's projection each add, against dt.

    python benchmarks/step_increments.py [--dt 2e-3 1e-3 5e-4 2.5e-4 2e-4
        1.5e-4 1e-4]
        [--t0 2.9] [--window 0.1] [--variant-dt 1e-3]

The default L-flow runs at each dt (`isph-bingham run l_flow --timestep DT
--no-until-stop`) to t0 + window. Over the window, at about 40 steps each,
it measures the strain rate sqrt(2 D:D) of four velocity fields of the
fluid:

- u^n, the velocities at the step's start (what eta_eff is taken from);
- w - u^n, what the implicit viscous solve adds (w: its solution, with the
  last pressure acceleration's part, ``ViscousSystem.solve``);
- u^{n+1} - w, what the projection adds (the new pressure acceleration
  less the last one, times dt);
- u^{n+1} - u^n, the whole step;

and |div u^n| from the trace of the same gradient: the divergence the
last projection left.

At every step of the window it also measures how the step's changes
alternate: the correlation over the particles of the change of velocity
over one step with that over the step before, and the same for the
pressure (each particle's p at the step's start, that is the pressure the
last step solved for), with the RMS of those changes over the RMS of the
field. A correlation near -1 is an oscillation from step to step; near 0,
changes unrelated from one step to the next; near 1, a smooth evolution.
With them, the number of fluid particles whose free-surface flag the step
changed, and the pressure's change on the steps that changed one against
those that changed none.

Then, at ``--variant-dt``, the same with the yield stress halved and
doubled (`--tau-y 75`, `--tau-y 300`) and at a coarser dx (`--dx 0.0125`),
and, at each of ``--load-dt``, without the last pressure acceleration in
the viscous solve's load (`--no-viscous-pressure`, docs/theory.md S8),
each compared with dt tau_y / (rho0 h^2): the strain rate the projection
would add if the pressure's change between steps were that of a viscous
stress of tau_y changing by its own size over h. (It is not: what the
projection adds depends little on tau_y; docs/theory.md.)

D is the symmetric part of a least-squares velocity gradient over the
fluid neighbours within 2h (weights (1 - r / 2h)^2), an operator
independent of the scheme's own. The hooks wrap ``ViscousSystem.solve``
and ``ProjectionIntegrator.number_arrays`` (the start of each step) in a
child process per dt. Writes benchmarks/results/step_increments.json and
docs/figures/step_increments.png.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from common import correlation, run_here, save_figure, write_result

FIELDS = ('u^n', 'viscous increment', 'projection increment', 'step')
#: |div u^n| of the same gradient: what the last projection left
DIVERGENCE = 'divergence of u^n'


def velocity_gradient(X, U, h):
    """The least-squares gradient G[a, c] = dU_c / dx_a at every point of
    X (n, 2) of the field U (n, 2), over the neighbours within 2h."""
    from scipy.spatial import cKDTree
    pairs = cKDTree(X).query_pairs(2 * h, output_type='ndarray')
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    dX, dU = X[j] - X[i], U[j] - U[i]
    w = (1.0 - np.sqrt((dX ** 2).sum(1)) / (2 * h)) ** 2
    n = len(X)
    M = np.zeros((n, 2, 2))
    B = np.zeros((n, 2, 2))
    np.add.at(M, i, w[:, None, None] * dX[:, :, None] * dX[:, None, :])
    np.add.at(B, i, w[:, None, None] * dX[:, :, None] * dU[:, None, :])
    return np.linalg.solve(M + 1e-12 * np.eye(2), B)


def strain_rates(X, U, h, G=None):
    """sqrt(2 D:D) at every point of X (n, 2) of the field U (n, 2) (or of
    its gradient ``G``, :func:`velocity_gradient`, already made)."""
    G = velocity_gradient(X, U, h) if G is None else G
    D = 0.5 * (G + G.transpose(0, 2, 1))
    return np.sqrt(2.0 * (D ** 2).sum(axis=(1, 2)))


def median_or_none(a):
    """The median of ``a``, None when it is empty."""
    return float(np.median(a)) if len(a) else None


def rms(a):
    """Root mean square over the particles of a field (n,) or (n, d)."""
    a = a.reshape(len(a), -1)
    return float(np.sqrt(np.mean(np.sum(a * a, axis=1))))


def one(dt, t0, window, out, extra):
    """Run the L-flow at ``dt`` (and the options ``extra``) with the hooks;
    write the samples and the run's parameters to ``out``."""
    import isph_bingham.integrator as integ
    import isph_bingham.viscous as visc
    every = max(1, int(round(window / dt / 40)))
    state, samples, calls = {}, [], [0]
    # consecutive step starts in the window: (uid-ordered U, p), the last
    # changes, and per step (corr u, corr p, rms du / rms u, rms dp / rms p)
    chain, alternation = {}, []

    solve = visc.ViscousSystem.solve

    def solve_kept(self, fluids, solids, dt_, dim, ranks=None):
        w = solve(self, fluids, solids, dt_, dim, ranks)
        state['w'] = w[:, :2].copy()
        return w
    visc.ViscousSystem.solve = solve_kept

    number = integ.ProjectionIntegrator.number_arrays

    def step_start(self):
        f = self._arrays()['fluid']
        n = f.get_number_of_particles(real=True)
        X = np.column_stack([f.x[:n], f.y[:n]])
        U = np.column_stack([f.u[:n], f.v[:n]])
        calls[0] += 1
        if calls[0] * dt > t0:
            order = np.argsort(f.uid[:n])
            Uo, po = U[order], np.array(f.p[:n])[order]
            # the free-surface flags the last step set (PPERows)
            so = np.array(f.surf[:n])[order] > 0.5
            if 'U' in chain:
                dU, dp = Uo - chain['U'], po - chain['p']
                if 'dU' in chain:
                    alternation.append([
                        correlation(dU, chain['dU']),
                        correlation(dp, chain['dp']),
                        rms(dU) / max(rms(Uo), 1e-300),
                        rms(dp) / max(rms(po), 1e-300),
                        float(np.count_nonzero(so != chain['surf']))])
                chain['dU'], chain['dp'] = dU, dp
            chain['U'], chain['p'], chain['surf'] = Uo, po, so
        if 'U0' in state:
            X0, U0, w, h = state.pop('X0'), state.pop('U0'), state['w'], \
                float(f.h[0])
            G0 = velocity_gradient(X0, U0, h)
            rates = [strain_rates(X0, U0, h, G0), strain_rates(X0, w - U0, h),
                     strain_rates(X, U - w, h), strain_rates(X, U - U0, h),
                     np.abs(G0[:, 0, 0] + G0[:, 1, 1])]
            samples.append([np.percentile(r, [10, 50, 90]).tolist()
                            for r in rates])
        # the step now starting is sampled if it lies in the window
        if calls[0] * dt > t0 and calls[0] % every == 0:
            state['X0'], state['U0'] = X, U
        return number(self)
    integ.ProjectionIntegrator.number_arrays = step_start

    res = run_here(['l_flow', '--timestep', repr(dt), '--tf',
                    repr(t0 + window), '--no-until-stop', '--no-vtk',
                    '--pfreq', '100000000'] + extra)
    par = res['parameters']
    with open(out, 'w') as f:
        json.dump(dict(dt=dt, every=every, samples=samples,
                       alternation=alternation,
                       l_flow_end=res['l_flow_last'],
                       t_end=res['t_final'],
                       tau_y=par['tau_y'], rho0=par['rho0'], h=par['h'],
                       dx=par['dx'], eta_p=par['eta_p'],
                       gamma_c=par['regularisation']['critical_shear_rate']),
                  f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dt', type=float, nargs='+',
                    default=[2e-3, 1e-3, 5e-4, 2.5e-4, 2e-4, 1.5e-4, 1e-4])
    ap.add_argument('--t0', type=float, default=2.9)
    ap.add_argument('--window', type=float, default=0.1)
    ap.add_argument('--variant-dt', type=float, default=1e-3)
    ap.add_argument('--load-dt', type=float, nargs='*', default=[2e-3, 5e-4])
    ap.add_argument('--one', type=float, help=argparse.SUPPRESS)
    ap.add_argument('--out', help=argparse.SUPPRESS)
    a, extra = ap.parse_known_args()
    if a.one is not None:
        return one(a.one, a.t0, a.window, a.out, extra)
    tmp = tempfile.mkdtemp(prefix='isph_increments_')
    runs = [(dt, []) for dt in a.dt] + [
        (a.variant_dt, v) for v in (['--tau-y', '75'], ['--tau-y', '300'],
                                    ['--dx', '0.0125'])] + [
        (dt, ['--no-viscous-pressure']) for dt in a.load_dt]
    rows = []
    for k, (dt, opts) in enumerate(runs):
        out = os.path.join(tmp, 'r%d.json' % k)
        print('$ isph-bingham run l_flow --timestep %g --tf %g %s (with the '
              'hooks of %s)' % (dt, a.t0 + a.window, ' '.join(opts),
                                os.path.basename(__file__)), flush=True)
        p = subprocess.run([sys.executable, __file__, '--one', repr(dt),
                            '--out', out, '--t0', repr(a.t0), '--window',
                            repr(a.window)] + opts, capture_output=True,
                           text=True)
        if p.returncode:
            raise RuntimeError('dt %g %s failed: %s' % (
                dt, opts, p.stderr[-500:]))
        with open(out) as f:
            d = json.load(f)
        s = np.array(d['samples'])            # (samples, field, percentile)
        mean = s.mean(axis=0)
        alt = np.array(d['alternation']).reshape(-1, 5)
        flips = alt[:, 4] > 0
        scale = dt * d['tau_y'] / (d['rho0'] * d['h'] ** 2)
        rows.append(dict(dt=dt, options=' '.join(opts), samples=len(s),
                         every=d['every'], tau_y=d['tau_y'], h=d['h'],
                         dx=d['dx'], rho0=d['rho0'], scale=scale,
                         gamma_c=d['gamma_c'],
                         l_flow_end=d['l_flow_end'], t_end=d['t_end'],
                         alternation=dict(
                             steps=len(alt),
                             steps_with_flips=int(flips.sum()),
                             dp_over_p_flips=median_or_none(alt[flips, 3]),
                             dp_over_p_no_flips=median_or_none(
                                 alt[~flips, 3]),
                             **{k: median_or_none(alt[:, c]) for c, k in
                                enumerate(('corr_du', 'corr_dp',
                                           'du_over_u', 'dp_over_p',
                                           'flips'))}), **{
                             name: dict(zip(('p10', 'p50', 'p90'),
                                            mean[k].tolist()))
                             for k, name in enumerate(FIELDS + (
                                 DIVERGENCE,))}))
        r = rows[-1]
        r['ratio'] = r['projection increment']['p50'] / scale
        # the viscous diffusion number of a step at the median strain rate's
        # viscosity, eta_p + tau_y / sqrt(Pi)
        eta = d['eta_p'] + d['tau_y'] / r['u^n']['p50']
        r['diffusion_number'] = dt * eta / (d['rho0'] * d['h'] ** 2)
        # the step at which what the projection adds would fall to gamma_c
        r['dt_at_gamma_c'] = dt * r['gamma_c'] / \
            r['projection increment']['p50']
    sweep = [r for r in rows if not r['options']]
    dts = np.array([r['dt'] for r in sweep])
    slopes = {name: float(np.polyfit(np.log(dts), np.log(
        [r[name]['p50'] for r in sweep]), 1)[0]) for name in FIELDS}
    command = ' '.join(['python benchmarks/step_increments.py'] +
                       sys.argv[1:])
    write_result('step_increments', dict(
        rows=rows, t0=a.t0, window=a.window, fields=list(FIELDS),
        slopes_p50=slopes), command=command)
    plot(sweep)


def plot(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    dts = [1000 * r['dt'] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, mark in zip(FIELDS, 'osd^'):
        ax.loglog(dts, [r[name]['p50'] for r in rows], '-' + mark,
                  label=name)
    ax.set_xlabel('dt [ms]')
    ax.set_ylabel('median strain rate [1/s]')
    ax.set_title('L-flow near 3 s: strain rate of u^n and of what one step '
                 'adds', fontsize=9)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, 'step_increments.png')


if __name__ == '__main__':
    main()
