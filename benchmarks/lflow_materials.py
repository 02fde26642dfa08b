"""The L-flow with the defaults over a grid of plausible concretes: does
every cell run to an answer without losing a particle?

    python benchmarks/lflow_materials.py [--jobs 2]
    python benchmarks/lflow_materials.py --label NAME --with="OPTIONS"

Cells: tau_y in {10, 100, 500} Pa x eta_p in {5, 50, 200} Pa s x rho0 in
{2000, 2500} kg/m^3, each `isph-bingham run l_flow --tau-y T --eta-p E
--rho0 R --no-vtk` with every other setting at its default. For each: how
the run ended (end wall, arrested, or at --tf), the last L-flow value, the
arrested estimate of lubrication theory, the particles outside the box,
steps and the time loop. Writes benchmarks/results/lflow_materials.json;
with ``--with="OPTIONS"`` every cell adds OPTIONS and the result goes to
lflow_materials_NAME.json (``--label NAME``).
"""
import argparse
import itertools
import tempfile

from common import add_variant_options, run_many, variant, write_result

TAU_Y = (10.0, 100.0, 500.0)
ETA_P = (5.0, 50.0, 200.0)
RHO = (2000.0, 2500.0)


def summarise(cell, args, r, p):
    """The row of one cell: how its run ended, or its error."""
    tau, eta, rho = cell
    row = dict(tau_y=tau, eta_p=eta, rho0=rho, returncode=p.returncode,
               command='isph-bingham run l_flow ' + ' '.join(args))
    if p.returncode != 0 or r is None:
        row.update(error=p.stderr.strip().splitlines()[-1:])
        return row
    end = ('end wall' if r['end_wall_reached_time'] is not None else
           'arrested' if r['stopped'] else 'at --tf')
    row.update(ended=end, t_final=r['t_final'],
               l_flow_last=r['l_flow_last'], l_flow_final=r['l_flow_final'],
               l_flow_final_band=r['l_flow_final_band'],
               lubrication_l_flow=r['lubrication_l_flow'],
               escaped=r['escaped'], arrival_order=r['arrival_order'], steps=r['monitor']['steps'],
               run_time=r['monitor']['run_time'],
               beta=r['parameters']['beta'])
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    add_variant_options(ap, 'cell')
    a = ap.parse_args()
    result, command = variant(ap, a, 'lflow_materials')
    tmp = tempfile.mkdtemp(prefix='isph_lflow_mat_')
    cells = list(itertools.product(TAU_Y, ETA_P, RHO))
    argv = [['--tau-y', repr(tau), '--eta-p', repr(eta), '--rho0',
             repr(rho), '--no-vtk', '--pfreq', '100000'] + a.extra.split()
            for tau, eta, rho in cells]
    runs = run_many('l_flow', argv, tmp, a.jobs, check=False)
    rows = [summarise(cell, args, r, p)
            for cell, args, (r, p) in zip(cells, argv, runs)]
    write_result(result, dict(rows=rows, options=a.extra), command=command)


if __name__ == '__main__':
    main()
