"""Stability map: time step against viscosity contrast, where methods fail.

For the Bingham collapse and the L-flow, every cell (fixed time step dt,
beta) is one run to --tf of
  - ours with the explicit viscous step (the paper's),
  - ours with the semi-implicit viscous step,
  - PySPH's WCSPH and EDAC with a Newtonian viscosity equal to the
    bi-viscosity eta_0 = eta_p (1 + 1/(2 beta)) of the cell
    (benchmarks/pysph_peer.py; PySPH has no yield-stress viscosity),
all at a fixed dt (--no-adaptive-timestep; ours also with --no-dt-check,
which lets a dt above the explicit viscous or CFL limit run instead of
being refused). A run has failed on a NaN, a particle out of the domain,
a PPE that does not converge, or a volume (number-density) error above
5 % at any step.

Writes benchmarks/results/stability_map.json and
docs/figures/stability_map.png (one panel per scene and method: stable
cells o, failed x; lines: the explicit viscous limit 0.125 rho dx^2 / eta_0
and the CFL limit h / U of the scene's velocity scale U).

    python benchmarks/stability_map.py [--scenes bingham_collapse l_flow]
        [--jobs 2]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
from common import scene as configured, write_result  # noqa: E402

RES = os.path.join(HERE, 'results')
FIG = os.path.join(ROOT, 'docs', 'figures')
VOLUME_LIMIT = 0.05
METHODS = ('explicit', 'implicit', 'wcsph', 'edac')
SCENES = {
    'bingham_collapse': dict(tf=0.2, dts=[3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2],
                             betas=[0.5, 0.1, 0.01, 0.001],
                             args=['--dx', '0.005']),
    'l_flow': dict(tf=0.1, dts=[3e-5, 1e-4, 3e-4, 1e-3, 3e-3],
                   betas=[0.5, 0.1, 0.01], args=['--tracers', '0']),
}


def material(scene, beta=None):
    """The scene's material, dx and velocity scale, read from the scene
    (with --beta BETA and the viscous step explicit, for its limit)."""
    sc = SCENES[scene]
    extra = [] if beta is None else ['--beta', str(beta), '--viscous-step',
                                     'explicit', '--no-dt-check']
    app = configured(scene, sc['args'] + extra)
    s = app.scheme
    return dict(tau_y=s.tau_y, eta_p=s.eta_p, rho0=s.rho0, dx=s.dx, h=s.h,
                U=app.velocity_scale(), eta_max=s.eta_max,
                viscous_dt_limit=s.viscous_dt_limit())


def cell(scene, method, beta, dt, tmp):
    sc = SCENES[scene]
    out = os.path.join(tmp, '%s_%s_%g_%g' % (scene, method, beta, dt))
    common = ['--timestep', str(dt), '--no-adaptive-timestep', '--tf',
              str(sc['tf']), '-d', out, '-q']
    row = dict(scene=scene, method=method, beta=beta, dt=dt,
               eta_0=float(material(scene, beta)['eta_max']))
    if method in ('explicit', 'implicit'):
        cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', scene,
               '--beta', str(beta), '--viscous-step', method, '--no-dt-check',
               '--no-vtk', '--pfreq', '100000000'] + sc['args'] + common
    else:
        cmd = [sys.executable, os.path.join(HERE, 'pysph_peer.py'),
               '--scene', scene, '--scheme', method, '--eta',
               str(row['eta_0']), '--scene-args=' + ' '.join(sc['args']),
               '--disable-output'] + common
    p = subprocess.run(cmd, capture_output=True, text=True)
    err = p.stderr.strip().splitlines()
    row['command'] = ' '.join(cmd[1:])
    if method in ('explicit', 'implicit'):
        path = os.path.join(out, 'results.json')
        if p.returncode != 0:
            row.update(failed=True, reason=(err[-1] if err else
                                            'exit %d' % p.returncode))
            row['reason'] = row['reason'].replace('error: ', '')
        elif os.path.exists(path):
            mon = json.load(open(path)).get('monitor', {})
            vol = mon.get('volume_error_max', 0.0)
            row.update(volume_error_max=vol, steps=mon.get('steps'),
                       u_max=mon.get('u_max'), failed=vol > VOLUME_LIMIT,
                       reason=('volume error %.1f %%' % (100 * vol)
                               if vol > VOLUME_LIMIT else None))
        else:
            row.update(failed=True, reason='no results.json')
    else:
        path = os.path.join(out, 'peer.json')
        if p.returncode != 0 or not os.path.exists(path):
            row.update(failed=True, reason=(err[-1] if err else
                                            'exit %d' % p.returncode))
        else:
            r = json.load(open(path))
            row.update(failed=r['failed'], reason=r['reason'],
                       volume_error_max=r['volume_error_max'],
                       steps=r['steps'], c0=r['c0'])
    tag = 'FAILED (%s)' % row['reason'] if row['failed'] else 'stable'
    print('%s %s beta=%g dt=%g: %s' % (scene, method, beta, dt, tag),
          flush=True)
    return row


def limits(scene, beta):
    m = material(scene, beta)
    # the peers' acoustic limit: 0.25 h / c0 with c0 = 10 U (pysph_peer.py)
    return (float(m['viscous_dt_limit']), float(m['h'] / m['U']),
            float(0.25 * m['h'] / (10 * m['U'])))


def boundary(rows, scene, method):
    """Per beta: the largest stable dt below the smallest failed one."""
    out = {}
    for beta in SCENES[scene]['betas']:
        rr = sorted((r['dt'], r['failed']) for r in rows if r['scene'] == scene
                    and r['method'] == method and r['beta'] == beta)
        first_fail = next((dt for dt, f in rr if f), None)
        stable = [dt for dt, f in rr if not f and
                  (first_fail is None or dt < first_fail)]
        out[str(beta)] = dict(largest_stable_dt=max(stable) if stable else None,
                              smallest_failed_dt=first_fail)
    return out


def plot(rows, scenes, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(scenes), len(METHODS),
                             figsize=(4 * len(METHODS), 3.6 * len(scenes)),
                             squeeze=False)
    for i, scene in enumerate(scenes):
        sc = SCENES[scene]
        b = np.array(sc['betas'])
        bb = np.logspace(np.log10(b.min()) - 0.3, np.log10(b.max()) + 0.3, 50)
        for j, method in enumerate(METHODS):
            ax = axes[i, j]
            for r in rows:
                if r['scene'] != scene or r['method'] != method:
                    continue
                ax.plot(r['dt'], r['beta'], 'rx' if r['failed'] else 'go',
                        ms=8, mew=2)
            ax.plot([limits(scene, x)[0] for x in bb], bb, 'b--', lw=1,
                    label='explicit viscous limit')
            ax.axvline(limits(scene, 0.5)[1], color='k', ls=':', lw=1,
                       label='CFL h / U')
            if method in ('wcsph', 'edac'):
                ax.axvline(limits(scene, 0.5)[2], color='m', ls='-.', lw=1,
                           label='acoustic 0.25 h / c0')
            ax.set_xscale('log')
            ax.set_yscale('log')
            ax.set_xlim(min(sc['dts']) / 2, max(sc['dts']) * 2)
            ax.set_ylim(bb.min(), bb.max())
            ax.set_title('%s: %s' % (scene, method), fontsize=9)
            ax.set_xlabel('dt [s]')
            ax.set_ylabel('beta')
            ax.legend(fontsize=6, loc='lower left')
    fig.suptitle('stable (o) and failed (x) runs; beta -> eta_0 = '
                 'eta_p (1 + 1/(2 beta)); peers Newtonian at eta_0')
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenes', nargs='+', default=list(SCENES))
    ap.add_argument('--methods', nargs='+', default=list(METHODS))
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_stability_')
    todo = [(s, m, b, dt) for s in a.scenes for m in a.methods
            for b in SCENES[s]['betas'] for dt in SCENES[s]['dts']]
    with ThreadPoolExecutor(a.jobs) as ex:
        rows = list(ex.map(lambda c: cell(*c, tmp), todo))
    summary = {s: {m: boundary(rows, s, m) for m in a.methods}
               for s in a.scenes}
    lim = {s: {str(b): dict(zip(('explicit_viscous', 'cfl', 'acoustic'),
                                limits(s, b))) for b in SCENES[s]['betas']}
           for s in a.scenes}
    res = dict(volume_limit=VOLUME_LIMIT, rows=rows, boundary=summary,
               limits=lim, scenes={s: dict(SCENES[s], **material(s))
                                   for s in a.scenes})
    write_result('stability_map', json.loads(json.dumps(res, default=float)))
    plot(rows, a.scenes, os.path.join(FIG, 'stability_map.png'))
    print(json.dumps(summary, indent=2))


if __name__ == '__main__':
    main()
