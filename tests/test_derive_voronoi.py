"""Voronoi diagrams and their clipped cells (triangulation/derived.py, derive/) against
scipy.spatial.Voronoi, the definition (equidistant vertices, cells containing their sites)
and area bookkeeping."""
from types import SimpleNamespace

import numpy as np
import pytest

import pydelaunay
from pydelaunay.predicates import orient2d


def _random(n, seed):
    return np.random.default_rng(seed).random((n, 2))


def _contains(cell, x, y):
    """Closed containment of (x, y) in a counter-clockwise convex polygon, exactly."""
    k = cell.shape[0]
    return all(orient2d(cell[i, 0], cell[i, 1], cell[(i + 1) % k, 0], cell[(i + 1) % k, 1],
                        x, y) >= 0.0 for i in range(k))


def _check_cells(vor, pts, box):
    areas = vor.cell_areas()
    assert areas.sum() == pytest.approx((box[2] - box[0]) * (box[3] - box[1]), rel=1e-12)
    assert np.all(areas >= 0.0)
    for i, cell in enumerate(vor.cells):
        x, y = pts[i]
        if box[0] < x < box[2] and box[1] < y < box[3] and vor.point_region[i] == i:
            assert cell.shape[0] >= 3 and _contains(cell, x, y), i


@pytest.mark.parametrize("seed", range(3))
def test_vertices_equidistant_and_ridges_match_scipy(seed):
    from scipy.spatial import Voronoi as ScipyVoronoi
    pts = _random(80, seed)
    tri = pydelaunay.delaunay(pts).check()
    vor = tri.voronoi()
    # every Voronoi vertex is equidistant from the corners of its triangles
    d = np.linalg.norm(pts[tri.triangles] - vor.vertices[vor.triangle_vertex][:, None], axis=2)
    assert np.allclose(d, d[:, :1], rtol=1e-9)
    ref = ScipyVoronoi(pts)
    ours = {tuple(r) for r in vor.ridge_points.tolist()}
    theirs = {tuple(sorted(r)) for r in ref.ridge_points.tolist()}
    assert ours == theirs
    # finite ridge ends agree; rays point away from the hull
    theirs = {tuple(sorted(rp)): rv for rp, rv in zip(ref.ridge_points.tolist(),
                                                       ref.ridge_vertices)}
    for rp, rv, rd in zip(vor.ridge_points.tolist(), vor.ridge_vertices, vor.ridge_directions):
        tv = theirs[tuple(rp)]
        assert (rv[0] == -1) == (-1 in tv)
        ends = sorted(map(tuple, np.round(vor.vertices[[v for v in rv if v >= 0]], 9)))
        assert ends == sorted(map(tuple, np.round(ref.vertices[[v for v in tv if v >= 0]], 9)))
        if rv[0] == -1:
            mid = pts[rp].mean(axis=0)
            assert np.dot(rd, mid - pts.mean(axis=0)) > 0 and np.isclose(np.hypot(*rd), 1)
    # regions: the same vertices, counter-clockwise, -1 exactly for hull points
    hull = set(tri.hull.tolist())
    for i in range(len(pts)):
        reg = vor.regions[vor.point_region[i]]
        assert (-1 in reg) == (i in hull) and (reg[0] == -1 or -1 not in reg)
        mine = vor.vertices[[v for v in reg if v >= 0]]
        other = ref.vertices[[v for v in ref.regions[ref.point_region[i]] if v >= 0]]
        assert sorted(map(tuple, np.round(mine, 9))) == sorted(map(tuple, np.round(other, 9)))
        if -1 not in reg:
            assert _area(mine) > 0


def _area(ring):
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def test_cocircular_grid_merges_vertices():
    # a 5 x 5 grid: every square's four corners are cocircular, so the Voronoi diagram has one
    # vertex of degree 4 per square and no ridge across a square's diagonal
    g = np.arange(5.0)
    pts = np.array([(x, y) for x in g for y in g])
    vor = pydelaunay.delaunay(pts).voronoi()
    assert vor.vertices.shape[0] == 16
    assert sorted(map(tuple, vor.vertices.tolist())) == [(x + .5, y + .5) for x in range(4)
                                                        for y in range(4)]
    d = pts[vor.ridge_points[:, 1]] - pts[vor.ridge_points[:, 0]]
    assert vor.ridge_points.shape[0] == 40 and np.all(np.hypot(*d.T) == 1.0)
    assert sum(v == -1 for r in vor.ridge_vertices for v in r) == 16
    centre = 2 * 5 + 2
    assert sorted(vor.regions[centre]) == sorted(set(vor.regions[centre])) and \
        len(vor.regions[centre]) == 4


