"""The arrays of a dynamic triangulation kept between ``insert`` and ``remove`` calls.

``Dynamic`` holds, with room to grow by doubling, the ghost-closed internal arrays
(``mesh/topology.py``, vertex ids equal to point rows) and the public arrays, which every
operation updates in place from the slots its kernels changed (``dynamic._sync_public``),
so that an operation costs time in proportion to its own size, not the triangulation's. The
kernels are in ``dynamic.py`` (insertion; de Berg et al., ch. 9) and ``dynamic_remove.py``
(removal; Devillers 2002).
"""
import numpy as np

from .dynamic import (INSERT_STAT_NAMES, _fill_grid, _from_public, _hilbert_keys, _hull,
                      _magnitudes, _sync_public, compact, insert_rows_any,
                      insert_rows_ordinary, move_vertices, relabel, removal_ids)
from .dynamic_remove import remove_kernel
from .incremental import points_are_ordinary


def _grown(a, rows, used):
    """``a`` if it has ``rows`` rows, else a copy with max(rows, 2 len(a)) rows (the first
    ``used`` copied)."""
    if a.shape[0] >= rows:
        return a
    b = np.empty((max(rows, 2 * a.shape[0]),) + a.shape[1:], dtype=a.dtype)
    b[:used] = a[:used]
    return b


