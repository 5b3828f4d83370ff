"""The public objects: input validation, :class:`Triangulation` (``points.py``) and the
constrained :class:`Mesh` (``mesh.py``) that own the arrays."""
from .points import (ALGORITHMS, Triangulation, as_points, delaunay)  # noqa: F401
from .mesh import DomainWarning, Mesh, triangulate  # noqa: F401
from .points import _algorithm, _finish, _low_dimension, _merge_duplicates  # noqa: F401
from .trace import Event, Trace, trace  # noqa: F401

__all__ = ["Triangulation", "delaunay", "as_points", "ALGORITHMS", "Mesh", "triangulate",
           "DomainWarning", "trace", "Trace", "Event"]
