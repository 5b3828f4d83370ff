"""Reading point sets from whatever file a user has: .node, .npy, .csv or plain columns.

The text formats go through numpy's C ``loadtxt`` first and, only when that or a later check
fails, through a line-by-line pass that names the offending line (the same two-pass scheme as
:mod:`pydelaunay.io._table`). A .npy file is read without pickle, after its header has been checked
against the file's size, so no header can make us allocate more than the file holds.
"""

from __future__ import annotations

import io
import os
import warnings

import numpy as np

from ._source import (FormatError, first_content_line, is_number, parse_coordinate, read_text,
                      strip_comment)
from .triangle import read_node

__all__ = ["read_points"]

# Integers beyond 2**53 have no exact float64; converting them would move points.
_EXACT_INT = 2**53


def read_points(path, *, columns=None) -> np.ndarray:
    """Read a 2D point set.

    The format follows the suffix (case-insensitive):

    ``.node``
        Triangle's format, via :func:`read_node` (attributes and markers are dropped).
    ``.npy``
        A numeric numpy array of shape (n, 2), read with ``allow_pickle=False``; object, string,
        boolean and complex arrays are refused, as are integers beyond 2**53 in magnitude
        (not every one of them is an exact double).
    ``.csv``
        Comma-separated numbers, one point a line. The first line may be a header of
        non-numeric names (``x,y``), which is skipped.
    anything else (``.txt``, ``.xyz``, ``.dat``, ...)
        Whitespace-separated numbers, one point a line.

    In the text formats ``#`` starts a comment anywhere and blank lines are skipped.

    Parameters
    ----------
    path : str or os.PathLike
    columns : pair of int, optional
        Which two columns hold x and y (0-based), e.g. ``(0, 1)`` for an .xyz file. Without it
        every row must have exactly two columns; with it a row may have more and the others are
        not read at all. Not allowed for .node files.

    Returns
    -------
    ndarray of float64, shape (n, 2), C-contiguous, n >= 1

    Raises
    ------
    FormatError
        If the file is malformed, holds NaN or infinite coordinates, or has no points; for text
        files the message names the line.
    OSError
        If the file cannot be opened.
    """
    name = os.fspath(path)
    if isinstance(name, bytes):
        name = os.fsdecode(name)
    if columns is not None:
        columns = _check_columns(columns)
    suffix = os.path.splitext(name)[1].lower()
    if suffix == ".node":
        if columns is not None:
            raise ValueError("columns cannot be used with a .node file")
        points = read_node(name).points
    elif suffix == ".npy":
        points = _read_npy(name, columns)
    else:
        points = _read_columns(name, "," if suffix == ".csv" else None, columns)
    if points.shape[0] == 0:
        raise FormatError("no points: the file holds none", name)
    return points


def _check_columns(columns):
    try:
        pair = tuple(int(c) for c in columns)
    except (TypeError, ValueError):
        raise ValueError(f"columns must be a pair of column numbers, got {columns!r}") from None
    if len(pair) != 2 or min(pair) < 0 or pair[0] == pair[1]:
        raise ValueError(f"columns must be two distinct non-negative integers, got {columns!r}")
    return pair


