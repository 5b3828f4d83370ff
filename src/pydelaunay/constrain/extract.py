"""The public arrays of the kept triangles of a constrained triangulation, from the internal
ghost-closed arrays (``edit.py``) and a state per slot (``regions.py``, ``triangulation/domain.py``).

Both steps are linear scans over the triangle slots, memory-bound, so from
``PARALLEL_MIN`` slots they run on two threads, each over one half of the slot range:

1. numbering: each half numbers its kept slots from zero, then the second half's numbers
   are shifted by the first half's count (the result is the slot order, as one pass gives);
2. filling: each half writes its triangles' rows and lists its kept subsegments (in slot
   order) with a count per segment; one pass over the segments turns both halves' counts
   into the first output row of each half's pieces of each segment (the first half's
   before the second's: slot order again), and each half then writes its subsegments.

The halves are fixed by the slot count, never by the number of threads: one thread runs
the same halves one after the other, so the output is the same for any thread count.
"""

import numpy as np
from numba import njit

from ..build.sweephull_extract import run_tasks
from ..mesh.topology import GHOST, nxt, prv

# slot counts from which the two halves run on two threads (read at each call); below,
# one thread is faster (the threads' start costs more than the scan)
PARALLEL_MIN = 200_000


def _workers():
    from . import cdt       # (the knob shared with the vertices' build)
    return cdt._workers(None)


def run_pair(first, second, parallel):
    """Call ``first()`` and ``second()`` (nogil kernels on disjoint data), on two threads
    when ``parallel`` holds and there is more than one worker (``cdt.WORKERS``, else the
    number of cores). Returns both results."""
    return tuple(run_tasks([first, second], _workers() if parallel else 1))


@njit(cache=True, nogil=True, _nrt=False)
def _number_half(tv, lo, hi, state, newid):
    """``newid[t]`` for slots ``lo..hi-1``: 0, 1, ... over the real slots whose state is not
    1 (removed), else -1. Returns ``(count, ghost slots)``."""
    m = 0
    ghosts = 0
    for t in range(lo, hi):
        if tv[4 * t] == GHOST or tv[4 * t + 1] == GHOST or tv[4 * t + 2] == GHOST:
            newid[t] = -1
            ghosts += 1
        elif state[t] != 1:
            newid[t] = m
            m += 1
        else:
            newid[t] = -1
    return m, ghosts


@njit(cache=True, _nrt=False)
def first_real(tv, ntri):
    """The first slot below ``ntri`` whose three vertices are all real (not a ghost nor a
    deleted slot), or -1."""
    for t in range(ntri):
        if tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0:
            return t
    return -1


@njit(cache=True, nogil=True, _nrt=False)
def _shift(newid, lo, hi, by):
    for t in range(lo, hi):
        if newid[t] >= 0:
            newid[t] += by


def number_kept(tv, ntri, state, newid):
    """``newid[t]``: the public number of each real slot ``t < ntri`` whose state is not 1
    (removed), in slot order, else -1. Returns the count and the number of ghost slots."""
    if ntri < PARALLEL_MIN:
        # (one thread: one pass over both halves numbers them as the two passes do)
        return _number_half(tv, 0, ntri, state, newid)
    mid = ntri // 2
    (m0, g0), (m1, g1) = run_pair(lambda: _number_half(tv, 0, mid, state, newid),
                                  lambda: _number_half(tv, mid, ntri, state, newid),
                                  ntri >= PARALLEL_MIN)
    if m0:
        _shift(newid, mid, ntri, m0)
    return m0 + m1, g0 + g1


@njit(cache=True, nogil=True, _nrt=False)
def _fill_half(tv, tn, tc, lo, hi, comp, newid, labels, attr_comp, area_comp, triangles,
               neighbors, edge_segment, attributes, max_area, marked, count):
    """The rows of the kept slots ``lo..hi-1``; the corners of their subsegments (one per
    edge: the side with the smaller public number, or the only kept side) into ``marked``
    in slot order, each counted in ``count[segment]``. Returns the number listed."""
    nmarked = 0
    for t in range(lo, hi):
        i = newid[t]
        if i < 0:
            continue
        attributes[i] = attr_comp[comp[t]]
        max_area[i] = area_comp[comp[t]]
        for k in range(3):
            c = 4 * t + k
            triangles[i, k] = labels[tv[c]]
            u = newid[tn[c] >> 2]
            neighbors[i, k] = u
            edge_segment[i, k] = -1
            s = tc[c]
            if s >= 0 and (u < 0 or i < u):
                count[s] += 1
                marked[nmarked] = c
                nmarked += 1
    return nmarked


