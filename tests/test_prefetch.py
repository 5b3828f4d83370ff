"""mesh.prefetch: a hint that changes no result, for any index type, layout or value."""
import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from pydelaunay.mesh.prefetch import prefetch


@njit(cache=True)
def _gather_sum(a, idx, ahead):
    s = 0.0
    for i in range(idx.shape[0]):
        if ahead and i + 4 < idx.shape[0]:
            prefetch(a, idx[i + 4])
        s += a[idx[i]]
    return s


@njit(cache=True)
def _hint_then_read(a, i):
    prefetch(a, i)
    return a[i]


@pytest.mark.parametrize("dtype", [np.int32, np.int64])
def test_prefetch_changes_no_result(dtype):
    rng = np.random.default_rng(1)
    a = rng.random(1 << 16)
    idx = rng.integers(0, a.size, 5000).astype(dtype)
    want = float(np.sum(a[idx]))
    assert _gather_sum(a, idx, True) == _gather_sum(a, idx, False)
    assert _gather_sum(a, idx, True) == pytest.approx(want)
    # a strided view (a column), as the refinement kernel passes pts[:, 0]
    b = rng.random((1 << 12, 2))
    j = rng.integers(0, b.shape[0], 300).astype(dtype)
    assert _gather_sum(b[:, 1], j, True) == pytest.approx(float(np.sum(b[j, 1])))


def test_prefetch_at_the_ends_and_wrong_types_are_refused():
    a = np.arange(10.0)
    assert _hint_then_read(a, 0) == 0.0 and _hint_then_read(a, 9) == 9.0

    @njit
    def two_d(m):
        prefetch(m, 0)

    with pytest.raises(TypingError):
        two_d(np.zeros((2, 2)))
