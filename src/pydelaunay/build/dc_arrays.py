"""Sorting, duplicates and the public arrays of divide and conquer (``divide_conquer.py``).

Morton keys of the points' cells on a 2^16 x 2^16 grid (the cuts of Dwyer's alternating
divide and conquer are binary searches in them), the gather of the sorted rows, adjacent
duplicates dropped, and the extraction of the faces of the quad-edge structure into
``triangles`` / ``neighbors``.
"""
import numpy as np
from numba import njit

from .order import radix_sort_pairs

KEY_BITS = 32            # cells: 2^16 per axis
# gaps of the shell sort of a cell's points (Ciura's sequence, extended by 2.25)
_gaps = [1, 4, 10, 23, 57, 132, 301, 701]
while _gaps[-1] < 2 ** 31:
    _gaps.append(int(_gaps[-1] * 2.25))
SHELL_GAPS = tuple(reversed(_gaps))

# ---------------------------------------------------------------------------------------
# sorting, duplicates and the public arrays
@njit(cache=True)
def _cell_keys(points, xmin, xmax, ymin, ymax, keys):
    """Morton keys (uint32) of the points' cells on a 2^16 x 2^16 grid over their bounding
    square (the bounds given): bit 2k+1 is bit k of the column, bit 2k bit k of the row.
    Every step (halving, subtraction, scaling, truncation) is monotone, so a smaller column
    means a smaller x and a cut between cells separates the points exactly."""
    n = points.shape[0]
    # halves: the extent of two huge values of opposite sign cannot overflow
    span = max(0.5 * xmax - 0.5 * xmin, 0.5 * ymax - 0.5 * ymin)
    top = (1 << (KEY_BITS // 2)) - 1
    scale = 0.0
    if span > 0.0:
        # (the offsets below are halved as the span is: the cells cover the square)
        scale = top / span
    for i in range(n):
        cx = min(max(int((0.5 * points[i, 0] - 0.5 * xmin) * scale), 0), top)
        cy = min(max(int((0.5 * points[i, 1] - 0.5 * ymin) * scale), 0), top)
        keys[i] = np.uint32((_spread_bits(cx) << 1) | _spread_bits(cy))


@njit(cache=True, inline="always")
def _spread_bits(c):
    """Bit k of the 16-bit ``c`` moved to bit 2k (the others 0), by four shift-and-mask
    steps of halving width."""
    c = (c | (c << 8)) & 0x00FF00FF
    c = (c | (c << 4)) & 0x0F0F0F0F
    c = (c | (c << 2)) & 0x33333333
    return (c | (c << 1)) & 0x55555555


@njit(cache=True, _nrt=False)
def sort_key_runs(points, labels, keys):
    """Put each run of equal ``keys`` (sorted; ``keys[i]`` the key of row ``i``) in (x, y)
    order, moving the rows of ``points`` and ``labels`` in place, so that equal points,
    which have equal keys, come in a row. Returns the number of rows in runs. Shell sort
    (Ciura's gaps, extended by factors 2.25): runs are short (on uniform points a few
    hundred pairs in a million rows), and a long one (many points in one cell) costs about
    its length^1.3. Only the rows of runs are read twice: a single row is skipped."""
    n = keys.shape[0]
    moved = 0
    i = 0
    while i < n:
        j = i + 1
        while j < n and keys[j] == keys[i]:
            j += 1
        if j - i > 1:
            moved += j - i
            for g in SHELL_GAPS:
                if g >= j - i:
                    continue
                for a in range(i + g, j):
                    x = points[a, 0]
                    y = points[a, 1]
                    r = labels[a]
                    b = a
                    while b - g >= i:
                        c = b - g
                        if points[c, 0] < x or (points[c, 0] == x and points[c, 1] <= y):
                            break
                        points[b, 0] = points[c, 0]
                        points[b, 1] = points[c, 1]
                        labels[b] = labels[c]
                        b = c
                    points[b, 0] = x
                    points[b, 1] = y
                    labels[b] = r
        i = j
    return moved


@njit(cache=True, nogil=True)
def sort_gather(points, k, rows, spts, labels, skeys):
    """``spts``, ``labels`` and ``skeys``: the points of the input ``rows`` (int32), their
    rows and their keys ``k``, sorted stably by key (``order.radix_sort_pairs``, with
    ``skeys`` and ``labels`` as its scratch; ``k`` and ``rows`` are clobbered). Each key
    travels with its row, so the gather reads only the points out of order."""
    ks, rs = radix_sort_pairs(k, rows, KEY_BITS, skeys, labels)
    for i in range(ks.shape[0]):
        r = rs[i]
        spts[i, 0] = points[r, 0]
        spts[i, 1] = points[r, 1]
        labels[i] = r
        skeys[i] = ks[i]


@njit(cache=True)
def _drop_duplicates(spts, labels, skeys, dup_rows):
    """Compact the rows (sorted by cell, and in (x, y) order within a cell), dropping the
    duplicates (adjacent), each one's representative row recorded in ``dup_rows``.
    Returns the number of distinct points (the first rows)."""
    m = 0
    for i in range(spts.shape[0]):
        x = spts[i, 0]
        y = spts[i, 1]
        r = labels[i]
        if m > 0 and spts[m - 1, 0] == x and spts[m - 1, 1] == y:
            dup_rows[r] = labels[m - 1]
            continue
        spts[m, 0] = x
        spts[m, 1] = y
        labels[m] = r
        skeys[m] = skeys[i]
        m += 1
    return m


@njit(cache=True)
def _outer_face(q, e0, hull):
    """Write the hull (counter-clockwise, rows of the sorted points) walking the outer face
    from the counter-clockwise hull edge ``e0``; returns its length."""
    start = e0 ^ 1
    e = start
    h = 0
    while True:
        hull[h] = q[4 * e]
        h += 1
        e = q[4 * (e ^ 1) + 2]
        if e == start:
            break
    # the outer face runs clockwise
    for k in range(h // 2):
        t = hull[k]
        hull[k] = hull[h - 1 - k]
        hull[h - 1 - k] = t
    return h


@njit(cache=True)
def _extract(q, nslots, e0, labels, triangles, neighbors):
    """Number the triangles (every face but the outer one) and write the public arrays in
    one pass over the edges. ``q[4e + 3]`` (-2 from ``_make_edge``) receives the corner
    ``4t + k`` of edge ``e`` in its triangle ``t`` (it is opposite corner ``k``), or -1 on
    the outer face, so that the second side of an edge links both triangles. Returns the
    triangle count."""
    e = e0 ^ 1
    while q[4 * e + 3] != -1:
        q[4 * e + 3] = -1
        e = q[4 * (e ^ 1) + 2]
    m = 0
    for e in range(2 * nslots):
        if q[4 * e + 3] != -2 or q[4 * e] < 0:
            continue
        e1 = q[4 * (e ^ 1) + 2]
        e2 = q[4 * (e1 ^ 1) + 2]
        triangles[m, 0] = labels[q[4 * e]]
        triangles[m, 1] = labels[q[4 * e1]]
        triangles[m, 2] = labels[q[4 * e2]]
        # edge e = v0 -> v1 is opposite corner 2, e1 opposite 0, e2 opposite 1
        for k in range(3):
            x = e1 if k == 0 else (e2 if k == 1 else e)
            q[4 * x + 3] = 4 * m + k
            c = q[4 * (x ^ 1) + 3]
            if c == -1:
                neighbors[m, k] = -1
            elif c >= 0:
                neighbors[m, k] = c >> 2
                neighbors[c >> 2, c & 3] = m
        m += 1
    return m
