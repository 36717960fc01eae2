"""Shared by the stages of analysis/paper_reproduction.py: constants, the settings a run sets
(G, JOBS, CACHE, MC_SCENARIOS, SUITES), the simulation cache, `gaintune compare`, number
formatting and the Markdown document builder."""
import hashlib
import itertools
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402

TRAJECTORIES = ["circle", "spiral_circle", "eight", "spiral_eight"]
DISTURBANCES = [0, 1, 2]
MC_SCENARIOS, MC_SEED = 200, 2  # the test set: disjoint from the robust tuning set (scenario_seed = 1)
# The Monte-Carlo set: the Table-1 points and every run of the paper's algorithm and of the best
# one (CMA-ES), with the robust-tuned runs (each point costs 200 scalar simulations).
MC_OPTIMIZERS = ("Table1", "FOFA", "CMA-ES")
EPS_SWEEP = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
SUITES = {"paper": "suite-paper", "shifted": "suite-paper-shifted", "robust": "suite-paper-robust",
          "centre": "suite-centre-bias"}  # under --results
CACHE = "results/paper-reproduction"
G = "build/release/experiments/gaintune"
JOBS = 2
CONTROLLERS = {"hob-all": "HOB-DSMC", "hob-paper": "HOB-DSMC", "smc": "SMC", "ismc": "ISMC"}


def unpack(ns, names):
    """The attributes `names` (space-separated) of a namespace, in order: how a stage takes what
    the earlier ones computed (the stages share one context, analysis/paper_reproduction.py)."""
    return [getattr(ns, n) for n in names.split()]


def fail(msg):
    sys.exit(f"paper-reproduction: error: {msg}")


def with_keys(spec, **keys):
    return gaintune_rows.with_keys(spec, "paper-reproduction", **keys)


atomic_write = gaintune_rows.atomic_write


def simulate_points(spec, points, series=None):
    """`gaintune simulate --points`: one report per point (cached on disk). With a series (the
    scenario table) the run's own time series is sampled every 10^6 steps only: it is not used."""
    key = hashlib.sha256(json.dumps([spec, points, series, 1000000 if series else 1], sort_keys=True).encode()).hexdigest()[:24]
    path = os.path.join(CACHE, "sim", key + ".json")
    if os.path.exists(path):
        return json.load(open(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    reports = gaintune_rows.simulate_points(G, spec, points, JOBS, ["--series", series, "--every", "1000000"] if series else [],
                                              tmpdir=CACHE)
    if series:  # keep only the columns' table
        for r in reports:
            s = r.pop("series")
            r["table"] = {c: [row[i] for row in s["rows"]] for i, c in enumerate(s["channels"])}
    atomic_write(path, json.dumps(reports))
    return reports


def time_series(spec, point, every=10):
    """The run series of one point as {channel: values} (cached)."""
    key = hashlib.sha256(json.dumps([spec, point, every], sort_keys=True).encode()).hexdigest()[:24]
    path = os.path.join(CACHE, "series", key + ".csv")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        cmd = [G, "simulate", "--problem", spec, "--out", path, "--every", str(every)]
        if point:
            cmd += ["--point"] + [f"{k}={v!r}" for k, v in point.items()]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
    lines = open(path).read().split("\n")
    head = lines[0].split(",")
    cols = {h: [] for h in head}
    for line in lines[1:]:
        if line:
            for h, v in zip(head, line.split(",")):
                cols[h].append(float(v))
    return cols


def compare(comparisons):
    """`gaintune compare`: the report's tests on our own samples."""
    clean = []
    for c in comparisons:
        c = dict(c)
        for k in ("a", "b"):
            c[k] = [None if (v is None or not math.isfinite(v)) else v for v in c[k]]
        clean.append(c)
    with tempfile.NamedTemporaryFile("w", suffix=".json", dir=CACHE, delete=False) as f:
        json.dump({"comparisons": clean}, f)
        name = f.name
    try:
        out = subprocess.run([G, "compare", name], check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(name)
    return {c["name"]: c for c in json.loads(out)["comparisons"]}


def load_runs(suite_dir):
    runs = []
    for row in gaintune_rows.suite_rows(G, suite_dir):
        variables, x = gaintune_rows.best_point(row)
        runs.append({"problem": row["problem"], "optimizer": row["optimizer"], "seed": row["seed"], "spec": row["problem_spec"],
                     "variables": variables, "x": x, "f": row["best_f"], "point": dict(zip(variables, x)),
                     "metrics": {k[7:]: v for k, v in row.items() if k.startswith("metric.")}})
    runs.sort(key=lambda r: (r["problem"], r["optimizer"], r["seed"]))
    return runs


def run_seconds(suite_dir):
    """Sum of the runs' own times (their manifests): the suite's work, however often it was resumed."""
    return sum(row["seconds"] or 0.0 for row in gaintune_rows.suite_rows(G, suite_dir))


def med(v):
    v = [x for x in v if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(v) if v else float("nan")


def g(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if isinstance(x, float) and math.isinf(x):
        return "∞"
    return f"{x:.{digits}g}"


def pval(p):
    return "–" if p is None else (f"{p:.2g}" if p >= 1e-4 else f"{p:.1e}")


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()[:16]


def kendall_tau_exact(x, y):
    """Kendall's tau-a and its exact two-sided permutation p-value (small n, no ties in x)."""
    n = len(x)

    def tau(yy):
        s = 0
        for i, j in itertools.combinations(range(n), 2):
            s += (1 if (x[i] - x[j]) * (yy[i] - yy[j]) > 0 else -1 if (x[i] - x[j]) * (yy[i] - yy[j]) < 0 else 0)
        return s / (n * (n - 1) / 2)

    t = tau(y)
    perms = list(itertools.permutations(y))
    extreme = sum(1 for p in perms if abs(tau(p)) >= abs(t) - 1e-12)
    return t, extreme / len(perms)


class Doc:
    def __init__(self):
        self.lines = []

    def p(self, *text):
        self.lines += list(text) + [""]

    def h(self, level, text):
        self.lines += ["#" * level + " " + text, ""]

    def table(self, header, rows, right=None):
        right = right or [False] + [True] * (len(header) - 1)
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "|".join("---:" if r else "---" for r in right) + "|")
        for row in rows:  # a '|' inside a cell would end it
            self.lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |")
        self.lines.append("")

    def fig(self, path, caption):
        self.lines += [f"![{caption}]({path})", "", f"*{caption}*", ""]
