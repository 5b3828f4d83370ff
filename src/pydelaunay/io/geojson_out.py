"""Meshes and Voronoi cells out as GeoJSON (RFC 7946): a FeatureCollection of Polygon
features, one per triangle or cell, with per-item properties, optionally written to a file.
"""
from __future__ import annotations

import json
import os
from collections.abc import Mapping

import numpy as np

from ._write import as_float_table, as_int_table

__all__ = ["mesh_to_geojson", "cells_to_geojson"]


def _property_rows(properties, count: int, what: str):
    """Per-item property dicts from None, a mapping of columns, or a sequence of dicts."""
    if properties is None:
        return [{} for _ in range(count)]
    if isinstance(properties, Mapping):
        columns = {}
        for key, values in properties.items():
            array = np.asarray(values)
            if array.ndim != 1 or array.shape[0] != count:
                raise ValueError(f"properties[{key!r}] must have shape ({count},) (one value per "
                                 f"{what}), got {array.shape}")
            listed = array.tolist()
            if array.dtype.kind == "f" and not np.isfinite(array).all():
                # JSON has no NaN or infinity: a missing value is null.
                listed = [v if np.isfinite(v) else None for v in listed]
            columns[str(key)] = listed
        return [{k: v[i] for k, v in columns.items()} for i in range(count)]
    rows = list(properties)
    if len(rows) != count:
        raise ValueError(f"properties must have one entry per {what} ({count}), got {len(rows)}")
    for i, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise ValueError(f"properties[{i}] must be a mapping, got {type(row).__name__}")
    return [dict(row) for row in rows]


def _collection(geometries, properties, what: str, path):
    rows = _property_rows(properties, len(geometries), what)
    features = [{"type": "Feature", "id": i, "geometry": g, "properties": p}
                for i, (g, p) in enumerate(zip(geometries, rows))]
    result = {"type": "FeatureCollection", "features": features}
    if path is not None:
        with open(os.fspath(path), "w", encoding="utf-8", newline="\n") as handle:
            json.dump(result, handle, allow_nan=False)
    return result


def mesh_to_geojson(points, triangles, properties=None, *, path=None) -> dict:
    """Triangles as a GeoJSON FeatureCollection of Polygons, one Feature per triangle.

    Parameters
    ----------
    points : array_like, shape (n, 2)
    triangles : array_like of int, shape (m, 3)
        0-based vertex indices; each ring is written in the triangle's vertex order and closed
        (counter-clockwise triangles give RFC 7946's counter-clockwise exterior rings).
    properties : mapping of name -> array_like (m,), or sequence of m mappings, optional
        Per-triangle properties; non-finite floats are written as null. Feature ``id`` is the
        triangle index.
    path : str or os.PathLike, optional
        Also write the collection to this file as JSON.

    Returns
    -------
    dict
        The FeatureCollection, ready for ``json.dump``.
    """
    points = as_float_table(points, "points", columns=2)
    triangles = as_int_table(triangles, "triangles", (3,), high=points.shape[0])
    corners = points[np.concatenate((triangles, triangles[:, :1]), axis=1)].tolist()
    geometries = [{"type": "Polygon", "coordinates": [ring]} for ring in corners]
    return _collection(geometries, properties, "triangle", path)


def cells_to_geojson(cells, properties=None, *, path=None) -> dict:
    """Polygonal cells (Voronoi cells, say) as a GeoJSON FeatureCollection of Polygons.

    Parameters
    ----------
    cells : sequence of array_like (k, 2) or None
        One ring per cell, closed or not (the closing vertex is added when missing). None or an
        empty ring (an unbounded cell, say) gives a Feature with a null geometry, so that
        Feature ``i`` is always cell ``i``.
    properties, path
        As in :func:`mesh_to_geojson`.

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        Naming the cell, for a ring that is not (k, 2), has non-finite coordinates, or has fewer
        than 3 vertices.
    """
    geometries = []
    for i, cell in enumerate(cells):
        if cell is None or np.size(cell) == 0:
            geometries.append(None)
            continue
        ring = as_float_table(cell, f"cells[{i}]", columns=2)
        if ring.shape[0] > 1 and np.array_equal(ring[0], ring[-1]):
            ring = ring[:-1]
        if ring.shape[0] < 3:
            raise ValueError(f"cells[{i}]: a polygon needs at least 3 vertices, got "
                             f"{ring.shape[0]}")
        closed = np.concatenate((ring, ring[:1])).tolist()
        geometries.append({"type": "Polygon", "coordinates": [closed]})
    return _collection(geometries, properties, "cell", path)