class Dynamic:
    """The arrays of a two-dimensional triangulation kept between ``insert`` and ``remove``.

    ``points``, ``vertex_map``, ``triangles``, ``neighbors`` are views of buffers with spare
    room; ``hull`` is rebuilt from the ghosts (O(hull size)) after every operation.
    """

    def __init__(self, points, vertex_map, triangles, neighbors):
        n = points.shape[0]
        m = triangles.shape[0]
        nslots = m + int(np.count_nonzero(neighbors < 0))
        cap = nslots + nslots // 16 + 64
        self.tv = np.empty(4 * cap, dtype=np.int32)
        self.tn = np.empty(4 * cap, dtype=np.int32)
        self.ntri = _from_public(triangles, neighbors, n, self.tv, self.tn)
        self.ghost = m
        self.pub = np.full(cap, -1, dtype=np.int32)
        self.pub[:m] = np.arange(m, dtype=np.int32)
        self.inv = np.empty(cap, dtype=np.int32)
        self.inv[:m] = self.pub[:m]
        self.seen = np.zeros(cap, dtype=np.int32)
        self.serial = 0
        self.mark = np.zeros(cap, dtype=np.int32)         # removal's per-slot stamps
        self.stamp = 0
        self.queued = np.zeros(4 * cap, dtype=np.uint8)   # removal's flip-stack flags
        self.dirty = np.empty(cap, dtype=np.int32)
        self.m = m
        self.n = n
        extra = n // 16 + 16
        self._tri = np.empty((m + 2 * extra, 3), dtype=np.int32)
        self._tri[:m] = triangles
        self._nbr = np.empty((m + 2 * extra, 3), dtype=np.int32)
        self._nbr[:m] = neighbors
        self._pts = np.empty((n + extra, 2))
        self._pts[:n] = points
        self._vm = np.empty(n + extra, dtype=np.int32)
        self._vm[:n] = vertex_map
        self.magnitudes = _magnitudes(points)
        self.ndup = int(np.count_nonzero(vertex_map != np.arange(n)))
        self.vtri = np.empty(n + extra, dtype=np.int32)
        # start hints for the walk: about eight vertices per cell
        lo = points.min(axis=0)
        span = max(0.5 * points[:, 0].max() - 0.5 * lo[0], 0.5 * points[:, 1].max() - 0.5 * lo[1])
        side = max(1, int(np.sqrt(n / 8)))
        self.frame = np.array([lo[0], lo[1], side / span if span > 0 else 0.0, side])
        self.grid = np.full(side * side, -1, dtype=np.int32)
        _fill_grid(points, self.tv, self.ntri, self.grid, self.frame, self.vtri)
        self.hull = _hull(self.tv, self.tn, self.ghost)

    # the public views
    points = property(lambda self: self._pts[:self.n])
    vertex_map = property(lambda self: self._vm[:self.n])
    triangles = property(lambda self: self._tri[:self.m])
    neighbors = property(lambda self: self._nbr[:self.m])

    def _reserve(self, slots, rows, points):
        cap = self.tv.shape[0] // 4
        if slots > cap:
            new = max(slots, 2 * cap)
            for name in ("tv", "tn"):
                a = np.empty(4 * new, dtype=np.int32)
                a[:4 * self.ntri] = getattr(self, name)[:4 * self.ntri]
                setattr(self, name, a)
            pub = np.full(new, -1, dtype=np.int32)
            pub[:self.ntri] = self.pub[:self.ntri]
            self.pub = pub
            self.inv = _grown(self.inv, new, self.m)
            for name in ("seen", "mark"):
                a = np.zeros(new, dtype=np.int32)
                a[:cap] = getattr(self, name)
                setattr(self, name, a)
            self.queued = np.zeros(4 * new, dtype=np.uint8)
            self.dirty = np.empty(new, dtype=np.int32)
        self._tri = _grown(self._tri, rows, self.m)
        self._nbr = _grown(self._nbr, rows, self.m)
        self._pts = _grown(self._pts, points, self.n)
        self._vm = _grown(self._vm, points, self.n)
        self.vtri = _grown(self.vtri, points, self.n)

    def _next_serial(self):
        self.serial += 1
        if self.serial == np.iinfo(np.int32).max:
            self.seen[:] = 0
            self.serial = 1
        return self.serial

    def _sync(self, nd, serial):
        self.m, ghost = _sync_public(self.tv, self.tn, self.dirty, nd, self.seen, serial, self.pub,
                                     self.inv, self._tri, self._nbr, self.m)
        if ghost >= 0:
            # why: the ghost the hull walk starts from may be gone; a changed hull has a
            # changed ghost
            self.ghost = ghost

    def insert(self, new):
        """Append the rows ``new`` (validated (k, 2) float64) and insert them. Returns
        ``(dup_of, counters)``: for each new row the vertex it equals (or -1), and the
        counters ``INSERT_STAT_NAMES``. ``vertex_map`` of the new rows is left to the caller."""
        n = self.n
        k = new.shape[0]
        self._reserve(self.ntri + 2 * k + 8, self.m + 2 * k + 8, n + k)
        self._pts[n:n + k] = new
        self.n = n + k
        self._vm[n:n + k] = np.arange(n, n + k, dtype=np.int32)
        pts = self.points
        self.magnitudes = _magnitudes(np.concatenate([self.magnitudes, _magnitudes(new)]))
        keys = np.empty(k, dtype=np.int64)
        _hilbert_keys(new, keys)
        rows = np.argsort(keys, kind="stable") + n
        dup_of = np.full(n + k, -1, dtype=np.int32)
        counters = np.zeros(len(INSERT_STAT_NAMES), dtype=np.int64)
        serial = self._next_serial()
        kernel = insert_rows_ordinary if points_are_ordinary(self.magnitudes) \
            else insert_rows_any
        self.ntri, nd = kernel(pts, self.tv, self.tn, self.ntri, rows,
                               np.empty(n + k + 8, dtype=np.int32), counters, dup_of,
                               self.seen, serial, self.dirty, self.vtri, self.grid,
                               self.frame)
        self._sync(nd, serial)
        self.hull = _hull(self.tv, self.tn, self.ghost)
        self.ndup += int(np.count_nonzero(dup_of[n:] >= 0))
        return dup_of[n:], counters

    def relabel(self, newid):
        """Rename every vertex ``v`` to ``newid[v]`` (after a change of representatives)."""
        relabel(self.tv, self.ntri, self._tri, self.m, newid)
        _fill_grid(self.points, self.tv, self.ntri, self.grid, self.frame, self.vtri)
        self.hull = _hull(self.tv, self.tn, self.ghost)

    def hilbert_sorted(self, rows):
        """``rows`` in the Hilbert order of their points (locality for the kernels)."""
        keys = np.empty(rows.shape[0], dtype=np.int64)
        _hilbert_keys(self._pts[rows], keys)
        return rows[np.argsort(keys, kind="stable")]

    def remove(self, verts):
        """Remove the vertices ``verts`` (distinct int32 rows) and the rows merged into them;
        the rows are renumbered as ``removal_ids`` says. Returns ``(status, newid,
        counters)``; on ``LOW_DIMENSION`` (the rest is collinear) the object is left broken
        and must be dropped."""
        self._next_serial()
        status, free, nd, counters = remove_kernel(self, self.hilbert_sorted(verts))
        newid, src, dst = removal_ids(self.vertex_map, verts, self.ndup > 0)
        if status != 0:
            return status, newid, counters
        self._sync(nd, self.serial)
        self.ntri, self.ghost = compact(self.tv, self.tn, self.ntri, free, self.pub, self.inv,
                                        self.ghost, self.vtri)
        n = self.n
        old_map = self.vertex_map.copy() if self.ndup else None
        move_vertices(self.tv, self.tn, self._tri, self.pub, self.vtri, self._pts, self._vm,
                      src, dst)
        self.n = n - int(np.count_nonzero(newid < 0))
        if old_map is not None:
            # why: duplicates follow their vertex's new row, and a group whose smallest
            # row moved gets that row as its vertex
            kept = newid >= 0
            vm = np.empty(self.n, dtype=np.int64)
            vm[newid[kept]] = newid[old_map[kept]]
            smallest = np.arange(self.n)
            np.minimum.at(smallest, vm, np.arange(self.n))
            reps = np.nonzero((vm == np.arange(self.n)) & (smallest != np.arange(self.n)))[0]
            move_vertices(self.tv, self.tn, self._tri, self.pub, self.vtri, self._pts,
                          vm.astype(np.int32), reps, smallest[reps])
            self._vm[:self.n] = smallest[vm]
            self.ndup = int(np.count_nonzero(self.vertex_map != np.arange(self.n)))
        self.hull = _hull(self.tv, self.tn, self.ghost)
        return status, newid, counters
