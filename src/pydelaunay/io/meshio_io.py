"""The meshio face of a triangulation: every mesh format meshio knows (VTU, Gmsh, XDMF,
Medit, PLY, OBJ, ...) in and out (shapely geometry out: ``shapely_out.py``).

A ``Triangulation`` or ``Mesh`` becomes a ``meshio.Mesh`` with a "triangle" cell block and, for a
``Mesh``, a "line" block holding the subsegments. Markers and attributes travel as data arrays
named after the ``Mesh`` attributes:

=====================  ==========  ==================================================
name                   kind        holds
=====================  ==========  ==================================================
``vertex_markers``     point data  ``Mesh.vertex_markers`` (int32)
``vertex_attribute_j`` point data  column j of ``Mesh.vertex_attributes`` (float64)
``triangle_attributes`` cell data  ``Mesh.triangle_attributes`` on the triangles
``segment_markers``    cell data   ``Mesh.segment_markers`` on the lines
=====================  ==========  ==================================================

(a cell-data name needs a value on every block: the other block holds zeros). Formats that keep
no data (OBJ, OFF, STL, ...) keep the points and triangles only. Reading back takes these names,
else a format's own tags (``gmsh:physical``, ``medit:ref``) as markers and attributes.

Reading rebuilds the object around the file's arrays, which are kept as they are except that
clockwise triangles are turned counter-clockwise (two corners swapped) and a corner naming a
duplicate point names its first row instead: the neighbours come from matching every edge with
its reverse, duplicates and the convex hull from an exact Delaunay triangulation of the
points. A file without lines or data whose boundary is its convex hull
gives a ``Triangulation``, anything else a ``Mesh`` whose segments are the lines; a boundary
edge that is neither a line nor a convex hull edge becomes a segment with marker 1 (Triangle's
boundary marker), so that the result is a valid ``Mesh`` for ``check()``.
"""
import numpy as np
from numba import njit

from ..predicates import orient2d
from ..triangulation import Mesh, Triangulation, delaunay

__all__ = ["to_meshio", "from_meshio", "from_arrays", "read", "write"]

_INSTALL = "pip install 'pydelaunay[meshio]'"
# the cell types a planar triangulation can use; "vertex" blocks (Gmsh's point entities) are
# ignored
_USED = ("triangle", "line")
_IGNORED = ("vertex",)
# where markers are looked for, ours first
_VERTEX_MARKER_NAMES = ("vertex_markers", "medit:ref")
_TRIANGLE_NAMES = ("triangle_attributes", "gmsh:physical", "medit:ref")
_SEGMENT_NAMES = ("segment_markers", "gmsh:physical", "medit:ref")
_GMSH = ("gmsh", "gmsh22")
_NO_LINES = ("obj",)


def _meshio():
    try:
        import meshio
    except ImportError:
        raise ImportError(f"meshio files need meshio: {_INSTALL}") from None
    return meshio


def _integral(values):
    """``values`` as int32 when they are all integers, else zeros (for formats whose tags are
    integers)."""
    ok = np.all(np.isfinite(values)) and np.all(values == np.round(values)) \
        and np.all(np.abs(values) < 2 ** 31)
    return values.astype(np.int32) if ok else np.zeros(values.shape[0], np.int32)


def _blocks_for(name, tri):
    """The cell blocks with their data for meshio format ``name``; see ``to_meshio``."""
    m = tri.triangles.shape[0]
    cells = [("triangle", tri.triangles)]
    is_mesh = isinstance(tri, Mesh)
    k = tri.segments.shape[0] if is_mesh and name not in _NO_LINES else 0
    if k:
        cells.append(("line", tri.segments))
    if not is_mesh:
        tags = [np.ones(m, np.int32)]
        return cells, ({"gmsh:physical": tags, "gmsh:geometrical": tags}
                       if name in _GMSH else {})

    def both(on_triangles, on_lines):
        return [on_triangles, on_lines][:len(cells)]
    regions = _integral(tri.triangle_attributes)
    if name == "gmsh22":
        # Gmsh 2.2 keeps per-element physical tags; meshio cannot read other element data
        tags = both(regions, tri.segment_markers)
        return cells, {"gmsh:physical": tags, "gmsh:geometrical": tags}
    if name == "gmsh":
        # Gmsh 4.1 ties physical tags to geometric entities: one entity per dimension
        tags = both(np.ones(m, np.int32), np.ones(k, np.int32))
        return cells, {"gmsh:physical": tags, "gmsh:geometrical": tags}
    if name == "medit":
        return cells, {"medit:ref": both(regions, tri.segment_markers)}
    return cells, {"triangle_attributes": both(tri.triangle_attributes, np.zeros(k)),
                   "segment_markers": both(np.zeros(m, np.int32), tri.segment_markers)}


