"""Triangle's last switches: ``u`` (a user-defined triangle test: ``unsuitable=`` and the
compat ``triunsuitable``), ``YY`` (``split_segments=False``) and ``Y`` with ``D``
(conforming, boundary kept whole). Oracles: the criteria recomputed in numpy on the result,
the input segments and boundary compared as coordinate sets, ``check()``; the ``triangle``
package's counts where it is installed. Small inputs only."""
import warnings

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.cli import main
from pydelaunay.compat import triangle as ct

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
RING = [[0, 1], [1, 2], [2, 3], [3, 0]]
# a square with an interior segment and vertices close to the boundary (which encroach it)
INNER = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.2, 0.5], [0.8, 0.5], [0.5, 0.03],
                  [0.97, 0.7], [0.3, 0.96], [0.04, 0.2]], dtype=float)
INNER_SEG = RING + [[4, 5]]
# a square with a square hole (seed at its centre) and an interior segment (8-9); vertex 10
# encroaches the hole's lower edge, 11 the interior segment, 12 the outer (hull) edge
HOLED = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.4, 0.6], [0.6, 0.6], [0.6, 0.8],
                  [0.4, 0.8], [0.1, 0.2], [0.9, 0.2], [0.5, 0.57], [0.5, 0.23], [0.5, 0.03]])
HOLE_RING = [[4, 5], [5, 6], [6, 7], [7, 4]]
HOLED_SEG = RING + HOLE_RING + [[8, 9]]


def _square(scale=1.0):
    return {"vertices": scale * SQUARE, "segments": np.array(RING)}


def _longest2(p):
    e = p - np.roll(p, 1, axis=1)
    return np.max(np.sum(e * e, axis=2), axis=1)


