"""Delaunay refinement against Triangle's -q/-a on the same domains, in one run.

Cases (issue 5's benchmark): ``square`` the unit square with ``min_angle=30`` and
``max_area=A`` (Triangle ``pq30aA``); ``wedge`` a 1 degree wedge closed by an arc-like polygon
(small input angle: it must terminate); ``plate`` the bundled examples/plate.poly (two holes,
two regions); ``screw`` the reference screw seat (../shared/data/screw.poly) with
``size=3, grading=1.5``, and the plate graded (its holes, no regions, ``size=0.5,
grading=1.3``: holes and a graded size field). Triangle has no size field or grading; for those two rows it runs the job the way
a Triangle user would (``run_triangle_sized``): ``pq30``, then rounds of ``-r`` with a bound
per triangle (its ``.area`` file) from the same graded field on its own mesh, until no
triangle is larger than the equilateral triangle of its size. Prints our time, Triangle's, the ratio, both triangle
counts and the triangles kept for small input angles (``check()`` verifies every result),
and with ``--insertions`` the triangle counts of every insertion strategy.

    python benchmarks/bench_refine.py --areas 1e-4 1e-5 1e-6 --repeat 3
    python benchmarks/bench_refine.py --areas 1e-4 --insertions --counters
    python benchmarks/bench_refine.py --areas 1e-5 1e-6 --one-thread
    python benchmarks/bench_refine.py --only graded wedge --repeat 5

A case of fewer than 1000 triangles (the wedge without an area bound: the fixed cost of a
call) is timed 100 times as often.
"""
import argparse
import math
import pathlib
import statistics
import time

import numpy as np

import pydelaunay
from pydelaunay.io import read_poly

ROOT = pathlib.Path(__file__).resolve().parent.parent


def square():
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    return dict(vertices=v, segments=np.array([[0, 1], [1, 2], [2, 3], [3, 0]]))


def wedge(deg=1.0):
    a = math.radians(deg)
    v = np.array([[0, 0], [1, 0], [math.cos(a), math.sin(a)], [-0.5, 0.5]])
    return dict(vertices=v, segments=np.array([[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]]))


def comb(teeth=8, slot=0.01, depth=0.4):
    """A 1 x 0.5 rectangle with ``teeth`` thin slots cut down from its top edge."""
    pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 0.5)]
    pitch = 1.0 / (teeth + 1)
    for k in range(teeth, 0, -1):
        x = k * pitch
        pts += [(x + slot / 2, 0.5), (x + slot / 2, 0.5 - depth), (x - slot / 2, 0.5 - depth),
                (x - slot / 2, 0.5)]
    pts.append((0.0, 0.5))
    v = np.array(pts)
    n = len(v)
    return dict(vertices=v, segments=np.array([[i, (i + 1) % n] for i in range(n)]))


def plate():
    p = read_poly(ROOT / "examples" / "plate.poly")
    d = dict(vertices=p.vertices, segments=p.segments, holes=p.holes)
    if p.regions is not None and len(p.regions):
        d["regions"] = p.regions
    return d


def screw():
    path = ROOT.parent / "shared" / "data" / "screw.poly"
    if not path.exists():
        return None
    p = read_poly(path)
    d = dict(vertices=p.vertices, segments=p.segments, holes=p.holes)
    d["size"], d["grading"] = 3.0, 1.5
    return d


def run_ours(d, angle, area, insertion="offcenter", workers=None):
    return pydelaunay.triangulate(d["vertices"], d["segments"], holes=d.get("holes"),
                                  regions=d.get("regions"), min_angle=angle, max_area=area,
                                  size=d.get("size"), grading=d.get("grading"),
                                  insertion=insertion, workers=workers)


def run_triangle(d, angle, area):
    import triangle
    if d.get("size") is not None or d.get("grading") is not None:
        return run_triangle_sized(d, angle, area)
    opts = f"pq{angle}" + (f"a{area:.10f}".rstrip("0") if area else "") + "Q"
    return triangle.triangulate(_triangle_input(d), opts)


