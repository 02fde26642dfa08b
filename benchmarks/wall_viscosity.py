"""A solid particle's viscosity from the law at its ghost velocities'
strain rate (the default) against the fluid's next to it, on the scenes
where the floor holds material near its yield stress.

    python benchmarks/wall_viscosity.py [--jobs 2]

Each case with `--wall-viscosity ghost` (the default) and `fluid`
(docs/theory.md, "Wall viscosity"):

- `bingham_incline`, above yield from rest for 2 s, the plug delta / h =
  0.85, 0.7 and 0.5 of the depth (floor stress 1.18, 1.43 and 2 tau_y) at
  h / dx = 6, 12 and 24: the largest speed against the exact plug
  speed, and the profile's RMS error over it, with the order fitted
  through the three;
- `bingham_poiseuille` (its defaults): the profile's error against the
  bi-viscosity solution;
- `bingham_heap` loaded to 2 at dx = 12.5, 8.33 and 6.25 mm and to 6 at
  12.5 and 8.33 mm, 30 s without the stop rule: the load the heap stands
  at (1: the critical heap) and its front against the critical heap's;
- `bingham_collapse` at dx = 10, 5 and 2.5 mm, to rest: the rest position
  against the lubrication runout;
- `l_flow` at dx = 12.5, 8.33, 6.25 and 5 mm, to rest: the rest position and
  the channel heap's load at the end.

Writes benchmarks/results/wall_viscosity.json and
docs/figures/wall_viscosity.png.
"""
import argparse
import os
import tempfile

import numpy as np
from common import run_many, save_figure, scene, write_result
from heap import X0
from heap import summarise as heap_row
from incline import H, angle
from incline import summarise as incline_row
from wall_reference import summarise as rest_row

CHOICES = ('ghost', 'fluid')
PLUGS = (0.85, 0.7, 0.5)
INCLINE_RES = (6, 12, 24)
INCLINE_TF = 2.0
HEAPS = ((2.0, (0.0125, 0.025 / 3, 0.00625)), (6.0, (0.0125, 0.025 / 3)))
HEAP_TF = 30.0
COLLAPSE_DX = (0.01, 0.005, 0.0025)
LFLOW_DX = (0.0125, 0.025 / 3, 0.00625, 0.005)


def cases():
    """{scene: [(meta, args)]}, each case once per choice."""
    app = scene('bingham_incline')
    s = app.scheme
    out = dict(bingham_incline=[], bingham_poiseuille=[], bingham_heap=[],
               bingham_collapse=[], l_flow=[])
    for k in INCLINE_RES:
        for d in PLUGS:
            out['bingham_incline'].append((
                dict(kind='flowing', delta_over_h=d, h_over_dx=k,
                     wall='mirror'),
                ['--depth-h', repr(H), '--dx', repr(H / k), '--tf',
                 repr(INCLINE_TF), '--no-vtk', '--pfreq', '25', '--angle',
                 repr(angle(d, s.tau_y, s.rho0, app.g))]))
    out['bingham_poiseuille'].append((dict(), ['--no-vtk']))
    for load, dxs in HEAPS:
        for dx in dxs:
            out['bingham_heap'].append((
                dict(kind='above', load=load, dx=dx,
                     wall_reference='initial'),
                ['--heap-length', repr(X0), '--dx', repr(dx), '--no-vtk',
                 '--pfreq', '250', '--load', repr(load), '--tf',
                 repr(HEAP_TF), '--no-until-stop']))
    for dx in COLLAPSE_DX:
        out['bingham_collapse'].append((dict(scene='bingham_collapse',
                                             dx=dx, wall_reference='initial'),
                                        ['--dx', repr(dx), '--no-vtk']))
    for dx in LFLOW_DX:
        out['l_flow'].append((dict(scene='l_flow', dx=dx,
                                   wall_reference='initial'),
                              ['--dx', repr(dx), '--no-vtk']))
    return {name: [(dict(m, wall_viscosity=w),
                    args + ['--wall-viscosity', w])
                   for m, args in todo for w in CHOICES]
            for name, todo in out.items()}


