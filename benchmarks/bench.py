#!/usr/bin/env python
"""Side-by-side benchmark of pydelaunay against Triangle, scipy (Qhull) and Delaunator (issue 2).

    python benchmarks/bench.py                      # 1e4, 1e5, 1e6 x all four kinds, all peers
    python benchmarks/bench.py --quick              # smoke run, well under a minute
    python benchmarks/bench.py --sizes 1e4 1e5 1e6 --install-delaunator --markdown results/run.md

For every (kind, n) all implementations run in the same process run, interleaved (ours, then each
peer, ``--repeat`` times); the table shows medians and ours/peer ratios (< 1: we are faster).
Peak memory (n >= 1e6) and the JIT cost are measured in fresh subprocesses (see measure.py).
See benchmarks/README.md for what every column means.  Needs only numpy + pydelaunay; every
peer is optional and skipped with a note when it is missing.
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import inputs  # noqa: E402
import measure  # noqa: E402
import peers  # noqa: E402

# kinds whose Delaunay triangulation is unique, so every correct implementation returns the same
# triangles; on grid and cocircular inputs only the triangle count (2n - 2 - hull points) agrees
UNIQUE_KINDS = ("uniform", "clustered")
DEFAULT_SIZES = (10_000, 100_000, 1_000_000)
HUGE = 10_000_000


def parse_size(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a size: {text!r} (write e.g. 1e5 or 100000)")
    if value != int(value) or value < 3:
        raise argparse.ArgumentTypeError(f"size must be an integer >= 3, got {text!r}")
    return int(value)


def default_repeat(n):
    return 5 if n <= 100_000 else 3 if n <= 1_000_000 else 1


def build_parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sizes", nargs="+", type=parse_size, metavar="N",
                   help="point counts (default 1e4 1e5 1e6; --huge adds 1e7)")
    p.add_argument("--huge", action="store_true", help="also run n = 1e7")
    p.add_argument("--kinds", nargs="+", choices=inputs.KINDS, metavar="KIND",
                   help=f"inputs to run (default all: {' '.join(inputs.KINDS)})")
    p.add_argument("--repeat", type=int, metavar="R",
                   help="timed runs per implementation (default 5 for n <= 1e5, 3 for 1e6, "
                        "1 above)")
    p.add_argument("--peers", nargs="*", metavar="PEER",
                   choices=list(peers.PEER_NAMES) + ["none"],
                   help=f"peers to run (default all available: {' '.join(peers.PEER_NAMES)}; "
                        "'none' or nothing: ours only)")
    p.add_argument("--quick", action="store_true",
                   help="smoke run: n = 1e4, 3 repeats, no memory or JIT measurement")
    p.add_argument("--install-delaunator", action="store_true",
                   help="npm install --prefix benchmarks (version pinned in package.json)")
    p.add_argument("--scipy-max-n", type=parse_size, default=1_000_000, metavar="N",
                   help="skip scipy above this n (default 1e6; it takes ~15-20 s at 1e6)")
    p.add_argument("--max-call-seconds", type=float, metavar="S",
                   help="skip a peer whose call is predicted (from the previous size) to take "
                        "longer than S, and run it once only when a call took longer "
                        "(default 60, 5 with --quick)")
    p.add_argument("--no-memory", action="store_true", help="skip the peak-memory subprocesses")
    p.add_argument("--memory-min-n", type=parse_size, default=1_000_000, metavar="N",
                   help="measure peak memory for n >= N (default 1e6)")
    p.add_argument("--memory-peers", nargs="*", default=["triangle", "delaunator"],
                   choices=list(peers.PEER_NAMES), metavar="PEER",
                   help="peers whose peak memory is measured besides ours "
                        "(default: triangle delaunator)")
    p.add_argument("--no-jit", action="store_true", help="skip the cold/warm JIT measurement")
    p.add_argument("--jit-repeat", type=int, default=3, metavar="R",
                   help="warm-cache JIT runs (median; default 3)")
    p.add_argument("--seed", type=int, default=0, help="input seed (default 0)")
    p.add_argument("--json", metavar="PATH", help="write every measurement as JSON")
    p.add_argument("--markdown", metavar="PATH", help="write the tables as GitHub markdown")
    return p


def resolve(args):
    """Fill in the defaults that depend on other options."""
    if args.quick:
        args.sizes = args.sizes or [10_000]
        args.repeat = args.repeat or 3
        args.no_memory = True
        args.no_jit = True
        if args.max_call_seconds is None:
            args.max_call_seconds = 5.0
    if args.max_call_seconds is None:
        args.max_call_seconds = 60.0
    sizes = list(args.sizes or DEFAULT_SIZES)
    if args.huge and HUGE not in sizes:
        sizes.append(HUGE)
    args.sizes = sorted(set(sizes))
    args.kinds = list(args.kinds or inputs.KINDS)
    if args.peers is None:
        args.peers = list(peers.PEER_NAMES)
    args.peers = [p for p in dict.fromkeys(args.peers) if p != "none"]
    if args.repeat is not None and args.repeat < 1:
        raise SystemExit("--repeat must be >= 1")
    return args


# ---------------------------------------------------------------------------------------------
# formatting

def fmt_s(t):
    return "—" if t is None else f"{t:.3g}"


def fmt_ratio(r):
    return "—" if r is None else f"{r:.2f}"


def fmt_int(v):
    return "—" if v is None else f"{v:,}"


def fmt_mib(v):
    return "—" if v is None else f"{v:.0f}"


def table_columns(peer_names, labels):
    cols = ["kind", "n", "ours (s)"]
    for p in peer_names:
        cols += [f"{labels[p]} (s)", f"ours/{labels[p]}"]
    cols += ["flips", "exact", "triangles", "check"]
    return cols


def row_cells(row, peer_names):
    cells = [row["kind"], fmt_int(row["n"]), fmt_s(row["median_s"].get("ours"))]
    for p in peer_names:
        cells += [fmt_s(row["median_s"].get(p)), fmt_ratio(row["ratio"].get(p))]
    st = row.get("stats") or {}
    cells += [fmt_int(st.get("flips")), fmt_int(st.get("exact")),
              fmt_int(row["triangles"].get("ours")), row["check"]]
    return cells


def text_table(cols, rows):
    widths = [max(len(c), *(len(r[i]) for r in rows)) if rows else len(c)
              for i, c in enumerate(cols)]
    line = "  ".join(c.rjust(w) for c, w in zip(cols, widths))
    out = [line, "-" * len(line)]
    out += ["  ".join(v.rjust(w) for v, w in zip(r, widths)) for r in rows]
    return "\n".join(out)


def md_table(cols, rows):
    out = ["| " + " | ".join(cols) + " |",
           "|" + "|".join("---" if i == 0 else "---:" for i in range(len(cols))) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# environment

def environment(runners):
    env = {"date": datetime.datetime.now().isoformat(timespec="seconds"),
           "python": platform.python_version(), "numpy": np.__version__,
           "platform": platform.platform(), "cpus": os.cpu_count(),
           "command": " ".join([os.path.basename(sys.executable)] + sys.argv)}
    try:
        import numba
        env["numba"] = numba.__version__
    except ImportError:  # pragma: no cover
        pass
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    env["cpu"] = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", HERE, "status", "--porcelain", "--", "../src"],
                               capture_output=True, text=True).stdout.strip()
        if rev:
            env["git"] = rev + (" (src modified)" if dirty else "")
    except OSError:
        pass
    env["versions"] = {name: r.version() for name, r in runners.items()}
    return env


def loadavg():
    try:
        return os.getloadavg()[0]
    except OSError:  # pragma: no cover
        return None


# ---------------------------------------------------------------------------------------------
# sanity

def canonical(tris):
    """The triangle set as sorted rows in lexicographic order (orientation and order removed)."""
    t = np.sort(np.asarray(tris, dtype=np.int64), axis=1)
    return t[np.lexsort((t[:, 2], t[:, 1], t[:, 0]))]


def sanity(kind, counts, arrays, log):
    """Compare triangle counts (and, for unique kinds, the triangle sets) with the peers'."""
    ours = counts.get("ours")
    notes, bad = [], False
    for p, c in counts.items():
        if p == "ours" or c is None:
            continue
        if c != ours:
            notes.append(f"{p} {c:,} triangles vs ours {ours:,}")
            bad = bad or kind in UNIQUE_KINDS
    if kind in UNIQUE_KINDS and arrays.get("ours") is not None and \
            arrays.get("triangle") is not None and counts.get("triangle") == ours:
        if not np.array_equal(canonical(arrays["ours"]), canonical(arrays["triangle"])):
            notes.append("triangle sets differ from Triangle's")
            bad = True
        else:
            notes.append("same triangles as Triangle")
    if bad:
        log(f"!!! SANITY MISMATCH on {kind}: " + "; ".join(notes), err=True)
        return "MISMATCH", notes, True
    compared = [p for p in counts if p != "ours" and counts[p] is not None]
    if not compared:
        return "-", notes, False
    return "ok" if not notes or notes == ["same triangles as Triangle"] else "note", notes, False


