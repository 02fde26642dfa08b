"""A Bingham heap against exact statics: at rest below yield, slumping to
the critical profile above it, in dx, with both boundary references.

    python benchmarks/heap.py [--jobs 2]

`isph-bingham run bingham_heap` (the L-flow's material, a heap of half
length x0 = 0.4 m whose floor carries s tau_y all along it, s = --load):

- below yield, s = 0.8, for 20 s without the stop rule: the exact state is
  rest. The largest and median displacement of the particles at the end,
  the front's, the largest speed (median over the dumps of the second
  half) against the regularisation's creep bound gamma_c h(0), and the
  load the body stands at, as measured on the lattice, at the start and
  at the end;
- above yield, s = 2 and s = 6 (s = 6 also with the blended and the cut
  free-surface tests at 12.5 and 8.33 mm), for 30 s without the stop
  rule (it reads the front alone, and the thin tip of a slumping heap
  stalls while its body still moves: the rule ended such runs early):
  lubrication theory slumps
  it to the critical profile (load 1) of the same area, whose front is
  x_N = s^(1/3) x0 (no inertia: Re << 1). The rest position against x_N
  and the final load against 1, with the boundary rows' reference
  density kept from the start (`--wall-reference initial`, the default)
  and raised as the flow covers the floor (`--wall-reference covered`);

each at dx = 12.5, 8.33, 6.25 and 5 mm (s = 6: 12.5 and 8.33 mm with both
references and 6.25 mm raised; its load at every dump tells a heap
carried below load 1 by its fast slump from one that creeps there
late), with the order fitted through the
three finest; and above yield a flatter heap at the same load (tau_y = 50
Pa: h(0) / x0 smaller by sqrt(3)) at 8.33 mm, to tell a departure from
lubrication theory, which grows with h(0) / x0, from one that does not.
Writes benchmarks/results/heap.json and docs/figures/heap.png.
"""
import argparse
import os
import tempfile

import numpy as np
from common import dumps, run_many, save_figure, write_result

X0 = 0.4
RESOLUTIONS = (0.0125, 0.025 / 3, 0.00625, 0.005)
BELOW, ABOVE, STRONG = 0.8, 2.0, 6.0
BELOW_TF, ABOVE_TF = 20.0, 30.0
REFERENCES = ('initial', 'covered')
FLAT_TAU_Y = 50.0
SURFACES = (('ramp 0.03', ['--surface-ramp', '0.03']),
            ('cut', ['--surface-test', 'cut']))


def cases():
    out = []
    for dx in RESOLUTIONS:
        base = ['--heap-length', repr(X0), '--dx', repr(dx), '--no-vtk',
                '--pfreq', '250']
        out.append((dict(kind='below', load=BELOW, dx=dx,
                         wall_reference='initial'),
                    base + ['--load', repr(BELOW), '--tf', repr(BELOW_TF),
                            '--no-until-stop']))
        for ref in REFERENCES:
            out.append((dict(kind='above', load=ABOVE, dx=dx,
                             wall_reference=ref),
                        base + ['--load', repr(ABOVE), '--tf',
                                repr(ABOVE_TF), '--no-until-stop',
                                '--wall-reference', ref]))
    # a heap loaded far above yield: it slumps fast and far, and its
    # material is sheared as the L-flow's is before it comes to rest
    for dx in RESOLUTIONS[:3]:
        for ref in REFERENCES if dx > RESOLUTIONS[2] else ('covered',):
            out.append((dict(kind='strong', load=STRONG, dx=dx,
                             wall_reference=ref),
                        ['--heap-length', repr(X0), '--dx', repr(dx),
                         '--no-vtk', '--pfreq', '250', '--load',
                         repr(STRONG), '--tf', repr(ABOVE_TF),
                         '--no-until-stop', '--wall-reference', ref]))
    # the same with the two free-surface tests that do not change flags
    # from step to step as the density test does (docs/theory.md,
    # "Free-surface test")
    for dx in RESOLUTIONS[:2]:
        for surface, extra in SURFACES:
            out.append((dict(kind='strong', load=STRONG, dx=dx,
                             wall_reference='covered', surface=surface),
                        ['--heap-length', repr(X0), '--dx', repr(dx),
                         '--no-vtk', '--pfreq', '250', '--load',
                         repr(STRONG), '--tf', repr(ABOVE_TF),
                         '--no-until-stop', '--wall-reference',
                         'covered'] + extra))
    # a flatter heap at the same load (a weaker material: h(0) / x0 falls
    # as sqrt(tau_y)), at the default dx: does the steep final heap follow
    # the aspect ratio, as a departure from lubrication theory would?
    dx = RESOLUTIONS[1]
    for ref in REFERENCES:
        out.append((dict(kind='above_flat', load=ABOVE, dx=dx,
                         wall_reference=ref, tau_y=FLAT_TAU_Y),
                    ['--heap-length', repr(X0), '--dx', repr(dx), '--no-vtk',
                     '--pfreq', '250', '--load', repr(ABOVE), '--tf',
                     repr(ABOVE_TF), '--no-until-stop', '--wall-reference',
                     ref, '--tau-y',
                     repr(FLAT_TAU_Y)]))
    return out


def history(out, B, dx):
    """(median over the dumps of the run's second half of the largest
    particle speed [m/s], [(t, load, front, median speed)] at every
    dump)."""
    from pysph.solver.utils import load
    from isph_bingham.observables import heap_load
    t, u, rows = [], [], []
    for f in dumps(out, 'bingham_heap'):
        d = load(f)
        a = d['arrays']['fluid']
        t.append(float(d['solver_data']['t']))
        speed = np.hypot(a.u, a.v)
        u.append(float(speed.max()))
        x = np.abs(a.x)
        rows.append((t[-1], heap_load(x, a.y, dx, B),
                     float(x.max()) + 0.5 * dx, float(np.median(speed))))
    t, u = np.array(t), np.array(u)
    return float(np.median(u[t >= 0.5 * t[-1]])), rows


