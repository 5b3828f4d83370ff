"""SVG output: parse it back and count what was drawn."""

import io
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pydelaunay.io import svg_string, write_svg

NS = "{http://www.w3.org/2000/svg}"


def parse(text):
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == NS + "svg"
    return root


def segments(root, cls):
    """The drawn segments of the path with class `cls`, as ((x0, y0), (x1, y1)) tuples."""
    paths = [p for p in root.iter(NS + "path") if p.get("class") == cls]
    if not paths:
        return []
    assert len(paths) == 1
    d = paths[0].get("d")
    found = re.findall(r"M([-\d.]+) ([-\d.]+)L([-\d.]+) ([-\d.]+)", d)
    assert "".join(f"M{a} {b}L{c} {e}" for a, b, c, e in found) == d
    return [((float(a), float(b)), (float(c), float(e))) for a, b, c, e in found]


def viewbox(root):
    x, y, w, h = map(float, root.get("viewBox").split())
    return x, y, w, h


def grid(k):
    """A (k+1) x (k+1) grid of points with two triangles per cell."""
    xs, ys = np.meshgrid(np.arange(k + 1.0), np.arange(k + 1.0))
    points = np.column_stack([xs.ravel(), ys.ravel()])
    tris = []
    for i in range(k):
        for j in range(k):
            a = i * (k + 1) + j
            tris += [[a, a + 1, a + k + 2], [a, a + k + 2, a + k + 1]]
    return points, np.array(tris, np.int32)


def test_each_undirected_edge_once():
    points, triangles = grid(4)
    root = parse(svg_string(points, triangles))
    drawn = segments(root, "triangle-edges")
    # Euler: a k x k grid split in triangles has 3k^2 + 2k edges
    assert len(drawn) == 3 * 16 + 8 == 56
    assert len({frozenset(s) for s in drawn}) == 56
    assert len(root.findall(f".//{NS}circle")) == 25


def test_viewbox_aspect_and_margin():
    points = np.array([[0, 0], [4, 0], [0, 1.0]])
    root = parse(svg_string(points, [[0, 1, 2]], width=400, margin=20))
    _, _, w, h = viewbox(root)
    assert w == 400
    assert h == pytest.approx(20 + 20 + 360 / 4)
    cx = [float(c.get("cx")) for c in root.iter(NS + "circle")]
    cy = [float(c.get("cy")) for c in root.iter(NS + "circle")]
    assert min(cx) == pytest.approx(20) and max(cx) == pytest.approx(380)
    assert min(cy) == pytest.approx(20) and max(cy) == pytest.approx(h - 20)


def test_y_is_flipped_so_up_is_up():
    points = np.array([[0, 0], [1, 0], [0, 1.0]])
    root = parse(svg_string(points, [[0, 1, 2]]))
    cy = [float(c.get("cy")) for c in root.iter(NS + "circle")]
    assert cy[2] < cy[0]  # the point with the larger y is nearer the top


def test_tall_drawing_is_centred_and_fits():
    points = np.array([[0, 0], [1, 0], [0, 10.0]])
    root = parse(svg_string(points, [[0, 1, 2]], width=500, margin=0))
    _, _, w, h = viewbox(root)
    assert (w, h) == (500, pytest.approx(500))
    cx = sorted(float(c.get("cx")) for c in root.iter(NS + "circle"))
    assert cx[0] == pytest.approx(225) and cx[-1] == pytest.approx(275)


def test_collinear_without_triangles_draws_edges_and_points():
    points = np.array([[0, 0], [1, 1], [2, 2.0], [3, 3]])
    edges = np.array([[0, 1], [1, 2], [2, 3]])
    root = parse(svg_string(points, np.empty((0, 3), int), edges))
    assert segments(root, "triangle-edges") == []
    assert len(segments(root, "edges")) == 3
    assert len(root.findall(f".//{NS}circle")) == 4


def test_degenerate_extents_and_extreme_coordinates():
    for points in ([[1e300, -1e300]], [[5e-324, 0], [0, 5e-324], [0, 0]],
                   [[-1.7e308, -1.7e308], [1.7e308, 1.7e308], [1.7e308, -1.7e308]]):
        points = np.array(points)
        tris = [[0, 1, 2]] if len(points) == 3 else []
        root = parse(svg_string(points, np.array(tris, int).reshape(-1, 3)))
        for c in root.iter(NS + "circle"):
            assert 0 <= float(c.get("cx")) <= 800 and 0 <= float(c.get("cy")) <= 800


def test_fill_and_many_points():
    points, triangles = grid(50)
    root = parse(svg_string(points, triangles, fill="#eeeeff"))
    faces = [p for p in root.iter(NS + "path") if p.get("class") == "faces"]
    assert len(faces) == 1 and faces[0].get("d").count("Z") == len(triangles)
    assert root.findall(f".//{NS}circle") == []  # 2601 points > max_points
    root = parse(svg_string(points, triangles, point_radius=1))
    assert len(root.findall(f".//{NS}circle")) == len(points)


def test_colours_are_escaped():
    root = parse(svg_string([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], stroke='"><script'))
    assert [p.get("stroke") for p in root.iter(NS + "path")] == ['"><script']


def test_write_svg_to_path_and_files(tmp_path):
    points, triangles = grid(1)
    write_svg(tmp_path / "m.svg", points, triangles)
    text = (tmp_path / "m.svg").read_text(encoding="utf-8")
    assert text == svg_string(points, triangles)
    buffer = io.StringIO()
    write_svg(buffer, points, triangles)
    assert buffer.getvalue() == text
    raw = io.BytesIO()
    write_svg(raw, points, triangles)
    assert raw.getvalue().decode("utf-8") == text


def test_svg_input_validation():
    with pytest.raises(ValueError, match="outside"):
        svg_string([[0, 0], [1, 0]], [[0, 1, 2]])
    with pytest.raises(ValueError, match="not finite"):
        svg_string([[0, 0], [np.nan, 0], [0, 1]], [[0, 1, 2]])
    with pytest.raises(ValueError, match="integer"):
        svg_string([[0, 0], [1, 0], [0, 1]], [[0.0, 1.0, 2.0]])
