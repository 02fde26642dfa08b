"""Bingham scenes: error against cost across dx and beta, explicit against
semi-implicit viscosity.

Poiseuille channel (steady state at 5 s, or 10 s for beta < 0.5), H/dx =
10, 20, 40, beta = 0.5, 0.1, 0.01, semi-implicit; the paper's explicit step
where its time-step limit 0.125 rho dx^2 / eta_0 leaves a run of at most
--max-explicit-steps steps (the others are listed with the steps they
would need). Error: L2 of u - u_exact(bi-viscosity) relative to the
centre-line speed. Column collapse with the stiff plug (defaults, beta =
2e-4, semi-implicit) at dx = 10, 5 and 2.5 mm, run to the stop
(--until-stop): runout error against lubrication theory.

Cost is the run time of the time loop from PySPH's info file (serial,
--no-vtk, one dump at the end), one run at a time.

Writes benchmarks/results/bingham_cost.json and docs/figures/bingham_cost.png.

    python benchmarks/bingham_cost.py [--quick]
"""
import argparse
import json
import os
import tempfile

import numpy as np

from common import FIGURES as FIG, run_scene, scene, scene_command, \
    write_result


def run(name, args, tmp, label):
    r, _ = run_scene(name, args + ['--no-vtk', '--pfreq', '100000000'],
                     os.path.join(tmp, label))
    r['command'] = scene_command(name, args)
    return r


def poiseuille(tmp, quick, max_explicit):
    rows = []
    H = scene('bingham_poiseuille').H        # the scene's half-width
    for nh in ([10, 20] if quick else [10, 20, 40]):
        dx = H / nh
        for beta in ([0.5] if quick else [0.5, 0.1, 0.01]):
            tf = 5.0 if beta >= 0.5 else 10.0
            base = ['--dx', str(dx), '--beta', str(beta), '--tf', str(tf)]
            for step in ('implicit', 'explicit'):
                row = dict(scene='bingham_poiseuille', H_over_dx=nh, dx=dx,
                           beta=beta, viscous_step=step, tf=tf)
                args = base + ['--viscous-step', step]
                if step == 'explicit':
                    lim = scene('bingham_poiseuille', args).scheme.\
                        viscous_dt_limit()
                    dt = 0.95 * lim
                    need = int(np.ceil(tf / dt))
                    row.update(dt=dt, steps_needed=need)
                    if need > max_explicit:
                        row['skipped'] = ('needs %d steps (dt <= %.2g s)'
                                          % (need, lim))
                        rows.append(row)
                        continue
                    args += ['--timestep', '%.6g' % dt]
                r = run('bingham_poiseuille', args, tmp,
                        'p_%d_%g_%s' % (nh, beta, step))
                row.update(command=r['command'], steps=r['steps'],
                           run_time=r['monitor'].get('run_time'),
                           error=r['profile_error_biviscosity'],
                           error_bingham=r['profile_error_bingham'],
                           yield_surface_error_over_dx=r[
                               'yield_surface_error_over_dx'])
                rows.append(row)
                print(json.dumps(row), flush=True)
    return rows


def collapse(tmp, quick):
    rows = []
    for dx in ([0.01, 0.005] if quick else [0.01, 0.005, 0.0025]):
        r = run('bingham_collapse', ['--dx', str(dx), '--until-stop'], tmp,
                'c_%g' % dx)
        row = dict(scene='bingham_collapse', dx=dx,
                   beta=r['parameters']['beta'],
                   viscous_step='implicit', command=r['command'],
                   steps=r['monitor']['steps'],
                   run_time=r['monitor'].get('run_time'),
                   error=abs(r['runout_error']), runout_error=r['runout_error'],
                   stopped=r['stopped'], stop_time=r['stop_time'])
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def plot(rows, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for beta in sorted({r['beta'] for r in rows if r['scene'] ==
                        'bingham_poiseuille'}, reverse=True):
        for step, ls in (('implicit', '-o'), ('explicit', '--s')):
            pts = sorted((r['run_time'], r['error'], r['H_over_dx'])
                         for r in rows if r['scene'] == 'bingham_poiseuille'
                         and r['beta'] == beta and r['viscous_step'] == step
                         and 'error' in r)
            if not pts:
                continue
            t, e, n = zip(*pts)
            ax[0].loglog(t, e, ls, label='beta %g, %s' % (beta, step))
            for ti, ei, ni in pts:
                ax[0].annotate('H/dx %d' % ni, (ti, ei), fontsize=6,
                               xytext=(3, 3), textcoords='offset points')
    ax[0].axhline(0.02, color='r', ls=':', label='2 % target')
    ax[0].set_xlabel('run time [s]')
    ax[0].set_ylabel('L2 error vs exact bi-viscosity profile')
    ax[0].set_title('Bingham Poiseuille', fontsize=10)
    pts = sorted((r['run_time'], r['error'], r['dx']) for r in rows
                 if r['scene'] == 'bingham_collapse')
    if pts:
        t, e, d = zip(*pts)
        ax[1].loglog(t, e, '-o', label='stiff plug, semi-implicit')
        for ti, ei, di in pts:
            ax[1].annotate('dx %g mm' % (1000 * di), (ti, ei), fontsize=7,
                           xytext=(3, 3), textcoords='offset points')
    ax[1].axhline(0.10, color='r', ls=':', label='10 % target')
    ax[1].set_xlabel('run time to the stop [s]')
    ax[1].set_ylabel('|runout / x_N - 1|')
    ax[1].set_title('Bingham collapse (arrest)', fontsize=10)
    for a in ax:
        a.grid(alpha=0.3, which='both')
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--quick', action='store_true')
    ap.add_argument('--max-explicit-steps', type=int, default=60000)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_bcost_')
    rows = poiseuille(tmp, a.quick, a.max_explicit_steps) + collapse(tmp, a.quick)
    write_result('bingham_cost', dict(rows=rows))
    plot(rows, os.path.join(FIG, 'bingham_cost.png'))


if __name__ == '__main__':
    main()
