"""``pydelaunay triangulate``: Delaunay or constrained Delaunay triangulation of a file,
written in Triangle's formats."""
import argparse
import json
import pathlib
import sys
import time
import warnings

import numpy as np

from ..triangulation import ALGORITHMS
from ._common import (_MATPLOTLIB_FORMATS, _SVG, PROGRESS_POINTS, Reporter, UsageError,
                      output_prefix, read_input)

EPILOG = """\
examples:
  pydelaunay triangulate examples/sunflower.node -o out/sunflower --check
      triangulate, verify with exact predicates, write out/sunflower.{node,ele,neigh}
      (the .node keeps the input's attributes and boundary markers)
  pydelaunay triangulate points.npy --plot mesh.svg
      write an SVG drawing (no matplotlib needed; .png/.pdf need pydelaunay[plot])
  pydelaunay triangulate points.csv -o mesh --edges --one-based --json
      also write mesh.edge, number from 1 as Triangle does, print a JSON summary
  pydelaunay triangulate examples/plate.poly -o out/plate --check
      constrained Delaunay triangulation of a planar straight-line graph (holes, regions);
      writes out/plate.{node,ele,neigh,poly}
  pydelaunay triangulate lakes.geojson -o out/lakes --check
      polygons with holes: inside is decided even-odd, no hole seeds needed

input formats: .node (Triangle), .npy, .csv, whitespace-separated text (x y per line);
  .poly (Triangle) and .geojson/.json (polygons, lines) for constrained triangulations
output: -o PREFIX writes PREFIX.node, PREFIX.ele, PREFIX.neigh (Triangle's formats), and for
  a .poly/GeoJSON input PREFIX.poly with the subsegments; for collinear input there are no
  triangles and PREFIX.edge holds the chain of segments instead
--json keys: input, points, vertices, duplicates, triangles, edges, hull, dimension,
  algorithm, stats, check (with --check), written, seconds; for .poly/GeoJSON also segments,
  subsegments, steiner, duplicate_segments, holes
exit codes: 0 success, 1 check failed, 2 bad input or usage
"""

def _check_options(args):
    """Refuse option combinations that would silently do nothing or fail late."""
    if not args.output:
        alone = [flag for flag, on in (("--edges", args.edges),
                                       ("--one-based", args.one_based)) if on]
        if alone:
            raise UsageError(f"{' and '.join(alone)} only affect{'s' if len(alone) == 1 else ''}"
                             " the output files: add -o PREFIX")
    if args.plot is not None:
        suffix = pathlib.Path(args.plot).suffix.lower()
        if suffix != _SVG and suffix not in _MATPLOTLIB_FORMATS:
            shown = f"'{suffix}'" if suffix else "no suffix"
            raise UsageError(f"--plot {args.plot}: {shown} is not a drawing format; use .svg "
                             f"(built in) or one of {', '.join(_MATPLOTLIB_FORMATS[:3])}, ... "
                             "(matplotlib)")
        if suffix != _SVG:
            from ..plot import _need_matplotlib
            _need_matplotlib()



def refinement_options(args, rep):
    """The refinement keywords only ``pydelaunay mesh`` sets (size, grading, insertion,
    max_steiner, min_size, a progress report)."""
    out = {}
    for name in ("size", "grading", "max_steiner", "min_size"):
        if getattr(args, name, None) is not None:
            out[name] = getattr(args, name)
    if getattr(args, "split_boundary", True) is False:
        out["split_boundary"] = False
    if getattr(args, "split_segments", True) is False:
        out["split_segments"] = False
    if getattr(args, "insertion", None) is not None:
        out["insertion"] = args.insertion
        out["progress"] = rep.progress
    return out


