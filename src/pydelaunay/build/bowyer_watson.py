"""Bowyer-Watson insertion: delete the triangles in conflict with the new point, fill the hole.

A. Bowyer, *Computing Dirichlet tessellations*, and D. F. Watson, *Computing the
n-dimensional Delaunay tessellation with application to Voronoi polytopes*, The Computer
Journal 24 (1981). Each new point p is located by the visibility walk of ``incremental.py``
(points in BRIO/Hilbert order, so the walk is short); the triangles whose circumcircle
contains p (the *cavity*, connected and star-shaped from p) are found by growing from the
located triangle through neighbours, deleted, and p is joined to every edge of the cavity's
boundary.

The hull is closed by the ghost vertex of ``mesh.topology``. A ghost triangle over the hull
edge x -> y is in conflict with p when p is strictly outside that edge (as in
``incremental.py``) and also when p lies inside the segment x y: then the real triangle on
the edge is in the cavity too (p is on its circle's chord) and the edge must go, else p
would be joined to it by a flat triangle. A point on the edge's line beyond its ends is not
in conflict with it: the end stays a hull vertex, collinear hull points included. Real
triangles use the perturbed incircle of the default algorithm, so the cavity, and the
result, are those of the unique perturbed Delaunay triangulation.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, init_triangle, link, nxt, prv
from .incremental import (OK, _first_triangle, _incircle_any, _incircle_ordinary, _locate,
                          _orient_any, _orient_ordinary, count_real, extract, incircle_call,
                          orient_call, points_are_ordinary)
from .tracelog import (ADDED, K_CAVITY, K_DUPLICATE, NONE, REMOVED, event, relabel, slot,
                       slots)
from .tracelog import start as log_start
from .flip import ghost_edge
from .order import gather_rows, insertion_order

# the first eight counters are laid out as in incremental.py, whose walk and first
# triangle fill them
S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_STEPS, S_DUPLICATES, \
    S_CREATED, S_DESTROYED, S_CAVITY_SUM, S_CAVITY_MAX = range(11)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "flips", "walk_steps", "duplicates", "triangles_created",
              "triangles_destroyed", "cavity_triangles", "cavity_max")


@njit(cache=True, inline="always")
def _between(ux, uy, wx, wy, px, py):
    """Whether p, known to be on the line u w, lies strictly between u and w."""
    if ux != wx:
        return min(ux, wx) < px < max(ux, wx)
    return min(uy, wy) < py < max(uy, wy)


@njit(cache=True, inline="always")
def _in_conflict(pts, tv, u, p, stats, orient, incircle):
    """Whether triangle ``u`` (real or ghost) is in conflict with point ``p``."""
    a = tv[4 * u]
    b = tv[4 * u + 1]
    d = tv[4 * u + 2]
    px = pts[p, 0]
    py = pts[p, 1]
    if a == GHOST or b == GHOST or d == GHOST:
        x, y = ghost_edge(tv, u)
        s, e = orient(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], px, py)
        stats[S_ORIENT] += 1
        stats[S_ORIENT_EXACT] += e
        if s == 0.0:
            # on the hull edge's line: in conflict only inside the segment (module header)
            return _between(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], px, py)
        return s > 0.0
    s, e = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[d, 0], pts[d, 1], px, py)
    stats[S_INCIRCLE] += 1
    stats[S_INCIRCLE_EXACT] += e
    return s > 0.0


@njit(cache=True, inline="always")
def _insert(pts, tv, tn, ntri, p, start, mark, cavity, bnd, start_of, stats, dup_of, orient,
            incircle, log=None):
    """Insert point ``p`` into the ghost-closed Delaunay triangulation by Bowyer-Watson.

    ``mark`` (one stamp per slot), ``cavity`` and the (k, 3) ``bnd`` are scratch of at least
    the slot capacity (plus 2 rows for ``bnd``), ``start_of`` of n + 1 entries. Returns the
    new slot count and a real triangle at p (for the next walk). ``log``: see ``tracelog``.
    """
    t, zeros, where = _locate(pts, tv, tn, start, p, stats, orient, log)
    if zeros == 2:
        dup_of[p] = tv[4 * t + where]
        stats[S_DUPLICATES] += 1
        event(log, K_DUPLICATE, p, dup_of[p], NONE, 0)
        return ntri, t
    # the located triangle holds p inside or on an edge (inside its circle: no test needed)
    # or is a ghost whose hull edge has p strictly outside
    inside = 2 * p + 1
    outside = 2 * p + 2
    mark[t] = inside
    cavity[0] = t
    ncav = 1
    i = 0
    while i < ncav:
        c = cavity[i]
        i += 1
        for k in range(3):
            u = tn[4 * c + k] >> 2
            if mark[u] == inside or mark[u] == outside:
                continue
            if _in_conflict(pts, tv, u, p, stats, orient, incircle):
                mark[u] = inside
                cavity[ncav] = u
                ncav += 1
            else:
                mark[u] = outside
    # the boundary: edges of cavity triangles whose neighbour stays, counter-clockwise
    nb = 0
    for i in range(ncav):
        c = cavity[i]
        for k in range(3):
            e = tn[4 * c + k]
            if mark[e >> 2] != inside:
                bnd[nb, 0] = tv[4 * c + nxt(k)]
                bnd[nb, 1] = tv[4 * c + prv(k)]
                bnd[nb, 2] = e
                nb += 1
    # a disk whose vertices all lie on its boundary: nb == ncav + 2 new triangles, in the
    # cavity's slots and two new ones
    event(log, K_CAVITY, p, NONE, NONE, ncav)
    slots(log, REMOVED, tv, cavity, ncav)
    cavity[ncav] = ntri
    cavity[ncav + 1] = ntri + 1
    ntri += 2
    for i in range(nb):
        s = cavity[i]
        a = bnd[i, 0]
        tv[4 * s] = a
        tv[4 * s + 1] = bnd[i, 1]
        tv[4 * s + 2] = p
        link(tn, 4 * s + 2, bnd[i, 2])
        start_of[a + 1] = s          # + 1: the ghost (-1) has entry 0
    start = -1
    for i in range(nb):
        s = cavity[i]
        b = tv[4 * s + 1]
        # (a, b, p) and (b, c, p) share the edge b-p, opposite a and opposite c
        link(tn, 4 * s, 4 * start_of[b + 1] + 1)
        if start < 0 and tv[4 * s] != GHOST and b != GHOST:
            start = s
        slot(log, ADDED, tv, s)
    stats[S_CREATED] += nb
    stats[S_DESTROYED] += ncav
    stats[S_CAVITY_SUM] += ncav
    stats[S_CAVITY_MAX] = max(stats[S_CAVITY_MAX], ncav)
    return ntri, start


@njit(cache=True, inline="always")
def _build(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of, orient, incircle,
           log=None):
    status, a, b, c = _first_triangle(pts, stats, orient)
    if status != OK:
        return status, 0
    ntri = init_triangle(tv, tn, a, b, c)
    log_start(log, tv, ntri)
    stats[S_CREATED] += 4
    start = 0
    for p in range(1, pts.shape[0]):
        if p == a or p == b or p == c:
            continue
        ntri, start = _insert(pts, tv, tn, ntri, p, start, mark, cavity, bnd, start_of,
                              stats, dup_of, orient, incircle, log)
    return OK, ntri


# one entry point per pair of predicate helpers, as in incremental.py
@njit(cache=True, _nrt=False)
def _build_ordinary(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of):
    return _build(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of,
                  _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def _build_any(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of):
    return _build(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of,
                  _orient_any, _incircle_any)


@njit(cache=True)
def _build_traced(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of, log):
    """``_build_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    return _build(pts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of,
                  orient_call, incircle_call, log)


