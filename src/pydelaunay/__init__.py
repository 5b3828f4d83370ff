"""pydelaunay: exact, fast 2D Delaunay triangulation."""
__version__ = "0.1.0"
