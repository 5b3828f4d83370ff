"""Compile the package's largest numba kernels before the tests, split between two xdist
workers (see ``conftest.py``).

Nearly all of the suite's cold time is numba compiling (a profile of the numba compile
events of a cold ``pytest -n 2`` run: about 88 % of each worker's time), and the two workers
compiled the same large kernels at the same time: each worker compiled the refinement's
``refine_ordinary``, ``conform_ordinary`` and the segment insertion on its own, about a third
of its compile time. Here each worker compiles the two groups below in opposite orders,
by calling the public API on small inputs (so the kernels get the very signatures the tests
use). By the time a worker starts its second group, the other worker has compiled most of
it and numba's on-disk cache hands it over, so each large kernel is compiled about once.

The calls check nothing: the tests do. A call that fails here is ignored (the tests that use
it report the failure).
"""
import contextlib
import math
import warnings

import numpy as np

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
RING = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])


def _points(n=200, seed=0):
    return np.random.default_rng(seed).random((n, 2))


def _meshing():
    """Constrained triangulation and refinement: ordinary and extreme magnitudes, every
    insertion, sizes, holes and regions, and the refinement in parts."""
    import pydelaunay as pd
    from pydelaunay.refine import parts
    pts = np.concatenate([SQUARE, _points(40, 3)])
    segs = np.concatenate([RING, [[4, 5], [6, 7], [8, 9]]])
    for how in ("offcenter", "circumcenter", "centroid", "grid"):
        yield lambda how=how: pd.triangulate(SQUARE, RING, min_angle=30, max_area=0.01,
                                             insertion=how)

    def python_driver():
        # (small calls run in one compiled call, triangulation/mesh_small.py; the tests
        # compare it with the Python driver's kernels)
        from pydelaunay.triangulation import mesh as mesh_module
        mesh_module.SMALL_CALLS = False
        try:
            pd.triangulate(SQUARE, RING, min_angle=30, max_area=0.01)
        finally:
            mesh_module.SMALL_CALLS = True
    yield python_driver
    for scale in (1.0, 1e-300, 1e300):
        yield lambda s=scale: pd.triangulate(pts * s, segs)
    yield lambda: pd.triangulate(pts, segs, min_angle=25, conforming=True)
    hole = np.concatenate([SQUARE, 0.4 + 0.2 * SQUARE])
    hring = np.concatenate([RING, RING + 4])
    yield lambda: pd.triangulate(hole, hring, holes=[[0.5, 0.5]], min_angle=30,
                                 size=lambda x, y: 0.05 + 0.1 * x, grading=1.5)
    yield lambda: pd.triangulate(hole, hring, regions=[[0.1, 0.1, 1, 0.01]], min_angle=30)
    a = math.radians(2.0)
    wedge = np.array([[0, 0], [1, 0], [math.cos(a), math.sin(a)], [-0.5, 0.5]])
    yield lambda: pd.triangulate(wedge, [[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]],
                                 min_angle=30)

    def in_parts():
        saved = parts.PARTS_MIN
        parts.PARTS_MIN = 500
        try:
            pd.triangulate(SQUARE, RING, min_angle=30, max_area=1e-4)
        finally:
            parts.PARTS_MIN = saved
    yield in_parts
    yield lambda: pd.triangulate(SQUARE, RING, min_angle=30, max_area=0.01).smooth()


def _construction():
    """The construction algorithms on ordinary and tiny coordinates, their traces, the
    two-threaded divide and conquer, dynamic insertion and removal, and regular
    triangulations."""
    import pydelaunay as pd
    from pydelaunay.build import parallel
    pts = _points()
    algorithms = ("incremental", "dag", "bowyer-watson", "divide-conquer", "sweephull", "flip",
                  "lifting")
    for name in algorithms:
        yield lambda a=name: pd.delaunay(pts, algorithm=a)
        yield lambda a=name: pd.delaunay(pts * 1e-300, algorithm=a)
        yield lambda a=name: list(pd.trace(pts[:30], algorithm=a))

    def two_sides():
        saved = parallel.PARALLEL_MIN
        parallel.PARALLEL_MIN = 0
        try:
            pd.delaunay(pts, workers=2)
            pd.delaunay(pts * 1e-300, workers=2)
        finally:
            parallel.PARALLEL_MIN = saved
    yield two_sides

    def dynamic():
        tri = pd.delaunay(pts[:150])
        tri.insert(pts[150:])
        tri.remove(np.arange(0, 200, 7))
    yield dynamic
    yield lambda: pd.regular(pts, np.random.default_rng(1).random(len(pts)) * 0.01)
    yield lambda: pd.delaunay(pts).voronoi()


GROUPS = (_meshing, _construction)


def run(worker):
    """Compile group ``worker`` (0 or 1) first, then the other one."""
    order = GROUPS if worker % 2 == 0 else GROUPS[::-1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for group in order:
            for call in group():
                with contextlib.suppress(Exception):
                    call()
