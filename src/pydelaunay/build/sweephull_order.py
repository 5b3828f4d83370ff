"""The sweep-hull's seed and point order, and an exact sort by a float key, shared with
``flip.py``.

D. Sinclair, *S-hull* (arXiv:1604.03507), section 2: the seed triangle near the centre of
the points, then the points by their distance from its circumcentre. Everything here is
floating point and only changes speed, never the triangulation (``sweephull.py`` inserts
a point out of order exactly, see its fallback), except ``sorted_order``'s tie-breaks,
which are exact comparisons.

``sorted_order``: numpy's sort of the float key (as fast as a three-pass radix sort of
32-bit keys, measured), then an exact comparison sort of each run of equal keys by
(key, x, y, row): the order of ``np.lexsort((rows, y, x, key))`` at a third of the cost
(the runs are short on most inputs; a long one, as on a grid's equal x, costs a merge sort
of its length).
"""
import math

import numpy as np
from numba import njit

from .incremental import ALL_COLLINEAR, OK, SINGLE_POINT

INSERTION_RUN = 16       # runs of equal 32-bit keys up to this length: insertion sort


# ---------------------------------------------------------------------------------------
# the seed (floating point: it only changes speed)
def unit_scale(xmin, xmax, ymin, ymax):
    """A power of two bringing the largest coordinate magnitude near 1: the squared
    distances below neither overflow nor underflow (exact scaling, only for the order)."""
    big = max(-xmin, xmax, -ymin, ymax)
    if big == 0.0:
        return 1.0
    return math.ldexp(1.0, -math.frexp(big)[1])


@njit(cache=True, inline="always")
def seed_triangle(pts, scale, cx, cy, orient):
    """The seed triangle: the point nearest ``(cx, cy)`` (the bounding box's centre, in
    scaled coordinates), its nearest distinct point, and the point making with them the
    smallest circumcircle (among those not collinear with them, exactly). Returns
    ``(status, i0, i1, i2)`` counter-clockwise."""
    n = pts.shape[0]
    i0 = 0
    best = np.inf
    for i in range(n):
        d = (pts[i, 0] * scale - cx) ** 2 + (pts[i, 1] * scale - cy) ** 2
        if d < best:
            best = d
            i0 = i
    ax = pts[i0, 0]
    ay = pts[i0, 1]
    i1 = -1
    best = np.inf
    for i in range(n):
        if pts[i, 0] == ax and pts[i, 1] == ay:
            continue
        d = ((pts[i, 0] - ax) * scale) ** 2 + ((pts[i, 1] - ay) * scale) ** 2
        if i1 < 0 or d < best:
            best = d
            i1 = i
    if i1 < 0:
        return SINGLE_POINT, i0, 0, 0
    bx = pts[i1, 0]
    by = pts[i1, 1]
    i2 = -1
    best = np.inf
    for i in range(n):
        r = circumradius2(ax * scale, ay * scale, bx * scale, by * scale,
                          pts[i, 0] * scale, pts[i, 1] * scale)
        if r < best:
            # the rounded radius may be finite for exactly collinear points: check
            o, x = orient(ax, ay, bx, by, pts[i, 0], pts[i, 1])
            if o != 0.0:
                best = r
                i2 = i
    if i2 < 0:
        # why: no finite rounded radius (nearly collinear points); any exact non-collinear
        # third point will do, else the input is collinear
        for i in range(n):
            o, x = orient(ax, ay, bx, by, pts[i, 0], pts[i, 1])
            if o != 0.0:
                i2 = i
                break
    if i2 < 0:
        return ALL_COLLINEAR, i0, i1, 0
    o, x = orient(ax, ay, bx, by, pts[i2, 0], pts[i2, 1])
    if o < 0.0:
        return OK, i0, i2, i1
    return OK, i0, i1, i2


@njit(cache=True, inline="always")
def _circumcenter_offset(ax, ay, bx, by, cx, cy):
    """The circumcentre of a, b, c minus a, in floating point; ``(inf, inf)`` when the
    rounded determinant is 0."""
    dx = bx - ax
    dy = by - ay
    ex = cx - ax
    ey = cy - ay
    bl = dx * dx + dy * dy
    cl = ex * ex + ey * ey
    det = dx * ey - dy * ex
    if det == 0.0:
        return np.inf, np.inf
    d = 0.5 / det
    return (ey * bl - dy * cl) * d, (dx * cl - ex * bl) * d


@njit(cache=True, inline="always")
def circumradius2(ax, ay, bx, by, cx, cy):
    """Squared circumradius of a, b, c in floating point (inf when collinear)."""
    x, y = _circumcenter_offset(ax, ay, bx, by, cx, cy)
    return x * x + y * y


