"""A self-contained SVG picture of a triangulation, without matplotlib.

The picture is built in one pass over arrays: the undirected edges of the triangles are found with
a sort (each drawn once, as one ``<path>``), the coordinates are mapped to pixels with y flipped so
that up is up, and the viewBox keeps the aspect ratio with a margin around the drawing.
"""

from __future__ import annotations

import os
from xml.sax.saxutils import quoteattr

import numpy as np

__all__ = ["svg_string", "write_svg", "unique_edges"]


def unique_edges(triangles) -> np.ndarray:
    """The undirected edges of `triangles`, each once, as a sorted (k, 2) int64 array (u < v)."""
    triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    edges.sort(axis=1)
    if edges.shape[0] == 0:
        return edges.reshape(0, 2)
    return np.unique(edges, axis=0)


def _check(points, triangles, edges):
    points = np.asarray(points)
    if points.dtype.kind not in "biuf" or points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"points must be a numeric (n, 2) array, got {points.dtype} "
                         f"{points.shape}")
    points = np.ascontiguousarray(points, dtype=np.float64)
    if not np.isfinite(points).all():
        row = int(np.flatnonzero(~np.isfinite(points).all(axis=1))[0])
        raise ValueError(f"points row {row} is not finite: {points[row].tolist()}")
    n = points.shape[0]
    out = []
    for what, array, width in (("triangles", triangles, 3), ("edges", edges, 2)):
        if array is None:
            array = np.empty((0, width), np.int64)
        array = np.asarray(array)
        if array.size == 0:
            array = np.empty((0, width), np.int64)
        if array.dtype.kind not in "iu" or array.ndim != 2 or array.shape[1] != width:
            raise ValueError(f"{what} must be an integer (m, {width}) array, got {array.dtype} "
                             f"{array.shape}")
        if array.size and (array.min() < 0 or array.max() >= n):
            raise ValueError(f"{what} refer to vertices outside 0..{n - 1}")
        out.append(array.astype(np.int64))
    return points, out[0], out[1]


def _unit(values: np.ndarray):
    """Map `values` onto [0, span'] without overflow or underflow; return (mapped, span')."""
    low, high = float(values.min()), float(values.max())
    span = high - low
    if span == np.inf:  # e.g. -1e308 .. 1e308: halve first (exact for normal doubles)
        return (values * 0.5 - low * 0.5), high * 0.5 - low * 0.5
    return values - low, span


def svg_string(points, triangles, edges=None, *, width: int = 800, margin: float = 10.0,
               stroke: str = "#1f4e8c", stroke_width: float = 1.0, fill: str = "none",
               edge_stroke: str = "#c0392b", point_fill: str = "#222222",
               point_radius: float | None = None, max_points: int = 2000) -> str:
    """An SVG document drawing a triangulation.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Finite coordinates.
    triangles : array_like of int, shape (m, 3)
        0-based vertex indices; m may be 0.
    edges : array_like of int, shape (k, 2), optional
        Extra edges drawn on top in `edge_stroke` (constrained segments, or the chain of an
        all-collinear input that has no triangles).
    width : int
        Width of the picture in pixels; the height follows from the aspect ratio and is at most
        `width` (the longer side of the drawing is fitted to `width` minus the margins).
    margin : float
        Blank border in pixels on every side.
    stroke, stroke_width : str, float
        Colour and width of the triangle edges.
    fill : str
        Fill colour of the triangles (``"none"`` for none).
    edge_stroke : str
        Colour of the extra `edges`.
    point_fill : str
        Colour of the vertex dots.
    point_radius : float, optional
        Radius of the vertex dots in pixels; by default 2.5, or 0 (no dots) when n exceeds
        `max_points`. Pass 0 to draw no dots.
    max_points : int
        Above this many points, dots are not drawn unless `point_radius` is given.

    Returns
    -------
    str
        The SVG document (UTF-8 text with an XML declaration).
    """
    points, triangles, edges = _check(points, triangles, edges)
    if width <= 2 * margin:
        raise ValueError(f"width {width} leaves no room inside a margin of {margin}")
    n = points.shape[0]
    inner = width - 2.0 * margin
    if n:
        x, xspan = _unit(points[:, 0])
        y, yspan = _unit(points[:, 1])
    else:
        x = y = points[:, 0]
        xspan = yspan = 0.0
    span = max(xspan, yspan)
    if span > 0:
        # Divide before multiplying: for a subnormal span, inner / span would overflow.
        x, y = x / span * inner, y / span * inner
        drawn_width, drawn_height = xspan / span * inner, yspan / span * inner
    else:  # one distinct point (or none): put it in the middle
        x, y = x * 0.0, y * 0.0
        drawn_width = drawn_height = 0.0
    px = x + margin + (inner - drawn_width) / 2.0
    height = drawn_height + 2.0 * margin
    py = height - margin - y
    xy = np.column_stack([px, py])

    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:g}" height="{height:.3f}" '
             f'viewBox="0 0 {width:g} {height:.3f}">']
    if triangles.shape[0] and fill != "none":
        corners = xy[triangles].reshape(-1, 6).tolist()
        d = "".join(map("M%.3f %.3fL%.3f %.3fL%.3f %.3fZ".__mod__, map(tuple, corners)))
        parts.append(f'<path class="faces" d="{d}" fill={quoteattr(fill)} stroke="none"/>')
    for cls, segs, colour in (("triangle-edges", unique_edges(triangles), stroke),
                              ("edges", edges, edge_stroke)):
        if segs.shape[0]:
            ends = xy[segs].reshape(-1, 4).tolist()
            d = "".join(map("M%.3f %.3fL%.3f %.3f".__mod__, map(tuple, ends)))
            parts.append(f'<path class="{cls}" d="{d}" fill="none" stroke={quoteattr(colour)} '
                         f'stroke-width="{stroke_width:g}" stroke-linecap="round"/>')
    radius = (2.5 if n <= max_points else 0.0) if point_radius is None else float(point_radius)
    if radius > 0 and n:
        parts.append(f'<g class="points" fill={quoteattr(point_fill)}>')
        circle = f'<circle cx="%.3f" cy="%.3f" r="{radius:g}"/>'
        parts.append("\n".join(map(circle.__mod__, map(tuple, xy.tolist()))))
        parts.append("</g>")
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def write_svg(path_or_file, points, triangles, edges=None, **options) -> None:
    """Write :func:`svg_string` to a file.

    Parameters
    ----------
    path_or_file : str, os.PathLike or writable file object
        A path, or an open text file (anything with ``write(str)``); a binary file gets UTF-8.
    points, triangles, edges, **options
        As for :func:`svg_string`.
    """
    text = svg_string(points, triangles, edges, **options)
    if hasattr(path_or_file, "write"):
        try:
            path_or_file.write(text)
        except TypeError:
            path_or_file.write(text.encode("utf-8"))
        return
    with open(os.fspath(path_or_file), "w", encoding="utf-8", newline="\n") as handle:
        handle.write(text)
