"""in_diametral_circle: the sign of (a - c) . (b - c), negative when c lies strictly inside the
circle with diameter ab (the angle acb is obtuse), zero on it, positive outside.

The test of Delaunay refinement (Ruppert 1995; Shewchuk 2002, "Delaunay refinement algorithms
for triangular mesh generation", section 2: a subsegment is *encroached* when a vertex lies
inside its diametral circle). The dot product is a 2x2 determinant of coordinate differences,

    (a - c) . (b - c) = det[[ax - cx, ay - cy], [cy - by, bx - cx]],

the cross product of a - c with b - c turned by a quarter turn, so orient2d's exact machinery
applies unchanged to the four differences (Shewchuk 1997, section 4): the same stage A error
bound (each difference and product is rounded once, exactly as in orient2d), the small dyadic
path, stage B, expansion arithmetic in the degree-2 range of ``_scaling.py`` and exact big
integers beyond it. Only the sign of a returned value is meaningful.
"""
import math

from numba import njit

from . import _bignum as bn
from ._arith import (diff_expansion, expansion_negate, expansion_product, expansion_sum,
                     expansion_top, is_tiny, two_sum)
from ._scaling import (ALL_ZERO, BIGNUM, G_MIN_2, M_MAX_2, NOT_FINITE, RESCALE,
                       choose_scale)
from ._stack import stack_empty
from .orient2d import ERRBOUND_A, TINY_A, _dyadic, _exact_differences, _stage_b


@njit(cache=True)
def in_diametral_circle_fast(ax, ay, bx, by, cx, cy):
    """Plain double evaluation: fast, not robust."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    return (ax - cx) * (bx - cx) + (ay - cy) * (by - cy)


@njit(cache=True, inline="always")
def in_diametral_circle_filtered(ax, ay, bx, by, cx, cy):
    """The double dot product if its sign is certified by the error bound, else NaN.

    The evaluation is orient2d's stage A on the differences acx, acy, cy - by, bx - cx, so
    its bound (3 + 16 eps) eps (|p| + |q|) and underflow guard hold as derived there.
    """
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    acx = ax - cx
    acy = ay - cy
    bcx = bx - cx
    bcy = by - cy
    left = acx * bcx
    right = acy * bcy
    dot = left + right
    errbound = ERRBOUND_A * (abs(left) + abs(right))
    if dot > errbound or -dot > errbound:
        if not (is_tiny(acx, TINY_A) or is_tiny(bcx, TINY_A)
                or is_tiny(acy, TINY_A) or is_tiny(bcy, TINY_A)):
            return dot
    return math.nan


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _expansion(ax, ay, bx, by, cx, cy):
    """Exact sign by expansion arithmetic; inputs must lie in the degree-2 safe range."""
    acx, acx_t = two_sum(ax, -cx)
    acy, acy_t = two_sum(ay, -cy)
    rx, rx_t = two_sum(cy, -by)       # the quarter-turned b - c
    ry, ry_t = two_sum(bx, -cx)
    dot = _stage_b(acx, rx, acy, ry, acx_t, rx_t, acy_t, ry_t)
    if dot == dot:
        return dot
    if acx_t == 0.0 and rx_t == 0.0 and acy_t == 0.0 and ry_t == 0.0:
        # the rounded differences are exact: four products, no arrays
        return _exact_differences(acx, rx, acy, ry)
    w = stack_empty(52)
    e_acx = w[0:2]
    e_rx = w[2:4]
    e_acy = w[4:6]
    e_ry = w[6:8]
    n_acx = diff_expansion(ax, cx, e_acx)
    n_rx = diff_expansion(cy, by, e_rx)
    n_acy = diff_expansion(ay, cy, e_acy)
    n_ry = diff_expansion(bx, cx, e_ry)
    left = w[8:16]
    right = w[16:24]
    t1 = w[24:28]
    t2 = w[28:36]
    nl = expansion_product(e_acx, n_acx, e_ry, n_ry, left, t1, t2)
    nr = expansion_product(e_acy, n_acy, e_rx, n_rx, right, t1, t2)
    expansion_negate(right, nr)
    dot = w[36:52]
    n = expansion_sum(left, nl, right, nr, dot)
    return expansion_top(dot, n)


@njit(cache=True)
def _bignum(ax, ay, bx, by, cx, cy):
    """Exact sign with big integers: always decides, slowly."""
    r = bn.bignum_rows(12)
    bn.load_coordinates((ax, ay, bx, by, cx, cy), r)
    bn.sub(r[6], r[0], r[4])      # acx
    bn.sub(r[7], r[2], r[4])      # bcx
    bn.sub(r[8], r[1], r[5])      # acy
    bn.sub(r[9], r[3], r[5])      # bcy
    bn.mul(r[10], r[6], r[7])
    bn.mul(r[11], r[8], r[9])
    bn.add(r[10], r[10], r[11])
    return float(bn.sign(r[10]))


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def in_diametral_circle_exact(ax, ay, bx, by, cx, cy):
    """Exact sign for every finite input; no filter needed in front. NaN for inf/NaN input."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    acx, acx_t = two_sum(ax, -cx)
    acy, acy_t = two_sum(ay, -cy)
    rx, rx_t = two_sum(cy, -by)
    ry, ry_t = two_sum(bx, -cx)
    if acx_t == 0.0 and rx_t == 0.0 and acy_t == 0.0 and ry_t == 0.0:
        dot = _dyadic(acx, rx, acy, ry)    # (inf/NaN inputs have NaN tails)
        if dot == dot:
            return dot
    status, k = choose_scale((ax, ay, bx, by, cx, cy), G_MIN_2, M_MAX_2)
    if status == RESCALE:
        # degree 2 and homogeneous: scaling every input by 2^k keeps the sign
        ax = math.ldexp(ax, k)
        ay = math.ldexp(ay, k)
        bx = math.ldexp(bx, k)
        by = math.ldexp(by, k)
        cx = math.ldexp(cx, k)
        cy = math.ldexp(cy, k)
    elif status == BIGNUM:
        return _bignum(ax, ay, bx, by, cx, cy)
    elif status == ALL_ZERO:
        return 0.0
    elif status == NOT_FINITE:
        return math.nan
    return _expansion(ax, ay, bx, by, cx, cy)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def in_diametral_circle(ax, ay, bx, by, cx, cy):
    """Sign of (a - c) . (b - c): < 0 when c lies strictly inside the circle with diameter
    ab, exactly 0 on it (or when c is a or b), > 0 outside. Exact for every finite double
    input.

    Returns a float whose sign is the answer; its magnitude is only an estimate.
    """
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    dot = in_diametral_circle_filtered(ax, ay, bx, by, cx, cy)
    if dot == dot:
        return dot
    return in_diametral_circle_exact(ax, ay, bx, by, cx, cy)
