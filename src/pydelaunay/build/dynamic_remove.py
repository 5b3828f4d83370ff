"""Vertex removal from a Delaunay triangulation: retriangulate the hole, then flip.

Removing ``v`` leaves the star-shaped hole bounded by its link. Every link edge stays a
Delaunay edge of the smaller set (the triangle across it keeps its empty circle), so the new
triangulation agrees with the old one outside the hole, and inside it is the constrained
Delaunay triangulation of the hole polygon. That one is reached from any triangulation of the
polygon by Lawson's flips of illegal edges inside it (Lawson 1977; for the constrained case
L. P. Chew, *Constrained Delaunay triangulations*, Algorithmica 4, 1989; the removal scheme is
the one of O. Devillers, *On deletion in Delaunay triangulations*, IJCGA 12, 2002, sec. 2,
with flips in place of his ear queue). The ties are broken by the builder's symbolic
perturbation (``incircle_perturbed``), so the result is the unique triangulation ``delaunay``
returns for the remaining points.

The first triangulation of the hole:

* ``v`` inside the hull: ear clipping on the link cycle. An ear ``(q[i-1], q[i], q[i+1])``
  whose tip is strictly convex and whose diagonal leaves ``v`` strictly on the hole's side
  lies inside the union of the two triangles at ``v``, so it is empty and what remains is
  still star-shaped from ``v``. When no such ear exists (``v`` on a diagonal: the degenerate
  case), the ordinary ear test of a simple polygon (a strictly convex tip, no other vertex in
  the closed triangle) is used from then on.
* ``v`` on the hull: the link is the ghost vertex and a chain ``a1 .. ak`` sorted by angle
  around ``v`` in a half-plane. Graham's scan from ``a1`` to ``ak`` keeps the new hull
  (collinear points stay hull vertices) and each point it pops is the tip of an empty real
  triangle; ghosts then close the new hull edges. The hull is therefore handled by the same
  arrays and the same flips, with no special case in them.

When the remaining points are collinear (the new hull would enclose no triangle) the kernel
stops with ``LOW_DIMENSION`` before changing anything for that vertex.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, link, nxt, prv
from .dynamic import FREE, touch
from .flip import ghost_edge
from .incremental import (OK, _incircle_any, _incircle_ordinary, _orient_any,
                          _orient_ordinary, points_are_ordinary)

LOW_DIMENSION = 1        # status: removing verts[r] leaves collinear points
NO_EAR = 2               # status: internal error, the hole had no ear (never seen)

R_ORIENT, R_ORIENT_EXACT, R_INCIRCLE, R_INCIRCLE_EXACT, R_FLIPS, R_HULL, R_DEGREE = range(7)
REMOVE_STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
                     "flips", "hull_vertices", "degree_sum")


# The predicates are called, not inlined, and chosen by a flag (``orient``/``incircle`` below
# are that flag: True for the "any" pair of ``incremental``, for every finite input, False for
# the "ordinary" one): one compiled kernel instead of two inlined copies, which halves the
# cold compile for a cost of a call per predicate.
@njit(cache=True)
def _orient_sign(ax, ay, bx, by, cx, cy, any_input):
    if any_input:
        return _orient_any(ax, ay, bx, by, cx, cy)
    return _orient_ordinary(ax, ay, bx, by, cx, cy)


@njit(cache=True)
def _incircle_sign(ax, ay, bx, by, cx, cy, dx, dy, any_input):
    if any_input:
        return _incircle_any(ax, ay, bx, by, cx, cy, dx, dy)
    return _incircle_ordinary(ax, ay, bx, by, cx, cy, dx, dy)


@njit(cache=True, inline="always")
def _orient3(pts, a, b, c, stats, orient):
    s, e = _orient_sign(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1],
                        orient)
    stats[R_ORIENT] += 1
    stats[R_ORIENT_EXACT] += e
    return s


@njit(cache=True, inline="always")
def _in_conflict(pts, tv, tn, c, stats, orient, incircle):
    """Whether the apex of corner ``c`` is in conflict with the triangle across its edge:
    inside its circumcircle (perturbed), or, for a ghost, strictly outside its hull edge (the
    test of ``incremental.insert_vertex``)."""
    p = tv[c]
    if p == GHOST:
        return False
    u = tn[c] >> 2
    a = tv[4 * u]
    b = tv[4 * u + 1]
    d = tv[4 * u + 2]
    if a == GHOST or b == GHOST or d == GHOST:
        x, y = ghost_edge(tv, u)
        return _orient3(pts, x, y, p, stats, orient) > 0.0
    s, e = _incircle_sign(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[d, 0], pts[d, 1],
                          pts[p, 0], pts[p, 1], incircle)
    stats[R_INCIRCLE] += 1
    stats[R_INCIRCLE_EXACT] += e
    return s > 0.0


@njit(cache=True, inline="always")
def _push(stack, sp, queued, c):
    if queued[c] == 0:
        queued[c] = 1
        stack[sp] = c
        sp += 1
    return sp


@njit(cache=True, inline="always")
def _triangle(tv, mark, stamp, t, a, b, c):
    tv[4 * t] = a
    tv[4 * t + 1] = b
    tv[4 * t + 2] = c
    tv[4 * t + 3] = GHOST
    mark[t] = stamp


@njit(cache=True, inline="always")
def _is_ear(pts, q, prev, next_, i, v, general, stats, orient):
    """Whether the tip ``q[i]`` cuts off an empty triangle (see the module header)."""
    a = prev[i]
    b = next_[i]
    if _orient3(pts, q[a], q[i], q[b], stats, orient) <= 0.0:
        return False
    if not general:
        return _orient3(pts, q[a], q[b], v, stats, orient) > 0.0
    w = next_[b]
    while w != a:
        if _orient3(pts, q[a], q[i], q[w], stats, orient) >= 0.0 and \
                _orient3(pts, q[i], q[b], q[w], stats, orient) >= 0.0 and \
                _orient3(pts, q[b], q[a], q[w], stats, orient) >= 0.0:
            return False
        w = next_[w]
    return True


@njit(cache=True, inline="always")
def _fill_interior(pts, tv, tn, v, d, q, out, slots, prev, next_, mark, stamp, stack, sp,
                   queued, stats, orient):
    """Ear clipping of the link cycle ``q[0..d)`` (``out[i]``: the corner beyond edge
    ``q[i] -> q[i+1]``) into the slots ``slots[0..d-2)``. Returns ``(status, sp)``."""
    for i in range(d):
        prev[i] = i - 1 if i > 0 else d - 1
        next_[i] = i + 1 if i < d - 1 else 0
    remaining = d
    general = False
    i = 0
    fails = 0
    ns = 0
    while remaining > 3:
        if _is_ear(pts, q, prev, next_, i, v, general, stats, orient):
            a = prev[i]
            b = next_[i]
            t = slots[ns]
            ns += 1
            _triangle(tv, mark, stamp, t, q[a], q[i], q[b])
            link(tn, 4 * t + 2, out[a])
            link(tn, 4 * t, out[i])
            out[a] = 4 * t + 1              # the diagonal q[a] -> q[b], seen from the rest
            sp = _push(stack, sp, queued, 4 * t + 1)
            next_[a] = b
            prev[b] = a
            remaining -= 1
            fails = 0
            i = a
        else:
            i = next_[i]
            fails += 1
            if fails > remaining:
                if general:
                    return NO_EAR, sp
                # why: v lies on every candidate diagonal (e.g. the crossing of a convex
                # quadrilateral's diagonals); fall back to the test of a simple polygon
                general = True
                fails = 0
    a = i
    b = next_[a]
    c = next_[b]
    t = slots[ns]
    _triangle(tv, mark, stamp, t, q[a], q[b], q[c])
    link(tn, 4 * t + 2, out[a])
    link(tn, 4 * t, out[b])
    link(tn, 4 * t + 1, out[c])
    return OK, sp


@njit(cache=True, inline="always")
def _hull_pops(pts, q, g, d, stack_v, stats, orient):
    """Number of points Graham's scan pops from the chain after the ghost at ``q[g]``."""
    sp = 0
    pops = 0
    for r in range(1, d):
        stack_v[sp] = q[(g + r) % d]
        sp += 1
        while sp >= 3 and _orient3(pts, stack_v[sp - 3], stack_v[sp - 2], stack_v[sp - 1],
                                   stats, orient) > 0.0:
            stack_v[sp - 2] = stack_v[sp - 1]
            sp -= 1
            pops += 1
    return pops


