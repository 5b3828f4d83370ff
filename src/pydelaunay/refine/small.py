"""A small call of :func:`triangulate` in one compiled call: the vertices' Delaunay
triangulation, the segments, the domain's classification (outside, holes, regions), the
refinement and the public arrays, the same kernels in the same order with the same
arguments as the Python driver (``constrain/cdt.py``, ``triangulation/domain.py``,
``triangulation/refinement.py``, ``refine/ruppert.py``, ``triangulation/mesh_assemble.py``),
so that the result is the same array for array.

Why: on a mesh of a few dozen triangles the kernels do a few microseconds of work, and the
Python between them (about 150 numpy calls and small allocations of 1-3 us each) cost ten
times that, where Triangle's whole call takes about 30 us (``benchmarks/bench_small.py``).

Only the plain case is handled here. Anything that the Python driver would warn about,
raise on, or handle by a path of its own (duplicate vertices, coordinates that need the
predicates for any input, a segment out of range or of zero length, arrays that must grow
during the segments' insertion, a seed outside the domain or on a segment, a full queue,
an internal error, no triangle left, a job large enough for two parts) returns
``FALLBACK``, and the caller runs the Python driver from the start: it gives the warning or
the error with its message.
"""
import math

import numpy as np
from numba import njit

from ..build.incremental import OK, points_are_ordinary, triangulate_ordinary
from ..build.order import RUN_LIMIT, _gather, brio_keys, radix_argsort, refine_runs
from ..constrain.cdt import _work_items, check_segments
from ..constrain.conform import STAT_NAMES as CONFORM_STATS
from ..constrain.conform import STACK_FULL, TOO_MANY_STEINER
from ..constrain.edit import NEED_ROOM, vertex_corners
from ..build.incremental import STAT_NAMES as BUILD_STATS
from ..constrain.crossing import STAT_NAMES as SEGMENT_STATS
from ..constrain.extract import _fill_half, _first_rows, _number_half, _place_half, first_real
from ..constrain.regions import (_flood_plain, crossing_segments, first_ghost, flood,
                                 hull_loop, is_ghost, locate_seeds_ordinary)
from ..constrain.segments import insert_segments_ordinary
from .kernel import (R_BLOCKED, R_COINCIDENT, R_OUTSIDE, R_QUEUE, RESERVE, RSTATS_SIZE,
                     _initial_queue, count_bad, refine_ordinary)
from .queue import BUMP, COUNTS, ENTRY, QHEAD_SIZE
from .ruppert import MIN_ROOM, _subsegment_queue
from .size import area_over_bound, kept_slots, round_bounds, shortest_edges

FALLBACK = 1
# the step that gave up (``counts[1]`` with ``FALLBACK``; tests check it): coordinates that
# need the predicates for any input, the build (collinear input), duplicate vertices, a bad
# segment, the refinement extent, growth during segment insertion, a hole seed or a region
# seed the driver would warn about, an open hole, a job for two parts or too large, a full
# queue, an internal status, no triangle left, the output on two threads, the size-field
# rounds run out
(GAVE_UP_PREDICATES, GAVE_UP_BUILD, GAVE_UP_DUPLICATES, GAVE_UP_SEGMENT, GAVE_UP_EXTENT,
 GAVE_UP_SEGMENT_ROOM, GAVE_UP_HOLE_SEED, GAVE_UP_OPEN_HOLE, GAVE_UP_REGION_SEED, GAVE_UP_LARGE,
 GAVE_UP_QUEUE_FULL, GAVE_UP_STATUS, GAVE_UP_EMPTY, GAVE_UP_TWO_THREADS,
 GAVE_UP_ROUNDS) = range(1, 16)
HEADER = 12         # the counts that head the int64 buffer of a result (see ``small_mesh``)
# the seeds of the random streams of the Python driver (segments, seeds and refinement)
SEEDS = np.array([0x9E3779B97F4A7C15, 0x2545F4914F6CDD1D], dtype=np.uint64)


@njit(cache=True)
def _fallback(why):
    """``FALLBACK`` (with ``why``, the step that gave up, for tests) and empty buffers."""
    counts = np.zeros(HEADER, dtype=np.int64)
    counts[0] = FALLBACK
    counts[1] = why
    return counts, np.empty(0, dtype=np.int32), np.empty(0)