def to_meshio(tri, file_format=None):
    """The triangulation as a ``meshio.Mesh``.

    Parameters
    ----------
    tri : Triangulation or Mesh
    file_format : str, optional
        The meshio format it is meant for, where that format needs its own data layout:
        "gmsh22" (markers as ``gmsh:physical`` tags: segment markers on the lines, integral
        region attributes on the triangles), "gmsh" (4.1: one entity per dimension, so only
        the point data survive), "medit" (``medit:ref``: vertex markers, segment markers,
        integral region attributes), "obj" (triangles only). ``write`` passes it on.

    Returns
    -------
    meshio.Mesh
        3D points with z = 0, a "triangle" block and, for a ``Mesh``, a "line" block of the
        subsegments, with the data arrays listed in the module docstring.
    """
    meshio = _meshio()
    if tri.dimension != 2:
        raise ValueError(f"a triangulation of dimension {tri.dimension} has no triangles to "
                         "write (the points are collinear or coincide)")
    name = _format_name(file_format)
    n = tri.points.shape[0]
    points = np.zeros((n, 3))
    points[:, :2] = tri.points
    cells, cell_data = _blocks_for(name, tri)
    point_data = {}
    if isinstance(tri, Mesh):
        if name == "medit":
            point_data["medit:ref"] = tri.vertex_markers
        else:
            point_data["vertex_markers"] = tri.vertex_markers
            for j in range(tri.vertex_attributes.shape[1]):
                point_data[f"vertex_attribute_{j}"] = tri.vertex_attributes[:, j]
    if name == "gmsh":
        dim_tags = np.tile(np.array([2, 1]), (n, 1))
        if len(cells) > 1:
            # meshio writes the nodes grouped by the entity (dim, tag) they name, curves
            # first, and needs both entities to exist: all but the last on the curve keeps
            # their order
            dim_tags[:-1] = (1, 1)
        point_data["gmsh:dim_tags"] = dim_tags
    return meshio.Mesh(points, cells, point_data=point_data, cell_data=cell_data)


def _format_name(file_format, path=None):
    """meshio's format name from ``file_format`` or the suffix of ``path`` (None: unknown)."""
    if file_format is not None:
        return file_format.lower()
    if path is None:
        return None
    import os
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    return {".msh": "gmsh", ".mesh": "medit", ".meshb": "medit", ".obj": "obj"}.get(suffix)


def write(tri, path, file_format=None, **options):
    """Write ``tri`` to ``path`` in any format meshio writes.

    Parameters
    ----------
    tri : Triangulation or Mesh
    path : str or os.PathLike
    file_format : str, optional
        meshio's format name ("vtu", "gmsh22", "gmsh", "xdmf", "medit", "ply", "obj", ...);
        by default meshio's choice from the suffix (``.msh`` is Gmsh 4.1: pass "gmsh22" to
        keep segment markers and region attributes).
    options
        Passed to ``meshio.write`` (``binary=False`` for text Gmsh, say; meshio 5.3 cannot
        read back text Gmsh files that hold point data).
    """
    meshio = _meshio()
    mesh = to_meshio(tri, _format_name(file_format, path))
    try:
        meshio.write(path, mesh, file_format=file_format, **options)
    except (meshio.ReadError, meshio.WriteError) as exc:   # an unknown format: ReadError
        raise ValueError(f"{path}: {exc}") from None


def read(path, file_format=None):
    """Read a triangle mesh from any file meshio reads; see :func:`from_meshio`.

    Returns
    -------
    Triangulation or Mesh
    """
    meshio = _meshio()
    if file_format is not None and file_format.lower().startswith("gmsh"):
        file_format = "gmsh"     # one reader for every Gmsh version
    try:
        m = meshio.read(path, file_format=file_format)
    except meshio.ReadError as exc:
        raise ValueError(f"{path}: {exc}") from None
    return from_meshio(m, where=str(path))


