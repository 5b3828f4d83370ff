"""The size floor of refinement (``min_size``): triangles whose shortest edge is below it are
left as they are, counted when they miss a bound, exempt in ``check()``; the size-field
rounds end; both drivers give the same mesh; bad values are refused by name."""
import json
import math
import pathlib
import warnings

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay import cli
from pydelaunay.triangulation import mesh as mesh_module

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
SIDES = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
PLATE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "plate.poly"


def _measures(mesh):
    """Each triangle's smallest angle (degrees), area and shortest edge, by numpy."""
    p = mesh.points[mesh.triangles]
    area = 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    small = np.full(p.shape[0], 180.0)
    shortest = np.full(p.shape[0], np.inf)
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        v = p[:, (k + 2) % 3] - p[:, k]
        cos = np.einsum("ij,ij->i", u, v) / (np.hypot(*u.T) * np.hypot(*v.T))
        small = np.minimum(small, np.degrees(np.arccos(np.clip(cos, -1, 1))))
        shortest = np.minimum(shortest, np.hypot(*u.T))
    return small, area, shortest


@pytest.mark.parametrize("small_calls", [True, False])
def test_a_floor_leaves_the_triangles_below_it_and_counts_those_that_miss_a_bound(
        small_calls):
    mesh_module.SMALL_CALLS = small_calls
    try:
        m = pd.triangulate(SQUARE, SIDES, min_angle=30, max_area=1e-4, min_size=0.05)
        plain = pd.triangulate(SQUARE, SIDES, min_angle=30, max_area=1e-4)
    finally:
        mesh_module.SMALL_CALLS = True
    m.check()
    assert m.min_size == 0.05
    small, area, shortest = _measures(m)
    # every triangle still too large or too thin is below the floor
    missing = (area > 1e-4 * (1 + 1e-9)) | (small < 30 * (1 - 1e-9))
    assert missing.any()
    assert np.all(shortest[missing] < 0.05 * (1 + 1e-9))
    # and the count says how many (bracketed: the kernel's test is exact on its squares)
    loose = (area > 1e-4 * (1 - 1e-9)) | (small < 30 * (1 + 1e-9))
    assert missing.sum() <= m.stats["refine_floor_left"] <= loose.sum()
    assert m.stats["refine_below_floor"] > 0
    assert m.stats["refine_bad_left"] == 0
    # the floor did its job: far fewer triangles than without it
    assert m.triangles.shape[0] < plain.triangles.shape[0] / 4
    assert plain.stats["refine_floor_left"] == 0


def test_check_exempts_only_the_triangles_below_the_floor():
    m = pd.triangulate(SQUARE, SIDES, min_angle=30, max_area=1e-4, min_size=0.05)
    m.check()
    m.min_size = None               # without the floor the bounds are broken
    with pytest.raises(pd.CheckError, match="area|angle"):
        m.check()
    m.min_size = 1e-6               # a floor below every edge exempts nothing
    with pytest.raises(pd.CheckError, match="area|angle"):
        m.check()


def test_a_floor_ends_the_size_field_rounds():
    """A triangle below the floor that the size field finds too large is never refined;
    the rounds must not wait for it (they would run out, with a warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = pd.triangulate(SQUARE, SIDES, min_angle=25, size=lambda x, y: 0.002 + 0.3 * x,
                           min_size=0.02)
    m.check()
    assert not m.stats["refine_size_rounds_exhausted"]
    assert m.stats["refine_rounds"] < 10
    assert m.stats["refine_floor_left"] > 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        g = pd.triangulate(SQUARE, SIDES, min_angle=25, size=0.01, grading=1.3,
                           min_size=0.05)
    g.check()
    assert not g.stats["refine_size_rounds_exhausted"]


def test_both_drivers_give_the_same_mesh_with_a_floor():
    kw = dict(min_angle=30, max_area=1e-3, size=0.08, grading=1.4, min_size=0.04)
    got = pd.triangulate(SQUARE, SIDES, **kw)
    mesh_module.SMALL_CALLS = False
    try:
        want = pd.triangulate(SQUARE, SIDES, **kw)
    finally:
        mesh_module.SMALL_CALLS = True
    assert np.array_equal(got.points, want.points)
    assert np.array_equal(got.triangles, want.triangles)
    assert list(got.stats.items()) == list(want.stats.items())


def test_refine_takes_a_floor():
    m = pd.triangulate(SQUARE, SIDES, min_angle=20)
    r = m.refine(min_angle=30, max_area=1e-4, min_size=0.05)
    r.check()
    assert r.min_size == 0.05 and r.stats["refine_floor_left"] > 0


@pytest.mark.parametrize("bad", [0, -1.0, math.nan, math.inf, "0.1", True])
def test_a_bad_floor_is_refused(bad):
    with pytest.raises(ValueError, match="min_size must be a positive edge length"):
        pd.triangulate(SQUARE, SIDES, min_angle=30, min_size=bad)


def test_a_floor_without_refinement_is_refused():
    with pytest.raises(ValueError, match="min_size applies to refinement"):
        pd.triangulate(SQUARE, SIDES, min_size=0.1)


def test_the_cli_takes_a_floor(tmp_path, capsys):
    rc = cli.main(["mesh", str(PLATE), "--min-angle", "30", "--max-area", "0.001",
                   "--min-size", "0.2", "-o", str(tmp_path / "p"), "--check", "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    summary = json.loads(out)
    assert summary["check"] == "passed"
    floored = summary["triangles"]
    rc = cli.main(["mesh", str(PLATE), "--min-angle", "30", "--max-area", "0.001",
                   "-o", str(tmp_path / "q"), "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert floored < json.loads(out)["triangles"]
