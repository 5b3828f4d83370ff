"""Voronoi cells clipped to an axis-parallel box, in linear time.

Each cell is built from the fan of triangles around its site (the circumcentres in
counter-clockwise order, one per cocircular group) and clipped to the box by the
Sutherland--Hodgman algorithm, one half-plane at a time (Sutherland and Hodgman, *Reentrant
polygon clipping*, CACM 1974); a cell is convex, so each half-plane leaves one convex polygon.
An unbounded cell (hull site) is closed by far points on its two rays, at a distance
``far`` chosen so large that the closing chords lie outside the box, with one more far point
between them when the rays open by more than a right angle.  The intersection of an edge with
a clipping line is computed from its endpoints in lexicographic order, so the two cells that
share a Voronoi edge get bit-identical clipped vertices.

Construction of the vertices is floating point (circumcentres, line intersections); the
combinatorics (which triangles share a Voronoi vertex) come from exact predicates.
"""
import numpy as np
from numba import njit

from .fans import fan_next


@njit(cache=True, inline="always")
def _cut(px, py, fp, qx, qy, fq, ax, ay, c):
    """The point where segment pq crosses the line ax x + ay y = c (fp, fq the signed values
    at the ends, of opposite signs), independent of the segment's direction."""
    if px > qx or (px == qx and py > qy):
        px, py, fp, qx, qy, fq = qx, qy, fq, px, py, fp
    s = fp / (fp - fq)
    x = px + s * (qx - px)
    y = py + s * (qy - py)
    if ay == 0.0:
        x = c / ax         # an axis-parallel box side: land exactly on it
    elif ax == 0.0:
        y = c / ay
    return x, y


@njit(cache=True, inline="always")
def clip_halfplane(src, ns, dst, ax, ay, c):
    """Sutherland--Hodgman step: the part of polygon ``src[:ns]`` where ax x + ay y <= c
    into ``dst``; returns its vertex count (0 when nothing is left)."""
    if ns == 0:
        return 0
    nd = 0
    px = src[ns - 1, 0]
    py = src[ns - 1, 1]
    fp = ax * px + ay * py - c
    for i in range(ns):
        qx = src[i, 0]
        qy = src[i, 1]
        fq = ax * qx + ay * qy - c
        if fq <= 0.0:
            if fp > 0.0 and fq < 0.0:
                x, y = _cut(px, py, fp, qx, qy, fq, ax, ay, c)
                dst[nd, 0] = x
                dst[nd, 1] = y
                nd += 1
            dst[nd, 0] = qx
            dst[nd, 1] = qy
            nd += 1
        elif fp < 0.0:
            x, y = _cut(px, py, fp, qx, qy, fq, ax, ay, c)
            dst[nd, 0] = x
            dst[nd, 1] = y
            nd += 1
        px = qx
        py = qy
        fp = fq
    return nd


@njit(cache=True, inline="always")
def clip_box(a, na, b, box):
    """Clip polygon ``a[:na]`` to box (xmin, ymin, xmax, ymax) using ``b`` as scratch; the
    result is in ``a``, its vertex count returned."""
    inside = True
    for i in range(na):
        if not (box[0] <= a[i, 0] <= box[2] and box[1] <= a[i, 1] <= box[3]):
            inside = False
            break
    if inside:
        return na
    nb = clip_halfplane(a, na, b, -1.0, 0.0, -box[0])
    na = clip_halfplane(b, nb, a, 1.0, 0.0, box[2])
    nb = clip_halfplane(a, na, b, 0.0, -1.0, -box[1])
    return clip_halfplane(b, nb, a, 0.0, 1.0, box[3])


@njit(cache=True, inline="always")
def _hull_normal(points, a, b):
    """Unit outward normal of the counter-clockwise hull edge a -> b."""
    dx = points[b, 0] - points[a, 0]
    dy = points[b, 1] - points[a, 1]
    length = np.hypot(dx, dy)
    return dy / length, -dx / length


