"""Holes, regions and the domain: which triangles of a constrained triangulation are kept.

The segments cut the triangulation (ghost triangles included) into components that a flood
reaches without crossing a segment (Triangle's "virus" spreading from hole seeds, done once
for all seeds): the ghosts' component is the outside of the convex hull's unconstrained
edges, a hole seed's component is removed, a region seed's component takes the region's
attribute and area bound. Polygon input needs no seeds at all: with even-odd filling a
component is inside when reaching it from the outside crosses an odd number of segments.
The decisions per component are taken by the Python caller; the kernels here label, locate
and extract.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, nxt, prv
from ..build.incremental import _orient_any, _orient_ordinary
from .edit import locate
from . import extract

# the public arrays of the kept triangles (used by triangulation.mesh)
number_kept = extract.number_kept
fill_kept_parts = extract.fill_kept_parts


@njit(cache=True)
def label_components(tv, tn, tc, ntri, comp, queue):
    """Flood every slot ``t < ntri`` into ``comp[t]`` (component ids 0, 1, ...) through the
    unconstrained edges. Returns the number of components."""
    for t in range(ntri):
        comp[t] = -1
    ncomp = 0
    for seed in range(ntri):
        if comp[seed] >= 0:
            continue
        comp[seed] = ncomp
        queue[0] = seed
        head = 0
        tail = 1
        while head < tail:
            t = queue[head]
            head += 1
            for k in range(3):
                c = 4 * t + k
                if tc[c] >= 0:
                    continue
                u = tn[c] >> 2
                if comp[u] < 0:
                    comp[u] = ncomp
                    queue[tail] = u
                    tail += 1
        ncomp += 1
    return ncomp


@njit(cache=True)
def component_edges(tv, tn, tc, ntri, comp, out):
    """Pairs of components meeting across a segment piece, each piece once, with the piece's
    segment: rows ``(component, component, segment)`` (``out`` has room for one row per
    constrained corner). Returns the number of rows."""
    m = 0
    for t in range(ntri):
        for k in range(3):
            c = 4 * t + k
            if tc[c] < 0:
                continue
            u = tn[c] >> 2
            if t < u:
                out[m, 0] = comp[t]
                out[m, 1] = comp[u]
                out[m, 2] = tc[c]
                m += 1
    return m


@njit(cache=True, _nrt=False)
def is_ghost(tv, t):
    return tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST


@njit(_nrt=False, inline="always")
def _locate_seeds(pts, tv, tn, ntri, seeds, start, out_t, out_zeros, rng, orient):
    """Exact location of each seed point: ``out_t`` the triangle, ``out_zeros`` as in
    ``edit.locate`` (-1 outside the hull, 0 inside a triangle, 1 on an edge, 2 on a vertex,
    -2 on failure). Each walk starts where the previous one ended."""
    t = start
    for i in range(seeds.shape[0]):
        t, zeros, where = locate(pts, tv, tn, t, seeds[i, 0], seeds[i, 1], rng, orient,
                                 4 * ntri + 16)
        out_t[i] = t
        out_zeros[i] = zeros if zeros != 1 else 10 + where
        if zeros == -1 or zeros == -2:
            # a ghost: restart the next walk from a real triangle
            t = start


@njit(cache=True, _nrt=False)
def locate_seeds_ordinary(pts, tv, tn, ntri, seeds, start, out_t, out_zeros, rng):
    """``_locate_seeds`` with the "ordinary" predicates."""
    _locate_seeds(pts, tv, tn, ntri, seeds, start, out_t, out_zeros, rng, _orient_ordinary)


@njit(cache=True, _nrt=False)
def locate_seeds_any(pts, tv, tn, ntri, seeds, start, out_t, out_zeros, rng):
    """``_locate_seeds`` with the predicates exact on any input."""
    _locate_seeds(pts, tv, tn, ntri, seeds, start, out_t, out_zeros, rng, _orient_any)




@njit(cache=True)
def hull_loop(tv, tn, ntri, labels, nv):
    """The convex hull (all ghost triangles) as a counter-clockwise loop of labels starting
    at its smallest label; ``nv`` bounds the vertex ids. Walks the ring of ghost triangles
    (each is linked to the next across its edge to the ghost vertex), so it costs the hull's
    length, not the mesh's."""
    g = first_ghost(tv, ntri)
    if g < 0:
        return np.empty(0, dtype=np.int32)
    ring = np.empty(nv + 1, dtype=np.int32)
    nh = 0
    t = g
    best = 0
    for _ in range(ntri):
        k = 0
        while tv[4 * t + k] != GHOST:
            k += 1
        x = tv[4 * t + nxt(k)]              # the hull edge y -> x, counter-clockwise
        ring[nh] = labels[x]
        if ring[nh] < ring[best]:
            best = nh
        nh += 1
        t = tn[4 * t + prv(k)] >> 2         # across (ghost, x): the ghost triangle after x
        if t == g or nh > nv:
            break
    hull = np.empty(nh, dtype=np.int32)
    for h in range(nh):
        hull[h] = ring[(best + h) % nh]
    return hull


