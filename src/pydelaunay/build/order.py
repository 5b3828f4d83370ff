"""Spatial insertion orders shared by the construction algorithms.

Biased randomized insertion order (BRIO) with a Hilbert-curve sort inside each round:
N. Amenta, S. Choi, G. Rote, *Incremental constructions con BRIO*, SoCG 2003. Each point
is put in round ``r`` with probability halving towards the first round (the last round
holds about half of the points); within a round points follow the Hilbert curve, so that
consecutive insertions are close and the walking point location takes a few steps, while
the rounds keep the randomisation that bounds the expected number of flips.

The order only changes speed: the triangulation built on it is unique (ties are broken
by a symbolic perturbation that depends on coordinates only), so ``seed`` never changes
the result.
"""
import numpy as np
from numba import njit

HILBERT_BITS = 16          # cells per axis: 2**16; the key uses 32 bits
RADIX_BITS = 11            # 2048 buckets per pass: the histogram stays in L1
SMALL_SORT = 32            # up to this many keys radix_argsort sorts by insertion
FIRST_ROUND_SIZE = 64      # points expected in the first BRIO round


def _hilbert_tables():
    """Tables that advance the Hilbert curve four levels (a nibble of x and of y) at a time.

    A state is the symmetry of the square (swap, complement x, complement y) that maps the
    input's lower bits into the current sub-square's frame; one level reads the quadrant
    (ax, ay) in that frame, emits the digit (3 ax) xor ay and composes the rotation of the
    classic curve (swap when ay == 0, and complement both when moreover ax == 1).
    """
    out = np.zeros((8, 256), dtype=np.int64)
    nxt = np.zeros((8, 256), dtype=np.int64)
    for state in range(8):
        for idx in range(256):
            xn, yn = idx >> 4, idx & 15
            sw, cx, cy = state >> 2, (state >> 1) & 1, state & 1
            digits = 0
            for level in range(3, -1, -1):
                bx = ((xn >> level) & 1) ^ cx
                by = ((yn >> level) & 1) ^ cy
                ax, ay = (by, bx) if sw else (bx, by)
                digits = (digits << 2) | ((3 * ax) ^ ay)
                if ay == 0:
                    if ax == 1:
                        cx, cy = cx ^ 1, cy ^ 1
                    sw ^= 1
            out[state, idx] = digits
            nxt[state, idx] = (sw << 2) | (cx << 1) | cy
    return out, nxt


_HILBERT_OUT, _HILBERT_NEXT = _hilbert_tables()


@njit(cache=True)
def _hilbert_index(x, y):
    """Position of the cell (x, y), 0 <= x, y < 2**16, along the Hilbert curve."""
    d = 0
    state = 0
    for sh in (12, 8, 4, 0):
        idx = (((x >> sh) & 15) << 4) | ((y >> sh) & 15)
        d = (d << 8) | _HILBERT_OUT[state, idx]
        state = _HILBERT_NEXT[state, idx]
    return d


@njit(cache=True)
def _splitmix64(z):
    z = (z + np.uint64(0x9E3779B97F4A7C15))
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def point_bounds(points, lo, hi):
    """The bounds ``(xmin, xmax, ymin, ymax)`` of rows ``lo..hi-1`` (at least one) and the
    smallest nonzero and the largest coordinate magnitude (inf and 0 when every coordinate
    is 0), in one pass over the rows."""
    xmin = xmax = points[lo, 0]
    ymin = ymax = points[lo, 1]
    low = np.inf
    high = 0.0
    for i in range(lo, hi):
        x = points[i, 0]
        y = points[i, 1]
        xmin = min(xmin, x)
        xmax = max(xmax, x)
        ymin = min(ymin, y)
        ymax = max(ymax, y)
        ax = abs(x)
        ay = abs(y)
        high = max(high, max(ax, ay))
        low = min(low, min(ax if ax != 0.0 else np.inf, ay if ay != 0.0 else np.inf))
    return xmin, xmax, ymin, ymax, low, high


