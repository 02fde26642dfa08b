"""The boundary rows' reference density kept from the start against raised
as the flow covers the wall, on the scenes whose flow covers walls that
were cut at the start.

    python benchmarks/wall_reference.py [--jobs 2]

Each scene with `--wall-reference initial` (the default) and `covered`
(docs/theory.md, "Boundary rows"):

- `water_dam_break` (its defaults): the front's RMS against the converged
  reference front (the scene's own `front_rms_vs_reference`);
- `bingham_collapse` at dx = 10, 5 and 2.5 mm, to rest: the rest position
  against the lubrication runout;
- `l_flow` at dx = 12.5, 8.33 and 6.25 mm, to rest: the rest position,
  when the run ends and its steps, and the load the channel's heap stands
  at on its floor at the end (`load_final`: 1 for a heap that spread
  slowly to rest; observables.heap_load);
- `water_at_rest` (its defaults, 2 s): the largest speed over sqrt(gH),
  where nothing covers a wall that was cut at the start and the two must
  agree;

with, for each, the boundary particles whose reference is below n0 at the
first dump after the start (with the reference kept: those cut at the
start, the particles the choice concerns). Writes
benchmarks/results/wall_reference.json.
"""
import argparse
import os
import tempfile

import numpy as np
from common import dumps, run_many, scene, write_result

REFERENCES = ('initial', 'covered')
COLLAPSE_DX = (0.01, 0.005, 0.0025)
LFLOW_DX = (0.0125, 0.025 / 3, 0.00625)


def cases():
    out = [(dict(scene='water_at_rest'), ['--tf', '2.0']),
           (dict(scene='water_dam_break'), [])]
    out += [(dict(scene='bingham_collapse', dx=dx), ['--dx', repr(dx)])
            for dx in COLLAPSE_DX]
    out += [(dict(scene='l_flow', dx=dx), ['--dx', repr(dx)])
            for dx in LFLOW_DX]
    return [(dict(m, wall_reference=ref),
             args + ['--no-vtk', '--wall-reference', ref])
            for m, args in out for ref in REFERENCES]


def cut_at_start(out, name):
    """(count, smallest / n0) of the boundary particles that recorded a
    reference below n0 at the first evaluation (read from the first dump
    after it; n0 is the largest reference, that of a covered wall)."""
    from pysph.solver.utils import load
    files = dumps(out, name)
    if len(files) < 2:
        return None, None
    b = load(files[1])['arrays']['boundary']
    ref = np.asarray(b.n_ref)
    return (int(np.sum(ref < (1.0 - 1e-9) * ref.max())),
            float(ref.min() / ref.max()))


def load_history(out):
    """[(t, load)] of the L-flow's channel heap at every dump
    (observables.heap_load, as the scene's load_final): whether a heap
    that ends below load 1 got there in the fast early flow (inertia) or
    crept there late."""
    from pysph.solver.utils import load
    app = scene('l_flow')
    hist = []
    for f in dumps(out, 'l_flow')[1:]:
        d = load(f)
        a = d['arrays']['fluid']
        dx = float(np.sqrt(a.m[0] / a.rho[0]))
        v = app.channel_load(a.x, a.y, dx)
        if v is not None:
            hist.append((float(d['solver_data']['t']), v))
    return hist



def summarise(meta, args, r, p, out):
    row = dict(meta, command='isph-bingham run %s %s' % (
        meta['scene'], ' '.join(args)), returncode=p.returncode)
    if p.returncode != 0 or not r:
        row['error'] = (p.stderr or '').strip().splitlines()[-1:] or ['?']
        return row
    mon = r['monitor']
    cut, smallest = cut_at_start(out, meta['scene'])
    row.update(steps=mon['steps'], run_time=mon['run_time'],
               t_final=mon['t_end'], cut_at_start=cut,
               smallest_reference=smallest)
    s = meta['scene']
    if s == 'water_at_rest':
        row.update(u_max_over_sqrt_gH=r['u_max_over_sqrt_gH'],
                   p_rms_error=r['p_rms_error'])
    elif s == 'water_dam_break':
        row.update(front_rms_vs_reference=r['front_rms_vs_reference'])
    elif s == 'bingham_collapse':
        row.update(runout=r['runout'], rest=r['runout_final'],
                   stopped=r['stopped'], reference=r['runout_exact'],
                   error=r['runout_error'])
    else:
        row.update(rest=r['l_flow_final'], band=r['l_flow_final_band'],
                   stopped=r['stopped'], last=r['l_flow_last'],
                   time_to_500=r['time_to_500'], load_final=r['load_final'],
                   load_history=load_history(out),
                   front=[list(r['time']), list(r['l_flow'])])
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = cases()
    tmp = tempfile.mkdtemp(prefix='isph_wallref_')
    rows = []
    # one scene at a time: run_many runs one scene's argument lists
    for name in dict.fromkeys(m['scene'] for m, _ in todo):
        mine = [(m, args) for m, args in todo if m['scene'] == name]
        sub = os.path.join(tmp, name)
        runs = run_many(name, [args for _, args in mine], sub, a.jobs,
                        check=False)
        rows += [summarise(m, args, r, p, os.path.join(sub, 'c%d' % k))
                 for k, ((m, args), (r, p)) in enumerate(zip(mine, runs))]
    write_result('wall_reference', dict(rows=rows),
                 command='python benchmarks/wall_reference.py --jobs %d'
                 % a.jobs)


if __name__ == '__main__':
    main()
