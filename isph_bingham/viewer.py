"""PyVista viewers: off-screen PNG snapshots, GIF animations, pathlines,
and an interactive window where a display exists.

Headless machines render off-screen with VTK's own off-screen support
(the VTK wheel falls back to EGL/OSMesa when there is no X display).
"""
import os

import numpy as np

from .output import read_pvd

#: arrays whose values are categories: name -> ((value, label, colour), ...)
CATEGORIES = {
    'layer': ((0, 'lower', 'tab:red'), (1, 'middle', 'tab:green'),
              (2, 'upper', 'tab:blue')),
    'yielded': ((0, 'plug', 'lightsteelblue'), (1, 'yielded', 'firebrick')),
    'surf': ((0, 'interior', 'lightgray'), (1, 'free surface', 'black')),
    'kind': ((0, 'fluid', 'tab:blue'), (1, 'boundary', 'gray'),
             (2, 'wall', 'lightgray')),
}


def _pv(offscreen=True):
    import pyvista as pv
    import vtk
    if offscreen:
        pv.OFF_SCREEN = True
    vtk.vtkObject.GlobalWarningDisplayOff()   # "bad X server connection"
    return pv


def has_display():
    return bool(os.environ.get('DISPLAY') or os.environ.get('WAYLAND_DISPLAY'))


def frames(pvd_path):
    """{time: {part: file}} of a .pvd, times ascending."""
    out = {}
    for t, part, f in read_pvd(pvd_path):
        out.setdefault(t, {})[part] = f
    return dict(sorted(out.items()))


def _categorical(pl, mesh, scalar, point_size):
    """One colour per category of ``scalar`` and a legend naming them (a
    continuous colour bar would read 0.0 ... 2.0 for three layers)."""
    data = np.rint(np.asarray(mesh.point_data[scalar])).astype(int)
    legend = []
    for value, label, colour in CATEGORIES[scalar]:
        sel = np.where(data == value)[0]
        if len(sel):
            pl.add_points(mesh.extract_points(sel, adjacent_cells=False),
                          color=colour, point_size=point_size,
                          render_points_as_spheres=True)
            legend.append([label, colour])
    if legend:
        pl.add_legend(legend, bcolor='white', face='circle',
                      size=(0.16, 0.05 * len(legend) + 0.02), loc='upper right')


#: camera of each view: 2D runs are drawn in their x-y plane; a 3D run
#: (y up) from the side, obliquely or from above
VIEWS = ('xy', 'iso', 'top')


def _camera(pl, view):
    if view == 'iso':
        pl.view_isometric()
        pl.camera.up = (0.0, 1.0, 0.0)
        return
    if view == 'top':
        pl.view_xz(negative=True)
    else:
        pl.view_xy()
    pl.camera.parallel_projection = True


def free_surface(mesh, scale=2.0):
    """A closed surface around the particles of ``mesh`` (3D): the
    boundary of their alpha-shape tetrahedralisation (alpha = ``scale``
    x the smoothing length h), carrying the particles' arrays."""
    if np.ptp(np.asarray(mesh.points)[:, 2]) == 0.0:
        raise ValueError('a free surface needs a 3D run (these particles '
                         'lie in a plane)')
    h = float(np.median(mesh.point_data['h'])) if 'h' in mesh.point_data \
        else None
    tets = mesh.delaunay_3d(alpha=scale * h if h else 0.0)
    return tets.extract_surface(algorithm='dataset_surface')