@njit(cache=True, inline="always")
def _fill_hull(pts, tv, tn, d, g, q, out, slots, stack_v, stack_o, mark, stamp, stack, sp,
               queued, stats, orient):
    """Graham's scan of the chain ``q[g+1] .. q[g-1]`` (the ghost at ``q[g]``), then ghosts
    along the new hull; ``d - 2`` triangles into ``slots``. Returns ``sp``."""
    ns = 0
    top = 0                         # stack_o[m]: the corner beyond edge stack_v[m] -> [m+1]
    for r in range(1, d):
        i = (g + r) % d
        stack_v[top] = q[i]
        if top > 0:
            stack_o[top - 1] = out[(i - 1) % d]
        top += 1
        while top >= 3 and _orient3(pts, stack_v[top - 3], stack_v[top - 2],
                                    stack_v[top - 1], stats, orient) > 0.0:
            t = slots[ns]
            ns += 1
            _triangle(tv, mark, stamp, t, stack_v[top - 3], stack_v[top - 2], stack_v[top - 1])
            link(tn, 4 * t + 2, stack_o[top - 3])
            link(tn, 4 * t, stack_o[top - 2])
            stack_o[top - 3] = 4 * t + 1
            sp = _push(stack, sp, queued, 4 * t + 1)
            stack_v[top - 2] = stack_v[top - 1]
            top -= 1
    # the new hull edges stack_v[m] -> stack_v[m+1], each closed by the ghost (.., .., GHOST)
    before = out[g]                 # beyond the old ghost's edge GHOST - a1
    for m in range(top - 1):
        t = slots[ns]
        ns += 1
        _triangle(tv, mark, stamp, t, stack_v[m], stack_v[m + 1], GHOST)
        link(tn, 4 * t + 2, stack_o[m])
        link(tn, 4 * t + 1, before)
        before = 4 * t
    link(tn, before, out[(g - 1) % d])   # beyond the old ghost's edge ak - GHOST
    return sp


