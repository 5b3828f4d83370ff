"""The output dictionary of the ``triangle`` drop-in (``triangle.py``): Triangle's vertex,
segment and edge markers (a vertex with marker 0 takes the first non-zero marker of a segment
through it; then what lies on the boundary with a marker still 0 gets 1), vertex attributes
of new vertices interpolated linearly, and the mid-edge nodes of second-order triangles
(the ``o2`` switch).
"""
import numpy as np

from ..triangulation import delaunay as _delaunay


def _edges(tri, nb, es, boundary_only=False):
    """Each edge once as the half-edge (t, k) with t < its neighbour (or on the boundary;
    only those with ``boundary_only``): endpoints, whether on the boundary, and its
    subsegment (-1 if none)."""
    if boundary_only:
        t, k = np.nonzero(nb < 0)
    else:
        t, k = np.nonzero((nb < 0) | (np.arange(nb.shape[0])[:, None] < nb))
    ends = np.stack([tri[t, (k + 1) % 3], tri[t, (k + 2) % 3]], axis=1).astype(np.int32)
    return ends, nb[t, k] < 0, (es[t, k] if es is not None else np.full(t.size, -1))


def _markers(obj, data, segments, seg_marks, with_edges):
    """Triangle's vertex and segment markers, and with ``with_edges`` the edge list and its
    markers (see the module docstring)."""
    tri, nb = obj.triangles, obj.neighbors
    es = getattr(obj, "edge_segment", None)
    n = data["vertices"].shape[0]
    vmark = np.zeros(obj.points.shape[0], np.int32)
    vmark[:n] = data["vertex_markers"]
    # a vertex still at 0 takes the first non-zero marker among the segments through it
    ends_in_order = segments.reshape(-1)
    marks = np.repeat(seg_marks, 2)
    marked = marks != 0
    v, first = np.unique(ends_in_order[marked], return_index=True)
    take = vmark[v] == 0
    vmark[v[take]] = marks[marked][first[take]]
    final = seg_marks.copy()
    bends, _, bsub = _edges(tri, nb, es, boundary_only=True)
    on = bsub[bsub >= 0]
    final[on] = np.where(final[on] == 0, 1, final[on])
    bverts = bends.ravel()
    vmark[bverts] = np.where(vmark[bverts] == 0, 1, vmark[bverts])
    if not with_edges:
        return vmark, final, None, None
    ends, boundary, sub = _edges(tri, nb, es)
    emark = boundary.astype(np.int32)
    emark[sub >= 0] = final[sub[sub >= 0]]
    return vmark, final, ends, emark


def _vertex_attributes(obj, data):
    """Input attributes, and for added vertices linear interpolation: along the input
    segment for a vertex on one, else in the Delaunay triangle of the other vertices."""
    attr = data["vertex_attributes"]
    n, k = attr.shape
    N = obj.points.shape[0]
    if N == n or k == 0:
        return attr.reshape(N, k) if N == n else np.zeros((N, k))
    out = np.full((N, k), np.nan)
    out[:n] = attr
    p = obj.points
    if hasattr(obj, "segments"):
        ends = obj.input_segments[obj.segment_origin].astype(np.int64)
        for (u, w), (a, b) in zip(obj.segments.tolist(), obj.vertex_map[ends].tolist()):
            length = np.hypot(*(p[b] - p[a]))
            for v in (u, w):
                if v >= n and np.isnan(out[v, 0]) and a < n and b < n:
                    s = np.hypot(*(p[v] - p[a])) / length
                    out[v] = (1 - s) * attr[a] + s * attr[b]
    todo = np.nonzero(np.isnan(out[:, 0]))[0]
    if todo.size:
        known = np.nonzero(~np.isnan(out[:, 0]))[0]
        ref = _delaunay(p[known])
        t = ref.find_triangle(p[todo])
        corners = known[ref.triangles[t]]
        a, b, c = (p[corners[:, i]] for i in range(3))
        q = p[todo]
        area = _cross(b - a, c - a)
        wb = _cross(q - a, c - a) / area
        wc = _cross(b - a, q - a) / area
        w = np.stack([1 - wb - wc, wb, wc], axis=1)
        out[todo] = np.einsum("ij,ijk->ik", w, out[corners])
    return out


def _cross(u, w):
    return u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]


def _second_order(points, attr, vmark, triangles, ends, emark):
    """Six-node triangles: the corners, then the midpoints of the edges opposite them."""
    N = points.shape[0]
    mid = 0.5 * (points[ends[:, 0]] + points[ends[:, 1]])
    key = np.minimum(ends[:, 0], ends[:, 1]).astype(np.int64) * N + np.maximum(*ends.T)
    order = np.argsort(key)
    a = triangles[:, [1, 2, 0]].astype(np.int64)
    b = triangles[:, [2, 0, 1]].astype(np.int64)
    edge_of = order[np.searchsorted(key[order], np.minimum(a, b) * N + np.maximum(a, b))]
    six = np.concatenate([triangles, (N + edge_of).astype(np.int32)], axis=1)
    extra_attr = 0.5 * (attr[ends[:, 0]] + attr[ends[:, 1]])
    return (np.concatenate([points, mid]), np.concatenate([attr, extra_attr]),
            np.concatenate([vmark, emark]), six)
