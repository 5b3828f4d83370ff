"""The numbered-row tables of Triangle's formats (.node, .ele, .neigh, .edge).

Each of those files is a header line and then one row per item: ``<number> <field> <field> ...``,
where the numbers run consecutively from 0 or 1 (Shewchuk, Triangle's file format pages). A
:class:`Layout` says what each column is; :func:`read_rows` parses the rows into arrays.

Two passes, one truth. The fast pass hands the whole body to numpy's C ``loadtxt`` with a
structured dtype (integer columns parsed as integers, so ``1.5`` is refused as a marker) and then
checks counts, numbering, finiteness and index ranges with whole-array operations. Only if any of
that fails does the slow pass walk the lines one by one, re-checking each field in file order, and
raise a :class:`FormatError` naming the first offending line. The header's row count is never used
to allocate: rows are parsed as they come and the count is compared at the end, so a tiny file
claiming 10**12 rows fails at once.
"""

from __future__ import annotations

import io
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ._source import (INT32_MAX, INT32_MIN, FormatError, parse_coordinate, parse_float,
                      parse_int, strip_comment)

# Column roles.
INDEX = "index"        # the row's own number: consecutive from the base
COORD = "coord"        # a finite float
ATTR = "attr"          # any float (attributes are copied unchanged, NaN included)
MARKER = "marker"      # an int32
VERTEX = "vertex"      # a vertex number: base <= v < base + num_refs
NEIGHBOR = "neighbor"  # a row number of the same file, or -1 for none

INT_ROLES = (INDEX, MARKER, VERTEX, NEIGHBOR)
_NUMBERED = (ATTR, VERTEX, NEIGHBOR)  # columns named "vertex 1", "vertex 2", ... in messages


@dataclass(frozen=True)
class Layout:
    """What one file's rows hold, as its header declares.

    Attributes
    ----------
    name : str
        The file name, for messages.
    noun, plural : str
        What a row is ("vertex", "vertices").
    groups : tuple of (role, label, count)
        The columns in order, in runs of one role: ``(ATTR, "attribute", 3)`` is three
        attribute columns, labelled "attribute 1" to "attribute 3" in messages. Kept in runs so
        that a header declaring 10**9 attributes costs nothing until a row that wide exists.
    count : int
        The number of rows the header declares.
    header_line : int
        The header's line number.
    base : int or None
        The first index the numbering must start at, or None to accept 0 or 1.
    base_source : str
        Where a required base comes from, for messages ("the node file").
    num_refs : int or None
        How many vertices VERTEX columns may refer to, if known.
    """

    name: str
    noun: str
    plural: str
    groups: tuple
    count: int
    header_line: int
    base: int | None = None
    base_source: str = ""
    num_refs: int | None = None

    @property
    def width(self) -> int:
        return sum(count for _, _, count in self.groups)

    def columns_of(self, int_roles: bool) -> int:
        """How many columns are integer (True) or float (False) columns."""
        return sum(count for role, _, count in self.groups if (role in INT_ROLES) == int_roles)

    @cached_property
    def roles(self) -> tuple:
        """One role per column. Only expand after a row of `width` fields has been seen."""
        return tuple(role for role, _, count in self.groups for _ in range(count))

    @cached_property
    def labels(self) -> tuple:
        return tuple(f"{label} {k + 1}" if role in _NUMBERED else label
                     for role, label, count in self.groups for k in range(count))

    def describe(self) -> str:
        names = []
        for role, label, count in self.groups:
            if role not in _NUMBERED:
                names.extend([label] * count)
            elif count <= 6:
                names.extend(f"{label} {k + 1}" for k in range(count))
            elif count:
                names.append(f"{label} 1 to {label} {count}")
        return f"{self.width} fields ({', '.join(names)})"


def read_rows(layout: Layout, text: str, body_start: int, body_line: int):
    """Parse the rows of `text` after the header.

    Parameters
    ----------
    layout : Layout
    text : str
        The whole file.
    body_start : int
        Offset in `text` where the rows begin (just after the header line).
    body_line : int
        The line number of the first line after the header.

    Returns
    -------
    ints : ndarray of int64, shape (rows, number of integer columns)
    floats : ndarray of float64, shape (rows, number of float columns)
    base : int
        The first index the rows are numbered from (0 or 1).
    """
    body = text[body_start:]
    result = _fast_rows(layout, body)
    if result is not None:
        return result
    _slow_check(layout, body, body_line)
    # The slow pass raises on every failure the fast checks can see; reaching here means the two
    # disagree, which is a bug in this module, not in the file.
    raise FormatError(f"could not parse the {layout.plural} (internal reader disagreement)",
                      layout.name)


def _first_row_fields(body: str) -> int:
    """The number of fields on the first non-blank line of `body` (0 if none)."""
    pos = 0
    while pos < len(body):
        newline = body.find("\n", pos)
        end = len(body) if newline < 0 else newline
        fields = strip_comment(body[pos:end]).split()
        if fields:
            return len(fields)
        pos = end + 1
    return 0


