"""Triangle–neighbour arrays and their combinatorial primitives.

Layout (DESIGN.md "Mesh representation"), internal form:

* ``tv[3*t + k]`` is vertex ``k`` of triangle ``t``; the three are counter-clockwise.
* ``tn[3*t + k]`` is the *corner* ``3*u + j`` of the triangle ``u`` across the edge opposite
  vertex ``k`` of ``t``, where ``j`` is the vertex of ``u`` opposite that shared edge. A corner
  names both the neighbour (``c // 3``) and the way back (``tn[tn[c]] == c``), so no primitive
  ever searches for the shared edge.
* The hull is closed by a ghost vertex ``GHOST`` (-1): a ghost triangle ``(a, b, GHOST)`` lies
  outside the hull edge ``b -> a`` (the hull's counter-clockwise order runs ``b`` then ``a``).
  Internally every edge therefore has two sides; the public arrays use -1 for "no neighbour".

Nothing here compares coordinates: the callers decide with exact predicates, these functions
only rewrite the arrays. Each states the preconditions it does not check and where its
handles end up.
"""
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
    """Flip the edge opposite corner ``c`` = ``3*t + k``.

    Before: ``t = (a, b, x)`` with ``a`` at ``k`` and ``u = (d, x, b)`` across edge ``b-x``.
    After: ``t = (a, b, d)`` (``a`` still at ``k``) and ``u = (d, x, a)`` (``a`` at corner
    ``j+2`` where ``d`` was at ``j``). Precondition (unchecked): the quadrilateral
    ``a, b, d, x`` is strictly convex, so that both new triangles are counter-clockwise.
    Returns the corner of ``a`` in ``u``; the corner of ``a`` in ``t`` is ``c`` again.
    """
    t = c // 3
    k = c - 3 * t
    e = tn[c]
    u = e // 3
    j = e - 3 * u
    k1 = 3 * t + nxt(k)
    k2 = 3 * t + prv(k)
    j1 = 3 * u + nxt(j)
    j2 = 3 * u + prv(j)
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
    corners ``3*t + 2``, ``3*t1 + 2`` and ``3*t2 + 2``. Precondition (unchecked): ``v`` lies
    strictly inside ``t`` (for a ghost ``t``: strictly outside its hull edge).
    """
    v0 = tv[3 * t]
    v1 = tv[3 * t + 1]
    v2 = tv[3 * t + 2]
    n0 = tn[3 * t]
    n1 = tn[3 * t + 1]
    n2 = tn[3 * t + 2]
    tv[3 * t + 2] = v
    tv[3 * t1] = v1
    tv[3 * t1 + 1] = v2
    tv[3 * t1 + 2] = v
    tv[3 * t2] = v2
    tv[3 * t2 + 1] = v0
    tv[3 * t2 + 2] = v
    link(tn, 3 * t + 2, n2)
    link(tn, 3 * t1 + 2, n0)
    link(tn, 3 * t2 + 2, n1)
    link(tn, 3 * t, 3 * t1 + 1)
    link(tn, 3 * t + 1, 3 * t2)
    link(tn, 3 * t1, 3 * t2 + 1)


@njit(cache=True, inline="always")
def split_edge(tv, tn, c, v, t3, t4):
    """Split the edge opposite corner ``c`` = ``3*t + k`` at a new vertex ``v`` into four.

    Before: ``t = (a, b, x)`` (``a`` at ``k``) and ``u = (d, x, b)`` across edge ``b-x``.
    After: ``t = (a, b, v)``, ``t3 = (x, a, v)``, ``u = (d, x, v)``, ``t4 = (b, d, v)``, each
    with ``v`` at corner 2. ``t3`` and ``t4`` are free slots. Precondition (unchecked): ``v``
    lies strictly inside the segment ``b-x``; ``u`` may be a ghost (``d`` = GHOST).
    """
    t = c // 3
    k = c - 3 * t
    e = tn[c]
    u = e // 3
    j = e - 3 * u
    a = tv[c]
    b = tv[3 * t + nxt(k)]
    x = tv[3 * t + prv(k)]
    d = tv[e]
    n_ab = tn[3 * t + prv(k)]   # t's edge (a, b), opposite x
    n_xa = tn[3 * t + nxt(k)]   # t's edge (x, a), opposite b
    n_dx = tn[3 * u + prv(j)]   # u's edge (d, x), opposite b
    n_bd = tn[3 * u + nxt(j)]   # u's edge (b, d), opposite x
    tv[3 * t] = a
    tv[3 * t + 1] = b
    tv[3 * t + 2] = v
    tv[3 * t3] = x
    tv[3 * t3 + 1] = a
    tv[3 * t3 + 2] = v
    tv[3 * u] = d
    tv[3 * u + 1] = x
    tv[3 * u + 2] = v
    tv[3 * t4] = b
    tv[3 * t4 + 1] = d
    tv[3 * t4 + 2] = v
    link(tn, 3 * t + 2, n_ab)
    link(tn, 3 * t3 + 2, n_xa)
    link(tn, 3 * u + 2, n_dx)
    link(tn, 3 * t4 + 2, n_bd)
    link(tn, 3 * t, 3 * t4 + 1)      # (b, v)
    link(tn, 3 * t + 1, 3 * t3)      # (v, a)
    link(tn, 3 * t3 + 1, 3 * u)      # (v, x)
    link(tn, 3 * u + 1, 3 * t4)      # (v, d)


@njit(cache=True)
def init_triangle(tv, tn, a, b, c):
    """Write the first triangle ``(a, b, c)`` (counter-clockwise, unchecked) into slot 0 and
    its three ghosts into slots 1-3. Returns the number of slots used (4)."""
    tv[0] = a
    tv[1] = b
    tv[2] = c
    # ghost g1 across (b, c), g2 across (c, a), g3 across (a, b)
    tv[3] = c
    tv[4] = b
    tv[5] = GHOST
    tv[6] = a
    tv[7] = c
    tv[8] = GHOST
    tv[9] = b
    tv[10] = a
    tv[11] = GHOST
    link(tn, 0, 5)
    link(tn, 1, 8)
    link(tn, 2, 11)
    link(tn, 3, 10)   # g1 (b, ghost) -- g3 (ghost, b)
    link(tn, 4, 6)    # g1 (ghost, c) -- g2 (c, ghost)
    link(tn, 7, 9)    # g2 (ghost, a) -- g3 (a, ghost)
    return 4
