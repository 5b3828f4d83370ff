"""Segment recovery: insert the segments of a planar straight-line graph into a Delaunay
triangulation, giving the constrained Delaunay triangulation.

Each segment ``a-b`` is found by a walk: around ``a`` to the triangle the segment leaves
``a`` through, then across the edges it crosses. Those triangles form a cavity; the segment
splits it into two pseudo-polygons, each retriangulated by Anglada's recursion (Anglada 1997;
Shewchuk and Brown, *Fast segment insertion and incremental construction of constrained
Delaunay triangulations*, CGTA 2015): the base edge's triangle takes the chain vertex whose
circle through the base is empty of the others, and the two sides left recurse. The
recursion is run on an explicit stack whose frames carry the corner the new triangle links
to, so every side of the cavity finds its old outside neighbour without a search.

Degenerate cases, each decided exactly:

* the segment passes through a vertex (exactly on it, or within ``snap`` times its length
  of it, as happens on decimal grids where intended collinearity is lost to rounding): it
  is split there and the rest inserted as a new piece (a vertex not exactly on it is
  recorded as a bend);
* it overlaps an edge that is already a segment piece (collinear overlapping segments): the
  earlier segment keeps the edge and the overlap is counted;
* it crosses a constrained edge: a new vertex at the (rounded) intersection point is
  inserted and both segments are routed through it. Because the rounded point is not
  exactly on either segment, the pieces bend by at most half an ulp or so; the vertex and
  both segments are recorded ("bends"). When the crossing lies within ``snap`` times the
  longer segment's length of an endpoint of either segment, the segments are routed through
  that endpoint instead: three or more segments crossing near one point then share one
  vertex instead of leaving a cluster of vertices a rounding error apart (the needle
  triangles of Triangle's figure "slivers near intersections").

Every function works on the arrays of ``edit.py``; nothing here allocates. The crossing of a
constrained edge (and the counters) are in ``crossing.py``, the search for a segment among
the edges in ``lookup.py``.
"""
import math

from numba import njit

from ..mesh.topology import GHOST, link, nxt, prv
from ..build.incremental import (_incircle_any, _incircle_ordinary, _orient_any,
                                 _orient_ordinary)
from .cavity import legalize, retriangulate
from .crossing import (S_CAVITIES, S_CAVITY_MAX, S_CAVITY_TRIANGLES, S_EXISTING, S_INCIRCLE,
                       S_ON_SEGMENT, S_ORIENT, S_OVERLAPS, S_PIECES, _cross, _push)
from .edit import NEED_ROOM, OK, TOO_MANY_STEPS
from .lookup import _edge_around

BAD_MESH = 3            # a walk met a ghost or found no way out: the mesh is corrupt


@njit(cache=True, inline="always")
def _same_direction(pts, a, b, v):
    """For ``v`` on the line ``a-b`` (exactly): whether it lies on the ray from ``a`` through
    ``b``. Coordinate comparisons are exact."""
    if pts[b, 0] != pts[a, 0]:
        return (pts[v, 0] > pts[a, 0]) == (pts[b, 0] > pts[a, 0])
    return (pts[v, 1] > pts[a, 1]) == (pts[b, 1] > pts[a, 1])


@njit(cache=True, inline="always")
def _nearly_through(pts, a, b, w, snap):
    """Whether vertex ``w`` lies within ``snap`` times the length of ``a-b`` of that segment
    (its projection strictly between the ends). Why: points on a decimal grid are rarely
    exactly collinear in doubles, so a segment meant to pass through a vertex misses it by
    an ulp or so; routing it through the vertex (a recorded bend) avoids needle triangles
    and, for conforming and refinement, vertices no representable split point can avoid.
    The differences are scaled by a power of two near their size, so neither tiny nor huge
    coordinates underflow or overflow and scaling the input scales the decision."""
    if snap == 0.0:
        return False
    ax = pts[a, 0]
    ay = pts[a, 1]
    span = max(abs(pts[b, 0] - ax), abs(pts[b, 1] - ay), abs(pts[w, 0] - ax),
               abs(pts[w, 1] - ay))
    if not (span > 0.0 and span < math.inf):
        return False
    _m, e = math.frexp(span)
    k2 = math.ldexp(1.0, -e)
    ux = (pts[b, 0] - ax) * k2
    uy = (pts[b, 1] - ay) * k2
    vx = (pts[w, 0] - ax) * k2
    vy = (pts[w, 1] - ay) * k2
    length2 = ux * ux + uy * uy
    dot = ux * vx + uy * vy
    return abs(ux * vy - uy * vx) <= snap * length2 and 0.0 < dot < length2


