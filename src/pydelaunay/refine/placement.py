"""Where Delaunay refinement puts a bad triangle's new vertex, and the small-input-angle
tests that decide whether a subsegment is split for it.

The circumcentre (Chew 1989, Ruppert 1995), Ungor's off-centre (*Off-centers: a new type of
Steiner points for computing size-optimal quality-guaranteed Delaunay triangulations*, LATIN
2004), or the centroid; and the cluster rule of Shewchuk 2002 (*Delaunay refinement algorithms
for triangular mesh generation*, CGTA 22, section 7): a subsegment in a cluster of segments
meeting at a small angle is not split for a centre that would only chase the angle into its
corner. All in floating point: they choose where to put a point, never a combinatorial step.
"""
import math

from numba import njit

from ..mesh.topology import GHOST, nxt, prv


@njit(cache=True, inline="always")
def _circumcenter(pts, a, b, c):
    """The circumcentre of ``a, b, c`` in floating point (relative to ``a``, for accuracy)."""
    ax = pts[a, 0]
    ay = pts[a, 1]
    bx = pts[b, 0] - ax
    by = pts[b, 1] - ay
    cx = pts[c, 0] - ax
    cy = pts[c, 1] - ay
    d = 2.0 * (bx * cy - by * cx)
    lb = bx * bx + by * by
    lc = cx * cx + cy * cy
    ux = (cy * lb - by * lc) / d
    uy = (bx * lc - cx * lb) / d
    return ax + ux, ay + uy


@njit(cache=True, inline="always")
def _steiner_point(pts, a, b, c, offc, centroid):
    """Where a bad triangle ``a, b, c`` gets its new vertex: the circumcentre; with
    ``offc > 0`` Ungor's off-centre, the point on the shortest edge's bisector at ``offc``
    times that edge's length from its midpoint when that is nearer than the circumcentre
    (the triangle it makes with the edge then just meets the angle bound); with
    ``centroid``, the centroid (the lecture's comparison strategy, no termination
    guarantee)."""
    if centroid:
        return ((pts[a, 0] + pts[b, 0] + pts[c, 0]) / 3.0,
                (pts[a, 1] + pts[b, 1] + pts[c, 1]) / 3.0)
    px, py = _circumcenter(pts, a, b, c)
    if offc <= 0.0:
        return px, py
    # the shortest edge p-q
    p, q = a, b
    best = (pts[a, 0] - pts[b, 0]) ** 2 + (pts[a, 1] - pts[b, 1]) ** 2
    l2 = (pts[b, 0] - pts[c, 0]) ** 2 + (pts[b, 1] - pts[c, 1]) ** 2
    if l2 < best:
        p, q, best = b, c, l2
    l2 = (pts[c, 0] - pts[a, 0]) ** 2 + (pts[c, 1] - pts[a, 1]) ** 2
    if l2 < best:
        p, q, best = c, a, l2
    mx = 0.5 * (pts[p, 0] + pts[q, 0])
    my = 0.5 * (pts[p, 1] + pts[q, 1])
    dx = px - mx
    dy = py - my
    dist = math.hypot(dx, dy)
    reach = offc * math.sqrt(best)
    if dist > reach and dist > 0.0:
        f = reach / dist
        return mx + f * dx, my + f * dy
    return px, py


@njit(cache=True, inline="always")
def _in_cluster(pts, tv, tn, tc, vt, center, ends, sid, apex):
    """Whether segment ``sid`` meets another segment at its end ``apex`` at an angle below
    60 degrees (a cluster of segments around a small input angle)."""
    for i in range(2):
        j = ends[sid, i]
        if j != apex or not center[j]:
            continue
        o = ends[sid, 1 - i]
        dx = pts[o, 0] - pts[j, 0]
        dy = pts[o, 1] - pts[j, 1]
        dl = math.hypot(dx, dy)
        c0 = vt[j]
        t0 = c0 >> 2
        t = t0
        k = c0 - 4 * t
        for _ in range(tv.shape[0]):
            e = 4 * t + prv(k)               # the edge j -> next vertex
            w = tv[4 * t + nxt(k)]
            if tc[e] >= 0 and tc[e] != sid and w != GHOST:
                ex = pts[w, 0] - pts[j, 0]
                ey = pts[w, 1] - pts[j, 1]
                cos = (dx * ex + dy * ey) / (dl * math.hypot(ex, ey))
                if cos > 0.5:
                    return True
            f = tn[e]
            t = f >> 2
            k = prv(f - 4 * t)
            if t == t0:
                break
    return False


@njit(cache=True, inline="always")
def _segment_of(tv, tn, tc, vt, a, b):
    """The segment whose piece is the edge a-b (found around ``a``), or -1."""
    c0 = vt[a]
    t0 = c0 >> 2
    t = t0
    k = c0 - 4 * t
    for _ in range(tv.shape[0]):
        if tv[4 * t + nxt(k)] == b:
            return tc[4 * t + prv(k)]
        if tv[4 * t + prv(k)] == b:
            return tc[4 * t + nxt(k)]
        f = tn[4 * t + prv(k)]
        t = f >> 2
        k = prv(f - 4 * t)
        if t == t0:
            break
    return -1
