"""Lawson's flip algorithm: a lexicographic triangulation, then flips of illegal edges.

C. L. Lawson, *Software for C1 surface interpolation* (1977); the lecture's book chapter,
Figure 2.1 (the lexicographic, or sweep, triangulation) and its flip algorithm: any
triangulation becomes the Delaunay triangulation by flipping illegal edges, one at a time, until
none is left (each flip lowers the triangulation in the lifted picture, so it terminates).

1. *Lexicographic triangulation.* Sort the distinct points by (x, y) and add them in that
   order. Each new point is lexicographically larger than all before, hence strictly outside
   their hull, and it sees (strictly) one of the two hull edges at the previous maximum: split
   the ghost triangle of that edge, then flip the neighbouring ghosts it sees too (a ghost
   ``(x, y, GHOST)`` is seen from ``p`` when ``orient2d(x, y, p) > 0``). A hull edge collinear
   with the new point is not seen: its end stays a hull vertex, so collinear hull points are
   vertices, as in every algorithm of the package.
2. *Flips.* Every interior edge goes on a stack; an edge ``b-x`` between ``(a, b, x)`` and
   ``(d, x, b)`` is illegal when ``incircle(a, b, x, d) > 0`` with the symbolic tie-break of
   ``incircle_perturbed`` (Simulation of Simplicity on the lifted heights), so that the result
   is exactly the triangulation of the default algorithm, also on cocircular points. A flip
   can only make the four outer edges of its quadrilateral illegal; those are pushed again.

The stack holds corners (``4*t + k``: the edge opposite vertex ``k`` of ``t``), each at most
once (a flag per corner): a corner popped is tested with whatever edge it names then, which is
safe because every flip pushes the corners of all the edges it may have made illegal.

From ``flip_lawson.SIDES_MIN`` points on, step 2 flips the left and right halves of the points
on two threads, then the seam between them (``flip_lawson.py``); the sort and the extraction of
the public arrays are shared with the sweep-hull (``sweephull_order.py``,
``sweephull_extract.py``).
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, init_triangle, nxt, split_triangle
from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _orient_any, _orient_ordinary,
                          incircle_call, orient_call, points_are_ordinary)
from .tracelog import (K_HULL_FLIP, K_HULL_STEP, NONE, REMOVED, added, event, edge_begin,
                       flip_end, relabel, slot)
from .tracelog import start as log_start
from . import flip_lawson
from .flip_lawson import (S_CREATED, S_DESTROYED, S_HULL_FLIPS, S_ORIENT, S_ORIENT_EXACT,
                          STAT_NAMES as _STAT_NAMES)
from .flip_lawson import side as lawson
from .sweephull_extract import extract_public, ghost_edge, run_tasks, usable_workers
from .sweephull_order import sorted_order

# the counters' layout is flip_lawson's (its flip loop fills them); these names stay here
STAT_NAMES = _STAT_NAMES


def sorted_distinct(pts):
    """The distinct points of ``pts`` in lexicographic (x, y) order.

    Returns ``(spts, labels, dup_rows)``: ``spts`` (m, 2) C-contiguous, ``labels[i]`` the input
    row of ``spts[i]`` (the smallest row among equal points) and ``dup_rows`` (n,) int64 with,
    for every other row, the row it equals, else -1 (the convention of ``delaunay``'s
    ``_finish``). Equal means equal coordinates: -0.0 equals 0.0, as for the predicates.
    """
    n = pts.shape[0]
    # numpy's unstable sort on x alone, then each run of equal x by (y, row)
    order = sorted_order(np.ascontiguousarray(pts[:, 0]), pts)
    spts = np.empty((n, 2), dtype=np.float64)
    labels = np.empty(n, dtype=np.int32)
    dup_rows = np.full(n, -1, dtype=np.int64)
    m = _merge_equal(pts, order, spts, labels, dup_rows)
    return spts[:m], labels[:m], dup_rows


@njit(cache=True)
def _merge_equal(pts, order, spts, labels, dup_rows):
    """Write the distinct points of ``order`` (in (x, y, row) order), their smallest rows
    and the duplicates' rows. Returns their number."""
    m = 0
    for i in range(order.shape[0]):
        r = order[i]
        if m > 0 and pts[r, 0] == spts[m - 1, 0] and pts[r, 1] == spts[m - 1, 1]:
            dup_rows[r] = labels[m - 1]
            continue
        spts[m, 0] = pts[r, 0]
        spts[m, 1] = pts[r, 1]
        labels[m] = r
        m += 1
    return m


@njit(cache=True, inline="always")
def _ghost_seen(tv, t, pts, px, py, stats, orient):
    """Whether ``p`` lies strictly outside the hull edge of ghost ``t``."""
    x, y = ghost_edge(tv, t)
    s, e = orient(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], px, py)
    stats[S_ORIENT] += 1
    stats[S_ORIENT_EXACT] += e
    return s > 0.0


