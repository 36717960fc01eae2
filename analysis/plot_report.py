#!/usr/bin/python3
"""Figures of a suite report from report.json (every number comes from the C++ statistics;
this script only draws them). Writes into OUT, per problem i (the order of report.json):
  p{i}_convergence.png  median best-so-far with the quartile band, log scale
  p{i}_ecdf.png         runtime ECDF over (run, target) pairs
  p{i}_final.png        box plot of the final values with every run drawn as a point
  p{i}_eafdiff.png      two-objective fronts: differences of the optimizers' attainment functions
  p{i}_parallel.png     three or more objectives: parallel coordinates of the median fronts
  p{i}_attainment.png   two-objective fronts: each optimizer's median, best and worst attainment
and ranking_cd.png (mean ranks with Nemenyi's critical difference) when there are >= 2 blocks;
for runs on COCO's suites, coco_{suite}_d{D}_ecdf.png: the runtime ECDF of each function group
with COCO's reference algorithm (best 2009, best 2016) beside the optimizers. A problem marked
"figures": false (a large COCO suite's instances, summarised by the COCO section) gets none.
Usage: plot_report.py REPORT.json OUT_DIR. Exit status 2 on bad input."""
import json
import os
import sys

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402


def fail(msg):
    print(f"plot_report.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def positive(values, floor):
    return [max(v, floor) if v is not None else None for v in values]


def readable_log_axis(axis, lo, hi):
    """A log axis whose ticks a reader can read (matplotlib's default leaves a narrow range with
    one or no labelled tick, or with overlapping 'x10^k' minor labels): decades when the data
    span two or more, 1-2-5 steps when they span about one, else about five round values."""
    if not (lo > 0 and hi > 0) or hi <= lo:
        return
    span = math.log10(hi / lo)
    if span >= 2:
        axis.set_major_locator(ticker.LogLocator(base=10, numticks=12))
        axis.set_major_formatter(ticker.LogFormatterSciNotation())
    elif span >= 0.6:
        axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0), numticks=12))
        axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    else:
        ticks = [t for t in ticker.MaxNLocator(nbins=5).tick_values(lo, hi) if lo <= t <= hi and t > 0]
        axis.set_major_locator(ticker.FixedLocator(ticks))
        axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:.4g}"))
    axis.set_minor_formatter(ticker.NullFormatter())
    if span < 0.6:
        axis.set_minor_locator(ticker.NullLocator())


def reference_objectives(p):
    """(name, objective vector) of the problem's reference points (Table 1, tuning rules), read
    from the best run's closed-loop metrics; empty for problems without a point report."""
    names = p.get("objectives", [])
    for o in p["optimizers"]:
        refs = o.get("best_run", {}).get("closed_loop", {}).get("references", {})
        out = []
        for name, r in refs.items():
            m = r.get("metrics", {})
            if all(isinstance(m.get(k), (int, float)) for k in names):
                out.append((name, [m[k] for k in names]))
        if out:
            return out
    return []


def finish(fig, ax, path, logx=True):
    """Common look of the report's plots, then save and close."""
    if logx:
        ax.set_xscale("log")
        lo, hi = ax.get_xlim()
        readable_log_axis(ax.xaxis, max(lo, 1.0), hi)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def coco_figures(coco, out):
    """Per suite and dimension, one panel per function group: the fraction of (function,
    run, target) triples reached against evaluations / D, COCO's reference in black."""
    if not coco:
        return
    for s in coco["suites"]:
        for d in s["dimensions"]:
            groups = d["groups"]
            cols = min(3, len(groups))
            rows = (len(groups) + cols - 1) // cols
            fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.4 * rows), squeeze=False)
            xs = d["ecdf_budgets"]
            for k, g in enumerate(groups):
                ax = axes[k // cols][k % cols]
                for o in g["ecdf"]["optimizers"]:
                    ax.step(xs, o["values"], where="post", label=o["label"])
                if g["ecdf"]["reference"] is not None:
                    ax.step(xs, g["ecdf"]["reference"], where="post", color="black", lw=2, alpha=0.6,
                            label=s["reference"])
                ax.set_xscale("log")
                ax.set_ylim(-0.02, 1.02)
                ax.grid(True, which="both", alpha=0.3)
                ax.set_title(f"{g['title']} ({len(g['functions'])} f)", fontsize=9)
                ax.tick_params(labelsize=8)
                ax.set_xlabel("evaluations / dimension", fontsize=8)
                if k % cols == 0:
                    ax.set_ylabel("fraction of targets reached", fontsize=8)
                if k == 0:
                    ax.legend(fontsize=7)
            for k in range(len(groups), rows * cols):
                axes[k // cols][k % cols].axis("off")
            fig.suptitle(f"{s['suite']}, {d['dimension']}-D: runtime ECDFs, {s['ecdf_targets']} targets", fontsize=10)
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"coco_{s['suite']}_d{d['dimension']}_ecdf.png"), dpi=100)
            plt.close(fig)


