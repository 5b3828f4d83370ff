"""Delaunay refinement of a constrained triangulation for :func:`triangulate`: the
switches' validation, size fields and grading, and the rounds that drive
``refine.ruppert.refine_mesh``.

Every slot of the refining mesh carries a code, an index into a table of area bounds that
its new triangles inherit (``refine_mesh``). A region's or the global bound is one entry;
a size field gives every triangle its own entry: after a round of refinement the field is
evaluated on the refined mesh, the triangles still larger than the area of the equilateral
triangle of their target edge get a new bound, and refinement runs again, until none is
(a handful of rounds: each one brings the field's samples closer to the triangles they
bound). With ``grading`` the field is first limited so that it grows by at most
``grading - 1`` per unit of distance away from the small edges of the input
(``refine.size``). A user's ``unsuitable(corners, areas)`` test (Triangle's
``triunsuitable``, the ``-u`` switch) works the same way: every triangle it rejects gets
half its own area as its bound, and rounds repeat until it rejects none.
"""
import math
import numbers
import warnings

import numpy as np

from ..refine.ruppert import refine_mesh
from ..refine.size import (graded_sizes, kept_slots, round_bounds, shortest_edges,
                           triangle_adjacency, triangle_areas)

INSERTIONS = ("offcenter", "circumcenter", "centroid", "grid")   # grid: triangulation/grid.py
MAX_ROUNDS = 40         # size-field rounds; each usually halves the largest excess
_NONE = np.empty(0)           # no size field or no grading (round_bounds' empty arguments)
_NO_VERDICTS = np.empty(0, dtype=np.bool_)


def is_finite_real(value):
    """Whether ``value`` is a real number (bools included, as ``numbers.Real``) with a finite
    double."""
    # (float and int first: the abstract-class test and numpy's isfinite cost a small call
    # a microsecond or two)
    if type(value) is float:
        return math.isfinite(value)
    try:
        if type(value) is int or isinstance(value, numbers.Real):
            return math.isfinite(float(value))
    except OverflowError:           # (an int beyond the doubles)
        pass
    return False


def is_length(value):
    """Whether ``value`` is a positive finite edge length (a real number, not a bool): a
    constant ``size``, a ``min_size``."""
    return not isinstance(value, bool) and is_finite_real(value) and value > 0


def default_max_steiner(nsize):
    """The Steiner budget when none is given but one is needed (see :func:`needs_budget`),
    for ``nsize`` input vertices and segments."""
    return 1000 * nsize + 100000


def needs_budget(min_angle, insertion, unsuitable):
    """Whether refinement may never stop without a Steiner budget: an angle bound above 34
    degrees, an angle bound with centroids (which give no angle guarantee: on the unit
    square at 30 degrees they shrink triangles until memory runs out), or an
    ``unsuitable`` test that may never be satisfied."""
    angle = min_angle or 0
    return angle > 34 or (insertion == "centroid" and angle > 0) or unsuitable is not None


def _unsuitable_of(unsuitable, corners, area):
    """The user's test on the triangles ``corners`` (k, 3, 2) of ``area`` (k,), checked:
    one boolean (or number, nonzero meaning refine) per triangle."""
    got = np.asarray(unsuitable(corners.copy(), area.copy()))
    k = corners.shape[0]
    if got.shape != (k,):
        raise ValueError(f"unsuitable(corners, areas) must return one boolean per triangle, "
                         f"shape ({k},); got shape {got.shape}")
    if got.dtype.kind not in "biuf":
        raise ValueError(f"unsuitable(corners, areas) must return booleans (or numbers, "
                         f"nonzero meaning refine); got dtype {got.dtype}")
    if got.dtype.kind == "f" and not np.isfinite(got).all():
        i = int(np.argmax(~np.isfinite(got)))
        raise ValueError(f"unsuitable(corners, areas) returned {float(got[i])!r} for "
                         f"triangle {i} {corners[i].tolist()}: not a boolean")
    return got.astype(bool)


def barycentric(p, q):
    """The barycentric weights (k, 3) of the points ``q`` (k, 2) in the triangles ``p``
    (k, 3, 2)."""
    d = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - \
        (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1])
    l1 = ((p[:, 1, 0] - q[:, 0]) * (p[:, 2, 1] - q[:, 1]) -
          (p[:, 2, 0] - q[:, 0]) * (p[:, 1, 1] - q[:, 1])) / d
    l2 = ((p[:, 2, 0] - q[:, 0]) * (p[:, 0, 1] - q[:, 1]) -
          (p[:, 0, 0] - q[:, 0]) * (p[:, 2, 1] - q[:, 1])) / d
    return np.stack([l1, l2, 1.0 - l1 - l2], axis=1)


