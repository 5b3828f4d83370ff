"""Polygons and line work in, planar straight-line graphs (PSLGs) out (meshes out as GeoJSON:
``geojson_out.py``).

Input is a plain list of rings, a GeoJSON object (RFC 7946, section 3: Point, MultiPoint,
LineString, MultiLineString, Polygon, MultiPolygon, GeometryCollection, Feature,
FeatureCollection) or anything with ``__geo_interface__`` (shapely, geopandas), which is GeoJSON
as a mapping, so shapely is never imported. Output is a :class:`PolygonPSLG`: the vertices, the
segments a constrained Delaunay triangulation must contain, and which ring each came from.

Conventions, each chosen once for all three readers:

- **Vertices** with exactly equal coordinates are one vertex, in whichever rings they appear, so
  touching polygons share their common vertices (0.0 and -0.0 are equal, and come out as 0.0).
  Vertices are numbered in order of first appearance.
- **Rings** may or may not repeat their first vertex at the end; the repetition is dropped, as is
  any vertex equal to the one before it (a zero-length edge). A polygon ring needs at least 3
  distinct vertices and an open chain (LineString) at least 2.
- **Segments** are the ring edges, each undirected edge once even when several rings share it
  (two touching polygons, a hole touching its outer ring), oriented as its first ring has it.
- **Inside and outside** are meant for even-odd classification (``fill="evenodd"`` in the CDT):
  a point is inside when a path to it from far away crosses polygon-ring edges an odd number of
  times. So holes need no seed points, and none are computed. Because a shared segment stands
  for several ring edges, ``boundary_count`` says how many: crossing a segment flips inside and
  outside only when that count is odd (between two touching polygons it is 2, so both stay
  inside). Edges of open chains are constraints but not boundaries: they count 0.
- **Markers**: ``segment_markers`` is the 1-based number of the *part* the segment's first ring
  belongs to: parts are the polygons (each member of a MultiPolygon is one) and the line strings,
  numbered in input order; with :func:`pslg_from_rings` every ring is its own part.
- **3D coordinates**: a position's numbers after the first two (altitude, measures) are dropped,
  so positions that differ only in z become one vertex; pass ``drop_z=False`` to refuse them.
- **Errors** (``ValueError``; :class:`FormatError` naming the file when read from one) name the
  place in the input as a path into the object: ``features[2].geometry.coordinates[1][4]``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from ._source import FormatError, read_text

__all__ = ["PolygonPSLG", "pslg_from_rings", "pslg_from_geojson", "pslg_from_shapely"]


class PolygonPSLG(NamedTuple):
    """A PSLG built from rings and chains, with the rings remembered.

    ``R`` is the number of rings: polygon rings and line-string chains, in input order.

    Attributes
    ----------
    vertices : ndarray of float64, shape (n, 2)
        Distinct points, in order of first appearance.
    segments : ndarray of int32, shape (s, 2)
        0-based vertex indices; no two segments join the same pair of vertices.
    segment_markers : ndarray of int32, shape (s,)
        1-based number of the part (polygon or line string) of the segment's first ring.
    ring_of_segment : ndarray of int32, shape (s,)
        0-based index of the first ring having the segment as an edge.
    boundary_count : ndarray of int32, shape (s,)
        How many polygon-ring edges lie on the segment (0 for an open-chain-only segment): the
        segment separates inside from outside under the even-odd rule iff this is odd.
    rings : tuple of ndarray of int32
        Each ring's vertex indices in order, the closing vertex not repeated.
    ring_closed : ndarray of bool, shape (R,)
        Whether the ring's last vertex connects to its first: True for polygon rings and for line
        strings that end where they start.
    ring_boundary : ndarray of bool, shape (R,)
        True for polygon rings (they bound area), False for line strings.
    ring_hole : ndarray of bool, shape (R,)
        True for the interior rings of polygons.
    ring_part : ndarray of int32, shape (R,)
        0-based part (see `segment_markers`) of each ring.
    ring_feature : ndarray of int32, shape (R,)
        0-based index of the Feature in its FeatureCollection (0 outside one).
    point_vertices : ndarray of int32, shape (p,)
        The vertex of each input Point (free vertices: on no segment unless a ring passes there).
    """

    vertices: np.ndarray
    segments: np.ndarray
    segment_markers: np.ndarray
    ring_of_segment: np.ndarray
    boundary_count: np.ndarray
    rings: tuple
    ring_closed: np.ndarray
    ring_boundary: np.ndarray
    ring_hole: np.ndarray
    ring_part: np.ndarray
    ring_feature: np.ndarray
    point_vertices: np.ndarray


class _Builder:
    """Collects rings, chains and points, then merges them into a :class:`PolygonPSLG`."""

    def __init__(self, drop_z: bool):
        self.drop_z = drop_z
        self.coords = []       # one (k, 2) float64 array per ring, chain or point batch
        self.rings = []        # (coords index, where, boundary, hole, part, feature)
        self.points = []       # coords indices of point batches
        self.parts = 0

    def positions(self, coords, where: str, single: bool = False) -> np.ndarray:
        """GeoJSON positions (a list of [x, y, ...]) as a finite (k, 2) float64 array."""
        if single:
            coords = [coords]
        try:
            raw = np.asarray(coords)
        except (TypeError, ValueError):  # ragged: 2D and 3D positions mixed, or worse
            raw = None
        if raw is not None and raw.size == 0 and raw.ndim <= 2:
            return np.empty((0, 2), np.float64)
        if raw is None or raw.dtype.kind not in "iuf" or raw.ndim != 2 or raw.shape[1] < 2:
            raw, width = self._one_by_one(coords, where, single)
        else:
            width = raw.shape[1]
        if width > 2 and not self.drop_z:
            raise ValueError(f"{where}: positions with {width} coordinates; only x and y are "
                             f"accepted with drop_z=False")
        array = np.ascontiguousarray(raw[:, :2], dtype=np.float64)
        finite = np.isfinite(array).all(axis=1)
        if not finite.all():
            k = int(np.flatnonzero(~finite)[0])
            at = where if single else f"{where}[{k}]"
            raise ValueError(f"{at}: coordinate {array[k].tolist()} is not finite")
        return array + 0.0  # -0.0 becomes 0.0: exactly equal coordinates, one vertex

    @staticmethod
    def _one_by_one(coords, where: str, single: bool):
        """Check positions numpy could not read as one numeric table; their x, y and max width."""
        if isinstance(coords, (str, bytes, Mapping)) or not hasattr(coords, "__len__"):
            raise ValueError(f"{where}: expected a list of positions, got {type(coords).__name__}")
        rows = []
        width = 2
        for k, position in enumerate(coords):
            at = where if single else f"{where}[{k}]"
            if isinstance(position, (str, bytes, Mapping)) or not hasattr(position, "__len__"):
                raise ValueError(f"{at}: expected a position [x, y], got {position!r:.60}")
            if len(position) < 2:
                raise ValueError(f"{at}: a position needs x and y, got {len(position)} number(s)")
            for value in position:
                if isinstance(value, (bool, np.bool_)) or \
                        not isinstance(value, (int, float, np.integer, np.floating)):
                    raise ValueError(f"{at}: coordinate {value!r:.40} is not a number")
            rows.append((float(position[0]), float(position[1])))
            width = max(width, len(position))
        return np.array(rows, np.float64).reshape(-1, 2), width

    def ring(self, coords, where: str, boundary: bool, hole: bool, part: int, feature: int):
        self.coords.append(self.positions(coords, where))
        self.rings.append((len(self.coords) - 1, where, boundary, hole, part, feature))

    def point_batch(self, coords, where: str, single: bool):
        self.coords.append(self.positions(coords, where, single))
        self.points.append(len(self.coords) - 1)

    def new_part(self) -> int:
        self.parts += 1
        return self.parts - 1

    def finish(self) -> PolygonPSLG:
        sizes = [c.shape[0] for c in self.coords]
        allc = np.concatenate(self.coords) if self.coords else np.empty((0, 2))
        vertices, vertex_of = _merge(allc)
        offsets = np.concatenate(([0], np.cumsum(sizes, dtype=np.int64)))
        rings, closed, edges = [], [], []
        for r, (c, where, boundary, _, _, _) in enumerate(self.rings):
            ids = vertex_of[offsets[c]:offsets[c + 1]]
            ring, is_closed = _clean(ids, boundary)
            need = 3 if boundary else 2
            if not _distinct_at_least(ring, need):
                what = "a polygon ring" if boundary else "a line string"
                raise ValueError(f"{where}: {what} needs at least {need} distinct vertices, "
                                 f"found {np.unique(ring).size}")
            rings.append(ring.astype(np.int32))
            closed.append(is_closed)
            tail = ring if is_closed else ring[1:]
            heads = ring if is_closed else ring[:-1]
            edge = np.empty((heads.size, 3), np.int64)
            edge[:, 0] = heads
            edge[:, 1] = np.roll(tail, -1) if is_closed else tail
            edge[:, 2] = r
            edges.append(edge)
        table = np.concatenate(edges) if edges else np.empty((0, 3), np.int64)
        meta = np.array([(b, h, p, f) for _, _, b, h, p, f in self.rings], np.int64)
        meta = meta.reshape(-1, 4)
        segments, first, count = _unique_edges(table, meta[:, 0].astype(bool))
        points = [vertex_of[offsets[c]:offsets[c + 1]] for c in self.points]
        ring_of_segment = table[first, 2].astype(np.int32)
        return PolygonPSLG(
            vertices, segments, (meta[ring_of_segment, 2] + 1).astype(np.int32),
            ring_of_segment, count, tuple(rings), np.array(closed, bool),
            meta[:, 0].astype(bool), meta[:, 1].astype(bool), meta[:, 2].astype(np.int32),
            meta[:, 3].astype(np.int32),
            (np.concatenate(points) if points else np.empty(0, np.int64)).astype(np.int32))


def _merge(coords: np.ndarray):
    """Distinct rows of `coords` in order of first appearance, and each row's distinct index."""
    if coords.shape[0] == 0:
        return np.empty((0, 2), np.float64), np.empty(0, np.int64)
    order = np.lexsort((coords[:, 1], coords[:, 0]))
    ranked = coords[order]
    starts = np.ones(order.size, bool)
    starts[1:] = np.any(ranked[1:] != ranked[:-1], axis=1)
    group = np.cumsum(starts) - 1
    # lexsort is stable, so each group's first sorted row is its first appearance.
    first = order[starts]
    renumber = np.empty(first.size, np.int64)
    renumber[np.argsort(first, kind="stable")] = np.arange(first.size)
    vertex_of = np.empty(order.size, np.int64)
    vertex_of[order] = renumber[group]
    return np.ascontiguousarray(coords[np.sort(first)]), vertex_of