def triangulate(pts, seed=0x5EED, log=None):
    """Delaunay triangulation of ``pts`` by Bowyer-Watson insertion in BRIO/Hilbert order
    (the calling convention of ``triangulation._algorithm``).

    Parameters
    ----------
    pts : (n, 2) float64, C-contiguous, finite, n >= 1
    seed : int
        Seed of the BRIO rounds (changes the counters, never the result).
    log : optional
        An event log to fill (``tracelog``), in input rows.

    Returns
    -------
    (status, triangles, neighbors, hull, dup_rows, stats)
    """
    return _run(pts, insertion_order(pts, seed), log)


def triangulate_in_order(pts):
    """``triangulate`` inserting the rows in their given order (no BRIO): for tests and
    teaching; the walk may then be long."""
    return _run(pts, np.arange(pts.shape[0]))


def _run(pts, order, log=None):
    n = pts.shape[0]
    spts = gather_rows(pts, order)
    cap = max(2 * n, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    mark = np.zeros(cap, dtype=np.int32)
    cavity = np.empty(cap + 2, dtype=np.int32)
    bnd = np.empty((cap + 2, 3), dtype=np.int32)
    start_of = np.empty(n + 1, dtype=np.int32)
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    dup_of = np.full(n, -1, dtype=np.int32)
    build = _build_ordinary if points_are_ordinary(spts) else _build_any
    if log is None:
        status, ntri = build(spts, tv, tn, mark, cavity, bnd, start_of, stats, dup_of)
    else:
        status, ntri = _build_traced(spts, tv, tn, mark, cavity, bnd, start_of, stats,
                                     dup_of, log)
        relabel(log, order)
    counters = {name: int(v) for name, v in zip(STAT_NAMES, stats)}
    dup_rows = np.full(n, -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[order[hits]] = order[dup_of[hits]]
    if status != OK:
        return status, None, None, None, dup_rows, counters
    m = count_real(tv, ntri)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull = extract(tv, tn, ntri, order.astype(np.int32), triangles, neighbors,
                   np.empty(ntri, dtype=np.int32))
    return status, triangles, neighbors, hull, dup_rows, counters