def _blocks(m, where):
    """The triangle and line blocks with their cell data, each concatenated in file order."""
    unknown = {}
    parts = {kind: [] for kind in _USED}
    for i, block in enumerate(m.cells):
        if block.type in _USED:
            data = {name: np.asarray(values[i]) for name, values in m.cell_data.items()}
            parts[block.type].append((np.asarray(block.data, dtype=np.int64), data))
        elif block.type not in _IGNORED:
            unknown[block.type] = unknown.get(block.type, 0) + len(block.data)
    if unknown:
        listed = ", ".join(f"{kind} ({count} cells)" for kind, count in unknown.items())
        raise ValueError(f"{where}: holds cells a planar triangulation cannot use: {listed}; "
                         "only triangle and line cells are read")
    out = []
    for kind, width in (("triangle", 3), ("line", 2)):
        blocks = parts[kind]
        cells = np.concatenate([b for b, _ in blocks]) if blocks \
            else np.empty((0, width), np.int64)
        names = set.intersection(*(set(d) for _, d in blocks)) if blocks else set()
        data = {name: np.concatenate([d[name].reshape(-1) for _, d in blocks])
                for name in names}
        out.append((cells, data))
    return out


def _first(data, names, tags_may_be_constant=True):
    """The array under the first of ``names`` present. A format's own tags (the names after
    ours) that hold one value throughout carry nothing and are skipped unless
    ``tags_may_be_constant`` (Gmsh and Medit files always have them)."""
    for i, name in enumerate(names):
        if name in data:
            values = np.asarray(data[name]).reshape(-1)
            if i and not tags_may_be_constant and values.size and np.all(values == values[0]):
                return None
            return values
    return None


@njit(cache=True)
def _orientations(points, triangles, out):
    """The sign of the exact orient2d of every triangle."""
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        d = orient2d(points[a, 0], points[a, 1], points[b, 0], points[b, 1],
                     points[c, 0], points[c, 1])
        out[t] = 1 if d > 0 else (-1 if d < 0 else 0)


@njit(cache=True)
def _link(triangles, n, neighbors):
    """Fill ``neighbors`` (-1 where no twin) by matching each directed edge with its reverse
    among the edges leaving its head (a counting sort by tail: linear time, no hashing).
    Returns the first triangle with a directed edge that another triangle repeats (the
    triangles overlap or are not consistently oriented), or -1."""
    m = triangles.shape[0]
    start = np.zeros(n + 1, np.int64)
    for t in range(m):
        for k in range(3):
            start[triangles[t, k] + 1] += 1
    for v in range(n):
        start[v + 1] += start[v]
    fill = start[:n].copy()
    # for the edges leaving each vertex, contiguously: their head and their triangle
    head = np.empty(3 * m, np.int32)
    owner = np.empty(3 * m, np.int32)
    for t in range(m):
        for k in range(3):
            a = triangles[t, k]
            head[fill[a]] = triangles[t, (k + 1) % 3]
            owner[fill[a]] = t
            fill[a] += 1
    for t in range(m):
        for k in range(3):
            # the edge opposite corner k runs from corner k + 1 to corner k + 2
            a, b = triangles[t, (k + 1) % 3], triangles[t, (k + 2) % 3]
            same = 0
            for i in range(start[a], start[a + 1]):
                if head[i] == b:
                    same += 1
            if same > 1:
                return t
            neighbors[t, k] = -1
            for i in range(start[b], start[b + 1]):
                if head[i] == a:
                    neighbors[t, k] = owner[i]
    return -1


def _planar_points(points, where):
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise ValueError(f"{where}: points of shape {points.shape}, expected (n, 2) or (n, 3)")
    if points.shape[1] == 3 and np.any(points[:, 2] != 0):
        row = int(np.nonzero(points[:, 2] != 0)[0][0])
        raise ValueError(f"{where}: point {row} has z = {float(points[row, 2])!r}; a planar "
                         "triangulation needs every z = 0")
    points = np.ascontiguousarray(points[:, :2])
    if not np.isfinite(points).all():
        row = int(np.nonzero(~np.isfinite(points).all(axis=1))[0][0])
        raise ValueError(f"{where}: point {row} is not finite: {points[row].tolist()}")
    return points