def graded_vertex_sizes(xy, tri, start, grading):
    """The largest sizes at the vertices ``xy`` below ``start`` that grow by at most
    ``grading - 1`` per unit of distance along the edges of the triangles ``tri``
    (``refine.size.graded_sizes``); refinement's rounds and ``Mesh.check`` both use it."""
    offsets, targets = triangle_adjacency(xy.shape[0], np.ascontiguousarray(tri))
    return graded_sizes(np.ascontiguousarray(xy), offsets, targets, start,
                        float(grading) - 1.0)


class SizeField:
    """A target edge length over the plane: a number, a numpy-vectorised callable
    ``f(x, y)``, or values at the vertices of a background triangulation (linear in its
    triangles, the nearest vertex's value outside it)."""

    def __init__(self, size):
        self.const = None
        self.func = None
        self.background = None
        if isinstance(size, numbers.Real) and not isinstance(size, bool):
            if not is_length(size):
                raise ValueError(f"size must be a positive edge length, got {size!r}")
            self.const = float(size)
        elif callable(size):
            self.func = size
        elif isinstance(size, tuple) and len(size) == 2 and hasattr(size[0], "find_triangle"):
            tri, values = size
            values = np.asarray(values, dtype=np.float64)
            if values.shape != (tri.points.shape[0],):
                raise ValueError(f"size=(mesh, values): values must have one entry per mesh "
                                 f"point ({tri.points.shape[0]}), got shape {values.shape}")
            self._check(values, tri.points, "the background values")
            self.background = (tri, values)
        else:
            raise ValueError("size must be a positive number, a callable f(x, y) returning "
                             "edge lengths, or a (triangulation, values) pair; got "
                             f"{type(size).__name__}")

    @staticmethod
    def _check(h, xy, what):
        bad = ~(np.isfinite(h) & (h > 0))
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"size: {what} give {h[i]!r} at ({xy[i, 0]!r}, {xy[i, 1]!r}); "
                             "a size must be a positive finite edge length")

    def __call__(self, xy):
        if self.const is not None:
            return np.full(xy.shape[0], self.const)
        if self.func is not None:
            with np.errstate(all="ignore"):
                h = self.func(xy[:, 0].copy(), xy[:, 1].copy())
            h = np.broadcast_to(np.asarray(h, dtype=np.float64), (xy.shape[0],)).copy()
            self._check(h, xy, "the size function's values")
            return h
        tri, values = self.background
        t = tri.find_triangle(xy)
        out = values[tri.nearest_vertex(xy)]
        inside = t >= 0
        if inside.any():
            corners = tri.triangles[t[inside]]
            w = barycentric(tri.points[corners], xy[inside])
            out[inside] = np.einsum("kj,kj->k", w, values[corners])
        return out


def refinement_args(min_angle, max_area, max_steiner, conforming, size=None, grading=None,
                    insertion="offcenter", unsuitable=None, min_size=None):
    """Validate the refinement switches; whether refinement was asked for."""
    if min_size is not None and not is_length(min_size):
        raise ValueError(f"min_size must be a positive edge length, got {min_size!r}")
    if unsuitable is not None and not callable(unsuitable):
        raise ValueError("unsuitable must be a callable f(corners, areas) -> bool array, "
                         f"got {type(unsuitable).__name__}")
    if insertion not in INSERTIONS:
        raise ValueError(f"insertion must be one of {', '.join(INSERTIONS)}; got "
                         f"{insertion!r}")
    if grading is not None:
        if not (is_finite_real(grading) and grading > 1):
            raise ValueError(f"grading must be a growth factor > 1 (for example 1.5), got "
                             f"{grading!r}")
    if min_angle is None and max_area is None and size is None and grading is None \
            and unsuitable is None:
        if max_steiner is not None or min_size is not None:
            name = "max_steiner" if max_steiner is not None else "min_size"
            raise ValueError(f"{name} applies to refinement: give min_angle, max_area, "
                             "size, grading or unsuitable")
        return False
    if min_angle is not None:
        if not is_finite_real(min_angle) or min_angle < 0:
            raise ValueError(f"min_angle must be a number of degrees >= 0, got {min_angle!r}")
        if min_angle >= 60:
            raise ValueError(f"min_angle={min_angle}: no triangulation has all angles of 60 "
                             "degrees or more except equilateral ones; refinement cannot "
                             "reach it (about 33.8 degrees is the practical limit)")
        if min_angle > 34:
            from .mesh import DomainWarning
            warnings.warn(f"min_angle={min_angle} is above the ~33.8 degrees refinement "
                          "reaches in practice: it may stop only at max_steiner",
                          DomainWarning, stacklevel=3)
    if max_area is not None and not (is_finite_real(max_area) and max_area > 0):
        raise ValueError(f"max_area must be a positive number, got {max_area!r}")
    if max_steiner is not None and not (isinstance(max_steiner, numbers.Integral)
                                        and max_steiner >= 0):
        raise ValueError(f"max_steiner must be an integer >= 0, got {max_steiner!r}")
    return True


