"""Editing a constrained triangulation: the topology primitives with constraint marks and a
vertex-to-corner map kept up to date, exact point location on any triangulation, and vertex
insertion that never flips a constrained edge.

The arrays are those of ``mesh/topology.py`` plus two:

* ``tc[c]`` for a corner ``c``: the input segment whose piece is the edge opposite ``c``, or
  -1. Both corners of a constrained edge carry the same mark.
* ``vt[v]``: a corner whose vertex is ``v``, kept true by every function here, so that walks
  around a vertex (segment insertion) can start without a search.

Inserting a vertex into a constrained Delaunay triangulation and flipping the illegal
unconstrained edges opposite it gives the constrained Delaunay triangulation of the larger
vertex set (Chew 1989; the step Delaunay refinement repeats, Shewchuk 2002 section 3). The
walk is the remembering *stochastic* visibility walk of Devillers, Pion and Teillaud (2002),
which, unlike the deterministic one, terminates on triangulations that are not Delaunay.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, flip, nxt, prv, split_edge, split_triangle

# status codes of the kernels in this layer
OK = 0
NEED_ROOM = 1            # out of vertex or triangle slots: grow the arrays and call again
TOO_MANY_STEPS = 2       # a loop exceeded its budget (never expected; reported, not hung)

# insert_point outcomes besides a new vertex
ON_VERTEX = -2


@njit(cache=True, inline="always")
def c_flip(tv, tn, tc, vt, c):
    """``topology.flip`` of the (unconstrained, unchecked) edge opposite corner ``c``, moving
    the constraint marks of the quadrilateral's sides with their edges and repairing ``vt``.
    Returns the corner of ``a`` in ``u`` as ``flip`` does."""
    t = c >> 2
    k = c - 4 * t
    e = tn[c]
    u = e >> 2
    j = e - 4 * u
    k1 = 4 * t + nxt(k)
    j1 = 4 * u + nxt(j)
    mark_bd = tc[j1]          # u's side (b, d) becomes t's edge opposite a
    mark_xa = tc[k1]          # t's side (x, a) becomes u's edge opposite d
    b = tv[k1]
    x = tv[j1]
    j2 = flip(tv, tn, c)
    tc[c] = mark_bd
    tc[e] = mark_xa
    tc[k1] = -1               # the new diagonal a-d
    tc[j1] = -1
    # x left t and b left u: point them at the corners they kept
    if x != GHOST:
        vt[x] = j1
    if b != GHOST:
        vt[b] = k1
    return j2


@njit(cache=True, inline="always")
def c_split_triangle(tv, tn, tc, vt, t, v, t1, t2):
    """``topology.split_triangle`` keeping the marks of ``t``'s three sides and ``vt``."""
    m0 = tc[4 * t]
    m1 = tc[4 * t + 1]
    m2 = tc[4 * t + 2]
    v2 = tv[4 * t + 2]
    split_triangle(tv, tn, t, v, t1, t2)
    for s in (t, t1, t2):
        tc[4 * s] = -1
        tc[4 * s + 1] = -1
    tc[4 * t + 2] = m2
    tc[4 * t1 + 2] = m0
    tc[4 * t2 + 2] = m1
    vt[v] = 4 * t + 2
    if v2 != GHOST:
        vt[v2] = 4 * t1 + 1


@njit(cache=True, inline="always")
def c_split_edge(tv, tn, tc, vt, c, v, t3, t4):
    """``topology.split_edge`` at ``v``: both halves of a constrained edge keep its mark, the
    four outer sides keep theirs, ``vt`` is repaired."""
    t = c >> 2
    k = c - 4 * t
    e = tn[c]
    u = e >> 2
    j = e - 4 * u
    mark = tc[c]
    m_ab = tc[4 * t + prv(k)]
    m_xa = tc[4 * t + nxt(k)]
    m_dx = tc[4 * u + prv(j)]
    m_bd = tc[4 * u + nxt(j)]
    split_edge(tv, tn, c, v, t3, t4)
    # t = (a, b, v), t3 = (x, a, v), u = (d, x, v), t4 = (b, d, v)
    tc[4 * t + 2] = m_ab
    tc[4 * t3 + 2] = m_xa
    tc[4 * u + 2] = m_dx
    tc[4 * t4 + 2] = m_bd
    tc[4 * t] = mark          # (b, v)
    tc[4 * t4 + 1] = mark
    tc[4 * t3 + 1] = mark     # (v, x)
    tc[4 * u] = mark
    tc[4 * t + 1] = -1        # (v, a)
    tc[4 * t3] = -1
    tc[4 * u + 1] = -1        # (v, d)
    tc[4 * t4] = -1
    for s in (t, t3, u, t4):
        for q in range(3):
            w = tv[4 * s + q]
            if w != GHOST:
                vt[w] = 4 * s + q


