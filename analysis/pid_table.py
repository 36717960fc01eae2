"""The results table of docs/pid.md from experiments/pid.toml's runs and its study
"optimum-at-rule-ms" (the rows of `gaintune results`; nothing here reads a run file): per process
and controller, the constrained optimum at Ms <= 1.4 (the best of CMA-ES's and COBYLA's best
runs) next to the AMIGO, SIMC and Ziegler–Nichols rules — their IAE of the load step, their Ms,
and the ratio of their IAE to the optimum *at their own Ms* (a fair comparison: a rule with a
larger Ms buys its IAE with robustness), the best feasible value of the study's re-tunings at
ms_max = the rule's Ms.
Usage: analysis/pid_table.py SUITE_DIR [--gaintune BIN] [--write docs/pid.md]
"""
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402

RULES = [("amigo", "AMIGO"), ("simc", "SIMC"), ("zn", "ZN")]  # (column, optimizer label)
TUNED = ["CMA-ES", "COBYLA"]
GROUPS = ["lag-dominated (tau < 0.3)", "balanced", "delay-dominated (tau > 0.5)"]


def fmt(v, d=3):
    return "—" if v is None else f"{v:.{d}g}"


def value(run):
    """A run's final value as the report counts it: +inf when infeasible or without a value."""
    if run.get("best_f") is None or run.get("best_violation", 0.0) > 0.0:
        return math.inf
    return run["best_f"]


def group_of(tau):
    return GROUPS[0] if tau < 0.3 else (GROUPS[2] if tau > 0.5 else GROUPS[1])


def table(runs, study):
    problems = sorted(dict.fromkeys(r["problem"] for r in runs))  # by label, as the report lists them
    # The optimum at each rule's Ms: the best feasible best_f over the study's cells.
    optimum_at = {}
    for r in study:
        if r.get("status") == "not_applicable" or r.get("best_violation", 0.0) != 0.0:
            continue
        key = (r["problem"], r["cell"])
        if key not in optimum_at or r["best_f"] < optimum_at[key]:
            optimum_at[key] = r["best_f"]
    rows, ratios = [], {}
    for label in problems:
        mine = [r for r in runs if r["problem"] == label]
        by = {o: [r for r in mine if r["optimizer"] == o] for o in TUNED + [lab for _, lab in RULES]}
        # Each optimizer's best run (the report's rule: an infeasible run counts as +inf; least
        # value, then the lower seed), then the better of the two (CMA-ES on a tie).
        best_runs = [min(by[o], key=lambda r: (value(r), r["seed"])) for o in TUNED if by[o]]
        best_runs = [b for b in best_runs if value(b) != math.inf]
        if not best_runs:
            continue
        best = min(best_runs, key=value)
        tau = best["parameter.tau"]
        ctrl = "PID" if best["problem_spec"].split("controller=")[1].startswith("pid") else "PI"
        cells = [label.rsplit("-", 1)[0], fmt(tau, 2), ctrl, fmt(best["metric.iae_load"]), fmt(best["metric.ms"])]
        for k, (rule, lab) in enumerate(RULES):
            ref = by[lab][0]
            fair = optimum_at.get((label, k))
            ratio = ref["metric.iae_load"] / fair if fair else None
            unstable = ref["status"] == "unstable"
            cells += ["unstable" if unstable else fmt(ref["metric.iae_load"]), fmt(ref["metric.ms"]), "—" if unstable else fmt(ratio)]
            if ratio is not None and not unstable:
                ratios.setdefault((rule, ctrl, group_of(tau)), []).append(ratio)
        rows.append("| " + " | ".join(cells) + " |")
    out = ["| process | tau | ctrl | optimum IAE (Ms 1.4) | Ms | AMIGO IAE | Ms | / opt at its Ms | SIMC IAE | Ms | / opt | ZN IAE | Ms | / opt |",
           "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"] + rows
    out += ["", "Median ratio of a rule's IAE to the optimum at the rule's own Ms (1 = optimal for its robustness):", "",
            "| rule | ctrl | " + " | ".join(GROUPS) + " |", "|---|---|---:|---:|---:|"]
    for rule, _ in RULES:
        for ctrl in ("PI", "PID"):
            cells = [rule, ctrl]
            for g in GROUPS:
                v = ratios.get((rule, ctrl, g))
                cells.append(f"{statistics.median(v):.2f} (n={len(v)})" if v else "—")
            out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main():
    gaintune_rows.render_main(__doc__, "pid-table", "pid-table", lambda a: table(
        gaintune_rows.suite_rows(a.gaintune, a.suite), gaintune_rows.study_rows(a.gaintune, a.suite, "optimum-at-rule-ms")))


if __name__ == "__main__":
    main()
