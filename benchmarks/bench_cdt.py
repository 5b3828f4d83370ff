"""Constrained Delaunay triangulation: pydelaunay.triangulate against Triangle's -p.

Inputs (made here, seeded):

* ``star``: a star-shaped polygon of n vertices, r = 1 + 0.25 sin(5 theta) plus radial noise
  of a few point spacings (a digitised outline); Triangle ``-p`` (outside eaten).
* ``spiky``: the same with radial noise 0.3 (every edge a long spike crossing many
  triangles of the vertices' Delaunay triangulation); Triangle ``-p``.
* ``segments``: n uniform points and n/10 non-crossing segments (random edges of the
  Delaunay triangulation of the first n/5 points); kept convex hull, Triangle ``-pc``.

Each case runs ``--repeat`` times interleaved with the peer in one process after a warm-up;
the table gives medians and the ratio ours / Triangle. Every result is checked once
(``Mesh.check()``, triangle counts equal to Triangle's) before timing. From
``constrain.cdt.PARALLEL_MIN`` points the vertices are triangulated on two threads;
``--one-thread`` adds a column with the one-thread (incremental) build, timed in the same
interleaved rounds. The load average is printed before and after (the machine is shared:
two threads only help when two cores are free).

``--phases`` then profiles one more run of each case: wall and this thread's CPU time of
the vertices' triangulation, the segment insertion, the carving (the outside, holes,
regions: ``CARVING``), the extraction of the public arrays (``EXTRACTION``, two-threaded
from ``constrain.extract.PARALLEL_MIN`` slots) and the rest, and for the two-threaded build
the critical path (per step the longer of the two threads' CPU times, plus the serial
part), which is what two free cores would give.

    python benchmarks/bench_cdt.py --sizes 1e5 1e6 --repeat 5 [--one-thread] [--phases]
"""
import argparse
import os
import statistics
import time

import numpy as np

import pydelaunay
from pydelaunay.build import parallel
from pydelaunay.constrain import cdt, regions
from pydelaunay.triangulation import mesh as mesh_module


def star(n, seed=0, noise=None):
    rng = np.random.default_rng(seed)
    theta = np.sort(rng.random(n)) * 2 * np.pi
    if noise is None:
        noise = 4 * 2 * np.pi / n
    r = 1 + 0.25 * np.sin(5 * theta) + noise * rng.random(n)
    v = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
    i = np.arange(n)
    return v, np.column_stack([i, (i + 1) % n]), False


