"""Conforming Delaunay triangulation: split the subsegments of a constrained Delaunay
triangulation until none is encroached, so that every edge, constrained or not, is locally
Delaunay and the whole triangulation is Delaunay (Triangle's ``-D``).

A subsegment is *encroached* when the apex of one of its two triangles lies strictly inside
its diametral circle (Ruppert 1995; Shewchuk 2002, *Delaunay refinement algorithms for
triangular mesh generation*, the definition of encroachment). When neither apex is, both angles opposite the
edge are at most 90 degrees, their sum at most 180, and the edge is locally Delaunay; the
unconstrained edges are kept locally Delaunay by the flips after each insertion (Chew 1989),
so when the queue empties every edge is locally Delaunay and the triangulation is Delaunay
(the Delaunay lemma). As Triangle carves holes and concavities before it conforms, only
apexes in the domain's triangles (``alive``) count, so the kept triangles are Delaunay
among themselves without splits for vertices outside.

An encroached subsegment is split at its midpoint, except where one endpoint is a vertex
that several segments share (a possibly small input angle): there the split point is at the
power-of-two distance from that vertex nearest the midpoint, so the vertices on all the
segments around it lie on common concentric circles and cannot encroach one another's
subsegments for ever (the concentric shells of Ruppert 1995 and of Shewchuk 2002's
treatment of small input angles).

The split point is rounded to doubles, so it lies near, not on, the segment: it is inserted
*on the edge* (``c_split_edge``) after exact orient2d tests that the four new triangles are
counter-clockwise; a point that fails is moved along the segment and tried again. On a
convex-hull subsegment only a point exactly on the hull line is used (searched for in the
few ulps around the rounded one): a point inside would leave a reflex hull vertex, one
outside a needle triangle that later splits cannot enter. When there is none the hull
subsegment is kept whole: with one triangle it is locally Delaunay anyway, so the mesh is
still Delaunay, and only that subsegment's Gabriel property is given up (counted in
``conforming_hull_kept``). An encroaching vertex within ``snap`` times the subsegment's
length of its line (or one no split point can avoid) is not closed in on by ever flatter
splits: the segment is routed through it, as ``segments.py`` routes near crossings through
an endpoint. Each new vertex, and each vertex a segment is routed through, is recorded as a
bend of its segment.
"""
import numpy as np
from numba import njit

from ..build.incremental import (_incircle_any, _incircle_ordinary, _orient_any,
                                 _orient_ordinary)
from ..mesh.topology import GHOST, nxt, prv
from ..predicates import in_diametral_circle
from .cdt import SNAP, _grow
from .cavity import legalize
from .edit import NEED_ROOM, OK, c_split_edge, c_split_triangle, legalize_around
from .split_point import (C_DIAMETRAL, C_FLIPS, C_HULL_KEPT, C_KEPT, C_POPPED, C_REROUTED,
                          C_SPLITS, HULL_KEPT, INSIDE, NO_POINT, STAT_NAMES, _nearly_on,
                          _split_point, grow_split_arrays, record_splits)

TOO_MANY_STEINER = 4    # the Steiner point budget ran out
NO_SPLIT_POINT = 5      # no rounded point along a subsegment gave valid triangles (kept whole)
STACK_FULL = 6          # Lawson's flips after a split outgrew their stack (never expected)



@njit(cache=True, inline="always")
def _find_edge(tv, tn, vt, p, q, budget):
    """The corner opposite edge ``p-q`` in a triangle around ``p``, or -1 when no such edge
    exists (it has been split since it was queued)."""
    c = vt[p]
    t0 = c >> 2
    t = t0
    k = c - 4 * t
    for _ in range(budget):
        if tv[4 * t + nxt(k)] == q:
            return 4 * t + prv(k)
        if tv[4 * t + prv(k)] == q:
            return 4 * t + nxt(k)
        e = tn[4 * t + prv(k)]          # across (p, next vertex)
        t = e >> 2
        k = prv(e - 4 * t)
        if t == t0:
            return -1
    return -1


@njit(cache=True, inline="always")
def boundary_edge(tv, tn, c, alive):
    """Whether the edge opposite corner ``c`` is on the domain's boundary: a triangle
    outside the domain (``alive`` 0) or a ghost (beyond the convex hull) on one side."""
    u = tn[c]
    return tv[c] == GHOST or tv[u] == GHOST or alive[c >> 2] == 0 or alive[u >> 2] == 0


