"""Divide-and-conquer Delaunay triangulation with alternating cuts.

L. Guibas, J. Stolfi, *Primitives for the manipulation of general subdivisions and the
computation of Voronoi diagrams*, ACM TOG 4(2), 1985, section 8 (the recursive algorithm:
triangulate two halves separated by a line, find their lower common tangent, then stitch
them with the "rising bubble" that deletes the edges of either half whose circle the
next cross edge's candidate violates). R. Dwyer, *A faster divide-and-conquer algorithm for
constructing Delaunay triangulations*, Algorithmica 2, 1987: cut alternately by x and by y
so that every subproblem stays roughly square and the merges stay short (Triangle's
"alternating cuts", Shewchuk 1996).

Only the primal half of the quad-edge structure is kept: directed edges ``e`` and ``e ^ 1``
(its reverse, G&S's ``Sym``), their origin and the next / previous edge counter-clockwise
around the origin (``Onext`` / ``Oprev``). The faces are implied by that rotation system:
``Lnext(e) = Oprev(Sym(e))`` and ``Rprev(e) = Onext(Sym(e))``. One int32 array ``q`` holds
them interleaved, ``q[4e]`` = Org, ``q[4e + 1]`` = Onext, ``q[4e + 2]`` = Oprev (``q[4e + 3]``
is the triangle's corner during extraction): an edge and its reverse share half a cache line,
which the merge's pointer chase needs more than anything else.

Nodes are cut at the middle of their cell of a 2^16 x 2^16 grid over the points (Morton
keys sorted once: every cut is a binary search), which alternates x and y as Dwyer's
grid does; where a side would get fewer than two points, the subtree is cut at exact
medians in the lexicographic order instead. Halves are separated by the lexicographic order of the cut's axis ((x, y) or (y, x)),
which is the order along a direction tilted by an infinitesimal angle from the axis: a
genuine separating line, so the merge's proof holds with points sharing the cut's
coordinate (collinear points along a cut line). "Leftmost" and "rightmost" below are in
that order. Every decision is an exact orient2d or incircle sign; incircle ties (cocircular
points) are broken by the same symbolic perturbation as the default algorithm, so the
result is the unique triangulation ``delaunay`` returns.

Merging two triangulations built independently (for a parallel build, issue 3 item 5):
find the root's cut as ``_build`` does (the highest key bit that splits the sorted rows
into ``lo..mid-1`` and ``mid..hi-1``, ``_key_split``), then triangulate each side with
``build_ordinary(pts, labels, keys, q, st, lo, mid, bit - 1, axis, ...)`` (and ``mid, hi``) into
the same edge array ``q``, each with its own allocator state ``st`` on disjoint slot
ranges (``st[A_NEXT]`` = 0 for the left side and ``3 (mid - lo) + 3`` for the right one:
a side of k points never holds more than 3k edges at once), and stitch the two with
``merge_ordinary`` (``merge_halves``) and the right side's allocator; with room for 4n + 6 edges the cross
edges fit after the right side's range (a merge adds at most one per vertex).
``tests/test_build_divide_conquer.py`` does exactly this.
"""
import numpy as np
from numba import njit

from .dc_arrays import (KEY_BITS, _cell_keys, _drop_duplicates, _extract, _outer_face,
                        sort_gather, sort_key_runs)
from .dc_merge import (A_FREE, A_NEXT, S_CUTS_EXACT, S_HULL_STEPS, S_ORIENT, S_ORIENT_EXACT,
                       STAT_NAMES, _connect, _make_edge, _orient_v, _splice, merge_halves)
from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _incircle_any,
                          _incircle_ordinary, _orient_any, _orient_ordinary,
                          incircle_call, orient_call, points_are_ordinary)
from .tracelog import K_LEAF, NONE, event, relabel

LEAF = 3                 # subproblems of 2 or 3 points are triangulated directly
# frames of the explicit recursion stack: two per level (a node and its pending right
# half), with at most 32 levels of key bits and then log_{8/7}(n) < 170 of sampled cuts
MAX_DEPTH = 512
SAMPLE = 15              # rows sampled for a cut's pivot
SELECT_BELOW = 64        # smaller subproblems are cut at their exact median



