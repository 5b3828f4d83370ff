"""Calls per second of the predicates, measured inside an njit loop (compile time excluded).

    python benchmarks/bench_predicates.py

Inputs: random points in the unit square (the filter decides), a 2^-43-spaced grid near
(0.5, 0.5) and integer points on x^2 + y^2 = 325 (the exact path, differences exact), points on a
line or circle with inexact differences (the exact path with tails), and a mix of 1e-300 and 1
(the big-integer fallback).

``python benchmarks/bench_predicates.py degenerate`` runs only the inputs the Delaunay kernel sends
to the exact path: integer-grid cells (exact zeros), consecutive quadruples of points on a rounded
circle (cos, sin of 2 pi k / 10^6), and random near-degenerate quadruples (points on a random
circle moved by a few ulps), through incircle_exact, incircle, incircle_perturbed and
orient2d_exact.
"""
import sys
import time

import numpy as np
from numba import njit

from pydelaunay.predicates import (incircle, incircle_exact, incircle_fast, incircle_filtered,
                                   incircle_perturbed, orient2d, orient2d_exact, orient2d_fast,
                                   orient2d_filtered, orient3d_exact, orient3d_filtered)


def _make_loop(f, k):
    @njit
    def loop(pts, reps):
        acc = 0.0
        n = pts.shape[0]
        for r in range(reps):
            for i in range(n):
                p = pts[i]
                if k == 6:
                    v = f(p[0], p[1], p[2], p[3], p[4], p[5])
                elif k == 8:
                    v = f(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7])
                else:
                    v = f(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10],
                          p[11])
                if v > 0:
                    acc += 1.0
        return acc
    return loop


def rate(f, pts, reps=1):
    loop = _make_loop(f, pts.shape[1])
    loop(pts[:2], 1)
    t = time.perf_counter()
    loop(pts, reps)
    dt = time.perf_counter() - t
    return pts.shape[0] * reps / dt


def inputs(k, rng, n):
    uniform = rng.random((n, k))
    grid = 0.5 + rng.integers(0, 13, (n, k)) * 2.0 ** -43
    circle = [(x, y) for x in range(-18, 19) for y in range(-18, 19) if x * x + y * y == 325]
    cocirc = np.array([[v for j in rng.choice(len(circle), k // 2, replace=False)
                        for v in circle[j]] for _ in range(n)], dtype=float)
    t = rng.uniform(-1, 1, (n, k // 2))
    tails = np.empty((n, k))
    tails[:, 0::2] = 0.1 + t
    tails[:, 1::2] = 0.3 + 0.7 * t if k == 6 else np.sqrt(1.0 - t * t) + 0.1
    mixed = rng.random((n, k))
    mixed[:, 0] = 1e-300
    return {"uniform": uniform, "grid 2^-43": grid, "cocircular int": cocirc,
            "inexact diffs": tails, "bignum (1e-300 & 1)": mixed}


def degenerate_inputs(rng, n):
    """(label, (n, 8) array) for the inputs of the Delaunay kernel's exact path."""
    i = rng.integers(0, 1000, n).astype(float)
    j = rng.integers(0, 1000, n).astype(float)
    cells = np.column_stack([i, j, i + 1, j, i + 1, j + 1, i, j + 1])
    # the same cells with the fourth point moved to a neighbour: nonzero, tiny determinants
    near = cells.copy()
    near[:, 6] += rng.integers(-1, 2, n)
    near[:, 7] += rng.integers(0, 2, n)
    k = rng.integers(0, 10 ** 6, n)
    t = (2.0 * np.pi / 10 ** 6) * (k[:, None] + np.arange(4)[None, :])
    circle = np.empty((n, 8))
    circle[:, 0::2] = np.cos(t)
    circle[:, 1::2] = np.sin(t)
    th = rng.uniform(0, 2 * np.pi, (n, 4))
    r = 10.0 ** rng.uniform(-3, 3, (n, 1))
    c = rng.uniform(-10, 10, (n, 2))
    noisy = np.empty((n, 8))
    noisy[:, 0::2] = c[:, :1] + r * np.cos(th)
    noisy[:, 1::2] = c[:, 1:] + r * np.sin(th)
    noisy[:, 0::2] = np.nextafter(noisy[:, 0::2], np.where(rng.random((n, 4)) < 0.5, -1, 1) * np.inf)
    return [("grid cells (zeros)", cells), ("grid near-cells", near),
            ("rounded circle 1e6", circle), ("random near-degenerate", noisy)]


def degenerate(n=200_000):
    rng = np.random.default_rng(1)
    for label, pts in degenerate_inputs(rng, n):
        for f in (incircle_exact, incircle, incircle_perturbed):
            print(f"{f.__name__:18s} {label:24s} {rate(f, pts) / 1e6:9.3f} M calls/s")
        print(f"{'orient2d_exact':18s} {label:24s} {rate(orient2d_exact, pts[:, :6]) / 1e6:9.3f}"
              " M calls/s")
        print()


def main():
    rng = np.random.default_rng(0)
    n = 200_000
    rows = [("orient2d", 6, [orient2d_fast, orient2d_filtered, orient2d, orient2d_exact]),
            ("incircle", 8, [incircle_fast, incircle_filtered, incircle, incircle_exact]),
            ("orient3d", 12, [orient3d_filtered, orient3d_exact])]
    for name, k, funcs in rows:
        data = inputs(k, rng, n)
        for label, pts in data.items():
            m = n if "bignum" not in label else 5000
            for f in funcs:
                if "fast" in f.__name__ or "filtered" in f.__name__:
                    if label not in ("uniform", "grid 2^-43"):
                        continue
                print(f"{f.__name__:18s} {label:22s} {rate(f, pts[:m]) / 1e6:9.3f} M calls/s")
        print()


if __name__ == "__main__":
    if sys.argv[1:] == ["degenerate"]:
        degenerate()
    else:
        main()
