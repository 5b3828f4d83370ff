"""Brute-force Delaunay triangulation: the empty-circle test on every triple, an oracle.

The lecture's Code 5.1: a triangle of the point set is Delaunay when its circumcircle holds
no other point, so test every counter-clockwise triple of distinct points against every other
point: O(n^4) predicate calls at the worst, hence the limit ``BRUTE_LIMIT``.

Degenerate cases, each settled by the exact predicates:

* Collinear triples have no circumcircle: they are skipped.
* A point on a closed edge of the triple (strictly between its ends) lies strictly inside the
  circumcircle (a chord's inner points are inside the disc), so such a triple is rejected and
  collinear points on a hull edge end up vertices, as in every algorithm of the package.
* Cocircular points: ``incircle_perturbed`` (Simulation of Simplicity on the lifted heights)
  never answers 0 for four distinct points of which the first three are not collinear, so
  exactly one triangulation survives, the one every other algorithm returns.
* Duplicates are merged first (``flip.sorted_distinct``).

The neighbours and the hull come from the triangle list through an edge map.
"""
import numpy as np
from numba import njit

from .flip import sorted_distinct
from .incremental import (ALL_COLLINEAR, OK, SINGLE_POINT, _incircle_any, _incircle_ordinary,
                          _orient_any, _orient_ordinary, incircle_call, orient_call,
                          points_are_ordinary)
from .tracelog import ADDED, K_EMPTY_CIRCLE, NONE, event, relabel, triangle

#: The largest number of distinct points ``triangulate`` accepts: about 0.2 s on uniform
#: random points on the 2-core development machine, about 2 s on points of a circle (where
#: every incircle test takes the exact path); the cost grows as n^3 to n^4.
BRUTE_LIMIT = 300

S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_TRIPLES = range(5)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "triples_tested")


@njit(cache=True, inline="always")
def _empty_circle_triangles(pts, out, stats, orient, incircle, log=None):
    """Write every Delaunay triangle of the distinct ``pts`` (counter-clockwise, rows of
    ``pts``) into ``out`` (room for 2n); returns their number, or -1 when ``out`` is full
    (cannot happen: a triangulation of n points has fewer than 2n triangles)."""
    n = pts.shape[0]
    m = 0
    n_orient = 0
    n_orient_exact = 0
    n_incircle = 0
    n_incircle_exact = 0
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                o, e = orient(pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1], pts[k, 0], pts[k, 1])
                n_orient += 1
                n_orient_exact += e
                if o == 0.0:
                    continue      # why: collinear, no circumcircle
                a = i
                b = j if o > 0.0 else k
                c = k if o > 0.0 else j
                empty = True
                # the points are sorted: a point between the triple's x range is the likeliest
                # to fall inside its circle, so test those first
                for step in range(n):
                    d = (i + 1 + step) % n
                    if d == i or d == j or d == k:
                        continue
                    s, e = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1],
                                    pts[c, 0], pts[c, 1], pts[d, 0], pts[d, 1])
                    n_incircle += 1
                    n_incircle_exact += e
                    if s > 0.0:
                        empty = False
                        break
                if empty:
                    if m == out.shape[0]:
                        return -1
                    event(log, K_EMPTY_CIRCLE, NONE, NONE, NONE, 0)
                    triangle(log, ADDED, a, b, c)
                    out[m, 0] = a
                    out[m, 1] = b
                    out[m, 2] = c
                    m += 1
    stats[S_ORIENT] += n_orient
    stats[S_ORIENT_EXACT] += n_orient_exact
    stats[S_INCIRCLE] += n_incircle
    stats[S_INCIRCLE_EXACT] += n_incircle_exact
    stats[S_TRIPLES] += n * (n - 1) * (n - 2) // 6
    return m


@njit(cache=True)
def _brute_ordinary(pts, out, stats):
    """``_empty_circle_triangles`` for ``points_are_ordinary`` inputs."""
    return _empty_circle_triangles(pts, out, stats, _orient_ordinary, _incircle_ordinary)


