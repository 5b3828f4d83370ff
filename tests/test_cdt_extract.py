"""The public arrays of a constrained triangulation (constrain/extract.py: numbering and
filling in two halves, on one or two threads), the outside flood without the ghost test
(regions.flood_outside) and the two-way edge lookup (constrain/lookup.py). Oracles: plain
numpy restatements of the arrays' definitions, brute-force searches, and the one-pass
results (the halves' thresholds are module attributes, lowered here)."""
import numpy as np
import pytest

import pydelaunay
from pydelaunay.constrain import cdt, extract, lookup, regions
from pydelaunay.mesh.topology import GHOST
from pydelaunay.triangulation import domain
from numba import njit
from test_cdt_parallel import star


def with_squares(n=300, seed=0):
    """A star with two nested squares inside (a hole and an island) and a crossing pair."""
    v, s = star(n, seed, noise=0.05)
    sq = np.array([[-.3, -.3], [.3, -.3], [.3, .3], [-.3, .3]])
    ring = np.column_stack([np.arange(4), (np.arange(4) + 1) % 4]) + n
    cross = np.array([[-.5, -.5], [.5, .5], [-.5, .5], [.5, -.5]])
    pts = np.concatenate([v, sq, sq / 3, cross])
    segs = np.concatenate([s, ring, ring + 4, [[n + 8, n + 9], [n + 10, n + 11]]])
    return pts, segs


def oracle(I, state, attr_c, area_c, nseg):
    """The public arrays straight from their definitions (numpy, no halves)."""
    tri = I.tv[:4 * I.ntri].reshape(-1, 4)[:, :3]
    real = ~(tri == GHOST).any(axis=1)
    kept = real & (state != 1)
    newid = np.full(I.ntri, -1, dtype=np.int64)
    newid[kept] = np.arange(kept.sum())
    slots = np.nonzero(kept)[0]
    corners = 4 * slots[:, None] + np.arange(3)
    triangles = I.labels[tri[slots]]
    nb = newid[I.tn[corners] >> 2]
    rows = []                          # (segment, slot order, corner)
    for q, c in enumerate(corners.ravel()):
        s = I.tc[c]
        i, u = newid[c >> 2], nb.ravel()[q]
        if s >= 0 and (u < 0 or i < u):
            rows.append((s, q, c))
    rows.sort()
    edge_segment = np.full((slots.size, 3), -1)
    segs = []
    for r, (s, _q, c) in enumerate(rows):
        t, k = c >> 2, c & 3
        segs.append((I.labels[I.tv[4 * t + (k + 1) % 3]], I.labels[I.tv[4 * t + (k + 2) % 3]], s))
        edge_segment[newid[t], k] = r
        e = I.tn[c]
        if newid[e >> 2] >= 0:
            edge_segment[newid[e >> 2], e & 3] = r
    return dict(newid=newid, triangles=triangles, neighbors=nb, edge_segment=edge_segment,
                attributes=attr_c[state[slots]], max_area=area_c[state[slots]],
                segments=np.array(segs, dtype=np.int64).reshape(-1, 3))


def extracted(I, state, attr_c, area_c, nseg):
    newid = np.empty(I.ntri, dtype=np.int32)
    m, ghosts = regions.number_kept(I.tv, I.ntri, state, newid)
    room = int(I.pieces.sum())
    out = dict(triangles=np.empty((m, 3), np.int32), neighbors=np.empty((m, 3), np.int32),
               edge_segment=np.empty((m, 3), np.int32), attributes=np.empty(m),
               max_area=np.empty(m))
    seg = np.empty((room, 2), np.int32)
    origin = np.empty(room, np.int32)
    k = regions.fill_kept_parts(I.tv, I.tn, I.tc, I.ntri, state, newid, I.labels, attr_c,
                                area_c, nseg, *out.values(), seg, origin)
    out["newid"] = newid
    out["segments"] = np.column_stack([seg[:k], origin[:k]])
    return out, ghosts


@pytest.mark.filterwarnings("ignore::pydelaunay.DomainWarning")
@pytest.mark.parametrize("parallel", [False, True])
@pytest.mark.parametrize("kind", ["outside", "regions", "evenodd", "hull"])
def test_extraction_matches_the_definitions(monkeypatch, kind, parallel):
    if parallel:
        # the halves on two threads even for this small mesh
        monkeypatch.setattr(extract, "PARALLEL_MIN", 0)
        monkeypatch.setattr(cdt, "WORKERS", 2)
    pts, segs = with_squares()
    I = cdt.build(pts, segs.astype(np.int64))
    holes = np.array([[0.2, 0.0]]) if kind != "evenodd" else np.empty((0, 2))
    regs = np.array([[0.05, 0.0, 3.0, 0.1], [0.0, 0.9, 7.0, np.nan]]) \
        if kind == "regions" else np.empty((0, 4))
    state, attr_c, area_c = domain._classify(I, holes, regs, kind == "hull",
                                             "evenodd" if kind == "evenodd" else None,
                                             None)[:3]
    assert len(set(state.tolist())) >= 2
    got, ghosts = extracted(I, state, attr_c, area_c, segs.shape[0])
    want = oracle(I, state, attr_c, area_c, segs.shape[0])
    tri = I.tv[:4 * I.ntri].reshape(-1, 4)[:, :3]
    assert ghosts == int((tri == GHOST).any(axis=1).sum())
    for name in want:
        assert np.array_equal(got[name], want[name], equal_nan=True), name


