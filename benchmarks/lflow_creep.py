"""The state of the material late in the L-flow, at the default
regularisation, ten times stiffer, and without the pressure load.

    python benchmarks/lflow_creep.py [--tf 30] [--dx 0.0125]

Runs `isph-bingham run l_flow --dx DX --tf TF --no-until-stop --no-vtk
--pfreq 500`, the same with beta ten times smaller, and the same without
the last pressure acceleration in the viscous solve's load
(`--no-viscous-pressure`; benchmarks/step_increments.py measures how the
pressure alternates from step to step with and without it) and, on every
dump after TF/2,
measures the fraction of yielded particles, the median equivalent strain
rate sqrt(Pi) against the critical rate gamma_c, and the median particle
speed; with the front speed over the last quarter of the run. A material
at rest would be unyielded (sqrt(Pi) < gamma_c) nearly everywhere.
Writes benchmarks/results/lflow_creep.json.
"""
import argparse
import glob
import os
import sys
import tempfile

import numpy as np
from common import run_scene, scene, write_result


def late_state(out, t_from):
    from pysph.solver.utils import load
    rows = []
    files = sorted(glob.glob(os.path.join(out, 'l_flow_*.npz')),
                   key=lambda f: int(f.rsplit('_', 1)[1][:-4]))
    for f in files:
        d = load(f)
        t = float(d['solver_data']['t'])
        if t < t_from:
            continue
        a = d['arrays']['fluid']
        rows.append(dict(t=t, yielded_fraction=float(a.yielded.mean()),
                         median_strain_rate=float(np.median(np.sqrt(a.Pi))),
                         median_speed=float(np.median(np.hypot(a.u, a.v)))))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--tf', type=float, default=30.0)
    ap.add_argument('--dx', type=float, default=0.0125)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='isph_lflow_creep_')
    # the default beta (rheology.scale_rate, S15), ten times smaller
    beta = scene('l_flow').scheme.beta
    cases = []
    for label, extra in (('default regularisation', []),
                         ('gamma_c ten times smaller',
                          ['--beta', repr(beta / 10)]),
                         ('without the pressure load',
                          ['--no-viscous-pressure'])):
        args = ['--dx', repr(a.dx), '--tf', repr(a.tf), '--no-until-stop',
                '--no-vtk', '--pfreq', '500'] + extra
        out = os.path.join(tmp, 'c%d' % len(cases))
        r = run_scene('l_flow', args, out)[0]
        t, lf = np.array(r['time']), np.array(r['l_flow'])
        q = t >= 0.75 * t[-1]
        v = float(np.polyfit(t[q], lf[q], 1)[0])
        cases.append(dict(label=label, command='isph-bingham run l_flow ' +
                          ' '.join(args),
                          gamma_c=r['parameters']['regularisation'][
                              'critical_shear_rate'],
                          beta=r['parameters']['beta'],
                          front_speed_last_quarter=v,
                          late=late_state(out, 0.5 * a.tf)))
    command = ' '.join(['python benchmarks/lflow_creep.py'] + sys.argv[1:])
    write_result('lflow_creep', dict(cases=cases, dx=a.dx, tf=a.tf),
                 command=command)


if __name__ == '__main__':
    main()
