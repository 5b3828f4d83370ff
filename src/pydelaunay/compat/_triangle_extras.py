"""The ``triangle`` package's functions besides ``triangulate`` (``triangle.py``):
``delaunay``, ``convex_hull``, ``voronoi``, ``load``, ``get_data`` and the matplotlib
``plot``, ``compare``, ``comparev``, with the package's dtypes and shapes.
"""
import pathlib

import numpy as np

from ..triangulation import delaunay as _delaunay


def delaunay(pts):
    """The Delaunay triangulation of ``pts`` (n, 2): int32 (m, 3) counter-clockwise
    triangles, as ``triangle.delaunay``."""
    return np.ascontiguousarray(_delaunay(pts).triangles, dtype=np.int32)


def convex_hull(pts):
    """The convex hull of ``pts`` (n, 2) as int32 (h, 2) edges ``(next, previous)`` (the
    package's orientation: clockwise), collinear hull points included."""
    hull = _delaunay(pts).hull.astype(np.int32)
    return np.ascontiguousarray(np.stack([np.roll(hull, -1), hull], axis=1))


def voronoi(pts):
    """The Voronoi diagram of ``pts`` (n, 2), as ``triangle.voronoi`` returns it.

    Returns
    -------
    points : float64 (v, 2)
        Voronoi vertices (circumcentres; exactly cocircular triangles share one).
    edges : int32 (f, 2)
        Finite Voronoi edges as pairs of rows of ``points``.
    ray_origins : int32 (r,)
        The vertex each infinite ray starts from.
    ray_directions : float64 (r, 2)
        Outward directions, as long as the hull edge each ray is perpendicular to (the
        package's ``normlist``).
    """
    tri = _delaunay(pts)
    if tri.dimension < 2:
        raise ValueError("voronoi: the points are collinear (or coincide): no Voronoi vertex")
    vor = tri.voronoi()
    rv, rp = vor.ridge_vertices, vor.ridge_points
    finite = (rv >= 0).all(axis=1)
    ray = ~finite
    length = np.hypot(*(vor.points[rp[ray, 1]] - vor.points[rp[ray, 0]]).T)
    return (np.ascontiguousarray(vor.vertices), np.ascontiguousarray(rv[finite], np.int32),
            np.ascontiguousarray(rv[ray].max(axis=1), np.int32),
            np.ascontiguousarray(vor.ridge_directions[ray] * length[:, None]))


_EXAMPLES = pathlib.Path(__file__).resolve().parents[3] / "examples"


def load(directory, name):
    """The dictionary of Triangle files ``directory/name.{node,poly,ele,area}`` (read with
    ``pydelaunay.io``, indices 0-based), as ``triangle.load``."""
    from .. import io
    base = pathlib.Path(directory) / name
    data = {}
    poly, node = base.with_suffix(".poly"), base.with_suffix(".node")
    if poly.exists():
        p = io.read_poly(poly)
        data["vertices"] = p.vertices
        attrs, markers = p.vertex_attributes, p.vertex_markers
        data["segments"] = p.segments
        if p.segment_markers is not None:
            data["segment_markers"] = p.segment_markers.reshape(-1, 1)
        if p.holes.size:
            data["holes"] = p.holes
        if p.regions.size:
            data["regions"] = p.regions
    elif node.exists():
        p = io.read_node(node)
        data["vertices"], attrs, markers = p.points, p.attributes, p.markers
    else:
        raise ValueError(f"no {name}.poly or {name}.node in {directory}")
    if attrs.shape[1]:
        data["vertex_attributes"] = attrs
    if markers is not None:
        data["vertex_markers"] = markers.reshape(-1, 1)
    ele = base.with_suffix(".ele")
    if ele.exists():
        e = io.read_ele(ele, num_points=data["vertices"].shape[0])
        data["triangles"] = e.triangles
        if e.attributes.shape[1]:
            data["triangle_attributes"] = e.attributes
    return data


