"""Layered validation of a triangulation in the public array layout (CGAL's ``is_valid``).

Each kernel returns ``(code, index)`` for the first failure it meets (code 0: none), and
``check_triangulation`` turns that into a :class:`CheckError` naming what failed. The layers:

1. combinatorial: index ranges, distinct corners, neighbour symmetry, every directed edge
   used once, the boundary is one closed loop equal to ``hull``, Euler characteristic 1;
2. geometric: every triangle counter-clockwise by the exact ``orient2d``, the hull loop makes
   only left (or straight) turns and is x-monotone on its two chains (a convex polygon
   winding once), every distinct point is a vertex;
3. Delaunay: exact ``incircle`` <= 0 across every interior edge (locally Delaunay everywhere
   implies globally Delaunay: the Delaunay lemma, de Berg et al. Thm 9.8).

With all three, the triangles are a triangulation of the convex hull of the points: an
orientation-preserving map of a disk onto a region bounded by a simple convex curve covers
every point exactly once.
"""
import numpy as np
from numba import njit

from ..predicates import incircle, orient2d


class CheckError(AssertionError):
    """A triangulation failed ``check()``; the message says which test, where."""


@njit(cache=True)
def _combinatorial(n, triangles, neighbors, vertex_map):
    m = triangles.shape[0]
    for t in range(m):
        for k in range(3):
            v = triangles[t, k]
            if v < 0 or v >= n:
                return 1, t
            if vertex_map[v] != v:
                return 2, t
            u = neighbors[t, k]
            if u < -1 or u >= m:
                return 3, t
        if triangles[t, 0] == triangles[t, 1] or triangles[t, 1] == triangles[t, 2] \
                or triangles[t, 0] == triangles[t, 2]:
            return 4, t
    for t in range(m):
        for k in range(3):
            u = neighbors[t, k]
            if u < 0:
                continue
            a = triangles[t, (k + 1) % 3]
            b = triangles[t, (k + 2) % 3]
            found = False
            for j in range(3):
                if neighbors[u, j] == t and triangles[u, (j + 1) % 3] == b \
                        and triangles[u, (j + 2) % 3] == a:
                    found = True
            if not found:
                return 5, t
    return 0, 0


@njit(cache=True)
def _boundary_loop(n, triangles, neighbors, hull):
    """The boundary edges (neighbour -1) must be exactly the hull loop's edges, a -> b."""
    m = triangles.shape[0]
    h = hull.shape[0]
    succ = np.full(n, -1, dtype=np.int64)
    for i in range(h):
        v = hull[i]
        if v < 0 or v >= n or succ[v] != -1:
            return 6, i
        succ[v] = hull[(i + 1) % h]
    count = 0
    for t in range(m):
        for k in range(3):
            if neighbors[t, k] < 0:
                a = triangles[t, (k + 1) % 3]
                b = triangles[t, (k + 2) % 3]
                if succ[a] != b:
                    return 7, t
                count += 1
    if count != h:
        return 8, count
    return 0, 0


@njit(cache=True)
def _geometric(points, triangles, hull):
    for t in range(triangles.shape[0]):
        a = triangles[t, 0]
        b = triangles[t, 1]
        c = triangles[t, 2]
        if orient2d(points[a, 0], points[a, 1], points[b, 0], points[b, 1],
                    points[c, 0], points[c, 1]) <= 0.0:
            return 10, t
    h = hull.shape[0]
    for i in range(h):
        a = hull[i - 1] if i > 0 else hull[h - 1]
        b = hull[i]
        c = hull[(i + 1) % h]
        if orient2d(points[a, 0], points[a, 1], points[b, 0], points[b, 1],
                    points[c, 0], points[c, 1]) < 0.0:
            return 11, i
    # start at the lexicographically smallest hull vertex: a convex polygon winding once
    # rises lexicographically to its largest vertex and falls back, changing direction twice
    lo = 0
    for i in range(h):
        v = hull[i]
        w = hull[lo]
        if points[v, 0] < points[w, 0] or (points[v, 0] == points[w, 0]
                                           and points[v, 1] < points[w, 1]):
            lo = i
    changes = 0
    up = True
    for s in range(h):
        v = hull[(lo + s) % h]
        w = hull[(lo + s + 1) % h]
        rising = points[w, 0] > points[v, 0] or (points[w, 0] == points[v, 0]
                                                 and points[w, 1] > points[v, 1])
        if rising != up:
            changes += 1
            up = rising
    if changes != 1:
        return 12, changes
    return 0, 0