# (loops, not slice assignments or numpy's helpers: each of those compiles its own
# implementation, with the error paths, into the driver; they made half its compile time)
@njit(cache=True)
def _filled(size, fill):
    out = np.empty(size, dtype=type(fill))
    for i in range(size):
        out[i] = fill
    return out


@njit(cache=True)
def _grown(a, size):
    """``a`` in an array of ``size`` entries (cut to it when shorter)."""
    out = np.empty(size, dtype=a.dtype)
    for i in range(min(a.shape[0], size)):
        out[i] = a[i]
    return out


@njit(cache=True)
def _grown_fill(a, size, fill):
    out = np.empty(size, dtype=a.dtype)
    for i in range(a.shape[0]):
        out[i] = a[i]
    for i in range(a.shape[0], size):
        out[i] = fill
    return out


@njit(cache=True)
def _grown_rows(a, size):
    """:func:`_grown` for rows of two."""
    out = np.empty((size, 2), dtype=a.dtype)
    for i in range(min(a.shape[0], size)):
        out[i, 0] = a[i, 0]
        out[i, 1] = a[i, 1]
    return out


@njit(cache=True)
def _labels_to(labels, keep, nv):
    """``labels[:keep]`` then the vertices ``keep..nv-1`` as their own labels."""
    out = np.empty(nv, dtype=np.int32)
    for i in range(keep):
        out[i] = labels[i]
    for i in range(keep, nv):
        out[i] = i
    return out


@njit(cache=True)
def _pairs_of(a, b, k):
    out = np.empty((k, 2), dtype=np.int32)
    for i in range(k):
        out[i, 0] = a[i]
        out[i, 1] = b[i]
    return out


@njit(cache=True)
def _gathered(table, code, slots):
    """``table[code[slots]]``."""
    out = np.empty(slots.shape[0])
    for i in range(slots.shape[0]):
        out[i] = table[code[slots[i]]]
    return out


@njit(cache=True)
def _retabled(state_of, static_tab, bound, code, slots, static, want):
    """``refinement._Rounds.retable``'s new tables: a code of its own for each triangle of
    ``slots``, with its old code's region state, its ``static`` bound and its new bound
    ``want``."""
    base = bound.shape[0]
    k = slots.shape[0]
    state2 = _grown(state_of, base + k)
    static2 = _grown(static_tab, base + k)
    bound2 = _grown(bound, base + k)
    code2 = _grown(code, code.shape[0])
    for i in range(k):
        state2[base + i] = state_of[code[slots[i]]]
        static2[base + i] = static[i]
        bound2[base + i] = want[i]
        code2[slots[i]] = base + i
    return state2, static2, bound2, code2


@njit(cache=True)
def _hull_segments(tv, tn, ntri, labels, n, seg, smark):
    """``mesh_input._with_hull_segments`` (the hull's edges not among the segments, marker 1,
    in hull order)."""
    hull = hull_loop(tv, tn, ntri, labels, n)
    nh = hull.shape[0]
    m = max(n, 1)
    ns = seg.shape[0]
    have = np.empty(ns, dtype=np.int64)
    for i in range(ns):
        have[i] = min(seg[i, 0], seg[i, 1]) * m + max(seg[i, 0], seg[i, 1])
    out = np.empty((ns + nh, 2), dtype=np.int64)
    for i in range(ns):
        out[i, 0] = seg[i, 0]
        out[i, 1] = seg[i, 1]
    k = ns
    for i in range(nh):
        a = np.int64(hull[i])
        b = np.int64(hull[(i + 1) % nh])
        key = min(a, b) * m + max(a, b)
        new = True
        for j in range(ns):         # (a small call: few segments)
            if have[j] == key:
                new = False
                break
        if new:
            out[k, 0] = a
            out[k, 1] = b
            k += 1
    marks = np.empty(k, dtype=np.int32)
    for i in range(k):
        marks[i] = smark[i] if i < ns else 1
    return _grown_rows(out, k), marks


