"""Runs on two MPI ranks against the serial run (bash run.sh test-mpi).

They need the MPI extra (bash run.sh setup-mpi) and are left out of the
default test command. They run the coarse water dam break (the default
L / dx) and the default L-flow to rest on two ranks with ``mpirun``: the
pressure system and the implicit viscous system are then solved by
PETSc's CG with BoomerAMG, the particles partitioned by Zoltan.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

pytestmark = pytest.mark.mpi

SCENE = 'isph_bingham.examples.water_dam_break'
#: the default L-flow's dx [m]: the front moves by whole particles
LFLOW_DX = 0.1 / 12
#: the first seconds of the L-flow, before tolerance-sized differences grow
#: (two ranks: the serial front within 3e-9 m to 3 s, 1e-4 m at 5 s)
LFLOW_EARLY = 3.0


def run(out, *args, ranks=2, scene=SCENE):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1',
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    cmd = [sys.executable, '-m', scene, '-d', str(out), *args]
    if ranks > 1:
        cmd = ['mpirun', '-n', str(ranks), '--oversubscribe'] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, env=env,
                          timeout=900)


def fronts(out, name='water_dam_break'):
    rows = []
    with open(os.path.join(out, name + '_history.jsonl')) as f:
        for line in f:
            rows += json.loads(line)['rows'].get('front', [])
    return np.array(rows)


@pytest.fixture(scope='module')
def serial_and_two(tmp_path_factory):
    base = tmp_path_factory.mktemp('mpi')
    one, two = base / 'one', base / 'two'
    for out, ranks in ((one, 1), (two, 2)):
        q = run(out, ranks=ranks)
        assert q.returncode == 0, q.stderr[-2000:]
    return one, two


def test_two_ranks_give_the_serial_dam_break_front(serial_and_two):
    """The front Z(t) of the run on two ranks is the serial one within
    what the PPE tolerance (1e-6) allows: the same number of steps, at
    times within 1e-4 s (the adaptive step follows the largest speed),
    the front within 1e-4 m of a surge of 4 m (measured: 6e-6 s, 2e-5 m).
    A missing refresh of the row numbers on the remote copies (the halo)
    drops the couplings across ranks and sends particles out of the tank
    within 40 steps."""
    one, two = serial_and_two
    a, b = fronts(one), fronts(two)
    assert a.shape == b.shape and len(a) > 100
    assert np.abs(a[:, 0] - b[:, 0]).max() < 1e-4
    assert np.abs(a[:, 1] - b[:, 1]).max() < 1e-4
    ra = json.load(open(one / 'results.json'))
    rb = json.load(open(two / 'results.json'))
    assert rb['ppe']['solver'].startswith('petsc-cg')
    assert rb['particles'] == ra['particles']
    assert abs(ra['front_rms_vs_reference'] -
               rb['front_rms_vs_reference']) < 1e-5


def test_two_ranks_write_one_series_over_all_particles(serial_and_two):
    """Rank 0 writes every rank's particles into one .vtp per array and
    dump, in one .pvd, as a serial run does."""
    import pyvista as pv
    from isph_bingham.output import read_pvd
    one, two = serial_and_two
    ea = read_pvd(str(one / 'vtk' / 'water_dam_break.pvd'))
    eb = read_pvd(str(two / 'vtk' / 'water_dam_break.pvd'))
    assert [p for _, p, _ in ea] == [p for _, p, _ in eb]
    assert np.allclose([t for t, _, _ in ea], [t for t, _, _ in eb],
                       rtol=0, atol=1e-4)
    for k, ((_, part, fa), (_, _, fb)) in enumerate(zip(ea, eb)):
        ma, mb = pv.read(fa), pv.read(fb)
        assert ma.n_points == mb.n_points > 0
        if k < 9:
            # the first dumps (before the surge hits the far wall, whose
            # impact pressures are chaotic): the same particles, sorted
            # pressures within 1e-4 of the largest
            pa, pb = np.sort(ma['p']), np.sort(mb['p'])
            assert np.abs(pa - pb).max() <= 1e-4 * max(np.abs(pa).max(), 1.)


def test_a_restart_on_two_ranks_ends_where_the_run_ends(tmp_path,
                                                        serial_and_two):
    """Restarted from a dump of the middle of the two-rank run, on two
    ranks, the run ends at the uninterrupted run's front (the state is
    matched to each rank's particles by their ids)."""
    _, two = serial_and_two
    dumps = sorted(f for f in os.listdir(two) if f.endswith('.npz'))
    mid = os.path.join(two, dumps[len(dumps) // 2])
    q = run(tmp_path, '--restart-file', mid)
    assert q.returncode == 0, q.stderr[-2000:]
    a, b = fronts(two), fronts(tmp_path)
    assert abs(a[-1, 0] - b[-1, 0]) < 1e-4
    assert abs(a[-1, 1] - b[-1, 1]) < 1e-4


def test_a_rank_that_fails_stops_every_rank_in_one_line(tmp_path):
    """A step far above the CFL limit throws particles out of the tank on
    one of the ranks: every rank stops, one line names the rank, the
    cause and the last good state, which is on disk."""
    q = run(tmp_path, '--timestep', '0.012', '--no-dt-check',
            '--no-adaptive-timestep', '--max-steps', '60')
    assert q.returncode == 2, q.stderr[-2000:]
    lines = [ln for ln in q.stderr.splitlines() if ln.startswith('error')]
    assert len(lines) == 1, q.stderr[-2000:]
    line = lines[0]
    assert line.startswith('error: rank ') and 'left the domain' in line
    assert 'last good state (step ' in line
    assert os.path.exists(line.rsplit(' written to ', 1)[1])


def test_two_ranks_give_the_serial_l_flow_and_its_arrested_value(
        tmp_path):
    """The default L-flow (Bingham, implicit viscous step) run to rest on
    two ranks, its viscous system on PETSc too: over the first 3 s the
    front's history is the serial one within 1e-6 m (measured 3e-9 m);
    over the whole run, and in the arrested value (the rest position from
    the fit of the late history), within one dx, the step by which the
    front moves. The late creep amplifies solver-tolerance differences:
    two serial runs whose solvers differ within the same tolerance drift
    3.2 mm apart by rest, two ranks 5.4 mm from the serial run
    (benchmarks/mpi_agreement.py). When each run stops is left out: the
    stop rule reads a threshold on a speed decaying to zero, which a
    tolerance-sized change moves by a second. Without the walls' ghost
    velocities in the viscous load on ranks the front is 4.6 cm off after
    1 s; without the copies' positions sent again after the predictor,
    4.5 mm by 3 s."""
    out = {}
    for ranks in (1, 2):
        out[ranks] = tmp_path / str(ranks)
        q = run(out[ranks], '--pfreq', '100000', '--no-vtk', ranks=ranks,
                scene='isph_bingham.examples.l_flow')
        assert q.returncode == 0, q.stderr[-2000:]
    a, b = (fronts(out[k], 'l_flow') for k in (1, 2))
    n = min(len(a), len(b))
    assert n > 1000
    assert np.abs(a[:n, 0] - b[:n, 0]).max() < 1e-9
    early = a[:n, 0] <= LFLOW_EARLY
    assert early.sum() > 1000
    assert np.abs(a[:n, 1] - b[:n, 1])[early].max() < 1e-6
    assert np.abs(a[:n, 1] - b[:n, 1]).max() < LFLOW_DX
    ra, rb = (json.load(open(out[k] / 'results.json')) for k in (1, 2))
    assert rb['viscous']['solver'].startswith('petsc-cg')
    assert ra['stopped'] and rb['stopped']
    assert abs(ra['l_flow_final'] - rb['l_flow_final']) < LFLOW_DX


def test_an_l_flow_restarted_on_two_ranks_ends_where_the_run_ends(tmp_path):
    """The L-flow to 1 s on two ranks, and again from its dump at step
    250 on two ranks: the same front history (the part before the restart
    read back, the rest computed again on a new partition, so equal to
    the solver tolerance, not to the bit) and the same tracer paths
    (matched by uid across ranks)."""
    scene = 'isph_bingham.examples.l_flow'
    whole, again = tmp_path / 'whole', tmp_path / 'again'
    q = run(whole, '--tf', '1.0', '--pfreq', '250', '--no-vtk', scene=scene)
    assert q.returncode == 0, q.stderr[-2000:]
    mid = sorted(whole.glob('l_flow*_00250.npz'))[0]
    q = run(again, '--tf', '1.0', '--pfreq', '250', '--no-vtk',
            '--restart-file', str(mid), scene=scene)
    assert q.returncode == 0, q.stderr[-2000:]
    a, b = fronts(whole, 'l_flow'), fronts(again, 'l_flow')
    assert a.shape == b.shape
    assert np.abs(a - b).max() < 1e-6
    ta, tb = (np.load(d / 'tracers.npz') for d in (whole, again))
    assert (ta['uid'] == tb['uid']).all()
    assert np.abs(ta['x'] - tb['x']).max() < 1e-6


@pytest.mark.parametrize('name', ['water_at_rest', 'bingham_collapse',
                                  'channel_collapse', 'slump_flow', 'l_box'])
def test_every_scene_on_two_ranks_takes_the_serial_steps(tmp_path, name):
    """Each other scene, 2D and 3D, for 20 steps on two ranks: every
    fluid particle (matched by uid) where the serial run puts it, within
    1e-7 m, and its velocity within 1e-6 m/s (measured: 1.5e-10 m and
    1.4e-8 m/s at most). The periodic Poiseuille channel is refused on
    ranks in one line."""
    from pysph.solver.utils import load
    scene = 'isph_bingham.examples.' + name
    last = {}
    for ranks in (1, 2):
        out = tmp_path / str(ranks)
        q = run(out, '--max-steps', '20', '--no-vtk', ranks=ranks,
                scene=scene)
        assert q.returncode == 0, q.stderr[-2000:]
        f = load(str(sorted(out.glob('*_00020.npz'))[0]))['arrays']['fluid']
        order = np.argsort(f.uid)
        last[ranks] = {k: getattr(f, k)[order]
                       for k in ('uid', 'x', 'y', 'z', 'u', 'v', 'w')}
    a, b = last[1], last[2]
    assert (a['uid'] == b['uid']).all()
    assert max(np.abs(a[k] - b[k]).max() for k in 'xyz') < 1e-7
    assert max(np.abs(a[k] - b[k]).max() for k in 'uvw') < 1e-6


def test_a_periodic_scene_is_refused_on_ranks_in_one_line(tmp_path):
    q = run(tmp_path, scene='isph_bingham.examples.bingham_poiseuille')
    assert q.returncode == 2
    lines = [ln for ln in q.stderr.splitlines() if ln.startswith('error')]
    assert len(lines) == 1 and 'periodic' in lines[0], q.stderr[-2000:]


def test_anderson_mixed_viscosity_is_refused_on_ranks_in_one_line(tmp_path):
    # its least squares would be each rank's own
    q = run(tmp_path, '--viscosity-iterations', '5', '--viscosity-anderson',
            '3', scene='isph_bingham.examples.l_flow')
    assert q.returncode == 2
    lines = [ln for ln in q.stderr.splitlines() if ln.startswith('error')]
    assert len(lines) == 1 and '--viscosity-anderson' in lines[0], \
        q.stderr[-2000:]


@pytest.mark.parametrize('args, says', [
    (('--dx', '-1'), 'error: --dx = -1.0 m is outside the allowed range'),
    (('--bogus',), 'error: unrecognized arguments: --bogus')])
def test_bad_input_on_two_ranks_is_one_line(tmp_path, args, says):
    """Every rank reads the same bad command line; one of them says so
    (before, each rank printed the line and the usage)."""
    q = run(tmp_path, *args)
    assert q.returncode == 2
    lines = [ln for ln in q.stderr.splitlines()
             if ln.startswith('error') or 'error:' in ln]
    assert len(lines) == 1 and says in lines[0], q.stderr[-2000:]
    assert q.stderr.count('usage:') <= 1
