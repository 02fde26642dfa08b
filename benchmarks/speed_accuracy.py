"""Dam break: our scheme against PySPH's own, speed against accuracy.

Runs isph_bingham's dam break (its default, with the paper's two-pass
stress operator instead of the one-pass Newtonian Laplacian, and without a
viscous term) and
PySPH's dam_break_2d with WCSPH, EDAC, IISPH, SISPH and ISPH, each at
dx = 0.06, 0.03, 0.02 (L = 1) to the same physical time t = 0.64 s
(T = t sqrt(2g/L) = 2.83), one run at a time, serial. The peers run through
benchmarks/pysph_dam_break.py, which gives them h = 1.3 dx and m = rho dx^2
at every dx and the time step their example intends (PySPH's example keeps
h and m at their dx = 0.03 values and SISPH at dt = 1e-3 s). Each peer
that runs is timed with PySPH's default neighbour search and with its
neighbour cache (--cache-nnps, our default), and keeps the faster. A run
that takes under 5 s is repeated, and its time is the median of 5; one
under 20 s, the median of 3.

Per run: wall time of the time loop (compilation and set-up excluded, the
same clock for every scheme), steps, mean dt, microseconds per fluid
particle per step, and the RMS front error (Z/L for T <= 2.8) against
Martin & Moyce (1952) and against the converged front (PySPH EDAC at
dx = 0.0125, isph_bingham/data). A run has failed when it stops with an
error or its fluid ends more than 2 dx below the floor (through the wall).

Writes benchmarks/results/speed_accuracy.json and
docs/figures/speed_accuracy.png (front error against wall time, one line
per scheme).

    python benchmarks/speed_accuracy.py [--dx 0.06 0.03 0.02] [--schemes ...]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
from isph_bingham.observables import experiment, rms_difference  # noqa: E402
from common import write_result  # noqa: E402

RES = os.path.join(HERE, 'results')
FIG = os.path.join(ROOT, 'docs', 'figures')
TF = 0.64
QUICK, REPEAT = 5.0, 5     # runs under QUICK s: median of REPEAT runs
MID, MID_REPEAT = 20.0, 3  # runs under MID s: median of MID_REPEAT runs
OURS = {'isph_bingham': [],
        'isph_bingham_stress': ['--viscous-operator', 'stress'],
        'isph_bingham_inviscid': ['--viscous-step', 'none']}
PEERS = ('wcsph', 'edac', 'iisph', 'sisph', 'isph')


def run(cmd, out, dumps=False):
    cmd = [sys.executable] + cmd + ['-d', out, '-q', '--tf', str(TF)] + (
        ['--pfreq', '500'] if dumps else ['--disable-output'])
    print('$', ' '.join(cmd[1:]), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    err = p.stderr.strip().splitlines()
    return cmd, p.returncode, (err[-1] if err else '')


def one(scheme, dx, tmp, ref, mm):
    """One cell of the table. A peer that runs is run with PySPH's default
    neighbour search and with its neighbour cache (``--cache-nnps``, which
    isph_bingham uses by default), and the faster of the two is its row
    (the other time is kept in the row)."""
    row = timed(scheme, dx, tmp, ref, mm)
    if scheme in OURS or row['failed']:
        return row
    cached = timed(scheme, dx, tmp, ref, mm, ['--cache-nnps'])
    times = dict(wall_time_default_nnps=row['wall_time'],
                 wall_time_cache_nnps=cached.get('wall_time'))
    if not cached['failed'] and cached['wall_time'] < row['wall_time']:
        row = cached
    row.update(times, nnps_cache=row is cached)
    return row


def timed(scheme, dx, tmp, ref, mm, extra=()):
    """A run; one that takes under QUICK seconds is repeated to REPEAT runs,
    one under MID seconds to MID_REPEAT runs, and its wall time is the
    median (short runs on a shared machine scatter by tens of per cent, runs
    of several seconds by about 10 %)."""
    row = one_run(scheme, dx, tmp, ref, mm, extra)
    if row['failed'] or row['wall_time'] >= MID:
        return row
    repeat = REPEAT if row['wall_time'] < QUICK else MID_REPEAT
    times = [row['wall_time']] + [
        one_run(scheme, dx, tmp, ref, mm, extra).get('wall_time', np.nan)
        for _ in range(repeat - 1)]
    row.update(wall_times=times, wall_time=float(np.median(times)))
    row['us_per_particle_step'] = 1e6 * row['wall_time'] / (
        row['steps'] * row['n_fluid'])
    return row


def crash_diagnosis(cmd, out, rc):
    """A PySPH run killed by a signal prints nothing useful: run it again
    with a dump every 500 steps and say what its last dump holds."""
    from pysph.solver.utils import get_files, load
    run(cmd, out + '_dumps', dumps=True)
    text = 'killed by signal %d in PySPH%s' % (
        -rc, ' (segmentation fault)' if rc == -11 else '')
    files = get_files(out + '_dumps')
    if not files:
        return text
    d = load(files[-1])
    f, sd = d['arrays']['fluid'], d['solver_data']
    return text + ('; a rerun with --pfreq 500: at its last dump, t = %.3g s '
                   '(step %d), the density is down to %.0f kg/m^3 and %d h '
                   'values are NaN' % (sd['t'], sd['count'], np.nanmin(f.rho),
                                       int(np.isnan(f.h).sum())))


def one_run(scheme, dx, tmp, ref, mm, extra=()):
    out = os.path.join(tmp, '%s_%g%s' % (scheme, dx, '_'.join(extra)))
    if scheme in OURS:
        cmd = ['-m', 'isph_bingham.cli', 'run', 'water_dam_break', '--dx', str(dx)] \
            + OURS[scheme]
        cmd, rc, err = run(cmd, out)
        path = os.path.join(out, 'results.json')
    else:
        cmd = [os.path.join(HERE, 'pysph_dam_break.py'), '--scheme', scheme,
               '--dx', str(dx)] + list(extra)
        cmd, rc, err = run(cmd, out)
        path = os.path.join(out, 'front.json')
    row = dict(scheme=scheme, dx=dx, command=' '.join(cmd[1:-6]))
    if rc < 0 and scheme not in OURS:
        row.update(failed=True, reason=crash_diagnosis(cmd[1:-6], out, rc))
        return row
    if rc != 0 or not os.path.exists(path):
        row.update(failed=True, reason=err or 'exit %d' % rc)
        return row
    r = json.load(open(path))
    T, Z = np.array(r['T']), np.array(r['Z_over_L'])
    row.update(n_fluid=r['n_fluid'], steps=r['steps'], dt_mean=r['dt_mean'],
               wall_time=r['wall_time'],
               us_per_particle_step=1e6 * r['wall_time'] /
               (r['steps'] * r['n_fluid']),
               T_max=float(T.max()),
               front_rms_vs_martin_moyce=rms_difference(T, Z, *mm),
               front_rms_vs_reference=rms_difference(T, Z, ref['T'],
                                                     ref['Z_over_L']))
    # ours stop with an error on any particle out of the domain; the
    # peers report how many fluid particles ended 2 dx or more into or
    # through a wall
    row['n_outside'] = n_out = r.get('n_outside', 0)
    row['failed'] = False
    if Z.max() > 4.0:
        row.update(failed=True, reason='front beyond the far wall of the tank '
                   '(Z/L = %.1f): particles thrown out' % Z.max())
    elif n_out > 0.01 * r['n_fluid']:
        row.update(failed=True, reason='%d of %d fluid particles through the '
                   'walls (lowest at y = %.2f m)' % (n_out, r['n_fluid'],
                                                    r['fluid_y_min']))
    return row


def ratios(rows, dxs):
    """Per dx: our wall time against the fastest peer whose front error
    (vs the converged front) is no better than ours; and, on the chart, the
    time each peer needs to reach our error (log-log interpolation
    between its resolutions) over ours."""
    out = {}
    ok = [r for r in rows if not r['failed']]
    for dx in dxs:
        mine = [r for r in ok if r['scheme'] == 'isph_bingham' and r['dx'] == dx]
        if not mine:
            continue
        m = mine[0]
        worse = [r for r in ok if r['scheme'] in PEERS and r['dx'] == dx and
                 r['front_rms_vs_reference'] >= m['front_rms_vs_reference']]
        entry = dict(ours_wall_time=m['wall_time'],
                     ours_error=m['front_rms_vs_reference'])
        if worse:
            f = min(worse, key=lambda r: r['wall_time'])
            entry.update(fastest_no_better_peer=f['scheme'],
                         peer_wall_time=f['wall_time'],
                         peer_error=f['front_rms_vs_reference'],
                         ratio=f['wall_time'] / m['wall_time'])
        eq = {}
        for s in PEERS:
            pts = sorted((r['front_rms_vs_reference'], r['wall_time'])
                         for r in ok if r['scheme'] == s)
            e = np.log([p[0] for p in pts]) if pts else []
            if len(pts) >= 2 and e.min() <= np.log(m['front_rms_vs_reference']) <= e.max():
                tt = np.log([p[1] for p in pts])
                t_eq = float(np.exp(np.interp(np.log(m['front_rms_vs_reference']),
                                              e, tt)))
                eq[s] = dict(wall_time_at_our_error=t_eq,
                             ratio=t_eq / m['wall_time'])
            elif pts and e.min() > np.log(m['front_rms_vs_reference']):
                eq[s] = dict(never_reached=True,
                             best_error=float(np.exp(e.min())))
        entry['at_equal_error'] = eq
        out[str(dx)] = entry
    return out


def plot(rows, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.4))
    names = list(OURS) + list(PEERS)
    marks = dict(zip(names, 'o<^sDvP*'))
    for ax, key, title in zip(axes, ('front_rms_vs_reference',
                                     'front_rms_vs_martin_moyce'),
                              ('against the converged front (EDAC dx 0.0125)',
                               'against Martin & Moyce (1952)')):
        for s in names:
            pts = sorted((r['wall_time'], r[key], r['dx']) for r in rows
                         if r['scheme'] == s and not r['failed'])
            if not pts:
                continue
            t, e, d = zip(*pts)
            line, = ax.loglog(t, e, '-' + marks[s], label=s,
                              lw=2 if s in OURS else 1)
            for r in rows:     # hollow: some particles leaked into a wall
                if r['scheme'] == s and not r['failed'] and r.get('n_outside'):
                    ax.plot(r['wall_time'], r[key], marks[s], ms=12,
                            mfc='none', color=line.get_color())
            for ti, ei, di in pts:
                ax.annotate('%g' % di, (ti, ei), fontsize=7,
                            textcoords='offset points', xytext=(3, 3))
        ax.set_xlabel('wall time of the time loop [s] (serial, this machine)')
        ax.set_ylabel('RMS front error in Z/L (T <= 2.8)')
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which='both')
    failed = sorted({r['scheme'] for r in rows if r['failed']})
    # below the panels, where it hides no point
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc='lower center', ncol=6,
               title='labels: dx [m]; ringed: particles leaked into a wall'
               + ('; failed: ' + ', '.join(failed) if failed else ''),
               title_fontsize=7)
    fig.suptitle('Dam break to t = %.2f s: speed against accuracy' % TF)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--dx', type=float, nargs='+', default=[0.06, 0.03, 0.02])
    ap.add_argument('--schemes', nargs='+', default=list(OURS) + list(PEERS))
    ap.add_argument('--merge', action='store_true',
                    help='rerun only these cells and replace them in the '
                    'existing JSON (e.g. a run that crashed)')
    a = ap.parse_args()
    if a.schemes == ['plot']:
        d = json.load(open(os.path.join(RES, 'speed_accuracy.json')))
        return plot(d['rows'], os.path.join(FIG, 'speed_accuracy.png'))
    ref = json.load(open(os.path.join(ROOT, 'isph_bingham', 'data',
                                      'dam_break_reference.json')))
    mm = experiment()['martin_moyce']
    tmp = tempfile.mkdtemp(prefix='isph_speed_')
    rows = []
    for dx in a.dx:
        for s in a.schemes:
            rows.append(one(s, dx, tmp, ref, mm))
            print(json.dumps(rows[-1]), flush=True)
    dxs = a.dx
    path = os.path.join(RES, 'speed_accuracy.json')
    if a.merge and os.path.exists(path):
        old = json.load(open(path))['rows']
        new = {(r['scheme'], r['dx']) for r in rows}
        rows = [r for r in old if (r['scheme'], r['dx']) not in new] + rows
        order = {s: k for k, s in enumerate(list(OURS) + list(PEERS))}
        rows.sort(key=lambda r: (-r['dx'], order[r['scheme']]))
        dxs = sorted({r['dx'] for r in rows}, reverse=True)
    res = dict(tf=TF, rows=rows, ratios=ratios(rows, dxs),
               reference=ref['label'])
    write_result('speed_accuracy', res)
    plot(rows, os.path.join(FIG, 'speed_accuracy.png'))
    print(json.dumps(res['ratios'], indent=2))


if __name__ == '__main__':
    main()
