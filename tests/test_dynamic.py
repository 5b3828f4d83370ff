"""Triangulation.insert / remove (issue 3, item 4): after every operation check() passes and the
result equals a fresh delaunay() of the same points (triangle sets over coordinates, hull,
vertex_map); the ties of degenerate inputs are broken by the builder's perturbation, so there
too the result must be the rebuild's."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pydelaunay


def triangle_set(tri):
    p = tri.points
    return {tuple(sorted(map(tuple, p[t]))) for t in tri.triangles.tolist()}


def assert_rebuild(tri):
    tri.check()
    fresh = pydelaunay.delaunay(tri.points)
    assert tri.dimension == fresh.dimension
    assert np.array_equal(tri.vertex_map, fresh.vertex_map)
    assert np.array_equal(tri.hull, fresh.hull)
    assert triangle_set(tri) == triangle_set(fresh)
    assert np.array_equal(tri.edges, fresh.edges)


def vertices(tri):
    vm = tri.vertex_map
    return np.nonzero(vm == np.arange(vm.size))[0]


def assert_map(old_points, tri, newid):
    kept = newid >= 0
    assert np.array_equal(np.sort(newid[kept]), np.arange(tri.points.shape[0]))
    assert np.array_equal(tri.points[newid[kept]], old_points[kept])


def test_insert_inside_and_outside_the_hull():
    rng = np.random.default_rng(0)
    tri = pydelaunay.delaunay(rng.random((300, 2)))
    rows = tri.insert(rng.random((60, 2)))
    assert np.array_equal(rows, np.arange(300, 360))
    assert_rebuild(tri)
    hull_before = tri.hull.size
    tri.insert([[3.0, 3.0], [-2.0, 0.5], [0.5, -4.0]])       # the hull grows
    assert_rebuild(tri)
    assert {360, 361, 362} <= set(tri.hull.tolist()) and tri.hull.size <= hull_before + 3
    assert tri.stats["insert_calls"] == 2 and tri.stats["inserted_points"] == 63


def test_insert_duplicates_are_merged_to_the_smallest_row():
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1], [0, 0]])
    # a copy of a vertex, a copy of the merged row 4, and two equal new points
    tri.insert([[1, 1], [0, 0], [0.25, 0.5], [0.25, 0.5], [2, 2], [0.25, 0.5]])
    assert_rebuild(tri)
    assert tri.vertex_map.tolist() == [0, 1, 2, 3, 0, 3, 0, 7, 7, 9, 7]
    assert tri.stats["insert_duplicates"] == 4


def test_insert_into_low_dimensional_triangulations():
    tri = pydelaunay.delaunay([[0, 0], [1, 1], [2, 2]])
    assert tri.dimension == 1
    tri.insert([[3, 3], [1, 1]])
    assert tri.dimension == 1
    assert_rebuild(tri)
    tri.insert([[0, 1]])
    assert tri.dimension == 2
    assert_rebuild(tri)
    one = pydelaunay.delaunay([[5, 5]])
    one.insert([[5, 5]])
    assert one.dimension == 0
    one.insert([[6, 5], [5, 6]])
    assert_rebuild(one)


def test_remove_interior_and_hull_vertices():
    rng = np.random.default_rng(1)
    tri = pydelaunay.delaunay(rng.random((400, 2)))
    old = tri.points.copy()
    hull = tri.hull.copy()
    interior = np.setdiff1d(np.arange(400), hull)[:30]
    newid = tri.remove(np.concatenate([hull[::2], interior]))
    assert_map(old, tri, newid)
    assert_rebuild(tri)
    assert tri.stats["remove_hull_vertices"] == hull[::2].size
    assert tri.stats["removed_vertices"] == hull[::2].size + 30


def test_remove_fills_holes_from_the_end():
    tri = pydelaunay.delaunay(np.random.default_rng(2).random((10, 2)))
    newid = tri.remove([1, 8])
    assert newid.tolist() == [0, -1, 2, 3, 4, 5, 6, 7, -1, 1]


def test_remove_after_insert_uses_kept_arrays():
    rng = np.random.default_rng(3)
    tri = pydelaunay.delaunay(rng.random((200, 2)))
    for _ in range(3):
        tri.insert(rng.random((40, 2)))
        old = tri.points.copy()
        newid = tri.remove(rng.choice(tri.points.shape[0], 50, replace=False))
        assert_map(old, tri, newid)
        assert_rebuild(tri)


def test_remove_on_degenerate_links():
    # the centre's link is a square with the centre on both diagonals (no strict ear)
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [-1, 0], [0, -1]])
    tri.remove([0])
    assert_rebuild(tri)
    # a grid: every link is cocircular or collinear
    g = np.mgrid[0:7, 0:7].reshape(2, -1).T.astype(float)
    tri = pydelaunay.delaunay(g)
    tri.remove([24, 0, 3, 10, 45])            # centre, corner, side points, interior
    assert_rebuild(tri)
    # collinear hull points: removing one between two keeps the others on the hull
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [2, 0], [3, 0], [1.5, 2]])
    tri.remove([2])
    assert_rebuild(tri)
    assert sorted(tri.hull.tolist()) == [0, 1, 2, 3]


def test_remove_until_collinear_or_single():
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [2, 0], [1, 1], [1, 2]])
    tri.remove([3])
    assert tri.dimension == 2
    newid = tri.remove([3])                   # the old row 4, now row 3
    assert newid.tolist() == [0, 1, 2, -1]
    assert tri.dimension == 1
    assert_rebuild(tri)
    tri.remove([0, 2])
    assert tri.dimension == 0 and tri.points.tolist() == [[1.0, 0.0]]
    assert_rebuild(tri)


def test_remove_vertex_with_duplicates():
    pts = np.array([[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.5], [0.5, 0.5], [0, 0], [0.5, 0.5]])
    tri = pydelaunay.delaunay(pts)
    newid = tri.remove([4])                  # takes rows 5 and 7 with it
    assert newid.tolist() == [0, 1, 2, 3, -1, -1, 4, -1]
    assert_rebuild(tri)
    tri = pydelaunay.delaunay(pts)
    newid = tri.remove([1])                  # row 7 fills row 1; its vertex is row 4
    assert_rebuild(tri)
    assert tri.vertex_map.tolist() == [0, 1, 2, 3, 1, 1, 0]


def test_extreme_magnitudes_use_the_exact_predicates():
    rng = np.random.default_rng(4)
    for scale in (1e-300, 1e300):
        g = rng.integers(0, 5, (40, 2)) * scale
        tri = pydelaunay.delaunay(g)
        tri.insert(rng.integers(0, 5, (15, 2)) * scale + scale / 2)
        assert_rebuild(tri)
        tri.remove(vertices(tri)[::3])
        assert_rebuild(tri)


def test_errors():
    tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1], [0, 0]])
    with pytest.raises(ValueError, match=r"points\[1\]"):
        tri.insert([[0.5, 0.5], [np.nan, 0.0]])
    with pytest.raises(ValueError, match="shape"):
        tri.insert([1.0, 2.0, 3.0])
    with pytest.raises(IndexError, match="out of range"):
        tri.remove([1, 5])
    with pytest.raises(IndexError, match="out of range"):
        tri.remove([-1])
    with pytest.raises(ValueError, match="more than once"):
        tri.remove([2, 2])
    with pytest.raises(ValueError, match="row 4 is a duplicate merged into row 0"):
        tri.remove([4])
    with pytest.raises(ValueError, match="integer"):
        tri.remove([1.0])
    with pytest.raises(ValueError, match="every point"):
        tri.remove([0, 1, 2, 3])
    with pytest.raises(ValueError, match="1-D"):
        tri.remove([[0, 1]])
    # nothing changed by the failed calls
    assert tri.points.shape == (5, 2)
    assert_rebuild(tri)
    assert tri.remove([]).tolist() == [0, 1, 2, 3, 4]


def _points(kind, data):
    k = data.draw(st.integers(1, 7))
    ints = data.draw(st.lists(st.integers(0, 3), min_size=2 * k, max_size=2 * k))
    a = np.array(ints, dtype=float).reshape(k, 2)
    if kind == "collinear":
        return np.column_stack([a[:, 0], 2 * a[:, 0] + 1])
    if kind == "random":
        return a + np.random.default_rng(ints).random((k, 2)) * 0.9
    return a                                   # grid points, duplicates likely


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_random_sequences(data):
    kind = data.draw(st.sampled_from(["grid", "collinear", "random"]))
    tri = pydelaunay.delaunay(_points(kind, data))
    for _ in range(data.draw(st.integers(1, 5))):
        reps = vertices(tri)
        if reps.size > 1 and data.draw(st.booleans()):
            k = data.draw(st.integers(1, reps.size - 1))
            old = tri.points.copy()
            newid = tri.remove(data.draw(st.permutations(reps.tolist()))[:k])
            assert_map(old, tri, newid)
        else:
            tri.insert(_points(data.draw(st.sampled_from(["grid", "collinear", "random"])),
                               data))
        assert_rebuild(tri)
