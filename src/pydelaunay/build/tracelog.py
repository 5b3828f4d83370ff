"""The event log the construction kernels fill when they are asked to trace themselves.

The build kernels' inlined bodies take an optional trailing ``log``. Every helper below
dispatches on its type when numba compiles the caller: for ``None`` (the default) it is an
empty function, which LLVM removes, so the ordinary path compiles to the same loop as
before; the traced entry points (``triangulate_traced`` and the like) pass an array. Why not
``if log is not None:`` branches in the kernels: numba prunes them only after inlining,
one re-typing of the whole function per branch, which made the cold compile of the history
DAG six times longer.

The log is an int32 array of shape (capacity, 5). Row 0 holds the number of rows written
after it (``log[0, 0]``); rows past the capacity are counted but not written, so the caller
sees an overflow (``rows_used(log) >= capacity``) and runs again with a larger log
(``triangulation/trace.py`` does). Each following row is either

* an event header ``(kind, vertex, e0, e1, info)``: ``kind`` > 0 indexes ``KINDS``,
  ``vertex`` the point concerned, ``(e0, e1)`` an edge (``NONE`` when there is none) and
  ``info`` a count whose meaning depends on the kind (walk steps, cavity size, ...), or
* a triangle or edge record belonging to the last header: ``(REMOVED | ADDED | TOUCHED, a,
  b, c, 0)`` a triangle (counter-clockwise vertex triple) removed, added or only inspected;
  ``(EDGE_ADDED | EDGE_REMOVED, a, b, NONE, 0)`` an edge, for the edge-based divide and
  conquer.

Vertices are the kernel's rows, which the build module's ``triangulate`` maps to input rows
(``relabel``) before returning; negative vertices are the algorithms' own: ``GHOST`` (-1),
and the history DAG's symbolic bounding vertices -2, -3, -4.
"""
import numpy as np
from numba import njit, types
from numba.extending import overload

KINDS = ("", "start", "locate", "dag-test", "split-triangle", "split-edge", "legalize",
         "flip", "duplicate", "cavity", "hull-step", "hull-flip", "empty-circle", "facet",
         "leaf", "merge", "merge-step", "delete-edge")
(K_START, K_LOCATE, K_DAG_TEST, K_SPLIT_TRIANGLE, K_SPLIT_EDGE, K_LEGALIZE, K_FLIP,
 K_DUPLICATE, K_CAVITY, K_HULL_STEP, K_HULL_FLIP, K_EMPTY_CIRCLE, K_FACET, K_LEAF, K_MERGE,
 K_MERGE_STEP, K_DELETE_EDGE) = range(1, len(KINDS))

REMOVED = -1
ADDED = -2
TOUCHED = -3
EDGE_ADDED = -4
EDGE_REMOVED = -5
NONE = -(1 << 30)        # "no vertex / no edge" in a header


def new_log(capacity):
    """An empty log with room for ``capacity - 1`` rows."""
    log = np.zeros((max(int(capacity), 2), 5), dtype=np.int32)
    return log


def rows_used(log):
    """The rows the kernel asked for (may exceed the capacity: then run again)."""
    return int(log[0, 0])


def relabel(log, labels):
    """Map the kernel rows in ``log`` (vertices >= 0) to ``labels[row]``, in place."""
    n = min(rows_used(log), log.shape[0] - 1)
    body = log[1:n + 1, 1:4]
    real = body >= 0
    body[real] = np.asarray(labels)[body[real]]



@njit(cache=True, inline="always")
def _row(log, a, b, c, d, e):
    i = log[0, 0] + 1
    log[0, 0] = i
    if i < log.shape[0]:
        log[i, 0] = a
        log[i, 1] = b
        log[i, 2] = c
        log[i, 3] = d
        log[i, 4] = e


def _log_helper(impl):
    """Turn ``impl(log, ...)`` (Python source numba compiles) into a function for jitted
    code that runs ``impl`` when ``log`` is an array and nothing when it is None."""
    code = impl.__code__
    names = ", ".join(code.co_varnames[:code.co_argcount])
    ns = {}
    exec(f"def noop({names}):\n    return None\n"
         f"def stub({names}):\n    raise TypeError('a tracelog helper is for jitted code')\n"
         f"def typer({names}):\n    return pick(log)\n", ns)

    def pick(log):
        if log is None or isinstance(log, (types.NoneType, types.Omitted)):
            return ns["noop"]
        return impl
    ns["pick"] = pick
    stub = ns["stub"]
    stub.__name__ = impl.__name__
    stub.__doc__ = impl.__doc__
    overload(stub)(ns["typer"])
    return stub


