"""The implementations bench.py times: ours and the optional peers, behind one small interface.

Every runner has ``name``, ``label``, ``available()`` -> (bool, note), ``version()``,
``prepare(points)`` (untimed: input conversion, warm-up, starting a helper process),
``run()`` -> seconds for one triangulation call, ``triangles()`` -> the last result as an
(m, 3) array (or None) and ``close()``.  Only the triangulation call itself is inside the timed
region; the points are already in memory in the form the implementation takes.
"""
import gc
import json
import os
import select
import shutil
import subprocess
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
NODE_SCRIPT = os.path.join(HERE, "delaunator_bench.mjs")
NODE_MODULES = os.path.join(HERE, "node_modules")

__all__ = ["Ours", "TrianglePeer", "ScipyPeer", "DelaunatorPeer", "RUNNERS", "PEER_NAMES",
           "install_delaunator", "write_f64"]


class PeerTimeout(RuntimeError):
    """A helper process did not answer within its time budget."""


def write_f64(points, path):
    """Write points as raw little-endian float64 x0 y0 x1 y1 ... (what the node driver reads)."""
    np.ascontiguousarray(points, dtype="<f8").tofile(path)


class _InProcess:
    """A Python callable timed with perf_counter; the previous result is freed before timing."""

    name = label = ""

    def __init__(self):
        self._points = None
        self._result = None

    def prepare(self, points):
        self._points = points
        self._result = None

    def _call(self, points):
        raise NotImplementedError

    def run(self):
        self._result = None  # why: freeing the last result inside the timed region is not its cost
        gc.collect()
        t0 = time.perf_counter()
        result = self._call(self._points)
        elapsed = time.perf_counter() - t0
        self._result = result
        return elapsed

    def close(self):
        self._points = self._result = None


class Ours(_InProcess):
    name, label = "ours", "pydelaunay"

    import_s = None

    def available(self):
        t0 = time.perf_counter()
        try:
            import pydelaunay  # noqa: F401
        except ImportError as exc:  # pragma: no cover - the benchmark's reason to exist
            return False, f"pydelaunay not importable: {exc}"
        self.import_s = time.perf_counter() - t0  # why: numba loads cached kernels at import
        return True, ""

    def version(self):
        import pydelaunay
        return pydelaunay.__version__

    def warm_up(self):
        """Compile the kernels (or load them from numba's cache); returns the seconds it took."""
        import pydelaunay
        pts = np.random.default_rng(12345).random((1000, 2))
        t0 = time.perf_counter()
        pydelaunay.delaunay(pts)
        return time.perf_counter() - t0

    def _call(self, points):
        import pydelaunay
        return pydelaunay.delaunay(points)

    def triangles(self):
        return None if self._result is None else self._result.triangles

    def stats(self):
        return None if self._result is None else dict(self._result.stats)


class TrianglePeer(_InProcess):
    """Shewchuk's Triangle through the `triangle` package: 'Q' = quiet, default divide and conquer."""

    name, label = "triangle", "Triangle"

    def available(self):
        try:
            import triangle  # noqa: F401
        except ImportError:
            return False, "`triangle` not installed (pip install triangle)"
        return True, ""

    def version(self):
        from importlib.metadata import version
        try:
            return version("triangle")
        except Exception:  # pragma: no cover
            return "?"

    def _call(self, points):
        import triangle
        return triangle.triangulate({"vertices": points}, "Q")

    def triangles(self):
        return None if self._result is None else self._result["triangles"]


class ScipyPeer(_InProcess):
    """scipy.spatial.Delaunay (Qhull)."""

    name, label = "scipy", "scipy"

    def available(self):
        try:
            import scipy.spatial  # noqa: F401
        except ImportError:
            return False, "scipy not installed"
        return True, ""

    def version(self):
        import scipy
        return scipy.__version__

    def _call(self, points):
        from scipy.spatial import Delaunay
        return Delaunay(points)

    def triangles(self):
        return None if self._result is None else self._result.simplices


