"""How reproducible is the L-flow's final value? The default L-flow at
tau_y 150 Pa x (1 + 0.002 k), k = 0..4 (tau_y within 0.8 %, far less than
any measurement resolves), eta_p 50 Pa s: the spread of the final values
and of the time to 500 mm, against the slope of the final value with
tau_y. This scatter, not the surrogate, bounds what a final value can say
about tau_y.

    python benchmarks/lflow_scatter.py [--jobs 2] [--dx DX] [--tf TF]

Writes benchmarks/results/lflow_scatter.json (at the defaults) or
lflow_scatter_dxDX_tfTF.json (--dx, --tf: the same at another resolution
or run length: does the scatter fall with dx, or with a longer run that
lets creeping fronts come to rest?).
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from common import write_result  # noqa: E402

from isph_bingham import fit, forward  # noqa: E402

TAU, ETA, RHO, STEPS = 150.0, 50.0, 2300.0, 5


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--dx', type=float, default=None)
    ap.add_argument('--tf', type=float, default=None)
    a = ap.parse_args()
    sc = fit.SCENES['l_flow']
    extra = {k: v for k, v in (('dx', a.dx), ('tf', a.tf)) if v is not None}
    points = [dict(tau_y=TAU * (1 + 0.002 * k), eta_p=ETA, rho0=RHO, **extra)
              for k in range(STEPS)]
    res = forward.run_many('l_flow', points,
                           forward.Cache(forward.default_path()), jobs=a.jobs)
    rows = []
    for p, r in zip(points, res):
        final, band, t = fit.model_point(r, sc)
        rows.append(dict(tau_y=p['tau_y'], eta_p=ETA, final=final, band=band,
                         last=r['l_flow_last'], time=t,
                         stopped=r.get('stopped'), t_final=r['t_final'],
                         command=r['command']))
    f = np.array([r['final'] for r in rows])
    t = np.array([r['time'] for r in rows], float)
    s = fit.Surrogate.load('l_flow')
    slope = float((s.final(TAU * 1.05, ETA, RHO) -
                   s.final(TAU / 1.05, ETA, RHO)) /
                  (TAU * 1.05 - TAU / 1.05))
    name = 'lflow_scatter' + ''.join('_%s%g' % kv for kv in
                                     sorted(extra.items()))
    write_result(name, dict(
        rows=rows, settings=extra, final_sd=float(np.std(f, ddof=1)),
        final_range=float(f.max() - f.min()),
        time_sd=float(np.std(t, ddof=1)), time_mean=float(np.mean(t)),
        tau_span=0.002 * (STEPS - 1), surface_slope=slope,
        surface_scatter=s.scatter,
        tau_sd_from_final=float(np.std(f, ddof=1) / abs(slope))))


if __name__ == '__main__':
    main()
