"""The two-threaded divide and conquer's result in the internal ghost-closed arrays.

``parallel.split_edges`` leaves the Delaunay triangulation as the primal half of a
quad-edge structure (L. Guibas, J. Stolfi, ACM TOG 4(2), 1985: ``q[4e]`` = Org(e),
``q[4e + 1]`` = Onext, ``q[4e + 2]`` = Oprev, ``e ^ 1`` the reverse). The layers that go on
changing a triangulation (segment insertion, refinement) work on the triangle arrays of
``mesh/topology.py`` instead: ``tv`` / ``tn`` with corners ``4t + k`` and the hull closed by
ghost triangles ``(a, b, GHOST)`` outside each hull edge ``b -> a``. This module reads the
edge array directly into that layout, on two threads where the work is linear in n:

1. one walk around the outer face (O(hull)): the face left of an outer edge ``x`` is
   outside the hull, so ``x`` gets the ghost ``(Org x, Dest x, GHOST)``, its corner 2 is
   stored in ``q[4x + 3]``, and consecutive ghosts (``Lnext`` along the outer face) are
   linked through their edges to the ghost vertex;
2. the faces, in two halves of the edge slots as in ``parallel._number_part`` (a triangle
   belongs to its smallest directed edge; the left half numbers up from 0, the right half
   down from m - 1): ``tv`` and each edge's corner in ``q[4e + 3]``, and one corner per
   vertex (each half into its own array, so that the choice does not depend on timing);
3. the links, again in two halves: ``tn[c]`` of edge ``x``'s corner is the corner of
   ``x ^ 1``, a real or ghost triangle's alike; each half also merges its range of vertex
   corners.

Vertices keep the divide and conquer's rows (its sorted order); the duplicates it dropped
fill the rows each side left free (so every input row has an internal vertex, as the
incremental path gives), each recorded in ``dup_of``.
"""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit

from ..mesh.topology import GHOST
from . import parallel


@njit(cache=True, nogil=True, _nrt=False)
def _outer_length(q, e0):
    """The number of edges of the outer face (left of ``e0 ^ 1``)."""
    start = e0 ^ 1
    x = start
    h = 0
    while True:
        h += 1
        x = q[4 * (x ^ 1) + 2]                                    # Lnext
        if x == start:
            return h


@njit(cache=True, nogil=True, _nrt=False)
def _ghosts(q, e0, m, tv, tn):
    """Ghost triangles ``m, m + 1, ...``, one per edge of the outer face in its order,
    linked to each other; each outer edge's ghost corner 2 goes to ``q[4x + 3]``."""
    start = e0 ^ 1
    x = start
    g = m
    while True:
        nx = q[4 * (x ^ 1) + 2]
        # x runs u -> w with the outside on its left: the hull edge is w -> u
        tv[4 * g] = q[4 * x]
        tv[4 * g + 1] = q[4 * (x ^ 1)]
        tv[4 * g + 2] = GHOST
        tv[4 * g + 3] = GHOST
        tn[4 * g + 3] = -1
        q[4 * x + 3] = 4 * g + 2
        g2 = m if nx == start else g + 1
        # the edge (w, GHOST), opposite u, is the next ghost's (GHOST, w), opposite its z
        tn[4 * g] = 4 * g2 + 1
        tn[4 * g2 + 1] = 4 * g
        g += 1
        x = nx
        if x == start:
            return


@njit(cache=True, nogil=True, _nrt=False)
def _number_part(q, lo, hi, tv, tn, tc, vt, first, step, m):
    """``tv`` rows ``first, first + step, ...`` for the triangles owned by directed edges
    ``lo..hi-1`` (see ``parallel._number_part``, whose argument for running beside the
    other half holds here), their corners in ``q[4e + 3]`` and ``vt``, ``tc`` cleared.
    Returns the count, or -1 when it would leave the array."""
    t = first
    got = 0
    for e in range(lo, hi):
        e1, e2 = parallel.owned_face(q, e)
        if e1 < 0:
            continue
        if t < 0 or t >= m:
            return -1
        a = q[4 * e]
        b = q[4 * e1]
        c = q[4 * e2]
        tv[4 * t] = a
        tv[4 * t + 1] = b
        tv[4 * t + 2] = c
        tv[4 * t + 3] = GHOST
        tn[4 * t + 3] = -1
        for k in range(4):
            tc[4 * t + k] = -1
        vt[a] = 4 * t
        vt[b] = 4 * t + 1
        vt[c] = 4 * t + 2
        parallel.corners_of_face(q, e, e1, e2, t)
        t += step
        got += 1
    return got


