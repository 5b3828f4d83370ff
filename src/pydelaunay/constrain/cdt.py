"""Constrained Delaunay triangulation: the driver that builds the Delaunay triangulation of
the vertices (``build.incremental``, or from ``PARALLEL_MIN`` points on the two-threaded
divide and conquer of ``build.parallel`` read into the same arrays by
``build.split_internal``), inserts the segments (``segments.py``), growing the
arrays when crossings add vertices, and hands the internal arrays to the public layer.

Chew, *Constrained Delaunay triangulations* (1989): the constrained Delaunay triangulation
of a planar straight-line graph contains every segment and is otherwise as Delaunay as the
segments allow (every unconstrained edge is locally Delaunay).
"""
import contextvars
import os
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..build.incremental import OK, STAT_NAMES, build_internal, points_are_ordinary
from ..build.order import gather_rows, insertion_order
from ..build.split_internal import build_split_internal
from . import segments as seg_kernel
from .crossing import STAT_NAMES as SEGMENT_STATS
from .edit import NEED_ROOM, TOO_MANY_STEPS, vertex_corners

# crossings within this fraction of the longer segment's length of an endpoint snap to it
SNAP = 2.0 ** -32
# the vertices of inputs of at least this many points are triangulated on two threads
# when ``WORKERS`` (None: the number of cores, as ``delaunay(workers=None)``) is above 1;
# both are read at each call. Below it one thread is faster (benchmarks/bench_cdt.py).
PARALLEL_MIN = 50_000
WORKERS = None


@dataclass
class Internal:
    """A constrained triangulation in the internal arrays (see ``edit.py``).

    Internal vertex ``i < n`` is input row ``order[i]``; crossing vertices are appended
    (internal ``i >= n`` is public row ``i``). ``labels`` maps internal ids to public rows.
    """
    status: int
    n: int
    pts: np.ndarray
    nv: int
    tv: np.ndarray
    tn: np.ndarray
    tc: np.ndarray
    vt: np.ndarray
    ntri: int
    labels: np.ndarray
    dup_rows: np.ndarray
    bends: np.ndarray            # (k, 2): internal vertex, segment id
    stats: dict = field(default_factory=dict)
    ordinary: bool = True
    dup_of: np.ndarray = None     # internal id -> internal id of the equal vertex, or -1
    pieces: np.ndarray = None     # segment -> its number of edges
    unsplit: np.ndarray = None    # (k, 2) conforming: subsegments no split point fitted
    segment_ends: np.ndarray = None   # (s, 2) each segment's endpoints, internal ids


@njit(cache=True, _nrt=False)
def check_segments(seg, n, dup_rows, key):
    """``(code, row)`` of the first bad segment (1: index out of range, 2: zero length after
    merging duplicates), else ``(0, 0)``; fills ``key`` with the undirected vertex pair."""
    for i in range(seg.shape[0]):
        a = seg[i, 0]
        b = seg[i, 1]
        if a < 0 or a >= n or b < 0 or b >= n:
            return 1, i
        if dup_rows[a] >= 0:
            a = dup_rows[a]
        if dup_rows[b] >= 0:
            b = dup_rows[b]
        if a == b:
            return 2, i
        key[i] = min(a, b) * n + max(a, b)
    return 0, 0


@njit(cache=True)
def _work_items(segments, order, dup_of, wa, wb, ws, sa, sb):
    """The pending pieces: the segments in internal ids (duplicates resolved to the vertex
    kept), last first, so that segment 0 is popped first; ``sa``, ``sb``: the same ends
    in segment order."""
    n = order.shape[0]
    inverse = np.empty(n, dtype=np.int32)
    for i in range(n):
        inverse[order[i]] = i
    nseg = segments.shape[0]
    for s in range(nseg):
        q = nseg - 1 - s
        a = inverse[segments[s, 0]]
        b = inverse[segments[s, 1]]
        wa[q] = dup_of[a] if dup_of[a] >= 0 else a
        wb[q] = dup_of[b] if dup_of[b] >= 0 else b
        ws[q] = s
        sa[s] = wa[q]
        sb[s] = wb[q]


