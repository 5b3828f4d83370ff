"""Fixed-capacity signed big integers for the exact fallback of the predicates.

Used only when the inputs' exponents are spread too widely for expansion arithmetic (see
``_scaling.py``).  Every finite double is m * 2^e with an odd integer m, |m| < 2^53 and
-1074 <= e <= 971; shifting all inputs of one predicate call to their smallest e turns them into
integers of at most 2098 bits, and the determinants into integer polynomials of degree <= 4:
differences < 2^2099, squares and 2x2 minors < 2^4200, the incircle terms < 2^8400.

A number is a row ``r`` of int64: ``r[0]`` the sign (-1, 0, +1), ``r[1]`` the count n of limbs
in use (the top one nonzero, n = 0 for zero), ``r[2:2+n]`` the magnitude in base 2^30,
least significant first.  30-bit limbs keep a limb product plus carries below 2^62, so the whole
schoolbook multiplication stays in signed 64-bit integers.  Capacity: 300 limbs = 9000 bits,
enough for any product of two 4200-bit numbers.  The routines do not check capacity.
"""
import math

import numpy as np
from numba import njit

LIMB_BITS = 30
MASK = (1 << LIMB_BITS) - 1
CAPACITY = 300
ROW = CAPACITY + 2


@njit(cache=True)
def bignum_rows(count):
    """A scratch table of ``count`` zero-valued numbers."""
    return np.zeros((count, ROW), dtype=np.int64)


@njit(cache=True)
def decompose(x):
    """(sign, m, e) with x = sign * m * 2^e, m odd (or (0, 0, 0) for a zero, signed or not)."""
    if x == 0.0:
        return 0, 0, 0
    sign = 1
    if x < 0.0:
        sign = -1
    f, e = math.frexp(abs(x))             # abs(x) = f 2^e, 0.5 <= f < 1
    m = np.int64(f * 9007199254740992.0)  # f 2^53 is an integer below 2^53: exact
    e -= 53
    while (m & 1) == 0:
        m >>= 1
        e += 1
    return sign, m, e


@njit(cache=True)
def set_shifted(r, sign, m, s):
    """r = sign * m * 2^s for 0 <= m < 2^53 and s >= 0."""
    for i in range(2, ROW):
        r[i] = 0
    if sign == 0 or m == 0:
        r[0] = 0
        r[1] = 0
        return
    q = s // LIMB_BITS
    b = s % LIMB_BITS
    lo = m & MASK                          # the 53-bit m as two limbs
    hi = m >> LIMB_BITS
    t = lo << b                            # < 2^59
    r[2 + q] = t & MASK
    t = (hi << b) + (t >> LIMB_BITS)       # < 2^53
    r[3 + q] = t & MASK
    r[4 + q] = t >> LIMB_BITS
    n = q + 3
    while n > 0 and r[1 + n] == 0:
        n -= 1
    r[0] = sign
    r[1] = n


@njit(cache=True)
def _compare_magnitude(a, b):
    na = a[1]
    nb = b[1]
    if na != nb:
        return 1 if na > nb else -1
    for i in range(na + 1, 1, -1):
        if a[i] != b[i]:
            return 1 if a[i] > b[i] else -1
    return 0


@njit(cache=True)
def _add_magnitude(r, a, b, sign):
    """|r| = |a| + |b| with the given sign; r may alias a or b."""
    na = a[1]
    nb = b[1]
    n = max(na, nb)
    carry = 0
    for i in range(2, n + 2):
        t = carry
        if i < na + 2:
            t += a[i]
        if i < nb + 2:
            t += b[i]
        r[i] = t & MASK
        carry = t >> LIMB_BITS
    if carry != 0:
        r[n + 2] = carry
        n += 1
    r[1] = n
    r[0] = sign if n > 0 else 0


@njit(cache=True)
def _sub_magnitude(r, a, b, sign):
    """|r| = |a| - |b| for |a| >= |b|, with the given sign; r may alias a or b."""
    na = a[1]
    nb = b[1]
    borrow = 0
    for i in range(2, na + 2):
        t = a[i] - borrow
        if i < nb + 2:
            t -= b[i]
        if t < 0:
            t += 1 << LIMB_BITS
            borrow = 1
        else:
            borrow = 0
        r[i] = t
    n = na
    while n > 0 and r[n + 1] == 0:
        n -= 1
    r[1] = n
    r[0] = sign if n > 0 else 0


@njit(cache=True)
def _add_signed(r, a, sa, b, sb):
    if sa == 0:
        for i in range(1, b[1] + 2):
            r[i] = b[i]
        r[0] = sb
        return
    if sb == 0:
        for i in range(1, a[1] + 2):
            r[i] = a[i]
        r[0] = sa
        return
    if sa == sb:
        _add_magnitude(r, a, b, sa)
        return
    c = _compare_magnitude(a, b)
    if c >= 0:
        _sub_magnitude(r, a, b, sa)
    else:
        _sub_magnitude(r, b, a, sb)


@njit(cache=True)
def add(r, a, b):
    """r = a + b (r may alias a or b)."""
    _add_signed(r, a, a[0], b, b[0])


@njit(cache=True)
def sub(r, a, b):
    """r = a - b (r may alias a or b)."""
    _add_signed(r, a, a[0], b, -b[0])


@njit(cache=True)
def mul(r, a, b):
    """r = a * b.  r must not alias a or b."""
    na = a[1]
    nb = b[1]
    if a[0] == 0 or b[0] == 0:
        r[0] = 0
        r[1] = 0
        return
    for i in range(2, na + nb + 2):
        r[i] = 0
    for i in range(na):
        ai = a[2 + i]
        carry = 0
        for j in range(nb):
            t = r[2 + i + j] + ai * b[2 + j] + carry   # < 2^30 + 2^60 + 2^31
            r[2 + i + j] = t & MASK
            carry = t >> LIMB_BITS
        r[2 + i + nb] = carry
    n = na + nb
    while n > 0 and r[n + 1] == 0:
        n -= 1
    r[1] = n
    r[0] = a[0] * b[0]


@njit(cache=True)
def sign(a):
    return a[0]


@njit(cache=True)
def load_coordinates(coords, rows):
    """rows[i] = coords[i] * 2^-e0 as integers, e0 the smallest exponent among them."""
    e0 = 1 << 20
    for v in coords:
        s, m, e = decompose(v)
        if s != 0 and e < e0:
            e0 = e
    i = 0
    for v in coords:
        s, m, e = decompose(v)
        set_shifted(rows[i], s, m, e - e0)
        i += 1
