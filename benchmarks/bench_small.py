"""The fixed cost of a small call (issue 5's "wedge 1deg" row): thousands of calls of a few
microseconds to a millisecond each, ours and Triangle's interleaved batch by batch, in one run.

Cases: ``wedge`` the 1 degree wedge of ``bench_refine.py`` with ``min_angle=30`` and no area
bound (about 23 triangles; Triangle ``pq30Q``); ``cdt`` the same four vertices and five
segments without refinement (Triangle ``pQ``); ``square`` the unit square at ``min_angle=30,
max_area=0.001`` (``pq30a0.001Q``); ``delaunay`` 20 random points
(Triangle ``Q``). Prints the median over batches of the mean time per call, ours and
Triangle's, and their ratio; ``--python-driver`` also times our calls with the compiled
calls of small calls turned off (``triangulation/mesh_small.py`` for ``triangulate``,
``build/small_points.py`` for ``delaunay``), in the same rounds.

    python benchmarks/bench_small.py
    python benchmarks/bench_small.py --batches 30 --calls 500 --python-driver
"""
import argparse
import pathlib
import statistics
import sys
import time
import warnings

import numpy as np

import pydelaunay

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import bench_refine  # noqa: E402  (the wedge and the Triangle call of issue 5's benchmark)


def cases():
    d = bench_refine.wedge(1.0)
    pts = np.random.default_rng(0).random((20, 2))
    yield ("wedge 1deg q30", lambda: bench_refine.run_ours(d, 30, None),
           lambda: bench_refine.run_triangle(d, 30, None))
    yield ("wedge cdt", lambda: pydelaunay.triangulate(d["vertices"], d["segments"]),
           lambda: _triangle({"vertices": d["vertices"], "segments": d["segments"]}, "pQ"))
    sq = bench_refine.square()
    yield ("square q30 a1e-3", lambda: bench_refine.run_ours(sq, 30, 1e-3),
           lambda: bench_refine.run_triangle(sq, 30, 1e-3))
    yield ("delaunay 20", lambda: pydelaunay.delaunay(pts),
           lambda: _triangle({"vertices": pts}, "Q"))


def _triangle(d, opts):
    import triangle
    return triangle.triangulate(d, opts)


def _batch(f, calls):
    t0 = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - t0) / calls


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--batches", type=int, default=20)
    ap.add_argument("--calls", type=int, default=200, help="calls per batch")
    ap.add_argument("--python-driver", action="store_true",
                    help="also time ours without the compiled calls of small calls")
    args = ap.parse_args()
    from pydelaunay.triangulation import mesh as mesh_module
    from pydelaunay.triangulation import points as points_module
    import importlib.util
    have_triangle = importlib.util.find_spec("triangle") is not None
    if not have_triangle:
        print("(the triangle package is not installed: ours only)")
    # the wedge's one triangle near its tip is reported each call (a DomainWarning)
    warnings.simplefilter("ignore", pydelaunay.DomainWarning)
    for name, ours, theirs in cases():
        for _ in range(50):             # warm the JIT and the caches
            ours()
            if have_triangle:
                theirs()
        a, b, c = [], [], []
        for _ in range(args.batches):
            a.append(_batch(ours, args.calls))
            if have_triangle:
                b.append(_batch(theirs, args.calls))
            if args.python_driver:
                mesh_module.SMALL_CALLS = points_module.SMALL_CALLS = False
                c.append(_batch(ours, args.calls))
                mesh_module.SMALL_CALLS = points_module.SMALL_CALLS = True
        ta = statistics.median(a) * 1e6
        line = f"{name:16s} pydelaunay {ta:8.1f} us"
        if c:
            line += f"   Python driver {statistics.median(c) * 1e6:8.1f} us"
        if b:
            tb = statistics.median(b) * 1e6
            line += f"   Triangle {tb:8.1f} us   ratio {ta / tb:5.2f}"
        print(line, flush=True)


if __name__ == "__main__":
    main()