# the ``workers`` of the ``triangulate`` call under way (None: not given)
CALL_WORKERS = contextvars.ContextVar("pydelaunay_workers", default=None)


def _workers(workers):
    """``workers``, else the ``triangulate`` call's, else ``WORKERS``, else the number of
    cores."""
    if workers is None:
        workers = CALL_WORKERS.get()
    if workers is None:
        workers = WORKERS if WORKERS is not None else (os.cpu_count() or 1)
    return workers


def pairs(a, b):
    """``np.stack([a, b], axis=1)`` for two 1-d arrays of one dtype (a few times cheaper on
    the short arrays of a small call)."""
    out = np.empty((a.shape[0], 2), dtype=a.dtype)
    out[:, 0] = a
    out[:, 1] = b
    return out


def _grow(a, size, fill=None):
    out = np.empty((size,) + a.shape[1:], dtype=a.dtype)
    out[:a.shape[0]] = a
    if fill is not None:
        out[a.shape[0]:] = fill
    return out


def build(points, segments, snap=SNAP):
    """Constrained Delaunay triangulation of ``points`` (validated (n, 2) float64) and
    ``segments`` ((s, 2) input rows, validated: in range, distinct endpoints after merging
    duplicates, no repeated pair). Returns an :class:`Internal`; its ``status`` is not OK
    when the points are all collinear or coincide (then only ``stats`` is meaningful)."""
    internal = triangulate_vertices(points, segments.shape[0])
    if internal.status == OK:
        insert(internal, segments, snap)
    return internal


