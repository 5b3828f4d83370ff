"""The bad-triangle queue of Delaunay refinement: buckets, worst first.

Triangle keeps its bad triangles in 4096 first-in first-out lists (Shewchuk 1996, *Triangle:
engineering a 2D quality mesh generator*, section 5): pushing and popping cost O(1), where a
binary heap pays a chain of cache misses on every pop, and most pops are of stale entries
(the triangle was split or flipped since it was queued). The buckets here:

- a triangle bad by its angle is keyed by its circumradius-to-shortest-edge ratio ``r``
  (``quality.badness``): bucket ``RATIO_BASE + floor(128 (log2 r + 1))``, so neighbouring
  buckets differ by 0.5 % in ``r``; the worst goes first;
- a triangle whose angles are good but whose area exceeds its bound is keyed by how many
  times it exceeds it: bucket ``floor(log2(area / bound))`` below ``RATIO_BASE``, so the
  largest (relative to its bound) goes first, after every triangle bad by its angle.

The order matters for the count of triangles an area bound makes, not for correctness.
Measured on the unit square at ``min_angle=30, max_area=1e-6`` (Triangle's ``pq30a1e-6``
makes 1,584,879): keyed by the ratio like the skinny ones, 1,597,447 triangles; largest
first, 1,564,169 with one bucket per doubling of the excess (this module), and in trial
variants 1,548,896 with two and 1,530,438 with fifteen, but finer buckets interleave
far-apart regions of the mesh and cost locality (fifteen per doubling took 1.45x the time of
the ratio order, two 1.2x that of one), so one per doubling it is. Within a
bucket the oldest entry goes first, which keeps consecutive insertions near each other.

Each entry remembers its triangle's three vertices, so a stale one is recognised when
popped (as in Triangle).

Layout: ``qent`` holds entries of ``ENTRY`` int32 (slot, three vertices, next in its list);
``qhead`` holds the ``NBUCKETS`` list heads, the ``NBUCKETS`` tails, then the highest
bucket that may be non-empty, the free list and the first never-used entry, then the
number of entries in each group of ``GROUP`` consecutive buckets. An empty list or the end
of a list is -1.

The group counts let a pop find the worst non-empty bucket below the last one emptied in a
few dozen steps instead of one per bucket: on a small mesh the entries are few and far
apart (a triangle bad by its angle, in a bucket above ``RATIO_BASE``, then the ones too
large, a thousand buckets below), and the walk down over the empty buckets cost a
microsecond or two a pop, more than the insertion it served.
"""
import math

import numpy as np
from numba import njit

NBUCKETS = 4096
RATIO_BASE = 1024            # buckets below: triangles bad only by their area
ENTRY = 5
TOP = 2 * NBUCKETS          # qhead[TOP]: every bucket above it is empty
FREE = TOP + 1              # qhead[FREE]: a freed entry (a list through ``next``), or -1
BUMP = TOP + 2              # qhead[BUMP]: entries at or after it were never used
GROUP_SHIFT = 6
GROUP = 1 << GROUP_SHIFT    # buckets per group
COUNTS = TOP + 3            # qhead[COUNTS + g]: entries in buckets g GROUP .. (g + 1) GROUP - 1
QHEAD_SIZE = COUNTS + NBUCKETS // GROUP


def new_queue(capacity):
    """An empty queue with room for ``capacity`` entries: ``(qent, qhead)``."""
    qhead = np.full(QHEAD_SIZE, -1, dtype=np.int32)
    qhead[BUMP] = 0
    qhead[COUNTS:] = 0
    return np.empty(ENTRY * capacity, dtype=np.int32), qhead


def queue_capacity(qent):
    return qent.shape[0] // ENTRY


def grow_queue(qent, capacity):
    """``qent`` with room for ``capacity`` entries (the entries keep their indices)."""
    out = np.empty(ENTRY * capacity, dtype=np.int32)
    out[:qent.shape[0]] = qent
    return out


@njit(cache=True, inline="always")
def ratio_bucket(r):
    """The bucket of a triangle bad by its angle, of ratio ``r`` (``inf`` and huge ones in
    the last)."""
    if not r < 2.0 ** 30:
        return NBUCKETS - 1
    b = RATIO_BASE + int(128.0 * (math.log2(r) + 1.0))
    if b < RATIO_BASE:
        return RATIO_BASE
    return min(b, NBUCKETS - 1)


@njit(cache=True, inline="always")
def size_bucket(excess):
    """The bucket of a triangle good in angle but ``excess > 1`` times its area bound."""
    if not excess < 2.0 ** 1000:
        return RATIO_BASE - 1
    b = int(math.log2(excess))
    if b < 0:
        return 0
    return min(b, RATIO_BASE - 1)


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
    qhead[COUNTS + (bucket >> GROUP_SHIFT)] += 1
    if bucket > qhead[TOP]:
        qhead[TOP] = bucket
    return nh + 1


@njit(cache=True, inline="always")
def queue_pop(qent, qhead, nh):
    """Remove the oldest entry of the worst non-empty bucket (``nh > 0``), returning
    ``(nh, bucket, slot, a, b, c)``."""
    top = qhead[TOP]
    if qhead[top] < 0:
        # the highest group with an entry (every bucket above ``top`` is empty), then its
        # highest bucket with one
        g = top >> GROUP_SHIFT
        while qhead[COUNTS + g] == 0:
            g -= 1
        if g < top >> GROUP_SHIFT:
            top = (g << GROUP_SHIFT) + GROUP - 1
        while qhead[top] < 0:
            top -= 1
    qhead[TOP] = top
    qhead[COUNTS + (top >> GROUP_SHIFT)] -= 1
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
                qhead[COUNTS + (bucket >> GROUP_SHIFT)] -= 1
                nh -= 1
            e = nxt_
        qhead[NBUCKETS + bucket] = prev
    return nh


@njit(cache=True)
def queue_transfer(src_ent, src_head, dst_ent, dst_head, nh, owner, part, tlo, tshift, vlo,
                   vshift):
    """Append the entries of queue (``src_ent``, ``src_head``) to (``dst_ent``,
    ``dst_head``, ``nh`` entries), bucket by bucket, each in its order: with ``part >= 0``
    those whose slot ``t`` has ``owner[t] == part``; else all, slots from ``tlo`` moved down
    by ``tshift`` and vertices from ``vlo`` by ``vshift``. Returns the new count, -1 when
    the destination ran out of room."""
    cap = dst_ent.shape[0] // ENTRY
    for bucket in range(src_head[TOP] + 1):
        e = src_head[bucket]
        while e >= 0:
            t = src_ent[ENTRY * e]
            if part < 0 or owner[t] == part:
                if nh >= cap:
                    return -1
                a = src_ent[ENTRY * e + 1]
                b = src_ent[ENTRY * e + 2]
                c = src_ent[ENTRY * e + 3]
                if part < 0:
                    t = t - tshift if t >= tlo else t
                    a = a - vshift if a >= vlo else a
                    b = b - vshift if b >= vlo else b
                    c = c - vshift if c >= vlo else c
                nh = queue_push(dst_ent, dst_head, nh, bucket, t, a, b, c)
            e = src_ent[ENTRY * e + 4]
    return nh
