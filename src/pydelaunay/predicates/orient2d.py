"""orient2d: the sign of det[[ax-cx, ay-cy], [bx-cx, by-cy]], positive for a, b, c counter-clockwise.

Shewchuk (1997), section 4: a floating-point filter (stage A), then the exact path: a small
dyadic path (exact differences that are multiples of 2^g below 2^(g+26): the double evaluation is
exact), stage B (the error-free products of the rounded differences plus the first-order tail
terms, with an eps^2 error bound), exact expansion arithmetic, and beyond the range where that is
exact (``_scaling.py``), exact big integers.
Only the sign of a returned value is meaningful (its magnitude is at most a rough estimate).
"""
import math

from numba import njit

from . import _bignum as bn
from ._arith import (diff_expansion, expansion_negate, expansion_product, expansion_sum,
                     expansion_top, is_int, is_tiny, two_product, two_sum, binade, pow2)
from ._scaling import (ALL_ZERO, BIGNUM, G_MIN_2, M_MAX_2, NOT_FINITE, RESCALE,
                       choose_scale)
from ._stack import stack_empty

_EPS = 2.0 ** -53
ERRBOUND_A = (3.0 + 16.0 * _EPS) * _EPS
# Stage A's bound assumes every product has relative error <= eps.  Nonzero differences of at
# least 2^-480 make every product >= 2^-960 and the bound itself a normal number, so no
# underflow can hide an error; overflow shows up as inf/NaN in the bound and fails the test.
TINY_A = 2.0 ** -480