@_log_helper
def event(log, kind, v, e0, e1, info):
    """Start an event of ``kind`` at vertex ``v`` with edge ``(e0, e1)``."""
    _row(log, kind, v, e0, e1, info)


@_log_helper
def triangle(log, op, a, b, c):
    """Record triangle ``(a, b, c)`` with ``op`` (REMOVED, ADDED, TOUCHED)."""
    _row(log, op, a, b, c, 0)


@_log_helper
def slot(log, op, tv, t):
    """Record the triangle in slot ``t`` of the corner arrays ``tv`` with ``op``."""
    _row(log, op, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)


@_log_helper
def slots(log, op, tv, ts, m):
    """Record the triangles in slots ``ts[0 .. m-1]`` with ``op``."""
    for i in range(m):
        t = ts[i]
        _row(log, op, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)


@_log_helper
def edge(log, op, a, b):
    """Record edge ``a -> b`` with ``op`` (EDGE_ADDED, EDGE_REMOVED)."""
    _row(log, op, a, b, NONE, 0)


@_log_helper
def edge_begin(log, kind, p, tv, tn, c):
    """Header (with the edge opposite corner ``c``) and removal of the two triangles sharing
    that edge: the start of a flip or of an edge split (before it)."""
    t = c >> 2
    k = c - 4 * t
    _row(log, kind, p, tv[4 * t + (0 if k == 2 else k + 1)],
         tv[4 * t + (2 if k == 0 else k - 1)], 0)
    _row(log, REMOVED, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)
    u = tn[c] >> 2
    _row(log, REMOVED, tv[4 * u], tv[4 * u + 1], tv[4 * u + 2], 0)


@_log_helper
def flip_end(log, tv, c, j2):
    """The additions of a flip at corner ``c`` (after it), ``j2`` the corner it returned."""
    t = c >> 2
    _row(log, ADDED, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)
    u = j2 >> 2
    _row(log, ADDED, tv[4 * u], tv[4 * u + 1], tv[4 * u + 2], 0)


@_log_helper
def legalize(log, p, tv, c, illegal):
    """A legality test of the edge opposite corner ``c`` against ``p`` (info 1: illegal)."""
    t = c >> 2
    k = c - 4 * t
    _row(log, K_LEGALIZE, p, tv[4 * t + (0 if k == 2 else k + 1)],
         tv[4 * t + (2 if k == 0 else k - 1)], 1 if illegal else 0)


@_log_helper
def start(log, tv, ntri):
    """A "start" event adding the triangles in slots ``0 .. ntri-1``."""
    _row(log, K_START, NONE, NONE, NONE, 0)
    for t in range(ntri):
        _row(log, ADDED, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)


@_log_helper
def split_triangle_begin(log, p, tv, t):
    """Header and removal of splitting triangle ``t`` at ``p`` (before)."""
    _row(log, K_SPLIT_TRIANGLE, p, NONE, NONE, 0)
    _row(log, REMOVED, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)


@_log_helper
def added(log, tv, t0, t1, t2, t3):
    """The additions of a split: slots ``t0 .. t3`` (``t3`` < 0: a split in three)."""
    _row(log, ADDED, tv[4 * t0], tv[4 * t0 + 1], tv[4 * t0 + 2], 0)
    _row(log, ADDED, tv[4 * t1], tv[4 * t1 + 1], tv[4 * t1 + 2], 0)
    _row(log, ADDED, tv[4 * t2], tv[4 * t2 + 1], tv[4 * t2 + 2], 0)
    if t3 >= 0:
        _row(log, ADDED, tv[4 * t3], tv[4 * t3 + 1], tv[4 * t3 + 2], 0)


@_log_helper
def hull_chain(log, op, p, tv, hull_ghost, hull_next, a, b):
    """The ghosts outside the hull chain ``a -> ... -> b`` (sweep-hull), with ``op``;
    REMOVED also writes the "hull-step" header."""
    if op == REMOVED:
        _row(log, K_HULL_STEP, p, a, b, 0)
    u = a
    while u != b:
        t = hull_ghost[u]
        _row(log, op, tv[4 * t], tv[4 * t + 1], tv[4 * t + 2], 0)
        u = hull_next[u]
