"""Constrained Delaunay triangulation of planar straight-line graphs: :func:`triangulate`
validates the input, runs ``constrain/`` and returns a :class:`Mesh`."""
import functools
import warnings

import numpy as np

from ..build.incremental import ALL_COLLINEAR, OK, SINGLE_POINT
from ..constrain.cdt import CALL_WORKERS, SNAP, insert, triangulate_vertices
from ..constrain.conform import make_conforming
from .attributes import Snapshot
from .conformity import stay_conforming
from .domain import DomainWarning, _centroid, _classify
from .mesh_assemble import _assemble
from .mesh_check import _MeshChecks
from .mesh_finish import _finish
from .mesh_small import plain_points, qualifies, small_triangulate
from .mesh_input import (_check_refinable_extent, _int_table, _segments, _tables,
                         _with_hull_segments)
from .points import Triangulation, _workers, as_points
from .refinement import refine_domain, refinement_args

__all__ = ["Mesh", "triangulate", "DomainWarning"]

# small plain calls in one compiled call (mesh_small.py; False: always the Python driver,
# which gives the same result)
SMALL_CALLS = True


class Mesh(_MeshChecks, Triangulation):
    """A constrained Delaunay triangulation of a planar straight-line graph.

    Besides the :class:`Triangulation` attributes (``points`` now includes the vertices added
    where segments cross, after the input rows; ``hull`` is the convex hull of all vertices):

    Attributes
    ----------
    segments : (k, 2) int32
        The subsegments: the pieces of the input segments that are mesh edges (an input
        segment split at vertices on it or at crossings gives several), ordered by input
        segment.
    segment_markers : (k,) int32
        The marker of each subsegment's input segment.
    segment_origin : (k,) int32
        The input segment of each subsegment.
    edge_segment : (m, 3) int32
        In the ``neighbors`` layout: the subsegment that is the edge opposite vertex ``i`` of
        triangle ``t``, or -1 for an unconstrained edge.
    vertex_markers : (N,) int32
        The input markers (0 when none were given); a vertex added on a segment takes that
        segment's marker.
    vertex_attributes : (N, a) float64
        The input attributes; vertices added on a segment before refinement (crossings,
        conforming splits) interpolate them linearly along it, vertices refinement adds
        linearly in the triangle of the unrefined triangulation that contains them (so a
        linear field is reproduced exactly, up to rounding).
    triangle_attributes : (m,) float64
        The attribute of each triangle's region (0 outside every region).
    triangle_max_area : (m,) float64
        The area bound of each triangle's region (NaN when none).
    steiner : (q,) int32
        Rows of the vertices added where segments cross.
    intersections : (q, 2) int32
        The two input segments crossing at each added vertex.
    duplicate_segments : (d,) int32
        Input segments ignored because they repeat an earlier one.
    conforming : bool
        Whether segments were split until the mesh is Delaunay (``conforming=True``); the
        vertices added then are in ``steiner`` too, each with its one segment in
        ``intersections``.
    unsplit_subsegments : (u, 2) int32
        ``conforming=True`` only: subsegments still encroached because no double-precision
        point near them keeps all four triangles of a split counter-clockwise (a few ulps
        long, where rounded crossings and split points crowd together); the mesh is
        Delaunay except across these edges, where it is constrained Delaunay. Reported
        with a ``DomainWarning``; normally empty, except with ``split_boundary=False``
        (boundary subsegments kept whole) or ``split_segments=False`` (all kept).
    """

    conforming = False
    snap = SNAP
    min_angle = None
    max_area = None
    min_size = None         # the size floor refinement kept to
    size = None             # the SizeField refinement met (a callable on (k, 2) points)
    grading = None
    graded_features = None  # (vertices, feature sizes) of the unrefined input, for check()
    unsplit_subsegments = np.empty((0, 2), dtype=np.int32)

    def __init__(self, points, triangles, neighbors, hull, vertex_map, stats, **parts):
        super().__init__(points, triangles, neighbors, hull, vertex_map, 2, stats)
        self.algorithm = "constrained"
        self.__dict__.update(parts)     # (plain attributes: no descriptor has these names)

    def refine(self, min_angle=None, max_area=None, *, size=None, grading=None,
               insertion="offcenter", max_steiner=None, quadratic=False,
               split_boundary=True, split_segments=True, unsuitable=None, min_size=None):
        """Refine this mesh further (Triangle's ``-r``): a new :class:`Mesh` of the same
        domain (vertices, subsegments with their markers, holes, regions) refined as
        :func:`triangulate` would.

        ``max_area`` may be one number or an array with one bound per triangle of this
        mesh (Triangle's ``.area`` file: a bound that is not positive, or NaN, means none);
        the triangles cut from a triangle keep its bound. ``unsuitable(corners, areas)``
        (a callable returning one boolean per triangle, Triangle's ``triunsuitable``):
        triangles it rejects are refined until it rejects none (see :func:`triangulate`).
        The other switches are :func:`triangulate`'s; this mesh's own ``min_angle`` is not
        kept unless given again.
        """
        per_triangle = None
        if max_area is not None and np.ndim(max_area) > 0:
            from .refinement import bounds_by_triangle
            per_triangle = bounds_by_triangle(self.points, self.triangles, max_area)
            max_area = None
        if min_angle is None and max_area is None and size is None and grading is None \
                and per_triangle is None and unsuitable is None:
            raise ValueError("refine() needs min_angle, max_area, size, grading or "
                             "unsuitable")
        boundary_count = None
        if self.fill == "evenodd":
            # every subsegment on the domain's boundary flips inside and outside once; the
            # others (inside the domain, or outside it) not at all
            t, k = np.nonzero((self.neighbors < 0) & (self.edge_segment >= 0))
            boundary_count = np.full(self.segments.shape[0], 2, dtype=np.int64)
            boundary_count[self.edge_segment[t, k]] = 1
        attributes = self.vertex_attributes if self.vertex_attributes.shape[1] else None
        return triangulate(
            self.points, self.segments, holes=self.holes, regions=self.regions,
            convex_hull=self.convex_hull, fill=self.fill, vertex_markers=self.vertex_markers,
            segment_markers=self.segment_markers, vertex_attributes=attributes,
            boundary_count=boundary_count, snap=self.snap, min_angle=min_angle,
            max_area=max_area, max_steiner=max_steiner, size=size, grading=grading,
            insertion=insertion, quadratic=quadratic, split_boundary=split_boundary,
            split_segments=split_segments, unsuitable=unsuitable, min_size=min_size,
            conforming=self.conforming, _triangle_bounds=per_triangle)

    @property
    def edge_markers(self):
        """(m, 3) int32: the marker of the segment on each edge, 0 on unconstrained edges."""
        out = np.zeros(self.edge_segment.shape, dtype=np.int32)
        on = self.edge_segment >= 0
        out[on] = self.segment_markers[self.edge_segment[on]]
        return out

    @property
    def boundary(self):
        """(b, 2) int32: the boundary edges of the domain, each directed with the domain on
        its left."""
        t, k = np.nonzero(self.neighbors < 0)
        tri = self.triangles
        return np.stack([tri[t, (k + 1) % 3], tri[t, (k + 2) % 3]], axis=1).astype(np.int32)

    def __repr__(self):
        return (f"<Mesh: {self.points.shape[0]} points, {self.triangles.shape[0]} triangles, "
                f"{self.segments.shape[0]} subsegments>")


