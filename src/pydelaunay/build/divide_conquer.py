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

from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _incircle_any,
                          _incircle_ordinary, _orient_any, _orient_ordinary,
                          incircle_call, orient_call, points_are_ordinary)
from .order import radix_argsort
from .tracelog import (EDGE_ADDED, EDGE_REMOVED, K_DELETE_EDGE, K_LEAF, K_MERGE, K_MERGE_STEP,
                       NONE, edge, event, relabel)

# the allocator state, then the counters, in the ``st`` array
A_FREE, A_NEXT, S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_CREATED_E, \
    S_DELETED_E, S_MERGES, S_MERGE_STEPS, S_TANGENT_STEPS, S_HULL_STEPS, S_CUTS_EXACT = \
    range(13)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "edges_created", "edges_deleted", "merges", "merge_steps", "tangent_steps",
              "hull_walk_steps", "cuts_by_selection")
KEY_BITS = 32            # cells: 2^16 per axis
LEAF = 3                 # subproblems of 2 or 3 points are triangulated directly
# frames of the explicit recursion stack: two per level (a node and its pending right
# half), with at most 32 levels of key bits and then log_{8/7}(n) < 170 of sampled cuts
MAX_DEPTH = 512
SAMPLE = 15              # rows sampled for a cut's pivot
_gaps = [1, 4, 10, 23, 57, 132, 301, 701]
while _gaps[-1] < 2 ** 31:
    _gaps.append(int(_gaps[-1] * 2.25))
SHELL_GAPS = tuple(reversed(_gaps))
SELECT_BELOW = 64        # smaller subproblems are cut at their exact median


# ---------------------------------------------------------------------------------------
# the edge structure: q[4e] = Org(e), q[4e + 1] = Onext(e), q[4e + 2] = Oprev(e)
@njit(cache=True, inline="always")
def _make_edge(q, st, a, b, log=None):
    """A new isolated edge a -> b (G&S MakeEdge); returns its directed index (even).

    Edge slots come from the free list ``st[A_FREE]`` (deleted edges, chained through their
    Onext) and then from ``st[A_NEXT]`` upwards. A planar graph on n vertices has at most
    3n - 6 edges, so 3n slots never overflow."""
    f = st[A_FREE]
    if f >= 0:
        e = f
        st[A_FREE] = q[4 * f + 1]
    else:
        e = 2 * st[A_NEXT]
        st[A_NEXT] += 1
    c = 4 * e
    q[c] = a
    q[c + 1] = e
    q[c + 2] = e
    q[c + 3] = -2
    q[c + 4] = b
    q[c + 5] = e + 1
    q[c + 6] = e + 1
    q[c + 7] = -2
    st[S_CREATED_E] += 1
    edge(log, EDGE_ADDED, a, b)
    return e


@njit(cache=True, inline="always")
def _splice(q, a, b):
    """G&S Splice on the primal rings: exchange the rings after ``a`` and ``b`` around their
    origins (joins two rings, or splits one)."""
    an = q[4 * a + 1]
    bn = q[4 * b + 1]
    q[4 * a + 1] = bn
    q[4 * b + 1] = an
    q[4 * bn + 2] = a
    q[4 * an + 2] = b


@njit(cache=True, inline="always")
def _connect(q, st, a, b, log=None):
    """A new edge from ``Dest(a)`` to ``Org(b)`` in the face left of ``a`` and ``b``."""
    e = _make_edge(q, st, q[4 * (a ^ 1)], q[4 * b], log)
    _splice(q, e, q[4 * (a ^ 1) + 2])          # Lnext(a)
    _splice(q, e ^ 1, b)
    return e


@njit(cache=True, inline="always")
def _delete(q, st, e, log=None):
    """Remove edge ``e`` (both directions) and put its slot on the free list."""
    edge(log, EDGE_REMOVED, q[4 * e], q[4 * (e ^ 1)])
    _splice(q, e, q[4 * e + 2])
    _splice(q, e ^ 1, q[4 * (e ^ 1) + 2])
    e &= ~1
    q[4 * e] = -1
    q[4 * e + 4] = -1
    q[4 * e + 1] = st[A_FREE]
    st[A_FREE] = e
    st[S_DELETED_E] += 1


