"""The command line, run in-process through ``pydelaunay.cli.main`` (plus one subprocess test).

Every test reads the files back with :mod:`pydelaunay.io` and compares them with
``pydelaunay.delaunay`` on the same input, so a CLI that wrote the wrong thing fails.
"""
import json
import pathlib
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import pydelaunay
from pydelaunay import cli
from pydelaunay.io import (FormatError, read_edge, read_ele, read_neigh, read_node, read_points,
                           write_node)

ROOT = pathlib.Path(__file__).resolve().parents[1]
SUNFLOWER = ROOT / "examples" / "sunflower.node"
GRID = ROOT / "examples" / "grid_with_duplicates.csv"
TIMING = re.compile(r"^\[\s*\d+\.\d\d s\] (.+) \(\d+\.\d\d s\)$")


def run(capsys, *argv):
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def assert_one_line_error(err, *fragments):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("pydelaunay: error: "), err
    assert "Traceback" not in err
    for f in fragments:
        assert f in lines[0], (f, lines[0])
    return lines[0]


# --- output files --------------------------------------------------------------------------

def test_files_read_back_to_the_same_triangulation(tmp_path, capsys):
    rc, out, err = run(capsys, "triangulate", SUNFLOWER, "-o", tmp_path / "out" / "sun")
    assert rc == 0
    assert err == ""                       # 400 points: no timing lines
    tri = pydelaunay.delaunay(read_points(SUNFLOWER))
    prefix = tmp_path / "out" / "sun"
    node = read_node(f"{prefix}.node")
    np.testing.assert_array_equal(node.points, tri.points)
    ele = read_ele(f"{prefix}.ele", num_points=len(node.points), first_index=0)
    np.testing.assert_array_equal(ele.triangles, tri.triangles)
    neigh = read_neigh(f"{prefix}.neigh", first_index=0)
    np.testing.assert_array_equal(neigh.neighbors, tri.neighbors)
    assert not pathlib.Path(f"{prefix}.edge").exists()
    assert f"{tri.triangles.shape[0]:,} triangles" in out
    assert f"wrote {prefix}.ele" in out.splitlines()


def test_one_based_files_read_back(tmp_path, capsys):
    prefix = tmp_path / "grid"
    rc, out, _ = run(capsys, "triangulate", GRID, "-o", prefix, "--one-based", "--edges")
    assert rc == 0
    tri = pydelaunay.delaunay(read_points(GRID))
    for suffix in (".node", ".ele", ".neigh", ".edge"):
        lines = pathlib.Path(f"{prefix}{suffix}").read_text().splitlines()
        assert lines[1].split()[0] == "1", (suffix, lines[:2])   # numbering starts at 1
    node = read_node(f"{prefix}.node")
    assert node.first_index == 1
    np.testing.assert_array_equal(node.points, tri.points)
    ele = read_ele(f"{prefix}.ele", num_points=len(node.points), first_index=1)
    np.testing.assert_array_equal(ele.triangles, tri.triangles)
    np.testing.assert_array_equal(read_neigh(f"{prefix}.neigh", first_index=1).neighbors,
                                  tri.neighbors)
    np.testing.assert_array_equal(read_edge(f"{prefix}.edge", first_index=1).edges, tri.edges)


def test_edges_flag_writes_edge_file(tmp_path, capsys):
    rc, _, _ = run(capsys, "triangulate", SUNFLOWER, "-o", tmp_path / "s", "--edges")
    assert rc == 0
    tri = pydelaunay.delaunay(read_points(SUNFLOWER))
    edges = read_edge(tmp_path / "s.edge", num_points=400, first_index=0).edges
    np.testing.assert_array_equal(edges, tri.edges)
    assert edges.shape[0] == 3 * 400 - tri.hull.size - 3          # Euler


def test_collinear_input_writes_edge_chain_and_no_ele(tmp_path, capsys):
    src = tmp_path / "line.txt"
    src.write_text("3 3\n0 0\n1 1\n4 4\n2 2\n1 1\n")
    rc, out, _ = run(capsys, "triangulate", src, "-o", tmp_path / "line")
    assert rc == 0
    assert not (tmp_path / "line.ele").exists()
    assert not (tmp_path / "line.neigh").exists()
    edges = read_edge(tmp_path / "line.edge", num_points=6, first_index=0).edges
    # the chain along the line, in order: (0,0) (1,1) (2,2) (3,3) (4,4); row 5 duplicates row 2
    assert edges.tolist() == [[1, 2], [2, 4], [4, 0], [0, 3]]
    assert "dimension 1" in out and "1 duplicate points merged" in out


