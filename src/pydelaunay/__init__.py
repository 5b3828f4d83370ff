"""pydelaunay: exact, fast 2D Delaunay triangulation.

>>> import pydelaunay
>>> tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> tri.check().triangles.shape
(2, 3)
"""
from . import plot as _plot
from .io import meshio_io as _meshio_io
from .io import shapely_out as _shapely_out
from .mesh.validate import CheckError
from .triangulation import DomainWarning, Mesh, Triangulation, delaunay, trace, triangulate
from .triangulation.derived import Voronoi
from .triangulation.interpolate import DTFE, LinearInterpolator, NaturalInterpolator
from .triangulation.quality import QualityReport, quality_report
from .triangulation.regular import PowerDiagram, RegularTriangulation, regular

# The drawing and file methods live in the plot and io layers, above the public objects
# (DESIGN.md's layering); the package root attaches them. plot.py imports matplotlib and
# io/meshio_io.py imports meshio only when they are used.
Triangulation.plot = _plot.plot_triangulation
Triangulation.to_svg = _plot.triangulation_svg
Triangulation.to_matplotlib = _plot.to_matplotlib
Triangulation.plot_field = _plot.plot_field
Triangulation.plot_graph = _plot.plot_graph
Triangulation.to_meshio = _meshio_io.to_meshio
Triangulation.write = _meshio_io.write
Triangulation.to_shapely = _shapely_out.to_shapely
Voronoi.plot = _plot.plot_voronoi
Voronoi.to_shapely = _shapely_out.cells_to_shapely
read = _meshio_io.read

__version__ = "0.1.0"
__all__ = ["delaunay", "triangulate", "Triangulation", "Mesh", "CheckError", "DomainWarning",
           "trace", "regular", "RegularTriangulation", "PowerDiagram", "LinearInterpolator",
           "NaturalInterpolator", "DTFE", "QualityReport", "quality_report", "Voronoi", "read",
           "__version__"]
