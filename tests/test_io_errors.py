"""Every malformed input raises FormatError naming the file and the right line."""

import io
import pickle
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pydelaunay.io import (FormatError, read_edge, read_ele, read_neigh, read_node, read_points,
                           write_edge, write_ele, write_neigh, write_node)
from pydelaunay.io._source import _INT_RE, is_number


def expect(tmp_path, text, reader, line, *fragments, name="bad.node", **kwargs):
    """Write `text` to `name`, read it, and check the error's file, line and wording."""
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    with pytest.raises(FormatError) as info:
        reader(path, **kwargs)
    err = info.value
    message = str(err)
    prefix = f"{path}, line {line}: " if line is not None else f"{path}: "
    assert message.startswith(prefix), message
    assert err.line == line and err.filename == str(path)
    for fragment in fragments:
        assert fragment in message, message
    assert isinstance(err, ValueError)
    return message


# ---- headers ------------------------------------------------------------------------------------

@pytest.mark.parametrize("text, line, fragments", [
    ("", 1, ["missing header"]),
    ("# only\n\n# comments\n", 3, ["missing header"]),
    ("3 2 0 0 0\n", 1, ["at most 4 fields", "found 5"]),
    ("3.5 2 0 0\n", 1, ["#vertices must be an integer", "'3.5'"]),
    ("abc 2 0 0\n", 1, ["#vertices: expected an integer", "'abc'"]),
    ("# c\n3 two 0 0\n", 2, ["dimension: expected an integer", "'two'"]),
    ("-3 2 0 0\n", 1, ["#vertices must not be negative", "-3"]),
    ("1 2 -1 0\n0 0 0\n", 1, ["#attributes must not be negative"]),
    ("\n\n3 3 0 0\n", 3, ["dimension must be 2, found 3"]),
    ("3 2 0 2\n", 1, ["#markers must be 0 or 1, found 2"]),
])
def test_node_header_errors(tmp_path, text, line, fragments):
    expect(tmp_path, text, read_node, line, *fragments)


def test_huge_count_in_tiny_file_fails_fast(tmp_path):
    text = "1000000000000 2 0 0\n0 1 2\n"
    assert len(text) < 40
    start = time.perf_counter()
    expect(tmp_path, text, read_node, 1, "declares 1000000000000 vertices but the file has 1")
    assert time.perf_counter() - start < 1.0


def test_huge_attribute_count_fails_fast(tmp_path):
    start = time.perf_counter()
    expect(tmp_path, "1 2 1000000000 0\n0 1 2\n", read_node, 2,
           "expected 1000000003 fields (index, x, y, attribute 1 to attribute 1000000000)",
           "found 3")
    assert time.perf_counter() - start < 1.0


def test_huge_count_ele_and_edge(tmp_path):
    expect(tmp_path, "999999999999 3 0\n", read_ele, 1, "declares 999999999999 triangles",
           "has 0", name="t.ele")
    expect(tmp_path, "10000000000000 0\n0 0 1\n", read_edge, 1, "has 1", name="t.edge")


# ---- rows of a .node ----------------------------------------------------------------------------

GOOD = "4 2 1 1\n0 0 0 9.5 1\n1 1 0 9.5 1\n# gap\n\n2 1 1 9.5 1\n3 0 1 9.5 1\n"


def with_row(row_line, replacement, text=GOOD):
    lines = text.split("\n")
    lines[row_line - 1] = replacement
    return "\n".join(lines)


def test_good_text_is_good(tmp_path):
    (tmp_path / "g.node").write_text(GOOD)
    assert read_node(tmp_path / "g.node").points.shape == (4, 2)


