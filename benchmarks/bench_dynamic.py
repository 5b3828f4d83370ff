"""Dynamic triangulations: ``Triangulation.insert`` / ``remove`` against rebuilding (issue 3).

For n uniform points (default 1e6) every repeat, in one process:

* ``rebuild``: ``pydelaunay.delaunay`` of the n points;
* ``insert (first)``: ``insert`` of n/100 new uniform points into that fresh triangulation,
  which first makes its internal arrays from the public ones (one linear pass);
* ``insert``: ``insert`` of n/100 more points into the same triangulation (arrays kept);
* ``remove``: ``remove`` of n/100 random vertices of it (arrays kept);
* ``remove (first)``: ``remove`` of n/100 random vertices from a fresh triangulation.

Medians of ``--repeat`` runs after a warm-up on a small input (JIT compiled, results checked
against ``delaunay`` of the same points); the ratios are against the rebuild's median of the
same run. The issue's targets: insert <= 5 %, remove <= 10 % of the rebuild.

    python benchmarks/bench_dynamic.py --n 1e6 --repeat 5 [--check]
"""
import argparse
import statistics
import time

import numpy as np

import pydelaunay


def _triangle_set(tri):
    p = tri.points
    return {tuple(sorted(map(tuple, p[t]))) for t in tri.triangles.tolist()}


def warm_up():
    """Compile every kernel and check the results once on a small input."""
    rng = np.random.default_rng(1)
    tri = pydelaunay.delaunay(rng.random((2000, 2)))
    tri.insert(rng.random((200, 2)))
    tri.remove(rng.choice(tri.points.shape[0], 200, replace=False))
    tri.check()
    if _triangle_set(tri) != _triangle_set(pydelaunay.delaunay(tri.points)):
        raise SystemExit("warm-up: insert/remove differ from a rebuild")


def timed(f, *args):
    t0 = time.perf_counter()
    out = f(*args)
    return time.perf_counter() - t0, out


def one_run(base, k, rng):
    times = {}
    times["rebuild"], tri = timed(pydelaunay.delaunay, base)
    times["insert (first)"], _ = timed(tri.insert, rng.random((k, 2)))
    times["insert"], _ = timed(tri.insert, rng.random((k, 2)))
    victims = rng.choice(tri.points.shape[0], k, replace=False)
    times["remove"], _ = timed(tri.remove, victims)
    fresh = pydelaunay.delaunay(base)
    victims = rng.choice(base.shape[0], k, replace=False)
    times["remove (first)"], _ = timed(fresh.remove, victims)
    return times, tri


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=float, default=1e6, help="points (default 1e6)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--fraction", type=float, default=0.01,
                    help="share of points inserted / removed (default 0.01)")
    ap.add_argument("--check", action="store_true",
                    help="check() the last result and compare it with a rebuild")
    args = ap.parse_args(argv)
    n = int(args.n)
    k = max(1, int(round(n * args.fraction)))
    t0 = time.perf_counter()
    warm_up()
    print(f"warm-up (JIT and small check): {time.perf_counter() - t0:.1f} s")
    base = np.random.default_rng(0).random((n, 2))
    rng = np.random.default_rng(7)
    runs = []
    tri = None
    for _ in range(args.repeat):
        times, tri = one_run(base, k, rng)
        runs.append(times)
    med = {name: statistics.median(r[name] for r in runs) for name in runs[0]}
    print(f"n = {n:,}, k = {k:,} ({args.fraction:.0%}), medians of {args.repeat} runs; "
          f"rebuild = delaunay(points), which ran {tri.algorithm!r}")
    print("| operation | median | / rebuild |")
    print("|---|---:|---:|")
    for name, value in med.items():
        print(f"| {name} | {value * 1e3:.1f} ms | {value / med['rebuild']:.3f} |")
    if args.check:
        tri.check()
        same = _triangle_set(tri) == _triangle_set(pydelaunay.delaunay(tri.points))
        print("check passed; equal to a rebuild:", same)
    return med


if __name__ == "__main__":
    main()
