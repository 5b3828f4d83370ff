"""Step-by-step traces of the construction algorithms, for teaching and debugging.

``trace(points, algorithm=...)`` runs the real kernel of the algorithm (``build/``) with an
event log (``build/tracelog.py``) and returns the events it recorded: each names what the
algorithm did (``kind``), the point concerned and the triangles it removed and added, so
that replaying the removals and additions from an empty set gives, event after event, the
triangles alive in the algorithm's own arrays and at the end exactly the triangulation it
returned (``Trace.state``). The kinds, by algorithm:

* incremental: start, locate, split-triangle / split-edge, legalize, flip, duplicate;
* dag: the same, with the history DAG's line tests (dag-test) before each locate;
* bowyer-watson: start, locate, cavity (the triangles in conflict and the star replacing
  them), duplicate;
* sweephull: start, hull-step (the point joined to the hull edges it sees), legalize, flip
  (points rounding puts inside the hull go through the incremental insertion);
* flip: start, hull-step and hull-flip (the lexicographic sweep), legalize, flip (Lawson);
* lifting: start, facet (the lifted hull's facets visible from the point replaced by the
  cone from it);
* divide-conquer: leaf, merge (the lower common tangent), merge-step (a cross edge of the
  rising bubble), delete-edge; it works on edges, so its events carry ``edges_added`` /
  ``edges_removed`` and the triangles are the faces those edges close or open;
* brute: empty-circle (a triple whose circle holds no other point).

Vertices are input rows (a duplicate's triangles use its representative, as
``Triangulation.vertex_map``); the algorithms' own vertices are negative: ``GHOST`` (-1)
closes the hull (a triangle ``(a, b, -1)`` lies outside the hull edge ``b -> a``; the lifting
map's vertical facets), and -2, -3, -4 are the history DAG's symbolic bounding vertices
p_-1, p_-2, p_-3.
"""
import importlib
from dataclasses import dataclass

import numpy as np

from ..build import tracelog as tl
from ..build.incremental import OK, STAT_NAMES, triangulate_sorted
from ..build.order import gather_rows, insertion_order
from ..predicates import orient2d
from .points import ALGORITHMS, _finish, as_points

__all__ = ["trace", "Trace", "Event", "TRACE_LIMIT"]

#: The largest number of points ``trace`` accepts (the log keeps every step).
TRACE_LIMIT = 5000

_OPS = {tl.REMOVED: "removed", tl.ADDED: "added", tl.TOUCHED: "touched",
        tl.EDGE_ADDED: "edges_added", tl.EDGE_REMOVED: "edges_removed"}


@dataclass(frozen=True)
class Event:
    """One step of a construction.

    Attributes
    ----------
    step : int
        Position in the trace (0-based).
    kind : str
        What the algorithm did (see the module docstring).
    vertex : int or None
        The input row concerned (the point being inserted, located, merged...), itself
        even when it duplicates another (the triangles and edges use the representative).
    edge : tuple of two ints or None
        The edge concerned: tested (legalize, dag-test: the line ``edge[0] -> edge[1]``),
        flipped (flip: the edge before the flip), split (split-edge), the new cross edge
        (merge, merge-step) or the deleted one (delete-edge); for a duplicate, ``(row it
        coincides with, None)``.
    info : int
        A count: walk steps (locate), 1 when the tested edge is illegal (legalize), cavity
        size (cavity), conflict points handed on (facet), 0 otherwise.
    removed, added : tuple of (a, b, c)
        Triangles (counter-clockwise vertex triples) the step removed and added.
    touched : tuple of (a, b, c)
        Triangles inspected without change (the triangle a walk or descent reached).
    edges_added, edges_removed : tuple of (a, b)
        Edges made and deleted (divide and conquer only).
    """
    step: int
    kind: str
    vertex: object
    edge: object
    info: int
    removed: tuple = ()
    added: tuple = ()
    touched: tuple = ()
    edges_added: tuple = ()
    edges_removed: tuple = ()


def _canon(t):
    """The rotation of triangle ``t`` starting at its smallest vertex (orientation kept)."""
    a, b, c = t
    if a <= b and a <= c:
        return (a, b, c)
    if b <= c:
        return (b, c, a)
    return (c, a, b)


