"""The straight-line stages of :func:`small.small_mesh` (the build's checks, the segments'
insertion, the domain's classification, the result's three buffers), each a kernel without
reference counting (``_nrt=False``) on arrays the driver allocates.

Why: in the driver every array variable, view, call and tuple of arrays paid an atomic
increment and decrement (about 700 sites, a fifth of a small call's compiled time in perf);
here they cost nothing. These kernels allocate nothing and return no array (numba forbids
allocation without reference counting, and an array returned would be counted by the
caller), so the driver keeps what allocates: its arenas, the calls that return arrays and
the growth of the refinement's arrays.
"""
import numpy as np
from numba import njit

from ..build.incremental import OK, triangulate_ordinary
from ..constrain.cdt import check_segments
from ..constrain.edit import vertex_corners
from ..constrain.extract import _fill_half, _first_rows, _place_half, first_real
from ..constrain.regions import (_flood_plain, crossing_segments, first_ghost, flood,
                                 is_ghost, locate_seeds_ordinary)
from ..constrain.segments import insert_segments_ordinary
from .kernel import R_BLOCKED, R_COINCIDENT, R_OUTSIDE, count_bad

# the step that gave up (``counts[1]`` with ``small.FALLBACK``; tests check it): coordinates
# that need the predicates for any input, the build (collinear input), duplicate vertices, a
# bad segment, the refinement extent, growth during segment insertion, a hole seed or a region
# seed the driver would warn about, an open hole, a job for two parts or too large, a full
# queue, an internal status, no triangle left, the output on two threads, the size-field
# rounds run out
(GAVE_UP_PREDICATES, GAVE_UP_BUILD, GAVE_UP_DUPLICATES, GAVE_UP_SEGMENT, GAVE_UP_EXTENT,
 GAVE_UP_SEGMENT_ROOM, GAVE_UP_HOLE_SEED, GAVE_UP_OPEN_HOLE, GAVE_UP_REGION_SEED, GAVE_UP_LARGE,
 GAVE_UP_QUEUE_FULL, GAVE_UP_STATUS, GAVE_UP_EMPTY, GAVE_UP_TWO_THREADS,
 GAVE_UP_ROUNDS) = range(1, 16)
HEADER = 12         # the counts that head the int64 buffer of a result (see ``small_mesh``)


@njit(cache=True, _nrt=False)
def build_stage(spts, order, labels, tv, tn, tc, stack, bstats, dup_of, pts, vt, seg,
                dup_rows, key, refining):
    """``triangulate_vertices`` on the sorted points ``spts`` (``order``: their input rows,
    copied to ``labels``), then the segments' validation and the refinement extent. Returns
    ``(the step that gave up or 0, triangles)``; ``pts`` gets the points, ``tc`` no
    segments, ``vt`` a corner of each vertex."""
    n = spts.shape[0]
    for i in range(n):
        labels[i] = order[i]
        dup_of[i] = -1
        dup_rows[i] = -1
    for i in range(bstats.shape[0]):
        bstats[i] = 0
    status, ntri = triangulate_ordinary(spts, tv, tn, stack, bstats, dup_of)
    if status != OK:
        return GAVE_UP_BUILD, ntri
    for i in range(n):
        if dup_of[i] >= 0:
            return GAVE_UP_DUPLICATES, ntri
    for i in range(n):
        pts[i, 0] = spts[i, 0]
        pts[i, 1] = spts[i, 1]
    for i in range(tc.shape[0]):
        tc[i] = -1
    vertex_corners(tv, ntri, np.int64(n), vt)
    # the segments' validation, the extent
    code, _ = check_segments(seg, np.int64(n), dup_rows, key)
    if code != 0:
        return GAVE_UP_SEGMENT, ntri
    if refining:
        x0, x1, y0, y1 = spts[0, 0], spts[0, 0], spts[0, 1], spts[0, 1]
        for i in range(n):
            x0 = min(x0, spts[i, 0])
            x1 = max(x1, spts[i, 0])
            y0 = min(y0, spts[i, 1])
            y1 = max(y1, spts[i, 1])
        extent = max(x1 - x0, y1 - y0)
        if not (2.0 ** -300 <= extent <= 2.0 ** 300):
            return GAVE_UP_EXTENT, ntri
    return 0, ntri


