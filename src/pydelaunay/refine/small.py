"""A small call of :func:`triangulate` in one compiled call: the vertices' Delaunay
triangulation, the segments, the domain's classification (outside, holes, regions), the
refinement and the public arrays, the same kernels in the same order with the same
arguments as the Python driver (``constrain/cdt.py``, ``triangulation/domain.py``,
``triangulation/refinement.py``, ``refine/ruppert.py``, ``triangulation/mesh_assemble.py``),
so that the result is the same array for array.

Why: on a mesh of a few dozen triangles the kernels do a few microseconds of work, and the
Python between them (about 150 numpy calls and small allocations of 1-3 us each) cost ten
times that, where Triangle's whole call takes about 30 us (``benchmarks/bench_small.py``).
This driver keeps what allocates: a few arenas that its stages' arrays are cut from (an
allocation costs about a microsecond), the calls that return arrays and the growth of the
refinement's arrays (helpers in ``small_arrays.py``); its straight-line stages are kernels
without reference counting in ``small_stages.py``.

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

from ..build.incremental import OK, points_are_ordinary
from ..build.order import BRIO_SEED, _gather, brio_order
from ..constrain.cdt import _work_items
from ..constrain.conform import STAT_NAMES as CONFORM_STATS
from ..constrain.conform import STACK_FULL, TOO_MANY_STEINER
from ..constrain.edit import NEED_ROOM
from ..build.incremental import STAT_NAMES as BUILD_STATS
from ..constrain.crossing import STAT_NAMES as SEGMENT_STATS
from ..constrain.extract import _number_half
from ..constrain.regions import hull_loop
from .kernel import R_QUEUE, RESERVE, RSTATS_SIZE, _initial_queue, refine_ordinary
from .queue import BUMP, COUNTS, ENTRY, QHEAD_SIZE
from .ruppert import MIN_ROOM, _subsegment_queue
from .size import area_over_bound, kept_slots, round_bounds, shortest_edges
from .small_arrays import (_filled, _gathered, _grown, _grown_fill, _grown_rows,
                           _hull_segments, _retabled)
# (the steps that give up, by name, for tests: ``small_stages`` defines them)
from .small_stages import (GAVE_UP_BUILD, GAVE_UP_DUPLICATES, GAVE_UP_EMPTY,  # noqa: F401
                           GAVE_UP_EXTENT, GAVE_UP_HOLE_SEED, GAVE_UP_LARGE, GAVE_UP_OPEN_HOLE,
                           GAVE_UP_PREDICATES, GAVE_UP_QUEUE_FULL, GAVE_UP_REGION_SEED,
                           GAVE_UP_ROUNDS, GAVE_UP_SEGMENT, GAVE_UP_SEGMENT_ROOM,
                           GAVE_UP_STATUS, GAVE_UP_TWO_THREADS, HEADER, build_stage,
                           classify_stage, counts_stage, fill_from, floats_stage, insert_stage,
                           pack_stage, region_state, round_end_stage)

FALLBACK = 1
# the seeds of the random streams of the Python driver (segments, seeds and refinement)
SEEDS = np.array([0x9E3779B97F4A7C15, 0x2545F4914F6CDD1D], dtype=np.uint64)


@njit(cache=True)
def _fallback(why):
    """``FALLBACK`` (with ``why``, the step that gave up, for tests) and empty buffers."""
    counts = np.zeros(HEADER, dtype=np.int64)
    counts[0] = FALLBACK
    counts[1] = why
    return counts, np.empty(0, dtype=np.int32), np.empty(0)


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
    nreg = regions.shape[0]
    # -- triangulate_vertices, the segments' validation (``build_stage``); the arrays of the
    # stages up to the refinement in a few arenas (an allocation costs about a microsecond)
    capv = n + max(16, nseg0 // 16)
    cap = max(2 * capv, 4)
    nsmax = nseg0 + (n if add_hull else 0)          # (the hull adds at most n segments)
    nbs = len(BUILD_STATS)
    nss = len(SEGMENT_STATS)
    nrs = len(CONFORM_STATS) + RSTATS_SIZE
    w64 = np.empty(3 * n + nbs + nseg0 + nsmax + nss + 2 + nrs, dtype=np.int64)
    u32 = np.empty(2 * n, dtype=np.uint32)
    u64 = np.empty(3, dtype=np.uint64)
    f64 = np.empty(2 * n + 2 * (capv + (MIN_ROOM if refining else 0)) + 2 + 2 * (2 + nreg))
    order = brio_order(points, np.int64(BRIO_SEED), u32[:n], w64[:n], u32[n:], w64[n:2 * n])
    spts = _gather(points, order, f64[:2 * n].reshape((n, 2)))
    if not points_are_ordinary(spts):
        return _fallback(GAVE_UP_PREDICATES)
    capt = cap
    # with refinement, the room of its first round without an area bound (``MIN_ROOM``
    # vertices) is kept after the vertices' and the slots' arrays, which then grow in place
    capr = capv + MIN_ROOM if refining else capv
    rt = max(4 * cap, 8 * capr + 64) if refining else 4 * cap
    i32 = np.empty(2 * n + 3 * rt + capv + capr + 18 * cap + 7 * nsmax + 528, dtype=np.int32)
    labels = i32[:n]
    tv_room = i32[n:n + rt]
    tn_room = i32[n + rt:n + 2 * rt]
    tc_room = i32[n + 2 * rt:n + 3 * rt]
    tv = tv_room[:4 * cap]
    tn = tn_room[:4 * cap]
    tc = tc_room[:4 * cap]
    o = n + 3 * rt
    stack = i32[o:o + capv + 16]
    dup_of = i32[o + capv + 16:o + capv + 16 + n]
    o += capv + 16 + n
    vt_room = i32[o:o + capr]
    vt = vt_room[:capv]
    o += capr
    bstats = w64[2 * n:2 * n + nbs]
    key = w64[2 * n + nbs:2 * n + nbs + nseg0]
    o64 = 2 * n + nbs + nseg0
    dup_rows = w64[o64:o64 + n]
    o64 += n
    pts_room = f64[2 * n:2 * n + 2 * capr]
    pts = pts_room[:2 * capv].reshape((capv, 2))
    why, ntri = build_stage(spts, order, labels, tv, tn, tc, stack[:n + 8], bstats, dup_of, pts,
                            vt, seg, dup_rows, key, refining)
    if why:
        return _fallback(why)
    if add_hull:
        seg, smark = _hull_segments(tv, tn, ntri, labels, np.int64(n), seg, smark)
    nseg = seg.shape[0]
    # -- cdt.insert (``insert_stage``) -------------------------------------------------------
    capw = nseg + 64
    wa = i32[o:o + capw]
    wb = i32[o + capw:o + 2 * capw]
    ws = i32[o + 2 * capw:o + 3 * capw]
    o += 3 * capw
    sa = i32[o:o + nseg]
    sb = i32[o + nseg:o + 2 * nseg]
    o += 2 * nseg
    _work_items(seg, labels, dup_of, wa, wb, ws, sa, sb)
    bend_v = i32[o:o + 64]
    bend_s = i32[o + 64:o + 128]
    o += 128
    scratch = i32[o:o + 16 * (capt + 4)]
    o += 16 * (capt + 4)
    ends = i32[o:o + 2 * nseg].reshape((nseg, 2))
    o += 2 * nseg
    bends = i32[o:o + 128].reshape((64, 2))
    o += 128
    pieces = w64[o64:o64 + nseg]
    o64 += nsmax
    sstats = w64[o64:o64 + nss]
    o64 += nss
    kstatus, nv, ntri, nbend = insert_stage(
        pts, np.int64(n), tv, tn, tc, vt, ntri, wa, wb, ws, np.int64(nseg), bend_v, bend_s,
        scratch, stack, u64[:1], seeds[0], sstats, pieces, sa, sb, snap, ends, bends)
    if kstatus != OK:
        return _fallback(GAVE_UP_SEGMENT_ROOM)
    bends = bends[:nbend]
    # -- domain._classify (``classify_stage``) ---------------------------------------------
    state = i32[o:o + ntri]
    queue = i32[o + capt:o + capt + ntri]
    f = 2 * n + 2 * capr
    attr_c = f64[f + 2:f + 4 + nreg]
    area_c = f64[f + 4 + nreg:f + 6 + 2 * nreg]
    why = classify_stage(pts, tv, tn, tc, vt, ntri, holes, regions, convex_hull, seeds[1],
                         state, queue, u64[1:2], f64[f:f + 2].reshape((1, 2)),
                         w64[o64:o64 + 1], w64[o64 + 1:o64 + 2], attr_c, area_c)
    if why:
        return _fallback(why)
    o64 += 2
    # -- refinement (refinement.refine_domain and its size-field rounds; ruppert.refine_mesh)
    cstats = w64[o64:o64 + len(CONFORM_STATS)]
    rstats = w64[o64 + len(CONFORM_STATS):o64 + nrs]
    for i in range(nrs):
        w64[o64 + i] = 0
    stopped = False
    nleft = 0
    left = w64[:0]
    rounds = 0
    floor_left = 0
    features = f64[:0]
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
        params = _grown(fparams, fparams.shape[0])
        rng3 = u64[2:3]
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
            if want > capv and want <= capr:        # (in place: the room kept for it)
                capv = want
                pts = pts_room[:2 * capv].reshape((capv, 2))
                vt = vt_room[:capv]
                tv = tv_room[:8 * capv + 64]
                tn = tn_room[:8 * capv + 64]
                lo = tc.shape[0]
                tc = tc_room[:8 * capv + 64]
                fill_from(tc, lo, np.int32(-1))
            elif want > capv:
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
            # the round's arrays in one arena: the vertices' segments, the codes, the bends,
            # the queue, the kernel's scratch (the triangles' stamps first)
            capt = tv.shape[0] // 4
            nb0 = 64 + 8 * int(math.sqrt(capv))
            nqent = ENTRY * (2 * capt + 2 * RESERVE)
            r32 = np.empty(capv + capt + 2 * nb0 + QHEAD_SIZE + nqent + 2 * capt + capv
                           + max(capv + 16, tv.shape[0]), dtype=np.int32)
            vseg = r32[:capv]
            code = r32[capv:capv + capt]
            o = capv + capt
            rbend_v = r32[o:o + nb0]
            rbend_s = r32[o + nb0:o + 2 * nb0]
            o += 2 * nb0
            qhead = r32[o:o + QHEAD_SIZE]
            qent = r32[o + QHEAD_SIZE:o + QHEAD_SIZE + nqent]
            scratch = r32[o + QHEAD_SIZE + nqent:]
            for i in range(capv):
                vseg[i] = -1
            for i in range(bends.shape[0]):
                vseg[bends[i, 0]] = bends[i, 1]
            for t in range(capt):
                code[t] = code_t[t] if t < ntri else 0
                scratch[t] = -1                     # (the triangles' stamps)
            rnbend = np.int64(0)
            r64 = np.zeros(nrs, dtype=np.int64)
            round_c = r64[:len(CONFORM_STATS)]
            round_r = r64[len(CONFORM_STATS):]
            qstats = round_r[R_QUEUE:]
            for i in range(QHEAD_SIZE):             # (queue.new_queue)
                qhead[i] = 0 if i == BUMP or i >= COUNTS else -1
            bound = fparams[0]
            floor2 = fparams[1]
            nh = _initial_queue(pts, tv, tc, center, vseg, ends, ntri, code, area_bound,
                                bound, floor2, qent, qhead, qstats)
            rng3[0] = seeds[1]
            for i in range(fparams.shape[0]):
                params[i] = fparams[i]
            nv0 = nv
            stopped_now = False
            while True:
                params[4] = float(budget - (nv - nv0))
                status, nv, ntri, nq, rnbend, nh = refine_ordinary(
                    pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center,
                    vseg, ends, rbend_v, rbend_s, rnbend, round_c, round_r, qent, qhead, nh,
                    scratch, rng3, params)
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
                    old_capt = capt
                    capt = tv.shape[0] // 4
                    vseg = _grown_fill(vseg, capv, np.int32(-1))
                    code = _grown_fill(code, capt, np.int32(0))
                    # the scratch for the new sizes, with the stamps kept
                    grown = np.empty(2 * capt + capv + max(capv + 16, tv.shape[0]),
                                     dtype=np.int32)
                    for t in range(capt):
                        grown[t] = scratch[t] if t < old_capt else -1
                    scratch = grown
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
            # (loops here, after the kernel's loop, paid reference counts on every array
            # at each step: they are in ``round_end_stage``)
            l64 = np.empty(ntri + 3, dtype=np.int64)
            left = l64[:ntri]
            below = l64[ntri:]
            nb_old = bends.shape[0]
            if rnbend:
                bends = _grown_rows(bends, nb_old + rnbend)
            nleft = round_end_stage(pts, tv, tc, center, vseg, ends, ntri, code, area_bound,
                                    bound, floor2, stopped_now, left, below, round_c, round_r,
                                    qstats, cstats, rstats, rbend_v, rbend_s, rnbend, bends,
                                    nb_old, pieces)
            floor_left = below[1]           # (the last round's, as refine_domain keeps it)
            left = left[:nleft]
            stopped |= stopped_now
            center_prev = center[:nv]
            code_t = code[:ntri]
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
        # the region state of each slot again (a loop here paid reference counts on every
        # array at each step)
        state = np.empty(ntri, dtype=np.int32)
        region_state(code_t, state_of, ntri, state)
    # -- mesh_assemble._assemble (``pack_stage``) and the result in three buffers
    # (``mesh_small.small_triangulate`` cuts them into the public arrays: an array returned
    # costs about a microsecond, twenty of them most of a small call) -------------------
    if ntri >= limits[1]:
        return _fallback(GAVE_UP_TWO_THREADS)          # (the output on two threads: the Python driver)
    room = 0
    for i in range(nseg):
        room += pieces[i]
    nrep = 0
    for i in range(nseg0):
        nrep += pieces[i] == 0
    a32 = np.empty(ntri + nv + 4 * room + 2 * (nv - n), dtype=np.int32)
    newid = a32[:ntri]
    o = ntri
    out_labels = a32[o:o + nv]
    for i in range(nv):
        out_labels[i] = labels[i] if i < n else i
    o += nv
    segments = a32[o:o + 2 * room].reshape((room, 2))
    local = a32[o + 2 * room:o + 3 * room]
    marked = a32[o + 3 * room:o + 4 * room]
    o += 4 * room
    intersections = a32[o:o + 2 * (nv - n)].reshape((nv - n, 2))
    m, ghosts = _number_half(tv, np.int64(0), ntri, state, newid)
    if m == 0:
        return _fallback(GAVE_UP_EMPTY)          # (the Python driver says why)
    hull = hull_loop(tv, tn, ntri, out_labels, nv)
    nh = hull.shape[0]
    nb = bends.shape[0]
    a64 = np.empty(2 * nseg + 2 * nb, dtype=np.int64)
    size_out = (9 * m + 2 * (room + (nv - n) + nseg + nb) + 2 * room + nh + 2 * nv + (nv - n)
                + nrep)
    out = np.empty(size_out, dtype=np.int32)
    nf = features.shape[0]
    xy = np.empty(2 * nv + 2 * m + 2 + 3 * nf)
    total = pack_stage(tv, tn, tc, ntri, state, newid, out_labels, attr_c, area_c, n, nv, m,
                       room, points, pts, seg, smark, vmark, nseg0, pieces, bends, hull,
                       out[:3 * m].reshape((m, 3)), out[3 * m:6 * m].reshape((m, 3)),
                       out[6 * m:9 * m].reshape((m, 3)), xy[2 * nv:2 * nv + m],
                       xy[2 * nv + m:2 * nv + 2 * m], segments, local, marked,
                       a64[:nseg], a64[nseg:2 * nseg], a64[2 * nseg:].reshape((nb, 2)),
                       intersections, out)
    if total != room:
        out = _grown(out, size_out - 4 * (room - total))
    nstats = bstats.shape[0] + sstats.shape[0] + (refine_index.shape[0] if refining else 0) + 1
    counts = np.empty(HEADER + nstats + nseg, dtype=np.int64)
    counts_stage(counts, m, total, nh, nv, nrep, nseg, nb, nleft, stopped, nstats, nf, bstats,
                 sstats, refining, refine_index, cstats, rstats, rounds, floor_left,
                 ntri - m - ghosts, pieces)
    floats_stage(xy, points, pts, n, nv, m, tv, left, nleft, features)
    return counts, out, xy