# ---------------------------------------------------------------------------------------------
# the timed runs

def summarise_stats(stats):
    if not stats:
        return None
    exact = sum(v for k, v in stats.items() if k.endswith("_exact"))
    return {"flips": stats.get("flips"), "exact": exact, "raw": stats}


def bench_case(kind, n, args, runners, history, log):
    pts = inputs.make(kind, n, args.seed)
    m = len(pts)
    repeat = args.repeat or default_repeat(m)
    notes = []
    active = {}
    for name, runner in runners.items():
        if name == "scipy" and m > args.scipy_max_n:
            notes.append(f"scipy skipped above n = {args.scipy_max_n:,} (--scipy-max-n)")
            continue
        prev = history.get((name, kind))
        if name != "ours" and prev is not None:
            n_prev, t_prev = prev
            predicted = t_prev * (m / n_prev) * 1.2
            ours_prev = history.get(("ours", kind))
            if ours_prev is not None and ours_prev[0] == n_prev and t_prev > 100 * ours_prev[1]:
                # why: a peer 100x slower than us has left n log n behaviour (Qhull on
                # cocircular input is quadratic); a linear guess would start a call of many minutes
                predicted = t_prev * (m / n_prev) ** 2.5
            if predicted > args.max_call_seconds:
                notes.append(f"{name} skipped: predicted {predicted:.0f} s per call "
                             f"> --max-call-seconds {args.max_call_seconds:g}")
                continue
        try:
            runner.prepare(pts)
        except Exception as exc:
            notes.append(f"{name} failed to start: {exc}")
            runner.close()
            continue
        active[name] = runner

    times = {name: [] for name in active}
    once = set()
    for r in range(repeat):
        for name, runner in list(active.items()):
            if name in once and r > 0:
                continue
            try:
                t = runner.run()
            except Exception as exc:
                notes.append(f"{name} failed: {exc}")
                runner.close()
                del active[name]
                continue
            times[name].append(t)
            if name != "ours" and t > args.max_call_seconds:
                once.add(name)
    for name in once:
        notes.append(f"{name}: one run only (a call took > {args.max_call_seconds:g} s)")

    medians = {name: statistics.median(ts) for name, ts in times.items() if ts}
    for name, med in medians.items():
        history[(name, kind)] = (m, med)
    ratio = {p: medians["ours"] / medians[p] for p in medians
             if p != "ours" and "ours" in medians and medians[p] > 0}

    counts, arrays = {}, {}
    for name, runner in runners.items():
        if name not in medians:
            continue
        tris = runner.triangles()
        if tris is not None:
            arrays[name] = tris
            counts[name] = int(len(tris))
        elif hasattr(runner, "triangle_count"):
            counts[name] = runner.triangle_count()
    stats = summarise_stats(runners["ours"].stats()) if "ours" in medians else None
    check, check_notes, bad = sanity(kind, counts, arrays, log)
    notes += check_notes
    for runner in runners.values():
        runner.close()
    return {"kind": kind, "n": m, "n_requested": n, "repeat": repeat,
            "times_s": times, "median_s": medians, "ratio": ratio, "triangles": counts,
            "stats": stats, "check": check, "notes": notes, "mismatch": bad,
            "loadavg": loadavg()}


