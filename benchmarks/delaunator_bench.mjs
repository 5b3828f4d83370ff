// Times Delaunator (npm package `delaunator`, pinned in package.json) on one point file for
// benchmarks/bench.py.  Our own driver; Delaunator itself is installed with
// `npm install --prefix benchmarks`.
//
// The input is a raw little-endian float64 file x0 y0 x1 y1 ... (numpy `astype('<f8').tofile`).
// Only `new Delaunator(coords)` is timed: the file read happens first, and one untimed warm-up
// run lets V8 optimise the code before any timed run.  Run node with --expose-gc so a full GC
// (untimed) clears the previous result before each timed run.
//
// Modes (one JSON object per output line):
//   node delaunator_bench.mjs FILE [REPEATS]   warm-up, REPEATS timed runs (default 5), then
//                                              {"n", "triangles", "times_ms", "median_ms"}
//   node delaunator_bench.mjs FILE --serve     warm-up, {"ready": true, ...}; then one timed run
//                                              per stdin line "run" -> {"ms"}; "quit" exits
//   node delaunator_bench.mjs FILE --memory    no warm-up; {"baseline_kb", "peak_kb", ...}: the
//                                              process's peak RSS after reading the file and
//                                              after one run (VmHWM from /proc/self/status, kB;
//                                              maxRSS where there is no /proc, which also counts
//                                              the image node was forked from)
import {readFileSync} from 'node:fs';
import {createInterface} from 'node:readline';
import {performance} from 'node:perf_hooks';
import Delaunator from 'delaunator';

function load(path) {
    const buf = readFileSync(path);
    if (buf.byteLength % 16 !== 0) throw new Error(`${path}: size ${buf.byteLength} is not a multiple of 16`);
    // why copy: a Buffer's byteOffset need not be 8-aligned, a Float64Array view requires it
    const aligned = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
    return new Float64Array(aligned);
}

function peakKb() {
    try {
        const m = /VmHWM:\s+(\d+)/.exec(readFileSync('/proc/self/status', 'utf8'));
        if (m) return [Number(m[1]), 'VmHWM'];
    } catch (e) { /* not Linux */ }
    return [process.resourceUsage().maxRSS, 'maxRSS'];
}

function gc() {
    if (typeof globalThis.gc === 'function') globalThis.gc();
}

function timeOnce(coords) {
    gc();
    const t0 = performance.now();
    const d = new Delaunator(coords);
    const ms = performance.now() - t0;
    return {ms, triangles: d.triangles.length / 3};
}

function median(xs) {
    const s = [...xs].sort((a, b) => a - b);
    const m = s.length >> 1;
    return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

const [path, mode = '5'] = process.argv.slice(2);
if (!path) {
    console.error('usage: node delaunator_bench.mjs FILE [REPEATS | --serve | --memory]');
    process.exit(2);
}
const coords = load(path);
const n = coords.length / 2;

if (mode === '--memory') {
    const [baseline, source] = peakKb();
    const d = new Delaunator(coords);
    const [peak] = peakKb();
    console.log(JSON.stringify({n, triangles: d.triangles.length / 3, baseline_kb: baseline, peak_kb: peak, source}));
} else if (mode === '--serve') {
    const warm = timeOnce(coords);
    console.log(JSON.stringify({ready: true, n, triangles: warm.triangles, warmup_ms: warm.ms}));
    const rl = createInterface({input: process.stdin});
    rl.on('line', (line) => {
        const cmd = line.trim();
        if (cmd === 'run') {
            console.log(JSON.stringify(timeOnce(coords)));
        } else if (cmd === 'quit') {
            process.exit(0); // why: rl.close() leaves stdin referenced and node alive
        } else if (cmd) {
            console.log(JSON.stringify({error: `unknown command ${cmd}`}));
        }
    });
    rl.on('close', () => process.exit(0)); // bench.py went away
} else {
    const repeats = Number.parseInt(mode, 10);
    if (!(repeats > 0)) {
        console.error(`bad REPEATS ${mode}`);
        process.exit(2);
    }
    const warm = timeOnce(coords);
    const times = [];
    for (let i = 0; i < repeats; i++) times.push(timeOnce(coords).ms);
    console.log(JSON.stringify({n, triangles: warm.triangles, warmup_ms: warm.ms, times_ms: times, median_ms: median(times)}));
}
