"""Delaunay triangulation as the lower convex hull of the points lifted to the paraboloid.

Lift ``(x, y) -> (x, y, x^2 + y^2)``: the Delaunay triangles are the projections of the lower
facets of the convex hull of the lifted points (Brown 1979; Edelsbrunner and Seidel 1986; the
lecture's lifting map). The hull is built by the randomized incremental algorithm with a
conflict graph (Clarkson and Shor 1989; de Berg et al., *Computational Geometry*, 3rd ed.,
section 11.2), in the variant that keeps each point in the list of *one* facet it sees
(as Qhull's outside sets): inserting point ``p`` deletes the facets visible from it (found by
a search from its facet over adjacent visible facets: the visible region is connected), joins
``p`` to the horizon, and hands each point of a deleted facet's list to a new facet it sees.
Such a facet exists: a point beyond a deleted facet is outside the old hull along a segment
that must cross the new hull on a new facet. The points are inserted in BRIO order (Amenta,
Choi and Rote 2003), which keeps the expected bounds of the conflict graph and is kinder to
the caches than a uniform permutation.

The upper hull is never built: a point at infinity above the paraboloid closes the lower hull
with *vertical* facets, one per hull edge of the planar points. These are exactly the ghost
triangles ``(a, b, GHOST)`` of ``mesh.topology``, so the hull is kept in the same corner
arrays as the other algorithms and returned through ``incremental.extract``.

Exactness. Visibility of a lower facet ``(a, b, c)`` from ``p`` is the sign of
``orient3d`` on the lifted points, which equals ``-incircle(a, b, c, p)`` of the planar points;
the lifted heights are not exact doubles, so the planar predicate decides, with the symbolic
tie-break of ``incircle_perturbed``: that is a perturbation of the lifted heights (Simulation
of Simplicity), which makes coplanar lifted points (cocircular planar points) generic and the
hull, hence the triangulation, the one of the default algorithm. A vertical facet through the
hull edge ``x -> y`` (stored as ghost ``(x, y, GHOST)``) is seen from ``p`` when
``orient2d(x, y, p) > 0``; a point on that line sees it only strictly between ``x`` and ``y``
(its lifted point is then below the facet's lower neighbour, which it sees too, and the
vertical facet must go), never beyond an end, so collinear hull points stay vertices.

Speed (issue 3). The hand-over dominates (about 42 points handed over per inserted point at
a million uniform points, 1.2 tests each): its tests share the new point, so each new facet
gets its incircle coefficients once and a test is a filtered dot product (``lifting_filter``); the
walk along a deleted facet's list is fused with the tests, reading the next link before the
point is pushed on its new list, so that the walk's cache misses overlap the tests; a
facet's search mark and list head live in its padding corner (``MARK``, ``HEAD``), next to
the corners read with them; the next point's facet is prefetched; the counters are kept in
locals. None of this changes which facet a point goes to, so the slots, hence the arrays,
are those of the plain loop (tested against the kernel without the filter).
"""
import numpy as np
from numba import njit

from ..mesh.prefetch import prefetch
from ..mesh.topology import GHOST, init_triangle, link
from .flip import ghost_edge, public_arrays, sorted_distinct
from .incremental import (OK, _first_triangle, _incircle_any,
                          _incircle_ordinary, _orient_any, _orient_ordinary, incircle_call,
                          orient_call, points_are_ordinary)
from .lifting_filter import never_sure, no_planes, offset, plane_sees, planes
from .tracelog import (ADDED, K_FACET, NONE, REMOVED, _log_helper, event, relabel, slot,
                       slots)
from .tracelog import start as log_start
from .order import gather_rows, insertion_order

NO_NEW_FACET = -1        # status: a conflict point saw no new facet (cannot happen)
# a facet's padding corner (``mesh.topology``) holds its search mark (in ``tv``) and the first
# point of its conflict list (in ``tn``): next to the vertices and neighbours read with them
MARK = HEAD = 3

# S_ORIENT, S_ORIENT_EXACT first: ``_first_triangle`` counts into those two slots
S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_CREATED, S_DESTROYED, S_LOWER, \
    S_VERTICAL, S_UPDATES, S_TESTS = range(10)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "triangles_created", "triangles_destroyed", "facets_created",
              "vertical_facets_created", "conflict_updates", "conflict_tests")