def _distinct_at_least(ring: np.ndarray, need: int) -> bool:
    """Whether `ring` holds `need` (2 or 3) distinct values, in linear time."""
    if ring.size < need:
        return False
    others = np.flatnonzero(ring != ring[0])
    if need == 2 or others.size == 0:
        return others.size > 0
    return bool(np.any(ring[others] != ring[others[0]]))


def _clean(ids: np.ndarray, boundary: bool):
    """Drop repeats of the previous vertex and of the first at the end; is the ring closed?"""
    keep = np.ones(ids.size, bool)
    keep[1:] = ids[1:] != ids[:-1]
    ring = ids[keep]
    # A polygon ring is closed whether or not it repeats its first vertex; a line string is
    # closed only if it does (then its last edge leads back to the start).
    closed = boundary or (ring.size > 2 and ring[0] == ring[-1])
    if closed and ring.size > 1 and ring[-1] == ring[0]:
        ring = ring[:-1]
    return ring, closed


def _unique_edges(table: np.ndarray, ring_boundary: np.ndarray):
    """Distinct undirected edges in order of first appearance; each one's first row and count."""
    if table.shape[0] == 0:
        empty = np.empty(0, np.int32)
        return np.empty((0, 2), np.int32), empty.astype(np.int64), empty
    low = np.minimum(table[:, 0], table[:, 1])
    high = np.maximum(table[:, 0], table[:, 1])
    order = np.lexsort((high, low))
    starts = np.ones(order.size, bool)
    starts[1:] = (low[order][1:] != low[order][:-1]) | (high[order][1:] != high[order][:-1])
    group = np.cumsum(starts) - 1
    first_sorted = order[starts]
    counts = np.bincount(group, weights=ring_boundary[table[order, 2]], minlength=first_sorted.size)
    rank = np.argsort(first_sorted, kind="stable")
    first = first_sorted[rank]
    segments = table[first, :2].astype(np.int32)
    return segments, first, counts[rank].astype(np.int32)


