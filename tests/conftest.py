import pytest

from isph_bingham.examples import read_results, run_in_subprocess


def run_example(name, outdir, *args, check=True):
    """Run ``isph-bingham run NAME`` in a subprocess; the CompletedProcess."""
    p = run_in_subprocess(name, args, outdir, timeout=1800)
    if check and p.returncode != 0:
        raise AssertionError('%s %s failed (%d):\n%s' % (
            name, ' '.join(map(str, args)), p.returncode, p.stderr))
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
    r = read_results(outdir)
    assert r is not None, 'no results.json in %s' % outdir
    return r


@pytest.fixture
def example():
    return run_example