@njit(cache=True, _nrt=False)
def insert_stage(pts, n, tv, tn, tc, vt, ntri, wa, wb, ws, nseg, bend_v, bend_s, scratch,
                 stack, rng, seed, sstats, pieces, sa, sb, snap, ends, bends):
    """``cdt.insert``: the segments into the triangulation; ``ends`` (nseg, 2) the segments'
    internal ends, ``bends`` (at least ``bend_v``'s rows) the pairs (vertex, segment) of the
    vertices added. Returns ``(status, vertices, triangles, bends)``."""
    for i in range(nseg):
        pieces[i] = 0
    for i in range(sstats.shape[0]):
        sstats[i] = 0
    rng[0] = seed
    kstatus, nv, ntri, _, nbend = insert_segments_ordinary(
        pts, n, tv, tn, tc, vt, ntri, wa, wb, ws, nseg, bend_v, bend_s,
        np.int64(0), scratch, stack, rng, sstats, pieces, sa, sb, snap, 2.0 ** -180,
        np.int64(64 * (nseg + n) + 1024))
    for i in range(nseg):
        ends[i, 0] = sa[i]
        ends[i, 1] = sb[i]
    for i in range(nbend):
        bends[i, 0] = bend_v[i]
        bends[i, 1] = bend_s[i]
    return kstatus, nv, ntri, nbend


@njit(cache=True, _nrt=False)
def _seed_slot(pts, tv, tn, tc, ntri, x, y, start, rng, where, out_t, out_z):
    """The slot of a seed at ``(x, y)``, or -1 where ``domain._seed_slot`` would warn
    (``where`` (1, 2), ``out_t``, ``out_z``: scratch of one)."""
    where[0, 0] = x
    where[0, 1] = y
    locate_seeds_ordinary(pts, tv, tn, ntri, where, start, out_t, out_z, rng)
    t = out_t[0]
    z = out_z[0]
    if z == -1 or z == 2 or z == -2:
        return np.int64(-1)
    if z >= 10 and tc[4 * t + (z - 10)] >= 0:
        return np.int64(-1)
    return t


@njit(cache=True, _nrt=False)
def classify_stage(pts, tv, tn, tc, vt, ntri, holes, regions, convex_hull, seed, state, queue,
                   rng, where, out_t, out_z, attr_c, area_c):
    """``domain._classify``: ``state`` (``ntri``) 0 inside, 1 outside or in a hole, ``2 + i``
    in region ``i``; ``attr_c``, ``area_c`` (``2 + regions``) each state's attribute and
    area bound (NaN: none). Returns the step that gave up, or 0."""
    for t in range(ntri):
        state[t] = 0
    ghost = first_ghost(tv, ntri)
    if not convex_hull:
        _flood_plain(tv, tn, tc, ghost, state, np.int64(1), queue)
    start = np.int64(vt[0] >> 2)
    if is_ghost(tv, start):
        start = np.int64(first_real(tv, ntri))
    rng[0] = seed
    for i in range(holes.shape[0]):
        t = _seed_slot(pts, tv, tn, tc, ntri, holes[i, 0], holes[i, 1], start, rng, where,
                       out_t, out_z)
        if t < 0 or state[t] == 1:
            return GAVE_UP_HOLE_SEED
        _, open_boundary = flood(tv, tn, tc, ntri, t, state, np.int64(1), queue)
        if open_boundary:
            return GAVE_UP_OPEN_HOLE
    nreg = regions.shape[0]
    for i in range(2 + nreg):
        attr_c[i] = 0.0
        area_c[i] = np.nan
    for i in range(nreg):
        t = _seed_slot(pts, tv, tn, tc, ntri, regions[i, 0], regions[i, 1], start, rng, where,
                       out_t, out_z)
        if t < 0 or state[t] == 1:
            return GAVE_UP_REGION_SEED
        if state[t] >= 2:
            continue        # (a second seed in a region: the first wins, no warning)
        flood(tv, tn, tc, ntri, t, state, np.int64(2 + i), queue)
        attr_c[2 + i] = regions[i, 2]
        if np.isfinite(regions[i, 3]) and regions[i, 3] > 0:
            area_c[2 + i] = regions[i, 3]
    return 0


@njit(cache=True, _nrt=False)
def pack_stage(tv, tn, tc, ntri, state, newid, labels, attr_c, area_c, n, nv, m, room,
               points, pts, seg, smark, vmark, nseg0, pieces, bends, hull, triangles,
               neighbors, edge_segment, attr, area, segments, local, marked, count, first,
               wide, intersections, out):
    """``mesh_assemble._assemble`` (one thread) into the int32 buffer ``out`` (see
    ``small_mesh``; ``triangles``, ``neighbors``, ``edge_segment`` are its first rows,
    ``attr`` and ``area`` views of the float buffer); ``segments``, ``local``, ``marked``
    (``room`` rows), ``count``, ``first`` (a row per segment), ``wide`` (a row per bend),
    ``intersections`` (a row per added vertex): scratch. Returns the number of
    subsegments."""
    nseg = seg.shape[0]
    for i in range(nseg):
        count[i] = 0
        first[i] = 0
    k = _fill_half(tv, tn, tc, np.int64(0), ntri, state, newid, labels, attr_c, area_c,
                   triangles, neighbors, edge_segment, attr, area, marked, count)
    total = _first_rows(count, first, np.int64(nseg))
    _place_half(tv, tn, tc, newid, labels, marked, k, count, edge_segment, segments, local)
    nb = bends.shape[0]
    for i in range(nb):
        wide[i, 0] = labels[bends[i, 0]]
        wide[i, 1] = bends[i, 1]
    for i in range(nv - n):
        intersections[i, 0] = -1
        intersections[i, 1] = -1
    crossing_segments(wide, np.int64(n), intersections)
    # the int32 buffer after its 9 m entries of the triangles' rows: the pairs
    # (subsegments, intersections, segments, bends), the subsegments' segments and their
    # markers, the hull, the vertex markers, the vertex map, the added vertices, the
    # repeated segments
    o = 9 * m
    for i in range(total):
        out[o] = segments[i, 0]
        out[o + 1] = segments[i, 1]
        o += 2
    for i in range(nv - n):
        out[o] = intersections[i, 0]
        out[o + 1] = intersections[i, 1]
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
    for i in range(hull.shape[0]):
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
    return total


