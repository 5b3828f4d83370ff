"""The cheaper paths of a small call (issue 5's fixed cost): they must give what the general
paths give."""
import numpy as np
import pytest

import pydelaunay
from pydelaunay.build.order import SMALL_SORT, radix_argsort
from pydelaunay.constrain import cdt
from pydelaunay.constrain.extract import first_real
from pydelaunay.triangulation import points as points_module
from pydelaunay.triangulation.domain import _centroid


@pytest.mark.parametrize("dtype,bits", [(np.uint32, 22), (np.uint64, 64)])
def test_radix_argsort_of_few_keys_is_the_stable_argsort(dtype, bits):
    rng = np.random.default_rng(7)
    for n in list(range(SMALL_SORT + 3)) + [SMALL_SORT + 10]:
        for spread in (2, 1 << 10):
            keys = rng.integers(0, spread, n).astype(dtype)
            if bits == 64 and n:
                keys[::2] += np.uint64(1 << 62)
            want = np.argsort(keys, kind="stable")
            k = keys.copy()
            got = radix_argsort(k, bits, np.empty(n, dtype=np.int64), np.empty(n, dtype=dtype),
                                np.empty(n, dtype=np.int64))
            assert np.array_equal(got, want)
            assert np.array_equal(k, keys[want])       # the keys are left sorted


def test_first_real_is_the_first_slot_without_a_ghost():
    pts = np.random.default_rng(3).random((30, 2))
    internal = cdt.triangulate_vertices(pts)
    tv = internal.tv
    rows = tv[:4 * internal.ntri].reshape(-1, 4)[:, :3]
    want = int(np.nonzero(np.all(rows >= 0, axis=1))[0][0])
    assert first_real(tv, internal.ntri) == want
    assert first_real(tv, want) == -1          # none among the slots before it


def test_the_centroid_in_floats_is_numpys_mean():
    pts = np.random.default_rng(4).normal(size=(40, 2)) * np.logspace(-3, 3, 40)[:, None]
    internal = cdt.triangulate_vertices(pts)
    tv = internal.tv
    for t in range(internal.ntri):
        v = tv[4 * t:4 * t + 3]
        if (v >= 0).all():
            want = tuple(float(x) for x in internal.pts[v].mean(axis=0))
            assert _centroid(internal, t) == want


def test_small_calls_do_not_count_the_cores(monkeypatch):
    def refuse(*_args):
        raise AssertionError("the cores were counted for a small input")
    monkeypatch.setattr(cdt.os, "cpu_count", refuse)
    monkeypatch.setattr(points_module.os, "sched_getaffinity", refuse)
    monkeypatch.setattr(points_module.os, "cpu_count", refuse)
    pts = np.random.default_rng(5).random((25, 2))
    assert cdt.triangulate_vertices(pts).status == 0
    tri = pydelaunay.delaunay(pts).check()
    assert tri.algorithm == "incremental"
    # an explicit count is still validated before anything runs
    with pytest.raises(ValueError, match="workers"):
        pydelaunay.delaunay(pts, workers=0)
