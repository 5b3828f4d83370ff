"""Delaunay refinement by circumcentre insertion (Ruppert 1995; Chew 1993; Shewchuk 2002,
*Delaunay refinement algorithms for triangular mesh generation*, CGTA 22).

The loop, worst triangle first:

1. While a subsegment is encroached (an apex inside its diametral circle), split it: the
   conforming kernel of ``constrain.conform`` (midpoints, concentric power-of-two shells
   around vertices where segments meet, so that small input angles do not make the splits
   chase each other for ever; Ruppert's and Shewchuk's rule).
2. Pop the worst bad triangle (``quality.py`` judges, ``queue.py`` keeps them in buckets:
   those bad by their angle by ratio, worst first, then those only too large, largest
   first); drop it when stale. Locate its circumcentre (or off-centre),
   exactly, starting from the triangle itself. When no subsegment is encroached every
   circumcentre lies in the domain (Ruppert's lemma); a centre found outside anyway (a
   rounded split point that bent a segment) leaves that triangle as it is, counted.
3. Probe the centre's cavity, the triangles whose circumcircle contains it reachable without
   crossing a subsegment: a subsegment on its boundary whose diametral circle contains the
   centre is encroached by it. Then the centre is *not* inserted; those subsegments are
   split instead (step 1) and the triangle goes back into the queue (Ruppert's rule). If no
   split was possible, the triangle is left as it is, counted.
4. Otherwise insert the centre: the cavity the probe found is replaced by the fan of the
   centre over its boundary (Bowyer-Watson, ``cavity.py``: each incircle test made once),
   or, when that fan would not be valid, by a split and Lawson flips (exact, counted);
   then queue the bad triangles around it.

New triangles take the region code of the triangle they were cut from (in the fan: the
cavity triangle whose boundary edge they stand on); a cavity never joins two regions (they
are separated by subsegments), so every slot keeps a valid code.
A triangle whose small angle lies between two segments meeting at a vertex is not refined
for its angle (the angle is the input's; Shewchuk 2002 section 7), nor one whose shortest
edge is below the size floor; both are counted.
"""
import math

import numpy as np
from numba import njit

from ..build.incremental import (_incircle_any, _incircle_ordinary, _orient_any,
                                 _orient_ordinary)
from ..constrain.conform import TOO_MANY_STEINER, _find_edge, boundary_edge, conform_any, \
    conform_ordinary
from ..constrain.edit import NEED_ROOM, OK, everywhere, legalize_around, locate, split_at
from ..mesh.prefetch import prefetch
from ..mesh.topology import prv
from .cavity import fan_insert, probe
from .placement import _in_cluster, _segment_of, _steiner_point
from .quality import badness, ratio_area
from .queue import ENTRY, queue_compact, queue_pop, queue_push


BAD_WALK = 7            # a point location ran out of steps (a corrupt mesh)
SPLITS_PER_CALL = 16    # subsegment splits per call of the conforming kernel
RESERVE = 4096          # free queue entries kept for the triangles around new vertices

# counters
(R_INSERTED, R_ENCROACHED, R_OUTSIDE, R_BLOCKED, R_SMALL_ANGLE, R_FLOOR, R_STALE, R_POPPED,
 R_TOKEN, R_COINCIDENT, R_FLIPPED, R_QUEUE) = range(12)
STAT_NAMES = ("refine_circumcenters", "refine_encroaching_centers", "refine_outside_centers",
              "refine_blocked", "refine_small_input_angles", "refine_below_floor",
              "refine_stale_entries", "refine_queue_pops", "refine_token",
              "refine_coincident_centers", "refine_flip_insertions")
# rstats[R_QUEUE:]: the counters of quality.badness (small input angles, below the floor,
# entries dropped from a full queue), then three it may count into when not counting
# (R_QUEUE + 6 entries in all: the kernel allocates nothing)
RSTATS_SIZE = R_QUEUE + 6