def segment_set(n, seed=0):
    rng = np.random.default_rng(seed)
    pts = rng.random((n, 2))
    sub = pydelaunay.delaunay(pts[: max(n // 5, 3)])
    k = min(n // 10, sub.edges.shape[0])
    edges = sub.edges[rng.choice(sub.edges.shape[0], k, replace=False)]
    return pts, edges, True


CASES = {
    "star": lambda n, seed: star(n, seed),
    "spiky": lambda n, seed: star(n, seed, noise=0.3),
    "segments": segment_set,
}


def run_ours(v, s, hull):
    return pydelaunay.triangulate(v, s, convex_hull=hull)


def run_triangle(v, s, hull):
    import triangle
    return triangle.triangulate({"vertices": v, "segments": s}, "pcQ" if hull else "pQ")


def run_one_thread(v, s, hull):
    old = cdt.WORKERS
    cdt.WORKERS = 1
    try:
        return run_ours(v, s, hull)
    finally:
        cdt.WORKERS = old


# the kernels timed as "carving" (the outside, even-odd, holes, regions) and "extraction" (the
# public arrays: numbering, filling, the hull); the CPU column counts this thread only
CARVING = ("flood", "flood_outside", "label_components", "component_edges", "first_ghost")
EXTRACTION = ("number_kept", "fill_kept_parts", "hull_loop")


def load():
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def phases(v, s, hull):
    """Wall and CPU seconds of the phases of one ``run_ours`` (see the module header)."""
    wall, cpu, steps = {}, {}, []
    real_run = parallel._run

    def run(pool, tasks):
        spent = [0.0] * len(tasks)

        def timed(i, task):
            def call():
                c0 = time.thread_time()
                out = task()
                spent[i] = time.thread_time() - c0
                return out
            return call
        out = real_run(pool, [timed(i, task) for i, task in enumerate(tasks)])
        steps.append(spent)
        return out

    def wrap(module, name, label):
        real = getattr(module, name)

        def call(*a, **k):
            w0, c0 = time.perf_counter(), time.thread_time()
            out = real(*a, **k)
            wall[label] = wall.get(label, 0.0) + time.perf_counter() - w0
            cpu[label] = cpu.get(label, 0.0) + time.thread_time() - c0
            return out
        return real, call

    targets = [(mesh_module, "triangulate_vertices", "vertices"),
               (mesh_module, "insert", "segments")]
    targets += [(regions, name, "carving") for name in CARVING]
    targets += [(regions, name, "extraction") for name in EXTRACTION]
    saved = []
    try:
        parallel._run = run
        for module, name, label in targets:
            real, call = wrap(module, name, label)
            saved.append((module, name, real))
            setattr(module, name, call)
        w0, c0 = time.perf_counter(), time.thread_time()
        run_ours(v, s, hull)
        total_w, total_c = time.perf_counter() - w0, time.thread_time() - c0
    finally:
        parallel._run = real_run
        for module, name, real in saved:
            setattr(module, name, real)
    text = "  phases (wall / CPU s):"
    for label in ("vertices", "segments", "carving", "extraction"):
        text += f" {label} {wall.get(label, 0.0):.3f} / {cpu.get(label, 0.0):.3f},"
    text += (f" rest {total_w - sum(wall.values()):.3f} / {total_c - sum(cpu.values()):.3f},"
             f" total {total_w:.3f} / {total_c:.3f}")
    if steps:
        # this thread's CPU outside the threaded steps, plus the longer task of each step
        serial = cpu["vertices"] - sum(t[0] for t in steps)
        path = serial + sum(max(t) for t in steps)
        text += (f"; two-threaded build: critical path {path:.3f} s (serial {serial:.3f}, "
                 f"steps " + ", ".join("/".join(f"{x:.3f}" for x in t) for t in steps) + ")")
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", nargs="+", type=lambda t: int(float(t)), default=[100000])
    p.add_argument("--cases", nargs="+", choices=sorted(CASES), default=sorted(CASES))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--markdown", metavar="PATH", help="also write the table as markdown")
    p.add_argument("--one-thread", action="store_true",
                   help="also time the one-thread (incremental) build of the vertices")
    p.add_argument("--phases", action="store_true", help="profile one run of each case")
    args = p.parse_args()
    print(load(), flush=True)
    warm = star(2000)
    run_ours(*warm)
    run_ours(*star(max(cdt.PARALLEL_MIN, 4) + 1000))
    rows = []
    for n in args.sizes:
        for case in args.cases:
            v, s, hull = CASES[case](n, args.seed)
            mesh = run_ours(v, s, hull).check()
            ref = run_triangle(v, s, hull)
            if mesh.triangles.shape[0] != ref["triangles"].shape[0]:
                print(f"warning: {case} {n}: {mesh.triangles.shape[0]} triangles, Triangle "
                      f"{ref['triangles'].shape[0]}")
            ours, theirs, single = [], [], []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                run_ours(v, s, hull)
                t1 = time.perf_counter()
                run_triangle(v, s, hull)
                t2 = time.perf_counter()
                ours.append(t1 - t0)
                theirs.append(t2 - t1)
                if args.one_thread:
                    t0 = time.perf_counter()
                    run_one_thread(v, s, hull)
                    single.append(time.perf_counter() - t0)
            a, b = statistics.median(ours), statistics.median(theirs)
            c = statistics.median(single) if single else None
            rows.append((case, n, s.shape[0], mesh.triangles.shape[0], a, b, a / b, c))
            extra = f"  one thread {c:7.3f} s ({c / b:4.2f})" if c is not None else ""
            print(f"{case:9s} n={n:>9,d} segs={s.shape[0]:>9,d} triangles="
                  f"{mesh.triangles.shape[0]:>9,d}  pydelaunay {a:7.3f} s  Triangle "
                  f"{b:7.3f} s  ratio {a / b:5.2f}{extra}", flush=True)
            if args.phases:
                print(phases(v, s, hull), flush=True)
    print(load(), flush=True)
    if args.markdown:
        with open(args.markdown, "w") as f:
            one = args.one_thread
            f.write("| input | vertices | segments | triangles | pydelaunay | Triangle -p | "
                    "ratio |" + (" one thread | ratio |" if one else "") +
                    "\n|---|---:|---:|---:|---:|---:|---:|" + ("---:|---:|" if one else "") +
                    "\n")
            for case, n, k, m, a, b, r, c in rows:
                f.write(f"| {case} | {n:,} | {k:,} | {m:,} | {a:.3f} s | {b:.3f} s | "
                        f"{r:.2f} |" + (f" {c:.3f} s | {c / b:.2f} |" if one else "") + "\n")


if __name__ == "__main__":
    main()