@pytest.mark.parametrize("seed", range(3))
def test_box_cells_add_up_and_contain_their_sites(seed):
    pts = _random(300, seed)
    tri = pydelaunay.delaunay(pts)
    for box in [(0.0, 0.0, 1.0, 1.0), (-1.0, -0.5, 2.0, 3.0), (0.2, 0.3, 0.7, 0.6)]:
        vor = tri.voronoi(clip=box)
        assert vor.clip == box and len(vor.cells) == len(pts)
        _check_cells(vor, pts, box)


def test_box_cells_on_hard_hulls():
    # three points (three unbounded cells), a thin sliver hull, collinear hull points
    cases = [np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.01]]),
             np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [1.5, 1e-6]]),
             np.array([[x, y] for x in range(4) for y in range(3)], dtype=float)]
    for pts in cases:
        tri = pydelaunay.delaunay(pts)
        lo, hi = pts.min(axis=0) - 2, pts.max(axis=0) + 2
        box = (lo[0], lo[1], hi[0], hi[1])
        _check_cells(tri.voronoi(clip=box), pts, box)


def test_duplicates_and_low_dimension():
    pts = np.array([[0.1, 0.1], [0.9, 0.2], [0.5, 0.8], [0.1, 0.1], [0.4, 0.4]])
    vor = pydelaunay.delaunay(pts).voronoi(clip=(0, 0, 1, 1))
    assert vor.point_region[3] == 0 and vor.regions[3] == [] and vor.cells[3].shape == (0, 2)
    _check_cells(vor, pts, (0, 0, 1, 1))
    line = np.array([[0.0, 0.0], [0.3, 0.3], [0.3, 0.3], [1.0, 1.0]])
    tri = pydelaunay.delaunay(line)
    assert tri.dimension == 1
    vor = tri.voronoi(clip=(-1, -1, 2, 2))
    assert vor.ridge_points.tolist() == [[0, 1], [1, 3]]
    assert np.all(vor.ridge_vertices == -1)
    # slabs of the box [-1, 2]^2 cut by x + y = 0.3 and x + y = 1.3: two corner triangles
    assert np.allclose(vor.cell_areas(), [2.3 ** 2 / 2, 9 - 2.3 ** 2 / 2 - 2.7 ** 2 / 2, 0.0,
                                          2.7 ** 2 / 2])
    _check_cells(vor, line, (-1, -1, 2, 2))
    one = pydelaunay.delaunay([[0.5, 0.5], [0.5, 0.5]]).voronoi(clip=(0, 0, 1, 1))
    assert one.cell_areas().tolist() == [1.0, 0.0]


def test_polygon_clip_with_hole():
    shapely = pytest.importorskip("shapely")
    pts = _random(200, 7) * 4
    tri = pydelaunay.delaunay(pts)
    outer = [(0, 0), (4, 0), (4, 4), (2, 3), (0, 4)]
    hole = [(1, 1), (1.5, 1), (1.5, 1.5), (1, 1.5)]
    poly = shapely.Polygon(outer, [hole])
    for clip in (poly, [np.array(outer), np.array(hole)]):
        vor = tri.voronoi(clip=clip)
        assert vor.cell_areas().sum() == pytest.approx(poly.area, rel=1e-9)
        for i, cell in enumerate(vor.cells):
            rings = [cell] if isinstance(cell, np.ndarray) else cell
            if poly.contains(shapely.Point(pts[i])):
                assert any(shapely.Polygon(r).buffer(1e-12).contains(shapely.Point(pts[i]))
                           for r in rings if r.shape[0] >= 3 and _area(r) > 0)
    # a Mesh-like domain (points and triangles): the union of its triangles
    domain = SimpleNamespace(points=np.array(outer, dtype=float),
                             triangles=np.array([[0, 1, 3], [1, 2, 3], [0, 3, 4]]))
    vor = tri.voronoi(clip=domain)
    assert vor.cell_areas().sum() == pytest.approx(14.0, rel=1e-9)


def test_errors():
    tri = pydelaunay.delaunay(_random(10, 1))
    with pytest.raises(ValueError, match="xmin < xmax"):
        tri.voronoi(clip=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="finite"):
        tri.voronoi(clip=(0, 0, np.nan, 1))
    # a constrained Mesh refuses (built without running the constrained kernels)
    mesh = object.__new__(pydelaunay.Mesh)
    mesh.segments = np.zeros((0, 2), dtype=np.int32)
    with pytest.raises(TypeError, match="constrained Mesh"):
        mesh.voronoi()
