"""The sweep-hull on two threads: the halves left and right of the median x, each swept
from its own seed (``sweephull.sweep_points``, one thread each, the GIL released in the
kernels), then joined across the gap between their hulls (``sweephull_merge``).

D. Sinclair's radial sweep (``sweephull.py``) on each half; the join is the merge step of
divide and conquer (Guibas and Stolfi 1985, section 8) among the two hulls' vertices,
followed by Lawson's flips from the gap (see ``sweephull_merge``). Layout, fixed by the
input alone so that one thread (the halves one after the other) gives the same arrays:

* rows: the left half (x below the median x, ``na`` of them) at sorted positions
  ``0 .. na - 1``, each half in its own sweep order; duplicates have equal x, so they are
  on one side;
* triangle slots: the left half's from 0, the right half's swept into slots from
  ``2 na`` (its capacity) and then moved down to follow the left half's last slot; the
  two tangent ghosts after them.

Where a half has fewer than three points or is collinear, the whole set is swept at once.
"""
import numpy as np

from .incremental import OK, S_CREATED, S_INCIRCLE, S_INCIRCLE_EXACT, S_FLIPS, S_ORIENT, \
    S_ORIENT_EXACT
from . import flip_lawson as _flip
from .sweephull import STAT_NAMES, sweep_points
from .sweephull_extract import extract_public, run_tasks
from .sweephull_merge import join_any, join_ordinary, move_block, shift_half
from .sweephull_order import gather_into

# from this many points on (read at each call) the halves, on one thread or two; tests set
# it low to run them on small inputs
HALVES_MIN = 50_000


def triangulate_halves(pts, ordinary, workers):
    """``sweephull.triangulate``'s result by the two halves, or None where they do not
    apply (see the module's docstring)."""
    n = pts.shape[0]
    x = np.ascontiguousarray(pts[:, 0])
    split = np.partition(x, n // 2)[n // 2]
    left = x < split
    rows = [np.flatnonzero(left), np.flatnonzero(~left)]
    na = rows[0].shape[0]
    if na < 3 or n - na < 3:
        return None
    caps = [max(2 * na, 4), max(2 * (n - na), 4)]
    tv = np.empty(4 * (caps[0] + caps[1] + 2), dtype=np.int32)
    tn = np.empty_like(tv)
    spts = np.empty((n, 2), dtype=np.float64)
    dup_of = np.full(n, -1, dtype=np.int32)
    hull_next = np.empty(n, dtype=np.int32)
    hull_prev = np.empty(n, dtype=np.int32)
    hull_ghost = np.empty(n, dtype=np.int32)
    parts = [np.zeros(len(STAT_NAMES), dtype=np.int64) for _ in range(2)]

    def half(h):
        lo, hi = (0, na) if h == 0 else (na, n)
        s0, s1 = (0, caps[0]) if h == 0 else (caps[0], caps[0] + caps[1])
        own = np.empty((hi - lo, 2), dtype=np.float64)
        gather_into(pts, rows[h], own)
        return sweep_points(own, ordinary, spts[lo:hi], tv[4 * s0:4 * s1], tn[4 * s0:4 * s1],
                            dup_of[lo:hi], hull_next[lo:hi], hull_prev[lo:hi],
                            hull_ghost[lo:hi], parts[h])

    (sa, ntri_a, order_a), (sb, ntri_b, order_b) = run_tasks([lambda: half(0),
                                                              lambda: half(1)], workers)
    if sa != OK or sb != OK:
        return None
    # the right half into the joint numbering, its slots after the left half's
    move_block(tv, tn, caps[0], ntri_a, ntri_b, na)
    shift_half(hull_next, hull_prev, hull_ghost, dup_of, na, na, ntri_a)
    ntri = ntri_a + ntri_b
    fstats = np.zeros(len(_flip.STAT_NAMES), dtype=np.int64)
    join = join_ordinary if ordinary else join_any
    stack = np.empty(tv.shape[0], dtype=np.int32)
    queued = np.zeros(tv.shape[0], dtype=np.uint8)
    ntri, n_or, n_or_x, gaps, sp = join(spts, tv, tn, ntri, na, hull_next, hull_prev,
                                        hull_ghost, stack, queued)
    loop = _flip.loop_ordinary if ordinary else _flip.loop_any
    loop(spts, tv, tn, stack, sp, queued, fstats, 0, n)
    counters = parts[0] + parts[1]
    counters[S_ORIENT] += n_or
    counters[S_ORIENT_EXACT] += n_or_x
    counters[S_INCIRCLE] += fstats[_flip.S_INCIRCLE]
    counters[S_INCIRCLE_EXACT] += fstats[_flip.S_INCIRCLE_EXACT]
    counters[S_FLIPS] += fstats[_flip.S_FLIPS]
    # a gap triangle was a ghost, two ghosts close the tangents, a flip makes two
    counters[S_CREATED] += gaps + 2 + fstats[_flip.S_CREATED]
    stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
    stats.update(pieces=2, join_triangles=int(gaps), join_flips=int(fstats[_flip.S_FLIPS]),
                 triangles_destroyed=int(counters[S_CREATED]) - int(ntri))
    labels = np.concatenate([rows[0][order_a], rows[1][order_b]]).astype(np.int32)
    triangles, neighbors, hull = extract_public(tv, tn, ntri, labels, workers)
    dup_rows = np.full(n, -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    dup_rows[labels[hits]] = labels[dup_of[hits]]
    return OK, triangles, neighbors, hull, dup_rows, stats
