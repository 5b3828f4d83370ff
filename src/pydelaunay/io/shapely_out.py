"""Shapely geometry out: a triangulation's triangles (or their union, the meshed domain) and
the clipped cells of a Voronoi diagram."""
import numpy as np

from ..triangulation.voronoi_diagram import _ring_area

__all__ = ["to_shapely", "cells_to_shapely"]


def _shapely():
    try:
        import shapely
    except ImportError:
        raise ImportError("shapely geometry needs shapely: pip install shapely") from None
    return shapely


def to_shapely(tri, *, domain=False):
    """The triangles as a shapely ``MultiPolygon``, or with ``domain=True`` their union (the
    meshed domain, holes included) as a ``Polygon`` or ``MultiPolygon``."""
    shapely = _shapely()
    corners = tri.points[tri.triangles]
    polygons = shapely.polygons(np.concatenate([corners, corners[:, :1]], axis=1))
    if domain:
        # the triangles share whole edges and never overlap: a coverage union is exact
        return shapely.coverage_union_all(polygons)
    return shapely.MultiPolygon(list(polygons))


def cells_to_shapely(vor):
    """The clipped cells of a Voronoi diagram (``tri.voronoi(clip=...)``) as a list of shapely
    geometries, one per input row: a ``Polygon`` (empty for a cell that misses the clip region
    or a merged duplicate), or a ``MultiPolygon`` where a polygon clip splits the cell."""
    shapely = _shapely()
    if vor.cells is None:
        raise ValueError("no cells: call voronoi(clip=...) to clip the diagram")
    out = []
    for cell in vor.cells:
        rings = [cell] if isinstance(cell, np.ndarray) else list(cell)
        rings = [np.asarray(r) for r in rings if len(r) >= 3]
        shells = [shapely.Polygon(r) for r in rings if _ring_area(r) > 0]
        holes = [shapely.Polygon(r) for r in rings if _ring_area(r) < 0]
        parts = []
        for shell in shells:
            inside = [h for h in holes if shell.contains(h.representative_point())]
            parts.append(shapely.Polygon(shell.exterior, [h.exterior for h in inside]))
        if not parts:
            out.append(shapely.Polygon())
        else:
            out.append(parts[0] if len(parts) == 1 else shapely.MultiPolygon(parts))
    return out
