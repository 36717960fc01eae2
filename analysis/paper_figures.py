"""The figures of docs/paper-reproduction.md (written atomically).
A stage of analysis/paper_reproduction.py: it reads and extends the shared context."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import gaintune_rows
import paper_common as pc
from paper_common import SUITES, TRAJECTORIES, atomic_write, med, unpack


def draw_figures(ctx_):
    (ctl_label, ctl_spec, eps_mc, eps_nom, eps_sweep, figdir, figdir_rel, mc_column, nominal_key, of, point_stat, r,
     reports, robust_labels, rstat, series_t1, tuned_series) = \
        unpack(ctx_, "ctl_label ctl_spec eps_mc eps_nom eps_sweep figdir figdir_rel mc_column nominal_key of point_stat r "
                     "reports robust_labels rstat series_t1 tuned_series")
    MC_SCENARIOS, MC_SEED = unpack(pc, "MC_SCENARIOS MC_SEED")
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
            s2 = tuned_series[(ctl_label[c], rep_tuned[c]["seed"], t)]  # 50 ms samples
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
    ax.loglog(eps_sweep, [r["metrics"]["max_error"] for r in eps_nom], "o-", label="nominal scenario")
    ax.loglog(eps_sweep, [med([v for v, f in zip(r["table"]["max_error"], r["table"]["failed"]) if not f]) for r in eps_mc], "s--",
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
    results = dict(locals())
    del results["ctx_"]
    ctx_.__dict__.update(results)  # for the next stages
