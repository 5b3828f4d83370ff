"""Divide-and-conquer Delaunay triangulation on two threads (issue 3, item 5).

The recursion of ``divide_conquer.py`` (L. Guibas, J. Stolfi, ACM TOG 4(2), 1985, section
8, with R. Dwyer's alternating cuts, Algorithmica 2, 1987) splits at its root into two
subproblems that share nothing until the final merge: the rows on either side of the
root's cut, each triangulated into its own range of edge slots. Here the two sides run on
two Python threads in numba kernels compiled with ``nogil=True``, so they really run at
once; the merge along the cut (the rising bubble, O(sqrt n) steps on uniform points) runs
after both, on the calling thread. Everything else that is linear in n is split too:

1. the bounds of each half of the rows (with the magnitudes that decide which predicates
   are exact on them), then the cell keys of each half, and their minimum and maximum,
   which give the root's cut without sorting: the highest bit in which any two keys differ is the highest
   bit of ``min ^ max``, and every key below ``(min >> bit | 1) << bit`` is on the left;
2. per side (one thread each): the side's rows in input order, their radix sort by key
   (each key carrying its row), the gather, the (x, y) order of runs of equal keys and the removal of duplicates (equal
   points have equal keys, so they are on one side), then ``_build`` on the side's rows;
3. the extraction of the public arrays in two halves of the edge slots: a triangle belongs
   to its smallest directed edge (so each is written by exactly one thread); the left half
   numbers its triangles upwards from 0 and the right half downwards from m - 1, so no
   thread waits for the other's count; a second pass over the slots, again in two halves,
   writes each neighbour entry once from the corners the first pass left in ``q[4e + 3]``.

The layout (which rows and slots each side gets, the split of the slots for the
extraction) depends only on the input, never on the number of threads: ``workers=1`` runs
the same steps one after the other and returns the same arrays. The left side's rows are
``0 .. nL - 1`` and the right side's ``nL .. n - 1`` (nL: rows, duplicates included, left
of the cut), each side's distinct points first, so the rows a side freed by dropping
duplicates stay unused; the right side's edge slots start at ``3 nL + 3`` (a side of k
points holds at most 3k edges at once, see ``divide_conquer.py``) and the slots between the
left side's last and that start are cleared before the extraction. The result is the
triangulation of ``divide_conquer.triangulate`` (same cuts below the root, same tie-breaks):
the same triangles and hull, numbered differently.

Where the root is not a cut by keys with at least two distinct points per side (all
points equal, one point alone beyond the cut) the sequential build runs.

The side kernels call ``divide_conquer``'s cached ``build_ordinary`` / ``build_any`` rather
than inlining ``_build`` once more: the GIL is released at our ``nogil`` entry and calls
between jitted functions are native calls, so the result is the same and the recursion is
compiled once for both modules (an inlined copy would compile it again for each predicate
pair, tens of seconds cold). As everywhere numba caches, delete the cache after editing a
callee.
"""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit

from . import divide_conquer as dc
from .incremental import ALL_COLLINEAR, OK, points_are_ordinary
from .order import point_bounds

# below this many points one thread is faster (thread start-up and the split passes cost
# about as much as they save; measured with benchmarks/bench_parallel.py)
PARALLEL_MIN = 50_000
PIECES = 2


# ---------------------------------------------------------------------------------------
# kernels, each run on one thread with the GIL released
@njit(cache=True, nogil=True, _nrt=False)
def _bounds_part(pts, lo, hi):
    """``order.point_bounds`` of rows ``lo..hi-1``: the bounds and the magnitudes that
    ``points_are_ordinary`` depends on."""
    return point_bounds(pts, lo, hi)


@njit(cache=True)
def _magnitudes_ordinary(low, high):
    """``points_are_ordinary`` of a point set whose smallest nonzero and largest coordinate
    magnitudes are ``low`` and ``high`` (it depends on nothing else)."""
    if high == 0.0:
        return True
    return points_are_ordinary(np.array([[high, low]]))


@njit(cache=True)
def _ordinary(pts):
    """``points_are_ordinary(pts)`` by way of ``_bounds_part`` (what the driver computes)."""
    b = _bounds_part(pts, 0, pts.shape[0])
    return _magnitudes_ordinary(b[4], b[5])


@njit(cache=True, nogil=True)
def _keys_part(pts, lo, hi, xmin, xmax, ymin, ymax, keys, dup_rows):
    """Cell keys of rows ``lo..hi-1`` (``divide_conquer._cell_keys`` on the whole set's
    bounds) and ``dup_rows[lo:hi] = -1`` (no duplicate yet); returns the keys' minimum and
    maximum."""
    dc._cell_keys(pts[lo:hi], xmin, xmax, ymin, ymax, keys[lo:hi])
    dup_rows[lo:hi] = -1
    kmin = keys[lo]
    kmax = keys[lo]
    for i in range(lo + 1, hi):
        kmin = min(kmin, keys[i])
        kmax = max(kmax, keys[i])
    return kmin, kmax