def test_node_attributes_and_markers_are_kept(tmp_path, capsys):
    rng = np.random.default_rng(7)
    pts = rng.random((30, 2))
    attrs = np.c_[np.arange(30) * 0.5, rng.random(30)]
    markers = (np.arange(30) % 3).astype(np.int32)
    src = tmp_path / "attr.node"
    write_node(src, pts, attrs, markers, first_index=1)
    rc, _, _ = run(capsys, "triangulate", src, "-o", tmp_path / "res")
    assert rc == 0
    back = read_node(tmp_path / "res.node")
    np.testing.assert_array_equal(back.points, pts)
    np.testing.assert_array_equal(back.attributes, attrs)
    np.testing.assert_array_equal(back.markers, markers)
    ele = read_ele(tmp_path / "res.ele", num_points=30, first_index=back.first_index)
    np.testing.assert_array_equal(ele.triangles, pydelaunay.delaunay(pts).triangles)


def test_sunflower_boundary_markers_are_kept(tmp_path, capsys):
    run(capsys, "triangulate", SUNFLOWER, "-o", tmp_path / "s")
    src, out = read_node(SUNFLOWER), read_node(tmp_path / "s.node")
    assert out.markers is not None and out.markers.sum() > 0
    np.testing.assert_array_equal(out.markers, src.markers)


def test_output_directory_uses_input_stem(tmp_path, capsys):
    rc, _, _ = run(capsys, "triangulate", GRID, "-o", f"{tmp_path}/meshes/")
    assert rc == 0
    assert sorted(p.name for p in (tmp_path / "meshes").iterdir()) == [
        "grid_with_duplicates.ele", "grid_with_duplicates.neigh", "grid_with_duplicates.node"]


def test_refuses_to_overwrite_the_input(tmp_path, capsys):
    src = tmp_path / "sunflower.node"
    shutil.copy(SUNFLOWER, src)
    before = src.read_bytes()
    rc, _, err = run(capsys, "triangulate", src, "-o", tmp_path / "sunflower")
    assert rc == 2
    assert_one_line_error(err, "overwrite", str(src))
    assert src.read_bytes() == before
    assert not (tmp_path / "sunflower.ele").exists()


# --- check, json, plots ----------------------------------------------------------------------

def test_check_passes(capsys):
    rc, out, err = run(capsys, "triangulate", SUNFLOWER, "--check")
    assert rc == 0
    assert "check passed" in out
    assert err == ""


def test_check_failure_exits_1_with_message(capsys, monkeypatch):
    def broken(self, level="delaunay"):
        raise pydelaunay.CheckError("check failed: triangle 3 is not Delaunay")
    monkeypatch.setattr(pydelaunay.Triangulation, "check", broken)
    rc, out, err = run(capsys, "triangulate", SUNFLOWER, "--check")
    assert rc == 1
    assert "CHECK FAILED" in out
    assert "triangle 3 is not Delaunay" in err


def documented_json_keys(pslg=False):
    text = cli.EPILOG.split("--json keys:")[1].split("exit codes:")[0]
    base, extra = text.split("for .poly/GeoJSON also")
    keys = set(re.findall(r"[a-z_]+", base.replace("(with --check)", "")))
    if pslg:
        keys |= set(re.findall(r"[a-z_]+", extra))
    return keys


def test_poly_input_gives_a_constrained_mesh(tmp_path, capsys):
    poly = pathlib.Path(__file__).parent.parent / "examples" / "plate.poly"
    rc, out, err = run(capsys, "triangulate", poly, "--json", "--check", "-o", tmp_path / "p")
    assert rc == 0, err
    summary = json.loads(out)
    assert set(summary) == documented_json_keys(pslg=True)
    assert summary["check"] == "passed" and summary["holes"] == 2
    from pydelaunay.io import read_poly
    src = read_poly(poly)
    mesh = pydelaunay.triangulate(src).check()
    assert summary["triangles"] == mesh.triangles.shape[0]
    written = read_poly(tmp_path / "p.poly")
    assert written.segments.shape[0] == summary["subsegments"] == mesh.segments.shape[0]
    assert np.array_equal(written.vertices, mesh.points)
    ele = pydelaunay.io.read_ele(tmp_path / "p.ele")
    assert np.array_equal(ele.triangles, mesh.triangles)
    assert np.array_equal(ele.attributes[:, 0], mesh.triangle_attributes)


