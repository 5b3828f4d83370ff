"""check() must catch every kind of broken triangulation, and bad input must be refused."""
import numpy as np
import pytest

import pydelaunay
from pydelaunay import CheckError, Triangulation


def fresh(n=60, seed=0):
    return pydelaunay.delaunay(np.random.default_rng(seed).random((n, 2)))


def rebuilt(tri, **changes):
    parts = dict(points=tri.points, triangles=tri.triangles.copy(),
                 neighbors=tri.neighbors.copy(), hull=tri.hull.copy(),
                 vertex_map=tri.vertex_map.copy(), dimension=tri.dimension, stats=tri.stats)
    parts.update(changes)
    return Triangulation(**parts)


def interior_edge(tri):
    for t in range(tri.triangles.shape[0]):
        for k in range(3):
            if tri.neighbors[t, k] >= 0:
                return t, k
    raise AssertionError("no interior edge")


def flipped(tri, t, k):
    """The triangulation with the edge opposite corner k of t flipped (arrays rebuilt)."""
    tr = tri.triangles.copy()
    u = tri.neighbors[t, k]
    a = tr[t, k]
    b, c = tr[t, (k + 1) % 3], tr[t, (k + 2) % 3]
    d = [v for v in tr[u] if v not in (b, c)][0]
    tr[t] = (a, b, d)
    tr[u] = (a, d, c)
    return rebuilt(tri, triangles=tr, neighbors=_neighbors(tr))


def _neighbors(tr):
    where = {}
    for t, tri in enumerate(tr.tolist()):
        for k in range(3):
            where[(tri[(k + 1) % 3], tri[(k + 2) % 3])] = t
    nb = np.full(tr.shape, -1, dtype=np.int32)
    for t, tri in enumerate(tr.tolist()):
        for k in range(3):
            nb[t, k] = where.get((tri[(k + 2) % 3], tri[(k + 1) % 3]), -1)
    return nb


def test_a_valid_triangulation_passes_every_level():
    tri = fresh()
    for level in ("combinatorial", "geometric", "delaunay"):
        assert tri.check(level) is tri
    with pytest.raises(ValueError, match="level must be one of"):
        tri.check("everything")


def test_flipping_a_delaunay_edge_is_caught_only_by_the_delaunay_level():
    tri = fresh()
    # find an interior edge whose flip gives a valid (convex) but non-Delaunay triangulation
    for t in range(tri.triangles.shape[0]):
        for k in range(3):
            if tri.neighbors[t, k] < 0:
                continue
            bad = flipped(tri, t, k)
            try:
                bad.check("geometric")
            except CheckError:
                continue  # the quadrilateral was not convex
            with pytest.raises(CheckError, match="not Delaunay"):
                bad.check()
            return
    raise AssertionError("no flippable edge found")


def test_clockwise_triangle_is_caught():
    tri = fresh()
    tr = tri.triangles.copy()
    tr[5] = tr[5, ::-1]
    with pytest.raises(CheckError):
        rebuilt(tri, triangles=tr, neighbors=_neighbors(tr)).check("geometric")


def test_broken_neighbour_is_caught():
    tri = fresh()
    t, k = interior_edge(tri)
    nb = tri.neighbors.copy()
    nb[t, k] = (nb[t, k] + 1) % tri.triangles.shape[0]
    with pytest.raises(CheckError, match="does not point back"):
        rebuilt(tri, neighbors=nb).check("combinatorial")


def test_index_out_of_range_is_caught():
    tri = fresh()
    tr = tri.triangles.copy()
    tr[0, 0] = 10_000
    with pytest.raises(CheckError, match="out of range"):
        rebuilt(tri, triangles=tr).check("combinatorial")


def test_missing_triangle_is_caught():
    tri = fresh()
    keep = np.ones(tri.triangles.shape[0], dtype=bool)
    keep[len(keep) // 2] = False
    tr = np.ascontiguousarray(tri.triangles[keep])
    with pytest.raises(CheckError):
        rebuilt(tri, triangles=tr, neighbors=_neighbors(tr)).check("combinatorial")


def test_wrong_hull_is_caught():
    tri = fresh()
    with pytest.raises(CheckError):
        rebuilt(tri, hull=tri.hull[::-1].copy()).check("combinatorial")


def test_duplicate_mapping_must_keep_coordinates():
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1], [1, 1]])
    tri.check()
    vm = tri.vertex_map.copy()
    vm[4] = 0
    with pytest.raises(CheckError):
        rebuilt(tri, vertex_map=vm).check("geometric")


def test_point_left_out_is_caught():
    tri = pydelaunay.delaunay([[0, 0], [4, 0], [0, 4], [1, 1]])
    tr = np.array([[0, 1, 2]], dtype=np.int32)
    with pytest.raises(CheckError, match="neither a vertex"):
        rebuilt(tri, triangles=tr, neighbors=np.full((1, 3), -1, np.int32),
                hull=np.array([0, 1, 2], np.int32)).check("combinatorial")


def test_non_convex_hull_is_caught():
    # a valid triangulation of a non-convex quadrilateral: not a triangulation of the hull
    pts = np.array([[0, 0], [4, 0], [1, 1], [0, 4]], dtype=float)
    tr = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)
    bad = Triangulation(pts, tr, _neighbors(tr), np.array([0, 1, 2, 3], np.int32),
                        np.arange(4, dtype=np.int32), 2, {})
    bad.check("combinatorial")
    with pytest.raises(CheckError, match="turns right"):
        bad.check("geometric")


# ------------------------------------------------------------------ input errors

@pytest.mark.parametrize("points, message", [
    ([[0, 0], [1, np.nan], [0, 1]], r"points\[1\] = \(1.0, nan\) is not finite"),
    ([[0, 0], [1, 1], [np.inf, 1]], r"points\[2\] = \(inf, 1.0\) is not finite"),
    (np.zeros((4, 3)), r"shape \(n, 2\).*got shape \(4, 3\)"),
    (np.zeros((2, 5)), r"did you pass the transpose"),
    ([1.0, 2.0], r"a single point must be given as \[\[x, y\]\]"),
    (np.zeros((3, 2, 2)), r"got shape \(3, 2, 2\)"),
    ([[0, 0], [1, 1, 1]], r"rows differ in length"),
    ([["a", "b"], ["c", "d"]], r"got strings"),
    ([[0, 0], [1, None]], r"must contain only numbers; found None"),
    (np.zeros((0, 2)), r"empty: at least one point is required"),
    (np.array([[1 + 1j, 0], [0, 1]]), r"got complex numbers"),
    (np.ma.masked_array(np.zeros((3, 2)), mask=[[0, 0], [1, 0], [0, 0]]), r"masked arrays"),
])
def test_bad_input_is_refused_with_a_clear_message(points, message):
    with pytest.raises(ValueError, match=message):
        pydelaunay.delaunay(points)


def test_lists_and_integer_arrays_are_accepted():
    tri = pydelaunay.delaunay([(0, 0), (3, 0), (0, 3)]).check()
    assert tri.triangles.shape == (1, 3)
    tri = pydelaunay.delaunay(np.array([[0, 0], [3, 0], [0, 3]], dtype=np.int64)).check()
    assert tri.points.dtype == np.float64
