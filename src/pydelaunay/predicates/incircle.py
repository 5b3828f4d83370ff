"""incircle: the sign of the lifted determinant

    | adx  ady  adx^2 + ady^2 |
    | bdx  bdy  bdx^2 + bdy^2 |      adx = ax - dx, ...
    | cdx  cdy  cdx^2 + cdy^2 |

positive when d lies strictly inside the circle through a, b, c taken counter-clockwise (negative
inside when a, b, c are clockwise), zero when the four points are cocircular (or a, b, c collinear
and d on their line).

Shewchuk (1997), section 4: a floating-point filter (stage A), then the exact path
``incircle_exact``, which tries, in order,

1. the *small dyadic* path (``_dyadic``): when the six differences are exact doubles that are
   integer multiples of one power of two 2^g and below 2^(g+12), the plain double evaluation is
   exact (integer grids, exactly cocircular grid points: exact zeros at ~100M calls/s);
2. stage B (``_stage_b``): the determinant of the rounded differences from error-free products
   and a compensated sum, plus the first-order tail terms (Shewchuk's stage C), with a rigorous
   error bound of order eps^2 times the permanent: decides near-degenerate input whose
   determinant is not (nearly) an exact zero;
3. exact expansion arithmetic (cheaper when the differences are exact doubles), and beyond its
   safe range (``_scaling.py``) exact big integers.

Only the sign of a returned value is meaningful.
"""
import math

from numba import njit

from . import _bignum as bn
from ._arith import (binade, cross_expansion, diff_expansion, expansion_negate,
                     expansion_product, expansion_scale, expansion_sum, expansion_top, is_int,
                     is_tiny, pow2, two_product, two_sum)
from ._scaling import (ALL_ZERO, BIGNUM, G_MIN_4, M_MAX_4, NOT_FINITE, RESCALE,
                       choose_scale)
from ._stack import stack_empty

_EPS = 2.0 ** -53
ERRBOUND_A = (10.0 + 96.0 * _EPS) * _EPS
# Nonzero differences of at least 2^-240 keep every product in the filter normal: squares and
# 2x2 products >= 2^-480, a nonzero 2x2 minor >= 2^-532, the final products >= 2^-1012, the
# permanent's terms >= 2^-960.  Overflow turns the bound into inf/NaN, which fails the test.
TINY_A = 2.0 ** -240


@njit(cache=True)
def incircle_fast(ax, ay, bx, by, cx, cy, dx, dy):
    """Plain double evaluation: fast, not robust."""
    ax, ay, bx, by = float(ax), float(ay), float(bx), float(by)
    cx, cy, dx, dy = float(cx), float(cy), float(dx), float(dy)
    adx = ax - dx
    ady = ay - dy
    bdx = bx - dx
    bdy = by - dy
    cdx = cx - dx
    cdy = cy - dy
    alift = adx * adx + ady * ady
    blift = bdx * bdx + bdy * bdy
    clift = cdx * cdx + cdy * cdy
    return (alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy)
            + clift * (adx * bdy - bdx * ady))


@njit(cache=True, inline="always")
def incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy):
    """The double determinant if its sign is certified by the error bound, else NaN."""
    return _stage_a(float(ax), float(ay), float(bx), float(by), float(cx), float(cy),
                    float(dx), float(dy), True)


@njit(cache=True, inline="always")
def incircle_filtered_unguarded(ax, ay, bx, by, cx, cy, dx, dy):
    """``incircle_filtered`` without the underflow guard, for float64 arguments.

    Precondition (unchecked): no coordinate difference is nonzero and below 2^-240 in
    magnitude. It holds when every nonzero coordinate has magnitude >= 2^-180: a difference
    of two such doubles is then 0 or at least ulp(2^-180) = 2^-232.
    """
    return _stage_a(ax, ay, bx, by, cx, cy, dx, dy, False)


