"""The cavity of a Steiner point in a constrained Delaunay triangulation, searched once: the
encroachment test of Delaunay refinement reads it, and the insertion retriangulates it
(Bowyer 1981, Watson 1981, *The Computer Journal* 24; for constrained triangulations and
refinement, Shewchuk 2002, *Delaunay refinement algorithms for triangular mesh generation*,
CGTA 22, section 3, and Cheng, Dey and Shewchuk 2012, *Delaunay Mesh Generation*, chapter 2).

The cavity of ``p`` is the set of triangles whose circumcircle holds ``p`` strictly (exact
incircle) reachable from the triangle containing ``p`` without crossing a constrained edge.
Deleting it and joining ``p`` to each edge of its boundary gives the constrained Delaunay
triangulation with ``p``, the same mesh the Lawson flips of ``constrain.edit`` reach, but
each incircle test is made once instead of once in the search and again in the flips.

The fan is built only when it is certainly valid: ``p`` strictly to the left of every
boundary edge (exact orient2d) and ``b == k + 2`` boundary edges for ``k`` triangles (a disk
with no vertex inside, so no vertex is lost). Then the boundary is one loop around ``p``
whose edges each turn by a positive angle, so the fan covers the cavity exactly once.
Otherwise (never seen in practice; a degenerate or hull-touching cavity) the caller inserts
by flips instead: nothing has been changed yet.
"""
from numba import njit

from ..mesh.prefetch import prefetch
from ..mesh.topology import GHOST, nxt, prv
from ..predicates import in_diametral_circle


@njit(inline="always")
def probe(pts, tv, tn, tc, t, px, py, stamp, token, bfs, qa, qb, nq, incircle, owned, owner,
          part):
    """The cavity of ``(px, py)`` from slot ``t`` into ``bfs`` (each member stamped with
    ``token``); queue (``qa``, ``qb``) each subsegment on its boundary whose diametral circle
    holds the point. Returns ``(nq, encroached, cavity size)``; ``encroached`` is -1 when a
    member has a neighbour (across any edge: the fan would write into it) for which
    ``owned(owner, part, slot)`` is false (``constrain.edit.locate_within``); that slot is
    not read."""
    stamp[t] = token
    bfs[0] = t
    head = 0
    tail = 1
    found = 0
    while head < tail:
        s = bfs[head]
        head += 1
        for k in range(3):
            c = 4 * s + k
            if not owned(owner, part, tn[c] >> 2):
                return nq, -1, tail
            a = tv[4 * s + nxt(k)]
            b = tv[4 * s + prv(k)]
            if tc[c] >= 0:
                if in_diametral_circle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], px,
                                       py) < 0.0:
                    if nq < qa.shape[0]:    # (the sequential kernel keeps room for all)
                        qa[nq] = -a - 1     # forced: split whatever its apexes say
                        qb[nq] = b
                        nq += 1
                    found += 1
                continue
            u = tn[c] >> 2
            if stamp[u] == token or tail >= bfs.shape[0]:
                continue
            x = tv[4 * u]
            y = tv[4 * u + 1]
            z = tv[4 * u + 2]
            if x == GHOST or y == GHOST or z == GHOST:
                continue
            sgn, _e = incircle(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], pts[z, 0],
                               pts[z, 1], px, py)
            if sgn > 0.0:
                stamp[u] = token
                bfs[tail] = u
                tail += 1
                # its marks and neighbours are read when its turn comes
                prefetch(tc, 4 * u)
                prefetch(tn, 4 * u)
    return nq, found, tail


@njit(inline="always")
def fan_insert(pts, tv, tn, tc, vt, code, v, ntri, bfs, ncav, stamp, token, at, room,
               orient):
    """Replace the cavity ``bfs[:ncav]`` (stamped ``token`` by :func:`probe`) by the fan of
    vertex ``v`` (its coordinates in ``pts[v]``) over the cavity's boundary, using the
    cavity's slots and the two after ``ntri`` (free, unchecked). ``at`` (one entry per
    vertex) and ``room`` (at least ``5 * (ncav + 2)`` entries, else no fan) are scratch.
    Each new triangle ``(a, b, v)`` keeps the constraint mark of its edge ``a-b`` and the
    region code of the cavity triangle that edge came from. Returns False, changing
    nothing, when the fan would not be valid (see the module header)."""
    if 5 * (ncav + 2) > room.shape[0]:
        return False
    px = pts[v, 0]
    py = pts[v, 1]
    nb = 0
    for i in range(ncav):
        s = bfs[i]
        for k in range(3):
            c = 4 * s + k
            if tc[c] < 0 and stamp[tn[c] >> 2] == token:
                continue                    # between two cavity triangles
            if nb >= ncav + 2:
                return False
            a = tv[4 * s + nxt(k)]
            b = tv[4 * s + prv(k)]
            o, _e = orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], px, py)
            if not o > 0.0:
                return False
            room[5 * nb] = a
            room[5 * nb + 1] = b
            room[5 * nb + 2] = tc[c]
            room[5 * nb + 3] = tn[c]
            room[5 * nb + 4] = code[s]
            nb += 1
    if nb != ncav + 2:
        return False
    for i in range(nb):
        f = bfs[i] if i < ncav else ntri + i - ncav
        a = room[5 * i]
        tv[4 * f] = a
        tv[4 * f + 1] = room[5 * i + 1]
        tv[4 * f + 2] = v
        tc[4 * f] = -1
        tc[4 * f + 1] = -1
        tc[4 * f + 2] = room[5 * i + 2]
        e = room[5 * i + 3]
        tn[4 * f + 2] = e
        tn[e] = 4 * f + 2
        code[f] = room[5 * i + 4]
        at[a] = f
        vt[a] = 4 * f
    for i in range(nb):
        f = bfs[i] if i < ncav else ntri + i - ncav
        g = at[room[5 * i + 1]]             # the fan triangle whose edge starts at b
        tn[4 * f] = 4 * g + 1               # f's edge b-v is g's edge v-b
        tn[4 * g + 1] = 4 * f
    vt[v] = 4 * bfs[0] + 2
    return True
