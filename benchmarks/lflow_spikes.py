"""Which particles carry the L-flow's largest speeds once the flow has
slowed: the fastest particle of every step, against the median speed.

    python benchmarks/lflow_spikes.py [--tf 3] [--t0 1] [--dt 2e-3]
        [--dx DX]

Runs the default L-flow (`isph-bingham run l_flow --timestep DT --tf TF
--no-until-stop`) with a hook at the start of every step. From t0 on, a
step whose fastest particle moves faster than 0.2 m/s and eight times the
median speed is a spike; for it the hook records that particle (uid,
position, speed), the fluid particles within 2h of it and the solid ones,
and every 25 steps it keeps every particle's position and neighbours.
Each particle that carries spikes is summarised: its steps, the heights
over which it carried them, its peak speed against the free-fall speed
sqrt(2 g dy) over its drop from the first spike, its fewest fluid and
solid neighbours, and where it was 0.5 and 0.1 s before its first spike,
with its neighbours then. The scene's yield-stress film, tau_y / (rho0 g), the
thickest layer the yield stress holds on a vertical wall, is reported
beside dx. Writes benchmarks/results/lflow_spikes.json; with ``--dx``
(the scene's --dx), lflow_spikes_dxDX.json (DX in mm).
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np
from common import run_here, scene_command, write_result

#: a spike: the fastest particle above this speed [m/s] and this many times
#: the median speed
SPEED, RATIO = 0.2, 8.0
#: the particles' positions are kept every this many steps, and each
#: carrier's is reported this long [s] before its first spike
EVERY, BEFORE = 25, (0.5, 0.1)


def record(tf, t0, dt, out, extra=()):
    """Run the L-flow with the hook; write the spikes to ``out``."""
    from scipy.spatial import cKDTree
    import isph_bingham.integrator as integ
    number = integ.ProjectionIntegrator.number_arrays
    spikes, steps = [], [0]
    # every EVERY steps, each particle's uid, position and neighbours
    snapshots = []

    def step_start(self):
        arrays = self._arrays()
        f = arrays['fluid']
        n = f.get_number_of_particles(real=True)
        steps[0] += 1
        speed = np.hypot(f.u[:n], f.v[:n])
        j = int(np.argmax(speed))
        median = float(np.median(speed))
        X = np.column_stack([f.x[:n], f.y[:n]])
        h = float(f.h[0])
        S = np.concatenate([np.column_stack([
            s.x[:s.get_number_of_particles(real=True)],
            s.y[:s.get_number_of_particles(real=True)]])
            for name, s in arrays.items() if name != 'fluid'])
        if steps[0] % EVERY == 0:
            snapshots.append(dict(
                t=steps[0] * dt, uid=f.uid[:n].tolist(), x=X[:, 0].tolist(),
                y=X[:, 1].tolist(), fluid=[len(k) - 1 for k in cKDTree(
                    X).query_ball_point(X, 2 * h)],
                solid=[len(k) for k in cKDTree(S).query_ball_point(
                    X, 2 * h)]))
        if steps[0] * dt > t0 and speed[j] > SPEED and \
                speed[j] > RATIO * median:
            spikes.append(dict(
                t=steps[0] * dt, uid=int(f.uid[j]), x=float(f.x[j]),
                y=float(f.y[j]), speed=float(speed[j]), median=median,
                surface=bool(f.surf[j] > 0.5),
                fluid_neighbours=len(cKDTree(X).query_ball_point(
                    X[j], 2 * h)) - 1,
                solid_neighbours=len(cKDTree(S).query_ball_point(
                    X[j], 2 * h))))
        return number(self)
    integ.ProjectionIntegrator.number_arrays = step_start
    res = run_here(['l_flow', '--timestep', repr(dt), '--tf', repr(tf),
                    '--no-until-stop', '--no-vtk', '--pfreq', '100000000'] +
                   list(extra))
    par = res['parameters']
    with open(out, 'w') as f:
        json.dump(dict(spikes=spikes, snapshots=snapshots, steps=steps[0],
                       dx=par['dx'],
                       h=par['h'], tau_y=par['tau_y'], rho0=par['rho0'],
                       g=abs(par['gy'])), f)


def before(snapshots, uid, t):
    """The particle ``uid`` in the last snapshot at or before ``t``:
    (t, x, y, fluid neighbours, solid neighbours), or None."""
    kept = [s for s in snapshots if s['t'] <= t + 1e-12]
    if not kept:
        return None
    s = kept[-1]
    k = s['uid'].index(uid)
    return dict(t=s['t'], x=s['x'][k], y=s['y'][k], fluid=s['fluid'][k],
                solid=s['solid'][k])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--tf', type=float, default=3.0)
    ap.add_argument('--t0', type=float, default=1.0)
    ap.add_argument('--dt', type=float, default=2e-3)
    ap.add_argument('--dx', type=float, default=None,
                    help='the scene\'s --dx [m] (default: its own)')
    ap.add_argument('--out', help=argparse.SUPPRESS)
    a = ap.parse_args()
    extra = [] if a.dx is None else ['--dx', repr(a.dx)]
    if a.out:
        return record(a.tf, a.t0, a.dt, a.out, extra)
    out = os.path.join(tempfile.mkdtemp(prefix='isph_spikes_'), 'r.json')
    import subprocess
    subprocess.run([sys.executable, __file__, '--tf', repr(a.tf), '--t0',
                    repr(a.t0), '--dt', repr(a.dt), '--out', out] + extra,
                   check=True)
    with open(out) as f:
        d = json.load(f)
    g = d['g']
    carriers = []
    for uid in sorted({s['uid'] for s in d['spikes']}):
        own = [s for s in d['spikes'] if s['uid'] == uid]
        drop = own[0]['y'] - min(s['y'] for s in own)
        peak = max(own, key=lambda s: s['speed'])
        carriers.append(dict(
            uid=uid, spikes=len(own), t_first=own[0]['t'],
            t_last=own[-1]['t'], x=own[0]['x'], y_first=own[0]['y'],
            y_lowest=min(s['y'] for s in own), peak_speed=peak['speed'],
            # the speed at the first spike plus what free fall adds over
            # the drop since: sqrt(u0^2 + 2 g dy)
            free_fall_speed=float(np.sqrt(own[0]['speed'] ** 2 +
                                          2 * g * drop)),
            fewest_fluid_neighbours=min(s['fluid_neighbours'] for s in own),
            most_solid_neighbours=max(s['solid_neighbours'] for s in own),
            all_on_surface=all(s['surface'] for s in own),
            before=[before(d['snapshots'], uid, own[0]['t'] - b)
                    for b in BEFORE]))
    film = d['tau_y'] / (d['rho0'] * g)
    spiky = len(d['spikes'])
    command = ' '.join(['python benchmarks/lflow_spikes.py'] + sys.argv[1:])
    name = 'lflow_spikes' + ('' if a.dx is None else
                             '_dx%g' % (1000 * a.dx))
    write_result(name, dict(
        run=scene_command('l_flow', ['--timestep', repr(a.dt), '--tf',
                                     repr(a.tf), '--no-until-stop'] + extra),
        t0=a.t0, tf=a.tf, dt=a.dt, speed_threshold=SPEED,
        median_ratio=RATIO, before=list(BEFORE), steps_after_t0=int(round((a.tf - a.t0) / a.dt)),
        spike_steps=spiky, carriers=carriers, dx=d['dx'], h=d['h'],
        yield_film=film, spikes=d['spikes']), command=command)
    for c in carriers:
        print(c)


if __name__ == '__main__':
    main()
