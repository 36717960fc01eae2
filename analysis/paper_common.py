"""Shared by the stages of analysis/paper_reproduction.py: constants, the settings a run sets
(G, SUITES; MC_SCENARIOS and MC_SEED from the studies), the suites' runs and studies as rows,
`gaintune compare`, number formatting and the Markdown document builder."""
import hashlib
import itertools
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402

TRAJECTORIES = ["circle", "spiral_circle", "eight", "spiral_eight"]
DISTURBANCES = [0, 1, 2]
# The Monte-Carlo test set's size and seed: read from the suites' montecarlo studies (paper_data).
MC_SCENARIOS = MC_SEED = None
SUITES = {"paper": "suite-paper", "shifted": "suite-paper-shifted", "robust": "suite-paper-robust",
          "centre": "suite-centre-bias"}  # under --results
G = "build/release/cli/gaintune"
CONTROLLERS = {"hob-all": "HOB-DSMC", "hob-paper": "HOB-DSMC", "smc": "SMC", "ismc": "ISMC"}


def unpack(ns, names):
    """The attributes `names` (space-separated) of a namespace, in order: how a stage takes what
    the earlier ones computed (the stages share one context, analysis/paper_reproduction.py)."""
    return [getattr(ns, n) for n in names.split()]


def fail(msg):
    sys.exit(f"paper-reproduction: error: {msg}")


atomic_write = gaintune_rows.atomic_write


def only(values, what):
    """The one value of a set (the suites' studies must agree on it)."""
    if len(values) != 1:
        fail(f"{what} differ: {sorted(values)}")
    return next(iter(values))


def study(suite, label):
    """The rows of one of a suite's studies (`gaintune results DIR --study LABEL`), each as
    {"problem", "optimizer" ("Table1" for the Table-1 reference point), "seed", "vary": {key:
    value}, "metrics", "status", "table": the kept series as {channel: values} or None}."""
    rows = []
    for row in gaintune_rows.study_rows(G, SUITES[suite], label):
        if row.get("status") == "not_applicable":
            fail(f"study '{label}' of {SUITES[suite]}: a cell is not applicable ({row.get('reason')})")
        if row["source"] == "reference" and row["reference"] != "table1":
            fail(f"study '{label}' of {SUITES[suite]}: unexpected reference point '{row['reference']}'")
        s = row.get("series")
        rows.append({"problem": row["problem"], "optimizer": row["optimizer"] if row["source"] == "run" else "Table1",
                     "seed": row.get("seed", 1), "status": row["status"],
                     "vary": {k[5:]: v for k, v in row.items() if k.startswith("vary.")},
                     "metrics": {k[7:]: v for k, v in row.items() if k.startswith("metric.")},
                     "table": {c: [r[i] for r in s["rows"]] for i, c in enumerate(s["channels"])} if s else None})
    return rows


def compare(comparisons):
    """`gaintune compare`: the report's tests on our own samples."""
    return gaintune_rows.compare(G, comparisons)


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
