"""Benchmarks of the Python binding (docs/performance.md, "The Python package"); prints JSON.

    PYTHONPATH=build/release/python taskset -c 0 /usr/bin/python3 bench/bench_python.py batch  # uses build/release/bench/bench_batch
    PYTHONPATH=build/release/python taskset -c 0 /usr/bin/python3 bench/bench_python.py overhead
    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python.py gil      # needs both cores

batch: evaluate_batch on 64 PVTOL points from Python against the same C++ call without the
binding (bench/bench_batch.cpp; $GAINTUNE_BENCH_BATCH, else build/release/bench/bench_batch),
alternated, medians. overhead: microseconds per evaluation of a pure-Python sphere
through tune() against the built-in sphere. gil: two Python threads each evaluating PVTOL
batches, against one thread doing both halves in turn.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

import gaintune

PVTOL = "pvtol:controller=hob,trajectory=spiral_eight,gains=all"


def points(p, n, seed=1):
    lo, hi = p.bounds
    t1 = p.reference_points["table1"]
    rng = gaintune.Rng(seed)
    # Table-1-like gains (within 20 %): every run simulates the whole 30 s.
    return np.array([np.clip(t1 * rng.uniform(0.8, 1.2), lo, hi) for _ in range(n)])


def cpp_batch_seconds(X):
    """One timed C++ batch of the rows of X (bench/bench_batch.cpp), in its own process."""
    exe = os.environ.get("GAINTUNE_BENCH_BATCH", os.path.join("build", "release", "bench", "bench_batch"))
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        np.savetxt(f, X, delimiter=",", fmt="%.17g")
    try:
        out = subprocess.run([exe, PVTOL, f.name, "1", "1"], check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(f.name)
    return float(out.split()[0])


def batch(rounds=7):
    p = gaintune.Problem(PVTOL)
    X = points(p, 64)
    py_t, cpp_t = [], []
    for _ in range(rounds):
        t0 = time.perf_counter()
        p.evaluate_batch(X)
        py_t.append(time.perf_counter() - t0)
        cpp_t.append(cpp_batch_seconds(X))
    py_m, cpp_m = statistics.median(py_t), statistics.median(cpp_t)
    return {"points": 64, "python_s": py_m, "cpp_s": cpp_m, "ratio": py_m / cpp_m, "rounds": rounds}


class Sphere:
    def __init__(self, d):
        self.bounds = ([-5.0] * d, [5.0] * d)

    def fitness(self, x):
        return float(np.dot(x, x))


def overhead(n=200000, d=10):
    out = {}
    for name, prob in (("python", Sphere(d)), ("cpp", f"sphere:dim={d}")):
        ts = []
        for _ in range(3):
            t0 = time.perf_counter()
            gaintune.tune(prob, "random", budget=n, seed=1, quiet=True)
            ts.append(time.perf_counter() - t0)
        out[name + "_us_per_eval"] = statistics.median(ts) / n * 1e6
    out["binding_us_per_eval"] = out["python_us_per_eval"] - out["cpp_us_per_eval"]
    out["evaluations"] = n
    out["dimension"] = d
    return out


def gil(rounds=3):
    p = gaintune.Problem(PVTOL)
    halves = [points(p, 32, 1), points(p, 32, 2)]
    serial, parallel = [], []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for h in halves:
            p.evaluate_batch(h)
        serial.append(time.perf_counter() - t0)
        threads = [threading.Thread(target=p.evaluate_batch, args=(h,)) for h in halves]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        parallel.append(time.perf_counter() - t0)
    s, q = statistics.median(serial), statistics.median(parallel)
    return {"serial_s": s, "two_threads_s": q, "speedup": s / q, "rounds": rounds}


if __name__ == "__main__":
    which = sys.argv[1:] or ["batch", "overhead", "gil"]
    allowed = {"batch": batch, "overhead": overhead, "gil": gil}
    for w in which:
        if w not in allowed:
            sys.exit(f"bench.py: error: unknown benchmark '{w}' (allowed: {', '.join(allowed)})")
    print(json.dumps({w: allowed[w]() for w in which}, indent=1))
