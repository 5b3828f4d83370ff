"""pydelaunay.triangulate: constrained Delaunay triangulation of hand-made tricky PSLGs,
against check(), exact oracles, Triangle (where the CDT is unique) and hypothesis."""
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay
from pydelaunay import CheckError, DomainWarning
from pydelaunay.io import pslg_from_rings
from brute import triangle_set
from naive import incircle_sign, orient2d_sign


def area(mesh):
    p = mesh.points[mesh.triangles]
    u = p[:, 1] - p[:, 0]
    v = p[:, 2] - p[:, 0]
    return float(np.sum(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / 2)


def ring_segments(start, count):
    i = np.arange(count)
    return np.column_stack([start + i, start + (i + 1) % count])


def square(x0, y0, size):
    return [[x0, y0], [x0 + size, y0], [x0 + size, y0 + size], [x0, y0 + size]]


def constrained_oracle(mesh):
    """Independent of check(): every unconstrained interior edge is locally Delaunay by
    Fraction arithmetic, and every triangle is counter-clockwise."""
    p, tri, nb, es = mesh.points, mesh.triangles, mesh.neighbors, mesh.edge_segment
    for t in range(tri.shape[0]):
        a, b, c = (p[v] for v in tri[t])
        assert orient2d_sign(*a, *b, *c) > 0
        for k in range(3):
            u = nb[t, k]
            if u < 0 or es[t, k] >= 0:
                continue
            d = p[[v for v in tri[u] if v not in (tri[t, (k + 1) % 3], tri[t, (k + 2) % 3])][0]]
            assert incircle_sign(*a, *b, *c, *d) <= 0


def edge_set(mesh):
    e = np.concatenate([mesh.triangles[:, [0, 1]], mesh.triangles[:, [1, 2]],
                        mesh.triangles[:, [2, 0]]])
    return {tuple(sorted(r)) for r in e.tolist()}


def test_square_with_hole():
    rng = np.random.default_rng(1)
    v = np.concatenate([square(0, 0, 4), square(1, 1, 2), rng.random((60, 2)) * 4])
    segs = np.concatenate([ring_segments(0, 4), ring_segments(4, 4)])
    mesh = pydelaunay.triangulate(v, segs, holes=[[2, 2]]).check()
    constrained_oracle(mesh)
    assert area(mesh) == pytest.approx(16 - 4)
    centroids = mesh.points[mesh.triangles].mean(axis=1)
    assert not np.any(np.all((centroids > 1) & (centroids < 3), axis=1))
    # every segment is there, whole (nothing crosses)
    assert {tuple(sorted(s)) for s in mesh.segments.tolist()} == \
        {tuple(sorted(s)) for s in segs.tolist()}
    assert np.all(mesh.segment_markers == 1)
    assert mesh.boundary.shape[0] == 8


def test_segments_are_edges_and_match_triangle_package():
    triangle = pytest.importorskip("triangle")
    rng = np.random.default_rng(5)
    pts = rng.random((400, 2))
    # non-crossing segments: edges of the triangulation of a subset
    sub = pydelaunay.delaunay(pts[:150])
    edges = sub.edges[rng.choice(len(sub.edges), 120, replace=False)]
    mesh = pydelaunay.triangulate(pts, edges, convex_hull=True).check()
    constrained_oracle(mesh)
    assert mesh.steiner.size == 0
    ref = triangle.triangulate({"vertices": pts, "segments": edges}, "pcQ")
    assert triangle_set(mesh.triangles) == triangle_set(ref["triangles"])
    assert {tuple(sorted(e)) for e in edges.tolist()} <= edge_set(mesh)


def test_closed_polygon_matches_triangle_without_convex_hull():
    triangle = pytest.importorskip("triangle")
    rng = np.random.default_rng(2)
    n = 300
    ang = np.sort(rng.random(n)) * 2 * np.pi
    r = 1 + 0.2 * rng.random(n)
    v = np.column_stack([r * np.cos(ang), r * np.sin(ang)])
    segs = ring_segments(0, n)
    mesh = pydelaunay.triangulate(v, segs).check()
    ref = triangle.triangulate({"vertices": v, "segments": segs}, "pQ")
    assert triangle_set(mesh.triangles) == triangle_set(ref["triangles"])
    assert mesh.triangles.shape[0] == n - 2


def test_crossing_star_gets_intersection_vertices():
    ang = np.arange(10) * (2 * np.pi / 10)
    star = np.column_stack([np.cos(ang), np.sin(ang)])
    segs = [[i, (i + 3) % 10] for i in range(10)]
    mesh = pydelaunay.triangulate(star, segs, convex_hull=True).check()
    constrained_oracle(mesh)
    # the {10/3} star: each chord crosses four others, 20 crossings in all
    assert mesh.steiner.size == 20 and mesh.points.shape[0] == 30
    assert mesh.stats["intersection_vertices"] == 20
    assert np.all(mesh.intersections >= 0)
    # each chord is split into five pieces
    assert np.all(np.bincount(mesh.segment_origin) == 5)
    for v, (s1, s2) in zip(mesh.steiner, mesh.intersections):
        for s in (s1, s2):
            a, b = star[segs[s][0]], star[segs[s][1]]
            p = mesh.points[v]
            dist = abs((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))
            assert dist < 1e-15
    # without convex_hull the concave notches between the star's points are removed
    inner = pydelaunay.triangulate(star, segs).check()
    assert inner.triangles.shape[0] < mesh.triangles.shape[0]
    assert area(inner) < area(mesh)


def test_segment_through_vertices_is_split_there():
    v = np.array([[0, 0], [1, 1], [2, 2], [3, 3], [4, 4], [0, 4], [4, 0]], dtype=float)
    mesh = pydelaunay.triangulate(v, [[0, 4]], convex_hull=True).check()
    assert sorted(map(tuple, np.sort(mesh.segments, axis=1).tolist())) == \
        [(0, 1), (1, 2), (2, 3), (3, 4)]
    assert mesh.stats["vertices_on_segments"] == 3
    assert mesh.steiner.size == 0


def test_duplicate_and_overlapping_segments():
    v = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [1.5, 1], [1.5, -1]], dtype=float)
    segs = [[0, 2], [1, 3], [2, 0], [0, 2], [4, 5]]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = pydelaunay.triangulate(v, segs, convex_hull=True).check()
    assert mesh.duplicate_segments.tolist() == [2, 3]
    # 0-2 splits at 1; 1-3 splits at 2 and overlaps 1-2; 4-5 crosses the line at (1.5, 0)
    pieces = {tuple(sorted(s)) for s in mesh.segments.tolist()}
    x = int(mesh.steiner[0])
    assert mesh.points[x].tolist() == [1.5, 0.0]
    assert pieces == {(0, 1), (1, x), (2, x), (2, 3), (4, x), (5, x)}
    assert mesh.stats["overlapping_pieces"] >= 1