@njit(cache=True, inline="always")
def _stage_a(ax, ay, bx, by, cx, cy, dx, dy, guard):
    adx = ax - dx
    ady = ay - dy
    bdx = bx - dx
    bdy = by - dy
    cdx = cx - dx
    cdy = cy - dy
    bdxcdy = bdx * cdy
    cdxbdy = cdx * bdy
    alift = adx * adx + ady * ady
    cdxady = cdx * ady
    adxcdy = adx * cdy
    blift = bdx * bdx + bdy * bdy
    adxbdy = adx * bdy
    bdxady = bdx * ady
    clift = cdx * cdx + cdy * cdy
    det = (alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy)
           + clift * (adxbdy - bdxady))
    permanent = ((abs(bdxcdy) + abs(cdxbdy)) * alift + (abs(cdxady) + abs(adxcdy)) * blift
                 + (abs(adxbdy) + abs(bdxady)) * clift)
    errbound = ERRBOUND_A * permanent
    if det > errbound or -det > errbound:
        if not guard or not (is_tiny(adx, TINY_A) or is_tiny(ady, TINY_A)
                             or is_tiny(bdx, TINY_A) or is_tiny(bdy, TINY_A)
                             or is_tiny(cdx, TINY_A) or is_tiny(cdy, TINY_A)):
            return det
    return math.nan


# --- the small dyadic path -----------------------------------------------------------------------
#
# Let the six differences be exact doubles (two_sum tails zero), m the largest magnitude,
# 2^(E-1) <= m < 2^E, and g = E - 12.  If every difference d is an integer multiple of 2^g, the
# integers x = d 2^-g satisfy |x| < 2^12, so
#     x^2 < 2^24,  lift = x^2 + y^2 < 2^25,  a product of two x < 2^24,  a minor < 2^25,
#     a term lift * minor < 2^50,  and the sum of the three terms < 3 * 2^50 < 2^52.
# Every intermediate is an integer below 2^53, hence a double, and every operation is exact: the
# double evaluation of the x's *is* the determinant (times 2^-4g > 0), including an exact 0.
# x = d * 2^(12-E) is computed exactly unless it underflows, and then it is not a nonzero
# integer: the test "x is an integer, and nonzero unless d is" cannot be fooled.  E is limited to
# [-256, 254] only so that 2^(12-E) is a normal double (the x's themselves never overflow).
DYADIC_BITS_4 = 12


@njit(cache=True)
def _dyadic(adx, ady, bdx, bdy, cdx, cdy):
    """The exact determinant (times 2^-4g) when the condition above holds, else NaN."""
    m = max(abs(adx), abs(ady), abs(bdx), abs(bdy), abs(cdx), abs(cdy))
    if m == 0.0:
        return 0.0
    e = binade(m)
    if e < -256 or e > 254:
        return math.nan
    f = pow2(DYADIC_BITS_4 - e)
    ax = adx * f
    ay = ady * f
    bx = bdx * f
    by = bdy * f
    cx = cdx * f
    cy = cdy * f
    if not (is_int(ax, adx) and is_int(ay, ady) and is_int(bx, bdx) and is_int(by, bdy)
            and is_int(cx, cdx) and is_int(cy, cdy)):
        return math.nan
    return ((ax * ax + ay * ay) * (bx * cy - cx * by) + (bx * bx + by * by) * (cx * ay - ax * cy)
            + (cx * cx + cy * cy) * (ax * by - bx * ay))


