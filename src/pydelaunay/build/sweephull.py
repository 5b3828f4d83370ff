"""Sweep-hull Delaunay triangulation (s-hull, as in Delaunator).

D. Sinclair, *S-hull: a fast radial sweep-hull routine for Delaunay triangulation*, 2010
(arXiv:1604.03507), in the form Delaunator (V. Agafonkin, 2017) made popular: a seed
triangle near the centre of the points; the other points sorted by their distance from its
circumcentre, so that each one lies outside the hull of those before it; each is joined to
the hull edges it sees, the first of them found through a hash of the hull vertices by
their angle around the centre and a short walk along the hull; then flips restore the
Delaunay property (Lawson).

The mesh is the ghost-closed triangle array of ``mesh/topology.py``, with the hull also
kept as a doubly linked list of vertices (``hull_next`` / ``hull_prev``, and
``hull_ghost[v]``: the ghost triangle outside edge ``v -> hull_next[v]``). Joining a point
to the chain of hull edges it sees turns each of their ghosts into a real triangle (the
point takes the ghost vertex's place: consecutive ones already share their edges through
it) and adds two ghosts at the ends of the chain (``_join``); Lawson's flips then start
from the edges it saw, with the perturbed incircle.

Exactness: every decision is an exact predicate with the perturbed incircle, so the result
is the unique triangulation of the default algorithm. The distance order is only computed
in floating point; when rounding puts a point after one farther away, it may lie inside
or on the hull. Such a point, seen by no hull edge, is inserted by the default's walk and
insertion (``incremental.insert_vertex``) from a triangle near the hull
(``fallback_inserts``), then the hull list is updated by turning around it to its ghosts;
duplicates are found the same way (or at once when equal to the previous point: equal
points have equal distances, and runs of equal distances are sorted by (x, y)). Hull
points on the line of a hull edge are never joined to it, so collinear hull points stay
hull vertices. Performance: about twice the default's flips (5.7 against 3 per point on
uniform input), as the radial front makes thin triangles.

Modules: the seed and the order in ``sweephull_order.py``; from ``sweephull_halves.HALVES_MIN``
points on, the halves left and right of the median x are swept on two threads and joined
(``sweephull_halves.py``, ``sweephull_merge.py``); the public arrays are extracted on two
threads (``sweephull_extract.py``).
"""
import math

import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, init_triangle, link, nxt, prv
from .incremental import (OK, S_CREATED, S_DUPLICATES, S_FLIPS, S_INCIRCLE,
                          S_INCIRCLE_EXACT, S_ORIENT, S_ORIENT_EXACT,
                          STAT_NAMES as _INC_NAMES, _incircle_any, _incircle_ordinary,
                          _orient_any, _orient_ordinary, incircle_call, insert_vertex,
                          orient_call, points_are_ordinary)
from .tracelog import (ADDED, K_DUPLICATE, K_FLIP, NONE, REMOVED, edge_begin, event,
                       flip_end, hull_chain, legalize, relabel, slot)
from .tracelog import start as log_start
from .sweephull_extract import extract_public, usable_workers
from .sweephull_order import (bounds, circumcenter, distances, gather_into, seed_triangle,
                              sorted_order, unit_scale)

# counters after the default's (``incremental.STAT_NAMES``) in the stats array
S_HULL_STEPS, S_HASH_PROBES, S_HULL_REMOVED, S_FALLBACK = range(len(_INC_NAMES),
                                                                len(_INC_NAMES) + 4)
STAT_NAMES = _INC_NAMES + ("hull_walk_steps", "hash_probes", "hull_vertices_removed",
                           "fallback_inserts")

# the seed and the order live in sweephull_order.py; these names stay for the tests
_unit_scale = unit_scale
_circumcenter = circumcenter


@njit(cache=True, inline="always")
def _hash_key(x, y, cx, cy, size):
    """Bucket of the direction from the centre: a monotone pseudo-angle in [0, 1)."""
    dx = x - cx
    dy = y - cy
    s = abs(dx) + abs(dy)
    p = dx / s if s > 0.0 else 0.0
    a = (3.0 - p if dy > 0.0 else 1.0 + p) * 0.25
    k = int(a * size)
    if k >= size or k < 0:
        k = 0
    return k


