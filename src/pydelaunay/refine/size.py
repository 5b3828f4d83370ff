"""Size fields for Delaunay refinement: graded edge lengths at the vertices of a mesh.

A size field ``h`` (a target edge length) is *graded* with factor ``g > 1`` when it grows by
at most ``g - 1`` per unit of distance: ``h(u) <= h(v) + (g - 1) |uv|``, the Lipschitz
condition of gradient-limiting mesh generators (Borouchaki, Hecht and Frey 1997, *Mesh
gradation control*; Persson 2006, *Mesh size functions for implicit geometries and PDE-based
gradient limiting*). Its largest graded field below given values ``s`` at the vertices is a
shortest-path problem, solved here by Dijkstra's algorithm on the mesh edges: each vertex
starts at its own value and relaxes its neighbours.

Element areas follow from sizes as the area of the equilateral triangle with that edge.
"""
import math

import numpy as np
from numba import njit

from .quality import ratio_area

EQUILATERAL = math.sqrt(3.0) / 4.0      # area of the equilateral triangle of unit edge


# (inlined: a call that passes arrays costs numba's reference counts on each of them)
@njit(cache=True, inline="always")
def heap_push(key, node, size, d, v):
    """Push ``(d, v)`` on the binary min-heap ``key``/``node`` of ``size`` entries; the new
    size."""
    i = size
    key[i] = d
    node[i] = v
    while i > 0:
        parent = (i - 1) // 2
        if key[parent] <= key[i]:
            break
        key[parent], key[i] = key[i], key[parent]
        node[parent], node[i] = node[i], node[parent]
        i = parent
    return size + 1


@njit(cache=True, inline="always")
def heap_pop(key, node, size):
    """The smallest ``(d, v)`` and the new size."""
    d = key[0]
    v = node[0]
    size -= 1
    key[0] = key[size]
    node[0] = node[size]
    i = 0
    while True:
        left = 2 * i + 1
        if left >= size:
            break
        c = left
        if left + 1 < size and key[left + 1] < key[left]:
            c = left + 1
        if key[i] <= key[c]:
            break
        key[c], key[i] = key[i], key[c]
        node[c], node[i] = node[i], node[c]
        i = c
    return d, v, size


@njit(cache=True)
def graded_sizes(xy, offsets, targets, start, slope):
    """The largest field ``h <= start`` with ``h[u] <= h[v] + slope * |uv|`` along the edges
    of the graph (``offsets``/``targets``: CSR adjacency). Infinite starts stay infinite
    unless a neighbour limits them."""
    n = start.shape[0]
    h = start.copy()
    cap = targets.shape[0] + n + 1
    _dijkstra(xy, offsets, targets, h, np.zeros(n, dtype=np.bool_), np.empty(cap),
              np.empty(cap, dtype=np.int64), slope)
    return h


# (without numba's reference counts: on a small mesh they were most of Dijkstra's time in
# perf, paid on every heap operation; it allocates nothing)
@njit(cache=True, _nrt=False)
def _dijkstra(xy, offsets, targets, h, done, key, item, slope):
    """:func:`graded_sizes` in ``h`` (the starts on entry), with its work arrays."""
    n = h.shape[0]
    cap = key.shape[0]
    m = 0
    for v in range(n):
        if h[v] < math.inf:
            m = heap_push(key, item, m, h[v], v)
    while m > 0:
        hv, v, m = heap_pop(key, item, m)
        if done[v] or hv > h[v]:
            continue
        done[v] = True
        for j in range(offsets[v], offsets[v + 1]):
            u = targets[j]
            if done[u]:
                continue
            dx = xy[u, 0] - xy[v, 0]
            dy = xy[u, 1] - xy[v, 1]
            # (not hypot, a libm call three times the cost; refinement's extent check keeps
            # the squares in range)
            cand = hv + slope * math.sqrt(dx * dx + dy * dy)
            if cand < h[u] and m < cap:
                h[u] = cand
                m = heap_push(key, item, m, cand, u)


@njit(cache=True)
def triangle_adjacency(n, tri):
    """CSR adjacency (offsets, targets) of the edges of the triangles ``tri`` (k, 3) on
    ``n`` vertices; an edge two triangles share is listed twice, which Dijkstra ignores."""
    offsets = np.zeros(n + 1, dtype=np.int64)
    for t in range(tri.shape[0]):
        for k in range(3):
            offsets[tri[t, k] + 1] += 2
    for v in range(n):
        offsets[v + 1] += offsets[v]
    fill = offsets[:n].copy()
    targets = np.empty(offsets[n], dtype=np.int64)
    for t in range(tri.shape[0]):
        for k in range(3):
            a = tri[t, k]
            b = tri[t, (k + 1) % 3]
            targets[fill[a]] = b
            fill[a] += 1
            targets[fill[b]] = a
            fill[b] += 1
    return offsets, targets


@njit(cache=True)
def kept_slots(tv, ntri, code):
    """The slots of the finite triangles with a nonzero code among the first ``ntri`` of the
    internal arrays, and their vertex ids (k, 3)."""
    k = 0
    for t in range(ntri):
        if code[t] > 0 and tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0:
            k += 1
    slots = np.empty(k, dtype=np.int64)
    tri = np.empty((k, 3), dtype=tv.dtype)
    k = 0
    for t in range(ntri):
        if code[t] > 0 and tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0:
            slots[k] = t
            for j in range(3):
                tri[k, j] = tv[4 * t + j]
            k += 1
    return slots, tri


