"""Randomized incremental Delaunay triangulation with walking point location and flips.

de Berg, Cheong, van Kreveld, Overmars, *Computational Geometry* (3rd ed.), ch. 9: insert the
points one at a time, split the triangle (or edge) containing the new point, then restore
the Delaunay property by flipping the illegal edges opposite the new point (Lawson's
legalization). Instead of the book's history DAG, the point is located by a visibility walk
from the previous point (Devillers, Pion, Teillaud, *Walking in a triangulation*, 2002), which
takes a few steps because points arrive in BRIO/Hilbert order (see ``order.py``).

The bounding triangle of the book is replaced by a ghost vertex closing the hull (as in CGAL):
a ghost triangle ``(a, b, GHOST)`` is "in conflict" with a point strictly to the left of
``a -> b``, i.e. outside that hull edge, so hull growth is just more flips. Every decision is
an exact predicate; incircle ties (four cocircular points) are broken by a symbolic
perturbation of the lifted heights that depends on coordinates only, so the result is the
unique Delaunay triangulation of the perturbed points whatever the insertion order.
"""
import numpy as np
from numba import njit

from ..mesh.topology import (GHOST, flip, hull_loop, init_triangle, nxt, prv, split_edge,
                             split_triangle)
from ..predicates import (incircle_filtered, incircle_filtered_unguarded, incircle_perturbed,
                          incircle_perturbed_in_range, orient2d_exact, orient2d_exact_in_range,
                          orient2d_filtered, orient2d_filtered_unguarded,
                          points_in_expansion_range)
from .tracelog import (K_DUPLICATE, K_FLIP, K_LOCATE, K_SPLIT_EDGE, NONE, TOUCHED, added,
                       edge_begin, event, flip_end, legalize, relabel, slot,
                       split_triangle_begin)
from .tracelog import start as log_start

# kernel status codes
OK = 0
ALL_COLLINEAR = 1        # fewer than three non-collinear points: no triangle exists
SINGLE_POINT = 2         # all points coincide (or n == 1)
EMPTY = 3

# counters in the stats array
S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_STEPS, S_DUPLICATES, \
    S_CREATED = range(8)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "flips", "walk_steps", "duplicates", "triangles_created")


# The predicate helpers take coordinates, not arrays: passing an array into a helper makes
# numba count references around every call, which cost half the run time in the hot loops.
# Each returns the exact sign and 1 when the exact path was needed, else 0. They come in two
# pairs, passed as arguments to the inlined walk and insertion (numba compiles one copy of
# the loop per pair, on first use):
# - "ordinary": for point sets whose nonzero coordinates are all >= 2^-180 in magnitude and
#   within the range where expansion arithmetic is exact: filters without the underflow
#   guard (which costs a fifth of the run time) and exact paths without big integers (which
#   cost a fifth of the cold compile);
# - "any": the guarded filters and the complete exact predicates, for every finite input.
@njit(cache=True, inline="always")
def _orient_ordinary(ax, ay, bx, by, cx, cy):
    d = orient2d_filtered_unguarded(ax, ay, bx, by, cx, cy)
    if d != d:
        return orient2d_exact_in_range(ax, ay, bx, by, cx, cy), 1
    return d, 0


@njit(cache=True, inline="always")
def _incircle_ordinary(ax, ay, bx, by, cx, cy, dx, dy):
    d = incircle_filtered_unguarded(ax, ay, bx, by, cx, cy, dx, dy)
    if d != d:
        return incircle_perturbed_in_range(ax, ay, bx, by, cx, cy, dx, dy), 1
    return d, 0


@njit(cache=True, inline="always")
def _orient_any(ax, ay, bx, by, cx, cy):
    d = orient2d_filtered(ax, ay, bx, by, cx, cy)
    if d != d:
        return orient2d_exact(ax, ay, bx, by, cx, cy), 1
    return d, 0


@njit(cache=True, inline="always")
def _incircle_any(ax, ay, bx, by, cx, cy, dx, dy):
    d = incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy)
    if d != d:
        return incircle_perturbed(ax, ay, bx, by, cx, cy, dx, dy), 1
    return d, 0


