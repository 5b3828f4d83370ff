"""build/lifting.py: the lower hull of the lifted points on coplanar lifted inputs (cocircular
points), in any insertion order, and its counters; the hand-over's filter against exact
signs and the kernel without it."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
import pydelaunay
from brute import brute_delaunay, triangle_set
from pydelaunay.build import lifting, lifting_filter
from pydelaunay.build.flip import public_arrays
from pydelaunay.mesh.topology import GHOST


def circle(r):
    """Every integer point of the circle of radius ``r`` (they lift to one plane), its
    centre and three points inside."""
    ring = sorted({(sx * x, sy * y) for x in range(r + 1) for y in [math.isqrt(r * r - x * x)]
                   if x * x + y * y == r * r for sx in (-1, 1) for sy in (-1, 1)})
    return np.array(ring + [(0, 0), (3, 1), (-7, 2), (2, -9)], dtype=float)


def hull_triangles(pts, perm):
    """The triangle set of ``lower_hull`` with the points inserted in the order ``perm``."""
    status, tv, tn, ntri, _ = lifting.lower_hull(np.ascontiguousarray(pts[perm]))
    assert status == 0
    triangles, _, hull = public_arrays(tv, tn, ntri, perm.astype(np.int32))
    return triangle_set(triangles), sorted(hull.tolist())


def test_circle_lifts_to_one_plane():
    for r, size in ((25, 20), (65, 36)):
        pts = circle(r)
        assert len(pts) == size + 4 and np.all((pts[:-4] ** 2).sum(axis=1) == r * r)
        tri = pydelaunay.delaunay(pts, algorithm="lifting").check()
        assert triangle_set(tri.triangles) == triangle_set(pydelaunay.delaunay(pts).triangles)
    assert triangle_set(tri.triangles) != set()
    small = circle(25)
    assert triangle_set(pydelaunay.delaunay(small, algorithm="lifting").triangles) == \
        brute_delaunay(small)


@pytest.mark.parametrize("family", ["circle", "grid", "hull_lines"])
def test_any_insertion_order_gives_the_same_hull(family):
    rng = np.random.default_rng(3)
    grid = np.array([(i, j) for i in range(6) for j in range(6)], dtype=float)
    line = np.column_stack([np.arange(12.0), np.zeros(12)])
    pts = {"circle": circle(65), "grid": grid,
           # points on hull edge lines, inside and beyond the ends of the first edges made
           "hull_lines": np.concatenate([line, line[::3] + [0.0, 4.0], [[5.5, 2.0]]])}[family]
    # the default algorithm is the oracle (itself tested against brute force elsewhere)
    ref = pydelaunay.delaunay(pts)
    want = triangle_set(ref.triangles)
    hull = None
    for _ in range(6):
        got, h = hull_triangles(pts, rng.permutation(len(pts)))
        assert got == want
        assert hull is None or h == hull
        hull = h
    assert hull == sorted(ref.hull.tolist())


def test_counters_are_consistent():
    pts = np.random.default_rng(8).random((2000, 2))
    tri = pydelaunay.delaunay(pts, algorithm="lifting")
    s = tri.stats
    m = len(pts)
    assert s["triangles_created"] == s["facets_created"] + s["vertical_facets_created"]
    # what is left: 2 (m + 1) - 4 facets, of which one vertical facet per hull edge
    assert s["triangles_created"] - s["triangles_destroyed"] == 2 * m - 2
    assert len(tri.triangles) == 2 * m - 2 - len(tri.hull)
    # each insertion deletes at least one facet and makes two more than it deletes
    assert s["triangles_destroyed"] >= m - 3
    assert s["triangles_created"] == 4 + s["triangles_destroyed"] + 2 * (m - 3)
    # a point is handed on only by tests that see a facet, and each test is a predicate call
    assert 0 < s["conflict_updates"] <= s["conflict_tests"]
    assert s["conflict_tests"] <= s["incircle_calls"] + s["orient2d_calls"]
    assert s["flips"] == 0
    # Clarkson-Shor: O(log n) handovers per point in expectation (about 2 ln n here)
    assert s["conflict_updates"] < 4 * m * np.log(m)


def test_duplicates_and_low_dimensions():
    grid = np.array([(i, j) for i in range(5) for j in range(4)], dtype=float)
    pts = np.concatenate([grid, grid[::2], grid[3:4]])
    tri = pydelaunay.delaunay(pts, algorithm="lifting").check()
    ref = pydelaunay.delaunay(pts)
    assert np.array_equal(tri.vertex_map, ref.vertex_map)
    assert tri.stats["duplicates"] == len(pts) - len(grid)
    assert triangle_set(tri.triangles) == triangle_set(ref.triangles)
    line = pydelaunay.delaunay([[0.0, 1.0], [2.0, 3.0], [1.0, 2.0], [1.0, 2.0]],
                               algorithm="lifting")
    assert line.dimension == 1 and line.stats["duplicates"] == 1


# --- the hand-over's filter (lifting_filter.planes / plane_sees) ------------------------------

SMALLEST = 2.0 ** -180
wide = st.one_of(st.just(0.0), st.just(1.0), st.floats(min_value=SMALLEST, max_value=1e300),
                 st.floats(min_value=-1e300, max_value=-SMALLEST))


def plane_answer(a, b, p, q):
    """The filter's answer for the new facet ``(a, b, p)`` (``None`` for the ghost) and ``q``."""
    pts = np.array([a if a is not None else (0.0, 0.0), b if b is not None else (0.0, 0.0)])
    bd_a = np.array([0 if a is not None else GHOST], dtype=np.int32)
    bd_b = np.array([1 if b is not None else GHOST], dtype=np.int32)
    plane = np.full(6, np.nan)
    lifting_filter.planes(pts, bd_a, bd_b, 1, p[0], p[1], plane)
    cdx = q[0] - p[0]
    cdy = q[1] - p[1]
    return lifting_filter.plane_sees(plane, 0, cdx, cdy, cdx * cdx + cdy * cdy)


