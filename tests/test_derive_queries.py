"""find_triangle and nearest_vertex (triangulation/derived.py) against brute force, with
points exactly on edges and vertices, outside the hull and at exact distance ties."""
from fractions import Fraction

import numpy as np
import pytest

import pydelaunay
from pydelaunay.predicates import orient2d


def _brute_triangle(tri, x, y):
    p = tri.points
    for t, (a, b, c) in enumerate(tri.triangles):    # in index order: the smallest first
        if all(orient2d(p[u, 0], p[u, 1], p[v, 0], p[v, 1], x, y) >= 0
               for u, v in ((b, c), (c, a), (a, b))):
            return t
    return -1


def _brute_nearest(tri, x, y):
    p = tri.points
    d = [(Fraction(p[i, 0]) - Fraction(x)) ** 2 + (Fraction(p[i, 1]) - Fraction(y)) ** 2
         for i in range(len(p))]
    return min(range(len(p)), key=lambda i: (d[i], i))


def _queries(pts, rng, k):
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = hi - lo
    return np.concatenate([lo - 0.2 * span + rng.random((k, 2)) * 1.4 * span, pts])


@pytest.mark.parametrize("kind", ["random", "grid", "integers"])
def test_find_triangle_and_nearest_vertex_match_brute_force(kind):
    rng = np.random.default_rng(11)
    if kind == "random":
        pts = rng.random((60, 2))
    elif kind == "grid":
        pts = np.array([(x, y) for x in range(6) for y in range(5)], dtype=float)
    else:
        pts = rng.integers(0, 8, size=(40, 2)).astype(float)
    tri = pydelaunay.delaunay(pts).check()
    q = _queries(pts, rng, 150)
    if kind != "random":
        # exactly on edges (midpoints of integer points), at cell centres (4-way ties)
        e = tri.edges
        q = np.concatenate([q, 0.5 * (pts[e[:, 0]] + pts[e[:, 1]]),
                            rng.integers(-1, 8, size=(60, 2)) + 0.5])
    found = tri.find_triangle(q)
    near = tri.nearest_vertex(q)
    for i, (x, y) in enumerate(q):
        assert found[i] == _brute_triangle(tri, x, y), (i, x, y)
        assert near[i] == _brute_nearest(tri, x, y), (i, x, y)
    # the answer does not depend on the order of the queries
    perm = rng.permutation(q.shape[0])
    assert np.array_equal(tri.find_triangle(q[perm]), found[perm])
    assert np.array_equal(tri.nearest_vertex(q[perm]), near[perm])


def test_shapes_low_dimension_and_errors():
    tri = pydelaunay.delaunay([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert tri.find_triangle([0.2, 0.2]).shape == () and int(tri.find_triangle([0.2, 0.2])) == 0
    assert tri.find_triangle(np.zeros((2, 3, 2))).shape == (2, 3)
    assert tri.find_triangle(np.empty((0, 2))).shape == (0,)
    with pytest.raises(ValueError, match="query point 1"):
        tri.find_triangle([[0, 0], [np.nan, 0]])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2\)"):
        tri.nearest_vertex([[0, 0, 0]])
    line = pydelaunay.delaunay([[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [3.0, 3.0]])
    assert line.find_triangle([[1.0, 1.0]]).tolist() == [-1]
    assert line.nearest_vertex([[0.9, 1.2], [2.1, 1.9], [-5, 0]]).tolist() == [1, 1, 0]
    dot = pydelaunay.delaunay([[2.0, 2.0], [2.0, 2.0]])
    assert dot.nearest_vertex([[0.0, 0.0]]).tolist() == [0]


def test_tiny_coordinates_take_the_complete_exact_path():
    # scaling by a power of two changes no predicate: same answers on a grid scaled to 2^-600
    # (outside the range of the fast exact variants), ties on edges, vertices and cocircles
    pts = np.array([(x, y) for x in range(4) for y in range(4)], dtype=float)
    q = np.array([[0.5, 0.0], [1.0, 1.0], [1.5, 1.5], [2.25, 0.75], [-1.0, 0.5]])
    tri = pydelaunay.delaunay(pts)
    small = pydelaunay.delaunay(np.ldexp(pts, -600))
    assert np.array_equal(small.triangles, tri.triangles)
    assert np.array_equal(small.find_triangle(np.ldexp(q, -600)), tri.find_triangle(q))
    assert np.array_equal(small.nearest_vertex(np.ldexp(q, -600)), tri.nearest_vertex(q))
    assert small.voronoi().vertices.shape == tri.voronoi().vertices.shape == (9, 2)