def test_nested_holes_and_island_in_lake_with_seeds():
    v = np.array(square(0, 0, 10) + square(2, 2, 6) + square(4, 4, 2), dtype=float)
    segs = np.concatenate([ring_segments(0, 4), ring_segments(4, 4), ring_segments(8, 4)])
    mesh = pydelaunay.triangulate(v, segs, holes=[[3, 3]]).check()
    assert area(mesh) == pytest.approx(100 - 36 + 4)
    # the same domain by even-odd filling, no seeds
    rings = pslg_from_rings([square(0, 0, 10), square(2, 2, 6), square(4, 4, 2)])
    even = pydelaunay.triangulate(rings).check()
    assert area(even) == pytest.approx(100 - 36 + 4)
    assert even.fill == "evenodd"


def test_regions_assign_attributes_and_area_bounds():
    v = np.array(square(0, 0, 4) + [[2, 0], [2, 4]], dtype=float)
    segs = np.concatenate([ring_segments(0, 4), [[4, 5]]])
    mesh = pydelaunay.triangulate(v, segs, regions=[[1, 1, 7, 0.5], [3, 3, 9, -1]]).check()
    cx = mesh.points[mesh.triangles].mean(axis=1)[:, 0]
    assert np.all(mesh.triangle_attributes[cx < 2] == 7)
    assert np.all(mesh.triangle_attributes[cx > 2] == 9)
    assert np.all(mesh.triangle_max_area[cx < 2] == 0.5)
    assert np.all(np.isnan(mesh.triangle_max_area[cx > 2]))


def test_hole_touching_the_boundary():
    # a square notch hole sharing the outer boundary's bottom edge from x=1 to x=2
    v = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 3], [0, 3], [1, 1], [2, 1]], dtype=float)
    segs = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 6], [6, 7], [7, 2]]
    mesh = pydelaunay.triangulate(v, segs, holes=[[1.5, 0.5]]).check()
    assert area(mesh) == pytest.approx(9 - 1)


def test_touching_polygons_by_evenodd():
    rings = pslg_from_rings([square(0, 0, 1), square(1, 0, 1)])
    mesh = pydelaunay.triangulate(rings).check()
    assert area(mesh) == pytest.approx(2)
    # the shared edge is one segment, kept between the two squares
    assert mesh.segments.shape[0] == 7


