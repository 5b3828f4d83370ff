"""Brute-force Delaunay oracles (slow, obviously correct), exact on integer coordinates.

``brute_delaunay`` tests every triple against every point with exact integer arithmetic (Python
ints in numpy object arrays, so any integer size works) and the same symbolic tie-break as the
library: among four cocircular points the lexicographically largest is perturbed most (its
lifted height lowered), which makes the empty-circle triangulation unique.
"""
import itertools

import numpy as np

BRUTE_LIMIT = 60


def _orient(a, b, c):
    return (a[..., 0] - c[..., 0]) * (b[..., 1] - c[..., 1]) - \
        (a[..., 1] - c[..., 1]) * (b[..., 0] - c[..., 0])


def _incircle(a, b, c, d):
    ad = a - d
    bd = b - d
    cd = c - d
    al = ad[..., 0] ** 2 + ad[..., 1] ** 2
    bl = bd[..., 0] ** 2 + bd[..., 1] ** 2
    cl = cd[..., 0] ** 2 + cd[..., 1] ** 2
    return ad[..., 0] * (bd[..., 1] * cl - bl * cd[..., 1]) \
        - ad[..., 1] * (bd[..., 0] * cl - bl * cd[..., 0]) \
        + al * (bd[..., 0] * cd[..., 1] - bd[..., 1] * cd[..., 0])


def integer_coordinates(points):
    """Exact integers proportional to the float points (a common power-of-two scale)."""
    p = np.asarray(points, dtype=np.float64)
    mant, exp = np.frexp(p)
    nz = p != 0
    low = int((exp[nz] - 53).min()) if nz.any() else 0
    out = np.empty(p.shape, dtype=object)
    for idx, v in np.ndenumerate(p):
        m, e = np.frexp(v)
        out[idx] = int(m * 2 ** 53) * 2 ** (int(e) - 53 - low) if v != 0 else 0
    return out


def brute_delaunay(points, perturbed=True):
    """Set of counter-clockwise vertex triples (as sorted tuples) forming the Delaunay
    triangulation of the distinct points, by testing every triple against every point.

    With ``perturbed=False`` returns every triple whose circumcircle has no point strictly
    inside (a superset of any Delaunay triangulation when points are cocircular).
    """
    p = integer_coordinates(points)
    n = len(p)
    if n > BRUTE_LIMIT:
        raise ValueError(f"brute force is for at most {BRUTE_LIMIT} points")
    keys = [tuple(r) for r in p.tolist()]
    first = {}
    for i, k in enumerate(keys):
        first.setdefault(k, i)
    reps = sorted(first.values())
    rank = {v: r for r, v in enumerate(sorted(reps, key=lambda i: keys[i]))}
    out = set()
    for i, j, k in itertools.combinations(reps, 3):
        o = _orient(p[i], p[j], p[k])
        if o == 0:
            continue
        a, b, c = (i, j, k) if o > 0 else (i, k, j)
        empty = True
        for d in reps:
            if d in (a, b, c):
                continue
            s = _incircle(p[a], p[b], p[c], p[d])
            if s == 0 and perturbed:
                top = max((a, b, c, d), key=lambda v: rank[v])
                if top == d:
                    s = _orient(p[a], p[b], p[c])
                elif top == a:
                    s = -_orient(p[d], p[b], p[c])
                elif top == b:
                    s = -_orient(p[a], p[d], p[c])
                else:
                    s = -_orient(p[a], p[b], p[d])
            if s > 0:
                empty = False
                break
        if empty:
            out.add(tuple(sorted((a, b, c))))
    return out


def triangle_set(triangles):
    return {tuple(sorted(t)) for t in np.asarray(triangles).tolist()}
