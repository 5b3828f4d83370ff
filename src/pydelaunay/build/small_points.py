"""The default algorithm on a small point set in one compiled call: the insertion order
(``order.insertion_order``), the build (``incremental.triangulate_ordinary``) and the public
arrays (``incremental.extract``), the same kernels in the same order as
``triangulation.points._run_incremental``, so that the result is the same array for array.

Why: on twenty points the kernels take a few microseconds, and the Python between them
(about a dozen numpy calls and allocations of a microsecond or two each, three numba calls)
took three times that: ``delaunay`` of 20 points was 1.5x Triangle's whole call
(``benchmarks/bench_small.py``).

Only the plain case is handled: input whose coordinates need the predicates for any input,
duplicate points and collinear (or coincident) input return ``FALLBACK`` and the caller runs
the Python path, which merges the duplicates or gives the lower-dimensional result.
"""
import numpy as np
from numba import njit

from .incremental import OK, STAT_NAMES, count_real, extract, points_are_ordinary, \
    triangulate_ordinary
from .order import BRIO_SEED, _gather, brio_order

FALLBACK = -1
# the most points taken by the one compiled call (beyond them the Python between the
# kernels is a small share of the time, and the Python path allocates its large arrays
# with numpy, which asks for transparent huge pages)
SMALL_POINTS = 5_000


@njit(cache=True)
def small_delaunay(points):
    """``(status, triangles, neighbors, hull, stats)`` of ``points`` (validated, finite
    (n, 2) float64 with n >= 1): ``_run_incremental``'s arrays (the hull from its smallest
    label) and counters; ``status`` is ``FALLBACK`` (and the arrays empty) where the Python
    path must run."""
    n = points.shape[0]
    order = brio_order(points, np.int64(BRIO_SEED), np.empty(n, dtype=np.uint32),
                       np.empty(n, dtype=np.int64), np.empty(n, dtype=np.uint32),
                       np.empty(n, dtype=np.int64))
    spts = _gather(points, order, np.empty((n, 2), dtype=np.float64))
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    empty = np.empty((0, 3), dtype=np.int32)
    if not points_are_ordinary(spts):
        return FALLBACK, empty, empty, np.empty(0, dtype=np.int32), stats
    cap = max(2 * n, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    stack = np.empty(n + 8, dtype=np.int32)
    dup_of = np.empty(n, dtype=np.int32)
    for i in range(n):
        dup_of[i] = -1
    status, ntri = triangulate_ordinary(spts, tv, tn, stack, stats, dup_of)
    duplicates = False
    for i in range(n):
        duplicates |= dup_of[i] >= 0
    if status != OK or duplicates:
        return FALLBACK, empty, empty, np.empty(0, dtype=np.int32), stats
    m = count_real(tv, ntri)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    labels = np.empty(n, dtype=np.int32)
    for i in range(n):
        labels[i] = order[i]
    hull = extract(tv, tn, ntri, labels, triangles, neighbors, np.empty(ntri, dtype=np.int32))
    return OK, triangles, neighbors, hull, stats
