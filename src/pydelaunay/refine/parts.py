"""Delaunay refinement of a large job on two threads: the mesh cut in two parts, each refined
by its own thread, then the band where they meet by the sequential kernel.

The idea is the one behind parallel Delaunay refinement (Spielman, Teng and Ungor 2002,
*Parallel Delaunay refinement: algorithms and analyses*: independent points inserted at once
give what Ruppert's method gives inserting them in turn; Chernikov and Chrisochoides 2009, *A
template for developing next generation parallel Delaunay refinement methods*, FEAD 45: points
are Delaunay-independent when their cavities neither overlap nor touch). Here the ownership is
static, so no lock is needed:

1. The sequential kernel refines the job for a small share of its expected vertices (the
   largest triangles go first, so the mesh is then evenly coarse).
2. Each slot is given to part 0 or 1 by its centroid's side of the weighted median (by
   area over area bound: the work still to come) along the domain's longer extent; each
   part gets its own range of new slots and vertex rows.
3. Both parts refine at once, each popping only its own bad triangles. An insertion goes
   ahead only when its point location, its cavity and every neighbour of its cavity are in
   the part (a slot of the other part is never read: ``constrain.edit.locate_within``,
   ``cavity.probe``); anything else (a cavity reaching the other part, an encroached
   subsegment, a centre outside or on a vertex, a fan that would not be valid) is deferred
   with its queue entry. So each part's insertion is exactly the one the sequential kernel
   would make on the current mesh, no slot is written by two threads, and a part's work
   depends only on its own slots: the result is the same on one thread or two.
4. The two ranges are closed up (slots and vertex rows renumbered) and the sequential
   kernel finishes from the deferred entries and whatever a part left in its queue: the band
   along the cut, the subsegments' splits and the cases above.

``vt`` (a corner per vertex) is shared: a vertex on the cut may be written by both parts,
each time with a corner of the writer's that stays valid while the writer does not touch the
vertex again; it is read during the parts only for the vertices a part created.
"""
import math

import numpy as np
from numba import njit

from ..build.incremental import _incircle_ordinary, _orient_ordinary
from ..constrain.edit import NEED_ROOM, OK, locate_within, owned_by
from .cavity import fan_insert, probe
from .kernel import BAD_WALK, R_INSERTED, R_POPPED, R_QUEUE, R_STALE, R_TOKEN, \
    RESERVE, _prefetch_next, _push_star
from .placement import _steiner_point
from .quality import badness
from .queue import ENTRY, new_queue, queue_compact, queue_pop, queue_push, queue_transfer

PARTS_MIN = 150_000      # expected new vertices from which a job is refined in two parts
COARSE_SHARE = 1 / 32    # the share of them the sequential kernel inserts first
ROOM_SHARE = 0.62        # each part's vertex rows, as a share of the expected new vertices
ROOM_TOP = 8192          # and on top of that share
FAN_ROOM = 1 << 16       # a part's fan scratch (a larger cavity is deferred)


@njit(cache=True, nogil=True, _nrt=False)
def refine_part(pts, tv, tn, tc, vt, code, area_bound, center, vseg, ends, owner, part, nv,
                vend, ntri, tend, rstats, qent, qhead, nh, dent, dhead, nd, stamp, bfs, at,
                room, qa, qb, rng, params):
    """Refine part ``part`` (the slots ``t`` with ``owner[t] == part``), inserting vertices
    at rows ``nv .. vend - 1`` and triangles at slots ``ntri .. tend - 1``, from its queue
    (``qent``, ``qhead``, ``nh`` entries); deferred entries go to (``dent``, ``dhead``,
    ``nd``). ``params`` as ``kernel.refine``'s. Returns ``(status, nv, ntri, nh, nd)``: OK
    when the queue ran empty, NEED_ROOM when a range or the deferred queue is full (the
    queue keeps the rest), BAD_WALK on a corrupt mesh."""
    qstats = rstats[R_QUEUE:]
    recount = rstats[R_QUEUE + 3:R_QUEUE + 6]
    bound = params[0]
    floor2 = params[1]
    flush = params[2]
    offc = params[5]
    centroid = params[6] != 0.0
    qcap = qent.shape[0] // ENTRY
    dcap = dent.shape[0] // ENTRY
    budget = tv.shape[0] + 16
    while nh > 0:
        if nh + RESERVE > qcap:
            nh = queue_compact(tv, qent, qhead, nh)
        if nh + RESERVE > qcap or nv + 2 > vend or ntri + 4 > tend or nd + 2 > dcap:
            return NEED_ROOM, nv, ntri, nh, nd
        nh, bucket, t, a, b, c = queue_pop(qent, qhead, nh)
        rstats[R_POPPED] += 1
        _prefetch_next(pts, tv, tn, tc, vt, code, stamp, at, qent, qhead, bucket)
        if tv[4 * t] != a or tv[4 * t + 1] != b or tv[4 * t + 2] != c or code[t] == 0 or \
                badness(pts, tv, tc, center, vseg, ends, t, code, area_bound, bound, floor2,
                        recount) < 0:
            rstats[R_STALE] += 1
            continue
        px, py = _steiner_point(pts, a, b, c, offc, centroid)
        if abs(px) < flush:
            px = 0.0
        if abs(py) < flush:
            py = 0.0
        w = -1
        ncav = 0
        if abs(px) < math.inf and abs(py) < math.inf:
            w, zeros, _where = locate_within(pts, tv, tn, t, px, py, rng, _orient_ordinary,
                                             budget, owned_by, owner, part)
            if zeros == -2:
                return BAD_WALK, nv, ntri, nh, nd
            if zeros < 0 or zeros == 2 or code[w] == 0:
                w = -1
            else:
                rstats[R_TOKEN] += 1
                _nq, found, ncav = probe(pts, tv, tn, tc, w, px, py, stamp, rstats[R_TOKEN],
                                         bfs, qa, qb, 0, _incircle_ordinary, owned_by, owner,
                                         part)
                if found != 0:
                    w = -1
        if w >= 0:
            pts[nv, 0] = px
            pts[nv, 1] = py
            center[nv] = False
            if not fan_insert(pts, tv, tn, tc, vt, code, nv, ntri, bfs, ncav, stamp,
                              rstats[R_TOKEN], at, room, _orient_ordinary):
                w = -1
        if w < 0:
            # the sequential kernel decides (and counts) what happens to it
            nd = queue_push(dent, dhead, nd, bucket, t, a, b, c)
            continue
        ntri += 2
        nv += 1
        rstats[R_INSERTED] += 1
        nh = _push_star(pts, tv, tn, tc, vt, center, vseg, ends, nv - 1, code, area_bound,
                        bound, floor2, qent, qhead, nh, qstats, budget)
    return OK, nv, ntri, nh, nd


