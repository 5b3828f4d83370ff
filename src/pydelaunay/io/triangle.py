"""Triangle's file formats: .node, .ele, .neigh and .edge (Shewchuk, *Triangle*, "File formats").

Each file is a header line of non-negative integers and then one numbered row per item; ``#``
starts a comment anywhere and blank lines are skipped. Numbering starts at 0 or 1 and is
consecutive; an .ele, .neigh or .edge file refers to vertices with the numbering of its .node file.

Readers return plain numpy arrays with indices converted to 0-based, wrapped in a NamedTuple that
remembers the file's ``first_index`` so that it can be written back the same way. As Triangle does,
missing trailing header fields take their defaults (dimension 2, no attributes, no markers, three
nodes per triangle). Unlike Triangle, rows beyond the header's count are an error, not ignored.
"""

from __future__ import annotations

from typing import NamedTuple, Optional

import numpy as np

from ._source import FormatError, first_content_line, parse_header, read_text
from ._table import ATTR, COORD, INDEX, MARKER, NEIGHBOR, VERTEX, Layout, read_rows
from ._write import (as_float_table, as_int_table, as_markers, check_first_index, write_rows)

__all__ = ["NodeData", "EleData", "NeighData", "EdgeData", "read_node", "write_node",
           "read_ele", "write_ele", "read_neigh", "write_neigh", "read_edge", "write_edge"]


class NodeData(NamedTuple):
    """The contents of a .node file.

    Attributes
    ----------
    points : ndarray of float64, shape (n, 2), C-contiguous
    attributes : ndarray of float64, shape (n, k)
        ``k`` may be 0.
    markers : ndarray of int32, shape (n,), or None
        None when the header declares no markers.
    first_index : int
        0 or 1, the number of the file's first vertex.
    """

    points: np.ndarray
    attributes: np.ndarray
    markers: Optional[np.ndarray]
    first_index: int


class EleData(NamedTuple):
    """The contents of an .ele file.

    Attributes
    ----------
    triangles : ndarray of int32, shape (m, 3) or (m, 6)
        0-based vertex indices (six per triangle for quadratic elements: corners, then the
        midpoints of the edges opposite them, in Triangle's order).
    attributes : ndarray of float64, shape (m, k)
    first_index : int
        The numbering base the file used (0 or 1).
    """

    triangles: np.ndarray
    attributes: np.ndarray
    first_index: int


class NeighData(NamedTuple):
    """The contents of a .neigh file.

    Attributes
    ----------
    neighbors : ndarray of int32, shape (m, 3)
        0-based triangle indices, -1 where there is no neighbour.
    first_index : int
    """

    neighbors: np.ndarray
    first_index: int


class EdgeData(NamedTuple):
    """The contents of an .edge file.

    Attributes
    ----------
    edges : ndarray of int32, shape (k, 2)
        0-based vertex indices.
    markers : ndarray of int32, shape (k,), or None
    first_index : int
    """

    edges: np.ndarray
    markers: Optional[np.ndarray]
    first_index: int


def _open(path, header_fields):
    """Read a file and parse its header; return name, text, header values and positions."""
    name, text = read_text(path)
    tokens, line_no, end = first_content_line(text)
    if not tokens:
        raise FormatError("missing header: the file is empty or holds only comments", name,
                          line_no)
    return name, text, parse_header(tokens, header_fields, name, line_no), line_no, end


def _base_args(first_index, num_points):
    if first_index is not None:
        check_first_index(first_index)
    if num_points is not None and (int(num_points) != num_points or num_points < 0):
        raise ValueError(f"num_points must be a non-negative integer, got {num_points!r}")
    return {"base": first_index, "num_refs": num_points,
            "base_source": f"the node file (first_index={first_index})"}


