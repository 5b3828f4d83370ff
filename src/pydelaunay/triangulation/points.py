"""The public objects: input validation and the :class:`Triangulation` that owns the arrays."""
import numbers
import os

import numpy as np

from ..build.incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, STAT_NAMES,
                                triangulate_sorted)
from ..build.order import gather_rows, insertion_order
from ..build import parallel
from ..build.small_points import SMALL_POINTS, small_delaunay
from ..mesh.validate import LEVELS, check_triangulation
from .derived import _Derived
from .dynamic import _Dynamic
from .quality import _Quality

__all__ = ["Triangulation", "delaunay", "as_points"]


def as_points(points, name="points"):
    """Validate ``points`` and return them as a C-contiguous float64 (n, 2) array (a copy).

    Raises
    ------
    ValueError
        For ragged or non-numeric data, a shape other than (n, 2), masked arrays, or a
        non-finite coordinate (naming the first offending row).
    """
    if isinstance(points, np.ma.MaskedArray) and np.ma.is_masked(points):
        raise ValueError(f"{name}: masked arrays are not supported (fill or drop the masked "
                         "rows first)")
    try:
        arr = np.asarray(points)
    except ValueError as exc:  # ragged nested sequences
        raise ValueError(f"{name} must be a rectangular (n, 2) array of numbers; the rows "
                         f"differ in length ({exc})") from None
    if arr.dtype == object:
        bad = _first_non_number(arr)
        if bad is not None:
            raise ValueError(f"{name} must contain only numbers; found {bad}")
        arr = arr.astype(np.float64)
    if arr.dtype.kind not in "biuf":
        kind = {"c": "complex numbers", "U": "strings", "S": "bytes", "M": "datetimes",
                "m": "timedeltas", "V": "structured records"}.get(arr.dtype.kind,
                                                                   str(arr.dtype))
        raise ValueError(f"{name} must contain real numbers, got {kind} (dtype {arr.dtype})")
    if arr.ndim != 2 or arr.shape[1] != 2:
        hint = ""
        if arr.ndim == 2 and arr.shape[0] == 2 and arr.shape[1] != 2:
            hint = "; did you pass the transpose? use points.T"
        elif arr.ndim == 1 and arr.size == 2:
            hint = "; a single point must be given as [[x, y]]"
        raise ValueError(f"{name} must have shape (n, 2), one row (x, y) per point; got shape "
                         f"{arr.shape}{hint}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty: at least one point is required")
    out = np.ascontiguousarray(arr, dtype=np.float64).copy()
    finite = np.isfinite(out)
    if not finite.all():
        row = int(np.nonzero(~finite.all(axis=1))[0][0])
        x, y = float(out[row, 0]), float(out[row, 1])
        raise ValueError(f"{name}[{row}] = ({x!r}, {y!r}) is not finite: NaN and infinite "
                         "coordinates cannot be triangulated")
    return out


def _first_non_number(arr):
    for idx, v in np.ndenumerate(arr):
        if not isinstance(v, numbers.Real):
            return f"{v!r} at index {idx}"
    return None


