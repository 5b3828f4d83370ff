"""The one compiled call of a small ``triangulate`` (``refine/small.py``,
``triangulation/mesh_small.py``): the same mesh, array for array, the same stats in the
same order and the same warnings as the Python driver, and the Python driver wherever the
compiled call gives up (then its errors and warnings)."""
import math
import warnings

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.constrain import cdt, extract
from pydelaunay.refine import parts
from pydelaunay.refine import small as compiled
from pydelaunay.triangulation import mesh as mesh_module
from pydelaunay.triangulation import mesh_small

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
SIDES = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
RING = np.array([[0, 0], [3, 0], [3, 3], [0, 3], [1, 1], [2, 1], [2, 2], [1, 2]], dtype=float)
RINGS = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]


def _wedge(degrees=1.0):
    a = math.radians(degrees)
    v = np.array([[0, 0], [1, 0], [math.cos(a), math.sin(a)], [-0.5, 0.5]])
    return v, np.array([[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]])


@pytest.fixture
def spy(monkeypatch):
    """What each compiled call answered: 0 (done) or the step that gave up."""
    seen = []
    kernel = mesh_small.small_mesh

    def spied(*args):
        got = kernel(*args)
        seen.append(int(got[0][1]) if got[0][0] else 0)
        return got
    monkeypatch.setattr(mesh_small, "small_mesh", spied)
    return seen


def _run(small, args, kw):
    mesh_module.SMALL_CALLS = small
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                got = pd.triangulate(*args, **kw)
            except ValueError as exc:
                got = ("ValueError", str(exc))
    finally:
        mesh_module.SMALL_CALLS = True
    return got, [(w.category, str(w.message)) for w in caught]


def _assert_same(a, b):
    if isinstance(a, tuple) or isinstance(b, tuple):
        assert a == b
        return
    assert set(vars(a)) == set(vars(b))
    for key, x in vars(a).items():
        y = vars(b)[key]
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape, key
            assert np.array_equal(x, y, equal_nan=True), key
        elif key == "stats":
            assert list(x.items()) == list(y.items())
        elif key == "size":             # (a SizeField: compared by its constant)
            assert getattr(x, "const", None) == getattr(y, "const", None)
        elif key == "graded_features":  # (the input's points and feature sizes)
            assert (x is None) == (y is None), key
            if x is not None:
                for u, v in zip(x, y):
                    assert u.dtype == v.dtype and np.array_equal(u, v), key
        else:
            assert x == y, key