def _fast_rows(layout: Layout, body: str):
    """The whole-array pass: the parsed arrays if every check passes, else None."""
    first = _first_row_fields(body)
    if first == 0:
        if layout.count != 0:
            return None
        ints = np.empty((0, layout.columns_of(True)), np.int64)
        floats = np.empty((0, layout.columns_of(False)), np.float64)
        return ints, floats, (layout.base if layout.base is not None else 0)
    if first != layout.width:
        # Also guards the expansion below against a header declaring 10**9 attributes.
        return None
    dtype = np.dtype([(f"c{k}", np.int64 if role in INT_ROLES else np.float64)
                      for k, role in enumerate(layout.roles)])
    comments = "#" if "#" in body else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(io.StringIO(body), dtype=dtype, comments=comments, ndmin=1)
    except ValueError:
        return None
    rows = table.shape[0]
    int_cols = [table[f"c{k}"] for k, r in enumerate(layout.roles) if r in INT_ROLES]
    float_cols = [table[f"c{k}"] for k, r in enumerate(layout.roles) if r not in INT_ROLES]
    ints = np.empty((rows, len(int_cols)), np.int64)
    floats = np.empty((rows, len(float_cols)), np.float64)
    for k, col in enumerate(int_cols):
        ints[:, k] = col
    for k, col in enumerate(float_cols):
        floats[:, k] = col
    if rows != layout.count:
        return None
    base = int(ints[0, 0])
    if base not in (0, 1) or (layout.base is not None and base != layout.base):
        return None
    ki = kf = 0
    for role in layout.roles:
        if role in INT_ROLES:
            col = ints[:, ki]
            ki += 1
            if role == INDEX:
                ok = np.array_equal(col, np.arange(base, base + rows))
            elif role == MARKER:
                ok = col.size == 0 or (col.min() >= INT32_MIN and col.max() <= INT32_MAX)
            elif role == VERTEX:
                limit = INT32_MAX if layout.num_refs is None else layout.num_refs + base - 1
                ok = col.size == 0 or (col.min() >= base and col.max() <= limit)
            else:
                ok = bool(np.all((col == -1) | ((col >= base) & (col < base + rows))))
        else:
            col = floats[:, kf]
            kf += 1
            ok = role == ATTR or bool(np.isfinite(col).all())
        if not ok:
            return None
    return ints, floats, base


def _slow_check(layout: Layout, body: str, line_no: int) -> None:
    """Walk the rows one line at a time and raise at the first one that is wrong."""
    name = layout.name
    width = layout.width
    base = layout.base
    row = 0
    for line in body.split("\n"):
        fields = strip_comment(line).split()
        if fields:
            if row >= layout.count:
                raise FormatError(
                    f"extra row: the header (line {layout.header_line}) declares "
                    f"{layout.count} {layout.plural if layout.count != 1 else layout.noun}",
                    name, line_no)
            if len(fields) != width:
                raise FormatError(
                    f"expected {layout.describe()}, found {len(fields)} "
                    f"(as the header on line {layout.header_line} declares)", name, line_no)
            base = _check_row(layout, fields, row, base, line_no)
            row += 1
        line_no += 1
    if row != layout.count:
        raise FormatError(
            f"the header declares {layout.count} {layout.plural} but the file has {row}",
            name, layout.header_line)


def _check_row(layout: Layout, fields, row: int, base, line_no: int):
    """Check one row's fields; return the numbering base (fixed by the first row)."""
    name = layout.name
    for role, label, token in zip(layout.roles, layout.labels, fields):
        if role in (COORD, ATTR):
            if role == COORD:
                parse_coordinate(token, label, name, line_no)
            else:
                parse_float(token, label, name, line_no)
            continue
        value = parse_int(token, f"{layout.noun} {label}", name, line_no)
        if role == INDEX:
            if row == 0:
                base = _check_base(layout, value, line_no)
            elif value != base + row:
                raise FormatError(
                    f"{layout.noun} number {value} out of sequence: expected {base + row} "
                    f"(numbers must be consecutive from {base})", name, line_no)
        elif role == MARKER:
            if not INT32_MIN <= value <= INT32_MAX:
                raise FormatError(f"marker {value} does not fit in 32 bits", name, line_no)
        elif role == VERTEX:
            _check_vertex(layout, value, base, label, line_no)
        elif role == NEIGHBOR:
            if value != -1 and not base <= value < base + layout.count:
                raise FormatError(
                    f"{label} = {value} is out of range: expected -1 (none) or a triangle number "
                    f"from {base} to {base + layout.count - 1}", name, line_no)
    return base


def _check_base(layout: Layout, value: int, line_no: int) -> int:
    if layout.base is not None:
        if value != layout.base:
            raise FormatError(
                f"{layout.noun} numbering starts at {value} but {layout.base_source} numbers "
                f"from {layout.base} (0- vs 1-based mixup?)", layout.name, line_no)
        return value
    if value not in (0, 1):
        raise FormatError(
            f"{layout.noun} numbering must start at 0 or 1, found {value}", layout.name, line_no)
    return value


def _check_vertex(layout: Layout, value: int, base: int, label: str, line_no: int) -> None:
    name = layout.name
    if value < base:
        hint = " (0-based indices in a 1-based file?)" if value == 0 and base == 1 else ""
        raise FormatError(
            f"{label} = {value} is below the first vertex number {base}{hint}", name, line_no)
    limit = layout.num_refs
    if limit is None:
        if value > INT32_MAX:
            raise FormatError(f"{label} = {value} does not fit in 32 bits", name, line_no)
    elif value >= base + limit:
        mixup = value == base + limit and base == 0
        hint = " (1-based indices in a 0-based file?)" if mixup else ""
        raise FormatError(
            f"{label} = {value} is out of range: there are {limit} vertices, numbered {base} to "
            f"{base + limit - 1}{hint}", name, line_no)