def pslg_from_rings(rings) -> PolygonPSLG:
    """A PSLG from a list of polygon rings, for even-odd classification.

    Parameters
    ----------
    rings : sequence of array_like, each of shape (k, 2)
        Closed or not (a repeated closing vertex is dropped); each ring is its own part, so
        ``segment_markers`` is the 1-based ring number. No ring is an outer or inner one: the
        even-odd rule makes a ring inside another a hole, one inside that an island, and so on.

    Returns
    -------
    PolygonPSLG

    Raises
    ------
    ValueError
        Naming the ring (``rings[2]``) and vertex, for a non-finite coordinate, a ring that is
        not an array of shape (k, 2), or one with fewer than 3 distinct vertices.
    """
    builder = _Builder(drop_z=False)
    for r, ring in enumerate(rings):
        where = f"rings[{r}]"
        array = np.asarray(ring) if not isinstance(ring, (str, bytes)) else None
        if array is None or array.dtype.kind not in "iuf" or array.ndim != 2 \
                or array.shape[1] != 2:
            shape = None if array is None else array.shape
            raise ValueError(f"{where}: expected a numeric array of shape (k, 2), got "
                             f"{type(ring).__name__} of shape {shape}")
        builder.ring(array, where, True, False, builder.new_part(), 0)
    return builder.finish()