def node_executable():
    return shutil.which("node")


def delaunator_installed():
    return os.path.isfile(os.path.join(NODE_MODULES, "delaunator", "package.json"))


def install_delaunator(log=print):
    """``npm install --prefix benchmarks``: the version pinned in benchmarks/package.json."""
    npm = shutil.which("npm")
    if npm is None:
        return False, "npm not found"
    log("installing Delaunator: npm install --prefix benchmarks (pinned in package.json)")
    proc = subprocess.run([npm, "install", "--prefix", HERE, "--no-audit", "--no-fund"],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        return False, f"npm install failed: {proc.stderr.strip()[-300:]}"
    return delaunator_installed(), ""


class DelaunatorPeer:
    """Delaunator on node, in a helper process that keeps the input and answers 'run' lines.

    The helper reads the points from a raw float64 file, does one untimed warm-up run, then times
    ``new Delaunator(coords)`` with performance.now() for every 'run' we send; so node's start-up,
    the file read and the pipe are outside the measured time, and the runs interleave with ours.
    """

    name, label = "delaunator", "Delaunator"

    def __init__(self, timeout=120.0, tmpdir=None):
        self.timeout = timeout
        self.tmpdir = tmpdir
        self._proc = None
        self._path = None
        self._ntri = None

    def available(self):
        if node_executable() is None:
            return False, "node not found"
        if not delaunator_installed():
            return False, "Delaunator not installed (use --install-delaunator)"
        return True, ""

    def version(self):
        try:
            with open(os.path.join(NODE_MODULES, "delaunator", "package.json")) as fh:
                ver = json.load(fh)["version"]
            node = subprocess.run([node_executable(), "--version"], capture_output=True,
                                  text=True).stdout.strip()
            return f"{ver} (node {node})"
        except Exception:  # pragma: no cover
            return "?"

    def _readline(self, timeout):
        ready, _, _ = select.select([self._proc.stdout], [], [], timeout)
        if not ready:
            raise PeerTimeout(f"Delaunator gave no answer within {timeout:.0f} s")
        line = self._proc.stdout.readline()
        if not line:
            err = self._proc.stderr.read()
            raise RuntimeError(f"Delaunator helper exited: {err.strip()[-500:]}")
        return json.loads(line)

    def prepare(self, points):
        self.close()
        import tempfile
        fd, self._path = tempfile.mkstemp(suffix=".f64", dir=self.tmpdir)
        os.close(fd)
        write_f64(points, self._path)
        self._proc = subprocess.Popen(
            [node_executable(), "--expose-gc", NODE_SCRIPT, self._path, "--serve"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            bufsize=1)
        msg = self._readline(self.timeout + 30.0)  # start-up + file read + warm-up
        self._ntri = msg["triangles"]

    def run(self):
        self._proc.stdin.write("run\n")
        self._proc.stdin.flush()
        msg = self._readline(self.timeout)
        self._ntri = msg["triangles"]
        return msg["ms"] / 1e3

    def triangles(self):
        return None  # only the count crosses the pipe

    def triangle_count(self):
        return self._ntri

    def close(self):
        if self._proc is not None:
            try:
                self._proc.stdin.write("quit\n")
                self._proc.stdin.flush()
                self._proc.wait(timeout=10)
            except Exception:
                self._proc.kill()
                self._proc.wait()
            for fh in (self._proc.stdin, self._proc.stdout, self._proc.stderr):
                try:
                    fh.close()
                except Exception:
                    pass
            self._proc = None
        if self._path is not None:
            try:
                os.unlink(self._path)
            except OSError:
                pass
            self._path = None


RUNNERS = {"ours": Ours, "triangle": TrianglePeer, "scipy": ScipyPeer,
           "delaunator": DelaunatorPeer}
PEER_NAMES = ("triangle", "scipy", "delaunator")
