"""The implicit step's viscous operators on the Bingham Poiseuille channel
(exact bi-viscosity profile) at beta = 0.5, 0.1 and 0.01 and three
resolutions, and Sakai's explicit operator at beta = 0.5:

    isph-bingham run bingham_poiseuille --viscous-operator OP --beta B
        --dx DX --tf 10 --no-vtk

with OP = laplacian (div(eta grad u), S8) and stress (div(2 eta D), the
components coupled, S8c), DX = 5, 2.5, 1.25 mm (H/dx = 10, 20, 40); the
explicit step (`--viscous-step explicit`, its own stable dt) at DX = 5
and 2.5 mm only: at 1.25 mm its dt limit makes the run about 16 times the
2.5 mm one's 3 minutes. The error is the L2 profile error over the
centre-line speed, `profile_error_biviscosity` of results.json; the
fitted order is the slope of log(error) against log(dx).

    python benchmarks/poiseuille_operators.py [--jobs 2] [--replot]

Writes benchmarks/results/poiseuille_operators.json and
docs/figures/poiseuille_operators.png.
"""
import argparse
import tempfile

from common import (read_result, run_many, save_figure, scene_command,
                    write_result)

from isph_bingham.verify import fitted_order

DX = (0.005, 0.0025, 0.00125)
BETAS = (0.5, 0.1, 0.01)
EXPLICIT_DX = (0.005, 0.0025)


def cases():
    """[(label, operator, beta, dx, extra args)]"""
    out = []
    for op in ('laplacian', 'stress'):
        for beta in BETAS:
            for dx in DX:
                out.append(('%s_beta%g_dx%g' % (op, beta, dx), op, beta, dx,
                            ['--viscous-operator', op]))
    for dx in EXPLICIT_DX:
        # the explicit limit 0.125 rho dx^2 / eta_0 at beta 0.5 (eta_0 =
        # 2 eta_p = 10 Pa s), with the margin of validation_bingham.py
        dt = 0.95 * 0.125 * 2300.0 * dx * dx / 10.0
        out.append(('explicit_beta0.5_dx%g' % dx, 'explicit', 0.5, dx,
                    ['--viscous-step', 'explicit', '--timestep', repr(dt),
                     '--pfreq', '100000']))
    return out


def run(jobs):
    cs = cases()
    args = [extra + ['--beta', repr(beta), '--dx', repr(dx), '--tf', '10',
                     '--no-vtk'] for _, _, beta, dx, extra in cs]
    tmp = tempfile.mkdtemp(prefix='poiseuille_ops_')
    done = run_many('bingham_poiseuille', args, tmp, jobs=jobs)
    rows = []
    for (label, op, beta, dx, _), a, (r, p) in zip(cs, args, done):
        v = r.get('viscous', {})
        rows.append(dict(label=label, operator=op, beta=beta, dx=dx,
                         H_over_dx=r['H_over_dx'], steps=r['steps'],
                         error=r['profile_error_biviscosity'],
                         u_centre=r['u_centre'],
                         u_centre_exact=r['u_centre_exact'],
                         run_time=r['monitor'].get('run_time'), viscous=v,
                         command=scene_command('bingham_poiseuille', a)))
    orders = {}
    for op in ('laplacian', 'stress', 'explicit'):
        for beta in BETAS:
            sel = [x for x in rows if x['operator'] == op and
                   x['beta'] == beta]
            if len(sel) >= 2:
                orders['%s_beta%g' % (op, beta)] = fitted_order(
                    [x['dx'] for x in sel], [x['error'] for x in sel])
    return dict(rows=rows, orders=orders)


def plot(d):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    style = dict(laplacian='o-', stress='s--', explicit='^:')
    colour = {0.5: 'tab:blue', 0.1: 'tab:orange', 0.01: 'tab:green'}
    for key, order in sorted(d['orders'].items()):
        op, beta = key.split('_beta')
        beta = float(beta)
        sel = [x for x in d['rows'] if x['operator'] == op and
               x['beta'] == beta]
        ax.loglog([x['H_over_dx'] for x in sel],
                  [x['error'] * 100 for x in sel], style[op],
                  color=colour[beta],
                  label='%s, beta %g (order %.2f)' % (op, beta, order))
    ax.axhline(1.0, color='k', lw=0.8, ls='--')
    ax.set_xlabel('H / dx')
    ax.set_ylabel('profile error, % of the centre-line speed')
    ax.set_title('Bingham Poiseuille: viscous operators', fontsize=10)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'poiseuille_operators.png', dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--replot', action='store_true')
    a = ap.parse_args()
    if a.replot:
        plot(read_result('poiseuille_operators'))
        return
    d = run(a.jobs)
    write_result('poiseuille_operators', d)
    plot(d)
    for x in d['rows']:
        print('%-32s %6.3f %%  %s s' % (x['label'], 100 * x['error'],
                                        x['run_time']))
    print(d['orders'])


if __name__ == '__main__':
    main()
