"""Lawson's flips (``flip.py``, step 2) on two threads: the two halves of the points, then
the seam between them.

C. L. Lawson (1977): flipping illegal edges in any order until none is left gives the
Delaunay triangulation (each flip lowers the lifted surface). So the order may be chosen:

1. *sides* (one thread each): the points are sorted by x, so vertices ``0 .. s - 1`` are
   the left half and ``s .. m - 1`` the right one. A triangle is *inside* a side when its
   three vertices are; each side runs the flip loop on the edges between two of its inside
   triangles only. A flip turns two inside triangles into two with the same four
   vertices, inside again, so a side only ever changes its own triangles, and the slots it
   writes beyond them (``tn`` entries of a neighbour across one of its edges) are entries
   no other thread reads or writes: the two sides cannot share a triangle (that needs two
   common vertices) and *seam* triangles (vertices on both sides) and ghosts are flipped
   by neither. Both sides' flips depend only on their own triangles, hence the same
   arrays on one thread (the sides one after the other) as on two.
2. *seam* (this thread): after the sides every edge between two inside triangles of one
   side is legal, so the illegal edges left all have a seam triangle on a side: the loop
   starts from those edges, over all real triangles (flips may spread into the sides).

On uniform points the seam takes a thousandth of the flips (3,500 of 13.5 million at
10^6). The same loop with the range ``0 .. m`` (every real triangle) is ``flip.py``'s single
loop, below ``SIDES_MIN`` points.
"""
import numpy as np
from numba import njit

from ..mesh.topology import flip, nxt, prv
from .incremental import _incircle_any, _incircle_ordinary
from .tracelog import K_FLIP, NONE, edge_begin, flip_end, legalize

# the counters of flip.py (their layout is here, where the flip loop fills them)
S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_CREATED, S_DESTROYED, \
    S_HULL_FLIPS, S_TESTED = range(9)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact", "flips",
              "triangles_created", "triangles_destroyed", "sweep_flips", "edges_tested")

# at least this many distinct points: the sides-then-seam order (on one or two threads);
# below it flip._lawson's single loop. Tests set it to 0 to run the sides on small inputs
SIDES_MIN = 50_000


@njit(cache=True, inline="always")
def _inside(tv, t, lo, hi):
    """Whether the three vertices of ``t`` are in ``lo .. hi - 1`` (ghosts never are:
    ``lo >= 0``)."""
    a = tv[4 * t]
    b = tv[4 * t + 1]
    c = tv[4 * t + 2]
    return (lo <= a < hi) and (lo <= b < hi) and (lo <= c < hi)


@njit(cache=True, inline="always")
def _push(tn, tv, c, stack, sp, queued, lo, hi):
    """Push corner ``c`` unless its edge is named on the stack already or the triangle
    across is not inside ``lo .. hi - 1``."""
    e = tn[c]
    if queued[c] or queued[e] or not _inside(tv, e >> 2, lo, hi):
        return sp
    queued[c] = 1
    stack[sp] = c
    return sp + 1


@njit(cache=True, inline="always")
def _loop(pts, tv, tn, stack, sp, queued, stats, incircle, lo, hi, log=None):
    """Lawson's loop on the stacked corners, for edges whose two triangles are inside
    ``lo .. hi - 1`` (``log``: see ``tracelog``). A flip of the edge at corner ``c`` of
    ``t = (a, b, x)`` (``u = (d, x, b)`` across) can only make the four outer edges of the
    quadrilateral illegal: they are pushed again."""
    n_incircle = 0
    n_exact = 0
    flips = 0
    while sp > 0:
        sp -= 1
        c = stack[sp]
        queued[c] = 0
        e = tn[c]
        # why: a corner keeps its flag while flips rename its edge; it may leave the region
        if not _inside(tv, e >> 2, lo, hi):
            continue
        t = c >> 2
        k = c - 4 * t
        a = tv[c]
        b = tv[4 * t + nxt(k)]
        x = tv[4 * t + prv(k)]
        d = tv[e]
        s, ex = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[x, 0], pts[x, 1],
                         pts[d, 0], pts[d, 1])
        n_incircle += 1
        n_exact += ex
        legalize(log, NONE, tv, c, s > 0.0)
        if s > 0.0:
            # t = (a, b, d) with a at k, u = (d, x, a) after the flip
            edge_begin(log, K_FLIP, NONE, tv, tn, c)
            j2 = flip(tv, tn, c)
            flip_end(log, tv, c, j2)
            flips += 1
            sp = _push(tn, tv, c, stack, sp, queued, lo, hi)               # b-d
            sp = _push(tn, tv, 4 * t + prv(k), stack, sp, queued, lo, hi)  # a-b
            sp = _push(tn, tv, j2, stack, sp, queued, lo, hi)              # d-x
            sp = _push(tn, tv, e, stack, sp, queued, lo, hi)               # x-a
    stats[S_INCIRCLE] += n_incircle
    stats[S_INCIRCLE_EXACT] += n_exact
    stats[S_FLIPS] += flips
    stats[S_TESTED] += n_incircle
    stats[S_CREATED] += 2 * flips
    stats[S_DESTROYED] += 2 * flips