@njit(cache=True)
def points_are_ordinary(pts):
    """Whether the "ordinary" predicates are exact on every call for these points: no
    nonzero coordinate below 2^-180 (so no coordinate difference is small enough for the
    filters' products to underflow) and no exponent spread that needs big integers."""
    # one branch-free pass: the smallest nonzero magnitude (zeros count as +inf) and the largest
    low = np.inf
    high = 0.0
    flat = pts.ravel()
    for i in range(flat.shape[0]):
        a = abs(flat[i])
        high = max(high, a)
        low = min(low, a if a != 0.0 else np.inf)
    if high == 0.0:
        return True
    return low >= 2.0 ** -180 and points_in_expansion_range(np.array([[high, low]]))


@njit(cache=True, _nrt=False, inline="always")
def _locate(pts, tv, tn, start, p, stats, orient, log=None):
    """Walk from real triangle ``start`` towards ``p``.

    Returns ``(t, zeros, where)``: the triangle reached and how ``p`` sits in it.
    ``zeros == -1``: ``t`` is a ghost, ``p`` strictly outside its hull edge. Otherwise ``t`` is
    real and contains ``p`` in its closure; ``zeros`` counts the edges whose line holds ``p``
    and ``where`` is the corner opposite the one such edge (zeros == 1) or the corner at the
    vertex ``p`` coincides with (zeros == 2). ``log``: see ``tracelog``.
    """
    px = pts[p, 0]
    py = pts[p, 1]
    t = start
    entry = -1                    # corner of t through whose opposite edge we came in
    steps = 0
    calls = 0
    exact = 0
    zeros = -1
    where = 0
    while True:
        steps += 1
        v0 = tv[4 * t]
        v1 = tv[4 * t + 1]
        v2 = tv[4 * t + 2]
        if v0 == GHOST or v1 == GHOST or v2 == GHOST:
            break
        x0 = pts[v0, 0]
        y0 = pts[v0, 1]
        x1 = pts[v1, 0]
        y1 = pts[v1, 1]
        x2 = pts[v2, 0]
        y2 = pts[v2, 1]
        # the entry edge already has p strictly on this side: orient > 0, no need to test
        o0 = 1.0
        if entry != 0:
            o0, x = orient(x1, y1, x2, y2, px, py)
            calls += 1
            exact += x
            if o0 < 0.0:
                c = tn[4 * t]
                t = c >> 2
                entry = c - 4 * t
                continue
        o1 = 1.0
        if entry != 1:
            o1, x = orient(x2, y2, x0, y0, px, py)
            calls += 1
            exact += x
            if o1 < 0.0:
                c = tn[4 * t + 1]
                t = c >> 2
                entry = c - 4 * t
                continue
        o2 = 1.0
        if entry != 2:
            o2, x = orient(x0, y0, x1, y1, px, py)
            calls += 1
            exact += x
            if o2 < 0.0:
                c = tn[4 * t + 2]
                t = c >> 2
                entry = c - 4 * t
                continue
        zeros = 0
        if o0 == 0.0:
            zeros += 1
            where = 0
        if o1 == 0.0:
            zeros += 1
            where = 1
        if o2 == 0.0:
            zeros += 1
            where = 2
        if zeros == 2:
            # p lies on two edge lines: it is the vertex they share
            if o0 != 0.0:
                where = 0
            elif o1 != 0.0:
                where = 1
            else:
                where = 2
        break
    stats[S_STEPS] += steps
    stats[S_ORIENT] += calls
    stats[S_ORIENT_EXACT] += exact
    event(log, K_LOCATE, p, NONE, NONE, steps)
    slot(log, TOUCHED, tv, t)
    return t, zeros, where


@njit(cache=True, inline="always")
def _real_of_split(tv, t, t1, t2):
    """After a ghost was split in three, the one new real triangle."""
    for s in (t, t1, t2):
        if tv[4 * s] != GHOST and tv[4 * s + 1] != GHOST and tv[4 * s + 2] != GHOST:
            return s
    return t