@njit(cache=True, inline="always")
def _is_ghost(tv, t):
    return tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST


@njit(cache=True, inline="always")
def _sweep_add(pts, tv, tn, ntri, p, g, stack, stats, orient, log=None):
    """Connect ``p`` to every hull edge it sees, starting from ghost ``g`` (seen, unchecked).
    Returns ``(ntri, ghost)``: the slot count and a ghost incident to ``p``."""
    t1 = ntri
    t2 = ntri + 1
    event(log, K_HULL_STEP, p, NONE, NONE, 0)
    slot(log, REMOVED, tv, g)
    split_triangle(tv, tn, g, p, t1, t2)
    added(log, tv, g, t1, t2, -1)
    ntri += 2
    stats[S_CREATED] += 3
    stats[S_DESTROYED] += 1
    px = pts[p, 0]
    py = pts[p, 1]
    # the split ghost became the real triangle on the seen edge and two ghosts at p; each
    # ghost across a ghost edge opposite p that p also sees is flipped into a real triangle
    stack[0] = 4 * g + 2
    stack[1] = 4 * t1 + 2
    stack[2] = 4 * t2 + 2
    sp = 3
    last = t1 if _is_ghost(tv, t1) else t2
    while sp > 0:
        sp -= 1
        c = stack[sp]
        u = tn[c] >> 2
        if not _is_ghost(tv, u):
            continue
        if _ghost_seen(tv, u, pts, px, py, stats, orient):
            edge_begin(log, K_HULL_FLIP, p, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            stats[S_HULL_FLIPS] += 1
            stats[S_CREATED] += 2
            stats[S_DESTROYED] += 2
            stack[sp] = c
            stack[sp + 1] = j2
            sp += 2
        else:
            last = c >> 2
    return ntri, last


@njit(cache=True, inline="always")
def _seen_ghost_at(tv, tn, g, v, pts, px, py, stats, orient):
    """One of the two ghosts at hull vertex ``v`` (``g`` is one of them) that ``p`` sees, or
    -1. The other ghost at ``v`` is across ``g``'s edge from ``v`` to the ghost vertex."""
    if _ghost_seen(tv, g, pts, px, py, stats, orient):
        return g
    for k in range(3):
        w = tv[4 * g + k]
        if w != GHOST and w != v:
            h = tn[4 * g + k] >> 2
            if _ghost_seen(tv, h, pts, px, py, stats, orient):
                return h
    return -1


@njit(cache=True, inline="always")
def _ghost_at(tv, tn, t, v):
    """A ghost incident to hull vertex ``v``, turning about ``v`` from triangle ``t`` (which
    holds ``v``): each step crosses the edge from ``v`` to the vertex before it."""
    while not _is_ghost(tv, t):
        k = 0
        while tv[4 * t + k] != v:
            k += 1
        t = tn[4 * t + nxt(k)] >> 2
    return t


@njit(cache=True, inline="always")
def _lexicographic(pts, tv, tn, stack, stats, orient, log=None):
    """The lexicographic triangulation of the sorted distinct ``pts`` (Figure 2.1), closed by
    ghosts. Returns ``(status, ntri)``; status -1 is an internal error (cannot happen)."""
    n = pts.shape[0]
    if n == 1:
        return SINGLE_POINT, 0
    # why a run: the first points may lie on one line; they make a fan with the first point
    # ``k`` off that line (each run point sees the edge from the previous one to ``k``)
    k = -1
    o = 0.0
    for i in range(2, n):
        o, e = orient(pts[0, 0], pts[0, 1], pts[1, 0], pts[1, 1], pts[i, 0], pts[i, 1])
        stats[S_ORIENT] += 1
        stats[S_ORIENT_EXACT] += e
        if o != 0.0:
            k = i
            break
    if k < 0:
        return ALL_COLLINEAR, 0
    if o > 0.0:
        ntri = init_triangle(tv, tn, 0, 1, k)
    else:
        ntri = init_triangle(tv, tn, 1, 0, k)
    log_start(log, tv, ntri)
    stats[S_CREATED] += 4
    # slot 0 keeps the first triangle: the sweep only splits and flips ghosts
    g = _ghost_at(tv, tn, 0, 1)
    for p in range(2, n):
        if p == k:
            continue
        v = p - 1
        if p == k + 1:
            v = k
            g = _ghost_at(tv, tn, 0, k)
        # why the previous point: p, lexicographically larger than every point before,
        # strictly sees one of the two hull edges at the previous maximum v (the hull's
        # cone at v holds only lexicographically smaller directions); a run point sees the
        # edge from the previous run point to k. ``g`` is a ghost at v
        h = _seen_ghost_at(tv, tn, g, v, pts, pts[p, 0], pts[p, 1], stats, orient)
        if h < 0:
            return -1, ntri
        ntri, g = _sweep_add(pts, tv, tn, ntri, p, h, stack, stats, orient, log)
    return OK, ntri


# one entry point per pair of predicate helpers, as in incremental.py; the flips' loop is
# flip_lawson's
@njit(cache=True)
def triangulate_traced(pts, tv, tn, stack, queued, stats, log):
    """Both steps for any finite input, filling the event ``log`` (see
    ``incremental.triangulate_traced``); ``stack`` and ``queued`` have one entry per corner.
    Returns ``(status, ntri)``."""
    status, ntri = _lexicographic(pts, tv, tn, stack, stats, orient_call, log)
    if status == OK:
        lawson(pts, tv, tn, ntri, stack, queued, stats, incircle_call, 0, pts.shape[0], log)
    return status, ntri


@njit(cache=True, _nrt=False)
def lexicographic_ordinary(pts, tv, tn, stack, stats):
    """Step 1 alone: ``_lexicographic`` with the "ordinary" predicates (precondition:
    ``points_are_ordinary``). Returns ``(status, ntri)``."""
    return _lexicographic(pts, tv, tn, stack, stats, _orient_ordinary)


@njit(cache=True, _nrt=False)
def lexicographic_any(pts, tv, tn, stack, stats):
    """``lexicographic_ordinary`` for any finite input."""
    return _lexicographic(pts, tv, tn, stack, stats, _orient_any)


def lexicographic_triangulation(pts):
    """The lexicographic triangulation alone (the sweep of step 1, no flips), for teaching
    and tests: ``(triangles, neighbors, hull)`` in rows of ``pts`` (distinct, finite, not
    all collinear), or None when there is no triangle."""
    spts, labels, _ = sorted_distinct(np.ascontiguousarray(pts, dtype=np.float64))
    cap = max(2 * spts.shape[0], 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    status, ntri = lexicographic_any(spts, tv, tn, np.empty(4 * cap, dtype=np.int32),
                                     np.zeros(len(STAT_NAMES), dtype=np.int64))
    if status != OK:
        return None
    return public_arrays(tv, tn, ntri, labels)


def public_arrays(tv, tn, ntri, labels, workers=1):
    """``(triangles, neighbors, hull)`` in input rows from the ghost-closed arrays, on
    ``workers`` threads (see ``sweephull_extract``; the same arrays for any number)."""
    return extract_public(tv, tn, ntri, labels, workers)


def triangulate(pts, log=None, workers=None):
    """Delaunay triangulation by Lawson's flips from the lexicographic triangulation.

    The calling convention of the build modules (see ``triangulation._algorithm``): ``pts``
    validated (n, 2) float64; returns ``(status, triangles, neighbors, hull, dup_rows,
    stats)`` in input rows. ``stats`` adds ``sweep_flips`` (ghost flips of the sweep, which
    attach the new point to the hull edges it sees) and ``edges_tested`` to the common
    counters; ``flips`` counts Lawson's flips only. ``log``: an event log to fill
    (``tracelog``), in input rows. ``workers``: threads (None: the usable cores, at most
    2) for Lawson's flips on the two halves of the points from ``flip_lawson.SIDES_MIN``
    points on (see ``flip_lawson``; the trace runs the single loop) and for the extraction
    of the public arrays; the arrays do not depend on it.
    """
    spts, labels, dup_rows = sorted_distinct(pts)
    m = spts.shape[0]
    cap = max(2 * m, 4)          # 2 (m + 1) - 4 triangles, ghosts included
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    stack = np.empty(4 * cap, dtype=np.int32)
    queued = np.zeros(4 * cap, dtype=np.uint8)
    counters = np.zeros(len(STAT_NAMES), dtype=np.int64)
    ordinary = points_are_ordinary(spts)
    workers = usable_workers(workers)
    if log is not None:
        # the trace runs the single loop (the same triangles)
        status, ntri = triangulate_traced(spts, tv, tn, stack, queued, counters, log)
        relabel(log, labels)
    else:
        sweep = lexicographic_ordinary if ordinary else lexicographic_any
        status, ntri = sweep(spts, tv, tn, stack, counters)
        del stack
        if status == OK:
            flip_lawson.lawson(spts, tv, tn, ntri, queued, counters, ordinary, run_tasks,
                               workers)
    if status < 0:
        raise RuntimeError("internal error: the sweep found no hull edge seen from a point")
    stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
    stats["duplicates"] = int(pts.shape[0] - m)
    if status != OK:
        return status, None, None, None, dup_rows, stats
    del queued
    triangles, neighbors, hull = public_arrays(tv, tn, ntri, labels, workers)
    return status, triangles, neighbors, hull, dup_rows, stats