def _triangulate(args):
    from .. import delaunay
    from ..io import write_edge, write_ele, write_neigh, write_node
    _check_options(args)
    rep = Reporter(args.quiet)
    t_start = rep.t0
    prefix = None
    if args.output:
        prefix = output_prefix(args.output, args.input)
        node_out = prefix.with_name(prefix.name + ".node")
        if node_out.exists() and node_out.resolve() == pathlib.Path(args.input).resolve():
            raise UsageError(f"-o {args.output} would overwrite the input {args.input}; "
                             "choose another prefix")
    points, node = read_input(args.input)
    pslg = points is None
    if pslg:
        from .. import triangulate
        n = node.vertices.shape[0]
        rep.enabled = n >= PROGRESS_POINTS
        rep.step(f"read {n:,} vertices and {node.segments.shape[0]:,} segments from "
                 f"{args.input}")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            tri = triangulate(node, convex_hull=args.convex_hull, min_angle=args.min_angle,
                              max_area=args.max_area, workers=args.workers,
                              **refinement_options(args, rep))
        for w in caught:
            print(f"pydelaunay: warning: {w.message}", file=sys.stderr)
        points = tri.points
        rep.step(f"constrained triangulation: {tri.triangles.shape[0]:,} triangles, "
                 f"{tri.segments.shape[0]:,} subsegments")
    else:
        if args.min_angle is not None or args.max_area is not None or \
                refinement_options(args, rep):
            raise UsageError("--min-angle and --max-area refine a domain: give a .poly or "
                             "GeoJSON input")
        n = points.shape[0]
        rep.enabled = n >= PROGRESS_POINTS
        rep.step(f"read {n:,} points from {args.input}")
        tri = delaunay(points, algorithm=args.algorithm, workers=args.workers)
        rep.step(f"triangulated: {tri.triangles.shape[0]:,} triangles")
    summary = {
        "input": str(args.input), "points": int(n),
        "vertices": int(np.count_nonzero(tri.vertex_map == np.arange(tri.vertex_map.size))),
        "duplicates": int(tri.duplicates.size), "triangles": int(tri.triangles.shape[0]),
        "edges": int(tri.edges.shape[0]), "hull": int(tri.hull.size),
        "dimension": int(tri.dimension), "algorithm": tri.algorithm, "stats": tri.stats,
    }
    if pslg:
        summary.update({"segments": int(node.segments.shape[0]),
                        "subsegments": int(tri.segments.shape[0]),
                        "steiner": int(tri.steiner.size),
                        "duplicate_segments": int(tri.duplicate_segments.size),
                        "holes": int(tri.holes.shape[0])})
    status = 0
    check_message = None
    if args.check:
        from ..mesh.validate import CheckError
        try:
            tri.check()
            summary["check"] = "passed"
        except CheckError as exc:
            check_message = str(exc)
            summary["check"] = check_message
            status = 1
        rep.step("check passed" if status == 0 else "check FAILED")
    written = []
    if prefix is not None:
        prefix.parent.mkdir(parents=True, exist_ok=True)
        base = 1 if args.one_based else 0
        if pslg:
            attributes = tri.vertex_attributes if tri.vertex_attributes.shape[1] else None
            markers = tri.vertex_markers
            tri_attr = tri.triangle_attributes[:, None] if tri.regions.shape[0] else None
        else:
            attributes = node.attributes if node is not None and node.attributes.shape[1] \
                else None
            markers = node.markers if node is not None else None
            tri_attr = None
        files = [(".node", lambda f: write_node(f, points, attributes, markers,
                                                first_index=base))]
        if tri.dimension == 2:
            files += [(".ele", lambda f: write_ele(f, tri.triangles, tri_attr,
                                                   first_index=base)),
                      (".neigh", lambda f: write_neigh(f, tri.neighbors, first_index=base))]
        if pslg:
            from ..io import write_poly
            files.append((".poly", lambda f: write_poly(
                f, points, tri.segments, vertex_markers=tri.vertex_markers,
                segment_markers=tri.segment_markers, holes=tri.holes, first_index=base)))
        if args.edges or tri.dimension == 1:
            files.append((".edge", lambda f: write_edge(f, tri.edges, first_index=base)))
        for suffix, write in files:
            path = prefix.with_name(prefix.name + suffix)
            write(path)
            written.append(str(path))
        rep.step("wrote " + ", ".join(written))
    if args.plot:
        plot_path = pathlib.Path(args.plot)
        if plot_path.parent != pathlib.Path("."):
            plot_path.parent.mkdir(parents=True, exist_ok=True)
        if plot_path.suffix.lower() == _SVG:
            tri.to_svg(plot_path)
        else:
            from ..plot import save_plot
            save_plot(tri, plot_path)
        written.append(str(plot_path))
        rep.step(f"plotted {plot_path}")
    summary["written"] = written
    summary["seconds"] = round(time.perf_counter() - t_start, 4)
    if check_message is not None:
        print(f"pydelaunay: {check_message}", file=sys.stderr)
    if args.json:
        print(json.dumps(summary, indent=2))
    elif not args.quiet:
        line = (f"{summary['vertices']:,} vertices, {summary['triangles']:,} triangles, "
                f"{summary['edges']:,} edges, hull {summary['hull']}, "
                f"dimension {tri.dimension}")
        if summary["duplicates"]:
            line += f"; {summary['duplicates']} duplicate points merged"
        if args.check:
            line += "; check passed" if status == 0 else "; CHECK FAILED"
        print(line)
        for w in written:
            print(f"wrote {w}")
    return status



def register(sub):
    tp = sub.add_parser("triangulate", help="Delaunay triangulation of a point file",
                        description="Delaunay triangulation of a point file, written in "
                                    "Triangle's formats.",
                        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    tp.add_argument("input", help="point file (.node, .npy, .csv or whitespace text) for a "
                    "Delaunay triangulation, or a planar straight-line graph (.poly, .geojson) "
                    "for a constrained one")
    tp.add_argument("-c", "--convex-hull", action="store_true",
                    help="(.poly/.geojson) keep the triangles between the outer segments and "
                    "the convex hull, as Triangle's -c")
    tp.add_argument("--min-angle", type=float, metavar="DEG",
                    help="refine (.poly/GeoJSON input): smallest angle at least DEG degrees")
    tp.add_argument("--max-area", type=float, metavar="A",
                    help="refine (.poly/GeoJSON input): no triangle larger than A")
    tp.add_argument("--algorithm", default="incremental", choices=ALGORITHMS, metavar="NAME",
                    help="(point files) construction algorithm: " + ", ".join(ALGORITHMS))
    tp.add_argument("-o", "--output", metavar="PREFIX",
                    help="write PREFIX.node/.ele/.neigh (PREFIX may be DIR/ to use the input's "
                         "name)")
    tp.add_argument("--edges", action="store_true", help="also write PREFIX.edge")
    tp.add_argument("--one-based", action="store_true",
                    help="number vertices and triangles from 1 in the output files")
    tp.add_argument("--check", action="store_true",
                    help="verify the result with exact predicates (exit 1 if it fails)")
    tp.add_argument("--plot", metavar="FILE",
                    help="draw the triangulation: .svg (built in) or .png/.pdf (matplotlib)")
    tp.add_argument("--json", action="store_true",
                    help="print a JSON summary on stdout instead of the text one")
    tp.add_argument("--workers", type=int, metavar="N",
                    help="threads (default: all cores; 1: one thread)")
    tp.add_argument("-q", "--quiet", action="store_true",
                    help="no summary or progress lines (errors and --json still print)")
    # Accepted after the command too; a separate dest so that the subparser's default does
    # not overwrite a --debug given before the command.
    tp.add_argument("--debug", dest="debug_command", action="store_true",
                    help="show tracebacks instead of one-line errors")
    tp.set_defaults(run=_triangulate)
