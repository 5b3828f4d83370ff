"""The kernel of the history-DAG algorithm (``dag``): the DAG's nodes, the batched descent,
Insert and LegalizeEdge.

de Berg, Cheong, van Kreveld, Overmars, *Computational Geometry* (3rd ed.), sections 9.3-9.4
(algorithms DELAUNAYTRIANGULATION and LEGALIZEEDGE, the DAG of section 9.3). The symbolic
bounding triangle's rules are in ``dag_symbolic``; the driver and the extraction of the
public arrays in ``dag``.

The DAG is stored as binary decision nodes of 16 bytes, ``links[4v:4v + 4] = (c0, c1, a, b)``
(one flat array, like the rows that the descent reads through a flat view): an
internal node sends q to ``c0`` when orient(a, b, q) >= 0, else to ``c1``; a leaf has
c0 = -1 and its live slot in ``a``. A triangle replaced by two (edge split, flip) is one
test; a triangle split in three is a node whose ``c1`` is stored as -2 - c1 (so that the
descent counts triangles, not tests) with two helper nodes after it. The node of the live
triangle in slot t is kept in the padding corner ``tv[4t + 3]`` of ``mesh.topology``, on the
cache line that the flips read anyway. Small nodes matter more than anything else at a
million points: keeping each line's coordinates in its node (48 bytes) was measured 1.5x
slower in random order and 2.5x in BRIO order.

Batched descent. A descent is a pointer chase through nodes created at very different
times, so nearly every step waits for a cache miss (replaying the descents of a million
points with their decisions known in advance takes 80 % of their time). The DAG only ever
grows at its leaves, so the path from the root to the leaf a point reaches at some time is a
prefix of its path at any later time: the descents of the next ``window`` points can start
together, interleaved one step each in turn (their misses overlap), and each point resumes
its own descent from where it stopped when its turn to be inserted comes. Every point still
makes exactly the tests of a descent from the root at its insertion (the same nodes
visited, predicates and counters): only their order in time changes.

A step is short (a node, two rows, the floating-point filter), so its instructions count as
much as its misses: the descent indexes with unsigned integers (numba then drops the
wraparound of negative indices, whose array lengths the loop's registers could not hold),
and it asks for each child's node with a prefetch hint, read one round later, instead of
loading it at once to see whether it is a leaf (a load that misses holds up the processor's
in-order retirement; a hint retires at once). At a million uniform points the two together
made the whole build about 0.7x as long, in interleaved runs; prefetching the rows of the
children's lines as well (a second pass per round) was measured slower than this.
"""
from numba import njit

from ..mesh.prefetch import prefetch
from ..mesh.topology import flip, nxt, prv, split_edge, split_triangle
from .incremental import (OK, _incircle_any, _incircle_ordinary, _orient_any,
                          _orient_ordinary, incircle_call, orient_call)
from .tracelog import (K_DAG_TEST, K_DUPLICATE, K_FLIP, K_LOCATE, K_SPLIT_EDGE, NONE, TOUCHED,
                       added, edge_begin, event, flip_end, legalize, slot,
                       split_triangle_begin)
from .tracelog import start as log_start
from .dag_symbolic import (S_CREATED, S_DESTROYED, S_DUPLICATES, S_FLIPS, S_ORIENT,
                           S_ORIENT_EXACT, S_SYMBOLIC, S_VISITED, _illegal, _orient_line,
                           _orient_q, _u)

NEED_SPACE = 10          # kernel status: the DAG is full, grow it and resume
WINDOW = 32              # descents interleaved by the batched location
# state fields: next row to insert, slots used, nodes used, first row of the batch whose
# descents have started (their nodes in ``at[row - batch]``), end of that batch
ST_NEXT, ST_SLOTS, ST_NODES, ST_BATCH, ST_BATCH_END = range(5)


@njit(cache=True, inline="always")
def _leaf(links, tv, nn, t):
    """Append a leaf for the live triangle in slot ``t``; returns the node count."""
    links[4 * nn] = -1
    links[4 * nn + 2] = t
    tv[4 * t + 3] = nn
    return nn + 1


@njit(cache=True, inline="always")
def _test(links, v, c0, c1, a, b):
    """Make ``v`` the test "orient(a, b, q) >= 0 ? c0 : c1"."""
    links[4 * v] = c0
    links[4 * v + 1] = c1
    links[4 * v + 2] = a
    links[4 * v + 3] = b


