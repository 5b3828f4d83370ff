"""The allocating helpers of :func:`small.small_mesh`: arrays filled, grown (the refinement's
arrays between its kernel's calls), gathered, the size field's new tables, the hull's
segments. (``small_stages`` holds the kernels that allocate nothing.)"""
import numpy as np
from numba import njit

from ..constrain.regions import hull_loop


# (loops, not slice assignments or numpy's helpers: each of those compiles its own
# implementation, with the error paths, into the driver; they made half its compile time)
@njit(cache=True)
def _filled(size, fill):
    out = np.empty(size, dtype=type(fill))
    for i in range(size):
        out[i] = fill
    return out


@njit(cache=True)
def _grown(a, size):
    """``a`` in an array of ``size`` entries (cut to it when shorter)."""
    out = np.empty(size, dtype=a.dtype)
    for i in range(min(a.shape[0], size)):
        out[i] = a[i]
    return out


@njit(cache=True)
def _grown_fill(a, size, fill):
    out = np.empty(size, dtype=a.dtype)
    for i in range(a.shape[0]):
        out[i] = a[i]
    for i in range(a.shape[0], size):
        out[i] = fill
    return out


@njit(cache=True)
def _grown_rows(a, size):
    """:func:`_grown` for rows of two."""
    out = np.empty((size, 2), dtype=a.dtype)
    for i in range(min(a.shape[0], size)):
        out[i, 0] = a[i, 0]
        out[i, 1] = a[i, 1]
    return out


@njit(cache=True)
def _gathered(table, code, slots):
    """``table[code[slots]]``."""
    out = np.empty(slots.shape[0])
    for i in range(slots.shape[0]):
        out[i] = table[code[slots[i]]]
    return out


@njit(cache=True)
def _retabled(state_of, static_tab, bound, code, slots, static, want):
    """``refinement._Rounds.retable``'s new tables: a code of its own for each triangle of
    ``slots``, with its old code's region state, its ``static`` bound and its new bound
    ``want``."""
    base = bound.shape[0]
    k = slots.shape[0]
    state2 = _grown(state_of, base + k)
    static2 = _grown(static_tab, base + k)
    bound2 = _grown(bound, base + k)
    code2 = _grown(code, code.shape[0])
    for i in range(k):
        state2[base + i] = state_of[code[slots[i]]]
        static2[base + i] = static[i]
        bound2[base + i] = want[i]
        code2[slots[i]] = base + i
    return state2, static2, bound2, code2


@njit(cache=True)
def _hull_segments(tv, tn, ntri, labels, n, seg, smark):
    """``mesh_input._with_hull_segments`` (the hull's edges not among the segments, marker 1,
    in hull order)."""
    hull = hull_loop(tv, tn, ntri, labels, n)
    nh = hull.shape[0]
    m = max(n, 1)
    ns = seg.shape[0]
    have = np.empty(ns, dtype=np.int64)
    for i in range(ns):
        have[i] = min(seg[i, 0], seg[i, 1]) * m + max(seg[i, 0], seg[i, 1])
    out = np.empty((ns + nh, 2), dtype=np.int64)
    for i in range(ns):
        out[i, 0] = seg[i, 0]
        out[i, 1] = seg[i, 1]
    k = ns
    for i in range(nh):
        a = np.int64(hull[i])
        b = np.int64(hull[(i + 1) % nh])
        key = min(a, b) * m + max(a, b)
        new = True
        for j in range(ns):         # (a small call: few segments)
            if have[j] == key:
                new = False
                break
        if new:
            out[k, 0] = a
            out[k, 1] = b
            k += 1
    marks = np.empty(k, dtype=np.int32)
    for i in range(k):
        marks[i] = smark[i] if i < ns else 1
    return _grown_rows(out, k), marks
