#!/usr/bin/python3
"""Paper-style figures from `gaintune simulate --out run.csv` time series.

Usage: plot_pvtol.py --out DIR LABEL=run.csv [LABEL=run.csv ...]

For each run: XY path vs reference, x/y errors, inputs u1/u2 with a zoom that shows
chattering, sliding variables, disturbances vs observer estimates. With several runs, also
the overlays (paths, position errors, u2) that compare controllers, as in the paper's Figs. 3-8.
Needs Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gaintune_rows  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

def fail(message):
    """Bad input: one line on stderr, exit status 2 (the project's convention)."""
    print(f"plot_pvtol: error: {message}", file=sys.stderr)
    sys.exit(2)


COLORS = {"hob": "tab:blue", "smc": "tab:red", "ismc": "tab:green", "hob_tuned": "tab:purple"}


def load(path):
    try:
        data = np.genfromtxt(path, delimiter=",", names=True)
    except OSError as exc:
        fail(f"cannot read '{path}': {exc}")
    need = ["t", "x", "y", "xd", "yd", "u1", "u2", "s1", "s2", "psi1", "psi2", "z3x", "z3y", "mode"]
    missing = [c for c in need if c not in data.dtype.names]
    if missing:
        fail(f"'{path}' lacks columns {', '.join(missing)} (not a gaintune simulate CSV?)")
    return data


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    gaintune_rows.atomic_savefig(fig, path, dpi=110)  # atomic, like every result we write
    plt.close(fig)
    return path


def zoom_window(t):
    """A 0.5-s window in the second half, where chattering (not the transient) dominates."""
    t0 = 0.75 * t[-1]
    return t0, t0 + 0.5


def run_figures(label, d, out_dir):
    written = []
    color = COLORS.get(label, "tab:blue")
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(d["xd"], d["yd"], "k--", lw=1, label="reference")
    ax.plot(d["x"], d["y"], color=color, lw=1.2, label=label)
    ax.plot(d["x"][0], d["y"][0], "o", color=color)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{label}: path vs reference")
    ax.legend()
    written.append(save(fig, out_dir, f"{label}_xy.png"))

    fig, axs = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    axs[0].plot(d["t"], d["x"] - d["xd"], color=color)
    axs[0].set_ylabel("x - xd")
    axs[1].plot(d["t"], d["y"] - d["yd"], color=color)
    axs[1].set_ylabel("y - yd")
    axs[1].set_xlabel("t [s]")
    for a in axs:
        a.axhline(0, color="k", lw=0.5)
        a.grid(alpha=0.3)
    axs[0].set_title(f"{label}: position errors")
    written.append(save(fig, out_dir, f"{label}_errors.png"))

    fig, axs = plt.subplots(2, 2, figsize=(10, 5.5))
    t0, t1 = zoom_window(d["t"])
    window = (d["t"] >= t0) & (d["t"] <= t1)
    for row, key in enumerate(["u1", "u2"]):
        axs[row, 0].plot(d["t"], d[key], color=color, lw=0.8)
        axs[row, 0].set_ylabel(key)
        axs[row, 0].axvspan(t0, t1, color="grey", alpha=0.2)
        axs[row, 1].plot(d["t"][window], d[key][window], color=color, lw=0.8, marker=".", ms=2)
        axs[row, 1].set_title(f"{key}, zoom {t0:.2f}-{t1:.2f} s")
        for a in axs[row]:
            a.grid(alpha=0.3)
    axs[0, 0].set_title(f"{label}: control inputs")
    axs[1, 0].set_xlabel("t [s]")
    axs[1, 1].set_xlabel("t [s]")
    written.append(save(fig, out_dir, f"{label}_inputs.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(d["t"], d["s1"], label="s1", lw=0.8)
    ax.plot(d["t"], d["s2"], label="s2", lw=0.8)
    if np.any(d["mode"] == 2):
        ax.fill_between(d["t"], 0, 1, where=d["mode"] == 2, transform=ax.get_xaxis_transform(), color="grey",
                        alpha=0.15, label="second control (mode 2)")
    ax.set_xlabel("t [s]")
    ax.set_title(f"{label}: sliding variables")
    ax.grid(alpha=0.3)
    ax.legend()
    written.append(save(fig, out_dir, f"{label}_sliding.png"))

    fig, axs = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for a, psi, z3 in [(axs[0], "psi1", "z3x"), (axs[1], "psi2", "z3y")]:
        a.plot(d["t"], d[psi], "k", lw=1.2, label=psi)
        a.plot(d["t"], d[z3], color=color, lw=0.8, alpha=0.8, label=f"{z3} (estimate)")
        a.set_ylim(1.5 * min(d[psi].min(), -0.1), 1.5 * max(d[psi].max(), 0.1))
        a.legend(loc="upper right")
        a.grid(alpha=0.3)
    axs[0].set_title(f"{label}: disturbance vs observer estimate")
    axs[1].set_xlabel("t [s]")
    written.append(save(fig, out_dir, f"{label}_disturbance.png"))
    return written


def overlay_figures(runs, out_dir):
    written = []
    first = next(iter(runs.values()))
    fig, ax = plt.subplots(figsize=(6, 5.5))
    ax.plot(first["xd"], first["yd"], "k--", lw=1, label="reference")
    for label, d in runs.items():
        ax.plot(d["x"], d["y"], color=COLORS.get(label), lw=1, label=label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title("paths (cf. paper Fig. 3)")
    ax.legend()
    written.append(save(fig, out_dir, "compare_xy.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for label, d in runs.items():
        ax.semilogy(d["t"], np.maximum(np.hypot(d["x"] - d["xd"], d["y"] - d["yd"]), 1e-6), color=COLORS.get(label),
                    lw=0.8, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position error")
    ax.set_title("position error (cf. paper Fig. 4)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    written.append(save(fig, out_dir, "compare_error.png"))

    fig, axs = plt.subplots(len(runs), 1, figsize=(7, 2.2 * len(runs)), sharex=True, squeeze=False)
    t0, t1 = zoom_window(first["t"])
    for a, (label, d) in zip(axs[:, 0], runs.items()):
        w = (d["t"] >= t0) & (d["t"] <= t1)
        a.plot(d["t"][w], d["u2"][w], color=COLORS.get(label), lw=0.8)
        a.set_ylabel(f"u2 ({label})")
        a.grid(alpha=0.3)
    axs[0, 0].set_title(f"u2, {t0:.2f}-{t1:.2f} s: chattering (cf. paper Fig. 7)")
    axs[-1, 0].set_xlabel("t [s]")
    written.append(save(fig, out_dir, "compare_u2.png"))
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="directory for the PNG files")
    parser.add_argument("runs", nargs="+", help="LABEL=run.csv")
    args = parser.parse_args()
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as exc:
        fail(f"--out '{args.out}': cannot create the directory: {exc}")
    runs = {}
    for item in args.runs:
        label, sep, path = item.partition("=")
        if not sep or not label or not path:
            fail(f"'{item}' is not LABEL=run.csv")
        runs[label] = load(path)
    written = []
    for label, d in runs.items():
        written += run_figures(label, d, args.out)
    if len(runs) > 1:
        written += overlay_figures(runs, args.out)
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
