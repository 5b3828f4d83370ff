"""The sweep-hull's two-halves path (build/sweephull_halves.py, sweephull_merge.py), forced on
small inputs by its threshold, the two-thread extraction (sweephull_extract.py) and the exact
sort of the order (sweephull_order.py). Oracles: brute force, the default, np.lexsort,
incremental.extract; every triangulation through check()."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pydelaunay.build import incremental as inc
from pydelaunay.build import sweephull as sh
from pydelaunay.build import sweephull_extract as ex
from pydelaunay.build import sweephull_halves as halves
from pydelaunay.build import sweephull_order as so
from test_build_divide_conquer import TWO_LINES, same_as_default, two_lines


@pytest.fixture
def forced(monkeypatch):
    """The halves and the two-thread extraction from the smallest inputs on."""
    monkeypatch.setattr(halves, "HALVES_MIN", 0)
    monkeypatch.setattr(ex, "PARALLEL_MIN", 0)


def same_on_threads(build, pts):
    """``build(pts, workers=...)`` (a build module's ``triangulate``) on one and two threads:
    the same arrays and counters. Also used by ``test_flip_sides.py``."""
    one = build(pts, workers=1)
    two = build(pts, workers=2)
    for a, b in zip(one[1:5], two[1:5]):
        assert (a is None and b is None) or np.array_equal(a, b)
    assert one[-1] == two[-1]
    return one


def check_halves(pts, pieces=2, oracle=True):
    """The halves on one and two threads, then the default's (and brute force's)
    triangles through check()."""
    pts = np.ascontiguousarray(pts, dtype=np.float64)
    assert same_on_threads(sh.triangulate, pts)[-1]["pieces"] == pieces
    return same_as_default(pts, oracle, "sweephull")


@pytest.mark.parametrize("seed", range(2))
def test_random_points(forced, seed):
    tri = check_halves(np.random.default_rng(seed).random((30, 2)))
    assert tri.stats["join_triangles"] >= 2


@settings(max_examples=15, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=6, max_size=40))
def test_small_integer_sets(pts):
    # duplicates, collinear runs and cocircular squares; a collinear half sweeps all at once
    old = halves.HALVES_MIN, ex.PARALLEL_MIN
    halves.HALVES_MIN, ex.PARALLEL_MIN = 0, 0
    try:
        pts = np.array(pts, dtype=np.float64)
        one = sh.triangulate(pts, workers=1)
        check_halves(pts, pieces=one[-1]["pieces"])
    finally:
        halves.HALVES_MIN, ex.PARALLEL_MIN = old


def test_grid_splits_between_columns(forced):
    # every unit square cocircular; the median x is a column: it goes right, the gap's
    # chains are vertical runs of collinear hull points
    grid = np.array([(i, j) for i in range(9) for j in range(6)], dtype=float)
    tri = check_halves(grid, oracle=False)
    assert tri.triangles.shape[0] == 2 * 8 * 5


def test_duplicates_on_both_sides(forced):
    rng = np.random.default_rng(3)
    base = np.round(rng.random((50, 2)) * 10)
    pts = np.concatenate([base, base[::3], base[:4]])
    tri = check_halves(pts, oracle=False)
    assert tri.stats["duplicates"] == len(pts) - len(np.unique(pts, axis=0))


def test_cocircular_points(forced):
    a = np.arange(48) * (np.pi / 24)
    circle = np.column_stack([np.cos(a), np.sin(a)])
    check_halves(np.concatenate([circle, 0.5 * circle, [[0.0, 0.0]]]), oracle=False)
    check_halves(np.array([[5, 0], [-5, 0], [0, 5], [0, -5], [3, 4], [-3, 4], [3, -4],
                           [-3, -4], [4, 3], [-4, -3], [0, 0]], dtype=float))


@pytest.mark.parametrize("kind", TWO_LINES)
def test_points_on_two_lines(forced, kind):
    pts = two_lines(kind)
    pieces = sh.triangulate(np.ascontiguousarray(pts), workers=1)[-1]["pieces"]
    check_halves(pts, pieces=pieces)


def test_a_collinear_half_sweeps_everything_at_once(forced):
    # the left half (11 of 22 points) lies on one line: no seed there, one sweep of all
    left = np.column_stack([np.arange(11.0), np.arange(11.0) * 0.5])
    right = np.random.default_rng(5).random((11, 2)) * 10 + [11.0, 0.0]
    check_halves(np.concatenate([left, right]), pieces=1)
    # fewer than three points left of the median x (a column of equal x)
    column = np.column_stack([np.zeros(14), np.arange(14.0)])
    check_halves(np.concatenate([column, right]), pieces=1)


def test_counters_of_the_join(forced):
    pts = np.random.default_rng(7).random((500, 2))
    s = sh.triangulate(pts, workers=2)[-1]
    v = 500
    # slots at the end: the triangles and one ghost per hull edge, 2 (v + 1) - 4
    assert s["triangles_created"] - s["triangles_destroyed"] == 2 * v - 2
    assert s["pieces"] == 2 and 0 <= s["join_flips"] <= s["flips"]
    assert s["join_triangles"] >= 2 and s["fallback_inserts"] == 0
    assert s["incircle_exact"] <= s["incircle_calls"] and s["flips"] < s["incircle_calls"]


def test_sorted_order_is_lexicographic():
    rng = np.random.default_rng(2)
    # short runs (insertion sort) and runs of 17, 40 and 300 equal keys (merge sort, odd
    # and even numbers of passes), equal points among them
    key = np.concatenate([rng.integers(0, 50, 200), np.full(17, 60), np.full(40, 70),
                          np.full(300, 80)]).astype(float)
    pts = np.round(rng.random((key.size, 2)) * 4)
    perm = rng.permutation(key.size)
    key, pts = key[perm], np.ascontiguousarray(pts[perm])
    order = so.sorted_order(key, pts)
    rows = np.arange(key.size)
    assert np.array_equal(order, np.lexsort((rows, pts[:, 1], pts[:, 0], key)))


def test_extraction_on_two_threads(monkeypatch):
    monkeypatch.setattr(ex, "PARALLEL_MIN", 0)
    pts = np.random.default_rng(8).random((300, 2))
    n = len(pts)
    tv = np.empty(8 * n, dtype=np.int32)
    tn = np.empty(8 * n, dtype=np.int32)
    # the internal arrays of one sweep, extracted both ways
    spts = np.empty((n, 2))
    dup_of = np.full(n, -1, dtype=np.int32)
    hull = [np.empty(n, dtype=np.int32) for _ in range(3)]
    _, ntri, order = sh.sweep_points(pts, True, spts, tv, tn, dup_of, *hull,
                                     np.zeros(len(sh.STAT_NAMES), dtype=np.int64))
    labels = order.astype(np.int32)
    m = inc.count_real(tv, ntri)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull_ref = inc.extract(tv, tn, ntri, labels, triangles, neighbors,
                           np.empty(ntri, dtype=np.int32))
    for workers in (1, 2):
        t, nb, h = ex.extract_public(tv, tn, ntri, labels, workers)
        assert np.array_equal(t, triangles) and np.array_equal(nb, neighbors)
        assert np.array_equal(h, hull_ref)


def test_delaunay_passes_workers(forced, monkeypatch):
    # pydelaunay.delaunay hands its ``workers`` to the sweep-hull and to flip, whose arrays
    # do not depend on it
    import pydelaunay
    from pydelaunay.build import flip as fl, flip_lawson
    monkeypatch.setattr(flip_lawson, "SIDES_MIN", 0)
    seen = []
    for module in (sh, fl):
        real = module.usable_workers
        monkeypatch.setattr(module, "usable_workers",
                            lambda w, real=real: seen.append(w) or real(w))
    pts = np.random.default_rng(7).random((40, 2))
    runs = {(alg, w): pydelaunay.delaunay(pts, algorithm=alg, workers=w)
            for alg in ("sweephull", "flip") for w in (1, 2)}
    assert seen == [1, 2, 1, 2]
    for alg in ("sweephull", "flip"):
        assert np.array_equal(runs[alg, 1].triangles, runs[alg, 2].triangles)
        runs[alg, 2].check()
    same = [sorted(map(tuple, np.sort(runs[alg, 2].triangles, axis=1)))
            for alg in ("sweephull", "flip")]
    assert same[0] == same[1]