@njit(cache=True, inline="always")
def _remove_vertex(pts, tv, tn, v, c0, nreal, q, out, slots, prev, next_, mark, stamp,
                   stack, queued, vtri, free, nfree, seen, serial, dirty, nd, stats, orient,
                   incircle):
    """Remove vertex ``v`` (one of its corners: ``c0``), listing the slots changed in
    ``dirty``. Returns ``(status, nreal, nfree, nd)``."""
    # the star of v, counter-clockwise: triangle i = (v, q[i], q[i+1]), out[i] beyond q[i]q[i+1]
    d = 0
    g = -1
    c = c0
    while True:
        t = c >> 2
        k = c & 3
        q[d] = tv[4 * t + nxt(k)]
        out[d] = tn[c]
        slots[d] = t
        if q[d] == GHOST:
            g = d
        d += 1
        e = tn[4 * t + nxt(k)]
        c = (e & ~3) + nxt(e & 3)
        if c == c0:
            break
    stats[R_DEGREE] += d
    for i in range(d):
        # the triangles beyond the link only get new neighbours: see dynamic._sync_public
        nd = touch(slots[i], seen, serial, dirty, nd)
    sp = 0
    if g >= 0:
        stats[R_HULL] += 1
        if nreal == d - 2 and _hull_pops(pts, q, g, d, prev, stats, orient) == 0:
            return LOW_DIMENSION, nreal, nfree, nd
        sp = _fill_hull(pts, tv, tn, d, g, q, out, slots, prev, next_, mark, stamp, stack, sp,
                        queued, stats, orient)
    else:
        status, sp = _fill_interior(pts, tv, tn, v, d, q, out, slots, prev, next_, mark, stamp,
                                    stack, sp, queued, stats, orient)
        if status != OK:
            return status, nreal, nfree, nd
    for s in range(d - 2, d):
        tv[4 * slots[s]] = FREE
        mark[slots[s]] = 0
        free[nfree] = slots[s]
        nfree += 1
    # Lawson's flips, confined to the hole: both sides of a tested edge are new triangles
    while sp > 0:
        sp -= 1
        c = stack[sp]
        queued[c] = 0
        t = c >> 2
        e = tn[c]
        u = e >> 2
        if mark[t] != stamp or mark[u] != stamp:
            continue
        if _in_conflict(pts, tv, tn, c, stats, orient, incircle):
            j2 = flip(tv, tn, c)
            stats[R_FLIPS] += 1
            sp = _push(stack, sp, queued, c)
            sp = _push(stack, sp, queued, 4 * t + prv(c & 3))
            sp = _push(stack, sp, queued, j2)
            sp = _push(stack, sp, queued, e)
    real = 0
    for s in range(d - 2):
        t = slots[s]
        ghost = False
        for k in range(3):
            w = tv[4 * t + k]
            if w >= 0:
                vtri[w] = 4 * t + k
            else:
                ghost = True
        if not ghost:
            real += 1
    return OK, nreal - (d - 2 if g >= 0 else d) + real, nfree, nd


