"""The exact verification of a constrained :class:`~.mesh.Mesh`: ``Mesh.check()`` and its
parts (segments present and covered, boundary, holes, the constrained Delaunay property,
refinement's promises), as a mixin of ``Mesh``."""
from fractions import Fraction

import numpy as np

from ..mesh.validate import CheckError, _combinatorial, _geometric
from ..mesh.validate_mesh import (mesh_constrained_delaunay, mesh_marks, mesh_orientation,
                                  seeds_inside)
from ..predicates import orient2d


class _MeshChecks:
    """``check()`` of :class:`Mesh` (which must come before ``Triangulation`` in the
    bases, so that ``super().check`` is the triangulation's)."""

    def check(self, level="delaunay"):
        """Verify the mesh with exact predicates, raising CheckError on failure.

        ``"combinatorial"``: indices, neighbour symmetry, each directed edge once, segment
        marks agreeing on both sides; ``"geometric"`` adds exact counter-clockwise triangles,
        every boundary edge a segment piece (or a convex hull edge when the hull was kept),
        every subsegment a mesh edge, every input segment whose pieces are all kept covered by
        a chain of them from end to end, hole seeds outside every triangle;
        ``"delaunay"`` adds the constrained Delaunay property (exact incircle across every
        unconstrained interior edge; across every interior edge when ``conforming``) and
        region attributes constant between segments.
        Returns ``self``.
        """
        from ..mesh.validate import LEVELS
        if level not in LEVELS:
            raise ValueError(f"level must be one of {LEVELS}, got {level!r}")
        depth = LEVELS.index(level)
        p, tri, nb, es = self.points, self.triangles, self.neighbors, self.edge_segment
        n = p.shape[0]
        m = tri.shape[0]
        code, i = _combinatorial(n, tri, nb, self.vertex_map)
        if code:
            raise CheckError(f"check failed: triangle {i}: combinatorial test {code} "
                             "(indices, neighbour symmetry)")
        directed = tri.astype(np.int64) * n + tri[:, [1, 2, 0]]
        if np.unique(directed).size != 3 * m:
            raise CheckError("check failed: a directed edge is used by two triangles")
        attrs = self.triangle_attributes
        code, i = mesh_marks(tri, nb, es, attrs)
        if code == 1:
            raise CheckError(f"check failed: triangle {i}: an edge is a segment on one side "
                             "only")
        if depth >= 1:
            t = mesh_orientation(p, tri)
            if t >= 0:
                raise CheckError(f"check failed: triangle {t} is not strictly "
                                 "counter-clockwise (exact orient2d <= 0)")
            self._check_segments()
            self._check_boundary()
            if self.holes.shape[0] and m:
                inside = np.empty(self.holes.shape[0], dtype=np.int64)
                seeds_inside(p, tri, self.holes, inside)
                if np.any(inside >= 0):
                    h = int(np.nonzero(inside >= 0)[0][0])
                    raise CheckError(f"check failed: hole {h} at {self.holes[h].tolist()} "
                                     f"lies in triangle {int(inside[h])}")
        if depth >= 2:
            t = mesh_constrained_delaunay(p, tri, nb, es)
            if t >= 0:
                raise CheckError(f"check failed: triangle {t} has an unconstrained edge "
                                 "whose far vertex is strictly inside its circumcircle: not "
                                 "constrained Delaunay")
            if code == 2:
                raise CheckError(f"check failed: triangle {i}: region attributes differ "
                                 "across an unconstrained edge")
            if self.conforming:
                t = mesh_constrained_delaunay(p, tri, nb, self._unsplit_marks())
                if t >= 0:
                    raise CheckError(f"check failed: triangle {t} has an edge whose far "
                                     "vertex is strictly inside its circumcircle: a "
                                     "conforming mesh must be Delaunay")
            if self.min_angle is not None and not self.stats.get("refine_bad_left", 0):
                self._check_quality()
        return self

    def _check_quality(self):
        """Refinement's promise: the smallest angle of every triangle at least
        ``min_angle`` (up to rounding of the angle computation) unless it lies between two
        subsegments (an input angle), every area within its bound; a triangle whose
        shortest edge is below the size floor (``min_size``) is exempt from both."""
        p = self.points[self.triangles]
        e = np.stack([p[:, 2] - p[:, 1], p[:, 0] - p[:, 2], p[:, 1] - p[:, 0]], axis=1)
        length = np.linalg.norm(e, axis=2)
        area = 0.5 * (e[:, 2, 0] * (-e[:, 1, 1]) - e[:, 2, 1] * (-e[:, 1, 0]))
        # the angle at corner k is opposite edge k: sin = 2 area / (product of the others)
        others = np.stack([length[:, 1] * length[:, 2], length[:, 2] * length[:, 0],
                           length[:, 0] * length[:, 1]], axis=1)
        k = np.argmin(length, axis=1)            # the smallest angle faces the shortest edge
        rows = np.arange(len(k))
        angle = np.degrees(np.arcsin(np.clip(2 * area / others[rows, k], -1, 1)))
        es = self.edge_segment
        forced = (es[rows, (k + 1) % 3] >= 0) & (es[rows, (k + 2) % 3] >= 0)
        # (the floor with a little slack: refinement compares squared lengths)
        floor = np.zeros(len(k), dtype=bool) if self.min_size is None else \
            length.min(axis=1) < self.min_size * (1 + 1e-9)
        bad = np.nonzero((angle < self.min_angle * (1 - 1e-9)) & ~forced & ~floor)[0]
        if bad.size:
            # the shell rule of refinement: the shortest edge joins two points on two
            # segments meeting at a small angle, at one distance from where they meet
            tri = self.triangles
            on = self._segment_of_vertex()
            ends = self.vertex_map[self.input_segments]
            keep = []
            for t in bad:
                p_, q_ = tri[t, (k[t] + 1) % 3], tri[t, (k[t] + 2) % 3]
                if not _on_one_shell(self.points, on.get(int(p_), ()), on.get(int(q_), ()),
                                     ends, p_, q_):
                    keep.append(t)
            bad = np.array(keep, dtype=np.int64)
        if bad.size:
            t = int(bad[0])
            raise CheckError(f"check failed: triangle {t} has a smallest angle of "
                             f"{angle[t]:.6g} degrees, below min_angle={self.min_angle}")
        bound = np.fmin(self.triangle_max_area, np.inf if self.max_area is None
                        else self.max_area)
        over = np.nonzero((area > bound * (1 + 1e-9)) & ~floor)[0]
        if over.size:
            t = int(over[0])
            raise CheckError(f"check failed: triangle {t} has area {area[t]:.6g}, above its "
                             f"bound {bound[t]:.6g}")
        graded = self.grading is not None and \
            getattr(self, "graded_features", None) is not None
        if (self.size is not None or graded) and \
                not self.stats.get("refine_size_rounds_exhausted") and \
                not self.stats.get("refine_stopped_by_budget"):
            # the size field's promise: no triangle larger than the equilateral triangle of
            # the size at its centroid; with grading, of the graded size there (the mean of
            # its corners' graded sizes), derived again from the input's feature sizes
            h = self.size(p.mean(axis=1)) if self.size is not None else \
                np.full(p.shape[0], np.inf)
            if graded:
                h = np.fmin(h, self._graded_sizes()[self.triangles].mean(axis=1))
            want = np.sqrt(3.0) / 4.0 * h * h
            over = np.nonzero((area > want * (1 + 1e-9)) & ~floor)[0]
            if over.size:
                t = int(over[0])
                raise CheckError(f"check failed: triangle {t} has area {area[t]:.6g}, above "
                                 f"the size field's {want[t]:.6g} (size {h[t]:.6g} at its "
                                 "centroid)")

    def _graded_sizes(self):
        """The graded size at every vertex, as refinement's last round computed it: the
        input's feature sizes and the size field's values, limited to grow by ``grading - 1``
        per unit of distance along the mesh's edges."""
        from .refinement import graded_vertex_sizes
        xy0, h0 = self.graded_features
        start = np.full(self.points.shape[0], np.inf)
        index = {tuple(v): i for i, v in enumerate(self.points.tolist())}
        for v, h in zip(xy0.tolist(), h0.tolist()):
            i = index.get(tuple(v))
            if i is not None:
                start[i] = min(start[i], h)
        used = np.unique(self.triangles)
        if self.size is not None:
            start[used] = np.fmin(start[used], self.size(self.points[used]))
        return graded_vertex_sizes(self.points, self.triangles, start, self.grading)

    def _segment_of_vertex(self):
        """vertex -> the input segments it lies on (as a subsegment endpoint)."""
        on = {}
        for (u, w), o in zip(self.segments.tolist(), self.segment_origin.tolist()):
            on.setdefault(u, set()).add(o)
            on.setdefault(w, set()).add(o)
        return on

    def _unsplit_marks(self):
        """``edge_segment`` with only the unsplit subsegments left marked."""
        es = self.edge_segment
        out = np.full_like(es, -1)
        if self.unsplit_subsegments.size:
            tri = self.triangles
            a = tri[:, [1, 2, 0]].astype(np.int64)
            b = tri[:, [2, 0, 1]].astype(np.int64)
            n = max(int(self.points.shape[0]), 1)
            key = np.minimum(a, b) * n + np.maximum(a, b)
            u = self.unsplit_subsegments.astype(np.int64)
            ukey = np.minimum(u[:, 0], u[:, 1]) * n + np.maximum(u[:, 0], u[:, 1])
            hit = np.isin(key, ukey) & (es >= 0)
            out[hit] = es[hit]
        return out

    def _check_segments(self):
        n = self.points.shape[0]
        tri, es = self.triangles, self.edge_segment
        t, k = np.nonzero(es >= 0)
        a = tri[t, (k + 1) % 3].astype(np.int64)
        b = tri[t, (k + 2) % 3].astype(np.int64)
        sid = es[t, k]
        seg = self.segments.astype(np.int64)
        if np.any(sid >= seg.shape[0]):
            raise CheckError("check failed: edge_segment refers past the segment list")
        key_edge = np.minimum(a, b) * n + np.maximum(a, b)
        key_seg = np.minimum(seg[sid, 0], seg[sid, 1]) * n + np.maximum(seg[sid, 0],
                                                                       seg[sid, 1])
        if np.any(key_edge != key_seg):
            raise CheckError("check failed: an edge's edge_segment names another segment")
        used = np.zeros(seg.shape[0], dtype=bool)
        used[sid] = True
        if not used.all():
            i = int(np.nonzero(~used)[0][0])
            raise CheckError(f"check failed: subsegment {i} {seg[i].tolist()} is not an edge "
                             "of the mesh")
        self._check_coverage()

    def _check_coverage(self):
        """Each input segment whose own pieces are all kept runs as a chain of subsegments
        (its own, or an overlapping segment's) from one end to the other, through vertices
        exactly on it or recorded bends, always moving forward."""
        p = self.points
        vm = self.vertex_map
        seg = self.segments
        origin = self.segment_origin
        bends = {(int(v), int(s)) for v, s in self.bends}
        adj = {}
        for (u, w), o in zip(seg.tolist(), origin.tolist()):
            adj.setdefault(u, []).append((w, o))
            adj.setdefault(w, []).append((u, o))
        counts = np.bincount(origin, minlength=self.input_segments.shape[0])
        for s in np.nonzero(counts == self._pieces[:counts.size])[0]:
            if self._pieces[s] == 0 or s in set(self.duplicate_segments.tolist()):
                continue
            a, b = (int(vm[v]) for v in self.input_segments[s])
            axis = 0 if p[a, 0] != p[b, 0] else 1
            forward = 1.0 if p[b, axis] > p[a, axis] else -1.0

            def on_and_ahead(v, w, o):
                if w == b:
                    return True
                if (w, int(s)) in bends:
                    return True
                ahead = forward * (p[w, axis] - p[v, axis]) > 0 \
                    and forward * (p[b, axis] - p[w, axis]) > 0
                if (w, o) in bends and o != s:
                    # a piece of a segment overlapping this one (within the snap), bent
                    # later by a crossing of that segment: its vertex is near this line
                    return ahead and _within_snap(p[a], p[b], p[w], self.snap)
                return ahead and orient2d(p[a, 0], p[a, 1], p[b, 0], p[b, 1], p[w, 0],
                                          p[w, 1]) == 0

            # depth-first: several routes may exist where overlapping segments bend
            todo, seen = [a], {a}
            while todo and b not in seen:
                v = todo.pop()
                for w, o in adj.get(v, []):
                    if w not in seen and on_and_ahead(v, w, o):
                        seen.add(w)
                        todo.append(w)
            if b not in seen:
                raise CheckError(f"check failed: input segment {s} is not covered by a chain "
                                 "of subsegments from end to end")

    def _check_boundary(self):
        bnd = self.boundary
        if not bnd.size:
            return
        n = self.points.shape[0]
        t, k = np.nonzero(self.neighbors < 0)
        free = self.edge_segment[t, k] < 0
        if not free.any():
            return
        if not self.convex_hull:
            i = int(t[free][0])
            raise CheckError(f"check failed: triangle {i} has a boundary edge that is not a "
                             "segment")
        hull = self.hull
        succ = np.full(n, -1, dtype=np.int64)
        succ[hull] = np.roll(hull, -1)
        if np.any(succ[bnd[free, 0]] != bnd[free, 1]):
            i = int(t[free][np.nonzero(succ[bnd[free, 0]] != bnd[free, 1])[0][0]])
            raise CheckError(f"check failed: triangle {i} has a boundary edge that is neither "
                             "a segment nor a convex hull edge")
        code, i = _geometric(self.points, np.empty((0, 3), dtype=np.int32),
                             hull.astype(np.int64))
        if code:
            raise CheckError(f"check failed: the hull loop is not convex (test {code}, {i})")


def _on_one_shell(points, segs_p, segs_q, ends, p, q):
    """The shell rule of ``refine.quality`` recomputed: ``p`` on one segment and ``q`` on
    another meeting it at a shared end at less than 60 degrees, equally far from it
    (0.1 %)."""
    for sp in segs_p:
        for sq in segs_q:
            if sp == sq:
                continue
            for j in set(ends[sp].tolist()) & set(ends[sq].tolist()):
                if j in (p, q):
                    continue
                dp = points[p] - points[j]
                dq = points[q] - points[j]
                d1, d2 = np.hypot(*dp), np.hypot(*dq)
                if abs(d1 - d2) <= 0.001 * max(d1, d2) and dp @ dq > 0.5 * d1 * d2:
                    return True
    return False


def _within_snap(a, b, w, snap):
    """Whether ``w`` lies within twice ``snap`` times the length of ``a-b`` of the line
    ``a-b``, in exact rational arithmetic."""
    ax, ay, bx, by, wx, wy = (Fraction(float(v)) for v in (*a, *b, *w))
    cross = (bx - ax) * (wy - ay) - (by - ay) * (wx - ax)
    length2 = (bx - ax) ** 2 + (by - ay) ** 2
    return abs(cross) <= 2 * Fraction(snap) * length2