@njit(cache=True, inline="always")
def _encroached(pts, tv, tn, c, alive, stats):
    """The corner (``c`` or its twin) of an apex of the edge opposite ``c`` (ghosts and
    triangles outside the domain excluded) strictly inside the edge's diametral circle, or
    -1."""
    t = c >> 2
    k = c - 4 * t
    b = tv[4 * t + nxt(k)]
    x = tv[4 * t + prv(k)]
    for corner in (np.int64(c), np.int64(tn[c])):
        apex = tv[corner]
        if apex == GHOST or not alive[corner >> 2]:
            continue
        stats[C_DIAMETRAL] += 1
        if in_diametral_circle(pts[b, 0], pts[b, 1], pts[x, 0], pts[x, 1],
                               pts[apex, 0], pts[apex, 1]) < 0.0:
            return corner
    return -1


@njit(inline="always")
def _reroute(pts, tv, tn, tc, vt, c, stack, stats, orient, incircle):
    """Route the subsegment opposite ``c`` through its apex ``tv[c]``: the apex's two
    sides become the segment's pieces, the old edge is freed and legalized (Lawson flips
    around the apex). Returns ``(apex, segment)``, or ``(-1, -1)`` when a side is already
    another segment's piece (left to the caller's error), ``(-2, segment)`` when the flip
    stack ran out."""
    t = c >> 2
    k = c - 4 * t
    apex = tv[c]
    c1 = 4 * t + nxt(k)
    c2 = 4 * t + prv(k)
    if tc[c1] >= 0 or tc[c2] >= 0:
        return -1, -1
    sid = tc[c]
    tc[c] = -1
    tc[tn[c]] = -1
    tc[c1] = sid
    tc[tn[c1]] = sid
    tc[c2] = sid
    tc[tn[c2]] = sid
    stack[0] = c
    if not _legalize(pts, tv, tn, tc, vt, apex, stack, 1, stats, orient, incircle):
        return -2, sid
    return apex, sid


@njit(inline="always")
def _legalize(pts, tv, tn, tc, vt, v, stack, sp, stats, orient, incircle):
    """``edit.legalize_around``, counting its flips; a constrained edge stays (its own
    encroachment test decides). Then Lawson's flips from every edge of ``v``'s star: a
    rounded split point lies beside its segment, not on it, and then an edge *at* ``v``
    can be illegal too (the far end of the old subsegment falls inside the circle of the
    needle on the side the point leaned away from), which the flips opposite ``v`` never
    look at. Returns False when the flip stack ran out of room."""
    stats[C_FLIPS] += legalize_around(pts, tv, tn, tc, vt, v, stack, sp, orient, incircle)
    c = vt[v]
    t0 = c >> 2
    t = t0
    k = c - 4 * t
    sp = 0
    room = stack.shape[0]
    while sp + 3 <= room:
        stack[sp] = 4 * t + k
        stack[sp + 1] = 4 * t + nxt(k)
        stack[sp + 2] = 4 * t + prv(k)
        sp += 3
        e = tn[4 * t + prv(k)]
        t = e >> 2
        k = prv(e - 4 * t)
        if t == t0:
            break
    flips, _calls = legalize(pts, tv, tn, tc, vt, stack, sp, room, incircle)
    if flips < 0:
        return False
    stats[C_FLIPS] += flips
    return True


@njit(inline="always")
def _split_inside(pts, tv, tn, tc, vt, c, v, ntri, alive, stack, stats, orient, incircle):
    """Split the boundary subsegment opposite ``c`` at ``v``, which lies strictly inside
    the domain triangle on one side of it: that triangle is split in three, the new sliver
    on the subsegment (outside the domain from now on) keeps the old edge unmarked, and its
    two other sides become the subsegment's pieces. Returns the new triangle count
    (negated when the flips ran out of stack)."""
    e = tn[c]
    if tv[c] != GHOST and alive[c >> 2] != 0:
        t = c >> 2
        k = c - 4 * t
    else:
        t = e >> 2
        k = e - 4 * t
    sid = tc[4 * t + k]
    t1 = ntri
    t2 = ntri + 1
    code = alive[t]
    c_split_triangle(tv, tn, tc, vt, t, v, t1, t2)
    # t = (v0, v1, v) holds the old side 2, t1 = (v1, v2, v) side 0, t2 = (v2, v0, v) side 1
    sliver = t if k == 2 else (t1 if k == 0 else t2)
    alive[t1] = code
    alive[t2] = code
    alive[sliver] = 0
    tc[4 * sliver + 2] = -1
    tc[tn[4 * sliver + 2]] = -1
    for q in range(2):
        tc[4 * sliver + q] = sid
        tc[tn[4 * sliver + q]] = sid
    sp = 0
    for s in (t, t1, t2):
        if s != sliver:
            stack[sp] = 4 * s + 2
            sp += 1
    ok = _legalize(pts, tv, tn, tc, vt, v, stack, sp, stats, orient, incircle)
    return ntri + 2 if ok else -(ntri + 2)