def bench_memory(args, runners, log):
    names = ["ours"] + [p for p in args.memory_peers if p in runners]
    sizes = [n for n in args.sizes if n >= args.memory_min_n]
    rows = []
    if not sizes:
        return rows
    with tempfile.TemporaryDirectory(prefix="pydelaunay-bench-") as tmp:
        for kind in args.kinds:
            for n in sizes:
                pts = inputs.make(kind, n, args.seed)
                path = os.path.join(tmp, f"{kind}-{n}.f64")
                peers.write_f64(pts, path)
                row = {"kind": kind, "n": len(pts), "input_mib": pts.nbytes / 2**20, "mem": {}}
                del pts
                for name in names:
                    log(f"  memory: {name} {kind} n={n:,} ...", end="")
                    res = measure.peak_memory(name, path)
                    row["mem"][name] = res
                    log(f" {res.get('delta_mib', 0):.0f} MiB" if "error" not in res
                        else f" error: {res['error']}")
                rows.append(row)
                os.unlink(path)
    return rows


def memory_table(rows, names):
    cols = ["kind", "n", "input (MiB)"]
    for p in names:
        cols += [f"{p} Δpeak (MiB)", f"{p} abs (MiB)"]
    if "triangle" in names:
        cols.append("ours/Triangle Δ")
    cells = []
    for row in rows:
        c = [row["kind"], fmt_int(row["n"]), f"{row['input_mib']:.0f}"]
        for p in names:
            res = row["mem"].get(p, {})
            c += [fmt_mib(res.get("delta_mib")), fmt_mib(res.get("abs_mib"))]
        if "triangle" in names:
            a = row["mem"].get("ours", {}).get("delta_mib")
            b = row["mem"].get("triangle", {}).get("delta_mib")
            c.append(fmt_ratio(a / b) if a is not None and b else "—")
        cells.append(c)
    return cols, cells


