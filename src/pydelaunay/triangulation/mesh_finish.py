"""The tail both drivers of :func:`~.mesh.triangulate` share (the Python one and
``mesh_small``'s compiled call): the switches recorded on the :class:`~.mesh.Mesh`,
quadratic nodes, the refinement's attributes and its warnings."""
import warnings

from .domain import DomainWarning
from .refinement import default_max_steiner


def _budget_reason(max_steiner, nsize):
    """Why the warning of a refinement stopped by its Steiner budget says it stopped."""
    if max_steiner is not None:
        return "stopped by max_steiner"
    return (f"stopped by the default Steiner budget of {default_max_steiner(nsize):,} new "
            f"vertices (give max_steiner to change it)")


def _finish(mesh, conforming, snap, quadratic, refining, min_angle, max_area, insertion,
            grading, size, graded_features, exhausted, nbad, first_bad, max_steiner, nsize,
            min_size=None):
    """What both drivers (the Python one and ``mesh_small``'s) add to the assembled mesh:
    the switches, quadratic nodes, the refinement's attributes and its warnings (``nbad``
    triangles left, the first near ``first_bad``)."""
    mesh.__dict__.update(conforming=bool(conforming), snap=float(snap))
    if quadratic:
        from .quadratic import mid_edge_nodes
        (mesh.points6, mesh.triangles6, mesh.vertex_markers6,
         mesh.vertex_attributes6) = mid_edge_nodes(
            mesh.points, mesh.triangles, mesh.edge_segment, mesh.segment_markers,
            mesh.vertex_markers, mesh.vertex_attributes)
    if refining:
        mesh.__dict__.update(
            min_angle=float(min_angle or 0.0),
            max_area=float(max_area) if max_area is not None else None,
            min_size=float(min_size) if min_size is not None else None,
            insertion=insertion, grading=None if grading is None else float(grading),
            graded_features=graded_features)
        if size is not None:
            from .refinement import SizeField
            mesh.size = SizeField(size)
        stats = mesh.stats
        stats["refine_size_rounds_exhausted"] = bool(exhausted)
        # (stacklevel: the caller of triangulate, past _with_workers's wrapper)
        if exhausted:
            warnings.warn(f"refinement: the size field still asks for smaller triangles "
                          f"after {mesh.stats['refine_rounds']} rounds; stopped there",
                          DomainWarning, stacklevel=4)
        stats["refine_bad_left"] = nbad
        if nbad:
            why = _budget_reason(max_steiner, nsize) \
                if stats["refine_stopped_by_budget"] else \
                "left triangles it could not refine (a centre outside the domain or on a " \
                "vertex, or a split that would chase a small input angle into its corner)"
            warnings.warn(f"refinement {why}: {nbad} triangle(s) still miss the "
                          f"angle or area bound, the first near {first_bad}",
                          DomainWarning, stacklevel=4)
