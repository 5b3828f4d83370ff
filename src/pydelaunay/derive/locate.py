"""Point location and nearest-vertex queries, many points at a time.

The queries are sorted along a Hilbert curve and each walk starts from the previous answer,
so consecutive walks are short.  The walk is the visibility walk (Devillers, Pion, Teillaud,
*Walking in a triangulation*, 2002): cross any edge that has the query strictly on its outer
side; in a Delaunay triangulation it cannot cycle (Edelsbrunner 1990).  Crossing a hull edge
means the query is outside the convex hull.  The nearest vertex is found by greedy descent on
the Delaunay graph from a corner of the located triangle: a vertex that is not nearest has a
neighbour strictly closer (the segment to the query leaves its Voronoi cell into a neighbour's).
Every comparison is exact (orient2d, ``compare_distances``), and so are the tie rules:

* ``find_triangle``: of all triangles whose closed region contains the query (two on an
  edge, a whole fan on a vertex), the one with the smallest index;
* ``nearest_vertex``: of all vertices at exactly the minimum distance, the smallest row (the
  tied vertices lie on an empty circle, so they are joined by Delaunay edges and one search
  over exact ties finds them all).
"""
import numpy as np
from numba import njit

from ..build.order import _hilbert_index
from ._exact import compare_distances, orient_any, orient_ordinary
from .fans import fan_next


@njit(cache=True)
def hilbert_order(xy):
    """A permutation of the query rows along a Hilbert curve over their bounding box."""
    q = xy.shape[0]
    keys = np.empty(q, dtype=np.int64)
    if q == 0:
        return keys
    lo_x = xy[:, 0].min()
    lo_y = xy[:, 1].min()
    span = max(xy[:, 0].max() - lo_x, xy[:, 1].max() - lo_y)
    scale = 65535.0 / span if span > 0.0 and span < np.inf else 0.0
    for i in range(q):
        ix = int((xy[i, 0] - lo_x) * scale)
        iy = int((xy[i, 1] - lo_y) * scale)
        keys[i] = _hilbert_index(min(max(ix, 0), 65535), min(max(iy, 0), 65535))
    return np.argsort(keys, kind="mergesort")


@njit(inline="always")
def _walk(points, triangles, neighbors, t, x, y, orient):
    """Walk from triangle t towards (x, y): (t, inside) with the triangle where it stopped
    and whether (x, y) lies in its closed region (False: it crossed the hull there)."""
    p = points
    k0 = 0
    while True:
        moved = False
        for j in range(3):
            k = (k0 + j) % 3
            a = triangles[t, (k + 1) % 3]
            b = triangles[t, (k + 2) % 3]
            if orient(p[a, 0], p[a, 1], p[b, 0], p[b, 1], x, y) < 0.0:
                u = neighbors[t, k]
                if u < 0:
                    return t, False
                # start the next triangle's tests after the edge just crossed
                kk = 0
                while neighbors[u, kk] != t:
                    kk += 1
                t = u
                k0 = kk + 1
                moved = True
                break
        if not moved:
            return t, True


@njit(inline="always")
def _find_triangles(points, triangles, neighbors, start, corner, xy, order, orient):
    """Body of ``find_triangles`` (``orient``: one of the exact orient2d variants)."""
    p = points
    out = np.empty(xy.shape[0], dtype=np.int32)
    t = 0
    for i in range(order.shape[0]):
        qi = order[i]
        x = xy[qi, 0]
        y = xy[qi, 1]
        t, inside = _walk(points, triangles, neighbors, t, x, y, orient)
        if not inside:
            out[qi] = -1
            continue
        zero = 0
        kz = -1
        for k in range(3):
            a = triangles[t, (k + 1) % 3]
            b = triangles[t, (k + 2) % 3]
            if orient(p[a, 0], p[a, 1], p[b, 0], p[b, 1], x, y) == 0.0:
                zero += 1
                kz = k if zero == 1 else 3 - kz - k     # two zeros: the shared corner
        best = t
        if zero == 1:
            u = neighbors[t, kz]
            if u >= 0 and u < best:
                best = u
        elif zero == 2:
            # on a vertex: the smallest triangle of its fan
            v = triangles[t, kz]
            s = start[v]
            c = corner[v]
            s0 = s
            while True:
                best = min(best, s)
                s, c = fan_next(triangles, neighbors, s, c)
                if s < 0 or s == s0:
                    break
        out[qi] = best
    return out


@njit(inline="always")
def _nearest_vertices(points, triangles, neighbors, offsets, targets, xy, order, first,
                      orient):
    """Body of ``nearest_vertices``."""
    p = points
    out = np.empty(xy.shape[0], dtype=np.int32)
    n = offsets.shape[0] - 1
    stamp = np.full(n, -1, dtype=np.int64)
    stack = np.empty(n, dtype=np.int32)
    t = 0
    v = first
    for i in range(order.shape[0]):
        qi = order[i]
        x = xy[qi, 0]
        y = xy[qi, 1]
        if triangles.shape[0] > 0:
            t, inside = _walk(points, triangles, neighbors, t, x, y, orient)
            v = triangles[t, 0]
        # greedy descent
        improved = True
        while improved:
            improved = False
            for j in range(offsets[v], offsets[v + 1]):
                u = targets[j]
                if compare_distances(x, y, p[u, 0], p[u, 1], p[v, 0], p[v, 1]) < 0.0:
                    v = u
                    improved = True
                    break
        # exact ties: search the tied vertices for the smallest row
        best = v
        stamp[v] = i
        stack[0] = v
        top = 1
        while top > 0:
            top -= 1
            w = stack[top]
            for j in range(offsets[w], offsets[w + 1]):
                u = targets[j]
                if stamp[u] != i and compare_distances(x, y, p[u, 0], p[u, 1],
                                                       p[v, 0], p[v, 1]) == 0.0:
                    stamp[u] = i
                    best = min(best, u)
                    stack[top] = u
                    top += 1
        out[qi] = best
    return out


@njit(cache=True)
def _find_ordinary(points, triangles, neighbors, start, corner, xy, order):
    return _find_triangles(points, triangles, neighbors, start, corner, xy, order,
                           orient_ordinary)


@njit(cache=True)
def _find_any(points, triangles, neighbors, start, corner, xy, order):
    return _find_triangles(points, triangles, neighbors, start, corner, xy, order, orient_any)


@njit(cache=True)
def _nearest_ordinary(points, triangles, neighbors, offsets, targets, xy, order, first):
    return _nearest_vertices(points, triangles, neighbors, offsets, targets, xy, order, first,
                             orient_ordinary)


@njit(cache=True)
def _nearest_any(points, triangles, neighbors, offsets, targets, xy, order, first):
    return _nearest_vertices(points, triangles, neighbors, offsets, targets, xy, order, first,
                             orient_any)


def find_triangles(points, triangles, neighbors, start, corner, xy, order, ordinary):
    """The triangle containing each query (-1 outside the hull), smallest index on ties;
    ``ordinary``: whether points and queries together pass ``points_are_ordinary``."""
    run = _find_ordinary if ordinary else _find_any
    return run(points, triangles, neighbors, start, corner, xy, order)


def nearest_vertices(points, triangles, neighbors, offsets, targets, xy, order, first,
                     ordinary):
    """The nearest vertex of each query (smallest row on exact ties); ``first`` is a vertex
    to start from when there are no triangles."""
    run = _nearest_ordinary if ordinary else _nearest_any
    return run(points, triangles, neighbors, offsets, targets, xy, order, first)