@njit(inline="always")
def _push_star(pts, tv, tn, tc, vt, center, vseg, ends, v, code, area_bound, bound, floor2,
               qent, qhead, nh, qstats, budget):
    """Queue the bad triangles around vertex ``v``."""
    c0 = vt[v]
    t0 = c0 >> 2
    t = t0
    k = c0 - 4 * t
    for _ in range(budget):
        key = badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2, qstats)
        if key >= 0:
            if nh < qent.shape[0] // 5:
                nh = queue_push(qent, qhead, nh, key, t, tv[4 * t], tv[4 * t + 1],
                                tv[4 * t + 2])
            else:
                qstats[2] += 1          # dropped: the caller rescans the mesh
        e = tn[4 * t + prv(k)]
        t = e >> 2
        k = prv(e - 4 * t)
        if t == t0:
            break
    return nh


@njit(inline="always")
def _prefetch_next(pts, tv, tn, tc, vt, code, stamp, at, qent, qhead, bucket):
    """Ask for the memory the next pops of ``bucket`` will read, in two stages
    (``mesh/prefetch.py``): for the entry after next, its slot's vertices, neighbours, marks,
    its corners' coordinates and per-vertex slots (``vt`` and the fan's ``at``, which an
    insertion rewrites), and the entry that follows it; for the next entry, whose
    neighbours were asked for one pop ago, the slots around it that the cavity search
    reads first. A pop is then served from the cache, stale or not."""
    e1 = qhead[bucket]
    if e1 < 0:
        return
    t1 = qent[ENTRY * e1]
    for k in range(3):
        u = tn[4 * t1 + k] >> 2
        prefetch(tv, 4 * u)
        prefetch(stamp, u)
    e2 = qent[ENTRY * e1 + 4]
    if e2 < 0:
        return
    t2 = qent[ENTRY * e2]
    prefetch(tv, 4 * t2)
    prefetch(tn, 4 * t2)
    prefetch(tc, 4 * t2)
    prefetch(code, t2)
    prefetch(stamp, t2)
    for i in range(1, 4):
        x = qent[ENTRY * e2 + i]
        prefetch(pts[:, 0], x)
        prefetch(vt, x)
        prefetch(at, x)
    e3 = qent[ENTRY * e2 + 4]
    if e3 >= 0:
        prefetch(qent, ENTRY * e3)


@njit(inline="always")
def _removes(pts, tv, tn, tc, vt, code, t, w, zeros, where, px, py, keep, stamp, token,
             bfs, qa, qb, nq, incircle, budget):
    """With segments kept whole (``keep`` 1: the boundary's, 2: all): whether inserting
    ``(px, py)``, located in slot ``w``, would remove the bad triangle ``t``: the point
    inside the domain, not on a kept subsegment, and ``t`` in its cavity (reached without
    crossing a subsegment), or (``keep`` 1) encroaching a subsegment that may be split
    (the caller splits it first, as without ``-Y``). A centre beyond a kept segment would
    only cut up the far side, and ``t`` would be left bad without a word."""
    if zeros == -1 or code[w] == 0:
        return False
    if zeros == 2:
        return True                 # on a vertex: the caller counts it
    if zeros == 1 and tc[4 * w + where] >= 0 and \
            (keep == 2 or boundary_edge(tv, tn, 4 * w + where, code)):
        return False
    end, _found, _ncav = probe(pts, tv, tn, tc, w, px, py, stamp, token, bfs, qa, qb, nq, incircle,
                               everywhere, stamp, 0)
    if stamp[t] == token:
        return True
    if keep == 1:
        for q in range(nq, end):
            ce = _find_edge(tv, tn, vt, -qa[q] - 1, qb[q], budget)
            if ce >= 0 and not boundary_edge(tv, tn, ce, code):
                return True
    return False


