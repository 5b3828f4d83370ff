"""The derived structures of a Delaunay triangulation as methods: the Voronoi diagram (clipped
to a box or a polygon), proximity graphs, point location, nearest-vertex and natural-neighbour
queries, and factories of the interpolators and the density estimator (``interpolate.py``).

The kernels live in ``pydelaunay.derive``; this module validates input, picks the kernel for
the triangulation's dimension and wraps the flat results.  Nothing is cached on the object
(the triangulation may be edited in place), so each call recomputes what it needs in linear
time.
"""
from concurrent.futures import ThreadPoolExecutor
from functools import partial

import numpy as np

from ..build.incremental import points_are_ordinary
from ..build.parallel import run_in_pool
from ..derive import clip as _clip
from ..derive import graphs as _graphs
from ..derive import locate as _locate
from ..derive import voronoi as _voronoi
from ..derive.fans import adjacency, fan_starts, sort_edges, unique_edges

from .voronoi_diagram import CellList, Voronoi, attach_cells, clip_region

__all__ = ["Voronoi", "CellList"]

#: the fewest triangles for which ``voronoi()`` uses more than one thread
VORONOI_PARALLEL_MIN = 100_000


def _as_queries(xy):
    arr = np.asarray(xy, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise ValueError(f"query points must have shape (..., 2), got {arr.shape}")
    flat = np.ascontiguousarray(arr.reshape(-1, 2))
    bad = ~np.isfinite(flat).all(axis=1)
    if bad.any():
        row = int(np.nonzero(bad)[0][0])
        raise ValueError(f"query point {row} = {tuple(flat[row].tolist())} is not finite")
    return flat, arr.shape[:-1]


class _Derived:
    """Mixin of :class:`Triangulation`: Voronoi diagram, proximity graphs, queries."""

    # -- shared views -----------------------------------------------------------------------
    def _require_delaunay(self, what):
        if getattr(self, "segments", None) is not None:
            raise TypeError(f"{what} needs an unconstrained Delaunay triangulation; for a "
                            "constrained Mesh use pydelaunay.delaunay(mesh.points) (and "
                            "voronoi(clip=mesh) to clip to its domain)")

    def _graph_edges(self):
        """Every Delaunay edge once (i < j) and, in dimension 2, the (triangle, corner) it
        was taken from."""
        if self.dimension == 2:
            return unique_edges(self.triangles, self.neighbors)
        edges = np.ascontiguousarray(self.edges, dtype=np.int32).reshape(-1, 2)
        return np.sort(edges, axis=1).astype(np.int32), None

    def _graph_result(self, edges, sparse):
        edges = sort_edges(edges)
        if not sparse:
            return edges
        try:
            from scipy.sparse import csr_matrix
        except ImportError:
            raise ImportError("sparse=True needs scipy (pip install scipy)") from None
        n = self.points.shape[0]
        d = self.points[edges[:, 1]] - self.points[edges[:, 0]]
        w = np.hypot(d[:, 0], d[:, 1])
        rows = np.concatenate([edges[:, 0], edges[:, 1]])
        cols = np.concatenate([edges[:, 1], edges[:, 0]])
        return csr_matrix((np.concatenate([w, w]), (rows, cols)), shape=(n, n))

    def _ordinary_with(self, q):
        """Whether the points and the queries together suit the fast exact predicates."""
        return bool(points_are_ordinary(np.concatenate([self.points, q])))

    def _adjacency(self):
        edges, _ = self._graph_edges()
        return adjacency(edges, self.points.shape[0])

    # -- Voronoi ----------------------------------------------------------------------------
    def voronoi(self, clip=None, workers=None):
        """The Voronoi diagram, dual of this Delaunay triangulation.

        Parameters
        ----------
        clip : None, (xmin, ymin, xmax, ymax), shapely (Multi)Polygon, list of rings or Mesh
            Clip the cells: to an axis-parallel box (numba, linear time), or to a polygon
            with holes (a shapely geometry; a list of (k, 2) rings, the first the outer
            boundary and the others holes; or a ``Mesh``, meaning the union of its
            triangles), which needs shapely.
        workers : int, optional
            Threads for a large diagram: ``None`` (default) all usable cores, ``1`` this
            thread only; the result does not depend on it.

        Returns
        -------
        Voronoi
            With ``cells`` when ``clip`` is given.  Cocircular Delaunay triangles (exact
            incircle == 0 across their edge) share one Voronoi vertex, so the diagram is the
            true dual of the Delaunay subdivision.  A merged duplicate point shares its
            representative's region and gets an empty cell.
        """
        from .points import _workers
        self._require_delaunay("voronoi()")
        workers = _workers(workers)
        n = self.points.shape[0]
        box, geometry = clip_region(clip)
        if self.dimension == 2:
            vor, cells = self._voronoi_2d(box, workers)
        else:
            vor = self._voronoi_low()
            if box is not None:
                chain = np.nonzero(self.vertex_map == np.arange(n))[0].astype(np.int32)
                if self.dimension == 1:
                    chain = np.concatenate([self.edges[:, 0],
                                            self.edges[-1:, 1]]).astype(np.int32)
                cells = _clip.chain_cells(self.points, chain, n, box)
        if box is None:
            return vor
        return attach_cells(vor, cells, box, geometry)

    def _voronoi_2d(self, box, workers):
        p, tri, nbr = self.points, self.triangles, self.neighbors
        ordinary = points_are_ordinary(p)
        middle = np.zeros(2) if box is None else 0.5 * (box[:2] + box[2:])
        parts = workers if tri.shape[0] >= VORONOI_PARALLEL_MIN else 1
        pool = ThreadPoolExecutor(parts - 1) if parts > 1 else None
        run = _clip.run_serial if pool is None else partial(run_in_pool, pool)
        try:
            centers, rp, rv, rd, cocircular, reach = _voronoi.dual_pass(
                p, tri, nbr, middle, ordinary, run, parts)
            if cocircular:
                # why: exactly cocircular edges: their triangles share one Voronoi vertex
                group, first = _voronoi.cocircular_groups(p, tri, nbr, ordinary)
                centers = _voronoi.circumcenters(p, tri, first)
                rp, rv, rd = _voronoi.ridges(p, tri, nbr, group)
                rim = group[np.nonzero((nbr < 0).any(axis=1))[0]]
                reach = float(np.hypot(*(centers[rim] - middle).T).max())
            else:
                group = np.arange(tri.shape[0], dtype=np.int32)
            far = 0.0
            if box is not None:
                half_diagonal = 0.5 * float(np.hypot(box[2] - box[0], box[3] - box[1]))
                # far enough that every chord between far points passes outside the box
                far = 4.0 * (reach + half_diagonal)
            rb, rl, reg, cb, cl, xy = _clip.fan_cells(p, tri, nbr, group, centers, box, far,
                                                      box is not None, run, parts)
        finally:
            if pool is not None:
                pool.shutdown()
        vor = Voronoi(p, centers, group, rp, rv, rd, self.vertex_map.copy(), rb, rl, reg)
        return vor, CellList(cb, cl, xy, rb, reg, centers)

    def _voronoi_low(self):
        n = self.points.shape[0]
        reps = self.vertex_map == np.arange(n)
        rp = sort_edges(self.edges) if self.dimension == 1 else np.empty((0, 2), np.int32)
        rd = np.zeros((rp.shape[0], 2))
        if rp.shape[0]:
            a, b = self.points[self.hull[0]], self.points[self.hull[1]]
            d = np.array([b[1] - a[1], a[0] - b[0]])
            rd[:] = d / np.hypot(d[0], d[1])
        begin = np.cumsum(reps) - reps
        flat = np.full(int(reps.sum()), -1, dtype=np.int32)
        return Voronoi(self.points, np.empty((0, 2)), np.empty(0, np.int32), rp,
                       np.full((rp.shape[0], 2), -1, np.int32), rd, self.vertex_map.copy(),
                       begin, reps.astype(np.int64), flat)

    # -- proximity graphs -------------------------------------------------------------------
    def emst(self, sparse=False):
        """Euclidean minimum spanning tree of the distinct points (Kruskal on the Delaunay
        edges, which contain it).

        Returns an (n_distinct - 1, 2) int32 array of edges (i < j, rows sorted), or with
        ``sparse=True`` a symmetric scipy.sparse CSR matrix of the edge lengths.  Merged
        duplicates are not in any graph (their representative is).
        """
        self._require_delaunay("emst()")
        edges, _ = self._graph_edges()
        if edges.shape[0] == 0:
            return self._graph_result(edges, sparse)
        w = _graphs.squared_lengths(self.points, edges)
        order = _graphs.argsort_nonnegative(np.ascontiguousarray(w, dtype=np.float64))
        keep = _graphs.kruskal(edges, order, self.points.shape[0])
        return self._graph_result(edges[keep], sparse)

    def gabriel(self, sparse=False):
        """Gabriel graph: the edges ij whose closed diametral circle holds no other point
        (decided exactly).  Same return convention as :meth:`emst`."""
        self._require_delaunay("gabriel()")
        edges, side = self._graph_edges()
        if side is not None:
            edges = edges[_graphs.gabriel_mask(self.points, self.triangles, self.neighbors,
                                               side)]
        return self._graph_result(edges, sparse)

    def relative_neighborhood(self, sparse=False):
        """Relative neighbourhood graph: the edges ij with no point k closer to both i and j
        than they are to each other (an empty open lune; decided exactly).  Same return
        convention as :meth:`emst`."""
        self._require_delaunay("relative_neighborhood()")
        edges, side = self._graph_edges()
        if side is not None:
            cand = _graphs.gabriel_mask(self.points, self.triangles, self.neighbors, side)
            offsets, targets = adjacency(edges, self.points.shape[0])
            edges = edges[_graphs.rng_mask(self.points, edges, cand, offsets, targets)]
        return self._graph_result(edges, sparse)

    def urquhart(self, sparse=False):
        """Urquhart graph: the Delaunay edges that are not strictly the longest edge of an
        adjacent triangle (a triangle with a tie for its longest edge loses none, so the
        relative neighbourhood graph is always a subgraph).  Same return convention as
        :meth:`emst`."""
        self._require_delaunay("urquhart()")
        edges, side = self._graph_edges()
        if side is not None:
            edges = edges[_graphs.urquhart_mask(self.points, self.triangles, self.neighbors,
                                                side)]
        return self._graph_result(edges, sparse)

    def nearest_neighbor_graph(self, sparse=False):
        """Nearest-neighbour graph: each distinct point joined to its nearest other point
        (exact; ties to the smallest row), as undirected edges.  Same return convention as
        :meth:`emst`."""
        self._require_delaunay("nearest_neighbor_graph()")
        offsets, targets = self._adjacency()
        nn = _graphs.nearest_neighbors(self.points, offsets, targets)
        v = np.nonzero(nn >= 0)[0]
        edges = np.unique(np.sort(np.stack([v, nn[v]], axis=1), axis=1), axis=0)
        return self._graph_result(edges, sparse)

    def k_nearest(self, k):
        """(n, k) int32: for each input row its k nearest other distinct points, nearest
        first (exact distances; ties: smaller row first), -1 padded when there are fewer
        than k, and -1 rows for merged duplicates.  Best-first search over the Delaunay
        graph."""
        self._require_delaunay("k_nearest()")
        if int(k) != k or k < 1:
            raise ValueError(f"k must be a positive integer, got {k!r}")
        offsets, targets = self._adjacency()
        n = self.points.shape[0]
        return _graphs.k_nearest(self.points, offsets, targets,
                                 self.vertex_map == np.arange(n), int(k))

    def knn(self, k, sparse=False):
        """k-nearest-neighbour graph: each distinct point joined to its k nearest others (see
        :meth:`k_nearest`), as undirected edges.  Same return convention as :meth:`emst`."""
        table = self.k_nearest(k)
        v = np.repeat(np.arange(table.shape[0]), table.shape[1])
        u = table.ravel()
        ok = u >= 0
        edges = np.unique(np.sort(np.stack([v[ok], u[ok]], axis=1), axis=1), axis=0)
        return self._graph_result(edges, sparse)

    def stretch_factor(self, sources=None, samples=100, seed=0, return_pair=False):
        """Stretch (spanning ratio) of the Delaunay graph: the largest graph distance over
        Euclidean distance, d_G(s, t) / |st| (Dijkstra with Euclidean edge lengths).

        Parameters
        ----------
        sources : array_like of int, optional
            The rows s to measure from (against every other distinct point t).  By default
            all distinct points when there are at most ``samples`` of them, else ``samples``
            of them drawn at random with ``seed``: then the result is a lower bound of the
            true maximum over all pairs.
        return_pair : bool
            Also return the pair (s, t) reaching the maximum.

        Returns
        -------
        float, or (float, (int, int))
            1.0 (and pair (-1, -1)) when there is no pair.  The Delaunay graph's stretch is
            below 1.998 (Xia 2013).
        """
        self._require_delaunay("stretch_factor()")
        n = self.points.shape[0]
        reps = np.nonzero(self.vertex_map == np.arange(n))[0]
        if sources is None:
            if reps.size > samples:
                rng = np.random.default_rng(seed)
                sources = np.sort(rng.choice(reps, size=samples, replace=False))
            else:
                sources = reps
        sources = np.asarray(sources, dtype=np.int64).ravel()
        if sources.size and (sources.min() < 0 or sources.max() >= n):
            raise ValueError(f"sources must be rows in [0, {n}), got {sources.min()}.."
                             f"{sources.max()}")
        sources = self.vertex_map[sources].astype(np.int32)
        offsets, targets = self._adjacency()
        ratio, s, t = _graphs.stretch(self.points, offsets, targets, sources)
        return (float(ratio), (int(s), int(t))) if return_pair else float(ratio)

    # -- queries ----------------------------------------------------------------------------
    def find_triangle(self, xy):
        """The triangle containing each query point, decided exactly (orient2d).

        Parameters
        ----------
        xy : array_like, shape (..., 2)

        Returns
        -------
        int32 array of shape (...)
            -1 outside the convex hull (and always for ``dimension < 2``).  A point on an
            edge or a vertex is in several closed triangles: the smallest triangle index
            among them is returned, whatever the walk's path.
        """
        self._require_delaunay("find_triangle()")
        q, shape = _as_queries(xy)
        if self.dimension < 2:
            return np.full(shape, -1, dtype=np.int32)
        start, corner = fan_starts(self.triangles, self.neighbors, self.points.shape[0])
        order = _locate.hilbert_order(q)
        out = _locate.find_triangles(self.points, self.triangles, self.neighbors, start,
                                     corner, q, order, self._ordinary_with(q))
        return out.reshape(shape)

    def nearest_vertex(self, xy):
        """The nearest distinct input point of each query point (exact distances; on a tie
        the smallest row), by a walk to the query and greedy descent on the Delaunay graph.

        Returns an int32 array of shape ``xy.shape[:-1]`` of input rows (representatives:
        never a merged duplicate).
        """
        self._require_delaunay("nearest_vertex()")
        q, shape = _as_queries(xy)
        offsets, targets = self._adjacency()
        order = _locate.hilbert_order(q)
        out = _locate.nearest_vertices(self.points, self.triangles, self.neighbors, offsets,
                                       targets, q, order, int(self.vertex_map[0]),
                                       self._ordinary_with(q))
        return out.reshape(shape)

    def natural_neighbors(self, xy, weights=False):
        """The natural neighbours of each query point: the vertices whose Voronoi cells the
        point would take area from if inserted (the vertices of the Bowyer-Watson cavity,
        the triangles whose circumcircle strictly contains it, by exact incircle).

        Parameters
        ----------
        xy : array_like, shape (..., 2)
        weights : bool
            Also return Sibson's natural-neighbour coordinates (area taken from each
            neighbour's cell over the area of the new cell): non-negative, summing to 1,
            with ``sum_j w_j * points[indices[j]]`` equal to the query point.

        Returns
        -------
        offsets : (q + 1,) int64
            Query i (in the flattened order of ``xy``) has the neighbours
            ``indices[offsets[i]:offsets[i + 1]]``.
        indices : int32
            Vertex rows (never a merged duplicate): counter-clockwise around a query inside
            the hull, increasing for a query outside it.
        weights : float64, only with ``weights=True``
            Aligned with ``indices``.

        Notes
        -----
        A query equal to a vertex has that vertex alone (weight 1).  On a hull edge the
        neighbours are the cavity's vertices but the weights are their limit from inside,
        linear along the edge (only the edge's two ends are non-zero).  Outside the hull the
        neighbours include the ends of the hull edges that see the query (the cavity of
        Bowyer-Watson with ghost triangles) and the weights are NaN (the new cell would be
        unbounded).  With ``dimension < 2`` every query has no neighbours.
        """
        from .interpolate import natural_coordinates
        self._require_delaunay("natural_neighbors()")
        q, _ = _as_queries(xy)
        return natural_coordinates(self, q, bool(weights))

    def interpolator(self, values, method="linear", fill_value=np.nan):
        """A reusable interpolator of ``values`` (one row per input point) over this
        triangulation: ``method="linear"`` (:class:`LinearInterpolator`, with gradients)
        or ``"natural"`` (Sibson, :class:`NaturalInterpolator`); ``fill_value`` outside the
        convex hull (default NaN)."""
        from .interpolate import LinearInterpolator, NaturalInterpolator
        self._require_delaunay("interpolator()")
        kinds = {"linear": LinearInterpolator, "natural": NaturalInterpolator}
        if method not in kinds:
            raise ValueError(f"method must be one of {tuple(kinds)}, got {method!r}")
        return kinds[method](self, values, fill_value=fill_value)

    def dtfe(self, mass=None):
        """The Delaunay tessellation field estimator of density (:class:`DTFE`): 3 m_i over
        the area of the triangles around vertex i, linearly interpolated, 0 outside the
        hull; ``mass`` per input row (default 1)."""
        from .interpolate import DTFE
        self._require_delaunay("dtfe()")
        return DTFE(self, mass)