# --- stage B: compensated evaluation with a rigorous bound -------------------------------------
#
# Inputs: heads h (the rounded differences) and tails t (h + t exact, |t| <= eps |h|, eps = 2^-53),
# every input in the degree-4 safe range of _scaling.py (so every product has relative error
# <= eps or is exact, and nothing overflows).  det(h) is a sum of 12 monomials
# u^2 * (+-v w); each is formed from two error-free products sq = p + pe, pr = q + qe as
# r + re (two_product(p, q)) + lo with lo = re + (p qe + pe q) (dropping pe qe <= eps^2 |r|).
# The r's are summed with two_sum, their errors e_k and the lo's go into `small`, and so do the
# first-order tail terms T1 (Shewchuk's stage C formula).  With P = sum |r_k| (the permanent):
#   monomials: dropped pe qe and the rounding of lo: <= 5.01 eps^2 P
#   small: <= 25 terms of total magnitude <= (11 + 1 + 4) eps P, rounded: <= 400.1 eps^2 P
#   T1: depth-7 evaluation of first-order terms of magnitude <= 4 eps P: <= 28.1 eps^2 P
#   terms with two or more tails: <= ((1 + eps)^4 - 1 - 4 eps) P <= 6.01 eps^2 P
#   the final addition: <= eps |est|.
# So |det - est| <= eps |est| + 440 eps^2 P (P itself rounded by <= 15 eps), and
# ERRBOUND_B = 2^-96 = 1024 eps^2 leaves a factor two.  The bound must not underflow: P >= 2^-900.
ERRBOUND_B = 1024.0 * _EPS * _EPS
PERM_MIN_B = 2.0 ** -900


@njit(cache=True)
def _monomial(s, small, perm, p, pe, q, qe):
    """Add (p + pe) * (q + qe) into the compensated sum (s, small) and |p q| into perm."""
    r, re = two_product(p, q)
    lo = re + (p * qe + pe * q)
    s, e = two_sum(s, r)
    return s, small + (e + lo), perm + abs(r)


