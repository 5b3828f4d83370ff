"""The Voronoi diagram as the dual of the Delaunay subdivision.

Okabe, Boots, Sugihara, Chiu, *Spatial Tessellations* (2nd ed.), ch. 2; de Berg et al.,
*Computational Geometry* (3rd ed.), section 9.2 and Figure 2.3: the Voronoi vertices are the
centres of the empty circles of the Delaunay *subdivision*, whose faces are the convex
polygons of cocircular points.  A triangulation splits such a polygon into triangles with
the same circumcircle; two triangles across an edge are merged into one Voronoi vertex when
the exact incircle test of the one's corners and the other's apex is exactly zero, so a
vertex of degree d >= 4 appears once and the edges inside the polygon give no ridge.  A hull
edge gives a ray from the circumcentre of its triangle along the edge's outward normal.
"""
import math

import numpy as np
from numba import njit

from ._exact import incircle_any, incircle_ordinary


@njit(cache=True)
def _find(parent, t):
    while parent[t] != t:
        parent[t] = parent[parent[t]]
        t = parent[t]
    return t


@njit(inline="always")
def _groups(points, triangles, neighbors, incircle):
    """Label the triangles by Voronoi vertex: ``group[t]`` for every triangle, equal for
    triangles joined through edges whose four corners are exactly cocircular; ``first[g]``
    the smallest triangle of group g (groups are numbered in the order of these)."""
    m = triangles.shape[0]
    parent = np.arange(m)
    p = points
    for t in range(m):
        a = triangles[t, 0]
        b = triangles[t, 1]
        c = triangles[t, 2]
        for k in range(3):
            u = neighbors[t, k]
            if u <= t:
                continue
            # the apex across edge k: the corner of u that is not on the edge
            e0 = triangles[t, (k + 1) % 3]
            e1 = triangles[t, (k + 2) % 3]
            d = triangles[u, 0]
            if d == e0 or d == e1:
                d = triangles[u, 1]
                if d == e0 or d == e1:
                    d = triangles[u, 2]
            if incircle(p[a, 0], p[a, 1], p[b, 0], p[b, 1], p[c, 0], p[c, 1],
                             p[d, 0], p[d, 1]) == 0.0:
                ra = _find(parent, t)
                rb = _find(parent, u)
                # the root of a group stays its smallest triangle
                if ra < rb:
                    parent[rb] = ra
                elif rb < ra:
                    parent[ra] = rb
    group = np.empty(m, dtype=np.int32)
    first = np.empty(m, dtype=np.int32)
    count = 0
    for t in range(m):
        r = _find(parent, t)
        if r == t:
            group[t] = count
            first[count] = t
            count += 1
        else:
            group[t] = group[r]     # r < t is labelled already
    return group, first[:count].copy()


@njit(cache=True)
def cocircular_groups_ordinary(points, triangles, neighbors):
    return _groups(points, triangles, neighbors, incircle_ordinary)


@njit(cache=True)
def cocircular_groups_any(points, triangles, neighbors):
    return _groups(points, triangles, neighbors, incircle_any)


def cocircular_groups(points, triangles, neighbors, ordinary):
    """``_groups`` with the exact incircle for ordinary points (``points_are_ordinary``) or
    for any points."""
    run = cocircular_groups_ordinary if ordinary else cocircular_groups_any
    return run(points, triangles, neighbors)


@njit(cache=True)
def circumcenters(points, triangles, rows):
    """Circumcentres of ``triangles[rows]``, computed relative to the first corner with the
    differences scaled by a power of two (exact) to magnitude ~1, so that neither tiny nor
    huge coordinates underflow or overflow the products."""
    out = np.empty((rows.shape[0], 2))
    for i in range(rows.shape[0]):
        t = rows[i]
        a = triangles[t, 0]
        b = triangles[t, 1]
        c = triangles[t, 2]
        ax = points[a, 0]
        ay = points[a, 1]
        bx = points[b, 0] - ax
        by = points[b, 1] - ay
        cx = points[c, 0] - ax
        cy = points[c, 1] - ay
        e = 0
        big = max(max(abs(bx), abs(by)), max(abs(cx), abs(cy)))
        if not (2.0 ** -400 < big < 2.0 ** 400):
            _, e = math.frexp(big)
            bx = math.ldexp(bx, -e)
            by = math.ldexp(by, -e)
            cx = math.ldexp(cx, -e)
            cy = math.ldexp(cy, -e)
        bb = bx * bx + by * by
        cc = cx * cx + cy * cy
        d = 2.0 * (bx * cy - by * cx)
        if d <= 0.0:
            # why: a counter-clockwise sliver whose rounded cross product vanishes; its
            # centre is nearly at infinity on the correct side
            d = 2.0 ** -1000
        ux = (cy * bb - by * cc) / d
        uy = (bx * cc - cx * bb) / d
        if e != 0:
            ux = math.ldexp(ux, e)
            uy = math.ldexp(uy, e)
        out[i, 0] = ax + ux
        out[i, 1] = ay + uy
    return out


@njit(cache=True)
def ridges(points, triangles, neighbors, group):
    """Ridges: the input points (i < j) of each Delaunay edge between two Voronoi vertices or
    on the hull, the two Voronoi vertices (-1 first for a ray) and, for a ray, the unit
    outward normal of the hull edge (zeros for a finite ridge)."""
    m = triangles.shape[0]
    count = 0
    for t in range(m):
        for k in range(3):
            u = neighbors[t, k]
            if u < 0 or (u > t and group[u] != group[t]):
                count += 1
    rp = np.empty((count, 2), dtype=np.int32)
    rv = np.empty((count, 2), dtype=np.int32)
    rd = np.zeros((count, 2))
    r = 0
    for t in range(m):
        for k in range(3):
            u = neighbors[t, k]
            if not (u < 0 or (u > t and group[u] != group[t])):
                continue
            a = triangles[t, (k + 1) % 3]
            b = triangles[t, (k + 2) % 3]
            rp[r, 0] = min(a, b)
            rp[r, 1] = max(a, b)
            if u < 0:
                rv[r, 0] = -1
                rv[r, 1] = group[t]
                # a -> b is a counter-clockwise hull edge: outward is its right side
                dx = points[b, 0] - points[a, 0]
                dy = points[b, 1] - points[a, 1]
                length = np.hypot(dx, dy)
                rd[r, 0] = dy / length
                rd[r, 1] = -dx / length
            else:
                rv[r, 0] = min(group[t], group[u])
                rv[r, 1] = max(group[t], group[u])
            r += 1
    return rp, rv, rd


__all__ = ["cocircular_groups", "circumcenters", "ridges"]
