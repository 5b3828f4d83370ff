"""Exact predicates against exact rational arithmetic (tests/naive.py)."""
import itertools
import math
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
from pydelaunay import predicates as P

MAXD = 1.7976931348623157e308
EXTREMES = [0.0, -0.0, 5e-324, -5e-324, 1e-310, 2.2250738585072014e-308, 1e-300, 1e-200,
            1e-150, 1e-80, 0.5, 1.0, -1.0, 3.0, 1e80, 1e150, 1e200, 1e300, -1e300, MAXD, -MAXD]


def sgn(v):
    return (v > 0) - (v < 0)


def check2(args):
    want = naive.orient2d_sign(*args)
    for f in (P.orient2d, P.orient2d_exact):
        assert sgn(f(*args)) == want, (f.__name__, args)
    d = P.orient2d_filtered(*args)
    assert d != d or sgn(d) == want, ("filtered", args)


def check_ic(args):
    want = naive.incircle_sign(*args)
    for f in (P.incircle, P.incircle_exact):
        assert sgn(f(*args)) == want, (f.__name__, args)
    d = P.incircle_filtered(*args)
    assert d != d or sgn(d) == want, ("filtered", args)


def check3(args):
    want = naive.orient3d_sign(*args)
    for f in (P.orient3d, P.orient3d_exact):
        assert sgn(f(*args)) == want, (f.__name__, args)
    d = P.orient3d_filtered(*args)
    assert d != d or sgn(d) == want, ("filtered", args)


CHECKS = {6: check2, 8: check_ic, 12: check3}


# --- conventions -------------------------------------------------------------------------------

def test_sign_conventions():
    assert P.orient2d(0, 0, 1, 0, 0, 1) > 0            # counter-clockwise
    assert P.orient2d(0, 0, 0, 1, 1, 0) < 0
    assert P.orient2d(0, 0, 1, 1, 2, 2) == 0
    assert P.incircle(0, 0, 1, 0, 0, 1, 0.4, 0.4) > 0  # inside, a b c counter-clockwise
    assert P.incircle(0, 0, 1, 0, 0, 1, 2, 2) < 0
    assert P.incircle(0, 0, 1, 0, 0, 1, 1, 1) == 0     # cocircular
    # d below the plane of a, b, c (counter-clockwise seen from +z) is positive
    assert P.orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1) > 0
    assert P.orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1) < 0
    assert P.orient3d(0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 7, 0) == 0


def test_fast_twins_agree_on_easy_input():
    rng = np.random.default_rng(0)
    for _ in range(200):
        v = rng.random(12)
        assert sgn(P.orient2d_fast(*v[:6])) == naive.orient2d_sign(*v[:6])
        assert sgn(P.incircle_fast(*v[:8])) == naive.incircle_sign(*v[:8])
        assert sgn(P.orient3d_fast(*v)) == naive.orient3d_sign(*v)


def test_inf_and_nan_input_give_nan_from_the_exact_path():
    assert math.isnan(P.orient2d_exact(math.inf, 0, 1, 0, 0, 1))
    assert math.isnan(P.incircle_exact(0, 0, 1, 0, 0, 1, math.nan, 0))
    assert math.isnan(P.orient2d_filtered(math.inf, 0, 1, 0, 0, 1))


# --- random and near-degenerate ----------------------------------------------------------------

@pytest.mark.parametrize("n", [6, 8, 12])
def test_random_uniform(n):
    rng = np.random.default_rng(n)
    for _ in range(300):
        CHECKS[n](list(rng.uniform(-1, 1, n)))


@pytest.mark.parametrize("n", [6, 8, 12])
def test_grid_near_half(n):
    # points of a 13 x 13 grid spaced 2^-43 apart near (0.5, 0.5): many exact zeros and
    # determinants far below the filter's reach
    rng = random.Random(n)
    for _ in range(1500):
        CHECKS[n]([0.5 + rng.randint(0, 12) * 2.0 ** -43 for _ in range(n)])


def test_orient2d_walk_across_a_line_in_ulp_steps():
    ax, ay, bx, by = 0.5, 0.5, 12.0, 12.0
    for x0 in (0.5, 0.9, 17.3, 1e-20, 1e20):
        x = x0
        for _ in range(64):
            y = x0
            for _ in range(64):
                check2((x, y, ax, ay, bx, by))
                y = np.nextafter(y, 1e308)
            x = np.nextafter(x, 1e308)


def test_points_on_a_line_perturbed_by_ulps():
    rng = np.random.default_rng(5)
    for _ in range(1000):
        t = rng.uniform(-10, 10, 3)
        k = rng.uniform(-3, 3)
        x = t
        y = 0.3 + k * t
        for i in range(3):
            for _ in range(int(rng.integers(-3, 4))):
                y[i] = np.nextafter(y[i], np.inf)
        check2((x[0], y[0], x[1], y[1], x[2], y[2]))


def test_points_on_a_circle_perturbed_by_ulps():
    rng = np.random.default_rng(6)
    for _ in range(800):
        th = rng.uniform(0, 2 * np.pi, 4)
        r = 10.0 ** rng.uniform(-5, 5)
        cx, cy = rng.uniform(-100, 100, 2)
        pts = []
        for t in th:
            x, y = cx + r * np.cos(t), cy + r * np.sin(t)
            for _ in range(int(rng.integers(0, 3))):
                x = np.nextafter(x, rng.choice([-np.inf, np.inf]))
            pts += [x, y]
        check_ic(pts)


