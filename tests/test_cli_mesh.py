"""``pydelaunay mesh`` and its restricted size expressions, run in-process; the files
written are read back and checked independently of the code that wrote them."""
import json
import math
import pathlib

import numpy as np
import pytest

from pydelaunay import cli
from pydelaunay.cli.expr import ExpressionError, compile_size
from pydelaunay.io import read_ele, read_node

ROOT = pathlib.Path(__file__).resolve().parents[1]
PLATE = ROOT / "examples" / "plate.poly"


def run(capsys, *argv):
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def read_mesh(prefix):
    node = read_node(f"{prefix}.node")
    ele = read_ele(f"{prefix}.ele")
    return node.points, ele.triangles


def angles_and_areas(points, triangles):
    p = points[triangles]
    area = 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                  (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    small = np.full(p.shape[0], 180.0)
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        v = p[:, (k + 2) % 3] - p[:, k]
        cos = np.einsum("ij,ij->i", u, v) / (np.hypot(*u.T) * np.hypot(*v.T))
        small = np.minimum(small, np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return small, area


def test_mesh_writes_a_quality_mesh(tmp_path, capsys):
    rc, out, err = run(capsys, "mesh", PLATE, "--min-angle", "30", "--max-area", "0.5",
                       "-o", tmp_path / "plate", "--check", "--json")
    assert rc == 0, err
    summary = json.loads(out)
    assert summary["check"] == "passed"
    pts, tri = read_mesh(tmp_path / "plate")
    small, area = angles_and_areas(pts, tri)
    assert small.min() >= 30 - 1e-9
    assert area.max() <= 0.5
    assert area.min() > 0
    assert summary["triangles"] == tri.shape[0]


def test_mesh_with_a_size_expression(tmp_path, capsys):
    expr = "0.05 + 0.2*hypot(x, y)"
    rc, out, err = run(capsys, "mesh", PLATE, "--size", expr, "-o", tmp_path / "g", "-q")
    assert rc == 0, err
    assert out == ""
    pts, tri = read_mesh(tmp_path / "g")
    _, area = angles_and_areas(pts, tri)
    c = pts[tri].mean(axis=1)
    want = math.sqrt(3) / 4 * (0.05 + 0.2 * np.hypot(c[:, 0], c[:, 1])) ** 2
    assert np.all(area <= want * (1 + 1e-12))


def test_mesh_refuses_code_in_size(tmp_path, capsys):
    rc, out, err = run(capsys, "mesh", PLATE, "--size", "__import__('os').getcwd()",
                       "-o", tmp_path / "x")
    assert rc == 2
    assert "calling \"__import__('os').getcwd\" is not allowed" in err
    assert not (tmp_path / "x.node").exists()


def test_mesh_refuses_point_files(tmp_path, capsys):
    rc, out, err = run(capsys, "mesh", ROOT / "examples" / "sunflower.node", "-o", tmp_path / "s")
    assert rc == 2
    assert "takes a domain" in err


def test_triangulate_rejects_refinement_for_points(capsys):
    rc, out, err = run(capsys, "triangulate", ROOT / "examples" / "sunflower.node",
                       "--min-angle", "20")
    assert rc == 2
    assert "refine a domain" in err


@pytest.mark.parametrize("text, x, y, want", [
    ("0.1", 3.0, 4.0, 0.1),
    ("hypot(x, y)", 3.0, 4.0, 5.0),
    ("x**2 + -y", 3.0, 4.0, 5.0),
    ("where(x < 1, 0.5, 2*pi)", 3.0, 0.0, 2 * math.pi),
    ("max(x, y) // 2 % 3", 7.0, 1.0, 0.0),
    ("clip(x, 0, 1) + e", 5.0, 0.0, 1.0 + math.e),
])
def test_expressions_evaluate(text, x, y, want):
    f = compile_size(text)
    got = f(np.array([x]), np.array([y]))
    assert got.shape == (1,)
    assert got[0] == pytest.approx(want)


@pytest.mark.parametrize("text, fragment", [
    ("__import__('os')", "not an allowed function"),
    ("x.real", "Attribute is not allowed"),
    ("(lambda: 1)()", "calling 'lambda: 1' is not allowed"),
    ("z + 1", "unknown name 'z'"),
    ("'a'", "is not a number"),
    ("x < 1", "comparison is allowed only"),
    ("sqrt(x, y)", "takes 1 argument"),
    ("hypot(x, y=1)", "keyword arguments"),
    ("x[0]", "Subscript is not allowed"),
    ("1 +", "syntax error"),
    ("", "empty"),
    ("x and y", "BoolOp is not allowed"),
])
def test_expressions_refused(text, fragment):
    with pytest.raises(ExpressionError, match=None) as info:
        compile_size(text)
    assert fragment in str(info.value)


def test_refinement_reports_progress(monkeypatch):
    import pydelaunay as pd
    from pydelaunay.refine import ruppert
    monkeypatch.setattr(ruppert, "PROGRESS_CHUNK", 500)
    seen = []
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    m = pd.triangulate(sq, [[0, 1], [1, 2], [2, 3], [3, 0]], max_area=1e-4,
                       progress=seen.append)
    m.check()
    added = m.points.shape[0] - 4
    assert len(seen) >= added // 500
    counts = [s["vertices"] for s in seen]
    assert counts == sorted(counts) and counts[-1] == added
    # the estimate from the area bound is within a factor 2 of what was added
    assert added / 2 < seen[0]["expected"] < 2 * added


def test_progress_bar_line(capsys):
    from pydelaunay.cli._common import Reporter
    rep = Reporter(quiet=False)
    rep.t0 -= 10
    rep.progress({"vertices": 500, "round": 1, "expected": 1000})
    err = capsys.readouterr().err
    assert "[###############...............]  50% 500 of ~1,000 vertices (round 1)" in err
    quiet = Reporter(quiet=True)
    quiet.t0 -= 10
    quiet.progress({"vertices": 5, "round": 1, "expected": 10})
    assert capsys.readouterr().err == ""


def test_mesh_workers(tmp_path, capsys, monkeypatch):
    from pydelaunay.refine import parts
    monkeypatch.setattr(parts, "PARTS_MIN", 500)     # so that the job is refined in parts
    got = []
    for w in ("1", "2"):
        rc, out, err = run(capsys, "mesh", PLATE, "--min-angle", "30", "--max-area", "0.02",
                           "--workers", w, "-o", tmp_path / f"plate{w}", "--json")
        assert rc == 0, err
        assert json.loads(out)["stats"]["refine_parts"] == 1
        got.append(read_mesh(tmp_path / f"plate{w}"))
    assert np.array_equal(got[0][0], got[1][0]) and np.array_equal(got[0][1], got[1][1])
    rc, out, err = run(capsys, "mesh", PLATE, "--max-area", "0.5", "--workers", "0")
    assert rc != 0 and "workers" in err
