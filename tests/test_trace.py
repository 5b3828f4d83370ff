"""Traces of the construction algorithms (``pydelaunay.trace``) and their replay.

The key property: replaying every event's removals and additions from an empty set (strictly:
no removal of a dead triangle, no addition of a live one) gives exactly the triangles the
traced run returned, which ``check()`` verifies and which equal the brute-force oracle's, for
every algorithm on random and degenerate inputs. The event counts are checked against the
run's own ``stats``.
"""
import pathlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay
from pydelaunay import cli
from pydelaunay.triangulation import ALGORITHMS
from pydelaunay.triangulation.trace import TRACE_LIMIT, Trace

ROOT = pathlib.Path(__file__).resolve().parents[1]
SUNFLOWER = ROOT / "examples" / "sunflower.node"


def _circle(k):
    a = np.arange(k) * (2 * np.pi / k)
    return np.c_[np.cos(a), np.sin(a)]


RNG = np.random.default_rng(7)
CASES = {
    "random": RNG.random((40, 2)),
    "grid": np.array([[i, j] for i in range(5) for j in range(5)], dtype=float),
    # every point three times, in a shuffled order
    "duplicates": RNG.permutation(np.concatenate([RNG.random((12, 2))] * 3)),
    # a collinear run on the hull and one through the middle, and points off them
    "collinear subsets": np.array([[i, 0] for i in range(6)] + [[i, i] for i in range(1, 5)]
                                  + [[0, 3], [5, 4], [2, 5]], dtype=float),
    # cocircular: the 4-fold symmetric points of a circle and its centre
    "cocircular": np.concatenate([_circle(12), [[0.0, 0.0]]]),
    "all collinear": np.c_[np.arange(7.0), 3.0 - 2 * np.arange(7.0)],
    "one point": np.array([[1.0, 2.0], [1.0, 2.0]]),
}


def canon(triangles):
    """Rows rotated to start at their smallest vertex, sorted (as ``Trace.replay``)."""
    out = []
    for a, b, c in np.asarray(triangles).reshape(-1, 3).tolist():
        r = min((a, b, c), (b, c, a), (c, a, b))
        out.append(r)
    return np.array(sorted(out), dtype=np.int32).reshape(-1, 3)


@pytest.fixture(scope="module")
def traces():
    """Every algorithm traced on every case (built once)."""
    return {(alg, name): pydelaunay.trace(pts, algorithm=alg)
            for alg in ALGORITHMS for name, pts in CASES.items()}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_replay_gives_the_final_triangulation(traces, algorithm, name):
    tr = traces[algorithm, name]
    tri = tr.triangulation
    tri.check()
    assert tri.algorithm == algorithm
    assert np.array_equal(tr.replay(), canon(tri.triangles))
    # the unique (perturbed) Delaunay triangulation: the brute-force oracle's
    assert np.array_equal(canon(tri.triangles), canon(traces["brute", name].triangulation
                                                      .triangles))
    assert tr.state(len(tr), real=True) == {tuple(t) for t in canon(tri.triangles).tolist()}
    if tri.dimension == 2:
        assert len(tr) > 0


@settings(max_examples=8, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=1, max_size=30),
       st.sampled_from(ALGORITHMS))
def test_replay_on_small_integer_grids(points, algorithm):
    # integer grids: duplicates, collinear runs and cocircular quadruples everywhere
    tr = pydelaunay.trace(np.array(points, dtype=float), algorithm=algorithm)
    tr.triangulation.check()
    assert np.array_equal(tr.replay(), canon(tr.triangulation.triangles))


