"""Lawson's flips on the two sides then the seam (build/flip_lawson.py), forced on small
inputs by its threshold: the default's and brute force's triangles, the same arrays on one
and two threads, truthful counters; every triangulation through check()."""
import numpy as np
import pytest

import pydelaunay
from brute import triangle_set
from pydelaunay.build import flip
from pydelaunay.build import flip_lawson
from pydelaunay.build import sweephull_extract as ex
from test_build_divide_conquer import TWO_LINES, same_as_default, two_lines
from test_sweephull_halves import same_on_threads


@pytest.fixture
def forced(monkeypatch):
    monkeypatch.setattr(flip_lawson, "SIDES_MIN", 0)
    monkeypatch.setattr(ex, "PARALLEL_MIN", 0)


def check_sides(pts, oracle=True):
    pts = np.ascontiguousarray(pts, dtype=np.float64)
    same_on_threads(flip.triangulate, pts)
    return same_as_default(pts, oracle, "flip")


@pytest.mark.parametrize("seed", range(2))
def test_random_points(forced, seed):
    check_sides(np.random.default_rng(seed).random((30, 2)))


@pytest.mark.parametrize("kind", TWO_LINES)
def test_points_on_two_lines(forced, kind):
    check_sides(two_lines(kind))


def test_grid_duplicates_and_cocircular(forced):
    grid = np.array([(i, j) for i in range(8) for j in range(7)], dtype=float)
    tri = check_sides(np.concatenate([grid, grid[::5]]), oracle=False)
    assert tri.stats["duplicates"] == len(grid[::5])
    a = np.arange(40) * (np.pi / 20)
    circle = np.column_stack([np.cos(a), np.sin(a)])
    check_sides(np.concatenate([circle, 0.3 * circle, [[0.0, 0.0]]]), oracle=False)


def test_same_triangles_and_counters_as_the_single_loop(monkeypatch):
    pts = np.random.default_rng(4).random((400, 2))
    single = pydelaunay.delaunay(pts, algorithm="flip")
    monkeypatch.setattr(flip_lawson, "SIDES_MIN", 0)
    sides = pydelaunay.delaunay(pts, algorithm="flip").check()
    assert triangle_set(sides.triangles) == triangle_set(single.triangles)
    s = sides.stats
    # every tested edge is one incircle call; the sweep's counters are the single loop's
    assert s["edges_tested"] == s["incircle_calls"]
    assert s["sweep_flips"] == single.stats["sweep_flips"]
    assert s["orient2d_calls"] == single.stats["orient2d_calls"]
    # slots: 2 (v + 1) - 4 at the end, every flip makes two and destroys two
    assert s["triangles_created"] - s["triangles_destroyed"] == 2 * 400 - 2
    assert 0 < s["flips"] < s["incircle_calls"]
