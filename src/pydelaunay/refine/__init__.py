"""Delaunay refinement: quality meshes from constrained Delaunay triangulations."""
