"""Joining two sweep-hull triangulations separated by a vertical line (``sweephull_halves``).

The left half ``A`` (vertices ``0 .. na - 1``, every x below the split) and the right half
``B`` (the others) are each a ghost-closed Delaunay triangulation with its hull as a
counter-clockwise list (``hull_next`` / ``hull_prev``, ``hull_ghost[v]`` the ghost outside
edge ``v -> hull_next[v]``). Between their hulls lies the *gap*: bounded below and above by
the common tangents, left by A's chain facing B and right by B's chain facing A. Both
chains are convex, so every diagonal of the gap joins the two chains and a triangulation of
it is a zipper (L. Guibas, J. Stolfi, ACM TOG 4(2), 1985, section 8, the merge's "rising
bubble", here among hull vertices only):

1. the lower tangent, by walking down both hulls from A's rightmost and B's leftmost vertex
   while a neighbour lies strictly below the line;
2. from the base edge ``L -> R``, the candidates are the next vertex up each chain, ``L1``
   and ``R1``; one strictly above the base is *valid*; with both valid the triangle on
   ``R1`` is taken unless ``L1`` lies inside its circumcircle. That keeps every new edge
   out of both hulls: were ``L - R1`` to cross A, ``L1`` would lie in the triangle's
   angle at ``L`` beyond the edge ``R - R1``, so to the right of the split, which it is not
   (its rays from ``L`` all head right, and ``R``, ``R1`` are right of the split). With
   neither valid the base is the upper tangent;
3. each gap triangle is the ghost outside its chain edge with the ghost vertex replaced by
   the opposite apex (its link across the chain edge is already right), as in the sweep's
   join; two new ghosts close the tangents;
4. Lawson's flips (``flip_lawson``'s loop, run by the caller) from the gap triangles'
   edges: both halves are Delaunay, so only edges near the gap can be illegal.

Exactness: orient2d and the perturbed incircle decide everything (step 2's incircle only
picks a valid triangle; the flips make the result the unique Delaunay triangulation).
Collinear hull points stay vertices: a candidate on the base's line is not valid.
"""
from numba import njit

from ..mesh.topology import GHOST, link
from .incremental import _incircle_any, _incircle_ordinary, _orient_any, _orient_ordinary


@njit(cache=True, inline="always")
def _corner_of(tv, t, v):
    """The corner of vertex ``v`` (or GHOST) in triangle ``t``."""
    if tv[4 * t] == v:
        return 4 * t
    if tv[4 * t + 1] == v:
        return 4 * t + 1
    return 4 * t + 2


@njit(cache=True, inline="always")
def _orient_rows(pts, a, b, c, orient):
    """``orient`` of the rows ``a``, ``b``, ``c`` of ``pts``: (sign, 1 if exact)."""
    return orient(pts[a, 0], pts[a, 1], pts[b, 0], pts[b, 1], pts[c, 0], pts[c, 1])


@njit(cache=True, inline="always")
def _new_ghost(tv, tn, g, a, b, ca, cb):
    """Write ghost ``g = (a, b, GHOST)`` (outside the hull edge ``b -> a``), its edge
    ``b - GHOST`` linked to corner ``ca`` and ``GHOST - a`` to ``cb``; the edge ``a - b``
    (corner ``4 g + 2``) is left to the caller."""
    tv[4 * g] = a
    tv[4 * g + 1] = b
    tv[4 * g + 2] = GHOST
    tv[4 * g + 3] = GHOST
    tn[4 * g + 3] = -1
    link(tn, 4 * g, ca)
    link(tn, 4 * g + 1, cb)


@njit(cache=True, nogil=True)
def move_block(tv, tn, src, dst, count, vshift):
    """Move ``count`` triangle slots from slot ``src`` down to ``dst`` (``dst <= src``),
    their vertices shifted by ``vshift``; their corners were numbered from ``src`` (the
    block was swept on its own) and are renumbered from ``dst``."""
    cshift = 4 * dst
    for i in range(count):
        a = 4 * (src + i)
        b = 4 * (dst + i)
        for k in range(3):
            v = tv[a + k]
            tv[b + k] = v + vshift if v >= 0 else v
            tn[b + k] = tn[a + k] + cshift
        tv[b + 3] = tv[a + 3]
        tn[b + 3] = tn[a + 3]


@njit(cache=True, nogil=True)
def shift_half(hull_next, hull_prev, hull_ghost, dup_of, lo, vshift, gshift):
    """Renumber the right half's hull lists and duplicates (rows ``lo ..``) into the joint
    numbering."""
    for v in range(lo, hull_next.shape[0]):
        if hull_next[v] >= 0:
            hull_next[v] += vshift
            hull_prev[v] += vshift
            hull_ghost[v] += gshift
        if dup_of[v] >= 0:
            dup_of[v] += vshift