def triangulate_vertices(points, nseg=0, workers=None):
    """The first half of :func:`build`: the Delaunay triangulation of the vertices in the
    internal arrays, with room for ``nseg`` segments' crossings (``dup_rows`` tells the
    caller which input rows coincide before it validates the segments).

    From ``PARALLEL_MIN`` points and with ``workers`` (default ``WORKERS``, else the number
    of cores) above 1 the divide and conquer builds it on two threads
    (``build.split_internal``): the same triangulation (the vertices' Delaunay
    triangulation is unique up to the tie-breaks, which both builders share), the internal
    vertices in its sorted order instead of the insertion order. Where it does not split
    the input, the incremental build runs."""
    n = points.shape[0]
    capv = n + max(16, nseg // 16)
    # (the thread count is resolved only for an input large enough to split: reading the
    # number of cores costs a small call several microseconds)
    if n >= max(PARALLEL_MIN, 4) and (workers := _workers(workers)) > 1:
        got = build_split_internal(points, capv, workers)
        if got is not None:
            return Internal(OK, n, got["pts"], n, got["tv"], got["tn"], got["tc"], got["vt"],
                            got["ntri"], got["labels"], got["dup_rows"],
                            np.empty((0, 2), np.int32), got["stats"], got["ordinary"],
                            got["dup_of"])
    order = insertion_order(points)
    spts = gather_rows(points, order)
    order = order.astype(np.int32)
    status, tv, tn, ntri, dup_of, counters = build_internal(spts, capacity=capv)
    stats = dict(zip(STAT_NAMES, counters.tolist()))
    dup_rows = np.full(n, -1, dtype=np.int64)
    hits = np.nonzero(dup_of >= 0)[0]
    if hits.size:
        dup_rows[order[hits]] = order[dup_of[hits]]
    if status != OK:
        return Internal(status, n, spts, n, tv, tn, None, None, 0, order, dup_rows,
                        np.empty((0, 2), np.int32), stats)
    pts = np.empty((capv, 2), dtype=np.float64)
    pts[:n] = spts
    ordinary = bool(points_are_ordinary(spts))
    tc = np.full(tv.shape[0], -1, dtype=np.int32)
    vt = np.empty(capv, dtype=np.int32)
    vertex_corners(tv, ntri, n, vt)
    return Internal(OK, n, pts, n, tv, tn, tc, vt, ntri, order, dup_rows,
                    np.empty((0, 2), np.int32), stats, ordinary, dup_of)


def insert(I, segments, snap=SNAP):
    """The second half of :func:`build`: insert ``segments`` (input rows) into ``I``."""
    n = I.n
    order = I.labels
    pts, tv, tn, tc, vt, ntri = I.pts, I.tv, I.tn, I.tc, I.vt, I.ntri
    capv = pts.shape[0]
    ordinary = I.ordinary
    stats = I.stats
    nseg = segments.shape[0]
    capw = nseg + 64
    wa = np.empty(capw, dtype=np.int32)
    wb = np.empty(capw, dtype=np.int32)
    ws = np.empty(capw, dtype=np.int32)
    # sa, sb: the input endpoints of each segment (the work items start as exactly these)
    sa = np.empty(nseg, dtype=np.int32)
    sb = np.empty(nseg, dtype=np.int32)
    _work_items(segments, order, I.dup_of, wa, wb, ws, sa, sb)
    nwork = nseg
    pieces = np.zeros(nseg, dtype=np.int64)
    bend_v = np.empty(64, dtype=np.int32)
    bend_s = np.empty(64, dtype=np.int32)
    nbend = 0
    rng = np.array([0x9E3779B97F4A7C15], dtype=np.uint64)
    sstats = np.zeros(len(SEGMENT_STATS), dtype=np.int64)
    flush = 2.0 ** -180 if ordinary else 0.0
    nv = n
    budget = 64 * (nseg + n) + 1024
    while True:
        capt = tv.shape[0] // 4
        scratch = np.empty(16 * (capt + 4), dtype=np.int32)
        stack = np.empty(capv + 16, dtype=np.int32)
        kernel = seg_kernel.insert_segments_ordinary if ordinary else \
            seg_kernel.insert_segments_any
        kstatus, nv, ntri, nwork, nbend = kernel(
            pts, nv, tv, tn, tc, vt, ntri, wa, wb, ws, nwork, bend_v, bend_s, nbend,
            scratch, stack, rng, sstats, pieces, sa, sb, snap, flush, budget)
        if kstatus == OK:
            break
        if kstatus != NEED_ROOM:
            what = "ran out of steps" if kstatus == TOO_MANY_STEPS else "met a corrupt mesh"
            raise RuntimeError(f"internal error: segment insertion {what} (status {kstatus}, "
                               f"{nwork} pieces left); please report this input")
        del scratch, stack
        capv = int(capv * 1.5) + 16
        pts = _grow(pts, capv)
        vt = _grow(vt, capv)
        capt = 2 * capv
        tv = _grow(tv, 4 * capt)
        tn = _grow(tn, 4 * capt)
        tc = _grow(tc, 4 * capt, -1)
        if nwork + 4 > wa.shape[0]:
            size = 2 * wa.shape[0] + 64
            wa, wb, ws = _grow(wa, size), _grow(wb, size), _grow(ws, size)
        if nbend + 2 > bend_v.shape[0]:      # (only when full: doubling every round would
            size = 2 * bend_v.shape[0] + 64   # outgrow the mesh exponentially)
            bend_v, bend_s = _grow(bend_v, size), _grow(bend_s, size)
    stats.update(zip(SEGMENT_STATS, sstats.tolist()))
    # (the labels of the crossing vertices are their own rows; none added: no copy)
    I.labels = order if nv == n else np.concatenate([order, np.arange(n, nv, dtype=np.int32)])
    I.bends = pairs(bend_v[:nbend], bend_s[:nbend])
    I.pieces = pieces
    I.segment_ends = pairs(sa, sb)
    I.pts, I.nv, I.tv, I.tn, I.tc, I.vt, I.ntri = pts, nv, tv, tn, tc, vt, ntri
    return I