def get_data(name):
    """One of pydelaunay's example inputs (``examples/<name>.poly`` or ``.node``) as a
    dictionary for :func:`triangulate`: ``"angle_bracket"``, ``"bracket"``, ``"plate"``,
    ``"scatter"``, ``"sunflower"``, ... (every .poly and .node file there).

    Raises
    ------
    ValueError
        For an unknown name (listing the known ones).
    """
    names = sorted({p.stem for p in _EXAMPLES.glob("*") if p.suffix in (".poly", ".node")})
    if name not in names:
        raise ValueError(f"unknown example {name!r}; the examples are {', '.join(names)}")
    return load(_EXAMPLES, name)


# -- plots (matplotlib, drawn into the axes given) ------------------------------------------
def plot(ax, **kw):
    """Draw a triangulation dictionary into matplotlib axes ``ax``, as ``triangle.plot``:
    vertices, segments (red), triangles, holes (red crosses), edges and Voronoi rays,
    region seeds (blue stars, labelled with their attribute), triangle attributes."""
    ax.set_aspect("equal")
    verts = np.asarray(kw["vertices"], dtype=float)
    ax.scatter(verts[:, 0], verts[:, 1], color="k", s=8, zorder=3)
    if "triangles" in kw:
        tri = np.asarray(kw["triangles"])[:, :3]
        ax.triplot(verts[:, 0], verts[:, 1], tri, color="k", linewidth=0.6)
    if "segments" in kw:
        for a, b in np.asarray(kw["segments"]):
            ax.plot(verts[[a, b], 0], verts[[a, b], 1], color="r", linewidth=2.5, zorder=1)
    if "edges" in kw:
        for a, b in np.asarray(kw["edges"]):
            ax.plot(verts[[a, b], 0], verts[[a, b], 1], color="k", linewidth=0.5)
        if "ray_origins" in kw and "ray_directions" in kw:
            limits = ax.axis()
            span = max(limits[1] - limits[0], limits[3] - limits[2])
            for v, d in zip(np.ravel(kw["ray_origins"]), np.asarray(kw["ray_directions"])):
                d = np.asarray(d, float) / max(np.hypot(*d), 1e-300)
                end = verts[v] + 2 * span * d
                ax.plot([verts[v, 0], end[0]], [verts[v, 1], end[1]], color="k",
                        linewidth=0.5)
            ax.axis(limits)
    if "holes" in kw and len(kw["holes"]):
        holes = np.asarray(kw["holes"], dtype=float)
        ax.scatter(holes[:, 0], holes[:, 1], marker="x", color="r", zorder=4)
    if "regions" in kw and len(kw["regions"]):
        regions = np.asarray(kw["regions"], dtype=float)
        ax.scatter(regions[:, 0], regions[:, 1], marker="*", color="b", zorder=4)
        for x, y, attribute in regions[:, :3]:
            ax.annotate(f" {attribute:g}", (x, y), color="b", va="center")
    if "triangle_attributes" in kw and "triangles" in kw:
        centre = verts[np.asarray(kw["triangles"])[:, :3]].mean(axis=1)
        for (x, y), value in zip(centre, np.ravel(kw["triangle_attributes"])):
            ax.annotate(f"{value:g}", (x, y), color="m", fontsize=7, ha="center",
                        va="center")
    ax.get_xaxis().set_visible(False)
    ax.get_yaxis().set_visible(False)


def _pair(plt, A, B, figsize, grid):
    plt.figure(figsize=figsize)
    first = plt.subplot(grid[0])
    plot(first, **A)
    limits = first.axis()
    second = plt.subplot(grid[1], sharex=first, sharey=first)
    plot(second, **B)
    second.axis(limits)
    plt.tight_layout()


def compare(plt, A, B, figsize=(6, 3)):
    """Two dictionaries side by side in one new figure of ``plt`` (``matplotlib.pyplot``),
    sharing their limits, as ``triangle.compare``."""
    _pair(plt, A, B, figsize, (121, 122))


def comparev(plt, A, B, figsize=(3, 6)):
    """:func:`compare` with the two plots one above the other."""
    _pair(plt, A, B, figsize, (211, 212))
