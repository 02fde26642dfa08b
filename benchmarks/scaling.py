"""Scaling on one machine: memory and time per step, by part, against N.

    python benchmarks/scaling.py [--dim 2 3] [--sizes 1e3 3e3 ... 1e6]
                                 [--steps 5] [--amg-reuse R]

Runs, for each dimension and each target number of fluid particles N:

- 2D: the dam break (`isph-bingham run water_dam_break`, column 1 x 2 m)
  at dx = sqrt(2 / N);
- 3D: the slump flow (`isph-bingham run slump_flow`, the Abrams cone of
  5.50 L on its 900 mm plate, semi-implicit viscous step) at
  dx = (V / N)^(1/3),

for ``--steps`` steps from release, output off but for the first and last
dumps, one run at a time, each in its own process after a small run that
compiles the scene. From each run it records: the particles (fluid and
all), the process's peak resident memory (os.wait4), the time loop
(PySPH's "Run took") and its parts per step from PySPH's profile
(neighbour search, each named equation group, the implicit viscous solve)
with the PPE split into assembly, solver set-up and CG solve (the PPE's
own timers), the PPE unknowns and CG iterations.

The growth of each part is the slope of log(time per step) against
log(N) fitted over the sizes from 1e4 up; N log N has a slope of 1.09
over 1e4-1e6. Memory per particle is given as the peak over all
particles and as the marginal cost, the slope of peak memory against
particles.

Writes benchmarks/results/scaling.json (after every run, so an
interrupted sweep keeps what it measured) and docs/figures/scaling.png.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from common import save_figure, scene_command, write_result

#: volume of the slump cone [m^3]: pi h / 3 (R^2 + R r + r^2)
CONE_VOLUME = np.pi * 0.3 / 3 * (0.1 ** 2 + 0.1 * 0.05 + 0.05 ** 2)
SCENES = {2: 'water_dam_break', 3: 'slump_flow'}
FIT_FROM = 1e4


def spacing(dim, n):
    return float(np.sqrt(2.0 / n)) if dim == 2 else \
        float((CONE_VOLUME / n) ** (1.0 / 3.0))


def run(name, args, out):
    """Run the scene; (returncode, peak RSS in bytes, stderr tail)."""
    cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', name, '-d', out,
           '-q'] + args
    print('$', scene_command(name, args), flush=True)
    with open(os.path.join(out + '.err'), 'w') as err:
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    tail = open(out + '.err').read().strip().splitlines()[-1:] or ['']
    return p.returncode, usage.ru_maxrss * 1024, tail[0]


def parts_per_step(out, res):
    """{part: seconds per step} and the time loop from a run's profile."""
    rows = list(csv.DictReader(open(os.path.join(out, 'profile_info.csv'))))
    top = {r['function']: float(r['time']) for r in rows if r['level'] == '0'}
    groups = {re.sub('^AccelerationEval.', '', r['function']): float(r['time'])
              for r in rows if r['level'] == '1'}
    log = open([os.path.join(out, f) for f in os.listdir(out)
                if f.endswith('.log')][0]).read()
    run_time = float(re.findall(r'Run took: ([0-9.]+)', log)[-1])
    steps = res['monitor']['steps']
    ppe = res['ppe']
    parts = {'neighbour search': top.get('nnps.update', 0.0)}
    parts.update({'group %s' % k: v for k, v in groups.items()})
    parts['PPE assembly'] = ppe['assembly_time']
    parts['PPE set-up'] = ppe['setup_time']
    parts['PPE solve'] = ppe['solve_time']
    parts['PPE rest'] = top.get('ppe_solve', 0.0) - sum(
        ppe[k] for k in ('assembly_time', 'setup_time', 'solve_time'))
    if 'viscous_solve' in top:
        parts['implicit viscous solve'] = top['viscous_solve']
    parts['rest'] = run_time - sum(v for k, v in parts.items())
    return {k: v / steps for k, v in parts.items()}, run_time


def slope(n, t, smallest=FIT_FROM):
    """Slope of log t against log n over the n >= ``smallest``."""
    n, t = np.asarray(n, float), np.asarray(t, float)
    m = (n >= smallest) & (t > 0)
    if m.sum() < 2:
        return None
    return float(np.polyfit(np.log(n[m]), np.log(t[m]), 1)[0])


def amg_growth(rows, dim):
    """{part: slope} over the runs of ``dim`` whose PPE was solved by
    AMG (the largest: below 5e4 unknowns auto takes MDIC-CG, whose set-up
    is almost free, so a fit across the switch overstates the PPE's
    growth)."""
    rs = [r for r in rows if r['dim'] == dim and r['ok'] and
          r['ppe_solver'] == 'amg']
    n = [r['particles'] for r in rs]
    if len(rs) < 2:
        return {}, n
    out = {k: slope(n, [r['ms_per_step'].get(k, 0.0) for r in rs], 0)
           for k in sorted({k for r in rs for k in r['ms_per_step']})}
    out['total'] = slope(n, [r['ms_total'] for r in rs], 0)
    return out, n