# ---------------------------------------------------------------------------------------
# the merge
@njit(cache=True, inline="always")
def _orient_v(pts, a, b, c, orient):
    return orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1])


@njit(cache=True, inline="always")
def _incircle_v(pts, a, b, c, d, incircle):
    return incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1],
                    pts[d, 0], pts[d, 1])


@njit(cache=True, _nrt=False, inline="always")
def _candidate(pts, q, st, cand, ring, stop, bo, bd, orient, incircle, log=None):
    """The rising bubble's candidate on one side of the base line ``bo -> bd``: ``cand`` is
    the first edge after the base line around its end (``ring`` 1: counter-clockwise,
    Onext, on the left; 2: clockwise, Oprev, on the right) and ``stop`` the base line's
    edge there. A candidate is valid when its far end is strictly above the base line;
    while the next edge's far end is inside the circle through ``bd``, ``bo`` and the
    candidate's, the candidate is not a Delaunay edge of the union: delete it. Returns the
    candidate, whether it is valid, and the orient / incircle call and exact counts."""
    n_or = 1
    n_in = 0
    n_in_x = 0
    s, n_or_x = _orient_v(pts, bo, bd, q[4 * (cand ^ 1)], orient)
    if s >= 0.0:
        return cand, False, n_or, n_or_x, n_in, n_in_x
    deleted = False
    nx = q[4 * cand + ring]
    while nx != stop:    # else there is no next candidate to test
        s, x = _incircle_v(pts, bd, bo, q[4 * (cand ^ 1)], q[4 * (nx ^ 1)], incircle)
        n_in += 1
        n_in_x += x
        if s <= 0.0:
            break
        event(log, K_DELETE_EDGE, NONE, q[4 * cand], q[4 * (cand ^ 1)], 0)
        _delete(q, st, cand, log)
        cand = nx
        nx = q[4 * cand + ring]
        deleted = True
    valid = True
    if deleted:
        s, x = _orient_v(pts, bo, bd, q[4 * (cand ^ 1)], orient)
        n_or += 1
        n_or_x += x
        valid = s < 0.0
    return cand, valid, n_or, n_or_x, n_in, n_in_x


@njit(cache=True, _nrt=False, inline="always")
def merge_halves(pts, q, st, ldo, ldi, rdi, rdo, orient, incircle, log=None):
    """Stitch the triangulations of a left and a right half (G&S section 8, the merge).

    ``ldo`` / ``ldi``: the counter-clockwise hull edge out of the left half's first vertex
    and the clockwise one out of its last; ``rdi`` / ``rdo`` the same for the right half.
    Every vertex of the left half precedes every vertex of the right one in the cut's order
    (unchecked). Returns ``(ldo, rdo)`` for the union."""
    n_or = 0
    n_or_x = 0
    n_in = 0
    n_in_x = 0
    steps = 0
    # lower common tangent: advance either side while the other's vertex is strictly
    # beyond its hull edge; on collinear hull points the strict tests stop at the innermost
    # pair, so that every collinear point of the tangent line stays a hull vertex
    while True:
        steps += 1
        s, x = _orient_v(pts, q[4 * ldi], q[4 * (ldi ^ 1)], q[4 * rdi], orient)
        n_or += 1
        n_or_x += x
        if s > 0.0:
            ldi = q[4 * (ldi ^ 1) + 2]                            # Lnext
            continue
        s, x = _orient_v(pts, q[4 * rdi], q[4 * (rdi ^ 1)], q[4 * ldi], orient)
        n_or += 1
        n_or_x += x
        if s < 0.0:
            rdi = q[4 * (rdi ^ 1) + 1]                            # Rprev
            continue
        break
    st[S_TANGENT_STEPS] += steps
    event(log, K_MERGE, NONE, q[4 * rdi], q[4 * ldi], steps)
    basel = _connect(q, st, rdi ^ 1, ldi, log)
    if q[4 * ldi] == q[4 * ldo]:
        ldo = basel ^ 1
    if q[4 * rdi] == q[4 * rdo]:
        rdo = basel
    steps = 0
    while True:
        steps += 1
        bo = q[4 * basel]            # on the right half
        bd = q[4 * (basel ^ 1)]      # on the left half
        # the first edges counter-clockwise around the left end and clockwise around the
        # right end, pruned of the edges that are not Delaunay in the union
        lcand, lvalid, c0, c1, c2, c3 = _candidate(pts, q, st, q[4 * (basel ^ 1) + 1], 1,
                                                   basel ^ 1, bo, bd, orient, incircle, log)
        rcand, rvalid, d0, d1, d2, d3 = _candidate(pts, q, st, q[4 * basel + 2], 2, basel,
                                                   bo, bd, orient, incircle, log)
        n_or += c0 + d0
        n_or_x += c1 + d1
        n_in += c2 + d2
        n_in_x += c3 + d3
        if not lvalid and not rvalid:
            break          # basel is the upper common tangent
        right = not lvalid
        if lvalid and rvalid:
            # perturbed incircle: never 0 here, so the choice is the unique Delaunay one
            s, x = _incircle_v(pts, q[4 * (lcand ^ 1)], q[4 * lcand], q[4 * rcand],
                               q[4 * (rcand ^ 1)], incircle)
            n_in += 1
            n_in_x += x
            right = s > 0.0
        if right:
            event(log, K_MERGE_STEP, q[4 * (rcand ^ 1)], q[4 * (rcand ^ 1)],
                  q[4 * (basel ^ 1)], 0)
            basel = _connect(q, st, rcand, basel ^ 1, log)
        else:
            event(log, K_MERGE_STEP, q[4 * (lcand ^ 1)], q[4 * basel], q[4 * (lcand ^ 1)], 0)
            basel = _connect(q, st, basel ^ 1, lcand ^ 1, log)
    st[S_MERGE_STEPS] += steps
    st[S_MERGES] += 1
    st[S_ORIENT] += n_or
    st[S_ORIENT_EXACT] += n_or_x
    st[S_INCIRCLE] += n_in
    st[S_INCIRCLE_EXACT] += n_in_x
    return ldo, rdo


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


