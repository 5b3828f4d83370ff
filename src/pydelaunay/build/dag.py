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
apply unchanged. The DAG is a flat array of binary decision nodes (see ``_leaf``).
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, init_triangle, nxt, prv, split_edge, split_triangle
from .order import gather_rows, insertion_order
from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _incircle_any,
                          _incircle_ordinary, _orient_any, _orient_ordinary,
                          incircle_call, orient_call, points_are_ordinary)
from .tracelog import (K_DAG_TEST, K_DUPLICATE, K_FLIP, K_LOCATE, K_SPLIT_EDGE, NONE, TOUCHED,
                       added, edge_begin, event, flip_end, legalize, relabel, slot,
                       split_triangle_begin)
from .tracelog import start as log_start

# symbolic vertices (GHOST, -1, closes the bounding triangle); more negative = farther
SYM1 = -2    # p_-1, far east
SYM2 = -3    # p_-2, farther west
SYM3 = -4    # p_-3, farthest north

NEED_SPACE = 10          # kernel status: the DAG is full, grow it and resume
NODES_PER_POINT = 13     # first allocation of DAG nodes (doubled when full)
SEED = 0x5EED

# node fields
F_CHILD = 3              # children in fields 3, 4, 5 (-1: leaf)
F_AUX = 6                # leaf: live slot; split: new vertex; two children: line (6 -> 7)

S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_VISITED, S_DUPLICATES, \
    S_CREATED, S_DESTROYED, S_SYMBOLIC, S_NODES, S_SYMBOLIC_EDGES = range(12)
# symbolic_tests: orientations decided by a rule of the symbolic points (no predicate);
# symbolic_edge_tests: LegalizeEdge tests decided by the negative indices (cases 1, 3, 4)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "flips", "dag_nodes_visited", "duplicates", "triangles_created",
              "triangles_destroyed", "symbolic_tests", "dag_nodes", "symbolic_edge_tests")


@njit(cache=True, inline="always")
def _sign_less(u, w):
    """+1 if u < w, -1 if u > w, 0 if equal."""
    return 1.0 if u < w else (-1.0 if u > w else 0.0)


@njit(cache=True, inline="always")
def _toward_symbolic(ux, uy, wx, wy, s):
    """orient(u, w, s) for real u, w and symbolic s: the sign of cross(w - u, direction of s)
    in the model of the module header (zero only when u and w coincide)."""
    if s == SYM1:        # direction (1, -t): -(wy - uy), then -(wx - ux)
        d = _sign_less(wy, uy)
        return d if d != 0.0 else _sign_less(wx, ux)
    if s == SYM2:        # direction (-1, -t): (wy - uy), then -(wx - ux)
        d = _sign_less(uy, wy)
        return d if d != 0.0 else _sign_less(wx, ux)
    d = _sign_less(ux, wx)   # SYM3, direction (-t, 1): (wx - ux), then (wy - uy)
    return d if d != 0.0 else _sign_less(uy, wy)


@njit(cache=True, inline="always")
def _symbolic_side(a, b):
    """orient(q, a, b) for a real q and symbolic a != b: +1 when a -> b runs
    counter-clockwise along the bounding triangle (p_-1, p_-3, p_-2)."""
    if (a == SYM1 and b == SYM3) or (a == SYM3 and b == SYM2) or (a == SYM2 and b == SYM1):
        return 1.0
    return -1.0


@njit(cache=True, inline="always")
def _orient_line(a, b, ax, ay, bx, by, qx, qy, orient):
    """Sign of orient(a, b, q) for a real point q and vertices a, b real or symbolic (never
    the ghost) whose coordinates, when real, are (ax, ay) and (bx, by). Returns the sign and
    how it was decided: 0 by the filter, 1 by the exact path, 2 by a symbolic rule."""
    if a >= 0 and b >= 0:
        o, e = orient(ax, ay, bx, by, qx, qy)
        return o, e
    if a >= 0:           # orient(a, b, q) = orient(q, a, b)
        return _toward_symbolic(qx, qy, ax, ay, b), 2
    if b >= 0:           # orient(a, b, q) = orient(b, q, a)
        return _toward_symbolic(bx, by, qx, qy, a), 2
    return _symbolic_side(a, b), 2


