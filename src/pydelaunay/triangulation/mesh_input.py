"""The input side of :func:`triangulate`: the index and coordinate tables validated (with
messages naming the offending row), the extent refinement accepts, and the hull edges that
become segments when refinement keeps the convex hull (Triangle's ``-c`` with ``-q``)."""
import numpy as np

from ..constrain import regions as reg
from ..constrain.cdt import check_segments


def _int_table(values, name, width, rows=None):
    arr = np.asarray(values)
    if arr.size == 0:
        return np.empty((0, width), dtype=np.int64)
    if arr.ndim == 1 and width == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != width:
        raise ValueError(f"{name} must have shape (k, {width}); got shape {arr.shape}")
    if arr.dtype.kind == "f":
        bad = ~np.isfinite(arr) | (arr != np.round(arr))
        if bad.any():
            row = int(np.nonzero(bad.any(axis=1))[0][0])
            raise ValueError(f"{name}[{row}] = {arr[row].tolist()} is not a pair of integer "
                             "indices")
    elif arr.dtype.kind not in "biu":
        raise ValueError(f"{name} must contain integer indices, got dtype {arr.dtype}")
    if rows is not None and arr.shape[0] != rows:
        raise ValueError(f"{name} must have {rows} rows, one per {name.split('_')[0]}; got "
                         f"{arr.shape[0]}")
    return np.ascontiguousarray(arr, dtype=np.int64)


def _float_table(values, name, widths):
    if values is None:
        return np.empty((0, widths[0]), dtype=np.float64)
    arr = np.asarray(values, dtype=np.float64)
    if arr.size == 0:
        return np.empty((0, widths[0]), dtype=np.float64)
    if arr.ndim == 1 and arr.size in widths:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] not in widths:
        raise ValueError(f"{name} must have shape (k, {' or '.join(map(str, widths))}); got "
                         f"shape {arr.shape}")
    bad = ~np.isfinite(arr[:, :3])
    if bad.any():
        row = int(np.nonzero(bad.any(axis=1))[0][0])
        raise ValueError(f"{name}[{row}] = {arr[row].tolist()} is not finite")
    return np.ascontiguousarray(arr)


def _segments(segments, points, dup_rows):
    """Validated segments as input rows."""
    n = points.shape[0]
    seg = _int_table(segments if segments is not None else [], "segments", 2)
    key = np.empty(seg.shape[0], dtype=np.int64)
    code, i = check_segments(seg, n, dup_rows, key)
    if code == 1:
        raise ValueError(f"segments[{i}] = {seg[i].tolist()} refers to a vertex out of "
                         f"range: there are {n} vertices (0 to {n - 1})")
    if code == 2:
        a, b = seg[i]
        raise ValueError(f"segments[{i}] = ({a}, {b}) has zero length: vertices {a} and {b} "
                         f"are both at {tuple(points[a].tolist())}")
    return seg


def _tables(holes, regions, vertex_markers, segment_markers, n, nseg):
    """The validated hole seeds, regions, vertex markers (``n``) and segment markers
    (``nseg``; default 1)."""
    hole_pts = _float_table(holes, "holes", (2,))
    region_rows = _float_table(regions, "regions", (3, 4))
    vmark = np.zeros(n, dtype=np.int32) if vertex_markers is None else \
        _int_table(vertex_markers, "vertex_markers", 1, rows=n)[:, 0].astype(np.int32)
    smark = np.ones(nseg, dtype=np.int32) if segment_markers is None else \
        _int_table(segment_markers, "segment_markers", 1, rows=nseg)[:, 0].astype(np.int32)
    return hole_pts, region_rows, vmark, smark


REFINE_EXTENT = (2.0 ** -300, 2.0 ** 300)


def _check_refinable_extent(pts):
    """Refinement computes centres and ratios in floating point from cubes of edge lengths:
    refuse extents where those underflow or overflow (the triangulation itself is exact at
    any magnitude)."""
    extent = float(np.max(np.ptp(pts, axis=0)))
    lo, hi = REFINE_EXTENT
    if not (lo <= extent <= hi):
        raise ValueError(f"refinement: the vertices span {extent:.3g}, outside the "
                         f"[2**-300, 2**300] (about {lo:.1e} to {hi:.1e}) in which refinement's "
                         "floating-point centres are meaningful; scale the input by a power "
                         "of two (exact) and the mesh back")


def _with_hull_segments(I, seg, smark):
    """The segments plus the convex hull's edges not among them (marker 1)."""
    hull = reg.hull_loop(I.tv, I.tn, I.ntri, I.labels, I.nv).astype(np.int64)
    edges = np.stack([hull, np.roll(hull, -1)], axis=1)
    n = max(int(I.nv), 1)
    have = np.minimum(seg[:, 0], seg[:, 1]) * n + np.maximum(seg[:, 0], seg[:, 1])
    key = edges.min(axis=1) * n + edges.max(axis=1)
    new = edges[~np.isin(key, have)]
    return (np.concatenate([seg, new]).astype(np.int64),
            np.concatenate([smark, np.ones(new.shape[0], dtype=np.int32)]))
