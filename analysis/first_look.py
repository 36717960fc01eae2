"""docs/optimizers.md's "A first look at PVTOL tuning" from experiments/first-look.toml's runs
(the rows of `gaintune results`; nothing here reads a run file): one seed of each algorithm on
HOB-DSMC, the paper's three gains and all 12, and the sentences the table supports.
Usage: analysis/first_look.py SUITE_DIR [--gaintune BIN] [--write docs/optimizers.md]
"""
import json
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402

NAMES = {"Table1": "(Table 1)", "fofa": "fofa (Table 2)", "fofa-displacements": "fofa displacements",
         "CRS2": "nlopt:GN_CRS2_LM"}
GAINS = {"paper": "paper (b1, b2, b3)", "all": "all 12"}


def g(v, d=3):
    return f"{v:.{d}g}"


def block(rows, box):
    out = ["`gaintune run experiments/first-look.toml` (one seed, 2500 evaluations; `bash scripts/first-look`), HOB-DSMC on",
           "the reverse-spiral eight, default cost weights:", "",
           "| optimizer | gains | J | RMS error | settling [s] | deviation effort | evaluations |",
           "|---|---|---:|---:|---:|---:|---:|"]
    rows = sorted(rows, key=lambda r: (r["optimizer"] != "Table1", r["problem"] != "paper", r["suite_order"]))
    for r in rows:
        out.append(f"| {NAMES.get(r['optimizer'], r['optimizer'])} | {'—' if r['optimizer'] == 'Table1' else GAINS[r['problem']]} | "
                   f"{g(r['best_f'], 4 if r['best_f'] > 1 else 3)} | {g(r['metric.rms_error'], 2)} | {r['metric.settling_time']:.2f} | "
                   f"{r['metric.effort_dev']:.0f} | {r['evaluations']} |")
    t1 = next(r for r in rows if r["optimizer"] == "Table1")
    tuned = [r for r in rows if r["problem"] == "all" and r["optimizer"] not in ("Table1", "random")]
    fold = t1["best_f"] / statistics.median(r["best_f"] for r in tuned)
    effort = statistics.median(r["metric.effort_dev"] for r in tuned)
    fofa = next(r for r in rows if r["problem"] == "all" and r["optimizer"] == "fofa")
    at_lower = [v for v, (lo, hi) in box.items() if f"x.{v}" in fofa and fofa[f"x.{v}"] - lo <= 1e-3 * (hi - lo)]
    paper = next(r for r in rows if r["problem"] == "paper")
    out += ["", f"Tuning b1..b3 alone (the paper's choice; J {g(paper['best_f'], 4)}) cannot remove the large transient that "
            f"dominates J; tuning all 12 gains lowers J {fold:.0f}-fold (Table 1 against the median of the tuned runs), mostly by "
            f"a gentler transient (deviation effort {t1['metric.effort_dev']:.0f} → median {effort:.0f}) at a larger steady error "
            f"(RMS {g(t1['metric.rms_error'], 2)} → median {g(statistics.median(r['metric.rms_error'] for r in tuned), 2)})."]
    if at_lower:
        out[-1] += (f" The paper's FOFA leaves {len(at_lower)} gains ({', '.join(at_lower)}) within 0.1 % of their lower "
                    "bounds: the pull toward the coordinate origin of §2.3, here toward \"zero gains\".")
    return "\n".join(out)


def text_of(a):
    rows = gaintune_rows.suite_rows(a.gaintune, a.suite)
    for i, r in enumerate(rows):
        r["suite_order"] = i
    box = {v["name"]: (v["lower"], v["upper"]) for v in
           json.loads(subprocess.run([a.gaintune, "list", "--problem", "pvtol", "--json"], check=True, capture_output=True,
                                     text=True).stdout)["variables"]}
    return block(rows, box)


def main():
    gaintune_rows.render_main(__doc__, "first-look", "first-look", text_of)


if __name__ == "__main__":
    main()
