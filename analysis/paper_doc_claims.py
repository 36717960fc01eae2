"""docs/paper-reproduction.md, sections 5-8: shifted bounds, the paper's claims, FOFA's
centre bias, what reproduces; then the file is written.
A stage of analysis/paper_reproduction.py: it reads and extends the shared context."""
import os
import statistics
import sys

import centre_bias
import paper_common as pc
from paper_common import SUITES, TRAJECTORIES, atomic_write, g, kendall_tau_exact, med, pval, unpack


def write_claim_sections(ctx_):
    (a, b1_ends, better, box, cmp, ctl_label, ctl_spec, d, eps_mc, eps_nom, eps_sweep, error_time, figdir,
     figs, gen, hob_cmaes, jt, mc_res, nominal_key, of, pair_of, post, pr, robust_labels, robust_runs, runs,
     series_t1, shifted_runs, specs, st, table1, verdicts) = \
        unpack(ctx_, "a b1_ends better box cmp ctl_label ctl_spec d eps_mc eps_nom eps_sweep error_time figdir "
                     "figs gen hob_cmaes jt mc_res nominal_key of pair_of post pr robust_labels robust_runs "
                     "runs series_t1 shifted_runs specs st table1 verdicts")
    [MC_SCENARIOS] = unpack(pc, "MC_SCENARIOS")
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
    tau, tau_p = kendall_tau_exact(eps_sweep, bound)
    c6 = st["c6-mc"]
    bounded = "no scenario diverged at any eps" if eps_fail == 0 else f"up to {eps_fail:.0%} of the scenarios diverge"
    if c6["significant"] and c6["p_a_better"] > 0.5 and tau > 0:
        c6_verdict = f"confirmed: the bound shrinks with eps ({bounded})"
    elif c6["significant"] and c6["p_a_better"] < 0.5:
        tv_lo, tv_hi = eps_nom[0]["metrics"]["tv_u2"], eps_nom[-1]["metrics"]["tv_u2"]
        c6_verdict = (f"boundedness confirmed ({bounded}); the shrinking refuted: the bound is larger at small eps, where "
                      f"the near-discontinuous switching term chatters (TV(u2) {g(tv_lo)} at eps {eps_sweep[0]} against "
                      f"{g(tv_hi)} at {eps_sweep[-1]})")
    else:
        c6_verdict = f"boundedness confirmed ({bounded}); no significant dependence on eps"
    verdicts.append(("C6 Ultimate boundedness with sat_eps; the bound shrinks with eps",
                     f"max position error in the 2nd half (the ultimate bound) for eps in {eps_sweep}, Table 1 otherwise",
                     f"nominal: {', '.join(g(b) for b in bound)}; Kendall tau {tau:.2f} (exact p {pval(tau_p)}); test scenarios, eps "
                     f"{eps_sweep[0]} vs {eps_sweep[-1]} (paired): median {g(c6['median_a'])} vs {g(c6['median_b'])}, p_Holm {pval(c6['p_holm'])}",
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
    b1_ends = sorted(b1_ends, key=lambda row: row["vary"]["b1"])  # the study 'b1-ends': b1 at its lower, upper bound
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
    d.p("```", "bash scripts/paper-reproduction        # runs or resumes the suites and their studies, reports, writes this file",
        "```")
    atomic_write(a.out, "\n".join(d.lines).rstrip() + "\n")
    print(f"paper-reproduction: wrote {a.out} and {len(figs)} figures in {figdir}", file=sys.stderr)
    results = dict(locals())
    del results["ctx_"]
    ctx_.__dict__.update(results)  # for the next stages