@njit(cache=True, inline="always")
def _mark(tn, tc, c, s, stats, pieces):
    """Mark the edge opposite corner ``c`` as a piece of segment ``s`` (an earlier mark
    stays: overlapping collinear segments)."""
    if tc[c] >= 0:
        if tc[c] != s:
            stats[S_OVERLAPS] += 1
        return
    tc[c] = s
    tc[tn[c]] = s
    pieces[s] += 1


@njit(cache=True, inline="always")
def _bend_if_off(pts, sa, sb, s, v, bend_v, bend_s, nbend, orient):
    """Why: a piece of a segment already bent through a crossing vertex may run exactly
    through a vertex that is not exactly on the input segment ``sa[s]-sb[s]``; record it as
    a bend like the crossing itself."""
    a = sa[s]
    b = sb[s]
    if v == a or v == b:
        return nbend
    o, _x = orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[v, 0], pts[v, 1])
    if o != 0.0:
        bend_v[nbend] = v
        bend_s[nbend] = s
        nbend += 1
    return nbend


@njit(_nrt=False, inline="always")
def insert_segments(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s, nbend,
                    scratch, stack, rng, stats, pieces, sa, sb, snap, flush, budget, orient,
                    incircle):
    """Insert the pending segment pieces ``(wa[q], wb[q], ws[q])``, ``q < nwork`` (vertex,
    vertex, segment id), popped from the end, into the constrained triangulation.

    ``scratch`` is an int32 array of 16 * (triangle capacity + 4) entries; ``stack`` has
    room for any vertex degree plus four. Crossing vertices are appended after ``nv``;
    ``bend_v``/``bend_s`` record each vertex a segment was routed through without lying
    exactly on it. Stops with ``NEED_ROOM`` (nothing half done) when another crossing might
    not fit the vertex, triangle, work or bend arrays, so that the caller can grow them and
    call again. ``flush``: crossing coordinates below it in magnitude become zero.
    ``pieces[s]`` counts the edges of segment ``s`` (zero at the end: the segment lies on
    earlier ones entirely); ``sa[s]``, ``sb[s]`` are its input endpoints.
    Returns ``(status, nv, ntri, nwork, nbend)``.
    """
    capv = pts.shape[0]
    capt = tv.shape[0] // 4
    m = capt + 4
    L = scratch[0:m]
    R = scratch[m:2 * m]
    LO = scratch[2 * m:3 * m]
    RO = scratch[3 * m:4 * m]
    LC = scratch[4 * m:5 * m]
    RC = scratch[5 * m:6 * m]
    slots = scratch[6 * m:7 * m]
    fi = scratch[7 * m:8 * m]
    fj = scratch[8 * m:9 * m]
    fp = scratch[9 * m:10 * m]
    LI = scratch[10 * m:11 * m]
    RI = scratch[11 * m:12 * m]
    stamp = scratch[12 * m:13 * m]
    pk = scratch[13 * m:14 * m]
    pc = scratch[14 * m:15 * m]
    slit = scratch[15 * m:16 * m]
    for q in range(m):
        stamp[q] = -1
    n_orient = 0
    n_incircle = 0
    status = OK
    hint = -1
    # the budget stands for the pieces the segments may be cut into; each crossing vertex
    # this call can still add brings a few more
    for token in range(budget + 16 * (capv - nv)):
        if nwork == 0:
            break
        if nv + 1 > capv or ntri + 2 > capt or nwork + 4 > wa.shape[0] \
                or nbend + 2 > bend_v.shape[0]:
            status = NEED_ROOM
            break
        nwork -= 1
        a = wa[nwork]
        b = wb[nwork]
        s = ws[nwork]
        if a == b:
            continue
        stats[S_PIECES] += 1
        # 1. is a-b an edge already? (vertex ids only, no predicate). Consecutive pieces of
        # a polyline share a vertex: start at the triangle the last edge was found in,
        # which is in cache, rather than at vt[a]
        c0 = hint if hint >= 0 and tv[hint] == a else vt[a]
        hint = -1
        found = _edge_around(tv, tn, c0, b, capt)
        if found >= 0:
            _mark(tn, tc, found, s, stats, pieces)
            stats[S_EXISTING] += 1
            t = found >> 2
            hint = 4 * t + prv(found - 4 * t)       # the corner of b there
            continue
        # 2. around a: a vertex on the ray a -> b, or the triangle the segment enters
        ax = pts[a, 0]
        ay = pts[a, 1]
        bx = pts[b, 0]
        by = pts[b, 1]
        t = c0 >> 2
        k = c0 - 4 * t
        wedge = -1
        online = -1
        r = tv[4 * t + nxt(k)]
        o_r = 0.0
        if r != GHOST:
            o_r, _x = orient(ax, ay, bx, by, pts[r, 0], pts[r, 1])
            n_orient += 1
        for _r in range(capt):
            r = tv[4 * t + nxt(k)]
            l = tv[4 * t + prv(k)]
            o_l = 0.0
            if l != GHOST:
                o_l, _x = orient(ax, ay, bx, by, pts[l, 0], pts[l, 1])
                n_orient += 1
            if r != GHOST and ((o_r == 0.0 and _same_direction(pts, a, b, r))
                               or _nearly_through(pts, a, b, r, snap)):
                online = 4 * t + prv(k)          # the edge a-r
                break
            if l != GHOST and _nearly_through(pts, a, b, l, snap):
                online = 4 * t + nxt(k)          # the edge a-l
                break
            if r != GHOST and l != GHOST and o_r < 0.0 and o_l > 0.0:
                wedge = 4 * t + k
                break
            cc = tn[4 * t + nxt(k)]
            t = cc >> 2
            k = nxt(cc - 4 * t)
            o_r = o_l
            if 4 * t + k == c0:
                break
        if online >= 0:
            # why: the segment runs exactly through the neighbour r; split it there
            _mark(tn, tc, online, s, stats, pieces)
            stats[S_ON_SEGMENT] += 1
            r = tv[4 * t + nxt(k)] if online == 4 * t + prv(k) else tv[4 * t + prv(k)]
            nbend = _bend_if_off(pts, sa, sb, s, r, bend_v, bend_s, nbend, orient)
            nwork = _push(wa, wb, ws, nwork, r, b, s)
            continue
        if wedge < 0:
            status = BAD_MESH
            break
        # 3. walk across the crossed edges, collecting the two chains of the cavity
        t = wedge >> 2
        k = wedge - 4 * t
        L[0] = a
        L[1] = tv[4 * t + prv(k)]
        LI[0] = 4 * t + nxt(k)
        LO[0] = tn[4 * t + nxt(k)]
        LC[0] = tc[4 * t + nxt(k)]
        R[0] = a
        R[1] = tv[4 * t + nxt(k)]
        RI[0] = 4 * t + prv(k)
        RO[0] = tn[4 * t + prv(k)]
        RC[0] = tc[4 * t + prv(k)]
        nl = 2
        nr = 2
        slots[0] = t
        ns = 1
        c = wedge
        end = -1
        crossing = -1
        o_w = 0.0
        while True:
            if tc[c] >= 0:
                crossing = c
                break
            e = tn[c]
            u = e >> 2
            j = e - 4 * u
            w = tv[e]
            if w == GHOST or ns >= m:
                break
            slots[ns] = u
            ns += 1
            if w == b:
                end = b
            else:
                o_w, _x = orient(ax, ay, bx, by, pts[w, 0], pts[w, 1])
                n_orient += 1
                if o_w == 0.0 or _nearly_through(pts, a, b, w, snap):
                    # why: the segment runs exactly (or within snap) through w: the
                    # cavity ends there
                    end = w
            if end >= 0:
                L[nl] = end
                LI[nl - 1] = 4 * u + prv(j)
                LO[nl - 1] = tn[4 * u + prv(j)]
                LC[nl - 1] = tc[4 * u + prv(j)]
                nl += 1
                R[nr] = end
                RI[nr - 1] = 4 * u + nxt(j)
                RO[nr - 1] = tn[4 * u + nxt(j)]
                RC[nr - 1] = tc[4 * u + nxt(j)]
                nr += 1
                break
            if o_w > 0.0:
                L[nl] = w
                LI[nl - 1] = 4 * u + prv(j)
                LO[nl - 1] = tn[4 * u + prv(j)]
                LC[nl - 1] = tc[4 * u + prv(j)]
                nl += 1
                c = 4 * u + nxt(j)
            else:
                R[nr] = w
                RI[nr - 1] = 4 * u + nxt(j)
                RO[nr - 1] = tn[4 * u + nxt(j)]
                RC[nr - 1] = tc[4 * u + nxt(j)]
                nr += 1
                c = 4 * u + prv(j)
        if crossing >= 0:
            nv, ntri, nwork, nbend, ok = _cross(
                pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s, nbend,
                stack, rng, stats, pieces, snap, flush, orient, incircle, a, b, s, crossing)
            if not ok:
                status = BAD_MESH
                break
            continue
        if end < 0:
            status = BAD_MESH
            break
        if end != b:
            stats[S_ON_SEGMENT] += 1
            nbend = _bend_if_off(pts, sa, sb, s, end, bend_v, bend_s, nbend, orient)
            nwork = _push(wa, wb, ws, nwork, end, b, s)
        stats[S_CAVITIES] += 1
        stats[S_CAVITY_TRIANGLES] += ns
        stats[S_CAVITY_MAX] = max(stats[S_CAVITY_MAX], ns)
        # 4. the right chain, reversed, is the chain of the polygon on the other side
        for q in range(nr // 2):
            R[q], R[nr - 1 - q] = R[nr - 1 - q], R[q]
        for q in range((nr - 1) // 2):
            RO[q], RO[nr - 2 - q] = RO[nr - 2 - q], RO[q]
            RI[q], RI[nr - 2 - q] = RI[nr - 2 - q], RI[q]
            RC[q], RC[nr - 2 - q] = RC[nr - 2 - q], RC[q]
        for q in range(ns):
            stamp[slots[q]] = token
        top_l, used, npend, nslit, calls = retriangulate(
            pts, L, LO, LI, LC, nl, tv, tn, tc, vt, slots, 0, fi, fj, fp, stamp, token, pk,
            pc, 0, slit, 0, orient, incircle)
        n_incircle += calls
        top_r, used, npend, nslit, calls = retriangulate(
            pts, R, RO, RI, RC, nr, tv, tn, tc, vt, slots, used, fi, fj, fp, stamp, token,
            pk, pc, npend, slit, nslit, orient, incircle)
        n_incircle += calls
        if used != ns or npend != 0:
            status = BAD_MESH
            break
        link(tn, top_l, top_r)
        tc[top_l] = s
        tc[top_r] = s
        pieces[s] += 1
        t = top_l >> 2
        hint = 4 * t + prv(top_l - 4 * t)           # b's corner, if the triangle is (a, b, x)
        if nslit > 0:
            # why: a slit edge stayed only because the recursion cannot remove it; the
            # constrained Delaunay triangulation may not contain it
            flips, calls = legalize(pts, tv, tn, tc, vt, slit, nslit, m, incircle)
            n_incircle += calls
            if flips < 0:
                status = BAD_MESH
                break
    else:
        if nwork > 0:
            status = TOO_MANY_STEPS
    stats[S_ORIENT] += n_orient
    stats[S_INCIRCLE] += n_incircle
    return status, nv, ntri, nwork, nbend


# the entry points, one per predicate pair (see edit.py on why the generic one is not cached)
@njit(cache=True, _nrt=False)
def insert_segments_ordinary(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s,
                             nbend, scratch, stack, rng, stats, pieces, sa, sb, snap, flush,
                             budget):
    """``insert_segments`` with the "ordinary" predicates (``build.incremental``)."""
    return insert_segments(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s,
                           nbend, scratch, stack, rng, stats, pieces, sa, sb, snap, flush,
                           budget,
                           _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def insert_segments_any(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s,
                        nbend, scratch, stack, rng, stats, pieces, sa, sb, snap, flush,
                        budget):
    """``insert_segments`` with the predicates exact on any input."""
    return insert_segments(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s,
                           nbend, scratch, stack, rng, stats, pieces, sa, sb, snap, flush,
                           budget,
                           _orient_any, _incircle_any)