def test_three_segments_crossing_near_one_point_leave_no_slivers():
    # three lines through (almost) one point: the crossings a rounding error apart snap
    eps = 1e-17
    v = np.array([[-1, 0], [1, 0], [0, -1], [0, 1], [-1, -1 + eps], [1, 1 - eps],
                  [-2, -2], [2, -2], [2, 2], [-2, 2]], dtype=float)
    segs = [[0, 1], [2, 3], [4, 5]]
    mesh = pydelaunay.triangulate(v, segs, convex_hull=True).check()
    p = mesh.points[mesh.triangles]
    edges = [p[:, (k + 1) % 3] - p[:, k] for k in range(3)]
    angles = []
    for k in range(3):
        a, b = edges[k], -edges[(k + 2) % 3]
        cos = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    assert np.min(angles) > 1.0
    assert mesh.steiner.size <= 1


def test_extreme_magnitudes():
    rng = np.random.default_rng(3)
    base = np.concatenate([square(0, 0, 1), rng.random((40, 2))])
    segs = np.concatenate([ring_segments(0, 4), [[4, 5], [6, 7], [8, 9]]])
    ref = pydelaunay.triangulate(base, segs)
    for scale in (2.0 ** -1000, 2.0 ** 900, 1e-300, 1e300):
        mesh = pydelaunay.triangulate(base * scale, segs).check()
        if scale in (2.0 ** -1000, 2.0 ** 900):
            # a power of two changes no predicate: the very same mesh
            assert triangle_set(mesh.triangles) == triangle_set(ref.triangles)


def test_grid_with_segments_along_and_across_lines():
    g = np.array([(i, j) for i in range(8) for j in range(8)], dtype=float)
    segs = [[0, 63], [7, 56], [8, 15], [1, 57], [3, 60]]
    mesh = pydelaunay.triangulate(g, segs, convex_hull=True).check()
    constrained_oracle(mesh)
    # the two diagonals cross at (3.5, 3.5), not a grid point: one new vertex
    assert mesh.steiner.size >= 1


def test_duplicate_vertices_are_merged_for_segments():
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [1, 0]], dtype=float)
    mesh = pydelaunay.triangulate(v, [[0, 1], [4, 2], [2, 3], [3, 0]]).check()
    assert mesh.vertex_map[4] == 1 and mesh.triangles.shape[0] == 2


def test_errors_name_the_segment():
    v = [[0, 0], [1, 0], [0, 1], [0, 0]]
    with pytest.raises(ValueError, match=r"segments\[1\] = \(0, 3\) has zero length"):
        pydelaunay.triangulate(v, [[0, 1], [0, 3]])
    with pytest.raises(ValueError, match=r"segments\[0\] = \[0, 7\] refers to a vertex out of "
                                         r"range"):
        pydelaunay.triangulate(v, [[0, 7]])
    with pytest.raises(ValueError, match=r"segments\[0\].*not a pair of integer"):
        pydelaunay.triangulate(v, [[0, 1.5]])
    with pytest.raises(ValueError, match="shape"):
        pydelaunay.triangulate(v, [[0, 1, 2]])
    with pytest.raises(ValueError, match="collinear"):
        pydelaunay.triangulate([[0, 0], [1, 1], [2, 2]], [[0, 2]])
    with pytest.raises(ValueError, match=r"holes\[0\]"):
        pydelaunay.triangulate(v, [[0, 1]], holes=[[np.nan, 0]])
    with pytest.raises(ValueError, match="fill"):
        pydelaunay.triangulate(v, [[0, 1]], fill="nonzero")


def test_seed_warnings():
    v = np.array(square(0, 0, 4) + square(1, 1, 2), dtype=float)
    segs = np.concatenate([ring_segments(0, 4), ring_segments(4, 4)])
    with pytest.warns(DomainWarning, match="hole 0 .* outside the convex hull"):
        pydelaunay.triangulate(v, segs, holes=[[9, 9]])
    with pytest.warns(DomainWarning, match="hole 0 .* on a segment"):
        mesh = pydelaunay.triangulate(v, segs, holes=[[2, 1]])
    assert area(mesh) == pytest.approx(16)
    with pytest.warns(DomainWarning, match="region 0 .* outside the domain"):
        pydelaunay.triangulate(v, segs, holes=[[2, 2]], regions=[[2.5, 2.5, 1]])
    # an open hole boundary with the hull kept: the flood reaches the hull, said loudly
    open_ring = np.array([[1, 1], [3, 1], [3, 3], [1, 3]], dtype=float)
    hull = np.array([[0, 0], [9, 0], [9, 4], [0, 4]], dtype=float)
    closed = np.array(square(5, 1, 2), dtype=float)
    pts = np.concatenate([hull, open_ring, closed])
    segs = [[4, 5], [5, 6], [6, 7]] + ring_segments(8, 4).tolist()
    with pytest.warns(DomainWarning, match="hole 0 .* boundary is open"):
        mesh = pydelaunay.triangulate(pts, segs, holes=[[2, 2]], convex_hull=True)
    assert area(mesh.check()) == pytest.approx(4)
    with pytest.warns(DomainWarning, match="boundary is open"):
        with pytest.raises(ValueError, match="no triangle is left: the boundary of hole 0 is "
                                             "open"):
            pydelaunay.triangulate(pts[:8], segs[:3], holes=[[2, 2]], convex_hull=True)
    with pytest.raises(ValueError, match="no triangle is left: the segments enclose no"):
        pydelaunay.triangulate(pts, [[4, 5], [5, 6]])


