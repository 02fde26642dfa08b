"""The 3D scenes against their references.

Slump flow (the Abrams cone lifted off a plate): the arrested spread
against the thin-pancake spread of Roussel and Coussot (2005) for the same
volume; the 3D picture is a real render. The measured values at every
resolution are in docs/validation.md.
"""
import os
import subprocess
import sys

import imageio.v2 as imageio

from conftest import results, run_example


def test_slump_flow_stops_at_the_roussel_coussot_spread(tmp_path):
    # dx = 25 mm (360 particles), the defaults otherwise: tau_y 150 Pa,
    # eta_p 50 Pa s. Measured: at rest at 487 mm, +0.3 % of the reference
    # 486 mm, by t = 1.8 s. Without the yield stress (--tau-y 0) it
    # spreads on to 832 mm by t = 30 s and has not stopped
    run_example('slump_flow', tmp_path, '--dx', 0.025)
    r = results(tmp_path)
    assert r['parameters']['dim'] == 3
    assert r['stopped'] and r['guard']['steps_checked'] == r['monitor']['steps']
    assert r['escaped'] == 0
    assert abs(r['spread_error']) < 0.05, r['spread_error']
    lo, hi = r['spread_final_band']
    assert lo <= r['spread_final'] <= hi and hi - lo <= 0.01 * hi
    assert r['t500'] is None            # it never reaches 500 mm
    png = tmp_path / 'slump_flow_3d.png'          # the free surface
    assert os.path.exists(png) and imageio.imread(png).std() > 0
    # the viewer's 3D cameras on the same run, particles only
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'view',
                        str(tmp_path), '--scalar', 'velocity', '--view',
                        'top', '--no-solids'], capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert imageio.imread(tmp_path / 'view_velocity.png').std() > 0


def test_channel_collapse_stops_at_the_side_wall_arrested_state(tmp_path):
    # the defaults: W = 0.1 m (10 particles across), dx = 10 mm, tau_y 50
    # Pa. Measured: at rest at 0.318 m, -2.9 % of the side-wall state
    # 0.328 m; the 2D (no side walls) runout is 0.370 m. At 5 particles
    # across (W = 0.05 m) the error is -9.7 % (docs/validation.md)
    run_example('channel_collapse', tmp_path, '--no-vtk')
    r = results(tmp_path)
    assert r['stopped'] and r['guard']['steps_checked'] == r['monitor']['steps']
    assert abs(r['runout_error']) < 0.05, r['runout_error']
    # the side walls hold it back: well short of the 2D runout
    assert r['runout'] < 0.9 * r['runout_2d']