def _checked_cells(cells, n, what, where):
    bad = (cells < 0) | (cells >= n)
    if bad.any():
        row = int(np.nonzero(bad.any(axis=1))[0][0])
        raise ValueError(f"{where}: {what} {row} {cells[row].tolist()} refers to a point "
                         f"outside 0..{n - 1}")
    return cells.astype(np.int32)


def from_meshio(m, *, where="meshio mesh"):
    """A ``Triangulation`` or ``Mesh`` from a ``meshio.Mesh`` holding triangles (and lines).

    Parameters
    ----------
    m : meshio.Mesh
        Planar: 2D points or 3D points with z = 0. Only "triangle", "line" and (ignored)
        "vertex" cells.
    where : str
        Names the source in error messages.

    Returns
    -------
    Triangulation or Mesh
        See :func:`from_arrays`; the data arrays are those of the module docstring.

    Raises
    ------
    ValueError
        For other cell types (naming them and their counts), z != 0, and as
        :func:`from_arrays`.
    """
    (tris, tdata), (lines, ldata) = _blocks(m, where)
    points = _planar_points(m.points, where)
    vattr = [m.point_data[f"vertex_attribute_{j}"] for j in range(len(m.point_data))
             if f"vertex_attribute_{j}" in m.point_data]
    return from_arrays(points, tris, lines,
                       vertex_markers=_first(m.point_data, _VERTEX_MARKER_NAMES, False),
                       vertex_attributes=np.stack(vattr, axis=1) if vattr else None,
                       triangle_attributes=_first(tdata, _TRIANGLE_NAMES, False),
                       segment_markers=_first(ldata, _SEGMENT_NAMES), where=where)


def from_arrays(points, triangles, segments=None, *, vertex_markers=None,
                vertex_attributes=None, triangle_attributes=None, segment_markers=None,
                where="arrays"):
    """A ``Triangulation`` or ``Mesh`` around given arrays (read from a file, say).

    Parameters
    ----------
    points : array_like (n, 2)
    triangles : array_like (m, 3) of int
        Clockwise triangles are turned counter-clockwise (two corners swapped); a corner that
        is a duplicate of an earlier point is replaced by that point's row.
    segments : array_like (k, 2) of int, optional
        Edges of the mesh that are segments.
    vertex_markers, vertex_attributes, triangle_attributes, segment_markers : optional
        As the ``Mesh`` attributes of these names.
    where : str
        Names the source in error messages.

    Returns
    -------
    Triangulation or Mesh
        A ``Triangulation`` when there are no segments, markers or attributes and the boundary
        is the convex hull; else a ``Mesh`` (see the module docstring).

    Raises
    ------
    ValueError
        No triangles, an index out of range, a degenerate (exactly collinear) triangle or a
        repeated segment, naming the row.
    """
    points = _planar_points(points, where)
    n = points.shape[0]
    tris = np.asarray(triangles).reshape(-1, 3)
    if tris.shape[0] == 0:
        raise ValueError(f"{where}: no triangle cells")
    triangles = _checked_cells(tris.astype(np.int64), n, "triangle", where)
    lines = np.empty((0, 2), np.int64) if segments is None else np.asarray(segments)
    segments = _checked_cells(lines.reshape(-1, 2).astype(np.int64), n, "line", where)
    sign = np.empty(triangles.shape[0], dtype=np.int8)
    _orientations(points, triangles, sign)
    if np.any(sign == 0):
        t = int(np.nonzero(sign == 0)[0][0])
        raise ValueError(f"{where}: triangle {t} {triangles[t].tolist()} is degenerate (its "
                         "corners are exactly collinear)")
    cw = sign < 0
    triangles[cw] = triangles[cw][:, [0, 2, 1]]
    ref = delaunay(points)
    triangles = ref.vertex_map[triangles]
    segments = ref.vertex_map[segments]
    neighbors = np.empty(triangles.shape, dtype=np.int32)
    t = _link(triangles, n, neighbors)
    if t >= 0:
        raise ValueError(f"{where}: triangle {t} {triangles[t].tolist()} shares a directed "
                         "edge with another triangle (they overlap or are not consistently "
                         "oriented)")
    t, k = np.nonzero(neighbors < 0)
    tails = triangles[t, (k + 1) % 3].astype(np.int64)
    heads = triangles[t, (k + 2) % 3].astype(np.int64)
    succ = np.full(n, -1, dtype=np.int64)
    succ[ref.hull] = np.roll(ref.hull, -1)
    on_hull = succ[tails] == heads
    plain = not segments.shape[0] and all(
        a is None for a in (vertex_markers, vertex_attributes, triangle_attributes))
    if plain and on_hull.all() and on_hull.size == ref.hull.size:
        return Triangulation(points, triangles, neighbors, ref.hull, ref.vertex_map, 2,
                             {"file": where})
    data = [_column(vertex_markers, n, np.int32, "vertex markers", where),
            _column(vertex_attributes, n, np.float64, "vertex attributes", where, wide=True),
            _column(triangle_attributes, triangles.shape[0], np.float64,
                    "triangle attributes", where),
            _column(segment_markers, segments.shape[0], np.int32, "segment markers", where)]
    return _as_mesh(points, triangles, neighbors, ref, segments, (tails, heads, on_hull),
                    *data, where)


