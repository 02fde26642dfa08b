"""VTK output and PyVista viewers, read back and rendered for real."""
import glob
import os
import subprocess
import sys

import numpy as np
import pytest
import pyvista as pv
from pysph.solver.utils import get_files, load

from conftest import run_example
from isph_bingham import viewer
from isph_bingham.output import SCALARS, convert, read_pvd, write_pathlines


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp('db')
    run_example('water_dam_break', out, '--tf', 0.1, '--pfreq', 10)
    return out


def test_every_dump_has_a_vtp_per_array_equal_to_the_pysph_output(run):
    files = get_files(str(run))
    entries = read_pvd(os.path.join(run, 'vtk', 'water_dam_break.pvd'))
    assert len(entries) == 3 * len(files)
    for f in files:
        data = load(f)
        count = data['solver_data']['count']
        for name, pa in data['arrays'].items():
            mesh = pv.read(os.path.join(run, 'vtk', 'water_dam_break_%s_%06d.vtp'
                                        % (name, count)))
            assert np.array_equal(mesh.points[:, 0], pa.x)
            assert np.array_equal(mesh.points[:, 1], pa.y)
            vel = mesh.point_data['velocity']
            assert np.array_equal(vel, np.column_stack([pa.u, pa.v, pa.w]))
            for prop in ('p', 'n', 'pid'):
                assert np.array_equal(mesh.point_data[prop], pa.get(prop))
            # every dumped scalar (water: eta_eff and surf; no strain rate,
            # which the one-pass viscous term does not compute)
            shared = [k for k in SCALARS if k in pa.output_property_arrays]
            if name == 'fluid':
                assert {'eta_eff', 'surf'} <= set(shared)
            for prop in shared:
                assert np.array_equal(mesh.point_data[prop], pa.get(prop))


def test_pvd_lists_every_dump_in_time_order(run):
    entries = read_pvd(os.path.join(run, 'vtk', 'water_dam_break.pvd'))
    times = [t for t, _, _ in entries]
    assert times == sorted(times)
    dump_times = sorted(load(f)['solver_data']['t']
                        for f in get_files(str(run)))
    assert sorted(set(times)) == pytest.approx(dump_times)
    assert all(os.path.exists(f) for _, _, f in entries)
    assert not glob.glob(os.path.join(run, 'vtk', '*.part*'))


def test_conversion_of_existing_output_gives_the_same_files(run, tmp_path):
    for f in get_files(str(run)):
        os.symlink(f, tmp_path / os.path.basename(f))
    pvd = convert(str(tmp_path))
    a = read_pvd(pvd)
    b = read_pvd(os.path.join(run, 'vtk', 'water_dam_break.pvd'))
    assert [(t, p) for t, p, _ in a] == [(t, p) for t, p, _ in b]
    for (_, _, fa), (_, _, fb) in zip(a, b):
        ma, mb = pv.read(fa), pv.read(fb)
        assert np.array_equal(ma.points, mb.points)
        assert np.array_equal(ma.point_data['p'], mb.point_data['p'])


def not_background(png):
    """Fraction of pixels that differ from the top-left (background) one."""
    img = pv.read(png).point_data.active_scalars
    img = np.asarray(img).reshape(-1, img.shape[-1] if img.ndim > 1 else 1)
    return float((np.abs(img - img[0]).sum(axis=1) > 0).mean())


def test_offscreen_snapshot_is_a_real_render(run, tmp_path):
    png = viewer.snapshot(os.path.join(run, 'vtk', 'water_dam_break.pvd'),
                          str(tmp_path / 's.png'), scalar='p')
    assert not_background(png) > 0.05


def test_pathlines_are_polylines(tmp_path):
    t = np.linspace(0, 1, 5)
    x = np.column_stack([t, 2 * t])
    y = np.column_stack([t ** 2, -t])
    path = write_pathlines(str(tmp_path / 'p.vtp'), x, y, [7, 9],
                           layer=[0, 2])
    mesh = pv.read(path)
    assert mesh.n_cells == 2 and mesh.n_points == 10
    assert list(mesh.cell_data['tracer']) == [7, 9]
    assert np.allclose(mesh.points[:5, 1], t ** 2)
    png = viewer.pathlines(path, str(tmp_path / 'p.png'))
    assert not_background(png) > 0.001


def test_view_command_writes_pictures(run):
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                        str(run), '--scalar', 'velocity', '--gif'],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert os.path.getsize(os.path.join(run, 'view_velocity.png')) > 1000
    assert os.path.getsize(os.path.join(run, 'view_velocity.gif')) > 1000


def test_a_free_surface_of_a_2d_run_is_refused_in_one_line(run):
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                        str(run), '--surface'], capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and 'needs a 3D run' in lines[0], p.stderr


def test_view_of_a_missing_directory_is_one_line(tmp_path):
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                        str(tmp_path / 'nope')], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.startswith('error: ')


def test_categorical_fields_get_one_colour_per_category(run, tmp_path):
    # the dam break's free-surface flag: two categories, two colours from
    # viewer.CATEGORIES, and none of the continuous map's yellow end
    from matplotlib.colors import to_rgb
    png = viewer.snapshot(os.path.join(run, 'vtk', 'water_dam_break.pvd'),
                          str(tmp_path / 'c.png'), scalar='surf')
    img = np.asarray(pv.read(png).point_data.active_scalars)[:, :3]
    colours = {tuple(int(255 * c + 0.5) for c in to_rgb(col))
               for _, _, col in viewer.CATEGORIES['surf']}

    def present(rgb):
        return bool((np.abs(img.astype(int) - rgb).sum(axis=1) < 30).any())
    assert all(present(c) for c in colours)
    assert not present((253, 231, 37))          # viridis' top colour
