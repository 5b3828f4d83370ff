"""Delaunay refinement of a constrained triangulation (Ruppert 1995; Chew 1993; Shewchuk
2002, *Delaunay refinement algorithms for triangular mesh generation*, CGTA 22): the driver
around the kernel of ``kernel.py`` (see its header for the loop). It sizes the arrays for
the whole job from the area bounds, builds the bad-triangle queue, calls the kernel until
it is done (growing what it asks for, reporting progress), and turns its counters into
``stats``.
"""
import math

import numpy as np
from numba import njit

from ..constrain.cdt import SNAP, _grow, _workers
from ..constrain.conform import STAT_NAMES as CONFORM_STATS
from ..constrain.conform import STACK_FULL, TOO_MANY_STEINER, grow_split_arrays, record_splits
from ..constrain.edit import NEED_ROOM, OK
from . import parts
from .kernel import (R_BLOCKED, R_COINCIDENT, R_OUTSIDE, R_QUEUE, RESERVE, RSTATS_SIZE,
                     SPLITS_PER_CALL, STAT_NAMES, _initial_queue, count_bad, refine_any,
                     refine_ordinary)
from .queue import grow_queue, new_queue, queue_capacity
from .size import area_over_bound

PROGRESS_CHUNK = 200_000    # new vertices per kernel call when progress is reported
MIN_ROOM = 64               # vertex slots reserved for refinement before its first call


def ratio_bound(min_angle):
    """The circumradius-to-shortest-edge bound of a minimum angle in degrees."""
    if min_angle <= 0:
        return math.inf
    return 1.0 / (2.0 * math.sin(math.radians(min_angle)))


def _expected_new_vertices(pts, tv, ntri, code, area_bound, max_steiner):
    """About how many vertices an area bound will add: a refined triangle ends near 0.6
    of its bound, so the count of triangles is 1.65 times the area over the bound, half as
    many vertices (0 when no area bound applies)."""
    if not np.isfinite(area_bound[1:]).any():
        return 0
    est = int(0.85 * area_over_bound(pts, tv, ntri, code, area_bound)) + 1024
    if max_steiner is not None:
        est = min(est, int(max_steiner) + 16)
    return min(est, 1 << 27)


def offcenter_constant(min_angle):
    """Ungor's off-centre distance over the shortest edge's length for an angle bound:
    the height of the isosceles triangle on that edge whose apex angle is the bound, a
    little less (2 %) so that the new triangle is safely good in floating point."""
    if min_angle <= 0:
        return 0.0
    return 0.98 * 0.5 / math.tan(math.radians(min_angle) / 2.0)


@njit(cache=True)
def _subsegment_queue(tv, tn, tc, ntri, nv, capv, center):
    """The subsegments (each once, from the corner below its twin) as the first ``nq``
    entries of the pending pairs ``qa``, ``qb`` (with room for ``4 capv + 64`` more);
    ``center[v]`` for the vertices ``v < nv`` of at least two subsegments. Returns
    ``(qa, qb, nq)``."""
    nq = 0
    for c in range(4 * ntri):
        if tc[c] >= 0 and c < tn[c]:
            nq += 1
    qa = np.empty(2 * nq + 4 * capv + 64, dtype=np.int32)
    qb = np.empty(qa.shape[0], dtype=np.int32)
    degree = np.zeros(nv, dtype=np.int64)
    q = 0
    for c in range(4 * ntri):
        if tc[c] >= 0 and c < tn[c]:
            t = c >> 2
            k = c & 3
            a = tv[4 * t + (k + 1) % 3]
            b = tv[4 * t + (k + 2) % 3]
            qa[q] = a
            qb[q] = b
            degree[a] += 1
            degree[b] += 1
            q += 1
    for v in range(nv):
        center[v] = degree[v] >= 2
    return qa, qb, nq


def refine_stats(cstats, rstats, parts_deferred):
    """The counters of a refinement (``stats``) from the kernel's ``cstats`` and ``rstats``
    (``parts_deferred``: -1 when refined in one part), but for
    ``refine_stopped_by_budget``."""
    stats = dict(zip(CONFORM_STATS, cstats.tolist()))
    stats.update(zip(STAT_NAMES, rstats.tolist()))
    del stats["refine_token"]
    # (summed over a size field's rounds)
    stats["refine_parts"] = int(parts_deferred >= 0)
    stats["refine_parts_deferred"] = max(int(parts_deferred), 0)
    stats["refine_small_input_angles"] = int(rstats[R_QUEUE])
    stats["refine_below_floor"] = int(rstats[R_QUEUE + 1])
    return stats