@njit(cache=True)
def orient2d_fast(ax, ay, bx, by, cx, cy):
    """Plain double evaluation: fast, not robust."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    return (ax - cx) * (by - cy) - (ay - cy) * (bx - cx)


@njit(cache=True, inline="always")
def orient2d_filtered(ax, ay, bx, by, cx, cy):
    """The double determinant if its sign is certified by the error bound, else NaN."""
    return _stage_a(float(ax), float(ay), float(bx), float(by), float(cx), float(cy), True)


@njit(cache=True, inline="always")
def orient2d_filtered_unguarded(ax, ay, bx, by, cx, cy):
    """``orient2d_filtered`` without the underflow guard, for float64 arguments.

    Precondition (unchecked): no coordinate difference is nonzero and below 2^-480 in
    magnitude; it holds when every nonzero coordinate has magnitude >= 2^-180 (see
    ``incircle_filtered_unguarded``).
    """
    return _stage_a(ax, ay, bx, by, cx, cy, False)


@njit(cache=True, inline="always")
def _stage_a(ax, ay, bx, by, cx, cy, guard):
    acx = ax - cx
    bcx = bx - cx
    acy = ay - cy
    bcy = by - cy
    detleft = acx * bcy
    detright = acy * bcx
    det = detleft - detright
    errbound = ERRBOUND_A * (abs(detleft) + abs(detright))
    if det > errbound or -det > errbound:
        if not guard or not (is_tiny(acx, TINY_A) or is_tiny(bcx, TINY_A)
                             or is_tiny(acy, TINY_A) or is_tiny(bcy, TINY_A)):
            return det
    return math.nan


@njit(cache=True)
def _exact_differences(acx, bcx, acy, bcy):
    """Exact sign of acx*bcy - acy*bcx for doubles (the differences, when they were exact)."""
    p, pe = two_product(acx, bcy)
    q, qe = two_product(acy, bcx)
    # (pe + p) - (qe + q) by two grow-expansion steps: |h0| < |h1| < |h2| < |h3| ignoring zeros.
    s, h0 = two_sum(pe, -qe)
    h2, h1 = two_sum(p, s)
    s, h1 = two_sum(h1, -q)
    h3, h2 = two_sum(h2, s)
    if h3 != 0.0:
        return h3
    if h2 != 0.0:
        return h2
    if h1 != 0.0:
        return h1
    return h0


# Small dyadic path.  Exact differences, m the largest magnitude, 2^(E-1) <= m < 2^E, g = E - 26:
# if each difference is an integer multiple of 2^g, the integers x = d 2^-g have |x| < 2^26, the
# two products are integers below 2^52 and their difference is below 2^53: all exact doubles, so
# the double evaluation is the determinant (times 2^-2g), exact zeros included.  The scaled x is
# exact unless it underflows, and then it is not a nonzero integer (see incircle.py).
DYADIC_BITS_2 = 26


@njit(cache=True)
def _dyadic(acx, bcx, acy, bcy):
    """The exact determinant (times 2^-2g) when the condition above holds, else NaN."""
    m = max(abs(acx), abs(bcx), abs(acy), abs(bcy))
    if m == 0.0:
        return 0.0
    e = binade(m)
    if e < -500 or e > 500:
        return math.nan
    f = pow2(DYADIC_BITS_2 - e)
    ax = acx * f
    bx = bcx * f
    ay = acy * f
    by = bcy * f
    if not (is_int(ax, acx) and is_int(bx, bcx) and is_int(ay, acy) and is_int(by, bcy)):
        return math.nan
    return ax * by - ay * bx


# Stage B.  det = (h + t) cross products, h the rounded differences, |t| <= eps |h|.  With
# p + pe = acx bcy and q + qe = acy bcx (error-free), x + xe = p - q (two_sum) and P = |p| + |q|:
#   det = x + (xe + pe - qe) + F + G,  F the first-order tail terms, |G| <= 2.01 eps^2 P.
# est = x + ((xe + (pe - qe)) + fl(F)):  the small sum has 3 roundings on terms of magnitude
# <= (1 + 1 + 2.01) eps P: <= 12.1 eps^2 P; fl(F) (depth 3, terms <= 2 eps P): <= 6.02 eps^2 P;
# the last addition <= eps |est|.  |det - est| <= eps |est| + 20.2 eps^2 P, so
# 2 eps |est| + 64 eps^2 P (P >= 2^-900 so it does not underflow) is a safe bound.
ERRBOUND_B = 64.0 * _EPS * _EPS
PERM_MIN_B = 2.0 ** -900


@njit(cache=True)
def _stage_b(acx, bcx, acy, bcy, acxt, bcxt, acyt, bcyt):
    """A certified approximation of the determinant (heads, then tails), or NaN."""
    p, pe = two_product(acx, bcy)
    q, qe = two_product(acy, bcx)
    x, xe = two_sum(p, -q)
    perm = abs(p) + abs(q)
    if not perm >= PERM_MIN_B:
        return math.nan
    small = xe + (pe - qe)
    if acxt != 0.0 or bcxt != 0.0 or acyt != 0.0 or bcyt != 0.0:
        small += (acx * bcyt + bcy * acxt) - (acy * bcxt + bcx * acyt)
    est = x + small
    errbound = 2.0 * _EPS * abs(est) + ERRBOUND_B * perm
    if est > errbound or -est > errbound:
        return est
    return math.nan


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _expansion(ax, ay, bx, by, cx, cy):
    """Exact sign by expansion arithmetic; inputs must lie in the degree-2 safe range."""
    acx, acx_t = two_sum(ax, -cx)
    bcx, bcx_t = two_sum(bx, -cx)
    acy, acy_t = two_sum(ay, -cy)
    bcy, bcy_t = two_sum(by, -cy)
    det = _stage_b(acx, bcx, acy, bcy, acx_t, bcx_t, acy_t, bcy_t)
    if det == det:
        return det
    if acx_t == 0.0 and bcx_t == 0.0 and acy_t == 0.0 and bcy_t == 0.0:
        # Intermediate stage: the rounded differences are exact, no arrays needed.
        return _exact_differences(acx, bcx, acy, bcy)
    w = stack_empty(52)
    acx = w[0:2]
    bcx = w[2:4]
    acy = w[4:6]
    bcy = w[6:8]
    n_acx = diff_expansion(ax, cx, acx)
    n_bcx = diff_expansion(bx, cx, bcx)
    n_acy = diff_expansion(ay, cy, acy)
    n_bcy = diff_expansion(by, cy, bcy)
    left = w[8:16]
    right = w[16:24]
    t1 = w[24:28]
    t2 = w[28:36]
    nl = expansion_product(acx, n_acx, bcy, n_bcy, left, t1, t2)
    nr = expansion_product(acy, n_acy, bcx, n_bcx, right, t1, t2)
    expansion_negate(right, nr)
    det = w[36:52]
    n = expansion_sum(left, nl, right, nr, det)
    return expansion_top(det, n)


@njit(cache=True)
def _bignum(ax, ay, bx, by, cx, cy):
    """Exact sign with big integers: always decides, slowly."""
    r = bn.bignum_rows(12)
    bn.load_coordinates((ax, ay, bx, by, cx, cy), r)
    bn.sub(r[6], r[0], r[4])      # acx
    bn.sub(r[7], r[2], r[4])      # bcx
    bn.sub(r[8], r[1], r[5])      # acy
    bn.sub(r[9], r[3], r[5])      # bcy
    bn.mul(r[10], r[6], r[9])
    bn.mul(r[11], r[8], r[7])
    bn.sub(r[10], r[10], r[11])
    return float(bn.sign(r[10]))


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient2d_exact(ax, ay, bx, by, cx, cy):
    """Exact sign for every finite input; no filter needed in front.  NaN for inf/NaN input."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    det = orient2d_exact_in_range(ax, ay, bx, by, cx, cy)
    if det != det and choose_scale((ax, ay, bx, by, cx, cy), G_MIN_2, M_MAX_2)[0] == BIGNUM:
        return _bignum(ax, ay, bx, by, cx, cy)
    return det


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient2d_exact_in_range(ax, ay, bx, by, cx, cy):
    """``orient2d_exact`` without the big-integer fallback: NaN where only big integers
    could decide and for inf/NaN input (see ``incircle_exact_in_range``)."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    acx, acx_t = two_sum(ax, -cx)
    bcx, bcx_t = two_sum(bx, -cx)
    acy, acy_t = two_sum(ay, -cy)
    bcy, bcy_t = two_sum(by, -cy)
    if acx_t == 0.0 and bcx_t == 0.0 and acy_t == 0.0 and bcy_t == 0.0:
        det = _dyadic(acx, bcx, acy, bcy)    # (inf/NaN inputs have NaN tails)
        if det == det:
            return det
    status, k = choose_scale((ax, ay, bx, by, cx, cy), G_MIN_2, M_MAX_2)
    if status == RESCALE:
        ax = math.ldexp(ax, k)
        ay = math.ldexp(ay, k)
        bx = math.ldexp(bx, k)
        by = math.ldexp(by, k)
        cx = math.ldexp(cx, k)
        cy = math.ldexp(cy, k)
    elif status == BIGNUM:
        return math.nan
    elif status == ALL_ZERO:
        return 0.0
    elif status == NOT_FINITE:
        return math.nan
    return _expansion(ax, ay, bx, by, cx, cy)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient2d(ax, ay, bx, by, cx, cy):
    """Sign of det[[ax-cx, ay-cy], [bx-cx, by-cy]]: > 0 when a, b, c are counter-clockwise,
    < 0 when clockwise, exactly 0 when collinear.  Exact for every finite double input.

    Returns a float whose sign is the answer; its magnitude is only an estimate.
    """
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    det = orient2d_filtered(ax, ay, bx, by, cx, cy)
    if det == det:
        return det
    return orient2d_exact(ax, ay, bx, by, cx, cy)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient2d_in_range(ax, ay, bx, by, cx, cy):
    """``orient2d`` for inputs in the expansion range (NaN outside it)."""
    ax, ay, bx, by, cx, cy = float(ax), float(ay), float(bx), float(by), float(cx), float(cy)
    det = orient2d_filtered(ax, ay, bx, by, cx, cy)
    if det == det:
        return det
    return orient2d_exact_in_range(ax, ay, bx, by, cx, cy)
