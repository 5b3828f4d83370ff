"""Dynamic Delaunay triangulations: the state kept between operations, and batch insertion.

Insertion is the incremental algorithm of ``incremental.py`` (de Berg et al., *Computational
Geometry*, ch. 9: locate, split, Lawson flips) run on the arrays of a finished triangulation:
the batch is sorted along the Hilbert curve so each visibility walk (Devillers, Pion,
Teillaud 2002) starts next to its target, and incircle ties are broken by the same symbolic
perturbation, so the result is the unique Delaunay triangulation of the perturbed union, the
one ``delaunay`` builds from scratch. (The BRIO rounds of a construction bound its expected
flips; a batch small against the triangulation does not need them.) Vertex removal lives in
``dynamic_remove.py``.

``Dynamic`` keeps, with room to grow by doubling:

* the ghost-closed internal arrays (``mesh/topology.py``) with vertex ids equal to point rows;
* the public arrays, updated in place: every kernel lists the slots it touched ("dirty"), and
  ``_sync_public`` rewrites only their rows, so an operation costs time in proportion to its
  own size, not to the triangulation's. ``pub[slot]`` is a slot's public row (-1 for ghosts
  and free slots) and ``inv[row]`` its slot; a vanished row is filled by the last one.
"""
import numpy as np
from numba import njit

from ..mesh.topology import GHOST, link, nxt, prv
from .incremental import (STAT_NAMES, _incircle_any, _incircle_ordinary, _orient_any,
                          _orient_ordinary, insert_vertex, points_are_ordinary)
from .order import HILBERT_BITS, _hilbert_index

FREE = -2            # tv[4*t] of a slot freed by a removal, until the slots are compacted
INSERT_STAT_NAMES = STAT_NAMES


@njit(cache=True)
def _from_public(triangles, neighbors, nv, tv, tn):
    """Fill ``tv``/``tn`` from valid public arrays (vertex ids = rows < ``nv``): the real
    triangles in their order, then one ghost per hull edge. Returns the slot count."""
    m = triangles.shape[0]
    ghost_at = np.full(nv, -1, dtype=np.int32)      # hull vertex -> ghost whose vertex 0 it is
    g = m
    for t in range(m):
        for k in range(3):
            tv[4 * t + k] = triangles[t, k]
        tv[4 * t + 3] = GHOST
        tn[4 * t + 3] = -1
    for t in range(m):
        for k in range(3):
            u = neighbors[t, k]
            if u >= 0:
                for j in range(3):
                    if neighbors[u, j] == t:
                        tn[4 * t + k] = 4 * u + j
                        break
                continue
            # hull edge a -> b (counter-clockwise in t): the ghost (b, a, GHOST) lies beyond it
            a = triangles[t, nxt(k)]
            b = triangles[t, prv(k)]
            tv[4 * g] = b
            tv[4 * g + 1] = a
            tv[4 * g + 2] = GHOST
            tv[4 * g + 3] = GHOST
            tn[4 * g + 3] = -1
            link(tn, 4 * t + k, 4 * g + 2)
            ghost_at[b] = g
            g += 1
    # ghost (x, y, GHOST): its edge y-GHOST (corner 0) is shared with the ghost (y, z, GHOST),
    # where it is the edge opposite z (corner 1)
    for h in range(m, g):
        y = tv[4 * h + 1]
        link(tn, 4 * h, 4 * ghost_at[y] + 1)
    return g


@njit(cache=True, inline="always")
def is_real(tv, t):
    return tv[4 * t] >= 0 and tv[4 * t + 1] >= 0 and tv[4 * t + 2] >= 0


@njit(cache=True, inline="always")
def touch(s, seen, serial, dirty, nd):
    """Append slot ``s`` to ``dirty`` once per operation ``serial``; returns the new count."""
    if seen[s] != serial:
        seen[s] = serial
        dirty[nd] = s
        nd += 1
    return nd


@njit(cache=True)
def _sync_public(tv, tn, dirty, nd, seen, serial, pub, inv, triangles, neighbors, m):
    """Bring the public rows up to date after the slots ``dirty[:nd]`` changed their vertices.
    A slot whose neighbours alone changed (beyond the changed region) need not be listed:
    each listed row writes itself into its neighbours' rows. Returns the row count and a
    ghost slot among the listed ones (or -1)."""
    # rows of slots that are no longer real triangles are filled by the last row
    i = 0
    while i < nd:
        s = dirty[i]
        i += 1
        r = pub[s]
        if r < 0 or is_real(tv, s):
            continue
        pub[s] = -1
        m -= 1
        if r != m:
            moved = inv[m]
            inv[r] = moved
            pub[moved] = r
            nd = touch(moved, seen, serial, dirty, nd)
    for i in range(nd):
        s = dirty[i]
        if pub[s] < 0 and is_real(tv, s):
            pub[s] = m
            inv[m] = s
            m += 1
    ghost = -1
    for i in range(nd):
        s = dirty[i]
        r = pub[s]
        if r < 0:
            if tv[4 * s] == FREE:
                continue
            # a ghost: the real triangles beside it are on the hull there
            ghost = s
        for k in range(3):
            c = tn[4 * s + k]
            u = pub[c >> 2]
            if r >= 0:
                triangles[r, k] = tv[4 * s + k]
                neighbors[r, k] = u
            if u >= 0:
                neighbors[u, c & 3] = r
    return m, ghost


