"""Conforming Delaunay triangulation (``triangulate(..., conforming=True)``): every result is
checked by ``check()`` (segments covered by chains of subsegments, exact incircle <= 0 across
every interior edge), and against independent oracles: brute-force Gabriel tests of every
subsegment against every vertex, the default Delaunay triangulation of the output vertices,
exact distances of the Steiner points to their segments, and Triangle's ``-pD`` counts."""
import math
from fractions import Fraction

import numpy as np
import pytest
import triangle
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay
from pydelaunay.constrain.cdt import build
from pydelaunay.constrain.conform import make_conforming
from pydelaunay.mesh.validate import CheckError
from pydelaunay.predicates import in_diametral_circle, incircle
from pydelaunay.triangulation.mesh import triangulate

BOX = [[-1, -1], [2, -1], [2, 2], [-1, 2]]
BOX_SEG = [[0, 1], [1, 2], [2, 3], [3, 0]]


def _every_edge_delaunay(m):
    """Exact incircle <= 0 across every interior edge, recomputed here."""
    p, tri, nb = m.points, m.triangles, m.neighbors
    for t in range(tri.shape[0]):
        a, b, c = tri[t]
        for k in range(3):
            u = nb[t, k]
            if u < 0:
                continue
            d = [w for w in tri[u] if w not in (tri[t, (k + 1) % 3], tri[t, (k + 2) % 3])][0]
            assert incircle(*p[a], *p[b], *p[c], *p[d]) <= 0, (t, u)


def _gabriel(m):
    """No vertex of the mesh strictly inside any subsegment's diametral circle (brute
    force): in a Delaunay triangulation the apex test implies it for every vertex. Convex
    hull subsegments are exempt when no point exactly on their line was found
    (``conforming_hull_kept``): they are locally Delaunay with one triangle."""
    p = m.points
    used = np.unique(m.triangles)
    hull = {(int(u), int(w)) for u, w in zip(m.hull, np.roll(m.hull, -1))}
    # vertices outside the domain do not count (Triangle carves first: ``used`` has none);
    # across a hole a domain vertex may face a boundary subsegment from outside: exempt
    edges = {tuple(sorted(e)) for e in m.boundary.tolist()}
    for a, b in m.segments:
        if m.stats["conforming_hull_kept"] and ((a, b) in hull or (b, a) in hull):
            continue
        if not m.convex_hull and tuple(sorted((a, b))) in edges and m.holes.shape[0]:
            continue
        for v in used:
            assert in_diametral_circle(*p[a], *p[b], *p[v]) >= 0, (a, b, v)


def _steiner_near(m, ulps=4):
    """Each added vertex lies within a few ulps of the line of its input segment (exact)."""
    p = m.points
    for v, s in zip(m.steiner, m.intersections[:, 0]):
        a, b = (m.vertex_map[i] for i in m.input_segments[s])
        ax, ay, bx, by, vx, vy = map(Fraction, (*p[a], *p[b], *p[v]))
        cross = (bx - ax) * (vy - ay) - (by - ay) * (vx - ax)
        length = math.hypot(float(bx - ax), float(by - ay))
        dist = abs(float(cross)) / length
        assert dist <= ulps * math.ulp(float(np.abs(p[[a, b]]).max())), (v, s, dist)
        # and between the segment's ends
        dot = (vx - ax) * (bx - ax) + (vy - ay) * (by - ay)
        assert 0 < dot < (bx - ax) ** 2 + (by - ay) ** 2


def _full_check(m):
    assert m.conforming
    m.check()
    _every_edge_delaunay(m)
    _gabriel(m)
    _steiner_near(m)
    return m


def _triangle_count(pts, seg, opts="pDQ", holes=None):
    d = dict(vertices=np.asarray(pts, float), segments=np.asarray(seg))
    if holes is not None:
        d["holes"] = np.asarray(holes, float)
    return len(triangle.triangulate(d, opts)["triangles"])


def _same_order(ours, theirs):
    assert theirs / 2 <= ours <= 2 * theirs, (ours, theirs)