V, S = _wedge()
POINTS = np.random.default_rng(5).random((40, 2))
# (name, args, keywords): calls the compiled path finishes
DONE = [
    ("wedge, angle", (V, S), dict(min_angle=30)),
    ("wedge, no refinement", (V, S), {}),
    ("wedge, area", (V, S), dict(min_angle=30, max_area=1e-3)),
    ("square, off-centres", (SQUARE, SIDES), dict(min_angle=30, max_area=1e-3)),
    ("square, circumcentres", (SQUARE, SIDES),
     dict(min_angle=25, max_area=1e-2, insertion="circumcenter")),
    ("square, centroids", (SQUARE, SIDES),
     dict(min_angle=20, max_area=1e-2, insertion="centroid", max_steiner=300)),
    ("square, budget", (SQUARE, SIDES), dict(min_angle=30, max_area=1e-4, max_steiner=40)),
    ("square, -Y", (SQUARE, SIDES), dict(min_angle=30, max_area=1e-2, split_boundary=False)),
    ("square, -YY", (SQUARE, SIDES), dict(min_angle=30, max_area=1e-2, split_segments=False)),
    ("square, quadratic and markers", (SQUARE, SIDES),
     dict(min_angle=30, max_area=1e-2, quadratic=True, vertex_markers=[1, 2, 3, 4],
          segment_markers=[5, 6, 7, 8])),
    ("points, angle (hull segments)", (POINTS,), dict(min_angle=30)),
    ("points and a segment, convex hull", (POINTS, [[0, 1]]),
     dict(min_angle=30, convex_hull=True)),
    ("points", (POINTS,), {}),
    ("300 points at 33 degrees (the arrays grow during refinement)",
     (np.random.default_rng(2).random((300, 2)),), dict(min_angle=33)),
    ("crossing segments", (np.array([[0, 0], [1, 1], [1, 0], [0, 1], [2, 2], [-1, 2]], float),
                           [[0, 1], [2, 3], [0, 2], [2, 4], [4, 5], [5, 0]]),
     dict(min_angle=20)),
    ("hole", (RING, RINGS, [[1.5, 1.5]]), dict(min_angle=30, max_area=0.05)),
    ("regions", (RING, RINGS, None, [[1.5, 1.5, 7, 0.01], [0.5, 0.5, 3, np.nan]]),
     dict(min_angle=30, max_area=0.1)),
    ("two seeds in a region", (RING, RINGS, None, [[1.5, 1.5, 7, 0.01], [1.6, 1.6, 3, 0]]),
     dict(min_angle=30)),
    ("a repeated segment", (RING, RINGS + [[1, 0]]), dict(min_angle=30)),
    ("a hole that removes the outer band", (RING, RINGS, [[0.5, 0.5]]), dict(min_angle=30)),
    # a constant size field and grading: the size-field rounds in the compiled call
    ("a size field", (SQUARE, SIDES), dict(min_angle=30, size=0.2)),
    ("a size field and a hole, graded", (RING, RINGS, [[1.5, 1.5]]),
     dict(min_angle=30, size=0.6, grading=1.3)),
    ("grading alone, a small input angle", (V, S), dict(min_angle=30, grading=1.5)),
    ("grading alone, no angle", (RING, RINGS), dict(grading=1.2)),
    ("a size field with regions and an area bound",
     (RING, RINGS, None, [[1.5, 1.5, 7, 0.01], [0.5, 0.5, 3, np.nan]]),
     dict(min_angle=25, max_area=0.2, size=0.4)),
    ("a size field stopped by the budget in a later round", (SQUARE, SIDES),
     dict(min_angle=30, size=0.05, grading=1.2, max_steiner=25)),
    ("a size field, circumcentres, -Y", (SQUARE, SIDES),
     dict(min_angle=28, size=0.15, insertion="circumcenter", split_boundary=False)),
]
# calls it hands to the Python driver, and the step that gives up (0: not tried)
HANDED = [
    ("a hole outside", (RING, RINGS, [[5, 5]]), dict(min_angle=30), compiled.GAVE_UP_HOLE_SEED),
    ("a hole on a segment", (RING, RINGS, [[1.5, 1]]), dict(min_angle=30),
     compiled.GAVE_UP_HOLE_SEED),
    ("duplicate vertices", (np.vstack([RING, RING[:1]]), RINGS), dict(min_angle=30),
     compiled.GAVE_UP_DUPLICATES),
    ("a segment out of range", (RING, [[0, 9]]), dict(min_angle=30), compiled.GAVE_UP_SEGMENT),
    ("a segment of zero length", (RING, [[0, 0]]), dict(min_angle=30),
     compiled.GAVE_UP_SEGMENT),
    ("collinear vertices", (np.array([[0, 0], [1, 1], [2, 2]], float),), {},
     compiled.GAVE_UP_BUILD),
    ("tiny coordinates", (RING * 2.0 ** -200, RINGS), dict(min_angle=30),
     compiled.GAVE_UP_PREDICATES),
    ("an extent refinement refuses", (RING * 2.0 ** 400, RINGS), dict(min_angle=30),
     compiled.GAVE_UP_EXTENT),
    ("segments that enclose nothing", (POINTS, [[0, 1], [2, 3]]), {},
     compiled.GAVE_UP_EMPTY),
    ("an angle of 70 degrees", (RING, RINGS), dict(min_angle=70), 0),
    ("an angle above 34 degrees", (SQUARE, SIDES),
     dict(min_angle=35, max_area=0.05, max_steiner=50), 0),
    ("conforming", (SQUARE, SIDES), dict(min_angle=30, conforming=True), 0),
    ("a size function", (SQUARE, SIDES), dict(min_angle=30, size=lambda x, y: 0.1 + x), 0),
    ("a size of zero", (SQUARE, SIDES), dict(min_angle=30, size=0.0), 0),
    ("a size that is not a number", (SQUARE, SIDES), dict(min_angle=30, size=True), 0),
    ("ragged regions", (RING, RINGS, None, [[1.5, 1.5, 7, 0.01], [0.5, 0.5, 3]]), {}, 0),
]


@pytest.mark.parametrize("name,args,kw", DONE, ids=[c[0] for c in DONE])
def test_the_compiled_call_gives_the_python_drivers_mesh(spy, name, args, kw):
    fast, fast_warnings = _run(True, args, kw)
    assert spy == [0]                   # finished by the compiled call
    slow, slow_warnings = _run(False, args, kw)
    assert len(spy) == 1                # (the Python driver does not call it)
    _assert_same(fast, slow)
    assert fast_warnings == slow_warnings
    fast.check()


@pytest.mark.parametrize("name,args,kw,why", HANDED, ids=[c[0] for c in HANDED])
def test_the_python_driver_takes_over_where_the_compiled_call_gives_up(spy, name, args, kw,
                                                                        why):
    got, got_warnings = _run(True, args, kw)
    assert spy == ([why] if why else [])
    want, want_warnings = _run(False, args, kw)
    _assert_same(got, want)
    assert got_warnings == want_warnings


