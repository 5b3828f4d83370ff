"""What hangs off a finished triangulation: the Voronoi diagram and its clipped cells,
proximity graphs, point location and nearest-vertex queries (numba kernels on the public
arrays; the validating public methods are in ``triangulation/derived.py``)."""