def poiseuille_row(meta, args, r, p):
    row = dict(meta, command='isph-bingham run bingham_poiseuille ' +
               ' '.join(args), returncode=p.returncode)
    if p.returncode != 0 or not r:
        row['error'] = (p.stderr or '').strip().splitlines()[-1:] or ['?']
        return row
    row.update(profile_error=r['profile_error_biviscosity'],
               u_centre=r['u_centre'], u_centre_exact=r['u_centre_exact'],
               yield_surface_error_over_dx=r['yield_surface_error_over_dx'],
               H_over_dx=r['H_over_dx'])
    return row


def summarise(name, meta, args, r, p, out):
    if name == 'bingham_incline':
        return incline_row(meta, args, r, p)
    if name == 'bingham_poiseuille':
        return poiseuille_row(meta, args, r, p)
    if name == 'bingham_heap':
        return heap_row(meta, args, r, p, out)
    return rest_row(meta, args, r, p, out)


def orders(rows):
    """The incline's plug-speed and profile errors' orders through the
    three resolutions, per plug depth and choice."""
    from isph_bingham.verify import fitted_order
    out = []
    for d in PLUGS:
        for w in CHOICES:
            grp = sorted((r for r in rows if r.get('delta_over_h') == d and
                          r['wall_viscosity'] == w and
                          r['returncode'] == 0),
                         key=lambda r: r['h_over_dx'])[-3:]
            if len(grp) < 3:
                continue
            row = dict(delta_over_h=d, wall_viscosity=w,
                       h_over_dx=[r['h_over_dx'] for r in grp])
            for key in ('surface_error', 'profile_error'):
                v = [abs(r[key]) for r in grp]
                row[key] = fitted_order([H / r['h_over_dx'] for r in grp],
                                        v) if min(v) > 0 else None
            out.append(row)
    return out


def figure(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    style = dict(ghost='--', fluid='-')
    for i, d in enumerate(PLUGS):
        for w in CHOICES:
            grp = sorted((r for r in rows if r.get('delta_over_h') == d and
                          r['wall_viscosity'] == w and
                          r['returncode'] == 0),
                         key=lambda r: r['h_over_dx'])
            if grp:
                a.plot([r['h_over_dx'] for r in grp],
                       [1 + r['surface_error'] for r in grp], style[w],
                       marker='o', color='C%d' % i,
                       label='delta/h = %g, %s' % (d, w))
    a.axhline(1, color='k', lw=0.8)
    a.set_xscale('log')
    a.set_xlabel('h / dx')
    a.set_ylabel('plug speed / exact')
    a.set_title('Bingham layer on an incline, from rest, 2 s')
    a.legend(fontsize=7)
    for i, (load, _) in enumerate(HEAPS):
        for w in CHOICES:
            grp = sorted((r for r in rows if r.get('load') == load and
                          r['wall_viscosity'] == w and
                          r['returncode'] == 0), key=lambda r: -r['dx'])
            if grp:
                b.plot([1000 * r['dx'] for r in grp],
                       [r['load_final'] for r in grp], style[w], marker='o',
                       color='C%d' % i, label='load %g, %s' % (load, w))
    b.axhline(1, color='k', lw=0.8)
    b.set_xlabel('dx [mm]')
    b.set_ylabel('load the heap stands at after %g s' % HEAP_TF)
    b.set_title('Bingham heap slumping (1: the critical heap)')
    b.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'wall_viscosity')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_wallvisc_')
    rows = []
    for name, mine in cases().items():
        sub = os.path.join(tmp, name)
        runs = run_many(name, [args for _, args in mine], sub, a.jobs,
                        check=False)
        rows += [dict(summarise(name, m, args, r, p,
                                os.path.join(sub, 'c%d' % k)), scene=name)
                 for k, ((m, args), (r, p)) in enumerate(zip(mine, runs))]
    figure(rows)
    write_result('wall_viscosity', dict(rows=rows, orders=orders(rows)),
                 command='python benchmarks/wall_viscosity.py --jobs %d'
                 % a.jobs)


if __name__ == '__main__':
    main()