def _states_of_codes(ncodes):
    """The region state of each of the first ``ncodes`` codes: code 0 is removed (state 1),
    code ``c > 0`` stands for state ``c - 1``."""
    states = np.arange(-1, ncodes - 1, dtype=np.int32)
    states[0] = 1
    return states


def _feature_sizes(I, code):
    """For grading: each vertex of the unrefined domain's shortest edge (the local feature
    size of the input, as far as its triangulation shows it)."""
    return shortest_edges(I.pts[:I.nv], kept_slots(I.tv, I.ntri, code)[1], I.nv)


class _Rounds:
    """The bound table and the size-field evaluation between rounds."""

    def __init__(self, I, code, bound, field, grading, static_of_triangle, unsuitable=None,
                 floor2=0.0):
        self.I = I
        self.floor2 = floor2
        self.unsuitable = unsuitable
        self.field = field
        self.grading = grading
        # per code: the region state it stands for and its static bound (regions, global,
        # an existing mesh's per-triangle bounds); the table's bound adds the size field's
        self.state_of = _states_of_codes(bound.size)
        self.static = bound.copy()
        self.bound = bound.copy()
        self.features = _feature_sizes(I, code) if grading is not None else None
        self.static_of_triangle = static_of_triangle

    def retable(self, code, first, left=()):
        """New codes and bound table from the size field on the current mesh; ``None`` when
        no triangle is too large for it (after the first round) except those the last
        round could not refine (``left``). The first round refines for the static bounds
        and the angle only: the input's triangles are too large and too thin to sample a
        size field on. The bounds themselves: ``refine.size.round_bounds``."""
        I = self.I
        slots, tri = kept_slots(I.tv, I.ntri, code)
        xy = I.pts[:I.nv]
        static = self.static[code[slots]]
        if first and self.static_of_triangle is not None:
            static = np.fmin(static, self.static_of_triangle(xy[tri]))
        hc = at = features = _NONE
        if self.field is not None and not first:
            if self.field.const is not None:
                hc = np.full(slots.size, self.field.const)
                at = np.full(I.nv, self.field.const)
            else:
                hc = self.field(xy[tri].mean(axis=1))
                used = np.unique(tri)
                at = np.full(I.nv, np.inf)
                at[used] = self.field(xy[used])
        if self.grading is not None and not first:
            features = self.features
        rejected = _NO_VERDICTS
        if self.unsuitable is not None:
            rejected = _unsuitable_of(self.unsuitable, xy[tri], triangle_areas(xy, tri))
        want, more = round_bounds(xy, tri, slots, static, hc, at, features,
                                  1.0 if self.grading is None else float(self.grading) - 1.0,
                                  rejected, np.asarray(left, dtype=np.int64), I.ntri,
                                  self.floor2)
        if not first and not more:
            return None
        base = self.bound.size
        self.state_of = np.concatenate([self.state_of, self.state_of[code[slots]]])
        self.static = np.concatenate([self.static, static])
        self.bound = np.concatenate([self.bound, want])
        code = code.copy()
        code[slots] = base + np.arange(slots.size, dtype=np.int32)
        return code

    def rejected_slots(self, code):
        """The slots of the kept triangles the user's test still rejects (for the report
        when the budget or the rounds ran out)."""
        if self.unsuitable is None:
            return np.empty(0, dtype=np.int64)
        slots, tri = kept_slots(self.I.tv, self.I.ntri, code)
        xy = self.I.pts[:self.I.nv]
        rejected = _unsuitable_of(self.unsuitable, xy[tri], triangle_areas(xy, tri))
        return slots[rejected].astype(np.int64)


def _reporter(progress, base, r):
    def report(added, expected):
        progress({"vertices": base + added, "round": r, "expected": base + expected})
    return report


