"""pydelaunay: exact, fast 2D Delaunay triangulation.

>>> import pydelaunay
>>> tri = pydelaunay.delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> tri.check().triangles.shape
(2, 3)
"""
from .mesh.validate import CheckError
from .triangulation import Triangulation, delaunay

__version__ = "0.1.0"
__all__ = ["delaunay", "Triangulation", "CheckError", "__version__"]
