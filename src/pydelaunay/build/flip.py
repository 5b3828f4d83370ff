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
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, init_triangle, nxt, prv, split_triangle
from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _incircle_any, _incircle_ordinary,
                          _orient_any, _orient_ordinary, count_real, extract, incircle_call,
                          orient_call, points_are_ordinary)
from .tracelog import (K_FLIP, K_HULL_FLIP, K_HULL_STEP, NONE, REMOVED, added, event,
                       edge_begin, flip_end, legalize, relabel, slot)
from .tracelog import start as log_start

S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_CREATED, S_DESTROYED, \
    S_HULL_FLIPS, S_TESTED = range(9)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact", "flips",
              "triangles_created", "triangles_destroyed", "sweep_flips", "edges_tested")


def sorted_distinct(pts):
    """The distinct points of ``pts`` in lexicographic (x, y) order.

    Returns ``(spts, labels, dup_rows)``: ``spts`` (m, 2) C-contiguous, ``labels[i]`` the input
    row of ``spts[i]`` (the smallest row among equal points) and ``dup_rows`` (n,) int64 with,
    for every other row, the row it equals, else -1 (the convention of ``delaunay``'s
    ``_finish``). Equal means equal coordinates: -0.0 equals 0.0, as for the predicates.
    """
    n = pts.shape[0]
    # numpy's unstable sort on x alone is six times faster than lexsort; the kernel then
    # orders each run of equal x by (y, row)
    order = np.argsort(pts[:, 0])
    spts = np.empty((n, 2), dtype=np.float64)
    labels = np.empty(n, dtype=np.int32)
    dup_rows = np.full(n, -1, dtype=np.int64)
    m = _sort_runs_and_merge(pts, order, spts, labels, dup_rows)
    return spts[:m], labels[:m], dup_rows


@njit(cache=True)
def _sort_runs_and_merge(pts, order, spts, labels, dup_rows):
    """Complete the sort of ``order`` (sorted by x) to (x, y, row) order, then write the
    distinct points, their smallest rows and the duplicates' rows. Returns their number."""
    n = order.shape[0]
    i = 0
    while i < n:
        j = i + 1
        x = pts[order[i], 0]
        while j < n and pts[order[j], 0] == x:
            j += 1
        if j - i > 1:
            # why: equal x (grids, duplicates): sort by row, then stably by y
            run = np.sort(order[i:j])
            perm = np.argsort(pts[run, 1], kind="mergesort")
            for k in range(j - i):
                order[i + k] = run[perm[k]]
        i = j
    m = 0
    for i in range(n):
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
def ghost_edge(tv, t):
    """The hull edge ``(x, y)`` of ghost ``t`` = ``(x, y, GHOST)`` in some rotation: the
    hull runs ``y -> x`` and the ghost lies to the left of ``x -> y``."""
    if tv[4 * t] == GHOST:
        return tv[4 * t + 1], tv[4 * t + 2]
    if tv[4 * t + 1] == GHOST:
        return tv[4 * t + 2], tv[4 * t]
    return tv[4 * t], tv[4 * t + 1]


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


@njit(cache=True, inline="always")
def _push(tn, tv, c, stack, sp, queued):
    """Push the edge at corner ``c`` unless it is a hull edge or already named on the stack."""
    e = tn[c]
    if queued[c] or queued[e] or _is_ghost(tv, e >> 2):
        return sp
    queued[c] = 1
    stack[sp] = c
    return sp + 1