def test_square_with_interior_segment():
    pts = np.array(BOX + [[0.2, 0.3], [0.8, 0.3], [0.5, 0.32], [0.5, 0.28], [0.1, 0.0]])
    seg = BOX_SEG + [[4, 5]]
    m = _full_check(triangulate(pts, seg, conforming=True))
    assert m.stats["conforming_splits"] == m.steiner.size > 0
    plain = triangulate(pts, seg)
    assert not plain.conforming
    with pytest.raises(CheckError):       # the plain CDT of this input is not Delaunay
        plain.conforming = True
        plain.check()
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg))


@pytest.mark.parametrize("deg", [5.0, 0.5])
def test_small_input_angle_terminates(deg):
    """Two segments meeting at a small angle: without concentric shells the splits on one
    would encroach the other for ever."""
    a = math.radians(deg)
    pts = np.array([[0, 0], [1, 0], [0.9 * math.cos(a), 0.9 * math.sin(a)]] + BOX)
    seg = [[0, 1], [0, 2]] + [[3 + i, 3 + j] for i, j in BOX_SEG]
    m = _full_check(triangulate(pts, seg, conforming=True))
    assert m.stats["conforming_shell_splits"] >= 1
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg))


def test_fan_of_small_angles():
    """Many segments from one vertex at 2 degrees apart, of varying lengths."""
    k = 8
    ang = np.radians(2.0 * np.arange(k))
    rad = 0.5 + 0.5 * (np.arange(k) % 3) / 2
    pts = np.vstack([[[0, 0]], np.c_[rad * np.cos(ang), rad * np.sin(ang)], BOX])
    seg = [[0, 1 + i] for i in range(k)] + [[k + 1 + i, k + 1 + j] for i, j in BOX_SEG]
    m = _full_check(triangulate(pts, seg, conforming=True))
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg))


def test_crossing_segments():
    """A star of crossing segments: the crossing vertices become shell centres too."""
    rng = np.random.default_rng(5)
    pts = np.vstack([BOX, rng.random((12, 2)) * 1.5 - 0.2])
    seg = BOX_SEG + [[4 + 2 * i, 5 + 2 * i] for i in range(6)]
    m = _full_check(triangulate(pts, seg, conforming=True))
    assert m.stats["intersection_vertices"] > 0
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg))


def test_holes():
    inner = [[0.3, 0.3], [0.7, 0.32], [0.69, 0.7], [0.31, 0.68]]
    pts = np.array(BOX + inner + [[0.5, 0.28], [0.5, 0.75], [-0.95, 0.5]])
    seg = BOX_SEG + [[4, 5], [5, 6], [6, 7], [7, 4]]
    holes = [[0.5, 0.5]]
    m = _full_check(triangulate(pts, seg, holes=holes, conforming=True))
    assert m.holes.shape[0] == 1
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg, holes=holes))


def test_concave_domain_ignores_outside_vertices():
    """An L-shaped domain with vertices in the notch (outside): they do not encroach the
    boundary, so fewer splits than with the convex hull kept, as Triangle's -pD vs -pcD."""
    outline = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    notch = [[1.5, 1.05], [1.2, 1.5], [1.05, 1.9], [1.9, 1.02]]
    pts = np.array(outline + notch + [[0.5, 0.5]])
    seg = [[i, (i + 1) % 6] for i in range(6)]
    m = _full_check(triangulate(pts, seg, conforming=True))
    hull = _full_check(triangulate(pts, seg, conforming=True, convex_hull=True))
    assert m.stats["conforming_splits"] < hull.stats["conforming_splits"]
    _same_order(m.triangles.shape[0], _triangle_count(pts, seg))
    _same_order(hull.triangles.shape[0], _triangle_count(pts, seg, "pcDQ"))