@njit(cache=True, inline="always")
def _join_halves(pts, tv, tn, ntri, na, hull_next, hull_prev, hull_ghost, stack, queued,
                 orient, incircle):
    """Steps 1-3 above, and the stack of step 4 (``flip_lawson.loop_*`` runs it). Returns
    ``(ntri, orient calls, their exact ones, gap triangles, stack size)``."""
    n = pts.shape[0]
    n_or = 0
    n_or_x = 0
    # the extreme hull vertices facing the other half
    la = -1
    rb = -1
    for v in range(n):
        if hull_next[v] < 0:
            continue
        if v < na:
            if la < 0 or pts[v, 0] > pts[la, 0]:
                la = v
        elif rb < 0 or pts[v, 0] < pts[rb, 0]:
            rb = v
    # 1. the lower tangent: A's clockwise neighbour and B's counter-clockwise one go down
    L = la
    R = rb
    moved = True
    while moved:
        o, x = _orient_rows(pts, L, R, hull_prev[L], orient)
        n_or += 1
        n_or_x += x
        moved = o < 0.0
        if moved:
            L = hull_prev[L]
        o, x = _orient_rows(pts, L, R, hull_next[R], orient)
        n_or += 1
        n_or_x += x
        if o < 0.0:
            R = hull_next[R]
            moved = True
    # the ghosts beyond the lower tangent's ends: outside A's edge into L and B's edge
    # out of R; the new ghost gl = (R, L, GHOST) lies between them
    ga_low = hull_ghost[hull_prev[L]]
    ca_low = _corner_of(tv, ga_low, hull_prev[L])      # its edge L - GHOST
    gb_low = hull_ghost[R]
    cb_low = _corner_of(tv, gb_low, hull_next[R])      # its edge R - GHOST
    gl = ntri
    gu = ntri + 1
    ntri += 2
    _new_ghost(tv, tn, gl, R, L, ca_low, cb_low)
    prev = 4 * gl + 2                 # the base R - L, seen from below
    sp = 0
    gaps = 0
    # 2-3. the zipper
    while True:
        L1 = hull_next[L]
        R1 = hull_prev[R]
        ol, x = _orient_rows(pts, L, R, L1, orient)
        orr, y = _orient_rows(pts, L, R, R1, orient)
        n_or += 2
        n_or_x += x + y
        if ol <= 0.0 and orr <= 0.0:
            break
        if ol > 0.0 and orr > 0.0:
            s, x = incircle(pts[L, 0], pts[L, 1], pts[R, 0], pts[R, 1], pts[R1, 0],
                            pts[R1, 1], pts[L1, 0], pts[L1, 1])
            left = s > 0.0
        else:
            left = ol > 0.0
        if left:
            # A's ghost outside L -> L1 becomes (L1, L, R)
            g = hull_ghost[L]
            tv[_corner_of(tv, g, GHOST)] = R
            base = _corner_of(tv, g, L1)     # opposite L1: the edge L - R
            new = _corner_of(tv, g, L)       # opposite L: the edge R - L1
            L = L1
        else:
            # B's ghost outside R1 -> R becomes (R, R1, L)
            g = hull_ghost[R1]
            tv[_corner_of(tv, g, GHOST)] = L
            base = _corner_of(tv, g, R1)     # opposite R1: the edge L - R
            new = _corner_of(tv, g, R)       # opposite R: the edge R1 - L
            R = R1
        link(tn, base, prev)
        prev = new
        gaps += 1
        for k in range(3):
            stack[sp] = 4 * g + k
            sp += 1
    # the upper tangent R -> L: gu = (L, R, GHOST) between B's edge into R and A's edge
    # out of L
    gb_up = hull_ghost[hull_prev[R]]
    cb_up = _corner_of(tv, gb_up, hull_prev[R])        # its edge R - GHOST
    ga_up = hull_ghost[L]
    ca_up = _corner_of(tv, ga_up, hull_next[L])        # its edge L - GHOST
    _new_ghost(tv, tn, gu, L, R, cb_up, ca_up)
    link(tn, 4 * gu + 2, prev)        # L - R
    # 4. (the caller) Lawson's flips from the gap triangles' edges, each named once
    top = 0
    for i in range(sp):
        c = stack[i]
        if not queued[c] and not queued[tn[c]]:
            queued[c] = 1
            stack[top] = c
            top += 1
    return ntri, n_or, n_or_x, gaps, top


@njit(cache=True, _nrt=False)
def join_ordinary(pts, tv, tn, ntri, na, hull_next, hull_prev, hull_ghost, stack, queued):
    """``_join_halves`` with the "ordinary" predicates (precondition:
    ``points_are_ordinary``); ``stack`` and ``queued`` (all 0) have one entry per corner."""
    return _join_halves(pts, tv, tn, ntri, na, hull_next, hull_prev, hull_ghost, stack,
                        queued, _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def join_any(pts, tv, tn, ntri, na, hull_next, hull_prev, hull_ghost, stack, queued):
    """``join_ordinary`` for any finite input."""
    return _join_halves(pts, tv, tn, ntri, na, hull_next, hull_prev, hull_ghost, stack,
                        queued, _orient_any, _incircle_any)