class Triangulation(_Dynamic, _Derived, _Quality):
    """A Delaunay triangulation of a 2D point set.

    Attributes
    ----------
    points : (n, 2) float64
        The input points, every row kept (duplicates included).
    triangles : (m, 3) int32
        Vertex rows of each triangle, counter-clockwise.
    neighbors : (m, 3) int32
        ``neighbors[t, i]`` is the triangle across the edge opposite ``triangles[t, i]``,
        -1 on the hull.
    hull : (h,) int32
        The convex hull as a counter-clockwise loop of vertex rows starting at its smallest
        row (every hull point, collinear ones included). For ``dimension == 1`` the two ends of
        the segment, for ``dimension == 0`` the single point.
    vertex_map : (n,) int32
        For each input row the row of the vertex representing it: itself, or for a duplicate
        the smallest row with the same coordinates.
    dimension : int
        2 for a proper triangulation, 1 when all points are collinear, 0 when they coincide.
    stats : dict
        Counters of the construction (predicate calls, exact fallbacks, flips, walk steps,
        duplicates, triangles created; each algorithm adds its own).
    algorithm : str
        The construction algorithm that made it (see ``delaunay``).

    Besides ``check()``, the drawing methods ``plot(ax=None, ...)`` (matplotlib) and
    ``to_svg(path=None, ...)`` are attached by the package from ``pydelaunay.plot``.
    """

    def __init__(self, points, triangles, neighbors, hull, vertex_map, dimension, stats,
                 edges=None):
        self.points = points
        self.triangles = triangles
        self.neighbors = neighbors
        self.hull = hull
        self.vertex_map = vertex_map
        self.dimension = dimension
        self.stats = stats
        self._edges = edges
        self.algorithm = "incremental"

    # scipy.spatial's names for the same arrays
    @property
    def simplices(self):
        return self.triangles

    @property
    def duplicates(self):
        """Input rows merged into another vertex (``vertex_map[i] != i``), ascending."""
        return np.nonzero(self.vertex_map != np.arange(self.vertex_map.size))[0]

    @property
    def edges(self):
        """Unique edges as an (e, 2) int32 array.

        For ``dimension == 2``: each edge once as (i, j) with i < j, sorted. For ``dimension
        == 1``: the chain of segments between consecutive distinct points along the line.
        """
        if self._edges is None:
            if self.triangles.shape[0] == 0:
                self._edges = np.empty((0, 2), dtype=np.int32)
            else:
                t = self.triangles
                e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
                e.sort(axis=1)
                key = e[:, 0].astype(np.int64) * self.points.shape[0] + e[:, 1]
                self._edges = e[np.unique(key, return_index=True)[1]].astype(np.int32)
        return self._edges

    def check(self, level="delaunay"):
        """Verify the triangulation with exact predicates, raising CheckError on failure.

        ``level`` is ``"combinatorial"`` (indices, neighbour symmetry, one disk whose boundary
        is ``hull``), ``"geometric"`` (adds: exact counter-clockwise triangles, convex hull,
        every distinct point a vertex) or ``"delaunay"`` (adds: exact empty-circle test on
        every interior edge). Returns ``self``.
        """
        if level not in LEVELS:
            raise ValueError(f"level must be one of {LEVELS}, got {level!r}")
        if self.dimension == 2:
            check_triangulation(self.points, self.triangles, self.neighbors, self.hull,
                                self.vertex_map, level)
        else:
            _check_low_dimension(self)
        return self

    def __repr__(self):
        return (f"<Triangulation: {self.points.shape[0]} points, "
                f"{self.triangles.shape[0]} triangles, dimension {self.dimension}>")


def _check_low_dimension(tri):
    from ..mesh.validate import CheckError
    from ..predicates import orient2d
    if tri.triangles.shape[0]:
        raise CheckError(f"check failed: dimension {tri.dimension} but it has triangles")
    vm = tri.vertex_map
    if np.any(vm[vm] != vm) or np.any(tri.points[vm] != tri.points):
        raise CheckError("check failed: vertex_map merges points with other coordinates")
    reps = np.nonzero(vm == np.arange(vm.size))[0]
    if tri.dimension == 0:
        if reps.size != 1:
            raise CheckError("check failed: dimension 0 but several distinct points")
        return
    p = tri.points
    a, b = tri.hull
    for v in reps:
        if orient2d(p[a, 0], p[a, 1], p[b, 0], p[b, 1], p[v, 0], p[v, 1]) != 0.0:
            raise CheckError(f"check failed: dimension 1 but point {v} is off the line")
    chain = tri.edges
    if chain.shape[0] != reps.size - 1:
        raise CheckError("check failed: the chain does not have one edge per gap")
    order = np.concatenate([chain[:, 0], chain[-1:, 1]])
    if sorted(order.tolist()) != reps.tolist():
        raise CheckError("check failed: the chain does not visit every distinct point once")
    q = p[order]
    step = np.diff(q, axis=0)
    if not np.all((step[:, 0] > 0) | ((step[:, 0] == 0) & (step[:, 1] > 0))):
        raise CheckError("check failed: the chain is not sorted along the line")


def _merge_duplicates(n, dup_rows):
    """vertex_map from an algorithm's duplicate records (``dup_rows[i]``: the input row of an
    equal point that row ``i`` was merged into, or -1), normalised so that each group of equal
    points is represented by its smallest input row."""
    vm = np.arange(n, dtype=np.int64)
    hits = np.nonzero(dup_rows >= 0)[0]
    vm[hits] = dup_rows[hits]
    # follow chains of merges (a duplicate of a duplicate) to their end
    while True:
        nxt = vm[vm]
        if np.array_equal(nxt, vm):
            break
        vm = nxt
    smallest = np.arange(n, dtype=np.int64)
    np.minimum.at(smallest, vm, np.arange(n))
    return smallest[vm].astype(np.int32), smallest.astype(np.int32)


