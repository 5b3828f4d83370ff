"""File formats on plain numpy arrays: Triangle's .node/.ele/.neigh/.edge/.poly/.area, point
lists, GeoJSON and shapely polygons as planar straight-line graphs, SVG.

This layer sits above the construction layers and below the public objects: it imports numpy
only and works on ``points`` (float64, (n, 2)), ``triangles`` (int32, (m, 3)) and the like.
Every malformed file raises :class:`FormatError` (a ``ValueError``) whose message names the file
and the line at fault.
"""

from ._source import FormatError
from .area import AreaData, read_area, write_area
from .geojson_out import cells_to_geojson, mesh_to_geojson
from .geometry import (PolygonPSLG, pslg_from_geojson,
                       pslg_from_rings, pslg_from_shapely)
from .points import read_points
from .poly import PolyData, read_poly, write_poly
from .svg import svg_string, write_svg
from .triangle import (EdgeData, EleData, NeighData, NodeData, read_edge, read_ele, read_neigh,
                       read_node, write_edge, write_ele, write_neigh, write_node)

__all__ = [
    "FormatError",
    "NodeData", "EleData", "NeighData", "EdgeData",
    "read_node", "write_node", "read_ele", "write_ele",
    "read_neigh", "write_neigh", "read_edge", "write_edge",
    "AreaData", "read_area", "write_area",
    "PolyData", "read_poly", "write_poly",
    "PolygonPSLG", "pslg_from_rings", "pslg_from_geojson", "pslg_from_shapely",
    "mesh_to_geojson", "cells_to_geojson",
    "read_points",
    "svg_string", "write_svg",
]