def test_check_catches_a_broken_mesh():
    v = np.array(square(0, 0, 4) + [[2, 2], [1, 3]], dtype=float)
    mesh = pydelaunay.triangulate(v, ring_segments(0, 4)).check()
    mesh.edge_segment = mesh.edge_segment.copy()
    t, k = np.argwhere(mesh.edge_segment >= 0)[0]
    mesh.edge_segment[t, k] = -1
    with pytest.raises(CheckError):
        mesh.check()


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 12), st.integers(0, 12)), min_size=4, max_size=30,
                unique=True),
       st.lists(st.tuples(st.integers(0, 29), st.integers(0, 29)), min_size=1, max_size=12))
def test_property_random_pslgs_check(points, pairs):
    pts = np.array(points, dtype=float)
    n = len(pts)
    segs = [(a % n, b % n) for a, b in pairs if a % n != b % n]
    if not segs:
        return
    o = [orient2d_sign(*pts[0], *pts[1], *p) for p in pts]
    if all(s == 0 for s in o):
        return
    mesh = pydelaunay.triangulate(pts, segs, convex_hull=True).check()
    constrained_oracle(mesh)
    assert area(mesh) > 0


@pytest.mark.parametrize("seed", [9, 13, 29, 33, 72, 89])
def test_crossings_on_a_decimal_grid(seed):
    # regression: on 0.1-spaced points (not exact binary fractions) rounded crossings land
    # beside needle triangles and crossed pieces get unmarked; each must be legalized again.
    # 72, 89: two segments on one line (in decimals) overlap within the snap, and a later
    # crossing bends the shared pieces: the coverage check must accept that bend
    rng = np.random.default_rng(seed)
    n = int(rng.integers(10, 200))
    p = rng.integers(0, 20, (n, 2)).astype(float) * 0.1
    p = np.unique(p, axis=0)
    n = len(p)
    k = int(rng.integers(1, max(2, n // 4)))
    s = rng.integers(0, n, (k, 2))
    s = s[s[:, 0] != s[:, 1]]
    s = np.unique(np.sort(s, axis=1), axis=0)
    mesh = pydelaunay.triangulate(p, s, convex_hull=True).check()
    constrained_oracle(mesh)


def test_many_crossings_within_the_budget():
    # tens of thousands of crossings: more pieces than a budget fixed by the input size
    rng = np.random.default_rng(8)
    pts = rng.random((1000, 2))
    segs = rng.integers(0, 1000, (600, 2))
    segs = segs[segs[:, 0] != segs[:, 1]]
    mesh = pydelaunay.triangulate(pts, segs, convex_hull=True).check()
    assert mesh.steiner.size > 20000


def test_segment_through_a_decimal_grid_vertex_is_routed_through_it():
    # (0.3, 1.8) -> (1.5, 0.6) passes through (1.4, 0.7) in exact decimals; in doubles it
    # misses the vertex by about 1e-16. It is routed through the vertex (a recorded bend)
    # instead of leaving needle triangles of that width beside it
    p = np.array([[0.3, 1.8], [1.5, 0.6], [14 * 0.1, 7 * 0.1], [0.0, 0.0], [2.0, 2.0]])
    x0, y0 = (Fraction(v) for v in p[0])
    x1, y1 = (Fraction(v) for v in p[1])
    x2, y2 = (Fraction(v) for v in p[2])
    assert (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0) != 0     # not exactly on it
    mesh = pydelaunay.triangulate(p, [[0, 1]], convex_hull=True).check()
    pieces = {tuple(sorted(e)) for e in mesh.segments.tolist()}
    assert pieces == {(0, 2), (1, 2)}
    assert [2, 0] in mesh.bends.tolist()
    # a vertex well off the segment (1e-6 of its length) is not
    q = p.copy()
    q[2] = [1.4, 0.7 + 2e-6]
    mesh = pydelaunay.triangulate(q, [[0, 1]], convex_hull=True).check()
    assert sorted(mesh.segments[0].tolist()) == [0, 1] and len(mesh.segments) == 1