@njit(cache=True, _nrt=False)
def _queue_star(tv, tn, tc, vt, v, qa, qb, nq, budget):
    """Queue every constrained edge of a triangle around ``v``: its two halves and the
    constrained edges opposite it, whose apex ``v`` now is."""
    c = vt[v]
    t0 = c >> 2
    t = t0
    k = c - 4 * t
    for _ in range(budget):
        if tc[4 * t + k] >= 0:
            qa[nq] = tv[4 * t + nxt(k)]
            qb[nq] = tv[4 * t + prv(k)]
            nq += 1
        if tc[4 * t + prv(k)] >= 0:
            qa[nq] = v
            qb[nq] = tv[4 * t + nxt(k)]
            nq += 1
        e = tn[4 * t + prv(k)]
        t = e >> 2
        k = prv(e - 4 * t)
        if t == t0:
            break
    return nq


# The functions taking predicates as arguments are not cached on their own but inlined into
# one cached entry point per predicate pair (see ``edit.py``).
@njit(inline="always")
def conform(pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
            nbend, stack, stats, max_new, flush, snap, keep_boundary, orient, incircle):
    """Split queued subsegments (``qa[i]-qb[i]``, popped last first) while encroached;
    an entry with ``qa[i] = -a - 1`` is split whether encroached or not (refinement queues
    the subsegments a circumcentre would encroach that way).

    Stale entries (edges split since) are skipped. Returns ``(status, nv, ntri, nq,
    nbend)``: OK when the queue is empty; NEED_ROOM before a split that might not fit
    (state consistent: grow the arrays and call again); TOO_MANY_STEINER after ``max_new``
    new vertices in this call; STACK_FULL when the flips after a split outgrew their stack.
    A subsegment that no rounded point can split is left whole (see :func:`encroached_left`).
    ``keep_boundary``: 0 splits every subsegment; 1 never splits one on the domain's
    boundary (:func:`boundary_edge`; Triangle's ``-Y``); 2 splits none (``-YY``).
    """
    capv = pts.shape[0]
    capt = tv.shape[0] // 4
    added = 0
    budget = 4 * ntri + 16
    while nq > 0:
        if (nv + 1 > capv or ntri + 2 > capt or nq + 2 * nv + 16 > qa.shape[0]
                or nbend + 1 > bend_v.shape[0] or nv + 8 > stack.shape[0]):
            return NEED_ROOM, nv, ntri, nq, nbend
        nq -= 1
        stats[C_POPPED] += 1
        qa_ = qa[nq]
        forced = qa_ < 0
        if forced:
            qa_ = -qa_ - 1
        c = _find_edge(tv, tn, vt, qa_, qb[nq], budget)
        if c < 0 or tc[c] < 0:
            continue
        if keep_boundary == 2 or (keep_boundary == 1 and boundary_edge(tv, tn, c, alive)):
            continue
        ce = _encroached(pts, tv, tn, c, alive, stats)
        if ce < 0:
            if not forced:
                continue
            # encroached by a point not yet inserted (a refinement centre): split anyway,
            # measuring nearness from a real apex
            ce = c if tv[c] != GHOST else tn[c]
        if added >= max_new:
            return TOO_MANY_STEINER, nv, ntri, nq + 1, nbend
        # the encroaching apex lies (nearly) on the subsegment: a vertex the segment
        # nearly passes through, say after a rounded crossing. Splitting would close in
        # on it for ever with ever flatter triangles: route the segment through it
        # (unless one of its sides is already another segment's piece)
        # (never across the domain's boundary: the freed edge would join inside and out)
        near = _nearly_on(pts, tv, ce, snap) and alive[c >> 2] == alive[tn[c] >> 2]
        apex = -1
        if near:
            apex, sid = _reroute(pts, tv, tn, tc, vt, ce, stack, stats, orient, incircle)
            if apex == -2:
                return STACK_FULL, nv, ntri, nq, nbend
        if apex < 0:
            outcome, vx, vy = _split_point(pts, tv, tn, c, center, alive, flush, stats,
                                           orient)
            if outcome == HULL_KEPT:
                stats[C_HULL_KEPT] += 1
                continue
            if outcome == NO_POINT and not near and alive[c >> 2] == alive[tn[c] >> 2]:
                apex, sid = _reroute(pts, tv, tn, tc, vt, ce, stack, stats, orient,
                                     incircle)
            if outcome == NO_POINT and apex == -1:
                # why: a subsegment a few ulps long, in a bend of rounded split points,
                # may have no double on either side that keeps all four triangles
                # counter-clockwise; it stays whole (the mesh stays constrained Delaunay
                # and the caller lists what is left encroached)
                stats[C_KEPT] += 1
                continue
        if apex == -2:
            return STACK_FULL, nv, ntri, nq, nbend
        if apex >= 0:
            bend_v[nbend] = apex
            bend_s[nbend] = sid
            nbend += 1
            added += 1
            stats[C_REROUTED] += 1
            nq = _queue_star(tv, tn, tc, vt, apex, qa, qb, nq, budget)
            continue
        v = nv
        pts[v, 0] = vx
        pts[v, 1] = vy
        center[v] = False
        bend_v[nbend] = v
        bend_s[nbend] = tc[c]
        nbend += 1
        if outcome == INSIDE:
            ntri = _split_inside(pts, tv, tn, tc, vt, c, v, ntri, alive, stack, stats,
                                 orient, incircle)
            if ntri < 0:
                return STACK_FULL, nv, -ntri, nq, nbend
            nv += 1
            added += 1
            stats[C_SPLITS] += 1
            budget = 4 * ntri + 16
            nq = _queue_star(tv, tn, tc, vt, v, qa, qb, nq, budget)
            continue
        t = c >> 2
        u = tn[c] >> 2
        t3 = ntri
        t4 = ntri + 1
        c_split_edge(tv, tn, tc, vt, c, v, t3, t4)
        alive[t3] = alive[t]            # t3 = (x, a, v) is on t's side, t4 on u's
        alive[t4] = alive[u]
        ntri += 2
        nv += 1
        added += 1
        stats[C_SPLITS] += 1
        stack[0] = 4 * t + 2
        stack[1] = 4 * t3 + 2
        stack[2] = 4 * u + 2
        stack[3] = 4 * t4 + 2
        if not _legalize(pts, tv, tn, tc, vt, v, stack, 4, stats, orient, incircle):
            return STACK_FULL, nv, ntri, nq, nbend
        budget = 4 * ntri + 16
        nq = _queue_star(tv, tn, tc, vt, v, qa, qb, nq, budget)
    return OK, nv, ntri, nq, nbend