def test_pythagorean_cocircular_points_are_exactly_zero():
    for r2 in (25, 65, 325):
        pts = [(x, y) for x in range(-20, 21) for y in range(-20, 21) if x * x + y * y == r2]
        rng = random.Random(r2)
        for _ in range(200):
            four = rng.sample(pts, 4)
            for s in (1.0, 2.0 ** -600, 2.0 ** 200, 2.0 ** -1070):
                args = [v * s + 0.0 for p in four for v in p]
                assert P.incircle(*args) == 0.0
                check_ic(args)


# --- extreme magnitudes ------------------------------------------------------------------------

@pytest.mark.parametrize("n", [6, 8, 12])
def test_extreme_values(n):
    rng = random.Random(100 + n)
    for _ in range(1500):
        CHECKS[n]([rng.choice(EXTREMES) for _ in range(n)])


@pytest.mark.parametrize("n", [6, 8, 12])
def test_random_exponents_full_range(n):
    rng = random.Random(200 + n)
    for _ in range(1000):
        CHECKS[n]([rng.uniform(-1, 1) * 2.0 ** rng.randint(-1074, 1023) for _ in range(n)])


@pytest.mark.parametrize("n", [6, 8, 12])
def test_scaled_near_degenerate(n):
    # a near-degenerate configuration rescaled across the whole range, sometimes with one
    # coordinate set to a denormal or a huge value so the exponent spread is too wide for
    # expansion arithmetic and the big-integer path decides
    rng = random.Random(300 + n)
    for _ in range(600):
        base = [0.5 + rng.randint(0, 6) * 2.0 ** -43 for _ in range(n)]
        s = 2.0 ** rng.randint(-1100, 1020)
        args = [v * s for v in base]
        if rng.random() < 0.5:
            args[rng.randrange(n)] = rng.choice([5e-324, -1e-310, 1e300, MAXD, 1.0])
        CHECKS[n]([a if math.isfinite(a) else 0.0 for a in args])


def test_max_double_differences_overflow():
    check2((MAXD, MAXD, -MAXD, -MAXD, MAXD, -MAXD))
    check2((MAXD, 0.0, -MAXD, 5e-324, 0.0, -MAXD))
    check_ic((MAXD, 0.0, 0.0, MAXD, -MAXD, 0.0, 0.0, -MAXD))
    check_ic((MAXD, 0.0, 0.0, MAXD, -MAXD, 0.0, 5e-324, -MAXD))
    check3((MAXD, 0, 0, 0, MAXD, 0, 0, 0, MAXD, -MAXD, -MAXD, -MAXD))
    for x in itertools.product([MAXD, -MAXD, 5e-324, 0.0], repeat=6):
        check2(x)


def test_negative_zero_is_zero():
    assert P.orient2d(-0.0, 0.0, 1.0, -0.0, 0.0, 1.0) > 0
    assert P.orient2d_exact(-0.0, -0.0, 0.0, 0.0, -0.0, 0.0) == 0


# --- hypothesis --------------------------------------------------------------------------------

finite = st.floats(allow_nan=False, allow_infinity=False)
small_int = st.integers(-4, 4).map(float)


@settings(max_examples=600, deadline=None)
@given(st.lists(finite, min_size=12, max_size=12))
def test_hypothesis_full_range(v):
    check2(v[:6])
    check_ic(v[:8])
    check3(v)


@settings(max_examples=600, deadline=None)
@given(st.lists(small_int, min_size=12, max_size=12),
       st.integers(-1074, 1020))
def test_hypothesis_small_integer_grid(v, e):
    # exact zeros are common here and must come back as exactly 0
    for s in (1.0, 2.0 ** e):
        w = [x * s for x in v]
        check2(w[:6])
        check_ic(w[:8])
        check3(w)


# --- filters where products underflow ----------------------------------------------------------

def _fibonacci_pair(n):
    f = [1, 1]
    while len(f) < n + 3:
        f.append(f[-1] + f[-2])
    return f[n], f[n + 1], f[n + 2]      # f[n] * f[n+2] - f[n+1]^2 = +-1


@pytest.mark.parametrize("e", range(-600, -500, 3))
def test_filters_stay_rigorous_when_products_underflow(e):
    # Coordinates ~2^e times integers near 2^26 whose 2x2 determinant is +-1: the products
    # fall into the denormal range and round to nearly nothing, so only the underflow guard
    # keeps the filter from certifying a rounding artefact.
    s = 2.0 ** e
    for n in (30, 35, 38):
        p, q, r = (float(v) for v in _fibonacci_pair(n))
        for sx, sy in ((1, 1), (-1, 1), (1, -1)):
            check2((sx * p * s, sy * q * s, sx * q * s, sy * r * s, 0.0, 0.0))
            check2((sx * p * s, sy * q * s, sx * q * s, sy * r * s, 5e-324, 0.0))
    rng = random.Random(e)
    for _ in range(40):
        base = [0.5 + rng.randint(0, 6) * 2.0 ** -43 for _ in range(12)]
        for k, check in ((6, check2), (8, check_ic), (12, check3)):
            t = 2.0 ** (e * 4 // (k // 2 + 1) + rng.randint(-40, 40))
            check([v * t for v in base[:k]])
