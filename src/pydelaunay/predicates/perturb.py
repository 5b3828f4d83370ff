"""incircle with a symbolic tie-break: Simulation of Simplicity (Edelsbrunner and Mücke 1990).

When the four points are exactly cocircular, lower each point p's lifted height x^2 + y^2 by
eps^r(p), where 0 < eps is infinitesimal and the rank r(p) gives the lexicographically largest
point (compare x, then y) the dominant perturbation.  Expanding the lifted 4x4 determinant
along its height column, lowering p's height adds the cofactor term

    d: +eps_d * orient2d(a, b, c)        a: -eps_a * orient2d(d, b, c)
    b: -eps_b * orient2d(a, d, c)        c: -eps_c * orient2d(a, b, d)

so the sign of the perturbed determinant is that of the first nonzero term, taking the points in
decreasing lexicographic order.  The tie-break depends on coordinates only, never on the order
of the arguments: a cyclic shift of a, b, c keeps the sign, a swap of two of them flips it.
"""
from numba import njit

from .incircle import incircle, incircle_in_range
from .orient2d import orient2d, orient2d_in_range


@njit(cache=True)
def _lex_greater(px, py, qx, qy):
    return px > qx or (px == qx and py > qy)


@njit(cache=True, inline="always")
def _tie_order(ax, ay, bx, by, cx, cy, dx, dy):
    """The four points (0 = a, ..., 3 = d) in decreasing lexicographic order; equal points
    in argument order."""
    xs = (ax, bx, cx, dx)
    ys = (ay, by, cy, dy)
    # rank[i] = number of points that come before point i in decreasing lexicographic order
    rank = [0, 0, 0, 0]
    for i in range(4):
        for j in range(4):
            if j != i and (_lex_greater(xs[j], ys[j], xs[i], ys[i])
                           or (xs[j] == xs[i] and ys[j] == ys[i] and j < i)):
                rank[i] += 1
    order = [0, 0, 0, 0]
    for i in range(4):
        order[rank[i]] = i
    return order


@njit(cache=True, inline="always")
def _term_points(i, ax, ay, bx, by, cx, cy, dx, dy):
    """The sign and the three points of the perturbation term of point ``i`` (see above)."""
    if i == 3:
        return 1.0, ax, ay, bx, by, cx, cy
    if i == 0:
        return -1.0, dx, dy, bx, by, cx, cy
    if i == 1:
        return -1.0, ax, ay, dx, dy, cx, cy
    return -1.0, ax, ay, bx, by, dx, dy


@njit(cache=True, inline="always")
def _perturbed(ax, ay, bx, by, cx, cy, dx, dy, incircle_sign, orient_sign):
    det = incircle_sign(ax, ay, bx, by, cx, cy, dx, dy)
    if det != 0.0:
        return det
    for i in _tie_order(ax, ay, bx, by, cx, cy, dx, dy):
        s, px, py, qx, qy, rx, ry = _term_points(i, ax, ay, bx, by, cx, cy, dx, dy)
        term = s * orient_sign(px, py, qx, qy, rx, ry)
        if term != 0.0:
            return term
    return 0.0


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle_perturbed(ax, ay, bx, by, cx, cy, dx, dy):
    """Sign of incircle when it is nonzero; otherwise the symbolic tie-break above.

    Never 0 for four distinct points with a, b, c not collinear.  Returns 0.0 only when every
    perturbation term vanishes (duplicate points, or all four collinear); with duplicates the
    equal points are taken in argument order, so the result is deterministic but not
    argument-order independent.
    """
    return _perturbed(float(ax), float(ay), float(bx), float(by), float(cx), float(cy),
                      float(dx), float(dy), incircle, orient2d)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle_perturbed_in_range(ax, ay, bx, by, cx, cy, dx, dy):
    """``incircle_perturbed`` for inputs in the expansion range, without the big-integer
    fallback (NaN where it would be needed; see ``incircle_exact_in_range``)."""
    return _perturbed(float(ax), float(ay), float(bx), float(by), float(cx), float(cy),
                      float(dx), float(dy), incircle_in_range, orient2d_in_range)
