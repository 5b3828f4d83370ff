"""The filters without the underflow guard, and the test that decides when the kernel may use
them and the exact paths without big integers: wherever they certify a sign it must be the
exact one, on inputs meeting their precondition (every nonzero coordinate at least 2^-180 in
magnitude)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
from pydelaunay import predicates as P
from pydelaunay.build.incremental import points_are_ordinary

SMALLEST = 2.0 ** -180
wide = st.one_of(st.just(0.0),
                 st.floats(min_value=SMALLEST, max_value=1e300),
                 st.floats(min_value=-1e300, max_value=-SMALLEST))


def sign(v):
    return (v > 0) - (v < 0)


@settings(max_examples=400, deadline=None)
@given(st.lists(wide, min_size=8, max_size=8))
def test_unguarded_filters_are_right_when_they_answer(c):
    d = P.incircle_filtered_unguarded(*c)
    if d == d:
        assert sign(d) == naive.incircle_sign(*c)
    o = P.orient2d_filtered_unguarded(*c[:6])
    if o == o:
        assert sign(o) == naive.orient2d_sign(*c[:6])


def test_unguarded_filters_on_near_degenerate_sets():
    rng = np.random.default_rng(0)
    th = rng.random((300, 4)) * 2 * np.pi
    for scale in (SMALLEST * 2 ** 10, 1.0, 2.0 ** 200):
        x = np.cos(th) * scale
        y = np.sin(th) * scale
        for i in range(th.shape[0]):
            args = [float(v) for pair in zip(x[i], y[i]) for v in pair]
            d = P.incircle_filtered_unguarded(*args)
            if d == d:
                assert sign(d) == naive.incircle_sign(*args)
            o = P.orient2d_filtered_unguarded(*args[:6])
            if o == o:
                assert sign(o) == naive.orient2d_sign(*args[:6])


def test_unguarded_and_guarded_agree_where_the_precondition_holds():
    rng = np.random.default_rng(1)
    pts = rng.random((2000, 8))
    for row in pts:
        a = P.incircle_filtered(*row)
        b = P.incircle_filtered_unguarded(*row)
        assert (a == b) or (a != a and b != b)


@pytest.mark.parametrize("values, ordinary", [
    ([[0.0, 1.0], [2.0, -3.0]], True),
    ([[0.0, 0.0], [SMALLEST, -SMALLEST]], True),
    ([[0.0, 1.0], [SMALLEST / 2, 1.0]], False),      # could underflow in the filters
    ([[1.0, 1.0], [1.0, -5e-324]], False),
    ([[1e300, -1e300], [1.0, 0.0]], False),          # spread too wide for expansions
    ([[1e30, -1e30], [1e-30, 0.0]], True),
    ([[2.0 ** 200, 0.0], [2.0 ** -170, 1.0]], True),   # spread 370 bits: expansions do
    ([[2.0 ** 300, 0.0], [2.0 ** -170, 1.0]], False),  # spread 470 bits: big integers
])
def test_ordinary_decision(values, ordinary):
    assert points_are_ordinary(np.array(values, dtype=float)) is ordinary


spread = st.floats(min_value=-1e300, max_value=1e300, allow_nan=False, allow_infinity=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(spread, min_size=8, max_size=8))
def test_in_range_predicates_agree_or_say_nan(c):
    # without big integers the exact paths answer exactly or return NaN (only outside range)
    for fast, full, k in ((P.incircle_exact_in_range, P.incircle_exact, 8),
                          (P.orient2d_exact_in_range, P.orient2d_exact, 6),
                          (P.incircle_perturbed_in_range, P.incircle_perturbed, 8)):
        a = fast(*c[:k])
        if a == a:
            assert sign(a) == sign(full(*c[:k]))
    if P.points_in_expansion_range(np.array(c, dtype=float).reshape(4, 2)):
        assert P.incircle_exact_in_range(*c) == P.incircle_exact_in_range(*c)  # not NaN
        assert sign(P.incircle_perturbed_in_range(*c)) == sign(P.incircle_perturbed(*c))


def test_in_range_gives_nan_only_where_big_integers_are_needed():
    c = (1e300, 0.0, -1e300, 1e-300, 0.0, 1e300, 1e-300, -1e-300)
    assert P.incircle_exact_in_range(*c) != P.incircle_exact_in_range(*c)
    assert sign(P.incircle_exact(*c)) == naive.incircle_sign(*c)
    assert not P.points_in_expansion_range(np.array(c).reshape(4, 2))
