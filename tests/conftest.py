"""Shared test setup: the compile warm-up of a whole-suite run on several xdist workers
(``_warmup.py`` says why; set ``PYDELAUNAY_NO_WARMUP=1`` to skip it)."""
import os

import pytest

# a run of fewer tests (one file, a -k selection, the bounds-checked subset) compiles only
# what it needs, as without the warm-up
WHOLE_SUITE = 500


@pytest.fixture(scope="session", autouse=True)
def _compile_the_large_kernels_once(request):
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")
    if (worker in ("gw0", "gw1") and request.session.testscollected >= WHOLE_SUITE
            and not os.environ.get("PYDELAUNAY_NO_WARMUP")):
        import _warmup
        _warmup.run(int(worker[2:]))
