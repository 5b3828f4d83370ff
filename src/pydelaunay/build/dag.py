"""Randomized incremental Delaunay triangulation with the history DAG for point location.

de Berg, Cheong, van Kreveld, Overmars, *Computational Geometry* (3rd ed.), sections 9.3-9.4:
the points are inserted in a random order (by default a biased randomized one, BRIO: see
``triangulate``) into a triangle containing them all; each point is located by descending
the history DAG (every triangle ever made, pointing to the ones
that replaced it), the triangle (or the two sharing an edge) containing it is split, and
LegalizeEdge flips the illegal edges opposite it.

The bounding triangle is symbolic, as at the end of the book's section 9.3 (which keeps the
highest input point as one corner; the lecture notes make all three corners symbolic):
three points ``p_-1``, ``p_-2``, ``p_-3`` that are never given coordinates. Our model of
them (chosen so that every test is a comparison of real coordinates, and checked in the
tests against big-number coordinates) is

    p_-1 = R1 (1, -t),   p_-2 = R2 (-1, -t),   p_-3 = R3 (-t, 1),

with ``t`` infinitesimal and ``1/t << R1 << R2 << R3`` infinite (each far beyond any power
of the previous): far east, far west (both slightly south) and far north; ``(p_-1, p_-3,
p_-2)`` is counter-clockwise and contains every point.

* Point location (the book's lexicographic rules): a real point q lies left of the line
  from a real point a to ``p_-1`` iff q is above a, or level with it and to its right; left
  of a -> ``p_-2`` iff q is below a, or level and to its right; left of a -> ``p_-3`` iff q is
  to the left of a, or on its vertical and below it. A line through two symbolic points is
  a side of the bounding triangle: every real point is inside.
* LegalizeEdge (the modified illegal-edge test, by the negative indices): the edge p_i p_j,
  with the new (real) point p_k on one side and p_l on the other, is

  1. legal if it is an edge of the bounding triangle;
  2. illegal iff p_k is inside the circle of p_i, p_j, p_l (the perturbed incircle, the
     tie-break of the default ``incremental.py``) if i, j, l are all real;
  3. legal if the most negative of i, j, l is l (the farthest point is outside the circle);
  4. if it is i or j: illegal -- the book's "legal iff min(k, l) < min(i, j)" -- *provided*
     the quadrilateral is convex at the other endpoint, which the book takes for granted.
     It is not on degenerate input (a collinear hull run, a point level with a hull
     vertex), where flipping would make crossing edges. The limit of the incircle
     determinant in the model above gives the exact condition: with the farthest point at
     j the edge is illegal iff orient(i, l, k) > 0 (at i: orient(l, j, k) > 0), an
     orientation with at most two symbolic points, so a lexicographic rule again, or an
     exact orient2d of real points (zero: i lies on the segment l k, the edge stays).

Because every decision is the limit of an exact predicate on one configuration of real and
far points, the result is the Delaunay triangulation of the points and the three far
points; its real triangles are exactly the (perturbed, unique) Delaunay triangulation of
the input, whose union is the convex hull with every collinear hull point a vertex. No
repair of the hull is needed (``check()`` verifies it in the tests).

Internally the bounding triangle is itself closed by the ghost vertex of ``mesh.topology``
(three triangles outside its sides, never tested nor changed), so the topology primitives
apply unchanged. The DAG is a flat array of binary decision nodes, located by a batched
descent (both in ``dag_kernel``); the symbolic rules are in ``dag_symbolic``.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, hull_loop, init_triangle, nxt, prv
from .order import gather_rows, insertion_order
from .incremental import ALL_COLLINEAR, OK, SINGLE_POINT, points_are_ordinary
from .tracelog import relabel
from .dag_symbolic import (S_CREATED, S_DUPLICATES, S_NODES, S_ORIENT, S_SYMBOLIC,
                           STAT_NAMES, SYM1, SYM2, SYM3, symbolic_tests)
from . import dag_kernel
from .dag_kernel import NEED_SPACE, ST_NEXT, ST_NODES, ST_SLOTS

# the names the tests and the benchmarks use, some defined in the modules of the kernel
__all__ = ["triangulate", "symbolic_tests", "STAT_NAMES", "S_ORIENT", "S_SYMBOLIC", "GHOST",
           "SYM1", "SYM2", "SYM3", "SEED", "NODES_PER_POINT"]

NODES_PER_POINT = 12     # first allocation of DAG nodes, besides the kernel's margin
SEED = 0x5EED


@njit(cache=True)
def _start(tv, tn, links):
    """The bounding triangle (p_-1, p_-3, p_-2) in slot 0 (three ghosts outside it in slots
    1-3) and the DAG's root. Returns the slot count."""
    ntri = init_triangle(tv, tn, SYM1, SYM3, SYM2)
    dag_kernel._leaf(links, tv, 0, 0)
    return ntri


@njit(cache=True)
def _number_real(tv, ntri, newid):
    """Number the real triangles (no symbolic or ghost vertex) in slot order into
    ``newid`` (-1 for the others); returns their count."""
    m = 0
    for t in range(ntri):
        if tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0:
            newid[t] = m
            m += 1
        else:
            newid[t] = -1
    return m