@njit(cache=True, nogil=True, _nrt=False)
def _first_rows(count0, count1, nseg):
    """Turn the halves' counts per segment into the first output row of each half's pieces
    of that segment (grouped by segment, the first half's first). Returns the total."""
    r = 0
    for s in range(nseg):
        a = count0[s]
        b = count1[s]
        count0[s] = r
        count1[s] = r + a
        r += a + b
    return r


@njit(cache=True, nogil=True, _nrt=False)
def _place_half(tv, tn, tc, newid, labels, marked, nmarked, row, edge_segment, seg_out,
                origin_out):
    """Write the listed subsegments at the rows ``row[segment]`` (advanced as they fill)."""
    for q in range(nmarked):
        c = marked[q]
        t = c >> 2
        k = c - 4 * t
        i = newid[t]
        s = tc[c]
        e = tn[c]
        u = newid[e >> 2]
        r = row[s]
        row[s] = r + 1
        seg_out[r, 0] = labels[tv[4 * t + nxt(k)]]
        seg_out[r, 1] = labels[tv[4 * t + prv(k)]]
        origin_out[r] = s
        edge_segment[i, k] = r
        if u >= 0:
            edge_segment[u, e & 3] = r


def fill_kept_parts(tv, tn, tc, ntri, comp, newid, labels, attr_comp, area_comp, nseg,
                    triangles, neighbors, edge_segment, attributes, max_area, seg_out,
                    origin_out):
    """The public arrays of the kept triangles.

    Parameters
    ----------
    tv, tn, tc : internal arrays (``edit.py``) with ``ntri`` slots.
    comp : (ntri,) int32
        The state (or component) of each slot; ``attr_comp[comp[t]]`` and
        ``area_comp[comp[t]]`` are its triangle's attribute and area bound.
    newid : (ntri,) int32
        The public number of each kept slot, -1 for the others (:func:`number_kept`).
    labels : (nv,) int32
        Internal vertex -> public vertex.
    nseg : int
        The number of segments (``tc`` values are below it).
    triangles, neighbors, edge_segment, attributes, max_area :
        Outputs, one row per kept triangle: vertices relabelled, neighbours -1 across
        removed or ghost triangles, the subsegment across each edge (or -1).
    seg_out, origin_out :
        Outputs with room for every subsegment: the kept subsegments grouped by segment
        (in slot order within a segment) and the segment of each.

    Returns
    -------
    int
        The number of kept subsegments.
    """
    mid = ntri // 2
    room = seg_out.shape[0]
    if ntri < PARALLEL_MIN:
        # one thread: one pass over both halves lists the subsegments in slot order, as the
        # two passes and their rows do (a small call saves two kernel calls)
        marked = np.empty(room, dtype=np.int32)
        count = np.zeros(nseg, dtype=np.int64)
        k = _fill_half(tv, tn, tc, 0, ntri, comp, newid, labels, attr_comp, area_comp,
                       triangles, neighbors, edge_segment, attributes, max_area, marked, count)
        total = _first_rows(count, np.zeros(nseg, dtype=np.int64), nseg)
        _place_half(tv, tn, tc, newid, labels, marked, k, count, edge_segment, seg_out,
                    origin_out)
        return total
    marked0 = np.empty(room, dtype=np.int32)
    marked1 = np.empty(room, dtype=np.int32)
    count0 = np.zeros(nseg, dtype=np.int64)
    count1 = np.zeros(nseg, dtype=np.int64)
    outputs = (triangles, neighbors, edge_segment, attributes, max_area)

    def fill(lo, hi, marked, count):
        return lambda: _fill_half(tv, tn, tc, lo, hi, comp, newid, labels, attr_comp,
                                  area_comp, *outputs, marked, count)
    k0, k1 = run_pair(fill(0, mid, marked0, count0), fill(mid, ntri, marked1, count1),
                      ntri >= PARALLEL_MIN)
    total = _first_rows(count0, count1, nseg)

    def place(marked, nmarked, row):
        return lambda: _place_half(tv, tn, tc, newid, labels, marked, nmarked, row,
                                   edge_segment, seg_out, origin_out)
    run_pair(place(marked0, k0, count0), place(marked1, k1, count1), ntri >= PARALLEL_MIN)
    return total