@njit(cache=True)
def _hull(tv, tn, ghost):
    """The hull loop (counter-clockwise from its smallest vertex) by walking the ghosts from
    the ghost slot ``ghost``: the ghost (a, b, GHOST) lies beyond the hull edge b -> a and
    the next ghost along the hull is across its edge GHOST - a."""
    g = ghost
    k = 0
    while tv[4 * g + k] != GHOST:
        k += 1
    h = 0
    while True:
        h += 1
        c = tn[4 * g + prv(k)]     # across the edge GHOST - a (a after GHOST)
        g = c >> 2
        k = 0
        while tv[4 * g + k] != GHOST:
            k += 1
        if g == ghost:
            break
    hull = np.empty(h, dtype=np.int32)
    first = 0
    for i in range(h):
        hull[i] = tv[4 * g + prv(k)]       # b, the start of the hull edge b -> a
        if hull[i] < hull[first]:
            first = i
        c = tn[4 * g + prv(k)]
        g = c >> 2
        k = 0
        while tv[4 * g + k] != GHOST:
            k += 1
    return np.roll(hull, -first)


@njit(cache=True)
def _hilbert_keys(pts, keys):
    lo_x = pts[:, 0].min()
    lo_y = pts[:, 1].min()
    span = max(0.5 * pts[:, 0].max() - 0.5 * lo_x, 0.5 * pts[:, 1].max() - 0.5 * lo_y)
    top = (1 << HILBERT_BITS) - 1
    scale = 0.5 * top / span if span > 0.0 else 0.0
    for i in range(pts.shape[0]):
        qx = min(max(int((0.5 * pts[i, 0] - 0.5 * lo_x) * scale), 0), top)
        qy = min(max(int((0.5 * pts[i, 1] - 0.5 * lo_y) * scale), 0), top)
        keys[i] = _hilbert_index(qx, qy)


@njit(cache=True)
def _magnitudes(pts):
    """``[[largest, smallest nonzero]]`` absolute coordinate (zeros when all are zero): the
    two numbers ``points_are_ordinary`` depends on."""
    high = 0.0
    low = np.inf
    flat = pts.ravel()
    for i in range(flat.shape[0]):
        a = abs(flat[i])
        high = max(high, a)
        if a != 0.0:
            low = min(low, a)
    out = np.zeros((1, 2))
    if high > 0.0:
        out[0, 0] = high
        out[0, 1] = low
    return out


@njit(cache=True, inline="always")
def grid_cell(grid, frame, x, y):
    """The cell of ``grid`` (a side x side array of slots, flattened; ``frame`` = (x0, y0,
    scale, side)) holding (x, y), clamped to the border."""
    side = frame[3]
    qx = (0.5 * x - 0.5 * frame[0]) * frame[2]
    qy = (0.5 * y - 0.5 * frame[1]) * frame[2]
    qx = min(qx, side - 1.0) if qx >= 0.0 else 0.0
    qy = min(qy, side - 1.0) if qy >= 0.0 else 0.0
    return int(qx) + int(side) * int(qy)


@njit(cache=True)
def _fill_grid(pts, tv, ntri, grid, frame, vtri):
    """Point every grid cell at a real triangle with a vertex in it (where there is one) and
    ``vtri[v]`` at a corner of each vertex."""
    for t in range(ntri):
        for k in range(3):
            v = tv[4 * t + k]
            if v >= 0:
                vtri[v] = 4 * t + k
        if is_real(tv, t):
            v = tv[4 * t]
            grid[grid_cell(grid, frame, pts[v, 0], pts[v, 1])] = t


@njit(cache=True, _nrt=False, inline="always")
def _insert_rows(pts, tv, tn, ntri, rows, stack, stats, dup_of, seen, serial, dirty, vtri,
                 grid, frame, orient, incircle):
    start = 0
    while not is_real(tv, start):
        start += 1
    nd = 0
    for i in range(rows.shape[0]):
        p = rows[i]
        # jump: start the walk from the triangle last seen in p's grid cell when it is still
        # a real one (any real triangle is a valid start), else from the previous point
        cell = grid_cell(grid, frame, pts[p, 0], pts[p, 1])
        hint = grid[cell]
        if 0 <= hint < ntri and is_real(tv, hint):
            start = hint
        ntri, start = insert_vertex(pts, tv, tn, ntri, p, start, stack, stats, dup_of,
                                    orient, incircle)
        grid[cell] = start
        if dup_of[p] >= 0:
            continue
        # every slot the insertion changed is in the star of p; the triangles across its
        # link only got new neighbours, which the star's rows write back into theirs
        k = 0
        while tv[4 * start + k] != p:
            k += 1
        c0 = 4 * start + k
        c = c0
        while True:
            t = c >> 2
            nd = touch(t, seen, serial, dirty, nd)
            for j in range(3):
                w = tv[4 * t + j]
                if w >= 0:
                    vtri[w] = 4 * t + j
            e = tn[4 * t + nxt(c & 3)]
            c = (e & ~3) + nxt(e & 3)
            if c == c0:
                break
    return ntri, nd


