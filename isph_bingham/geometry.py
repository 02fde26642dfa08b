"""Fixed-lattice geometry: fluid blocks and MPS-style solid layers from dx.

A container is the union of axis-aligned boxes (its *interior*). Lattice
points ``(i + 1/2) dx`` outside it whose Chebyshev distance to the interior
is below ``dx`` form the **boundary** layer (in the PPE); those below
``nlayers dx`` form the **wall** layers (number density only). The corners
are filled, so every fluid particle near a wall has a full kernel support.
No random numbers: everything is a lattice.
"""
import numpy as np
from pysph.base.utils import get_particle_array

from .errors import InputError


def wall_layers(hdx, radius_scale=2.0):
    """Number of solid layers that cover the kernel support 2h."""
    return int(np.ceil(radius_scale * hdx))


def lattice(lo, hi, dx):
    """Cell-centred lattice points ``lo + (i + 1/2) dx`` inside [lo, hi]."""
    axes = []
    for a, b in zip(lo, hi):
        n = int(np.floor((b - a) / dx + 1e-9))
        axes.append(a + (np.arange(n) + 0.5) * dx)
    grids = np.meshgrid(*axes, indexing='ij')
    return [g.ravel() for g in grids]


def box_distance(points, box):
    """Chebyshev distance of points to an axis-aligned box (0 inside)."""
    lo, hi = box
    d = np.zeros(len(points[0]))
    for c, a, b in zip(points, lo, hi):
        d = np.maximum(d, np.maximum(a - c, c - b))
    return np.maximum(d, 0.0)


def solid_layers(interior, dx, nlayers, clip):
    """(boundary_xy, wall_xy, boundary_d, wall_d) around the union of boxes
    ``interior``: coordinates, and each point's distance to the interior
    (the wall surface; Chebyshev, so a corner point counts its larger
    offset).

    ``clip`` = (lo, hi) bounds the solid lattice (an open top is made by an
    interior box reaching above ``clip``'s top).
    """
    lo = [c - nlayers * dx for c in clip[0]]
    hi = [c + nlayers * dx for c in clip[1]]
    pts = lattice(lo, hi, dx)
    d = np.min([box_distance(pts, b) for b in interior], axis=0)
    bnd = (d > 0) & (d < dx)
    wall = (d >= dx) & (d < nlayers * dx)
    return [c[bnd] for c in pts], [c[wall] for c in pts], d[bnd], d[wall]


def make_array(name, coords, dx, rho0, hdx, dim, **extra):
    """A particle array on lattice coordinates with m = rho0 dx^dim."""
    n = len(coords[0])
    xyz = {k: v for k, v in zip('xyz', coords)}
    pa = get_particle_array(name=name, m=np.full(n, rho0 * dx ** dim),
                            rho=np.full(n, rho0), h=np.full(n, hdx * dx),
                            **xyz, **extra)
    return pa


def check_fits(name, length, dx, minimum=2):
    """Refuse a geometry that the lattice cannot resolve."""
    if not np.isfinite(length) or length <= 0:
        raise InputError('%s = %r m must be > 0' % (name, length))
    if length / dx < minimum - 1e-9:
        raise InputError('%s = %g m holds fewer than %d particles at dx = %g m'
                         % (name, length, minimum, dx))


def _check_depth(dim, depth):
    if dim == 3 and (depth is None or not np.isfinite(depth) or depth <= 0):
        raise InputError('a 3D scene needs a width along z > 0 (got %r m)'
                         % (depth,))


def _extrude(lo, hi, dim, depth):
    """Boxes of a 2D section extruded to [0, depth] along z in 3D."""
    _check_depth(dim, depth)
    if dim == 2:
        return list(lo), list(hi)
    return list(lo) + [0.0], list(hi) + [depth]