@njit(cache=True, inline="always")
def _orient_q(pts, a, b, q, stats, orient):
    """Sign of orient(a, b, q) for a real row q and vertices a, b real or symbolic, counted
    in ``stats``."""
    ax = pts[a, 0] if a >= 0 else 0.0
    ay = pts[a, 1] if a >= 0 else 0.0
    bx = pts[b, 0] if b >= 0 else 0.0
    by = pts[b, 1] if b >= 0 else 0.0
    o, how = _orient_line(a, b, ax, ay, bx, by, pts[q, 0], pts[q, 1], orient)
    if how == 2:
        stats[S_SYMBOLIC] += 1
    else:
        stats[S_ORIENT] += 1
        stats[S_ORIENT_EXACT] += how
    return o


@njit(cache=True, inline="always")
def _illegal(pts, a, b, d, p, stats, orient, incircle):
    """LegalizeEdge's test of the edge a -> b, with the new real point p on its left and the
    apex d (possibly the ghost) of the triangle on its right (see the module header)."""
    if a >= 0 and b >= 0 and d >= 0:
        s, e = incircle(pts[d, 0], pts[d, 1], pts[b, 0], pts[b, 1], pts[a, 0], pts[a, 1],
                        pts[p, 0], pts[p, 1])
        stats[S_INCIRCLE] += 1
        stats[S_INCIRCLE_EXACT] += e
        return s > 0.0
    stats[S_SYMBOLIC_EDGES] += 1
    if d == GHOST:
        return False     # a side of the bounding triangle: always legal
    top = min(a, min(b, d))
    if top == d:
        return False     # the farthest point is the apex: outside the circle of a, b, p
    # the farthest point is an endpoint: illegal iff the quadrilateral is convex at the
    # other one (zero: that endpoint lies on the segment p d, a flip would be degenerate)
    if top == b:
        return _orient_q(pts, a, d, p, stats, orient) > 0.0
    return _orient_q(pts, d, b, p, stats, orient) > 0.0


@njit(cache=True)
def symbolic_tests(pts, a, b, d, p, stats):
    """The module's two symbolic rules callable from Python (for tests and teaching), with
    the ordinary predicates (precondition: ``points_are_ordinary(pts)``): the sign of
    orient(a, b, p) and LegalizeEdge's verdict on the edge a -> b with apex d."""
    return (_orient_q(pts, a, b, p, stats, _orient_ordinary),
            _illegal(pts, a, b, d, p, stats, _orient_ordinary, _incircle_ordinary))


# The DAG is stored as binary decision nodes of 16 bytes, ``links[v] = (c0, c1, a, b)``:
# an internal node sends q to ``c0`` when orient(a, b, q) >= 0, else to ``c1``; a leaf has
# c0 = -1 and its live slot in ``a``. A triangle replaced by two (edge split, flip) is one
# test; a triangle split in three is a node whose ``c1`` is stored as -2 - c1 (so that the
# descent counts triangles, not tests) with two helper nodes after it. Small nodes matter
# more than anything else at a million points: keeping each line's coordinates in its node
# (48 bytes) was measured 1.5x slower in random order and 2.5x in BRIO order.
@njit(cache=True, inline="always")
def _leaf(links, nn, t, slot_node):
    """Append a leaf for the live triangle in slot ``t``; returns the node count."""
    links[nn, 0] = -1
    links[nn, 2] = t
    slot_node[t] = nn
    return nn + 1


@njit(cache=True, inline="always")
def _test(links, v, c0, c1, a, b):
    """Make ``v`` the test "orient(a, b, q) >= 0 ? c0 : c1"."""
    links[v, 0] = c0
    links[v, 1] = c1
    links[v, 2] = a
    links[v, 3] = b