@njit(cache=True, _nrt=False)
def counts_stage(counts, m, total, nh, nv, nrep, nseg, nb, nleft, stopped, nstats, nf, bstats,
                 sstats, refining, refine_index, cstats, rstats, rounds, floor_left, removed,
                 pieces):
    """The int64 buffer: the ``HEADER`` counts, the values of ``stats``, each segment's
    pieces (see ``small_mesh``)."""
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
    counts[11] = nf
    o = HEADER
    for i in range(bstats.shape[0]):
        counts[o] = bstats[i]
        o += 1
    for i in range(sstats.shape[0]):
        counts[o] = sstats[i]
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
    counts[o] = removed                     # triangles_removed
    o += 1
    for i in range(nseg):
        counts[o + i] = pieces[i]


@njit(cache=True, _nrt=False)
def floats_stage(xy, points, pts, n, nv, m, tv, left, nleft, features):
    """The float buffer but for the attributes and area bounds (``pack_stage`` writes them):
    the points, the centroid of the first bad triangle left, the feature sizes."""
    for i in range(nv):
        xy[2 * i] = points[i, 0] if i < n else pts[i, 0]
        xy[2 * i + 1] = points[i, 1] if i < n else pts[i, 1]
    xy[2 * nv + 2 * m] = 0.0
    xy[2 * nv + 2 * m + 1] = 0.0
    if nleft:
        t = left[0]
        a, b, c = tv[4 * t], tv[4 * t + 1], tv[4 * t + 2]
        xy[2 * nv + 2 * m] = (pts[a, 0] + pts[b, 0] + pts[c, 0]) / 3
        xy[2 * nv + 2 * m + 1] = (pts[a, 1] + pts[b, 1] + pts[c, 1]) / 3
    o = 2 * nv + 2 * m + 2
    nf = features.shape[0]
    for i in range(nf):                     # grading: the input's feature sizes, by point
        xy[o + 2 * i] = pts[i, 0]
        xy[o + 2 * i + 1] = pts[i, 1]
        xy[o + 2 * nf + i] = features[i]


@njit(cache=True, _nrt=False)
def round_end_stage(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound, floor2,
                    stopped_now, left, below, round_c, round_r, qstats, cstats, rstats, rbend_v,
                    rbend_s, rnbend, bends, nb_old, pieces):
    """The end of a refinement round: the bad triangles left (``left``, ``count_bad``'s
    counts in ``below``) where there may be some, the round's counters summed into
    ``cstats`` and ``rstats``, its bends after the ``nb_old`` rows of ``bends`` and counted
    in ``pieces`` (``split_point.record_splits``). Returns the number left."""
    skipped = (round_r[R_OUTSIDE] + round_r[R_BLOCKED] + round_r[R_COINCIDENT]
               + qstats[0] + qstats[1])
    for i in range(3):
        below[i] = 0
    nleft = 0
    if stopped_now or skipped or floor2 > 0:
        nleft = count_bad(pts, tv, tc, center, vseg, ends, ntri, code, area_bound, bound,
                          floor2, left, below)
    for i in range(cstats.shape[0]):        # (summed over the rounds)
        cstats[i] += round_c[i]
    for i in range(rstats.shape[0]):
        rstats[i] += round_r[i]
    for i in range(rnbend):
        bends[nb_old + i, 0] = rbend_v[i]
        bends[nb_old + i, 1] = rbend_s[i]
        pieces[rbend_s[i]] += 1
    return nleft


@njit(cache=True, _nrt=False)
def fill_from(a, lo, fill):
    """``a[lo:] = fill``."""
    for i in range(lo, a.shape[0]):
        a[i] = fill


@njit(cache=True, _nrt=False)
def region_state(code, state_of, ntri, state):
    """``state[t]``, the region state of each slot from its code (``refine_domain``'s
    ``state_of[code]``, 1 for code 0)."""
    for t in range(ntri):
        c = code[t]
        state[t] = 1 if c == 0 else state_of[c]