@njit(cache=True, _nrt=False)
def brio_keys(points, seed, keys):
    """Write sort keys ``(round << 2 b) | hilbert_b`` (uint32) for every row of finite
    ``points`` into ``keys``.

    ``b`` levels of the Hilbert curve are kept below the round number so that the key fits
    31 bits (three radix passes); returns the number of significant bits.
    """
    n = points.shape[0]
    if n == 0:
        return 0
    xmin, xmax, ymin, ymax, _, _ = point_bounds(points, 0, n)
    # one scale for both axes keeps the curve's cells square; the extent is computed
    # with halves so that a span of two huge values of opposite sign cannot overflow
    span = max(0.5 * xmax - 0.5 * xmin, 0.5 * ymax - 0.5 * ymin)
    cells = float((1 << HILBERT_BITS) - 1)
    scale = 0.0
    if span > 0.0:
        scale = 0.5 * cells / span
    rounds = 1
    while (FIRST_ROUND_SIZE << rounds) < n and rounds < 30:
        rounds += 1
    round_bits = 1
    while (1 << round_bits) < rounds:
        round_bits += 1
    levels = min(HILBERT_BITS, (31 - round_bits) // 2)
    drop = 2 * (HILBERT_BITS - levels)
    s = np.uint64(seed)
    for i in range(n):
        qx = int((0.5 * points[i, 0] - 0.5 * xmin) * scale)
        qy = int((0.5 * points[i, 1] - 0.5 * ymin) * scale)
        qx = min(max(qx, 0), (1 << HILBERT_BITS) - 1)
        qy = min(max(qy, 0), (1 << HILBERT_BITS) - 1)
        h = _hilbert_index(qx, qy) >> drop
        # trailing zeros of a hash: 0 with probability 1/2, 1 with 1/4, ...
        r = _splitmix64(s + np.uint64(i))
        tz = 0
        while tz < rounds - 1 and (r & np.uint64(1)) == 0:
            r >>= np.uint64(1)
            tz += 1
        rnd = rounds - 1 - tz
        keys[i] = np.uint32((rnd << (2 * levels)) | h)
    return round_bits + 2 * levels


@njit(cache=True)
def radix_argsort(keys, bits, order, k_out, o_out):
    """Stable LSD radix argsort of uint32 ``keys`` < 2**bits; on return ``keys`` holds the
    keys in sorted order.

    ``order``, ``k_out`` and ``o_out`` are scratch of the keys' length; returns the
    permutation (one of ``order`` and ``o_out``). See ``radix_sort_pairs``.
    """
    n = keys.shape[0]
    for i in range(n):
        order[i] = i
    if n <= SMALL_SORT:
        # a few keys: an insertion sort, stable as the radix passes are (so the same
        # permutation) but without their histograms of 2**RADIX_BITS counters
        for i in range(1, n):
            k = keys[i]
            v = order[i]
            j = i - 1
            while j >= 0 and keys[j] > k:
                keys[j + 1] = keys[j]
                order[j + 1] = order[j]
                j -= 1
            keys[j + 1] = k
            order[j + 1] = v
        return order
    k_in, order = radix_sort_pairs(keys, order, bits, k_out, o_out)
    if k_in is not keys:
        for i in range(n):
            keys[i] = k_in[i]
    return order


@njit(cache=True, nogil=True)
def radix_sort_pairs(keys, values, bits, k_tmp, v_tmp):
    """Stable LSD radix sort of unsigned ``keys`` < 2**bits, each carrying its ``values``
    entry; returns the sorted keys and values (each either the input or the scratch array
    ``k_tmp`` / ``v_tmp`` of the same length and type; the other is clobbered).

    Keys travel with their values so that every pass reads sequentially; the histograms
    of all passes are counted in one read, and a pass on a constant digit is skipped.
    """
    n = keys.shape[0]
    passes = (bits + RADIX_BITS - 1) // RADIX_BITS
    if n < 2 or passes == 0:
        return keys, values
    nb = 1 << RADIX_BITS
    mask = np.uint32(nb - 1)
    count = np.zeros((passes, nb), dtype=np.int64)
    for i in range(n):
        k = keys[i]
        for q in range(passes):
            count[q, np.int64((k >> np.uint32(q * RADIX_BITS)) & mask)] += 1
    k_in = keys
    v_in = values
    k_out = k_tmp
    v_out = v_tmp
    start = np.empty(nb, dtype=np.int64)
    for q in range(passes):
        if count[q].max() == n:  # a constant digit needs no pass
            continue
        total = 0
        for b in range(nb):
            start[b] = total
            total += count[q, b]
        sh = np.uint32(q * RADIX_BITS)
        for i in range(n):
            k = k_in[i]
            b = np.int64((k >> sh) & mask)
            j = start[b]
            start[b] = j + 1
            k_out[j] = k
            v_out[j] = v_in[i]
        k_in, k_out = k_out, k_in
        v_in, v_out = v_out, v_in
    return k_in, v_in


def gather_rows(points, order):
    """``points[order]`` as a new C-contiguous array (numpy's fancy indexing is slower)."""
    out = np.empty((order.shape[0], 2), dtype=np.float64)
    return _gather(points, order, out)


@njit(cache=True)
def _gather(points, order, out):
    for i in range(order.shape[0]):
        j = order[i]
        out[i, 0] = points[j, 0]
        out[i, 1] = points[j, 1]
    return out


# a run of more points than this sharing one Hilbert cell (of one round) is sorted again
# inside its own bounding box
RUN_LIMIT = 32


@njit(cache=True)
def _sort_run(points, order, i, j, depth):
    """Hilbert-sort ``order[i:j]`` inside the run's own bounding box, again inside any cell
    still holding more than ``RUN_LIMIT`` of them, ``depth`` levels deep."""
    stack_i = [i]
    stack_j = [j]
    stack_d = [depth]
    while len(stack_i) > 0:
        i = stack_i.pop()
        j = stack_j.pop()
        d = stack_d.pop()
        xmin = points[order[i], 0]
        xmax = xmin
        ymin = points[order[i], 1]
        ymax = ymin
        for q in range(i, j):
            x = points[order[q], 0]
            y = points[order[q], 1]
            xmin = min(xmin, x)
            xmax = max(xmax, x)
            ymin = min(ymin, y)
            ymax = max(ymax, y)
        span = max(0.5 * xmax - 0.5 * xmin, 0.5 * ymax - 0.5 * ymin)
        if span == 0.0:
            continue                  # why: all equal (duplicates): any order will do
        scale = 0.5 * float((1 << HILBERT_BITS) - 1) / span
        keys = np.empty(j - i, dtype=np.uint64)
        for q in range(i, j):
            qx = int((0.5 * points[order[q], 0] - 0.5 * xmin) * scale)
            qy = int((0.5 * points[order[q], 1] - 0.5 * ymin) * scale)
            qx = min(max(qx, 0), (1 << HILBERT_BITS) - 1)
            qy = min(max(qy, 0), (1 << HILBERT_BITS) - 1)
            keys[q - i] = np.uint64(_hilbert_index(qx, qy))
        perm = np.argsort(keys, kind="mergesort")
        moved = order[i:j][perm]
        sk = keys[perm]
        for q in range(i, j):
            order[q] = moved[q - i]
        if d <= 1:
            continue
        a = 0
        while a < j - i:
            b = a + 1
            while b < j - i and sk[b] == sk[a]:
                b += 1
            if b - a > RUN_LIMIT:
                stack_i.append(i + a)
                stack_j.append(i + b)
                stack_d.append(d - 1)
            a = b


@njit(cache=True)
def refine_runs(points, order, sorted_keys):
    """Why: a tight cluster far from the other points falls into one Hilbert cell of the
    whole set's bounding box, and its points would arrive in no spatial order at all (walks
    across the cluster: 17 s for 300,000 points within 1e-9 plus one point at distance 1).
    Each run of more than ``RUN_LIMIT`` equal keys (``sorted_keys[i]`` the key of
    ``order[i]``) is sorted again inside its own bounding box."""
    n = order.shape[0]
    a = 0
    while a < n:
        k = sorted_keys[a]
        b = a + 1
        while b < n and sorted_keys[b] == k:
            b += 1
        if b - a > RUN_LIMIT:
            _sort_run(points, order, a, b, 4)
        a = b


BRIO_SEED = 0x5EED          # the default insertion order's seed


@njit(cache=True)
def brio_order(points, seed, keys, order, k_out, o_out):
    """:func:`insertion_order` on the caller's scratch (``keys`` and ``k_out`` uint32,
    ``order`` and ``o_out`` int64, one entry per point): the BRIO keys, their radix
    argsort, then every run of more than ``RUN_LIMIT`` equal keys sorted again. Returns the
    permutation (one of ``order`` and ``o_out``); ``keys`` ends sorted."""
    bits = brio_keys(points, seed, keys)
    perm = radix_argsort(keys, bits, order, k_out, o_out)
    # a run longer than RUN_LIMIT has equal keys RUN_LIMIT places apart
    for i in range(keys.shape[0] - RUN_LIMIT):
        if keys[RUN_LIMIT + i] == keys[i]:
            refine_runs(points, perm, keys)
            break
    return perm


def insertion_order(points, seed=BRIO_SEED):
    """Indices of ``points`` in BRIO/Hilbert order (a permutation, int64).

    The arrays are allocated by numpy, which asks for transparent huge pages (fewer page
    faults than numba's allocator on large inputs)."""
    n = points.shape[0]
    return brio_order(points, np.int64(seed), np.empty(n, dtype=np.uint32),
                      np.empty(n, dtype=np.int64), np.empty(n, dtype=np.uint32),
                      np.empty(n, dtype=np.int64))