@njit(cache=True)
def _delaunay(points, triangles, neighbors):
    for t in range(triangles.shape[0]):
        for k in range(3):
            u = neighbors[t, k]
            if u < t:
                continue
            j = 0
            for jj in range(3):
                if neighbors[u, jj] == t:
                    j = jj
            a = triangles[t, 0]
            b = triangles[t, 1]
            c = triangles[t, 2]
            d = triangles[u, j]
            if incircle(points[a, 0], points[a, 1], points[b, 0], points[b, 1],
                        points[c, 0], points[c, 1], points[d, 0], points[d, 1]) > 0.0:
                return 20, t
    return 0, 0


_MESSAGES = {
    1: "triangle {i} has a vertex index out of range",
    2: "triangle {i} uses a point that was merged as a duplicate",
    3: "triangle {i} has a neighbour index out of range",
    4: "triangle {i} repeats a vertex",
    5: "triangle {i}: a neighbour does not point back across the shared edge",
    6: "hull position {i}: vertex out of range or repeated",
    7: "triangle {i} has a boundary edge that is not a hull edge (in hull order)",
    8: "the boundary has {i} edges but the hull loop has a different number",
    9: "the edges do not form a disk: {i}",
    10: "triangle {i} is not strictly counter-clockwise (exact orient2d <= 0)",
    11: "hull position {i} turns right: the hull is not convex",
    12: "the hull loop changes direction {i} times, not once each way: it is not one convex "
        "loop",
    13: "point {i} is neither a vertex nor merged into one",
    20: "triangle {i} has a neighbour's opposite vertex strictly inside its circumcircle "
        "(exact incircle > 0): not Delaunay",
}

LEVELS = ("combinatorial", "geometric", "delaunay")


def _fail(code, i):
    raise CheckError("check failed: " + _MESSAGES[code].format(i=i))


def check_triangulation(points, triangles, neighbors, hull, vertex_map, level="delaunay"):
    """Validate the arrays up to ``level`` (one of ``LEVELS``); raise CheckError on failure."""
    if level not in LEVELS:
        raise ValueError(f"level must be one of {LEVELS}, got {level!r}")
    depth = LEVELS.index(level)
    n = points.shape[0]
    for name, arr, width in (("triangles", triangles, 3), ("neighbors", neighbors, 3)):
        if arr.ndim != 2 or arr.shape[1] != width or arr.dtype != np.int32:
            raise CheckError(f"check failed: {name} must be an int32 (m, {width}) array, "
                             f"got {arr.dtype} {arr.shape}")
    if neighbors.shape != triangles.shape:
        raise CheckError("check failed: triangles and neighbors differ in shape")
    code, i = _combinatorial(n, triangles, neighbors, vertex_map)
    if code:
        _fail(code, i)
    m = triangles.shape[0]
    used = np.zeros(n, dtype=bool)
    used[triangles.ravel()] = True
    distinct = vertex_map == np.arange(n)
    if m:
        if not np.all(used == distinct):
            _fail(13, int(np.nonzero(used != distinct)[0][0]))
        if np.any(vertex_map[vertex_map] != vertex_map):
            raise CheckError("check failed: vertex_map does not map onto vertices")
        code, i = _boundary_loop(n, triangles, neighbors, hull.astype(np.int64))
        if code:
            _fail(code, i)
        directed = triangles[:, [0, 1, 2]].astype(np.int64) * n + triangles[:, [1, 2, 0]]
        if np.unique(directed).size != 3 * m:
            _fail(9, "a directed edge is used by two triangles")
        nv = int(distinct.sum())
        edges = (3 * m + hull.size) // 2
        if nv - edges + m != 1:
            _fail(9, f"V - E + F = {nv - edges + m}, not 1")
    if depth >= 1:
        if m:
            code, i = _geometric(points, triangles, hull.astype(np.int64))
            if code:
                _fail(code, i)
        same = points[vertex_map] == points
        if not np.all(same):
            raise CheckError("check failed: point "
                             f"{int(np.nonzero(~same.all(axis=1))[0][0])} is merged into a "
                             "vertex with other coordinates")
    if depth >= 2 and m:
        code, i = _delaunay(points, triangles, neighbors)
        if code:
            _fail(code, i)