def jit_lines(jit):
    cold, warm = jit["cold"], jit["warm_median"]
    return [f"cold compile (empty NUMBA_CACHE_DIR): {cold['total_s']:.2f} s "
            f"(import {cold['import_s']:.2f} s + first call {cold['first_call_s']:.2f} s; "
            f"process wall {cold['process_wall_s']:.2f} s)",
            f"warm cache (same dir, median of {jit['warm_repeats']}): {warm['total_s']:.2f} s "
            f"(import {warm['import_s']:.2f} s + first call {warm['first_call_s']:.2f} s; "
            f"process wall {warm['process_wall_s']:.2f} s; runs: "
            + ", ".join(f"{w['total_s']:.2f}" for w in jit["warm_runs"]) + " s)"]


# ---------------------------------------------------------------------------------------------

def main(argv=None):
    args = resolve(build_parser().parse_args(argv))

    def log(msg, end="\n", err=False):
        print(msg, end=end, file=sys.stderr if err else sys.stdout, flush=True)

    if args.install_delaunator and "delaunator" in args.peers and not peers.delaunator_installed():
        ok, note = peers.install_delaunator(log)
        if not ok:
            log(f"note: could not install Delaunator: {note}")

    runners, skipped = {}, {}
    ours = peers.Ours()
    ok, note = ours.available()
    if not ok:
        log(f"error: {note}", err=True)
        return 2
    runners["ours"] = ours
    for name in args.peers:
        runner = peers.RUNNERS[name]()
        ok, note = runner.available()
        if ok:
            runners[name] = runner
        else:
            skipped[name] = note
            log(f"note: peer {name} skipped: {note}")
    labels = {r: runners[r].label for r in runners}
    peer_names = [p for p in peers.PEER_NAMES if p in runners]

    env = environment(runners)
    log("pydelaunay benchmark  " + ", ".join(f"{k} {v}" for k, v in env["versions"].items()))
    log(f"{env.get('cpu', '?')}, {env['cpus']} cpus, python {env['python']}, numpy "
        f"{env['numpy']}, numba {env.get('numba', '?')}, load {loadavg():.2f}")
    warm = ours.warm_up()
    log(f"ours: import {ours.import_s:.2f} s + JIT warm-up call on 1000 points {warm:.2f} s "
        "(compile or cache load), not timed below")
    log(f"repeats: {args.repeat or 'default (5 for n <= 1e5, 3 for 1e6, 1 above)'}; "
        "medians in seconds; ratio = ours / peer (< 1: ours faster)\n")

    cols = table_columns(peer_names, labels)
    rows, history = [], {}
    for kind in args.kinds:
        for n in args.sizes:
            log(f"  running {kind} n={n:,} ...", err=True)
            row = bench_case(kind, n, args, runners, history, log)
            rows.append(row)
            log("    " + ", ".join(f"{k} {fmt_s(v)} s" for k, v in row["median_s"].items())
                + f"  [{row['check']}]", err=True)
    all_cells = [row_cells(r, peer_names) for r in rows]
    log(text_table(cols, all_cells))
    notes = [f"{r['kind']} n={r['n']:,}: {note}" for r in rows for note in r["notes"]]
    notes += [f"{name}: {note}" for name, note in skipped.items()]
    if notes:
        log("\nnotes:\n" + "\n".join("  " + x for x in notes))

    mem_rows, mem_names = [], []
    if not args.no_memory:
        mem_names = ["ours"] + [p for p in args.memory_peers if p in runners]
        if any(n >= args.memory_min_n for n in args.sizes):
            log("\npeak memory (fresh process per implementation, kind and n; MiB):")
            mem_rows = bench_memory(args, runners, log)
            mcols, mcells = memory_table(mem_rows, mem_names)
            log(text_table(mcols, mcells))
            log("Δpeak = the child's peak RSS (VmHWM) after one call - before it (input, "
                "libraries and compiled code already loaded); abs = the child's whole peak")

    jit = None
    if not args.no_jit:
        log("\nJIT cost (fresh interpreters; import pydelaunay + delaunay(1000 points)):")
        try:
            jit = measure.jit_cost(args.jit_repeat)
            for line in jit_lines(jit):
                log("  " + line)
        except Exception as exc:
            log(f"  failed: {exc}", err=True)

    mismatch = any(r["mismatch"] for r in rows)
    env["loadavg_end"] = loadavg()
    result = {"environment": env, "options": {k: v for k, v in vars(args).items()},
              "columns": cols, "rows": rows, "memory": mem_rows, "jit": jit,
              "ours_warmup_s": warm, "ours_import_s": ours.import_s, "skipped_peers": skipped, "mismatch": mismatch}
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as fh:
            json.dump(result, fh, indent=1, default=str)
        log(f"\nwrote {args.json}")
    if args.markdown:
        os.makedirs(os.path.dirname(os.path.abspath(args.markdown)), exist_ok=True)
        with open(args.markdown, "w") as fh:
            fh.write(markdown(result, peer_names, labels, mem_names))
        log(f"wrote {args.markdown}")
    if mismatch:
        log("\n!!! at least one triangulation disagreed with a peer on a unique input", err=True)
        return 1
    return 0