@njit(inline="always")
def refine(pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg, ends,
           bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch, rng,
           params, orient, incircle, split):
    """Refine until no bad triangle is left (see the module header). ``scratch``: per slot
    a stamp (kept between calls) and the cavity search's queue, per vertex a slot (the
    fan's scratch), then the flip stack. ``params``: the ratio
    bound, the squared size floor, the flush threshold, the snap, the most new
    vertices (``max_new``), the off-centre constant (0: circumcentres), whether to insert
    centroids instead, which subsegments stay unsplit (0: none, 1: the domain's
    boundary, ``-Y``; 2: all, ``-YY``). The queue is ``queue.py``'s
    (``qent``, ``qhead``, ``nh`` entries). Returns ``(status, nv,
    ntri, nq, nbend, nh)``: OK, NEED_ROOM (state consistent: grow and call again),
    TOO_MANY_STEINER after ``max_new`` new vertices, or an error status."""
    # (numba inlines functions of at most 30 arguments: the scalars come in one array, the
    # queue's counters are the tail of ``rstats``)
    qstats = rstats[R_QUEUE:]
    capt = tv.shape[0] // 4
    stamp = scratch[:capt]
    bfs = scratch[capt:2 * capt]
    at = scratch[2 * capt:2 * capt + pts.shape[0]]
    stack = scratch[2 * capt + pts.shape[0]:]
    recount = rstats[R_QUEUE + 3:R_QUEUE + 6]  # (the second judgement is not counted)
    bound = params[0]
    floor2 = params[1]
    flush = params[2]
    snap = params[3]
    max_new = np.int64(params[4])
    offc = params[5]
    centroid = params[6] != 0.0
    keep_boundary = np.int64(params[7])
    capv = pts.shape[0]
    capt = tv.shape[0] // 4
    added = 0
    retry = -1                  # a bad triangle waiting for the splits its centre asked for
    retry_bucket = 0
    ra = rb = rc = -1
    retry_nv = 0
    while True:
        if nh + RESERVE > qent.shape[0] // 5:
            # most entries of a full queue are stale (their triangles were split or
            # flipped since): drop those before asking for a bigger queue
            nh = queue_compact(tv, qent, qhead, nh)
        if (nv + 2 > capv or ntri + 4 > capt or nq + 2 * nv + 64 > qa.shape[0]
                or nbend + 2 > bend_v.shape[0] or nh + RESERVE > qent.shape[0] // 5
                or nv + 8 > stack.shape[0]):
            if retry >= 0:
                nh = queue_push(qent, qhead, nh, retry_bucket, retry, ra, rb, rc)
            return NEED_ROOM, nv, ntri, nq, nbend, nh
        budget = 4 * ntri + 16
        if nq > 0:
            nb0 = nbend
            nv0 = nv
            status, nv, ntri, nq, nbend = split(
                pts, nv, tv, tn, tc, vt, ntri, qa, qb, nq, center, code, bend_v, bend_s,
                nbend, stack, cstats, min(max_new - added, SPLITS_PER_CALL), flush, snap,
                keep_boundary)
            added += nv - nv0
            for q in range(nb0, nbend):
                vseg[bend_v[q]] = bend_s[q]
            for q in range(nb0, nbend):
                nh = _push_star(pts, tv, tn, tc, vt, center, vseg, ends, bend_v[q], code, area_bound,
                                bound, floor2, qent, qhead, nh, qstats, 4 * ntri + 16)
            if status == TOO_MANY_STEINER and added < max_new:
                continue                # only this call's share: go on
            if retry >= 0 and (nq == 0 or status != OK):
                if nv > retry_nv or status != OK:
                    nh = queue_push(qent, qhead, nh, retry_bucket, retry, ra, rb, rc)
                else:
                    rstats[R_BLOCKED] += 1
                retry = -1
            if status != OK:
                return status, nv, ntri, nq, nbend, nh
            continue
        if nh == 0:
            return OK, nv, ntri, nq, nbend, nh
        if added >= max_new:
            return TOO_MANY_STEINER, nv, ntri, nq, nbend, nh
        nh, bucket, t, a, b, c = queue_pop(qent, qhead, nh)
        rstats[R_POPPED] += 1
        _prefetch_next(pts, tv, tn, tc, vt, code, stamp, at, qent, qhead, bucket)
        if tv[4 * t] != a or tv[4 * t + 1] != b or tv[4 * t + 2] != c or code[t] == 0:
            rstats[R_STALE] += 1
            continue
        # judged again now: what it was pushed for may have changed (a neighbour's vertex
        # has learned its segment since)
        if badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2,
                   recount) < 0:
            rstats[R_STALE] += 1
            continue
        px, py = _steiner_point(pts, a, b, c, offc, centroid)
        if not (abs(px) < math.inf and abs(py) < math.inf):
            rstats[R_OUTSIDE] += 1
            continue
        if abs(px) < flush:
            px = 0.0
        if abs(py) < flush:
            py = 0.0
        w, zeros, where = locate(pts, tv, tn, t, px, py, rng, orient, budget)
        if zeros == -2:
            return BAD_WALK, nv, ntri, nq, nbend, nh
        if keep_boundary != 0:
            # with segments kept whole a centre may lie outside, or beyond a segment; a
            # triangle too large takes its centroid instead (inside it, so the area bound
            # is still reached), one only too thin is left (counted)
            rstats[R_TOKEN] += 1
            ok = _removes(pts, tv, tn, tc, vt, code, t, w, zeros, where, px, py,
                          keep_boundary, stamp, rstats[R_TOKEN], bfs, qa, qb, nq, incircle,
                          budget)
            if not ok and ratio_area(pts, a, b, c)[1] > area_bound[code[t]]:
                px, py = _steiner_point(pts, a, b, c, 0.0, True)
                w, zeros, where = locate(pts, tv, tn, t, px, py, rng, orient, budget)
                if zeros == -2:
                    return BAD_WALK, nv, ntri, nq, nbend, nh
                rstats[R_TOKEN] += 1
                ok = _removes(pts, tv, tn, tc, vt, code, t, w, zeros, where, px, py,
                              keep_boundary, stamp, rstats[R_TOKEN], bfs, qa, qb, nq,
                              incircle, budget)
            if not ok:
                rstats[R_OUTSIDE] += 1
                continue
        if zeros == -1 or code[w] == 0:
            rstats[R_OUTSIDE] += 1
            continue
        if zeros == 2:
            rstats[R_COINCIDENT] += 1
            continue
        rstats[R_TOKEN] += 1
        nq0 = nq
        nq, found, ncav = probe(pts, tv, tn, tc, w, px, py, stamp, rstats[R_TOKEN], bfs, qa, qb,
                                nq, incircle, everywhere, stamp, 0)
        if found > 0 and keep_boundary != 0:
            # Triangle's -Y: the domain's boundary is never split (-YY: no segment is),
            # and a centre that encroaches only kept subsegments goes in all the same
            kept = nq0
            for q in range(nq0, nq):
                if keep_boundary == 2:
                    break
                ce = _find_edge(tv, tn, vt, -qa[q] - 1, qb[q], budget)
                if ce >= 0 and not boundary_edge(tv, tn, ce, code):
                    qa[kept] = qa[q]
                    qb[kept] = qb[q]
                    kept += 1
            found = kept - nq0
            nq = kept
        if found > 0:
            # Shewchuk 2002 section 7: a subsegment in a cluster around a small input angle
            # is not split for a centre when the half it would leave is shorter than the
            # triangle's shortest edge (that would only chase the angle into its corner);
            # the triangle is left as the input's doing. Not for a triangle too large:
            # an area bound is a size, reached by splitting whatever it takes
            shortest = math.inf
            if ratio_area(pts, a, b, c)[1] > area_bound[code[t]]:
                shortest = 0.0
            for (p_, q_) in ((a, b), (b, c), (c, a)):
                shortest = min(shortest, math.hypot(pts[p_, 0] - pts[q_, 0],
                                                    pts[p_, 1] - pts[q_, 1]))
            forced = False
            for q in range(nq0, nq):
                u_ = -qa[q] - 1
                w_ = qb[q]
                half = 0.5 * math.hypot(pts[u_, 0] - pts[w_, 0], pts[u_, 1] - pts[w_, 1])
                sid = vseg[u_] if vseg[u_] >= 0 else vseg[w_]
                if sid < 0:
                    sid = _segment_of(tv, tn, tc, vt, u_, w_)
                # only the piece at the apex: splitting it is what walks into the corner
                for apex in (np.int64(u_), np.int64(w_)):
                    if half < shortest and sid >= 0 and center[apex] and \
                            _in_cluster(pts, tv, tn, tc, vt, center, ends, sid, apex):
                        forced = True
                if forced:
                    break
            if forced:
                nq = nq0
                qstats[0] += 1
                continue
            rstats[R_ENCROACHED] += 1
            # split them first (the branch above); the triangle goes back into the queue
            # then, unless no split was possible
            retry = t
            retry_bucket = bucket
            ra = a
            rb = b
            rc = c
            retry_nv = nv
            continue
        nq = nq0
        v = nv
        pts[v, 0] = px
        pts[v, 1] = py
        center[v] = False
        if not fan_insert(pts, tv, tn, tc, vt, code, v, ntri, bfs, ncav, stamp,
                          rstats[R_TOKEN], at, stack, orient):
            # (a cavity whose fan would not be valid: split and flip instead)
            rstats[R_FLIPPED] += 1
            # (on an unconstrained edge, zeros == 1: a constrained one would have been
            # encroached); the new triangles take the codes of the ones they split
            across = code[tn[4 * w + where] >> 2] if zeros == 1 else code[w]
            sp = split_at(tv, tn, tc, vt, w, where, zeros == 1, v, ntri, stack)
            code[ntri] = code[w]
            code[ntri + 1] = across
            legalize_around(pts, tv, tn, tc, vt, v, stack, sp, orient, incircle)
        ntri += 2
        nv += 1
        added += 1
        rstats[R_INSERTED] += 1
        nh = _push_star(pts, tv, tn, tc, vt, center, vseg, ends, v, code, area_bound, bound, floor2,
                        qent, qhead, nh, qstats, 4 * ntri + 16)


