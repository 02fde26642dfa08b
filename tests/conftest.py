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


def row_stride(pa):
    """Entries per row of the strided PPE/viscous row storage of ``pa``."""
    return len(pa.ppe_col) // pa.get_number_of_particles()


def apply_rows(pa, f):
    """sum_j c_ij (f_i - f_j) from the strided rows of ``pa`` (-<lap f>
    for the PPE's, -<div(eta grad f)>/rho for the viscous ones)."""
    import numpy as np
    n, S = pa.get_number_of_particles(), row_stride(pa)
    col, val = pa.ppe_col.reshape(n, S), pa.ppe_val.reshape(n, S)
    k = np.arange(S)[None, :] < pa.ppe_nnz[:, None]
    off = np.where(k, val * f[np.where(k, col, 0)], 0.0).sum(axis=1)
    return pa.ppe_diag * f - off


def rows_matrix(pa):
    """The off-diagonal coefficients of the strided rows as a dense
    matrix (small blocks only)."""
    import numpy as np
    n, S = pa.get_number_of_particles(), row_stride(pa)
    col, val = pa.ppe_col.reshape(n, S), pa.ppe_val.reshape(n, S)
    M = np.zeros((n, n))
    for i in range(n):
        k = pa.ppe_nnz[i]
        M[i, col[i, :k]] = val[i, :k]
    return M
