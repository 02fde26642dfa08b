"""Can the time step grow once the L-flow has slowed?

    python benchmarks/lflow_late_dt.py [--jobs 2] [--from 10] [--ceilings ...]

The default L-flow runs at its 2 ms ceiling from start to rest, though the
front moves at a few mm/s for most of that time and the CFL and body-force
limits would allow far larger steps late in the run. This runs the default
L-flow to ``--from`` seconds (10 s: the front at about 5 mm/s), then
continues that state (``--restart-file``) to rest or to --tf at each dt
ceiling of ``--ceilings``; the 2 ms continuation is the default run itself
(a restart reproduces the uninterrupted run to the bit). For each: the
arrested value and its band, whether the stop rule fired, the steps after
the restart and the front's history. Writes
benchmarks/results/lflow_late_dt.json and docs/figures/lflow_late_dt.png;
with ``--from`` other than 10 s, lflow_late_dt_fromT.json and
lflow_late_dt_fromT.png (T the time in s).
"""
import argparse
import glob
import os
import sys
import tempfile

from common import l_flow_at, run_many, run_scene, save_figure, write_result

CEILINGS = (2e-3, 3e-3, 4e-3, 8e-3)
TIMES = (15.0, 20.0, 25.0, 30.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--from', dest='start', type=float, default=10.0,
                    help='the time [s] the larger steps start from')
    ap.add_argument('--ceilings', type=float, nargs='+', default=CEILINGS,
                    help='dt ceilings [s] of the continuations')
    a = ap.parse_args()
    if not a.start > 0:
        ap.error('--from = %r s must be > 0' % a.start)
    if not all(c > 0 for c in a.ceilings):
        ap.error('--ceilings must all be > 0 s')
    name = 'lflow_late_dt' + ('' if a.start == 10.0 else
                              '_from%g' % a.start)
    tmp = tempfile.mkdtemp(prefix='isph_late_dt_')
    base_args = ['--tf', repr(a.start), '--no-until-stop', '--no-vtk',
                 '--pfreq', '1000000']
    base, _ = run_scene('l_flow', base_args, os.path.join(tmp, 'base'))
    # the run's last dump is its state at --tf
    start = sorted(glob.glob(os.path.join(tmp, 'base', 'l_flow_*.npz')))[-1]
    todo = [['--restart-file', start, '--timestep', repr(c), '--no-vtk',
             '--pfreq', '1000000'] for c in a.ceilings]
    runs = run_many('l_flow', todo, tmp, a.jobs)
    rows = []
    for c, args, (r, _) in zip(a.ceilings, todo, runs):
        fr = r['front_tracker']
        rows.append(dict(
            ceiling=c, dt_max=r['monitor']['dt_max'],
            command='isph-bingham run l_flow ' + ' '.join(
                ['--restart-file', 'STATE_AT_%gS' % a.start] + args[2:]),
            l_flow_final=r['l_flow_final'], l_flow_band=r['l_flow_final_band'],
            l_flow_last=r['l_flow_last'], stopped=r['stopped'],
            arrest_law=fr['arrest']['law'] if fr.get('arrest') else None,
            t_final=r['t_final'], steps_total=r['steps'],
            steps_after=r['steps'] - base['steps'],
            run_time=r['monitor']['run_time'],
            l_flow_at=l_flow_at(r, TIMES), escaped=r['escaped'],
            time=[t for t in r['time'] if t >= a.start - 1e-9],
            l_flow=[v for t, v in zip(r['time'], r['l_flow'])
                    if t >= a.start - 1e-9]))
    command = ' '.join(['python benchmarks/lflow_late_dt.py'] + sys.argv[1:])
    write_result(name, dict(
        start=a.start, base_command='isph-bingham run l_flow ' +
        ' '.join(base_args), base_steps=base['steps'],
        l_flow_at_start=base['l_flow_last'], rows=rows, times=list(TIMES)),
        command=command)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in rows:
        ax.plot(r['time'], [1000 * v for v in r['l_flow']],
                label='dt ceiling %g ms after %g s%s' % (
                    1000 * r['ceiling'], a.start,
                    '' if r['stopped'] else ' (not at rest)'))
    ax.set_xlabel('t [s]')
    ax.set_ylabel('L-flow value [mm]')
    ax.set_title('The default L-flow continued from %g s at larger steps'
                 % a.start, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, name + '.png')


if __name__ == '__main__':
    main()
