"""A drop-in for the ``triangle`` package (Rufat's Python wrapper of Shewchuk's Triangle):
``triangulate(tri, opts)`` with the same dictionary keys, dtypes and shapes in and out, and
``delaunay``, ``voronoi``, ``convex_hull``, ``get_data``, ``plot``, ``compare``.

Switch meanings follow Triangle's documentation (Shewchuk, "Triangle: Engineering a 2D
Quality Mesh Generator and Delaunay Triangulator", 1996; the program's usage text), mapped
onto :func:`pydelaunay.triangulate` and :func:`pydelaunay.delaunay`; the parser is in
``_switches.py``. Boundary markers follow Triangle's rules: a vertex whose marker is 0
takes the marker of the first segment through it that has a non-zero one; then segments,
edges and vertices on the mesh boundary whose marker is still 0 get 1.

The ``u`` switch applies Triangle's example ``triunsuitable`` (the one the ``triangle``
package compiles in): a triangle is refined while the squared length of its longest edge
exceeds ``0.05 * (x0**2 + y0**2) + 0.02``. Triangle takes ``(x0, y0)`` at whichever corner
its data structure calls the origin; here it is the corner nearest the origin, the
strictest choice, so every corner then passes Triangle's test.
``triangulate(tri, opts, triunsuitable=f)`` replaces the criterion by
``f(corners, areas)``.

Replace ``import triangle as tr`` by ``from pydelaunay.compat import triangle as tr``.
"""
import sys

import numpy as np

from ..triangulation import delaunay as _delaunay, triangulate as _triangulate
from ._switches import NOT_IMPLEMENTED, parse_switches
from ._triangle_extras import (compare, comparev, convex_hull, delaunay, get_data, load, plot,
                               voronoi)
from ._triangle_output import _edges, _markers, _second_order, _vertex_attributes

__all__ = ["triangulate", "delaunay", "voronoi", "convex_hull", "get_data", "load", "plot",
           "compare", "comparev", "triunsuitable_example", "KEYS"]

KEYS = ("vertices", "vertex_markers", "vertex_attributes", "segments", "segment_markers",
        "holes", "regions", "triangles", "triangle_attributes", "triangle_max_area",
        "neighbors", "edges", "edge_markers")

# i/F/l pick Triangle's Delaunay algorithm; ours for point sets (every one gives the same
# triangulation, ties broken alike). None: pydelaunay's default.
_ALGORITHMS = {"i": "incremental", "F": "sweephull", "l": "divide-conquer"}


# -- input -------------------------------------------------------------------------------
def _column(values, key, rows, dtype):
    """A per-row column given as (k,) or (k, 1)."""
    arr = np.asarray(values)
    if arr.ndim == 2 and arr.shape[1] == 1:
        arr = arr[:, 0]
    if arr.ndim != 1 or arr.shape[0] != rows:
        raise ValueError(f"tri[{key!r}] must have shape ({rows},) or ({rows}, 1), one per "
                         f"row; got shape {arr.shape}")
    if dtype == np.int32 and arr.size and arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr) & (arr == np.round(arr))):
            row = int(np.nonzero(~(np.isfinite(arr) & (arr == np.round(arr))))[0][0])
            raise ValueError(f"tri[{key!r}][{row}] = {arr[row]!r} is not an integer")
    return np.ascontiguousarray(arr, dtype=dtype)