@njit(cache=True, inline="always")
def _locate(pts, links, p, stats, orient, log=None):
    """Descend the DAG from the root to the leaf whose triangle contains p (closed)."""
    qx = pts[p, 0]
    qy = pts[p, 1]
    v = 0
    visited = 1
    tests = 0
    exact = 0
    symbolic = 0
    while links[v, 0] >= 0:
        c0 = links[v, 0]
        c1 = links[v, 1]
        if c1 >= 0:
            visited += 1          # one count per triangle: a split node counts by its helper
        else:
            c1 = -2 - c1
        a = links[v, 2]
        b = links[v, 3]
        event(log, K_DAG_TEST, p, a, b, v)
        if a >= 0 and b >= 0:
            o, e = orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], qx, qy)
            tests += 1
            exact += e
        else:
            o, how = _orient_line(a, b, pts[max(a, 0), 0], pts[max(a, 0), 1],
                                  pts[max(b, 0), 0], pts[max(b, 0), 1], qx, qy, orient)
            symbolic += 1
        v = c0 if o >= 0.0 else c1
    stats[S_VISITED] += visited
    stats[S_ORIENT] += tests
    stats[S_ORIENT_EXACT] += exact
    stats[S_SYMBOLIC] += symbolic
    return v


@njit(cache=True, inline="always")
def _insert(pts, tv, tn, ntri, links, nn, slot_node, p, stack, stats, dup_of,
            orient, incircle, log=None):
    """Insert real point p (Insert of the book, with LegalizeEdge as a loop over a stack of
    corners opposite p). Returns the new slot and node counts. ``log``: see ``tracelog``."""
    leaf = _locate(pts, links, p, stats, orient, log)
    t = links[leaf, 2]
    event(log, K_LOCATE, p, NONE, NONE, leaf)
    slot(log, TOUCHED, tv, t)
    zeros = 0
    where = 0
    lone = 0
    for k in range(3):
        o = _orient_q(pts, tv[4 * t + nxt(k)], tv[4 * t + prv(k)], p, stats, orient)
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
        node_t = slot_node[t]
        node_u = slot_node[u]
        a = tv[c]
        d = tv[tn[c]]
        t3 = ntri
        t4 = ntri + 1
        edge_begin(log, K_SPLIT_EDGE, p, tv, tn, c)
        split_edge(tv, tn, c, p, t3, t4)
        added(log, tv, t, t3, u, t4)
        ntri += 2
        first = nn
        nn = _leaf(links, nn, t, slot_node)       # (a, b, p)
        nn = _leaf(links, nn, t3, slot_node)      # (x, a, p)
        nn = _leaf(links, nn, u, slot_node)       # (d, x, p)
        nn = _leaf(links, nn, t4, slot_node)      # (b, d, p)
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
        node_t = slot_node[t]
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
        nn = _leaf(links, nn, t, slot_node)
        nn = _leaf(links, nn, t1, slot_node)
        nn = _leaf(links, nn, t2, slot_node)
        _test(links, node_t, h, -2 - (h + 1), v1, p)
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
        illegal = _illegal(pts, tv[4 * t + nxt(k)], tv[4 * t + prv(k)], d, p, stats, orient,
                           incircle)
        legalize(log, p, tv, c, illegal)
        if illegal:
            node_t = slot_node[t]
            node_u = slot_node[u]
            edge_begin(log, K_FLIP, p, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            first = nn
            nn = _leaf(links, nn, t, slot_node)       # (p, b, d)
            nn = _leaf(links, nn, u, slot_node)       # (d, x, p)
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
def _build(pts, tv, tn, state, links, slot_node, stack, stats, dup_of, orient,
           incircle, log=None):
    """Insert rows ``state[0]`` .. n-1; ``state`` = (next row, slots, nodes). Returns OK,
    or NEED_SPACE when fewer free nodes are left than one more insertion could need."""
    n = pts.shape[0]
    p = state[0]
    ntri = state[1]
    nn = state[2]
    cap = links.shape[0]
    while p < n:
        # an insertion makes at most 5 nodes plus 2 per flip, and flips fewer times than
        # the degree of the new vertex (at most the vertices so far plus the 3 symbolic)
        if nn + 2 * (p + 3) + 8 > cap:
            state[0] = p
            state[1] = ntri
            state[2] = nn
            return NEED_SPACE
        ntri, nn = _insert(pts, tv, tn, ntri, links, nn, slot_node, p, stack, stats,
                           dup_of, orient, incircle, log)
        p += 1
    state[0] = p
    state[1] = ntri
    state[2] = nn
    return OK


# one entry point per pair of predicate helpers, as in incremental.py
@njit(cache=True, _nrt=False)
def _build_ordinary(pts, tv, tn, state, links, slot_node, stack, stats, dup_of):
    return _build(pts, tv, tn, state, links, slot_node, stack, stats, dup_of,
                  _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def _build_any(pts, tv, tn, state, links, slot_node, stack, stats, dup_of):
    return _build(pts, tv, tn, state, links, slot_node, stack, stats, dup_of,
                  _orient_any, _incircle_any)


@njit(cache=True)
def _build_traced(pts, tv, tn, state, links, slot_node, stack, stats, dup_of, log):
    """``_build_any`` filling the event ``log`` (see ``incremental.triangulate_traced``);
    the first call (``state[0] == 0``) logs the bounding triangle and its ghosts."""
    if state[0] == 0:
        log_start(log, tv, state[1])
    return _build(pts, tv, tn, state, links, slot_node, stack, stats, dup_of,
                  orient_call, incircle_call, log)


@njit(cache=True)
def _start(tv, tn, links, slot_node):
    """The bounding triangle (p_-1, p_-3, p_-2) in slot 0 (three ghosts outside it in slots
    1-3) and the DAG's root. Returns the slot count."""
    ntri = init_triangle(tv, tn, SYM1, SYM3, SYM2)
    _leaf(links, 0, 0, slot_node)
    return ntri


@njit(cache=True)
def _extract(tv, tn, ntri, labels, triangles, neighbors, newid):
    """The real triangles (no symbolic or ghost vertex) relabelled by ``labels``, their
    neighbours (-1 across the hull) and the hull loop; returns the hull's length."""
    m = 0
    for t in range(ntri):
        if tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0:
            newid[t] = m
            m += 1
        else:
            newid[t] = -1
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
    hull = np.empty(nh, dtype=np.int32)
    v = first
    for h in range(nh):
        hull[h] = labels[v]
        v = hull_next[v]
    return hull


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
        expected O(n log n) bounds while consecutive descents share their DAG paths in cache: at a
        million uniform points the build is 3-5x faster than in random order, whose
        nodes are cold in memory.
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
    slot_node = np.empty(cap_slots, dtype=np.int32)
    # one node per triangle created (at most 9n + 1 in expectation, book section 9.4), two
    # helpers per split, and the margin the kernel keeps for one insertion
    cap = NODES_PER_POINT * n + 64
    links = np.empty((cap, 4), dtype=np.int32)
    stack = np.empty(n + 8, dtype=np.int32)
    stats = np.zeros(len(STAT_NAMES), dtype=np.int64)
    dup_of = np.full(n, -1, dtype=np.int32)
    state = np.array([0, _start(tv, tn, links, slot_node), 1], dtype=np.int64)
    stats[S_CREATED] = 1
    if log is None:
        build = _build_ordinary if points_are_ordinary(spts) else _build_any
    else:
        def build(*args):
            return _build_traced(*args, log)
    while build(spts, tv, tn, state, links, slot_node, stack, stats,
                dup_of) == NEED_SPACE:
        used = int(state[2])
        links = np.concatenate([links[:used], np.empty((used, 4), dtype=np.int32)])
    del links, stack
    if log is not None:
        relabel(log, order)
    ntri = int(state[1])
    stats[S_NODES] = stats[S_CREATED]
    counters = {name: int(v) for name, v in zip(STAT_NAMES, stats)}
    dup_rows = np.full(n, -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[order[hits]] = order[dup_of[hits]]
    distinct = n - int(stats[S_DUPLICATES])
    if distinct == 1:
        return SINGLE_POINT, None, None, None, dup_rows, counters
    newid = np.empty(ntri, dtype=np.int32)
    m = int(np.count_nonzero((tv[0:4 * ntri:4] >= 0) & (tv[1:4 * ntri:4] >= 0)
                             & (tv[2:4 * ntri:4] >= 0)))
    if m == 0:
        # every point on one line: only triangles with a symbolic vertex exist
        return ALL_COLLINEAR, None, None, None, dup_rows, counters
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    hull = _extract(tv, tn, ntri, order.astype(np.int32), triangles, neighbors, newid)
    return OK, triangles, neighbors, hull, dup_rows, counters