REQUIRED = {
    "incremental": {"start", "locate", "split-triangle", "legalize", "flip"},
    "dag": {"start", "dag-test", "locate", "split-triangle", "legalize", "flip"},
    "bowyer-watson": {"start", "locate", "cavity"},
    "sweephull": {"start", "hull-step", "legalize", "flip"},
    "flip": {"start", "hull-step", "hull-flip", "legalize", "flip"},
    "lifting": {"start", "facet"},
    "divide-conquer": {"leaf", "merge", "merge-step", "delete-edge"},
    "brute": {"empty-circle"},
}
ALLOWED = {
    "incremental": REQUIRED["incremental"] | {"split-edge", "duplicate"},
    "dag": REQUIRED["dag"] | {"split-edge", "duplicate"},
    "bowyer-watson": REQUIRED["bowyer-watson"] | {"duplicate"},
    # points rounding puts inside the hull go through the incremental insertion
    "sweephull": REQUIRED["sweephull"] | {"duplicate", "locate", "split-triangle",
                                          "split-edge"},
    "flip": REQUIRED["flip"],
    "lifting": REQUIRED["lifting"],
    "divide-conquer": REQUIRED["divide-conquer"],
    "brute": REQUIRED["brute"],
}


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_event_kinds(traces, algorithm):
    assert REQUIRED[algorithm] <= set(traces[algorithm, "random"].kinds())
    for name in CASES:
        assert set(traces[algorithm, name].kinds()) <= ALLOWED[algorithm], name
    if algorithm in ("incremental", "dag"):
        assert "split-edge" in traces[algorithm, "grid"].kinds()
    if algorithm in ("incremental", "dag", "bowyer-watson", "sweephull"):
        assert "duplicate" in traces[algorithm, "duplicates"].kinds()


def count(tr, kind):
    return tr.kinds().get(kind, 0)


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_counts_match_the_stats(traces, algorithm, name):
    tr = traces[algorithm, name]
    s = tr.triangulation.stats
    n = tr.points.shape[0]
    distinct = np.unique(tr.triangulation.vertex_map).size
    if algorithm in ("incremental", "dag", "sweephull", "flip"):
        assert count(tr, "flip") == s["flips"]
        # a flip replaces two triangles by two across the other diagonal
        for e in tr:
            if e.kind == "flip":
                assert len(e.removed) == len(e.added) == 2
                assert set(e.edge) <= set(e.removed[0]) & set(e.removed[1])
    if algorithm in ("incremental", "dag", "bowyer-watson", "sweephull") and \
            tr.triangulation.dimension == 2:
        # (in lower dimensions the Python layer merges the duplicates)
        assert count(tr, "duplicate") == s["duplicates"]
    if algorithm == "flip" and tr.triangulation.dimension == 2:
        assert count(tr, "hull-flip") == s["sweep_flips"]
        assert count(tr, "legalize") == s["edges_tested"]
    if algorithm in ("incremental", "bowyer-watson") and tr.triangulation.dimension == 2:
        # every point but the first triangle's is located once
        assert count(tr, "locate") == n - 3
    if algorithm == "dag":
        assert count(tr, "locate") == n
        assert sum(e.info for e in tr if e.kind == "locate") >= 0
    if algorithm == "bowyer-watson":
        assert sum(len(e.removed) for e in tr if e.kind == "cavity") == s["cavity_triangles"]
        assert sum(e.info for e in tr if e.kind == "cavity") == s["cavity_triangles"]
    if algorithm == "divide-conquer":
        assert count(tr, "merge") == s["merges"]
        # the rising bubble's last step finds no candidate and adds no edge
        assert count(tr, "merge-step") == s["merge_steps"] - s["merges"]
        assert count(tr, "delete-edge") == s["edges_deleted"]
        assert sum(len(e.edges_added) for e in tr) == s["edges_created"]
    if algorithm == "brute":
        assert count(tr, "empty-circle") == tr.triangulation.triangles.shape[0]
    if algorithm == "lifting" and tr.triangulation.dimension == 2:
        assert count(tr, "facet") == distinct - 3
        assert sum(len(e.added) for e in tr) == s["triangles_created"]


