"""A small plain call of :func:`triangulate` in one compiled call (``refine/small.py``):
which calls qualify, and the :class:`Mesh` built from the kernel's arrays exactly as
``mesh_assemble._assemble`` builds it from the Python driver's."""
import functools

import numpy as np

from ..build.incremental import STAT_NAMES as BUILD_STATS
from ..constrain.crossing import STAT_NAMES as SEGMENT_STATS
from ..refine.ruppert import offcenter_constant, ratio_bound, refine_stats
from ..constrain import cdt, extract
from ..constrain.conform import STAT_NAMES as CONFORM_STATS
from ..refine import parts
from ..refine.kernel import RSTATS_SIZE
from ..refine.small import HEADER, SEEDS, small_mesh
from .mesh_input import _int_table, _tables
from . import refinement
from .refinement import default_max_steiner, is_length, needs_budget

# the most vertices plus segments of a call taken by the one compiled call, and the most
# new vertices its area bounds may ask for: beyond them the Python between the kernels is a
# small share of the time
SMALL_MAX = 5_000
SMALL_NEW_VERTICES = 20_000
F64, I64 = np.dtype(np.float64), np.dtype(np.int64)


def qualifies(n, nseg, conforming, fill, boundary_count, vertex_attributes, size, grading,
              unsuitable, insertion, progress, triangle_bounds, min_angle):
    """Whether a call of ``n`` vertices and ``nseg`` segments with these switches is one
    ``small_mesh`` handles (an angle above 34 degrees warns on validation, and the warning
    must not be given twice when the call falls back; a size field only as a number, with
    or without grading)."""
    constant = size is None or is_length(size)
    return (n + nseg <= SMALL_MAX and n < cdt.PARALLEL_MIN and not conforming
            and fill is None and boundary_count is None and vertex_attributes is None
            and constant and unsuitable is None and progress is None
            and triangle_bounds is None and insertion != "grid"
            and (min_angle is None or min_angle <= 34))


def plain_points(vertices):
    """``vertices`` itself when it is a C-contiguous float64 (n, 2) numpy array of finite
    numbers with n >= 1 (the compiled call reads it as it is: it writes nothing into its
    inputs and keeps none of them), else None (``as_points`` validates and copies it)."""
    if (type(vertices) is np.ndarray and vertices.dtype is F64 and vertices.ndim == 2
            and vertices.shape[1] == 2 and vertices.shape[0] and vertices.flags.c_contiguous
            and np.isfinite(vertices).all()):
        return vertices
    return None


def _plain_segments(segments):
    """The validated segments (s, 2) int64, without a copy where they already are such an
    array (the compiled call only reads them)."""
    if (type(segments) is np.ndarray and segments.dtype is I64 and segments.ndim == 2
            and segments.shape[1] == 2 and segments.flags.c_contiguous):
        return segments
    return _int_table(segments if segments is not None else [], "segments", 2)


