"""The Bingham collapse against references it was not tuned to: the arrested
state of lubrication theory for shallow viscous collapses, and OpenFOAM's
interFoam where inertia matters.

    python benchmarks/collapse_references.py [--jobs 2] [--only lubrication|openfoam]
    python benchmarks/collapse_references.py --only lubrication \
        --label NAME --with="OPTIONS"

Lubrication (`isph-bingham run bingham_collapse`, symmetric back wall, as
the theory has it): three materials and columns picked by the theory's
own conditions -- a viscous slump (Re = rho U H / eta_p < 1 with the
gravity-current speed U = rho g H^2 / (3 eta_p)) that ends shallow
(h_N(0) / x_N < 0.1) -- with concrete-like rho (2000-2500 kg/m^3), and one
of cost: that it comes to rest within the run. A viscous current of
thickness h_N spreads to x_N in about t_N = 3 eta_p x_N^2 / (2 rho g h_N^3);
with h_N(0) / x_N just under 0.1 that is about 7.5 eta_p / tau_y, so the
materials have eta_p / tau_y of 1.5-2 s, the columns are 30 mm high (Re <
1) and as wide as makes h_N(0) / x_N just under 0.1 (to 10 mm). Each runs
at about dx = h_N(0) / 4, / 6 and / 9 (h_N(0) = sqrt(2 B x_N), the
arrested height at the wall; rounded so that the particles fill the
column exactly), to rest. Compared: the rest position (runout_final) with
x_N, and the RMS of the final surface against the arrested profile for the
computed front, over h_N(0). (Taller columns of more viscous materials,
eta_p / tau_y of 7-15 s, were still spreading at 60 s, 12-26 % short of
x_N.)

OpenFOAM (benchmarks/reference/openfoam_collapse: interFoam,
Herschel-Bulkley n = 1, no-slip back wall): its case A (tau_y 100 Pa,
eta_p 2 Pa s, rho 2000, column 0.1 x 0.2 m, front stops at 0.570 +/-
0.005 m) to 4 s and case B (eta_p 40 Pa s, column 0.1 x 0.1 m, not
mesh-converged there) to 15 s, each at dx = 10, 5 and 2.5 mm with the
scene's defaults and `--back-wall no-slip --tank-width 0.8`.

Writes benchmarks/results/collapse_lubrication.json (the lubrication
sets) and collapse_references.json (the OpenFOAM cases), each only for the
family that ran, so that one family can be rerun alone; and
docs/figures/collapse_references.png. With ``--with="OPTIONS"`` every
lubrication run gets those options too (say, ``--surface-ramp 0.03``),
and the result goes to collapse_lubrication_NAME.json (``--label NAME``)
beside the default one; no figure then.
"""
import argparse
import csv
import os
import tempfile

import numpy as np
from common import (HERE, add_variant_options, failure, read_result,
                    run_many, save_figure, scene, series_at, variant,
                    write_result)

from isph_bingham.exact import lubrication_profile, lubrication_runout

G = scene('bingham_collapse').g
# name: tau_y [Pa], eta_p [Pa s], rho0 [kg/m^3], half-width a, height b [m]
LUBRICATION = {
    'L1': (20.0, 40.0, 2000.0, 0.10, 0.03),
    'L2': (30.0, 50.0, 2300.0, 0.16, 0.03),
    'L3': (20.0, 30.0, 2400.0, 0.07, 0.03),
}
#: a length that divides both a and b of each set: dx is a whole fraction
#: of it, so that the particles fill the column's area exactly
UNIT = {'L1': 0.01, 'L2': 0.01, 'L3': 0.01}
DIVISIONS = (4, 6, 9)
OPENFOAM = {
    'A': dict(tau_y=100.0, eta_p=2.0, rho0=2000.0, a=0.1, b=0.2, tf=4.0),
    'B': dict(tau_y=100.0, eta_p=40.0, rho0=2000.0, a=0.1, b=0.1, tf=15.0),
}
DX_OPENFOAM = (0.01, 0.005, 0.0025)
REFERENCE = os.path.join(HERE, 'reference', 'openfoam_collapse',
                         'front_xt.csv')
#: the times [s] at which fronts are compared with OpenFOAM's
FRONT_TIMES = (0.5, 1.0, 2.0, 4.0, 15.0)


def lubrication_scales(tau_y, eta_p, rho, a, b):
    """x_N, h_N(0), Re and h_N(0)/x_N of a column of half-width a."""
    xN = lubrication_runout(a * b, tau_y, rho, G)
    h0 = float(lubrication_profile(0.0, xN, tau_y, rho, G))
    U = rho * G * b ** 2 / (3 * eta_p)
    return dict(x_N=xN, h_N0=h0, Re=rho * U * b / eta_p, aspect=h0 / xN,
                t_N=3 * eta_p * xN ** 2 / (2 * rho * G * h0 ** 3))


def base(tau_y, eta_p, rho, a, b):
    return ['--tau-y', repr(tau_y), '--eta-p', repr(eta_p), '--rho0',
            repr(rho), '--column-width', repr(a), '--column-height',
            repr(b), '--no-vtk', '--pfreq', '100000000']


