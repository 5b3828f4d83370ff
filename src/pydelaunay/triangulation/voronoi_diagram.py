"""The result objects of ``voronoi()`` (``derived.py``): :class:`Voronoi` (vertices, ridges,
regions, cells) and :class:`CellList`, the box-clipped cells stored as one flat array of
corners, and the parsing of a ``clip`` argument (a box, or a polygon with its bounding box).
"""
from collections.abc import Sequence

import numpy as np

from ..derive import clip as _clip


class CellList(Sequence):
    """The clipped cells of a box clip: ``cells[i]`` is the (k, 2) float64 counter-clockwise
    corner array of input row i, read-only.  Stored flat, so a million cells cost no Python
    objects until asked for: a bounded cell inside the box is its region's Voronoi vertices
    (``vertices[flat[rb[i]:rb[i] + k]]``, gathered on access), the other cells are slices of
    one array of clipped corners.

    Attributes
    ----------
    begin, size : (n,) int64
        Row i's corners are ``xy[begin[i]:begin[i] + size[i]]``.
    xy : (N, 2) float64
        All corners, cell after cell in row order (these three are built on first access).
    """

    def __init__(self, begin, size, xy, region_begin=None, region_flat=None, vertices=None):
        # size[i] < 0: row i is the -size[i] region vertices from flat[region_begin[i]]
        self._parts = (begin, size, xy, region_begin, region_flat, vertices)
        xy.flags.writeable = False
        self._flat = None if region_begin is not None else (begin, size, xy)

    def __len__(self):
        return self._parts[0].shape[0]

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        i = int(i)
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(f"cell index {i} out of range for {len(self)} cells")
        begin, size, xy, region_begin, flat, vertices = self._parts
        k = int(size[i])
        if k >= 0:
            return xy[begin[i]:begin[i] + k]
        cell = vertices[flat[region_begin[i]:region_begin[i] - k]]
        cell.flags.writeable = False
        return cell

    def _expanded(self):
        if self._flat is None:
            begin, size, xy, region_begin, flat, vertices = self._parts
            self._flat = _clip.expand_cells(region_begin, flat, vertices, begin, size, xy)
            self._flat[2].flags.writeable = False
        return self._flat

    begin = property(lambda self: self._expanded()[0])
    size = property(lambda self: self._expanded()[1])
    xy = property(lambda self: self._expanded()[2])

    def areas(self):
        """(n,) float64: the area of every cell (shoelace formula)."""
        begin, size, xy = self._expanded()
        n = len(self)
        cell = np.repeat(np.arange(n), size)
        first = np.repeat(begin, size)
        last = first + np.repeat(size, size) - 1
        idx = np.arange(xy.shape[0])
        nxt = np.where(idx == last, first, idx + 1)
        x, y = xy[:, 0], xy[:, 1]
        cross = x * y[nxt] - x[nxt] * y
        return 0.5 * np.bincount(cell, weights=cross, minlength=n)


