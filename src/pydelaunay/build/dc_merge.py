"""The quad-edge primitives and the merge of divide and conquer (``divide_conquer.py``).

L. Guibas, J. Stolfi, *Primitives for the manipulation of general subdivisions and the
computation of Voronoi diagrams*, ACM TOG 4(2), 1985: MakeEdge, Splice, Connect and
DeleteEdge on the primal half of the quad-edge structure (the layout of ``q`` is described
in ``divide_conquer.py``), and section 8's merge of two triangulations separated by a line:
the lower common tangent, then the "rising bubble".
"""
from numba import njit

from .tracelog import EDGE_ADDED, EDGE_REMOVED, K_DELETE_EDGE, K_MERGE, K_MERGE_STEP, NONE, edge, event

# the allocator state, then the counters, in the ``st`` array
A_FREE, A_NEXT, S_ORIENT, S_ORIENT_EXACT, S_INCIRCLE, S_INCIRCLE_EXACT, S_CREATED_E, \
    S_DELETED_E, S_MERGES, S_MERGE_STEPS, S_TANGENT_STEPS, S_HULL_STEPS, S_CUTS_EXACT = \
    range(13)
STAT_NAMES = ("orient2d_calls", "orient2d_exact", "incircle_calls", "incircle_exact",
              "edges_created", "edges_deleted", "merges", "merge_steps", "tangent_steps",
              "hull_walk_steps", "cuts_by_selection")


# ---------------------------------------------------------------------------------------
# the edge structure: q[4e] = Org(e), q[4e + 1] = Onext(e), q[4e + 2] = Oprev(e)
@njit(cache=True, inline="always")
def _make_edge(q, st, a, b, log=None):
    """A new isolated edge a -> b (G&S MakeEdge); returns its directed index (even).

    Edge slots come from the free list ``st[A_FREE]`` (deleted edges, chained through their
    Onext) and then from ``st[A_NEXT]`` upwards. A planar graph on n vertices has at most
    3n - 6 edges, so 3n slots never overflow."""
    f = st[A_FREE]
    if f >= 0:
        e = f
        st[A_FREE] = q[4 * f + 1]
    else:
        e = 2 * st[A_NEXT]
        st[A_NEXT] += 1
    c = 4 * e
    q[c] = a
    q[c + 1] = e
    q[c + 2] = e
    q[c + 3] = -2
    q[c + 4] = b
    q[c + 5] = e + 1
    q[c + 6] = e + 1
    q[c + 7] = -2
    st[S_CREATED_E] += 1
    edge(log, EDGE_ADDED, a, b)
    return e


@njit(cache=True, inline="always")
def _splice(q, a, b):
    """G&S Splice on the primal rings: exchange the rings after ``a`` and ``b`` around their
    origins (joins two rings, or splits one)."""
    an = q[4 * a + 1]
    bn = q[4 * b + 1]
    q[4 * a + 1] = bn
    q[4 * b + 1] = an
    q[4 * bn + 2] = a
    q[4 * an + 2] = b


@njit(cache=True, inline="always")
def _connect(q, st, a, b, log=None):
    """A new edge from ``Dest(a)`` to ``Org(b)`` in the face left of ``a`` and ``b``."""
    e = _make_edge(q, st, q[4 * (a ^ 1)], q[4 * b], log)
    _splice(q, e, q[4 * (a ^ 1) + 2])          # Lnext(a)
    _splice(q, e ^ 1, b)
    return e


@njit(cache=True, inline="always")
def _delete(q, st, e, log=None):
    """Remove edge ``e`` (both directions) and put its slot on the free list."""
    edge(log, EDGE_REMOVED, q[4 * e], q[4 * (e ^ 1)])
    _splice(q, e, q[4 * e + 2])
    _splice(q, e ^ 1, q[4 * (e ^ 1) + 2])
    e &= ~1
    q[4 * e] = -1
    q[4 * e + 4] = -1
    q[4 * e + 1] = st[A_FREE]
    st[A_FREE] = e
    st[S_DELETED_E] += 1


# ---------------------------------------------------------------------------------------
# the merge
@njit(cache=True, inline="always")
def _orient_v(pts, a, b, c, orient):
    return orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1])


@njit(cache=True, inline="always")
def _incircle_v(pts, a, b, c, d, incircle):
    return incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1],
                    pts[d, 0], pts[d, 1])


