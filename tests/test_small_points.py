"""The one compiled call of ``delaunay`` on a small point set (``build/small_points.py``):
the same Triangulation, array for array and counter for counter, as the Python path of the
default algorithm, and that path wherever the compiled call gives up."""
import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.build import small_points
from pydelaunay.triangulation import points as points_module


@pytest.fixture
def spy(monkeypatch):
    """The status of each compiled call (0: done, -1: handed to the Python path)."""
    seen = []
    kernel = points_module.small_delaunay

    def spied(pts):
        got = kernel(pts)
        seen.append(int(got[0]))
        return got
    monkeypatch.setattr(points_module, "small_delaunay", spied)
    return seen


def _both(pts, **kw):
    points_module.SMALL_CALLS = False
    try:
        slow = pd.delaunay(pts, **kw)
    finally:
        points_module.SMALL_CALLS = True
    return pd.delaunay(pts, **kw), slow


def _assert_same(a, b):
    assert set(vars(a)) == set(vars(b))
    for key, x in vars(a).items():
        y = vars(b)[key]
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape, key
            assert np.array_equal(x, y), key
        elif key == "stats":
            assert list(x.items()) == list(y.items())
        else:
            assert x == y, key


RNG = np.random.default_rng(8)
DONE = [
    ("three points", np.array([[0, 0], [1, 0], [0, 1]], dtype=float)),
    ("twenty random points", RNG.random((20, 2))),
    ("a 6 x 6 grid (cocircular quadruples)",
     np.stack(np.meshgrid(np.arange(6.0), np.arange(6.0)), -1).reshape(-1, 2)),
    ("points on a circle", np.stack([np.cos(np.arange(40) * 0.157),
                                     np.sin(np.arange(40) * 0.157)], 1)),
    ("a tight cluster and a far point (runs of equal keys)",
     np.vstack([RNG.random((300, 2)) * 1e-9, [[1.0, 1.0]]])),
    ("large coordinates", RNG.random((50, 2)) * 1e12 + 1e15),
]
HANDED = [
    ("a duplicate", np.array([[0, 0], [1, 0], [0, 1], [1, 0]], dtype=float)),
    ("collinear points", np.array([[0, 0], [1, 1], [2, 2], [3, 3]], dtype=float)),
    ("one point", np.array([[0.5, 0.5]])),
    ("tiny coordinates", RNG.random((10, 2)) * 2.0 ** -200),
]


@pytest.mark.parametrize("name,pts", DONE, ids=[c[0] for c in DONE])
def test_the_compiled_call_gives_the_python_paths_triangulation(spy, name, pts):
    fast, slow = _both(pts)
    assert spy == [0]
    _assert_same(fast, slow)
    fast.check()
    assert fast.algorithm == "incremental"


@pytest.mark.parametrize("name,pts", HANDED, ids=[c[0] for c in HANDED])
def test_the_python_path_takes_over_where_the_compiled_call_gives_up(spy, name, pts):
    fast, slow = _both(pts)
    assert spy == [small_points.FALLBACK]
    _assert_same(fast, slow)
    fast.check()


def test_random_sets_with_and_without_duplicates_give_the_python_paths_result(spy):
    rng = np.random.default_rng(3)
    done = 0
    for trial in range(40):
        n = int(rng.integers(3, 120))
        pts = rng.random((n, 2))
        if trial % 2:
            pts = np.round(pts * 6) / 6         # duplicates and cocircular points
        fast, slow = _both(pts)
        _assert_same(fast, slow)
        fast.check()
        done += spy[-1] == 0
    assert 10 <= done < 40


def test_the_explicit_incremental_algorithm_takes_it_and_the_others_do_not(spy):
    pts = RNG.random((30, 2))
    pd.delaunay(pts, algorithm="incremental")
    assert spy == [0]
    tri = pd.delaunay(pts, algorithm="divide-conquer")
    assert spy == [0] and tri.algorithm == "divide-conquer"


def test_above_the_threshold_the_python_path_runs(spy, monkeypatch):
    pts = RNG.random((30, 2))
    monkeypatch.setattr(points_module, "SMALL_POINTS", 29)
    tri = pd.delaunay(pts)
    assert spy == []
    tri.check()


def test_the_input_is_copied_not_kept():
    pts = RNG.random((25, 2))
    tri = pd.delaunay(pts)
    assert not np.shares_memory(tri.points, pts)
    pts[:] = 0.0
    tri.check()