@njit(cache=True, _nrt=False)
def vertex_corners(tv, ntri, nv, vt):
    """Fill ``vt`` (``nv`` entries, -1 for vertices in no triangle) from ``tv``."""
    for v in range(nv):
        vt[v] = -1
    for t in range(ntri):
        for k in range(3):
            v = tv[4 * t + k]
            if v != GHOST:
                vt[v] = 4 * t + k


@njit(cache=True, inline="always")
def _xorshift(state):
    x = state[0]
    x ^= (x << np.uint64(13))
    x ^= (x >> np.uint64(7))
    x ^= (x << np.uint64(17))
    state[0] = x
    return x


# The functions taking predicates as arguments are inlined into entry points that fix the
# predicates (one per pair, see build.incremental): a cached function whose arguments are
# dispatchers cannot always re-save its cache index in a later process (numba pickles the
# dispatcher types of entries it loaded and no longer holds), so none is cached on its own.
@njit(cache=True, inline="always")
def everywhere(owner, part, t):
    """The ownership test of a walk that may go anywhere (see :func:`locate_within`)."""
    return True


@njit(cache=True, inline="always")
def owned_by(owner, part, t):
    """Whether slot ``t`` belongs to ``part`` (``owner[t]``): the test of a walk that must
    stay in one thread's part of the mesh."""
    return owner[t] == part


@njit(_nrt=False, inline="always")
def locate(pts, tv, tn, start, px, py, rng, orient, budget):
    """:func:`locate_within` anywhere in the mesh."""
    return locate_within(pts, tv, tn, start, px, py, rng, orient, budget, everywhere, tv, 0)


@njit(_nrt=False, inline="always")
def locate_within(pts, tv, tn, start, px, py, rng, orient, budget, owned, owner, part):
    """Exact location of ``(px, py)`` by a stochastic visibility walk from real triangle
    ``start``. Returns ``(t, zeros, where)`` as ``build.incremental._locate`` does: ``zeros
    == -1`` when ``t`` is a ghost whose hull edge has the point strictly outside, else ``t``
    is real with the point in its closure, ``zeros`` edges through it and ``where`` the
    corner opposite the one edge (1) or at the coincident vertex (2). ``zeros == -2`` when
    ``budget`` steps did not suffice (a corrupt mesh), ``zeros == -3`` when the walk would
    step into a slot ``t`` for which ``owned(owner, part, t)`` is false (the slot is not
    read: another thread may be writing it)."""
    t = start
    entry = -1
    for _ in range(budget):
        if not owned(owner, part, t):
            return t, -3, 0
        v0 = tv[4 * t]
        v1 = tv[4 * t + 1]
        v2 = tv[4 * t + 2]
        if v0 == GHOST or v1 == GHOST or v2 == GHOST:
            return t, -1, 0
        # test the edges starting at a random one, so the walk cannot circle for ever
        first = np.int64(_xorshift(rng) % np.uint64(3))
        moved = False
        zeros = 0
        where = 0
        nonzero = 0
        for q in range(3):
            k = (first + q) % 3
            if k == entry:
                nonzero = k
                continue
            a = tv[4 * t + nxt(k)]
            b = tv[4 * t + prv(k)]
            o, _x = orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], px, py)
            if o < 0.0:
                c = tn[4 * t + k]
                t = c >> 2
                entry = c - 4 * t
                moved = True
                break
            if o == 0.0:
                zeros += 1
                where = k
            else:
                nonzero = k
        if moved:
            continue
        if zeros == 2:
            # on two edge lines: the vertex they share, the one opposite the third edge
            where = nonzero
        return t, zeros, where
    return t, -2, 0


