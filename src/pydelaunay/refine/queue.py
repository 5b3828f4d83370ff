"""The bad-triangle queue of Delaunay refinement: buckets by quality, worst first.

Triangle keeps its bad triangles in 4096 first-in first-out lists by the smallest angle
(Shewchuk 1996, *Triangle: engineering a 2D quality mesh generator*, section 5): pushing and
popping cost O(1), where a binary heap pays a chain of cache misses on every pop, and most
pops are of stale entries (the triangle was split or flipped since it was queued). Here the
key is the circumradius-to-shortest-edge ratio ``r`` (``quality.badness``); bucket
``floor(128 (log2 r + 1))``, so neighbouring buckets differ by 0.5 % in ``r``, and the
worst bucket is popped first, oldest entry first within it. Each entry remembers its
triangle's three vertices, so a stale one is recognised when popped (as in Triangle).

Layout: ``qent`` holds entries of ``ENTRY`` int32 (slot, three vertices, next in its list);
``qhead`` holds the ``NBUCKETS`` list heads, the ``NBUCKETS`` tails, then the highest
bucket that may be non-empty, the free list and the first never-used entry. An empty list
or the end of a list is -1.
"""
import math

import numpy as np
from numba import njit

NBUCKETS = 4096
ENTRY = 5
TOP = 2 * NBUCKETS          # qhead[TOP]: every bucket above it is empty
FREE = TOP + 1              # qhead[FREE]: a freed entry (a list through ``next``), or -1
BUMP = TOP + 2              # qhead[BUMP]: entries at or after it were never used


def new_queue(capacity):
    """An empty queue with room for ``capacity`` entries: ``(qent, qhead)``."""
    qhead = np.full(2 * NBUCKETS + 3, -1, dtype=np.int32)
    qhead[BUMP] = 0
    return np.empty(ENTRY * capacity, dtype=np.int32), qhead


def queue_capacity(qent):
    return qent.shape[0] // ENTRY


def grow_queue(qent, capacity):
    """``qent`` with room for ``capacity`` entries (the entries keep their indices)."""
    out = np.empty(ENTRY * capacity, dtype=np.int32)
    out[:qent.shape[0]] = qent
    return out


@njit(cache=True, inline="always")
def bucket_of(key):
    """The bucket of a ratio ``key > 0`` (``inf`` and huge ones in the last)."""
    if not key < 2.0 ** 30:
        return NBUCKETS - 1
    b = int(128.0 * (math.log2(key) + 1.0))
    if b < 0:
        return 0
    return min(b, NBUCKETS - 1)


@njit(cache=True, inline="always")
def queue_push(qent, qhead, nh, bucket, slot, a, b, c):
    """Append an entry to ``bucket``; returns the new count (room unchecked)."""
    e = qhead[FREE]
    if e >= 0:
        qhead[FREE] = qent[ENTRY * e + 4]
    else:
        e = qhead[BUMP]
        qhead[BUMP] = e + 1
    qent[ENTRY * e] = slot
    qent[ENTRY * e + 1] = a
    qent[ENTRY * e + 2] = b
    qent[ENTRY * e + 3] = c
    qent[ENTRY * e + 4] = -1
    tail = qhead[NBUCKETS + bucket]
    if tail >= 0:
        qent[ENTRY * tail + 4] = e
    else:
        qhead[bucket] = e
    qhead[NBUCKETS + bucket] = e
    if bucket > qhead[TOP]:
        qhead[TOP] = bucket
    return nh + 1


@njit(cache=True, inline="always")
def queue_pop(qent, qhead, nh):
    """Remove the oldest entry of the worst non-empty bucket (``nh > 0``), returning
    ``(nh, bucket, slot, a, b, c)``."""
    top = qhead[TOP]
    while qhead[top] < 0:
        top -= 1
    qhead[TOP] = top
    e = qhead[top]
    nxt_ = qent[ENTRY * e + 4]
    qhead[top] = nxt_
    if nxt_ < 0:
        qhead[NBUCKETS + top] = -1
    qent[ENTRY * e + 4] = qhead[FREE]
    qhead[FREE] = e
    return (nh - 1, top, qent[ENTRY * e], qent[ENTRY * e + 1], qent[ENTRY * e + 2],
            qent[ENTRY * e + 3])


@njit(cache=True)
def queue_compact(tv, qent, qhead, nh):
    """Drop the stale entries (slot no longer holding the remembered vertices), keeping
    the order of the others; returns the new count."""
    for bucket in range(qhead[TOP] + 1):
        prev = -1
        e = qhead[bucket]
        while e >= 0:
            nxt_ = qent[ENTRY * e + 4]
            t = qent[ENTRY * e]
            if tv[4 * t] == qent[ENTRY * e + 1] and tv[4 * t + 1] == qent[ENTRY * e + 2] \
                    and tv[4 * t + 2] == qent[ENTRY * e + 3]:
                prev = e
            else:
                if prev >= 0:
                    qent[ENTRY * prev + 4] = nxt_
                else:
                    qhead[bucket] = nxt_
                qent[ENTRY * e + 4] = qhead[FREE]
                qhead[FREE] = e
                nh -= 1
            e = nxt_
        qhead[NBUCKETS + bucket] = prev
    return nh