def read_node(path) -> NodeData:
    """Read a Triangle .node file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    NodeData
        ``(points, attributes, markers, first_index)``.

    Raises
    ------
    FormatError
        If the file breaks the format; the message names the file and line. Coordinates must be
        finite numbers; attributes may be any number, NaN included.
    OSError
        If the file cannot be opened.
    """
    name, text, header, line_no, end = _open(
        path, [("#vertices", None), ("dimension", 2), ("#attributes", 0), ("#markers", 0)])
    count, dim, nattr, nmark = header
    if dim != 2:
        raise FormatError(f"header: dimension must be 2, found {dim}", name, line_no)
    if nmark not in (0, 1):
        raise FormatError(f"header: #markers must be 0 or 1, found {nmark}", name, line_no)
    groups = ((INDEX, "index", 1), (COORD, "x", 1), (COORD, "y", 1),
              (ATTR, "attribute", nattr), (MARKER, "marker", nmark))
    layout = Layout(name, "vertex", "vertices", groups, count, line_no)
    ints, floats, base = read_rows(layout, text, end, line_no + 1)
    points = np.ascontiguousarray(floats[:, :2])
    attributes = np.ascontiguousarray(floats[:, 2:])
    markers = ints[:, 1].astype(np.int32) if nmark else None
    return NodeData(points, attributes, markers, base)


def write_node(path, points, attributes=None, markers=None, first_index: int = 0) -> None:
    """Write a Triangle .node file, with every coordinate exact.

    Parameters
    ----------
    path : str or os.PathLike
    points : array_like, shape (n, 2)
        Finite coordinates.
    attributes : array_like, shape (n, k), optional
    markers : array_like of int, shape (n,), optional
    first_index : {0, 1}
        The number of the first vertex.

    Notes
    -----
    Floats are written as the shortest decimal that reads back to the same double, so
    ``read_node(path).points`` equals `points` bit for bit.
    """
    first_index = check_first_index(first_index)
    points = as_float_table(points, "points", columns=2)
    n = points.shape[0]
    attributes = (np.empty((n, 0)) if attributes is None
                  else as_float_table(attributes, "attributes", rows=n, finite=False))
    columns = [("f", points[:, 0]), ("f", points[:, 1])]
    columns += [("f", attributes[:, k]) for k in range(attributes.shape[1])]
    if markers is not None:
        columns.append(("i", as_markers(markers, n)))
    header = (n, 2, attributes.shape[1], int(markers is not None))
    write_rows(path, header, columns, first_index)


def read_ele(path, num_points: int | None = None, first_index: int | None = None) -> EleData:
    """Read a Triangle .ele file.

    Parameters
    ----------
    path : str or os.PathLike
    num_points : int, optional
        The number of vertices in the matching .node file; vertex numbers beyond it are errors.
    first_index : {0, 1}, optional
        The .node file's first index. When given, the triangles must be numbered from it too and
        vertex numbers below it are errors; when omitted, the file's own first triangle number
        (0 or 1) is taken as the base for everything.

    Returns
    -------
    EleData
        ``(triangles, attributes, first_index)``, triangles 0-based int32 of shape (m, 3) or
        (m, 6).

    Raises
    ------
    FormatError
        On any departure from the format, on a vertex number outside the node file's range and on
        numbering that does not fit the node file's base (a 0- vs 1-based mixup).
    """
    args = _base_args(first_index, num_points)
    name, text, header, line_no, end = _open(
        path, [("#triangles", None), ("nodes per triangle", 3), ("#attributes", 0)])
    count, corners, nattr = header
    if corners not in (3, 6):
        raise FormatError(f"header: nodes per triangle must be 3 or 6, found {corners}", name,
                          line_no)
    groups = ((INDEX, "index", 1), (VERTEX, "vertex", corners), (ATTR, "attribute", nattr))
    layout = Layout(name, "triangle", "triangles", groups, count, line_no, **args)
    ints, floats, base = read_rows(layout, text, end, line_no + 1)
    triangles = (ints[:, 1:] - base).astype(np.int32)
    return EleData(triangles, np.ascontiguousarray(floats), base)


def write_ele(path, triangles, attributes=None, first_index: int = 0) -> None:
    """Write a Triangle .ele file.

    Parameters
    ----------
    path : str or os.PathLike
    triangles : array_like of int, shape (m, 3) or (m, 6)
        0-based vertex indices; `first_index` is added on output.
    attributes : array_like, shape (m, k), optional
    first_index : {0, 1}
        The numbering base of the file (use the .node file's).
    """
    first_index = check_first_index(first_index)
    triangles = as_int_table(triangles, "triangles", (3, 6), high=2**31 - 1)
    m = triangles.shape[0]
    attributes = (np.empty((m, 0)) if attributes is None
                  else as_float_table(attributes, "attributes", rows=m, finite=False))
    columns = [("i", triangles[:, k] + first_index) for k in range(triangles.shape[1])]
    columns += [("f", attributes[:, k]) for k in range(attributes.shape[1])]
    write_rows(path, (m, triangles.shape[1], attributes.shape[1]), columns, first_index)