@njit(cache=True, inline="always")
def side(pts, tv, tn, ntri, stack, queued, stats, incircle, lo, hi, log=None):
    """Lawson's flips of the edges between two triangles inside ``lo .. hi - 1``, from all
    of them (``lo, hi = 0, m``: the whole triangulation, ``flip.py``'s step 2)."""
    sp = push_inside(tv, tn, ntri, stack, queued, lo, hi)
    _loop(pts, tv, tn, stack, sp, queued, stats, incircle, lo, hi, log)


# the pushes and the loop are separate cached kernels: the loop, the one costly compile,
# is compiled once per predicate pair for the single loop, the sides, the seam and the
# sweep-hull's join (numba calls between cached kernels natively)
@njit(cache=True, nogil=True, _nrt=False)
def push_inside(tv, tn, ntri, stack, queued, lo, hi):
    """Stack every edge between two triangles inside ``lo .. hi - 1`` once; returns the
    stack's size."""
    sp = 0
    for t in range(ntri):
        if _inside(tv, t, lo, hi):
            for k in range(3):
                c = 4 * t + k
                if c < tn[c]:
                    sp = _push(tn, tv, c, stack, sp, queued, lo, hi)
    return sp


@njit(cache=True, nogil=True, _nrt=False)
def push_seam(tv, tn, ntri, stack, queued, s, m):
    """Stack the interior edges of the seam triangles (vertices on both sides of ``s``)."""
    sp = 0
    for t in range(ntri):
        if _inside(tv, t, 0, m) and not _inside(tv, t, 0, s) and not _inside(tv, t, s, m):
            for k in range(3):
                sp = _push(tn, tv, 4 * t + k, stack, sp, queued, 0, m)
    return sp


@njit(cache=True, nogil=True, _nrt=False)
def loop_ordinary(pts, tv, tn, stack, sp, queued, stats, lo, hi):
    """``_loop`` with the "ordinary" incircle (precondition: ``points_are_ordinary``), GIL
    released."""
    _loop(pts, tv, tn, stack, sp, queued, stats, _incircle_ordinary, lo, hi)


@njit(cache=True, nogil=True, _nrt=False)
def loop_any(pts, tv, tn, stack, sp, queued, stats, lo, hi):
    """``loop_ordinary`` for any finite input."""
    _loop(pts, tv, tn, stack, sp, queued, stats, _incircle_any, lo, hi)


def lawson(pts, tv, tn, ntri, queued, counters, ordinary, run_tasks, workers):
    """Lawson's flips of the ghost-closed triangulation of the sorted distinct ``pts``: below
    ``SIDES_MIN`` points one loop over all edges, else the sides on ``workers`` threads
    (``run_tasks(tasks, workers)``), then the seam. The counters are added into
    ``counters``; every corner's ``queued`` flag must be 0."""
    m = pts.shape[0]
    loop = loop_ordinary if ordinary else loop_any
    stack = np.empty(tv.shape[0], dtype=np.int32)
    if m < SIDES_MIN:
        sp = push_inside(tv, tn, ntri, stack, queued, 0, m)
        loop(pts, tv, tn, stack, sp, queued, counters, 0, m)
        return
    s = m // 2
    stacks = [stack, np.empty(tv.shape[0], dtype=np.int32)]
    parts = [np.zeros_like(counters) for _ in range(2)]

    def run_side(h, lo, hi):
        sp = push_inside(tv, tn, ntri, stacks[h], queued, lo, hi)
        loop(pts, tv, tn, stacks[h], sp, queued, parts[h], lo, hi)
    run_tasks([lambda: run_side(0, 0, s), lambda: run_side(1, s, m)], workers)
    sp = push_seam(tv, tn, ntri, stack, queued, s, m)
    loop(pts, tv, tn, stack, sp, queued, counters, 0, m)
    counters += parts[0] + parts[1]
