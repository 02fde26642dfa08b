"""The SPH operators against smooth analytic fields at four resolutions
(isph_bingham.verify): error and fitted order of each, and a chart.

Writes benchmarks/results/operator_convergence.json and
docs/figures/operator_convergence.png.

    python benchmarks/operator_convergence.py [--n 16 32 64 128]
"""
import argparse

from common import save_figure, write_result

from isph_bingham.verify import convergence


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--n', type=int, nargs='+', default=[16, 32, 64, 128])
    ap.add_argument('--hdx', type=float, default=1.2)
    a = ap.parse_args()
    c = convergence(tuple(a.n), a.hdx)
    write_result('operator_convergence', c)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for op, err in c['errors'].items():
        ax.loglog(c['dx'], err, 'o-', label='%s (order %.2f)'
                  % (op.replace('_', ' '), c['order'][op]))
    ax.set_xlabel('dx (unit square)')
    ax.set_ylabel('max relative error, interior')
    ax.set_title('SPH operators on smooth fields, h = %g dx' % a.hdx,
                 fontsize=10)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, 'operator_convergence.png', dpi=110)


if __name__ == '__main__':
    main()