# (compiled without the reference-counting runtime, as refinement's kernel: the kernel
# allocates nothing, and with it every array view paid an atomic increment and decrement;
# on a small domain refined near a small input angle they were a quarter of the time)
@njit(cache=True, _nrt=False)
def conform_ordinary(pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
                     nbend, stack, stats, max_new, flush, snap, keep_boundary):
    """:func:`conform` with the predicates for ordinary coordinates."""
    return conform(pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
                   nbend, stack, stats, max_new, flush, snap, keep_boundary, _orient_ordinary,
                   _incircle_ordinary)


@njit(cache=True, _nrt=False)
def conform_any(pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
                nbend, stack, stats, max_new, flush, snap, keep_boundary):
    """:func:`conform` with the predicates for any finite coordinates."""
    return conform(pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
                   nbend, stack, stats, max_new, flush, snap, keep_boundary, _orient_any,
                   _incircle_any)


@njit(cache=True)
def encroached_left(pts, tv, tn, tc, ntri, alive, out):
    """Write to ``out`` (rows ``(a, b, on_boundary)``) the subsegments still encroached by
    an apex in the domain (those no rounded split point could split, or that ``-Y``/``-YY``
    kept whole); returns their number. Convex-hull subsegments are left out: with one
    triangle they are locally Delaunay."""
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    m = 0
    for c in range(4 * ntri):
        if (c & 3) == 3 or tc[c] < 0 or tn[c] < c:
            continue
        if tv[c] == GHOST or tv[tn[c]] == GHOST:
            continue
        t = c >> 2
        if not (alive[t] or alive[tn[c] >> 2]):
            continue
        if _encroached(pts, tv, tn, c, alive, stats) >= 0:
            k = c - 4 * t
            out[m, 0] = tv[4 * t + nxt(k)]
            out[m, 1] = tv[4 * t + prv(k)]
            out[m, 2] = 1 if boundary_edge(tv, tn, c, alive) else 0
            m += 1
    return m