def container(interior, clip, dx, hdx, dim=2, depth=None, top=None):
    """Boundary and wall coordinates of a container whose inside is the
    union of the 2D section boxes ``interior`` [(lo, hi), ...], clipped to
    the section box ``clip`` and, in 3D, extruded to [0, depth] along z
    (side walls included). Solid points above ``top`` (an open top whose
    walls end there) are dropped. Returns (boundary coords, wall coords,
    boundary distances, wall distances to the wall surface)."""
    nl = wall_layers(hdx)
    boxes = [_extrude(lo, hi, dim, depth) for lo, hi in interior]
    clip = _extrude(clip[0], clip[1], dim, depth)
    bnd, wall, db, dw = solid_layers(boxes, dx, nl, clip)
    if top is not None:
        kb, kw = bnd[1] <= top, wall[1] <= top
        bnd, db = [c[kb] for c in bnd], db[kb]
        wall, dw = [c[kw] for c in wall], dw[kw]
    return bnd, wall, db, dw


def tank(fluid_width, fluid_height, tank_width, tank_height, dx, rho0, hdx,
         dim=2, depth=None):
    """Open-top tank [0, tank_width] x [0, tank_height] (x [0, depth] in
    3D) with a fluid block [0, fluid_width] x [0, fluid_height] in its
    lower left corner.

    Returns fluid, boundary and wall particle arrays.
    """
    check_fits('fluid width', fluid_width, dx)
    check_fits('fluid height', fluid_height, dx)
    if fluid_width > tank_width + 1e-12 or fluid_height > tank_height + 1e-12:
        raise InputError('the fluid block (%g x %g m) does not fit in the tank '
                         '(%g x %g m)' % (fluid_width, fluid_height,
                                          tank_width, tank_height))
    nl = wall_layers(hdx)
    lo, hi = _extrude([0.0, 0.0], [fluid_width, fluid_height], dim, depth)
    fcoords = lattice(lo, hi, dx)
    bc, wc, db, dw = container(
        [([0.0, 0.0], [tank_width, tank_height + 10 * nl * dx])],
        ([0.0, 0.0], [tank_width, tank_height]), dx, hdx, dim, depth)
    fluid = make_array('fluid', fcoords, dx, rho0, hdx, dim)
    boundary = make_array('boundary', bc, dx, rho0, hdx, dim, wdist=db)
    wall = make_array('wall', wc, dx, rho0, hdx, dim, wdist=dw)
    return fluid, boundary, wall


def l_box(hopper_width, hopper_height, fill_height, channel_height,
          channel_length, dx, rho0, hdx, dim=2, depth=None):
    """L-box: a hopper [0, hopper_width] x [0, hopper_height] filled to
    ``fill_height``, open at its foot into a channel of ``channel_height``
    running to x = hopper_width + channel_length, closed at its end; in 3D
    both are ``depth`` wide along z. The hopper's walls end one layer
    stack above its height; the gate is not modelled (lifted at t = 0).

    Returns fluid, boundary and wall particle arrays; the fluid carries
    ``layer`` (0 lower, 1 middle, 2 upper third of the fill).
    """
    for name, val in (('--hopper-width', hopper_width),
                      ('--fill-height', fill_height),
                      ('--channel-height', channel_height),
                      ('--channel-length', channel_length)):
        check_fits(name, val, dx, minimum=3)
    nl = wall_layers(hdx)
    L = hopper_width + channel_length
    interior = [([0.0, 0.0], [hopper_width, hopper_height + 10 * nl * dx]),
                ([0.0, 0.0], [L, channel_height])]
    bc, wc, db, dw = container(interior, ([0.0, 0.0], [L, hopper_height]),
                               dx, hdx, dim, depth,
                               top=hopper_height + nl * dx)
    lo, hi = _extrude([0.0, 0.0], [hopper_width, fill_height], dim, depth)
    fc = lattice(lo, hi, dx)
    layer = np.minimum((3 * fc[1] / fill_height).astype(int), 2).astype(float)
    fluid = make_array('fluid', fc, dx, rho0, hdx, dim, layer=layer)
    return (fluid, make_array('boundary', bc, dx, rho0, hdx, dim, wdist=db),
            make_array('wall', wc, dx, rho0, hdx, dim, wdist=dw))