@njit(cache=True, _nrt=False, inline="always")
def insert_vertex(pts, tv, tn, ntri, p, start, stack, stats, dup_of, orient, incircle,
                  log=None):
    """Insert vertex ``p`` into a Delaunay triangulation, keeping it Delaunay.

    ``ntri`` slots are in use and at least two more are free; ``stack`` holds at least the
    final degree of ``p`` plus four entries (both unchecked). Returns ``(ntri, start)``: the
    new slot count and a real triangle incident to ``p`` (or, when ``p`` duplicates a vertex,
    recorded in ``dup_of[p]``, a triangle at that vertex). ``log``: see ``tracelog``.
    """
    t, zeros, where = _locate(pts, tv, tn, start, p, stats, orient, log)
    if zeros == 2:
        dup_of[p] = tv[4 * t + where]
        stats[S_DUPLICATES] += 1
        event(log, K_DUPLICATE, p, dup_of[p], NONE, 0)
        return ntri, t
    if zeros == 1:
        c = 4 * t + where
        u = tn[c] >> 2
        t3 = ntri
        t4 = ntri + 1
        edge_begin(log, K_SPLIT_EDGE, p, tv, tn, c)
        split_edge(tv, tn, c, p, t3, t4)
        added(log, tv, t, t3, u, t4)
        ntri += 2
        created = 4
        stack[0] = 4 * t + 2
        stack[1] = 4 * t3 + 2
        stack[2] = 4 * u + 2
        stack[3] = 4 * t4 + 2
        sp = 4
        start = t
    else:
        t1 = ntri
        t2 = ntri + 1
        split_triangle_begin(log, p, tv, t)
        split_triangle(tv, tn, t, p, t1, t2)
        added(log, tv, t, t1, t2, -1)
        ntri += 2
        created = 3
        stack[0] = 4 * t + 2
        stack[1] = 4 * t1 + 2
        stack[2] = 4 * t2 + 2
        sp = 3
        start = t if zeros == 0 else _real_of_split(tv, t, t1, t2)
    # Lawson legalization: an edge opposite p is illegal when p is in conflict with the
    # triangle across it; flipping it makes two new edges opposite p to test.
    px = pts[p, 0]
    py = pts[p, 1]
    n_orient = 0
    n_orient_exact = 0
    n_incircle = 0
    n_incircle_exact = 0
    flips = 0
    while sp > 0:
        sp -= 1
        c = stack[sp]
        u = tn[c] >> 2
        a = tv[4 * u]
        b = tv[4 * u + 1]
        d = tv[4 * u + 2]
        if a == GHOST or b == GHOST or d == GHOST:
            # a ghost's "circle" is the open half-plane outside its hull edge x -> y; a point
            # on that line is never in conflict: on the edge it was split above, beyond its
            # end it becomes a hull vertex and the collinear neighbour stays one too
            if a == GHOST:
                x, y = b, d
            elif b == GHOST:
                x, y = d, a
            else:
                x, y = a, b
            s, e = orient(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], px, py)
            n_orient += 1
            n_orient_exact += e
        else:
            s, e = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1],
                            pts[d, 0], pts[d, 1], px, py)
            n_incircle += 1
            n_incircle_exact += e
        legalize(log, p, tv, c, s > 0.0)
        if s > 0.0:
            edge_begin(log, K_FLIP, p, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            flips += 1
            stack[sp] = c
            stack[sp + 1] = j2
            sp += 2
    stats[S_ORIENT] += n_orient
    stats[S_ORIENT_EXACT] += n_orient_exact
    stats[S_INCIRCLE] += n_incircle
    stats[S_INCIRCLE_EXACT] += n_incircle_exact
    stats[S_FLIPS] += flips
    stats[S_CREATED] += created + 2 * flips
    return ntri, start


@njit(cache=True, inline="always")
def _first_triangle(pts, stats, orient):
    """Indices of the first three non-collinear points in insertion order, counter-clockwise,
    or a status when there are none."""
    n = pts.shape[0]
    if n == 0:
        return EMPTY, 0, 0, 0
    p1 = -1
    for i in range(1, n):
        if pts[i, 0] != pts[0, 0] or pts[i, 1] != pts[0, 1]:
            p1 = i
            break
    if p1 < 0:
        return SINGLE_POINT, 0, 0, 0
    for i in range(p1 + 1, n):
        o, e = orient(pts[0, 0], pts[0, 1], pts[p1, 0], pts[p1, 1], pts[i, 0], pts[i, 1])
        stats[S_ORIENT] += 1
        stats[S_ORIENT_EXACT] += e
        if o > 0.0:
            return OK, 0, p1, i
        if o < 0.0:
            return OK, 0, i, p1
    return ALL_COLLINEAR, 0, p1, 0


def build_internal(pts, capacity=None, log=None):
    """Delaunay triangulation of ``pts`` (finite float64 (n, 2), inserted in row order) in the
    internal ghost-closed arrays, for the layers that go on changing it (constrained
    triangulation, refinement).

    ``capacity`` is the number of vertices the arrays must have room for (default n; more
    leaves room for vertices inserted later). Returns ``(status, tv, tn, ntri, dup_of,
    stats)``: ``tv``/``tn`` with room for the triangles of ``capacity`` vertices, ``ntri``
    slots in use, ``dup_of[i]`` the row that row ``i`` coincides with, or -1, and the
    counters (``STAT_NAMES``). The big arrays are allocated here by numpy, which asks the
    kernel for transparent huge pages (numba's allocator does not): that saves tens of
    thousands of page faults at a million points. ``log``: an event log to fill (see
    ``tracelog``), in rows of ``pts``.
    """
    n = pts.shape[0]
    capacity = n if capacity is None else max(capacity, n)
    # a triangulation of V vertices closed by one ghost vertex has 2 (V + 1) - 4 triangles
    cap = max(2 * capacity, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    # each flip pushes two corners and pops one: the depth stays below the final degree of
    # the new vertex plus four, so n + 8 entries never overflow
    stack = np.empty(n + 8, dtype=np.int32)
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    dup_of = np.full(n, -1, dtype=np.int32)
    build = triangulate_ordinary if points_are_ordinary(pts) else triangulate_any
    if log is None:
        status, ntri = build(pts, tv, tn, stack, stats, dup_of)
    else:
        status, ntri = triangulate_traced(pts, tv, tn, stack, stats, dup_of, log)
    return status, tv, tn, ntri, dup_of, stats


def triangulate_sorted(pts, labels, log=None):
    """Delaunay triangulation of ``pts`` (finite float64 (n, 2), inserted in row order).

    Returns ``(status, triangles, neighbors, hull, dup_of, stats)``: the public arrays with
    vertices relabelled by ``labels`` (row -> input row; see ``extract``) and ``dup_of[i]`` the
    row that row ``i`` coincides with, or -1. ``log``: an event log to fill (see
    ``tracelog``), relabelled by ``labels``.
    """
    status, tv, tn, ntri, dup_of, stats = build_internal(pts, log=log)
    if log is not None:
        relabel(log, labels)
    if status != OK:
        return status, None, None, None, dup_of, stats
    m = count_real(tv, ntri)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    newid = np.empty(ntri, dtype=np.int32)
    hull = extract(tv, tn, ntri, labels, triangles, neighbors, newid)
    return status, triangles, neighbors, hull, dup_of, stats


# Two entry points, one per pair of predicate helpers (see above). Sharing their few lines
# through one more inlined function was measured: it adds 2.5 s to the cold compile.
@njit(cache=True, _nrt=False)
def triangulate_ordinary(pts, tv, tn, stack, stats, dup_of):
    """Fill ``tv``/``tn`` (room for 2n triangles) with the ghost-closed Delaunay
    triangulation of ``pts``, inserting rows in order; ``stack`` has n + 8 entries. Returns
    ``(status, ntri)``. Precondition: ``points_are_ordinary(pts)``. Compiled without
    reference counting and with the walk and insertion inlined, to keep the loop tight."""
    status, a, b, c = _first_triangle(pts, stats, _orient_ordinary)
    if status != OK:
        return status, 0
    ntri = init_triangle(tv, tn, a, b, c)
    stats[S_CREATED] += 4
    start = 0
    for p in range(1, pts.shape[0]):
        if p == a or p == b or p == c:
            continue
        ntri, start = insert_vertex(pts, tv, tn, ntri, p, start, stack, stats, dup_of,
                                    _orient_ordinary, _incircle_ordinary)
    return OK, ntri


@njit(cache=True, _nrt=False)
def triangulate_any(pts, tv, tn, stack, stats, dup_of):
    """``triangulate_ordinary`` for any finite input (guarded filters, big integers)."""
    status, a, b, c = _first_triangle(pts, stats, _orient_any)
    if status != OK:
        return status, 0
    ntri = init_triangle(tv, tn, a, b, c)
    stats[S_CREATED] += 4
    start = 0
    for p in range(1, pts.shape[0]):
        if p == a or p == b or p == c:
            continue
        ntri, start = insert_vertex(pts, tv, tn, ntri, p, start, stack, stats, dup_of,
                                    _orient_any, _incircle_any)
    return OK, ntri


# Tracing (``tracelog``) is for small inputs: its entry points call the predicates below
# instead of inlining them, so that the traced build of every algorithm compiles only its
# own control flow (the predicates compile once, for all of them).
@njit(cache=True)
def orient_call(ax, ay, bx, by, cx, cy):
    """``_orient_any`` as a called function (for the traced entry points)."""
    return _orient_any(ax, ay, bx, by, cx, cy)


@njit(cache=True)
def incircle_call(ax, ay, bx, by, cx, cy, dx, dy):
    """``_incircle_any`` as a called function (for the traced entry points)."""
    return _incircle_any(ax, ay, bx, by, cx, cy, dx, dy)


@njit(cache=True)
def triangulate_traced(pts, tv, tn, stack, stats, dup_of, log):
    """``triangulate_any`` filling the event ``log`` (see ``tracelog``)."""
    status, a, b, c = _first_triangle(pts, stats, orient_call)
    if status == OK:
        ntri = init_triangle(tv, tn, a, b, c)
        log_start(log, tv, ntri)
        stats[S_CREATED] += 4
        start = 0
        for p in range(1, pts.shape[0]):
            if p != a and p != b and p != c:
                ntri, start = insert_vertex(pts, tv, tn, ntri, p, start, stack, stats,
                                            dup_of, orient_call, incircle_call, log)
        return status, ntri
    return status, 0


@njit(cache=True)
def count_real(tv, ntri):
    """Number of non-ghost triangles among the first ``ntri`` slots."""
    m = 0
    for t in range(ntri):
        if tv[4 * t] != GHOST and tv[4 * t + 1] != GHOST and tv[4 * t + 2] != GHOST:
            m += 1
    return m


@njit(cache=True)
def extract(tv, tn, ntri, labels, triangles, neighbors, newid):
    """Write the public arrays from the internal ones: real triangles only (``triangles`` and
    ``neighbors`` are (m, 3) with m = ``count_real``), vertices relabelled by ``labels``
    (sorted position -> input row), neighbours -1 across the hull; ``newid`` is scratch of
    ``ntri`` entries. Returns the hull as a counter-clockwise loop of labels starting at its
    smallest label."""
    m = 0
    nh = 0
    for t in range(ntri):
        if tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST:
            newid[t] = -1
            nh += 1
        else:
            newid[t] = m
            m += 1
    nv = labels.shape[0]
    hull_next = np.full(nv, -1, dtype=np.int32)
    first = -1
    for t in range(ntri):
        i = newid[t]
        if i < 0:
            # ghost (x, y, GHOST) in some rotation: the hull runs y -> x
            for k in range(3):
                if tv[4 * t + k] == GHOST:
                    x = tv[4 * t + nxt(k)]
                    y = tv[4 * t + prv(k)]
                    hull_next[y] = x
                    if first < 0 or labels[y] < labels[first]:
                        first = y
            continue
        for k in range(3):
            triangles[i, k] = labels[tv[4 * t + k]]
            neighbors[i, k] = newid[tn[4 * t + k] >> 2]
    return hull_loop(hull_next, first, labels, nh)
