"""``triangulate(..., insertion="grid")``: seed the domain's interior with an equilateral
lattice, then refine.

The domain is first triangulated as given (no refinement); the points of a triangular
lattice of spacing ``h`` that lie in it, farther than ``h / 2`` from every segment and
vertex, are added to the vertices (``refine.grid``), and the result is refined with
off-centres as usual, so that every bound of the call is met exactly as with the other
insertions. The lattice spacing comes from the constant bounds: ``size`` (an edge length)
or the area bound (the edge of the equilateral triangle of 96 % of ``max_area`` or of the
region's own bound), the smaller of the two; each region with its own bound gets its own
lattice. Interior triangles are then equilateral and only a band along the boundary (and
along region boundaries) is refined.
"""
import numbers

import numpy as np

from ..refine.grid import ROW, lattice_seeds
from .refinement import barycentric, refinement_args

MAX_SEEDS = 200_000_000     # a lattice larger than this is refused (memory)
AREA_SHARE = 0.96           # lattice triangles take this share of the area bound


def _check_bounds(max_area, size, regions):
    """ValueError unless some constant bound can give the lattice its spacing (the values
    themselves are validated by ``refinement_args``)."""
    if size is not None and not (isinstance(size, numbers.Real) and not isinstance(size, bool)):
        raise ValueError("insertion='grid' needs a constant size (a number) or max_area for "
                         "the lattice spacing; a size function or background mesh has no "
                         "single spacing (use insertion='offcenter' with it)")
    regional = False
    if regions is not None and len(regions):
        rows = np.asarray(regions, dtype=np.float64)
        regional = rows.ndim == 2 and rows.shape[1] == 4 and bool(np.any(rows[:, 3] > 0))
    if size is None and max_area is None and not regional:
        raise ValueError("insertion='grid' needs max_area (or regional areas) or a constant "
                         "size: they give the lattice its spacing")


def _spacings(base, max_area, size):
    """The lattice spacing of each triangle of ``base``: the edge of the equilateral
    triangle of ``AREA_SHARE`` of its area bound (its region's, or ``max_area``), or
    ``size`` when smaller; inf where no bound applies."""
    bound = np.where(np.isnan(base.triangle_max_area), np.inf, base.triangle_max_area)
    if max_area is not None:
        bound = np.fmin(bound, float(max_area))
    h = np.sqrt(AREA_SHARE * bound / (ROW / 2.0))
    if size is not None:
        h = np.fmin(h, float(size))
    return h


def _interpolated(mesh, xy, where, values):
    """``values`` at the mesh's vertices, linear in triangle ``where[i]`` at ``xy[i]``."""
    corners = mesh.triangles[where]
    return np.einsum("kj,kjc->kc", barycentric(mesh.points[corners], xy), values[corners])


def grid_triangulate(triangulate, vertices, segments, holes, regions, options):
    """:func:`triangulate` with ``insertion="grid"``; ``options`` are its other keywords
    (the PSLG already unpacked)."""
    refinement_args(options.get("min_angle"), options.get("max_area"),
                    options.get("max_steiner"), options.get("conforming"), options.get("size"),
                    options.get("grading"), "offcenter", options.get("unsuitable"),
                    options.get("min_size"))
    _check_bounds(options.get("max_area"), options.get("size"), regions)
    plain = dict(options)
    for name in ("min_angle", "max_area", "max_steiner", "size", "grading", "quadratic",
                 "progress", "unsuitable", "min_size", "_triangle_bounds"):
        plain.pop(name, None)
    base = triangulate(vertices, segments, holes, regions, **plain)
    h = _spacings(base, options.get("max_area"), options.get("size"))
    tri = base.points[base.triangles]
    area = 0.5 * np.abs((tri[:, 1, 0] - tri[:, 0, 0]) * (tri[:, 2, 1] - tri[:, 0, 1]) -
                        (tri[:, 2, 0] - tri[:, 0, 0]) * (tri[:, 1, 1] - tri[:, 0, 1]))
    finite = np.isfinite(h)
    expected = float((area[finite] / (ROW * h[finite] ** 2)).sum())
    budget = options.get("max_steiner")
    if expected > MAX_SEEDS or (budget is not None and expected > budget):
        limit = f"max_steiner={budget}" if budget is not None and expected > budget \
            else f"the limit of {MAX_SEEDS:,}"
        raise ValueError(f"insertion='grid': a lattice of spacing {h[finite].min():.6g} "
                         f"would put about {expected:,.0f} points in the domain, more than "
                         f"{limit}")
    nv = base.points.shape[0]
    pairs = np.concatenate([base.segments.astype(np.int64),
                            np.repeat(np.arange(nv, dtype=np.int64)[:, None], 2, axis=1)])
    # one lattice per spacing (the global bound, each region's): a region's points keep
    # half its own spacing from the segments around it
    parts, wheres = [np.empty((0, 2))], [np.empty(0, dtype=np.int64)]
    for spacing in np.unique(h[finite]):
        rows = np.nonzero(h == spacing)[0]
        xy, at = lattice_seeds(base.points, base.triangles[rows], pairs, float(spacing))
        parts.append(xy)
        wheres.append(rows[at])
    seeds, where = np.concatenate(parts), np.concatenate(wheres)
    pts = np.asarray(vertices, dtype=np.float64)
    n = pts.shape[0]
    k = seeds.shape[0]
    final = dict(options)
    final["insertion"] = "offcenter"
    if budget is not None:
        final["max_steiner"] = int(budget) - k
    if options.get("vertex_markers") is not None:
        final["vertex_markers"] = np.concatenate(
            [np.asarray(options["vertex_markers"]).reshape(n), np.zeros(k, dtype=np.int64)])
    attr = options.get("vertex_attributes")
    if attr is not None:
        attr = np.asarray(attr, dtype=np.float64).reshape(n, -1)
        final["vertex_attributes"] = np.concatenate(
            [attr, _interpolated(base, seeds, where, base.vertex_attributes)])
    mesh = triangulate(np.concatenate([pts, seeds]), segments, holes, regions, **final)
    mesh.insertion = "grid"
    mesh.stats["grid_seeds"] = int(k)
    mesh.stats["grid_spacing"] = float(h[finite].min())
    return mesh
