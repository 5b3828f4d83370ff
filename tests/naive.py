"""Slow reference implementations used as test oracles: exact rational arithmetic.

A plain module of functions; each returns -1, 0 or +1.
"""
from fractions import Fraction


def _sign(v):
    return (v > 0) - (v < 0)


def orient2d_sign(ax, ay, bx, by, cx, cy):
    """Sign of det[[ax-cx, ay-cy], [bx-cx, by-cy]] in exact arithmetic."""
    ax, ay, bx, by, cx, cy = map(Fraction, (ax, ay, bx, by, cx, cy))
    return _sign((ax - cx) * (by - cy) - (ay - cy) * (bx - cx))


def incircle_value(ax, ay, bx, by, cx, cy, dx, dy):
    """The exact incircle determinant as a Fraction."""
    ax, ay, bx, by, cx, cy, dx, dy = map(Fraction, (ax, ay, bx, by, cx, cy, dx, dy))
    adx, ady, bdx, bdy, cdx, cdy = ax - dx, ay - dy, bx - dx, by - dy, cx - dx, cy - dy
    alift = adx * adx + ady * ady
    blift = bdx * bdx + bdy * bdy
    clift = cdx * cdx + cdy * cdy
    return (alift * (bdx * cdy - bdy * cdx) - blift * (adx * cdy - ady * cdx)
            + clift * (adx * bdy - ady * bdx))


def incircle_sign(ax, ay, bx, by, cx, cy, dx, dy):
    """Sign of det[[adx, ady, adx^2+ady^2], [bdx, ...], [cdx, ...]], adx = ax - dx etc."""
    return _sign(incircle_value(ax, ay, bx, by, cx, cy, dx, dy))


def orient3d_sign(ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz):
    """Sign of det[[a-d], [b-d], [c-d]] (3x3) in exact arithmetic."""
    v = list(map(Fraction, (ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz)))
    a = [v[i] - v[9 + i] for i in range(3)]
    b = [v[3 + i] - v[9 + i] for i in range(3)]
    c = [v[6 + i] - v[9 + i] for i in range(3)]
    det = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
           + a[2] * (b[0] * c[1] - b[1] * c[0]))
    return _sign(det)


def incircle_perturbed_sign(ax, ay, bx, by, cx, cy, dx, dy, eps_exponent=200):
    """Sign of the lifted 4x4 determinant with each height lowered by eps^r(p).

    eps = 2^-eps_exponent; the lexicographically largest point (x, then y) gets r = 1, the
    next r = 2, then 4, 8, so no higher-order term can cancel a lower one for the small grid
    and circle inputs of the tests.  Distinct points are assumed.
    """
    pts = [(Fraction(ax), Fraction(ay)), (Fraction(bx), Fraction(by)),
           (Fraction(cx), Fraction(cy)), (Fraction(dx), Fraction(dy))]
    order = sorted(range(4), key=lambda i: pts[i], reverse=True)
    eps = Fraction(1, 2 ** eps_exponent)
    ranks = {}
    for position, i in enumerate(order):
        ranks[i] = 1 << position
    rows = [[x, y, x * x + y * y - eps ** ranks[i], Fraction(1)] for i, (x, y) in enumerate(pts)]
    return _sign(_det4(rows))


def _det4(m):
    def det3(a):
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    total = Fraction(0)
    for j in range(4):
        minor = [[m[i][k] for k in range(4) if k != j] for i in range(1, 4)]
        total += (-1) ** j * m[0][j] * det3(minor)
    return total