@pytest.mark.parametrize("line, row, fragments", [
    (3, "1 1.2.3 0 9.5 1", ["x: expected a number", "'1.2.3'"]),
    (6, "2 1 abc 9.5 1", ["y: expected a number", "'abc'"]),
    (7, "3 0 1 1e 1", ["attribute 1: expected a number", "'1e'"]),
    (2, "0 nan 0 9.5 1", ["x is 'nan'", "cannot use NaN or infinite"]),
    (6, "2 1 -inf 9.5 1", ["y is '-inf'"]),
    (7, "3 0 Infinity 9.5 1", ["y is 'Infinity'"]),
    (3, "1 1 0", ["expected 5 fields (index, x, y, attribute 1, marker), found 3",
                  "header on line 1"]),
    (6, "2 1 1 9.5 1 7", ["expected 5 fields", "found 6"]),
    (3, "2 1 0 9.5 1", ["vertex number 2 out of sequence: expected 1"]),
    (7, "5 0 1 9.5 1", ["number 5 out of sequence: expected 3"]),
    (2, "2 0 0 9.5 1", ["vertex numbering must start at 0 or 1, found 2"]),
    (3, "1 1 0 9.5 1.5", ["vertex marker must be an integer", "'1.5'"]),
    (6, "2 1 1 9.5 one", ["vertex marker: expected an integer", "'one'"]),
    (7, "3 0 1 9.5 1099511627776", ["marker 1099511627776 does not fit in 32 bits"]),
    (2, "0.0 0 0 9.5 1", ["vertex index must be an integer", "'0.0'"]),
    (3, "1 1 0 9.5 1 # ok comment\x00", ["NUL byte"]),
])
def test_node_row_errors(tmp_path, line, row, fragments):
    expect(tmp_path, with_row(line, row), read_node, line, *fragments)


def test_fewer_rows_than_header(tmp_path):
    expect(tmp_path, "\n# c\n5 2 0 0\n0 0 0\n1 1 0\n\n2 1 1\n", read_node, 3,
           "declares 5 vertices but the file has 3")


def test_extra_rows(tmp_path):
    expect(tmp_path, "2 2 0 0\n1 0 0\n2 1 0\n# more\n3 1 1\n", read_node, 5,
           "extra row: the header (line 1) declares 2 vertices")


def test_first_error_in_file_order_is_reported(tmp_path):
    text = "3 2 0 0\n0 0 0\n1 x 0\n2 nan 0\n"
    expect(tmp_path, text, read_node, 3, "'x'")


def test_error_on_late_line_of_large_file(tmp_path):
    rows = [f"{i} {i * 0.5} {i * 0.25}" for i in range(20000)]
    rows[15000] = "15000 0.5 NaN"
    expect(tmp_path, "20000 2 0 0\n" + "\n".join(rows) + "\n", read_node, 15002, "y is 'NaN'")


# ---- files that are not text --------------------------------------------------------------------

def test_binary_garbage(tmp_path):
    garbage = bytes(range(256)) * 4
    expect(tmp_path, garbage, read_node, 1, "NUL byte", "not a text file")
    expect(tmp_path, b"3 2 0 0\n0 1 \xff\xfe 2\n", read_node, 2, "not UTF-8 text", name="u.node")
    expect(tmp_path, garbage, read_points, 1, "not a text file", name="g.txt")


def test_directory_and_missing_file(tmp_path):
    (tmp_path / "d.node").mkdir()
    with pytest.raises(FormatError, match="is a directory"):
        read_node(tmp_path / "d.node")
    with pytest.raises(FormatError, match="is a directory"):
        read_points(tmp_path / "d.node")
    with pytest.raises(FileNotFoundError):
        read_node(tmp_path / "missing.node")


def test_format_error_pickles():
    err = FormatError("bad", "f.node", 3)
    again = pickle.loads(pickle.dumps(err))
    assert str(again) == "f.node, line 3: bad" and again.line == 3


# ---- .ele, .neigh, .edge ------------------------------------------------------------------------

ELE = "2 3 0\n1 1 2 3\n2 3 4 1\n"


def test_ele_header_errors(tmp_path):
    expect(tmp_path, "2 4 0\n", read_ele, 1, "nodes per triangle must be 3 or 6, found 4",
           name="m.ele")
    expect(tmp_path, "\n2 3 0 1\n", read_ele, 2, "at most 3 fields", name="n.ele")


