"""Deterministic benchmark inputs: ``make(kind, n)`` returns a C-contiguous float64 (m, 2) array.

Kinds
-----
uniform
    ``n`` points uniform in the unit square: the Delaunay triangulation is unique (with
    probability 1), the case every implementation is tuned for.
clustered
    ``n`` points in 100 isotropic Gaussian clusters (sigma 0.002) whose centres are uniform in the
    unit square: very uneven density, long thin triangles between clusters. Unique as well.
grid
    The integer grid ``side x side`` with ``side = round(sqrt(n))`` (so ``m = side**2``, close
    to ``n``), in row-major order: every unit square is exactly cocircular, so the triangulation
    is not unique and every incircle test on a cell is an exact zero.
cocircular
    ``n`` points ``(cos t_k, sin t_k)`` with ``t_k = 2 pi k / n``: Delaunator's degenerate case.
    The rounded coordinates are only nearly cocircular, so the signs of the incircle tests are
    decided by the last bits and an adaptive/exact stage; every point is on the convex hull.
    With ``centre=True`` the origin is appended (n + 1 points, a fan around it).

Seeds are derived from (``seed``, kind, n), so the same call returns the same bits on every
machine with the same numpy (``np.random.default_rng`` / PCG64 is stable across versions).
"""
import numpy as np

__all__ = ["KINDS", "make"]

KINDS = ("uniform", "clustered", "grid", "cocircular")
_KIND_IDS = {k: i for i, k in enumerate(KINDS)}
N_CLUSTERS = 100
CLUSTER_SIGMA = 0.002


def _rng(kind, n, seed):
    return np.random.default_rng([int(seed), _KIND_IDS[kind], int(n)])


def uniform(n, seed=0):
    return _rng("uniform", n, seed).random((n, 2))


def clustered(n, seed=0, clusters=N_CLUSTERS, sigma=CLUSTER_SIGMA):
    rng = _rng("clustered", n, seed)
    centres = rng.random((clusters, 2))
    which = rng.integers(0, clusters, size=n)
    pts = centres[which]
    pts += rng.normal(0.0, sigma, size=(n, 2))
    return pts


def grid(n, seed=0):
    del seed  # why: the grid has no randomness; the argument keeps the signatures uniform
    side = max(int(round(np.sqrt(n))), 2)
    i = np.arange(side, dtype=np.float64)
    x, y = np.meshgrid(i, i)  # row-major: x varies fastest
    return np.column_stack([x.ravel(), y.ravel()])


def cocircular(n, seed=0, centre=False):
    del seed  # why: deterministic by construction
    t = (2.0 * np.pi / n) * np.arange(n, dtype=np.float64)
    pts = np.column_stack([np.cos(t), np.sin(t)])
    if centre:
        pts = np.vstack([pts, [[0.0, 0.0]]])
    return pts


_MAKERS = {"uniform": uniform, "clustered": clustered, "grid": grid, "cocircular": cocircular}


def make(kind, n, seed=0):
    """Return the benchmark input ``kind`` of (about) ``n`` points as float64 (m, 2), C order."""
    if kind not in _MAKERS:
        raise ValueError(f"unknown input kind {kind!r}; choose from {', '.join(KINDS)}")
    n = int(n)
    if n < 3:
        raise ValueError(f"n must be at least 3, got {n}")
    return np.ascontiguousarray(_MAKERS[kind](n, seed), dtype=np.float64)
