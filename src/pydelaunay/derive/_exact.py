"""Exact comparison of two distances from a common point, and the two exact predicates the
derived structures use (orient2d and plain incircle, filter first, in two variants).

``compare_distances(p, q, r)`` is the sign of |q - p|^2 - |r - p|^2, a homogeneous polynomial
of degree 2 in the coordinates.  A floating-point filter decides it when its error bound
certifies the sign (each difference, square and sum is rounded once: the error is below
6 eps times the sum of the four squares, we take 8 eps); otherwise the value is computed
exactly with the big integers of ``predicates._bignum`` (Shewchuk 1997, section 4, for the
filter; any finite input is decided, slowly on this rare path).
"""
import math

from numba import njit

from ..predicates import _bignum as bn
from ..predicates import (incircle_exact, incircle_exact_in_range, incircle_filtered,
                          incircle_filtered_unguarded, orient2d_exact,
                          orient2d_exact_in_range, orient2d_filtered,
                          orient2d_filtered_unguarded)

_EPS = 2.0 ** -53
_ERRBOUND = 8.0 * _EPS
# below this the squares may lose relative accuracy to underflow: decide exactly
_TINY = 2.0 ** -900


@njit(cache=True)
def _compare_bignum(px, py, qx, qy, rx, ry):
    r = bn.bignum_rows(14)
    bn.load_coordinates((px, py, qx, qy, rx, ry), r)
    bn.sub(r[6], r[2], r[0])      # qx - px
    bn.sub(r[7], r[3], r[1])      # qy - py
    bn.sub(r[8], r[4], r[0])      # rx - px
    bn.sub(r[9], r[5], r[1])      # ry - py
    bn.mul(r[10], r[6], r[6])
    bn.mul(r[11], r[7], r[7])
    bn.add(r[10], r[10], r[11])
    bn.mul(r[12], r[8], r[8])
    bn.mul(r[13], r[9], r[9])
    bn.add(r[12], r[12], r[13])
    bn.sub(r[10], r[10], r[12])
    return float(bn.sign(r[10]))


@njit(cache=True)
def compare_distances(px, py, qx, qy, rx, ry):
    """Sign of |q - p|^2 - |r - p|^2: > 0 when q is farther from p than r, 0 on a tie.
    Exact for every finite double input."""
    ux = qx - px
    uy = qy - py
    vx = rx - px
    vy = ry - py
    s = ux * ux + uy * uy
    t = vx * vx + vy * vy
    d = s - t
    perm = s + t
    if perm >= _TINY and perm < math.inf:
        bound = _ERRBOUND * perm
        if d > bound:
            return 1.0
        if -d > bound:
            return -1.0
    return _compare_bignum(px, py, qx, qy, rx, ry)


# The kernels that call orient2d or incircle come in two compiled copies, as in
# build/incremental.py: "ordinary" for point sets where ``points_are_ordinary`` holds (the
# unguarded filters and exact paths without big integers, which the build has compiled
# already), "any" for every finite input.  Each pair is passed to an uncached inline body.
@njit(cache=True, inline="always")
def orient_any(ax, ay, bx, by, cx, cy):
    """Exact orient2d: > 0 when a, b, c turn counter-clockwise."""
    d = orient2d_filtered(ax, ay, bx, by, cx, cy)
    if d != d:
        return orient2d_exact(ax, ay, bx, by, cx, cy)
    return d


@njit(cache=True, inline="always")
def orient_ordinary(ax, ay, bx, by, cx, cy):
    """``orient_any`` for ordinary point sets."""
    d = orient2d_filtered_unguarded(ax, ay, bx, by, cx, cy)
    if d != d:
        return orient2d_exact_in_range(ax, ay, bx, by, cx, cy)
    return d


@njit(cache=True, inline="always")
def incircle_any(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact incircle (no perturbation): 0 exactly when the four points are cocircular."""
    d = incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy)
    if d != d:
        return incircle_exact(ax, ay, bx, by, cx, cy, dx, dy)
    return d


@njit(cache=True, inline="always")
def incircle_ordinary(ax, ay, bx, by, cx, cy, dx, dy):
    """``incircle_any`` for ordinary point sets."""
    d = incircle_filtered_unguarded(ax, ay, bx, by, cx, cy, dx, dy)
    if d != d:
        return incircle_exact_in_range(ax, ay, bx, by, cx, cy, dx, dy)
    return d
