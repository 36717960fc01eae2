#!/usr/bin/python3
"""FOFA's centre bias (Kudela 2023; docs/optimizers.md, "The centre bias"): the tables of the
suite experiments/centre-bias.toml from its report.json — Kudela's ratio per optimizer and
textbook function, and FOFA (the paper's eq. 5) against FA on every problem. Used by
scripts/centre-bias (which writes them into docs/optimizers.md) and by
analysis/paper_reproduction.py.
Usage: analysis/centre_bias.py REPORT.json MANIFEST.json [--write docs/optimizers.md]
"""
import hashlib
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402


def tables(report_path, manifest_path):
    """The markdown tables (a string)."""
    report = json.load(open(report_path))
    manifest_hash = hashlib.sha256(open(manifest_path, "rb").read()).hexdigest()[:16]
    problems = {(p["label"], p["budget"]): p for p in report["problems"]}
    budgets = sorted({b for _, b in problems})
    optimizers = [o["label"] for o in report["problems"][0]["optimizers"]]

    def finals(label, budget, opt):
        o = next(o for o in problems[(label, budget)]["optimizers"] if o["label"] == opt)
        return dict(zip(o["seeds"], o["finals"]))

    def fmt(x):
        return f"{x:.3g}"

    lines = [f"Suite `experiments/centre-bias.toml` (manifest sha256 {manifest_hash}…), "
             f"{report['runs']} runs; `bash scripts/centre-bias`.", ""]
    for b in budgets:
        lines += [f"**Kudela's ratio at {b} evaluations** (geometric mean over {len(finals('sphere-origin', b, optimizers[0]))} "
                  "paired seeds of error shifted / error at the origin; then the median errors origin / shifted)", "",
                  "| optimizer | sphere | rastrigin | ackley |", "|---|---:|---:|---:|"]
        for opt in optimizers:
            cells = []
            for fn in ("sphere", "rastrigin", "ackley"):
                o, s = finals(f"{fn}-origin", b, opt), finals(f"{fn}-shifted", b, opt)
                tiny = 1e-300
                logs = [math.log10(max(s[k], tiny) / max(o[k], tiny)) for k in o if k in s]
                ratio = 10 ** (sum(logs) / len(logs))
                cells.append(f"**{fmt(ratio)}** ({fmt(statistics.median(o.values()))} / {fmt(statistics.median(s.values()))})")
            lines.append(f"| {opt} | " + " | ".join(cells) + " |")
        lines.append("")
    a = "FOFA-positions"
    for b, c in [(b, c) for c in ("FA-table2", "FA") for b in budgets]:
        lines += [f"**FOFA (the paper's eq. 5) against {c} at {b} evaluations** (Wilcoxon signed-rank on paired seeds, "
                  "Holm-corrected within each problem)", "",
                  f"| problem | median FOFA | median {c} | p (Holm) | P(FOFA better) | verdict |", "|---|---:|---:|---:|---:|---|"]
        for (label, bb), p in problems.items():
            if bb != b:
                continue
            pair = next((q for q in p["pairwise"] if {q["a"], q["b"]} == {a, c}), None)
            if pair is None:
                continue
            better = pair["p_a_better"] if pair["a"] == a else 1.0 - pair["p_a_better"]
            mf, mc = statistics.median(finals(label, b, a).values()), statistics.median(finals(label, b, c).values())
            verdict = ("FOFA better" if better > 0.5 else f"{c} better") if pair["significant"] else "no significant difference"
            lines.append(f"| {label} | {fmt(mf)} | {fmt(mc)} | {pair['p_holm']:.2g} | {better:.2f} | {verdict} |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) not in (2, 4) or (len(args) == 4 and args[2] != "--write"):
        sys.exit("usage: analysis/centre_bias.py REPORT.json MANIFEST.json [--write FILE]")
    text = tables(args[0], args[1])
    print(text)
    if len(args) == 4:
        gaintune_rows.replace_block(args[3], "centre-bias", text, "centre-bias")