def markdown(result, peer_names, labels, mem_names):
    env = result["environment"]
    vers = ", ".join(f"{labels.get(k, k)} {v}" for k, v in env["versions"].items())
    out = [f"Measured {env['date']} on {env.get('cpu', '?')} ({env['cpus']} cpus), "
           f"python {env['python']}, numpy {env['numpy']}, numba {env.get('numba', '?')}; "
           f"{vers}; pydelaunay git {env.get('git', '?')}.", "",
           f"`{env['command']}`", "",
           "Medians of interleaved runs in seconds; ratio = ours / peer (< 1: ours faster); "
           "flips and exact (exact-arithmetic fallbacks) are ours.", "",
           md_table(result["columns"], [row_cells(r, peer_names) for r in result["rows"]])]
    notes = [f"{r['kind']} n={r['n']:,}: {note}" for r in result["rows"] for note in r["notes"]]
    if notes:
        out += ["", "Notes:", ""] + [f"- {x}" for x in notes]
    if result["memory"]:
        mcols, mcells = memory_table(result["memory"], mem_names)
        out += ["", "Peak memory (MiB; Δpeak = the call's extra peak RSS in a fresh process, "
                "abs = the process's whole peak):", "", md_table(mcols, mcells)]
    if result["jit"]:
        out += ["", "JIT:", ""] + [f"- {line}" for line in jit_lines(result["jit"])]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.exit(main())