# ---------------------------------------------------------------------------------------
# the cuts
@njit(cache=True, inline="always")
def _less(pts, i, j, axis):
    """Whether row ``i`` precedes row ``j`` in the lexicographic order of ``axis`` first."""
    a = pts[i, axis]
    b = pts[j, axis]
    return a < b or (a == b and pts[i, 1 - axis] < pts[j, 1 - axis])


@njit(cache=True, inline="always")
def _swap(pts, labels, i, j):
    x = pts[i, 0]
    y = pts[i, 1]
    pts[i, 0] = pts[j, 0]
    pts[i, 1] = pts[j, 1]
    pts[j, 0] = x
    pts[j, 1] = y
    t = labels[i]
    labels[i] = labels[j]
    labels[j] = t


@njit(cache=True, _nrt=False)
def _select(pts, labels, lo, hi, k, axis):
    """Reorder rows ``lo..hi-1`` so that the ``k - lo`` first in the lexicographic order of
    ``axis`` come first (Hoare's FIND with a median-of-three pivot; rows are distinct)."""
    left = lo
    right = hi - 1
    while right > left:
        mid = (left + right) >> 1
        # median of three moved to ``mid``; its coordinates are the pivot
        if _less(pts, mid, left, axis):
            _swap(pts, labels, mid, left)
        if _less(pts, right, mid, axis):
            _swap(pts, labels, right, mid)
            if _less(pts, mid, left, axis):
                _swap(pts, labels, mid, left)
        p1 = pts[mid, axis]
        p2 = pts[mid, 1 - axis]
        i = left
        j = right
        while i <= j:
            while pts[i, axis] < p1 or (pts[i, axis] == p1 and pts[i, 1 - axis] < p2):
                i += 1
            while pts[j, axis] > p1 or (pts[j, axis] == p1 and pts[j, 1 - axis] > p2):
                j -= 1
            if i <= j:
                _swap(pts, labels, i, j)
                i += 1
                j -= 1
        if k <= j:
            right = j
        elif k >= i:
            left = i
        else:
            break


