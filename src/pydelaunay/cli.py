"""The ``pydelaunay`` command line: a thin layer over the public API."""
import argparse
import json
import pathlib
import sys
import time

EPILOG = """\
examples:
  pydelaunay triangulate examples/spiral.node -o out/spiral --check
      triangulate, verify with exact predicates, write out/spiral.{node,ele,neigh}
  pydelaunay triangulate points.npy --plot mesh.svg
      write an SVG drawing (no matplotlib needed; .png needs pydelaunay[plot])
  pydelaunay triangulate points.csv --edges -o mesh --json
      also write mesh.edge; print a machine-readable summary

input formats: .node (Triangle), .npy, .csv, whitespace-separated text (x y per line)
exit codes: 0 success, 1 check failed, 2 bad input or usage
"""

PROGRESS_POINTS = 100_000   # above this many points, report each stage's time


class _Reporter:
    def __init__(self, quiet, always):
        self.quiet = quiet
        self.always = always
        self.t0 = time.perf_counter()

    def step(self, what):
        if self.always and not self.quiet:
            dt = time.perf_counter() - self.t0
            print(f"[{dt:7.2f} s] {what}", file=sys.stderr, flush=True)


def _output_prefix(out):
    p = pathlib.Path(out)
    if p.suffix in (".node", ".ele", ".neigh", ".edge"):
        p = p.with_suffix("")
    return p


def _triangulate(args):
    from . import delaunay
    from .io import read_points, write_edge, write_ele, write_neigh, write_node
    t_start = time.perf_counter()
    points = read_points(args.input)
    rep = _Reporter(args.quiet, points.shape[0] >= PROGRESS_POINTS)
    rep.step(f"read {points.shape[0]:,} points from {args.input}")
    tri = delaunay(points)
    rep.step(f"triangulated: {tri.triangles.shape[0]:,} triangles")
    summary = {
        "input": str(args.input), "points": int(points.shape[0]),
        "vertices": int(points.shape[0] - tri.duplicates.size),
        "duplicates": int(tri.duplicates.size), "triangles": int(tri.triangles.shape[0]),
        "hull": int(tri.hull.size), "dimension": tri.dimension, "stats": tri.stats,
    }
    status = 0
    if args.check:
        from .mesh.validate import CheckError
        try:
            tri.check()
            summary["check"] = "passed"
        except CheckError as exc:
            summary["check"] = str(exc)
            status = 1
        rep.step(f"check {summary['check']}")
    written = []
    if args.output:
        prefix = _output_prefix(args.output)
        prefix.parent.mkdir(parents=True, exist_ok=True)
        base = 1 if args.one_based else 0
        files = [(".node", lambda f: write_node(f, points, first_index=base))]
        if tri.dimension == 2:
            files += [(".ele", lambda f: write_ele(f, tri.triangles, first_index=base)),
                      (".neigh", lambda f: write_neigh(f, tri.neighbors, first_index=base))]
        if args.edges or tri.dimension == 1:
            files.append((".edge", lambda f: write_edge(f, tri.edges, first_index=base)))
        for suffix, write in files:
            path = prefix.with_name(prefix.name + suffix)
            write(path)
            written.append(str(path))
        rep.step("wrote " + ", ".join(written))
    if args.plot:
        plot_path = pathlib.Path(args.plot)
        if plot_path.suffix.lower() == ".svg":
            tri.to_svg(plot_path)
        else:
            from .plot import save_plot
            save_plot(tri, plot_path)
        written.append(str(plot_path))
        rep.step(f"plotted {plot_path}")
    summary["written"] = written
    summary["seconds"] = round(time.perf_counter() - t_start, 4)
    if args.json:
        print(json.dumps(summary, indent=2))
    elif not args.quiet:
        line = (f"{summary['vertices']:,} vertices, {summary['triangles']:,} triangles, "
                f"hull {summary['hull']}, dimension {tri.dimension}")
        if summary["duplicates"]:
            line += f"; {summary['duplicates']} duplicate points merged"
        if args.check:
            line += f"; check {summary['check']}"
        print(line)
        for w in written:
            print(f"wrote {w}")
    return status


def build_parser():
    parser = argparse.ArgumentParser(
        prog="pydelaunay", description="Exact 2D Delaunay triangulation.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    parser.add_argument("--debug", action="store_true",
                        help="show tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command")
    tp = sub.add_parser("triangulate", help="Delaunay triangulation of a point file",
                        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    tp.add_argument("input", help="point file: .node, .npy, .csv or whitespace text")
    tp.add_argument("-o", "--output", help="output prefix: writes PREFIX.node/.ele/.neigh")
    tp.add_argument("--edges", action="store_true", help="also write PREFIX.edge")
    tp.add_argument("--one-based", action="store_true",
                    help="number vertices and triangles from 1 in the output files")
    tp.add_argument("--check", action="store_true",
                    help="verify the result with exact predicates (exit 1 if it fails)")
    tp.add_argument("--plot", metavar="FILE",
                    help="draw the triangulation: .svg (built in) or .png/.pdf (matplotlib)")
    tp.add_argument("--json", action="store_true", help="print a JSON summary")
    tp.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    tp.set_defaults(run=_triangulate)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.version:
        from . import __version__
        print(f"pydelaunay {__version__}")
        return 0
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return args.run(args)
    except (ValueError, OSError, ImportError) as exc:
        if args.debug:
            raise
        print(f"pydelaunay: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