def test_ele_numbering_mixups(tmp_path):
    # the ele file is 1-based but the node file is 0-based
    expect(tmp_path, ELE, read_ele, 2,
           "triangle numbering starts at 1 but the node file (first_index=0) numbers from 0",
           name="a.ele", num_points=4, first_index=0)
    # 0-based vertex indices in a file numbered from 1
    expect(tmp_path, "1 3 0\n1 0 1 2\n", read_ele, 2,
           "vertex 1 = 0 is below the first vertex number 1", "0-based indices in a 1-based file",
           name="b.ele")
    # 1-based vertex indices in a 0-based file: only visible with num_points
    text = "2 3 0\n0 1 2 3\n1 3 4 1\n"
    assert read_ele_ok(tmp_path, text).triangles.max() == 4
    expect(tmp_path, text, read_ele, 3, "vertex 2 = 4 is out of range: there are 4 vertices, "
           "numbered 0 to 3", "1-based indices in a 0-based file", name="c.ele", num_points=4)
    expect(tmp_path, "1 3 0\n1 1 2 9\n", read_ele, 2, "vertex 3 = 9 is out of range",
           "numbered 1 to 4", name="d.ele", num_points=4, first_index=1)
    expect(tmp_path, "1 3 0\n0 0 -1 2\n", read_ele, 2, "vertex 2 = -1 is below",
           name="e.ele", num_points=4)


def read_ele_ok(tmp_path, text):
    (tmp_path / "ok.ele").write_text(text)
    return read_ele(tmp_path / "ok.ele")


def test_ele_row_errors(tmp_path):
    expect(tmp_path, "2 3 1\n0 0 1 2 0.5\n1 0 2 3\n", read_ele, 3,
           "expected 5 fields (index, vertex 1, vertex 2, vertex 3, attribute 1), found 4",
           name="f.ele")
    expect(tmp_path, "1 3\n0 0 1 2.0\n", read_ele, 2, "triangle vertex 3 must be an integer",
           name="g.ele")
    expect(tmp_path, "1 6\n0 0 1 2 3 4\n", read_ele, 2, "expected 7 fields", name="h.ele")


def test_neigh_errors(tmp_path):
    kw = {"name": "m.neigh"}
    expect(tmp_path, "2 4\n", read_neigh, 1, "neighbors per triangle must be 3, found 4", **kw)
    expect(tmp_path, "2 3\n0 1 -1 -1\n1 0 2 -1\n", read_neigh, 3,
           "neighbor 2 = 2 is out of range: expected -1 (none) or a triangle number from 0 to 1",
           **kw)
    # Triangle writes -1 for "none" whatever the base: a 0 in a 1-based file is a mixup
    expect(tmp_path, "2 3\n1 2 0 -1\n2 1 -1 -1\n", read_neigh, 2, "neighbor 2 = 0 is out of range",
           "from 1 to 2", name="n.neigh")
    expect(tmp_path, "1 3\n1 -1 -1 -1\n", read_neigh, 2, "triangle numbering starts at 1",
           name="o.neigh", first_index=0)


def test_edge_errors(tmp_path):
    kw = {"name": "m.edge"}
    expect(tmp_path, "1 2\n", read_edge, 1, "#markers must be 0 or 1, found 2", **kw)
    expect(tmp_path, "2 1\n0 0 1 1\n1 1 2 b\n", read_edge, 3, "edge marker: expected an integer",
           "'b'", **kw)
    expect(tmp_path, "2 0\n1 1 2\n2 2 3\n", read_edge, 3, "endpoint 2 = 3 is out of range",
           name="n.edge", num_points=2, first_index=1)
    expect(tmp_path, "1 0\n0 0 1\n", read_edge, 2, "edge numbering starts at 0",
           name="o.edge", first_index=1)


# ---- read_points --------------------------------------------------------------------------------