def cases(only, extra=()):
    out = []
    if only in (None, 'lubrication'):
        for name, p in LUBRICATION.items():
            sc = lubrication_scales(*p)
            for k in DIVISIONS:
                dx = UNIT[name] / round(UNIT[name] * k / sc['h_N0'])
                out.append((dict(family='lubrication', set=name, dx=dx,
                                 divisions=k, **sc),
                            base(*p) + ['--dx', repr(dx), '--tf', '60'] +
                            list(extra)))
    if only in (None, 'openfoam'):
        for name, p in OPENFOAM.items():
            for dx in DX_OPENFOAM:
                out.append((dict(family='openfoam', set=name, dx=dx),
                            base(p['tau_y'], p['eta_p'], p['rho0'], p['a'],
                                 p['b']) +
                            ['--dx', repr(dx), '--tf', repr(p['tf']),
                             '--back-wall', 'no-slip', '--tank-width',
                             '0.8']))
    return out


def reference_fronts():
    """{run name: (t, x_front)} of the OpenFOAM runs."""
    runs = {}
    with open(REFERENCE) as f:
        for row in csv.DictReader(f):
            runs.setdefault(row['case'], []).append(
                (float(row['t']), float(row['x_front'])))
    return {k: tuple(np.array(c) for c in zip(*v)) for k, v in runs.items()}


def summarise(meta, args, r, p):
    row = dict(meta, command='isph-bingham run bingham_collapse ' +
               ' '.join(args), returncode=p.returncode)
    if p.returncode != 0 or not r:
        row['error'] = failure(p)
        return row
    t = np.append(r['time'], r['t_final'])
    z = np.append(r['front'], r['runout'])
    row.update(steps=r['monitor']['steps'], run_time=r['monitor']['run_time'],
               t_final=r['t_final'], stopped=r['stopped'],
               stop_time=r['stop_time'], runout_last=r['runout'],
               runout_final=r['runout_final'], runout_band=r['runout_band'],
               x_N=r['runout_exact'], shape_rms=r['shape_rms'],
               height_at_wall=r['height_at_wall'],
               height_at_wall_exact=r['height_at_wall_exact'],
               n_fluid=r.get('particles', {}).get('fluid'), time=list(t),
               front=list(z))
    rest = r['runout_final'] if r['stopped'] and r['runout_final'] else None
    row['runout_rest'] = rest
    row['rest_error'] = rest / r['runout_exact'] - 1 if rest else None
    row['shape_error'] = r['shape_rms'] / r['height_at_wall_exact']
    if meta['family'] == 'openfoam':
        row['front_at'] = series_at(t, z, FRONT_TIMES)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--only', choices=('lubrication', 'openfoam'))
    add_variant_options(ap, 'lubrication')
    a = ap.parse_args()
    result, command = variant(ap, a, 'collapse_lubrication',
                            '' if a.only == 'lubrication' else
                            'with --only lubrication')
    todo = cases(a.only, a.extra.split())
    tmp = tempfile.mkdtemp(prefix='isph_collapse_ref_')
    # the largest runs first, so that the small ones fill the other core
    order = sorted(range(len(todo)), key=lambda k: todo[k][0]['dx'])
    runs = run_many('bingham_collapse', [todo[k][1] for k in order], tmp,
                    a.jobs, check=False)
    done = {k: summarise(*todo[k], *rp) for k, rp in zip(order, runs)}
    rows = [done[k] for k in range(len(todo))]
    ref = reference_fronts()
    openfoam = {name: dict(t=list(v[0]), x_front=list(v[1]),
                           front_at=series_at(*v, FRONT_TIMES))
                for name, v in ref.items()}
    lub = [r for r in rows if r['family'] == 'lubrication']
    if lub:
        write_result(result, dict(
            rows=lub, options=a.extra, lubrication_sets={
                k: dict(zip(('tau_y', 'eta_p', 'rho0', 'a', 'b'), v))
                for k, v in LUBRICATION.items()}), command=command)
        if a.label:
            return
    foam = [r for r in rows if r['family'] == 'openfoam']
    if foam:
        write_result('collapse_references', dict(
            rows=foam, openfoam=openfoam, openfoam_stop_A=[0.565, 0.575],
            openfoam_sets=OPENFOAM), command=command)
    # the figure shows both families, the one not rerun from its JSON
    rows = [r for name in ('collapse_lubrication', 'collapse_references')
            for r in (read_result(name) or {}).get('rows', [])]
    plot(rows, openfoam)


def plot(rows, openfoam):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for r in rows:
        if r.get('returncode') or 'time' not in r:
            continue
        if r['family'] == 'lubrication':
            ax[0].plot(np.array(r['time']), np.array(r['front']) / r['x_N'],
                       label='%s dx = h/%d' % (r['set'], r['divisions']))
        else:
            k = 1 if r['set'] == 'A' else 2
            ax[k].plot(r['time'], r['front'], label='ours dx %g mm' %
                       (1000 * r['dx']))
    for name, v in openfoam.items():
        if name.endswith('1e3k'):
            k = 1 if name.startswith('A') else 2
            ax[k].plot(v['t'], v['x_front'], 'k--' if 'dx5' in name
                       else 'k-', lw=1, label='OpenFOAM ' + name)
    ax[0].axhline(1.0, color='k', lw=0.8)
    ax[0].set_ylabel('front / x_N')
    ax[0].set_title('shallow viscous collapses vs lubrication', fontsize=10)
    ax[1].axhspan(0.565, 0.575, color='0.85')
    for k, title in ((1, 'case A (inertial)'), (2, 'case B (viscous)')):
        ax[k].set_title('OpenFOAM %s' % title, fontsize=10)
        ax[k].set_ylabel('front [m]')
    for x in ax:
        x.set_xlabel('t [s]')
        x.grid(alpha=0.3)
        x.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, 'collapse_references.png')


if __name__ == '__main__':
    main()