@njit(cache=True, inline="always")
def _step(xy, links, v, qx, qy, orient):
    """The test of internal node ``v`` for the point (qx, qy) (``xy``: the rows, flat).
    Returns the child, 1 when the child is a triangle (0 for the helper of a split) and how
    the sign was decided (0 by the filter, 1 by the exact path, 2 by a symbolic rule)."""
    c0 = links[_u(4 * v)]
    c1 = links[_u(4 * v + 1)]
    counted = 1
    if c1 < 0:
        c1 = -2 - c1
        counted = 0      # a split node: its helper counts the triangle
    a = links[_u(4 * v + 2)]
    b = links[_u(4 * v + 3)]
    if a >= 0 and b >= 0:
        o, how = orient(xy[_u(2 * a)], xy[_u(2 * a + 1)], xy[_u(2 * b)], xy[_u(2 * b + 1)],
                        qx, qy)
    else:
        ra = 2 * max(a, 0)
        rb = 2 * max(b, 0)
        o, how = _orient_line(a, b, xy[_u(ra)], xy[_u(ra + 1)], xy[_u(rb)], xy[_u(rb + 1)],
                              qx, qy, orient)
    return (c0 if o >= 0.0 else c1), counted, how


@njit(cache=True, inline="always")
def _descend(xy, links, at, base, lo, hi, work, stats, orient, log=None):
    """Advance the descents of rows lo .. hi-1, from their nodes ``at[row - base]`` to the
    current leaves, one step of each in turn (``work``: scratch of hi - lo entries)."""
    m = hi - lo
    for j in range(m):
        work[j] = lo - base + j
    steps = 0
    splits = 0
    exact = 0
    symbolic = 0
    while m > 0:
        k = 0
        for j in range(m):
            r = work[_u(j)]
            v = at[_u(r)]
            if links[_u(4 * v)] < 0:
                continue     # a leaf: this descent is done
            work[_u(k)] = r
            k += 1
            i = base + r
            event(log, K_DAG_TEST, i, links[4 * v + 2], links[4 * v + 3], v)
            w, counted, how = _step(xy, links, v, xy[_u(2 * i)], xy[_u(2 * i + 1)], orient)
            at[_u(r)] = w
            # the child is read one round later: ask for it now (a hint, which retires at
            # once, where a load would hold up the processor until the line came in)
            prefetch(links, 4 * w)
            # how: 0 filter, 1 exact, 2 symbolic (arithmetic: the kinds interleave)
            splits += 1 - counted
            symbolic += how >> 1
            exact += how & 1
        steps += k
        m = k
    stats[S_VISITED] += steps - splits
    stats[S_ORIENT] += steps - symbolic
    stats[S_ORIENT_EXACT] += exact
    stats[S_SYMBOLIC] += symbolic


