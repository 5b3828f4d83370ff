"""Reading text files for the io layer: the error type, decoding, comments and number tokens.

Every reader in :mod:`pydelaunay.io` goes through :func:`read_text`, so that a missing file, a
directory, a binary file or bad UTF-8 is reported the same way everywhere, and through the token
helpers here, so that a bad number gets the same message whatever the format.

The token grammar is deliberately narrower than Python's ``float()``: ASCII digits only, no
underscores, no hexadecimal. It is the grammar numpy's ``loadtxt`` accepts, which the fast paths
use; the slow, line-by-line paths that find the offending line must agree with it.
"""

from __future__ import annotations

import os
import re

__all__ = ["FormatError"]

# An integer literal, and a decimal floating-point literal or nan/inf word (case-insensitive).
_INT_RE = re.compile(r"[+-]?[0-9]+")
_FLOAT_RE = re.compile(
    r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|nan|inf|infinity)",
    re.IGNORECASE,
)

INT32_MAX = 2**31 - 1
INT32_MIN = -(2**31)


class FormatError(ValueError):
    """A file does not follow its format.

    The message starts with the file name and, when one line is at fault, its 1-based number:
    ``"mesh.node, line 7: expected 4 fields (index, x, y, marker), found 2"``.

    Attributes
    ----------
    filename : str or None
        The file as the caller named it.
    line : int or None
        The 1-based line number at fault, if any.
    reason : str
        The message without the file and line prefix.
    """

    def __init__(self, reason: str, filename: str | None = None, line: int | None = None):
        self.filename = filename
        self.line = line
        self.reason = reason
        if filename is None:
            text = reason
        elif line is None:
            text = f"{filename}: {reason}"
        else:
            text = f"{filename}, line {line}: {reason}"
        super().__init__(text)

    def __reduce__(self):
        return (type(self), (self.reason, self.filename, self.line))


def show(token: str, limit: int = 40) -> str:
    """Quote a token for an error message, shortened if it is long."""
    if len(token) > limit:
        token = token[: limit - 3] + "..."
    return repr(token)


def read_text(path) -> tuple[str, str]:
    """Read a whole text file; return ``(name, text)`` with newlines normalised to ``\\n``.

    Raises
    ------
    FormatError
        If `path` is a directory, holds NUL bytes (a binary file) or is not UTF-8 text.
    OSError
        If the file cannot be opened (missing, no permission).
    """
    name = os.fspath(path)
    if isinstance(name, bytes):
        name = os.fsdecode(name)
    if os.path.isdir(name):
        raise FormatError("is a directory, not a file", name)
    with open(name, "rb") as handle:
        data = handle.read()
    nul = data.find(b"\0")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise FormatError(f"binary data (NUL byte at offset {nul}): not a text file", name, line)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        byte = data[exc.start]
        raise FormatError(
            f"not UTF-8 text (byte 0x{byte:02x} at offset {exc.start}): is it a binary file?",
            name, line) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return name, text


def strip_comment(line: str) -> str:
    """The part of `line` before a ``#``."""
    cut = line.find("#")
    return line if cut < 0 else line[:cut]


def first_content_line(text: str) -> tuple[list[str], int, int]:
    """Find the first line holding anything but blanks and comments.

    Returns
    -------
    tokens : list of str
        Its whitespace-separated fields (empty if the text has no content at all).
    line_no : int
        Its 1-based line number (the number of lines, if there is no content).
    end : int
        The offset in `text` just past that line's newline, where the rest begins.
    """
    pos = 0
    line_no = 0
    size = len(text)
    while pos < size:
        line_no += 1
        newline = text.find("\n", pos)
        end = size if newline < 0 else newline + 1
        tokens = strip_comment(text[pos:end]).split()
        if tokens:
            return tokens, line_no, end
        pos = end
    return [], max(line_no, 1), size


def is_number(token: str) -> bool:
    """Whether `token` is a decimal number (or nan/inf) in the grammar the readers accept."""
    return _FLOAT_RE.fullmatch(token) is not None


def parse_int(token: str, what: str, name: str, line: int) -> int:
    """Parse an integer literal or raise a :class:`FormatError` naming `what`."""
    if _INT_RE.fullmatch(token) is None:
        if _FLOAT_RE.fullmatch(token) is not None:
            raise FormatError(f"{what} must be an integer, found {show(token)}", name, line)
        raise FormatError(f"{what}: expected an integer, found {show(token)}", name, line)
    return int(token)


def parse_float(token: str, what: str, name: str, line: int) -> float:
    """Parse a decimal number (nan and inf included) or raise a :class:`FormatError`."""
    if _FLOAT_RE.fullmatch(token) is None:
        raise FormatError(f"{what}: expected a number, found {show(token)}", name, line)
    return float(token)


def parse_coordinate(token: str, what: str, name: str, line: int) -> float:
    """Parse a finite coordinate; NaN and infinity are refused."""
    value = parse_float(token, what, name, line)
    if value != value or value in (float("inf"), float("-inf")):
        raise FormatError(
            f"{what} is {show(token)}: triangulation cannot use NaN or infinite coordinates",
            name, line)
    return value


def parse_header(tokens: list[str], fields, name: str, line: int) -> list[int]:
    """Parse a header line of non-negative integers.

    Parameters
    ----------
    tokens : list of str
        The header's fields.
    fields : sequence of (label, default)
        One entry per field in order; ``default`` None marks a required field. Missing trailing
        fields take their defaults, as Triangle does.
    """
    labels = ", ".join(f"<{label}>" for label, _ in fields)
    if len(tokens) > len(fields):
        raise FormatError(
            f"header: expected at most {len(fields)} fields ({labels}), found {len(tokens)}",
            name, line)
    values = []
    for k, (label, default) in enumerate(fields):
        if k >= len(tokens):
            if default is None:
                raise FormatError(
                    f"header: expected {labels}, found only {len(tokens)} field(s)", name, line)
            values.append(default)
            continue
        value = parse_int(tokens[k], f"header: {label}", name, line)
        if value < 0:
            raise FormatError(f"header: {label} must not be negative, found {value}", name, line)
        values.append(value)
    return values
