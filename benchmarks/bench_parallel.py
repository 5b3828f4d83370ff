#!/usr/bin/env python
"""Both cores: ``delaunay(points, workers=2)`` against one worker and Triangle (issue 3, item 5).

For each n (default 1e5 and 1e6) of one input kind (default uniform), in one process, every
repeat runs, interleaved:

* ``workers=1``: ``delaunay(pts, algorithm="divide-conquer", workers=1)``;
* ``workers=2``: the same on two threads (same arrays: checked once per n);
* ``default``: ``delaunay(pts)`` (all cores; the parallel divide and conquer from 50,000 points);
* ``incremental``: ``delaunay(pts, algorithm="incremental")``, one thread;
* ``triangle``: ``triangle.triangulate({"vertices": pts}, "Q")`` (Shewchuk's divide and
  conquer), when the ``triangle`` package is installed.

Medians of ``--repeat`` rounds after a warm-up (JIT compiled; each round in its own random
order, seeded, so that no row always follows the same one) and ratios from the same run: the
speedup workers=1 / workers=2 (issue: >= 1.6 at 1e6; also the median of each round's own
ratio, which a slow spell of the machine spanning a round does not move) and workers=2 /
Triangle (issue: <= 0.25).
The CPU column is the median process CPU time (all threads) of the same calls: on a loaded
machine a CPU time near the wall time for workers=2 means the two threads did not get two
cores. ``--phases`` prints the time of each step of the two-threaded build once per n.

    python benchmarks/bench_parallel.py [--sizes 1e5 1e6] [--kind uniform] [--repeat 5] [--phases]
"""
import argparse
import gc
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import inputs  # noqa: E402
import pydelaunay  # noqa: E402
from pydelaunay.build import parallel  # noqa: E402
from pydelaunay.triangulation.points import as_points  # noqa: E402

try:
    import triangle
except ImportError:  # optional peer
    triangle = None


def implementations():
    impls = {
        "workers=1": lambda p: pydelaunay.delaunay(p, algorithm="divide-conquer", workers=1),
        "workers=2": lambda p: pydelaunay.delaunay(p, algorithm="divide-conquer", workers=2),
        "default": lambda p: pydelaunay.delaunay(p),
        "incremental": lambda p: pydelaunay.delaunay(p, algorithm="incremental"),
    }
    if triangle is not None:
        impls["triangle"] = lambda p: triangle.triangulate({"vertices": p}, "Q")
    return impls


def same_arrays(pts):
    one = pydelaunay.delaunay(pts, algorithm="divide-conquer", workers=1)
    two = pydelaunay.delaunay(pts, algorithm="divide-conquer", workers=2)
    return all(np.array_equal(getattr(one, a), getattr(two, a))
               for a in ("triangles", "neighbors", "hull", "vertex_map"))


def phases(pts):
    """Seconds spent in each step of one two-threaded build (kernels wrapped by timers;
    the two sides' steps overlap, so they add up to more than the wall time)."""
    spent = {}
    names = {"_bounds_part": "bounds+magnitudes (2 halves)", "_keys_part": "keys (2 halves)",
             "side_ordinary": "sort+dedup+build (2 sides)", "side_any": "sort+dedup+build (2 sides)",
             "_number_part": "extract: number (2 halves)", "_link_part": "extract: link (2 halves)"}
    saved = {name: getattr(parallel, name) for name in names}

    def timed(label, fn):
        def call(*args):
            t = time.perf_counter()
            out = fn(*args)
            spent[label] = spent.get(label, 0.0) + time.perf_counter() - t
            return out
        return call

    saved_merge = parallel.dc.merge_ordinary
    try:
        for name, label in names.items():
            setattr(parallel, name, timed(label, saved[name]))
        parallel.dc.merge_ordinary = timed("merge", saved_merge)
        t = time.perf_counter()
        pydelaunay.delaunay(pts, algorithm="divide-conquer", workers=2)
        spent["total (wall)"] = time.perf_counter() - t
    finally:
        for name in names:
            setattr(parallel, name, saved[name])
        parallel.dc.merge_ordinary = saved_merge
    return spent


def bench(kind, n, repeat, impls):
    pts = as_points(inputs.make(kind, n))
    wall = {name: [] for name in impls}
    cpu = {name: [] for name in impls}
    shuffle = np.random.default_rng(7)
    for _ in range(repeat):
        # each round in its own order, so that no row always follows the same one (in a fixed
        # order, workers=2, timed right after workers=1, was slower than default in every run,
        # though both run the same code)
        for name in shuffle.permutation(list(impls)):
            fn = impls[name]
            gc.collect()
            c = time.process_time()
            t = time.perf_counter()
            out = fn(pts)
            wall[name].append(time.perf_counter() - t)
            cpu[name].append(time.process_time() - c)
            del out
    # the ratio within each round (the calls of a round run seconds apart, so a slow spell of
    # the machine that spans a round cancels out), its median over the rounds
    rounds = statistics.median(a / b for a, b in zip(wall["workers=1"], wall["workers=2"]))
    return pts, ({k: statistics.median(v) for k, v in wall.items()},
                 {k: statistics.median(v) for k, v in cpu.items()}, rounds)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", nargs="+", type=float, default=[1e5, 1e6], metavar="N")
    p.add_argument("--kind", default="uniform", choices=inputs.KINDS)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--phases", action="store_true", help="time each step once per n")
    args = p.parse_args(argv)
    impls = implementations()
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()}")
    warm = as_points(np.random.default_rng(1).random((3000, 2)))
    saved = parallel.PARALLEL_MIN
    parallel.PARALLEL_MIN = 0          # compile the two-sided kernels too
    try:
        ok = same_arrays(warm)
    finally:
        parallel.PARALLEL_MIN = saved
    for fn in impls.values():
        fn(warm)
    failed = not ok
    for n in map(int, args.sizes):
        pts, (wall, cpu, rounds) = bench(args.kind, n, args.repeat, impls)
        if not same_arrays(pts):
            print(f"n = {n}: workers=1 and workers=2 differ")
            failed = True
        print(f"\n{args.kind}, n = {n:,}, medians of {args.repeat} (seconds)")
        print(f"{'':14}{'wall':>8}{'cpu':>8}")
        for name in impls:
            print(f"{name:14}{wall[name]:8.3f}{cpu[name]:8.3f}")
        print(f"speedup workers=1 / workers=2: {wall['workers=1'] / wall['workers=2']:.2f}x "
              f"(median of the rounds' own ratios: {rounds:.2f}x)")
        if "triangle" in wall:
            for name in ("workers=2", "default", "incremental"):
                print(f"{name} / Triangle: {wall[name] / wall['triangle']:.3f}")
        if args.phases:
            for label, s in phases(pts).items():
                print(f"  phase {label:32}{s:7.3f}")
    print(f"\nload average after: {os.getloadavg()}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
