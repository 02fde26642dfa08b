"""Two serial runs of the same command write identical output files."""
import numpy as np
from pysph.solver.utils import get_files, load

from conftest import run_example


def test_two_serial_runs_are_identical(tmp_path):
    a, b = tmp_path / 'a', tmp_path / 'b'
    for d in (a, b):
        run_example('dam_break', d, '--tf', 0.05, '--pfreq', 5, '--no-vtk')
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa, fb):
        da, db = load(x), load(y)
        assert da['solver_data'] == db['solver_data']
        for name, pa in da['arrays'].items():
            pb = db['arrays'][name]
            for prop in pa.output_property_arrays:
                assert np.array_equal(pa.get(prop), pb.get(prop)), (name, prop)