# What a "coordinates" member may be: JSON arrays, shapely's tuples, or numpy arrays.
_SEQUENCES = (list, tuple, np.ndarray)
_GEOMETRIES = ("Point", "MultiPoint", "LineString", "MultiLineString", "Polygon",
               "MultiPolygon", "GeometryCollection")


def _walk(builder: _Builder, obj, where: str, feature: int) -> None:
    """Add one GeoJSON object (and what it contains) to `builder`."""
    here = where or "the top-level object"
    if not isinstance(obj, Mapping):
        raise ValueError(f"{here}: expected a GeoJSON object, got {type(obj).__name__}")
    kind = obj.get("type")
    dot = where + "." if where else ""
    if kind == "FeatureCollection":
        features = _member(obj, "features", list, here)
        for i, item in enumerate(features):
            _walk(builder, item, f"{dot}features[{i}]", i)
    elif kind == "Feature":
        geometry = obj.get("geometry")
        if geometry is not None:  # an unlocated Feature (RFC 7946, 3.2) adds nothing
            _walk(builder, geometry, f"{dot}geometry", feature)
    elif kind == "GeometryCollection":
        for i, item in enumerate(_member(obj, "geometries", list, here)):
            _walk(builder, item, f"{dot}geometries[{i}]", feature)
    elif kind in _GEOMETRIES:
        coords = _member(obj, "coordinates", _SEQUENCES, here)
        _coordinates(builder, kind, coords, f"{dot}coordinates", feature)
    else:
        shown = kind if isinstance(kind, str) else repr(kind)
        raise ValueError(f"{here}: unsupported GeoJSON type {shown} (expected one of "
                         f"{', '.join(_GEOMETRIES)}, Feature, FeatureCollection)")


def _member(obj, key: str, types, here: str):
    value = obj.get(key)
    if not isinstance(value, types):
        raise ValueError(f"{here} ({obj.get('type')}): missing or malformed {key!r} member")
    return value


