"""Regenerate the bundled example inputs (deterministic): python examples/make_examples.py"""
import pathlib

import numpy as np

HERE = pathlib.Path(__file__).parent


def sunflower(n=400):
    """Vogel's sunflower spiral: evenly spread points in a disk, with boundary markers."""
    golden = np.pi * (3 - np.sqrt(5))
    k = np.arange(n)
    r = np.sqrt((k + 0.5) / n)
    return np.c_[r * np.cos(k * golden), r * np.sin(k * golden)]


def main():
    pts = sunflower()
    markers = (np.hypot(pts[:, 0], pts[:, 1]) > 0.97).astype(int)
    with open(HERE / "sunflower.node", "w") as f:
        f.write("# Vogel sunflower spiral, 400 points in the unit disk; marker 1 near the rim\n")
        f.write(f"{len(pts)} 2 0 1\n")
        for i, ((x, y), m) in enumerate(zip(pts.tolist(), markers.tolist())):
            f.write(f"{i} {x!r} {y!r} {m}\n")
    rng = np.random.default_rng(2026)
    grid = np.array([(i, j) for i in range(12) for j in range(8)], float)
    grid = np.concatenate([grid, grid[rng.choice(len(grid), 6, replace=False)]])
    with open(HERE / "grid_with_duplicates.csv", "w") as f:
        f.write("x,y\n")
        for x, y in grid:
            f.write(f"{x:g},{y:g}\n")


if __name__ == "__main__":
    main()