# ---------------------------------------------------------------------------------------
# the sweep
@njit(cache=True, inline="always")
def _hull_ghosts(tv, tn, t, p):
    """Turn counter-clockwise around ``p`` from its real triangle ``t`` to its ghosts.
    Returns ``(g1, a, g2, x)``: the ghost outside hull edge ``a -> p`` and the one outside
    ``p -> x``, or ``g1 = -1`` when ``p`` is interior."""
    k = 0 if tv[4 * t] == p else (1 if tv[4 * t + 1] == p else 2)
    t0 = t
    while True:
        c = tn[4 * t + nxt(k)]          # across the edge from p to the vertex before it
        t = c >> 2
        k = nxt(c & 3)
        if tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST:
            break
        if t == t0:
            return -1, 0, 0, 0
    # t = (p, a, GHOST) from p: outside a -> p; the next one ccw is (p, GHOST, x)
    a = tv[4 * t + nxt(k)]
    c = tn[4 * t + nxt(k)]
    g2 = c >> 2
    kk = nxt(c & 3)
    return t, a, g2, tv[4 * g2 + prv(kk)]


@njit(cache=True, inline="always")
def _seen_end(pts, ring, v, px, py, side, orient):
    """Follow the hull from vertex ``v`` along ``ring`` (``hull_prev`` with ``side`` -1,
    ``hull_next`` with +1) while the edge to the next vertex is seen by ``p``. Returns the
    last vertex reached and the orient calls and exact ones."""
    calls = 0
    exact = 0
    while True:
        u = ring[v]
        o, x = orient(pts[v, 0], pts[v, 1], pts[u, 0], pts[u, 1], px, py)
        calls += 1
        exact += x
        if side * o >= 0.0:
            return v, calls, exact
        v = u