def test_random_small_domains_give_the_python_drivers_mesh(spy):
    rng = np.random.default_rng(11)
    finished = 0
    for _ in range(12):
        p = rng.random((int(rng.integers(3, 30)), 2))
        s = rng.integers(0, len(p), (int(rng.integers(0, 5)), 2))
        s = s[s[:, 0] != s[:, 1]]
        kw = dict(min_angle=float(rng.choice([0, 20, 30])), convex_hull=bool(rng.integers(2)))
        if rng.integers(2):
            kw["max_area"] = float(rng.choice([1e-2, 1e-3]))
        fast, fast_warnings = _run(True, (p, s), kw)
        slow, slow_warnings = _run(False, (p, s), kw)
        _assert_same(fast, slow)
        assert fast_warnings == slow_warnings
        finished += spy[-1] == 0
    assert finished >= 6


def test_the_compiled_call_keeps_the_switches_of_the_large_paths(spy, monkeypatch):
    """The thresholds tests lower to reach the two-threaded and two-part paths on small
    inputs are read at each call: the Python driver runs."""
    monkeypatch.setattr(parts, "PARTS_MIN", 50)
    _run(True, (SQUARE, SIDES), dict(min_angle=30, max_area=1e-3))
    monkeypatch.setattr(parts, "PARTS_MIN", 150_000)
    monkeypatch.setattr(extract, "PARALLEL_MIN", 0)
    _run(True, (SQUARE, SIDES), dict(min_angle=30, max_area=1e-3))
    monkeypatch.setattr(extract, "PARALLEL_MIN", 200_000)
    monkeypatch.setattr(cdt, "PARALLEL_MIN", 0)
    _run(True, (SQUARE, SIDES), dict(min_angle=30, max_area=1e-3))
    assert spy == [compiled.GAVE_UP_LARGE, compiled.GAVE_UP_TWO_THREADS]


def test_the_size_rounds_running_out_hand_the_call_to_the_python_driver(spy, monkeypatch):
    """The most size-field rounds is read at each call: where they run out the Python
    driver reruns the call and gives its warning."""
    from pydelaunay.triangulation import refinement
    monkeypatch.setattr(refinement, "MAX_ROUNDS", 1)
    kw = dict(min_angle=30, size=0.05, grading=1.2)
    got, got_warnings = _run(True, (RING, RINGS), kw)
    assert spy == [compiled.GAVE_UP_ROUNDS]
    want, want_warnings = _run(False, (RING, RINGS), kw)
    _assert_same(got, want)
    assert got_warnings == want_warnings
    assert any("rounds" in message for _, message in got_warnings)
    assert got.stats["refine_size_rounds_exhausted"]


def test_a_graded_mesh_from_the_compiled_call_meets_its_graded_field(spy):
    """check() derives the graded field again from the feature sizes the compiled call
    returned; a mesh refined without the field breaks it (so the check can fail)."""
    v, s = _wedge(5.0)
    graded = pd.triangulate(v, s, min_angle=25, size=0.3, grading=1.3)
    assert spy == [0]
    graded.check()
    assert graded.stats["refine_rounds"] >= 2
    plain = pd.triangulate(v, s, min_angle=25)
    plain.size, plain.grading = graded.size, graded.grading
    plain.graded_features = graded.graded_features
    plain.stats = dict(plain.stats, refine_size_rounds_exhausted=False)
    with pytest.raises(pd.CheckError, match="size field"):
        plain.check()


def test_plain_arrays_are_read_but_neither_written_nor_kept(spy):
    """A C-contiguous float64 vertex array and int64 segments go to the compiled call as
    they are: the call leaves them as they were and the mesh shares no memory with them."""
    v = RING.copy()
    s = np.array(RINGS, dtype=np.int64)
    v0, s0 = v.copy(), s.copy()
    mesh = pd.triangulate(v, s, min_angle=30, max_area=0.05)
    assert spy == [0]
    assert np.array_equal(v, v0) and np.array_equal(s, s0)
    for name, value in vars(mesh).items():
        if isinstance(value, np.ndarray):
            assert not np.shares_memory(value, v) and not np.shares_memory(value, s), name
    points = mesh.points.copy()
    v[:] = 0.0
    s[:] = 0
    assert np.array_equal(mesh.points, points)
    mesh.check()


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_plain_array_with_a_non_finite_coordinate_is_refused_by_row(spy, bad):
    v = RING.copy()
    v[5, 1] = bad
    with pytest.raises(ValueError, match=r"vertices\[5\] = .* is not finite"):
        pd.triangulate(v, RINGS, min_angle=30)
    assert spy == []


def test_huge_coordinates_in_a_plain_array_give_no_warning():
    v = RING * 2.0 ** 1020            # finite; their sum would overflow
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = pd.triangulate(v, RINGS)
    mesh.check()
    assert np.array_equal(mesh.points[:len(v)], v)
