"""Refinement's insertion strategies, size fields, grading and ``Mesh.refine``: every mesh
passes ``check()``, and the bounds are verified from the returned arrays alone."""
import math
import pathlib
import warnings

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay import DomainWarning

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
RING = [[0, 1], [1, 2], [2, 3], [3, 0]]
EQUILATERAL = math.sqrt(3.0) / 4.0


def areas(mesh):
    p = mesh.points[mesh.triangles]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def min_angles(mesh):
    p = mesh.points[mesh.triangles]
    out = np.full(p.shape[0], 180.0)
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        v = p[:, (k + 2) % 3] - p[:, k]
        cos = np.einsum("ij,ij->i", u, v) / (np.hypot(*u.T) * np.hypot(*v.T))
        out = np.minimum(out, np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return out


def centroids(mesh):
    return mesh.points[mesh.triangles].mean(axis=1)


PLATE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "plate.poly"


def test_offcenters_make_fewer_triangles_than_circumcenters():
    # refinement for the angle alone: the off-centre's difference (about 30 % fewer
    # vertices here, Ungor 2009)
    pts = np.random.default_rng(0).random((400, 2))
    got = {}
    for how in ("circumcenter", "offcenter"):
        m = pd.triangulate(pts, min_angle=30, insertion=how, convex_hull=True)
        m.check()
        assert min_angles(m).min() >= 30 - 1e-9
        assert m.insertion == how
        got[how] = m.triangles.shape[0]
    assert got["offcenter"] < 0.9 * got["circumcenter"]


def test_offcenter_and_area_bound():
    m = pd.triangulate(SQUARE, RING, min_angle=30, max_area=2e-3)
    m.check()
    assert min_angles(m).min() >= 30 - 1e-9
    assert areas(m).max() <= 2e-3


def test_area_driven_meshes_take_no_more_triangles_than_triangle():
    # the queue order of triangles only too large (largest first, refine/queue.py) is what
    # keeps an area-driven mesh small; Triangle's counts for the same jobs (pq30a...) are
    # the reference, and off-centres never make more than circumcentres
    triangle = pytest.importorskip("triangle")
    from pydelaunay.io import read_poly
    p = read_poly(PLATE)
    jobs = [("square", dict(vertices=SQUARE, segments=np.array(RING)), 1e-5),
            ("plate", dict(vertices=p.vertices, segments=p.segments, holes=p.holes), 3e-3)]
    for name, d, area in jobs:
        got = {}
        for how in ("circumcenter", "offcenter"):
            m = pd.triangulate(d["vertices"], d["segments"], holes=d.get("holes"),
                               min_angle=30, max_area=area, insertion=how)
            assert min_angles(m).min() >= 30 - 1e-9 and areas(m).max() <= area
            got[how] = m.triangles.shape[0]
        m.check()
        ref = triangle.triangulate({k: v for k, v in d.items() if v is not None},
                                   f"pq30a{area:.6f}Q")["triangles"].shape[0]
        assert got["offcenter"] <= got["circumcenter"], name
        assert got["offcenter"] <= ref, (name, got, ref)


def test_centroid_insertion_meets_the_area_bound():
    m = pd.triangulate(SQUARE, RING, max_area=0.01, insertion="centroid")
    m.check()
    assert areas(m).max() <= 0.01


def test_centroid_insertion_with_an_angle_bound_stops_at_the_default_budget():
    # centroids give no angle guarantee: on the square at 30 degrees they shrink triangles
    # for ever (this ran out of memory before the budget applied to them)
    with pytest.warns(pd.DomainWarning, match="default Steiner budget of 108,000 new"):
        m = pd.triangulate(SQUARE, RING, min_angle=30, max_area=0.01, insertion="centroid")
    assert m.stats["refine_stopped_by_budget"]
    assert m.steiner.size == 108_000
    assert 0 < m.stats["refine_bad_left"] < m.triangles.shape[0]
    m.check()


def test_unknown_insertion_is_refused():
    with pytest.raises(ValueError, match="insertion must be one of"):
        pd.triangulate(SQUARE, RING, min_angle=20, insertion="grid-ish")


def test_constant_size():
    h = 0.1
    m = pd.triangulate(SQUARE, RING, min_angle=20, size=h)
    m.check()
    assert areas(m).max() <= EQUILATERAL * h * h
    # not refined far below it either: the mean triangle is within a factor 4 of the bound
    assert areas(m).mean() > EQUILATERAL * h * h / 4
    assert m.stats["refine_rounds"] >= 1


def test_size_callable_is_met_at_every_centroid():
    def f(x, y):
        return 0.02 + 0.3 * np.hypot(x - 0.2, y - 0.3)
    m = pd.triangulate(SQUARE, RING, min_angle=25, size=f)
    m.check()
    c = centroids(m)
    assert np.all(areas(m) <= EQUILATERAL * f(c[:, 0], c[:, 1]) ** 2 * (1 + 1e-12))
    # graded: small triangles near (0.2, 0.3), large ones far away
    a = areas(m)
    near = np.hypot(c[:, 0] - 0.2, c[:, 1] - 0.3) < 0.1
    far = np.hypot(c[:, 0] - 0.2, c[:, 1] - 0.3) > 0.8
    assert a[near].mean() * 20 < a[far].mean()


def test_size_on_a_background_mesh():
    bg = pd.delaunay([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
    values = np.array([0.05, 0.3, 0.3, 0.3, 0.2])
    m = pd.triangulate(SQUARE, RING, min_angle=20, size=(bg, values))
    m.check()
    c = centroids(m)
    # the background is linear in its triangles: evaluate it independently
    t = bg.find_triangle(c)
    assert np.all(t >= 0)
    want = np.empty(c.shape[0])
    for i, (ti, q) in enumerate(zip(t, c)):
        p = bg.points[bg.triangles[ti]]
        mat = np.array([[p[0, 0], p[1, 0], p[2, 0]], [p[0, 1], p[1, 1], p[2, 1]], [1, 1, 1]])
        w = np.linalg.solve(mat, [q[0], q[1], 1.0])
        want[i] = w @ values[bg.triangles[ti]]
    assert np.all(areas(m) <= EQUILATERAL * want ** 2 * (1 + 1e-9))


@pytest.mark.parametrize("bad, message", [
    (0.0, "positive"), (-1.0, "positive"), ("0.1", "must be a positive number"),
    (lambda x, y: -x, "positive finite"), (lambda x, y: np.nan * x, "positive finite"),
])
def test_bad_sizes_are_refused(bad, message):
    with pytest.raises(ValueError, match=message):
        pd.triangulate(SQUARE, RING, size=bad)


def test_bad_grading_is_refused():
    for g in (1.0, 0.5, float("nan"), "2"):
        with pytest.raises(ValueError, match="grading must be a growth factor"):
            pd.triangulate(SQUARE, RING, grading=g)


def _graded_bound(mesh, feature_pts, feature_h, g):
    """A generous upper bound on what grading promises: from each input feature the size
    grows by at most 2 (g - 1) per unit of distance (the factor 2 covers the mesh-graph
    distances the implementation uses: a Delaunay graph's stretch is below 2), measured
    to the triangle's farthest corner."""
    p = mesh.points[mesh.triangles]                       # (m, 3, 2)
    d = np.linalg.norm(p[:, :, None, :] - feature_pts[None, None, :, :], axis=3)
    far = d.max(axis=1)                                   # (m, f)
    return np.min(feature_h[None, :] + 2 * (g - 1) * far, axis=1)


def test_grading_limits_growth_away_from_a_small_feature():
    # a 10 x 10 square with a slit 0.02 long in the middle
    v = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [5, 5], [5.02, 5]], dtype=float)
    seg = RING + [[4, 5]]
    g = 1.2
    graded = pd.triangulate(v, seg, min_angle=25, grading=g)
    graded.check()
    plain = pd.triangulate(v, seg, min_angle=25)
    plain.check()
    feat = v[4:6]
    fh = np.array([0.02, 0.02])
    ok = areas(graded) <= EQUILATERAL * _graded_bound(graded, feat, fh, g) ** 2
    assert ok.all()
    # and the bound means something: without grading, far triangles break it
    assert not (areas(plain) <= EQUILATERAL * _graded_bound(plain, feat, fh, g) ** 2).all()
    assert graded.triangles.shape[0] > plain.triangles.shape[0]


def test_graded_plate():
    from pydelaunay.io import read_poly
    dom = read_poly(PLATE)
    m = pd.triangulate(dom, min_angle=28, size=1.0, grading=1.3)
    m.check()
    assert min_angles(m).min() >= 28 - 1e-9
    assert areas(m).max() <= EQUILATERAL * 1.0
    # the holes' short edges are the small features: finer there than at a far corner
    c = centroids(m)
    a = areas(m)
    hole = np.unique(m.segments[np.isin(m.segment_markers, [3, 9])])
    near = np.min(np.linalg.norm(c[:, None] - m.points[hole][None], axis=2), axis=1) < 0.2
    corner = np.hypot(c[:, 0] - 6, c[:, 1] - 0) < 0.8
    assert a[near].mean() * 3 < a[corner].mean()
    plain = pd.triangulate(dom, min_angle=28, size=1.0)
    assert m.triangles.shape[0] > plain.triangles.shape[0]


def _containing(mesh, q):
    """Brute force: the triangle of ``mesh`` whose closure holds each query (-1: none)."""
    p = mesh.points[mesh.triangles]                         # (m, 3, 2)
    out = np.full(q.shape[0], -1)
    for i, x in enumerate(q):
        ok = np.ones(p.shape[0], dtype=bool)
        for k in range(3):
            a, b = p[:, (k + 1) % 3], p[:, (k + 2) % 3]
            ok &= (b[:, 0] - a[:, 0]) * (x[1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (x[0] - a[:, 0]) >= 0
        hit = np.nonzero(ok)[0]
        if hit.size:
            out[i] = hit[0]
    return out


def test_mesh_refine_with_one_bound_per_triangle():
    coarse = pd.triangulate(SQUARE, RING, min_angle=20, max_area=0.05)
    coarse.check()
    c = centroids(coarse)
    bound = np.where(c[:, 0] < 0.5, 0.002, 0.0)     # left half only; 0 means none
    fine = coarse.refine(min_angle=20, max_area=bound)
    fine.check()
    fc = centroids(fine)
    fa = areas(fine)
    # where the old triangle containing a new one's centroid had a bound, it holds
    owner_old = _containing(coarse, fc)
    assert np.all(owner_old >= 0)
    limited = bound[owner_old] > 0
    # a new triangle inherits the bound of the triangle it was cut from (Triangle's -r -a);
    # flips at the frontier between bounded and free triangles may move a free one's
    # piece over a bounded one's centroid region, so the strict promise is per lineage:
    # the bulk holds here, and a uniform array holds everywhere (below)
    assert np.mean(fa[limited] <= bound[owner_old][limited]) > 0.9
    assert np.median(fa[limited]) < 0.002
    uniform = coarse.refine(max_area=np.full(coarse.triangles.shape[0], 0.003))
    uniform.check()
    assert areas(uniform).max() <= 0.003
    # the right half is left as coarse as before (only quality splits)
    assert fa[fc[:, 0] > 0.6].max() > 0.01
    assert fine.triangles.shape[0] > coarse.triangles.shape[0]


def test_mesh_refine_keeps_the_domain_and_markers():
    outer = [[0, 0], [4, 0], [4, 3], [0, 3]]
    hole = [[1.5, 1], [2.5, 1], [2.5, 2], [1.5, 2]]
    v = np.array(outer + hole, dtype=float)
    seg = RING + [[4, 5], [5, 6], [6, 7], [7, 4]]
    m = pd.triangulate(v, seg, holes=[[2, 1.5]], segment_markers=[1] * 4 + [5] * 4,
                       regions=[[0.5, 0.5, 7.0, 0.5]])
    r = m.refine(min_angle=25, max_area=0.05)
    r.check()
    assert np.isclose(areas(r).sum(), 12 - 1)
    assert set(np.unique(r.segment_markers)) == {1, 5}
    assert np.all(r.triangle_attributes == 7.0)
    assert min_angles(r).min() >= 25 - 1e-9
    with pytest.raises(ValueError, match="needs min_angle"):
        m.refine()
    with pytest.raises(ValueError, match="one bound per triangle"):
        m.refine(max_area=np.ones(3))


def test_polygon_fill_refined_again():
    from pydelaunay.io import pslg_from_rings
    pslg = pslg_from_rings([[(0, 0), (3, 0), (3, 3), (0, 3)], [(1, 1), (2, 1), (2, 2), (1, 2)]])
    m = pd.triangulate(pslg)
    r = m.refine(max_area=0.1)
    r.check()
    assert np.isclose(areas(r).sum(), 8.0)


def test_size_rounds_exhausted_warns(monkeypatch):
    from pydelaunay.triangulation import refinement
    monkeypatch.setattr(refinement, "MAX_ROUNDS", 1)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = pd.triangulate(SQUARE, RING, size=lambda x, y: 0.01 + 0.5 * x)
    m.check()
    assert any("rounds" in str(w.message) for w in caught
               if issubclass(w.category, DomainWarning))


def test_quadratic_nodes():
    m = pd.triangulate(SQUARE, RING, max_area=0.05, quadratic=True,
                       segment_markers=[3, 4, 5, 6])
    m.check()
    n, tri = m.points.shape[0], m.triangles
    t6 = m.triangles6
    assert t6.shape == (tri.shape[0], 6)
    assert np.array_equal(t6[:, :3], tri)
    assert np.array_equal(m.points6[:n], m.points)
    edges = {tuple(sorted(e)) for e in m.edges.tolist()}
    assert m.points6.shape[0] == n + len(edges)
    for t in range(tri.shape[0]):
        for k in range(3):
            a, b = tri[t, (k + 1) % 3], tri[t, (k + 2) % 3]
            assert np.array_equal(m.points6[t6[t, 3 + k]], (m.points[a] + m.points[b]) / 2)
    # a midpoint node is shared by the two triangles of its edge
    assert np.unique(t6[:, 3:]).size == len(edges)
    # markers: a midpoint on the boundary takes its side's marker, inside 0
    mids = m.points6[n:]
    mark = m.vertex_markers6[n:]
    assert np.all(mark[mids[:, 1] == 0] == 3)
    assert np.all(mark[mids[:, 0] == 1] == 4)
    inside = (mids > 0).all(axis=1) & (mids < 1).all(axis=1)
    assert np.all(mark[inside] == 0)


def test_split_boundary_false_keeps_the_boundary():
    # a square with an interior segment: the boundary keeps its 4 vertices, the interior
    # segment may be split
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.2, 0.5], [0.8, 0.5]], dtype=float)
    seg = RING + [[4, 5]]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = pd.triangulate(v, seg, max_area=0.005, min_angle=20, split_boundary=False)
    m.check()
    # the area bound is always reached (a centre outside gives way to the centroid); the
    # angle bound may be missed next to the boundary, and then it is reported
    assert areas(m).max() <= 0.005
    bad = min_angles(m) < 20 - 1e-9
    assert bad.sum() == m.stats["refine_bad_left"]
    if bad.any():
        assert any("still miss" in str(w.message) for w in caught)
    b = m.boundary
    assert set(np.unique(b)) == {0, 1, 2, 3}
    assert len(m.segments[m.segment_origin < 4]) == 4
    assert np.count_nonzero(m.segment_origin == 4) > 1          # the inner one was split
    splits = pd.triangulate(v, seg, max_area=0.005, min_angle=20)
    assert len(np.unique(splits.boundary)) > 4


def test_check_verifies_the_size_field():
    from pydelaunay.triangulation.refinement import SizeField
    m = pd.triangulate(SQUARE, RING, size=lambda x, y: 0.05 + 0.2 * x)
    m.check()
    assert m.size is not None and m.grading is None
    m.size = SizeField(0.04)            # a stricter field than the one refinement met
    with pytest.raises(pd.CheckError, match="size field"):
        m.check()


def test_check_verifies_the_graded_field():
    # a square with a tiny notch: grading makes the triangles grow away from it; check()
    # derives the graded field again from the input's feature sizes
    v = np.array([[0, 0], [1, 0], [1, 1], [0.52, 1], [0.5, 0.98], [0.48, 1], [0, 1.]])
    seg = [[i, (i + 1) % 7] for i in range(7)]
    m = pd.triangulate(v, seg, size=0.2, grading=1.3)
    m.check()
    assert m.graded_features is not None
    m.grading = 1.05                    # a stricter grading than the one refinement met
    with pytest.raises(pd.CheckError, match="size field"):
        m.check()
    m.grading = 1.3
    m.graded_features = (m.graded_features[0], m.graded_features[1] / 4)
    with pytest.raises(pd.CheckError, match="size field"):
        m.check()