def refine_mesh(I, code, area_bound, min_angle=0.0, max_steiner=None, snap=SNAP,
                floor=0.0, insertion="offcenter", progress=None, split_boundary=True,
                split_segments=True):
    """Refine the constrained triangulation ``I`` (an ``Internal``) in place.

    ``code`` (int32 per slot): 0 outside the domain, else an index into ``area_bound``
    (the largest area allowed there; ``inf`` for none). ``floor``: triangles whose shortest
    edge is shorter are left as they are. Returns the counters and the slots of the bad
    triangles left (normally none; when ``max_steiner`` stopped the refinement, or a
    centre could not be inserted, see the counters) and the codes of all slots after.
    ``progress(added, expected)`` is called after every ``PROGRESS_CHUNK`` new vertices
    (``expected``: the estimate from the area bounds, ``MIN_ROOM`` when there are none).
    ``split_boundary=False`` (``-Y``) splits no subsegment on the domain's boundary,
    ``split_segments=False`` (``-YY``) none at all: a centre that would encroach one goes
    in anyway, or the centroid when the centre lies outside or beyond a segment."""
    pts, tv, tn, tc, vt, ntri, nv = I.pts, I.tv, I.tn, I.tc, I.vt, I.ntri, I.nv
    bound = ratio_bound(min_angle)
    floor2 = float(floor) ** 2
    capv = pts.shape[0]
    # at least MIN_ROOM new vertices: a small job (no area bound) is then done in one
    # kernel call, not one that asks for room and a second after the arrays grew
    expected = max(_expected_new_vertices(pts, tv, ntri, code, area_bound, max_steiner),
                   MIN_ROOM)
    # a large job is refined in two parts after a coarse start (``parts.py``): each part
    # has its own range of rows, with a margin
    coarse = int(parts.COARSE_SHARE * expected) if (
        I.ordinary and max_steiner is None and split_boundary
        and split_segments and expected >= parts.PARTS_MIN) else 0
    want = nv + (parts.rows_needed(expected) if coarse else expected)
    if want > capv:
        # room for the whole refinement at once (growing in steps of 1.5 copies every
        # array a dozen times on a large job)
        capv = want
        pts, vt = _grow(pts, capv), _grow(vt, capv)
        tv, tn, tc = _grow(tv, 8 * capv + 64), _grow(tn, 8 * capv + 64), \
            _grow(tc, 8 * capv + 64, -1)
    center = np.zeros(capv, dtype=np.bool_)
    # every subsegment once, to be checked for encroachment first; ``center``: the vertices
    # where two subsegments meet
    qa, qb, nq = _subsegment_queue(tv, tn, tc, ntri, nv, capv, center)
    if getattr(I, "refine_center", None) is not None:
        # a later round: the vertices added on segments before are not where segments meet
        center[:I.refine_center.size] = I.refine_center
    # the segment each vertex added on one lies on (-1: none or an input vertex), and the
    # segments' endpoints, for the shell rule of quality.badness
    vseg = np.full(capv, -1, dtype=np.int32)
    if I.bends.shape[0]:
        vseg[I.bends[:, 0]] = I.bends[:, 1]
    ends = np.ascontiguousarray(I.segment_ends, dtype=np.int32) if \
        getattr(I, "segment_ends", None) is not None else np.zeros((1, 2), dtype=np.int32)
    capt = tv.shape[0] // 4
    code_all = np.zeros(capt, dtype=np.int32)
    code_all[:ntri] = code[:ntri]
    code = code_all
    # boundary splits grow like sqrt(vertices): 3,729 for the 784,032 vertices of the unit
    # square at max_area 1e-6 (4 sqrt(capv) was just short of them, and a full record
    # stops the kernel for a second call)
    nbends0 = 64 + 8 * int(math.sqrt(capv))
    bend_v = np.empty(nbends0, dtype=np.int32)
    bend_s = np.empty(nbends0, dtype=np.int32)
    nbend = 0
    cstats = np.zeros(len(CONFORM_STATS), dtype=np.int64)
    rstats = np.zeros(RSTATS_SIZE, dtype=np.int64)
    qstats = rstats[R_QUEUE:]
    qent, qhead = new_queue(2 * capt + 2 * RESERVE)
    nh = _initial_queue(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound,
                        floor2, qent, qhead, qstats)
    stamp = np.full(capt, -1, dtype=np.int32)
    rng = np.array([0x2545F4914F6CDD1D], dtype=np.uint64)
    kernel = refine_ordinary if I.ordinary else refine_any
    flush = 2.0 ** -180 if I.ordinary else 0.0
    offc = offcenter_constant(min_angle) if insertion == "offcenter" else 0.0
    params = np.array([bound, floor2, flush, snap, 0.0, offc,
                       1.0 if insertion == "centroid" else 0.0,
                       0.0 if split_boundary and split_segments else
                       (1.0 if split_segments else 2.0)],
                      dtype=np.float64)
    if max_steiner is None:
        max_steiner = 10 ** 9
    nv0 = nv
    stopped = False
    parts_deferred = -1         # (-1: refined in one part)
    coarse_tries = 0
    while True:
        # stamps, the cavity's queue, the fan's per-vertex slots, the flip stack (the stamps
        # survive between calls)
        scratch = np.empty(2 * capt + capv + max(capv + 16, tv.shape[0]), dtype=np.int32)
        scratch[:capt] = stamp
        left_new = max_steiner - (nv - nv0)
        params[4] = float(left_new if progress is None else min(left_new, PROGRESS_CHUNK))
        if coarse:
            params[4] = float(coarse)
        status, nv, ntri, nq, nbend, nh = kernel(
            pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg, ends,
            bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch, rng, params)
        stamp = scratch[:capt].copy()
        if coarse:
            coarse = 0
            if status == TOO_MANY_STEINER and nq > 0 and coarse_tries < 8:
                # the budget ran out among subsegment splits: a few more vertices, so
                # that the parts start with none pending
                coarse = 8 * SPLITS_PER_CALL
                coarse_tries += 1
                continue
            if status == TOO_MANY_STEINER and nq == 0:
                s = parts.in_parts(
                    dict(pts=pts, tv=tv, tn=tn, tc=tc, vt=vt, code=code, center=center,
                         vseg=vseg, stamp=stamp, ends=ends, area_bound=area_bound,
                         params=params, rstats=rstats, qent=qent, qhead=qhead, nv=nv,
                         ntri=ntri, nh=nh, expected=expected - (nv - nv0)),
                    _workers(None))
                pts, tv, tn, tc, vt, code, center, vseg, stamp, qent, qhead = (
                    s[k] for k in ("pts", "tv", "tn", "tc", "vt", "code", "center", "vseg",
                                   "stamp", "qent", "qhead"))
                nv, ntri, nh = s["nv"], s["ntri"], s["nh"]
                capv, capt = pts.shape[0], tv.shape[0] // 4
                if nq + 2 * capv + 64 > qa.shape[0]:
                    qa, qb = _grow(qa, nq + 2 * capv + 64), _grow(qb, nq + 2 * capv + 64)
                parts_deferred = s["deferred"]
                if progress is not None:
                    progress(nv - nv0, want - nv0)
            if status == TOO_MANY_STEINER:
                continue
        if status == OK and qstats[2] > 0:
            # entries were dropped from a full queue: grow it and queue every bad triangle
            qstats[2] = 0
            qent, qhead = new_queue(2 * queue_capacity(qent))
            nh = _initial_queue(pts, tv, tc, center, vseg, ends, ntri, code, area_bound,
                                bound, floor2, qent, qhead, qstats)
            if nh:
                continue
        if status == OK:
            break
        if status == TOO_MANY_STEINER:
            if progress is not None and nv - nv0 < max_steiner:
                progress(nv - nv0, want - nv0)      # a chunk done: report and go on
                continue
            stopped = True
            break
        if status == STACK_FULL or status != NEED_ROOM:
            raise RuntimeError(f"internal error: refinement status {status}; please report "
                               "this input")
        if nv + 8 > capv or ntri + 4 > tv.shape[0] // 4:
            capv, pts, vt, center, tv, tn, tc, qa, qb, bend_v, bend_s = grow_split_arrays(
                capv, pts, vt, center, tv, tn, tc, qa, qb, nq, bend_v, bend_s, nbend)
            capt = tv.shape[0] // 4
            vseg = _grow(vseg, capv, -1)
            code = _grow(code, capt, 0)
            stamp = _grow(stamp, capt, -1)
        else:
            # only a side array is full: grow that one, not the mesh
            if nbend + 2 > bend_v.shape[0]:
                bsize = 2 * bend_v.shape[0] + 64
                bend_v, bend_s = _grow(bend_v, bsize), _grow(bend_s, bsize)
            if nq + 2 * nv + 64 > qa.shape[0]:
                qsize = 2 * qa.shape[0] + 2 * nv + 64
                qa, qb = _grow(qa, qsize), _grow(qb, qsize)
        size = max(queue_capacity(qent), 2 * capt + 2 * RESERVE, 2 * nh + 2 * RESERVE)
        if size > queue_capacity(qent):
            qent = grow_queue(qent, size)
    stats = refine_stats(cstats, rstats, parts_deferred)
    left = np.empty(ntri, dtype=np.int64)
    # every bad triangle left, whatever stopped it (the budget, or a centre that could not
    # be inserted: counted above), so that the caller can report them; none when the queue
    # ran empty without a triangle skipped
    skipped = (rstats[R_OUTSIDE] + rstats[R_BLOCKED] + rstats[R_COINCIDENT] + qstats[0]
               + qstats[1])
    nleft = 0
    below = np.zeros(3, dtype=np.int64)
    if stopped or skipped or floor2 > 0:
        nleft = count_bad(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound,
                          floor2, left, below)
    stats["refine_stopped_by_budget"] = bool(stopped)
    # the triangles left below the size floor that miss the angle or the area bound
    stats["refine_floor_left"] = int(below[1])
    I.stats.update(stats)
    record_splits(I, pts, nv, tv, tn, tc, vt, ntri, nv0, bend_v, bend_s, nbend)
    I.refine_center = center[:nv].copy()
    return stats, left[:nleft], code[:ntri]
