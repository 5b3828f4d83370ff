"""Floating-point expansion arithmetic (Shewchuk 1997, sections 2.4-2.6).

An *expansion* is an array ``e[0:n]`` of doubles whose exact sum is the value it represents; the
components are nonoverlapping and sorted by increasing magnitude, zeros eliminated, so the sign of
the value is the sign of the last component ``e[n-1]`` (zero when ``n == 0``).

Preconditions the routines do not check: round-to-nearest-even double arithmetic (IEEE default),
no overflow, and no product that loses bits to underflow.  The callers establish the last two by
rescaling (see ``_scaling.py``); sums never lose bits, even among denormals.

Never compile this module with fast-math flags: re-association destroys ``two_sum``.
"""
from llvmlite import ir
import math

from numba import njit, types
from numba.extending import intrinsic


@intrinsic
def fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (LLVM ``llvm.fma.f64``; a libm call if the CPU has no FMA)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@intrinsic
def float_bits(typingctx, x):
    """The IEEE-754 bit pattern of a float64 as an int64."""
    sig = types.int64(types.float64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return sig, codegen


@njit(cache=True, inline="always")
def binade(m):
    """E with 2^(E-1) <= m < 2^E for a positive normal double m; -2000 for zero or a denormal,
    +2000 for inf or NaN (callers compare E with a range)."""
    field = (float_bits(m) >> 52) & 0x7FF
    if field == 0:
        return -2000
    if field == 0x7FF:
        return 2000
    return field - 1022


@njit(cache=True, inline="always")
def pow2(k):
    """2^k as a double for -1022 <= k <= 1023 (exact; from the bit pattern, no libm call)."""
    return ldexp_bits((k + 1023) << 52)


@intrinsic
def ldexp_bits(typingctx, i):
    """The float64 whose bit pattern is the int64 i."""
    sig = types.float64(types.int64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return sig, codegen


@njit(cache=True)
def two_sum(a, b):
    """(x, y) with x = fl(a + b) and x + y = a + b exactly (Knuth)."""
    x = a + b
    bv = x - a
    av = x - bv
    return x, (a - av) + (b - bv)


@njit(cache=True)
def two_product(a, b):
    """(x, y) with x = fl(a * b) and x + y = a * b exactly, when the error term is representable."""
    x = a * b
    return x, fma(a, b, -x)


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def diff_expansion(a, b, out):
    """Write a - b exactly into out[0:n] (tail, head), zeros eliminated; return n in {0, 1, 2}."""
    x, y = two_sum(a, -b)
    n = 0
    if y != 0.0:
        out[n] = y
        n += 1
    if x != 0.0:
        out[n] = x
        n += 1
    return n


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def expansion_sum(e, elen, f, flen, h):
    """h = e + f; return its length (at most elen + flen).  h must not alias e or f.

    Merge both inputs by increasing magnitude, then carry a running sum Q through them with
    two_sum, emitting each rounding error (Shewchuk's Theorem 13, fast expansion sum).
    """
    if elen + flen == 0:
        return 0
    ei = 0
    fi = 0
    if fi >= flen or (ei < elen and abs(e[ei]) <= abs(f[fi])):
        q = e[ei]
        ei += 1
    else:
        q = f[fi]
        fi += 1
    hlen = 0
    while ei < elen or fi < flen:
        if fi >= flen or (ei < elen and abs(e[ei]) <= abs(f[fi])):
            g = e[ei]
            ei += 1
        else:
            g = f[fi]
            fi += 1
        q, err = two_sum(q, g)
        if err != 0.0:
            h[hlen] = err
            hlen += 1
    if q != 0.0:
        h[hlen] = q
        hlen += 1
    return hlen


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def expansion_scale(e, elen, b, h):
    """h = e * b; return its length (at most 2 * elen).  h must not alias e (Theorem 19)."""
    if elen == 0 or b == 0.0:
        return 0
    q, err = two_product(e[0], b)
    hlen = 0
    if err != 0.0:
        h[hlen] = err
        hlen += 1
    for i in range(1, elen):
        hi, lo = two_product(e[i], b)
        q, err = two_sum(q, lo)
        if err != 0.0:
            h[hlen] = err
            hlen += 1
        q, err = two_sum(hi, q)
        if err != 0.0:
            h[hlen] = err
            hlen += 1
    if q != 0.0:
        h[hlen] = q
        hlen += 1
    return hlen


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def expansion_product(e, elen, f, flen, h, t1, t2):
    """h = e * f as a sum of scaled copies of e; return its length (at most 2 * elen * flen).

    Scratch: t1 holds 2 * elen doubles, t2 as many as h.  None may alias another.
    """
    hlen = 0
    for j in range(flen):
        n1 = expansion_scale(e, elen, f[j], t1)
        n2 = expansion_sum(h, hlen, t1, n1, t2)
        for i in range(n2):
            h[i] = t2[i]
        hlen = n2
    return hlen


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def expansion_negate(e, elen):
    for i in range(elen):
        e[i] = -e[i]


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def expansion_top(e, elen):
    """The most significant component: same sign as the exact value (0.0 for the empty one)."""
    if elen == 0:
        return 0.0
    return e[elen - 1]


@njit(cache=True, _nrt=False)  # (no allocation: see _stack.py)
def cross_expansion(ux, uy, vx, vy, out):
    """out = ux*vy - uy*vx exactly (at most 4 components); return the length."""
    p, pe = two_product(ux, vy)
    q, qe = two_product(uy, vx)
    # (pe + p) - (qe + q) by two grow-expansion steps: increasing magnitude, zeros possible
    s, h0 = two_sum(pe, -qe)
    h2, h1 = two_sum(p, s)
    s, h1 = two_sum(h1, -q)
    h3, h2 = two_sum(h2, s)
    n = 0
    for h in (h0, h1, h2, h3):
        if h != 0.0:
            out[n] = h
            n += 1
    return n


@njit(cache=True, inline="always")
def is_tiny(t, tiny):
    """True for a nonzero t below ``tiny`` in magnitude: products with it could underflow."""
    return t != 0.0 and abs(t) < tiny


@njit(cache=True, inline="always")
def is_int(x, d):
    """x = d * 2^k is an integer and did not underflow to 0 (the dyadic paths' test)."""
    return x == math.floor(x) and (x != 0.0 or d == 0.0)
