#!/usr/bin/python3
"""Figures of closed-loop time series, by channel names only (any closed-loop problem).

Usage: plot_series.py FIGURES.json OUT_DIR

FIGURES.json (written by gaintune simulate/tune/report) holds
  "runs":    [{"label": ..., "status": ..., "series": {NAME: CSV, ...}}, ...]
  "figures": [{"name", "title", "series", "lines": [{"x", "y", "right"}], "xlabel", "ylabel", "equal_axes", "log_x"}]
A line with "right": true is drawn dashed on a second y axis of its own (a control input u next
to the outputs r and y, whose scales differ).
Each figure overlays every run: one line per (run, line), the channel y over the channel x of
that run's series NAME; a line that equals one already drawn (a reference signal shared by
every run) is drawn once. The y range is set by the bulk of the data (0.5 % .. 99.5 %
quantiles) when a few spikes (a chattering baseline) would otherwise flatten every other line;
the title then says so. Writes OUT_DIR/<name>.png (gaintune installs OUT_DIR's files in place
atomically). Needs Debian's matplotlib.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fail(message):
    """Bad input: one line on stderr, exit status 2 (the project's convention)."""
    print(f"plot_series: error: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        data = np.genfromtxt(path, delimiter=",", names=True)
    except OSError as exc:
        fail(f"cannot read '{path}': {exc}")
    return np.atleast_1d(data)


def main():
    if len(sys.argv) != 3:
        fail("usage: plot_series.py FIGURES.json OUT_DIR")
    try:
        with open(sys.argv[1], encoding="utf-8") as f:
            spec = json.load(f)
        runs, figures = spec["runs"], spec["figures"]
    except (OSError, ValueError, KeyError) as exc:
        fail(f"'{sys.argv[1]}': not a figure description ({exc})")
    out = sys.argv[2]
    cache = {}
    for fig_spec in figures:
        fig, ax = plt.subplots(figsize=(7, 4.5 if not fig_spec.get("equal_axes") else 6))
        main_ax = ax
        right_ax = None  # lines with "right": their own y axis (a control input next to outputs)
        right_names = []
        drawn = []  # (x, y) arrays already on the axes
        ys = []
        for run in runs:
            csv = run["series"].get(fig_spec["series"])
            if csv is None:
                fail(f"run '{run['label']}' has no series '{fig_spec['series']}'")
            csv = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), csv)  # relative to FIGURES.json
            if csv not in cache:
                cache[csv] = load(csv)
            data = cache[csv]
            for line in fig_spec["lines"]:
                for channel in (line["x"], line["y"]):
                    if channel not in data.dtype.names:
                        fail(f"'{csv}' has no channel '{channel}'")
                x, y = data[line["x"]], data[line["y"]]
                name = line["y"] if line["x"] == "t" else f"{line['y']}({line['x']})"
                if line.get("right"):
                    if right_ax is None:
                        right_ax = main_ax.twinx()
                    ax = right_ax
                    if name not in right_names:
                        right_names.append(name)
                else:
                    ax = main_ax
                same = [h for dx, dy, h in drawn if len(x) == len(dx) and np.array_equal(x, dx) and np.array_equal(y, dy)]
                if same:  # the same curve for several runs (a reference signal): drawn once, unprefixed
                    same[0].set_label(name)
                    continue
                label = name if len(runs) == 1 else f"{run['label']}: {name}"
                style = {"linestyle": "--"} if ax is right_ax else {}
                handle, = ax.plot(x, y, label=label + (" (right axis)" if ax is right_ax else ""), linewidth=1.0, **style)
                drawn.append((x, y, handle))
                if ax is main_ax:
                    ys.append(y[np.isfinite(y)])
        ax = main_ax
        title = fig_spec["title"]
        if ys and not fig_spec.get("equal_axes"):
            allv = np.concatenate(ys)
            if allv.size > 100:
                lo, hi = np.quantile(allv, [0.005, 0.995])
                full_lo, full_hi = allv.min(), allv.max()
                if hi > lo and (full_hi - full_lo) > 5.0 * (hi - lo):
                    pad = 0.1 * (hi - lo)
                    ax.set_ylim(lo - pad, hi + pad)
                    title += f" (y clipped; extremes {full_lo:.3g} .. {full_hi:.3g})"
        ax.set_title(title)
        ax.set_xlabel(fig_spec.get("xlabel", ""))
        ax.set_ylabel(fig_spec.get("ylabel", ""))
        if fig_spec.get("log_x"):
            ax.set_xscale("log")
        if fig_spec.get("equal_axes"):
            ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        if right_ax is not None:
            right_ax.set_ylabel(", ".join(right_names))
            more_h, more_l = right_ax.get_legend_handles_labels()
            handles, labels = handles + more_h, labels + more_l
        ax.legend(handles, labels, fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fig_spec["name"] + ".png"), dpi=100)
        plt.close(fig)


if __name__ == "__main__":
    main()
