"""Two serial runs of the same command write identical output files, with
or without the neighbour cache; keeping the neighbour lists (a skin) and
the PPE's unknown order change the result only within rounding and the
solver tolerance."""
from pysph.solver.utils import get_files

from conftest import assert_same_state, run_example


def test_two_serial_runs_are_identical(tmp_path):
    a, b = tmp_path / 'a', tmp_path / 'b'
    for d in (a, b):
        run_example('water_dam_break', d, '--tf', 0.05, '--pfreq', 5, '--no-vtk')
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa, fb):
        assert_same_state(x, y)


def test_neighbour_cache_changes_nothing(tmp_path):
    """PySPH's neighbour cache on (lists searched to the kernel radius
    at each set of positions) and --no-cache-nnps (every group searches
    its neighbours again) write the same files."""
    a, b = tmp_path / 'cache', tmp_path / 'search'
    run_example('water_dam_break', a, '--tf', 0.1, '--pfreq', 10, '--no-vtk',
                '--nnps-skin', 0)
    run_example('water_dam_break', b, '--tf', 0.1, '--pfreq', 10, '--no-vtk',
                '--no-cache-nnps')
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa, fb):
        assert_same_state(x, y)


def test_kept_neighbour_lists_change_only_the_rounding(tmp_path):
    """The default run keeps its neighbour lists while a skin of 5 % of the
    kernel radius covers the motion (neighbours.py); --nnps-skin 0 builds
    them at every set of positions. The same pairs enter every sum, in
    another order: pressures and positions agree to rounding, amplified
    by the PPE solves (measured: 3.9e-8 of max p, 2.1e-10 m)."""
    import json
    import numpy as np
    from pysph.solver.utils import load
    a, b = tmp_path / 'kept', tmp_path / 'built'
    run_example('water_dam_break', a, '--tf', 0.1, '--pfreq', 10, '--no-vtk')
    run_example('water_dam_break', b, '--tf', 0.1, '--pfreq', 10, '--no-vtk',
                '--nnps-skin', 0)
    with open(str(a / 'results.json')) as f:
        kept = json.load(f)['neighbour_lists']
    with open(str(b / 'results.json')) as f:
        assert json.load(f)['neighbour_lists'] == dict(
            skin=0.0, kept=False, why='--nnps-skin 0')
    # two evaluations a step: the lists built at x* served the next step
    assert kept['kept'] and kept['builds'] + kept['reuses'] == 2 * 25
    assert kept['reuses'] >= 20          # measured: 26 of 50
    fa, fb = get_files(str(a)), get_files(str(b))
    assert len(fa) == len(fb) > 2
    for x, y in zip(fa[1:], fb[1:]):
        da, db = load(x), load(y)
        assert da['solver_data']['count'] == db['solver_data']['count']
        pa, pb = da['arrays']['fluid'], db['arrays']['fluid']
        scale = np.abs(pa.p).max()
        assert scale > 1e3
        assert np.abs(pa.p - pb.p).max() < 1e-5 * scale
        assert np.abs(pa.x - pb.x).max() < 1e-8
        assert np.abs(pa.y - pb.y).max() < 1e-8


def test_ppe_order_changes_the_pressure_only_within_the_tolerance(tmp_path):
    """The PPE in reverse Cuthill-McKee order (the default) and in particle
    order is the same system renumbered: after a few steps the pressures
    agree to the solver tolerance's order, and the positions closely."""
    import numpy as np
    from pysph.solver.utils import load
    a, b = tmp_path / 'rcm', tmp_path / 'particles'
    run_example('water_dam_break', a, '--max-steps', 5, '--no-vtk')
    run_example('water_dam_break', b, '--max-steps', 5, '--no-vtk',
                '--ppe-order', 'particles', '--ppe-solver', 'iccg')
    fa, fb = load(get_files(str(a))[-1]), load(get_files(str(b))[-1])
    assert fa['solver_data']['count'] == fb['solver_data']['count'] == 5
    pa, pb = fa['arrays']['fluid'], fb['arrays']['fluid']
    scale = np.abs(pa.p).max()
    assert scale > 1e3                       # kPa: the column is loaded
    assert np.abs(pa.p - pb.p).max() < 1e-5 * scale   # measured 1.4e-7
    assert np.abs(pa.y - pb.y).max() < 1e-9