def test_slanted_hull_segments():
    """Encroached convex-hull segments of generic slope: no double near a split point lies
    exactly on the hull line, so each is split at a point a hair inside it (the sliver
    between the hull edge and the two pieces stays in the mesh, the hull stays convex:
    check()), and every subsegment ends up unencroached."""
    ang = np.radians([3.0, 97.0, 181.0, 263.0])
    pts = np.c_[np.cos(ang), np.sin(ang)] * [1.3, 0.7]
    rng = np.random.default_rng(9)
    t = rng.random(30)
    e = rng.integers(0, 4, 30)
    near = pts[e] + t[:, None] * (pts[(e + 1) % 4] - pts[e])
    near *= 1 - 1e-3 * rng.random((30, 1))
    allp = np.vstack([pts, near])
    seg = [[i, (i + 1) % 4] for i in range(4)]
    m = _full_check(triangulate(allp, seg, conforming=True, convex_hull=True))
    assert m.stats["conforming_hull_kept"] == 0 and m.stats["conforming_splits"] > 0
    # the same domain inside a larger box: its sides are interior segments and are split
    box = np.array(BOX) * 2
    m = _full_check(triangulate(np.vstack([allp, box]), seg + [[34 + i, 34 + j]
                                                               for i, j in BOX_SEG],
                                conforming=True))
    assert m.stats["conforming_splits"] > 0


def test_matches_delaunay_of_its_vertices():
    """With the convex hull kept, the conforming mesh is *the* Delaunay triangulation of
    its vertices (random input: no four cocircular)."""
    rng = np.random.default_rng(3)
    p = rng.random((300, 2))
    seg = np.array([[i, i + 1] for i in range(0, 60, 2)])
    m = _full_check(triangulate(p, seg, conforming=True, convex_hull=True))
    d = pydelaunay.delaunay(m.points)
    key = lambda tri: {tuple(sorted(t)) for t in tri.tolist()}
    assert key(m.triangles) == key(d.triangles)


def test_budget_error():
    a = math.radians(0.5)
    pts = np.array([[0, 0], [1, 0], [0.9 * math.cos(a), 0.9 * math.sin(a)]] + BOX)
    seg = np.array([[0, 1], [0, 2]] + [[3 + i, 3 + j] for i, j in BOX_SEG])
    internal = build(pts, seg)
    with pytest.raises(RuntimeError, match="Steiner points did not suffice"):
        make_conforming(internal, max_steiner=5)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.integers(0, 12), st.integers(0, 12)), min_size=4, max_size=14,
                unique=True),
       st.lists(st.tuples(st.integers(0, 13), st.integers(0, 13)), max_size=8),
       st.sampled_from([1.0, 0.1, 1e-3]))
def test_hypothesis_small_pslgs(points, pairs, scale):
    """Grid points (collinear and cocircular sets) and random, often crossing, segments."""
    pts = np.array(points, dtype=float) * scale
    n = len(points)
    seg = sorted({(min(a, b), max(a, b)) for a, b in pairs if a < n and b < n and a != b})
    if np.linalg.matrix_rank(pts[1:] - pts[0]) < 2:
        return                                  # all collinear: no triangle (tested elsewhere)
    m = _full_check(triangulate(pts, np.array(seg, dtype=np.int64).reshape(-1, 2),
                                conforming=True, convex_hull=True))
    assert m.points.shape[0] >= n


def _decimal_grid_pslg(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(10, 200))
    p = np.unique(rng.integers(0, 20, (n, 2)).astype(float) * 0.1, axis=0)
    k = int(rng.integers(1, max(2, len(p) // 4)))
    s = rng.integers(0, len(p), (k, 2))
    s = s[s[:, 0] != s[:, 1]]
    return p, np.unique(np.sort(s, axis=1), axis=0)


@pytest.mark.parametrize("seed", [13, 50, 55, 72])
def test_decimal_grid_with_crossings(seed):
    # regressions: on 0.1-spaced points two segments cross a rounding error from a grid
    # vertex they both (mathematically) pass through; conforming split towards it until no
    # double fitted ("no valid split point"), and a rounded split point off its segment left
    # an illegal edge at the new vertex (not constrained Delaunay)
    p, s = _decimal_grid_pslg(seed)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # nothing left unsplit either
        m = triangulate(p, s, convex_hull=True, conforming=True)
    m.check()
    _every_edge_delaunay(m)
    assert m.unsplit_subsegments.shape == (0, 2)