@njit(cache=True, inline="always")
def _lawson(pts, tv, tn, ntri, stack, queued, stats, incircle, log=None):
    """Flip illegal edges of the ghost-closed triangulation until none is left."""
    sp = 0
    for t in range(ntri):
        if _is_ghost(tv, t):
            continue
        for k in range(3):
            c = 4 * t + k
            if c < tn[c]:
                sp = _push(tn, tv, c, stack, sp, queued)
    n_incircle = 0
    n_exact = 0
    flips = 0
    tested = 0
    while sp > 0:
        sp -= 1
        c = stack[sp]
        queued[c] = 0
        e = tn[c]
        u = e >> 2
        # why: a corner keeps its flag while flips rename its edge; it may name a hull edge now
        if _is_ghost(tv, u):
            continue
        t = c >> 2
        k = c - 4 * t
        a = tv[c]
        b = tv[4 * t + nxt(k)]
        x = tv[4 * t + prv(k)]
        d = tv[e]
        s, ex = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[x, 0], pts[x, 1],
                         pts[d, 0], pts[d, 1])
        n_incircle += 1
        n_exact += ex
        tested += 1
        legalize(log, NONE, tv, c, s > 0.0)
        if s > 0.0:
            # t = (a, b, d) with a at k, u = (d, x, a): the four outer edges may be illegal
            edge_begin(log, K_FLIP, NONE, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            flips += 1
            sp = _push(tn, tv, c, stack, sp, queued)               # b-d
            sp = _push(tn, tv, 4 * t + prv(k), stack, sp, queued)  # a-b
            sp = _push(tn, tv, j2, stack, sp, queued)              # d-x
            sp = _push(tn, tv, e, stack, sp, queued)               # x-a
    stats[S_INCIRCLE] += n_incircle
    stats[S_INCIRCLE_EXACT] += n_exact
    stats[S_FLIPS] += flips
    stats[S_TESTED] += tested
    stats[S_CREATED] += 2 * flips
    stats[S_DESTROYED] += 2 * flips


# one entry point per pair of predicate helpers, as in incremental.py
@njit(cache=True, _nrt=False)
def triangulate_ordinary(pts, tv, tn, stack, queued, stats):
    """Fill ``tv``/``tn`` (room for 2n triangles) with the ghost-closed Delaunay triangulation
    of the sorted distinct ``pts`` by the sweep and flips; ``stack`` and ``queued`` have one
    entry per corner. Returns ``(status, ntri)``. Precondition: ``points_are_ordinary``."""
    status, ntri = _lexicographic(pts, tv, tn, stack, stats, _orient_ordinary)
    if status == OK:
        _lawson(pts, tv, tn, ntri, stack, queued, stats, _incircle_ordinary)
    return status, ntri


@njit(cache=True, _nrt=False)
def triangulate_any(pts, tv, tn, stack, queued, stats):
    """``triangulate_ordinary`` for any finite input (guarded filters, big integers)."""
    status, ntri = _lexicographic(pts, tv, tn, stack, stats, _orient_any)
    if status == OK:
        _lawson(pts, tv, tn, ntri, stack, queued, stats, _incircle_any)
    return status, ntri


@njit(cache=True)
def triangulate_traced(pts, tv, tn, stack, queued, stats, log):
    """``triangulate_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    status, ntri = _lexicographic(pts, tv, tn, stack, stats, orient_call, log)
    if status == OK:
        _lawson(pts, tv, tn, ntri, stack, queued, stats, incircle_call, log)
    return status, ntri


@njit(cache=True)
def _sweep_only(pts, tv, tn, stack, stats):
    return _lexicographic(pts, tv, tn, stack, stats, _orient_any)


def lexicographic_triangulation(pts):
    """The lexicographic triangulation alone (the sweep of step 1, no flips), for teaching
    and tests: ``(triangles, neighbors, hull)`` in rows of ``pts`` (distinct, finite, not
    all collinear), or None when there is no triangle."""
    spts, labels, _ = sorted_distinct(np.ascontiguousarray(pts, dtype=np.float64))
    cap = max(2 * spts.shape[0], 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    status, ntri = _sweep_only(spts, tv, tn, np.empty(4 * cap, dtype=np.int32),
                               np.zeros(len(STAT_NAMES), dtype=np.int64))
    if status != OK:
        return None
    return public_arrays(tv, tn, ntri, labels)


def public_arrays(tv, tn, ntri, labels):
    """``(triangles, neighbors, hull)`` in input rows from the ghost-closed arrays."""
    m = count_real(tv, ntri)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull = extract(tv, tn, ntri, labels, triangles, neighbors, np.empty(ntri, dtype=np.int32))
    return triangles, neighbors, hull


def triangulate(pts, log=None):
    """Delaunay triangulation by Lawson's flips from the lexicographic triangulation.

    The calling convention of the build modules (see ``triangulation._algorithm``): ``pts``
    validated (n, 2) float64; returns ``(status, triangles, neighbors, hull, dup_rows,
    stats)`` in input rows. ``stats`` adds ``sweep_flips`` (ghost flips of the sweep, which
    attach the new point to the hull edges it sees) and ``edges_tested`` to the common
    counters; ``flips`` counts Lawson's flips only. ``log``: an event log to fill
    (``tracelog``), in input rows.
    """
    spts, labels, dup_rows = sorted_distinct(pts)
    m = spts.shape[0]
    cap = max(2 * m, 4)          # 2 (m + 1) - 4 triangles, ghosts included
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    stack = np.empty(4 * cap, dtype=np.int32)
    queued = np.zeros(4 * cap, dtype=np.uint8)
    counters = np.zeros(len(STAT_NAMES), dtype=np.int64)
    build = triangulate_ordinary if points_are_ordinary(spts) else triangulate_any
    if log is None:
        status, ntri = build(spts, tv, tn, stack, queued, counters)
    else:
        status, ntri = triangulate_traced(spts, tv, tn, stack, queued, counters, log)
        relabel(log, labels)
    if status < 0:
        raise RuntimeError("internal error: the sweep found no hull edge seen from a point")
    stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
    stats["duplicates"] = int(pts.shape[0] - m)
    if status != OK:
        return status, None, None, None, dup_rows, stats
    del stack, queued
    triangles, neighbors, hull = public_arrays(tv, tn, ntri, labels)
    return status, triangles, neighbors, hull, dup_rows, stats