@njit(cache=True, _nrt=False)
def _count_below(keys, below):
    """The number of ``keys`` below ``below`` (the rows left of the root's cut)."""
    c = 0
    for i in range(keys.shape[0]):
        c += keys[i] < below
    return c


@njit(cache=True, nogil=True)
def _prepare_side(pts, keys, below, side, start, count, spts, labels, skeys, dup_rows):
    """Rows ``start .. start + count - 1`` of ``spts`` / ``labels`` / ``skeys`` receive the
    points of one side of the root's cut (side 0: key < ``below``, 1: the others), sorted as
    ``divide_conquer.triangulate`` sorts them (stable by key, then (x, y) within a key) and
    with duplicates dropped (recorded in ``dup_rows``). Returns the side's distinct count:
    they are the first rows of its range."""
    n = keys.shape[0]
    # branch-free compaction (the sides interleave at random in input order): every row is
    # written at ``j``, which advances past the side's rows only; one spare slot at the end
    rows = np.empty(count + 1, dtype=np.int32)
    k = np.empty(count + 1, dtype=np.uint32)
    j = 0
    for i in range(n):
        key = keys[i]
        rows[j] = i
        k[j] = key
        j += (key >= below) == (side == 1)
    rows = rows[:count]
    k = k[:count]
    p = spts[start:start + count]
    lab = labels[start:start + count]
    sk = skeys[start:start + count]
    dc.sort_gather(pts, k, rows, p, lab, sk)
    # why: points sharing a cell, in (x, y) order so that equal points are adjacent
    dc.sort_key_runs(p, lab, sk)
    return dc._drop_duplicates(p, lab, sk, dup_rows)


@njit(cache=True, nogil=True)
def side_ordinary(pts, keys, below, side, start, count, spts, labels, skeys, dup_rows, q, st,
                  bit, axis, frames, results, sample):
    """One side of the root: ``_prepare_side`` then, when it has two distinct points,
    ``divide_conquer.build_ordinary`` on its rows (precondition: ``points_are_ordinary``).
    Returns (distinct count, le, re)."""
    nv = _prepare_side(pts, keys, below, side, start, count, spts, labels, skeys, dup_rows)
    if nv < 2:
        return nv, -1, -1
    le, re = dc.build_ordinary(spts, labels, skeys, q, st, start, start + nv, bit, axis,
                               frames, results, sample)
    return nv, le, re


@njit(cache=True, nogil=True)
def side_any(pts, keys, below, side, start, count, spts, labels, skeys, dup_rows, q, st,
             bit, axis, frames, results, sample):
    """``side_ordinary`` with ``divide_conquer.build_any`` (any finite input)."""
    nv = _prepare_side(pts, keys, below, side, start, count, spts, labels, skeys, dup_rows)
    if nv < 2:
        return nv, -1, -1
    le, re = dc.build_any(spts, labels, skeys, q, st, start, start + nv, bit, axis, frames,
                          results, sample)
    return nv, le, re


@njit(cache=True, nogil=True, _nrt=False)
def _mark_outer(q, e0):
    """``q[4e + 3] = -1`` on every edge of the outer face (left of ``e0 ^ 1``)."""
    e = e0 ^ 1
    while q[4 * e + 3] != -1:
        q[4 * e + 3] = -1
        e = q[4 * (e ^ 1) + 2]


@njit(cache=True, inline="always")
def owned_face(q, e):
    """``(Lnext e, Lnext Lnext e)`` when ``e`` is the smallest directed edge of its face and
    the face is an unnumbered triangle (``q[4e + 3] == -2``), else ``(-1, -1)``: a deleted
    slot, the outer face (marked before) or a face another edge owns."""
    if q[4 * e] < 0 or q[4 * e + 3] != -2:
        return -1, -1
    e1 = q[4 * (e ^ 1) + 2]                                       # Lnext
    e2 = q[4 * (e1 ^ 1) + 2]
    if e1 < e or e2 < e:
        return -1, -1
    return e1, e2


@njit(cache=True, inline="always")
def corners_of_face(q, e, e1, e2, t):
    """Record in ``q[4x + 3]`` the corner ``4t + k`` of the face's edges in triangle ``t``
    (``t``'s vertices are the origins of ``e``, ``e1``, ``e2``): an edge is opposite the
    corner at the origin of the edge before it, so ``e`` is opposite 2, ``e1`` 0, ``e2``
    1."""
    q[4 * e1 + 3] = 4 * t
    q[4 * e2 + 3] = 4 * t + 1
    q[4 * e + 3] = 4 * t + 2


