"""Smoke test of the benchmark machinery (benchmarks/): input generators and one tiny bench run.

No timing is asserted: this only checks that bench.py still runs against the current API.
"""
import json
import os
import sys

import numpy as np
import pytest

BENCH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "benchmarks")
sys.path.insert(0, BENCH)

inputs = pytest.importorskip("inputs")
bench = pytest.importorskip("bench")


@pytest.mark.parametrize("kind", inputs.KINDS)
def test_inputs_shape_and_determinism(kind):
    a = inputs.make(kind, 1000)
    b = inputs.make(kind, 1000)
    assert a.dtype == np.float64 and a.ndim == 2 and a.shape[1] == 2
    assert a.flags.c_contiguous
    assert abs(len(a) - 1000) <= 2 * int(np.sqrt(1000)) + 1
    assert np.isfinite(a).all()
    np.testing.assert_array_equal(a, b)
    assert len(np.unique(a, axis=0)) == len(a)


def test_inputs_specifics():
    g = inputs.make("grid", 10_000)
    assert g.shape == (10_000, 2) and (g == np.round(g)).all()
    c = inputs.make("cocircular", 1000)
    np.testing.assert_allclose(np.hypot(c[:, 0], c[:, 1]), 1.0, rtol=0, atol=1e-15)
    assert not np.array_equal(inputs.make("uniform", 1000, seed=1), inputs.make("uniform", 1000))
    with pytest.raises(ValueError):
        inputs.make("spiral", 1000)


def test_bench_runs_without_peers(tmp_path, capsys):
    js, md = tmp_path / "r.json", tmp_path / "r.md"
    rc = bench.main(["--sizes", "1000", "--peers", "none", "--repeat", "2", "--no-memory",
                     "--no-jit", "--json", str(js), "--markdown", str(md)])
    assert rc == 0
    out = capsys.readouterr().out
    for kind in inputs.KINDS:
        assert kind in out
    result = json.loads(js.read_text())
    assert [r["kind"] for r in result["rows"]] == list(inputs.KINDS)
    for row in result["rows"]:
        assert len(row["times_s"]["ours"]) == 2
        assert row["triangles"]["ours"] > 0
        assert row["stats"]["flips"] is not None
    assert "| kind | n | ours (s) |" in md.read_text()


def test_sanity_flags_a_wrong_count():
    tris = np.array([[0, 1, 2], [1, 3, 2]])
    check, _, bad = bench.sanity("uniform", {"ours": 2, "triangle": 3},
                                 {"ours": tris, "triangle": None}, lambda *a, **k: None)
    assert bad and check == "MISMATCH"
    check, _, bad = bench.sanity("uniform", {"ours": 2, "triangle": 2},
                                 {"ours": tris, "triangle": tris[:, ::-1]}, lambda *a, **k: None)
    assert not bad and check == "ok"
    check, _, bad = bench.sanity("grid", {"ours": 2, "triangle": 3}, {}, lambda *a, **k: None)
    assert not bad and check == "note"
