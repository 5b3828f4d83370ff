"""``pydelaunay voronoi``: the Voronoi cells of a point file, clipped to a box or a domain,
written as GeoJSON or drawn."""
import argparse
import json
import pathlib
import time

import numpy as np

from ._common import _MATPLOTLIB_FORMATS, _SVG, UsageError, read_input
from ._flags import add_run_flags

EPILOG = """\
examples:
  pydelaunay voronoi examples/sunflower.node -o cells.geojson
      cells clipped to the points' bounding box, one Feature per input row
  pydelaunay voronoi points.csv --clip 0,0,1,1 -o cells.svg
      clipped to the box xmin,ymin,xmax,ymax, drawn without matplotlib (write
      --clip=-1,-1,1,1 when the box starts with a minus sign)
  pydelaunay voronoi points.npy --clip examples/plate.poly -o cells.png
      clipped to a meshed domain (.poly or GeoJSON polygons; needs shapely)

GeoJSON properties of each Feature: row (the input row), x, y (its site), area (of its cell;
0 for a merged duplicate, whose representative row holds the cell)
--json keys: input, points, duplicates, clip, cells, area, clip_area, written, seconds
exit codes: 0 success, 2 bad input or usage
"""

_GEOJSON = (".geojson", ".json")


def register(sub):
    ap = sub.add_parser("voronoi", help="Voronoi cells of a point file, clipped",
                        description="The Voronoi cells of a point file, clipped to a box or "
                                    "a polygonal domain, as GeoJSON or a drawing.",
                        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input", help="point file (.node, .npy, .csv or whitespace text)")
    ap.add_argument("--clip", metavar="BOX|DOMAIN",
                    help="xmin,ymin,xmax,ymax, or a domain file (.poly, .geojson) meshed and "
                         "used as the clip polygon (default: the points' bounding box)")
    ap.add_argument("-o", "--output", metavar="OUT", required=True,
                    help="OUT.geojson (cells), OUT.svg (built in) or OUT.png/.pdf "
                         "(matplotlib)")
    add_run_flags(ap, _voronoi)


def _output_kind(path):
    suffix = pathlib.Path(path).suffix.lower()
    if suffix in _GEOJSON or suffix == _SVG:
        return suffix
    if suffix in _MATPLOTLIB_FORMATS:
        from ..plot import _need_matplotlib
        _need_matplotlib()
        return suffix
    shown = f"'{suffix}'" if suffix else "no suffix"
    raise UsageError(f"-o {path}: {shown} is not an output format; use .geojson, .svg or "
                     f"one of {', '.join(_MATPLOTLIB_FORMATS[:3])}, ... (matplotlib)")


def parse_clip(text):
    """``--clip``: a box ``(xmin, ymin, xmax, ymax)`` or the Mesh of a domain file."""
    parts = text.split(",")
    if len(parts) == 4:
        try:
            box = tuple(float(v) for v in parts)
        except ValueError:
            raise UsageError(f"--clip {text}: a box is four numbers xmin,ymin,xmax,ymax") \
                from None
        if not all(np.isfinite(box)) or box[0] >= box[2] or box[1] >= box[3]:
            raise UsageError(f"--clip {text}: need finite xmin < xmax and ymin < ymax")
        return box
    path = pathlib.Path(text)
    if path.suffix.lower() not in (".poly", ".geojson", ".json"):
        raise UsageError(f"--clip {text}: neither a box xmin,ymin,xmax,ymax nor a domain file "
                         "(.poly, .geojson)")
    from .. import triangulate
    _, pslg = read_input(path)
    return triangulate(pslg)


def _write_svg(path, cells):
    """The cell outlines as an SVG (no matplotlib): every ring's edges as one path."""
    from ..io import write_svg
    rings = [c for cell in cells for c in ([cell] if isinstance(cell, np.ndarray) else cell)
             if len(c) >= 3]
    corners = np.vstack(rings) if rings else np.empty((0, 2))
    start = np.cumsum([0] + [len(r) for r in rings])[:-1]
    edges = [np.stack([s + np.arange(len(r)), s + (np.arange(len(r)) + 1) % len(r)], axis=1)
             for s, r in zip(start, rings)]
    edges = np.vstack(edges) if edges else np.empty((0, 2), np.int64)
    write_svg(path, corners, np.empty((0, 3), np.int64), edges)


def _write_geojson(path, vor, areas):
    p = vor.points
    properties = {"row": np.arange(p.shape[0]), "x": p[:, 0], "y": p[:, 1], "area": areas}
    if not any(isinstance(c, list) for c in vor.cells):
        from ..io import cells_to_geojson
        cells_to_geojson(vor.cells, properties, path=path)
        return
    # a polygon clip: a cell may be several rings (split, or around a hole)
    import shapely
    from ..io.shapely_out import cells_to_shapely
    features = []
    for i, geom in enumerate(cells_to_shapely(vor)):
        features.append({"type": "Feature", "id": i,
                         "geometry": None if geom.is_empty else json.loads(
                             shapely.to_geojson(geom)),
                         "properties": {k: float(v[i]) if k != "row" else i
                                        for k, v in properties.items()}})
    with open(path, "w") as f:
        json.dump({"type": "FeatureCollection", "features": features}, f)


def _voronoi(args):
    from .. import delaunay
    t0 = time.perf_counter()
    kind = _output_kind(args.output)
    points, _ = read_input(args.input)
    if points is None:
        raise UsageError(f"{args.input}: voronoi takes a point file, not a planar graph (pass "
                         "the domain as --clip)")
    if args.clip is None:
        lo, hi = points.min(axis=0), points.max(axis=0)
        if np.any(lo == hi):
            raise UsageError("the points lie on an axis-parallel line: their bounding box is "
                             "empty; give --clip")
        clip = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
    else:
        clip = parse_clip(args.clip)
    tri = delaunay(points)
    vor = tri.voronoi(clip=clip)
    areas = vor.cell_areas()
    if isinstance(clip, tuple):
        clip_area = (clip[2] - clip[0]) * (clip[3] - clip[1])
        clip_shown = list(clip)
    else:
        corners = clip.points[clip.triangles]
        a, b = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        clip_area = 0.5 * float(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]))
        clip_shown = str(args.clip)
    out = pathlib.Path(args.output)
    if out.parent != pathlib.Path("."):
        out.parent.mkdir(parents=True, exist_ok=True)
    if kind in _GEOJSON:
        _write_geojson(out, vor, areas)
    elif kind == _SVG:
        _write_svg(out, vor.cells)
    else:
        from matplotlib.figure import Figure
        from ..plot import plot_voronoi
        fig = Figure(figsize=(6, 6))
        plot_voronoi(vor, ax=fig.add_subplot())
        fig.savefig(out, dpi=150, bbox_inches="tight")
    nonempty = int(sum(1 for c in vor.cells if len(c)))
    summary = {"input": str(args.input), "points": int(points.shape[0]),
               "duplicates": int(tri.duplicates.size), "clip": clip_shown, "cells": nonempty,
               "area": float(areas.sum()), "clip_area": float(clip_area),
               "written": [str(out)], "seconds": round(time.perf_counter() - t0, 4)}
    if args.json:
        print(json.dumps(summary, indent=2))
    elif not args.quiet:
        print(f"{nonempty:,} cells of {points.shape[0]:,} points, total area "
              f"{summary['area']:.6g} (clip area {clip_area:.6g})")
        print(f"wrote {out}")
    return 0
