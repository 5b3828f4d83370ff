"""Where a subsegment is split (``conform.py``): at its midpoint, or at a power-of-two
fraction of its length from a vertex the segment shares with another (concentric shells:
J. Ruppert, *A Delaunay refinement algorithm for quality 2-dimensional mesh generation*,
J. Algorithms 18(3), 1995, and Shewchuk's rule near small input angles, so splitting
terminates), rounded to floats that lie exactly on the hull edge's line when the subsegment
is on the hull, and moved along the subsegment when the rounded point would leave an
inverted or degenerate triangle. Encroaching vertices nearly on a subsegment's line are
detected so that the segment can be routed through them instead. Also the bookkeeping shared
by the splitting kernels (this one and refinement's): growing their arrays, recording splits.
"""
import math

import numpy as np
from numba import njit

from ..mesh.topology import GHOST, nxt, prv
from .cdt import _grow

# counters
(C_SPLITS, C_SHELL_SPLITS, C_RETRIES, C_DIAMETRAL, C_FLIPS, C_POPPED,
 C_HULL_KEPT, C_REROUTED, C_KEPT) = range(9)
STAT_NAMES = ("conforming_splits", "conforming_shell_splits", "conforming_retries",
              "conforming_diametral_calls", "conforming_flips", "conforming_queue_pops",
              "conforming_hull_kept", "conforming_rerouted", "conforming_unsplit_tries")

# _split_point outcomes
SPLIT, NO_POINT, HULL_KEPT, INSIDE = 0, 1, 2, 3
# how many ulps around a rounded split point are searched for one on a hull edge's line
_NEAR = 2

# fractions of the subsegment (from the endpoint the first choice measures from) tried when
# the first split point gives an inverted or degenerate triangle
_FALLBACK = (0.5, 0.375, 0.625, 0.25, 0.75, 0.4375, 0.5625)


@njit(cache=True, inline="always")
def _nearly_on(pts, tv, c, snap):
    """Whether apex ``tv[c]`` lies within ``snap`` times the length of the opposite edge
    of its line (a construction choice, like the crossing snap of ``segments.py``: the
    rounded double arithmetic here only picks where the segment goes)."""
    t = c >> 2
    k = c - 4 * t
    b = tv[4 * t + nxt(k)]
    x = tv[4 * t + prv(k)]
    a = tv[c]
    ex = pts[x, 0] - pts[b, 0]
    ey = pts[x, 1] - pts[b, 1]
    cross = ex * (pts[a, 1] - pts[b, 1]) - ey * (pts[a, 0] - pts[b, 0])
    return abs(cross) < snap * (ex * ex + ey * ey)


@njit(cache=True, inline="always")
def _shell_fraction(pts, o, w):
    """The fraction of ``o -> w`` at the power of two nearest half its length."""
    length = math.hypot(pts[w, 0] - pts[o, 0], pts[w, 1] - pts[o, 1])
    half = 0.5 * length
    if not (half > 0.0 and half < math.inf):
        return 0.5                       # the length overflowed: the midpoint will do
    lo = 2.0 ** math.floor(math.log2(half))
    # log2 may round across a power of two: make lo <= half < 2 lo exactly
    if lo > half:
        lo *= 0.5
    elif 2.0 * lo <= half:
        lo *= 2.0
    d = lo if half - lo <= 2.0 * lo - half else 2.0 * lo
    return d / length


@njit(inline="always")
def _point_ok(pts, a, b, x, d, vx, vy, orient):
    """The split of edge ``b-x`` (apexes ``a``, ``d``) at ``(vx, vy)`` leaves counter-clockwise
    triangles ``(a, b, v), (x, a, v), (d, x, v), (b, d, v)`` (on a hull edge: the real two,
    and ``v`` not strictly inside the hull)."""
    for (p, q, r) in ((a, b, x), (d, x, b)):
        if p == GHOST:
            # the ghost side: v on the hull edge's line or beyond it, never inside
            o, _e = orient(pts[r, 0], pts[r, 1], pts[q, 0], pts[q, 1], vx, vy)
            if o > 0.0:
                return False
            continue
        o1, _e = orient(pts[p, 0], pts[p, 1], pts[q, 0], pts[q, 1], vx, vy)
        o2, _e = orient(pts[r, 0], pts[r, 1], pts[p, 0], pts[p, 1], vx, vy)
        if o1 <= 0.0 or o2 <= 0.0:
            return False
    return True


@njit(cache=True, inline="always")
def _ulp(v):
    """The spacing of the doubles at ``v`` (``math.ulp``, which numba lacks)."""
    if v == 0.0:
        return 5e-324
    return math.ldexp(1.0, max(math.frexp(v)[1] - 53, -1074))


@njit(cache=True, inline="always")
def _round(v, flush):
    # ordinary inputs promise no nonzero coordinate below 2^-180: flush what falls there
    return 0.0 if abs(v) < flush else v


