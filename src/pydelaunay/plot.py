"""Matplotlib drawings of triangulations; matplotlib is imported only when a plot is asked for."""
import numpy as np


def _need_matplotlib():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise ImportError("plotting needs matplotlib: pip install 'pydelaunay[plot]' "
                          "(an SVG needs nothing: tri.to_svg('out.svg'))") from None


def plot_triangulation(tri, ax=None, *, color="#1f5fa8", linewidth=0.6, show_points=None,
                       point_color="#c0392b", point_size=None, show_hull=True):
    """Draw ``tri`` (a Triangulation or Mesh) on ``ax`` (a new figure when None); returns the
    axes. A Mesh draws its subsegments in bold instead of the convex hull.

    ``show_points`` defaults to drawing the vertices when there are at most 2,000 of them.
    """
    _need_matplotlib()
    from matplotlib.collections import LineCollection
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(6, 6))
    p = tri.points
    edges = tri.edges
    if edges.shape[0]:
        ax.add_collection(LineCollection(p[edges], colors=color, linewidths=linewidth))
    segments = getattr(tri, "segments", None)
    if segments is not None:
        if segments.shape[0]:
            ax.add_collection(LineCollection(p[segments], colors="black",
                                             linewidths=3 * linewidth))
    elif show_hull and tri.dimension == 2:
        loop = np.append(tri.hull, tri.hull[0])
        ax.plot(p[loop, 0], p[loop, 1], color=color, linewidth=2 * linewidth)
    distinct = np.unique(tri.vertex_map)
    if show_points is None:
        show_points = distinct.size <= 2000
    if show_points:
        ax.scatter(p[distinct, 0], p[distinct, 1], s=8 if point_size is None else point_size,
                   color=point_color, zorder=3)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"{distinct.size} vertices, {tri.triangles.shape[0]} triangles")
    return ax


def triangulation_svg(tri, path=None, **kwargs):
    """Write (``path`` given) or return an SVG drawing of ``tri``; needs no matplotlib."""
    from .io import svg_string, write_svg
    # the triangles draw their own edges; only a collinear chain needs drawing apart
    extra = tri.edges if tri.dimension == 1 else None
    if path is None:
        return svg_string(tri.points, tri.triangles, extra, **kwargs)
    write_svg(path, tri.points, tri.triangles, extra, **kwargs)
    return None


def save_plot(tri, path, **kwargs):
    """Draw ``tri`` and save the figure to ``path`` (any format matplotlib writes)."""
    _need_matplotlib()
    from matplotlib.figure import Figure  # no pyplot: no GUI backend, no global state
    fig = Figure(figsize=(6, 6))
    plot_triangulation(tri, ax=fig.add_subplot(), **kwargs)
    fig.savefig(path, dpi=150, bbox_inches="tight")


# ---------------------------------------------------------------------------------------
# replaying a construction trace (``pydelaunay.trace``)
_REMOVED_COLOR = "#e74c3c"
_ADDED_COLOR = "#27ae60"
_TOUCHED_COLOR = "#f1c40f"


def _finite(triangles):
    """The triangles of ``triangles`` without a ghost or symbolic (negative) vertex."""
    return [t for t in triangles if min(t) >= 0]


