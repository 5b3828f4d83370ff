"""Whether each segment is an edge of the triangulation already: a walk around the star of
the segment's first endpoint by vertex ids alone (no predicate), starting at the corner of
the triangle the previous segment was found in when consecutive segments share a vertex (a
polyline's pieces), else at the vertex's corner ``vt[a]``.

The walks are memory-bound (most segments of a digitised outline are edges before any is
inserted: 88 % for the star polygon of ``benchmarks/bench_cdt.py``), so two walks leave the
start in opposite directions, interleaved. (A pre-pass of the walks on a second thread,
checked again by the insertion, was measured slower: the check costs the same cache miss
as the walk it saves.)
"""
from numba import njit

from ..mesh.topology import nxt, prv


@njit(cache=True, inline="always")
def _find_edge(tv, tn, vt, a, b, limit):
    """The corner opposite the edge a -> b (b following a counter-clockwise in a triangle),
    found around ``a`` by vertex ids alone, or -1 when there is no such edge."""
    return _edge_around(tv, tn, vt[a], b, limit)


@njit(cache=True, inline="always")
def _edge_around(tv, tn, c0, b, limit):
    """:func:`_find_edge` starting at corner ``c0`` of ``a``. Two walks leave ``c0``, one
    counter-clockwise and one clockwise around ``a``, a step each in turn, until one finds
    ``b`` or they meet: the two chains of memory accesses overlap, and whichever side of
    the previous piece of a polyline the next one lies on, the shorter way round is taken
    (a directed edge lies in one triangle only, so either walk gives the same corner)."""
    t = c0 >> 2
    k = c0 - 4 * t
    if tv[4 * t + nxt(k)] == b:
        return 4 * t + prv(k)
    t1 = t                      # the counter-clockwise walk
    k1 = k
    t2 = t                      # the clockwise walk
    k2 = k
    for _r in range(limit):
        cc = tn[4 * t1 + nxt(k1)]       # across the edge a - l: l becomes the next r
        t1 = cc >> 2
        k1 = nxt(cc - 4 * t1)
        if t1 == t2 and k1 == k2:
            break
        if tv[4 * t1 + nxt(k1)] == b:
            return 4 * t1 + prv(k1)
        cc = tn[4 * t2 + prv(k2)]       # across the edge a - r: r becomes the next l
        t2 = cc >> 2
        k2 = prv(cc - 4 * t2)
        if t1 == t2 and k1 == k2:
            break
        if tv[4 * t2 + nxt(k2)] == b:
            return 4 * t2 + prv(k2)
    return -1