def _areas(p):
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def _min_angles(p):
    small = np.full(p.shape[0], 180.0)
    for k in range(3):
        u, w = p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]
        cos = np.einsum("ij,ij->i", u, w) / (np.hypot(*u.T) * np.hypot(*w.T))
        small = np.minimum(small, np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return small


def _pairs(points, edges):
    return {frozenset(map(tuple, points[e].tolist())) for e in np.asarray(edges)}


# -- u: Triangle's example criterion and the public unsuitable= ---------------------------
@pytest.mark.parametrize("scale", [1.0, 10.0])
def test_compat_u_meets_triangles_example_at_every_corner(scale):
    r = ct.triangulate(_square(scale), "puC")          # C: check() on the result
    p = r["vertices"][r["triangles"]]
    longest2 = _longest2(p)
    for k in range(3):                                 # whichever corner Triangle takes
        assert np.all(longest2 <= 0.05 * np.sum(p[:, k] ** 2, axis=1) + 0.02)
    # and it is refined where the criterion asks: the coarse 2-triangle square fails it
    assert r["triangles"].shape[0] > 20
    assert np.isclose(_areas(p).sum(), scale * scale)


def test_compat_u_counts_within_twice_the_triangle_package():
    triangle = pytest.importorskip("triangle")
    for scale in (1.0, 10.0):
        theirs = triangle.triangulate(_square(scale), "pu")["triangles"].shape[0]
        ours = ct.triangulate(_square(scale), "pu")["triangles"].shape[0]
        assert theirs / 2 <= ours <= 2 * theirs, (scale, ours, theirs)


def test_compat_triunsuitable_replaces_the_criterion_and_needs_u():
    calls = []

    def coarse_left(corners, areas):
        calls.append(corners.shape)
        return (corners[:, :, 0].mean(axis=1) < 0.5) & (areas > 0.01)

    r = ct.triangulate(_square(), "puC", triunsuitable=coarse_left)
    p = r["vertices"][r["triangles"]]
    area, cx = _areas(p), p[:, :, 0].mean(axis=1)
    assert calls and all(len(s) == 3 and s[1:] == (3, 2) for s in calls)
    assert area[cx < 0.5].max() <= 0.01
    assert area[cx > 0.5].max() > 0.05
    with pytest.raises(ValueError, match="only used with the 'u' switch"):
        ct.triangulate(_square(), "p", triunsuitable=coarse_left)
    with pytest.raises(ValueError, match="must be a callable"):
        ct.triangulate(_square(), "pu", triunsuitable=3)


def test_unsuitable_custom_callable_is_met_and_the_rest_stays_coarser():
    def fine_left(corners, areas):
        long = np.sqrt(_longest2(corners)) > 0.1
        return long & (corners[:, :, 0].mean(axis=1) < 0.5)

    m = pd.triangulate(SQUARE, RING, unsuitable=fine_left)
    m.check()
    p = m.points[m.triangles]
    assert not fine_left(p, _areas(p)).any()
    assert m.stats["refine_bad_left"] == 0 and m.stats["refine_rounds"] > 1
    cx, longest = p[:, :, 0].mean(axis=1), np.sqrt(_longest2(p))
    assert longest[cx > 0.7].mean() > 2 * longest[cx < 0.5].mean()
    # Mesh.refine takes it too, with the other criteria
    coarse = pd.triangulate(SQUARE, RING)
    r = coarse.refine(min_angle=25, unsuitable=fine_left)
    r.check()
    q = r.points[r.triangles]
    assert not fine_left(q, _areas(q)).any() and _min_angles(q).min() >= 25 - 1e-9


def test_unsuitable_errors_and_a_test_that_never_passes():
    with pytest.raises(ValueError, match="unsuitable must be a callable"):
        pd.triangulate(SQUARE, RING, unsuitable="small")
    with pytest.raises(ValueError, match=r"one boolean per triangle, shape \(2,\); got "
                                         r"shape \(\)"):
        pd.triangulate(SQUARE, RING, unsuitable=lambda c, a: True)
    with pytest.raises(ValueError, match=r"shape \(2,\); got shape \(2, 3\)"):
        pd.triangulate(SQUARE, RING, unsuitable=lambda c, a: c[:, :, 0] > 0)
    with pytest.raises(ValueError, match="must return booleans .* got dtype <U"):
        pd.triangulate(SQUARE, RING, unsuitable=lambda c, a: np.array(["yes"] * len(a)))
    with pytest.raises(ValueError, match="returned nan for triangle 0"):
        pd.triangulate(SQUARE, RING, unsuitable=lambda c, a: np.full(len(a), np.nan))
    with pytest.raises(ValueError, match="refine\\(\\) needs"):
        pd.triangulate(SQUARE, RING).refine()
    always = lambda c, a: np.ones(len(a), dtype=bool)       # noqa: E731
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = pd.triangulate(SQUARE, RING, unsuitable=always, max_steiner=300)
    m.check()
    assert m.stats["refine_stopped_by_budget"]
    assert m.points.shape[0] <= 4 + 300
    assert m.stats["refine_bad_left"] == m.triangles.shape[0]      # every one rejected
    assert any("stopped by max_steiner" in str(w.message) for w in caught)


def test_unsuitable_that_never_passes_stops_at_the_default_budget():
    from pydelaunay.triangulation.refinement import default_max_steiner
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = pd.triangulate(SQUARE[:3], RING[:2] + [[2, 0]],
                           unsuitable=lambda c, a: np.ones(len(a), dtype=bool))
    assert m.stats["refine_stopped_by_budget"]
    assert 3 < m.points.shape[0] <= 3 + default_max_steiner(3 + 3)
    assert any(f"default Steiner budget of {default_max_steiner(3 + 3):,}" in str(w.message)
               for w in caught)


# -- YY: split_segments=False ---------------------------------------------------------------
def test_split_segments_false_adds_no_vertex_to_any_segment():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = pd.triangulate(INNER, INNER_SEG, max_area=0.004, min_angle=25,
                           split_segments=False)
    m.check()
    assert _pairs(m.points, m.segments) == _pairs(INNER, INNER_SEG)
    p = m.points[m.triangles]
    assert _areas(p).max() <= 0.004 and m.points.shape[0] > 50
    # angles may be missed next to the segments: then they are counted and reported
    bad = _min_angles(p) < 25 - 1e-9
    assert bad.sum() == m.stats["refine_bad_left"]
    if bad.any():
        assert any("still miss" in str(w.message) for w in caught)
    # the same without the switch splits both the boundary and the interior segment
    split = pd.triangulate(INNER, INNER_SEG, max_area=0.004, min_angle=25)
    assert np.count_nonzero(split.segment_origin == 4) > 1
    assert len(np.unique(split.boundary)) > 4
    # Mesh.refine passes it on; compat YY maps to it
    r = pd.triangulate(INNER, INNER_SEG).refine(max_area=0.01, split_segments=False)
    assert _pairs(r.points, r.segments) == _pairs(INNER, INNER_SEG)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = ct.triangulate({"vertices": INNER, "segments": np.array(INNER_SEG)},
                             "pq25a0.004YYC")
    assert _pairs(out["vertices"], out["segments"]) == _pairs(INNER, INNER_SEG)
    assert _areas(out["vertices"][out["triangles"]]).max() <= 0.004


def test_split_boundary_false_with_the_convex_hull_keeps_the_hull_whole():
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.2, 0.5], [0.8, 0.5]], dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = pd.triangulate(v, [[4, 5]], convex_hull=True, max_area=0.01, min_angle=20,
                           split_boundary=False)
    m.check()
    assert set(np.unique(m.boundary)) == {0, 1, 2, 3}
    assert np.count_nonzero(m.segment_origin == 0) > 1      # the interior one is split


