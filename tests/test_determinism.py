"""Two serial runs of the same command write identical output files."""
from pysph.solver.utils import get_files

from conftest import assert_same_state, run_example


def test_two_serial_runs_are_identical(tmp_path):
    a, b = tmp_path / 'a', tmp_path / 'b'
    for d in (a, b):
        run_example('dam_break', d, '--tf', 0.05, '--pfreq', 5, '--no-vtk')
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa, fb):
        assert_same_state(x, y)