def _scene(pl, files, scalar, clim, point_size, view='xy', solids=True,
           surface=False):
    pv = _pv()
    for part, f in sorted(files.items()):
        if part != 'fluid' and not solids:
            continue
        mesh = pv.read(f)
        if part == 'fluid' and surface:
            data = mesh.point_data.get(scalar)
            if data is not None and data.ndim == 2:
                mesh.point_data[scalar + '_magnitude'] = np.linalg.norm(
                    data, axis=1)
                scalar = scalar + '_magnitude'
            surf = free_surface(mesh)
            cat = scalar in CATEGORIES
            pl.add_mesh(surf, scalars=scalar if scalar in surf.point_data
                        else None, clim=clim,
                        cmap='coolwarm' if cat else 'viridis',
                        smooth_shading=True,
                        scalar_bar_args=dict(title=scalar, vertical=False,
                                             position_x=0.25,
                                             position_y=0.04, width=0.5))
            continue
        if part == 'fluid' and scalar in mesh.point_data and \
                scalar in CATEGORIES:
            _categorical(pl, mesh, scalar, point_size)
        elif part == 'fluid' and scalar in mesh.point_data:
            data = mesh.point_data[scalar]
            if data.ndim == 2:
                data = np.linalg.norm(data, axis=1)
            pl.add_points(mesh, scalars=data, clim=clim, point_size=point_size,
                          render_points_as_spheres=True, cmap='viridis',
                          scalar_bar_args=dict(title=scalar, vertical=False,
                                               position_x=0.25,
                                               position_y=0.04, width=0.5))
        else:
            pl.add_points(mesh, color='lightgray' if part == 'wall' else 'gray',
                          point_size=point_size * 0.8)
    _camera(pl, view)
    # leave room above and below the particles for the title and the bar
    pl.camera.zoom(0.85)


def _title(pl, t, scalar):
    """A title inside the window, top left, in a font that fits it."""
    pl.add_text('t = %.4g s   %s' % (t, scalar), position='upper_left',
                font_size=10)


def _clim(frames_, scalar):
    pv = _pv()
    lo, hi = np.inf, -np.inf
    for files in frames_.values():
        f = files.get('fluid')
        if f is None:
            continue
        m = pv.read(f)
        if scalar in m.point_data:
            d = m.point_data[scalar]
            d = np.linalg.norm(d, axis=1) if d.ndim == 2 else d
            lo, hi = min(lo, float(d.min())), max(hi, float(d.max()))
    return (lo, hi) if lo < hi else None


def snapshot(pvd_path, png, scalar='p', time=None, size=(1000, 700),
             point_size=6.0, view='xy', solids=True, surface=False):
    """Render one dump (the last, or the nearest to ``time``) to a PNG,
    seen as ``view`` (one of VIEWS), with or without the solid
    particles, the fluid as particles or (3D, ``surface``) as its
    reconstructed free surface (:func:`free_surface`)."""
    pv = _pv()
    fr = frames(pvd_path)
    times = np.array(list(fr))
    t = times[-1] if time is None else times[np.argmin(abs(times - time))]
    pl = pv.Plotter(off_screen=True, window_size=size)
    _scene(pl, fr[t], scalar, None, point_size, view, solids, surface)
    _title(pl, t, scalar)
    pl.screenshot(png)
    pl.close()
    return png


def animate(pvd_path, gif, scalar='p', size=(800, 560), point_size=5.0,
            fps=10):
    """All dumps of a run as a GIF (fixed colour range over the run)."""
    pv = _pv()
    fr = frames(pvd_path)
    clim = _clim(fr, scalar)
    pl = pv.Plotter(off_screen=True, window_size=size)
    pl.open_gif(gif, fps=fps)
    for t, files in fr.items():
        pl.clear()
        _scene(pl, files, scalar, clim, point_size)
        _title(pl, t, scalar)
        pl.write_frame()
    pl.close()
    return gif


def pathlines(vtp_path, png, size=(1000, 700)):
    """Picture of tracer pathlines (a .vtp of polylines)."""
    pv = _pv()
    mesh = pv.read(vtp_path)
    pl = pv.Plotter(off_screen=True, window_size=size)
    scal = 'layer' if 'layer' in mesh.cell_data else None
    pl.add_mesh(mesh, scalars=scal, line_width=2, cmap='coolwarm')
    pl.view_xy()
    pl.screenshot(png)
    pl.close()
    return png


def interactive(pvd_path, scalar='p'):
    """Open a window on the last dump (needs a display)."""
    pv = _pv(offscreen=False)
    fr = frames(pvd_path)
    pl = pv.Plotter()
    _scene(pl, fr[list(fr)[-1]], scalar, None, 6.0)
    pl.show()
