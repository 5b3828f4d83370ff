"""Dynamic Delaunay triangulations: the state kept between operations, and batch insertion.

Insertion is the incremental algorithm of ``incremental.py`` (de Berg et al., *Computational
Geometry*, ch. 9: locate, split, Lawson flips) run on the arrays of a finished triangulation:
the batch is sorted along the Hilbert curve so each visibility walk (Devillers, Pion,
Teillaud 2002) starts next to its target, and incircle ties are broken by the same symbolic
perturbation, so the result is the unique Delaunay triangulation of the perturbed union, the
one ``delaunay`` builds from scratch. (The BRIO rounds of a construction bound its expected
flips; a batch small against the triangulation does not need them.) Vertex removal lives in
``dynamic_remove.py``.

``dynamic_state.Dynamic`` keeps, with room to grow by doubling:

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
                          _orient_ordinary, insert_vertex)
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