def main():
    if len(sys.argv) != 3:
        fail("usage: plot_report.py REPORT.json OUT_DIR")
    try:
        with open(sys.argv[1]) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{sys.argv[1]}: {e}")
    if report.get("format") != "gaintune-report/1":
        fail(f"{sys.argv[1]}: not a gaintune report (format gaintune-report/1 expected)")
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    coco_figures(report.get("coco"), out)
    for i, p in enumerate(report["problems"]):
        if not p.get("figures", True):
            continue
        grid = p["grid"]
        finals = [v for o in p["optimizers"] for v in o["finals"] if v is not None]
        positive_q = [v for v in finals if v > 0]
        floor = min(positive_q) * 1e-3 if positive_q else 1e-12
        # (a run without a feasible point has no value: null; a log axis needs some positive data)
        medians = [v for o in p["optimizers"] for v in o["curve"]["median"] if v is not None]
        use_log = bool(medians) and all(v > 0 for v in medians) and bool(positive_q)
        fig, ax = plt.subplots(figsize=(7, 4.2))
        shown = []
        for o in p["optimizers"]:
            med = o["curve"]["median"]
            xs = [g for g, m in zip(grid, med) if m is not None]
            ys = [m for m in med if m is not None]
            # Best-so-far only changes at evaluations: a step, constant until the next point.
            line, = ax.step(xs, positive(ys, floor) if use_log else ys, where="post", label=o["label"])
            shown += positive(ys, floor) if use_log else ys
            lo = [q for q, m in zip(o["curve"]["q1"], med) if m is not None]
            hi = [q for q, m in zip(o["curve"]["q3"], med) if m is not None]
            if all(v is not None for v in lo + hi):
                ax.fill_between(xs, positive(lo, floor) if use_log else lo, positive(hi, floor) if use_log else hi,
                                color=line.get_color(), alpha=0.2, step="post")
                shown += (positive(lo, floor) + positive(hi, floor)) if use_log else lo + hi
        if use_log:
            ax.set_yscale("log")
            if shown:
                readable_log_axis(ax.yaxis, min(shown), max(shown))
        ax.set_xlabel("evaluations")
        ax.set_ylabel(f"best {p['quality']} (median, quartiles)")
        ax.set_title(f"{p['label']} (budget {p['budget']})")
        finish(fig, ax, os.path.join(out, f"p{i}_convergence.png"))

        fig, ax = plt.subplots(figsize=(7, 4.2))
        for o in p["optimizers"]:
            ax.step(grid, [v if v is not None else 0 for v in o["ecdf"]], where="post", label=o["label"])
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("evaluations")
        ax.set_ylabel("fraction of (run, target) pairs reached")
        ax.set_title(f"{p['label']}: runtime ECDF, {len(p['targets'])} targets")
        finish(fig, ax, os.path.join(out, f"p{i}_ecdf.png"))

        fig, ax = plt.subplots(figsize=(7, 4.2))
        data = [[v for v in o["finals"] if v is not None] for o in p["optimizers"]]
        ax.boxplot(data, labels=[o["label"] for o in p["optimizers"]], showfliers=False)
        if len(data) > 6:  # long label lists would overlap
            plt.setp(ax.get_xticklabels(), rotation=30, ha="right")
        for k, vals in enumerate(data):
            xs = [k + 1 + 0.08 * ((j % 5) - 2) for j in range(len(vals))]
            ax.plot(xs, vals, "o", ms=3, alpha=0.6, color="black")
        if positive_q and all(v > 0 for v in finals):
            ax.set_yscale("log")
            readable_log_axis(ax.yaxis, min(finals), max(finals))
        ax.set_ylabel(f"final {p['quality']}")
        ax.set_title(f"{p['label']}: final values, {max(len(v) for v in data)} seeds")
        finish(fig, ax, os.path.join(out, f"p{i}_final.png"), logx=False)

        if len(p.get("objectives", [])) == 2 and all("attainment" in o for o in p["optimizers"]):
            fig, ax = plt.subplots(figsize=(7, 4.8))
            for o in p["optimizers"]:
                a = o["attainment"]
                med = a["median"]
                if not med:
                    continue
                line, = ax.step([q[0] for q in med], [q[1] for q in med], where="post",
                                label=f"{o['label']} (median of {a['k']['worst']})")
                for key in ("best", "worst"):
                    pts = a[key]
                    if pts:
                        ax.step([q[0] for q in pts], [q[1] for q in pts], where="post", color=line.get_color(),
                                lw=0.8, ls=":")
            for name, point in reference_objectives(p):
                ax.plot([point[0]], [point[1]], marker="*", ms=11, color="black", ls="none")
                ax.annotate(name, point, textcoords="offset points", xytext=(5, 5), fontsize=8)
            ax.set_xlabel(p["objectives"][0])
            ax.set_ylabel(p["objectives"][1])
            ax.set_title(f"{p['label']}: attainment surfaces (solid: median; dotted: best and worst)")
            finish(fig, ax, os.path.join(out, f"p{i}_attainment.png"), logx=False)

        diffs = p.get("attainment_differences") or []
        if diffs:
            shown = diffs[:6]
            cols = min(3, len(shown))
            rows = (len(shown) + cols - 1) // cols
            fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
            for k, d in enumerate(shown):
                ax = axes[k // cols][k % cols]
                x, y = d["x"], d["y"]
                # diff[i][j] is at (x[i], y[j]): rows of the image are y.
                img = [[d["diff"][a][b] for a in range(len(x))] for b in range(len(y))]
                mesh = ax.pcolormesh(x, y, img, cmap="RdBu_r", vmin=-1, vmax=1, shading="nearest")
                ax.set_title(f"{d['a']} - {d['b']}", fontsize=9)
                ax.xaxis.set_major_locator(ticker.MaxNLocator(4))
                ax.tick_params(labelsize=8)
                ax.set_xlabel(p["objectives"][0], fontsize=8)
                ax.set_ylabel(p["objectives"][1], fontsize=8)
            for k in range(len(shown), rows * cols):
                axes[k // cols][k % cols].axis("off")
            fig.colorbar(mesh, ax=axes, shrink=0.8, label="EAF(a) - EAF(b)")
            fig.savefig(os.path.join(out, f"p{i}_eafdiff.png"), dpi=110)
            plt.close(fig)

        if len(p.get("objectives", [])) >= 3 and all("median_front" in o for o in p["optimizers"]):
            names = p["objectives"]
            refs = reference_objectives(p)
            every = [q for o in p["optimizers"] for q in o["median_front"]["points"]] + [r for _, r in refs]
            if every:
                lo = [min(q[k] for q in every) for k in range(len(names))]
                hi = [max(q[k] for q in every) for k in range(len(names))]
                scale = lambda q: [(q[k] - lo[k]) / (hi[k] - lo[k]) if hi[k] > lo[k] else 0.5 for k in range(len(names))]
                fig, ax = plt.subplots(figsize=(7, 4.2))
                cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
                for k, o in enumerate(p["optimizers"]):
                    for j, q in enumerate(o["median_front"]["points"]):
                        ax.plot(range(len(names)), scale(q), color=cycle[k % len(cycle)], alpha=0.35, lw=0.8,
                                label=f"{o['label']} (seed {o['median_front']['seed']})" if j == 0 else None)
                for name, r in refs:
                    ax.plot(range(len(names)), scale(r), color="black", lw=2, label=name)
                ax.set_xticks(range(len(names)))
                ax.set_xticklabels(names)
                ax.set_ylabel("scaled objective (0 = best seen, 1 = worst)")
                ax.set_title(f"{p['label']}: median-hypervolume fronts")
                finish(fig, ax, os.path.join(out, f"p{i}_parallel.png"), logx=False)

    rk = report.get("ranking", {})
    if "cd" in rk and rk.get("mean_ranks"):
        names, ranks, cd = rk["optimizers"], rk["mean_ranks"], rk["cd"]
        k = len(names)
        fig, ax = plt.subplots(figsize=(7, 1.2 + 0.3 * k))
        order = sorted(range(k), key=lambda j: ranks[j])
        ax.set_xlim(0.5, k + 0.5)
        ax.set_ylim(-1, k + 1)
        ax.axhline(k, color="black", lw=1)
        for pos, j in enumerate(order):
            ax.plot([ranks[j], ranks[j]], [k, pos], color="black", lw=0.8)
            ax.text(ranks[j], pos - 0.15, f"{names[j]} ({ranks[j]:.2f})", ha="center", va="top", fontsize=8)
        # Groups whose mean ranks differ by less than CD are joined by a thick bar.
        y = k + 0.4
        last_b = -1
        for a in range(k):
            b = a
            while b + 1 < k and ranks[order[b + 1]] - ranks[order[a]] < cd:
                b += 1
            if b > a and b > last_b:  # a group inside the previous one is not drawn again
                last_b = b
                ax.plot([ranks[order[a]], ranks[order[b]]], [y, y], color="tab:red", lw=3)
                y += 0.25
        # The CD bar below the last group bar (they used to overlap with three groups).
        cd_y = max(y, k + 0.65) + 0.3
        ax.set_ylim(-1, cd_y + 0.7)
        ax.plot([1, 1 + cd], [cd_y, cd_y], color="black", lw=2)
        ax.text(1 + cd / 2, cd_y + 0.1, f"CD = {cd:.2f}", ha="center", va="top", fontsize=8)
        ax.set_yticks([])
        ax.set_xlabel("mean rank (1 = best)")
        ax.invert_yaxis()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "ranking_cd.png"), dpi=110)
        plt.close(fig)  # (no grid or legend on the CD diagram)


if __name__ == "__main__":
    main()