def _low_dimension(points, status, stats):
    n = points.shape[0]
    # lexicographic order is the order along the line
    order = np.lexsort((points[:, 1], points[:, 0]))
    q = points[order]
    new_group = np.ones(n, dtype=bool)
    new_group[1:] = np.any(q[1:] != q[:-1], axis=1)
    group = np.cumsum(new_group) - 1
    first = np.full(group[-1] + 1, n, dtype=np.int64)
    np.minimum.at(first, group, order)
    vm = np.empty(n, dtype=np.int32)
    vm[order] = first[group]
    chain = first.astype(np.int32)
    stats["duplicates"] = int(n - chain.size)
    empty = np.empty((0, 3), dtype=np.int32)
    if status == SINGLE_POINT:
        return Triangulation(points, empty, empty.copy(), chain[:1].copy(), vm, 0, stats,
                             np.empty((0, 2), dtype=np.int32))
    edges = np.ascontiguousarray(np.stack([chain[:-1], chain[1:]], axis=1))
    hull = np.array([chain[0], chain[-1]], dtype=np.int32)
    return Triangulation(points, empty, empty.copy(), hull, vm, 1, stats, edges)


# small point sets in one compiled call (build/small_points.py; False: the Python path,
# which gives the same result)
SMALL_CALLS = True

ALGORITHMS = ("incremental", "dag", "bowyer-watson", "divide-conquer", "sweephull", "flip",
              "lifting", "brute")


def _build_stats(counters, triangles, hull):
    """The default algorithm's ``stats`` from its counters (``STAT_NAMES``) and a built
    triangulation."""
    stats = dict(zip(STAT_NAMES, counters.tolist()))
    # every slot still in use (real and ghost triangles) was created and never destroyed
    stats["triangles_destroyed"] = stats["triangles_created"] - triangles.shape[0] \
        - hull.shape[0]
    return stats


def _run_incremental(pts):
    """The default algorithm (``build/incremental.py``) in the common calling convention of
    the build modules: see ``_finish``."""
    order = insertion_order(pts)
    spts = gather_rows(pts, order)
    status, triangles, neighbors, hull, dup_of, counters = triangulate_sorted(
        spts, order.astype(np.int32))
    stats = _build_stats(counters, triangles, hull) if status == OK else \
        dict(zip(STAT_NAMES, counters.tolist()))
    dup_rows = np.full(pts.shape[0], -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[order[hits]] = order[dup_of[hits]]
    return status, triangles, neighbors, hull, dup_rows, stats


def _small_incremental(pts):
    """The default algorithm's :class:`Triangulation` of a small point set from one compiled
    call (``build/small_points.py``), the same as ``_run_incremental`` and ``_finish``
    give; None where they must run (duplicates, collinear input, coordinates that need the
    predicates for any input)."""
    status, triangles, neighbors, hull, counters = small_delaunay(pts)
    if status != OK:
        return None
    stats = _build_stats(counters, triangles, hull)
    # (the hull already starts at its smallest vertex, as _finish turns it)
    return Triangulation(pts, triangles, neighbors, hull,
                         np.arange(pts.shape[0], dtype=np.int32), 2, stats)


def _algorithm(name):
    """The ``triangulate(pts)`` function of a build module. Every build module exposes one
    with the same contract: ``pts`` is a validated (n, 2) float64 C-contiguous array with
    n >= 1; it returns ``(status, triangles, neighbors, hull, dup_rows, stats)`` with
    ``status`` one of OK / ALL_COLLINEAR / SINGLE_POINT (``build.incremental``), the public
    arrays in input rows (triangles counter-clockwise, neighbours -1 across the hull, the hull
    a counter-clockwise loop starting anywhere), ``dup_rows[i]`` the input row of an equal
    point row ``i`` was merged into (or -1) and ``stats`` a dict of counters. When the status
    is not OK only ``stats`` is used."""
    if name == "incremental":
        return _run_incremental
    if name not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(map(repr, ALGORITHMS))}; "
                         f"got {name!r}")
    import importlib
    module = importlib.import_module("." + name.replace("-", "_"), "pydelaunay.build")
    return module.triangulate