def small_triangulate(cls, pts, segments, holes, regions, vertex_markers, segment_markers,
                      convex_hull, snap, refining, min_angle, max_area, max_steiner,
                      insertion, split_boundary, split_segments, size=None, grading=None,
                      min_size=None):
    """The :class:`Mesh` (``cls``) of a qualifying call, the count of bad triangles left,
    the centroid of the first, the input's vertices plus segments, and with grading the
    input's feature sizes (``Mesh.graded_features``); or ``None`` where
    the Python driver must run (it then gives the warnings and errors; every validation
    error here falls back to it, so that the errors come in its order)."""
    n = pts.shape[0]
    try:
        seg = _plain_segments(segments)
        if holes is None and regions is None and vertex_markers is None \
                and segment_markers is None:
            hole_pts, region_rows = np.empty((0, 2)), np.empty((0, 3))
            vmark, smark = np.zeros(n, dtype=np.int32), np.ones(seg.shape[0], dtype=np.int32)
        else:
            hole_pts, region_rows, vmark, smark = _tables(holes, regions, vertex_markers,
                                                          segment_markers, n, seg.shape[0])
    except (ValueError, TypeError):
        return None
    nseg_in = seg.shape[0]
    add_hull = bool(refining and (convex_hull or nseg_in == 0))
    if nseg_in == 0 and not add_hull:
        convex_hull = True
    if region_rows.shape[0]:
        reg4 = np.full((region_rows.shape[0], 4), np.nan)
        reg4[:, :region_rows.shape[1]] = region_rows
    else:
        reg4 = NO_REGIONS
    split_boundary = bool(split_boundary and split_segments)
    angle = float(min_angle or 0.0)
    if refining and max_steiner is None and needs_budget(min_angle, insertion, None):
        max_steiner = default_max_steiner(n + nseg_in)
    params = _params(angle, float(snap), insertion,
                     0.0 if split_boundary else (1.0 if split_segments else 2.0),
                     0.0 if min_size is None else float(min_size) ** 2)
    counts, ints, floats = small_mesh(
        pts, seg, smark, vmark, hole_pts, reg4, bool(convex_hull), bool(refining), add_hull,
        float(snap), np.inf if max_area is None else float(max_area),
        -1 if max_steiner is None else int(max_steiner), params, SEEDS, REFINE_INDEX,
        _limits(parts.PARTS_MIN, extract.PARALLEL_MIN, SMALL_NEW_VERTICES,
                refinement.MAX_ROUNDS),
        0.0 if size is None else float(size), -1.0 if grading is None else grading - 1.0)
    head = counts[:HEADER].tolist()
    if head[0]:
        return None
    (_, m, k, nh, N, nrep, ns, nb, nleft, stopped, nstats, nf) = head
    values = counts[HEADER:HEADER + nstats].tolist()
    if refining:
        # (refine_stopped_by_budget a bool; _finish adds its two keys after these)
        values[STOPPED_AT] = bool(stopped)
        stats = dict(zip(REFINE_KEYS, values))
    else:
        stats = dict(zip(CDT_KEYS, values))
    # (views: one reshape per shape, then indexing, cheaper than unpacking an array)
    blocks = ints[:9 * m].reshape(3, m, 3)
    o = 9 * m
    npairs = k + (N - n) + ns + nb
    pairs = ints[o:o + 2 * npairs].reshape(npairs, 2)
    o += 2 * npairs
    marks = ints[o:o + 2 * k].reshape(2, k)
    o += 2 * k
    hull = ints[o:o + nh]
    o += nh
    vertex_rows = ints[o:o + 2 * N].reshape(2, N)
    o += 2 * N
    points = floats[:2 * N].reshape(N, 2)
    by_triangle = floats[2 * N:2 * N + 2 * m].reshape(2, m)
    mesh = cls.__new__(cls)
    # (Mesh.__init__'s attributes, set at once: tests/test_small_path.py checks that they
    # are the Python driver's, name for name)
    mesh.__dict__.update(
        points=points, triangles=blocks[0], neighbors=blocks[1], hull=hull,
        vertex_map=vertex_rows[1], dimension=2, stats=stats, _edges=None,
        algorithm="constrained", segments=pairs[:k], segment_markers=marks[1],
        segment_origin=marks[0], edge_segment=blocks[2], vertex_markers=vertex_rows[0],
        vertex_attributes=np.empty((n, 0)), triangle_attributes=by_triangle[0],
        triangle_max_area=by_triangle[1], steiner=ints[o:o + N - n],
        intersections=pairs[k:k + N - n], duplicate_segments=ints[o + N - n:],
        holes=hole_pts.copy(), regions=region_rows, convex_hull=bool(convex_hull), fill=None,
        input_segments=pairs[k + N - n:npairs - nb], bends=pairs[npairs - nb:],
        _pieces=counts[HEADER + nstats:])
    o = 2 * N + 2 * m
    features = None
    if grading is not None:
        features = (floats[o + 2:o + 2 + 2 * nf].reshape(nf, 2), floats[o + 2 + 2 * nf:])
    return mesh, nleft, (float(floats[o]), float(floats[o + 1])), n + nseg_in, features


# (the small arrays of every call, made once per value: each costs a small call a
# microsecond or two; the kernel only reads them)
NO_REGIONS = np.empty((0, 4))


@functools.lru_cache(maxsize=64)
def _params(angle, snap, insertion, split, floor2):
    """The refinement kernel's ``params`` (``refine.ruppert.refine_mesh``'s)."""
    return np.array([ratio_bound(angle), floor2, 2.0 ** -180, snap, 0.0,
                     offcenter_constant(angle) if insertion == "offcenter" else 0.0,
                     1.0 if insertion == "centroid" else 0.0, split])


@functools.lru_cache(maxsize=8)
def _limits(parts_min, slots, new_vertices, rounds):
    return np.array([parts_min, slots, new_vertices, rounds], dtype=np.int64)


def _refine_index():
    """The keys of ``stats`` after a small call without and with refinement, and for the
    latter where ``small_mesh`` finds each of ``refine_stats``'s values: an index into
    ``[cstats | rstats | 0 | rounds | stopped | floor_left]`` (probed with distinct values, so that the order
    and the choice of counters stay ``refine_stats``'s)."""
    nc = len(CONFORM_STATS)
    probe = refine_stats(np.arange(nc) + 10, np.arange(RSTATS_SIZE) + 10 + nc, -1)
    index = [v - 10 if v >= 10 else nc + RSTATS_SIZE for v in probe.values()]
    cdt = list(BUILD_STATS) + list(SEGMENT_STATS)
    keys = list(probe) + ["refine_stopped_by_budget", "refine_floor_left", "refine_rounds"]
    index += [nc + RSTATS_SIZE + 2, nc + RSTATS_SIZE + 3, nc + RSTATS_SIZE + 1]
    return (tuple(cdt + ["triangles_removed"]),
            tuple(cdt + keys + ["triangles_removed"]), np.array(index, dtype=np.int64))


CDT_KEYS, REFINE_KEYS, REFINE_INDEX = _refine_index()
STOPPED_AT = REFINE_KEYS.index("refine_stopped_by_budget")