@njit(cache=True, nogil=True, _nrt=False)
def _link_part(q, lo, hi, tn, vt, vt_other, vlo, vhi):
    """``tn`` of the corners of directed edges ``lo..hi-1``; ``vt[v]`` of vertices
    ``vlo..vhi-1`` that the first half left without a corner from ``vt_other``. Returns
    -1 when an edge has no corner (an inconsistent edge structure), else 0."""
    for x in range(lo, hi):
        if q[4 * x] < 0:
            continue
        c = q[4 * x + 3]
        d = q[4 * (x ^ 1) + 3]
        if c < 0 or d < 0:
            return -1
        tn[c] = d
    for v in range(vlo, vhi):
        if vt[v] < 0:
            vt[v] = vt_other[v]
    return 0


@njit(cache=True, nogil=True)
def _place_duplicates(points, keys, below, dup_rows, spts, labels, start1, nv0, nv1, dup_of):
    """The input rows the sides dropped as duplicates into the free rows of their side
    (side 1: ``keys >= below``), each with ``dup_of`` the internal row of its equal kept
    point."""
    n = points.shape[0]
    where = np.empty(n, dtype=np.int32)       # input row -> internal row, kept rows only
    for i in range(nv0):
        where[labels[i]] = i
    for i in range(start1, start1 + nv1):
        where[labels[i]] = i
    free0 = nv0
    free1 = start1 + nv1
    for r in range(n):
        d = dup_rows[r]
        if d < 0:
            continue
        if keys[r] < below:
            i = free0
            free0 += 1
        else:
            i = free1
            free1 += 1
        spts[i, 0] = points[r, 0]
        spts[i, 1] = points[r, 1]
        labels[i] = r
        dup_of[i] = where[d]


def build_split_internal(points, capacity, workers=2):
    """Delaunay triangulation of validated (n, 2) float64 ``points`` by the two-sided
    divide and conquer (``parallel.split_edges``, on up to ``workers`` threads), in the
    internal arrays of ``incremental.build_internal`` with room for ``capacity`` vertices.

    Returns None where the root does not split or the points are all collinear (the
    caller's sequential build gives the answer there), else a dict: ``pts`` (``capacity``
    rows, internal vertex ``i < n`` at row ``i``), ``labels`` (internal vertex -> input
    row), ``tv``, ``tn``, ``tc`` (cleared), ``ntri``, ``vt`` (a corner per vertex, -1 for
    duplicates), ``dup_of`` (internal -> internal, or -1), ``dup_rows`` (input -> input,
    or -1), ``ordinary`` and ``stats``. The arrays depend only on the input, never on
    ``workers``."""
    n = points.shape[0]
    capacity = max(capacity, n)
    pool = ThreadPoolExecutor(min(workers, parallel.PIECES)) if workers > 1 else None
    try:
        return _convert(points, capacity, pool)
    finally:
        if pool is not None:
            pool.shutdown()


def _convert(points, capacity, pool):
    run = parallel.run_in_pool
    halves = parallel.split_edges(points, pool, rows=capacity)
    if halves is None:
        return None
    q, e0, nedges = halves.q, halves.e0, halves.nedges
    n = points.shape[0]
    nv = sum(halves.nv)
    h = _outer_length(q, e0)
    m = 2 * nv - 2 - h
    if m <= 0:
        return None            # why: every point on one line (no face): the caller decides
    cap = max(2 * capacity, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    tc = np.empty(4 * cap, dtype=np.int32)
    vt = np.full(capacity, -1, dtype=np.int32)
    vt_right = np.full(n, -1, dtype=np.int32)
    _ghosts(q, e0, m, tv, tn)
    ntri = m + h
    cut = nedges // 2
    got = run(pool, [lambda: _number_part(q, 0, cut, tv, tn, tc, vt, 0, 1, m),
                     lambda: _number_part(q, cut, nedges, tv, tn, tc, vt_right, m - 1, -1,
                                          m)])
    if min(got) < 0 or sum(got) != m:
        raise RuntimeError(f"internal error: {got} faces, expected {m}")
    half = n // 2
    ok = run(pool, [lambda: _link_part(q, 0, cut, tn, vt, vt_right, 0, half),
                    lambda: _link_part(q, cut, nedges, tn, vt, vt_right, half, n)])
    if min(ok) < 0:
        raise RuntimeError("internal error: an edge of the divide and conquer has no face")
    # the ghosts' and the free slots' ``tc`` (the faces' were cleared above)
    tc[4 * m:] = -1
    spts, labels = halves.spts, halves.labels
    dup_of = np.full(n, -1, dtype=np.int32)
    if nv < n:
        # why: duplicates have rows of their own, as in the incremental path
        _place_duplicates(points, halves.keys, np.uint32(halves.below), halves.dup_rows,
                          spts, labels, halves.starts[1], halves.nv[0], halves.nv[1], dup_of)
    stats = dict(halves.stats)
    stats["triangles_created"] = ntri
    # (int32 as the incremental path's labels: one compiled variant downstream, no copy)
    return dict(pts=spts, labels=labels, tv=tv, tn=tn, tc=tc, ntri=ntri,
                vt=vt, dup_of=dup_of, dup_rows=halves.dup_rows, ordinary=halves.ordinary,
                stats=stats)
