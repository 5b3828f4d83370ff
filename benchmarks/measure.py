"""Fresh-process measurements for bench.py: peak memory and JIT (compile / cache-load) cost.

Peak memory
    One child process per (implementation, kind, n).  The parent writes the points to a raw
    float64 file; the child imports its library (ours also does its JIT warm-up on 1000 points),
    reads the points with ``np.fromfile`` (no temporaries), records its peak RSS (the baseline:
    interpreter + libraries + compiled code + the input), makes ONE triangulation call and records
    its peak RSS again.  ``delta`` = after - baseline is the extra peak resident memory the call
    needed (its working arrays and its result); ``abs`` is the child's whole peak.
    Delaunator's child is node and reports the same two figures (after reading the file; after
    one ``new Delaunator``).

    Peak RSS is Linux's VmHWM from /proc/self/status, not ``ru_maxrss``: a child's ru_maxrss
    (from inside, from ``os.wait4`` or from RUSAGE_CHILDREN) also counts the image it was forked
    from, i.e. the parent's RSS (~200 MiB for bench.py with numba and scipy loaded), which hides
    every peak below it.  VmHWM belongs to the exec'd image alone.  Off Linux, ru_maxrss is used
    and reported as the source.

JIT cost
    ``cold``: a fresh interpreter with ``NUMBA_CACHE_DIR`` set to a new empty temp dir times
    ``import pydelaunay`` + ``pydelaunay.delaunay(1000 uniform points)`` (numpy is imported and
    the points are made before the clock starts).  ``warm``: the same, again, with that now filled
    cache dir (median of ``repeats`` runs).

Run as a script only as the child: ``python measure.py mem IMPL FILE``.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))

__all__ = ["peak_memory", "jit_cost"]

_JIT_CHILD = r"""
import json, time
import numpy as np
pts = np.random.default_rng(12345).random((1000, 2))
t0 = time.perf_counter()
import pydelaunay
t1 = time.perf_counter()
tri = pydelaunay.delaunay(pts)
t2 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "first_call_s": t2 - t1, "total_s": t2 - t0,
                  "triangles": int(len(tri.triangles))}))
"""


def vm_hwm_kb():
    """This process's peak resident set (VmHWM, kB) from /proc/self/status, or None off Linux."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def peak_kb():
    """(peak RSS in kB, source): VmHWM where /proc exists, else ru_maxrss (see module doc)."""
    hwm = vm_hwm_kb()
    if hwm is not None:
        return hwm, "VmHWM"
    import resource
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return (rss // 1024 if sys.platform == "darwin" else rss), "ru_maxrss"


def peak_memory(impl, path, timeout=600.0):
    """Peak-RSS figures (MiB) of one call of ``impl`` on the points in raw float64 file ``path``.

    Returns a dict with ``delta_mib``, ``abs_mib``, ``baseline_mib`` and ``triangles``, or with
    ``error``.
    """
    if impl == "delaunator":
        from peers import NODE_SCRIPT, node_executable
        cmd = [node_executable(), NODE_SCRIPT, path, "--memory"]
    else:
        cmd = [sys.executable, os.path.abspath(__file__), "mem", impl, path]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=HERE, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {timeout:.0f} s"}
    if proc.returncode != 0:
        return {"error": f"exit {proc.returncode}: {proc.stderr.strip()[-300:]}"}
    msg = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"delta_mib": (msg["peak_kb"] - msg["baseline_kb"]) / 1024.0,
            "baseline_mib": msg["baseline_kb"] / 1024.0,
            "abs_mib": msg["peak_kb"] / 1024.0,
            "source": msg.get("source", "?"),
            "triangles": msg["triangles"]}


def _jit_once(cache_dir, timeout):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", _JIT_CHILD], capture_output=True, text=True,
                          env=env, timeout=timeout)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"JIT child failed: {proc.stderr.strip()[-500:]}")
    msg = json.loads(proc.stdout.strip().splitlines()[-1])
    msg["process_wall_s"] = wall
    return msg


def jit_cost(repeats=3, timeout=900.0):
    """Cold-compile and warm-cache cost of ``import pydelaunay`` + the first ``delaunay`` call."""
    import statistics
    with tempfile.TemporaryDirectory(prefix="pydelaunay-numba-cache-") as cache_dir:
        cold = _jit_once(cache_dir, timeout)
        warm = [_jit_once(cache_dir, timeout) for _ in range(repeats)]
    med = {k: statistics.median(w[k] for w in warm)
           for k in ("import_s", "first_call_s", "total_s", "process_wall_s")}
    return {"cold": cold, "warm_median": med, "warm_runs": warm, "warm_repeats": repeats}


def _child_memory(impl, path):
    import numpy as np
    sys.path.insert(0, HERE)
    from peers import RUNNERS
    runner = RUNNERS[impl]()
    ok, note = runner.available()
    if not ok:
        raise SystemExit(note)
    if impl == "ours":
        runner.warm_up()
    pts = np.fromfile(path, dtype="<f8").reshape(-1, 2)
    runner.prepare(pts)
    base, source = peak_kb()
    runner.run()
    peak, _ = peak_kb()
    tris = runner.triangles()
    print(json.dumps({"baseline_kb": base, "peak_kb": peak, "source": source,
                      "triangles": None if tris is None else int(len(tris))}))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "mem":
        _child_memory(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit("usage: python measure.py mem IMPL FILE  (bench.py runs this)")