def make_conforming(I, max_steiner=None, snap=SNAP, alive=None, keep_boundary=0):
    """Split the subsegments of the constrained triangulation ``I`` (an ``Internal``) until
    it is Delaunay. ``alive`` (bool per triangle slot, default all) marks the triangles of
    the domain: vertices only encroach from there, as in Triangle, which carves holes and
    concavities before it conforms, so the kept triangles are Delaunay among themselves
    without splitting segments for vertices outside. ``max_steiner`` bounds the new
    vertices (default ``200 * (vertices + subsegments) + 10000``: small input angles need
    many); running out raises RuntimeError. ``keep_boundary`` 1 leaves the subsegments on
    the domain's boundary whole (Triangle's ``-Y`` with ``-D``), 2 every subsegment
    (``-YY``): those still encroached are listed in ``I.unsplit`` like the ones too short
    to split, and the mesh is not Delaunay across them (Triangle documents the same).
    ``I.unsplit_why`` says why they stay. Updates ``I`` in place."""
    if keep_boundary not in (0, 1, 2):
        raise ValueError(f"keep_boundary must be 0, 1 or 2, got {keep_boundary!r}")
    pts, tv, tn, tc, vt, ntri, nv = I.pts, I.tv, I.tn, I.tc, I.vt, I.ntri, I.nv
    corners = np.nonzero(tc[:4 * ntri] >= 0)[0]
    corners = corners[corners < tn[corners]]
    t, k = corners >> 2, corners & 3
    qa0 = tv[4 * t + (k + 1) % 3]
    qb0 = tv[4 * t + (k + 2) % 3]
    if max_steiner is None:
        max_steiner = 200 * (nv + corners.size) + 10000
    # shell centres: the vertices where two or more subsegments meet
    degree = np.bincount(np.concatenate([qa0, qb0]), minlength=nv)
    capv = pts.shape[0]
    center = np.zeros(capv, dtype=np.bool_)
    center[:nv] = degree >= 2
    capt = tv.shape[0] // 4
    # int32 like refinement's region codes, so one compiled kernel serves both (0: outside)
    alive_all = np.ones(capt, dtype=np.int32)
    if alive is not None:
        alive_all[:ntri] = alive[:ntri]
    alive = alive_all
    capq = 2 * corners.size + 4 * capv + 64
    qa = _grow(qa0.astype(np.int32), capq)
    qb = _grow(qb0.astype(np.int32), capq)
    nq = corners.size
    bend_v = np.empty(64, dtype=np.int32)
    bend_s = np.empty(64, dtype=np.int32)
    nbend = 0
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    kernel = conform_ordinary if I.ordinary else conform_any
    flush = 2.0 ** -180 if I.ordinary else 0.0
    nv0 = nv
    while True:
        stack = np.empty(max(capv + 16, tv.shape[0]), dtype=np.int32)
        status, nv, ntri, nq, nbend = kernel(
            pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, alive, bend_v, bend_s,
            nbend, stack, stats, max_steiner - (nv - nv0), flush, snap,
            np.int64(keep_boundary))
        if status == OK:
            break
        if status == TOO_MANY_STEINER:
            raise RuntimeError(f"conforming Delaunay triangulation: {max_steiner} Steiner "
                               "points did not suffice (raise max_steiner, or check the "
                               "input for nearly coincident segments)")
        if status != NEED_ROOM:
            raise RuntimeError(f"internal error: conforming Delaunay status {status}; "
                               "please report this input")
        capv, pts, vt, center, tv, tn, tc, qa, qb, bend_v, bend_s = grow_split_arrays(
            capv, pts, vt, center, tv, tn, tc, qa, qb, nq, bend_v, bend_s, nbend)
        alive = _grow(alive, tv.shape[0] // 4, 1)
    I.stats.update({name: int(v) for name, v in zip(STAT_NAMES, stats)})
    out = np.empty((int(np.count_nonzero(tc[:4 * ntri] >= 0)) // 2 + 1, 3), dtype=np.int32)
    left = encroached_left(pts, tv, tn, tc, ntri, alive, out)
    I.unsplit = out[:left, :2].copy()
    kept = left if keep_boundary == 2 else \
        (int(out[:left, 2].sum()) if keep_boundary == 1 else 0)
    I.unsplit_why = _unsplit_why(kept, left, keep_boundary)
    I.stats["conforming_unsplit"] = int(left)
    I.stats["conforming_unsplit_kept"] = int(kept)
    record_splits(I, pts, nv, tv, tn, tc, vt, ntri, nv0, bend_v, bend_s, nbend)
    return I


def _unsplit_why(kept, left, keep_boundary):
    """Why ``left`` subsegments stay encroached, ``kept`` of them by the keep mode."""
    short = "too short to split in double precision"
    option = "split_segments=False" if keep_boundary == 2 else "split_boundary=False"
    if kept == 0:
        return short
    if kept == left:
        return f"kept whole by {option}"
    return f"kept whole by {option} ({kept}) or {short} ({left - kept})"
