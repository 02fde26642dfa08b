import json
import os
import subprocess
import sys

import pytest


def run_example(name, outdir, *args, check=True):
    """Run ``isph-bingham run NAME`` in a subprocess; return (rc, stderr)."""
    cmd = [sys.executable, '-m', 'isph_bingham.cli', 'run', name,
           '-d', str(outdir), '-q'] + [str(a) for a in args]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    if check and p.returncode != 0:
        raise AssertionError('%s failed (%d):\n%s' % (' '.join(cmd),
                                                       p.returncode, p.stderr))
    return p


def assert_same_state(fa, fb):
    """Two PySPH output files hold the same time, step and dumped arrays,
    bit for bit."""
    import numpy as np
    from pysph.solver.utils import load
    da, db = load(fa), load(fb)
    assert da['solver_data'] == db['solver_data']
    for name, pa in da['arrays'].items():
        pb = db['arrays'][name]
        for prop in pa.output_property_arrays:
            assert np.array_equal(pa.get(prop), pb.get(prop)), (name, prop)


def results(outdir):
    with open(os.path.join(str(outdir), 'results.json')) as f:
        return json.load(f)


@pytest.fixture
def example():
    return run_example
