"""The two-threaded divide and conquer (build/parallel.py) and ``delaunay(workers=...)``.

The threshold ``PARALLEL_MIN`` is lowered so that small inputs take the split, threaded path.
Oracles: workers=1 (same arrays), the default algorithm (same triangle set, hull and
vertex_map), the sequential divide and conquer (same counters) and check()."""
import numpy as np
import pytest

import pydelaunay
from pydelaunay.build import divide_conquer as dc
from pydelaunay.build import parallel
from pydelaunay.triangulation.points import as_points
from brute import triangle_set

ALG = "divide-conquer"
ARRAYS = ("triangles", "neighbors", "hull", "vertex_map")


@pytest.fixture
def split_small(monkeypatch):
    """Every input of at least four points takes the two-sided path."""
    monkeypatch.setattr(parallel, "PARALLEL_MIN", 0)


def _inputs():
    rng = np.random.default_rng(3)
    grid = np.array([(i, j) for i in range(25) for j in range(25)], dtype=float)
    centres = rng.random((5, 2))
    clustered = np.concatenate([c + rng.normal(0, 1e-3, (150, 2)) for c in centres])
    # cocircular rings around a cut line (x = 0.5 is the root's cut of the bounding square)
    angles = np.arange(24) * (np.pi / 12)
    rings = np.concatenate([np.column_stack([np.cos(angles), np.sin(angles)]) * r + 0.5
                            for r in (0.1, 0.25, 0.4)] + [[[0.0, 0.0], [1.0, 1.0]]])
    randoms = rng.random((2000, 2))
    return {
        "random": randoms,
        "clustered": clustered,
        "grid": grid,
        "grid_with_cut_columns": np.concatenate([grid / 24, [[0.5, 0.5 + k / 48]
                                                            for k in range(-10, 11)]]),
        "cocircular_rings": rings,
        "duplicates": np.concatenate([randoms[:300], randoms[:300:3], grid[::7]]),
        "five_points": np.array([[0, 0], [1, 0], [0, 1], [1, 1], [0.25, 0.5]]),
        "four_points": np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype=float),
        "three_points": np.array([[0, 0], [1, 0], [0, 1]], dtype=float),
    }


INPUTS = _inputs()
SPLIT = ("random", "clustered", "grid", "grid_with_cut_columns", "cocircular_rings",
         "duplicates", "five_points", "four_points")


@pytest.mark.parametrize("name", sorted(INPUTS))
def test_one_and_two_workers_give_the_same_arrays(split_small, name):
    pts = INPUTS[name]
    one = pydelaunay.delaunay(pts, algorithm=ALG, workers=1).check()
    two = pydelaunay.delaunay(pts, algorithm=ALG, workers=2).check()
    for attr in ARRAYS:
        assert np.array_equal(getattr(one, attr), getattr(two, attr)), attr
    assert one.stats == two.stats
    assert one.stats["pieces"] == (2 if name in SPLIT else 1)
    ref = pydelaunay.delaunay(pts, algorithm="incremental")
    assert triangle_set(two.triangles) == triangle_set(ref.triangles)
    assert np.array_equal(two.hull, ref.hull)
    assert np.array_equal(two.vertex_map, ref.vertex_map)


def test_counters_are_those_of_the_sequential_build(split_small):
    pts = as_points(INPUTS["random"])
    status, tris, _, _, _, stats = parallel.triangulate(pts, 2)
    seq = dc.triangulate(pts)[-1]
    assert status == dc.OK and stats["pieces"] == 2
    # the same cuts and merges: only the walks along the root's hull may differ
    for name in dc.STAT_NAMES:
        if name != "hull_walk_steps":
            assert stats[name] == seq[name], name
    assert stats["edges_created"] - stats["edges_deleted"] == 3 * 2000 - 3 - \
        (2 * 2000 - 2 - tris.shape[0])