class Voronoi:
    """The Voronoi diagram, dual of a Delaunay triangulation, with scipy.spatial's names.

    Attributes
    ----------
    points : (n, 2) float64
        The sites (the triangulation's input rows).
    vertices : (v, 2) float64
        Voronoi vertices: one per face of the Delaunay subdivision, i.e. triangles whose
        corners are exactly cocircular are merged into one vertex (of degree >= 4). Its
        position is the circumcentre of the group's smallest triangle.
    triangle_vertex : (m,) int32
        The Voronoi vertex of each Delaunay triangle.
    ridge_points : (r, 2) int32
        The two sites (i < j) on either side of each ridge (each Delaunay edge that separates
        two Voronoi vertices, or lies on the hull).
    ridge_vertices : (r, 2) int32
        The ridge's Voronoi vertices; a ray (hull edge) is ``[-1, v]``, a whole line (collinear
        input) ``[-1, -1]``.
    ridge_directions : (r, 2) float64
        For a ray the unit direction towards infinity (the outward normal of its hull edge),
        for a line one of its two directions; zeros for a finite ridge.
    point_region : (n,) int32
        The region of each site: ``point_region[i] == vertex_map[i]``, so a merged duplicate
        shares its representative's region (its own entry of ``regions`` is empty).
    regions : list of lists of int
        For each region the Voronoi vertices counter-clockwise around its site, starting
        with -1 for an unbounded region (built on first access).
    cells : CellList or list or None
        With ``clip``: for each input row its clipped cell, a counter-clockwise (k, 2) array
        (empty when the cell misses the clip region, and for a merged duplicate: the
        representative row holds the cell, so the areas add up to the clip area), or where a
        polygon clip splits a cell or puts a hole in it, a list of rings (outer rings
        counter-clockwise, holes clockwise).
    clip : tuple or shapely geometry or None
        The clip region as used.
    """

    furthest_site = False

    def __init__(self, points, vertices, triangle_vertex, ridge_points, ridge_vertices,
                 ridge_directions, point_region, region_begin, region_size, region_flat):
        self.points = points
        self.vertices = vertices
        self.triangle_vertex = triangle_vertex
        self.ridge_points = ridge_points
        self.ridge_vertices = ridge_vertices
        self.ridge_directions = ridge_directions
        self.point_region = point_region
        self._region_parts = (region_begin, region_size, region_flat)
        self.cells = None
        self.clip = None
        self._regions = None

    @property
    def regions(self):
        if self._regions is None:
            begin, size, flat = (a.tolist() for a in self._region_parts)
            self._regions = [flat[b:b + k] for b, k in zip(begin, size)]
        return self._regions

    def cell_areas(self):
        """(n,) float64: the area of each clipped cell (signed areas of all its rings)."""
        if self.cells is None:
            raise ValueError("no cells: call voronoi(clip=...) to clip the diagram")
        if isinstance(self.cells, CellList):
            return self.cells.areas()
        return np.array([_ring_area(c) if isinstance(c, np.ndarray)
                         else sum(_ring_area(r) for r in c) for c in self.cells])

    def __repr__(self):
        return (f"<Voronoi: {self.points.shape[0]} sites, {self.vertices.shape[0]} vertices, "
                f"{self.ridge_points.shape[0]} ridges>")


def _ring_area(ring):
    if ring.shape[0] < 3:
        return 0.0
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _as_box(clip):
    try:
        box = np.array(clip, dtype=np.float64).reshape(4)
    except (TypeError, ValueError):
        return None
    if not np.isfinite(box).all():
        raise ValueError(f"clip box {tuple(clip)} must be finite")
    if not (box[0] < box[2] and box[1] < box[3]):
        raise ValueError(f"clip box (xmin, ymin, xmax, ymax) = {tuple(box.tolist())} needs "
                         "xmin < xmax and ymin < ymax")
    return box


def clip_region(clip):
    """``(box, geometry)`` of a ``clip`` argument: a box ``(xmin, ymin, xmax, ymax)``
    (geometry None), or a polygon (shapely, rings or a ``Mesh``) with its bounding box;
    ``(None, None)`` for no clip."""
    if clip is None:
        return None, None
    box = _as_box(clip) if not hasattr(clip, "triangles") else None
    if box is not None:
        return box, None
    from ..derive.clip_polygon import as_geometry
    geometry = as_geometry(clip)
    return np.array(geometry.bounds, dtype=np.float64), geometry


def attach_cells(diagram, cells, box, geometry):
    """Give ``diagram`` its ``cells`` (the box-clipped cells: a ``CellList`` or its (begin,
    size, xy) arrays, clipped once more to ``geometry`` when there is one) and ``clip``;
    returns it."""
    cells = cells if isinstance(cells, CellList) else CellList(*cells)
    if geometry is None:
        diagram.cells = cells
        diagram.clip = tuple(box.tolist())
    else:
        from ..derive.clip_polygon import clip_cells
        diagram.cells = clip_cells(cells.begin, cells.size, cells.xy, geometry)
        diagram.clip = geometry
    return diagram