def _coordinates(builder: _Builder, kind: str, coords, where: str, feature: int) -> None:
    # An empty geometry ("coordinates": []) is valid GeoJSON and adds nothing.
    if len(coords) == 0:
        return
    if kind == "Point":
        builder.point_batch(coords, where, single=True)
    elif kind == "MultiPoint":
        builder.point_batch(coords, where, single=False)
    elif kind == "LineString":
        builder.ring(coords, where, False, False, builder.new_part(), feature)
    elif kind == "MultiLineString":
        for i, line in enumerate(coords):
            builder.ring(line, f"{where}[{i}]", False, False, builder.new_part(), feature)
    elif kind == "Polygon":
        _polygon(builder, coords, where, feature)
    else:
        for i, polygon in enumerate(coords):
            if not isinstance(polygon, _SEQUENCES):
                raise ValueError(f"{where}[{i}]: expected a polygon (a list of rings)")
            if len(polygon):
                _polygon(builder, polygon, f"{where}[{i}]", feature)


def _polygon(builder: _Builder, rings, where: str, feature: int) -> None:
    part = builder.new_part()
    for i, ring in enumerate(rings):
        builder.ring(ring, f"{where}[{i}]", True, i > 0, part, feature)


def pslg_from_geojson(obj, *, drop_z: bool = True) -> PolygonPSLG:
    """A PSLG from GeoJSON: polygons' rings, line strings as open chains, points as free vertices.

    Parameters
    ----------
    obj : mapping, str or os.PathLike
        A GeoJSON object (a dict, as ``json.load`` gives), a JSON text (a str starting with
        ``{``), or the path of a .geojson/.json file.
    drop_z : bool
        Drop a position's numbers after x and y (the default), or refuse them.

    Returns
    -------
    PolygonPSLG
        See the module notes for merging, markers and the even-odd rule.

    Raises
    ------
    ValueError
        Naming the place in the object (``features[2].geometry.coordinates[1]``): unsupported
        types, malformed members, non-finite or non-numeric coordinates, rings with fewer than 3
        distinct vertices, line strings with fewer than 2. Read from a file, these are
        :class:`FormatError` naming the file (and the line, for invalid JSON).
    """
    name = None
    if isinstance(obj, (str, os.PathLike)) and not (isinstance(obj, str)
                                                      and obj.lstrip().startswith("{")):
        name, text = read_text(obj)
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            raise FormatError(f"not valid JSON: {exc.msg} (column {exc.colno})", name,
                              exc.lineno) from None
    elif isinstance(obj, str):
        try:
            obj = json.loads(obj)
        except json.JSONDecodeError as exc:
            raise ValueError(f"not valid JSON: {exc.msg} (line {exc.lineno}, column "
                             f"{exc.colno})") from None
    builder = _Builder(drop_z)
    try:
        _walk(builder, obj, "", 0)
        return builder.finish()
    except ValueError as exc:
        if name is None or isinstance(exc, FormatError):
            raise
        raise FormatError(str(exc), name) from None


def pslg_from_shapely(geom, *, drop_z: bool = True) -> PolygonPSLG:
    """A PSLG from shapely geometries (or anything with ``__geo_interface__``).

    Parameters
    ----------
    geom : object with ``__geo_interface__``, or a sequence of them
        A Polygon, MultiPolygon, LineString, GeometryCollection, ..., a geopandas GeoSeries or
        GeoDataFrame; a list of geometries is read as a GeometryCollection. Shapely is not
        imported: only the ``__geo_interface__`` mapping is read.
    drop_z : bool
        As in :func:`pslg_from_geojson`.

    Returns
    -------
    PolygonPSLG
    """
    if hasattr(geom, "__geo_interface__"):
        mapping = geom.__geo_interface__
    elif isinstance(geom, (list, tuple)):
        members = []
        for i, item in enumerate(geom):
            if not hasattr(item, "__geo_interface__"):
                raise TypeError(f"geometries[{i}]: {type(item).__name__} has no "
                                f"__geo_interface__")
            members.append(item.__geo_interface__)
        mapping = {"type": "GeometryCollection", "geometries": members}
    else:
        raise TypeError(f"expected a geometry with __geo_interface__, got {type(geom).__name__}")
    builder = _Builder(drop_z)
    _walk(builder, mapping, "", 0)
    return builder.finish()