@njit(cache=True)
def _seed_ok(pts, tv, tn, tc, ntri, x, y, start, rng):
    """The slot of a seed at ``(x, y)``, or -1 where ``domain._seed_slot`` would warn."""
    seeds = np.empty((1, 2), dtype=np.float64)
    seeds[0, 0] = x
    seeds[0, 1] = y
    out_t = np.empty(1, dtype=np.int64)
    out_z = np.empty(1, dtype=np.int64)
    locate_seeds_ordinary(pts, tv, tn, ntri, seeds, start, out_t, out_z, rng)
    t = out_t[0]
    z = out_z[0]
    if z == -1 or z == 2 or z == -2:
        return np.int64(-1)
    if z >= 10 and tc[4 * t + (z - 10)] >= 0:
        return np.int64(-1)
    return t


@njit(cache=True)
def small_mesh(points, seg, smark, vmark, holes, regions, convex_hull, refining, add_hull, snap,
               max_area, max_steiner, fparams, seeds, refine_index, limits, size, slope):
    """The Python driver's result for a small plain call in three buffers ``(counts, ints,
    floats)``; ``counts[0]`` is ``FALLBACK`` where the Python driver must run (see the module
    header), else 0.

    ``counts``: ``HEADER`` counts (status, triangles, subsegments, hull vertices, vertices,
    repeated segments, segments, bends, bad triangles left, stopped by the budget, values
    of ``stats``, feature sizes), the values of ``stats`` (the counters of the build, of the segments,
    with refinement ``refine_stats``'s, gathered by ``refine_index``, then the triangles
    removed), then each segment's pieces. ``ints``: the triangles, neighbours and edge
    segments (3 per triangle each), the pairs (the subsegments, the intersections of each
    added vertex, the segments, the bends), the subsegments' segments and their markers,
    the hull, the vertex markers, the vertex map, the added vertices, the repeated
    segments. ``floats``: the points (2 each), the triangles' attributes and area bounds,
    the centroid of the first bad triangle left, with grading the input's feature sizes
    (``Mesh.graded_features``: the first internal points, 2 each, then their sizes).

    ``points`` (n, 2) validated; ``seg`` (s, 2) int64 input rows, ``smark`` their
    markers and ``vmark`` the vertices'; ``holes`` (h, 2); ``regions`` (r, 4) with NaN for
    no area bound; ``convex_hull`` after the rule for no segments; ``add_hull``: the hull's edges become
    segments (refinement with ``-c``); ``max_area`` (``inf``: none); ``max_steiner`` (-1:
    none, already the default budget where one is needed); ``fparams``: the refinement
    kernel's ``params`` (the ratio bound, 0, the flush, ``snap``, 0, the off-centre
    constant, centroid, the split mode); ``seeds``: ``SEEDS``; ``limits``: the new vertices
    from which a job is refined in parts (``parts.PARTS_MIN``), the slots from which the
    output is extracted on two threads (``extract.PARALLEL_MIN``) and the most new vertices
    the area bounds may ask for (beyond it a call is not small), and the most size-field
    rounds (``refinement.MAX_ROUNDS``): the Python driver runs where they are reached (they
    are read at each call). ``size``: a constant size field (0: none); ``slope``:
    ``grading - 1`` (-1: no grading)."""
    n = points.shape[0]
    nseg0 = seg.shape[0]
    # -- triangulate_vertices: the insertion order, the build ----------------------------
    capv = n + max(16, nseg0 // 16)
    keys = np.empty(n, dtype=np.uint32)
    bits = brio_keys(points, np.int64(0x5EED), keys)
    order = radix_argsort(keys, bits, np.empty(n, dtype=np.int64),
                          np.empty(n, dtype=np.uint32), np.empty(n, dtype=np.int64))
    if n > RUN_LIMIT:
        run = False
        for i in range(n - RUN_LIMIT):
            if keys[RUN_LIMIT + i] == keys[i]:
                run = True
                break
        if run:
            refine_runs(points, order, keys)
    spts = _gather(points, order, np.empty((n, 2), dtype=np.float64))
    labels = _labels_to(order, n, n)
    if not points_are_ordinary(spts):
        return _fallback(GAVE_UP_PREDICATES)
    cap = max(2 * capv, 4)
    tv = np.empty(4 * cap, dtype=np.int32)
    tn = np.empty(4 * cap, dtype=np.int32)
    stack = np.empty(n + 8, dtype=np.int32)
    bstats = np.zeros(len(BUILD_STATS), dtype=np.int64)
    dup_of = _filled(n, np.int32(-1))
    status, ntri = triangulate_ordinary(spts, tv, tn, stack, bstats, dup_of)
    if status != OK:
        return _fallback(GAVE_UP_BUILD)
    for i in range(n):
        if dup_of[i] >= 0:
            return _fallback(GAVE_UP_DUPLICATES)
    pts = np.empty((capv, 2), dtype=np.float64)
    for i in range(n):
        pts[i, 0] = spts[i, 0]
        pts[i, 1] = spts[i, 1]
    tc = _filled(tv.shape[0], np.int32(-1))
    vt = np.empty(capv, dtype=np.int32)
    vertex_corners(tv, ntri, np.int64(n), vt)
    # -- the segments' validation, the extent, the hull's segments ----------------------
    key = np.empty(nseg0, dtype=np.int64)
    dup_rows = _filled(n, np.int64(-1))
    code, _ = check_segments(seg, np.int64(n), dup_rows, key)
    if code != 0:
        return _fallback(GAVE_UP_SEGMENT)
    if refining:
        x0, x1, y0, y1 = spts[0, 0], spts[0, 0], spts[0, 1], spts[0, 1]
        for i in range(n):
            x0 = min(x0, spts[i, 0])
            x1 = max(x1, spts[i, 0])
            y0 = min(y0, spts[i, 1])
            y1 = max(y1, spts[i, 1])
        extent = max(x1 - x0, y1 - y0)
        if not (2.0 ** -300 <= extent <= 2.0 ** 300):
            return _fallback(GAVE_UP_EXTENT)
    if add_hull:
        seg, smark = _hull_segments(tv, tn, ntri, labels, np.int64(n), seg, smark)
    nseg = seg.shape[0]
    # -- cdt.insert -----------------------------------------------------------------------
    capw = nseg + 64
    wa = np.empty(capw, dtype=np.int32)
    wb = np.empty(capw, dtype=np.int32)
    ws = np.empty(capw, dtype=np.int32)
    sa = np.empty(nseg, dtype=np.int32)
    sb = np.empty(nseg, dtype=np.int32)
    _work_items(seg, labels, dup_of, wa, wb, ws, sa, sb)
    pieces = np.zeros(nseg, dtype=np.int64)
    bend_v = np.empty(64, dtype=np.int32)
    bend_s = np.empty(64, dtype=np.int32)
    rng = np.empty(1, dtype=np.uint64)
    rng[0] = seeds[0]
    sstats = np.zeros(len(SEGMENT_STATS), dtype=np.int64)
    flush = 2.0 ** -180
    capt = tv.shape[0] // 4
    scratch = np.empty(16 * (capt + 4), dtype=np.int32)
    stack = np.empty(capv + 16, dtype=np.int32)
    kstatus, nv, ntri, nwork, nbend = insert_segments_ordinary(
        pts, np.int64(n), tv, tn, tc, vt, ntri, wa, wb, ws, np.int64(nseg), bend_v, bend_s,
        np.int64(0), scratch, stack, rng, sstats, pieces, sa, sb, snap, flush,
        np.int64(64 * (nseg + n) + 1024))
    if kstatus != OK:
        return _fallback(GAVE_UP_SEGMENT_ROOM)
    if nv > n:
        labels = _labels_to(labels, n, nv)
    bends = _pairs_of(bend_v, bend_s, nbend)
    ends = _pairs_of(sa, sb, nseg)
    # -- domain._classify ------------------------------------------------------------------
    state = np.zeros(ntri, dtype=np.int32)
    queue = np.empty(ntri, dtype=np.int32)
    ghost = first_ghost(tv, ntri)
    if not convex_hull:
        _flood_plain(tv, tn, tc, ghost, state, np.int64(1), queue)
    start = np.int64(vt[0] >> 2)
    if is_ghost(tv, start):
        start = np.int64(first_real(tv, ntri))
    rng2 = np.empty(1, dtype=np.uint64)
    rng2[0] = seeds[1]
    for i in range(holes.shape[0]):
        t = _seed_ok(pts, tv, tn, tc, ntri, holes[i, 0], holes[i, 1], start, rng2)
        if t < 0 or state[t] == 1:
            return _fallback(GAVE_UP_HOLE_SEED)
        _, open_boundary = flood(tv, tn, tc, ntri, t, state, np.int64(1), queue)
        if open_boundary:
            return _fallback(GAVE_UP_OPEN_HOLE)
    nreg = regions.shape[0]
    attr_c = np.zeros(2 + nreg)
    area_c = _filled(2 + nreg, np.nan)
    for i in range(nreg):
        t = _seed_ok(pts, tv, tn, tc, ntri, regions[i, 0], regions[i, 1], start, rng2)
        if t < 0 or state[t] == 1:
            return _fallback(GAVE_UP_REGION_SEED)
        if state[t] >= 2:
            continue        # (a second seed in a region: the first wins, no warning)
        flood(tv, tn, tc, ntri, t, state, np.int64(2 + i), queue)
        attr_c[2 + i] = regions[i, 2]
        if np.isfinite(regions[i, 3]) and regions[i, 3] > 0:
            area_c[2 + i] = regions[i, 3]
    # -- refinement (refinement.refine_domain and its size-field rounds; ruppert.refine_mesh)
    cstats = np.zeros(len(CONFORM_STATS), dtype=np.int64)
    rstats = np.zeros(RSTATS_SIZE, dtype=np.int64)
    stopped = False
    nleft = 0
    left = np.empty(0, dtype=np.int64)
    rounds = 0
    floor_left = 0
    features = np.empty(0)
    if refining:
        code_t = state + np.int32(1)
        for t in range(ntri):
            if state[t] == 1:
                code_t[t] = 0
        area_bound = _filled(area_c.shape[0] + 1, np.inf)
        for i in range(area_c.shape[0]):
            area_bound[1 + i] = max_area if np.isnan(area_c[i]) else min(area_c[i], max_area)
        area_bound[1] = max_area
        # a size field (refinement._Rounds): a bound per triangle, the region state and the
        # static bound of each code, the input's feature sizes for grading
        sized = size > 0 or slope >= 0
        state_of = np.empty(area_bound.shape[0], dtype=np.int32)
        for i in range(state_of.shape[0]):
            state_of[i] = i - 1
        state_of[0] = 1
        static_tab = area_bound
        if sized:
            slots, tri = kept_slots(tv, ntri, code_t)
            if slope >= 0:
                features = shortest_edges(pts[:nv], tri, nv)
            static = _gathered(static_tab, code_t, slots)
            state_of, static_tab, area_bound, code_t = _retabled(
                state_of, static_tab, area_bound, code_t, slots, static, static)
        nv_start = nv
        center_prev = np.zeros(0, dtype=np.bool_)
        while True:
            rounds += 1
            budget = 10 ** 9 if max_steiner < 0 else max(0, max_steiner - (nv - nv_start))
            expected = 0
            finite = False
            for i in range(1, area_bound.shape[0]):
                finite |= area_bound[i] < np.inf
            if finite:
                expected = int(0.85 * area_over_bound(pts, tv, ntri, code_t, area_bound)) + 1024
                if max_steiner >= 0:
                    expected = min(expected, budget + 16)
                expected = min(expected, 1 << 27)
            expected = max(expected, MIN_ROOM)
            if expected >= limits[0] or expected > limits[2]:
                return _fallback(GAVE_UP_LARGE)      # (two parts, or a large job: the Python driver)
            want = nv + expected
            if want > capv:
                capv = want
                pts = _grown_rows(pts, capv)
                vt = _grown(vt, capv)
                tv = _grown(tv, 8 * capv + 64)
                tn = _grown(tn, 8 * capv + 64)
                tc = _grown_fill(tc, 8 * capv + 64, np.int32(-1))
            center = np.zeros(capv, dtype=np.bool_)
            qa, qb, nq = _subsegment_queue(tv, tn, tc, ntri, nv, np.int64(capv), center)
            for i in range(center_prev.shape[0]):     # (a later round: refine_center)
                center[i] = center_prev[i]
            vseg = _filled(capv, np.int32(-1))
            for i in range(bends.shape[0]):
                vseg[bends[i, 0]] = bends[i, 1]
            capt = tv.shape[0] // 4
            code = np.zeros(capt, dtype=np.int32)
            for t in range(ntri):
                code[t] = code_t[t]
            nb0 = 64 + 8 * int(math.sqrt(capv))
            rbend_v = np.empty(nb0, dtype=np.int32)
            rbend_s = np.empty(nb0, dtype=np.int32)
            rnbend = np.int64(0)
            round_c = np.zeros(len(CONFORM_STATS), dtype=np.int64)
            round_r = np.zeros(RSTATS_SIZE, dtype=np.int64)
            qstats = round_r[R_QUEUE:]
            qhead = _filled(QHEAD_SIZE, np.int32(-1))     # (queue.new_queue)
            qhead[BUMP] = 0
            for i in range(COUNTS, QHEAD_SIZE):
                qhead[i] = 0
            qent = np.empty(ENTRY * (2 * capt + 2 * RESERVE), dtype=np.int32)
            bound = fparams[0]
            floor2 = fparams[1]
            nh = _initial_queue(pts, tv, tc, center, vseg, ends, ntri, code, area_bound,
                                bound, floor2, qent, qhead, qstats)
            stamp = _filled(capt, np.int32(-1))
            rng3 = np.empty(1, dtype=np.uint64)
            rng3[0] = seeds[1]
            params = _grown(fparams, fparams.shape[0])
            nv0 = nv
            stopped_now = False
            while True:
                scratch = np.empty(2 * capt + capv + max(capv + 16, tv.shape[0]),
                                   dtype=np.int32)
                for t in range(capt):
                    scratch[t] = stamp[t]
                params[4] = float(budget - (nv - nv0))
                status, nv, ntri, nq, rnbend, nh = refine_ordinary(
                    pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center,
                    vseg, ends, rbend_v, rbend_s, rnbend, round_c, round_r, qent, qhead, nh,
                    scratch, rng3, params)
                stamp = _grown(scratch, capt)
                if status == OK and qstats[2] > 0:
                    return _fallback(GAVE_UP_QUEUE_FULL)  # (a full queue: the Python driver)
                if status == OK:
                    break
                if status == TOO_MANY_STEINER:
                    stopped_now = True
                    break
                if status == STACK_FULL or status != NEED_ROOM:
                    return _fallback(GAVE_UP_STATUS)  # (the Python driver raises)
                if nv + 8 > capv or ntri + 4 > tv.shape[0] // 4:
                    # (constrain/split_point.grow_split_arrays)
                    capv = int(capv * 1.5) + 16
                    size_q = max(qa.shape[0], nq + 4 * capv + 64)
                    if rnbend + 2 > rbend_v.shape[0]:
                        bsize = 2 * rbend_v.shape[0] + 64
                        rbend_v = _grown(rbend_v, bsize)
                        rbend_s = _grown(rbend_s, bsize)
                    pts = _grown_rows(pts, capv)
                    vt = _grown(vt, capv)
                    center = _grown_fill(center, capv, False)
                    tv = _grown(tv, 8 * capv)
                    tn = _grown(tn, 8 * capv)
                    tc = _grown_fill(tc, 8 * capv, np.int32(-1))
                    qa = _grown(qa, size_q)
                    qb = _grown(qb, size_q)
                    capt = tv.shape[0] // 4
                    vseg = _grown_fill(vseg, capv, np.int32(-1))
                    code = _grown_fill(code, capt, np.int32(0))
                    stamp = _grown_fill(stamp, capt, np.int32(-1))
                else:
                    if rnbend + 2 > rbend_v.shape[0]:
                        bsize = 2 * rbend_v.shape[0] + 64
                        rbend_v = _grown(rbend_v, bsize)
                        rbend_s = _grown(rbend_s, bsize)
                    if nq + 2 * nv + 64 > qa.shape[0]:
                        qsize = 2 * qa.shape[0] + 2 * nv + 64
                        qa = _grown(qa, qsize)
                        qb = _grown(qb, qsize)
                size_q = max(qent.shape[0] // ENTRY, 2 * capt + 2 * RESERVE,
                             2 * nh + 2 * RESERVE)
                if size_q > qent.shape[0] // ENTRY:
                    qent = _grown(qent, ENTRY * size_q)
            left = np.empty(ntri, dtype=np.int64)
            skipped = (round_r[R_OUTSIDE] + round_r[R_BLOCKED] + round_r[R_COINCIDENT]
                       + qstats[0] + qstats[1])
            nleft = 0
            below = np.zeros(3, dtype=np.int64)
            if stopped_now or skipped or floor2 > 0:
                nleft = count_bad(pts, tv, tc, center, vseg, ends, ntri, code, area_bound,
                                  bound, floor2, left, below)
            floor_left = below[1]           # (the last round's, as refine_domain keeps it)
            left = _grown(left, nleft)
            for i in range(cstats.shape[0]):        # (summed over the rounds)
                cstats[i] += round_c[i]
            for i in range(rstats.shape[0]):
                rstats[i] += round_r[i]
            stopped |= stopped_now
            # (split_point.record_splits)
            if nv > nv0:
                labels = _labels_to(labels, nv0, nv)
            if rnbend:
                more = _grown_rows(bends, bends.shape[0] + rnbend)
                for i in range(rnbend):
                    more[bends.shape[0] + i, 0] = rbend_v[i]
                    more[bends.shape[0] + i, 1] = rbend_s[i]
                bends = more
                for i in range(rnbend):
                    pieces[rbend_s[i]] += 1
            center_prev = _grown(center, nv)
            code_t = _grown(code, ntri)
            if not sized or stopped_now:
                break
            # the size field on the refined mesh (refinement._Rounds.retable)
            slots, tri = kept_slots(tv, ntri, code_t)
            static = _gathered(static_tab, code_t, slots)
            hc = _filled(slots.shape[0] if size > 0 else 0, size)
            at = _filled(nv if size > 0 else 0, size)
            want_t, unmet = round_bounds(pts[:nv], tri, slots, static, hc, at, features,
                                         slope, np.empty(0, dtype=np.bool_), left, ntri,
                                         fparams[1])
            if not unmet:
                break
            if rounds == limits[3]:
                return _fallback(GAVE_UP_ROUNDS)          # (the rounds ran out: the driver warns)
            state_of, static_tab, area_bound, code_t = _retabled(
                state_of, static_tab, area_bound, code_t, slots, static, want_t)
        # the region state of each slot again (refine_domain's state_of[code])
        state = np.empty(ntri, dtype=np.int32)
        for t in range(ntri):
            c = code_t[t]
            state[t] = 1 if c == 0 else state_of[c]
    # -- mesh_assemble._assemble -----------------------------------------------------------
    newid = np.empty(ntri, dtype=np.int32)
    if ntri >= limits[1]:
        return _fallback(GAVE_UP_TWO_THREADS)          # (the output on two threads: the Python driver)
    m, ghosts = _number_half(tv, np.int64(0), ntri, state, newid)
    if m == 0:
        return _fallback(GAVE_UP_EMPTY)          # (the Python driver says why)
    triangles = np.empty((m, 3), dtype=np.int32)
    neighbors = np.empty((m, 3), dtype=np.int32)
    edge_segment = np.empty((m, 3), dtype=np.int32)
    attr = np.empty(m)
    area = np.empty(m)
    room = 0
    for i in range(nseg):
        room += pieces[i]
    segments = np.empty((room, 2), dtype=np.int32)
    local = np.empty(room, dtype=np.int32)
    marked = np.empty(room, dtype=np.int32)
    count = np.zeros(nseg, dtype=np.int64)
    k = _fill_half(tv, tn, tc, np.int64(0), ntri, state, newid, labels, attr_c, area_c,
                   triangles, neighbors, edge_segment, attr, area, marked, count)
    total = _first_rows(count, np.zeros(nseg, dtype=np.int64), np.int64(nseg))
    _place_half(tv, tn, tc, newid, labels, marked, k, count, edge_segment, segments, local)
    if total != room:
        segments = _grown_rows(segments, total)
        local = _grown(local, total)
    hull = hull_loop(tv, tn, ntri, labels, nv)
    wide = np.empty((bends.shape[0], 2), dtype=np.int64)
    for i in range(bends.shape[0]):
        wide[i, 0] = labels[bends[i, 0]]
        wide[i, 1] = bends[i, 1]
    intersections = np.empty((nv - n, 2), dtype=np.int32)
    for i in range(nv - n):
        intersections[i, 0] = -1
        intersections[i, 1] = -1
    crossing_segments(wide, np.int64(n), intersections)
    nrep = 0
    for i in range(nseg0):
        nrep += pieces[i] == 0
    # -- the result in three buffers (``mesh_small.small_triangulate`` cuts them into the
    # public arrays: an array returned costs about a microsecond, twenty of them most of a
    # small call) --------------------------------------------------------------------------
    nh = hull.shape[0]
    nb = bends.shape[0]
    out = np.empty(9 * m + 2 * (total + (nv - n) + nseg + nb) + 2 * total + nh + 2 * nv
                   + (nv - n) + nrep, dtype=np.int32)
    o = 0
    for block in (triangles, neighbors, edge_segment):
        for i in range(m):
            for j in range(3):
                out[o] = block[i, j]
                o += 1
    for block in (segments, intersections):             # the pairs: subsegments,
        for i in range(block.shape[0]):                 # intersections, segments, bends
            out[o] = block[i, 0]
            out[o + 1] = block[i, 1]
            o += 2
    for i in range(nseg):
        out[o] = seg[i, 0]
        out[o + 1] = seg[i, 1]
        o += 2
    for i in range(nb):
        out[o] = wide[i, 0]
        out[o + 1] = wide[i, 1]
        o += 2
    for i in range(total):
        out[o] = local[i]
        out[o + total] = smark[local[i]]
        o += 1
    o += total
    for i in range(nh):
        out[o] = hull[i]
        o += 1
    for i in range(nv):                     # vertex markers, the vertex map
        if i < n:
            out[o] = vmark[i]
        else:
            q = intersections[i - n, 0]
            out[o] = smark[q] if q >= 0 else 0
        out[o + nv] = i
        o += 1
    o += nv
    for i in range(n, nv):                  # steiner
        out[o] = i
        o += 1
    for i in range(nseg0):                  # duplicate_segments
        if pieces[i] == 0:
            out[o] = i
            o += 1
    nstats = bstats.shape[0] + sstats.shape[0] + (refine_index.shape[0] if refining else 0) + 1
    counts = np.empty(HEADER + nstats + nseg, dtype=np.int64)
    counts[0] = 0
    counts[1] = m
    counts[2] = total
    counts[3] = nh
    counts[4] = nv
    counts[5] = nrep
    counts[6] = nseg
    counts[7] = nb
    counts[8] = nleft
    counts[9] = stopped
    counts[10] = nstats
    counts[11] = features.shape[0]
    o = HEADER
    for block in (bstats, sstats):
        for i in range(block.shape[0]):
            counts[o] = block[i]
            o += 1
    if refining:
        # refine_stats's values in its order: from [cstats | rstats | 0 | 1 | stopped]
        nc = cstats.shape[0]
        nr = rstats.shape[0]
        for i in range(refine_index.shape[0]):
            j = refine_index[i]
            counts[o] = cstats[j] if j < nc else (rstats[j - nc] if j < nc + nr
                                                   else (0 if j == nc + nr else
                                                         (rounds if j == nc + nr + 1 else
                                                          (stopped if j == nc + nr + 2
                                                           else floor_left))))
            o += 1
    counts[o] = ntri - m - ghosts           # triangles_removed
    o += 1
    for i in range(nseg):
        counts[o + i] = pieces[i]
    nf = features.shape[0]
    xy = np.empty(2 * nv + 2 * m + 2 + 3 * nf)
    for i in range(nv):
        xy[2 * i] = points[i, 0] if i < n else pts[i, 0]
        xy[2 * i + 1] = points[i, 1] if i < n else pts[i, 1]
    for i in range(m):
        xy[2 * nv + i] = attr[i]
        xy[2 * nv + m + i] = area[i]
    xy[2 * nv + 2 * m] = 0.0
    xy[2 * nv + 2 * m + 1] = 0.0
    if nleft:
        t = left[0]
        a, b, c = tv[4 * t], tv[4 * t + 1], tv[4 * t + 2]
        xy[2 * nv + 2 * m] = (pts[a, 0] + pts[b, 0] + pts[c, 0]) / 3
        xy[2 * nv + 2 * m + 1] = (pts[a, 1] + pts[b, 1] + pts[c, 1]) / 3
    o = 2 * nv + 2 * m + 2
    for i in range(nf):                     # grading: the input's feature sizes, by point
        xy[o + 2 * i] = pts[i, 0]
        xy[o + 2 * i + 1] = pts[i, 1]
        xy[o + 2 * nf + i] = features[i]
    return counts, out, xy