# ---------------------------------------------------------------------------------------
# sorting, duplicates and the public arrays
@njit(cache=True)
def _cell_keys(points, xmin, xmax, ymin, ymax, keys):
    """Morton keys (uint32) of the points' cells on a 2^16 x 2^16 grid over their bounding
    square (the bounds given): bit 2k+1 is bit k of the column, bit 2k bit k of the row.
    Every step (halving, subtraction, scaling, truncation) is monotone, so a smaller column
    means a smaller x and a cut between cells separates the points exactly."""
    n = points.shape[0]
    # halves: the extent of two huge values of opposite sign cannot overflow
    span = max(0.5 * xmax - 0.5 * xmin, 0.5 * ymax - 0.5 * ymin)
    top = (1 << (KEY_BITS // 2)) - 1
    scale = 0.0
    if span > 0.0:
        scale = 0.5 * top / span
    for i in range(n):
        cx = min(max(int((0.5 * points[i, 0] - 0.5 * xmin) * scale), 0), top)
        cy = min(max(int((0.5 * points[i, 1] - 0.5 * ymin) * scale), 0), top)
        k = 0
        for b in range(KEY_BITS // 2 - 1, -1, -1):
            k = (k << 2) | (((cx >> b) & 1) << 1) | ((cy >> b) & 1)
        keys[i] = np.uint32(k)


@njit(cache=True)
def sort_key_runs(points, keys, order, start):
    """Put each run of equal ``keys[i]`` (``i >= start``; ``keys`` sorted, ``keys[i]`` the
    key of row ``order[i]``) in (x, y) order of ``points``, so that equal points, which
    have equal keys, come in a row. Returns the number of rows in runs (0: ``order``
    unchanged). Shell sort (Ciura's gaps, extended by factors 2.25): runs are short, and a
    long one (many points in one cell or at one distance) costs about n^1.3. Shared with
    ``sweephull.py``."""
    n = order.shape[0]
    moved = 0
    i = start
    while i < n:
        j = i + 1
        while j < n and keys[j] == keys[i]:
            j += 1
        if j - i > 1:
            moved += j - i
        for g in SHELL_GAPS:
            if g >= j - i:
                continue
            for a in range(i + g, j):
                r = order[a]
                x = points[r, 0]
                y = points[r, 1]
                b = a
                while b - g >= i:
                    q = order[b - g]
                    if points[q, 0] < x or (points[q, 0] == x and points[q, 1] <= y):
                        break
                    order[b] = q
                    b -= g
                order[b] = r
        i = j
    return moved


@njit(cache=True)
def _gather(points, order, keys, spts, labels, skeys):
    """``spts``, ``labels`` and ``skeys``: the points, their rows and their keys in the
    order ``order``."""
    for i in range(order.shape[0]):
        r = order[i]
        spts[i, 0] = points[r, 0]
        spts[i, 1] = points[r, 1]
        labels[i] = r
        skeys[i] = keys[r]


@njit(cache=True)
def _drop_duplicates(spts, labels, skeys, dup_rows):
    """Compact the rows (sorted by cell, and in (x, y) order within a cell), dropping the
    duplicates (adjacent), each one's representative row recorded in ``dup_rows``.
    Returns the number of distinct points (the first rows)."""
    m = 0
    for i in range(spts.shape[0]):
        x = spts[i, 0]
        y = spts[i, 1]
        r = labels[i]
        if m > 0 and spts[m - 1, 0] == x and spts[m - 1, 1] == y:
            dup_rows[r] = labels[m - 1]
            continue
        spts[m, 0] = x
        spts[m, 1] = y
        labels[m] = r
        skeys[m] = skeys[i]
        m += 1
    return m


@njit(cache=True)
def _outer_face(q, e0, hull):
    """Write the hull (counter-clockwise, rows of the sorted points) walking the outer face
    from the counter-clockwise hull edge ``e0``; returns its length."""
    start = e0 ^ 1
    e = start
    h = 0
    while True:
        hull[h] = q[4 * e]
        h += 1
        e = q[4 * (e ^ 1) + 2]
        if e == start:
            break
    # the outer face runs clockwise
    for k in range(h // 2):
        t = hull[k]
        hull[k] = hull[h - 1 - k]
        hull[h - 1 - k] = t
    return h


@njit(cache=True)
def _extract(q, nslots, e0, labels, triangles, neighbors):
    """Number the triangles (every face but the outer one) and write the public arrays in
    one pass over the edges. ``q[4e + 3]`` (-2 from ``_make_edge``) receives the corner
    ``4t + k`` of edge ``e`` in its triangle ``t`` (it is opposite corner ``k``), or -1 on
    the outer face, so that the second side of an edge links both triangles. Returns the
    triangle count."""
    e = e0 ^ 1
    while q[4 * e + 3] != -1:
        q[4 * e + 3] = -1
        e = q[4 * (e ^ 1) + 2]
    m = 0
    for e in range(2 * nslots):
        if q[4 * e + 3] != -2 or q[4 * e] < 0:
            continue
        e1 = q[4 * (e ^ 1) + 2]
        e2 = q[4 * (e1 ^ 1) + 2]
        triangles[m, 0] = labels[q[4 * e]]
        triangles[m, 1] = labels[q[4 * e1]]
        triangles[m, 2] = labels[q[4 * e2]]
        # edge e = v0 -> v1 is opposite corner 2, e1 opposite 0, e2 opposite 1
        for k in range(3):
            x = e1 if k == 0 else (e2 if k == 1 else e)
            q[4 * x + 3] = 4 * m + k
            c = q[4 * (x ^ 1) + 3]
            if c == -1:
                neighbors[m, k] = -1
            elif c >= 0:
                neighbors[m, k] = c >> 2
                neighbors[c >> 2, c & 3] = m
        m += 1
    return m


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
    order = radix_argsort(keys.copy(), KEY_BITS, np.empty(n, dtype=np.int64),
                          np.empty(n, dtype=np.uint32), np.empty(n, dtype=np.int64))
    spts = np.empty((n, 2), dtype=np.float64)
    labels = np.empty(n, dtype=np.int32)
    skeys = np.empty(n, dtype=np.uint32)
    _gather(pts, order, keys, spts, labels, skeys)
    within = np.arange(n)
    if sort_key_runs(spts, skeys, within, 0):
        # why: points sharing a cell, in (x, y) order so that equal points are adjacent
        spts = np.ascontiguousarray(spts[within])
        labels = labels[within]
    dup_rows = np.full(n, -1, dtype=np.int64)
    nv = _drop_duplicates(spts, labels, skeys, dup_rows)
    del order, keys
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