def _column(values, rows, dtype, what, where, wide=False):
    """``values`` as a ``rows``-long array (zeros, or (rows, 0) when ``wide``, if None)."""
    if values is None:
        return np.empty((rows, 0)) if wide else np.zeros(rows, dtype)
    values = np.asarray(values)
    values = values.reshape(values.shape[0], -1) if wide else values.reshape(-1)
    if values.shape[0] != rows:
        raise ValueError(f"{where}: {what} have {values.shape[0]} rows for {rows} items")
    return np.ascontiguousarray(values, dtype=dtype)


def _as_mesh(points, triangles, neighbors, ref, segments, boundary, vmark, vattr, tattr,
             smark, where):
    n = points.shape[0]
    m = triangles.shape[0]
    key = np.minimum(segments[:, 0], segments[:, 1]).astype(np.int64) * n \
        + np.maximum(segments[:, 0], segments[:, 1])
    order = np.argsort(key, kind="stable")
    repeat = np.nonzero(np.diff(key[order]) == 0)[0]
    if repeat.size:
        i, j = sorted(order[repeat[0]:repeat[0] + 2].tolist())
        raise ValueError(f"{where}: lines {i} and {j} are the same edge "
                         f"{segments[i].tolist()}")
    tails, heads, on_hull = boundary
    bkey = np.minimum(tails, heads) * n + np.maximum(tails, heads)
    free = ~np.isin(bkey, key)
    convex_hull = bool(free.any() and on_hull[free].all())
    if free.any() and not convex_hull:
        # a boundary edge no line covers: a segment with Triangle's boundary marker
        extra = np.stack([tails[free], heads[free]], axis=1).astype(np.int32)
        segments = np.concatenate([segments, extra])
        smark = np.concatenate([smark, np.ones(extra.shape[0], np.int32)])
        key = np.concatenate([key, bkey[free]])
        order = np.argsort(key, kind="stable")
    a = triangles[:, [1, 2, 0]].astype(np.int64)
    b = triangles[:, [2, 0, 1]].astype(np.int64)
    ekey = np.minimum(a, b) * n + np.maximum(a, b)
    edge_segment = np.full((m, 3), -1, np.int32)
    if key.size:
        sorted_keys = key[order]
        pos = np.minimum(np.searchsorted(sorted_keys, ekey), key.size - 1)
        hit = sorted_keys[pos] == ekey
        edge_segment[hit] = order[pos[hit]]
    k = segments.shape[0]
    empty2 = np.empty((0, 2), np.int32)
    return Mesh(points, triangles, neighbors, ref.hull, ref.vertex_map, {"file": where},
                segments=segments, segment_markers=smark,
                segment_origin=np.arange(k, dtype=np.int32), edge_segment=edge_segment,
                vertex_markers=vmark, vertex_attributes=vattr, triangle_attributes=tattr,
                triangle_max_area=np.full(m, np.nan), steiner=np.empty(0, np.int32),
                intersections=empty2, duplicate_segments=np.empty(0, np.int32),
                holes=np.empty((0, 2)), regions=np.empty((0, 4)), convex_hull=convex_hull,
                fill=None, input_segments=segments, bends=empty2,
                _pieces=np.ones(k, np.int64))