@njit(cache=True)
def _stage_b(ax, ay, bx, by, cx, cy, axt, ayt, bxt, byt, cxt, cyt):
    """A certified approximation of the determinant (heads ax.., tails axt..), or NaN."""
    axx, axx_e = two_product(ax, ax)
    ayy, ayy_e = two_product(ay, ay)
    bxx, bxx_e = two_product(bx, bx)
    byy, byy_e = two_product(by, by)
    cxx, cxx_e = two_product(cx, cx)
    cyy, cyy_e = two_product(cy, cy)
    bxcy, bxcy_e = two_product(bx, cy)
    bycx, bycx_e = two_product(by, cx)
    cxay, cxay_e = two_product(cx, ay)
    cyax, cyax_e = two_product(cy, ax)
    axby, axby_e = two_product(ax, by)
    aybx, aybx_e = two_product(ay, bx)
    s, small, perm = 0.0, 0.0, 0.0
    s, small, perm = _monomial(s, small, perm, axx, axx_e, bxcy, bxcy_e)
    s, small, perm = _monomial(s, small, perm, axx, axx_e, -bycx, -bycx_e)
    s, small, perm = _monomial(s, small, perm, ayy, ayy_e, bxcy, bxcy_e)
    s, small, perm = _monomial(s, small, perm, ayy, ayy_e, -bycx, -bycx_e)
    s, small, perm = _monomial(s, small, perm, bxx, bxx_e, cxay, cxay_e)
    s, small, perm = _monomial(s, small, perm, bxx, bxx_e, -cyax, -cyax_e)
    s, small, perm = _monomial(s, small, perm, byy, byy_e, cxay, cxay_e)
    s, small, perm = _monomial(s, small, perm, byy, byy_e, -cyax, -cyax_e)
    s, small, perm = _monomial(s, small, perm, cxx, cxx_e, axby, axby_e)
    s, small, perm = _monomial(s, small, perm, cxx, cxx_e, -aybx, -aybx_e)
    s, small, perm = _monomial(s, small, perm, cyy, cyy_e, axby, axby_e)
    s, small, perm = _monomial(s, small, perm, cyy, cyy_e, -aybx, -aybx_e)
    if not perm >= PERM_MIN_B:
        return math.nan
    if axt != 0.0 or ayt != 0.0 or bxt != 0.0 or byt != 0.0 or cxt != 0.0 or cyt != 0.0:
        alift = axx + ayy
        blift = bxx + byy
        clift = cxx + cyy
        t1 = (alift * ((bx * cyt + cy * bxt) - (by * cxt + cx * byt))
              + 2.0 * (ax * axt + ay * ayt) * (bxcy - bycx))
        t1 += (blift * ((cx * ayt + ay * cxt) - (cy * axt + ax * cyt))
               + 2.0 * (bx * bxt + by * byt) * (cxay - cyax))
        t1 += (clift * ((ax * byt + by * axt) - (ay * bxt + bx * ayt))
               + 2.0 * (cx * cxt + cy * cyt) * (axby - aybx))
        small += t1
    est = s + small
    errbound = 2.0 * _EPS * abs(est) + ERRBOUND_B * perm
    if est > errbound or -est > errbound:
        return est
    return math.nan


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _term(w, o, ux, nux, uy, nuy, vx, nvx, vy, nvy, wx, nwx, wy, nwy, m, out):
    """out = (ux^2 + uy^2) * (vx*wy - vy*wx); return its length.

    Scratch w[o:o+2m+2m+4m+4m+8m+32m^2] (m bounds a product of two differences).
    """
    p1 = w[o:o + m]
    p2 = w[o + m:o + 2 * m]
    lift = w[o + 2 * m:o + 4 * m]
    cross = w[o + 4 * m:o + 6 * m]
    t1 = w[o + 6 * m:o + 10 * m]
    t2 = w[o + 10 * m:o + 10 * m + 8 * m * m]
    n1 = expansion_product(ux, nux, ux, nux, p1, t1, t2)
    n2 = expansion_product(uy, nuy, uy, nuy, p2, t1, t2)
    nl = expansion_sum(p1, n1, p2, n2, lift)
    n1 = expansion_product(vx, nvx, wy, nwy, p1, t1, t2)
    n2 = expansion_product(vy, nvy, wx, nwx, p2, t1, t2)
    expansion_negate(p2, n2)
    nc = expansion_sum(p1, n1, p2, n2, cross)
    return expansion_product(lift, nl, cross, nc, out, t1, t2)


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _lifted_term(w, o, ux, uy, cross, ncross, out):
    """out = (ux^2 + uy^2) * cross for doubles ux, uy; scratch w[o:o+40]; return the length."""
    t8 = w[o:o + 8]
    x16 = w[o + 8:o + 24]
    y16 = w[o + 24:o + 40]
    n = expansion_scale(cross, ncross, ux, t8)
    nx = expansion_scale(t8, n, ux, x16)
    n = expansion_scale(cross, ncross, uy, t8)
    ny = expansion_scale(t8, n, uy, y16)
    return expansion_sum(x16, nx, y16, ny, out)


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _exact_differences(adx, ady, bdx, bdy, cdx, cdy):
    """Intermediate stage: exact sign when the six differences are exact doubles (grids,
    exactly cocircular input).  One small buffer, no products of long expansions."""
    w = stack_empty(308)
    bc = w[0:4]
    ca = w[4:8]
    ab = w[8:12]
    nbc = cross_expansion(bdx, bdy, cdx, cdy, bc)
    nca = cross_expansion(cdx, cdy, adx, ady, ca)
    nab = cross_expansion(adx, ady, bdx, bdy, ab)
    at = w[52:84]
    bt = w[84:116]
    ct = w[116:148]
    na = _lifted_term(w, 12, adx, ady, bc, nbc, at)
    nb = _lifted_term(w, 12, bdx, bdy, ca, nca, bt)
    nc = _lifted_term(w, 12, cdx, cdy, ab, nab, ct)
    s = w[148:212]
    det = w[212:308]
    ns = expansion_sum(at, na, bt, nb, s)
    n = expansion_sum(s, ns, ct, nc, det)
    return expansion_top(det, n)


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _expansion(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact sign by stage B, then expansion arithmetic; inputs must lie in the degree-4 safe
    range."""
    h0, t0 = two_sum(ax, -dx)
    h1, t1 = two_sum(ay, -dy)
    h2, t2 = two_sum(bx, -dx)
    h3, t3 = two_sum(by, -dy)
    h4, t4 = two_sum(cx, -dx)
    h5, t5 = two_sum(cy, -dy)
    det = _stage_b(h0, h1, h2, h3, h4, h5, t0, t1, t2, t3, t4, t5)
    if det == det:
        return det
    if t0 == 0.0 and t1 == 0.0 and t2 == 0.0 and t3 == 0.0 and t4 == 0.0 and t5 == 0.0:
        return _exact_differences(h0, h1, h2, h3, h4, h5)
    # Some difference has a tail: each difference becomes a two-component expansion.
    dif = stack_empty(12)
    adx = dif[0:2]
    ady = dif[2:4]
    bdx = dif[4:6]
    bdy = dif[6:8]
    cdx = dif[8:10]
    cdy = dif[10:12]
    nadx = diff_expansion(ax, dx, adx)
    nady = diff_expansion(ay, dy, ady)
    nbdx = diff_expansion(bx, dx, bdx)
    nbdy = diff_expansion(by, dy, bdy)
    ncdx = diff_expansion(cx, dx, cdx)
    ncdy = diff_expansion(cy, dy, cdy)
    # Length bounds: a difference has L components (1 when every difference is an exact double,
    # the common case on grids and cocircular input: then the buffers below are ~20x smaller).
    L = max(nadx, nady, nbdx, nbdy, ncdx, ncdy)
    if L == 0:
        return 0.0
    m = 2 * L * L                 # product of two differences
    t = 8 * m * m                 # a lifted term (lift, 2m, times minor, 2m)
    scratch = 10 * m + t
    # (L <= 2: at most 10 * 8 + 512 + 8 * 512 = 4,688 doubles, 37 KB of stack)
    w = stack_empty(4688)
    at = w[scratch:scratch + t]
    bt = w[scratch + t:scratch + 2 * t]
    ct = w[scratch + 2 * t:scratch + 3 * t]
    ab = w[scratch + 3 * t:scratch + 5 * t]
    det = w[scratch + 5 * t:scratch + 8 * t]
    na = _term(w, 0, adx, nadx, ady, nady, bdx, nbdx, bdy, nbdy, cdx, ncdx, cdy, ncdy, m, at)
    # blift * (cdx*ady - cdy*adx) and clift * (adx*bdy - ady*bdx)
    nb = _term(w, 0, bdx, nbdx, bdy, nbdy, cdx, ncdx, cdy, ncdy, adx, nadx, ady, nady, m, bt)
    nc = _term(w, 0, cdx, ncdx, cdy, ncdy, adx, nadx, ady, nady, bdx, nbdx, bdy, nbdy, m, ct)
    nab = expansion_sum(at, na, bt, nb, ab)
    n = expansion_sum(ab, nab, ct, nc, det)
    return expansion_top(det, n)


@njit(cache=True)
def _bignum(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact sign with big integers: always decides, slowly."""
    r = bn.bignum_rows(22)
    bn.load_coordinates((ax, ay, bx, by, cx, cy, dx, dy), r)
    for i in range(3):                       # rows 8..13: adx ady bdx bdy cdx cdy
        bn.sub(r[8 + 2 * i], r[2 * i], r[6])
        bn.sub(r[9 + 2 * i], r[2 * i + 1], r[7])
    total = r[14]
    total[0] = 0
    total[1] = 0
    for i in range(3):
        u = 8 + 2 * i                        # the lifted point and the two others, cyclically
        v = 8 + 2 * ((i + 1) % 3)
        s = 8 + 2 * ((i + 2) % 3)
        bn.mul(r[15], r[u], r[u])
        bn.mul(r[16], r[u + 1], r[u + 1])
        bn.add(r[15], r[15], r[16])          # lift
        bn.mul(r[17], r[v], r[s + 1])
        bn.mul(r[18], r[v + 1], r[s])
        bn.sub(r[17], r[17], r[18])          # minor
        bn.mul(r[19], r[15], r[17])
        bn.add(total, total, r[19])
    return float(bn.sign(total))


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle_exact(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact sign for every finite input; no filter needed in front.  NaN for inf/NaN input."""
    ax, ay, bx, by = float(ax), float(ay), float(bx), float(by)
    cx, cy, dx, dy = float(cx), float(cy), float(dx), float(dy)
    det = incircle_exact_in_range(ax, ay, bx, by, cx, cy, dx, dy)
    if det != det and choose_scale((ax, ay, bx, by, cx, cy, dx, dy), G_MIN_4,
                                   M_MAX_4)[0] == BIGNUM:
        return _bignum(ax, ay, bx, by, cx, cy, dx, dy)
    return det


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle_exact_in_range(ax, ay, bx, by, cx, cy, dx, dy):
    """``incircle_exact`` without the big-integer fallback: NaN where only big integers
    could decide (an exponent spread too wide for expansion arithmetic, see
    ``_scaling.points_in_expansion_range``) and for inf/NaN input. Kernels whose whole point
    set is in range call this, so that they never compile the big integers."""
    ax, ay, bx, by = float(ax), float(ay), float(bx), float(by)
    cx, cy, dx, dy = float(cx), float(cy), float(dx), float(dy)
    h0, t0 = two_sum(ax, -dx)
    h1, t1 = two_sum(ay, -dy)
    h2, t2 = two_sum(bx, -dx)
    h3, t3 = two_sum(by, -dy)
    h4, t4 = two_sum(cx, -dx)
    h5, t5 = two_sum(cy, -dy)
    if t0 == 0.0 and t1 == 0.0 and t2 == 0.0 and t3 == 0.0 and t4 == 0.0 and t5 == 0.0:
        # (inf and NaN inputs give NaN tails and never come here)
        det = _dyadic(h0, h1, h2, h3, h4, h5)
        if det == det:
            return det
    status, k = choose_scale((ax, ay, bx, by, cx, cy, dx, dy), G_MIN_4, M_MAX_4)
    if status == RESCALE:
        ax = math.ldexp(ax, k)
        ay = math.ldexp(ay, k)
        bx = math.ldexp(bx, k)
        by = math.ldexp(by, k)
        cx = math.ldexp(cx, k)
        cy = math.ldexp(cy, k)
        dx = math.ldexp(dx, k)
        dy = math.ldexp(dy, k)
    elif status == BIGNUM:
        return math.nan
    elif status == ALL_ZERO:
        return 0.0
    elif status == NOT_FINITE:
        return math.nan
    return _expansion(ax, ay, bx, by, cx, cy, dx, dy)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle(ax, ay, bx, by, cx, cy, dx, dy):
    """Sign of the incircle determinant (see the module docstring): > 0 when d is strictly
    inside the circle through counter-clockwise a, b, c; exact for every finite double input.

    Returns a float whose sign is the answer; its magnitude is only an estimate.
    """
    ax, ay, bx, by = float(ax), float(ay), float(bx), float(by)
    cx, cy, dx, dy = float(cx), float(cy), float(dx), float(dy)
    det = incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy)
    if det == det:
        return det
    return incircle_exact(ax, ay, bx, by, cx, cy, dx, dy)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def incircle_in_range(ax, ay, bx, by, cx, cy, dx, dy):
    """``incircle`` for inputs in the expansion range (NaN outside it, see
    ``incircle_exact_in_range``)."""
    ax, ay, bx, by = float(ax), float(ay), float(bx), float(by)
    cx, cy, dx, dy = float(cx), float(cy), float(dx), float(dy)
    det = incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy)
    if det == det:
        return det
    return incircle_exact_in_range(ax, ay, bx, by, cx, cy, dx, dy)