@njit(cache=True)
def _brute_any(pts, out, stats):
    """``_empty_circle_triangles`` for any finite input."""
    return _empty_circle_triangles(pts, out, stats, _orient_any, _incircle_any)


@njit(cache=True)
def _brute_traced(pts, out, stats, log):
    """``_brute_any`` filling the event ``log`` (see ``incremental.triangulate_traced``)."""
    return _empty_circle_triangles(pts, out, stats, orient_call, incircle_call, log)


def neighbors_and_hull(triangles, nverts):
    """Neighbours (-1 across the hull) and the counter-clockwise hull loop of a triangulation
    given by its counter-clockwise triangles (vertices ``0 .. nverts-1``), by an edge map.

    The edge opposite vertex ``k`` runs from corner ``k+1`` to ``k+2``; its twin is the same
    edge reversed in the neighbour. A directed edge without twin is a hull edge, already in the
    hull's counter-clockwise direction.
    """
    m = triangles.shape[0]
    t = triangles.astype(np.int64)
    tail = np.concatenate([t[:, 1], t[:, 2], t[:, 0]])     # corner k = 0, 1, 2 blocks
    head = np.concatenate([t[:, 2], t[:, 0], t[:, 1]])
    key = tail * nverts + head
    order = np.argsort(key)
    sorted_keys = key[order]
    twin = head * nverts + tail
    pos = np.minimum(np.searchsorted(sorted_keys, twin), key.size - 1)
    found = sorted_keys[pos] == twin
    owner = np.where(found, order[pos] % m, -1)
    neighbors = np.ascontiguousarray(owner.reshape(3, m).T.astype(np.int32))
    hull_next = np.full(nverts, -1, dtype=np.int64)
    hull_next[tail[~found]] = head[~found]
    h = int((~found).sum())
    hull = np.empty(h, dtype=np.int32)
    v = int(tail[~found][0])
    for i in range(h):
        hull[i] = v
        v = hull_next[v]
    return neighbors, hull


def triangulate(pts, log=None):
    """Delaunay triangulation by the brute-force empty-circle test (an oracle for small n).

    The calling convention of the build modules (see ``triangulation._algorithm``); ``stats``
    adds ``triples_tested`` (n choose 3) to the common counters. ``log``: an event log to
    fill (``tracelog``), in input rows.

    Raises
    ------
    ValueError
        When there are more than ``BRUTE_LIMIT`` distinct points.
    """
    spts, labels, dup_rows = sorted_distinct(pts)
    n = spts.shape[0]
    if n > BRUTE_LIMIT:
        raise ValueError(f"algorithm 'brute' tests every triple against every point (O(n^4)) "
                         f"and accepts at most BRUTE_LIMIT = {BRUTE_LIMIT} distinct points; "
                         f"got n = {n}")
    counters = np.zeros(len(STAT_NAMES), dtype=np.int64)
    m = 0
    if n >= 3:
        out = np.empty((2 * n, 3), dtype=np.int32)
        kernel = _brute_ordinary if points_are_ordinary(spts) else _brute_any
        if log is None:
            m = kernel(spts, out, counters)
        else:
            m = _brute_traced(spts, out, counters, log)
            relabel(log, labels)
        if m < 0:
            raise RuntimeError("internal error: more empty-circle triangles than 2n")
    stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
    stats.update(flips=0, triangles_created=int(m), triangles_destroyed=0,
                 duplicates=int(pts.shape[0] - n))
    if n == 1:
        return SINGLE_POINT, None, None, None, dup_rows, stats
    if m == 0:
        # why: no triple has a circumcircle, every point is on one line
        return ALL_COLLINEAR, None, None, None, dup_rows, stats
    neighbors, hull = neighbors_and_hull(out[:m], n)
    return OK, labels[out[:m]], neighbors, labels[hull], dup_rows, stats
