"""orient3d: the sign of det[[a - d], [b - d], [c - d]] (rows of 3x3).

Orientation: positive when d lies *below* the plane through a, b, c, "above" being the side from
which a, b, c appear counter-clockwise; equivalently positive iff ((b - a) x (c - a)) . (d - a) < 0.
Example: a = (0,0,0), b = (1,0,0), c = (0,1,0), d = (0,0,-1) gives +1.  With the lifting map
z = x^2 + y^2 this is the incircle orientation: d lifted below the plane of counter-clockwise
lifted a, b, c means d inside their circle.  Zero when the four points are coplanar.

Shewchuk (1997), section 4: a floating-point filter (stage A), then exact expansion arithmetic;
beyond its safe range (``_scaling.py``) exact big integers.  Only the sign of a returned value is
meaningful.
"""
import math

from numba import njit

from . import _bignum as bn
from ._arith import (diff_expansion, expansion_negate, expansion_product, expansion_sum,
                     expansion_top, is_tiny)
from ._scaling import (ALL_ZERO, BIGNUM, G_MIN_3, M_MAX_3, NOT_FINITE, RESCALE,
                       choose_scale)
from ._stack import stack_empty

_EPS = 2.0 ** -53
ERRBOUND_A = (7.0 + 56.0 * _EPS) * _EPS
# Nonzero differences of at least 2^-320 keep every product in the filter normal: 2x2 products
# >= 2^-640, a nonzero minor >= 2^-692, final products >= 2^-1012, the permanent's terms
# >= 2^-960.  Overflow turns the bound into inf/NaN, which fails the test.
TINY_A = 2.0 ** -320


