"""When is expansion arithmetic exact, and which power of two makes it so.

The three determinants are homogeneous polynomials of degree n (orient2d 2, orient3d 3,
incircle 4), so multiplying every input by the same 2^k multiplies the value by 2^(n k) and keeps
its sign; the multiplication itself is exact when no result leaves the finite range or drops bits
below 2^-1074.

Derivation of the safe range.  Let every nonzero input be a multiple of 2^g (we use the
conservative g = min over inputs of ulp exponent, i.e. frexp exponent - 53, at least -1074) and
below 2^M in magnitude.

* Granularity.  Differences, their two_sum tails and every value computed from degree-j products
  are integer multiples of 2^(j g): rounding a multiple of 2^h to a double gives a multiple of 2^h,
  and two_sum errors are exact differences.  A product x*y of a degree-j and a degree-1 value has
  error x*y - fl(x*y) = E 2^(lowbit(x)+lowbit(y)) with |E| < 2^53 (each factor has at most 53
  significant bits), so FMA returns it exactly as long as (j+1) g >= -1074, i.e. no product ever
  underflows.  Degree n needs n g >= -1074:  g >= -537 (n=2), -358 (n=3), -268 (n=4).
* Magnitude.  A difference and its tail sum to less than 2^(M+2) in absolute value.  Every
  intermediate (component, partial sum, two_sum temporary) is bounded by about twice the sum over
  the monomials of the absolute products: 2 monomials (orient2d) < 2^(2M+6), 6 (orient3d)
  < 2^(3M+10), 12 (incircle) < 2^(4M+14).  Keeping that below 2^1023 with a margin of 2^8 gives
  M <= 505 (n=2), 335 (n=3), 250 (n=4).

So the exact range is: nonzero |inputs| in [2^(g_min + 53), 2^M) without rescaling, or an
exponent spread (frexp exponent of the largest minus that of the smallest nonzero input) of at most
M - g_min - 53 = 989 (n=2), 640 (n=3), 465 (n=4) with a rescale.  Wider spreads go to the exact
big-integer fallback.
"""
import math

from numba import njit

# Status codes of choose_scale.
IN_RANGE = 0      # use the inputs as they are
RESCALE = 1       # multiply every input by 2^k first
BIGNUM = 2        # spread too wide: use exact integers
ALL_ZERO = 3      # every input is zero: the determinant is 0
NOT_FINITE = 4    # an input is inf or NaN: no meaningful answer

G_MIN_2, M_MAX_2 = -537, 505
G_MIN_3, M_MAX_3 = -358, 335
G_MIN_4, M_MAX_4 = -268, 250


@njit(cache=True)
def choose_scale(coords, gmin, mmax):
    """Return (status, k) for the tuple of inputs ``coords`` and a degree's (g_min, M)."""
    amax = 0.0
    amin = math.inf
    for v in coords:
        a = abs(v)
        if a != a or a == math.inf:
            return NOT_FINITE, 0
        if a > amax:
            amax = a
        if a != 0.0 and a < amin:
            amin = a
    if amax == 0.0:
        return ALL_ZERO, 0
    if amax < math.ldexp(1.0, mmax) and amin >= math.ldexp(1.0, gmin + 53):
        return IN_RANGE, 0
    emax = math.frexp(amax)[1]            # amax < 2^emax
    gran = max(math.frexp(amin)[1] - 53, -1074)
    k_lo = gmin - gran                    # need gran + k >= gmin
    k_hi = mmax - emax                    # need emax + k <= mmax
    if k_lo > k_hi:
        return BIGNUM, 0
    if k_lo > 0:
        return RESCALE, k_lo
    if k_hi < 0:
        return RESCALE, k_hi
    return IN_RANGE, 0


@njit(cache=True)
def points_in_expansion_range(pts):
    """Whether every orient2d and incircle call on rows of the finite (n, 2) array ``pts``
    is decided without big integers. A call needs them only when its own largest and smallest
    nonzero inputs are too far apart (``choose_scale`` returns BIGNUM); the whole set's
    extremes bound every call's, so testing them once suffices (degree 4 is the stricter)."""
    amax = 0.0
    amin = math.inf
    for i in range(pts.shape[0]):
        for k in range(2):
            a = abs(pts[i, k])
            if a > amax:
                amax = a
            if a != 0.0 and a < amin:
                amin = a
    if amax == 0.0:
        return True
    return choose_scale((amax, amin), G_MIN_4, M_MAX_4)[0] != BIGNUM