@njit(cache=True, _nrt=False)
def insert_rows_ordinary(pts, tv, tn, ntri, rows, stack, stats, dup_of, seen, serial, dirty,
                         vtri, grid, frame):
    """Insert the rows ``rows`` of ``pts`` in that order into the Delaunay triangulation
    ``tv``/``tn`` (``ntri`` slots used, room for 2 more per row; ``stack`` of len(pts) + 8),
    listing the slots changed in ``dirty``, keeping ``vtri`` (a corner of each vertex) and
    the walk's start hints ``grid`` (see ``grid_cell``) current. Precondition: ``points_are_ordinary(pts)``.
    Returns ``(ntri, dirty count)``; a row equal to a vertex is recorded in ``dup_of[row]``
    (that vertex) and not inserted."""
    return _insert_rows(pts, tv, tn, ntri, rows, stack, stats, dup_of, seen, serial, dirty,
                        vtri, grid, frame, _orient_ordinary, _incircle_ordinary)


@njit(cache=True, _nrt=False)
def insert_rows_any(pts, tv, tn, ntri, rows, stack, stats, dup_of, seen, serial, dirty, vtri,
                    grid, frame):
    """``insert_rows_ordinary`` for any finite points."""
    return _insert_rows(pts, tv, tn, ntri, rows, stack, stats, dup_of, seen, serial, dirty,
                        vtri, grid, frame, _orient_any, _incircle_any)


@njit(cache=True)
def compact(tv, tn, ntri, free, pub, inv, ghost, vtri):
    """Close the ``free`` slots (marked ``FREE``) by moving the last triangles into them,
    keeping ``pub``/``inv``, ``vtri`` and the ghost slot ``ghost`` current. Returns
    ``(ntri, ghost)``."""
    nfree = free.shape[0]
    keep = ntri - nfree
    src = ntri - 1
    for i in range(nfree):
        s = free[i]
        if s >= keep:
            continue
        while tv[4 * src] == FREE:
            src -= 1
        # src >= keep holds a live triangle: move it into the hole s
        for k in range(4):
            tv[4 * s + k] = tv[4 * src + k]
        for k in range(3):
            link(tn, 4 * s + k, tn[4 * src + k])
            if tv[4 * s + k] >= 0:
                vtri[tv[4 * s + k]] = 4 * s + k
        tn[4 * s + 3] = -1
        pub[s] = pub[src]
        pub[src] = -1
        if pub[s] >= 0:
            inv[pub[s]] = s
        if ghost == src:
            ghost = s
        tv[4 * src] = FREE
        src -= 1
    return keep, ghost


def removal_ids(vertex_map, verts, has_duplicates):
    """The renumbering of a removal: the rows removed (``verts`` and the rows merged into
    them), then the kept rows beyond the new end fill the holes below it, in order.

    Returns ``(newid, src, dst)``: ``newid`` (n,) int64 the old -> new map (-1: removed),
    and the rows ``src`` that move to ``dst``. Costs O(len(verts)) plus one O(n) map.
    """
    n = vertex_map.shape[0]
    if has_duplicates:
        removed = np.nonzero(np.isin(vertex_map, verts))[0]
    else:
        removed = np.sort(verts.astype(np.int64))
    end = n - removed.size
    newid = np.arange(n, dtype=np.int64)
    newid[removed] = -1
    dst = removed[removed < end]
    src = np.arange(end, n)[newid[end:] >= 0]
    newid[src] = dst
    return newid, src, dst


@njit(cache=True)
def move_vertices(tv, tn, triangles, pub, vtri, points, vertex_map, src, dst):
    """Move row ``src[i]`` to ``dst[i]`` (a row no vertex uses): its point, and when it is a
    vertex (``vertex_map[src[i]] == src[i]``) its name in the internal and public triangles
    (walking its star from ``vtri``) and its ``vtri``."""
    for i in range(src.shape[0]):
        f = src[i]
        h = dst[i]
        points[h, 0] = points[f, 0]
        points[h, 1] = points[f, 1]
        if vertex_map[f] != f:
            continue
        c0 = vtri[f]
        c = c0
        while True:
            t = c >> 2
            tv[c] = h
            r = pub[t]
            if r >= 0:
                triangles[r, c & 3] = h
            e = tn[4 * t + nxt(c & 3)]
            c = (e & ~3) + nxt(e & 3)
            if c == c0:
                break
        vtri[h] = c0


@njit(cache=True)
def relabel(tv, ntri, triangles, m, newid):
    """Replace every vertex ``v`` by ``newid[v]`` in the internal and public triangles."""
    for t in range(ntri):
        for k in range(3):
            v = tv[4 * t + k]
            if v >= 0:
                tv[4 * t + k] = newid[v]
    for r in range(m):
        for k in range(3):
            triangles[r, k] = newid[triangles[r, k]]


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
        from .dynamic_remove import remove_kernel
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