@njit(cache=True, inline="always")
def _sees(pts, tv, f, qx, qy, orient, incircle):
    """Whether point ``q`` sees facet ``f`` (lies below its lifted plane, or outside a vertical
    facet). Returns ``(seen, is_incircle, exact)`` for the counters."""
    a = tv[4 * f]
    b = tv[4 * f + 1]
    c = tv[4 * f + 2]
    if a == GHOST or b == GHOST or c == GHOST:
        x, y = ghost_edge(tv, f)
        xx = pts[x, 0]
        xy = pts[x, 1]
        yx = pts[y, 0]
        yy = pts[y, 1]
        s, e = orient(xx, xy, yx, yy, qx, qy)
        if s != 0.0:
            return s > 0.0, 0, e
        # why: q on the line of the hull edge sees the vertical facet only strictly inside
        # the edge (the lower facet on the edge then holds q in its circle); beyond an end
        # the end stays a hull vertex. Collinear points: comparing one coordinate is exact.
        if xx != yx:
            return min(xx, yx) < qx < max(xx, yx), 0, e
        return min(xy, yy) < qy < max(xy, yy), 0, e
    s, e = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1], qx, qy)
    return s > 0.0, 1, e


@njit(cache=True, inline="always")
def _unfiltered(pts, tv, f, qx, qy, orient, incircle):
    """``_sees`` in the filter's terms: ``(seen + 2 * vertical, exact)``."""
    seen, kind, ex = _sees(pts, tv, f, qx, qy, orient, incircle)
    return (1 if seen else 0) + (0 if kind else 2), ex


@_log_helper
def facet_event(log, p, tn, nextp, cavity, nc):
    """The trace's header of the insertion of ``p``: the points the ``nc`` visible facets
    ``cavity`` hand over (their lists, but ``p``)."""
    nm = -1
    for i in range(nc):
        q = tn[4 * cavity[i] + HEAD]
        while q >= 0:
            nm += 1
            q = nextp[q]
    event(log, K_FACET, p, NONE, NONE, nm)


@njit(cache=True, inline="always")
def _insert(pts, tv, tn, ntri, p, work, stats, orient, incircle, prepare, filtered,
            log=None):
    """Add point ``p`` (in the list of a facet it sees) to the hull. Returns the new slot
    count, or NO_NEW_FACET."""
    nextp, home, cavity, bd_a, bd_b, bd_out, moving, start_at, plane = work
    px = pts[p, 0]
    py = pts[p, 1]
    inside = 2 * p           # mark stamps of this insertion: visible, tested and not visible
    outside = 2 * p + 1
    f0 = home[p]
    cavity[0] = f0
    if p + 1 < home.shape[0]:
        # the next point's facet, unless this insertion hands the point on (then its new
        # facet is hot anyway): its corners are read first by the next search
        f1 = home[p + 1]
        if f1 >= 0:
            prefetch(tv, 4 * f1)
            prefetch(tn, 4 * f1)
    tv[4 * f0 + MARK] = inside
    nc = 1
    nb = 0
    i = 0
    searched = 0             # the search's predicate calls: all, orient2d, exact ones
    searched_or = 0
    searched_ex_in = 0
    searched_ex_or = 0
    # the visible facets, by a search over adjacent facets; the horizon edges on the way
    while i < nc:
        f = cavity[i]
        i += 1
        for k in range(3):
            g = tn[4 * f + k] >> 2
            mark = tv[4 * g + MARK]
            if mark != inside:
                if mark != outside:
                    seen, kind, ex = _sees(pts, tv, g, px, py, orient, incircle)
                    searched += 1
                    if kind:
                        searched_ex_in += ex
                    else:
                        searched_or += 1
                        searched_ex_or += ex
                    if seen:
                        tv[4 * g + MARK] = inside
                        cavity[nc] = g
                        nc += 1
                        continue
                    tv[4 * g + MARK] = outside
                # the edge opposite corner k of f, as f runs it (counter-clockwise)
                bd_a[nb] = tv[4 * f + (1 if k == 0 else (2 if k == 1 else 0))]
                bd_b[nb] = tv[4 * f + (2 if k == 0 else (0 if k == 1 else 1))]
                bd_out[nb] = tn[4 * f + k]
                nb += 1
    # the conflict lists of the visible facets (their slots are about to be reused)
    for i in range(nc):
        moving[i] = tn[4 * cavity[i] + HEAD]
    home[p] = -1
    facet_event(log, p, tn, nextp, cavity, nc)
    slots(log, REMOVED, tv, cavity, nc)
    # the cone from p over the horizon: nb = nc + 2 new facets (a, b, p), p at corner 2
    ghost_start = -1
    for j in range(nb):
        n_ = cavity[j] if j < nc else ntri + (j - nc)
        a = bd_a[j]
        b = bd_b[j]
        tv[4 * n_] = a
        tv[4 * n_ + 1] = b
        tv[4 * n_ + 2] = p
        tv[4 * n_ + MARK] = -1
        tn[4 * n_ + HEAD] = -1
        link(tn, 4 * n_ + 2, bd_out[j])
        if a == GHOST:
            ghost_start = n_      # the ghost vertex is never an array index
            stats[S_VERTICAL] += 1
        else:
            start_at[a] = n_
            if b == GHOST:
                stats[S_VERTICAL] += 1
            else:
                stats[S_LOWER] += 1
    for j in range(nb):
        n_ = cavity[j] if j < nc else ntri + (j - nc)
        b = bd_b[j]
        # the new facet starting at b shares the edge (b, p): its corner 1 faces it
        m_ = ghost_start if b == GHOST else start_at[b]
        link(tn, 4 * n_, 4 * m_ + 1)
        slot(log, ADDED, tv, n_)
    stats[S_CREATED] += nb
    stats[S_DESTROYED] += nc
    prepare(pts, bd_a, bd_b, nb, px, py, plane)
    # hand each conflict point to a new facet it sees; consecutive points of a list are
    # close, so start from the facet the previous one went to. The next point of a list is
    # read before the point is pushed on its new list (it is the same link), so the walk
    # along a list overlaps the tests.
    last = 0
    nm = 0
    tests = 0
    orients = 0
    exacts_in = 0
    exacts_or = 0
    for i in range(nc):
        q = moving[i]
        while q >= 0:
            q_next = nextp[q]
            if q == p:
                q = q_next
                continue
            qx = pts[q, 0]
            qy = pts[q, 1]
            cdx = qx - px
            cdy = qy - py
            clift = cdx * cdx + cdy * cdy
            found = -1
            for s in range(nb):
                j = last + s
                if j >= nb:
                    j -= nb
                tests += 1
                sure = filtered(plane, j, cdx, cdy, clift)
                if sure < 0:
                    # ``_unfiltered`` written out: the loop compiled about 4 % faster so
                    n_ = cavity[j] if j < nc else ntri + (j - nc)
                    seen, kind, ex = _sees(pts, tv, n_, qx, qy, orient, incircle)
                    if kind:
                        exacts_in += ex
                    else:
                        exacts_or += ex
                    sure = (1 if seen else 0) + (0 if kind else 2)
                orients += sure >> 1
                if sure & 1:
                    found = j
                    break
            if found < 0:
                return NO_NEW_FACET
            last = found
            f = cavity[found] if found < nc else ntri + (found - nc)
            home[q] = f
            nextp[q] = tn[4 * f + HEAD]
            tn[4 * f + HEAD] = q
            nm += 1
            q = q_next
    stats[S_TESTS] += tests
    stats[S_INCIRCLE] += tests - orients + searched - searched_or
    stats[S_INCIRCLE_EXACT] += exacts_in + searched_ex_in
    stats[S_ORIENT] += orients + searched_or
    stats[S_ORIENT_EXACT] += exacts_or + searched_ex_or
    stats[S_UPDATES] += nm
    return ntri + 2


