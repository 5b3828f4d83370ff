"""The symbolic bounding triangle of the history-DAG algorithm (``dag``): its three far
points, the orientation rules against them and LegalizeEdge's modified illegal-edge test.

de Berg, Cheong, van Kreveld, Overmars, *Computational Geometry* (3rd ed.), end of section
9.3. The model of the far points (every rule is the limit of an exact predicate on real
coordinates) is stated in the header of ``dag``:

    p_-1 = R1 (1, -t),   p_-2 = R2 (-1, -t),   p_-3 = R3 (-t, 1),

``t`` infinitesimal and ``1/t << R1 << R2 << R3``. The helpers are ``inline="always"``
so that the kernels of ``dag_kernel`` compile them into their loops.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST
from .incremental import _incircle_ordinary, _orient_ordinary

# symbolic vertices (GHOST, -1, closes the bounding triangle); more negative = farther
SYM1 = -2    # p_-1, far east
SYM2 = -3    # p_-2, farther west
SYM3 = -4    # p_-3, farthest north

S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_VISITED, S_DUPLICATES, \
    S_CREATED, S_DESTROYED, S_SYMBOLIC, S_NODES, S_SYMBOLIC_EDGES = range(12)
# counters (``stats``) of the kernels;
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
def _u(i):
    """``i`` as an unsigned index: numba then skips the wraparound of negative indices (a
    shift, a mask and a live array length per load, which the registers of the kernels'
    loops cannot spare). Precondition (unchecked): 0 <= i < len."""
    return np.uint64(i)


@njit(cache=True, inline="always")
def _orient_q(xy, a, b, q, stats, orient):
    """Sign of orient(a, b, q) for a real row q and vertices a, b real or symbolic, counted
    in ``stats`` (``xy``: the rows, flat)."""
    ra = 2 * max(a, 0)
    rb = 2 * max(b, 0)
    ax = xy[_u(ra)] if a >= 0 else 0.0
    ay = xy[_u(ra + 1)] if a >= 0 else 0.0
    bx = xy[_u(rb)] if b >= 0 else 0.0
    by = xy[_u(rb + 1)] if b >= 0 else 0.0
    o, how = _orient_line(a, b, ax, ay, bx, by, xy[_u(2 * q)], xy[_u(2 * q + 1)], orient)
    if how == 2:
        stats[S_SYMBOLIC] += 1
    else:
        stats[S_ORIENT] += 1
        stats[S_ORIENT_EXACT] += how
    return o


@njit(cache=True, inline="always")
def _illegal(xy, a, b, d, p, stats, orient, incircle):
    """LegalizeEdge's test of the edge a -> b, with the new real point p on its left and the
    apex d (possibly the ghost) of the triangle on its right (see the module header;
    ``xy``: the rows, flat)."""
    if a >= 0 and b >= 0 and d >= 0:
        s, e = incircle(xy[_u(2 * d)], xy[_u(2 * d + 1)], xy[_u(2 * b)], xy[_u(2 * b + 1)],
                        xy[_u(2 * a)], xy[_u(2 * a + 1)], xy[_u(2 * p)], xy[_u(2 * p + 1)])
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
        return _orient_q(xy, a, d, p, stats, orient) > 0.0
    return _orient_q(xy, d, b, p, stats, orient) > 0.0


@njit(cache=True)
def symbolic_tests(pts, a, b, d, p, stats):
    """The module's two symbolic rules callable from Python (for tests and teaching), with
    the ordinary predicates (precondition: ``points_are_ordinary(pts)``): the sign of
    orient(a, b, p) and LegalizeEdge's verdict on the edge a -> b with apex d."""
    xy = pts.reshape(2 * pts.shape[0])
    return (_orient_q(xy, a, b, p, stats, _orient_ordinary),
            _illegal(xy, a, b, d, p, stats, _orient_ordinary, _incircle_ordinary))
