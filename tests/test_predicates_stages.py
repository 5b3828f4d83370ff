"""The stages of the exact paths on their own, against the Fraction oracle (tests/naive.py):
the small dyadic paths (their exactness condition and its boundaries) and the stage-B
certified approximations (on rounded circles, dyadic grids and ulp-perturbed input)."""
import importlib
import math
import random
from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
from pydelaunay import predicates as P
IC = importlib.import_module("pydelaunay.predicates.incircle")   # the modules, not the functions
O2 = importlib.import_module("pydelaunay.predicates.orient2d")
from pydelaunay.predicates._arith import two_sum


def sgn(v):
    return (v > 0) - (v < 0)


def _ic_diffs(args):
    ax, ay, bx, by, cx, cy, dx, dy = args
    return (ax - dx, ay - dy, bx - dx, by - dy, cx - dx, cy - dy)


def _ic_value_of_diffs(d):
    """The exact incircle determinant of six (exact) differences."""
    adx, ady, bdx, bdy, cdx, cdy = map(Fraction, d)
    return ((adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
            + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
            + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady))


def _o2_value_of_diffs(d):
    acx, bcx, acy, bcy = map(Fraction, d)
    return acx * bcy - acy * bcx


def _check_dyadic_ic(d):
    """_dyadic is NaN or exactly det * 2^-4g with g = E - 12 (E the binade of the largest)."""
    got = IC._dyadic(*d)
    if math.isnan(got):
        return False
    want = _ic_value_of_diffs(d)
    m = max(abs(v) for v in d)
    if m == 0.0:
        assert got == 0.0
        return True
    g = math.frexp(m)[1] - IC.DYADIC_BITS_4
    assert Fraction(got) == want / Fraction(2) ** (4 * g), d
    return True


def _check_dyadic_o2(d):
    got = O2._dyadic(*d)
    if math.isnan(got):
        return False
    want = _o2_value_of_diffs(d)
    m = max(abs(v) for v in d)
    if m == 0.0:
        assert got == 0.0
        return True
    g = math.frexp(m)[1] - O2.DYADIC_BITS_2
    assert Fraction(got) == want / Fraction(2) ** (2 * g), d
    return True


# --- the small dyadic path: exactness condition and its boundaries ------------------------------

def test_dyadic_accepts_integers_up_to_the_bound_and_is_exact():
    rng = random.Random(1)
    for top in (1, 2, 7, 4095):
        for _ in range(300):
            d = [float(rng.randint(-top, top)) for _ in range(6)]
            d[rng.randrange(6)] = float(rng.choice([-top, top]))
            assert _check_dyadic_ic(d)
            assert _check_dyadic_o2(d[:4])
    # the worst case for the incircle bound: every |x| = 4095 with the largest possible terms
    for signs in range(64):
        d = [4095.0 * (-1) ** ((signs >> i) & 1) for i in range(6)]
        assert _check_dyadic_ic(d)
    for signs in range(16):
        d = [(2.0 ** 26 - 1) * (-1) ** ((signs >> i) & 1) for i in range(4)]
        assert _check_dyadic_o2(d)


def test_dyadic_just_beyond_the_bound():
    # 4096 = 2^12 moves to the next binade: g = 1, so odd values are rejected, even ones are
    # exact again (halved integers below 2^12)
    assert not _check_dyadic_ic([4097.0, 1.0, 3.0, 5.0, 7.0, 9.0])
    assert not _check_dyadic_ic([4096.0, 4095.0, 1.0, 2.0, 3.0, 4.0])
    assert _check_dyadic_ic([4096.0, 4094.0, 2.0, -2.0, 8190.0, 4.0])
    assert not _check_dyadic_o2([2.0 ** 26 + 1, 1.0, 3.0, 5.0])
    assert not _check_dyadic_o2([2.0 ** 26, 2.0 ** 26 - 1, 1.0, 1.0])


def test_dyadic_rejects_non_dyadic_and_mixed_scales():
    assert not _check_dyadic_ic([0.1, 0.2, 0.3, 0.7, 0.9, 1.1])
    assert not _check_dyadic_o2([0.1, 0.2, 0.3, 0.7])
    # one difference far below the common granularity: 2^-40 next to 2^10
    assert not _check_dyadic_ic([1024.0, 2.0 ** -40, 3.0, 5.0, -7.0, 1.0])
    assert not _check_dyadic_o2([2.0 ** 20, 2.0 ** -40, 3.0, 5.0])
    # a difference whose scaled value underflows to 0 must not pass as the integer 0
    assert not _check_dyadic_ic([2.0 ** 200, 2.0 ** -1000, 0.0, 0.0, 0.0, 2.0 ** 199])
    assert not _check_dyadic_o2([2.0 ** 400, 5e-324, 0.0, 2.0 ** 399])
    assert not _check_dyadic_ic([2.0 ** 200, 5e-324, 2.0 ** 199, 0.0, 0.0, 2.0 ** 199])
    # out of the exponent range, and denormal maxima
    assert not _check_dyadic_ic([2.0 ** 300, 0.0, 0.0, 2.0 ** 300, 0.0, 0.0])
    assert not _check_dyadic_ic([5e-324, 0.0, 0.0, 5e-324, 0.0, 0.0])
    assert _check_dyadic_ic([0.0] * 6)


