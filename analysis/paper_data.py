"""The data of docs/paper-reproduction.md: the suites' runs and their studies' rows (`gaintune
results`: generalisation, the Monte-Carlo test set, the C4-C6 and b1 simulations, the time
series), and the statistical tests on them.
A stage of analysis/paper_reproduction.py: it reads and extends the shared context."""
import json
import math
import os
import statistics
import subprocess
import sys

import gaintune_rows
import paper_common as pc
from paper_common import DISTURBANCES, SUITES, TRAJECTORIES, compare, fail, load_runs, only, study, unpack


def gather_runs(ctx_):
    [a] = unpack(ctx_, "a")
    [G] = unpack(pc, "G")
    figdir_rel = os.path.splitext(os.path.basename(a.out))[0]
    figdir = os.path.join(os.path.dirname(a.out), figdir_rel)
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
    results = dict(locals())
    del results["ctx_"]
    ctx_.__dict__.update(results)  # for the next stages


def simulate_and_test(ctx_):
    box, ctl_label, ctl_spec, hob_spec, of, robust_runs, runs, shifted_runs, specs = \
        unpack(ctx_, "box ctl_label ctl_spec hob_spec of robust_runs runs shifted_runs specs")
    [G] = unpack(pc, "G")
    # ---------------------------------------------------------------- generalisation (item 3)
    print("paper-reproduction: generalisation (every tuned controller, 4 trajectories x 3 disturbance scales)",
          file=sys.stderr)
    gen = {}  # (problem, optimizer, seed, trajectory, disturbance) -> metrics, status: the suite's study
    for row in gaintune_rows.study_rows(G, SUITES["paper"], "generalisation"):  # (flat rows: metric.NAME)
        if row["source"] != "run" or (row["optimizer"] == "Table1" and row["seed"] != 1):
            continue
        key = (row["problem"], row["optimizer"], row["seed"], row["vary.trajectory"], int(row["vary.disturbance"]))
        gen[key] = {**{k[7:]: v for k, v in row.items() if k.startswith("metric.")}, "status": row["status"]}

    # ---------------------------------------------------------------- Monte-Carlo (item 3)
    mc_rows = study("paper", "montecarlo") + study("robust", "montecarlo")
    pc.MC_SCENARIOS = int(only({r["vary"]["scenarios"] for r in mc_rows}, "the Monte-Carlo studies' scenarios"))
    pc.MC_SEED = int(only({r["vary"]["scenario_seed"] for r in mc_rows}, "the Monte-Carlo studies' scenario_seed"))
    MC_SCENARIOS = pc.MC_SCENARIOS
    print(f"paper-reproduction: Monte-Carlo ({MC_SCENARIOS} scenarios, scenario_seed {pc.MC_SEED})", file=sys.stderr)
    mc_res = {}  # (problem, optimizer) -> list of (seed, report)
    for row in mc_rows:
        mc_res.setdefault((row["problem"], row["optimizer"]), []).append((row["seed"], row))
    nominal = {(row["problem"], row["seed"]): row["metrics"] for row in study("robust", "nominal")}
    for r in robust_runs:
        r["nominal"] = nominal[(r["problem"], r["seed"])]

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

    def condition(row):
        return row["vary"]["trajectory"], int(row["vary"]["disturbance"])

    controller_of = {lab: c for c, lab in ctl_label.items()}
    series_t1 = {(controller_of[row["problem"]], *condition(row)): row["table"] for row in study("paper", "table1-series")}
    tuned_series = {(row["problem"], row["seed"], row["vary"]["trajectory"]): row["table"] for row in study("paper", "tuned-series")}
    slide = {(c, t, d): sliding_time(series_t1[(c, t, d)]) for (c, t, d) in series_t1}
    # C5: the second control off (e0 = 0: mode 2 is never entered) against on, Table 1 and tuned gains.
    hob_cmaes = of("hob-all", "CMA-ES")
    off_rows = study("paper", "second-control-off")
    no2 = {condition(row): row["metrics"] for row in off_rows}
    off_series = {condition(row): row["table"] for row in off_rows}
    no2_by_seed = {row["seed"]: row for row in study("paper", "second-control-off-tuned")}
    no2_tuned = [no2_by_seed[r["seed"]] for r in hob_cmaes]
    # Effort after the first switch to the second control (before it both loops are the same run).
    def effort_after(cols, t_switch):
        dt = cols["t"][1] - cols["t"][0]
        return sum((u1 - 1.0) ** 2 + u2 * u2 for t, u1, u2 in zip(cols["t"], cols["u1"], cols["u2"]) if t >= t_switch) * dt
    post = {}
    for (t, d) in conditions:
        on, off = series_t1[("HOB-DSMC", t, d)], off_series[(t, d)]
        t_switch = next((tt for tt, m in zip(on["t"], on["mode"]) if m == 2), None)
        if t_switch is not None:
            post[(t, d)] = (t_switch, effort_after(on, t_switch), effort_after(off, t_switch))
    [mc_no2] = study("paper", "second-control-off-mc")
    # C6: the boundary layer eps.
    eps_nom = sorted(study("paper", "eps"), key=lambda row: row["vary"]["eps"])
    eps_mc = sorted(study("paper", "eps-mc"), key=lambda row: row["vary"]["eps"])
    eps_sweep = [row["vary"]["eps"] for row in eps_nom]
    if eps_sweep != [row["vary"]["eps"] for row in eps_mc]:
        fail("paper.toml's studies 'eps' and 'eps-mc' sweep different eps values")
    b1_ends = study("paper", "b1-ends")
    if sorted(row["vary"]["b1"] for row in b1_ends) != list(box["b1"]):
        fail(f"paper.toml's study 'b1-ends' sets b1 = {[row['vary']['b1'] for row in b1_ends]}, not b1's box {list(box['b1'])}")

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
    ok = [k for k in range(MC_SCENARIOS) if not e_lo["failed"][k] and not e_hi["failed"][k]]  # eps_sweep[0] vs [-1]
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
    results = dict(locals())
    del results["ctx_"]
    ctx_.__dict__.update(results)  # for the next stages
