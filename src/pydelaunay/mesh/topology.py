"""Triangle–neighbour arrays and their combinatorial primitives.

Layout (DESIGN.md "Mesh representation"), internal form:

* ``tv[4*t + k]`` is vertex ``k`` (0, 1, 2) of triangle ``t``; the three are counter-clockwise.
  Slot ``4*t + 3`` is padding: a stride of four makes a corner's triangle ``c >> 2`` and its
  index ``c & 3``, cheaper on the walk's pointer chase than dividing by three.
* ``tn[4*t + k]`` is the *corner* ``4*u + j`` of the triangle ``u`` across the edge opposite
  vertex ``k`` of ``t``, where ``j`` is the vertex of ``u`` opposite that shared edge. A corner
  names both the neighbour (``c >> 2``) and the way back (``tn[tn[c]] == c``), so no primitive
  ever searches for the shared edge.
* The hull is closed by a ghost vertex ``GHOST`` (-1): a ghost triangle ``(a, b, GHOST)`` lies
  outside the hull edge ``b -> a`` (the hull's counter-clockwise order runs ``b`` then ``a``).
  Internally every edge therefore has two sides; the public arrays use -1 for "no neighbour".

Nothing here compares coordinates: the callers decide with exact predicates, these functions
only rewrite the arrays. Each states the preconditions it does not check and where its
handles end up.
"""
import numpy as np
from numba import njit

GHOST = -1


@njit(cache=True, inline="always")
def nxt(k):
    """The corner after ``k`` inside the same triangle (0 -> 1 -> 2 -> 0)."""
    return 0 if k == 2 else k + 1


@njit(cache=True, inline="always")
def prv(k):
    """The corner before ``k`` inside the same triangle (0 -> 2 -> 1 -> 0)."""
    return 2 if k == 0 else k - 1


@njit(cache=True, inline="always")
def link(tn, c, d):
    """Make corners ``c`` and ``d`` each other's twin."""
    tn[c] = d
    tn[d] = c


@njit(cache=True, inline="always")
def flip(tv, tn, c):
    """Flip the edge opposite corner ``c`` = ``4*t + k``.

    Before: ``t = (a, b, x)`` with ``a`` at ``k`` and ``u = (d, x, b)`` across edge ``b-x``.
    After: ``t = (a, b, d)`` (``a`` still at ``k``) and ``u = (d, x, a)`` (``a`` at corner
    ``j+2`` where ``d`` was at ``j``). Precondition (unchecked): the quadrilateral
    ``a, b, d, x`` is strictly convex, so that both new triangles are counter-clockwise.
    Returns the corner of ``a`` in ``u``; the corner of ``a`` in ``t`` is ``c`` again.
    """
    t = c >> 2
    k = c - 4 * t
    e = tn[c]
    u = e >> 2
    j = e - 4 * u
    k1 = 4 * t + nxt(k)
    k2 = 4 * t + prv(k)
    j1 = 4 * u + nxt(j)
    j2 = 4 * u + prv(j)
    outer_u1 = tn[j1]        # across u's edge (b, d): becomes t's edge opposite a
    outer_t1 = tn[k1]        # across t's edge (x, a): becomes u's edge opposite d
    tv[k2] = tv[e]           # t = (a, b, d)
    tv[j2] = tv[c]           # u = (d, x, a)
    link(tn, c, outer_u1)
    link(tn, e, outer_t1)
    link(tn, k1, j1)         # the new diagonal a-d
    return j2


@njit(cache=True, inline="always")
def split_triangle(tv, tn, t, v, t1, t2):
    """Split triangle ``t = (v0, v1, v2)`` at a new vertex ``v`` into three.

    ``t1`` and ``t2`` are free slots. Afterwards ``t = (v0, v1, v)``, ``t1 = (v1, v2, v)``,
    ``t2 = (v2, v0, v)``, each with ``v`` at corner 2, so the edges to legalize are the
    corners ``4*t + 2``, ``4*t1 + 2`` and ``4*t2 + 2``. Precondition (unchecked): ``v`` lies
    strictly inside ``t`` (for a ghost ``t``: strictly outside its hull edge).
    """
    v0 = tv[4 * t]
    v1 = tv[4 * t + 1]
    v2 = tv[4 * t + 2]
    n0 = tn[4 * t]
    n1 = tn[4 * t + 1]
    n2 = tn[4 * t + 2]
    tv[4 * t + 2] = v
    tv[4 * t1] = v1
    tv[4 * t1 + 1] = v2
    tv[4 * t1 + 2] = v
    tv[4 * t2] = v2
    tv[4 * t2 + 1] = v0
    tv[4 * t2 + 2] = v
    link(tn, 4 * t + 2, n2)
    link(tn, 4 * t1 + 2, n0)
    link(tn, 4 * t2 + 2, n1)
    link(tn, 4 * t, 4 * t1 + 1)
    link(tn, 4 * t + 1, 4 * t2)
    link(tn, 4 * t1, 4 * t2 + 1)