@njit(cache=True, nogil=True, _nrt=False)
def _number_part(q, lo, hi, labels, triangles, first, step):
    """Write the triangles owned by directed edges ``lo..hi-1`` (a triangle's owner is its
    smallest edge) as rows ``first, first + step, ...`` of ``triangles``, and each of their
    edges' corner ``4t + k`` (the edge is opposite corner k) into ``q[4e + 3]``. Returns the
    count, or -1 when it would leave the array (an inconsistent edge structure).

    Runs concurrently with the other half: it writes only the corners of its own
    triangles; an edge whose corner the other thread has written already is skipped, and
    one it has not reached yet is not the smallest of its triangle either way."""
    m = triangles.shape[0]
    t = first
    got = 0
    for e in range(lo, hi):
        e1, e2 = owned_face(q, e)
        if e1 < 0:
            continue
        if t < 0 or t >= m:
            return -1
        triangles[t, 0] = labels[q[4 * e]]
        triangles[t, 1] = labels[q[4 * e1]]
        triangles[t, 2] = labels[q[4 * e2]]
        corners_of_face(q, e, e1, e2, t)
        t += step
        got += 1
    return got


@njit(cache=True, nogil=True, _nrt=False)
def _link_part(q, lo, hi, neighbors):
    """``neighbors`` entries of the corners of directed edges ``lo..hi-1`` (both even:
    whole slots, an edge and its reverse together): the triangle of the reverse edge, -1
    on the hull. Each entry has exactly one edge."""
    for x in range(lo, hi, 2):
        if q[4 * x] < 0:
            continue                                          # a deleted slot
        c = q[4 * x + 3]
        d = q[4 * x + 7]
        if c >= 0:
            neighbors[c >> 2, c & 3] = (d >> 2) if d >= 0 else -1
        if d >= 0:
            neighbors[d >> 2, d & 3] = (c >> 2) if c >= 0 else -1


# ---------------------------------------------------------------------------------------
# the driver
def run_in_pool(pool, tasks):
    """Results of the zero-argument ``tasks``: the first on this thread, the others on the
    pool's threads (nogil kernels), or one after the other without a pool. The one task
    runner of the package's two-thread paths."""
    if pool is None:
        return [task() for task in tasks]
    futures = [pool.submit(task) for task in tasks[1:]]
    first = tasks[0]()
    return [first] + [f.result() for f in futures]


def triangulate(pts, workers=2):
    """Divide-and-conquer Delaunay triangulation of validated (n, 2) float64 points on up to
    ``workers`` threads, in the calling convention of ``triangulation._algorithm``.

    Inputs of fewer than ``PARALLEL_MIN`` points (read at each call), and those whose
    root is not a cut by keys with two distinct points per side, run
    ``divide_conquer.triangulate`` on this thread. Otherwise the two sides of the root's cut are sorted and built on two threads (one
    thread when ``workers == 1``, with the same result: the arrays depend only on the
    input). ``stats`` as ``divide_conquer.triangulate`` (both sides and the merge summed),
    plus ``pieces``: 2 when the root was split, else 1."""
    n = pts.shape[0]
    if n < max(PARALLEL_MIN, 2 * PIECES):
        return _sequential(pts)
    pool = ThreadPoolExecutor(min(workers, PIECES)) if workers > 1 else None
    try:
        return _split(pts, pool) or _sequential(pts)
    finally:
        if pool is not None:
            pool.shutdown()


def _sequential(pts):
    result = dc.triangulate(pts)
    result[-1]["pieces"] = 1
    return result