def test_all_collinear_and_one_point(split_small):
    line = np.column_stack([np.arange(60.0) % 17, 3 * (np.arange(60.0) % 17) - 1])
    tri = pydelaunay.delaunay(line, algorithm=ALG, workers=2).check()
    assert tri.dimension == 1 and tri.stats["pieces"] == 2 and tri.stats["duplicates"] == 43
    assert np.array_equal(tri.edges, pydelaunay.delaunay(line).edges)
    same = pydelaunay.delaunay(np.ones((9, 2)), algorithm=ALG, workers=2).check()
    assert same.dimension == 0 and same.stats["pieces"] == 1


def test_roots_that_do_not_split_run_sequentially(split_small):
    rng = np.random.default_rng(4)
    # one point alone beyond the root's cut (x = 0.5); a side made of copies of one point
    alone = np.concatenate([rng.random((200, 2)) * 0.1, [[1.0, 1.0]]])
    copies = np.concatenate([rng.random((200, 2)) * 0.1, np.ones((30, 2))])
    for pts in (alone, copies):
        tri = pydelaunay.delaunay(pts, algorithm=ALG, workers=2).check()
        assert tri.stats["pieces"] == 1
        assert triangle_set(tri.triangles) == triangle_set(pydelaunay.delaunay(pts).triangles)


def test_tiny_and_huge_magnitudes_use_the_guarded_predicates(split_small):
    pts = INPUTS["grid_with_cut_columns"] * 2.0 ** -1000
    assert not parallel._ordinary(as_points(pts))
    one = pydelaunay.delaunay(pts, algorithm=ALG, workers=1).check()
    two = pydelaunay.delaunay(pts, algorithm=ALG, workers=2).check()
    assert two.stats["pieces"] == 2
    assert np.array_equal(one.triangles, two.triangles)
    assert triangle_set(two.triangles) == triangle_set(
        pydelaunay.delaunay(INPUTS["grid_with_cut_columns"]).triangles)


def test_the_threads_really_run(split_small, monkeypatch):
    submitted = []

    class Pool(parallel.ThreadPoolExecutor):
        def submit(self, fn, *args, **kwargs):
            submitted.append(fn)
            return super().submit(fn, *args, **kwargs)

    monkeypatch.setattr(parallel, "ThreadPoolExecutor", Pool)
    pydelaunay.delaunay(INPUTS["random"], algorithm=ALG, workers=2)
    # keys (2 of 3 tasks), the sides, the numbering and the links: one each on the pool
    assert len(submitted) == 5
    submitted.clear()
    pydelaunay.delaunay(INPUTS["random"], algorithm=ALG, workers=1)
    assert not submitted


def test_the_default_switches_on_size_and_workers(monkeypatch):
    pts = INPUTS["random"]
    monkeypatch.setattr(parallel, "PARALLEL_MIN", 1000)
    many = pydelaunay.delaunay(pts, workers=2).check()
    one = pydelaunay.delaunay(pts, workers=1)
    few = pydelaunay.delaunay(pts[:999], workers=2)
    assert (many.algorithm, one.algorithm, few.algorithm) == (ALG, "incremental",
                                                              "incremental")
    assert many.stats["pieces"] == 2
    assert triangle_set(many.triangles) == triangle_set(one.triangles)
    assert pydelaunay.delaunay(pts, algorithm="incremental", workers=2).algorithm == \
        "incremental"


@pytest.mark.parametrize("bad", [0, -2, 1.5, "2", True, np.float64(2.0)])
def test_bad_workers(bad):
    with pytest.raises(ValueError, match="workers"):
        pydelaunay.delaunay([[0, 0], [1, 0], [0, 1]], workers=bad)


def test_workers_accepts_numpy_integers_and_none():
    pts = [[0, 0], [1, 0], [0, 1]]
    assert pydelaunay.delaunay(pts, workers=np.int64(3)).triangles.shape == (1, 3)
    assert pydelaunay.delaunay(pts, algorithm=ALG, workers=None).triangles.shape == (1, 3)