@njit(cache=True, inline="always")
def split_edge(tv, tn, c, v, t3, t4):
    """Split the edge opposite corner ``c`` = ``4*t + k`` at a new vertex ``v`` into four.

    Before: ``t = (a, b, x)`` (``a`` at ``k``) and ``u = (d, x, b)`` across edge ``b-x``.
    After: ``t = (a, b, v)``, ``t3 = (x, a, v)``, ``u = (d, x, v)``, ``t4 = (b, d, v)``, each
    with ``v`` at corner 2. ``t3`` and ``t4`` are free slots. Precondition (unchecked): ``v``
    lies strictly inside the segment ``b-x``; ``u`` may be a ghost (``d`` = GHOST).
    """
    t = c >> 2
    k = c - 4 * t
    e = tn[c]
    u = e >> 2
    j = e - 4 * u
    a = tv[c]
    b = tv[4 * t + nxt(k)]
    x = tv[4 * t + prv(k)]
    d = tv[e]
    n_ab = tn[4 * t + prv(k)]   # t's edge (a, b), opposite x
    n_xa = tn[4 * t + nxt(k)]   # t's edge (x, a), opposite b
    n_dx = tn[4 * u + prv(j)]   # u's edge (d, x), opposite b
    n_bd = tn[4 * u + nxt(j)]   # u's edge (b, d), opposite x
    tv[4 * t] = a
    tv[4 * t + 1] = b
    tv[4 * t + 2] = v
    tv[4 * t3] = x
    tv[4 * t3 + 1] = a
    tv[4 * t3 + 2] = v
    tv[4 * u] = d
    tv[4 * u + 1] = x
    tv[4 * u + 2] = v
    tv[4 * t4] = b
    tv[4 * t4 + 1] = d
    tv[4 * t4 + 2] = v
    link(tn, 4 * t + 2, n_ab)
    link(tn, 4 * t3 + 2, n_xa)
    link(tn, 4 * u + 2, n_dx)
    link(tn, 4 * t4 + 2, n_bd)
    link(tn, 4 * t, 4 * t4 + 1)      # (b, v)
    link(tn, 4 * t + 1, 4 * t3)      # (v, a)
    link(tn, 4 * t3 + 1, 4 * u)      # (v, x)
    link(tn, 4 * u + 1, 4 * t4)      # (v, d)


@njit(cache=True)
def init_triangle(tv, tn, a, b, c):
    """Write the first triangle ``(a, b, c)`` (counter-clockwise, unchecked) into slot 0 and
    its three ghosts into slots 1-3. Returns the number of slots used (4)."""
    # ghost 1 across (b, c), ghost 2 across (c, a), ghost 3 across (a, b)
    verts = ((a, b, c), (c, b, GHOST), (a, c, GHOST), (b, a, GHOST))
    for t in range(4):
        for k in range(3):
            tv[4 * t + k] = verts[t][k]
        tv[4 * t + 3] = GHOST
        tn[4 * t + 3] = -1
    link(tn, 0, 4 + 2)         # (b, c) -- ghost 1
    link(tn, 1, 8 + 2)         # (c, a) -- ghost 2
    link(tn, 2, 12 + 2)        # (a, b) -- ghost 3
    link(tn, 4 + 0, 12 + 1)    # ghost 1 (b, ghost) -- ghost 3 (ghost, b)
    link(tn, 4 + 1, 8 + 0)     # ghost 1 (ghost, c) -- ghost 2 (c, ghost)
    link(tn, 8 + 1, 12 + 0)    # ghost 2 (ghost, a) -- ghost 3 (a, ghost)
    return 4


@njit(cache=True, inline="always")
def hull_loop(hull_next, first, labels, nh):
    """The ``nh`` hull vertices as ``labels``, counter-clockwise from ``first`` along
    ``hull_next`` (each hull vertex's successor), for the extraction of the public arrays."""
    hull = np.empty(nh, dtype=np.int32)
    v = first
    for h in range(nh):
        hull[h] = labels[v]
        v = hull_next[v]
    return hull