def _read_npy(name: str, columns) -> np.ndarray:
    if os.path.isdir(name):
        raise FormatError("is a directory, not a file", name)
    fmt = np.lib.format
    with open(name, "rb") as handle:
        try:
            version = fmt.read_magic(handle)
            if version == (1, 0):
                shape, fortran, dtype = fmt.read_array_header_1_0(handle)
            else:
                shape, fortran, dtype = fmt.read_array_header_2_0(handle)
        except (ValueError, OSError, EOFError, SyntaxError) as exc:
            raise FormatError(f"not a valid .npy file ({exc})", name) from None
        if dtype.hasobject or dtype.kind not in "iuf":
            raise FormatError(
                f"array dtype {dtype} is not a real number type (object arrays are never "
                f"unpickled)", name)
        if len(shape) != 2:
            raise FormatError(f"expected a 2-D array of shape (n, 2), found shape {shape}", name)
        want = (columns is None and shape[1] == 2) or (
            columns is not None and max(columns) < shape[1])
        if not want:
            raise FormatError(
                f"expected shape (n, 2), found {shape}"
                + ("" if columns is None else f" (columns={columns})"), name)
        needed = int(np.prod(shape, dtype=object)) * dtype.itemsize
        available = os.fstat(handle.fileno()).st_size - handle.tell()
        if available < needed:
            raise FormatError(
                f"truncated: the header declares shape {shape} ({needed} bytes) but only "
                f"{available} bytes follow", name)
        handle.seek(0)
        array = fmt.read_array(handle, allow_pickle=False)
    if columns is not None:
        array = array[:, list(columns)]
    if dtype.kind in "iu" and array.size:
        # Compare as integers: the float conversion itself is what may round.
        big = (array > _EXACT_INT) if dtype.kind == "u" else (
            (array > _EXACT_INT) | (array < -_EXACT_INT))
        if big.any():
            row = int(np.flatnonzero(big.any(axis=1))[0])
            raise FormatError(
                f"row {row} holds integers beyond 2**53, which float64 cannot hold exactly", name)
    points = np.ascontiguousarray(array, dtype=np.float64)
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise FormatError(
            f"row {row} is {points[row].tolist()}: triangulation cannot use NaN or infinite "
            f"coordinates", name)
    return points


def _read_columns(name: str, delimiter, columns) -> np.ndarray:
    """Read a comma- (`delimiter` ",") or whitespace-separated (None) table of points."""
    _, text = read_text(name)
    start, line_no = 0, 1
    tokens, first_line, end = first_content_line(text)
    if not tokens:
        raise FormatError("no points: the file is empty or holds only comments", name)
    if delimiter == ",":
        line = strip_comment(text[text.rfind("\n", 0, end - 1) + 1:end])
        if not any(is_number(field.strip()) for field in line.split(",")):
            start, line_no = end, first_line + 1  # a header line of column names
    body = text[start:]
    points = _fast(body, delimiter, columns)
    if points is None:
        _slow(name, body, line_no, delimiter, columns)
        raise FormatError("could not parse the points (internal reader disagreement)", name)
    if points.shape[0] == 0:
        raise FormatError("no points after the header line", name, first_line)
    return points


def _fast(body: str, delimiter, columns):
    comments = "#" if "#" in body else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            points = np.loadtxt(io.StringIO(body), dtype=np.float64, delimiter=delimiter,
                                comments=comments, usecols=columns, ndmin=2)
    except ValueError:
        return None
    if points.size == 0:
        return np.empty((0, 2))
    if points.shape[1] != 2 or not np.isfinite(points).all():
        return None
    return np.ascontiguousarray(points)


def _slow(name: str, body: str, line_no: int, delimiter, columns) -> None:
    """Raise at the first bad line of `body`, whose first line is number `line_no`."""
    sep = "commas" if delimiter == "," else "whitespace"
    for line in body.split("\n"):
        content = strip_comment(line)
        if content.strip():
            if delimiter == ",":
                fields = [f.strip() for f in content.split(",")]
            else:
                fields = content.split()
            if columns is None:
                if len(fields) != 2:
                    hint = "; pass columns=(0, 1) to use two of them" if len(fields) > 2 else ""
                    raise FormatError(
                        f"expected 2 columns (x, y) separated by {sep}, found {len(fields)}{hint}",
                        name, line_no)
                picked = zip(("x", "y"), fields)
            else:
                if len(fields) <= max(columns):
                    raise FormatError(
                        f"expected at least {max(columns) + 1} columns for columns={columns}, "
                        f"found {len(fields)}", name, line_no)
                picked = zip(("x", "y"), (fields[c] for c in columns))
            for label, token in picked:
                if token == "":
                    raise FormatError(f"{label}: empty field", name, line_no)
                parse_coordinate(token, label, name, line_no)
        line_no += 1