def plot_trace_step(tr, step, ax=None, *, alive=None, linewidth=0.6):
    """Draw the state of trace ``tr`` after event ``step``: the triangles alive (thin), the
    event's removed triangles (red outline), added ones (green fill), inspected ones (yellow),
    its edge (bold) and its vertex (large dot). ``alive``: the set ``Trace.states`` yields
    (recomputed when None). Returns the axes."""
    _need_matplotlib()
    from matplotlib.collections import LineCollection, PolyCollection
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(6, 6))
    ev = tr[step]
    if alive is None:
        alive = tr.state(step + 1)
    p = tr.points
    ax.scatter(p[:, 0], p[:, 1], s=6, color="#7f8c8d", zorder=2)
    live = np.array(_finite(alive), dtype=np.int64).reshape(-1, 3)
    if live.shape[0]:
        edges = p[live[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)]
        ax.add_collection(LineCollection(edges, colors="#1f5fa8", linewidths=linewidth))
    for tris, style in ((ev.added, dict(facecolors=_ADDED_COLOR, alpha=0.45,
                                        edgecolors=_ADDED_COLOR)),
                        (ev.touched, dict(facecolors="none", edgecolors=_TOUCHED_COLOR,
                                          linewidths=2.5)),
                        (ev.removed, dict(facecolors="none", edgecolors=_REMOVED_COLOR,
                                          linewidths=1.5, linestyles="--"))):
        fin = np.array(_finite(tris), dtype=np.int64).reshape(-1, 3)
        if fin.shape[0]:
            ax.add_collection(PolyCollection(p[fin], zorder=3, **style))
    for pairs, color in ((ev.edges_added, _ADDED_COLOR), (ev.edges_removed, _REMOVED_COLOR)):
        fin = [e for e in pairs if min(e) >= 0]
        if fin:
            ax.add_collection(LineCollection(p[np.array(fin)], colors=color, linewidths=2.0,
                                             zorder=4))
    if ev.edge is not None and None not in ev.edge and min(ev.edge) >= 0:
        ax.plot(p[list(ev.edge), 0], p[list(ev.edge), 1], color="black", linewidth=2.0,
                zorder=4)
    if ev.vertex is not None and ev.vertex >= 0:
        ax.scatter(p[ev.vertex, 0], p[ev.vertex, 1], s=60, color=_REMOVED_COLOR, zorder=5)
    ax.set_aspect("equal")
    ax.autoscale_view()
    who = "" if ev.vertex is None else f", point {ev.vertex}"
    ax.set_title(f"{tr.algorithm}: step {step + 1}/{len(tr)}, {ev.kind}{who}", fontsize=10)
    return ax


def _frame_steps(n_events, every, max_frames):
    """The events drawn: every ``every``-th and the last, thinned evenly to ``max_frames``."""
    steps = list(range(every - 1, n_events, every))
    if n_events and (not steps or steps[-1] != n_events - 1):
        steps.append(n_events - 1)
    if max_frames is not None and len(steps) > max_frames:
        pick = np.linspace(0, len(steps) - 1, max_frames).round().astype(int)
        steps = [steps[i] for i in pick]
    return steps


def animate_trace(tr, path, *, every=1, max_frames=None, fps=4, dpi=100, figsize=(6, 6)):
    """Replay trace ``tr`` (``pydelaunay.trace``) step by step into ``path``: an animated
    GIF when it ends in ``.gif`` (matplotlib's PillowWriter), else a directory (created)
    of PNG frames ``frame_00000.png``, ... Each frame is ``plot_trace_step`` of one event.

    Parameters
    ----------
    every : int
        Draw every ``every``-th event (and always the last).
    max_frames : int, optional
        Thin the frames evenly to at most this many.
    fps : float
        Frames per second of the GIF.

    Returns
    -------
    int
        The number of frames written.
    """
    _need_matplotlib()
    import pathlib
    from matplotlib.figure import Figure
    if every < 1:
        raise ValueError(f"every must be at least 1, got {every}")
    if max_frames is not None and max_frames < 1:
        raise ValueError(f"max_frames must be at least 1, got {max_frames}")
    steps = _frame_steps(len(tr), int(every), max_frames)
    if not steps:
        raise ValueError("the trace has no events to draw (fewer than three points off "
                         "one line?)")
    path = pathlib.Path(path)
    gif = path.suffix.lower() == ".gif"
    fig = Figure(figsize=figsize)
    ax = fig.add_subplot()
    if gif:
        from matplotlib.animation import PillowWriter
        writer = PillowWriter(fps=fps)
        writer.setup(fig, str(path), dpi=dpi)
    else:
        path.mkdir(parents=True, exist_ok=True)
    wanted = set(steps)
    written = 0
    for ev, alive in tr.states():
        if ev.step not in wanted:
            continue
        ax.clear()
        plot_trace_step(tr, ev.step, ax=ax, alive=alive)
        if gif:
            writer.grab_frame()
        else:
            fig.savefig(path / f"frame_{written:05d}.png", dpi=dpi)
        written += 1
    if gif:
        writer.finish()
    return written
