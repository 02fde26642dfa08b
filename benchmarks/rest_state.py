"""The L-flow's concrete at rest in a tank: does the semi-implicit step
keep it at rest, with and without the pressure part of the viscous load?

    python benchmarks/rest_state.py [--jobs 2]

Cases (each `isph-bingham run water_at_rest --height 0.2 --width 0.1
--dx 0.00833 ...` with the L-flow's material, its beta and PPE weight, the
implicit viscous step, 4 s at a fixed dt): dt = 1, 2 and 5 ms, each with
the default load (body force + the last step's pressure acceleration,
--viscous-pressure) and with the body force alone (--no-viscous-pressure);
and the Newtonian fluid of the same plastic viscosity (tau_y = 0) at 2 ms,
both ways. For each: the largest fluid speed at the end and over the run,
and the RMS pressure error against rho g (H - y) (which a yield-stress
material at rest need not follow: its stress can carry part of the
weight). Writes benchmarks/results/rest_state.json.
"""
import argparse
import sys
import tempfile

from common import failure, run_many, scene, write_result

DTS = (1e-3, 2e-3, 5e-3)


def cases():
    lf = scene('l_flow').scheme
    base = ['--height', '0.2', '--width', '0.1', '--dx', repr(lf.dx),
            '--rho0', repr(lf.rho0), '--eta-p', repr(lf.eta_p),
            '--ppe-relax', repr(lf.ppe_relax), '--viscous-step', 'implicit',
            '--tf', '4', '--no-vtk', '--pfreq', '100000']
    bingham = ['--tau-y', repr(lf.tau_y), '--beta', repr(lf.beta)]
    out = []
    for load in ('--viscous-pressure', '--no-viscous-pressure'):
        for dt in DTS:
            out.append((dict(material='bingham', dt=dt,
                             pressure_load=load == '--viscous-pressure'),
                        base + bingham + ['--timestep', repr(dt), load]))
        out.append((dict(material='newtonian', dt=2e-3,
                         pressure_load=load == '--viscous-pressure'),
                     base + ['--timestep', '0.002', load]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args()
    todo = cases()
    tmp = tempfile.mkdtemp(prefix='isph_rest_')
    runs = run_many('water_at_rest', [args for _, args in todo], tmp,
                    a.jobs, check=False)
    rows = []
    for (meta, args), (r, p) in zip(todo, runs):
        row = dict(meta, command='isph-bingham run water_at_rest ' +
                   ' '.join(args), returncode=p.returncode)
        if p.returncode == 0 and r:
            row.update(u_max_final=r['u_max_final'], u_max=r['u_max'],
                       p_rms_error=r['p_rms_error'], escaped=r['escaped'],
                       steps=r['steps'])
        else:
            row['error'] = failure(p)
        rows.append(row)
    command = ' '.join(['python benchmarks/rest_state.py'] + sys.argv[1:])
    write_result('rest_state', dict(rows=rows), command=command)


if __name__ == '__main__':
    main()