@njit(cache=True)
def fan_pass(points, triangles, neighbors, group, centers, start, corner, box, far, clip,
             capacity):
    """Regions and (with ``clip``) box-clipped cells of every vertex row, in one walk around
    each vertex's fan.

    Vertices are visited in the order of their start triangle, because the build leaves the
    triangles in a spatially coherent order while the input rows are in any order, and the
    results stay in that order: returns (needed, region begin, region size, region
    vertices, cell begin, cell size, cell corners); the region of v is
    ``flat[begin[v]:begin[v] + size[v]]``: its Voronoi vertices counter-clockwise, -1 first
    for an unbounded region (the ray of the outgoing hull edge), empty for a merged
    duplicate; likewise its cell.  When ``needed > capacity`` the cells were cut short: call
    again with ``capacity = needed``."""
    n = start.shape[0]
    m = triangles.shape[0]
    reg = np.empty(3 * m + n, dtype=np.int32)
    reg_begin = np.zeros(n, dtype=np.int64)
    reg_len = np.zeros(n, dtype=np.int64)
    xy = np.empty((capacity if clip else 0, 2))
    cell_begin = np.zeros(n, dtype=np.int64)
    cell_len = np.zeros(n, dtype=np.int64)
    a = np.empty((64, 2))
    b = np.empty((64, 2))
    w = 0
    wc = 0
    for t0 in range(m):
        for k0 in range(3):
            v = triangles[t0, k0]
            if start[v] != t0 or corner[v] != k0:
                continue
            hull = neighbors[t0, (k0 + 2) % 3] < 0
            reg_begin[v] = w
            if hull:
                reg[w] = -1
                w += 1
            first = w
            t = t0
            k = k0
            t_last = t
            k_last = k
            while True:
                g = group[t]
                if w == first or reg[w - 1] != g:
                    reg[w] = g
                    w += 1
                t_last = t
                k_last = k
                t, k = fan_next(triangles, neighbors, t, k)
                if t < 0 or t == t0:
                    break
            if not hull and w - first > 1 and reg[w - 1] == reg[first]:
                w -= 1          # the fan closed inside one cocircular group
            reg_len[v] = w - reg_begin[v]
            if not clip:
                continue
            na = w - first
            if na + 8 > a.shape[0]:
                a = np.empty((2 * (na + 8), 2))
                b = np.empty((2 * (na + 8), 2))
            for i in range(na):
                g = reg[first + i]
                a[i, 0] = centers[g, 0]
                a[i, 1] = centers[g, 1]
            if hull:
                # rays: along the normal of the incoming hull edge (last triangle) and of
                # the outgoing one (first triangle); far points close the cell between them
                g_last = group[t_last]
                g_first = group[t0]
                lx, ly = _hull_normal(points, triangles[t_last, (k_last + 2) % 3], v)
                fx, fy = _hull_normal(points, v, triangles[t0, (k0 + 1) % 3])
                a[na, 0] = centers[g_last, 0] + far * lx
                a[na, 1] = centers[g_last, 1] + far * ly
                na += 1
                if lx * fx + ly * fy < 0.0:
                    mx = lx + fx
                    my = ly + fy
                    norm = np.hypot(mx, my)
                    a[na, 0] = centers[g_last, 0] + far * (mx / norm)
                    a[na, 1] = centers[g_last, 1] + far * (my / norm)
                    na += 1
                a[na, 0] = centers[g_first, 0] + far * fx
                a[na, 1] = centers[g_first, 1] + far * fy
                na += 1
            na = clip_box(a, na, b, box)
            cell_begin[v] = wc
            cell_len[v] = na
            if wc + na <= capacity:
                for i in range(na):
                    xy[wc + i, 0] = a[i, 0]
                    xy[wc + i, 1] = a[i, 1]
            wc += na
    return (wc, reg_begin, reg_len, reg[:w].copy(), cell_begin, cell_len,
            xy[:min(wc, capacity)].copy())


@njit(cache=True)
def chain_cells(points, chain, n, box):
    """Clipped cells for collinear input (``chain``: the distinct points in order along the
    line): slabs between the perpendicular bisectors of consecutive points; a single
    distinct point gets the whole box.  Returns (begin, size, corners) as ``fan_pass``."""
    a = np.empty((8, 2))
    b = np.empty((8, 2))
    offsets = np.zeros(n + 1, dtype=np.int64)
    xy = np.empty((6 * chain.shape[0] + 8, 2))   # a box cut by two lines: <= 6 corners
    cell_size = np.zeros(n, dtype=np.int64)
    cells = np.empty((n, 8, 2))
    for i in range(chain.shape[0]):
        v = chain[i]
        a[0, 0] = box[0]
        a[0, 1] = box[1]
        a[1, 0] = box[2]
        a[1, 1] = box[1]
        a[2, 0] = box[2]
        a[2, 1] = box[3]
        a[3, 0] = box[0]
        a[3, 1] = box[3]
        na = 4
        for j in (i - 1, i + 1):
            if j < 0 or j >= chain.shape[0]:
                continue
            u = chain[j]
            dx = points[u, 0] - points[v, 0]
            dy = points[u, 1] - points[v, 1]
            mx = 0.5 * (points[u, 0] + points[v, 0])
            my = 0.5 * (points[u, 1] + points[v, 1])
            nb = clip_halfplane(a, na, b, dx, dy, dx * mx + dy * my)
            a[:nb] = b[:nb]
            na = nb
        cell_size[v] = na
        cells[v, :na] = a[:na]
    w = 0
    for v in range(n):
        xy[w:w + cell_size[v]] = cells[v, :cell_size[v]]
        offsets[v] = w
        w += cell_size[v]
    return offsets[:n].copy(), cell_size, xy[:w].copy()
