"""The sorting kernels of the divide and conquer (build/dc_arrays.py, build/order.py) and the
two-threaded driver's one-pass bounds (build/parallel.py), against plain numpy / Python
references on small inputs."""
import numpy as np
import pytest

from pydelaunay.build import dc_arrays, parallel
from pydelaunay.build.incremental import points_are_ordinary
from pydelaunay.build.order import radix_argsort, radix_sort_pairs


def _morton_reference(cx, cy):
    k = 0
    for b in range(15, -1, -1):
        k = (k << 2) | (((cx >> b) & 1) << 1) | ((cy >> b) & 1)
    return k


def test_cell_keys_interleave_the_whole_grid():
    rng = np.random.default_rng(0)
    pts = np.concatenate([rng.random((300, 2)), [[0, 0], [1, 1], [1, 0], [0, 1]]])
    keys = np.empty(len(pts), dtype=np.uint32)
    dc_arrays._cell_keys(pts, 0.0, 1.0, 0.0, 1.0, keys)
    top = (1 << 16) - 1
    for i, (x, y) in enumerate(pts):
        cx = min(int(x * top), top)
        cy = min(int(y * top), top)
        assert keys[i] == _morton_reference(cx, cy), i
    # the corners of the bounding square reach the first and the last cell
    assert keys[-4] == 0 and keys[-3] == 2 ** 32 - 1
    assert keys[-2] == 0xAAAAAAAA and keys[-1] == 0x55555555


def test_cell_keys_are_monotone_along_each_axis():
    rng = np.random.default_rng(1)
    pts = rng.normal(0, 1e3, (500, 2))
    keys = np.empty(len(pts), dtype=np.uint32)
    dc_arrays._cell_keys(pts, pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(),
                         pts[:, 1].max(), keys)
    cols = np.array([sum(((int(k) >> (2 * b + 1)) & 1) << b for b in range(16)) for k in keys])
    rows = np.array([sum(((int(k) >> (2 * b)) & 1) << b for b in range(16)) for k in keys])
    ox = np.argsort(pts[:, 0], kind="stable")
    oy = np.argsort(pts[:, 1], kind="stable")
    assert np.all(np.diff(cols[ox]) >= 0) and np.all(np.diff(rows[oy]) >= 0)
    assert cols.max() == 2 ** 16 - 1 or rows.max() == 2 ** 16 - 1


@pytest.mark.parametrize("dtype, bits", [(np.uint32, 32), (np.uint32, 5), (np.uint64, 64)])
def test_radix_sort_pairs_is_a_stable_sort(dtype, bits):
    rng = np.random.default_rng(2)
    n = 3000
    keys = rng.integers(0, 2 ** min(bits, 40), n, dtype=np.uint64).astype(dtype)
    keys[::7] = keys[0]                       # many equal keys: stability shows
    values = rng.permutation(n).astype(np.int32)
    ks, vs = radix_sort_pairs(keys.copy(), values.copy(), bits, np.empty_like(keys),
                              np.empty_like(values))
    ref = np.argsort(keys, kind="stable")
    assert np.array_equal(ks, keys[ref]) and np.array_equal(vs, values[ref])
    k2 = keys.copy()
    order = radix_argsort(k2, bits, np.empty(n, dtype=np.int64), np.empty_like(keys),
                          np.empty(n, dtype=np.int64))
    assert np.array_equal(order, ref) and np.array_equal(k2, keys[ref])


def test_sort_gather_orders_rows_by_key():
    rng = np.random.default_rng(3)
    pts = rng.random((400, 2))
    keys = rng.integers(0, 50, 400).astype(np.uint32)
    rows = np.arange(0, 400, 2, dtype=np.int32)       # a subset, in input order
    spts = np.empty((200, 2))
    labels = np.empty(200, dtype=np.int32)
    skeys = np.empty(200, dtype=np.uint32)
    dc_arrays.sort_gather(pts, keys[rows].copy(), rows.copy(), spts, labels, skeys)
    ref = rows[np.argsort(keys[rows], kind="stable")]
    assert np.array_equal(labels, ref)
    assert np.array_equal(spts, pts[ref]) and np.array_equal(skeys, keys[ref])


def test_sort_key_runs_orders_each_run_by_x_then_y():
    rng = np.random.default_rng(4)
    n = 600
    # keys sorted, with runs of lengths 1 to 30 (longer than several gaps), then single rows
    lengths = np.concatenate([np.arange(1, 31), np.ones(n, dtype=int)])
    keys = np.repeat(np.arange(lengths.size), lengths)[:n].astype(np.uint32)
    pts = rng.integers(0, 6, (n, 2)).astype(float)    # ties in x and exact duplicates
    labels = rng.permutation(n).astype(np.int32)
    p, lab = pts.copy(), labels.copy()
    moved = dc_arrays.sort_key_runs(p, lab, keys)
    _, counts = np.unique(keys, return_counts=True)
    assert moved == counts[counts > 1].sum()
    ref = np.lexsort((pts[:, 1], pts[:, 0], keys))
    assert np.array_equal(p, pts[ref])
    # each label moved with its point (equal points may come in either order)
    assert sorted(zip(map(tuple, p), lab)) == sorted(zip(map(tuple, pts), labels))
    single = counts[np.searchsorted(np.unique(keys), keys)] == 1
    assert single.sum() > 100 and np.array_equal(lab[single], labels[single])


@pytest.mark.parametrize("scale", [1.0, 2.0 ** -1000, 2.0 ** 600, 0.0])
def test_bounds_part_gives_the_bounds_and_the_predicate_choice(scale):
    rng = np.random.default_rng(5)
    pts = rng.normal(0, 1, (257, 2)) * scale
    pts[3] = 0.0                                        # zeros do not count as smallest
    b = [parallel._bounds_part(pts, 0, 100), parallel._bounds_part(pts, 100, 257)]
    assert min(b[0][0], b[1][0]) == pts[:, 0].min() and max(b[0][1], b[1][1]) == pts[:, 0].max()
    assert min(b[0][2], b[1][2]) == pts[:, 1].min() and max(b[0][3], b[1][3]) == pts[:, 1].max()
    mags = np.abs(pts).ravel()
    low = min(b[0][4], b[1][4])
    assert low == (mags[mags > 0].min() if np.any(mags > 0) else np.inf)
    assert max(b[0][5], b[1][5]) == mags.max()
    assert parallel._magnitudes_ordinary(low, max(b[0][5], b[1][5])) == points_are_ordinary(pts)
    assert parallel._ordinary(pts) == points_are_ordinary(pts)