@njit(cache=True, inline="always")
def _join(pts, tv, tn, ntri, p, a, b, hull_next, hull_ghost, stack, incircle, log=None):
    """Join ``p`` to the hull edges it sees, ``a -> ... -> b`` (at least one), and legalize.

    Each ghost outside a seen edge becomes the real triangle with ``p`` in the ghost's
    place: consecutive ones already share their edges through ``p``. Two new ghosts, in
    slots ``ntri`` and ``ntri + 1``, close the hull outside ``a -> p`` and ``p -> b``: they
    take the outer links of the first and last ghost. Then Lawson's flips from the seen
    edges (now opposite ``p``). Returns ``(flips, incircle calls, exact ones)``."""
    ga = ntri
    gb = ntri + 1
    sp = 0
    hull_chain(log, REMOVED, p, tv, hull_ghost, hull_next, a, b)
    u = a
    while u != b:
        g = hull_ghost[u]
        k = 0 if tv[4 * g] == GHOST else (1 if tv[4 * g + 1] == GHOST else 2)
        tv[4 * g + k] = p
        stack[sp] = 4 * g + k
        sp += 1
        u = hull_next[u]
    # the first ghost was (next(a), a, GHOST) in some rotation: its edge a-p is opposite
    # next(a), the corner after p's; the last one (b, prev(b), GHOST): b-p is opposite
    # prev(b), the corner before p's
    c1 = stack[0]
    ca = 4 * (c1 >> 2) + nxt(c1 & 3)
    ck = stack[sp - 1]
    cb = 4 * (ck >> 2) + prv(ck & 3)
    outer_a = tn[ca]
    outer_b = tn[cb]
    # ga = (p, a, GHOST), gb = (b, p, GHOST)
    tv[4 * ga] = p
    tv[4 * ga + 1] = a
    tv[4 * ga + 2] = GHOST
    tv[4 * ga + 3] = GHOST
    tv[4 * gb] = b
    tv[4 * gb + 1] = p
    tv[4 * gb + 2] = GHOST
    tv[4 * gb + 3] = GHOST
    tn[4 * ga + 3] = -1
    tn[4 * gb + 3] = -1
    link(tn, 4 * ga + 2, ca)            # p-a
    link(tn, 4 * ga, outer_a)           # a-GHOST
    link(tn, 4 * ga + 1, 4 * gb)        # GHOST-p
    link(tn, 4 * gb + 2, cb)            # b-p
    link(tn, 4 * gb + 1, outer_b)       # GHOST-b
    hull_chain(log, ADDED, p, tv, hull_ghost, hull_next, a, b)
    slot(log, ADDED, tv, ga)
    slot(log, ADDED, tv, gb)
    px = pts[p, 0]
    py = pts[p, 1]
    flips = 0
    calls = 0
    exact = 0
    while sp > 0:
        sp -= 1
        c = stack[sp]
        u = tn[c] >> 2
        x = tv[4 * u]
        y = tv[4 * u + 1]
        d = tv[4 * u + 2]
        if x == GHOST or y == GHOST or d == GHOST:
            # why: p is strictly outside no hull edge left (the ones it saw are joined),
            # so a ghost across is never in conflict
            continue
        s, e = incircle(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], pts[d, 0], pts[d, 1],
                        px, py)
        calls += 1
        exact += e
        legalize(log, p, tv, c, s > 0.0)
        if s > 0.0:
            edge_begin(log, K_FLIP, p, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            flips += 1
            stack[sp] = c
            stack[sp + 1] = j2
            sp += 2
    return flips, calls, exact


@njit(cache=True, inline="always")
def _sweep(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
           hull_ghost, table, orient, incircle, log=None):
    """Insert rows 3.. of ``pts`` (rows 0-2: the seed, counter-clockwise; the rest by
    distance from the centre ``(cx, cy)``, in the scaled coordinates) into the seed
    triangle. Returns the number of triangle slots used."""
    n = pts.shape[0]
    size = table.shape[0]
    ntri = init_triangle(tv, tn, 0, 1, 2)
    log_start(log, tv, ntri)
    stats[S_CREATED] += 4
    for v in range(n):
        hull_next[v] = -1
    for s in range(size):
        table[s] = -1
    # init_triangle: ghosts 3, 1, 2 outside the edges 0 -> 1, 1 -> 2, 2 -> 0
    for v in range(3):
        hull_next[v] = (v + 1) % 3
        hull_prev[v] = (v + 2) % 3
        table[_hash_key(pts[v, 0] * scale, pts[v, 1] * scale, cx, cy, size)] = v
    hull_ghost[0] = 3
    hull_ghost[1] = 1
    hull_ghost[2] = 2
    anchor = 0                       # a vertex on the hull, if the table finds none
    hull_size = 3
    walk = 0
    probes = 0
    removed = 0
    fallback = 0
    n_or = 0
    n_or_x = 0
    n_in = 0
    n_in_x = 0
    flips = 0
    created = 0
    for p in range(3, n):
        px = pts[p, 0]
        py = pts[p, 1]
        if px == pts[p - 1, 0] and py == pts[p - 1, 1]:
            # why: equal points have equal distances, so they often come in a row
            r = dup_of[p - 1]
            dup_of[p] = r if r >= 0 else p - 1
            stats[S_DUPLICATES] += 1
            event(log, K_DUPLICATE, p, dup_of[p], NONE, 0)
            continue
        key = _hash_key(px * scale, py * scale, cx, cy, size)
        v = anchor
        for j in range(size):
            probes += 1
            u = table[(key + j) % size]
            if u >= 0 and hull_next[u] >= 0:
                v = u
                break
        # walk the hull both ways from the edge ending at the vertex found to an edge that
        # p sees (strictly outside: on an edge's line p is not joined to it). The vertex
        # is only near p's direction (its bucket may hold hull vertices on either side of
        # p), so one way alone could go round the whole hull (points in convex position)
        ef = hull_prev[v]             # tests ef -> next, then moves forward
        eb = hull_prev[ef]            # tests eb -> next, then moves backward
        e = -1
        for step in range(hull_size):
            c = ef if step % 2 == 0 else eb
            w = hull_next[c]
            walk += 1
            o, x = orient(pts[c, 0], pts[c, 1], pts[w, 0], pts[w, 1], px, py)
            n_or += 1
            n_or_x += x
            if o < 0.0:
                e = c
                break
            if step % 2 == 0:
                ef = w
            else:
                eb = hull_prev[eb]
        seen = e >= 0
        if not seen:
            e = v
        if seen:
            # the whole chain of seen edges a -> ... -> b around e -> w
            a, c, x = _seen_end(pts, hull_prev, e, px, py, -1.0, orient)
            n_or += c
            n_or_x += x
            b, c, x = _seen_end(pts, hull_next, hull_next[e], px, py, 1.0, orient)
            n_or += c
            n_or_x += x
            f, c, x = _join(pts, tv, tn, ntri, p, a, b, hull_next, hull_ghost, stack,
                            incircle, log)
            g1 = ntri
            g2 = ntri + 1
            ntri += 2
            flips += f
            n_in += c
            n_in_x += x
            created += 2
            u = a
            while u != b:
                created += 1
                u = hull_next[u]
        else:
            # why: rounding of the distances put p inside or on the hull (or p repeats a
            # vertex): the default's walk from the real triangle inside hull edge e
            fallback += 1
            g = hull_ghost[e]
            kg = 0 if tv[4 * g] == GHOST else (1 if tv[4 * g + 1] == GHOST else 2)
            ntri, t = insert_vertex(pts, tv, tn, ntri, p, tn[4 * g + kg] >> 2, stack,
                                    stats, dup_of, orient, incircle, log)
            if dup_of[p] >= 0:
                continue
            g1, a, g2, b = _hull_ghosts(tv, tn, t, p)
            if g1 < 0:
                continue              # an interior point: the hull is unchanged
        # the hull vertices strictly between a and b are inside now
        u = hull_next[a]
        while u != b:
            w = hull_next[u]
            hull_next[u] = -1
            removed += 1
            hull_size -= 1
            u = w
        hull_size += 1
        hull_next[a] = p
        hull_prev[p] = a
        hull_next[p] = b
        hull_prev[b] = p
        hull_ghost[a] = g1
        hull_ghost[p] = g2
        table[key] = p
        anchor = p
        table[_hash_key(pts[a, 0] * scale, pts[a, 1] * scale, cx, cy, size)] = a
    stats[S_ORIENT] += n_or
    stats[S_ORIENT_EXACT] += n_or_x
    stats[S_INCIRCLE] += n_in
    stats[S_INCIRCLE_EXACT] += n_in_x
    stats[S_FLIPS] += flips
    stats[S_CREATED] += created + 2 * flips
    stats[S_HULL_STEPS] += walk
    stats[S_HASH_PROBES] += probes
    stats[S_HULL_REMOVED] += removed
    stats[S_FALLBACK] += fallback
    return ntri


@njit(cache=True, nogil=True, _nrt=False)
def sweep_ordinary(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                   hull_ghost, table):
    """``_sweep`` with the "ordinary" predicates (precondition: ``points_are_ordinary``)."""
    return _sweep(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                  hull_ghost, table, _orient_ordinary, _incircle_ordinary)


@njit(cache=True, nogil=True, _nrt=False)
def sweep_any(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
              hull_ghost, table):
    """``_sweep`` for any finite input (guarded filters, big integers)."""
    return _sweep(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                  hull_ghost, table, _orient_any, _incircle_any)


@njit(cache=True)
def sweep_traced(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                 hull_ghost, table, log):
    """``sweep_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    return _sweep(pts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                  hull_ghost, table, orient_call, incircle_call, log)


@njit(cache=True, nogil=True)
def _seed_ordinary(pts, scale, cx, cy):
    return seed_triangle(pts, scale, cx, cy, _orient_ordinary)


@njit(cache=True, nogil=True)
def _seed_any(pts, scale, cx, cy):
    return seed_triangle(pts, scale, cx, cy, _orient_any)


def sweep_points(pts, ordinary, spts, tv, tn, dup_of, hull_next, hull_prev, hull_ghost,
                 stats, log=None):
    """Seed, order and sweep the (n, 2) ``pts``: ``spts`` receives them in sweep order,
    ``tv`` / ``tn`` (room for 2n triangles) the ghost-closed triangulation, ``dup_of`` (all
    -1) the duplicates, ``hull_*`` the hull lists, in sorted positions; the counters go to
    ``stats``. Returns ``(status, ntri, order)``, ``order[i]`` the row of ``pts`` at
    position ``i``. The kernels release the GIL (the halves run this on two threads)."""
    n = pts.shape[0]
    xmin, xmax, ymin, ymax = bounds(pts)
    scale = unit_scale(xmin, xmax, ymin, ymax)
    seed = _seed_ordinary if ordinary else _seed_any
    status, i0, i1, i2 = seed(pts, scale, (0.5 * xmin + 0.5 * xmax) * scale,
                              (0.5 * ymin + 0.5 * ymax) * scale)
    if status != OK:
        return status, 0, None
    cx, cy = circumcenter(pts[i0, 0] * scale, pts[i0, 1] * scale, pts[i1, 0] * scale,
                          pts[i1, 1] * scale, pts[i2, 0] * scale, pts[i2, 1] * scale)
    dist = np.empty(n, dtype=np.float64)
    distances(pts, scale, cx, cy, i0, i1, i2, dist)
    # by distance, equal distances in (x, y) order so that equal points come in a row;
    # the seed first (its distances are -1), counter-clockwise
    order = sorted_order(dist, pts)
    del dist
    order[:3] = (i0, i1, i2)
    gather_into(pts, order, spts)
    stack = np.empty(n + 8, dtype=np.int32)
    table = np.empty(max(int(math.ceil(math.sqrt(n))), 1), dtype=np.int32)
    if log is None:
        sweep = sweep_ordinary if ordinary else sweep_any
        ntri = sweep(spts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next, hull_prev,
                     hull_ghost, table)
    else:
        ntri = sweep_traced(spts, scale, cx, cy, tv, tn, stack, stats, dup_of, hull_next,
                            hull_prev, hull_ghost, table, log)
    return OK, ntri, order


def triangulate(pts, log=None, workers=None):
    """Sweep-hull Delaunay triangulation of validated (n, 2) float64 points, in the calling
    convention of ``triangulation._algorithm``; ``log``: an event log to fill
    (``tracelog``), in input rows; ``workers``: threads (None: the usable cores, at most
    2). From ``sweephull_halves.HALVES_MIN`` points on (and without ``log``) the two halves
    left and right of the median x are swept on two threads and joined
    (``sweephull_halves``); the arrays do not depend on ``workers``.

    ``stats``: the default's counters (``flips``: Lawson flips; ``walk_steps``: the
    fallback walks' steps; ``triangles_created``: four for the seed, per point one per
    hull edge it sees plus two ghosts, two per flip), ``triangles_destroyed``
    (``triangles_created`` minus the triangles, ghosts included, at the end),
    ``hull_walk_steps`` (hull edges tested to find one the point sees), ``hash_probes``,
    ``hull_vertices_removed`` (one per seen edge beyond the first), ``fallback_inserts``
    and ``pieces`` (the sweeps: 1 or 2); with two, ``join_triangles`` (of the gap between
    the halves) and ``join_flips`` (included in ``flips``)."""
    from . import sweephull_halves    # why here: it calls sweep_points of this module
    n = pts.shape[0]
    workers = usable_workers(workers)
    ordinary = points_are_ordinary(pts)
    dup_rows = np.full(n, -1, dtype=np.int64)
    if log is None and n >= sweephull_halves.HALVES_MIN:
        result = sweephull_halves.triangulate_halves(pts, ordinary, workers)
        if result is not None:
            return result
    stats_arr = np.zeros(len(STAT_NAMES), dtype=np.int64)
    cap = max(2 * n, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    spts = np.empty((n, 2), dtype=np.float64)
    dup_of = np.full(n, -1, dtype=np.int32)
    hull = [np.empty(n, dtype=np.int32) for _ in range(3)]
    status, ntri, order = sweep_points(pts, ordinary, spts, tv, tn, dup_of, *hull, stats_arr,
                                       log)
    stats = {name: int(v) for name, v in zip(STAT_NAMES, stats_arr)}
    stats["pieces"] = 1
    if status != OK:
        stats["triangles_destroyed"] = 0
        return status, None, None, None, dup_rows, stats
    if log is not None:
        relabel(log, order)
    del hull, spts
    labels = order.astype(np.int32)
    triangles, neighbors, hull = extract_public(tv, tn, ntri, labels, workers)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[labels[hits]] = labels[dup_of[hits]]
    stats["triangles_destroyed"] = stats["triangles_created"] - int(ntri)
    return OK, triangles, neighbors, hull, dup_rows, stats