def test_halves_give_the_same_arrays_for_every_thread_count(monkeypatch):
    pts, segs = star(2000, 3, noise=0.3)           # spiky: crossings of many triangles
    monkeypatch.setattr(cdt, "WORKERS", 1)
    one = pydelaunay.triangulate(pts, segs).check()
    monkeypatch.setattr(extract, "PARALLEL_MIN", 0)
    monkeypatch.setattr(cdt, "WORKERS", 2)
    two = pydelaunay.triangulate(pts, segs).check()
    for name in ("triangles", "neighbors", "segments", "segment_origin", "edge_segment",
                 "triangle_attributes", "hull"):
        assert np.array_equal(getattr(one, name), getattr(two, name)), name


@pytest.mark.parametrize("parallel", [False, True])
def test_flood_outside_is_the_flood_from_the_ghosts(monkeypatch, parallel):
    if parallel:
        # two floods from opposite ghosts, on two threads
        monkeypatch.setattr(extract, "PARALLEL_MIN", 0)
        monkeypatch.setattr(cdt, "WORKERS", 2)
    pts, segs = with_squares(200, 1)
    I = cdt.build(pts, segs.astype(np.int64))
    g = int(regions.first_ghost(I.tv, I.ntri))
    a = np.zeros(I.ntri, np.int32)
    b = np.zeros(I.ntri, np.int32)
    queue = np.empty(I.ntri, np.int32)
    reached, ghost = regions.flood(I.tv, I.tn, I.tc, I.ntri, g, a, 1, queue)
    assert ghost
    regions.flood_outside(I.tv, I.tn, I.tc, I.ntri, g, b, 1, queue)
    assert np.array_equal(a, b) and 0 < reached < I.ntri
    assert (a == 1).sum() == reached
    # the second flood's seed: half way round the ring of ghosts
    ring = [g]
    while True:
        t = ring[-1]
        k = list(I.tv[4 * t:4 * t + 3]).index(GHOST)
        t = int(I.tn[4 * t + (k + 2) % 3]) >> 2
        if t == g:
            break
        ring.append(t)
    assert regions._far_ghost(I.tv, I.tn, g, I.ntri) == ring[len(ring) // 2]
    # a flood inside the island reaches no ghost
    inner = int(np.nonzero(a == 0)[0][0])
    assert not regions.flood(I.tv, I.tn, I.tc, I.ntri, inner, a, 2, queue)[1]


@njit(cache=True)
def _around_all(tv, tn, starts, targets, out):
    for i in range(starts.shape[0]):
        out[i] = lookup._edge_around(tv, tn, starts[i], targets[i], tv.shape[0] // 4)


def test_edge_lookup_from_every_corner_against_brute_force():
    rng = np.random.default_rng(2)
    pts = np.concatenate([rng.random((150, 2)), [[0, 0], [1, 0], [1, 1], [0, 1]]])
    I = cdt.triangulate_vertices(pts)
    tri = I.tv[:4 * I.ntri].reshape(-1, 4)[:, :3]
    directed = {}
    for t, row in enumerate(tri):
        for k in range(3):
            directed[(row[(k + 1) % 3], row[(k + 2) % 3])] = 4 * t + k
    corners = np.array([4 * t + k for t in range(I.ntri) for k in range(3)
                        if tri[t, k] != GHOST])
    a = I.tv[corners]
    # every vertex as target: edges (found from each of a's corners) and non-edges
    starts = np.repeat(corners, 6)
    targets = rng.integers(0, pts.shape[0], starts.size)
    nb = np.array([I.tv[4 * (c >> 2) + ((c & 3) + 1) % 3] for c in corners])
    targets[::2] = np.repeat(nb, 6)[::2]           # half of them the next vertex: an edge
    out = np.empty(starts.size, np.int64)
    _around_all(I.tv, I.tn, starts, targets, out)
    want = np.array([directed.get((x, y), -1) for x, y in zip(np.repeat(a, 6), targets)])
    assert np.array_equal(out, want)
    assert (want >= 0).mean() > 0.4