class Trace:
    """The events of one construction, a sequence of :class:`Event`.

    Attributes
    ----------
    points : (n, 2) float64
        The input points.
    algorithm : str
    events : list of Event
    triangulation : Triangulation
        What the traced run returned (its ``stats`` are the run's counters).
    """

    def __init__(self, points, algorithm, events, triangulation):
        self.points = points
        self.algorithm = algorithm
        self.events = events
        self.triangulation = triangulation

    def __len__(self):
        return len(self.events)

    def __getitem__(self, k):
        return self.events[k]

    def __iter__(self):
        return iter(self.events)

    def __repr__(self):
        return (f"<Trace: {self.algorithm}, {len(self.events)} events, "
                f"{self.points.shape[0]} points>")

    def kinds(self):
        """``{kind: number of events}``."""
        out = {}
        for e in self.events:
            out[e.kind] = out.get(e.kind, 0) + 1
        return out

    def states(self, strict=False):
        """Yield ``(event, alive)`` after each event: ``alive`` is the set of triangles
        (rotated to start at their smallest vertex) alive then. The same set object is
        updated in place: copy it to keep it. ``strict``: raise ``RuntimeError`` when an
        event removes a triangle that is not alive or adds one that is."""
        alive = set()
        for e in self.events:
            for t in e.removed:
                c = _canon(t)
                if strict and c not in alive:
                    raise RuntimeError(f"step {e.step} ({e.kind}) removes {t}, not alive")
                alive.discard(c)
            for t in e.added:
                c = _canon(t)
                if strict and c in alive:
                    raise RuntimeError(f"step {e.step} ({e.kind}) adds {t}, already alive")
                alive.add(c)
            yield e, alive

    def state(self, k=None, real=False):
        """The triangles alive after the first ``k`` events (all of them when None), as a
        set of vertex triples rotated to start at their smallest vertex; ``real``: only
        those of input points (no ghost or symbolic vertex)."""
        k = len(self.events) if k is None else k
        alive = set()
        if k > 0:
            for e, alive in self.states():
                if e.step == k - 1:
                    break
        if real:
            return {t for t in alive if t[0] >= 0}
        return set(alive)

    def replay(self):
        """Replay every event strictly; returns the real triangles at the end as a sorted
        (m, 3) int32 array of rotated triples (compare with ``triangulation.triangles``)."""
        alive = set()
        for _, alive in self.states(strict=True):
            pass
        real = sorted(t for t in alive if t[0] >= 0)
        return np.array(real, dtype=np.int32).reshape(-1, 3)


