"""incircle_perturbed: the Simulation-of-Simplicity tie-break, checked against a brute-force
lifted 4x4 determinant whose heights carry explicit tiny perturbations (tests/naive.py)."""
import itertools
import random

import pytest

import naive
from pydelaunay import predicates as P


def sgn(v):
    return (v > 0) - (v < 0)


def _circle_points(r2, reach=20):
    return [(float(x), float(y)) for x in range(-reach, reach + 1) for y in range(-reach, reach + 1)
            if x * x + y * y == r2]


def _quadruples(rng, pts, count):
    for _ in range(count):
        yield rng.sample(pts, 4)


def _args(four):
    return [v for p in four for v in p]


@pytest.mark.parametrize("r2", [25, 65, 325])
def test_cocircular_pythagorean_points_match_brute_force(r2):
    rng = random.Random(r2)
    pts = _circle_points(r2)
    for four in _quadruples(rng, pts, 150):
        args = _args(four)
        assert P.incircle(*args) == 0.0
        got = P.incircle_perturbed(*args)
        assert got != 0.0
        assert sgn(got) == naive.incircle_perturbed_sign(*args), four


def test_grid_quadruples_match_brute_force():
    # every quadruple of a 4 x 4 integer grid with a, b, c not collinear: cocircular ones (squares,
    # rectangles, ...) exercise the tie-break, the rest must equal the plain incircle
    grid = [(float(x), float(y)) for x in range(4) for y in range(4)]
    rng = random.Random(7)
    quads = list(itertools.combinations(grid, 4))
    rng.shuffle(quads)
    ties = 0
    for four in quads[:700]:
        four = list(four)
        rng.shuffle(four)
        args = _args(four)
        if P.orient2d(*args[:6]) == 0.0:
            continue
        got = P.incircle_perturbed(*args)
        assert got != 0.0
        plain = P.incircle(*args)
        if plain != 0.0:
            assert sgn(got) == sgn(plain)
        else:
            ties += 1
        assert sgn(got) == naive.incircle_perturbed_sign(*args), four
    assert ties > 20


def test_order_independence():
    rng = random.Random(11)
    checked = 0
    for four in _quadruples(rng, _circle_points(325), 200):
        a, b, c, d = four
        if P.orient2d(*a, *b, *c) == 0.0:
            continue
        s = sgn(P.incircle_perturbed(*a, *b, *c, *d))
        # cyclic shifts of a, b, c keep the sign, swapping two of them flips it
        assert sgn(P.incircle_perturbed(*b, *c, *a, *d)) == s
        assert sgn(P.incircle_perturbed(*c, *a, *b, *d)) == s
        assert sgn(P.incircle_perturbed(*b, *a, *c, *d)) == -s
        assert sgn(P.incircle_perturbed(*a, *c, *b, *d)) == -s
        assert sgn(P.incircle_perturbed(*c, *b, *a, *d)) == -s
        checked += 1
    assert checked > 100


def test_scaled_cocircular_input_matches_brute_force():
    # the tie-break compares coordinates and calls exact orient2d: scaling by 2^k changes nothing
    rng = random.Random(13)
    pts = _circle_points(65)
    for four in _quadruples(rng, pts, 60):
        args = _args(four)
        want = naive.incircle_perturbed_sign(*args)
        for k in (-1070, -600, -100, 100, 500, 900):
            s = 2.0 ** k
            assert sgn(P.incircle_perturbed(*[v * s for v in args])) == want


def test_degenerate_cases():
    # all four collinear, or duplicates: every perturbation term vanishes or the tie-break is
    # still deterministic
    assert P.incircle_perturbed(0, 0, 1, 1, 2, 2, 3, 3) == 0.0
    dup = P.incircle_perturbed(0, 0, 1, 0, 0, 1, 0, 0)
    assert dup == P.incircle_perturbed(0, 0, 1, 0, 0, 1, 0, 0)
    assert P.incircle_perturbed(0, 0, 0, 0, 0, 0, 0, 0) == 0.0


def test_agrees_with_incircle_off_the_circle():
    rng = random.Random(17)
    for _ in range(300):
        args = [rng.uniform(-1, 1) for _ in range(8)]
        assert sgn(P.incircle_perturbed(*args)) == sgn(P.incircle(*args)) != 0