@njit(cache=True, nogil=True, _nrt=False)
def close_gap(tv, tn, tc, code, vt, pts, center, vseg, ntri, tlo, thi, tshift, nv, vlo, vhi,
              vshift):
    """Move slots ``tlo .. thi - 1`` down by ``tshift`` and vertex rows ``vlo .. vhi - 1``
    down by ``vshift`` (onto unused ones), renumbering every reference to them in the
    first ``ntri`` slots (after the move) and the first ``nv`` rows."""
    for t in range(tlo, thi):
        s = t - tshift
        for k in range(4):
            tv[4 * s + k] = tv[4 * t + k]
            tn[4 * s + k] = tn[4 * t + k]
            tc[4 * s + k] = tc[4 * t + k]
        code[s] = code[t]
    for v in range(vlo, vhi):
        u = v - vshift
        pts[u, 0] = pts[v, 0]
        pts[u, 1] = pts[v, 1]
        center[u] = center[v]
        vseg[u] = vseg[v]
        vt[u] = vt[v]
    clo = 4 * tlo
    for s in range(ntri):
        for k in range(3):
            c = 4 * s + k
            if tn[c] >= clo:
                tn[c] -= 4 * tshift
            if tv[c] >= vlo:
                tv[c] -= vshift
    for v in range(nv):
        if vt[v] >= clo:
            vt[v] -= 4 * tshift


def _part_rows(expected):
    return int(ROOM_SHARE * expected) + ROOM_TOP


def rows_needed(expected):
    """The vertex rows to allocate for a job of ``expected`` new vertices refined in parts:
    the coarse start's, then each part's range (its slots: two per row, and a few)."""
    coarse = int(COARSE_SHARE * expected)
    return coarse + 2 * _part_rows(expected - coarse)


def _owners(pts, nv, tv, ntri, code, area_bound, capt):
    """Part 0 or 1 for each of the first ``ntri`` slots (int8, ``capt`` entries): the side
    of its centroid (a ghost's: its hull edge's midpoint) from the median of the work still
    to come (area over bound, or one per triangle without area bounds) along the longer
    extent of the ``nv`` points."""
    v = tv[:4 * ntri].reshape(ntri, 4)[:, :3]
    real = v >= 0
    xy = pts[np.maximum(v, 0)]
    cen = (xy * real[:, :, None]).sum(axis=1) / np.maximum(real.sum(axis=1), 1)[:, None]
    used = pts[:nv]
    ext = used.max(axis=0) - used.min(axis=0)
    axis = 0 if ext[0] >= ext[1] else 1
    key = cen[:, axis]
    a, b, c = xy[:, 0], xy[:, 1], xy[:, 2]
    area = 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                        - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    bound = area_bound[code[:ntri]]
    weight = np.where(np.isfinite(bound), area / np.where(np.isfinite(bound), bound, 1), 1.0)
    weight = np.where((code[:ntri] > 0) & real.all(axis=1), weight, 0.0)
    order = np.argsort(key, kind="stable")
    acc = np.cumsum(weight[order])
    cut = key[order[min(int(np.searchsorted(acc, 0.5 * acc[-1])), ntri - 1)]]
    owner = np.ones(capt, dtype=np.int8)
    owner[:ntri] = key > cut
    return owner