def refine_domain(I, classified, min_angle, max_area, max_steiner, snap, nsize,
                  insertion="offcenter", size=None, grading=None, triangle_bounds=None,
                  progress=None, split_boundary=True, unsuitable=None, split_segments=True,
                  min_size=None):
    """Refine ``I`` in its domain (``classified`` as ``mesh._classify`` gives it): the slots
    of the bad triangles left, the state of every refined slot, and whether the size-field
    rounds ran out (``MAX_ROUNDS``). ``unsuitable``: the user's test (see the module
    header); without ``max_steiner`` it gets :func:`default_max_steiner`, so that a test
    that never passes stops. ``min_size``: the size floor (a triangle whose shortest edge
    is shorter is left as it is)."""
    state, _attr, area_c, _eff, _esc = classified
    # code: 0 removed; 1 + state otherwise (1: no region, 3 + r: region r)
    code = state.astype(np.int32)
    code += 1
    code[state == 1] = 0
    bound = np.full(area_c.size + 1, np.inf)
    glob = np.inf if max_area is None else float(max_area)
    bound[1:] = np.fmin(area_c, glob)     # (fmin passes over a NaN: no region bound)
    bound[1] = glob
    if max_steiner is None and needs_budget(min_angle, insertion, unsuitable):
        max_steiner = default_max_steiner(nsize)
    field = SizeField(size) if size is not None else None
    rounds = None
    if field is not None or grading is not None or triangle_bounds is not None or \
            unsuitable is not None:
        rounds = _Rounds(I, code, bound, field, grading, triangle_bounds, unsuitable,
                         0.0 if min_size is None else float(min_size) ** 2)
        code = rounds.retable(code, first=True)
        bound = rounds.bound
    total = {}
    nv0 = I.nv
    exhausted = False
    done_rounds = 0
    for _ in range(MAX_ROUNDS):
        done_rounds += 1
        budget = None if max_steiner is None else max(0, max_steiner - (I.nv - nv0))
        report = None if progress is None else _reporter(progress, I.nv - nv0, done_rounds)
        stats, left, code = refine_mesh(I, code, bound, min_angle or 0.0, budget, snap,
                                        floor=0.0 if min_size is None else float(min_size),
                                        insertion=insertion, progress=report,
                                        split_boundary=split_boundary,
                                        split_segments=split_segments)
        if progress is not None:
            progress({"vertices": I.nv - nv0, "round": done_rounds,
                      "expected": I.nv - nv0})
        for k, v in stats.items():
            total[k] = (total.get(k, 0) + v) if not isinstance(v, bool) else \
                (total.get(k, False) or v)
        total["refine_floor_left"] = stats["refine_floor_left"]     # (the last round's)
        if rounds is None or stats["refine_stopped_by_budget"]:
            break
        new = rounds.retable(code, first=False, left=left)
        if new is None:
            break
        code, bound = new, rounds.bound
    else:
        exhausted = True
    if unsuitable is not None and (exhausted or total.get("refine_stopped_by_budget")):
        # the triangles the test still rejects are reported like the other bad ones
        left = np.union1d(left, rounds.rejected_slots(code))
    total["refine_rounds"] = done_rounds
    if rounds is not None and rounds.features is not None:
        # for check(): the input's feature sizes, keyed by their vertices' coordinates
        # (vertices never move), from which the graded field can be derived again
        I.graded_features = (I.pts[:rounds.features.size].copy(), rounds.features.copy())
    I.stats.update(total)
    state_of = _states_of_codes(area_c.size + 1) if rounds is None else rounds.state_of
    out = state_of[code].astype(np.int32, copy=False)
    out[code == 0] = 1
    return left, out, exhausted


def bounds_by_triangle(points, triangles, max_area):
    """For ``Mesh.refine(max_area=array)``: a function from the corners ``(k, 3, 2)`` of the
    triangles of a rebuilt mesh to the bound of the same triangle of the old one (matched by
    their exact corner coordinates; a triangle that cocircular ties made differently gets
    the smallest bound around its corners). A bound that is not positive or NaN means
    none, as in Triangle's ``.area`` files."""
    bound = np.asarray(max_area, dtype=np.float64)
    if bound.shape != (triangles.shape[0],):
        raise ValueError(f"max_area: one bound per triangle ({triangles.shape[0]}) expected, "
                         f"got shape {bound.shape}")
    bound = np.where(np.isnan(bound) | (bound <= 0), np.inf, bound)
    table = {}
    around = {}
    for t, corners in enumerate(points[triangles]):
        key = tuple(sorted(map(tuple, corners.tolist())))
        table[key] = bound[t]
        for c in key:
            around[c] = min(around.get(c, np.inf), bound[t])

    def lookup(corners):
        out = np.empty(corners.shape[0])
        for i, c in enumerate(corners.tolist()):
            key = tuple(sorted(map(tuple, c)))
            b = table.get(key)
            out[i] = b if b is not None else min(around.get(k, np.inf) for k in key)
        return out

    return lookup