def summarise(rows):
    out = {}
    for dim in sorted({r['dim'] for r in rows}):
        rs = [r for r in rows if r['dim'] == dim and r['ok']]
        if not rs:
            continue
        n = [r['particles'] for r in rs]
        names = sorted({k for r in rs for k in r['ms_per_step']})
        growth = {k: slope(n, [r['ms_per_step'].get(k, 0.0) for r in rs])
                  for k in names}
        growth['total'] = slope(n, [r['ms_total'] for r in rs])
        mem = np.asarray([r['peak_memory'] for r in rs], float)
        marginal = float(np.polyfit(n, mem, 1)[0]) if len(rs) > 1 else None
        out[str(dim)] = dict(
            growth_exponent=growth, marginal_bytes_per_particle=marginal,
            largest=max(n), iterations=[r['ppe_iterations'] for r in rs])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dim', type=int, nargs='+', default=[2, 3])
    ap.add_argument('--sizes', type=float, nargs='+',
                    default=[1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6])
    ap.add_argument('--steps', type=int, default=5)
    ap.add_argument('--amg-reuse', type=int, default=None,
                    help='pass --amg-reuse R to every run (default: the '
                    'scheme default)')
    ap.add_argument('--label', default='')
    ap.add_argument('--keep-other-dims', action='store_true',
                    help='keep the rows of the dimensions not run from the '
                    'existing JSON (their provenance is kept beside)')
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_scaling_')
    extra = [] if a.amg_reuse is None else ['--amg-reuse', str(a.amg_reuse)]
    rows, kept = [], {}
    name_out = 'scaling' + ('_' + a.label if a.label else '')
    if a.keep_other_dims:
        from common import read_result
        old = read_result(name_out) or {}
        rows = [r for r in old.get('rows', []) if r['dim'] not in a.dim]
        kept = dict(old.get('kept_rows_provenance') or {})
        for dim in sorted({r['dim'] for r in rows}):
            kept.setdefault(str(dim), old.get('provenance'))
    for dim in a.dim:
        name = SCENES[dim]
        base = ['--no-vtk', '--pfreq', '1000000'] + extra
        out = os.path.join(tmp, '%dd_compile' % dim)
        run(name, base + ['--max-steps', '1'], out)
        for n in a.sizes:
            dx = spacing(dim, n)
            args = ['--dx', '%.6g' % dx, '--max-steps', str(a.steps)] + base
            out = os.path.join(tmp, '%dd_%d' % (dim, n))
            rc, rss, tail = run(name, args, out)
            row = dict(dim=dim, scene=name, target=n, dx=dx, ok=rc == 0,
                       command=scene_command(name, args),
                       peak_memory=rss)
            if rc != 0:
                row['error'] = tail
                print('  failed:', tail, flush=True)
            else:
                res = json.load(open(os.path.join(out, 'results.json')))
                parts, run_time = parts_per_step(out, res)
                row.update(
                    fluid=res['n_fluid'],
                    particles=sum(res['particles'].values()),
                    steps=res['monitor']['steps'], run_time=run_time,
                    ms_per_step={k: 1e3 * v for k, v in parts.items()},
                    ms_total=1e3 * run_time / res['monitor']['steps'],
                    ppe_unknowns=res['ppe']['unknowns_mean'],
                    ppe_iterations=res['ppe']['iterations_mean'],
                    ppe_solver=res['ppe']['solver_used_last'],
                    viscous=res.get('viscous', {}))
                row['us_per_particle_step'] = 1e3 * row['ms_total'] / \
                    row['particles']
                row['bytes_per_particle'] = rss / row['particles']
                print('  %d particles (%d fluid): %.1f ms/step, %.2f us per '
                      'particle-step, peak %.2f GB' % (
                          row['particles'], row['fluid'], row['ms_total'],
                          row['us_per_particle_step'], rss / 1e9),
                      flush=True)
            rows.append(row)
            rows.sort(key=lambda r: (r['dim'], r['target']))
            write_result(name_out, dict(rows=rows, summary=summarise(rows),
                                        steps=a.steps,
                                        kept_rows_provenance=kept or None))
    plot(rows, name_out)


def plot(rows, name_out):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    dims = sorted({r['dim'] for r in rows})
    fig, axes = plt.subplots(2, len(dims), figsize=(6 * len(dims), 8),
                             squeeze=False)
    for j, dim in enumerate(dims):
        rs = [r for r in rows if r['dim'] == dim and r['ok']]
        if not rs:
            continue
        n = np.array([r['particles'] for r in rs], float)
        ax = axes[0, j]
        names = sorted({k for r in rs for k in r['ms_per_step']},
                       key=lambda k: -rs[-1]['ms_per_step'].get(k, 0.0))
        for k in names[:8]:
            ax.loglog(n, [max(r['ms_per_step'].get(k, 0.0), 1e-3)
                          for r in rs], 'o-', ms=3, label=k)
        ax.loglog(n, [r['ms_total'] for r in rs], 'k-', lw=2, label='total')
        ax.loglog(n, rs[-1]['ms_total'] * n / n[-1], 'k:', lw=1,
                  label='slope 1')
        ax.set_xlabel('particles (fluid and solid)')
        ax.set_ylabel('ms per step')
        ax.set_title('%dD, %s' % (dim, rs[0]['scene']), fontsize=10)
        ax.legend(fontsize=6)
        bx = axes[1, j]
        bx.semilogx(n, [r['bytes_per_particle'] / 1e3 for r in rs], 'o-',
                    label='peak memory / particles [kB]')
        bx.semilogx(n, [r['ppe_iterations'] for r in rs], 's-',
                    label='PPE CG iterations')
        bx.semilogx(n, [r['us_per_particle_step'] for r in rs], '^-',
                    label='us per particle and step')
        bx.set_xlabel('particles (fluid and solid)')
        bx.set_ylim(bottom=0)
        bx.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, name_out + '.png')


if __name__ == '__main__':
    main()