@pytest.mark.parametrize("name, text, line, fragments", [
    ("e.txt", "", None, ["no points", "empty"]),
    ("e.csv", "# nothing\n\n", None, ["no points"]),
    ("h.csv", "x,y\n# none\n", 1, ["no points after the header line"]),
    ("a.txt", "1 2\n3 4 5\n", 2, ["expected 2 columns (x, y) separated by whitespace, found 3",
                                  "columns=(0, 1)"]),
    ("b.xyz", "1 2\n\n3\n", 3, ["found 1"]),
    ("c.csv", "x,y\n1,2\n3,nan\n", 3, ["y is 'nan'", "cannot use NaN"]),
    ("d.csv", "1,2\n3,,\n", 2, ["found 3"]),
    ("f.csv", "1,2\n3,\n", 2, ["y: empty field"]),
    ("g.dat", "1 2\n# c\n1.2.3 4\n", 3, ["x: expected a number", "'1.2.3'"]),
    ("i.csv", "x,y\n1,2\n1 2\n", 3, ["found 1"]),
    ("j.csv", "1.2.3,4\n5,6\n", 1, ["x: expected a number"]),  # not taken for a header
])
def test_read_points_text_errors(tmp_path, name, text, line, fragments):
    expect(tmp_path, text, read_points, line, *fragments, name=name)


def test_read_points_columns_errors(tmp_path):
    expect(tmp_path, "1 2 3\n4 5\n", read_points, 2, "at least 3 columns", name="c.txt",
           columns=(0, 2))
    (tmp_path / "p.txt").write_text("1 2\n")
    for bad in [(0,), (1, 1), (-1, 0), "ab"]:
        with pytest.raises(ValueError, match="columns"):
            read_points(tmp_path / "p.txt", columns=bad)
    write_node(tmp_path / "p.node", [[0, 0]])
    with pytest.raises(ValueError, match="node"):
        read_points(tmp_path / "p.node", columns=(0, 1))


def test_read_points_empty_node(tmp_path):
    expect(tmp_path, "0 2 0 0\n", read_points, None, "no points", name="z.node")


def npy_error(tmp_path, array, *fragments, name="x.npy", **kwargs):
    path = tmp_path / name
    np.save(path, array, allow_pickle=True)
    with pytest.raises(FormatError) as info:
        read_points(path, **kwargs)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for fragment in fragments:
        assert fragment in message, message


def test_npy_refusals(tmp_path):
    npy_error(tmp_path, np.array([[1, 2], [3, None]], dtype=object), "dtype object",
              "never unpickled")
    npy_error(tmp_path, np.array([["1", "2"]]), "not a real number type")
    npy_error(tmp_path, np.ones((2, 2), bool), "dtype bool")
    npy_error(tmp_path, np.ones((2, 2), complex), "complex")
    npy_error(tmp_path, np.ones((3, 3)), "expected shape (n, 2), found (3, 3)")
    npy_error(tmp_path, np.ones(4), "2-D array", "(4,)")
    npy_error(tmp_path, np.array([[0, 0], [1, np.inf]]), "row 1", "cannot use NaN or infinite")
    npy_error(tmp_path, np.array([[0, 2**53 + 1]], dtype=np.int64), "row 0", "beyond 2**53")
    npy_error(tmp_path, np.array([[0, 1], [-2**53 - 1, 0]]), "row 1", "beyond 2**53")
    npy_error(tmp_path, np.array([[2**64 - 1, 0]], dtype=np.uint64), "beyond 2**53")
    npy_error(tmp_path, np.zeros((0, 2)), "no points")


def test_npy_unpickling_never_runs_code(tmp_path):
    class Boom:
        def __reduce__(self):
            return (exec, ("raise SystemExit('pickle ran code')",))

    array = np.empty((1, 2), dtype=object)
    array[0, 0] = Boom()
    npy_error(tmp_path, array, "never unpickled")