@njit(cache=True)
def circumcenter(ax, ay, bx, by, cx, cy):
    """The circumcentre of a, b, c in floating point (their centroid when the rounded
    determinant is 0)."""
    x, y = _circumcenter_offset(ax, ay, bx, by, cx, cy)
    if x == np.inf:
        # why: exactly non-collinear but rounded to collinear: any centre gives an order
        return (ax + bx + cx) / 3.0, (ay + by + cy) / 3.0
    return ax + x, ay + y


@njit(cache=True, nogil=True)
def distances(pts, scale, cx, cy, i0, i1, i2, out):
    """Squared distances from the centre (scaled coordinates); -1 for the seed, which goes
    first."""
    for i in range(pts.shape[0]):
        out[i] = (pts[i, 0] * scale - cx) ** 2 + (pts[i, 1] * scale - cy) ** 2
    out[i0] = -1.0
    out[i1] = -1.0
    out[i2] = -1.0


# ---------------------------------------------------------------------------------------
# the radix sort by a float key, ties by (x, y, row)
@njit(cache=True, inline="always")
def _before(key, pts, r, s):
    """Whether row ``r`` goes strictly before row ``s``: by (key, x, y, row)."""
    if key[r] != key[s]:
        return key[r] < key[s]
    if pts[r, 0] != pts[s, 0]:
        return pts[r, 0] < pts[s, 0]
    if pts[r, 1] != pts[s, 1]:
        return pts[r, 1] < pts[s, 1]
    return r < s


@njit(cache=True, inline="always")
def _insertion(order, i, j, key, pts):
    for a in range(i + 1, j):
        r = order[a]
        b = a
        while b > i and _before(key, pts, r, order[b - 1]):
            order[b] = order[b - 1]
            b -= 1
        order[b] = r


@njit(cache=True)
def _merge_sort(order, i, j, key, pts, tmp):
    """Sort ``order[i:j]`` by ``_before``: insertion sort of blocks, then bottom-up merges
    through ``tmp`` (at least ``j - i`` entries)."""
    n = j - i
    for s in range(i, j, INSERTION_RUN):
        _insertion(order, s, min(s + INSERTION_RUN, j), key, pts)
    src = order[i:j]
    dst = tmp[:n]
    width = INSERTION_RUN
    passes = 0
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = min(lo + width, n)
            hi = min(lo + 2 * width, n)
            a = lo
            b = mid
            for k in range(lo, hi):
                # stable: from the left block unless the right one's is strictly before
                if b >= hi or (a < mid and not _before(key, pts, src[b], src[a])):
                    dst[k] = src[a]
                    a += 1
                else:
                    dst[k] = src[b]
                    b += 1
        src, dst = dst, src
        width *= 2
        passes += 1
    if passes % 2 == 1:
        # why: after an odd number of passes the sorted run is in tmp
        for k in range(n):
            order[i + k] = tmp[k]


@njit(cache=True, nogil=True)
def _sort_runs(order, key, pts, tmp):
    """Sort each run of equal keys in ``order`` (sorted by ``key``) by (key, x, y, row);
    ``tmp``: scratch of ``order``'s length. Returns the number of rows in runs."""
    n = order.shape[0]
    moved = 0
    i = 0
    while i < n:
        j = i + 1
        k = key[order[i]]
        while j < n and key[order[j]] == k:
            j += 1
        if j - i > 1:
            moved += j - i
        if j - i <= INSERTION_RUN:
            if j - i > 1:
                _insertion(order, i, j, key, pts)
        else:
            _merge_sort(order, i, j, key, pts, tmp)
        i = j
    return moved


def sorted_order(key, pts):
    """The rows of ``pts`` sorted by (``key``, x, y, row), exactly (int64).

    ``key``: finite float64, one entry per row. numpy's unstable sort of the keys alone
    (vectorised), then the ties in (x, y, row) order: a few of them on most inputs."""
    order = np.argsort(key)
    _sort_runs(order, key, pts, np.empty(order.shape[0], dtype=np.int64))
    return order


@njit(cache=True, nogil=True)
def bounds(pts):
    """``(xmin, xmax, ymin, ymax)`` of the non-empty ``pts``."""
    xmin = pts[0, 0]
    xmax = xmin
    ymin = pts[0, 1]
    ymax = ymin
    for i in range(pts.shape[0]):
        xmin = min(xmin, pts[i, 0])
        xmax = max(xmax, pts[i, 0])
        ymin = min(ymin, pts[i, 1])
        ymax = max(ymax, pts[i, 1])
    return xmin, xmax, ymin, ymax


@njit(cache=True, nogil=True)
def gather_into(pts, order, out):
    """``out[i] = pts[order[i]]`` (GIL released, for the halves' threads)."""
    for i in range(order.shape[0]):
        j = order[i]
        out[i, 0] = pts[j, 0]
        out[i, 1] = pts[j, 1]