def test_geojson_input_is_filled_even_odd(tmp_path, capsys):
    lakes = pathlib.Path(__file__).parent.parent / "examples" / "lakes.geojson"
    rc, out, err = run(capsys, "triangulate", lakes, "--json", "--check")
    assert rc == 0, err
    summary = json.loads(out)
    mesh = pydelaunay.triangulate(pydelaunay.io.pslg_from_geojson(lakes)).check()
    assert summary["triangles"] == mesh.triangles.shape[0]
    p = mesh.points[mesh.triangles]
    area = np.sum((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                  - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])) / 2
    assert area == pytest.approx(100 - 36 + 4 - 1)


def test_json_summary(tmp_path, capsys):
    rc, out, err = run(capsys, "triangulate", GRID, "--json", "--check", "-o", tmp_path / "g")
    assert rc == 0
    summary = json.loads(out)                    # stdout holds only the JSON
    assert set(summary) == documented_json_keys()
    # 12 x 8 grid plus 6 duplicates; every boundary point is a hull vertex
    assert summary["points"] == 102 and summary["duplicates"] == 6
    assert summary["vertices"] == 96 and summary["hull"] == 36
    assert summary["triangles"] == 2 * 96 - 36 - 2
    assert summary["edges"] == 3 * 96 - 36 - 3
    assert summary["dimension"] == 2 and summary["check"] == "passed"
    assert summary["written"] == [f"{tmp_path / 'g'}{s}" for s in (".node", ".ele", ".neigh")]
    assert summary["stats"]["duplicates"] == 6
    assert summary["input"] == str(GRID)


def test_plot_svg(tmp_path, capsys):
    svg = tmp_path / "pics" / "mesh.svg"
    rc, out, _ = run(capsys, "triangulate", SUNFLOWER, "--plot", svg)
    assert rc == 0
    root = ET.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert f"wrote {svg}" in out
    tri = pydelaunay.delaunay(read_points(SUNFLOWER))
    drawn = {p.get("class"): p.get("d") for p in root.iter("{http://www.w3.org/2000/svg}path")}
    assert drawn["triangle-edges"].count("M") == tri.edges.shape[0]