def _with_workers(f):
    """``f`` with a keyword ``workers`` (validated as ``delaunay``'s) that sets the threads
    of every step of the call (``constrain.cdt.CALL_WORKERS``)."""
    @functools.wraps(f)
    def run(*args, workers=None, **kwargs):
        if workers is None:
            # (the threads of an enclosing call, such as insertion="grid"'s calls of its
            # cells: all cores at the top level)
            return f(*args, **kwargs)
        token = CALL_WORKERS.set(_workers(workers))
        try:
            return f(*args, **kwargs)
        finally:
            CALL_WORKERS.reset(token)
    return run


@_with_workers
def triangulate(vertices, segments=None, holes=None, regions=None, *, convex_hull=False,
                conforming=False, fill=None, vertex_markers=None, segment_markers=None,
                vertex_attributes=None, boundary_count=None, snap=SNAP, min_angle=None,
                max_area=None, max_steiner=None, size=None, grading=None,
                insertion="offcenter", quadratic=False, split_boundary=True, progress=None,
                split_segments=True, unsuitable=None, min_size=None, _triangle_bounds=None):
    """Constrained Delaunay triangulation of a planar straight-line graph, optionally
    refined into a quality mesh.

    Parameters
    ----------
    vertices : array_like (n, 2)
        The vertices (duplicates merged as in :func:`delaunay`). An object with attributes
        ``vertices``, ``segments``, ``holes``, ... (such as the results of
        ``pydelaunay.io.read_poly`` or ``pydelaunay.io.pslg_from_geojson``) is unpacked; one
        with ``boundary_count`` (polygons) is filled even-odd unless ``fill`` says otherwise.
    segments : array_like (s, 2) of int, optional
        Vertex rows joined by a segment. Crossing segments are split at a new vertex; a
        segment through a vertex is split there; overlapping collinear ones share their
        common part; repeated ones are ignored (``duplicate_segments``).
    holes : array_like (h, 2), optional
        Seed points: the triangles reachable from a seed without crossing a segment are
        removed.
    regions : array_like (r, 3) or (r, 4), optional
        ``x, y, attribute[, max_area]``: the triangles reachable from ``(x, y)`` without
        crossing a segment get the attribute and area bound.
    convex_hull : bool
        Keep the triangles between the outer segments and the convex hull (Triangle's
        ``-c``). Without it they are removed, as Triangle does without ``-c``; with no
        segments at all the convex hull is always kept.
    conforming : bool
        Split the segments (at midpoints, or on concentric power-of-two shells around
        vertices shared by segments) until no vertex is strictly inside a subsegment's
        diametral circle, so that the mesh is Delaunay (Triangle's ``-D``); the new
        vertices are in ``steiner`` and ``stats["conforming_splits"]`` counts them. With
        refinement (``-q -D``) the splits come first; refinement keeps the mesh
        conforming (it splits every encroached subsegment before inserting, and never
        inserts a centre that would encroach one), which is verified afterwards: a pass
        that left a subsegment it could split encroached is repeated, at most three times
        (``stats["refine_conforming_rounds"]``); what stays encroached is in
        ``unsplit_subsegments``.
    fill : None or "evenodd"
        ``"evenodd"``: keep the triangles reached from outside across an odd number of
        segments (polygon rings need no hole seeds: interior rings are holes, islands in
        them are kept).
    vertex_markers, segment_markers, vertex_attributes : optional
        Carried to the result (see :class:`Mesh`).
    boundary_count : array_like (s,) of int, optional
        With ``fill="evenodd"``: how many polygon edges each segment stands for; crossing it
        flips inside and outside only when odd (default: every segment flips).
    snap : float
        Crossings within ``snap`` times the longer segment's length of an endpoint are
        routed through that endpoint, and a segment passing within ``snap`` times its
        length of a vertex is routed through the vertex (decimal inputs such as multiples
        of 0.1 lose exact collinearity to rounding); each such vertex is a recorded bend.
        0 turns both off.
    min_angle : float, optional
        Delaunay refinement (Ruppert's algorithm, circumcentres, encroached subsegments
        split first): every triangle's smallest angle at least this many degrees, except
        triangles whose small angle lies between two input segments meeting at a vertex
        (counted in ``stats["refine_small_input_angles"]``). Up to about 33.8 degrees
        terminates in practice on any input; 60 or more is refused; above 34 the
        Steiner-point budget stops it. With ``convex_hull=True`` the hull edges become
        segments (marker 1), as in Triangle's ``-c``.
    max_area : float, optional
        Refinement: no triangle larger than this; a region's own bound (the fourth column
        of ``regions``) applies where it is smaller.
    min_size : float, optional
        A size floor for refinement: a triangle whose shortest edge is shorter than this
        is left as it is, whatever its angle or area (edges of the input and the splits of
        segments near small input features may still be shorter). The triangles left below
        the floor that miss the angle or the area bound are counted in
        ``stats["refine_floor_left"]`` (no warning: the floor was asked for), and
        ``check()`` exempts triangles below the floor from those bounds.
    max_steiner : int, optional
        The most vertices refinement may add (default: no limit up to 34 degrees,
        ``1000 * (vertices + segments) + 100000`` above). When it runs out, a
        ``DomainWarning`` says how many triangles still miss a criterion and where, and
        ``stats["refine_bad_left"]`` counts them.
    size : float, callable or (Triangulation, values), optional
        Refinement to a target edge length: a number, a numpy-vectorised ``f(x, y)``
        returning lengths, or values at the points of a background triangulation (linear
        inside it, the nearest point's value outside). A triangle is refined while its
        area exceeds that of the equilateral triangle whose edge is the size at its
        centroid; the field is evaluated again on the refined mesh until no triangle is
        too large (``stats["refine_rounds"]``).
    grading : float, optional
        A growth factor > 1: the size may grow by at most ``grading - 1`` per unit of
        distance from the input's small edges (each input vertex's shortest edge in the
        unrefined triangulation) and from smaller sizes of ``size``, so that elements grow
        smoothly away from small features (1.5: about half again per element).
    insertion : {"offcenter", "circumcenter", "centroid", "grid"}
        Where a bad triangle gets its new vertex: Ungor's off-centre (the default: on the
        shortest edge's bisector, no farther than makes a triangle that just meets the
        angle bound; fewer vertices for the same bound), the circumcentre (Ruppert's and
        Chew's algorithms), or the centroid (for comparison: no guarantee that the angle
        bound is reached; with ``min_angle`` and without ``max_steiner`` it gets the
        default budget described under ``unsuitable``), or ``"grid"``: the interior is
        first seeded with an equilateral lattice (spacing from a constant ``size`` or from
        ``max_area``: the equilateral triangle of 96 % of it; points within half a spacing of
        a segment or vertex left out), then refined with off-centres, so the bounds hold as
        with the others and the interior triangles are equilateral
        (``stats["grid_seeds"]``, ``stats["grid_spacing"]``; see ``triangulation/grid.py``).
    split_boundary : bool
        ``False`` (Triangle's ``-Y``): refinement never splits a subsegment on the domain's
        boundary (one side outside or in a hole); a centre that encroaches only such
        subsegments is inserted all the same. Segments inside the domain are still split.
        The boundary then keeps its input vertices, and triangles near it may stay below the
        angle bound (reported like any triangle left). With ``conforming=True`` the
        boundary subsegments stay whole, and those still encroached are listed in
        ``unsplit_subsegments``: the mesh need not be Delaunay there (as Triangle's
        ``-Y`` with ``-D``).
    split_segments : bool
        ``False`` (Triangle's ``-YY``): no subsegment is split at all, on the boundary or
        inside (implies ``split_boundary=False``); ``segments`` stay the input's pieces.
        A centre that would encroach one goes in anyway, the centroid of a triangle too
        large whose centre lies outside or beyond a segment; angles may stay below the
        bound near segments (reported).
    unsuitable : callable, optional
        Triangle's ``triunsuitable`` (the ``-u`` switch): ``unsuitable(corners, areas)``
        with ``corners`` (k, 3, 2) float64 and ``areas`` (k,) returns one boolean per
        triangle; a triangle it rejects gets half its area as its bound and refinement
        runs in rounds until it rejects none (``stats["refine_rounds"]``, at most 40).
        Without ``max_steiner`` the budget is ``1000 * (vertices + segments) + 100000``,
        so a test that never passes stops (with the warning of a budget run out, the
        rejected triangles counted in ``stats["refine_bad_left"]``). A result of another
        shape, or not booleans or numbers, raises ``ValueError``.
    quadratic : bool
        Also give subparametric quadratic elements (Triangle's ``-o2``): ``points6`` (the
        vertices, then a node at the midpoint of every edge), ``triangles6`` (m, 6): the
        corners, then the midpoints of the edges opposite corners 0, 1, 2;
        ``vertex_markers6`` (a midpoint on a subsegment takes its marker) and
        ``vertex_attributes6`` (means of the edge's ends).
    progress : callable, optional
        Refinement calls ``progress({"vertices": added, "round": r, "expected": e})``
        every 200,000 new vertices and after each size-field round (``e``: the vertices the
        area bounds are expected to add; the CLI draws its progress bar from it).
    workers : int, optional
        Threads: None (the default) all cores, 1 one thread. With more than one, the
        vertices' triangulation (from 50,000 vertices), a large refinement
        (``refine/parts.py``: two parts of the mesh at once) and the output arrays (from
        200,000 slots) run on two threads. The refinement and the output give the same
        result on one thread or two; the vertices' build on two threads numbers the
        triangles in another order, so from 50,000 input vertices a refined mesh may
        differ (equally valid) between one thread and two.

    Returns
    -------
    Mesh
    """
    if type(vertices) is not np.ndarray and hasattr(vertices, "vertices"):
        src = vertices
        vertices = src.vertices
        if getattr(src, "boundary_count", None) is not None:
            if boundary_count is None:
                boundary_count = src.boundary_count
            if fill is None:
                fill = "evenodd"
        for name in ("segments", "holes", "regions", "vertex_markers", "segment_markers",
                     "vertex_attributes"):
            if locals()[name] is None and getattr(src, name, None) is not None:
                value = getattr(src, name)
                if name == "segments":
                    segments = value
                elif name == "holes":
                    holes = value
                elif name == "regions":
                    regions = value
                elif name == "vertex_markers":
                    vertex_markers = value
                elif name == "segment_markers":
                    segment_markers = value
                else:
                    vertex_attributes = value
    if fill not in (None, "evenodd"):
        raise ValueError(f"fill must be None or 'evenodd', got {fill!r}")
    if insertion == "grid":
        from .grid import grid_triangulate
        return grid_triangulate(triangulate, vertices, segments, holes, regions, dict(
            convex_hull=convex_hull, conforming=conforming, fill=fill,
            vertex_markers=vertex_markers, segment_markers=segment_markers,
            vertex_attributes=vertex_attributes, boundary_count=boundary_count, snap=snap,
            min_angle=min_angle, max_area=max_area, max_steiner=max_steiner, size=size,
            grading=grading, quadratic=quadratic, split_boundary=split_boundary,
            progress=progress, split_segments=split_segments, unsuitable=unsuitable,
            min_size=min_size, _triangle_bounds=_triangle_bounds))
    if not (isinstance(snap, (int, float)) and 0 <= snap < 0.01):
        raise ValueError(f"snap must be a number in [0, 0.01), got {snap!r}")
    # (a plain float64 array is read as it is by the compiled call of small calls, which
    # neither writes nor keeps it; it is validated and copied where the Python driver runs)
    pts = plain_points(vertices)
    plain = pts is not None
    if not plain:
        pts = as_points(vertices, "vertices")
    n = pts.shape[0]
    nseg = 0 if segments is None else len(segments)
    if SMALL_CALLS and qualifies(n, nseg, conforming, fill, boundary_count, vertex_attributes,
                                 size, grading, unsuitable, insertion, progress,
                                 _triangle_bounds, min_angle):
        # one compiled call (mesh_small.py); None where the Python driver must run
        try:
            refining = refinement_args(min_angle, max_area, max_steiner, conforming, size,
                                       grading, insertion, unsuitable, min_size)
        except (ValueError, TypeError):
            refining = None     # (the driver below raises, in its order)
        got = None if refining is None else small_triangulate(
            Mesh, pts, segments, holes, regions, vertex_markers, segment_markers,
            convex_hull, snap, refining, min_angle, max_area, max_steiner, insertion,
            split_boundary, split_segments, size, grading, min_size)
        if got is not None:
            mesh, nbad, first_bad, nsize, features = got
            _finish(mesh, False, snap, quadratic, refining, min_angle, max_area, insertion,
                    grading, size, features, False, nbad, first_bad, max_steiner, nsize,
                    min_size)
            return mesh
    if plain:
        pts = as_points(vertices, "vertices")
    internal = triangulate_vertices(pts, nseg)
    if internal.status in (SINGLE_POINT, ALL_COLLINEAR):
        raise ValueError("the vertices are all collinear (or coincide): no triangle exists")
    if internal.status != OK:
        raise RuntimeError(f"internal error: status {internal.status}")
    seg = _segments(segments, pts, internal.dup_rows)
    hole_pts, region_rows, vmark, smark = _tables(holes, regions, vertex_markers,
                                                  segment_markers, n, seg.shape[0])
    vattr = np.empty((n, 0)) if vertex_attributes is None else \
        np.asarray(vertex_attributes, dtype=np.float64).reshape(n, -1)
    refining = refinement_args(min_angle, max_area, max_steiner, conforming, size, grading,
                               insertion, unsuitable, min_size) or _triangle_bounds is not None
    if refining:
        _check_refinable_extent(pts)
    split_boundary = bool(split_boundary and split_segments)
    nseg_in = seg.shape[0]
    if refining and (convex_hull or seg.shape[0] == 0) and fill is None:
        # Triangle's -c with refinement: the hull edges become segments (marker 1) so that
        # no circumcentre falls outside the domain
        seg, smark = _with_hull_segments(internal, seg, smark)
    insert(internal, seg, snap)
    # a segment left without an edge of its own repeats earlier ones (or lies on them)
    repeated = np.nonzero(internal.pieces[:nseg_in] == 0)[0]
    keep_rows = np.arange(seg.shape[0])
    if seg.shape[0] == 0:
        convex_hull = True
    toggles = None
    if boundary_count is not None:
        counts = _int_table(boundary_count, "boundary_count", 1, rows=seg.shape[0])[:, 0]
        toggles = (counts % 2)[keep_rows]
    if conforming:
        # only the domain's vertices encroach (Triangle carves before it conforms); the
        # classification is repeated by _assemble, which gives the warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DomainWarning)
            state = _classify(internal, hole_pts, region_rows, convex_hull, fill, toggles)[0]
        make_conforming(internal, snap=snap, alive=state != 1,
                        keep_boundary=0 if split_boundary else (1 if split_segments else 2))
    refined = None
    exhausted = False
    # the unrefined triangulation, to interpolate attributes at refinement's vertices
    unrefined = Snapshot(internal) if refining and vattr.shape[1] else None
    if refining:
        # the seeds are located now, not in the refined mesh, where a Steiner point or edge
        # may land right on one (and the warnings about them are given here, once)
        classified = _classify(internal, hole_pts, region_rows, convex_hull, fill, toggles)

        def run(state):
            return refine_domain(
                internal, (state,) + tuple(classified[1:]), min_angle, max_area,
                max_steiner, snap, n + nseg_in, insertion, size, grading, _triangle_bounds,
                progress, split_boundary, unsuitable=unsuitable,
                split_segments=split_segments, min_size=min_size)

        refined, state, exhausted = run(classified[0])
        if conforming:
            refined, state, exhausted = stay_conforming(
                internal, (refined, state, exhausted), run,
                0 if split_boundary else (1 if split_segments else 2))
        classified = (state,) + tuple(classified[1:])
    else:
        classified = None
    mesh = _assemble(Mesh, internal, pts, seg, keep_rows, repeated, hole_pts, region_rows,
                     convex_hull, fill, toggles, vmark, smark, vattr, classified)
    if unrefined is not None:
        added = np.arange(unrefined.nv, internal.nv)
        mesh.vertex_attributes[added] = unrefined.interpolate(
            internal.labels, mesh.vertex_attributes, mesh.points[added])
    first_bad = _centroid(internal, refined[0]) if refining and refined.size else None
    _finish(mesh, conforming, snap, quadratic, refining, min_angle, max_area, insertion,
            grading, size, getattr(internal, "graded_features", None), exhausted,
            0 if refined is None else int(refined.size), first_bad, max_steiner,
            n + nseg_in, min_size)
    if conforming and internal.unsplit.size:
        u = mesh.vertex_map[internal.labels[internal.unsplit]]
        mesh.unsplit_subsegments = u.astype(np.int32)
        a, b = mesh.points[u[0, 0]], mesh.points[u[0, 1]]
        warnings.warn(f"conforming Delaunay: {len(u)} subsegment(s) "
                      f"{internal.unsplit_why} stay encroached, the first from {tuple(a)} to "
                      f"{tuple(b)}; the mesh is only constrained Delaunay across them "
                      "(mesh.unsplit_subsegments)", DomainWarning, stacklevel=2)
    return mesh
