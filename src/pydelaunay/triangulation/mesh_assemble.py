"""The output side of :func:`triangulate`: the public arrays of a :class:`Mesh` (kept
triangles renumbered, ``-1`` neighbours on the boundary, subsegments in input order, the
vertices added on segments with their markers and interpolated attributes) assembled from
the internal ghost-closed arrays and the domain's classification."""
import numpy as np

from ..constrain import regions as reg
from .domain import _classify
from .points import _merge_duplicates


def _assemble(cls, I, pts, seg, keep_rows, repeated, hole_pts, region_rows, convex_hull, fill,
              toggles, vmark, smark, vattr, classified=None):
    n = I.n
    if classified is None:
        classified = _classify(I, hole_pts, region_rows, convex_hull, fill, toggles)
    state, attr_c, area_c, effective, escaped = classified
    newid = np.empty(I.ntri, dtype=np.int32)
    m, ghosts = reg.number_kept(I.tv, I.ntri, state, newid)
    if m == 0:
        if escaped:
            why = (f"the boundary of hole {escaped[0]} is open, so its flood reached the "
                   "convex hull and removed everything")
        elif fill == "evenodd":
            why = "no region is inside an odd number of rings"
        elif not convex_hull:
            why = ("the segments enclose no region (pass convex_hull=True to keep the convex "
                   "hull)")
        else:
            why = "the holes removed every triangle"
        raise ValueError("no triangle is left: " + why)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    edge_segment = np.empty((m, 3), dtype=np.int32)
    attr = np.empty(m)
    area = np.empty(m)
    room = int(I.pieces.sum())
    segments = np.empty((room, 2), dtype=np.int32)
    local = np.empty(room, dtype=np.int32)
    k = reg.fill_kept_parts(I.tv, I.tn, I.tc, I.ntri, state, newid, I.labels, attr_c, area_c,
                            keep_rows.size, triangles, neighbors, edge_segment, attr, area,
                            segments, local)
    segments = segments if k == room else segments[:k].copy()
    sub_origin = local if k == room else local[:k].copy()
    N = I.nv
    points = np.concatenate([pts, I.pts[n:N]])
    if (I.dup_rows >= 0).any():
        dup_rows = np.concatenate([I.dup_rows, np.full(N - n, -1, dtype=np.int64)])
        vertex_map, smallest = _merge_duplicates(N, dup_rows)
        triangles = smallest[triangles]
        segments = smallest[segments]
    else:
        vertex_map = np.arange(N, dtype=np.int32)
        smallest = vertex_map
    hull = reg.hull_loop(I.tv, I.tn, I.ntri, I.labels, N)
    if smallest is not vertex_map:
        hull = smallest[hull]
    first = int(hull.argmin())
    if first:
        hull = np.concatenate([hull[first:], hull[:first]])
    # crossing vertices: markers and attributes from their first segment
    bends = I.bends.astype(np.int64)
    bends[:, 0] = smallest[I.labels[bends[:, 0]]]
    steiner = np.arange(n, N, dtype=np.int32)
    intersections = np.full((N - n, 2), -1, dtype=np.int32)
    reg.crossing_segments(bends, n, intersections)
    # (vertices refinement put inside the domain belong to no segment: marker 0)
    on_seg = intersections[:, 0]
    vertex_markers = vmark
    if N > n:
        vertex_markers = np.empty(N, dtype=np.int32)
        vertex_markers[:n] = vmark
        vertex_markers[n:] = smark[on_seg]
        vertex_markers[n:][on_seg < 0] = 0
    vertex_attributes = vattr
    if N > n and vattr.shape[1]:
        # on a segment: linear along its input ends; refinement's vertices are filled in
        # by triangulate (interpolated in the unrefined triangulation)
        ends = seg[np.maximum(on_seg, 0)] if seg.shape[0] else \
            np.zeros((N - n, 2), dtype=np.int64)
        pa, pb = points[ends[:, 0]], points[ends[:, 1]]
        d = np.linalg.norm(pb - pa, axis=1)
        w = np.linalg.norm(points[n:] - pa, axis=1) / np.where(d > 0, d, 1)
        extra = vattr[ends[:, 0]] * (1 - w[:, None]) + vattr[ends[:, 1]] * w[:, None]
        extra[on_seg < 0] = np.nan
        vertex_attributes = np.concatenate([vattr, extra])
    pieces = I.pieces
    stats = dict(I.stats)
    stats["triangles_removed"] = int(I.ntri - m - ghosts)
    return cls(points, triangles, neighbors, hull, vertex_map, stats,
                segments=segments, segment_markers=smark[sub_origin],
                segment_origin=sub_origin, edge_segment=edge_segment,
                vertex_markers=vertex_markers.astype(np.int32),
                vertex_attributes=vertex_attributes,
                triangle_attributes=attr, triangle_max_area=area,
                steiner=steiner, intersections=intersections,
                duplicate_segments=repeated.astype(np.int32), holes=hole_pts[effective],
                regions=region_rows, convex_hull=bool(convex_hull), fill=fill,
                input_segments=seg.astype(np.int32), bends=bends.astype(np.int32),
                _pieces=pieces)