def test_cli_mesh_no_segment_splits(tmp_path, capsys):
    from pydelaunay.io import read_poly
    poly = tmp_path / "sq.poly"
    lines = [f"{len(INNER)} 2 0 0"] + [f"{i} {x!r} {y!r}" for i, (x, y) in enumerate(INNER.tolist())]
    lines += [f"{len(INNER_SEG)} 0"] + [f"{i} {a} {b}" for i, (a, b) in enumerate(INNER_SEG)]
    poly.write_text("\n".join(lines + ["0", ""]))
    rc = main(["mesh", str(poly), "--max-area", "0.004", "--no-segment-splits", "-q",
               "-o", str(tmp_path / "out"), "--check"])
    assert rc == 0, capsys.readouterr().err
    out = read_poly(tmp_path / "out.poly")
    assert out.vertices.shape[0] > 50
    assert _pairs(out.vertices, out.segments) == _pairs(INNER, INNER_SEG)
    rc = main(["mesh", str(poly), "--max-area", "0.004", "-q", "-o", str(tmp_path / "s")])
    assert rc == 0
    assert read_poly(tmp_path / "s.poly").segments.shape[0] > len(INNER_SEG)
    # pydelaunay triangle -pu shares the compat code
    assert main(["triangle", "-puQ", str(poly)]) == 0
    res = read_poly(tmp_path / "sq.1.poly")
    assert res.vertices.shape[0] > len(INNER)


# -- Y with D: conforming, the boundary kept whole -------------------------------------------
def test_conforming_with_split_boundary_false_keeps_the_boundary():
    hole = [[0.5, 0.7]]
    with pytest.warns(pd.DomainWarning, match="1 subsegment.* kept whole by "
                                              "split_boundary=False"):
        m = pd.triangulate(HOLED, HOLED_SEG, hole, conforming=True, split_boundary=False)
    m.check()
    boundary = RING + HOLE_RING
    assert set(np.unique(m.boundary)) == set(range(8))      # boundary vertices unchanged
    assert _pairs(m.points, m.segments[m.segment_origin < 8]) == _pairs(HOLED, boundary)
    assert np.count_nonzero(m.segment_origin == 8) > 1      # the interior segment is split
    # the hole's edge that vertex 10 encroaches is listed (the hull edge, with one
    # triangle, is locally Delaunay anyway: not listed)
    assert _pairs(m.points, m.unsplit_subsegments) == _pairs(HOLED, [[4, 5]])
    assert m.stats["conforming_unsplit_kept"] == 1
    full = pd.triangulate(HOLED, HOLED_SEG, hole, conforming=True)
    assert len(np.unique(full.boundary)) > 8 and full.unsplit_subsegments.size == 0
    with pytest.warns(pd.DomainWarning, match="kept whole by split_segments=False"):
        none = pd.triangulate(HOLED, HOLED_SEG, hole, conforming=True, split_segments=False)
    none.check()
    assert _pairs(none.points, none.segments) == _pairs(HOLED, HOLED_SEG)
    assert _pairs(HOLED, [[4, 5], [8, 9]]) == _pairs(none.points, none.unsplit_subsegments)
    # compat: D and s with Y
    d = {"vertices": HOLED, "segments": np.array(HOLED_SEG), "holes": np.array(hole)}
    for opts in ("pDYC", "psYC"):
        with pytest.warns(pd.DomainWarning, match="kept whole"):
            out = ct.triangulate(d, opts)
        kept = _pairs(out["vertices"], out["segments"])
        assert _pairs(HOLED, boundary) <= kept and len(kept) > len(HOLED_SEG)