def channel(half_width, length, dx, rho0, hdx, dim=2, depth=None):
    """Plane channel |y| < half_width, x in [0, length) (periodic in x,
    the caller's DomainManager), walls of ``wall_layers(hdx)`` layers above
    and below; in 3D [0, depth) along z (periodic there too).

    Returns fluid, boundary (first layer) and wall particle arrays.
    """
    check_fits('--half-width', half_width, dx, minimum=4)
    nl = wall_layers(hdx)
    H = half_width
    ext = [] if dim == 2 else [0.0]
    top_ext = [] if dim == 2 else [depth]
    _check_depth(dim, depth)
    fc = lattice([0.0, -H] + ext, [length, H] + top_ext, dx)
    bot = lattice([0.0, -H - nl * dx] + ext, [length, -H] + top_ext, dx)
    top = lattice([0.0, H] + ext, [length, H + nl * dx] + top_ext, dx)
    sc = [np.concatenate([b, t]) for b, t in zip(bot, top)]
    first = np.abs(np.abs(sc[1]) - (H + 0.5 * dx)) < 1e-9 * dx + 1e-12
    # distance of each solid particle to the wall surface |y| = H
    wd = np.abs(sc[1]) - H
    return (make_array('fluid', fc, dx, rho0, hdx, dim),
            make_array('boundary', [c[first] for c in sc], dx, rho0, hdx,
                       dim, wdist=wd[first]),
            make_array('wall', [c[~first] for c in sc], dx, rho0, hdx, dim,
                       wdist=wd[~first]))


def cone(bottom_radius, top_radius, height, plate_radius, dx, rho0, hdx,
         dim=3):
    """A frustum of fluid (``bottom_radius`` at y = 0, ``top_radius`` at
    ``height``, axis along y through the origin) on a square plate of
    half-width ``plate_radius`` (a trapezoid on a floor in 2D). The cone
    itself is lifted at t = 0 and not modelled.

    Returns fluid, boundary and wall particle arrays.
    """
    for name, val in (('cone bottom radius', bottom_radius),
                      ('cone height', height)):
        check_fits(name, val, dx, minimum=3)
    if not (0 < top_radius <= bottom_radius):
        raise InputError('cone top radius %r m must be in (0, bottom radius '
                         '%g m]' % (top_radius, bottom_radius))
    if plate_radius < bottom_radius + dx:
        raise InputError('the cone (bottom radius %g m) is larger than the '
                         'plate (half-width %g m)' % (bottom_radius,
                                                      plate_radius))
    nl = wall_layers(hdx)
    R, P = bottom_radius, plate_radius
    if dim == 2:
        fc = lattice([-R, 0.0], [R, height], dx)
        r = np.abs(fc[0])
    else:
        fc = lattice([-R, 0.0, -R], [R, height, R], dx)
        r = np.hypot(fc[0], fc[2])
    inside = r <= R - (R - top_radius) * fc[1] / height
    fc = [c[inside] for c in fc]
    lo = [-P - nl * dx, -nl * dx] + ([] if dim == 2 else [-P - nl * dx])
    hi = [P + nl * dx, 0.0] + ([] if dim == 2 else [P + nl * dx])
    sc = lattice(lo, hi, dx)
    first = sc[1] > -dx
    wd = -sc[1]                      # below the plate's surface y = 0
    return (make_array('fluid', fc, dx, rho0, hdx, dim),
            make_array('boundary', [c[first] for c in sc], dx, rho0, hdx,
                       dim, wdist=wd[first]),
            make_array('wall', [c[~first] for c in sc], dx, rho0, hdx, dim,
                       wdist=wd[~first]))
