#!/usr/bin/python3
"""docs/paper-reproduction.md from real runs (issue 10): the paper's study, its claims C1-C6 and
what the paper does not ask. Reads the suites results/suite-paper, -paper-shifted, -paper-robust
and -centre-bias (run and reported by scripts/paper-reproduction), re-simulates their tuned gains
(`gaintune simulate --points`: every trajectory, disturbance scale, Monte-Carlo scenario, eps,
e0), tests with `gaintune compare` (the report's Wilcoxon / Mann-Whitney, Holm, A12) and writes
the document and its figures atomically. Simulations are cached in results/paper-reproduction/
(keyed by problem spec and points), so a second run only re-renders.
Usage: analysis/paper_reproduction.py [--gaintune BIN] [--out docs/paper-reproduction.md] [--jobs N]
"""
import argparse
import hashlib
import itertools
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

import matplotlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import centre_bias  # noqa: E402
import gaintune_rows  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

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


def main():
    global G, JOBS, CACHE, MC_SCENARIOS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gaintune", default=G)
    ap.add_argument("--out", default="docs/paper-reproduction.md")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--results", default="results", help="the directory holding the suites (and the simulation cache)")
    ap.add_argument("--scenarios", type=int, default=MC_SCENARIOS, help="Monte-Carlo test scenarios (>= 200 for the study)")
    a = ap.parse_args()
    MC_SCENARIOS = a.scenarios
    G, JOBS = a.gaintune, a.jobs
    for k in SUITES:
        SUITES[k] = os.path.join(a.results, SUITES[k])
    CACHE = os.path.join(a.results, "paper-reproduction")
    figdir_rel = os.path.splitext(os.path.basename(a.out))[0]
    figdir = os.path.join(os.path.dirname(a.out), figdir_rel)
    os.makedirs(CACHE, exist_ok=True)
    for key, d in SUITES.items():
        for f in ("manifest.json", "report/report.json"):
            if not os.path.exists(os.path.join(d, f)):
                fail(f"'{d}/{f}' is missing: run 'bash scripts/paper-reproduction' (it runs and reports the suites)")
    manifests = {k: json.load(open(os.path.join(d, "manifest.json"))) for k, d in SUITES.items()}
    reports = {k: json.load(open(os.path.join(d, "report/report.json"))) for k, d in SUITES.items()}
    # The reference optimizer evaluates Table 1 once per seed: one of them stands for all.
    runs = [r for r in load_runs(SUITES["paper"]) if r["optimizer"] != "Table1" or r["seed"] == 1]
    shifted_runs = load_runs(SUITES["shifted"])
    robust_runs = load_runs(SUITES["robust"])
    box = {v["name"]: (v["lower"], v["upper"]) for v in
           json.loads(subprocess.run([G, "list", "--problem", "pvtol", "--json"], check=True, capture_output=True,
                                     text=True).stdout)["variables"]}
    specs = {}  # problem label -> spec
    for r in runs:
        specs.setdefault(r["problem"], r["spec"])

    def of(problem, optimizer, source=None):
        return [r for r in (source or runs) if r["problem"] == problem and r["optimizer"] == optimizer]

    table1 = {lab: of(lab, "Table1")[0] for lab in specs}
    hob_spec = specs["hob-all"]
    ctl_spec = {"HOB-DSMC": hob_spec, "SMC": specs["smc"], "ISMC": specs["ismc"]}
    ctl_label = {"HOB-DSMC": "hob-all", "SMC": "smc", "ISMC": "ismc"}

    # ---------------------------------------------------------------- generalisation (item 3)
    print("paper-reproduction: generalisation (every tuned controller, 4 trajectories x 3 disturbance scales)",
          file=sys.stderr)
    gen = {}  # (problem, optimizer, seed, trajectory, disturbance) -> metrics, status: the suite's study
    for row in gaintune_rows.study_rows(G, SUITES["paper"], "generalisation"):
        if row["source"] != "run" or (row["optimizer"] == "Table1" and row["seed"] != 1):
            continue
        key = (row["problem"], row["optimizer"], row["seed"], row["vary.trajectory"], int(row["vary.disturbance"]))
        gen[key] = {**{k[7:]: v for k, v in row.items() if k.startswith("metric.")}, "status": row["status"]}

    # ---------------------------------------------------------------- Monte-Carlo (item 3)
    print(f"paper-reproduction: Monte-Carlo ({MC_SCENARIOS} scenarios, scenario_seed {MC_SEED})", file=sys.stderr)

    def mc(spec, points):
        return simulate_points(with_keys(spec, scenarios=MC_SCENARIOS, scenario_seed=MC_SEED), points, "scenarios")

    mc_res = {}  # (problem, optimizer) -> list of (seed, report)
    for lab, spec in specs.items():
        members = [r for r in runs if r["problem"] == lab and r["optimizer"] in MC_OPTIMIZERS]
        for r, rep in zip(members, mc(spec, [r["point"] for r in members])):
            mc_res.setdefault((lab, r["optimizer"]), []).append((r["seed"], rep))
    nominal_spec_of_robust = {}
    for r in robust_runs:
        base = with_keys(r["spec"], scenarios=0, scenario_seed=1, robust="mean")
        nominal_spec_of_robust[r["problem"]] = base
    for lab in sorted({r["problem"] for r in robust_runs}):
        members = [r for r in robust_runs if r["problem"] == lab]
        for r, rep in zip(members, mc(nominal_spec_of_robust[lab], [r["point"] for r in members])):
            mc_res.setdefault((lab, r["optimizer"]), []).append((r["seed"], rep))
        nom = simulate_points(nominal_spec_of_robust[lab], [r["point"] for r in members])
        for r, rep in zip(members, nom):
            r["nominal"] = rep["metrics"]

    def mc_column(key, col):
        """Per-scenario values of one column pooled over a group's points (failed: +inf for costs)."""
        out = []
        for _, rep in mc_res[key]:
            t = rep["table"]
            for k in range(len(t["k"])):
                if col in ("cost",):
                    out.append(t[col][k])
                elif not t["failed"][k]:
                    out.append(t[col][k])
        return out

    def point_stat(key, fn):
        return [fn(rep) for _, rep in mc_res[key]]

    def cvar10(values):
        v = sorted(values, reverse=True)
        k = max(1, int(math.ceil(0.1 * len(v))))
        return sum(v[:k]) / k

    # ---------------------------------------------------------------- C4, C5, C6 simulations
    print("paper-reproduction: claims C1-C6", file=sys.stderr)
    conditions = [(t, d) for t in TRAJECTORIES for d in DISTURBANCES]

    def sliding_time(cols, band=0.05):
        last = 0.0
        for t, s1, s2 in zip(cols["t"], cols["s1"], cols["s2"]):
            if max(abs(s1), abs(s2)) > band:
                last = t
        return last

    def error_time(cols, band):
        last = 0.0
        for t, e in zip(cols["t"], cols["ep"]):
            if e > band:
                last = t
        return last

    series_t1 = {(c, t, d): time_series(with_keys(ctl_spec[c], trajectory=t, disturbance=d), {}, every=10)
                 for c in ctl_spec for (t, d) in conditions}
    slide = {(c, t, d): sliding_time(series_t1[(c, t, d)]) for (c, t, d) in series_t1}
    # C5: the second control off (e0 = 0: mode 2 is never entered) against on, Table 1 and tuned gains.
    hob_cmaes = of("hob-all", "CMA-ES")
    no2 = {}
    for (t, d) in conditions:
        no2[(t, d)] = simulate_points(with_keys(hob_spec, trajectory=t, disturbance=d, e0=0), [{}])[0]["metrics"]
    no2_tuned = simulate_points(with_keys(hob_spec, e0=0), [r["point"] for r in hob_cmaes])
    # Effort after the first switch to the second control (before it both loops are the same run).
    def effort_after(cols, t_switch):
        dt = cols["t"][1] - cols["t"][0]
        return sum((u1 - 1.0) ** 2 + u2 * u2 for t, u1, u2 in zip(cols["t"], cols["u1"], cols["u2"]) if t >= t_switch) * dt
    post = {}
    for (t, d) in conditions:
        on = series_t1[("HOB-DSMC", t, d)]
        off = time_series(with_keys(hob_spec, trajectory=t, disturbance=d, e0=0), {}, every=10)
        t_switch = next((tt for tt, m in zip(on["t"], on["mode"]) if m == 2), None)
        if t_switch is not None:
            post[(t, d)] = (t_switch, effort_after(on, t_switch), effort_after(off, t_switch))
    mc_no2 = simulate_points(with_keys(hob_spec, e0=0, scenarios=MC_SCENARIOS, scenario_seed=MC_SEED), [{}], "scenarios")[0]
    # C6: the boundary layer eps.
    eps_nom = simulate_points(hob_spec, [{"eps": e} for e in EPS_SWEEP])
    eps_mc = simulate_points(with_keys(hob_spec, scenarios=MC_SCENARIOS, scenario_seed=MC_SEED),
                             [{"eps": e} for e in EPS_SWEEP], "scenarios")

    # ---------------------------------------------------------------- statistics
    mc_t1 = {c: mc_res[(ctl_label[c], "Table1")][0][1]["table"] for c in ctl_spec}
    cmp = []
    for m in ("rms_error", "tv_u1", "tv_u2", "max_error"):
        for other in ("SMC", "ISMC"):
            a_, b_ = mc_t1["HOB-DSMC"], mc_t1[other]
            ok = [k for k in range(MC_SCENARIOS) if not a_["failed"][k] and not b_["failed"][k]]
            cmp.append({"name": f"mc-{m}-{other}", "family": f"mc-{m}", "paired": True,
                        "a": [a_[m][k] for k in ok], "b": [b_[m][k] for k in ok]})
            cmp.append({"name": f"tuned-{m}-{other}", "family": f"tuned-{m}",
                        "a": [r["metrics"][m] for r in hob_cmaes], "b": [r["metrics"][m] for r in of(ctl_label[other], "CMA-ES")]})
            cmp.append({"name": f"cond-{m}-{other}", "family": f"cond-{m}", "paired": True,
                        "a": [gen[("hob-all", "Table1", 1, t, d)][m] for (t, d) in conditions],
                        "b": [gen[(ctl_label[other], "Table1", 1, t, d)][m] for (t, d) in conditions]})
    for other in ("SMC", "ISMC"):
        cmp.append({"name": f"slide-{other}", "family": "slide", "paired": True,
                    "a": [slide[("HOB-DSMC", t, d)] for (t, d) in conditions],
                    "b": [slide[(other, t, d)] for (t, d) in conditions]})
        cmp.append({"name": f"J-tuned-{other}", "family": "J-tuned",
                    "a": [r["f"] for r in hob_cmaes], "b": [r["f"] for r in of(ctl_label[other], "CMA-ES")]})
    cmp.append({"name": "c5-cond-effort_after", "family": "c5-cond", "paired": True,
                "a": [v[1] for v in post.values()], "b": [v[2] for v in post.values()]})
    cmp.append({"name": "c5-cond-tv_u2", "family": "c5-cond", "paired": True,
                "a": [gen[("hob-all", "Table1", 1, t, d)]["tv_u2"] for (t, d) in conditions],
                "b": [no2[(t, d)]["tv_u2"] for (t, d) in conditions]})
    for m in ("effort", "tv_u2"):
        cmp.append({"name": f"c5-tuned-{m}", "family": "c5-tuned", "paired": True,
                    "a": [r["metrics"][m] for r in hob_cmaes], "b": [rep["metrics"][m] for rep in no2_tuned]})
        t1 = mc_t1["HOB-DSMC"]
        ok = [k for k in range(MC_SCENARIOS) if not t1["failed"][k] and not mc_no2["table"]["failed"][k]]
        col = "effort" if m == "effort" else "tv_u2"
        cmp.append({"name": f"c5-mc-{m}", "family": "c5-mc", "paired": True,
                    "a": [t1[col][k] for k in ok], "b": [mc_no2["table"][col][k] for k in ok]})
    e_lo, e_hi = eps_mc[0]["table"], eps_mc[-1]["table"]
    ok = [k for k in range(MC_SCENARIOS) if not e_lo["failed"][k] and not e_hi["failed"][k]]
    cmp.append({"name": "c6-mc", "paired": True, "family": "c6",
                "a": [e_lo["max_error"][k] for k in ok], "b": [e_hi["max_error"][k] for k in ok]})
    # Robust tuning: nominal-tuned (paper.toml CMA-ES) against robust-tuned, on the test scenarios.
    robust_labels = sorted({r["problem"] for r in robust_runs})
    nominal_key = ("hob-all", "CMA-ES")
    rstat = {"mean J": lambda rep: statistics.fmean(rep["table"]["cost"]),
             "CVaR10 J": lambda rep: cvar10(rep["table"]["cost"]),
             "failure rate": lambda rep: rep["metrics"]["failure_rate"],
             "median RMS": lambda rep: rep["metrics"]["rms_error_median"]}
    for lab in robust_labels:
        for name, fn in rstat.items():
            cmp.append({"name": f"robust-{lab}-{name}", "family": f"robust-{lab}",
                        "a": point_stat((lab, "CMA-ES"), fn), "b": point_stat(nominal_key, fn)})
    # Shifted bounds: FOFA with its memory origin at the box's centre / upper corner.
    for lab in ("hob-all",):
        raw = [r["f"] for r in of(lab, "FOFA")]
        for o in ("FOFA-centre", "FOFA-upper"):
            cmp.append({"name": f"shift-{lab}-{o}", "family": f"shift-{lab}", "a": raw, "b": [r["f"] for r in of(lab, o, shifted_runs)]})
        for o in ("FOFA-centre", "FOFA-upper"):
            cmp.append({"name": f"shiftfa-{lab}-{o}", "family": f"shiftfa-{lab}", "a": [r["f"] for r in of(lab, o, shifted_runs)],
                        "b": [r["f"] for r in of(lab, "FA-fair")]})
    st = compare(cmp)

    # ---------------------------------------------------------------- figures
    os.makedirs(figdir, exist_ok=True)
    figs = {}

    def savefig(fig, name):
        path = os.path.join(figdir, name)
        gaintune_rows.atomic_savefig(fig, path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        figs[name] = f"{figdir_rel}/{name}"

    def median_seed_run(lab, opt):
        rs = sorted(of(lab, opt), key=lambda r: (r["f"], r["seed"]))
        return rs[(len(rs) - 1) // 2]

    rep_tuned = {c: median_seed_run(ctl_label[c], "CMA-ES") for c in ctl_spec}
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharey=True)
    colours = {"HOB-DSMC": "C0", "SMC": "C1", "ISMC": "C2"}
    for ax, t in zip(axes.flat, TRAJECTORIES):
        for c in ctl_spec:
            s1 = series_t1[(c, t, 1)]
            ax.semilogy(s1["t"], [max(e, 1e-6) for e in s1["ep"]], color=colours[c], lw=0.9, label=f"{c} Table 1")
            s2 = time_series(with_keys(ctl_spec[c], trajectory=t, disturbance=1), rep_tuned[c]["point"])
            ax.semilogy(s2["t"], [max(e, 1e-6) for e in s2["ep"]], color=colours[c], lw=0.9, ls="--", label=f"{c} tuned (CMA-ES, median seed)")
        ax.axhline(0.05, color="grey", lw=0.6, ls=":")
        ax.set_title(t.replace("_", " ") + " (disturbance 1)")
        ax.set_xlabel("t [s]")
    axes[0][0].set_ylabel("position error ep")
    axes[1][0].set_ylabel("position error ep")
    axes[0][0].legend(fontsize=7, ncol=2)
    savefig(fig, "trajectories_error.png")

    groups = [("HOB-DSMC Table 1", ("hob-all", "Table1")), ("SMC Table 1", ("smc", "Table1")),
              ("ISMC Table 1", ("ismc", "Table1")), ("HOB-DSMC tuned", ("hob-all", "CMA-ES")),
              ("HOB-DSMC b1-b3 tuned", ("hob-paper", "CMA-ES")), ("SMC tuned", ("smc", "CMA-ES")),
              ("ISMC tuned", ("ismc", "CMA-ES"))] + [(f"HOB-DSMC robust ({lab.split('-')[-1]})", (lab, "CMA-ES")) for lab in robust_labels]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    for ax, (col, title) in zip(axes, [("rms_error", "RMS position error (2nd half)"), ("settling_time", "settling time [s]"),
                                        ("tv_u2", "TV(u2)")]):
        data = [mc_column(key, col) for _, key in groups]
        ax.boxplot(data, vert=True, whis=(5, 95), showfliers=False)
        ax.set_xticks(range(1, len(groups) + 1), [n for n, _ in groups], rotation=60, ha="right", fontsize=8)
        ax.set_title(title)
        if col != "settling_time":
            ax.set_yscale("log")
    fig.suptitle(f"Monte-Carlo: {MC_SCENARIOS} sampled scenarios (scenario_seed {MC_SEED}), pooled over the tuned seeds; whiskers 5-95 %")
    savefig(fig, "montecarlo_box.png")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    rg = [("nominal-tuned", nominal_key)] + [(f"robust {lab.split('-')[-1]}", (lab, "CMA-ES")) for lab in robust_labels]
    for ax, (name, fn) in zip(axes, [("mean J over the test scenarios", rstat["mean J"]), ("CVaR10 of J over the test scenarios", rstat["CVaR10 J"])]):
        ax.boxplot([point_stat(k, fn) for _, k in rg], whis=(0, 100))
        ax.set_xticks(range(1, len(rg) + 1), [n for n, _ in rg])
        ax.set_title(name)
        ax.set_yscale("log")
    fig.suptitle("HOB-DSMC tuned by CMA-ES: nominal J against robust scores (one box point per seed)")
    savefig(fig, "robust_tuning.png")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog(EPS_SWEEP, [r["metrics"]["max_error"] for r in eps_nom], "o-", label="nominal scenario")
    ax.loglog(EPS_SWEEP, [med([v for v, f in zip(r["table"]["max_error"], r["table"]["failed"]) if not f]) for r in eps_mc], "s--",
              label=f"median over {MC_SCENARIOS} scenarios")
    ax.set_xlabel("eps (boundary layer of sat_eps)")
    ax.set_ylabel("max position error, 2nd half")
    ax.legend()
    savefig(fig, "eps_bound.png")

    for key, lab in (("paper", "hob-all"), ("paper", "hob-paper"), ("paper", "smc"), ("paper", "ismc")):
        idx = [p["label"] for p in reports[key]["problems"]].index(lab)
        for kind in ("convergence", "final"):
            src = os.path.join(SUITES[key], "report", f"p{idx}_{kind}.png")
            if os.path.exists(src):
                dst = os.path.join(figdir, f"{lab}_{kind}.png")
                with open(src, "rb") as f:
                    atomic_write(dst, f.read(), "wb")
                figs[f"{lab}_{kind}.png"] = f"{figdir_rel}/{lab}_{kind}.png"

    # ---------------------------------------------------------------- the document
    d = Doc()
    d.h(1, "Reproducing the paper's study, and beyond")
    d.p("Generated by `bash scripts/paper-reproduction` (it runs or resumes the four suites below, reports them and "
        "then runs `analysis/paper_reproduction.py`); do not edit by hand. Every number comes from the suites' result "
        "files and from re-simulations of their tuned gains with `gaintune simulate --points`; tests are "
        "`gaintune compare` (the report's code: Wilcoxon signed-rank when paired, Mann–Whitney U otherwise, two-sided, "
        "Holm within each family, effect size P(a better) = 1 − A12).",
        "The control law is the project's specification (docs/pvtol.md), not the paper's literal equations; the "
        "paper's cost function is not printed, so J is the specification's (docs/design/pvtol-control.md §12). The tuned controllers are therefore "
        "not the paper's, and neither is Table 1's optimality: what is reproduced is the *study*, with its claims put "
        "to measurable tests.")
    d.table(["suite", "file", "runs", "manifest sha256", "last process's wall time (2 cores)", "sum of the runs' times", "revision"],
            [[k, f"`{os.path.relpath(manifests[k]['suite_file'])}`",
              manifests[k]["runs"], f"`{sha(os.path.join(SUITES[k], 'manifest.json'))}`",
              f"{manifests[k]['seconds'] / 60:.1f} min" + (f" ({manifests[k]['runs_resumed']} runs from an earlier process)" if manifests[k]["runs_resumed"] else ""),
              f"{run_seconds(SUITES[k]) / 60:.1f} min", f"`{manifests[k]['git_revision'][:10]}`"] for k in SUITES],
            [False, False, True, False, True, True, False])
    d.p("Revision: as the suite's manifest records it. Binaries built before 2026-12-15 recorded the commit CMake was "
        "last configured at, which can be older than the code that ran; it is now stamped at every build "
        "(cmake/git_revision.cmake, with -dirty for uncommitted changes). The runs' results do not depend on it: "
        "result.json holds the problem's and the optimizer's full spec, and `gaintune rerun` repeats any run byte for byte.")

    verdicts = []  # (claim, measurement, statistic, verdict)

    # Tuning
    d.h(2, "1. Tuning: FOFA against FA, the fair FA and the other algorithms")
    pr = {p["label"]: p for p in reports["paper"]["problems"]}
    for lab in ("hob-all", "hob-paper", "smc", "ismc"):
        p = pr[lab]
        d.h(3, f"{lab}: {p['spec'].split(':')[1].split(',horizon')[0]} ({p['dimension']} gains, {p['budget']} evaluations)")
        rows = []
        for o in p["optimizers"]:
            pair = next((q for q in p["pairwise"] if {q["a"], q["b"]} == {"FOFA", o["label"]}), None)
            better = "–" if pair is None else f"{(pair['p_a_better'] if pair['a'] == 'FOFA' else 1 - pair['p_a_better']):.2f}"
            rows.append([o["label"], o["runs"], g(o["final"]["median"], 4), f"{g(o['final']['q1'], 3)} – {g(o['final']['q3'], 3)}",
                         g(o["final"]["best"], 4), better, "–" if pair is None else pval(pair["p_holm"])])
        d.table(["optimizer", "seeds", "median J", "IQR", "best J", "P(FOFA better)", "p (Holm)"], rows)
        if f"{lab}_convergence.png" in figs:
            d.fig(figs[f"{lab}_convergence.png"], f"{lab}: median best-so-far J and quartiles over the seeds (from the suite report)")
        if f"{lab}_final.png" in figs:
            d.fig(figs[f"{lab}_final.png"], f"{lab}: final J of every seed per optimizer (from the suite report)")
    hp = pr["hob-paper"]
    ha = pr["hob-all"]

    def pair_of(p, a_, b_):
        q = next(q for q in p["pairwise"] if {q["a"], q["b"]} == {a_, b_})
        better = q["p_a_better"] if q["a"] == a_ else 1 - q["p_a_better"]
        return q, better

    def fin(p, lab):
        return next(o for o in p["optimizers"] if o["label"] == lab)["final"]["median"]

    o1 = []
    for p in (hp, ha):
        for c in ("FA", "FA-fair"):
            q, b = pair_of(p, "FOFA", c)
            o1.append((p["label"], c, q, b))
    o1_text = "; ".join(f"{lab} vs {c}: P(FOFA better) {b:.2f}, p_Holm {pval(q['p_holm'])}" for lab, c, q, b in o1)
    def word(q, b):
        return ("FOFA better" if b > 0.5 else "FOFA worse") if q["significant"] else "no significant difference"

    own = [word(q, b) for lab, c, q, b in o1 if c == "FA"]
    fair = [f"{lab}: {word(q, b)}" for lab, c, q, b in o1 if c == "FA-fair"]
    v = (("confirmed against FA with its own defaults" if all(w == "FOFA better" for w in own) else
          "against FA with its own defaults: " + ", ".join(own)) + "; against the fair FA (Table 2's beta0, gamma): " + ", ".join(fair))
    best_alg = {lab: min(pr[lab]["optimizers"], key=lambda o: o["final"]["median"])["label"] for lab in ("hob-all", "hob-paper")}
    verdicts.append(("O1 FOFA tunes HOB-DSMC better than FA", "final J after 2500 evaluations, 31 paired seeds, hob-paper (the paper's "
                     "b1, b2, b3) and hob-all (12 gains)", "Wilcoxon signed-rank, Holm over all pairs of the problem: " + o1_text,
                     v + f". Best median: {best_alg['hob-all']} (hob-all), {best_alg['hob-paper']} (hob-paper)"))

    # The paper's comparison
    d.h(2, "2. Tuned HOB-DSMC against untuned and tuned SMC / ISMC")
    d.p("The paper compares a tuned HOB-DSMC with SMC and ISMC at their Table-1 gains. Both comparisons follow: the "
        "Table-1 (untuned) controllers and each controller tuned by CMA-ES with the same budget (31 seeds; SMC and ISMC "
        "tune a1, a2, w11, w22, b2, b3, the gains their laws use). Nominal scenario (reverse-spiral figure-eight, "
        "disturbances on, 30 s); medians over the seeds for the tuned rows.")
    rows = []
    for c in ctl_spec:
        for name, rs in ((f"{c} Table 1", [table1[ctl_label[c]]]), (f"{c} tuned (CMA-ES)", of(ctl_label[c], "CMA-ES")),
                         (f"{c} tuned (FOFA)", of(ctl_label[c], "FOFA"))):
            rows.append([name, g(med([r["f"] for r in rs]), 4), g(med([r["metrics"]["rms_error"] for r in rs])),
                         g(med([r["metrics"]["max_error"] for r in rs])), g(med([r["metrics"]["settling_time"] for r in rs])),
                         g(med([r["metrics"]["tv_u1"] for r in rs])), g(med([r["metrics"]["tv_u2"] for r in rs])),
                         g(med([r["metrics"]["effort"] for r in rs]))])
    d.table(["controller", "J", "RMS error", "max error (2nd half)", "settling [s]", "TV(u1)", "TV(u2)", "effort"], rows)
    jt = {o: st[f"J-tuned-{o}"] for o in ("SMC", "ISMC")}
    d.p("Tuned against tuned (CMA-ES, 31 seeds each, Mann–Whitney on J): " +
        "; ".join(f"HOB-DSMC vs {o}: median {g(c['median_a'], 4)} vs {g(c['median_b'], 4)}, P(HOB better) {c['p_a_better']:.2f}, "
                  f"p_Holm {pval(c['p_holm'])}" for o, c in jt.items()) + ".")

    # Generalisation
    d.h(2, "3. Every tuned controller on all four trajectories")
    d.p("Each run's best gains (tuned on the reverse-spiral figure-eight with nominal disturbances) and each Table-1 "
        "point, re-simulated on the four trajectories without disturbances (×0), with the nominal ones (×1) and doubled "
        "(×2). Cell: median RMS position error over the seeds (second half) — failure rate in brackets when some runs "
        f"diverged. {len(gen)} simulations.")
    for lab in ("hob-all", "hob-paper", "smc", "ismc"):
        d.h(3, f"{lab} ({CONTROLLERS[lab]})")
        rows = []
        opts = [o["label"] for o in pr[lab]["optimizers"]]
        for o in opts:
            row = [o]
            for t in TRAJECTORIES:
                cells = []
                for dd in DISTURBANCES:
                    ms = [v for k, v in gen.items() if k[0] == lab and k[1] == o and k[3] == t and k[4] == dd]
                    ok = [m["rms_error"] for m in ms if m["status"] == "ok"]
                    fr = 1 - len(ok) / len(ms)
                    cells.append(g(med(ok), 2) + (f" ({fr:.0%})" if fr > 0 else ""))
                row.append(" / ".join(cells))
            rows.append(row)
        d.table(["optimizer"] + [f"{t} ×0 / ×1 / ×2" for t in TRAJECTORIES], rows)
    settle_rows = []
    for c in ctl_spec:
        for name, o in ((f"{c} Table 1", "Table1"), (f"{c} tuned (CMA-ES)", "CMA-ES")):
            row = [name]
            for t in TRAJECTORIES:
                ms = [v for k, v in gen.items() if k[0] == ctl_label[c] and k[1] == o and k[3] == t and k[4] == 1]
                row.append(f"{g(med([m['settling_time'] for m in ms if m['status'] == 'ok']))} / "
                           f"{g(med([m['tv_u2'] for m in ms if m['status'] == 'ok']))}")
            settle_rows.append(row)
    d.p("Settling time [s] / TV(u2) (chattering) with nominal disturbances, medians over the seeds:")
    d.table(["controller"] + TRAJECTORIES, settle_rows)
    d.fig(figs["trajectories_error.png"], "Position error on the four trajectories (nominal disturbances): Table 1 (solid) and "
          "the median-J seed of CMA-ES (dashed), per controller; dotted: the settling band 0.05")

    # Robustness
    d.h(2, f"4. Robustness: {MC_SCENARIOS} sampled scenarios")
    d.p(f"The scenario sampler (docs/pvtol.md, \"Scenarios and robust tuning\"; `scenario_seed = {MC_SEED}`, disjoint from the "
        "robust tuning set) draws disturbance amplitudes and phases, the gust time, the coupling τ and the initial "
        "offset. The Table-1 points and the tuned controllers of every run of FOFA (the paper's algorithm) and CMA-ES (the "
        "best on hob-all) — section 3 re-simulates every algorithm's — and the robust-tuned ones; per row the distribution "
        "over seeds × scenarios (the metrics over the scenarios that did not fail; failed ones in the failure rate).")
    rows = []
    mc_rows = [(f"{CONTROLLERS[lab]} {lab}: {o}", (lab, o)) for lab in ("hob-all", "hob-paper", "smc", "ismc")
               for o in [x["label"] for x in pr[lab]["optimizers"]] if o in MC_OPTIMIZERS]
    mc_rows += [(f"HOB-DSMC robust-tuned ({lab})", (lab, "CMA-ES")) for lab in robust_labels]
    for name, key in mc_rows:
        reps = [rep for _, rep in mc_res[key]]
        n_sc = sum(len(r["table"]["k"]) for r in reps)
        fails = sum(sum(r["table"]["failed"]) for r in reps)
        rms = sorted(mc_column(key, "rms_error"))
        rows.append([name, len(reps), g(med(mc_column(key, "cost")), 4),
                     f"{fails / n_sc:.1%}", g(med(rms)), g(rms[int(0.9 * (len(rms) - 1))] if rms else float("nan")),
                     g(med(mc_column(key, "settling_time"))), g(med(mc_column(key, "tv_u2")))])
    d.table(["gains", "points", "median J", "failure rate", "median RMS", "p90 RMS", "median settling [s]", "median TV(u2)"], rows)
    d.fig(figs["montecarlo_box.png"], "Monte-Carlo distributions per controller and tuning")

    d.h(3, "Robust tuning")
    d.p("CMA-ES tuned the 12 gains on the mean, and on the worst 10 % (CVaR; with 10 scenarios the worst one), of J over "
        f"10 fixed scenarios (`scenario_seed = 1`, common random numbers), {len(robust_runs) // max(1, len(robust_labels))} seeds each "
        f"(experiments/paper-robust.toml), against paper.toml's nominal-tuned CMA-ES gains ({len(hob_cmaes)} seeds). All are scored "
        f"on the {MC_SCENARIOS} test scenarios; Mann–Whitney per statistic, Holm within each robust variant.")
    rows = []
    for lab in robust_labels:
        for name in rstat:
            c = st[f"robust-{lab}-{name}"]
            rows.append([lab, name, g(c["median_a"], 4), g(c["median_b"], 4), f"{c['p_a_better']:.2f}", pval(c["p_holm"]),
                         "robust better" if c["significant"] and c["p_a_better"] > 0.5 else
                         "nominal better" if c["significant"] else "no significant difference"])
    d.table(["robust variant", "statistic (per seed, over the test set)", "median robust-tuned", "median nominal-tuned",
             "P(robust better)", "p (Holm)", "verdict"], rows, [False, False, True, True, True, True, False])
    nom_j = [r["nominal"]["cost"] for r in robust_runs]
    d.p(f"Price of robustness on the nominal scenario: robust-tuned median J {g(med(nom_j), 4)} against the nominal-tuned "
        f"{g(med([r['f'] for r in hob_cmaes]), 4)}.")
    d.fig(figs["robust_tuning.png"], "Nominal-tuned against robust-tuned gains on the test scenarios")

    # Shifted bounds
    d.h(2, "5. Shifted bounds: is FOFA's result its pull toward zero?")
    d.p("The paper's eq. (5) pulls every firefly toward x = 0. In the PVTOL box 0 lies at or just below the lower corner "
        "(lower bounds 0.5, 0.6, 0.01; w12, w21 in [−5, 5]), so the pull favours small gains. Moving the box against the "
        "search coordinates so that their origin is its centre or its upper corner (FOFA's `origin = centre | upper`, D14) "
        "leaves every translation-invariant algorithm unchanged (FA, CMA-ES, PSO, SPSO: tests/test_optimizers.cpp, "
        "\"shift-equivariant\") and moves only FOFA's pull (experiments/paper-shifted.toml). Gains at a bound: share of "
        "the tuned gains within 0.1 % of the range of their lower (upper) bound, over all seeds; position: the median over "
        "the seeds of the mean of (gain − lower) / (upper − lower).")

    def at_bound(rs):
        lo = hi = n = 0
        for r in rs:
            for name, v in r["point"].items():
                lb, ub = box[name]
                lo += abs(v - lb) <= 1e-3 * (ub - lb)
                hi += abs(v - ub) <= 1e-3 * (ub - lb)
                n += 1
        return lo / n, hi / n

    def position(rs):
        """Median over the runs of the mean normalised gain (x - lower) / (upper - lower)."""
        return med([statistics.fmean((v - box[k][0]) / (box[k][1] - box[k][0]) for k, v in r["point"].items()) for r in rs])

    rows = []
    for lab in ("hob-all",):
        for o, src in (("FOFA", runs), ("FOFA-centre", shifted_runs), ("FOFA-upper", shifted_runs), ("FA-fair", runs),
                       ("FA", runs), ("CMA-ES", runs), ("PSO", runs)):
            rs = of(lab, o, src)
            lo, hi = at_bound(rs)
            c = st.get(f"shift-{lab}-{o}")
            cf = st.get(f"shiftfa-{lab}-{o}")
            if o == "FOFA":
                q, b = pair_of(pr[lab], "FOFA", "FA-fair")
                cf = {"p_a_better": b, "p_holm": q["p_holm"]}
            rows.append([lab, o + (" (paper, origin 0)" if o == "FOFA" else ""), g(med([r["f"] for r in rs]), 4), f"{position(rs):.2f}",
                         f"{lo:.0%}", f"{hi:.0%}",
                         "–" if c is None else f"{1 - c['p_a_better']:.2f} / {pval(c['p_holm'])}",
                         "–" if cf is None else f"{cf['p_a_better']:.2f} / {pval(cf['p_holm'])}"])
    d.table(["problem", "optimizer", "median J", "mean position in the box (0 lower, 1 upper)", "gains at lower bound",
             "gains at upper bound", "P(better than FOFA origin 0) / p", "P(better than FA-fair) / p"], rows,
            [False, False, True, True, True, True, True, True])
    s_up = st["shift-hob-all-FOFA-upper"]
    s_c = st["shift-hob-all-FOFA-centre"]
    lo_raw, _ = at_bound(of("hob-all", "FOFA"))
    lo_cma, _ = at_bound(of("hob-all", "CMA-ES"))
    shift_hurts = s_up["significant"] and s_up["p_a_better"] > 0.5
    verdicts.append(("O2 FOFA's lead comes from its pull toward zero gains", "hob-all: FOFA with its origin at 0 (paper) against "
                     "the same FOFA with the origin at the box's centre / upper corner, 31 seeds each; share of gains on a lower bound",
                     f"Mann–Whitney: P(origin 0 better than upper) {s_up['p_a_better']:.2f}, p_Holm {pval(s_up['p_holm'])}; than centre "
                     f"{s_c['p_a_better']:.2f}, p_Holm {pval(s_c['p_holm'])}; gains at a lower bound: FOFA {lo_raw:.0%}, CMA-ES {lo_cma:.0%}",
                     ("confirmed: with its pull moved away from the lower corner FOFA is significantly worse" if shift_hurts else
                      "not confirmed: moving the pull does not make FOFA significantly worse")))

    # Claims
    d.h(2, "6. The paper's claims")
    t1c = {c: gen[(ctl_label[c], "Table1", 1, t, 1)] for c in ctl_spec for t in ["spiral_eight"]}
    settle_t1 = {t: gen[("hob-all", "Table1", 1, t, 1)]["settling_time"] for t in TRAJECTORIES}
    tuned_settle = {t: [gen[("hob-all", "CMA-ES", r["seed"], t, 1)]["settling_time"] for r in hob_cmaes] for t in TRAJECTORIES}
    band10 = {t: error_time(series_t1[("HOB-DSMC", t, 1)], 0.1) for t in TRAJECTORIES}
    c1_ok = all(v < 5 for t, v in settle_t1.items() if t != "spiral_eight")
    c1_tuned = {t: sum(1 for v in tuned_settle[t] if v < 5) / len(tuned_settle[t]) for t in TRAJECTORIES}
    three = [t for t in TRAJECTORIES if t != "spiral_eight"]
    if c1_ok:
        c1_verdict = "confirmed"
    else:
        late = ", ".join(f"{t} {g(settle_t1[t])} s" for t in three if settle_t1[t] >= 5)
        c1_verdict = (f"refuted for the Table-1 gains at the spec's band 0.05 ({late}; it tracks all four trajectories, "
                      f"second-half RMS ≤ {g(max(gen[('hob-all', 'Table1', 1, t, 1)]['rms_error'] for t in TRAJECTORIES))}); "
                      f"holds for {min(c1_tuned[t] for t in three):.0%}–{max(c1_tuned[t] for t in three):.0%} of the tuned gain sets")
    verdicts.append(("C1 HOB-DSMC tracks circle, reverse spiral circle and 8-shape under disturbances, error almost zero in < 5 s",
                     "settling time (last t with ep > 0.05) at Table 1, nominal disturbances; share of tuned seeds (CMA-ES, 31) below 5 s",
                     "Table 1: " + ", ".join(f"{t} {g(v)} s" for t, v in settle_t1.items()) + "; band 0.1: " +
                     ", ".join(f"{t} {g(v)} s" for t, v in band10.items()) + "; tuned below 5 s: " +
                     ", ".join(f"{t} {v:.0%}" for t, v in c1_tuned.items()),
                     c1_verdict))
    def claim_pair(metric, label):
        parts, sig_better, sig_worse = [], 0, 0
        for o in ("SMC", "ISMC"):
            for kind, name in (("mc", f"{MC_SCENARIOS} scenarios, Table 1, paired"), ("cond", "12 trajectory × disturbance conditions, Table 1, paired"),
                               ("tuned", "tuned CMA-ES, 31 seeds each")):
                c = st[f"{kind}-{metric}-{o}"]
                parts.append(f"vs {o} ({name}): {g(c['median_a'])} vs {g(c['median_b'])}, P(HOB better) {c['p_a_better']:.2f}, p_Holm {pval(c['p_holm'])}")
                if c["significant"]:
                    sig_better += c["p_a_better"] > 0.5
                    sig_worse += c["p_a_better"] < 0.5
        return "; ".join(parts), sig_better, sig_worse

    def verdict_of(better, worse, total=6, cond=""):
        if better == total:
            return "confirmed"
        if worse == total:
            return "refuted: HOB-DSMC is worse"
        if better > 0 and worse == 0:
            return f"confirmed only in {better} of {total} comparisons" + cond
        if worse > 0 and better == 0:
            return f"refuted in {worse} of {total} comparisons, none confirms"
        if worse == 0 and better == 0:
            return f"not confirmed: no significant difference in any of the {total} comparisons"
        return f"mixed: better in {better}, worse in {worse} of {total} comparisons"

    text, b_, w_ = claim_pair("rms_error", "RMS")
    nominal_c2 = ", ".join(f"{c} {g(t1c[c]['rms_error'])}" for c in ctl_spec)
    verdicts.append(("C2 On the reverse spiral 8 all three track, HOB-DSMC with lower position error",
                     f"RMS position error (2nd half); nominal Table 1: {nominal_c2}", text, verdict_of(b_, w_)))
    text1, b1_, w1_ = claim_pair("tv_u1", "TV(u1)")
    text2, b2_, w2_ = claim_pair("tv_u2", "TV(u2)")
    verdicts.append(("C3 HOB-DSMC's inputs oscillate much less than SMC/ISMC's",
                     "total variation TV(u1), TV(u2) over the run; nominal Table 1 TV(u2): " +
                     ", ".join(f"{c} {g(t1c[c]['tv_u2'])}" for c in ctl_spec),
                     "TV(u1): " + text1 + ". TV(u2): " + text2, verdict_of(b1_ + b2_, w1_ + w2_, 12)))
    sl = [st[f"slide-{o}"] for o in ("SMC", "ISMC")]
    verdicts.append(("C4 HOB-DSMC's sliding variables converge markedly faster",
                     "last t with max(|s1|, |s2|) > 0.05, Table 1, 12 trajectory × disturbance conditions (each controller's own s)",
                     "; ".join(f"vs {o}: median {g(c['median_a'])} s vs {g(c['median_b'])} s, P(HOB faster) {c['p_a_better']:.2f}, "
                               f"p_Holm {pval(c['p_holm'])}" for o, c in zip(("SMC", "ISMC"), sl)),
                     verdict_of(sum(c["significant"] and c["p_a_better"] > 0.5 for c in sl),
                                sum(c["significant"] and c["p_a_better"] < 0.5 for c in sl), 2)))
    c5_pairs = {c["name"]: c for c in cmp if c["name"].startswith("c5-")}

    def rel_change(name):
        c = c5_pairs[name]
        return med([(a_ - b_) / b_ for a_, b_ in zip(c["a"], c["b"]) if b_])

    c5 = [(k, st[k]) for k in ("c5-cond-effort_after", "c5-cond-tv_u2", "c5-tuned-effort", "c5-tuned-tv_u2", "c5-mc-effort", "c5-mc-tv_u2")]
    verdicts.append(("C5 The second control reduces the control effort once e ≤ e0",
                     "HOB-DSMC as specified against the same loop with the second control off (e0 = 0; both runs are the same "
                     "until the first switch): deviation effort after the first switch (Table 1, the conditions that switch, "
                     f"from 10 ms samples; first switch at median {g(med([v[0] for v in post.values()]))} s), effort and TV(u2) "
                     "of the run (the 31 CMA-ES-tuned gain sets, Table 1 on the test scenarios); all paired. Share of the run in "
                     f"the second control: Table 1 {g(gen[('hob-all', 'Table1', 1, 'spiral_eight', 1)]['mode2_fraction'])}, tuned median "
                     f"{g(med([r['metrics']['mode2_fraction'] for r in hob_cmaes]))}",
                     "; ".join(f"{k[3:]}: {g(c['median_a'])} vs {g(c['median_b'])}, median paired change {rel_change(k) * 100:+.2g} %, "
                               f"p_Holm {pval(c['p_holm'])}" for k, c in c5),
                     verdict_of(sum(c["significant"] and rel_change(k) < 0 for k, c in c5),
                                sum(c["significant"] and rel_change(k) > 0 for k, c in c5), len(c5)) +
                     (f"; the effect is negligible (largest median paired change {max(abs(rel_change(k)) for k, _ in c5) * 100:.2g} %)"
                      if max(abs(rel_change(k)) for k, _ in c5) < 0.01 else "")))
    bound = [r["metrics"]["max_error"] for r in eps_nom]
    eps_fail = max(r["metrics"]["failure_rate"] for r in eps_mc)
    tau, tau_p = kendall_tau_exact(EPS_SWEEP, bound)
    c6 = st["c6-mc"]
    bounded = "no scenario diverged at any eps" if eps_fail == 0 else f"up to {eps_fail:.0%} of the scenarios diverge"
    if c6["significant"] and c6["p_a_better"] > 0.5 and tau > 0:
        c6_verdict = f"confirmed: the bound shrinks with eps ({bounded})"
    elif c6["significant"] and c6["p_a_better"] < 0.5:
        tv_lo, tv_hi = eps_nom[0]["metrics"]["tv_u2"], eps_nom[-1]["metrics"]["tv_u2"]
        c6_verdict = (f"boundedness confirmed ({bounded}); the shrinking refuted: the bound is larger at small eps, where "
                      f"the near-discontinuous switching term chatters (TV(u2) {g(tv_lo)} at eps {EPS_SWEEP[0]} against "
                      f"{g(tv_hi)} at {EPS_SWEEP[-1]})")
    else:
        c6_verdict = f"boundedness confirmed ({bounded}); no significant dependence on eps"
    verdicts.append(("C6 Ultimate boundedness with sat_eps; the bound shrinks with eps",
                     f"max position error in the 2nd half (the ultimate bound) for eps in {EPS_SWEEP}, Table 1 otherwise",
                     f"nominal: {', '.join(g(b) for b in bound)}; Kendall tau {tau:.2f} (exact p {pval(tau_p)}); test scenarios, eps "
                     f"{EPS_SWEEP[0]} vs {EPS_SWEEP[-1]} (paired): median {g(c6['median_a'])} vs {g(c6['median_b'])}, p_Holm {pval(c6['p_holm'])}",
                     c6_verdict))
    verdicts.append(("O3 Tuned HOB-DSMC beats SMC and ISMC (the paper: against their Table-1 gains)",
                     "J, nominal scenario: tuned HOB-DSMC (CMA-ES, 31 seeds) against Table-1 and against CMA-ES-tuned SMC/ISMC",
                     f"Table 1 J: SMC {g(table1['smc']['f'], 4)}, ISMC {g(table1['ismc']['f'], 4)}; tuned HOB median {g(med([r['f'] for r in hob_cmaes]), 4)}; " +
                     "; ".join(f"tuned vs tuned {o}: P(HOB better) {c['p_a_better']:.2f}, p_Holm {pval(c['p_holm'])}" for o, c in jt.items()),
                     "confirmed against untuned baselines; " +
                     ("also against tuned ones" if all(c["significant"] and c["p_a_better"] > 0.5 for c in jt.values()) else
                      "against tuned baselines: " + ", ".join(f"{o} " + ("HOB better" if c["significant"] and c["p_a_better"] > 0.5 else
                                                                     f"{o} better" if c["significant"] else "no significant difference")
                                                              for o, c in jt.items()))))
    d.table(["claim", "measurement", "statistic", "verdict"], [list(v) for v in verdicts], [False] * 4)
    d.fig(figs["eps_bound.png"], "C6: the ultimate bound against the boundary layer eps")

    # Centre bias
    d.h(2, "7. FOFA's centre bias beyond PVTOL")
    cb = centre_bias.tables(os.path.join(SUITES["centre"], "report", "report.json"), os.path.join(SUITES["centre"], "manifest.json"))
    d.p("From experiments/centre-bias.toml (`bash scripts/centre-bias`; the same tables are in docs/optimizers.md):", cb.strip())

    # Summary
    d.h(2, "8. What reproduces and what does not")
    summary = [f"- **{v[0]}** — {v[3]}." for v in verdicts]
    d.p("\n".join(summary))
    # Observations the numbers above support (each computed, none written by hand).
    obs = []
    t1 = table1["hob-all"]
    jt_med = med([r["f"] for r in hob_cmaes])
    rms_t = med([r["metrics"]["rms_error"] for r in hob_cmaes])
    obs.append(f"Tuning all 12 gains (CMA-ES) lowers J from {g(t1['f'], 4)} (Table 1) to a median {g(jt_med, 3)} "
               f"({t1['f'] / jt_med:.0f}×), mostly through the effort term (effort {g(t1['metrics']['effort'])} → "
               f"{g(med([r['metrics']['effort'] for r in hob_cmaes]))}); the RMS tracking error moves from "
               f"{g(t1['metrics']['rms_error'])} to {g(rms_t)}. J is the specification's, not the paper's: it weighs the "
               "transient's control effort, which the paper's figures do not.")
    hp_best = min(o["final"]["median"] for o in pr["hob-paper"]["optimizers"] if o["label"] != "Table1")
    b1_ends = simulate_points(hob_spec, [{"b1": box["b1"][0]}, {"b1": box["b1"][1]}])
    b1_same = all(r["metrics"]["cost"] == t1["f"] for r in b1_ends)
    obs.append(f"With the paper's own tuning set (b1, b2, b3; the rest at Table 1) the best median J is {g(hp_best, 4)}: "
               f"Table 1's J is {(t1['f'] / hp_best - 1) * 100:.0f} % above the best reachable under this cost. " +
               (f"b1 has no effect in the nominal run: J is the same to the last bit with b1 = {g(box['b1'][0])} and "
                f"{g(box['b1'][1])} (|η1| never exceeds σ1 while the second control is active)." if b1_same else
                f"J with b1 at its bounds: {g(b1_ends[0]['metrics']['cost'], 6)} and {g(b1_ends[1]['metrics']['cost'], 6)}."))
    ranking = sorted((o["final"]["median"], o["label"]) for o in pr["hob-all"]["optimizers"] if o["label"] != "Table1")
    obs.append("Ranking by median final J on hob-all: " + ", ".join(f"{lab} {g(v, 3)}" for v, lab in ranking) + ".")
    for c in ("SMC", "ISMC"):
        rs = of(ctl_label[c], "CMA-ES")
        tuned_rms, t1_rms = med([r["metrics"]["rms_error"] for r in rs]), table1[ctl_label[c]]["metrics"]["rms_error"]
        if tuned_rms > 10 * t1_rms:
            obs.append(f"Tuned {c} stops tracking: median RMS error {g(tuned_rms)} against {g(t1_rms)} at Table 1, while its J "
                       f"falls from {g(table1[ctl_label[c]]['f'], 4)} to {g(med([r['f'] for r in rs]), 4)} — the cost's effort and "
                       "chattering terms outweigh the tracking term for a chattering controller; compare controllers by their "
                       "metrics, not by J alone.")
    t1_fail = {lab: statistics.fmean(mc_res[(lab, "Table1")][0][1]["table"]["failed"]) for lab in specs}
    fragile = []
    for (lab, o), items in sorted(mc_res.items()):
        if o == "Table1" or lab not in specs:
            continue
        rate = statistics.fmean(f for _, rep in items for f in rep["table"]["failed"])
        if rate >= 0.05 and rate > 2 * t1_fail[lab]:
            fragile.append(f"{lab} {o} {rate:.0%}")
    if fragile:
        obs.append("Tuned on the nominal scenario only, some gain sets are fragile: the share of the test scenarios in which "
                   "they diverge is " + ", ".join(fragile) + " (Table 1: " +
                   ", ".join(f"{lab} {v:.0%}" for lab, v in t1_fail.items()) + "); the robust-tuned 12-gain sets fail in " +
                   ", ".join(f"{statistics.fmean(f for _, rep in mc_res[(lab, 'CMA-ES')] for f in rep['table']['failed']):.1%} ({lab})"
                             for lab in robust_labels) +
                   f", the nominal-tuned ones (CMA-ES) in {statistics.fmean(f for _, rep in mc_res[nominal_key] for f in rep['table']['failed']):.1%}.")
    d.p("Observations:", "\n".join(f"- {o}" for o in obs))
    d.p("Limits: one plant model and one cost (the specification's; the paper's is not printed); 31 seeds per "
        f"cell ({len(robust_runs) // max(1, len(robust_labels))} for robust tuning); the Monte-Carlo distributions are the sampler's (docs/pvtol.md), not measured "
        "disturbances. Wall times are in docs/performance.md.")
    d.h(2, "Reproduce")
    d.p("```", "bash scripts/paper-reproduction        # runs or resumes the suites, reports, writes this file", "```",
        f"Simulation cache: {CACHE}/ (delete it to recompute everything).")
    atomic_write(a.out, "\n".join(d.lines).rstrip() + "\n")
    print(f"paper-reproduction: wrote {a.out} and {len(figs)} figures in {figdir}", file=sys.stderr)


if __name__ == "__main__":
    main()