@njit(inline="always")
def _split_point(pts, tv, tn, c, center, alive, flush, stats, orient):
    """Choose and round the split point of the edge opposite ``c``: ``(outcome, vx, vy)``.

    HULL_KEPT: a convex-hull subsegment with no representable point on its line nearby is
    left unsplit. It has one triangle, so it is locally Delaunay anyway and the mesh stays
    Delaunay; only the Gabriel property of that subsegment (and with it the Voronoi vertex
    of its triangle lying inside the domain) is given up.
    """
    t = c >> 2
    k = c - 4 * t
    a = tv[c]
    b = tv[4 * t + nxt(k)]
    x = tv[4 * t + prv(k)]
    d = tv[tn[c]]
    o, w = b, x
    f0 = 0.5
    if center[b] and not center[x]:
        f0 = _shell_fraction(pts, b, x)
    elif center[x] and not center[b]:
        o, w = x, b
        f0 = _shell_fraction(pts, x, b)
    if f0 != 0.5:
        stats[C_SHELL_SPLITS] += 1
    hull_side = a == GHOST or d == GHOST
    # a boundary subsegment (one side outside the domain or beyond the hull) may also be
    # split at a point strictly inside its domain triangle (p, q, r), a hair off its line:
    # the sliver left between the old edge and the two pieces lies outside the domain
    in_t = a != GHOST and alive[c >> 2] != 0
    in_u = d != GHOST and alive[tn[c] >> 2] != 0
    boundary = in_t != in_u
    if in_t:
        p, q, r = a, b, x
    else:
        p, q, r = d, x, b
    for attempt in range(len(_FALLBACK) + 1):
        f = f0 if attempt == 0 else _FALLBACK[attempt - 1]
        if f == 0.5:
            vx = 0.5 * pts[o, 0] + 0.5 * pts[w, 0]
            vy = 0.5 * pts[o, 1] + 0.5 * pts[w, 1]
        else:
            vx = pts[o, 0] + f * (pts[w, 0] - pts[o, 0])
            vy = pts[o, 1] + f * (pts[w, 1] - pts[o, 1])
        vx = _round(vx, flush)
        vy = _round(vy, flush)
        ux = _ulp(vx)
        uy = _ulp(vy)
        if not hull_side:
            if _point_ok(pts, a, b, x, d, vx, vy, orient):
                return SPLIT, vx, vy
        else:
            # a hull edge split on the edge: only a point exactly on its line keeps the
            # hull convex without slivers; look for one in the ulp neighbourhood
            for i in range(-_NEAR, _NEAR + 1):
                for j in range(-_NEAR, _NEAR + 1):
                    wx = _round(vx + i * ux, flush)
                    wy = _round(vy + j * uy, flush)
                    side, _e = orient(pts[b, 0], pts[b, 1], pts[x, 0], pts[x, 1], wx, wy)
                    if side == 0.0 and _point_ok(pts, a, b, x, d, wx, wy, orient):
                        return SPLIT, wx, wy
        if boundary:
            for i in range(-_NEAR, _NEAR + 1):
                for j in range(-_NEAR, _NEAR + 1):
                    wx = _round(vx + i * ux, flush)
                    wy = _round(vy + j * uy, flush)
                    o1, _e = orient(pts[q, 0], pts[q, 1], pts[r, 0], pts[r, 1], wx, wy)
                    o2, _e = orient(pts[r, 0], pts[r, 1], pts[p, 0], pts[p, 1], wx, wy)
                    o3, _e = orient(pts[p, 0], pts[p, 1], pts[q, 0], pts[q, 1], wx, wy)
                    if o1 > 0.0 and o2 > 0.0 and o3 > 0.0:
                        return INSIDE, wx, wy
        stats[C_RETRIES] += 1
    return HULL_KEPT if hull_side else NO_POINT, 0.0, 0.0


def grow_split_arrays(capv, pts, vt, center, tv, tn, tc, qa, qb, nq, bend_v, bend_s, nbend):
    """The arrays of a splitting kernel (this one, refinement's) after NEED_ROOM: 1.5 times
    the vertex room, twice that in triangle slots, queue room for them; the bend records
    only when full (doubling them every round would outgrow the mesh exponentially).
    Returns the new capacity and the arrays in the order given."""
    capv = int(capv * 1.5) + 16
    capt = 2 * capv
    size = max(qa.shape[0], nq + 4 * capv + 64)
    if nbend + 2 > bend_v.shape[0]:
        bsize = 2 * bend_v.shape[0] + 64
        bend_v, bend_s = _grow(bend_v, bsize), _grow(bend_s, bsize)
    return (capv, _grow(pts, capv), _grow(vt, capv), _grow(center, capv, False),
            _grow(tv, 4 * capt), _grow(tn, 4 * capt), _grow(tc, 4 * capt, -1),
            _grow(qa, size), _grow(qb, size), bend_v, bend_s)


def record_splits(I, pts, nv, tv, tn, tc, vt, ntri, nv0, bend_v, bend_s, nbend):
    """Store a splitting kernel's result in ``I``: the arrays, labels for the vertices added
    after ``nv0``, their bends, and one more edge per bend for its segment."""
    I.labels = np.concatenate([I.labels[:nv0], np.arange(nv0, nv, dtype=np.int32)])
    if nbend:
        # (no bend: the arrays stay as they are, which saves a small call a few copies)
        k = I.bends.shape[0]
        bends = np.empty((k + nbend, 2), dtype=np.int32)
        bends[:k] = I.bends
        bends[k:, 0] = bend_v[:nbend]
        bends[k:, 1] = bend_s[:nbend]
        I.bends = bends
        if getattr(I, "pieces", None) is not None:
            I.pieces = I.pieces + np.bincount(bend_s[:nbend], minlength=I.pieces.size)
    I.pts, I.nv, I.tv, I.tn, I.tc, I.vt, I.ntri = pts, nv, tv, tn, tc, vt, ntri