@njit(cache=True, inline="always")
def _remove_all(pts, tv, tn, nreal, verts, vtri, mark, stamp, queued, seen, serial, dirty,
                stats, orient, incircle):
    n = pts.shape[0]
    q = np.empty(n + 2, dtype=np.int32)
    out = np.empty(n + 2, dtype=np.int32)
    slots = np.empty(n + 2, dtype=np.int32)
    prev = np.empty(n + 2, dtype=np.int32)
    next_ = np.empty(n + 2, dtype=np.int32)
    stack = np.empty(3 * n + 8, dtype=np.int32)
    free = np.empty(2 * verts.shape[0], dtype=np.int32)
    nfree = 0
    nd = 0
    for r in range(verts.shape[0]):
        status, nreal, nfree, nd = _remove_vertex(pts, tv, tn, verts[r], vtri[verts[r]], nreal,
                                                  q, out, slots, prev, next_, mark,
                                                  stamp + r + 1,
                                                  stack, queued, vtri, free, nfree, seen,
                                                  serial, dirty, nd, stats, orient, incircle)
        if status != OK:
            return status, free[:nfree], nd
    return OK, free[:nfree], nd


@njit(cache=True)
def remove_vertices(pts, tv, tn, nreal, verts, vtri, mark, stamp, queued, seen, serial, dirty,
                    stats, any_input):
    """Remove the vertices ``verts`` (distinct rows of ``pts``, in that order) from the
    triangulation ``tv``/``tn`` (``nreal`` real triangles; ``vtri[v]`` a corner of each
    vertex; ``mark`` below ``stamp`` and ``queued`` zero, per slot and corner), listing the
    slots changed in ``dirty``. Freed slots are marked ``FREE`` (compact them with
    ``dynamic.compact``). Returns ``(status, free slots, dirty count)``. ``any_input``: False
    only when the points are ordinary (``incremental.points_are_ordinary``)."""
    return _remove_all(pts, tv, tn, nreal, verts, vtri, mark, stamp, queued, seen, serial,
                       dirty, stats, any_input, any_input)


def remove_kernel(dyn, verts):
    """Run the removal kernel that fits the points on the arrays of ``dyn`` (a
    ``dynamic.Dynamic``). Returns ``(status, free, dirty count, counters)``."""
    counters = np.zeros(len(REMOVE_STAT_NAMES), dtype=np.int64)
    if dyn.stamp > np.iinfo(np.int32).max - verts.shape[0] - 2:
        dyn.mark[:] = 0
        dyn.stamp = 0
    status, free, nd = remove_vertices(dyn.points, dyn.tv, dyn.tn, dyn.m, verts, dyn.vtri,
                                       dyn.mark, dyn.stamp, dyn.queued, dyn.seen, dyn.serial,
                                       dyn.dirty, counters,
                                       not points_are_ordinary(dyn.magnitudes))
    dyn.stamp += verts.shape[0]
    if status == NO_EAR:
        raise RuntimeError("internal error: a removal hole had no ear")
    return status, free, nd, counters