def _finish(pts, status, triangles, neighbors, hull, dup_rows, stats):
    n = pts.shape[0]
    if status in (SINGLE_POINT, ALL_COLLINEAR):
        return _low_dimension(pts, status, stats)
    if status != OK:  # EMPTY cannot happen: as_points refuses empty input
        raise RuntimeError(f"internal error: kernel status {status}")
    if not np.any(dup_rows >= 0):
        vertex_map = np.arange(n, dtype=np.int32)
    else:
        vertex_map, smallest = _merge_duplicates(n, dup_rows)
        if np.any(smallest[triangles] != triangles):
            triangles = smallest[triangles]
            hull = smallest[hull]
    start = int(np.argmin(hull))
    if start:
        hull = np.roll(hull, -start)
    return Triangulation(pts, triangles, neighbors, hull, vertex_map, 2, stats)


def delaunay(points, algorithm=None, workers=None):
    """Delaunay triangulation of a 2D point set, exact on every finite input.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Finite coordinates. Exact duplicates are merged (see ``vertex_map``); every distinct
        point becomes a vertex, however close to another.
    algorithm : str, optional
        One of ``ALGORITHMS``: ``"incremental"`` (BRIO/Hilbert order, walking location,
        flips), ``"dag"``, ``"bowyer-watson"``, ``"divide-conquer"``, ``"sweephull"``,
        ``"flip"``, ``"lifting"``, ``"brute"``. All return the same triangulation (ties are
        broken the same way); ``stats`` holds each one's counters. By default the fastest:
        ``"divide-conquer"`` on several threads when ``workers > 1`` and there are at least
        ``build.parallel.PARALLEL_MIN`` (50,000) points, else ``"incremental"``;
        ``tri.algorithm`` names the one that ran.
    workers : int, optional
        Threads to use: ``None`` (default) all cores, ``1`` this thread only. Three
        algorithms use two, from 50,000 points: ``"divide-conquer"`` (and the default when it
        picks it) sorts and triangulates the two sides of its first cut on two threads, then
        merges them; ``"sweephull"`` sweeps the two halves by x on two threads and joins
        them (the gap between their hulls filled, then Lawson's flips from it); ``"flip"``
        runs Lawson's flips on the two halves of the lexicographic triangulation on two
        threads, then from the triangles across the seam. The other algorithms ignore it.

    Returns
    -------
    Triangulation
        Deterministic: the same points give the same triangles. Ties among cocircular points
        are broken by a symbolic perturbation depending on coordinates only. With
        ``"divide-conquer"`` the arrays do not depend on ``workers`` either (every value
        gives the same arrays, in the same order), and likewise with ``"sweephull"`` and
        ``"flip"``; the default algorithm gives the same
        triangles for every ``workers``, numbered in another order when it switches.

    Raises
    ------
    ValueError
        For malformed points (see ``as_points``), an unknown ``algorithm``, or ``workers``
        not a positive integer.

    Examples
    --------
    >>> import pydelaunay
    >>> tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> tri.triangles.shape
    (2, 3)
    """
    if algorithm is not None:
        run = _algorithm(algorithm)
    # (validated now, but the cores counted only where they are used: counting them costs
    # a small call several microseconds)
    workers = None if workers is None else _workers(workers)
    pts = as_points(points)
    if algorithm is None:
        algorithm = "divide-conquer" if pts.shape[0] >= parallel.PARALLEL_MIN and \
            (workers or _workers(None)) > 1 else "incremental"
        run = _algorithm(algorithm)
    if SMALL_CALLS and algorithm == "incremental" and pts.shape[0] <= SMALL_POINTS:
        tri = _small_incremental(pts)
        if tri is not None:
            return tri
    if algorithm == "divide-conquer":
        result = parallel.triangulate(pts, workers or _workers(None))
    elif algorithm in ("sweephull", "flip"):
        result = run(pts, workers=workers or _workers(None))
    else:
        result = run(pts)
    tri = _finish(pts, *result)
    tri.algorithm = algorithm
    return tri


def _workers(workers):
    """``delaunay``'s ``workers`` validated: a positive int (None: the usable cores)."""
    if workers is None:
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except AttributeError:  # not on every platform
            return max(1, os.cpu_count() or 1)
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral):
        raise ValueError(f"workers must be a positive integer or None, got {workers!r}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1 (1: a single thread), got {workers}")
    return int(workers)