@njit(cache=True, inline="always")
def _hull(pts, tv, tn, work, stats, orient, incircle, prepare, filtered, log=None):
    """The lower hull of the lifted ``pts`` (distinct, in insertion order), closed by
    vertical facets. Returns ``(status, ntri)``."""
    nextp, home = work[:2]
    n = pts.shape[0]
    status, a, b, c = _first_triangle(pts, stats, orient)
    if status != OK:
        return status, 0
    ntri = init_triangle(tv, tn, a, b, c)
    log_start(log, tv, ntri)
    stats[S_CREATED] += 4
    stats[S_LOWER] += 1
    stats[S_VERTICAL] += 3
    for f in range(4):
        tn[4 * f + HEAD] = -1
    # every other point sees one of the four first facets: inside the closed triangle it is
    # in its circle, outside it is strictly beyond one of its edges. Facets 0-2 share c:
    # (a, b, c), the ghosts (b, GHOST, c) and (GHOST, a, c) rotated to end at c, for the
    # filter; ghost 3 (b, a, GHOST) is left to the predicates
    bd_a, bd_b = work[3], work[4]
    plane = work[8]
    bd_a[0], bd_b[0], bd_a[1], bd_b[1], bd_a[2], bd_b[2] = a, b, b, GHOST, GHOST, a
    cx = pts[c, 0]
    cy = pts[c, 1]
    prepare(pts, bd_a, bd_b, 3, cx, cy, plane)
    tests = 0
    orients = 0
    exacts = 0
    exacts_or = 0
    for q in range(n):
        if q == a or q == b or q == c:
            continue
        qx, qy, cdx, cdy, clift = offset(pts, q, cx, cy)
        for f in range(4):
            sure = filtered(plane, f, cdx, cdy, clift) if f < 3 else -1
            if sure < 0:
                sure, ex = _unfiltered(pts, tv, f, qx, qy, orient, incircle)
                exacts += ex
                exacts_or += ex * (sure >> 1)
            orients += sure >> 1
            tests += 1
            if sure & 1:
                home[q] = f
                nextp[q] = tn[4 * f + HEAD]
                tn[4 * f + HEAD] = q
                break
    stats[S_INCIRCLE] += tests - orients
    stats[S_INCIRCLE_EXACT] += exacts - exacts_or
    stats[S_ORIENT] += orients
    stats[S_ORIENT_EXACT] += exacts_or
    for p in range(n):
        if p == a or p == b or p == c:
            continue
        ntri = _insert(pts, tv, tn, ntri, p, work, stats, orient, incircle, prepare, filtered,
                       log)
        if ntri < 0:
            return NO_NEW_FACET, 0
    return OK, ntri


