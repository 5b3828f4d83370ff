"""Which triangles of a constrained triangulation form the domain: the outside eaten up
to the segments (Triangle without ``-c``) or the even-odd rule across rings, hole seeds,
and region seeds with their attributes and area bounds; the warnings for seeds that do
not do what they were meant to. Used by :func:`triangulation.mesh.triangulate`."""
import warnings

import numpy as np

from ..constrain import regions as reg
from ..constrain.extract import first_real


class DomainWarning(UserWarning):
    """A hole or region seed that does not do what it was meant to (outside the domain, on a
    segment, or a hole whose boundary is open), or rings that do not close."""


def _centroid(I, t):
    # (in Python floats: the same sum in the same order and the same division as numpy's
    # mean of the three rows, at a tenth of its cost on a small call)
    a, b, c = I.pts[I.tv[4 * t:4 * t + 3]].tolist()
    return ((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3)


def _classify(I, hole_pts, region_rows, convex_hull, fill, toggles):
    """``state`` per internal slot (0: kept, no region; 1: removed; 2 + r: region r), the
    attribute and area bound per state, the hole seeds that took effect and those whose
    flood escaped through an open boundary."""
    state = np.zeros(I.ntri, dtype=np.int32)
    queue = np.empty(I.ntri, dtype=np.int32)
    ghost = int(reg.first_ghost(I.tv, I.ntri))
    if fill == "evenodd":
        comp = np.empty(I.ntri, dtype=np.int32)
        ncomp = reg.label_components(I.tv, I.tn, I.tc, I.ntri, comp, queue)
        outside = int(comp[ghost])
        pairs = np.empty((int(np.count_nonzero(I.tc[:4 * I.ntri] >= 0)), 3), dtype=np.int64)
        npairs = reg.component_edges(I.tv, I.tn, I.tc, I.ntri, comp, pairs)
        pairs = pairs[:npairs]
        flips = np.ones(npairs, dtype=np.int64) if toggles is None else toggles[pairs[:, 2]]
        keep = _parity(ncomp, outside, pairs[:, :2], flips)
        keep[outside] = False
        state = np.where(keep[comp], 0, 1).astype(np.int32)
    elif not convex_hull:
        # Triangle without -c: eat from the outside up to the segments
        reg.flood_outside(I.tv, I.tn, I.tc, I.ntri, ghost, state, 1, queue)
    start = int(I.vt[0]) >> 2
    if reg.is_ghost(I.tv, start):
        start = first_real(I.tv, I.ntri)
    rng = np.array([0x2545F4914F6CDD1D], dtype=np.uint64)
    effective = []
    escaped = []
    for i, (x, y) in enumerate(hole_pts):
        t = _seed_slot(I, x, y, start, rng, "hole", i)
        if t is None:
            continue
        if state[t] == 1:
            warnings.warn(f"hole {i} at ({x!r}, {y!r}): it lies outside the domain; ignored",
                          DomainWarning, stacklevel=4)
            continue
        _, open_boundary = reg.flood(I.tv, I.tn, I.tc, I.ntri, t, state, 1, queue)
        if open_boundary:
            warnings.warn(f"hole {i} at ({x!r}, {y!r}): its flood reaches the convex hull: the "
                          "hole's boundary is open, and the triangles it reaches are removed",
                          DomainWarning, stacklevel=4)
            escaped.append(i)
        effective.append(i)
    attr = np.zeros(2 + region_rows.shape[0])
    area = np.full(2 + region_rows.shape[0], np.nan)
    for i, row in enumerate(region_rows):
        t = _seed_slot(I, row[0], row[1], start, rng, "region", i)
        if t is None:
            continue
        if state[t] == 1:
            warnings.warn(f"region {i} at ({row[0]!r}, {row[1]!r}) lies outside the domain "
                          "(or in a hole); ignored", DomainWarning, stacklevel=4)
            continue
        if state[t] >= 2:
            continue          # why: a second seed in a region already seeded; the first wins
        reg.flood(I.tv, I.tn, I.tc, I.ntri, t, state, 2 + i, queue)
        attr[2 + i] = row[2]
        if row.size > 3 and np.isfinite(row[3]) and row[3] > 0:
            area[2 + i] = row[3]
    return state, attr, area, np.array(effective, dtype=np.int64), escaped


def _parity(ncomp, outside, pairs, flips):
    """Even-odd classification of the components from the outside one: crossing a piece of
    segment ``s`` flips inside and outside when ``flips`` says so (1), not when 0 (a segment
    shared by two touching polygons, or a line that bounds nothing)."""
    parity = np.full(ncomp, -1, dtype=np.int64)
    parity[outside] = 0
    adj = [[] for _ in range(ncomp)]
    for (u, w), f in zip(pairs.tolist(), flips.tolist()):
        if u != w:
            adj[u].append((w, f))
            adj[w].append((u, f))
    todo = [outside]
    while todo:
        u = todo.pop()
        for w, f in adj[u]:
            if parity[w] < 0:
                parity[w] = parity[u] ^ f
                todo.append(w)
            elif parity[w] != parity[u] ^ f:
                warnings.warn("fill='evenodd': the segments do not bound consistent regions "
                              "(a ring is open or rings overlap): some regions are ambiguous",
                              DomainWarning, stacklevel=5)
                return parity == 1
    return parity == 1


def _seed_slot(I, x, y, start, rng, kind, i):
    seeds = np.array([[x, y]], dtype=np.float64)
    out_t = np.empty(1, dtype=np.int64)
    out_z = np.empty(1, dtype=np.int64)
    kernel = reg.locate_seeds_ordinary if I.ordinary else reg.locate_seeds_any
    kernel(I.pts, I.tv, I.tn, I.ntri, seeds, start, out_t, out_z, rng)
    t, z = int(out_t[0]), int(out_z[0])
    if z == -1:
        warnings.warn(f"{kind} {i} at ({x!r}, {y!r}) lies outside the convex hull of the "
                      "vertices; ignored", DomainWarning, stacklevel=5)
        return None
    if z == 2 or z == -2:
        warnings.warn(f"{kind} {i} at ({x!r}, {y!r}) lies on a vertex: it does not say which "
                      "side it is on; ignored", DomainWarning, stacklevel=5)
        return None
    if z >= 10:
        c = 4 * t + (z - 10)
        if I.tc[c] >= 0:
            warnings.warn(f"{kind} {i} at ({x!r}, {y!r}) lies on a segment: it does not say "
                          "which side it is on; ignored", DomainWarning, stacklevel=5)
            return None
    return t