def _triangle_input(d):
    keys = ("vertices", "segments", "holes", "regions")
    return {k: d[k] for k in keys if d.get(k) is not None and len(d[k])}


def run_triangle_sized(d, angle, area, rounds=40):
    """Triangle on a size-field job (a constant ``size`` and ``grading``), as a user of
    Triangle would run it: the domain's triangulation (``p``) for each input vertex's
    shortest edge (the feature size grading starts from), ``pq<angle>``, then rounds of
    ``rpq<angle>a`` with a bound per triangle (Triangle's ``.area`` file,
    ``triangle_max_area``) wherever a triangle is larger than the equilateral triangle of the
    graded size at its centroid (the mean of its corners'), until none is: the criterion our
    refinement meets and ``Mesh.check()`` verifies. The graded sizes are Dijkstra's on the
    mesh edges, our compiled ``refine.size.graded_sizes`` (the fastest we have; the time is
    Triangle's job's)."""
    import triangle
    from pydelaunay.refine.size import EQUILATERAL, graded_sizes, triangle_adjacency
    size = float(d["size"]) if d.get("size") is not None else math.inf
    slope = d["grading"] - 1.0 if d.get("grading") is not None else None
    inp = _triangle_input(d)
    opts = f"pq{angle}" + (f"a{area:.10f}".rstrip("0") if area else "")
    nin = len(d["vertices"])
    features = np.full(nin, math.inf)
    if slope is not None:
        t = triangle.triangulate(inp, "pQ")
        xy, tri = t["vertices"], t["triangles"]
        for k in range(3):
            a, b = tri[:, k], tri[:, (k + 1) % 3]
            length = np.hypot(*(xy[a] - xy[b]).T)
            np.minimum.at(features, a, length)
            np.minimum.at(features, b, length)
    t = triangle.triangulate(inp, opts + "Q")
    for _ in range(rounds):
        xy, tri = t["vertices"], t["triangles"]
        h = np.full(len(xy), size)
        if slope is not None:
            h[:nin] = np.fmin(features, size)
            offsets, targets = triangle_adjacency(len(xy), tri)
            h = graded_sizes(xy, offsets, targets, h, slope)
        want = EQUILATERAL * h[tri].mean(axis=1) ** 2
        p = xy[tri]
        areas = 0.5 * ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) -
                       (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
        big = areas > want
        if not big.any():
            break
        t["triangle_max_area"] = np.where(big, want, -1.0)
        t = triangle.triangulate(t, "r" + opts + "aQ")
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--areas", nargs="+", type=float, default=[1e-4, 1e-5])
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--insertion", default="offcenter",
                    choices=("offcenter", "circumcenter", "centroid", "grid"))
    ap.add_argument("--insertions", action="store_true",
                    help="also print every insertion strategy's triangle count")
    ap.add_argument("--counters", action="store_true",
                    help="also print the refinement's counters per case (queue pops, stale "
                         "entries, insertions, cavities that needed flips)")
    ap.add_argument("--one-thread", action="store_true",
                    help="also time workers=1 in the same rounds (the default uses every core; "
                         "a large job refines two parts at once) and check it gives the same mesh")
    ap.add_argument("--only", nargs="+", metavar="WORD",
                    help="only the cases whose name contains one of these words "
                         "(for example: --only graded wedge)")
    args = ap.parse_args()
    for how in ("offcenter", "circumcenter", "grid"):
        run_ours(square(), 20, 0.1, how)              # compile (each insertion's kernels)
    # and the paths of large jobs (the two-threaded vertex build a lattice of 50,000 seeds
    # takes, the refinement in parts)
    run_ours(square(), 20, 1e-5, "grid")
    run_ours(square(), 20, 2e-6)
    cases = [(f"square a{a:g}", square(), a) for a in args.areas]
    cases += [("wedge 1deg", wedge(1.0), None), ("wedge 1deg a1e-5", wedge(1.0), 1e-5),
              ("comb a1e-5", comb(), 1e-5), ("plate", plate(), 1e-3)]
    if screw() is not None:
        cases.append(("screw graded", screw(), None))
    graded = {k: v for k, v in plate().items() if k != "regions"}
    cases.append(("plate graded", dict(graded, size=0.5, grading=1.3), None))
    if args.only:
        cases = [c for c in cases if any(w in c[0] for w in args.only)]
    for name, d, area in cases:
        mesh = run_ours(d, args.angle, area, args.insertion).check()
        ref = run_triangle(d, args.angle, area)
        ours, theirs, single = [], [], []
        # a call of a millisecond or less is timed many times (its fixed cost is the point)
        small = mesh.triangles.shape[0] < 1000
        for _ in range(args.repeat * (100 if small else 1)):
            t0 = time.perf_counter()
            run_ours(d, args.angle, area, args.insertion)
            t1 = time.perf_counter()
            run_triangle(d, args.angle, area)
            t2 = time.perf_counter()
            ours.append(t1 - t0)
            theirs.append(t2 - t1)
            if args.one_thread:
                t0 = time.perf_counter()
                one = run_ours(d, args.angle, area, args.insertion, workers=1)
                single.append(time.perf_counter() - t0)
                if not (np.array_equal(one.triangles, mesh.triangles)
                        and np.array_equal(one.points, mesh.points)):
                    raise SystemExit(f"{name}: workers=1 gave another mesh")
        a, b = statistics.median(ours), statistics.median(theirs)
        print(f"{name:14s} pydelaunay {mesh.triangles.shape[0]:>10,d} triangles {a:9.4f} s   "
              f"Triangle {ref['triangles'].shape[0]:>10,d} triangles {b:9.4f} s   "
              f"ratio {a / b:5.2f}   small-angle triangles kept "
              f"{mesh.stats['refine_small_input_angles']:,}", flush=True)
        if single:
            c = statistics.median(single)
            print(f"{'':14s} workers=1 {c:9.4f} s (ratio {c / b:5.2f}; the default "
                  f"{c / a:4.2f}x faster; {mesh.stats['refine_parts']} rounds in parts, "
                  f"{mesh.stats['refine_parts_deferred']:,} insertions deferred; the same mesh)", flush=True)
        if args.counters:
            st = mesh.stats
            inserted = st["refine_circumcenters"]
            print(f"{'':14s} counters: {inserted:,} insertions, {st['refine_queue_pops']:,} "
                  f"queue pops ({st['refine_stale_entries']:,} stale, "
                  f"{st['refine_stale_entries'] / max(st['refine_queue_pops'], 1):.0%}), "
                  f"{st['refine_encroaching_centers']:,} encroaching centres, "
                  f"{st.get('conforming_splits', 0):,} subsegment splits, "
                  f"{st['refine_flip_insertions']:,} insertions by flips, "
                  f"{mesh.triangles.shape[0] / max(inserted, 1):.2f} triangles per insertion",
                  flush=True)
        if args.insertions:
            counts = {}
            for how in ("offcenter", "circumcenter", "grid"):
                if how == "grid" and area is None and not isinstance(d.get("size"), float):
                            continue        # the lattice needs an area bound or a constant size
                t0 = time.perf_counter()
                m = run_ours(d, args.angle, area, how)
                elapsed = time.perf_counter() - t0
                m.check()
                counts[how] = (m.triangles.shape[0], elapsed)
            print(f"{'':14s} triangles: " + ", ".join(
                f"{k} {v:,} ({t:.3f} s, {t / b:.2f}x Triangle)" for k, (v, t) in counts.items()),
                flush=True)


if __name__ == "__main__":
    main()
