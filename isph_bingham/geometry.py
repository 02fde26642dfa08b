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
    """(boundary_xy, wall_xy) around the union of boxes ``interior``.

    ``clip`` = (lo, hi) bounds the solid lattice (an open top is made by an
    interior box reaching above ``clip``'s top).
    """
    lo = [c - nlayers * dx for c in clip[0]]
    hi = [c + nlayers * dx for c in clip[1]]
    pts = lattice(lo, hi, dx)
    d = np.min([box_distance(pts, b) for b in interior], axis=0)
    bnd = (d > 0) & (d < dx)
    wall = (d >= dx) & (d < nlayers * dx)
    return [c[bnd] for c in pts], [c[wall] for c in pts]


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


def tank(fluid_width, fluid_height, tank_width, tank_height, dx, rho0, hdx,
         dim=2):
    """Open-top 2D tank [0, tank_width] x [0, tank_height] with a fluid block
    [0, fluid_width] x [0, fluid_height] in its lower left corner.

    Returns fluid, boundary and wall particle arrays.
    """
    check_fits('fluid width', fluid_width, dx)
    check_fits('fluid height', fluid_height, dx)
    if fluid_width > tank_width + 1e-12 or fluid_height > tank_height + 1e-12:
        raise InputError('the fluid block (%g x %g m) does not fit in the tank '
                         '(%g x %g m)' % (fluid_width, fluid_height,
                                          tank_width, tank_height))
    nl = wall_layers(hdx)
    fx, fy = lattice([0.0, 0.0], [fluid_width, fluid_height], dx)
    interior = [([0.0, 0.0], [tank_width, tank_height + 10 * nl * dx])]
    (bx, by), (wx, wy) = solid_layers(interior, dx, nl,
                                      ([0.0, 0.0], [tank_width, tank_height]))
    fluid = make_array('fluid', [fx, fy], dx, rho0, hdx, dim)
    boundary = make_array('boundary', [bx, by], dx, rho0, hdx, dim)
    wall = make_array('wall', [wx, wy], dx, rho0, hdx, dim)
    return fluid, boundary, wall
