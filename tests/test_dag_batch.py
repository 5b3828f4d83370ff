"""The history DAG's batched descent (``build.dag_kernel``): the descents of a window of
points interleaved and resumed at each insertion must make exactly the tests of one descent
from the root per point, whatever the window, also when the DAG fills up mid-batch and
grows; degenerate inputs against the brute-force oracle under every window."""
import numpy as np
import pytest

import pydelaunay
from brute import brute_delaunay, triangle_set
from pydelaunay.build import dag, dag_kernel
from pydelaunay.triangulation import _finish

WINDOWS = (1, 3, 32)


def run(pts, window, monkeypatch, nodes_per_point=None, order="brio"):
    monkeypatch.setattr(dag_kernel, "WINDOW", window)
    if nodes_per_point is not None:
        monkeypatch.setattr(dag, "NODES_PER_POINT", nodes_per_point)
    return _finish(pts, *dag.triangulate(pts, seed=3, order=order)).check()


@pytest.mark.parametrize("order", ["brio", "random"])
def test_every_window_makes_the_same_tests(monkeypatch, order):
    # window 1 is the plain descent from the root: the same triangles, hull and counters
    # (nodes visited, predicate calls, symbolic tests) for every other window
    pts = np.random.default_rng(21).random((400, 2))
    ref = run(pts, 1, monkeypatch, order=order)
    for window in WINDOWS[1:]:
        tri = run(pts, window, monkeypatch, order=order)
        assert np.array_equal(tri.triangles, ref.triangles)
        assert np.array_equal(tri.neighbors, ref.neighbors)
        assert np.array_equal(tri.hull, ref.hull)
        assert tri.stats == ref.stats, window


def test_growth_mid_batch_keeps_the_descents(monkeypatch):
    # no first allocation beyond the kernel's margin: the DAG fills up many times, at rows
    # that are not multiples of the window, and each resumed batch must go on unchanged
    n = 400
    pts = np.random.default_rng(22).random((n, 2))
    ref = run(pts, 1, monkeypatch)
    for window in (3, 32):
        tri = run(pts, window, monkeypatch, nodes_per_point=0)
        # more nodes than the first allocation (2n + 64, the margin only) held
        assert tri.stats["dag_nodes"] > 2 * n + 64
        assert np.array_equal(tri.triangles, ref.triangles)
        assert tri.stats == ref.stats


DEGENERATE = {
    "grid": np.array([(i, j) for i in range(7) for j in range(6)], dtype=float),
    # the twelve integer points of the circle x^2 + y^2 = 25, and its centre
    "cocircular": np.array([(5, 0), (-5, 0), (0, 5), (0, -5)]
                           + [(sx * a, sy * b) for a, b in ((3, 4), (4, 3))
                              for sx in (1, -1) for sy in (1, -1)] + [(0, 0)], dtype=float),
    "duplicates": np.repeat(np.array([[0, 0], [2, 0], [0, 2], [2, 2], [1, 1]], dtype=float),
                            3, axis=0),
    "collinear_hull": np.array([(x, 0) for x in range(8)] + [(3.5, 1), (3.5, -1)],
                               dtype=float),
}


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_degenerate_inputs_under_every_window(monkeypatch, name):
    pts = DEGENERATE[name]
    oracle = brute_delaunay(pts)
    default = pydelaunay.delaunay(pts)
    for window in WINDOWS:
        tri = run(pts, window, monkeypatch, nodes_per_point=0)
        assert triangle_set(tri.triangles) == oracle
        assert np.array_equal(tri.hull, default.hull)
        assert np.array_equal(tri.vertex_map, default.vertex_map)


def test_all_collinear_and_single_point(monkeypatch):
    line = np.column_stack([np.arange(9.0), 2 * np.arange(9.0)])
    for window in WINDOWS:
        monkeypatch.setattr(dag_kernel, "WINDOW", window)
        tri = pydelaunay.delaunay(line, algorithm="dag")
        assert tri.triangles.shape[0] == 0
        same = pydelaunay.delaunay(np.ones((5, 2)), algorithm="dag")
        assert same.triangles.shape[0] == 0 and same.stats["duplicates"] == 4