@njit(cache=True)
def orient3d_fast(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Plain double evaluation: fast, not robust."""
    ax, ay, az, bx, by, bz = float(ax), float(ay), float(az), float(bx), float(by), float(bz)
    cx, cy, cz, dx, dy, dz = float(cx), float(cy), float(cz), float(dx), float(dy), float(dz)
    adx = ax - dx
    bdx = bx - dx
    cdx = cx - dx
    ady = ay - dy
    bdy = by - dy
    cdy = cy - dy
    adz = az - dz
    bdz = bz - dz
    cdz = cz - dz
    return (adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy)
            + cdz * (adx * bdy - bdx * ady))


@njit(cache=True, inline="always")
def orient3d_filtered(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """The double determinant if its sign is certified by the error bound, else NaN."""
    ax, ay, az, bx, by, bz = float(ax), float(ay), float(az), float(bx), float(by), float(bz)
    cx, cy, cz, dx, dy, dz = float(cx), float(cy), float(cz), float(dx), float(dy), float(dz)
    adx = ax - dx
    bdx = bx - dx
    cdx = cx - dx
    ady = ay - dy
    bdy = by - dy
    cdy = cy - dy
    adz = az - dz
    bdz = bz - dz
    cdz = cz - dz
    bdxcdy = bdx * cdy
    cdxbdy = cdx * bdy
    cdxady = cdx * ady
    adxcdy = adx * cdy
    adxbdy = adx * bdy
    bdxady = bdx * ady
    det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady)
    permanent = ((abs(bdxcdy) + abs(cdxbdy)) * abs(adz) + (abs(cdxady) + abs(adxcdy)) * abs(bdz)
                 + (abs(adxbdy) + abs(bdxady)) * abs(cdz))
    errbound = ERRBOUND_A * permanent
    if det > errbound or -det > errbound:
        if not (is_tiny(adx, TINY_A) or is_tiny(bdx, TINY_A) or is_tiny(cdx, TINY_A)
                or is_tiny(ady, TINY_A) or is_tiny(bdy, TINY_A) or is_tiny(cdy, TINY_A)
                or is_tiny(adz, TINY_A) or is_tiny(bdz, TINY_A) or is_tiny(cdz, TINY_A)):
            return det
    return math.nan


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _term(w, m, z, nz, vx, nvx, vy, nvy, ux, nux, uy, nuy, out):
    """out = z * (vx*uy - vy*ux); return its length.  Scratch w holds 8m + 2*len(out)."""
    p1 = w[0:m]
    p2 = w[m:2 * m]
    minor = w[2 * m:4 * m]
    t1 = w[4 * m:8 * m]
    t2 = w[8 * m:8 * m + out.shape[0]]
    n1 = expansion_product(vx, nvx, uy, nuy, p1, t1, t2)
    n2 = expansion_product(vy, nvy, ux, nux, p2, t1, t2)
    expansion_negate(p2, n2)
    nm = expansion_sum(p1, n1, p2, n2, minor)
    return expansion_product(minor, nm, z, nz, out, t1, t2)


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def _expansion(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Exact sign by expansion arithmetic; inputs must lie in the degree-3 safe range."""
    dif = stack_empty(18)
    adx = dif[0:2]
    ady = dif[2:4]
    adz = dif[4:6]
    bdx = dif[6:8]
    bdy = dif[8:10]
    bdz = dif[10:12]
    cdx = dif[12:14]
    cdy = dif[14:16]
    cdz = dif[16:18]
    nadx = diff_expansion(ax, dx, adx)
    nady = diff_expansion(ay, dy, ady)
    nadz = diff_expansion(az, dz, adz)
    nbdx = diff_expansion(bx, dx, bdx)
    nbdy = diff_expansion(by, dy, bdy)
    nbdz = diff_expansion(bz, dz, bdz)
    ncdx = diff_expansion(cx, dx, cdx)
    ncdy = diff_expansion(cy, dy, cdy)
    ncdz = diff_expansion(cz, dz, cdz)
    # L = 1 when all differences are exact doubles: buffers shrink eightfold.
    L = max(nadx, nady, nadz, nbdx, nbdy, nbdz, ncdx, ncdy, ncdz)
    if L == 0:
        return 0.0
    m = 2 * L * L                   # product of two differences
    t = 4 * m * L                   # a term: minor (2m) times a difference (L)
    scratch = 8 * m + 2 * t
    # (L <= 2: at most 8 * 8 + 2 * 64 + 8 * 64 = 704 doubles)
    w = stack_empty(704)
    at = w[scratch:scratch + t]
    bt = w[scratch + t:scratch + 2 * t]
    ct = w[scratch + 2 * t:scratch + 3 * t]
    ab = w[scratch + 3 * t:scratch + 5 * t]
    det = w[scratch + 5 * t:scratch + 8 * t]
    sw = w[0:scratch]
    na = _term(sw, m, adz, nadz, bdx, nbdx, bdy, nbdy, cdx, ncdx, cdy, ncdy, at)
    nb = _term(sw, m, bdz, nbdz, cdx, ncdx, cdy, ncdy, adx, nadx, ady, nady, bt)
    nc = _term(sw, m, cdz, ncdz, adx, nadx, ady, nady, bdx, nbdx, bdy, nbdy, ct)
    nab = expansion_sum(at, na, bt, nb, ab)
    n = expansion_sum(ab, nab, ct, nc, det)
    return expansion_top(det, n)


@njit(cache=True)
def _bignum(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Exact sign with big integers: always decides, slowly."""
    r = bn.bignum_rows(26)
    bn.load_coordinates((ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz), r)
    for i in range(9):                       # rows 12..20: adx ady adz bdx ... cdz
        bn.sub(r[12 + i], r[i], r[9 + i % 3])
    total = r[21]
    for i in range(3):
        u = 12 + 3 * i                       # z of u times the xy minor of the next two
        v = 12 + 3 * ((i + 1) % 3)
        s = 12 + 3 * ((i + 2) % 3)
        bn.mul(r[22], r[v], r[s + 1])
        bn.mul(r[23], r[v + 1], r[s])
        bn.sub(r[22], r[22], r[23])
        bn.mul(r[24], r[u + 2], r[22])
        bn.add(total, total, r[24])
    return float(bn.sign(total))


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient3d_exact(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Exact sign for every finite input; no filter needed in front.  NaN for inf/NaN input."""
    ax, ay, az, bx, by, bz = float(ax), float(ay), float(az), float(bx), float(by), float(bz)
    cx, cy, cz, dx, dy, dz = float(cx), float(cy), float(cz), float(dx), float(dy), float(dz)
    status, k = choose_scale((ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz), G_MIN_3, M_MAX_3)
    if status == RESCALE:
        ax = math.ldexp(ax, k)
        ay = math.ldexp(ay, k)
        az = math.ldexp(az, k)
        bx = math.ldexp(bx, k)
        by = math.ldexp(by, k)
        bz = math.ldexp(bz, k)
        cx = math.ldexp(cx, k)
        cy = math.ldexp(cy, k)
        cz = math.ldexp(cz, k)
        dx = math.ldexp(dx, k)
        dy = math.ldexp(dy, k)
        dz = math.ldexp(dz, k)
    elif status == BIGNUM:
        return _bignum(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz)
    elif status == ALL_ZERO:
        return 0.0
    elif status == NOT_FINITE:
        return math.nan
    return _expansion(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz)


@njit(cache=True, _nrt=True)  # allocates: callers compiled with _nrt=False
def orient3d(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Sign of det[[a-d], [b-d], [c-d]]: > 0 when d is below the plane of a, b, c as seen with
    a, b, c counter-clockwise from above (see the module docstring); exact for every finite
    double input.  Returns a float whose sign is the answer; its magnitude is only an estimate.
    """
    ax, ay, az, bx, by, bz = float(ax), float(ay), float(az), float(bx), float(by), float(bz)
    cx, cy, cz, dx, dy, dz = float(cx), float(cy), float(cz), float(dx), float(dy), float(dz)
    det = orient3d_filtered(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz)
    if det == det:
        return det
    return orient3d_exact(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz)
