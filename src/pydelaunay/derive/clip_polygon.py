"""Voronoi cells clipped to a polygon with holes, through shapely (an optional dependency).

The cells are first clipped to the polygon's bounding box by ``clip.py``; the ones not
entirely inside the polygon are then intersected with it by GEOS (shapely 2, vectorised).  A
cell that the polygon splits into several parts, or that encloses a hole, becomes a list of
rings: outer rings counter-clockwise, hole rings clockwise, so that signed areas add up.
"""
import numpy as np


def _shapely():
    try:
        import shapely
    except ImportError:
        raise ImportError("clipping Voronoi cells to a polygon needs shapely >= 2 "
                          "(pip install shapely); a box clip=(xmin, ymin, xmax, ymax) does "
                          "not") from None
    return shapely


def as_geometry(clip):
    """A shapely (Multi)Polygon from a shapely geometry, a list of rings (the first the
    outer boundary, the others holes; each an (k, 2) array of corners), or any object with
    ``points`` and ``triangles`` (a ``Mesh``: the union of its triangles)."""
    shapely = _shapely()
    if isinstance(clip, shapely.Geometry):
        geometry = clip
    elif hasattr(clip, "points") and hasattr(clip, "triangles"):
        corners = np.asarray(clip.points, dtype=np.float64)[np.asarray(clip.triangles)]
        geometry = shapely.union_all(shapely.polygons(corners))
    else:
        rings = [np.asarray(r, dtype=np.float64) for r in clip]
        for i, r in enumerate(rings):
            if r.ndim != 2 or r.shape[1] != 2 or r.shape[0] < 3:
                raise ValueError(f"clip ring {i} must be a (k, 2) array with k >= 3, got "
                                 f"shape {r.shape}")
            if not np.isfinite(r).all():
                raise ValueError(f"clip ring {i} has a non-finite coordinate")
        geometry = shapely.Polygon(rings[0], rings[1:])
    if geometry.geom_type not in ("Polygon", "MultiPolygon") or geometry.is_empty:
        raise ValueError(f"clip must be a non-empty polygon, got a {geometry.geom_type}")
    if not geometry.is_valid:
        raise ValueError("clip polygon is not valid (self-intersecting or a hole outside "
                         f"its shell): {shapely.is_valid_reason(geometry)}")
    return geometry


def _rings(shapely, orient, geometry):
    """A cell from a shapely geometry: one ccw (k, 2) array, or a list of rings."""
    parts = [g for g in shapely.get_parts(geometry) if g.geom_type == "Polygon"
             and not g.is_empty and g.area > 0.0]
    if not parts:
        return np.empty((0, 2))
    rings = []
    for part in parts:
        part = orient(part, 1.0)
        rings.append(np.asarray(part.exterior.coords)[:-1])
        rings.extend(np.asarray(h.coords)[:-1] for h in part.interiors)
    return rings[0] if len(rings) == 1 else rings


def clip_cells(begin, sizes, xy, geometry):
    """The box-clipped cells ``xy[begin[v]:begin[v] + sizes[v]]`` intersected with
    ``geometry``: a list with one entry per row."""
    shapely = _shapely()
    from shapely.geometry.polygon import orient
    n = begin.shape[0]
    rows = np.nonzero(sizes >= 3)[0]
    cells = [np.empty((0, 2))] * n
    if rows.size == 0:
        return cells
    ring_index = np.repeat(np.arange(rows.size), sizes[rows])
    take = np.concatenate([np.arange(begin[r], begin[r] + sizes[r]) for r in rows])
    polygons = shapely.polygons(shapely.linearrings(xy[take], indices=ring_index))
    shapely.prepare(geometry)
    within = shapely.within(polygons, geometry)
    for i in np.nonzero(within)[0]:
        r = rows[i]
        cells[r] = xy[begin[r]:begin[r] + sizes[r]]
    rest = np.nonzero(~within)[0]
    clipped = shapely.intersection(polygons[rest], geometry)
    for i, g in zip(rest, clipped):
        cells[rows[i]] = _rings(shapely, orient, g)
    return cells
