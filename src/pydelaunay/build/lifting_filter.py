"""The hand-over's filter of ``lifting``: incircle (and orient2d) against the new facets of an
insertion as a dot product with per-facet coefficients.

Inserting ``p`` into the lifted lower hull replaces the visible facets by a cone of new facets
``(a, b, p)``, and every point of the deleted facets' conflict lists is tested against them
until one sees it (``lifting._insert``): about 49 tests per inserted point at a million
uniform points, most of the algorithm's time. All these tests share ``p``. The incircle
determinant is invariant under translation, so with ``p`` as the reference point (as in
Shewchuk's incircle, "Adaptive precision floating-point arithmetic and fast robust geometric
predicates", 1997: the 3x3 determinant of the lifted differences to one point) its six
products group by the factor of ``q``; the coefficients depend on the facet only and are
computed once per facet. A vertical facet (through the point at
infinity) is the same with orient2d of its hull edge, a dot product with the edge.
"""
from numba import njit

from ..mesh.topology import GHOST


# The hand-over tests a conflict point q against the new facets (a, b, p), which share p:
# with p as the reference point, incircle(a, b, p, q) = -det, det = cdx N1 + cdy N2 +
# clift N3 (cd = q - p, clift = |cd|^2), whose coefficients N depend on the facet only
# (Shewchuk's incircle(a, b, q, p), its six products grouped by the factor of q). Computed
# once per facet, they leave a dot product per test. Error bound: each monomial of the exact
# determinant (such as cdx bdx^2 ady) meets at most 11 roundings on its way into det (4
# differences: cdx, bdx twice, ady; 2 in the lift; 1 in blift ady; 1 in N1's difference; 1
# in cdx N1; 2 in the sum), so |det - exact| <= gamma_11 P, P the sum of the monomials'
# magnitudes, which the same evaluation on magnitudes (the bound's permanent) underestimates
# by at most (1 - eps)^11; 12 eps covers both and the rounding of the bound. Where the filter
# cannot tell, the full predicate decides, so the results are the predicate's. The range
# argument of ``incircle_filtered_unguarded`` holds for the same products (nonzero terms
# >= 2^-1012, overflow makes the bound inf or NaN, which decides nothing), so the filter
# serves the ordinary points only; ``hull_any`` and the trace keep the full predicate
# (``no_planes``). A vertical facet's two products meet 4 roundings (2 differences, the
# product, the sum; the zero lift term adds nothing), well inside the same bound.
PLANE_ERRBOUND = 12.0 * 2.0 ** -53


@njit(cache=True, inline="always")
def planes(pts, bd_a, bd_b, nb, px, py, plane):
    """The coefficients of new facet ``j`` = ``(bd_a[j], bd_b[j], p)`` in ``plane[6j:6j+6]``:
    N1, N2, N3 and their permanents (see ``plane_sees``)."""
    for j in range(nb):
        a = bd_a[j]
        b = bd_b[j]
        o = 6 * j
        if a == GHOST or b == GHOST:
            # the vertical facet through the hull edge b -> p (a is the ghost) or p -> a,
            # seen where orient2d of the edge and q is positive: det = -orient2d = e x cd
            # (e the edge's other end - p) for b -> p, its negation for p -> a; no lift,
            # zero third coefficient and permanent (which names the facet vertical)
            if a == GHOST:
                ex = pts[b, 0] - px
                ey = pts[b, 1] - py
                plane[o] = -ey
                plane[o + 1] = ex
            else:
                ex = pts[a, 0] - px
                ey = pts[a, 1] - py
                plane[o] = ey
                plane[o + 1] = -ex
            plane[o + 2] = 0.0
            plane[o + 3] = abs(ey)
            plane[o + 4] = abs(ex)
            plane[o + 5] = 0.0
            continue
        adx = pts[a, 0] - px
        ady = pts[a, 1] - py
        bdx = pts[b, 0] - px
        bdy = pts[b, 1] - py
        alift = adx * adx + ady * ady
        blift = bdx * bdx + bdy * bdy
        u = blift * ady
        v = alift * bdy
        plane[o] = u - v
        plane[o + 3] = abs(u) + abs(v)
        u = alift * bdx
        v = blift * adx
        plane[o + 1] = u - v
        plane[o + 4] = abs(u) + abs(v)
        u = adx * bdy
        v = bdx * ady
        plane[o + 2] = u - v
        plane[o + 5] = abs(u) + abs(v)


@njit(cache=True, inline="always")
def plane_sees(plane, j, cdx, cdy, clift):
    """Whether ``q`` (``cd`` = q - p) sees new facet ``j`` by the filter: ``seen + 2 *
    vertical`` (a vertical facet's test counts as an orient2d), -1 if it cannot tell."""
    o = 6 * j
    det = cdx * plane[o] + cdy * plane[o + 1] + clift * plane[o + 2]
    bound = PLANE_ERRBOUND * (abs(cdx) * plane[o + 3] + abs(cdy) * plane[o + 4]
                              + clift * plane[o + 5])
    vertical = 2 if plane[o + 5] == 0.0 else 0
    if -det > bound:
        return 1 + vertical
    if det > bound:
        return vertical
    return -1


@njit(cache=True, inline="always")
def offset(pts, q, px, py):
    """``(qx, qy, cdx, cdy, clift)``: point ``q``, ``cd = q - p`` and its lift, as the filter
    takes them."""
    qx = pts[q, 0]
    qy = pts[q, 1]
    cdx = qx - px
    cdy = qy - py
    return qx, qy, cdx, cdy, cdx * cdx + cdy * cdy


@njit(cache=True, inline="always")
def no_planes(pts, bd_a, bd_b, nb, px, py, plane):
    """``planes`` for the kernels without the filter: nothing to compute."""
    return


@njit(cache=True, inline="always")
def never_sure(plane, j, cdx, cdy, clift):
    """``plane_sees`` for the kernels without the filter."""
    return -1
