"""meshio round trips (every format that needs no extra dependency), meshio's errors, and
shapely out."""
import builtins
import importlib.util

import numpy as np
import pytest

import pydelaunay
from pydelaunay.cli.demo import bracket
from pydelaunay.io import meshio_io, shapely_out
from pydelaunay.triangulation import Mesh, Triangulation

meshio = pytest.importorskip("meshio")

ALL = ("points", "triangles", "segments", "segment_markers", "vertex_markers",
       "vertex_attributes", "triangle_attributes")
POINT_DATA = ("points", "triangles", "segments", "vertex_markers", "vertex_attributes")
BARE = ("points", "triangles")
# suffix, meshio format (None: from the suffix), the Mesh arrays the format keeps
FORMATS = [
    (".vtu", None, ALL),
    (".vtk", None, ALL),
    (".msh", "gmsh22", ALL),
    (".msh", "gmsh", POINT_DATA),                       # Gmsh 4.1: tags are per entity
    (".mesh", "medit", ("points", "triangles", "segments", "segment_markers",
                        "vertex_markers", "triangle_attributes")),
    (".ply", None, POINT_DATA),
    (".inp", None, ("points", "triangles", "segments")),
    (".obj", None, BARE),
    (".off", None, BARE),
]


@pytest.fixture(scope="module")
def mesh():
    vertices, segments, markers, holes, regions = bracket()
    x, y = vertices.T
    ring = np.repeat([1, 2, 3], [12, 16, 4]).astype(np.int32)
    return pydelaunay.triangulate(vertices, segments, holes, regions, segment_markers=markers,
                                  vertex_markers=ring, vertex_attributes=np.c_[x + y, x * y])


def _same(a, b, names):
    for name in names:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize("suffix, file_format, kept", FORMATS,
                         ids=[f"{s}-{f}" for s, f, _ in FORMATS])
def test_round_trip(mesh, tmp_path, suffix, file_format, kept):
    path = tmp_path / f"bracket{suffix}"
    meshio_io.write(mesh, path, file_format=file_format)
    back = meshio_io.read(path, file_format=file_format)
    assert isinstance(back, Mesh)
    _same(mesh, back, kept)
    back.check()
    if "segments" not in kept:
        # the boundary (outer ring and the hole) comes back as segments with marker 1
        boundary = {frozenset(e) for e in mesh.boundary.tolist()}
        assert {frozenset(e) for e in back.segments.tolist()} == boundary
        assert np.all(back.segment_markers == 1)


def test_xdmf_round_trip(mesh, tmp_path):
    if importlib.util.find_spec("h5py") is None:
        pytest.skip("meshio's XDMF needs h5py, which is not installed")
    meshio_io.write(mesh, tmp_path / "bracket.xdmf")
    back = meshio_io.read(tmp_path / "bracket.xdmf")
    _same(mesh, back, ALL)
    back.check()


@pytest.mark.parametrize("suffix, file_format", [(".vtu", None), (".msh", "gmsh22"),
                                                 (".mesh", "medit"), (".obj", None)])
def test_plain_triangulation_comes_back_as_one(tmp_path, suffix, file_format):
    tri = pydelaunay.delaunay(np.random.default_rng(5).random((40, 2)))
    path = tmp_path / f"t{suffix}"
    meshio_io.write(tri, path, file_format=file_format)
    back = meshio_io.read(path, file_format=file_format)
    assert type(back) is Triangulation
    _same(tri, back, ("points", "triangles", "neighbors", "hull", "vertex_map"))
    back.check()


def test_to_meshio_layout(mesh):
    m = meshio_io.to_meshio(mesh)
    assert [b.type for b in m.cells] == ["triangle", "line"]
    assert m.points.shape == (mesh.points.shape[0], 3) and not m.points[:, 2].any()
    np.testing.assert_array_equal(m.cell_data["segment_markers"][1], mesh.segment_markers)
    np.testing.assert_array_equal(m.cell_data["triangle_attributes"][0],
                                  mesh.triangle_attributes)
    np.testing.assert_array_equal(m.point_data["vertex_attribute_1"],
                                  mesh.vertex_attributes[:, 1])


def test_neighbors_and_duplicates_rebuilt(tmp_path):
    # row 4 repeats row 0; the file names it in a triangle: read maps it to row 0
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 0]], float)
    m = meshio.Mesh(pts, [("triangle", np.array([[4, 1, 2], [0, 2, 3]]))])
    back = meshio_io.from_meshio(m)
    assert back.vertex_map.tolist() == [0, 1, 2, 3, 0]
    assert back.triangles.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert back.neighbors.tolist() == [[-1, 1, -1], [-1, -1, 0]]
    back.check()