@njit(cache=True)
def _extract(tv, tn, ntri, labels, triangles, neighbors, newid):
    """The real triangles numbered by ``_number_real``, relabelled by ``labels``, their
    neighbours (-1 across the hull) and the hull loop, in one pass over the slots."""
    hull_next = np.full(labels.shape[0], -1, dtype=np.int32)
    first = -1
    nh = 0
    for t in range(ntri):
        i = newid[t]
        if i < 0:
            continue
        for k in range(3):
            triangles[i, k] = labels[tv[4 * t + k]]
            j = newid[tn[4 * t + k] >> 2]
            neighbors[i, k] = j
            if j < 0:
                # a hull edge, counter-clockwise from the corner after k to the one before
                first = tv[4 * t + nxt(k)]
                hull_next[first] = tv[4 * t + prv(k)]
                nh += 1
    return hull_loop(hull_next, first, labels, nh)


def triangulate(pts, seed=SEED, order="brio", log=None):
    """Delaunay triangulation of ``pts`` by randomized incremental insertion with the history
    DAG (the calling convention of ``triangulation._algorithm``).

    Parameters
    ----------
    pts : (n, 2) float64, C-contiguous, finite, n >= 1
    seed : int
        Seed of the random insertion order (the result does not depend on it; the counters
        do).
    order : {"brio", "random"}
        ``"random"``: a uniformly random permutation, the order of the book's analysis
        (expected 9n + 1 triangles created, O(log n) expected nodes visited per point).
        ``"brio"`` (default): a biased randomized insertion order (Amenta, Choi, Rote 2003:
        random rounds of doubling size, Hilbert order inside each), which keeps the
        expected O(n log n) bounds while consecutive descents share their DAG paths in
        cache: at a million uniform points the build was measured 3-5x faster than in
        random order, whose nodes are cold in memory (before the batched descent of
        ``dag_kernel``, which hides part of those misses in both orders).
    log : optional
        An event log to fill (``tracelog``), in input rows; the symbolic vertices keep
        their negative indices.

    Returns
    -------
    (status, triangles, neighbors, hull, dup_rows, stats)
    """
    n = pts.shape[0]
    if order == "brio":
        order = insertion_order(pts, seed)
    elif order == "random":
        order = np.random.default_rng(seed).permutation(n)
    else:
        raise ValueError(f"order must be 'brio' or 'random', got {order!r}")
    # rows are stored in insertion order: the vertices of the DAG's upper levels, which
    # every descent visits, then share few cache lines (storing them along a Hilbert curve
    # instead was measured 2x slower in random order)
    spts = gather_rows(pts, order)
    cap_slots = 2 * n + 4
    tv = np.empty(4 * cap_slots, dtype=np.int32)
    tn = np.empty(4 * cap_slots, dtype=np.int32)
    # one node per triangle created (at most 9n + 1 in expectation, book section 9.4) and
    # two helpers per split (about 11n in all), plus the kernel's margin for one insertion
    # (2n + 8), so that growth is the exception; untouched pages cost nothing
    links = np.empty(4 * (NODES_PER_POINT * n + 2 * n + 64), dtype=np.int32)
    window = 1 if log is not None else dag_kernel.WINDOW
    at = np.empty(window, dtype=np.int32)
    work = np.empty(window, dtype=np.int32)
    stack = np.empty(n + 8, dtype=np.int32)
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    dup_of = np.full(n, -1, dtype=np.int32)
    state = np.zeros(5, dtype=np.int64)
    state[ST_SLOTS] = _start(tv, tn, links)
    state[ST_NODES] = 1
    stats[S_CREATED] = 1
    if log is None:
        build = (dag_kernel.build_ordinary if points_are_ordinary(spts)
                 else dag_kernel.build_any)
    else:
        def build(*args):
            return dag_kernel.build_traced(*args, log)
    # the descent reads the rows through a flat view (no stride arithmetic per step)
    xy = spts.reshape(-1)
    while build(spts, xy, tv, tn, state, links, at, work, stack, stats, dup_of) == NEED_SPACE:
        used = int(state[ST_NODES])
        links = np.concatenate([links[:4 * used], np.empty(4 * used, dtype=np.int32)])
    assert state[ST_NEXT] == n
    del links, stack
    if log is not None:
        relabel(log, order)
    ntri = int(state[ST_SLOTS])
    stats[S_NODES] = stats[S_CREATED]
    counters = {name: int(v) for name, v in zip(STAT_NAMES, stats)}
    dup_rows = np.full(n, -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[order[hits]] = order[dup_of[hits]]
    distinct = n - int(stats[S_DUPLICATES])
    if distinct == 1:
        return SINGLE_POINT, None, None, None, dup_rows, counters
    newid = np.empty(ntri, dtype=np.int32)
    m = _number_real(tv, ntri, newid)
    if m == 0:
        # every point on one line: only triangles with a symbolic vertex exist
        return ALL_COLLINEAR, None, None, None, dup_rows, counters
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull = _extract(tv, tn, ntri, order.astype(np.int32), triangles, neighbors, newid)
    return OK, triangles, neighbors, hull, dup_rows, counters
