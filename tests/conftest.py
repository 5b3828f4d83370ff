"""Test-suite scheduling for pytest-xdist (the README's ``--dist loadgroup``).

Most of the suite's time on a fresh machine is numba compiling kernels, and each worker
compiles every kernel its tests reach. The files below are kept together so that one
worker compiles the refinement's kernels and the other the construction algorithms',
instead of both compiling both; every other file is a unit of its own, as with
``--dist loadfile``. Grouping only schedules: every test runs the same either way.
"""
import pathlib

import pytest

GROUPS = {
    "meshing": ("test_refine.py", "test_refine_attributes.py", "test_refine_cavity.py",
                "test_refine_conforming.py", "test_refine_grid.py", "test_refine_size.py",
                "test_cli.py", "test_cli_mesh.py", "test_cli_triangle.py",
                "test_compat_triangle.py", "test_quality_report.py", "test_smooth.py",
                "test_switches_u_yy.py", "test_conforming.py"),
    "algorithms": ("test_algorithms.py", "test_build_bowyer_watson.py", "test_build_brute.py",
                   "test_build_dag.py", "test_build_divide_conquer.py", "test_build_flip.py",
                   "test_build_lifting.py", "test_build_sweephull.py", "test_trace.py",
                   "test_dag_batch.py", "test_sweephull_halves.py", "test_flip_sides.py",
                   "test_bench_algorithms_smoke.py", "test_dynamic.py"),
}
GROUP_OF = {name: group for group, names in GROUPS.items() for name in names}


def pytest_collection_modifyitems(config, items):
    for item in items:
        name = pathlib.Path(str(item.fspath)).name
        item.add_marker(pytest.mark.xdist_group(GROUP_OF.get(name, name)))