def test_clockwise_triangles_turned():
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    back = meshio_io.from_arrays(pts, [[0, 2, 1], [0, 2, 3]])
    assert back.triangles.tolist() == [[0, 1, 2], [0, 2, 3]]
    back.check()


def test_errors(tmp_path):
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1]], float)
    quad = meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2]])),
                             ("quad", np.array([[0, 1, 2, 3]])),
                             ("tetra", np.array([[0, 1, 2, 4]] * 2))])
    with pytest.raises(ValueError, match=r"quad \(1 cells\), tetra \(2 cells\)"):
        meshio_io.from_meshio(quad)
    lifted = meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2]]))])
    with pytest.raises(ValueError, match="point 4 has z = 1.0"):
        meshio_io.from_meshio(lifted)
    flat = pts[:4]
    with pytest.raises(ValueError, match="no triangle cells"):
        meshio_io.from_meshio(meshio.Mesh(flat, [("line", np.array([[0, 1]]))]))
    with pytest.raises(ValueError, match=r"triangle 1 \[0, 1, 7\] refers to a point"):
        meshio_io.from_arrays(flat[:, :2], [[0, 1, 2], [0, 1, 7]])
    with pytest.raises(ValueError, match="triangle 0 .* degenerate"):
        meshio_io.from_arrays([[0, 0], [1, 1], [2, 2]], [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"triangle 0 \[0, 1, 2\] shares a directed edge"):
        meshio_io.from_arrays(flat[:, :2], [[0, 1, 2], [1, 2, 0]])
    with pytest.raises(ValueError, match="lines 0 and 2 are the same edge"):
        meshio_io.from_arrays(flat[:, :2], [[0, 1, 2], [0, 2, 3]], [[0, 1], [1, 2], [1, 0]])
    with pytest.raises(ValueError, match="dimension 1 has no triangles"):
        meshio_io.to_meshio(pydelaunay.delaunay([[0, 0], [1, 1], [2, 2]]))


def test_meshio_missing(monkeypatch, mesh):
    real = builtins.__import__

    def no_meshio(name, *args, **kwargs):
        if name == "meshio":
            raise ImportError("no meshio")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_meshio)
    with pytest.raises(ImportError, match=r"pip install 'pydelaunay\[meshio\]'"):
        meshio_io.to_meshio(mesh)
    with pytest.raises(ImportError, match=r"pip install 'pydelaunay\[meshio\]'"):
        meshio_io.read("anything.vtu")


def _ring_area(ring):
    x, y = np.asarray(ring, float).T
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def test_to_shapely(mesh):
    shapely = pytest.importorskip("shapely")
    vertices, segments, *_ = bracket()
    domain_area = _ring_area(vertices[:12]) - _ring_area(vertices[12:28])
    triangles = shapely_out.to_shapely(mesh)
    assert isinstance(triangles, shapely.MultiPolygon)
    assert len(triangles.geoms) == mesh.triangles.shape[0]
    assert triangles.area == pytest.approx(domain_area, rel=1e-12)
    domain = shapely_out.to_shapely(mesh, domain=True)
    assert isinstance(domain, shapely.Polygon) and len(domain.interiors) == 1
    assert domain.area == pytest.approx(domain_area, rel=1e-12)
    expected = shapely.Polygon(vertices[:12], [vertices[12:28]])
    assert domain.symmetric_difference(expected).area < 1e-12


def test_cells_to_shapely():
    shapely = pytest.importorskip("shapely")
    pts = np.random.default_rng(8).random((30, 2))
    pts = np.vstack([pts, pts[:2]])                       # two duplicates: empty cells
    vor = pydelaunay.delaunay(pts).voronoi(clip=(0, 0, 1, 1))
    cells = shapely_out.cells_to_shapely(vor)
    assert len(cells) == 32 and cells[30].is_empty and cells[31].is_empty
    assert sum(c.area for c in cells) == pytest.approx(1.0, rel=1e-12)
    assert all(c.covers(shapely.Point(p)) for c, p in zip(cells[:30], pts[:30]))
    with pytest.raises(ValueError, match="no cells"):
        shapely_out.cells_to_shapely(pydelaunay.delaunay(pts).voronoi())
