"""Two serial runs of the same command write identical output files, with
or without the neighbour cache."""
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


def test_neighbour_cache_changes_nothing(tmp_path):
    """The default run (PySPH's neighbour cache on) and --no-cache-nnps
    (every group searches its neighbours again) write the same files."""
    a, b = tmp_path / 'cache', tmp_path / 'search'
    run_example('dam_break', a, '--tf', 0.1, '--pfreq', 10, '--no-vtk')
    run_example('dam_break', b, '--tf', 0.1, '--pfreq', 10, '--no-vtk',
                '--no-cache-nnps')
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa, fb):
        assert_same_state(x, y)
