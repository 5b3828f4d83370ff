"""Quality criteria of Delaunay refinement (the queue they key is in ``queue.py``).

A triangle is *bad* when its circumradius-to-shortest-edge ratio exceeds ``B`` (its smallest
angle is below ``arcsin(1 / 2B)``: Miller, Talmor, Teng and Walkington's measure, the one
Ruppert's and Shewchuk's analyses bound) or its area exceeds the bound of its region. The
measures are computed in floating point: they choose *which* triangle to refine and where
to put a point, decisions whose rounding cannot make the mesh invalid; every combinatorial
step after them is exact.
"""
import math

from numba import njit

from ..mesh.topology import GHOST, nxt, prv
from .queue import ratio_bucket, size_bucket


@njit(cache=True, inline="always")
def ratio_area(pts, a, b, c):
    """``(circumradius / shortest edge, area, shortest edge squared, corner opposite the
    shortest edge)`` of triangle ``a, b, c`` (counter-clockwise)."""
    ax = pts[a, 0]
    ay = pts[a, 1]
    bx = pts[b, 0] - ax
    by = pts[b, 1] - ay
    cx = pts[c, 0] - ax
    cy = pts[c, 1] - ay
    lab = bx * bx + by * by
    lac = cx * cx + cy * cy
    dx = cx - bx
    dy = cy - by
    lbc = dx * dx + dy * dy
    area = 0.5 * (bx * cy - by * cx)
    shortest = lbc
    opposite = 0                   # the corner of a: edge b-c
    if lac < shortest:
        shortest = lac
        opposite = 1
    if lab < shortest:
        shortest = lab
        opposite = 2
    if area <= 0.0:
        return math.inf, 0.0, shortest, opposite
    # R = |ab| |ac| |bc| / (4 area); ratio = R / shortest
    r = math.sqrt(lab * lac * lbc / shortest) / (4.0 * area)
    return r, area, shortest, opposite


@njit(cache=True, inline="always")
def _on_one_shell(pts, vseg, ends, p, q):
    """Whether ``p`` and ``q`` lie on two segments meeting at an angle below 60 degrees at a
    shared endpoint, at the same distance from it (within 0.1 %, Triangle's tolerance):
    the concentric shells around a small input angle, where a skinny triangle is the
    input's doing."""
    sp = vseg[p]
    sq = vseg[q]
    if sp < 0 or sq < 0 or sp == sq:
        return False
    for i in range(2):
        j = ends[sp, i]
        if j == ends[sq, 0] or j == ends[sq, 1]:
            d1 = math.hypot(pts[p, 0] - pts[j, 0], pts[p, 1] - pts[j, 1])
            d2 = math.hypot(pts[q, 0] - pts[j, 0], pts[q, 1] - pts[j, 1])
            if not abs(d1 - d2) <= 0.001 * max(d1, d2):
                return False
            # and the angle between the two segments there is small (below 60 degrees)
            dot = (pts[p, 0] - pts[j, 0]) * (pts[q, 0] - pts[j, 0]) + \
                (pts[p, 1] - pts[j, 1]) * (pts[q, 1] - pts[j, 1])
            return dot > 0.5 * d1 * d2
    return False


@njit(cache=True, inline="always")
def badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2, stats):
    """The queue bucket of slot ``t`` when it is a bad triangle of the domain, else -1
    (``queue.py``: by its ratio when its angle is bad, else by how far its area exceeds
    its bound). A triangle whose smallest
    angle lies between two segments meeting at a vertex, or whose shortest edge joins two
    points on one shell around such a vertex (a small input angle, which no refinement can
    remove: Shewchuk 2002 section 7, Triangle's rule; ``vseg[v]`` is the segment a vertex
    added on one lies on, ``ends`` the segments' endpoints), counts in ``stats[0]`` and is
    not bad for its angle; one whose shortest edge is below the size floor counts in
    ``stats[1]`` and is not bad at all."""
    if code[t] == 0:
        return -1
    a = tv[4 * t]
    b = tv[4 * t + 1]
    c = tv[4 * t + 2]
    if a == GHOST or b == GHOST or c == GHOST:
        return -1
    r, area, shortest, k = ratio_area(pts, a, b, c)
    key = -1
    if r > bound:
        # the smallest angle is at the corner opposite the shortest edge
        apex = tv[4 * t + k]
        if (center[apex] and tc[4 * t + nxt(k)] >= 0 and tc[4 * t + prv(k)] >= 0) or \
                _on_one_shell(pts, vseg, ends, tv[4 * t + nxt(k)], tv[4 * t + prv(k)]):
            stats[0] += 1
        else:
            key = ratio_bucket(r)
    if key < 0 and area > area_bound[code[t]]:
        key = size_bucket(area / area_bound[code[t]]) if r < math.inf else ratio_bucket(r)
    if key >= 0 and shortest < floor2:
        stats[1] += 1
        return -1
    return key