@njit(cache=True, _nrt=False)
def _cut(pts, labels, lo, hi, axis, st, sample):
    """Split rows ``lo..hi-1`` (at least four) in two by the lexicographic order of ``axis``:
    reorder them and return ``mid`` with every row of ``lo..mid-1`` before every row of
    ``mid..hi-1`` and at least two rows on each side. ``sample`` is (2, SAMPLE) scratch.

    One partition pass around the median of an evenly spaced sample (the halves need not
    be equal, only separated); small or badly split subproblems are cut at their exact
    median by selection instead."""
    m = hi - lo
    if m >= SELECT_BELOW:
        # the sample's median by insertion sort on (key, tie-break) pairs
        k1 = sample[0]
        k2 = sample[1]
        step = m // SAMPLE
        for s in range(SAMPLE):
            r = lo + s * step + step // 2
            a = pts[r, axis]
            b = pts[r, 1 - axis]
            t = s
            while t > 0 and (k1[t - 1] > a or (k1[t - 1] == a and k2[t - 1] > b)):
                k1[t] = k1[t - 1]
                k2[t] = k2[t - 1]
                t -= 1
            k1[t] = a
            k2[t] = b
        p1 = k1[SAMPLE // 2]
        p2 = k2[SAMPLE // 2]
        # Hoare partition: rows before the pivot to the left, the pivot and after right
        i = lo
        j = hi - 1
        while True:
            while i <= j and (pts[i, axis] < p1 or (pts[i, axis] == p1
                                                     and pts[i, 1 - axis] < p2)):
                i += 1
            while i <= j and not (pts[j, axis] < p1 or (pts[j, axis] == p1
                                                         and pts[j, 1 - axis] < p2)):
                j -= 1
            if i >= j:
                break
            _swap(pts, labels, i, j)
            i += 1
            j -= 1
        if 8 * (i - lo) >= m and 8 * (hi - i) >= m:
            return i
    # why: a skewed sample (clustered input) would unbalance the recursion
    st[S_CUTS_EXACT] += 1
    mid = lo + m // 2
    _select(pts, labels, lo, hi, mid, axis)
    return mid


# ---------------------------------------------------------------------------------------
# the recursion
@njit(cache=True, _nrt=False, inline="always")
def _leaf(pts, labels, q, st, lo, m, axis, orient, log=None):
    """Triangulate rows ``lo..lo+m-1`` (m = 2 or 3) after sorting them in ``axis`` order;
    returns G&S's ``(le, re)``: the counter-clockwise hull edge out of the first vertex and
    the clockwise one out of the last."""
    if _less(pts, lo + 1, lo, axis):
        _swap(pts, labels, lo, lo + 1)
    if m == 2:
        event(log, K_LEAF, NONE, NONE, NONE, 2)
        a = _make_edge(q, st, lo, lo + 1, log)
        return a, a ^ 1
    if _less(pts, lo + 2, lo + 1, axis):
        _swap(pts, labels, lo + 1, lo + 2)
        if _less(pts, lo + 1, lo, axis):
            _swap(pts, labels, lo, lo + 1)
    event(log, K_LEAF, NONE, NONE, NONE, 3)
    a = _make_edge(q, st, lo, lo + 1, log)
    b = _make_edge(q, st, lo + 1, lo + 2, log)
    _splice(q, a ^ 1, b)
    s, x = _orient_v(pts, lo, lo + 1, lo + 2, orient)
    st[S_ORIENT] += 1
    st[S_ORIENT_EXACT] += x
    if s > 0.0:
        _connect(q, st, b, a, log)
        return a, b ^ 1
    if s < 0.0:
        c = _connect(q, st, b, a, log)
        return c ^ 1, c
    # why: three collinear points make the chain of two edges, no triangle
    return a, b ^ 1


@njit(cache=True, _nrt=False)
def _hull_extremes(pts, q, st, e0, axis):
    """Walk the whole hull from the counter-clockwise hull edge ``e0`` and return the
    counter-clockwise hull edge out of the first vertex and the clockwise one out of the
    last vertex in ``axis`` order (what the parent's merge needs after a cut on the other
    axis). A collinear chain is walked there and back: its ends are the extremes."""
    start = e0 ^ 1                      # exterior on its left: walk the outer face
    # each step reaches vertex Org(nx) by e and leaves it by nx: clockwise out of it is
    # nx, counter-clockwise out of it the reverse of e
    nx = q[4 * (start ^ 1) + 2]         # Lnext: the next clockwise hull edge
    lo_v = q[4 * nx]
    lo_e = start ^ 1
    hi_v = lo_v
    hi_e = nx
    e = nx
    steps = 1
    while e != start:
        nx = q[4 * (e ^ 1) + 2]
        steps += 1
        v = q[4 * nx]
        if _less(pts, v, lo_v, axis):
            lo_v = v
            lo_e = e ^ 1
        if _less(pts, hi_v, v, axis):
            hi_v = v
            hi_e = nx
        e = nx
    st[S_HULL_STEPS] += steps
    return lo_e, hi_e


@njit(cache=True, inline="always")
def _key_split(keys, lo, hi, bit):
    """First row of ``lo..hi-1`` whose key has ``bit`` set (the keys there are sorted and
    share every higher bit), by binary search."""
    mask = np.uint32(1) << np.uint32(bit)
    a = lo
    b = hi
    while a < b:
        c = (a + b) >> 1
        if keys[c] & mask:
            b = c
        else:
            a = c + 1
    return a


@njit(cache=True, _nrt=False, inline="always")
def _build(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample, orient,
           incircle, log=None):
    """Triangulate rows ``lo..hi-1`` of ``pts`` (distinct, at least two, sorted by their
    cell ``keys``, which share the bits above ``bit``) into ``q``. Returns G&S's
    ``(le, re)`` in the lexicographic order of axis ``want`` (0: x, 1: y), the parent's.

    A node is cut at the middle of its cell (``bit`` of the Morton keys: odd bits split x,
    even bits y, so the cuts alternate and the cells stay square, Dwyer's alternating cuts
    on his grid of cells): the rows are already in order and the cut is a binary search. A
    bit that leaves one side empty is skipped. When a side would hold fewer than two
    points, the node and its subtree are cut at exact medians instead (``_cut``, which
    reorders rows: below such a node the keys are stale and unused).
    ``frames`` (MAX_DEPTH, 5), ``results`` (MAX_DEPTH, 2) and ``sample`` (2, SAMPLE) are
    scratch: the recursion runs on these explicit stacks."""
    # frame: lo, hi, bit (>= 0: cut by keys; -1: by medians), want, mid (-1: not cut yet)
    frames[0, 0] = lo
    frames[0, 1] = hi
    frames[0, 2] = bit
    frames[0, 3] = want
    frames[0, 4] = -1
    sp = 1
    rp = 0
    while sp > 0:
        f = sp - 1
        lo = frames[f, 0]
        hi = frames[f, 1]
        want = frames[f, 3]
        m = hi - lo
        if m <= LEAF:
            le, re = _leaf(pts, labels, q, st, lo, m, want, orient, log)
            results[rp, 0] = le
            results[rp, 1] = re
            rp += 1
            sp -= 1
            continue
        bit = frames[f, 2]
        if frames[f, 4] < 0:
            mid = -1
            while bit >= 0:
                mid = _key_split(keys, lo, hi, bit)
                if lo < mid < hi:
                    break
                bit -= 1              # why: the whole cell is on one side of this cut
            if bit >= 0 and mid - lo >= 2 and hi - mid >= 2:
                axis = 1 - (bit & 1)  # odd bits are x bits
                frames[f, 2] = bit
                child_bit = bit - 1
            else:
                # why: one point alone on a side (or a cell of the finest level holding
                # several): cut this subtree at medians, alternating from the parent's axis
                axis = 1 - want
                mid = _cut(pts, labels, lo, hi, axis, st, sample)
                frames[f, 2] = -1 - axis
                child_bit = -1
            frames[f, 4] = mid
            frames[sp, 0] = mid
            frames[sp, 1] = hi
            frames[sp, 2] = child_bit
            frames[sp, 3] = axis
            frames[sp, 4] = -1
            frames[sp + 1, 0] = lo
            frames[sp + 1, 1] = mid
            frames[sp + 1, 2] = child_bit
            frames[sp + 1, 3] = axis
            frames[sp + 1, 4] = -1
            sp += 2
            continue
        axis = 1 - (bit & 1) if bit >= 0 else -1 - bit
        rp -= 2
        le, re = merge_halves(pts, q, st, results[rp, 0], results[rp, 1],
                              results[rp + 1, 0], results[rp + 1, 1], orient, incircle, log)
        if want != axis:
            # the parent cuts on the other axis: find its extremes on the hull
            le, re = _hull_extremes(pts, q, st, le, want)
        results[rp, 0] = le
        results[rp, 1] = re
        rp += 1
        sp -= 1
    return results[0, 0], results[0, 1]


# Entry points, one per pair of predicate helpers (see ``incremental.py``): the whole build
# (rows ``lo..hi-1`` with their ``bit`` and ``want`` as in ``_build``, so that a parallel
# build can call them on the two sides of the root's cut) and the merge alone.
@njit(cache=True, _nrt=False)
def build_ordinary(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample):
    """``_build`` with the "ordinary" predicates (precondition: ``points_are_ordinary``)."""
    return _build(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample,
                  _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def build_any(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample):
    """``_build`` for any finite input (guarded filters, big integers)."""
    return _build(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample,
                  _orient_any, _incircle_any)


@njit(cache=True)
def build_traced(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample, log):
    """``build_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    return _build(pts, labels, keys, q, st, lo, hi, bit, want, frames, results, sample,
                  orient_call, incircle_call, log)


@njit(cache=True, _nrt=False)
def merge_ordinary(pts, q, st, ldo, ldi, rdi, rdo):
    """``merge_halves`` with the "ordinary" predicates."""
    return merge_halves(pts, q, st, ldo, ldi, rdi, rdo, _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def merge_any(pts, q, st, ldo, ldi, rdi, rdo):
    """``merge_halves`` for any finite input."""
    return merge_halves(pts, q, st, ldo, ldi, rdi, rdo, _orient_any, _incircle_any)


def triangulate(pts, log=None):
    """Divide-and-conquer Delaunay triangulation of validated (n, 2) float64 points, in the
    calling convention of ``triangulation._algorithm``; ``log``: an event log to fill
    (``tracelog``: edge records), in input rows.

    ``stats``: predicate calls and exact fallbacks, ``edges_created`` / ``edges_deleted``
    (their difference is the final edge count), ``merges``, ``merge_steps`` (cross edges
    added by the rising bubbles), ``tangent_steps``, ``hull_walk_steps``,
    ``cuts_by_selection`` and ``triangles_created`` (the faces at the end: no triangle
    exists before)."""
    n = pts.shape[0]
    keys = np.empty(n, dtype=np.uint32)
    _cell_keys(pts, pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max(), keys)
    spts = np.empty((n, 2), dtype=np.float64)
    labels = np.empty(n, dtype=np.int32)
    skeys = np.empty(n, dtype=np.uint32)
    sort_gather(pts, keys, np.arange(n, dtype=np.int32), spts, labels, skeys)
    # why: points sharing a cell, in (x, y) order so that equal points are adjacent
    sort_key_runs(spts, labels, skeys)
    dup_rows = np.full(n, -1, dtype=np.int64)
    nv = _drop_duplicates(spts, labels, skeys, dup_rows)
    del keys
    stats = {name: 0 for name in STAT_NAMES}
    stats.update(flips=0, triangles_created=0, triangles_destroyed=0,
                 duplicates=int(n - nv))
    if nv == 1:
        return SINGLE_POINT, None, None, None, dup_rows, stats
    spts = spts[:nv]
    labels = labels[:nv]
    skeys = skeys[:nv]
    cap = 3 * nv + 6
    q = np.empty(8 * cap, dtype=np.int32)
    st = np.zeros(2 + len(STAT_NAMES), dtype=np.int64)
    st[A_FREE] = -1
    frames = np.empty((MAX_DEPTH, 5), dtype=np.int64)
    results = np.empty((MAX_DEPTH, 2), dtype=np.int64)
    build = build_ordinary if points_are_ordinary(spts) else build_any
    if log is None:
        e0, _ = build(spts, labels, skeys, q, st, 0, nv, KEY_BITS - 1, 0, frames, results,
                      np.empty((2, SAMPLE)))
    else:
        e0, _ = build_traced(spts, labels, skeys, q, st, 0, nv, KEY_BITS - 1, 0, frames,
                             results, np.empty((2, SAMPLE)), log)
        # rows are only reordered before their edges are made: the final labels hold
        relabel(log, labels)
    for k, name in enumerate(STAT_NAMES):
        stats[name] = int(st[2 + k])
    # a collinear chain's outer face runs along it and back: 2 (nv - 1) edges
    hull = np.empty(2 * nv, dtype=np.int32)
    h = _outer_face(q, e0, hull)
    m = 2 * nv - 2 - h
    if m <= 0:
        # why: every point on one line; G&S leaves the sorted chain and no face
        return ALL_COLLINEAR, None, None, None, dup_rows, stats
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    got = _extract(q, int(st[A_NEXT]), e0, labels, triangles, neighbors)
    if got != m:
        raise RuntimeError(f"internal error: {got} faces, expected {m}")
    stats["triangles_created"] = m
    return OK, triangles, neighbors, labels[hull[:h]], dup_rows, stats