def test_npy_header_claiming_huge_shape(tmp_path):
    path = tmp_path / "huge.npy"
    with open(path, "wb") as handle:
        np.lib.format.write_array_header_1_0(
            handle, {"descr": "<f8", "fortran_order": False, "shape": (10**12, 2)})
        handle.write(b"\0" * 32)
    start = time.perf_counter()
    with pytest.raises(FormatError, match="truncated: the header declares shape"):
        read_points(path)
    assert time.perf_counter() - start < 1.0


def test_npy_not_npy(tmp_path):
    (tmp_path / "t.npy").write_text("1 2\n3 4\n")
    with pytest.raises(FormatError, match="not a valid .npy file"):
        read_points(tmp_path / "t.npy")
    np.savez(tmp_path / "z.npz", a=np.ones((2, 2)))
    (tmp_path / "z.npz").rename(tmp_path / "z.npy")
    with pytest.raises(FormatError, match="not a valid .npy file"):
        read_points(tmp_path / "z.npy")


# ---- writers validate their arrays --------------------------------------------------------------

def test_writer_validation(tmp_path):
    p = tmp_path / "w"
    with pytest.raises(ValueError, match="row 1 is not finite"):
        write_node(p, [[0, 0], [np.nan, 1]])
    with pytest.raises(ValueError, match=r"shape \(n, 2\)"):
        write_node(p, [[0, 0, 0]])
    with pytest.raises(ValueError, match="first_index must be 0 or 1"):
        write_node(p, [[0, 0]], first_index=2)
    with pytest.raises(ValueError, match="attributes must have 1 rows"):
        write_node(p, [[0, 0]], attributes=[[1], [2]])
    with pytest.raises(ValueError, match="markers must hold integers"):
        write_node(p, [[0, 0]], markers=[0.5])
    with pytest.raises(ValueError, match="outside"):
        write_ele(p, [[0, 1, -1]])
    with pytest.raises(ValueError, match=r"\(m, 3\) or \(m, 6\)"):
        write_ele(p, [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match="not a triangle index"):
        write_neigh(p, [[-1, -1, 1]])
    with pytest.raises(ValueError, match="outside"):
        write_neigh(p, [[-2, -1, -1]])
    with pytest.raises(ValueError, match="must hold integers"):
        write_edge(p, [["a", "b"]])


# ---- the fast and slow passes agree -------------------------------------------------------------

@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="0123456789.eE+-naifty", min_size=1, max_size=7))
def test_token_grammar_matches_loadtxt(token):
    def loads(dtype):
        try:
            np.loadtxt(io.StringIO(f"0 {token}\n"), dtype=dtype, ndmin=2)
            return True
        except ValueError:
            return False

    assert is_number(token) == loads(np.float64)
    assert (_INT_RE.fullmatch(token) is not None) == loads(np.int64)


MUTATIONS = st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(
    ["", "0", "1", "9", ".", "-", "e", "x", "#", " ", "\n", "nan", "\t", "2.5", "-1"])),
    min_size=1, max_size=4)


@settings(max_examples=200, deadline=None)
@given(MUTATIONS, st.booleans())
def test_corrupted_files_raise_format_error_only(tmp_path_factory, mutations, replace):
    """Whatever is broken, the reader either succeeds or names a line; it never disagrees."""
    base = tmp_path_factory.mktemp("fuzz")
    node = list("5 2 1 1\n1 0 0 0.5 1\n2 1 0 1.5 1\n3 1 1 2.5 0\n4 0 1 3.5 0\n5 .5 .5 9 0\n")
    ele = list("4 3\n1 5 1 2\n2 5 2 3\n3 5 3 4\n4 5 4 1\n")
    for text, name, reader, kwargs in ((node, "f.node", read_node, {}),
                                       (ele, "f.ele", read_ele, {"num_points": 5})):
        for position, piece in mutations:
            k = position % (len(text) + 1)
            text[k:k + int(replace)] = list(piece)
        (base / name).write_text("".join(text))
        try:
            reader(base / name, **kwargs)
        except FormatError as err:
            assert "internal" not in str(err)
            assert str(err).startswith(f"{base / name}")