@njit(cache=True, inline="always")
def _insert(xy, tv, tn, ntri, links, nn, leaf, p, stack, stats, dup_of, orient, incircle,
            log=None):
    """Insert real point p, located in the live triangle of ``leaf`` (Insert of the book,
    with LegalizeEdge as a loop over a stack of corners opposite p). Returns the new slot
    and node counts. ``log``: see ``tracelog``."""
    t = links[4 * leaf + 2]
    event(log, K_LOCATE, p, NONE, NONE, leaf)
    slot(log, TOUCHED, tv, t)
    zeros = 0
    where = 0
    lone = 0
    for k in range(3):
        o = _orient_q(xy, tv[4 * t + nxt(k)], tv[4 * t + prv(k)], p, stats, orient)
        if o == 0.0:
            zeros += 1
            where = k
        else:
            lone = k
    if zeros == 2:
        # p coincides with the vertex between the two edges it lies on
        dup_of[p] = tv[4 * t + lone]
        stats[S_DUPLICATES] += 1
        event(log, K_DUPLICATE, p, dup_of[p], NONE, 0)
        return ntri, nn
    if zeros == 1:
        # p on the edge opposite corner `where` (real-real: p is never on a line through a
        # symbolic point): split the two triangles sharing it into four
        c = 4 * t + where
        u = tn[c] >> 2
        node_t = leaf
        node_u = tv[4 * u + 3]
        a = tv[c]
        d = tv[tn[c]]
        t3 = ntri
        t4 = ntri + 1
        edge_begin(log, K_SPLIT_EDGE, p, tv, tn, c)
        split_edge(tv, tn, c, p, t3, t4)
        added(log, tv, t, t3, u, t4)
        ntri += 2
        first = nn
        nn = _leaf(links, tv, nn, t)       # (a, b, p)
        nn = _leaf(links, tv, nn, t3)      # (x, a, p)
        nn = _leaf(links, tv, nn, u)       # (d, x, p)
        nn = _leaf(links, tv, nn, t4)      # (b, d, p)
        _test(links, node_t, first, first + 1, p, a)
        _test(links, node_u, first + 3, first + 2, d, p)
        stats[S_CREATED] += 4
        stats[S_DESTROYED] += 2
        stack[0] = 4 * t + 2
        stack[1] = 4 * t3 + 2
        stack[2] = 4 * u + 2
        stack[3] = 4 * t4 + 2
        sp = 4
    else:
        # split (v0, v1, v2) into A = (v0, v1, p), B = (v1, v2, p), C = (v2, v0, p): the
        # sectors around p; q is in A or C iff right of p -> v1 (or on it), then A iff left
        # of p -> v0, and B iff right of p -> v2
        v0 = tv[4 * t]
        v1 = tv[4 * t + 1]
        v2 = tv[4 * t + 2]
        t1 = ntri
        t2 = ntri + 1
        split_triangle_begin(log, p, tv, t)
        split_triangle(tv, tn, t, p, t1, t2)
        added(log, tv, t, t1, t2, -1)
        ntri += 2
        h = nn
        nn += 2
        first = nn
        nn = _leaf(links, tv, nn, t)
        nn = _leaf(links, tv, nn, t1)
        nn = _leaf(links, tv, nn, t2)
        _test(links, leaf, h, -2 - (h + 1), v1, p)
        _test(links, h, first, first + 2, p, v0)
        _test(links, h + 1, first + 1, first + 2, v2, p)
        stats[S_CREATED] += 3
        stats[S_DESTROYED] += 1
        stack[0] = 4 * t + 2
        stack[1] = 4 * t1 + 2
        stack[2] = 4 * t2 + 2
        sp = 3
    while sp > 0:
        sp -= 1
        c = stack[sp]
        t = c >> 2
        k = c - 4 * t
        e = tn[c]
        u = e >> 2
        d = tv[e]
        illegal = _illegal(xy, tv[4 * t + nxt(k)], tv[4 * t + prv(k)], d, p, stats, orient,
                           incircle)
        legalize(log, p, tv, c, illegal)
        if illegal:
            node_t = tv[4 * t + 3]
            node_u = tv[4 * u + 3]
            edge_begin(log, K_FLIP, p, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            first = nn
            nn = _leaf(links, tv, nn, t)       # (p, b, d)
            nn = _leaf(links, tv, nn, u)       # (d, x, p)
            _test(links, node_t, first, first + 1, d, p)
            _test(links, node_u, first, first + 1, d, p)
            stats[S_FLIPS] += 1
            stats[S_CREATED] += 2
            stats[S_DESTROYED] += 2
            stack[sp] = c
            stack[sp + 1] = j2
            sp += 2
    return ntri, nn


@njit(cache=True, inline="always")
def _build(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of, orient, incircle,
           log=None):
    """Insert rows ``state[ST_NEXT]`` .. n-1 (``state``: see ST_*; ``at`` and ``work``:
    ``work.shape[0]`` rows, the window of the batched descent). Returns OK, or NEED_SPACE
    when fewer free nodes are left than one more insertion could need."""
    n = pts.shape[0]
    window = work.shape[0]
    p = state[ST_NEXT]
    ntri = state[ST_SLOTS]
    nn = state[ST_NODES]
    base = state[ST_BATCH]
    end = state[ST_BATCH_END]
    cap = links.shape[0] >> 2
    while p < n:
        # an insertion makes at most 5 nodes plus 2 per flip, and flips fewer times than
        # the degree of the new vertex (at most the vertices so far plus the 3 symbolic)
        if nn + 2 * (p + 3) + 8 > cap:
            break
        hi = p + 1
        if p == end:
            # start the descents of the next window of rows, all from the root
            base = p
            end = min(n, p + window)
            hi = end
            for i in range(end - base):
                at[i] = 0
            stats[S_VISITED] += end - base      # the root of each
        # (otherwise insertions since this batch started may have replaced p's leaf: go
        # on down from it; one call site, since every inlined copy costs compile time)
        _descend(xy, links, at, base, p, hi, work, stats, orient, log)
        ntri, nn = _insert(xy, tv, tn, ntri, links, nn, at[p - base], p, stack, stats,
                           dup_of, orient, incircle, log)
        p += 1
    state[ST_NEXT] = p
    state[ST_SLOTS] = ntri
    state[ST_NODES] = nn
    state[ST_BATCH] = base
    state[ST_BATCH_END] = end
    return OK if p == n else NEED_SPACE


# one entry point per pair of predicate helpers, as in incremental.py
@njit(cache=True, _nrt=False)
def build_ordinary(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of):
    """``_build`` with the "ordinary" predicates (``incremental.points_are_ordinary``)."""
    return _build(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of,
                  _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def build_any(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of):
    """``_build`` with the complete predicates (any finite input)."""
    return _build(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of,
                  _orient_any, _incircle_any)


@njit(cache=True)
def build_traced(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of, log):
    """``build_any`` filling the event ``log`` (see ``incremental.triangulate_traced``);
    the first call (``state[ST_NEXT] == 0``) logs the bounding triangle and its ghosts.
    Give it a window of one row, so that each point's events stay together."""
    if state[ST_NEXT] == 0:
        log_start(log, tv, state[ST_SLOTS])
    return _build(pts, xy, tv, tn, state, links, at, work, stack, stats, dup_of,
                  orient_call, incircle_call, log)