@njit(cache=True, inline="always")
def split_at(tv, tn, tc, vt, t, where, on_edge, v, ntri, stack):
    """Split triangle ``t`` at the new vertex ``v``: with ``on_edge``, the edge opposite its
    corner ``where`` (and the triangle across it) into four, else ``t`` into three; the new
    triangles take slots ``ntri`` and ``ntri + 1``. ``stack`` receives the corners opposite
    ``v`` for ``legalize_around``; returns their count."""
    if on_edge:
        c = 4 * t + where
        u = tn[c] >> 2
        c_split_edge(tv, tn, tc, vt, c, v, ntri, ntri + 1)
        stack[0] = 4 * t + 2
        stack[1] = 4 * ntri + 2
        stack[2] = 4 * u + 2
        stack[3] = 4 * (ntri + 1) + 2
        return 4
    c_split_triangle(tv, tn, tc, vt, t, v, ntri, ntri + 1)
    stack[0] = 4 * t + 2
    stack[1] = 4 * ntri + 2
    stack[2] = 4 * (ntri + 1) + 2
    return 3


@njit(_nrt=False, inline="always")
def insert_point(pts, nv, tv, tn, tc, vt, ntri, start, stack, rng, pieces, orient, incircle):
    """Insert vertex ``nv`` (its coordinates already in ``pts[nv]``) into the constrained
    Delaunay triangulation, keeping it constrained Delaunay: the edges opposite the new
    vertex are flipped while illegal, constrained ones never.

    ``start`` is a real triangle to walk from; ``stack`` has room for the new vertex's final
    degree plus four (unchecked); two triangle slots after ``ntri`` are free (unchecked). A
    point on a constrained edge splits it into two pieces with the same mark (``pieces[s]``,
    the edge count of each segment, goes up by one). Returns
    ``(vertex, ntri)``: ``vertex`` is ``nv``, or the existing vertex at the same coordinates,
    or ``ON_VERTEX - 1`` (-3) when the walk failed.
    """
    px = pts[nv, 0]
    py = pts[nv, 1]
    t, zeros, where = locate(pts, tv, tn, start, px, py, rng, orient, 4 * ntri + 16)
    if zeros == -2:
        return ON_VERTEX - 1, ntri
    if zeros == 2:
        return tv[4 * t + where], ntri
    if zeros == 1 and tc[4 * t + where] >= 0:
        pieces[tc[4 * t + where]] += 1
    sp = split_at(tv, tn, tc, vt, t, where, zeros == 1, nv, ntri, stack)
    ntri += 2
    legalize_around(pts, tv, tn, tc, vt, nv, stack, sp, orient, incircle)
    return nv, ntri


@njit(_nrt=False, inline="always")
def legalize_around(pts, tv, tn, tc, vt, v, stack, sp, orient, incircle):
    """Lawson's legalization after inserting vertex ``v``: ``stack[:sp]`` holds corners of
    ``v``; each unconstrained edge opposite ``v`` is flipped while ``v`` is in conflict
    with the triangle across it (the ghost rule of ``build.incremental`` on hull edges),
    constrained ones never. Returns the number of flips."""
    px = pts[v, 0]
    py = pts[v, 1]
    flips = 0
    while sp > 0:
        sp -= 1
        c = stack[sp]
        if tc[c] >= 0:
            continue          # a constrained edge stays, legal or not
        u = tn[c] >> 2
        a = tv[4 * u]
        b = tv[4 * u + 1]
        d = tv[4 * u + 2]
        if a == GHOST or b == GHOST or d == GHOST:
            # the ghost rule of build.incremental: in conflict when strictly outside the
            # hull edge x -> y; on its line never (the hull keeps collinear vertices)
            if a == GHOST:
                x, y = b, d
            elif b == GHOST:
                x, y = d, a
            else:
                x, y = a, b
            s, _e = orient(pts[x, 0], pts[x, 1], pts[y, 0], pts[y, 1], px, py)
        else:
            s, _e = incircle(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1],
                             pts[d, 0], pts[d, 1], px, py)
        if s > 0.0:
            j2 = c_flip(tv, tn, tc, vt, c)
            flips += 1
            stack[sp] = c
            stack[sp + 1] = j2
            sp += 2
    return flips
