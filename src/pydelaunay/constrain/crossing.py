"""Segment insertion where a segment crosses a constrained edge (see ``segments.py``, whose
header states the rules): the shared vertex at the rounded intersection point, or the
endpoint within ``snap`` of it, and the pieces pushed for both segments. Also the
insertion's counters and its work stack.
"""
import math

from numba import njit

from .cavity import legalize
from .edit import insert_point
from .lookup import _find_edge
from ..mesh.topology import nxt, prv

# counters
(S_PIECES, S_EXISTING, S_CAVITIES, S_CAVITY_TRIANGLES, S_CAVITY_MAX, S_ON_SEGMENT,
 S_INTERSECTIONS, S_SNAPS, S_OVERLAPS, S_ORIENT, S_INCIRCLE) = range(11)
STAT_NAMES = ("segment_pieces", "segments_already_edges", "cavities", "cavity_triangles",
              "cavity_max", "vertices_on_segments", "intersection_vertices",
              "intersections_snapped", "overlapping_pieces", "segment_orient2d_calls",
              "segment_incircle_calls")



@njit(cache=True, inline="always")
def _push(wa, wb, ws, nwork, a, b, s):
    wa[nwork] = a
    wb[nwork] = b
    ws[nwork] = s
    return nwork + 1


@njit(cache=True, inline="always")
def _cross(pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s, nbend, stack,
           rng, stats, pieces, snap, flush, orient, incircle, a, b, s, c):
    """Segment ``a-b`` (id ``s``) crosses the constrained edge opposite corner ``c``: route
    both through a shared vertex (see the module header). Returns ``(nv, ntri, nwork,
    nbend, ok)``."""
    t = c >> 2
    k = c - 4 * t
    r = tv[4 * t + nxt(k)]
    l = tv[4 * t + prv(k)]
    s2 = tc[c]
    ax = pts[a, 0]
    ay = pts[a, 1]
    bx = pts[b, 0]
    by = pts[b, 1]
    rx = pts[r, 0]
    ry = pts[r, 1]
    lx = pts[l, 0]
    ly = pts[l, 1]
    # the rounded intersection point (a and b lie strictly on opposite sides of r-l),
    # computed on differences scaled by a power of two near their size, so that neither
    # tiny nor huge coordinates underflow or overflow (and scaling the input by a power of
    # two scales the result exactly)
    span = max(abs(bx - ax), abs(by - ay), abs(lx - rx), abs(ly - ry), abs(rx - ax),
               abs(ry - ay))
    _m, e = math.frexp(span)
    k2 = math.ldexp(1.0, -e)
    ux = (bx - ax) * k2
    uy = (by - ay) * k2
    vx = (lx - rx) * k2
    vy = (ly - ry) * k2
    wx = (ax - rx) * k2
    wy = (ay - ry) * k2
    d1 = vx * wy - vy * wx
    d2 = vx * (wy + uy) - vy * (wx + ux)
    f = d1 / (d1 - d2) if d1 != d2 else 0.5
    f = min(max(f, 0.0), 1.0)
    px = ax + f * (bx - ax)
    py = ay + f * (by - ay)
    # the nearest endpoint of either segment within the snapping distance
    scale = max(ux * ux + uy * uy, vx * vx + vy * vy)
    best = -1
    best_d = snap * snap * scale
    for v in (a, b, r, l):
        dv = ((pts[v, 0] - px) * k2) ** 2 + ((pts[v, 1] - py) * k2) ** 2
        if dv <= best_d:
            best = v
            best_d = dv
    if best == r or best == l:
        # route a-b through the endpoint of the crossed piece
        stats[S_SNAPS] += 1
        bend_v[nbend] = best
        bend_s[nbend] = s
        nbend += 1
        nwork = _push(wa, wb, ws, nwork, best, b, s)
        nwork = _push(wa, wb, ws, nwork, a, best, s)
        return nv, ntri, nwork, nbend, True
    tc[c] = -1
    tc[tn[c]] = -1
    pieces[s2] -= 1
    if best >= 0:
        # route the crossed segment through a (or b) instead, then retry a-b
        stats[S_SNAPS] += 1
        bend_v[nbend] = best
        bend_s[nbend] = s2
        nbend += 1
        nwork = _push(wa, wb, ws, nwork, a, b, s)
        nwork = _push(wa, wb, ws, nwork, r, best, s2)
        nwork = _push(wa, wb, ws, nwork, best, l, s2)
        # why: r-l was legal only as a segment piece; without the mark the triangles on
        # both sides may see each other's vertices: restore the constrained Delaunay
        # property of what is marked before anything else is inserted
        stack[0] = c
        flips, _calls = legalize(pts, tv, tn, tc, vt, stack, 1, stack.shape[0], incircle)
        return nv, ntri, nwork, nbend, flips >= 0
    # why: a rounded crossing can land nearer zero than the inputs' coordinates; the
    # "ordinary" predicates need no nonzero magnitude below 2^-180 (see build.incremental)
    if abs(px) < flush:
        px = 0.0
    if abs(py) < flush:
        py = 0.0
    pts[nv, 0] = px
    pts[nv, 1] = py
    q, ntri = insert_point(pts, nv, tv, tn, tc, vt, ntri, t, stack, rng, pieces, orient,
                           incircle)
    if q < 0:
        return nv, ntri, nwork, nbend, False
    # why: r-l, a segment piece until just now, may survive the insertion (the rounded
    # crossing can land beside both its triangles, next to a needle triangle) without being
    # tested: legalize it like any other edge, flips cascading as far as they need
    e = _find_edge(tv, tn, vt, r, l, tv.shape[0] // 4)
    if e >= 0 and tc[e] < 0:
        stack[0] = e
        flips, _calls = legalize(pts, tv, tn, tc, vt, stack, 1, stack.shape[0], incircle)
        if flips < 0:
            return nv, ntri, nwork, nbend, False
    if q == nv:
        nv += 1
        stats[S_INTERSECTIONS] += 1
    else:
        stats[S_SNAPS] += 1
    bend_v[nbend] = q
    bend_s[nbend] = s
    bend_v[nbend + 1] = q
    bend_s[nbend + 1] = s2
    nbend += 2
    nwork = _push(wa, wb, ws, nwork, r, q, s2)
    nwork = _push(wa, wb, ws, nwork, q, l, s2)
    nwork = _push(wa, wb, ws, nwork, q, b, s)
    nwork = _push(wa, wb, ws, nwork, a, q, s)
    return nv, ntri, nwork, nbend, True
