"""Refinement's single cavity pass (Bowyer-Watson fans, refine/cavity.py), its bucketed
bad-triangle queue (refine/queue.py) and the fixed cost of a small call."""
import math

import numpy as np
import pytest

import pydelaunay as pd
from pydelaunay.refine import queue as Q
from pydelaunay.refine import ruppert


def _canon(tri):
    """Triangles as a set of sorted vertex triples."""
    return {tuple(sorted(t)) for t in np.asarray(tri).tolist()}


def _wedge(deg=1.0):
    a = math.radians(deg)
    v = np.array([[0, 0], [1, 0], [math.cos(a), math.sin(a)], [-0.5, 0.5]])
    return v, np.array([[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]])


def _polygon(seed, n=9):
    """A star-shaped polygon with an inner segment, in general position."""
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(0.6, 1.0, n)
    v = np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
    v = np.vstack([v, [[-0.21, -0.13], [0.27, 0.19]]])
    seg = [[i, (i + 1) % n] for i in range(n)] + [[n, n + 1]]
    return v, np.array(seg)


@pytest.mark.parametrize("insertion", ["offcenter", "circumcenter"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fans_give_the_constrained_delaunay_triangulation(seed, insertion):
    # oracle: the CDT of the refined mesh's own vertices and subsegments, built from scratch
    # by the unrefined path (incremental Delaunay, segment recovery), is the same mesh
    v, seg = _polygon(seed)
    m = pd.triangulate(v, seg, min_angle=28, max_area=0.01, insertion=insertion).check()
    assert m.stats["refine_circumcenters"] > 50
    # every insertion was a fan: no cavity needed the flips (counted when one does)
    assert m.stats["refine_flip_insertions"] == 0
    again = pd.triangulate(m.points, m.segments)
    assert again.triangles.shape == m.triangles.shape
    assert _canon(again.triangles) == _canon(m.triangles)


def test_queue_pops_worst_bucket_first_and_oldest_first_within():
    qent, qhead = Q.new_queue(16)
    # ratio keys (bad angles) and area excesses (good angles, too large)
    keys = [("r", 1.5), ("r", 40.0), ("a", 3.0), ("r", 1.5), ("r", math.inf), ("a", 1.5),
            ("a", 1000.0), ("r", 0.7), ("r", 40.0), ("a", 2.5)]
    nh = 0
    for i, (kind, key) in enumerate(keys):
        bucket = Q.ratio_bucket(key) if kind == "r" else Q.size_bucket(key)
        nh = Q.queue_push(qent, qhead, nh, bucket, i, i, i + 1, i + 2)
    order = []
    while nh:
        nh, bucket, slot, a, b, c = Q.queue_pop(qent, qhead, nh)
        assert (a, b, c) == (slot, slot + 1, slot + 2)
        order.append(slot)
    # every bad angle first (worst first, oldest first among equals), then the too large,
    # largest first; 3.0 and 2.5 times the bound share a bucket (one per doubling)
    assert order == [4, 1, 8, 0, 3, 7, 6, 2, 9, 5]
    # ratio buckets are monotone in the ratio and 0.5 % apart
    rb = Q.ratio_bucket
    assert rb(1.0) < rb(1.006) <= rb(1.01) < rb(2.0)
    assert rb(1e-300) == Q.RATIO_BASE and rb(math.inf) == Q.NBUCKETS - 1
    sb = Q.size_bucket
    assert sb(1.0001) == sb(1.99) == 0 < sb(2.0) == sb(3.9) < sb(4.0) < sb(1e300) < Q.RATIO_BASE
    assert sb(math.inf) == Q.RATIO_BASE - 1


def test_queue_reuses_popped_entries_and_compacts_stale_ones():
    qent, qhead = Q.new_queue(4)
    tv = np.array([0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1], dtype=np.int32)
    nh = 0
    for rounds in range(10):        # more pushes than entries: popped ones are reused
        nh = Q.queue_push(qent, qhead, nh, 7, 1, 3, 4, 5)
        nh, *_ = Q.queue_pop(qent, qhead, nh)
    assert nh == 0 and qhead[Q.BUMP] == 1
    for t in range(3):
        nh = Q.queue_push(qent, qhead, nh, 5, t, *tv[4 * t:4 * t + 3])
    tv[4] = 9                       # slot 1 rewritten since: its entry is stale
    nh = Q.queue_compact(tv, qent, qhead, nh)
    assert nh == 2
    got = []
    while nh:
        nh, _b, slot, *_ = Q.queue_pop(qent, qhead, nh)
        got.append(slot)
    assert got == [0, 2]


def test_queue_group_counts_find_the_worst_bucket_as_a_walk_over_every_bucket_does():
    """Pushes, pops and compactions in buckets far apart (so that the walk down crosses
    empty groups), against a model: the worst non-empty bucket first, oldest first within
    it, stale entries dropped by a compaction."""
    rng = np.random.default_rng(3)
    qent, qhead = Q.new_queue(4096)
    tv = rng.integers(0, 1000, 4 * 50).astype(np.int32)
    model = {}                  # bucket -> [(serial, slot, remembered vertices)]
    nh = 0
    for step in range(3000):
        r = rng.random()
        if nh and r < 0.4:
            nh, bucket, slot, a, b, c = Q.queue_pop(qent, qhead, nh)
            top = max(k for k, v in model.items() if v)
            _, t, abc = model[top].pop(0)
            assert bucket == top and (slot, a, b, c) == (t,) + abc
        elif r < 0.42:
            tv[4 * int(rng.integers(50)) + int(rng.integers(3))] += 1     # stale entries
            nh = Q.queue_compact(tv, qent, qhead, nh)
            for k in model:
                model[k] = [e for e in model[k] if e[2] == tuple(tv[4 * e[1]:4 * e[1] + 3])]
        else:
            bucket = int(rng.choice([0, 3, 63, 64, 65, 700, 1023, 1024, 1500, 4095]))
            t = int(rng.integers(50))
            abc = tuple(int(x) for x in tv[4 * t:4 * t + 3])
            nh = Q.queue_push(qent, qhead, nh, bucket, t, *abc)
            model.setdefault(bucket, []).append((step, t, abc))
        if step % 50 == 0:
            held = np.zeros(Q.QHEAD_SIZE - Q.COUNTS, dtype=np.int64)
            for k, v in model.items():
                held[k // Q.GROUP] += len(v)
            assert np.array_equal(qhead[Q.COUNTS:Q.QHEAD_SIZE], held)
    assert nh == sum(len(v) for v in model.values()) > 0


def test_a_small_refinement_is_one_kernel_call(monkeypatch):
    # (the Python driver's kernel calls: a small call normally runs in one compiled call,
    # test_small_path.py)
    from pydelaunay.triangulation import mesh as mesh_module
    monkeypatch.setattr(mesh_module, "SMALL_CALLS", False)
    calls = []
    for name in ("refine_ordinary", "refine_any"):
        kernel = getattr(ruppert, name)

        def counted(*args, _k=kernel):
            calls.append(1)
            return _k(*args)
        monkeypatch.setattr(ruppert, name, counted)
    v, seg = _wedge()
    with pytest.warns(pd.DomainWarning):        # the wedge keeps one triangle (reported)
        m = pd.triangulate(v, seg, min_angle=30)
    m.check()
    assert m.stats["refine_queue_pops"] > 0 and m.stats["conforming_splits"] > 0
    assert len(calls) == 1