# The entry points are compiled without the reference-counting runtime: the kernel allocates
# nothing (its scratch comes in ``scratch`` and ``rstats``), and with it every array view and
# inlined call paid atomic increments and decrements, a fifth of the refinement's time.
@njit(cache=True, _nrt=False)
def refine_ordinary(pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg,
                    ends, bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch,
                    rng, params):
    """:func:`refine` with the predicates for ordinary coordinates (the conforming kernel
    is called, not inlined: it is compiled and cached once)."""
    return refine(pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg,
                  ends, bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch,
                  rng, params, _orient_ordinary, _incircle_ordinary, conform_ordinary)


@njit(cache=True, _nrt=False)
def refine_any(pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg, ends,
               bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch, rng,
               params):
    """:func:`refine` with the predicates for any finite coordinates."""
    return refine(pts, nv, tv, tn, tc, vt, ntri, code, area_bound, qa, qb, nq, center, vseg,
                  ends, bend_v, bend_s, nbend, cstats, rstats, qent, qhead, nh, scratch,
                  rng, params, _orient_any, _incircle_any, conform_any)


# (the loops over every triangle without numba's reference counts: with them, the inlined
# badness test paid an atomic increment and decrement per array per triangle, a quarter of
# a small call's time in perf)
@njit(cache=True, _nrt=False)
def _initial_queue(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound, floor2,
                   qent, qhead, qstats):
    """Queue every bad triangle of the first ``ntri`` slots; the queue's new count."""
    nh = 0
    for t in range(ntri):
        key = badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2, qstats)
        if key >= 0:
            nh = queue_push(qent, qhead, nh, key, t, tv[4 * t], tv[4 * t + 1],
                            tv[4 * t + 2])
    return nh


@njit(cache=True, _nrt=False)
def count_bad(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound, floor2, out,
              qstats):
    """Slots of the bad triangles left (``out``), for the report; returns their number.
    ``qstats`` (3 zeros on entry): ``badness``'s counts, ``qstats[1]`` the triangles that
    miss a bound but are left as they are below the size floor."""
    m = 0
    for t in range(ntri):
        if badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2, qstats) >= 0:
            out[m] = t
            m += 1
    return m