def test_plot_png(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png = tmp_path / "mesh.png"
    rc, _, _ = run(capsys, "triangulate", GRID, "--plot", png, "-q")
    assert rc == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_png_without_matplotlib_fails_before_work(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    rc, out, err = run(capsys, "triangulate", GRID, "--plot", tmp_path / "m.png",
                       "-o", tmp_path / "g")
    assert rc == 2
    assert_one_line_error(err, "pip install 'pydelaunay[plot]'")
    assert out == ""
    assert not (tmp_path / "g.node").exists()


# --- errors ------------------------------------------------------------------------------------

def bad_node(tmp_path):
    p = tmp_path / "bad.node"
    p.write_text("3 2 0 0\n0 0 0\n1 1 zero\n2 0 1\n")
    return p, ("bad.node", "line 3")


def nan_node(tmp_path):
    p = tmp_path / "nan.node"
    p.write_text("# comment\n3 2 0 0\n0 0 0\n1 1 0\n2 nan 1\n")
    return p, ("nan.node", "line 5")


def nan_npy(tmp_path):
    p = tmp_path / "nan.npy"
    np.save(p, np.array([[0.0, 0.0], [1.0, 0.0], [0.0, np.nan]]))
    return p, ("nan.npy", "row 2")


def missing(tmp_path):
    return tmp_path / "nothere.csv", ("nothere.csv", "No such file")


def directory(tmp_path):
    return tmp_path, (str(tmp_path), "directory")


@pytest.mark.parametrize("make", [bad_node, nan_node, nan_npy, missing, directory])
def test_bad_input_one_line_error(tmp_path, capsys, make):
    path, fragments = make(tmp_path)
    rc, out, err = run(capsys, "triangulate", path, "-o", tmp_path / "out")
    assert rc == 2
    assert out == ""
    assert_one_line_error(err, *fragments)
    assert not (tmp_path / "out.node").exists()


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_reraises(tmp_path, where):
    path, _ = bad_node(tmp_path)
    argv = ["triangulate", str(path)]
    argv = ["--debug"] + argv if where == "before" else argv + ["--debug"]
    with pytest.raises(FormatError, match="line 3"):
        cli.main(argv)


def test_no_command_prints_help_and_returns_2(capsys):
    rc, out, err = run(capsys)
    assert rc == 2
    assert "usage: pydelaunay" in out + err
    assert "triangulate" in out + err


def test_version(capsys):
    rc, out, _ = run(capsys, "--version")
    assert rc == 0
    assert out.strip() == f"pydelaunay {pydelaunay.__version__}"


@pytest.mark.parametrize("argv, fragment", [
    (["--edges"], "--edges only affects the output files: add -o PREFIX"),
    (["--one-based", "--edges"], "--edges and --one-based only affect"),
    (["--plot", "mesh.txt"], "'.txt' is not a drawing format; use .svg"),
    (["--plot", "mesh"], "no suffix is not a drawing format"),
])
def test_bad_option_combinations(capsys, argv, fragment):
    rc, out, err = run(capsys, "triangulate", GRID, *argv)
    assert rc == 2
    assert out == ""
    assert_one_line_error(err, fragment)


def test_unknown_option_is_argparse_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["triangulate", str(GRID), "--edgez"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --edgez" in capsys.readouterr().err


def test_help_has_examples_that_exist(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["triangulate", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "examples:" in out and "exit codes:" in out
    commands = [line.strip() for line in out.splitlines()
                if line.strip().startswith("pydelaunay triangulate ")]
    assert len(commands) >= 3
    for name in re.findall(r"examples/[\w.]+", out):
        assert (ROOT / name).is_file(), name
    # every option the examples use exists
    options = {a for c in commands for a in c.split() if a.startswith("-")}
    usage = out.split("\n\n")[0]
    known = set(re.findall(r"\[(-[-\w]+)", usage)) | {"--output", "--quiet"}
    assert options <= known, options - known


# --- progress on large inputs ------------------------------------------------------------------

@pytest.fixture(scope="module")
def big_npy(tmp_path_factory):
    path = tmp_path_factory.mktemp("big") / "big.npy"
    np.save(path, np.random.default_rng(1).random((cli.PROGRESS_POINTS, 2)))
    return path


def test_progress_lines_for_large_input(big_npy, capsys):
    rc, out, err = run(capsys, "triangulate", big_npy, "--check")
    assert rc == 0
    stages = [TIMING.match(line) for line in err.splitlines()]
    assert all(stages), err
    stages = [m.group(1) for m in stages]
    assert len(stages) == 3, err          # read, triangulate, check
    assert stages[0] == f"read 100,000 points from {big_npy}"
    assert stages[1].startswith("triangulated: ") and stages[1].endswith(" triangles")
    assert stages[2] == "check passed"
    assert "100,000 vertices" in out


def test_quiet_silences_progress(big_npy, capsys):
    rc, out, err = run(capsys, "triangulate", big_npy, "-q")
    assert rc == 0
    assert out == "" and err == ""


# --- as a program --------------------------------------------------------------------------------

def test_subprocess_help_and_console_script():
    commands = [[sys.executable, "-m", "pydelaunay", "--help"]]
    script = shutil.which("pydelaunay")
    if script:
        commands.append([script, "--help"])
    for command in commands:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.startswith("usage: pydelaunay")
        assert "examples:" in proc.stdout and proc.stderr == ""


def test_poly_input_refined(tmp_path, capsys):
    poly = pathlib.Path(__file__).parent.parent / "examples" / "plate.poly"
    rc, out, err = run(capsys, "triangulate", poly, "--min-angle", "30", "--max-area", "0.5",
                       "--json", "--check", "-o", tmp_path / "q")
    assert rc == 0, err
    summary = json.loads(out)
    from pydelaunay.io import read_poly
    mesh = pydelaunay.triangulate(read_poly(poly), min_angle=30, max_area=0.5).check()
    assert summary["triangles"] == mesh.triangles.shape[0]
    assert summary["triangles"] > pydelaunay.triangulate(read_poly(poly)).triangles.shape[0]
    rc, out, err = run(capsys, "triangulate", poly.with_suffix(".poly").parent /
                       "sunflower.node", "--min-angle", "30")
    assert rc != 0 and "give a .poly" in err
