"""insertion="grid": an equilateral lattice in the domain, then refinement."""
import math

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.refine.grid import ROW, lattice_seeds

FRAME = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3.]])
FRAME_SEG = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]


def _angles(m):
    p = m.points[m.triangles]
    out = []
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        w = p[:, (k + 2) % 3] - p[:, k]
        cos = (u * w).sum(1) / np.hypot(*u.T) / np.hypot(*w.T)
        out.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return np.min(out, axis=0)


def _areas(m):
    p = m.points[m.triangles]
    return 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def test_lattice_seeds_against_brute_force():
    rng = np.random.default_rng(5)
    pts = rng.random((12, 2)) * 3
    tri = pd.delaunay(pts)
    h = 0.07
    pairs = np.array([[0, 1], [2, 5], [3, 3]])
    seeds, where = lattice_seeds(tri.points, tri.triangles, pairs, h)
    # every lattice point of a large enough window, tested one by one
    lo = tri.points.min(axis=0) - h
    hi = tri.points.max(axis=0) + h
    brute = []
    for j in range(int((hi[1] - lo[1]) / (h * ROW)) + 2):
        for i in range(int((hi[0] - lo[0]) / h) + 2):
            x, y = lo[0] + (i + 0.5 * (j & 1)) * h, lo[1] + j * h * ROW
            inside = tri.find_triangle(np.array([[x, y]]))[0] >= 0
            far = True
            for a, b in pairs:
                pa, pb = tri.points[a], tri.points[b]
                e = pb - pa
                u = 0.0 if e @ e == 0 else min(1.0, max(0.0, ((x, y) - pa) @ e / (e @ e)))
                if math.dist((x, y), pa + u * e) < 0.5 * h:
                    far = False
            if inside and far:
                brute.append((x, y))
    brute = np.array(sorted(brute))
    got = seeds[np.lexsort((seeds[:, 1], seeds[:, 0]))]
    assert got.shape == brute.shape and got.shape[0] > 100
    assert np.allclose(got, brute, rtol=0, atol=1e-12)
    # each seed's triangle contains it
    p = tri.points[tri.triangles[where]]
    for k in range(3):
        a, b = p[:, k], p[:, (k + 1) % 3]
        cross = (b[:, 0] - a[:, 0]) * (seeds[:, 1] - a[:, 1]) - \
            (b[:, 1] - a[:, 1]) * (seeds[:, 0] - a[:, 0])
        assert np.all(cross >= -1e-12)


def test_grid_meets_the_bounds_with_equilateral_interior():
    m = pd.triangulate(FRAME, FRAME_SEG, holes=[[2, 2]], min_angle=30, max_area=0.002,
                       insertion="grid")
    m.check()
    assert m.insertion == "grid" and m.stats["grid_seeds"] > 1000
    assert _areas(m).max() <= 0.002
    assert _angles(m).min() >= 30 - 1e-9
    # most triangles are the lattice's own (all angles 60 degrees up to rounding)
    assert np.mean(_angles(m) > 59.9) > 0.5
    # no triangle in the hole
    c = m.points[m.triangles].mean(axis=1)
    assert not ((c > 1) & (c < 3)).all(axis=1).any()
    # fewer triangles than off-centres for the same bounds (the lattice packs them at 96 %
    # of the bound)
    off = pd.triangulate(FRAME, FRAME_SEG, holes=[[2, 2]], min_angle=30, max_area=0.002)
    assert m.triangles.shape[0] < off.triangles.shape[0]


def test_grid_spacing_from_a_constant_size_and_markers():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1.]])
    m = pd.triangulate(sq, [[0, 1], [1, 2], [2, 3], [3, 0]], size=0.05, insertion="grid",
                       vertex_markers=[7, 7, 7, 7])
    m.check()
    assert m.stats["grid_spacing"] == 0.05
    assert np.all(m.vertex_markers[:4] == 7)
    inner = (m.points > 0).all(axis=1) & (m.points < 1).all(axis=1)
    assert np.all(m.vertex_markers[inner] == 0)
    p = m.points[m.triangles]
    edges = np.hypot(*(p - np.roll(p, 1, axis=1)).transpose(2, 0, 1))
    assert np.median(edges) == pytest.approx(0.05, rel=1e-9)


def test_grid_errors():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1.]])
    seg = [[0, 1], [1, 2], [2, 3], [3, 0]]
    with pytest.raises(ValueError, match="needs max_area"):
        pd.triangulate(sq, seg, min_angle=30, insertion="grid")
    with pytest.raises(ValueError, match="constant size"):
        pd.triangulate(sq, seg, size=lambda x, y: 0.1 + x, insertion="grid")
    with pytest.raises(ValueError, match="max_steiner=10"):
        pd.triangulate(sq, seg, max_area=1e-4, max_steiner=10, insertion="grid")
    with pytest.raises(ValueError, match="limit"):
        pd.triangulate(sq, seg, max_area=1e-12, insertion="grid")


def test_grid_gives_each_region_its_own_lattice():
    # a square cut in two by a segment; the left half asks for 10x smaller triangles
    v = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1.]])
    seg = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]]
    regions = [[0.5, 0.5, 1, 0.0005], [1.5, 0.5, 2, 0.005]]
    m = pd.triangulate(v, seg, regions=regions, min_angle=30, insertion="grid")
    m.check()
    a = _areas(m)
    left = m.triangle_attributes == 1
    assert a[left].max() <= 0.0005 and a[~left].max() <= 0.005
    # the lattice's triangles of each side have that side's size (96 % of its bound)
    equi = _angles(m) > 59.9
    assert np.median(a[left & equi]) == pytest.approx(0.96 * 0.0005, rel=1e-6)
    assert np.median(a[~left & equi]) == pytest.approx(0.96 * 0.005, rel=1e-6)


@pytest.mark.parametrize("scale", [1e-200, 1e200])
def test_refinement_refuses_extents_beyond_its_floating_point_range(scale):
    # once a ZeroDivisionError inside the kernel at 1e-200; the triangulation alone works
    rng = np.random.default_rng(0)
    p = rng.random((20, 2)) * scale
    pd.triangulate(p).check()
    with pytest.raises(ValueError, match="scale the input by a power of two"):
        pd.triangulate(p, min_angle=30)


def test_grid_cells_run_on_the_calls_workers(monkeypatch):
    """The calls of triangulate that insertion="grid" makes inherit the threads the call
    asked for (they do not reset them to all cores)."""
    from pydelaunay.constrain import cdt
    from pydelaunay.triangulation import mesh as mesh_module
    seen = []
    real = mesh_module.small_triangulate

    def spied(*args, **kwargs):
        seen.append(cdt.CALL_WORKERS.get())
        return real(*args, **kwargs)
    monkeypatch.setattr(mesh_module, "small_triangulate", spied)
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    sides = [[0, 1], [1, 2], [2, 3], [3, 0]]
    for workers in (1, 2, None):
        seen.clear()
        mesh = pd.triangulate(sq, sides, min_angle=20, max_area=0.01, insertion="grid",
                              workers=workers)
        mesh.check()
        assert len(seen) == 2 and set(seen) == {workers}
