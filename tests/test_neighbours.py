"""Neighbour lists kept with a skin (isph_bingham/neighbours.py): while no
particle has moved more than half the skin, the kept lists hold every pair
closer than the kernel radius; one step further and they are rebuilt."""
import numpy as np
from pysph.base.nnps import LinkedListNNPS
from pysph.base.utils import get_particle_array
from cyarray.api import UIntArray

from isph_bingham.neighbours import NeighbourSkin

# 2 H is just below the diagonal distance 2 sqrt(2) DX of the lattice, so
# a small displacement brings such pairs into the kernel radius
DX, H, SKIN = 0.1, 0.139, 0.05
GOLDEN = 0.5 * (np.sqrt(5.0) - 1.0)


def arrays():
    x, y = np.mgrid[0:2:DX, 0:1:DX]
    fluid = get_particle_array(name='fluid', x=x.ravel(), y=y.ravel(), h=H)
    xw = np.arange(-0.3, 2.3, DX)
    wall = get_particle_array(name='wall', x=xw, y=np.full_like(xw, -DX),
                              h=H)
    return [fluid, wall]


def missing_pairs(nnps, pairs, R):
    """Pairs closer than R (brute force, current positions) that the
    neighbour lists lack."""
    pas = nnps.particles
    nbrs = UIntArray()
    missing = 0
    for d, s in pairs:
        dst, src = pas[d], pas[s]
        nnps.set_context(s, d)
        for i in range(dst.get_number_of_particles()):
            nnps.get_nearest_particles(s, d, i, nbrs)
            listed = set(nbrs.get_npy_array().tolist())
            r2 = (src.x - dst.x[i]) ** 2 + (src.y - dst.y[i]) ** 2
            missing += len(set(np.where(r2 < R * R)[0].tolist()) - listed)
    return missing


def test_kept_lists_hold_every_pair_until_half_the_skin_is_used():
    pas = arrays()
    nnps = LinkedListNNPS(dim=2, particles=pas, radius_scale=2.0, cache=True)
    pairs = [(0, 0), (0, 1), (1, 0)]
    skin = NeighbourSkin(nnps, pairs, SKIN)
    assert nnps.radius_scale == 2.0 * (1 + SKIN)
    assert skin.stale()                    # nothing built yet
    skin.update()
    assert not skin.stale()
    limit = np.sqrt(skin.limit2)
    assert np.isclose(limit, 0.5 * SKIN * 2.0 * H)
    # lists searched to the kernel radius only, built at the same positions
    plain = LinkedListNNPS(dim=2, particles=arrays(), radius_scale=2.0,
                           cache=True)
    plain.update()
    assert missing_pairs(plain, pairs, 2.0 * H) == 0
    # every fluid particle moves 0.99 of the limit, in directions spread
    # around the circle (a fixed sequence, no random numbers)
    n = pas[0].get_number_of_particles()
    x0, y0 = pas[0].x.copy(), pas[0].y.copy()
    angle = 2 * np.pi * ((np.arange(n) * GOLDEN) % 1.0)
    for f in (pas[0], plain.particles[0]):
        f.x[:] += 0.99 * limit * np.cos(angle)
        f.y[:] += 0.99 * limit * np.sin(angle)
    assert not skin.stale()
    assert missing_pairs(nnps, pairs, 2.0 * H) == 0
    assert missing_pairs(plain, pairs, 2.0 * H) > 0     # the skin matters
    f = pas[0]
    # one particle past the limit: rebuilt
    f.x[7], f.y[7] = x0[7] + 1.01 * limit, y0[7]
    assert skin.stale()
    skin.update()
    assert not skin.stale() and skin.builds == 2


def test_a_serial_build_leaves_the_thread_count_as_it_was():
    from pysph.base.nnps_base import get_number_of_threads
    before = get_number_of_threads()
    pas = arrays()
    nnps = LinkedListNNPS(dim=2, particles=pas, radius_scale=2.0, cache=True)
    skin = NeighbourSkin(nnps, [(0, 0), (0, 1)], SKIN)
    assert skin.threads == 1               # no --openmp: one thread
    skin.update()
    assert get_number_of_threads() == before


def test_a_changed_particle_count_rebuilds():
    pas = arrays()
    nnps = LinkedListNNPS(dim=2, particles=pas, radius_scale=2.0, cache=True)
    skin = NeighbourSkin(nnps, [(0, 0)], SKIN)
    skin.update()
    pas[0].remove_particles(np.array([0], dtype=np.uint32))
    assert skin.stale()


def test_a_pair_of_arrays_at_rest_keeps_its_list():
    pas = arrays()
    nnps = LinkedListNNPS(dim=2, particles=pas, radius_scale=2.0, cache=True)
    pairs = [(0, 0), (0, 1), (1, 0), (1, 1)]
    skin = NeighbourSkin(nnps, pairs, SKIN)
    skin.update()
    assert skin.last_built == pairs        # the first update builds all
    limit = np.sqrt(skin.limit2)
    f, w = pas
    # the fluid moves past the limit, the wall stays: only the pairs with
    # the fluid are searched again, and every list still holds every pair
    f.x[:] += 1.01 * limit
    assert skin.stale()
    skin.update()
    assert skin.last_built == [(0, 0), (0, 1), (1, 0)]
    assert skin.pairs_kept == 1
    # kept, not searched again when first asked for: spread the wall apart
    # behind the lists' back and its own list still names its neighbours
    xw = w.x.copy()
    w.x[:] *= 10.0
    nbrs = UIntArray()
    nnps.set_context(1, 1)
    nnps.get_nearest_particles(1, 1, 5, nbrs)
    assert sorted(nbrs.get_npy_array().tolist()) == [3, 4, 5, 6, 7]
    w.x[:] = xw
    assert missing_pairs(nnps, pairs, 2.0 * H) == 0
    # the wall moves by the smallest step there is: its pairs are redone
    # (bitwise equality, not the skin limit, decides what is kept)
    w.x[3] = np.nextafter(w.x[3], np.inf)
    skin.update()
    assert skin.last_built == [(0, 1), (1, 0), (1, 1)]
    # and a wall moved far, rebuilt, lists every pair at its new place
    w.y[:] -= 0.5 * H
    skin.update()
    assert (1, 1) in skin.last_built
    assert missing_pairs(nnps, pairs, 2.0 * H) == 0