def summarise(meta, args, r, p, out):
    meta = dict(meta, surface=meta.get('surface', 'density'))
    row = dict(meta, command='isph-bingham run bingham_heap ' +
               ' '.join(args), returncode=p.returncode)
    if p.returncode != 0 or not r:
        row['error'] = (p.stderr or '').strip().splitlines()[-1:] or ['?']
        return row
    reg = r['parameters']['regularisation']
    late, hist = history(out, r['B'], meta['dx'])
    rest = r['runout_final'] if r['stopped'] and r['runout_final'] else None
    row.update(runout=r['runout'], reference=r['runout_exact'],
               runout_error=r['runout_error'], rest=rest,
               rest_error=None if rest is None else
               rest / r['runout_exact'] - 1,
               band=r['runout_band'], stopped=r['stopped'],
               t_final=r['t_final'], steps=r['monitor']['steps'],
               run_time=r['monitor']['run_time'],
               load_initial=r['load_initial'], load_final=r['load_final'],
               displacement_max=r['displacement_max'],
               displacement_median=r['displacement_median'],
               heap_height=r['heap_height'],
               gamma_c=reg['critical_shear_rate'],
               creep_bound=reg['critical_shear_rate'] * r['heap_height'],
               u_max_late_median=late, history=hist,
               h_over_dx=r['heap_height'] / meta['dx'],
               aspect=r['heap_height'] / X0,
               tau_y=r['parameters']['tau_y'])
    return row


def orders(rows):
    from isph_bingham.verify import fitted_order
    out = []
    for ref in REFERENCES:
        grp = sorted((r for r in rows if r['kind'] == 'above' and
                      r['wall_reference'] == ref and r['returncode'] == 0),
                     key=lambda r: -r['dx'])[-3:]
        for key in ('load_final', 'runout'):
            vals = [abs((r[key] - 1.0) if key == 'load_final'
                        else r['runout_error']) for r in grp]
            ok = len(grp) == 3 and all(v > 0 for v in vals)
            out.append(dict(wall_reference=ref, quantity=key,
                            dx=[r['dx'] for r in grp], errors=vals,
                            order=fitted_order([r['dx'] for r in grp], vals)
                            if ok else None))
    return out


def figure(rows):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    below = sorted((r for r in rows if r['kind'] == 'below' and
                    r['returncode'] == 0), key=lambda r: r['dx'])
    ax[0].loglog([1e3 * r['dx'] for r in below],
                 [1e3 * r['displacement_max'] for r in below], 'ko-',
                 label='largest displacement')
    ax[0].loglog([1e3 * r['dx'] for r in below],
                 [1e3 * r['displacement_median'] for r in below], 'ks--',
                 label='median displacement')
    ax[0].set_xlabel('dx [mm]')
    ax[0].set_ylabel('after %g s [mm]' % BELOW_TF)
    ax[0].set_title('load %g: below yield (exact: rest)' % BELOW,
                    fontsize=9)
    ax[0].legend(fontsize=8)
    for kind, load, colour in (('above', ABOVE, 'C0'),
                               ('strong', STRONG, 'C3')):
        for ref, style in zip(REFERENCES, ('o-', 's--')):
            grp = sorted((r for r in rows if r['kind'] == kind and
                          r['wall_reference'] == ref and
                          r.get('surface') == 'density' and
                          r['returncode'] == 0), key=lambda r: r['dx'])
            x = [1e3 * r['dx'] for r in grp]
            label = 'load %g, wall reference %s' % (load, ref)
            ax[1].plot(x, [r['load_final'] for r in grp], style,
                       color=colour, label=label)
            ax[2].plot(x, [r['runout'] / r['reference'] for r in grp], style,
                       color=colour, label=label)
    ax[1].axhline(1.0, color='r', ls=':', label='exact (critical heap)')
    ax[1].set_xlabel('dx [mm]')
    ax[1].set_ylabel('final load (body)')
    ax[1].set_title('above yield: after %g s' % ABOVE_TF, fontsize=9)
    ax[1].legend(fontsize=7)
    ax[2].axhline(1.0, color='r', ls=':', label='x_N (lubrication)')
    ax[2].set_xlabel('dx [mm]')
    ax[2].set_ylabel('front at the end / x_N')
    ax[2].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'heap.png')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = cases()
    tmp = tempfile.mkdtemp(prefix='isph_heap_')
    # the scene at its own defaults last, for the README's table
    runs = run_many('bingham_heap', [c[1] for c in todo] + [['--no-vtk']],
                    tmp, a.jobs, check=False)
    rows = [summarise(m, args, r, p, os.path.join(tmp, 'c%d' % k))
            for k, ((m, args), (r, p)) in enumerate(zip(todo, runs))]
    r, p = runs[-1]
    default = dict(command='isph-bingham run bingham_heap --no-vtk',
                   returncode=p.returncode)
    if p.returncode == 0 and r:
        default.update(run_time=r['monitor']['run_time'],
                       steps=r['monitor']['steps'], t_final=r['t_final'],
                       stopped=r['stopped'], runout_error=r['runout_error'])
    figure(rows)
    write_result('heap', dict(rows=rows, orders=orders(rows), x0=X0,
                              scene_default=default,
                              below=BELOW, above=ABOVE, strong=STRONG,
                              below_tf=BELOW_TF,
                              above_tf=ABOVE_TF),
                 command='python benchmarks/heap.py --jobs %d' % a.jobs)


if __name__ == '__main__':
    main()