@njit(_nrt=False, inline="always")
def _flood(tv, tn, tc, seed, state, value, queue, detect):
    """The body of :func:`flood`; ``detect``: whether to test each slot for a ghost (a
    constant in each entry point)."""
    state[seed] = value
    queue[0] = seed
    head = 0
    tail = 1
    ghost = False
    while head < tail:
        t = queue[head]
        head += 1
        if detect and not ghost and (tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST
                                     or tv[4 * t + 2] == GHOST):
            ghost = True
        for k in range(3):
            c = 4 * t + k
            if tc[c] >= 0:
                continue
            u = tn[c] >> 2
            if state[u] == 0:
                state[u] = value
                queue[tail] = u
                tail += 1
    return tail, ghost


@njit(cache=True, _nrt=False)
def flood(tv, tn, tc, ntri, seed, state, value, queue):
    """Give ``state[t] = value`` to the slots reachable from slot ``seed`` through
    unconstrained edges that still have state 0 (``seed`` itself whatever its state).
    Returns ``(slots reached, whether a ghost was among them)``."""
    return _flood(tv, tn, tc, seed, state, value, queue, True)


@njit(cache=True, nogil=True, _nrt=False)
def _flood_plain(tv, tn, tc, seed, state, value, queue):
    return _flood(tv, tn, tc, seed, state, value, queue, False)[0]


@njit(cache=True, nogil=True, _nrt=False)
def _far_ghost(tv, tn, g, limit):
    """The ghost slot half way round the ring of ghosts from ghost slot ``g`` (each ghost
    is linked to the next across its edge to the ghost vertex; ``limit`` bounds the ring)."""
    h = 0
    t = g
    far = g
    for _ in range(limit):
        k = 0
        while tv[4 * t + k] != GHOST:
            k += 1
        t = tn[4 * t + prv(k)] >> 2
        h += 1
        if h % 2 == 0:                       # far trails at half the distance
            k = 0
            while tv[4 * far + k] != GHOST:
                k += 1
            far = tn[4 * far + prv(k)] >> 2
        if t == g:
            break
    return far


def flood_outside(tv, tn, tc, ntri, ghost, state, value, queue):
    """:func:`flood` from the ghost slot ``ghost`` (the outside), without the ghost test.

    From ``extract.PARALLEL_MIN`` slots two floods run on two threads, one from ``ghost``
    and one from the ghost half way round the hull (both in the outside, which the ring
    of ghosts connects). They share ``state``: a slot either reaches first is claimed
    (both write the same value, and a slot both claim at once is only expanded twice),
    so the slots given ``value`` are the same for any timing and thread count. ``queue``
    serves the first flood; returns nothing."""
    if ntri < extract.PARALLEL_MIN:
        _flood_plain(tv, tn, tc, ghost, state, value, queue)
        return
    far = int(_far_ghost(tv, tn, ghost, ntri))
    other = np.empty(ntri, dtype=np.int32)
    extract.run_pair(lambda: _flood_plain(tv, tn, tc, ghost, state, value, queue),
                     lambda: _flood_plain(tv, tn, tc, far, state, value, other), True)


@njit(cache=True, _nrt=False)
def first_ghost(tv, ntri):
    """The first ghost slot (there is one in every triangulation of three or more points)."""
    for t in range(ntri):
        if tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST:
            return t
    return -1


@njit(cache=True, _nrt=False)
def crossing_segments(bends, n, out):
    """``out[v - n]``: the first two segments recorded (in ``bends`` order: vertex, segment)
    at each added vertex ``v >= n``; -1 where fewer."""
    for q in range(bends.shape[0]):
        v = bends[q, 0]
        s = bends[q, 1]
        if v < n:
            continue
        if out[v - n, 0] < 0:
            out[v - n, 0] = s
        elif out[v - n, 1] < 0 and out[v - n, 0] != s:
            out[v - n, 1] = s