class Halves:
    """The state of a two-sided build after the merge (see ``split_edges``): the edge
    array ``q`` (directed edges ``0 .. nedges - 1``, ``e0`` a counter-clockwise hull edge),
    the sorted rows ``spts`` / ``labels`` (side 0's distinct points at ``0 .. nv[0] - 1``,
    side 1's at ``starts[1] .. starts[1] + nv[1] - 1``, the rows between unused), the cell
    ``keys`` of the input rows and the cut (``keys >= below``: side 1), ``dup_rows``,
    ``ordinary`` and the counters ``stats``."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def split_edges(pts, pool, rows=None):
    """The two sides built and merged into one edge array (a :class:`Halves`); None where
    the root does not split (see ``triangulate``). ``rows``: the rows of ``spts`` (at least
    n; more leave room for vertices added later by the caller)."""
    n = pts.shape[0]
    half = n // 2
    b0, b1 = run_in_pool(pool, [lambda: _bounds_part(pts, 0, half),
                                lambda: _bounds_part(pts, half, n)])
    bounds = (min(b0[0], b1[0]), max(b0[1], b1[1]), min(b0[2], b1[2]), max(b0[3], b1[3]))
    ordinary = _magnitudes_ordinary(min(b0[4], b1[4]), max(b0[5], b1[5]))
    keys = np.empty(n, dtype=np.uint32)
    dup_rows = np.empty(n, dtype=np.int64)
    (lo0, hi0), (lo1, hi1) = run_in_pool(pool, [
        lambda: _keys_part(pts, 0, half, *bounds, keys, dup_rows),
        lambda: _keys_part(pts, half, n, *bounds, keys, dup_rows)])
    kmin = int(min(lo0, lo1))
    diff = kmin ^ int(max(hi0, hi1))
    if diff == 0:
        return None            # why: every point in one finest cell: cut by medians
    bit = diff.bit_length() - 1
    below = ((kmin >> bit) | 1) << bit
    n_left = _count_below(keys, np.uint32(below))
    if n_left < 2 or n - n_left < 2:
        return None            # why: one point alone beyond the cut: cut by medians
    axis = 1 - (bit & 1)       # odd bits are x bits
    spts = np.empty((max(n, rows or 0), 2), dtype=np.float64)
    labels = np.empty(n, dtype=np.int32)
    skeys = np.empty(n, dtype=np.uint32)
    q = np.empty(8 * (4 * n + 6), dtype=np.int32)
    sts = [np.zeros(2 + len(dc.STAT_NAMES), dtype=np.int64) for _ in range(PIECES)]
    starts = (0, n_left)
    counts = (n_left, n - n_left)
    for s in range(PIECES):
        sts[s][dc.A_FREE] = -1
    sts[1][dc.A_NEXT] = 3 * n_left + 3
    side = side_ordinary if ordinary else side_any

    def run_side(s):
        return side(pts, keys, np.uint32(below), s, starts[s], counts[s], spts, labels, skeys,
                    dup_rows, q, sts[s], bit - 1, axis,
                    np.empty((dc.MAX_DEPTH, 5), dtype=np.int64),
                    np.empty((dc.MAX_DEPTH, 2), dtype=np.int64), np.empty((2, dc.SAMPLE)))

    (nv_left, ldo, ldi), (nv_right, rdi, rdo) = run_in_pool(pool, [lambda: run_side(0),
                                                          lambda: run_side(1)])
    if nv_left < 2 or nv_right < 2:
        return None            # why: a side of duplicates of one point: cut by medians
    # the slots between the left side's last and the right side's first: no edges
    q[8 * int(sts[0][dc.A_NEXT]):8 * (3 * n_left + 3)] = -1
    merge = dc.merge_ordinary if ordinary else dc.merge_any
    e0, _ = merge(spts, q, sts[1], ldo, ldi, rdi, rdo)
    stats = {name: int(sts[0][2 + k] + sts[1][2 + k]) for k, name in enumerate(dc.STAT_NAMES)}
    stats.update(flips=0, triangles_created=0, triangles_destroyed=0,
                 duplicates=int(n - nv_left - nv_right), pieces=PIECES)
    return Halves(q=q, nedges=2 * int(sts[1][dc.A_NEXT]), e0=e0, spts=spts, labels=labels,
                  keys=keys, below=below, starts=starts, nv=(nv_left, nv_right),
                  dup_rows=dup_rows, ordinary=bool(ordinary), stats=stats)


def _split(pts, pool):
    """The two-sided build and the public arrays; None where the root does not split."""
    halves = split_edges(pts, pool)
    if halves is None:
        return None
    q, e0, labels, stats = halves.q, halves.e0, halves.labels, halves.stats
    nv = sum(halves.nv)
    hull = np.empty(2 * nv, dtype=np.int32)
    h = dc._outer_face(q, e0, hull)
    m = 2 * nv - 2 - h
    if m <= 0:
        # why: every point on one line; G&S leaves the sorted chain and no face
        return ALL_COLLINEAR, None, None, None, halves.dup_rows, stats
    triangles, neighbors = _extract(q, halves.nedges, e0, labels, m, pool)
    stats["triangles_created"] = m
    return OK, triangles, neighbors, labels[hull[:h]], halves.dup_rows, stats


def _extract(q, nedges, e0, labels, m, pool):
    """The public arrays from directed edges ``0..nedges-1`` in two halves (see the module
    header): the left half's triangles numbered up from 0, the right half's down from
    m - 1."""
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    _mark_outer(q, e0)
    cut = nedges // 2
    got = run_in_pool(pool, [lambda: _number_part(q, 0, cut, labels, triangles, 0, 1),
                      lambda: _number_part(q, cut, nedges, labels, triangles, m - 1, -1)])
    if min(got) < 0 or sum(got) != m:
        raise RuntimeError(f"internal error: {got} faces, expected {m}")
    cut &= ~1
    run_in_pool(pool, [lambda: _link_part(q, 0, cut, neighbors),
                lambda: _link_part(q, cut, nedges, neighbors)])
    return triangles, neighbors
