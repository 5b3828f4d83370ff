"""``pydelaunay mesh``: a quality mesh of a domain by Delaunay refinement (Triangle's
``-pq``), with size fields given as restricted expressions (``cli/expr.py``)."""
from ..triangulation.refinement import INSERTIONS
from .expr import compile_size
from .triangulate import _triangulate

EPILOG = """\
examples:
  pydelaunay mesh examples/plate.poly --min-angle 30 --max-area 0.01 -o out/plate --check
  pydelaunay mesh screw.poly --min-angle 28 --size 3 --grading 1.5 -o out/screw --plot screw.svg
  pydelaunay mesh plate.poly --size "0.01 + 0.1*hypot(x-0.5, y-0.5)" -o out/graded

--size takes a number or an expression in x and y: numbers, + - * / // % **, pi, e and
  the functions abs sqrt exp log log10 log2 sin cos tan arcsin arccos arctan arctan2 sinh
  cosh tanh hypot minimum maximum min max floor ceil clip where (comparisons only inside
  where); it is parsed, never evaluated as Python.
exit codes: 0 success, 1 check failed, 2 bad input or usage
"""


def _size(text):
    try:
        return float(text)
    except ValueError:
        return compile_size(text)


def register(sub):
    import argparse
    mp = sub.add_parser("mesh", help="quality mesh of a .poly/GeoJSON domain (refinement)",
                        description="Delaunay refinement of a planar straight-line graph: "
                                    "minimum angle, maximum area, size field and grading; "
                                    "writes Triangle's formats.",
                        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    mp.add_argument("input", help="the domain: a .poly or GeoJSON file")
    mp.add_argument("--min-angle", type=float, default=None, metavar="DEG",
                    help="smallest angle at least DEG degrees (default 20 unless only sizes "
                         "are given)")
    mp.add_argument("--max-area", type=float, metavar="A", help="no triangle larger than A")
    mp.add_argument("--size", metavar="EXPR",
                    help="target edge length: a number or an expression in x, y")
    mp.add_argument("--grading", type=float, metavar="G",
                    help="growth factor > 1 away from small features (e.g. 1.5)")
    mp.add_argument("--insertion", default="offcenter", choices=INSERTIONS,
                    help="where bad triangles get their new vertex (default offcenter)")
    mp.add_argument("--max-steiner", type=int, metavar="N", help="add at most N vertices")
    mp.add_argument("--min-size", type=float, metavar="L",
                    help="size floor: leave triangles whose shortest edge is below L as they "
                         "are (counted in the summary's refine_floor_left)")
    mp.add_argument("-Y", "--no-boundary-splits", dest="split_boundary", action="store_false",
                    help="never split the domain's boundary segments (Triangle's -Y)")
    mp.add_argument("--no-segment-splits", dest="split_segments", action="store_false",
                    help="never split any segment, boundary or interior (Triangle's -YY)")
    mp.add_argument("-c", "--convex-hull", action="store_true",
                    help="mesh the whole convex hull (Triangle's -c)")
    mp.add_argument("-o", "--output", metavar="PREFIX",
                    help="write PREFIX.node/.ele/.neigh/.poly")
    mp.add_argument("--edges", action="store_true", help="also write PREFIX.edge")
    mp.add_argument("--one-based", action="store_true",
                    help="number vertices and triangles from 1 in the output files")
    mp.add_argument("--check", action="store_true",
                    help="verify the mesh exactly, the angle and area bounds included")
    mp.add_argument("--plot", metavar="FILE", help="draw the mesh (.svg, or .png/.pdf)")
    mp.add_argument("--json", action="store_true", help="print a JSON summary")
    mp.add_argument("--workers", type=int, metavar="N",
                    help="threads (default: all cores; 1: one thread; the mesh is the same)")
    mp.add_argument("-q", "--quiet", action="store_true", help="no summary or progress lines")
    mp.add_argument("--debug", dest="debug_command", action="store_true",
                    help="show tracebacks instead of one-line errors")
    mp.set_defaults(run=_mesh, algorithm="incremental")


def _mesh(args):
    from ._common import UsageError, read_input
    if args.min_angle is None and args.max_area is None and args.size is None and \
            args.grading is None:
        args.min_angle = 20.0
    if args.size is not None:
        args.size = _size(args.size)
    points, _ = read_input(args.input)
    if points is not None:
        raise UsageError(f"{args.input}: mesh takes a domain (.poly or GeoJSON), not a point "
                         "file; use pydelaunay triangulate for points")
    return _triangulate(args)