def test_events_and_states():
    pts = CASES["random"]
    tr = pydelaunay.trace(pts)
    assert isinstance(tr, Trace) and len(tr) == len(list(tr))
    first = tr[0]
    assert first.kind == "start" and first.removed == () and len(first.added) == 4
    # the first triangle and its three ghosts (-1 closes the hull)
    assert sum(-1 in t for t in first.added) == 3
    assert tr.state(0) == set()
    assert len(tr.state(1)) == 4 and len(tr.state(1, real=True)) == 1
    locate = next(e for e in tr if e.kind == "locate")
    assert locate.info >= 1 and len(locate.touched) == 1
    # the located triangle holds the point: the next event splits exactly that one
    nxt = tr[locate.step + 1]
    assert nxt.vertex == locate.vertex and nxt.removed == locate.touched
    for e in tr:
        assert e.step == tr.events.index(e)
        if e.kind == "legalize":
            assert e.info in (0, 1)
            # an illegal edge is flipped right away
            flipped = e.step + 1 < len(tr) and tr[e.step + 1].kind == "flip"
            assert flipped == (e.info == 1)


def test_dag_symbolic_vertices():
    tr = pydelaunay.trace(CASES["random"], algorithm="dag")
    start = tr[0]
    # the symbolic bounding triangle (p_-1, p_-3, p_-2) and the ghosts outside it
    assert (-2, -4, -3) in start.added
    assert len(start.added) == 4
    assert all(v < 0 for t in start.added for v in t)


def test_divide_conquer_edges():
    tr = pydelaunay.trace(CASES["random"], algorithm="divide-conquer")
    for e in tr:
        if e.kind == "merge-step":
            assert len(e.edges_added) == 1 and set(e.edges_added[0]) == set(e.edge)
        if e.kind == "delete-edge":
            assert len(e.edges_removed) == 1 and set(e.edges_removed[0]) == set(e.edge)
            assert e.added == ()


def test_errors():
    with pytest.raises(ValueError, match="too many to trace"):
        pydelaunay.trace(np.zeros((11, 2)), max_points=10)
    with pytest.raises(ValueError, match="algorithm must be one of"):
        pydelaunay.trace([[0, 0]], algorithm="quick")
    assert TRACE_LIMIT >= 1000


def test_log_growth_keeps_every_event(monkeypatch):
    # a log too small at first: the kernels ask for more rows and the run is repeated
    from pydelaunay.build import tracelog
    real = tracelog.new_log
    sizes = []

    def tiny(capacity):
        sizes.append(capacity)
        return real(8 if len(sizes) == 1 else capacity)
    monkeypatch.setattr(tracelog, "new_log", tiny)
    tr = pydelaunay.trace(CASES["random"], algorithm="bowyer-watson")
    assert len(sizes) == 2
    assert np.array_equal(tr.replay(), canon(tr.triangulation.triangles))


def test_animation_gif_and_frames(tmp_path):
    pytest.importorskip("matplotlib")
    from PIL import Image

    from pydelaunay.plot import animate_trace
    tr = pydelaunay.trace(CASES["random"][:15], algorithm="incremental")
    gif = tmp_path / "steps.gif"
    assert animate_trace(tr, gif, max_frames=5, fps=10) == 5
    with Image.open(gif) as im:
        assert im.n_frames == 5
    frames = tmp_path / "frames"
    n = animate_trace(tr, frames, every=10)
    # every tenth event and the last one
    assert n == len(range(9, len(tr), 10)) + (0 if (len(tr) - 1) % 10 == 9 else 1)
    assert sorted(p.name for p in frames.iterdir()) == [f"frame_{i:05d}.png"
                                                         for i in range(n)]
    with pytest.raises(ValueError, match="every"):
        animate_trace(tr, gif, every=0)


def test_cli_animate(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "sun.gif"
    rc = cli.main(["animate", str(SUNFLOWER), "--algorithm", "dag", "-o", str(out),
                   "--max-frames", "3"])
    assert rc == 0 and out.stat().st_size > 0
    assert "3 frames" in capsys.readouterr().out
    frames = tmp_path / "frames"
    rc = cli.main(["animate", str(SUNFLOWER), "-o", str(frames), "--every", "500", "-q"])
    assert rc == 0 and len(list(frames.glob("*.png"))) >= 2
    big = tmp_path / "big.npy"
    np.save(big, np.random.default_rng(0).random((TRACE_LIMIT + 1, 2)))
    rc = cli.main(["animate", str(big), "-o", str(tmp_path / "x.gif")])
    err = capsys.readouterr().err
    assert rc == 2 and "too many to trace" in err and err.count("\n") == 1
