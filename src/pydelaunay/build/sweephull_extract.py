"""The public arrays from a ghost-closed triangle array, on one or two threads (shared by
``sweephull.py`` and ``flip.py``).

The same arrays as ``incremental.extract`` (real triangles in slot order, vertices
relabelled, neighbours -1 across the hull, the hull from its smallest label), in two
passes over two halves of the slots, each half in a numba kernel compiled with
``nogil=True`` so that two Python threads really run at once:

1. each half numbers its real triangles from 0 (ghosts -1) and counts them;
2. each half writes its triangles, the first from 0 and the second from the first's
   count, looking up a neighbour's number in either half (a neighbour in the second half
   adds the first's count), and the hull successor of each ghost's edge.

The split of the slots depends only on their number, so one thread (the halves one after
the other) gives the same arrays as two. Then the hull loop, O(hull), on this thread.
"""
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit

from ..mesh.topology import GHOST, hull_loop
from .parallel import run_in_pool

# below this many triangle slots one thread is faster (thread start-up costs about as much
# as it saves); tests set it to 0 to run the two-thread path on small inputs
PARALLEL_MIN = 100_000


def usable_workers(workers=None):
    """``workers`` (None: the usable cores), at most 2."""
    if workers is None:
        try:
            workers = len(os.sched_getaffinity(0))
        except AttributeError:  # not on every platform
            workers = os.cpu_count() or 1
    return max(1, min(int(workers), 2))


def run_tasks(tasks, workers):
    """Results of the zero-argument ``tasks``, on ``workers`` threads (this one included)
    or one after the other."""
    if workers < 2 or len(tasks) < 2:
        return run_in_pool(None, tasks)
    with ThreadPoolExecutor(len(tasks) - 1) as pool:
        return run_in_pool(pool, tasks)


@njit(cache=True, inline="always")
def ghost_edge(tv, t):
    """The hull edge ``(x, y)`` of ghost ``t`` = ``(x, y, GHOST)`` in some rotation: the
    hull runs ``y -> x`` and the ghost lies to the left of ``x -> y``."""
    if tv[4 * t] == GHOST:
        return tv[4 * t + 1], tv[4 * t + 2]
    if tv[4 * t + 1] == GHOST:
        return tv[4 * t + 2], tv[4 * t]
    return tv[4 * t], tv[4 * t + 1]


@njit(cache=True, nogil=True)
def _number(tv, lo, hi, newid):
    """Number the real triangles among slots ``lo .. hi - 1`` from 0, ghosts -1; returns
    how many are real."""
    m = 0
    for t in range(lo, hi):
        if tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST:
            newid[t] = -1
        else:
            newid[t] = m
            m += 1
    return m


@njit(cache=True, nogil=True)
def _write(tv, tn, lo, hi, mid, offset, labels, newid, triangles, neighbors, hull_next):
    """Write the triangles of slots ``lo .. hi - 1`` (all below ``mid`` or all at or above
    it) and ``hull_next`` of their ghosts' edges; slots at or above ``mid`` are numbered
    from ``offset``. Returns the hull vertex of these ghosts with the smallest label, or
    -1."""
    base = 0 if lo < mid else offset
    first = -1
    for t in range(lo, hi):
        i = newid[t]
        if i < 0:
            x, y = ghost_edge(tv, t)
            hull_next[y] = x
            if first < 0 or labels[y] < labels[first]:
                first = y
            continue
        i += base
        for k in range(3):
            triangles[i, k] = labels[tv[4 * t + k]]
            s = tn[4 * t + k] >> 2
            j = newid[s]
            if j >= 0 and s >= mid:
                j += offset
            neighbors[i, k] = j
    return first


def extract_public(tv, tn, ntri, labels, workers=1):
    """``(triangles, neighbors, hull)`` from the first ``ntri`` slots of the ghost-closed
    ``tv`` / ``tn``, vertices relabelled by ``labels`` (int32, one per vertex): the arrays
    of ``incremental.extract``, on two threads when ``workers > 1`` and there are at least
    ``PARALLEL_MIN`` slots (the same arrays either way)."""
    mid = ntri // 2
    threads = workers if ntri >= PARALLEL_MIN else 1
    newid = np.empty(ntri, dtype=np.int32)
    m0, m1 = run_tasks([lambda: _number(tv, 0, mid, newid),
                        lambda: _number(tv, mid, ntri, newid)], threads)
    m = m0 + m1
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull_next = np.empty(labels.shape[0], dtype=np.int32)
    f0, f1 = run_tasks([
        lambda: _write(tv, tn, 0, mid, mid, m0, labels, newid, triangles, neighbors, hull_next),
        lambda: _write(tv, tn, mid, ntri, mid, m0, labels, newid, triangles, neighbors,
                       hull_next)], threads)
    first = f0 if f1 < 0 or (f0 >= 0 and labels[f0] < labels[f1]) else f1
    hull = hull_loop(hull_next, first, labels, ntri - m)
    return triangles, neighbors, hull
