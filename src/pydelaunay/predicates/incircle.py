"""incircle: the sign of the lifted determinant

    | adx  ady  adx^2 + ady^2 |
    | bdx  bdy  bdx^2 + bdy^2 |      adx = ax - dx, ...
    | cdx  cdy  cdx^2 + cdy^2 |

positive when d lies strictly inside the circle through a, b, c taken counter-clockwise (negative
inside when a, b, c are clockwise), zero when the four points are cocircular (or a, b, c collinear
and d on their line).

Shewchuk (1997), section 4: a floating-point filter (stage A), then exact evaluation with
expansion arithmetic (cheaper when the differences are exact doubles, as on grids and exactly
cocircular input); beyond its safe range (``_scaling.py``) exact big integers.  Only the sign of a
returned value is meaningful.
"""
import math

import numpy as np
from numba import njit

from . import _bignum as bn
from ._arith import (cross_expansion, diff_expansion, expansion_negate, expansion_product,
                     expansion_scale, expansion_sum, expansion_top, two_sum)
from ._scaling import (ALL_ZERO, BIGNUM, G_MIN_4, M_MAX_4, NOT_FINITE, RESCALE,
                       choose_scale)

_SIG = "float64(" + ", ".join(["float64"] * 8) + ")"  # one compiled version; ints convert
_EPS = 2.0 ** -53
ERRBOUND_A = (10.0 + 96.0 * _EPS) * _EPS
# Nonzero differences of at least 2^-240 keep every product in the filter normal: squares and
# 2x2 products >= 2^-480, a nonzero 2x2 minor >= 2^-532, the final products >= 2^-1012, the
# permanent's terms >= 2^-960.  Overflow turns the bound into inf/NaN, which fails the test.
TINY_A = 2.0 ** -240


@njit(_SIG, cache=True)
def incircle_fast(ax, ay, bx, by, cx, cy, dx, dy):
    """Plain double evaluation: fast, not robust."""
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


@njit(cache=True)
def _tiny(t):
    return t != 0.0 and abs(t) < TINY_A


@njit(_SIG, cache=True, inline="always")
def incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy):
    """The double determinant if its sign is certified by the error bound, else NaN."""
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
        if not (_tiny(adx) or _tiny(ady) or _tiny(bdx) or _tiny(bdy) or _tiny(cdx)
                or _tiny(cdy)):
            return det
    return math.nan


@njit(cache=True)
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


@njit(cache=True)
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


@njit(cache=True)
def _exact_differences(adx, ady, bdx, bdy, cdx, cdy):
    """Intermediate stage: exact sign when the six differences are exact doubles (grids,
    exactly cocircular input).  One small buffer, no products of long expansions."""
    w = np.empty(308)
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


@njit(cache=True)
def _expansion(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact sign by expansion arithmetic; inputs must lie in the degree-4 safe range."""
    h0, t0 = two_sum(ax, -dx)
    h1, t1 = two_sum(ay, -dy)
    h2, t2 = two_sum(bx, -dx)
    h3, t3 = two_sum(by, -dy)
    h4, t4 = two_sum(cx, -dx)
    h5, t5 = two_sum(cy, -dy)
    if t0 == 0.0 and t1 == 0.0 and t2 == 0.0 and t3 == 0.0 and t4 == 0.0 and t5 == 0.0:
        return _exact_differences(h0, h1, h2, h3, h4, h5)
    # Some difference has a tail: each difference becomes a two-component expansion.
    dif = np.empty(12)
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
    w = np.empty(scratch + 3 * t + 2 * t + 3 * t)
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


@njit(_SIG, cache=True)
def incircle_exact(ax, ay, bx, by, cx, cy, dx, dy):
    """Exact sign for every finite input; no filter needed in front.  NaN for inf/NaN input."""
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
        return _bignum(ax, ay, bx, by, cx, cy, dx, dy)
    elif status == ALL_ZERO:
        return 0.0
    elif status == NOT_FINITE:
        return math.nan
    return _expansion(ax, ay, bx, by, cx, cy, dx, dy)


@njit(_SIG, cache=True)
def incircle(ax, ay, bx, by, cx, cy, dx, dy):
    """Sign of the incircle determinant (see the module docstring): > 0 when d is strictly
    inside the circle through counter-clockwise a, b, c; exact for every finite double input.

    Returns a float whose sign is the answer; its magnitude is only an estimate.
    """
    det = incircle_filtered(ax, ay, bx, by, cx, cy, dx, dy)
    if det == det:
        return det
    return incircle_exact(ax, ay, bx, by, cx, cy, dx, dy)