def read_neigh(path, first_index: int | None = None) -> NeighData:
    """Read a Triangle .neigh file.

    Parameters
    ----------
    path : str or os.PathLike
    first_index : {0, 1}, optional
        The required numbering base; by default the file's first triangle number decides.

    Returns
    -------
    NeighData
        ``(neighbors, first_index)``, neighbors 0-based int32 (m, 3) with -1 for none.
    """
    args = _base_args(first_index, None)
    name, text, header, line_no, end = _open(
        path, [("#triangles", None), ("neighbors per triangle", 3)])
    count, per = header
    if per != 3:
        raise FormatError(f"header: neighbors per triangle must be 3, found {per}", name, line_no)
    groups = ((INDEX, "index", 1), (NEIGHBOR, "neighbor", 3))
    layout = Layout(name, "triangle", "triangles", groups, count, line_no,
                    base=args["base"], base_source=args["base_source"])
    ints, _, base = read_rows(layout, text, end, line_no + 1)
    neighbors = ints[:, 1:]
    neighbors = np.where(neighbors == -1, -1, neighbors - base).astype(np.int32)
    return NeighData(neighbors, base)


def write_neigh(path, neighbors, first_index: int = 0) -> None:
    """Write a Triangle .neigh file.

    Parameters
    ----------
    path : str or os.PathLike
    neighbors : array_like of int, shape (m, 3)
        0-based triangle indices, -1 for no neighbour (written as -1 whatever the base, as
        Triangle does).
    first_index : {0, 1}
    """
    first_index = check_first_index(first_index)
    neighbors = as_int_table(neighbors, "neighbors", (3,), low=-1)
    m = neighbors.shape[0]
    if neighbors.size and neighbors.max() >= m:
        row, col = np.argwhere(neighbors >= m)[0]
        raise ValueError(f"neighbors[{row}, {col}] = {neighbors[row, col]} is not a triangle "
                         f"index (there are {m} triangles)")
    shifted = np.where(neighbors == -1, -1, neighbors + first_index)
    write_rows(path, (m, 3), [("i", shifted[:, k]) for k in range(3)], first_index)


def read_edge(path, num_points: int | None = None, first_index: int | None = None) -> EdgeData:
    """Read a Triangle .edge file.

    Parameters
    ----------
    path : str or os.PathLike
    num_points : int, optional
        The number of vertices in the matching .node file, to check endpoint numbers.
    first_index : {0, 1}, optional
        The .node file's first index (see :func:`read_ele`).

    Returns
    -------
    EdgeData
        ``(edges, markers, first_index)``, edges 0-based int32 (k, 2), markers int32 (k,) or None.

    Notes
    -----
    Voronoi .v.edge files, whose infinite rays carry an endpoint of -1 and a direction vector,
    are not read.
    """
    args = _base_args(first_index, num_points)
    name, text, header, line_no, end = _open(path, [("#edges", None), ("#markers", 0)])
    count, nmark = header
    if nmark not in (0, 1):
        raise FormatError(f"header: #markers must be 0 or 1, found {nmark}", name, line_no)
    groups = ((INDEX, "index", 1), (VERTEX, "endpoint", 2), (MARKER, "marker", nmark))
    layout = Layout(name, "edge", "edges", groups, count, line_no, **args)
    ints, _, base = read_rows(layout, text, end, line_no + 1)
    edges = (ints[:, 1:3] - base).astype(np.int32)
    markers = ints[:, 3].astype(np.int32) if nmark else None
    return EdgeData(edges, markers, base)


def write_edge(path, edges, markers=None, first_index: int = 0) -> None:
    """Write a Triangle .edge file.

    Parameters
    ----------
    path : str or os.PathLike
    edges : array_like of int, shape (k, 2)
        0-based vertex indices.
    markers : array_like of int, shape (k,), optional
    first_index : {0, 1}
    """
    first_index = check_first_index(first_index)
    edges = as_int_table(edges, "edges", (2,), high=2**31 - 1)
    k = edges.shape[0]
    columns = [("i", edges[:, 0] + first_index), ("i", edges[:, 1] + first_index)]
    if markers is not None:
        columns.append(("i", as_markers(markers, k)))
    write_rows(path, (k, int(markers is not None)), columns, first_index)