def trace(points, algorithm="incremental", *, max_points=TRACE_LIMIT):
    """Run a construction algorithm step by step, recording what it does.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        As for ``delaunay``; at most ``max_points`` rows (the trace keeps every step).
    algorithm : str
        One of ``ALGORITHMS`` (see ``delaunay``).
    max_points : int
        The size limit (default ``TRACE_LIMIT``).

    Returns
    -------
    Trace
        The events, in order, and the triangulation the run returned. Replaying them
        (``Trace.replay()``) gives exactly its triangles.

    Examples
    --------
    >>> import pydelaunay
    >>> tr = pydelaunay.trace([[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> [e.kind for e in tr]
    ['start', 'locate', 'split-triangle', 'legalize', 'legalize', 'legalize']
    >>> tr[2].vertex, tr[2].removed, tr[2].added    # point 2 outside the hull edge 3 -> 0
    (2, ((0, 3, -1),), ((0, 3, 2), (3, -1, 2), (-1, 0, 2)))
    >>> tr.replay().tolist()
    [[0, 1, 3], [0, 3, 2]]
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(map(repr, ALGORITHMS))}; "
                         f"got {algorithm!r}")
    pts = as_points(points)
    n = pts.shape[0]
    if n > max_points:
        raise ValueError(f"trace: {n} points is too many to trace (the limit is "
                         f"{max_points}: every step is kept); trace a sample")
    capacity = 64 * n + 64
    while True:
        log = tl.new_log(capacity)
        result = _run(algorithm, pts, log)
        if tl.rows_used(log) < log.shape[0]:
            break
        capacity = tl.rows_used(log) + 1     # the kernels are deterministic: this fits
    tri = _finish(pts, *result)
    tri.algorithm = algorithm
    events = _events(log, tri.vertex_map, pts if algorithm == "divide-conquer" else None)
    return Trace(pts, algorithm, events, tri)


def _run(algorithm, pts, log):
    if algorithm == "incremental":
        # as ``points._run_incremental``, with the log
        order = insertion_order(pts)
        status, triangles, neighbors, hull, dup_of, counters = triangulate_sorted(
            gather_rows(pts, order), order.astype(np.int32), log)
        stats = {name: int(v) for name, v in zip(STAT_NAMES, counters)}
        dup_rows = np.full(pts.shape[0], -1, dtype=np.int64)
        hits = np.nonzero(dup_of >= 0)[0]
        dup_rows[order[hits]] = order[dup_of[hits]]
        if status == OK:
            stats["triangles_destroyed"] = (stats["triangles_created"] - triangles.shape[0]
                                            - hull.size)
        return status, triangles, neighbors, hull, dup_rows, stats
    module = importlib.import_module("..build." + algorithm.replace("-", "_"), __package__)
    return module.triangulate(pts, log=log)


def _events(log, vertex_map, pts):
    """The Event list of a relabelled ``log``; ``vertex_map`` maps triangle and edge
    vertices to their representatives; ``pts`` given: derive the triangles of the edge
    records (divide and conquer)."""
    rows = log[1:tl.rows_used(log) + 1].tolist()
    vm = vertex_map.tolist()
    faces = _Faces(pts) if pts is not None else None

    def v(x):
        return vm[x] if x >= 0 else x      # ghosts, symbolic vertices and NONE stay

    def none(x):
        return None if x == tl.NONE else x

    events = []
    head = None
    parts = None

    def close():
        if head is not None:
            kind, vertex, e0, e1, info = head
            edge = None if e0 == tl.NONE and e1 == tl.NONE else (none(v(e0)), none(v(e1)))
            events.append(Event(len(events), tl.KINDS[kind], none(vertex), edge, info,
                                **{k: tuple(p) for k, p in parts.items()}))

    for row in rows:
        code = row[0]
        if code > 0:
            close()
            head = row
            parts = {name: [] for name in _OPS.values()}
            continue
        if code in (tl.EDGE_ADDED, tl.EDGE_REMOVED):
            e = (v(row[1]), v(row[2]))
            parts[_OPS[code]].append(e)
            if faces is not None:
                if code == tl.EDGE_ADDED:
                    parts["added"].extend(faces.add(*e))
                else:
                    parts["removed"].extend(faces.remove(*e))
            continue
        parts[_OPS[code]].append((v(row[1]), v(row[2]), v(row[3])))
    close()
    return events


class _Faces:
    """The triangular faces of a planar straight-line graph under edge insertions and
    deletions: a 3-cycle is a face when no point lies strictly inside it (planarity then
    leaves no edge inside). Exact orient2d on the points in its bounding box."""

    def __init__(self, pts):
        self.pts = pts
        self.adj = {}
        self.alive = set()

    def _empty(self, a, b, c):
        p = self.pts
        tri = p[[a, b, c]]
        lo = tri.min(axis=0)
        hi = tri.max(axis=0)
        box = np.nonzero(np.all((p > lo) & (p < hi), axis=1))[0]
        for i in box.tolist():
            x, y = p[i]
            if (orient2d(*p[a], *p[b], x, y) > 0 and orient2d(*p[b], *p[c], x, y) > 0
                    and orient2d(*p[c], *p[a], x, y) > 0):
                return False
        return True

    def add(self, a, b):
        new = []
        p = self.pts
        for c in self.adj.get(a, set()) & self.adj.get(b, set()):
            s = orient2d(*p[a], *p[b], *p[c])
            if s == 0:
                continue
            t = (a, b, c) if s > 0 else (b, a, c)
            if self._empty(*t):
                new.append(t)
                self.alive.add(_canon(t))
        self.adj.setdefault(a, set()).add(b)
        self.adj.setdefault(b, set()).add(a)
        return new

    def remove(self, a, b):
        self.adj[a].discard(b)
        self.adj[b].discard(a)
        gone = [t for t in self.alive if a in t and b in t]
        for t in gone:
            self.alive.discard(t)
        return gone
