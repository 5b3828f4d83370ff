"""Refinement in two parts (``refine/parts.py``): the threshold is lowered so that small jobs
take the path large ones take. Every mesh passes ``check()`` (which verifies the angle and
area bounds asked for), one thread and two give the same mesh, and a part neither writes
nor reads the other part's slots."""
import math
import pathlib

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.constrain import cdt
from pydelaunay.refine import parts

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
RING = [[0, 1], [1, 2], [2, 3], [3, 0]]
PLATE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "plate.poly"


@pytest.fixture
def small_parts(monkeypatch):
    monkeypatch.setattr(parts, "PARTS_MIN", 500)
    return monkeypatch


def _run(monkeypatch, workers, *args, **kw):
    monkeypatch.setattr(cdt, "WORKERS", workers)
    return pd.triangulate(*args, **kw)


def _same(a, b):
    assert np.array_equal(a.points, b.points)
    assert np.array_equal(a.triangles, b.triangles)
    assert np.array_equal(a.neighbors, b.neighbors)
    assert np.array_equal(a.segments, b.segments)


def test_square_in_parts_meets_the_bounds_on_one_thread_or_two(small_parts):
    kw = dict(min_angle=30, max_area=1e-4)
    one = _run(small_parts, 1, SQUARE, RING, **kw)
    two = _run(small_parts, 2, SQUARE, RING, **kw)
    assert one.stats["refine_parts"] == 1
    assert one.stats["refine_parts_deferred"] > 0        # the parts left a band
    _same(one, two)
    one.check()
    assert one.stats["refine_bad_left"] == 0
    small_parts.setattr(parts, "PARTS_MIN", 10 ** 12)
    seq = _run(small_parts, 1, SQUARE, RING, **kw)
    assert seq.stats["refine_parts"] == 0 and seq.stats["refine_parts_deferred"] == 0
    # the same job, in another order: about as many triangles
    assert abs(one.triangles.shape[0] - seq.triangles.shape[0]) < 0.05 * seq.triangles.shape[0]


def test_holes_regions_and_small_angles_in_parts(small_parts):
    p = pd.io.read_poly(PLATE)
    kw = dict(holes=p.holes, min_angle=28, max_area=2e-3)
    if p.regions is not None and len(p.regions):
        kw["regions"] = p.regions
    one = _run(small_parts, 1, p.vertices, p.segments, **kw)
    two = _run(small_parts, 2, p.vertices, p.segments, **kw)
    assert one.stats["refine_parts"] == 1
    _same(one, two)
    one.check()
    # a 2 degree wedge: its tip's small angle is reported, the rest refined
    a = math.radians(2.0)
    wedge = np.array([[0, 0], [1, 0], [math.cos(a), math.sin(a)], [-0.5, 0.5]])
    segs = [[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]]
    m = _run(small_parts, 2, wedge, segs, min_angle=30, max_area=2e-4)
    assert m.stats["refine_parts"] == 1
    m.check()


def test_a_part_reads_and_writes_only_its_own_slots(small_parts):
    """Part 1 run alone, on the state from before part 0 ran, does exactly what it does
    after part 0; and part 0 leaves every slot of part 1 as it found it."""
    real = parts.refine_part
    seen = {}

    def spy(*a):
        owner, part = a[10], a[11]
        if part == 0:
            seen["before"] = [x.copy() if isinstance(x, np.ndarray) else x for x in a]
            theirs = np.nonzero(owner[:a[1].shape[0] // 4] == 1)[0]
            corners = (4 * theirs[:, None] + np.arange(3)).ravel()
            keep = [a[i][corners].copy() for i in (1, 2, 3)] + [a[5][theirs].copy()]
            out = real(*a)
            after = [a[i][corners] for i in (1, 2, 3)] + [a[5][theirs]]
            seen["untouched"] = all(np.array_equal(x, y) for x, y in zip(keep, after))
            return out
        queue = [x.copy() if isinstance(x, np.ndarray) else x for x in a]
        out = real(*a)
        alone = list(seen["before"])
        for i in list(range(16, 23)) + list(range(24, 30)):
            alone[i] = queue[i]         # part 1's own queue, counters and scratch
        alone[11] = 1
        for i in (12, 13, 14, 15):
            alone[i] = a[i]
        out_alone = real(*alone)
        assert out_alone == out
        mine = np.nonzero(owner[:a[1].shape[0] // 4] == 1)[0]
        corners = (4 * mine[:, None] + np.arange(3)).ravel()
        for i in (1, 2, 3):
            assert np.array_equal(alone[i][corners], a[i][corners])
        assert np.array_equal(alone[5][mine], a[5][mine])
        assert np.array_equal(alone[0][a[12]:out[1]], a[0][a[12]:out[1]])
        seen["checked"] = True
        return out

    small_parts.setattr(parts, "refine_part", spy)
    m = _run(small_parts, 1, SQUARE, RING, min_angle=30, max_area=2e-4)
    assert seen.get("checked") and seen["untouched"]
    m.check()


def test_close_gap_renumbers_every_reference():
    # two triangles (0, 1, 2) and (0, 2, 3), the second moved from slot 5 to slot 1 and
    # vertex 3 from row 7 to row 3
    tv = np.full(4 * 8, -9, dtype=np.int32)
    tn = np.full(4 * 8, -9, dtype=np.int32)
    tc = np.full(4 * 8, -1, dtype=np.int32)
    code = np.zeros(8, dtype=np.int32)
    tv[0:3] = (0, 1, 2)
    tv[20:23] = (0, 2, 7)
    tn[1] = 4 * 5 + 2           # slot 0's edge 2-0 faces slot 5's corner 2
    tn[22] = 1
    code[5] = 3
    pts = np.zeros((8, 2))
    pts[7] = (9.0, 9.5)
    center = np.zeros(8, dtype=np.bool_)
    vseg = np.full(8, -1, dtype=np.int32)
    vseg[7] = 4
    vt = np.array([0, 1, 2, -9, -9, -9, -9, 22], dtype=np.int32)
    parts.close_gap(tv, tn, tc, code, vt, pts, center, vseg, 2, 5, 6, 4, 4, 7, 8, 4)
    assert list(tv[4:7]) == [0, 2, 3]
    assert tn[1] == 4 * 1 + 2 and tn[6] == 1
    assert code[1] == 3
    assert list(pts[3]) == [9.0, 9.5] and vseg[3] == 4
    assert vt[3] == 6


def test_workers_keyword(small_parts):
    kw = dict(min_angle=30, max_area=2e-4)
    one = pd.triangulate(SQUARE, RING, workers=1, **kw)
    two = pd.triangulate(SQUARE, RING, workers=2, **kw)
    assert one.stats["refine_parts"] == 1
    _same(one, two)
    assert cdt.CALL_WORKERS.get() is None           # reset after the call
    for bad in (0, -1, 1.5, "2", True):
        with pytest.raises(ValueError, match="workers"):
            pd.triangulate(SQUARE, RING, workers=bad)


def test_size_field_rounds_in_parts(small_parts):
    def size(x, y):
        return 0.004 + 0.03 * x

    one = _run(small_parts, 1, SQUARE, RING, min_angle=28, size=size)
    two = _run(small_parts, 2, SQUARE, RING, min_angle=28, size=size)
    assert one.stats["refine_parts"] >= 1
    _same(one, two)
    one.check()