@njit(cache=True, _nrt=False, inline="always")
def _candidate(pts, q, st, cand, ring, stop, bo, bd, orient, incircle, log=None):
    """The rising bubble's candidate on one side of the base line ``bo -> bd``: ``cand`` is
    the first edge after the base line around its end (``ring`` 1: counter-clockwise,
    Onext, on the left; 2: clockwise, Oprev, on the right) and ``stop`` the base line's
    edge there. A candidate is valid when its far end is strictly above the base line;
    while the next edge's far end is inside the circle through ``bd``, ``bo`` and the
    candidate's, the candidate is not a Delaunay edge of the union: delete it. Returns the
    candidate, whether it is valid, and the orient / incircle call and exact counts."""
    n_or = 1
    n_in = 0
    n_in_x = 0
    s, n_or_x = _orient_v(pts, bo, bd, q[4 * (cand ^ 1)], orient)
    if s >= 0.0:
        return cand, False, n_or, n_or_x, n_in, n_in_x
    deleted = False
    nx = q[4 * cand + ring]
    while nx != stop:    # else there is no next candidate to test
        s, x = _incircle_v(pts, bd, bo, q[4 * (cand ^ 1)], q[4 * (nx ^ 1)], incircle)
        n_in += 1
        n_in_x += x
        if s <= 0.0:
            break
        event(log, K_DELETE_EDGE, NONE, q[4 * cand], q[4 * (cand ^ 1)], 0)
        _delete(q, st, cand, log)
        cand = nx
        nx = q[4 * cand + ring]
        deleted = True
    valid = True
    if deleted:
        s, x = _orient_v(pts, bo, bd, q[4 * (cand ^ 1)], orient)
        n_or += 1
        n_or_x += x
        valid = s < 0.0
    return cand, valid, n_or, n_or_x, n_in, n_in_x


@njit(cache=True, _nrt=False, inline="always")
def merge_halves(pts, q, st, ldo, ldi, rdi, rdo, orient, incircle, log=None):
    """Stitch the triangulations of a left and a right half (G&S section 8, the merge).

    ``ldo`` / ``ldi``: the counter-clockwise hull edge out of the left half's first vertex
    and the clockwise one out of its last; ``rdi`` / ``rdo`` the same for the right half.
    Every vertex of the left half precedes every vertex of the right one in the cut's order
    (unchecked). Returns ``(ldo, rdo)`` for the union."""
    n_or = 0
    n_or_x = 0
    n_in = 0
    n_in_x = 0
    steps = 0
    # lower common tangent: advance either side while the other's vertex is strictly
    # beyond its hull edge; on collinear hull points the strict tests stop at the innermost
    # pair, so that every collinear point of the tangent line stays a hull vertex
    while True:
        steps += 1
        s, x = _orient_v(pts, q[4 * ldi], q[4 * (ldi ^ 1)], q[4 * rdi], orient)
        n_or += 1
        n_or_x += x
        if s > 0.0:
            ldi = q[4 * (ldi ^ 1) + 2]                            # Lnext
            continue
        s, x = _orient_v(pts, q[4 * rdi], q[4 * (rdi ^ 1)], q[4 * ldi], orient)
        n_or += 1
        n_or_x += x
        if s < 0.0:
            rdi = q[4 * (rdi ^ 1) + 1]                            # Rprev
            continue
        break
    st[S_TANGENT_STEPS] += steps
    event(log, K_MERGE, NONE, q[4 * rdi], q[4 * ldi], steps)
    basel = _connect(q, st, rdi ^ 1, ldi, log)
    if q[4 * ldi] == q[4 * ldo]:
        ldo = basel ^ 1
    if q[4 * rdi] == q[4 * rdo]:
        rdo = basel
    steps = 0
    while True:
        steps += 1
        bo = q[4 * basel]            # on the right half
        bd = q[4 * (basel ^ 1)]      # on the left half
        # the first edges counter-clockwise around the left end and clockwise around the
        # right end, pruned of the edges that are not Delaunay in the union
        lcand, lvalid, c0, c1, c2, c3 = _candidate(pts, q, st, q[4 * (basel ^ 1) + 1], 1,
                                                   basel ^ 1, bo, bd, orient, incircle, log)
        rcand, rvalid, d0, d1, d2, d3 = _candidate(pts, q, st, q[4 * basel + 2], 2, basel,
                                                   bo, bd, orient, incircle, log)
        n_or += c0 + d0
        n_or_x += c1 + d1
        n_in += c2 + d2
        n_in_x += c3 + d3
        if not lvalid and not rvalid:
            break          # basel is the upper common tangent
        right = not lvalid
        if lvalid and rvalid:
            # perturbed incircle: never 0 here, so the choice is the unique Delaunay one
            s, x = _incircle_v(pts, q[4 * (lcand ^ 1)], q[4 * lcand], q[4 * rcand],
                               q[4 * (rcand ^ 1)], incircle)
            n_in += 1
            n_in_x += x
            right = s > 0.0
        if right:
            event(log, K_MERGE_STEP, q[4 * (rcand ^ 1)], q[4 * (rcand ^ 1)],
                  q[4 * (basel ^ 1)], 0)
            basel = _connect(q, st, rcand, basel ^ 1, log)
        else:
            event(log, K_MERGE_STEP, q[4 * (lcand ^ 1)], q[4 * basel], q[4 * (lcand ^ 1)], 0)
            basel = _connect(q, st, basel ^ 1, lcand ^ 1, log)
    st[S_MERGE_STEPS] += steps
    st[S_MERGES] += 1
    st[S_ORIENT] += n_or
    st[S_ORIENT_EXACT] += n_or_x
    st[S_INCIRCLE] += n_in
    st[S_INCIRCLE_EXACT] += n_in_x
    return ldo, rdo