@njit(cache=True)
def shortest_edges(xy, tri, n):
    """Each of the ``n`` vertices' shortest edge among the triangles ``tri`` (infinite for a
    vertex of none)."""
    h = np.full(n, np.inf)
    for t in range(tri.shape[0]):
        for k in range(3):
            a = tri[t, k]
            b = tri[t, (k + 1) % 3]
            length = math.hypot(xy[a, 0] - xy[b, 0], xy[a, 1] - xy[b, 1])
            if length < h[a]:
                h[a] = length
            if length < h[b]:
                h[b] = length
    return h


@njit(cache=True)
def round_bounds(xy, tri, slots, static, hc, at, features, slope, rejected, left, ntri,
                 floor2):
    """One size-field round's new area bound for each triangle ``tri`` (k, 3) of the slots
    ``slots`` and whether any triangle outside the slots ``left`` is too large.

    ``static``: the triangles' bounds without the field. ``hc``: the field at their
    centroids and ``at`` at the vertices (empty without a field). ``features``: the input
    vertices' feature sizes and ``slope`` ``grading - 1`` (empty and ignored without
    grading). ``rejected``: the user's test's verdicts (empty without one). ``floor2``: the
    squared size floor (0: none); a triangle below it is never refined, so it does not
    count as too large (judged as ``quality.badness`` judges it). The size
    ``h`` of a triangle is the field at its centroid, with grading the smaller of that and
    the mean of its corners' graded sizes; a triangle larger than ``area_of_size(h)`` gets
    an optimistic bound, that of the largest size sampled on it (its corners and centroid),
    when it is larger than that too; a rejected one half its area at most. (No value here
    is NaN: the bounds come through ``np.fmin`` and the field's values are checked, so
    ``min`` and ``max`` are ``np.fmin`` and ``np.fmax``.)"""
    k = tri.shape[0]
    n = xy.shape[0]
    has_h = False
    h = np.empty(k)
    hi = np.empty(k)
    if hc.size:
        has_h = True
        for t in range(k):
            h[t] = hc[t]
            hi[t] = max(hc[t], max(at[tri[t, 0]], at[tri[t, 1]], at[tri[t, 2]]))
    if features.size:
        start = np.full(n, np.inf)
        start[:features.size] = features
        if hc.size:
            for v in range(n):
                start[v] = min(start[v], at[v])
        offsets, targets = triangle_adjacency(n, tri)
        hv = graded_sizes(xy, offsets, targets, start, slope)
        for t in range(k):
            a, b, c = hv[tri[t, 0]], hv[tri[t, 1]], hv[tri[t, 2]]
            hg = (a + b + c) / 3.0
            hig = max(a, b, c)
            if has_h:
                h2 = min(h[t], hg)
                hi[t] = min(hi[t], max(hig, h2))
                h[t] = h2
            else:
                h[t] = hg
                hi[t] = hig
        has_h = True
    open_slot = np.ones(ntri, dtype=np.bool_)
    for s in left:
        open_slot[s] = False
    want = np.empty(k)
    more = False
    for t in range(k):
        p0, p1, p2 = tri[t, 0], tri[t, 1], tri[t, 2]
        area = 0.5 * ((xy[p1, 0] - xy[p0, 0]) * (xy[p2, 1] - xy[p0, 1]) -
                      (xy[p2, 0] - xy[p0, 0]) * (xy[p1, 1] - xy[p0, 1]))
        w = static[t]
        if has_h:
            w = min(w, EQUILATERAL * (h[t] * h[t]))
        big = area > w
        rej = rejected.size > 0 and rejected[t]
        if rej:
            big = True
        if big and open_slot[slots[t]] and not (
                floor2 > 0 and ratio_area(xy, p0, p1, p2)[2] < floor2):
            more = True
        if has_h and big:
            optimistic = min(static[t], EQUILATERAL * (hi[t] * hi[t]))
            if area > optimistic:
                w = optimistic
        if rej:
            w = min(w, 0.5 * area)
        want[t] = w
    return want, more


@njit(cache=True, _nrt=False)
def area_over_bound(pts, tv, ntri, code, area_bound):
    """The sum of area / bound over the finite triangles of the domain (code > 0) whose
    bound is finite, in one pass over the internal arrays (for the room estimate)."""
    total = 0.0
    for t in range(ntri):
        c = code[t]
        if c <= 0:
            continue
        bound = area_bound[c]
        if not (bound < math.inf):
            continue
        a = tv[4 * t]
        b = tv[4 * t + 1]
        d = tv[4 * t + 2]
        if a < 0 or b < 0 or d < 0:
            continue
        area = 0.5 * abs((pts[b, 0] - pts[a, 0]) * (pts[d, 1] - pts[a, 1]) -
                         (pts[d, 0] - pts[a, 0]) * (pts[b, 1] - pts[a, 1]))
        total += area / bound
    return total


def triangle_areas(xy, tri):
    """Signed areas of the triangles ``tri`` (k, 3) of the points ``xy``."""
    p = xy[tri]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