@settings(max_examples=500, deadline=None)
@given(st.lists(st.integers(-5000, 5000), min_size=6, max_size=6),
       st.integers(-300, 280), st.integers(-3, 3))
def test_hypothesis_dyadic_scaled_integers(v, e, shift):
    d = [math.ldexp(x, e + (shift if i == 0 else 0)) for i, x in enumerate(v)]
    if all(math.isfinite(x) for x in d):
        _check_dyadic_ic(d)
        _check_dyadic_o2(d[:4])


# --- stage B ------------------------------------------------------------------------------------

def _ic_stage_b_ok(args):
    """_stage_b is NaN or has the oracle's sign (inputs in the safe range)."""
    ax, ay, bx, by, cx, cy, dx, dy = args
    heads, tails = [], []
    for u, w in ((ax, dx), (ay, dy), (bx, dx), (by, dy), (cx, dx), (cy, dy)):
        h, t = two_sum(u, -w)
        heads.append(h)
        tails.append(t)
    got = IC._stage_b(*heads, *tails)
    want = naive.incircle_sign(*args)
    assert got != got or sgn(got) == want, args
    return got == got


def _o2_stage_b_ok(args):
    ax, ay, bx, by, cx, cy = args
    hs = [two_sum(u, -w) for u, w in ((ax, cx), (bx, cx), (ay, cy), (by, cy))]
    got = O2._stage_b(*[h for h, _ in hs], *[t for _, t in hs])
    want = naive.orient2d_sign(*args)
    assert got != got or sgn(got) == want, args
    return got == got


def test_stage_b_on_a_rounded_circle():
    n = 10 ** 6
    rng = np.random.default_rng(3)
    decided = 0
    for _ in range(1500):
        if rng.random() < 0.5:
            k = int(rng.integers(0, n)) + np.arange(4)
        else:
            k = rng.integers(0, n, 4)
        t = 2.0 * np.pi * k / n
        args = [float(v) for p in zip(np.cos(t), np.sin(t)) for v in p]
        decided += _ic_stage_b_ok(args)
        _o2_stage_b_ok(args[:6])
        assert sgn(P.incircle_exact(*args)) == naive.incircle_sign(*args)
    assert decided > 1000          # stage B is what decides these


def test_stage_b_never_certifies_an_exact_zero():
    for r2 in (25, 65, 325):
        pts = [(x, y) for x in range(-20, 21) for y in range(-20, 21) if x * x + y * y == r2]
        rng = random.Random(r2)
        for _ in range(100):
            four = rng.sample(pts, 4)
            for s in (1.0, 0.1, 3.0 ** 0.5, 2.0 ** -200):
                args = [float(v) * s for p in four for v in p]
                _ic_stage_b_ok(args)
                _o2_stage_b_ok(args[:6])


@settings(max_examples=500, deadline=None)
@given(st.lists(st.integers(-6, 6), min_size=8, max_size=8), st.integers(-100, 100),
       st.lists(st.integers(-2, 2), min_size=8, max_size=8))
def test_hypothesis_stage_b_dyadic_grid_with_ulp_moves(v, e, moves):
    args = []
    for x, mv in zip(v, moves):
        y = math.ldexp(0.5 + x * 2.0 ** -40, e)
        for _ in range(abs(mv)):
            y = np.nextafter(y, math.copysign(math.inf, mv))
        args.append(float(y))
    _ic_stage_b_ok(args)
    _o2_stage_b_ok(args[:6])
    assert sgn(P.incircle_exact(*args)) == naive.incircle_sign(*args)
    assert sgn(P.orient2d_exact(*args[:6])) == naive.orient2d_sign(*args[:6])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(0, 2 * math.pi), min_size=4, max_size=4),
       st.floats(-100, 100), st.floats(-100, 100), st.integers(-20, 20))
def test_hypothesis_stage_b_rounded_circles(th, cx, cy, e):
    r = 2.0 ** e
    args = [float(v) for t in th for v in (cx + r * math.cos(t), cy + r * math.sin(t))]
    _ic_stage_b_ok(args)
    _o2_stage_b_ok(args[:6])
    assert sgn(P.incircle_exact(*args)) == naive.incircle_sign(*args)
    assert sgn(P.incircle(*args)) == naive.incircle_sign(*args)


def test_integer_arguments_from_python():
    assert P.orient2d(0, 0, 1, 0, 0, 1) > 0
    assert P.orient2d_exact(0, 0, 2 ** 40, 1, 2 ** 41, 2) == 0
    assert P.incircle_exact(0, 0, 1, 0, 0, 1, 1, 1) == 0
    assert P.incircle_perturbed(0, 0, 1, 0, 0, 1, 1, 1) != 0
    assert P.orient3d_exact(0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1) > 0