def check_answer(a, b, p, q):
    """The filter answers only with the exact predicate's sign (incircle(a, b, p, q) > 0 for a
    lower facet, orient2d of the hull edge and q > 0 for a vertical one), never on a zero.
    Returns whether it answered."""
    r = plane_answer(a, b, p, q)
    if a is None:
        exact = naive.orient2d_sign(*b, *p, *q)           # the hull edge b -> p
    elif b is None:
        exact = naive.orient2d_sign(*p, *a, *q)           # the hull edge p -> a
    else:
        exact = naive.incircle_sign(*a, *b, *p, *q)
    if r < 0:
        return False
    assert exact != 0 and (r & 1) == (exact > 0)
    vertical = a is None or b is None
    if vertical or naive.orient2d_sign(*a, *b, *p) != 0:
        assert (r >> 1) == vertical                        # the kind the counters see
    return True


@settings(max_examples=60, deadline=None)
@given(st.lists(wide, min_size=8, max_size=8), st.sampled_from(["lower", "ghost a", "ghost b"]))
def test_plane_filter_answers_only_with_the_exact_sign(c, kind):
    a, b, p, q = (c[0], c[1]), (c[2], c[3]), (c[4], c[5]), (c[6], c[7])
    check_answer(None if kind == "ghost a" else a, None if kind == "ghost b" else b, p, q)


def test_plane_filter_on_near_degenerate_and_exact_ties():
    rng = np.random.default_rng(4)
    answered = 0
    for scale in (SMALLEST * 2.0 ** 10, 1.0, 2.0 ** 200):
        # rounded points of one circle: incircle within a few ulps of zero
        th = rng.random((150, 4)) * 2 * np.pi
        for row in th:
            a, b, p, q = [(float(np.cos(t) * scale), float(np.sin(t) * scale)) for t in row]
            answered += check_answer(a, b, p, q)
            # q on the line of the edge, inside or beyond it: orient2d is zero or tiny
            m = (float(p[0] + 0.5 * (a[0] - p[0])), float(p[1] + 0.5 * (a[1] - p[1])))
            check_answer(a, None, p, m)
            check_answer(None, a, p, m)
    # exact ties: cocircular integer points, q on the edge's line
    ring = circle(25)[:20]
    for i in range(0, 16, 3):
        a, b, p, q = (tuple(ring[i + k]) for k in range(4))
        assert not check_answer(a, b, p, q)
    assert not check_answer((4.0, 2.0), None, (0.0, 0.0), (2.0, 1.0))
    assert not check_answer(None, (4.0, 2.0), (0.0, 0.0), (8.0, 4.0))
    # and it is a filter: it answers the clear cases
    assert answered > 0
    pts = np.random.default_rng(5).random((400, 2))
    assert sum(check_answer(*map(tuple, pts[4 * i:4 * i + 4])) for i in range(100)) >= 95


@pytest.mark.parametrize("family", ["uniform", "circle", "grid"])
def test_filtered_kernel_matches_the_full_predicates(family, monkeypatch):
    """hull_ordinary (the filter) and hull_any (the predicates on every test) build the same
    arrays with the same call counts; the filter only saves exact fallbacks."""
    rng = np.random.default_rng(6)
    pts = {"uniform": rng.random((3000, 2)),
           "circle": circle(65),
           "grid": np.array([(i, j) for i in range(30) for j in range(20)], dtype=float)}[family]
    spts = np.ascontiguousarray(pts[rng.permutation(len(pts))])
    s1, tv1, tn1, n1, c1 = lifting.lower_hull(spts)
    monkeypatch.setattr(lifting, "points_are_ordinary", lambda p: False)
    s2, tv2, tn2, n2, c2 = lifting.lower_hull(spts)
    assert s1 == s2 == 0 and n1 == n2
    real = np.arange(4 * n1) % 4 != 3                     # corner 3: the kernel's scratch
    assert np.array_equal(tv1[:4 * n1][real], tv2[:4 * n2][real])
    assert np.array_equal(tn1[:4 * n1][real], tn2[:4 * n2][real])
    exact = [lifting.STAT_NAMES.index(k) for k in ("orient2d_exact", "incircle_exact")]
    others = [i for i in range(len(c1)) if i not in exact]
    assert np.array_equal(c1[others], c2[others])
    assert np.all(c1[exact] <= c2[exact])
    if family == "grid":
        assert c2[exact[1]] > 0                            # ties were met