def _table(values, key, width, dtype=np.float64):
    arr = np.asarray(values, dtype=dtype)
    if arr.size == 0:
        return np.empty((0, width), dtype=dtype)
    if arr.ndim != 2 or arr.shape[1] != width:
        raise ValueError(f"tri[{key!r}] must have shape (k, {width}); got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def _read_input(tri):
    if not hasattr(tri, "keys"):
        raise ValueError(f"tri must be a dict with the keys {', '.join(KEYS)}; got "
                         f"{type(tri).__name__}")
    unknown = [k for k in tri if k not in KEYS]
    if unknown:
        raise ValueError(f"tri[{unknown[0]!r}]: unknown key (the keys are {', '.join(KEYS)})")
    if "vertices" not in tri:
        raise ValueError("tri has no 'vertices'")
    data = {"vertices": np.asarray(tri["vertices"], dtype=np.float64)}
    verts = data["vertices"]
    if verts.ndim != 2 or verts.shape[1] != 2:
        raise ValueError(f"tri['vertices'] must have shape (n, 2); got shape {verts.shape}")
    n = verts.shape[0]
    data["vertex_markers"] = (np.zeros(n, np.int32) if tri.get("vertex_markers") is None
                              else _column(tri["vertex_markers"], "vertex_markers", n,
                                           np.int32))
    attr = tri.get("vertex_attributes")
    attr = np.empty((n, 0)) if attr is None else np.asarray(attr, dtype=np.float64)
    if attr.ndim == 1:
        attr = attr[:, None]
    if attr.ndim != 2 or attr.shape[0] != n:
        raise ValueError(f"tri['vertex_attributes'] must have shape ({n}, k); got shape "
                         f"{attr.shape}")
    data["vertex_attributes"] = attr
    seg = _table(tri.get("segments", []), "segments", 2, np.int64)
    data["segments"] = seg
    data["segment_markers"] = (np.zeros(seg.shape[0], np.int32)
                               if tri.get("segment_markers") is None
                               else _column(tri["segment_markers"], "segment_markers",
                                            seg.shape[0], np.int32))
    data["holes"] = _table(tri.get("holes", []), "holes", 2)
    regions = np.asarray(tri.get("regions", []), dtype=np.float64)
    if regions.size and (regions.ndim != 2 or regions.shape[1] not in (3, 4)):
        raise ValueError("tri['regions'] must have shape (r, 4): x, y, attribute, max area; "
                         f"got shape {regions.shape}")
    if regions.size and regions.shape[1] == 3:
        regions = np.column_stack([regions, np.full(regions.shape[0], -1.0)])
    data["regions"] = regions.reshape(-1, 4)
    triangles = np.asarray(tri.get("triangles", np.empty((0, 3))))
    if triangles.size:
        if triangles.ndim != 2 or triangles.shape[1] not in (3, 6):
            raise ValueError("tri['triangles'] must have shape (m, 3) or (m, 6); got shape "
                             f"{triangles.shape}")
        bad = (triangles < 0) | (triangles >= n) | (triangles != np.round(triangles))
        if bad.any():
            row = int(np.nonzero(bad.any(axis=1))[0][0])
            raise ValueError(f"tri['triangles'][{row}] = {triangles[row].tolist()} refers to "
                             f"a vertex out of range (there are {n})")
        triangles = triangles[:, :3].astype(np.int64)
        area = tri.get("triangle_max_area")
        data["triangle_max_area"] = None if area is None else \
            _column(area, "triangle_max_area", triangles.shape[0], np.float64)
    data["triangles"] = triangles
    given = tri.get("triangle_attributes")
    data["has_triangle_attributes"] = np.size(given if given is not None else []) > 0
    data["given_attributes"] = None
    if data["has_triangle_attributes"] and triangles.size:
        arr = np.asarray(given, dtype=np.float64)
        if arr.ndim == 2 and arr.shape[1] > 1:
            raise ValueError(f"tri['triangle_attributes'] has {arr.shape[1]} columns; "
                             "pydelaunay carries one attribute per triangle")
        data["given_attributes"] = _column(arr, "triangle_attributes", triangles.shape[0],
                                           np.float64)
    return data


def _refuse(sw, data):
    """Switches that cannot apply, or whose feature pydelaunay lacks."""
    if "r" in sw and data["triangles"].size == 0:
        raise ValueError(f"{sw.where('r')}: refining needs a mesh, but tri has no "
                         "'triangles'")
    for letter, why in NOT_IMPLEMENTED.items():
        if letter in sw:
            raise ValueError(f"{sw.where(letter)}: {why}")
    if "S" in sw and not sw.refining:
        raise ValueError(f"{sw.where('S')}: the Steiner point limit applies to refinement "
                         "(q or a); pydelaunay's conforming splits (D, s) have no budget")
    if "E" in sw and "o" in sw:
        raise ValueError(f"{sw.where('o')}: second-order triangles need the triangles, which "
                         "E suppresses")


# -- meshing -----------------------------------------------------------------------------
def triunsuitable_example(corners, areas):
    """Triangle's example ``triunsuitable`` (``triangle.c``, compiled into the ``triangle``
    package): True where the squared length of the longest edge exceeds
    ``0.05 * (x0**2 + y0**2) + 0.02``, ``(x0, y0)`` the corner nearest the origin (Triangle
    takes its triangle's origin vertex, so this is the strictest of its choices).

    Parameters
    ----------
    corners : (k, 3, 2) float64
    areas : (k,) float64
        Unused (the signature of ``unsuitable`` in :func:`pydelaunay.triangulate`).

    Returns
    -------
    (k,) bool
    """
    edges = corners - np.roll(corners, 1, axis=1)
    longest2 = np.max(np.sum(edges * edges, axis=2), axis=1)
    nearest2 = np.min(np.sum(corners * corners, axis=2), axis=1)
    return longest2 > 0.05 * nearest2 + 0.02


def _unsuitable(sw, triunsuitable):
    """The ``u`` criterion: the user's, or Triangle's example."""
    if triunsuitable is not None and "u" not in sw:
        raise ValueError("triunsuitable is only used with the 'u' switch (as in Triangle); "
                         f"add 'u' to {sw.text!r}")
    if triunsuitable is not None and not callable(triunsuitable):
        raise ValueError("triunsuitable must be a callable f(corners, areas) -> bool array, "
                         f"got {type(triunsuitable).__name__}")
    if "u" not in sw:
        return None
    return triunsuitable if triunsuitable is not None else triunsuitable_example


def _regions(sw, data):
    """The region rows that apply: with ``p`` only, their areas only with a bare ``a``."""
    if "p" not in sw or not data["regions"].size:
        return None
    regions = data["regions"]
    if not sw.regional_areas:
        regions = regions.copy()
        regions[:, 3] = -1.0
    return regions


def _new_keywords(sw, unsuitable):
    """``split_segments`` (YY) and ``unsuitable`` (u), passed only when given."""
    out = {} if sw.no_steiner_boundary < 2 else {"split_segments": False}
    if unsuitable is not None:
        out["unsuitable"] = unsuitable
    return out


def _refine_given(sw, data, unsuitable=None):
    """``r``: the domain of the given triangles (their boundary edges and, with ``p``, the
    segments become constraints; inside is decided even-odd across the boundary), rebuilt
    as a constrained Delaunay mesh (the same triangles when they were one) and refined with
    ``Mesh.refine``; a bare ``a`` takes the per-triangle ``triangle_max_area`` bounds."""
    from ..triangulation.refinement import bounds_by_triangle
    pts, tri = data["vertices"], data["triangles"]
    n = max(pts.shape[0], 1)
    sides = np.concatenate([tri[:, [1, 2]], tri[:, [2, 0]], tri[:, [0, 1]]])
    key = sides.min(axis=1) * n + sides.max(axis=1)
    uniq, first, count = np.unique(key, return_index=True, return_counts=True)
    boundary = sides[first[count == 1]]
    seg = data["segments"] if "p" in sw else np.empty((0, 2), np.int64)
    smark = data["segment_markers"] if "p" in sw else np.empty(0, np.int32)
    on_boundary = np.isin(seg.min(axis=1) * n + seg.max(axis=1), uniq[count == 1])
    extra = ~np.isin(uniq[count == 1], seg.min(axis=1) * n + seg.max(axis=1))
    segments = np.concatenate([seg, boundary[extra]])
    flips = np.concatenate([np.where(on_boundary, 1, 2), np.ones(int(extra.sum()))])
    smark = np.concatenate([smark, np.zeros(int(extra.sum()), np.int32)])
    regions = _regions(sw, data)
    if data.get("given_attributes") is not None:
        segments, flips, smark, regions = _attribute_regions(
            pts, tri, data["given_attributes"], key, sides, segments, flips, smark)
    base = _triangulate(pts, segments, regions=regions, fill="evenodd",
                        boundary_count=flips.astype(np.int64),
                        vertex_markers=data["vertex_markers"], segment_markers=smark)
    bound = sw.max_area
    if sw.regional_areas and data.get("triangle_max_area") is not None:
        lookup = bounds_by_triangle(pts, tri, data["triangle_max_area"])
        bound = lookup(base.points[base.triangles])
        if sw.max_area is not None:
            bound = np.fmin(bound, sw.max_area)
        if not np.isfinite(bound).any():
            bound = None
    if sw.min_angle is None and bound is None and unsuitable is None:
        return base
    return base.refine(min_angle=sw.min_angle, max_area=bound, max_steiner=sw.max_steiner,
                       split_boundary=not sw.no_steiner_boundary,
                       **_new_keywords(sw, unsuitable))


def _attribute_regions(pts, tri, attr, key, sides, segments, flips, smark):
    """``r`` with the given ``triangle_attributes``: the edges between triangles of different
    attributes become segments (marker 0; inside the domain, so they toggle nothing) and
    each set of triangles joined across edges of equal attributes becomes a region seeded at
    the centroid of its first triangle, so every refined triangle takes the attribute of the
    given triangle it lies in (Triangle passes them down from parent to child; where it has
    no segment between two attributes its flips can smear them across, which this avoids)."""
    from ..derive.graphs import component_roots
    n = max(pts.shape[0], 1)
    m = tri.shape[0]
    owner = np.tile(np.arange(m), 3)
    order = np.argsort(key, kind="stable")
    shared = key[order][1:] == key[order][:-1]
    i1, i2 = order[:-1][shared], order[1:][shared]
    t1, t2 = owner[i1], owner[i2]
    differ = attr[t1] != attr[t2]
    cut = sides[i1[differ]]
    have = np.isin(cut.min(axis=1) * n + cut.max(axis=1),
                   segments.min(axis=1) * n + segments.max(axis=1))
    cut = cut[~have]
    segments = np.concatenate([segments, cut])
    flips = np.concatenate([flips, np.full(cut.shape[0], 2)])
    smark = np.concatenate([smark, np.zeros(cut.shape[0], np.int32)])
    roots = component_roots(np.stack([t1[~differ], t2[~differ]], axis=1).astype(np.int64), m)
    first = np.unique(roots)
    centre = pts[tri[first]].mean(axis=1)
    regions = np.column_stack([centre, attr[first], np.full(first.size, -1.0)])
    return segments, flips, smark, regions


def _build(sw, data, unsuitable=None):
    """The pydelaunay object for the switches: a Triangulation for a plain point set, a Mesh
    otherwise."""
    if "r" in sw:
        return _refine_given(sw, data, unsuitable)
    pts = data["vertices"]
    poly = "p" in sw
    conforming = "D" in sw or "s" in sw
    if not poly and not sw.refining and not conforming:
        algorithm = next((_ALGORITHMS[c] for c in "ilF" if c in sw), None)
        return _delaunay(pts, algorithm=algorithm)
    seg = data["segments"] if poly else np.empty((0, 2), np.int64)
    smark = data["segment_markers"] if poly else np.empty(0, np.int32)
    hull_kept = "c" in sw or not poly
    if conforming and hull_kept and not sw.refining:
        # Triangle's hull edges are segments under -c (and without -p): conforming splits
        # them too
        hull = _delaunay(pts).hull.astype(np.int64)
        hull_edges = np.stack([hull, np.roll(hull, -1)], axis=1)
        seg = np.concatenate([seg, hull_edges])
        smark = np.concatenate([smark, np.zeros(hull.size, np.int32)])
    regions = _regions(sw, data)
    min_angle, max_area = sw.min_angle, sw.max_area
    if sw.regional_areas and min_angle is None and max_area is None:
        has_area = regions is not None and regions.size and np.any(regions[:, 3] > 0)
        min_angle = 0.0 if has_area else None   # refinement by the regions' areas only
    mesh = _triangulate(
        pts, seg, data["holes"] if poly and "O" not in sw else None, regions,
        convex_hull=hull_kept, conforming=conforming,
        vertex_markers=data["vertex_markers"], segment_markers=smark,
        min_angle=min_angle, max_area=max_area,
        max_steiner=sw.max_steiner if (min_angle is not None or max_area is not None
                                       or unsuitable is not None) else None,
        split_boundary=not sw.no_steiner_boundary, **_new_keywords(sw, unsuitable))
    return mesh


def _report(sw, obj, n, out):
    """The V switch: a summary on stdout (VV: and the construction counters)."""
    if not sw.verbose or "Q" in sw:
        return
    segments = getattr(obj, "segments", np.empty((0, 2)))
    print(f"pydelaunay (triangle switches {sw.text!r}): {obj.points.shape[0]} vertices "
          f"({obj.points.shape[0] - n} Steiner points), {obj.triangles.shape[0]} triangles, "
          f"{segments.shape[0]} subsegments", file=sys.stdout)
    if sw.verbose > 1:
        for name, value in sorted(obj.stats.items()):
            print(f"  {name}: {value}", file=sys.stdout)


def triangulate(tri, opts="", triunsuitable=None):
    """Triangulate as ``triangle.triangulate`` does, with pydelaunay's exact algorithms.

    Parameters
    ----------
    tri : dict
        ``vertices`` (n, 2) and optionally ``vertex_markers`` (n, 1), ``vertex_attributes``
        (n, k), ``segments`` (s, 2), ``segment_markers`` (s, 1), ``holes`` (h, 2),
        ``regions`` (r, 4: x, y, attribute, maximum area), ``triangles`` and
        ``triangle_max_area`` (m,) or (m, 1) (with ``r``).
    opts : str
        Triangle's switches, e.g. ``"pq30a0.01"``: ``p`` PSLG, ``q[angle]`` quality
        (20 degrees by default, below 60), ``a[area]`` area bound (alone: the regions'
        own areas), ``A`` regional attributes, ``c`` keep the convex hull, ``D`` or ``s``
        conforming Delaunay, ``j`` jettison unused vertices, ``e`` edges, ``n``
        neighbours, ``o2`` six-node triangles, ``S<k>`` Steiner limit, ``O`` ignore holes,
        ``B``/``P``/``N``/``E`` suppress markers/segments/vertices/triangles, ``C`` exact
        consistency check, ``i``/``F``/``l`` algorithm choice, ``V`` verbose, ``Q`` quiet,
        ``Y`` no Steiner points on the boundary (``split_boundary=False``; with ``D`` or
        ``s`` too: boundary subsegments stay whole, so the mesh may not be conforming
        Delaunay there, as Triangle warns), ``YY`` none on any segment
        (``split_segments=False``), ``u`` refine the triangles ``triunsuitable`` rejects
        (Triangle's example criterion, see the module docstring, unless ``triunsuitable``
        is given); ``v``, ``g``, ``I``, ``z``, ``X`` are accepted and change nothing in the
        dictionary (as in the package; pydelaunay is always exact and zero-based). ``r``
        refines the given ``triangles`` (with a bare ``a``: by their
        ``triangle_max_area``). Numbers may use exponents (``a1e-6``).
    triunsuitable : callable, optional
        With ``u``: ``triunsuitable(corners, areas)``, ``corners`` (k, 3, 2) and ``areas``
        (k,), returning one boolean per triangle, True for a triangle to refine (the
        ``unsuitable`` keyword of :func:`pydelaunay.triangulate`, which stops a test that
        never passes at a Steiner budget). Replaces Triangle's example criterion; given
        without ``u`` it raises ``ValueError``.

    Returns
    -------
    dict
        The package's keys, dtypes and shapes: ``vertices`` float64 (N, 2),
        ``vertex_markers`` int32 (N, 1), ``vertex_attributes`` float64 (N, k) when given,
        ``triangles`` int32 (m, 3) (or (m, 6) with ``o2``), ``triangle_attributes`` float64
        (m, 1) with ``A``, ``neighbors`` int32 (m, 3) with ``n``, ``segments`` int32 and
        ``segment_markers`` int32 (k, 1) with ``p`` or ``c``, the input ``holes`` and
        ``regions`` echoed with ``p``, ``edges`` int32 (E, 2) and ``edge_markers`` int32
        (E, 1) with ``e``.

    Raises
    ------
    ValueError
        For a malformed switch string (naming the switch and its position), a switch that
        cannot apply or is not implemented, or malformed input (naming the key and row).
    """
    return run_switches(tri, parse_switches(opts), triunsuitable)


def run_switches(tri, sw, triunsuitable=None):
    """:func:`triangulate` with the switches already parsed (``_switches.Switches``)."""
    unsuitable = _unsuitable(sw, triunsuitable)
    data = _read_input(tri)
    _refuse(sw, data)
    obj = _build(sw, data, unsuitable)
    if "C" in sw:
        obj.check()
    poly_out = ("p" in sw or "c" in sw) and "P" not in sw
    segments = getattr(obj, "segments", np.empty((0, 2), np.int32))
    seg_marks = getattr(obj, "segment_markers", np.empty(0, np.int32)).astype(np.int32)
    if "c" in sw:
        # the hull edges that are not yet segments become segments (marker 1), as with -c
        ends, _, sub = _edges(obj.triangles, obj.neighbors,
                              getattr(obj, "edge_segment", None), boundary_only=True)
        free = sub < 0
        segments = np.concatenate([segments, ends[free]]).astype(np.int32)
        seg_marks = np.concatenate([seg_marks, np.ones(int(free.sum()), np.int32)])
        if hasattr(obj, "edge_segment"):
            es = obj.edge_segment.copy()
        else:
            es = np.full(obj.triangles.shape, -1, np.int32)
        t, k = np.nonzero((obj.neighbors < 0) & (es < 0))
        es[t, k] = np.arange(segments.shape[0] - t.size, segments.shape[0])
        obj = _View(obj, es)
    vmark, seg_marks, ends, emark = _markers(obj, data, segments, seg_marks,
                                             "e" in sw or sw.second_order)
    points = obj.points
    attr = _vertex_attributes(obj, data)
    triangles = obj.triangles
    if sw.second_order:
        points, attr, vmark, triangles = _second_order(points, attr, vmark, triangles,
                                                       ends, emark)
    if "j" in sw:
        used = np.zeros(points.shape[0], bool)
        used[triangles.ravel()] = True
        keep = np.nonzero(used)[0]
        renumber = (np.cumsum(used) - 1).astype(np.int32)
        points, attr, vmark = points[keep], attr[keep], vmark[keep]
        triangles, segments = renumber[triangles], renumber[segments]
        ends = None if ends is None else renumber[ends]
    out = {}
    if "N" not in sw:
        out["vertices"] = np.ascontiguousarray(points)
        if attr.shape[1]:
            out["vertex_attributes"] = np.ascontiguousarray(attr)
        if "B" not in sw:
            out["vertex_markers"] = vmark.reshape(-1, 1).astype(np.int32)
    if "E" not in sw:
        out["triangles"] = np.ascontiguousarray(triangles, dtype=np.int32)
        if "A" in sw or ("r" in sw and data.get("given_attributes") is not None):
            attrs = getattr(obj, "triangle_attributes", np.zeros(triangles.shape[0]))
            out["triangle_attributes"] = np.asarray(attrs, np.float64).reshape(-1, 1)
    if "n" in sw:
        out["neighbors"] = np.ascontiguousarray(obj.neighbors, dtype=np.int32)
    if poly_out:
        out["segments"] = np.ascontiguousarray(segments, dtype=np.int32)
        if "B" not in sw:
            out["segment_markers"] = seg_marks.reshape(-1, 1)
        if "p" in sw:
            for key in ("holes", "regions"):
                if data[key].size:
                    out[key] = data[key].copy()
    if "e" in sw:
        out["edges"] = np.ascontiguousarray(ends, dtype=np.int32)
        if "B" not in sw:
            out["edge_markers"] = emark.reshape(-1, 1)
    _report(sw, obj, data["vertices"].shape[0], out)
    return out


class _View:
    """A result seen with extra segment marks (the -c hull segments)."""

    def __init__(self, obj, edge_segment):
        self._obj = obj
        self.edge_segment = edge_segment

    def __getattr__(self, name):
        return getattr(self._obj, name)