def in_parts(s, workers):
    """Refine the job in ``s`` (a dict of the driver's arrays and counters, updated in
    place) in two parts (see the module header), from its current queue; the sequential
    kernel is then to finish from ``s``'s queue. ``workers`` above 1 runs the parts on two
    threads; the result is the same either way."""
    from ..build.sweephull_extract import run_tasks
    from ..constrain.cdt import _grow
    nv0, ntri0, expected = s["nv"], s["ntri"], s["expected"]
    room_v = _part_rows(expected)
    room_t = 2 * room_v + 8
    capv = max(nv0 + 2 * room_v, s["pts"].shape[0])
    capt = max(ntri0 + 2 * room_t, s["tv"].shape[0] // 4)
    for name, size, fill in (("pts", capv, None), ("vt", capv, None), ("center", capv, False),
                             ("vseg", capv, -1), ("code", capt, 0), ("stamp", capt, -1),
                             ("tv", 4 * capt, None), ("tn", 4 * capt, None),
                             ("tc", 4 * capt, -1)):
        if s[name].shape[0] < size:
            s[name] = _grow(s[name], size, fill)
    pts, tv, tn, tc, vt, code = (s[k] for k in ("pts", "tv", "tn", "tc", "vt", "code"))
    owner = _owners(pts, nv0, tv, ntri0, code, s["area_bound"], tv.shape[0] // 4)
    owner[ntri0:ntri0 + room_t] = 0
    rstats = s["rstats"]
    parts = []
    for part in (0, 1):
        qent, qhead = new_queue(room_t + 2 * RESERVE)
        nh = queue_transfer(s["qent"], s["qhead"], qent, qhead, 0, owner, part, 0, 0, 0, 0)
        if nh < 0:
            raise RuntimeError("internal error: a part's refinement queue is full; please "
                               "report this input")
        dent, dhead = new_queue(room_t // 8 + 2 * RESERVE)
        own = np.zeros_like(rstats)
        own[R_TOKEN] = rstats[R_TOKEN]
        parts.append(dict(q=(qent, qhead, nh), d=(dent, dhead), stats=own,
                          v=(nv0 + part * room_v, nv0 + (part + 1) * room_v),
                          t=(ntri0 + part * room_t, ntri0 + (part + 1) * room_t),
                          rng=np.array([0x2545F4914F6CDD1D + part], dtype=np.uint64)))
    s["nh"] = 0

    def task(p, part):
        qent, qhead, nh = p["q"]
        dent, dhead = p["d"]
        return refine_part(pts, tv, tn, tc, vt, code, s["area_bound"], s["center"], s["vseg"],
                           s["ends"], owner, part, p["v"][0], p["v"][1], p["t"][0],
                           p["t"][1], p["stats"], qent, qhead, nh, dent, dhead, 0, s["stamp"],
                           np.empty(tv.shape[0] // 4, dtype=np.int32),
                           np.empty(pts.shape[0], dtype=np.int32),
                           np.empty(FAN_ROOM, dtype=np.int32),
                           np.empty(FAN_ROOM, dtype=np.int32),
                           np.empty(FAN_ROOM, dtype=np.int32), p["rng"], s["params"])
    results = run_tasks([lambda: task(parts[0], 0), lambda: task(parts[1], 1)], workers)
    for p, (status, nv, ntri, nh, nd) in zip(parts, results):
        if status not in (OK, NEED_ROOM):
            raise RuntimeError(f"internal error: refinement status {status} in a part; "
                               "please report this input")
        p.update(nv=nv, ntri=ntri, nh=nh, nd=nd)
    p0, p1 = parts
    tshift = p1["t"][0] - p0["ntri"]
    vshift = p1["v"][0] - p0["nv"]
    ntri = p1["ntri"] - tshift
    nv = p1["nv"] - vshift
    close_gap(tv, tn, tc, code, vt, pts, s["center"], s["vseg"], ntri, p1["t"][0], p1["ntri"],
              tshift, nv, p1["v"][0], p1["nv"], vshift)
    nh = 0
    s["qent"], s["qhead"] = new_queue(max(s["qent"].shape[0] // ENTRY, 2 * capt + 2 * RESERVE,
                                          sum(p["nh"] + p["nd"] for p in parts) + 2 * RESERVE))
    for p in parts:
        for ent, head in (p["q"][:2], p["d"]):
            nh = queue_transfer(ent, head, s["qent"], s["qhead"], nh, owner, -1, p1["t"][0],
                                tshift, p1["v"][0], vshift)
            if nh < 0:
                raise RuntimeError("internal error: the merged refinement queue is full; "
                                   "please report this input")
    for p in parts:
        rstats[:R_TOKEN] += p["stats"][:R_TOKEN]
        rstats[R_TOKEN + 1:] += p["stats"][R_TOKEN + 1:]
    rstats[R_TOKEN] = max(p["stats"][R_TOKEN] for p in parts)
    s.update(nv=nv, ntri=ntri, nh=nh)
    s["deferred"] = sum(p["nd"] for p in parts)
    return s
