"""Write isph_bingham/data/dam_break_reference.json from a PySPH peer run.

    python benchmarks/pysph_dam_break.py --scheme edac --dx 0.0125 --tf 0.64 \
        --disable-output --cache-nnps -d out/edac_dx0.0125
    python benchmarks/make_dam_break_reference.py out/edac_dx0.0125/front.json

The reference dx must divide the column (1 x 2 m): the lattice holds
floor(L / dx) cells, so at dx = 0.015 (the reference up to commit b580960)
the column was 0.99 x 1.995 m, and its front trailed a 1 x 2 column's by
0.017 RMS. At dx = 0.0125 it is 80 x 160 cells, exactly 1 x 2.

Only this script, with an explicit front.json, writes the reference.
"""
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, '..', 'isph_bingham', 'data',
                   'dam_break_reference.json')


def main(path):
    with open(path) as f:
        r = json.load(f)
    T, Z = np.array(r['T']), np.array(r['Z_over_L'])
    keep = np.unique(np.searchsorted(T, np.linspace(0, T.max(), 600)))
    keep = keep[keep < len(T)]
    ref = dict(
        label='PySPH %s, dx = %g m (h = %g dx)' % (r['scheme'].upper(),
                                                  r['dx'], r['hdx']),
        command=('python benchmarks/pysph_dam_break.py --scheme %s --dx %g '
                 '--tf 0.64 --disable-output --cache-nnps'
                 % (r['scheme'], r['dx'])),
        scheme=r['scheme'], dx=r['dx'], steps=r['steps'],
        wall_time_s=round(r['wall_time'], 1),
        T=[round(float(v), 5) for v in T[keep]],
        Z_over_L=[round(float(v), 5) for v in Z[keep]])
    with open(OUT, 'w') as f:
        json.dump(ref, f, indent=1)
    print('wrote', os.path.normpath(OUT), len(keep), 'points')


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit('usage: make_dam_break_reference.py FRONT_JSON')
    main(sys.argv[1])