# one entry point per pair of predicate helpers, as in incremental.py
@njit(cache=True, _nrt=False)
def hull_ordinary(pts, tv, tn, work, stats):
    """Fill ``tv``/``tn`` with the ghost-closed lower hull of the lifted ``pts`` (distinct);
    ``work`` holds the scratch arrays of ``triangulate``. Returns ``(status, ntri)``.
    Precondition: ``points_are_ordinary(pts)``."""
    return _hull(pts, tv, tn, work, stats, _orient_ordinary, _incircle_ordinary, planes,
                 plane_sees)


@njit(cache=True, _nrt=False)
def hull_any(pts, tv, tn, work, stats):
    """``hull_ordinary`` for any finite input (guarded filters, big integers)."""
    return _hull(pts, tv, tn, work, stats, _orient_any, _incircle_any, no_planes,
                 never_sure)


@njit(cache=True)
def hull_traced(pts, tv, tn, work, stats, log):
    """``hull_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    return _hull(pts, tv, tn, work, stats, orient_call, incircle_call, no_planes,
                 never_sure, log)


def lower_hull(spts, log=None):
    """The ghost-closed lower hull of the lifted distinct points ``spts``, inserted in row
    order. Returns ``(status, tv, tn, ntri, counters)`` (``counters`` in ``STAT_NAMES``
    order); the result does not depend on the order, only the counters do. ``log``: an
    event log to fill (``tracelog``), in rows of ``spts``."""
    m = spts.shape[0]
    cap = max(2 * m, 4)          # 2 (m + 1) - 4 facets at the end, never more before
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    i32 = np.int32
    # nextp, home, cavity, bd_a, bd_b, bd_out, moving, start_at, plane (see _insert; plane:
    # 6 coefficients per new facet, its pages touched as used)
    work = (np.empty(m, i32), np.empty(m, i32), np.empty(cap, i32), np.empty(cap, i32),
            np.empty(cap, i32), np.empty(cap, i32), np.empty(cap, i32), np.empty(m, i32),
            np.empty(6 * cap, np.float64))
    counters = np.zeros(len(STAT_NAMES), dtype=np.int64)
    build = hull_ordinary if points_are_ordinary(spts) else hull_any
    if log is None:
        status, ntri = build(spts, tv, tn, work, counters)
    else:
        status, ntri = hull_traced(spts, tv, tn, work, counters, log)
    if status == NO_NEW_FACET:
        raise RuntimeError("internal error: a conflict point saw no new facet")
    return status, tv, tn, ntri, counters


def triangulate(pts, log=None):
    """Delaunay triangulation as the lower convex hull of the lifted points.

    The calling convention of the build modules (see ``triangulation._algorithm``). ``stats``
    counts every facet in ``triangles_created`` / ``triangles_destroyed`` and adds
    ``facets_created`` (lower facets: triangles), ``vertical_facets_created`` (facets through
    the point at infinity: hull edges), ``conflict_updates`` (points handed to a new facet)
    and ``conflict_tests`` (the predicate calls spent on finding those facets). ``log``: an
    event log to fill (``tracelog``), in input rows.
    """
    dpts, dlabels, dup_rows = sorted_distinct(pts)
    m = dpts.shape[0]
    order = insertion_order(dpts)
    status, tv, tn, ntri, counters = lower_hull(gather_rows(dpts, order), log)
    if log is not None:
        relabel(log, dlabels[order])
    stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
    stats.update(flips=0, duplicates=int(pts.shape[0] - m))
    if status != OK:
        return status, None, None, None, dup_rows, stats
    triangles, neighbors, hull = public_arrays(tv, tn, ntri, dlabels[order])
    return status, triangles, neighbors, hull, dup_rows, stats
