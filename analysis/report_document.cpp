// The report document (report.md, report.html) from report.json's numbers: the rendering of
// `gaintune report` (suites/report.hpp computes the numbers and draws the figures).
#include "analysis/report_document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/report.hpp"
#include "core/json_number.hpp"
#include "core/parse.hpp"

namespace gaintune::analysis {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// A number for a table: 4 significant digits, "inf" / "—" for non-finite.
std::string cell(const json& v, int digits = 4) {
  if (v.is_null()) return "—";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<long long>());
  if (v.is_string()) return v.get<std::string>();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v.get<double>());
  return buf;
}

/// A report table: its caption and header (the first column left-aligned in the outputs).
Table report_table(const std::string& caption, std::vector<std::string> header) {
  Table t(std::move(header));
  t.set_caption(caption);
  return t;
}

/// A problem's heading, its description and its figures.
void problem_heading(Document& doc, const json& p, std::size_t i, const fs::path& stage) {
  const std::string pl = p.at("label").get<std::string>();
  doc.heading(2, pl + " (budget " + cell(p.at("budget")) + ", dimension " + cell(p.at("dimension")) + ")");
  doc.paragraph("Problem " + p.at("spec").get<std::string>() + ". Quality: " + p.at("quality").get<std::string>() +
                ". Targets: " + std::to_string(p.at("targets").size()) + ", " + p.at("target_rule").get<std::string>() + ".");
  const std::string pre = "p" + std::to_string(i);
  doc.figure(stage / (pre + "_convergence.png"), pl + ": convergence (median, quartiles, best-so-far steps)", pre + "_convergence.png");
  doc.figure(stage / (pre + "_ecdf.png"), pl + ": runtime ECDF", pre + "_ecdf.png");
  doc.figure(stage / (pre + "_final.png"), pl + ": final values", pre + "_final.png");
  if (p.contains("objectives") && p.at("objectives").size() == 2)
    doc.figure(stage / (pre + "_attainment.png"),
               pl + ": median attainment surface of each optimizer's fronts (dotted: best and worst attainment; markers: the "
                    "problem's reference points)", pre + "_attainment.png");
  if (p.contains("attainment_differences") && !p.at("attainment_differences").empty())
    doc.figure(stage / (pre + "_eafdiff.png"),
               pl + ": differences of the empirical attainment functions, pair by pair (red: the first attains the region in more "
                    "of its runs; blue: the second)", pre + "_eafdiff.png");
  if (p.contains("objectives") && p.at("objectives").size() >= 3 && std::filesystem::exists(stage / (pre + "_parallel.png")))
    doc.figure(stage / (pre + "_parallel.png"),
               pl + ": parallel coordinates of each optimizer's median-hypervolume front (objectives scaled to [0, 1]; black: "
                    "reference points)", pre + "_parallel.png");
}

/// The final values and the ERT of each optimizer.
void final_tables(Document& doc, const json& p) {
  const std::string pl = p.at("label").get<std::string>();
  // A constrained problem (requirements, PID's Ms): how many runs met every constraint; the
  // others' values are +inf (shown as —) in the statistics.
  const bool constrained = p.value("constrained", false);
  auto fin = report_table(pl + (constrained ? ": final values (a run that met every constraint is feasible; the others count as +inf, shown —)"
                                            : ": final values"),
                          constrained ? std::vector<std::string>{"optimizer", "runs", "feasible", "median", "95% CI of median", "IQR", "mean",
                                                                 "sd", "best", "worst"}
                                      : std::vector<std::string>{"optimizer", "runs", "median", "95% CI of median", "IQR", "mean", "sd",
                                                                 "best", "worst"});
  auto ert = report_table(pl + ": ERT (evaluations) to the median target and the last target, with successes", {"optimizer"});
  const auto& targets = p.at("targets");
  const std::size_t tmid = targets.size() / 2, tlast = targets.size() - 1;
  ert.add_column("ERT to " + cell(targets[tmid]));
  ert.add_column("succ.");
  ert.add_column("ERT to " + cell(targets[tlast]));
  ert.add_column("succ.");
  for (const auto& o : p.at("optimizers")) {
    const auto& f = o.at("final");
    std::vector<std::string> row = {o.at("label"), cell(o.at("runs"))};
    if (constrained) row.push_back(cell(o.at("feasible_runs")) + "/" + cell(o.at("runs")));
    for (const std::string& v : {cell(f.at("median")), "[" + cell(f.at("ci95_low")) + ", " + cell(f.at("ci95_high")) + "]", cell(f.at("iqr")),
                                 cell(f.at("mean")), cell(f.at("sd")), cell(f.at("best")), cell(f.at("worst"))})
      row.push_back(v);
    fin.add_row(row);
    const auto& e = o.at("ert");
    auto ert_cell = [](const json& x) {
      return x.at("ert").is_null() ? std::string("inf") : cell(x.at("ert")) + " [" + cell(x.at("low")) + ", " + cell(x.at("high")) + "]";
    };
    ert.add_row({o.at("label"), ert_cell(e[tmid]), cell(e[tmid].at("successes")) + "/" + cell(e[tmid].at("runs")),
                        ert_cell(e[tlast]), cell(e[tlast].at("successes")) + "/" + cell(e[tlast].at("runs"))});
  }
  doc.table(fin);
  doc.table(ert);
}

/// Fronts: the indicators across seeds (docs/multiobjective.md) and the attainment differences.
void front_tables(Document& doc, const json& p) {
  const std::string pl = p.at("label").get<std::string>();
  if (p.contains("objectives")) {  // fronts: the indicators across seeds (docs/multiobjective.md)
    auto fr = report_table(pl + ": fronts across seeds, median [q1, q3] and the 95% bootstrap interval of the median "
                                "(hypervolume up to the problem's reference point; IGD+ and epsilon against the true front where it "
                                "is known)",
                           {"optimizer", "hypervolume", "HV 95% CI", "IGD+", "IGD+ 95% CI", "epsilon", "front size"});
    auto q = [](const json& x) {
      return x.is_null() ? std::string("-") : cell(x.at("median")) + " [" + cell(x.at("q1")) + ", " + cell(x.at("q3")) + "]";
    };
    auto ci = [](const json& x) {
      return x.is_null() ? std::string("-") : "[" + cell(x.at("ci95_low")) + ", " + cell(x.at("ci95_high")) + "]";
    };
    for (const auto& o : p.at("optimizers")) {
      const auto& f = o.at("front");
      fr.add_row({o.at("label"), q(f.at("hypervolume")), ci(f.at("hypervolume")), q(f.at("igd_plus")), ci(f.at("igd_plus")),
                  q(f.at("epsilon")), f.at("front_size").is_null() ? std::string("-") : cell(f.at("front_size").at("median"))});
    }
    doc.table(fr);
    if (p.contains("attainment_differences") && !p.at("attainment_differences").empty()) {
      auto ad = report_table(pl + ": attainment differences — the share of the objective box (all fronts' points) that one "
                                  "optimizer attains in at least half of its runs more often than the other",
                             {"a", "b", "a better", "b better"});
      for (const auto& d : p.at("attainment_differences"))
        ad.add_row({d.at("a"), d.at("b"), cell(d.at("a_better"), 3), cell(d.at("b_better"), 3)});
      doc.table(ad);
    }
  }
}

/// The pairwise tests and the win rates.
void test_tables(Document& doc, const json& p) {
  const std::string pl = p.at("label").get<std::string>();
  auto pw = report_table(pl + ": pairwise tests of the final values", {"a", "b", "test", "p", "p (Holm)", "P(a better)", "effect"});
  for (const auto& pr : p.at("pairwise")) {
    std::vector<CellMark> marks(7);
    marks[4] = {"pvalue", pr.at("p_holm").is_null() ? "" : format_exact(pr.at("p_holm").get<double>())};
    pw.add_row({pr.at("a"), pr.at("b"), pr.at("test"), cell(pr.at("p")), cell(pr.at("p_holm")), cell(pr.at("p_a_better"), 3),
                pr.at("magnitude")},
               marks);
  }
  doc.table(pw);
  auto wr = report_table(pl + ": win rate (row beats column, fraction of common seeds; a tie counts 1/2)", {"optimizer"});
  const auto& names = p.at("win_rate").at("optimizers");
  for (const auto& n : names) wr.add_column(n);
  for (std::size_t r = 0; r < names.size(); ++r) {
    std::vector<std::string> row{names[r]};
    for (const auto& v : p.at("win_rate").at("matrix")[r]) row.push_back(cell(v, 3));
    wr.add_row(row);
  }
  doc.table(wr);
}

/// Closed loops: each optimizer's best point next to the reference points, with every metric,
/// and the figures of the best point against the first reference point.
void closed_loop_tables(Document& doc, const json& p, const Figures& figures, const fs::path& stage) {
  const std::string pl = p.at("label").get<std::string>();
  const auto& refs = p.at("optimizers").front().at("best_run").at("closed_loop").at("references");
  auto g = report_table(pl + ": best point of each optimizer next to the reference points", {"variable"});
  auto m = report_table(pl + ": closed-loop metrics of those points", {"metric"});
  for (const auto& [name, r] : refs.items()) g.add_column(name), m.add_column(name);
  for (const auto& o : p.at("optimizers")) g.add_column(o.at("label")), m.add_column(o.at("label"));
  const auto& first = p.at("optimizers").front().at("best_run").at("closed_loop").at("best");
  auto of = [](const json& o) -> const json& { return o.at("best_run").at("closed_loop").at("best"); };
  for (const auto& [key, unused] : first.at("variables").items()) {
    std::vector<std::string> row{key};
    for (const auto& [name, r] : refs.items()) row.push_back(cell(r.at("variables").at(key), 5));
    for (const auto& o : p.at("optimizers")) row.push_back(cell(of(o).at("variables").at(key), 5));
    g.add_row(row);
  }
  {
    std::vector<std::string> row{"status"};
    for (const auto& [name, r] : refs.items()) row.push_back(r.at("status"));
    for (const auto& o : p.at("optimizers")) row.push_back(of(o).at("status"));
    m.add_row(row);
  }
  for (const auto& [key, unused] : first.at("metrics").items()) {
    std::vector<std::string> row{key};
    for (const auto& [name, r] : refs.items()) row.push_back(cell(r.at("metrics").at(key), 5));
    for (const auto& o : p.at("optimizers")) row.push_back(cell(of(o).at("metrics").at(key), 5));
    m.add_row(row);
  }
  doc.table(g);
  doc.table(m);
  for (const auto& [name, png] : figures)
    doc.figure(png, pl + ": best point vs the first reference point (" + name + ")",
               std::filesystem::relative(png, stage));
}

/// The decision view: per optimizer, the front point meeting the picks with the least of the
/// rest, its objectives and how many runs reach the picks; the points simulated again.
void decision_section(Document& doc, const json& p, const PointsView& view, const fs::path& stage) {
  const std::string pl = p.at("label").get<std::string>();
  const std::string pick = p.at("decision").at("pick").get<std::string>();
  const std::string least = p.at("decision").at("least").get<std::string>();
  doc.heading(2, pl + ": decision view");
  doc.paragraph("Among every run's feasible front points, the one that meets " + (pick.empty() ? std::string("no requirement") : pick) +
                " with the least " + least + " (`pick` and `least` of the suite's problem; docs/multiobjective.md).");
  std::vector<std::string> head{"optimizer", "runs meeting the picks", "seed"};
  for (const auto& n : p.at("objectives")) head.push_back(n.get<std::string>());
  auto t = report_table(pl + ": the decision point of each optimizer", head);
  for (const auto& o : p.at("optimizers")) {
    const auto& d = o.at("decision");
    std::vector<std::string> row{o.at("label"), std::to_string(d.at("runs_meeting").get<std::size_t>()) + " of " +
                                                    std::to_string(d.at("runs").get<std::size_t>())};
    if (d.at("point").is_null()) {
      row.push_back("—");
      for (std::size_t k = 0; k < p.at("objectives").size(); ++k) row.push_back("—");
    } else {
      row.push_back(std::to_string(d.at("point").at("seed").get<std::uint64_t>()));
      for (const auto& v : d.at("point").at("f")) row.push_back(cell(v, 5));
    }
    t.add_row(row);
  }
  doc.table(t);
    if (!view.reports.empty()) {
    std::vector<std::string> mh{"metric"};
    mh.insert(mh.end(), view.labels.begin(), view.labels.end());
    auto m = report_table(pl + ": closed-loop metrics of the decision points and the first reference point", mh);
    std::vector<std::string> status{"status"};
    for (const auto& r : view.reports) status.push_back(r.status);
    m.add_row(status);
    for (std::size_t k = 0; k < view.reports.front().metrics.size(); ++k) {
      std::vector<std::string> row{view.reports.front().metrics[k].name};
      for (const auto& r : view.reports) row.push_back(cell(json_number(r.metrics[k].value), 5));
      m.add_row(row);
    }
    doc.table(m);
  }
  for (const auto& [name, png] : view.figures)
    doc.figure(png, pl + ": decision points vs the first reference point (" + name + ")", std::filesystem::relative(png, stage));
}

/// The ranking over problems (or over seeds).
void ranking_section(Document& doc, const json& report, const fs::path& stage) {
  const auto& rk = report.at("ranking");
  const bool by_seeds = rk.value("block_kind", "problems") == "seeds";
  if (rk.contains("mean_ranks")) {
    doc.heading(2, by_seeds ? "Ranking over the seeds" : "Over problems");
    if (by_seeds)
      doc.paragraph("One problem with paired seeds: each seed is a block (a repeated measurement of every optimizer), "
                    "ranked by final value; " + std::to_string(rk.at("blocks").size()) + " blocks.");
    auto t = report_table(by_seeds ? "mean ranks of the final values over the seeds" : "mean ranks of the median final values",
            {"optimizer", "mean rank"});
    for (std::size_t k = 0; k < rk.at("optimizers").size(); ++k) t.add_row({rk.at("optimizers")[k], cell(rk.at("mean_ranks")[k], 3)});
    doc.table(t);
    if (rk.contains("friedman")) {
      doc.paragraph("Friedman chi2 = " + cell(rk.at("friedman").at("chi2")) + ", p = " + cell(rk.at("friedman").at("p")) +
                    "; Iman-Davenport F = " + cell(rk.at("friedman").at("iman_davenport_f")) + ", p = " +
                    cell(rk.at("friedman").at("p_f")) + "; Nemenyi CD = " + cell(rk.at("cd")) + ".");
      doc.figure(stage / "ranking_cd.png", "mean ranks and the critical difference", "ranking_cd.png");
    }
  }
  if (rk.contains("friedman_absent"))
    doc.paragraph("No Friedman test over " + std::string(by_seeds ? "seeds" : "problems") + ": " +
                  rk.at("friedman_absent").get<std::string>() + ".");
}

/// "(a/b)" of a count and its total.
std::string of(const json& a, const json& b) { return "(" + cell(a) + "/" + cell(b) + ")"; }

/// The comparison with COCO's reference algorithms (analysis/coco_compare.hpp): per suite and
/// dimension the ECDF figure, the ratio table of the function groups and the ERT table of the
/// functions, as cocopp's pptables show them.
void coco_section(Document& doc, const json& coco, const fs::path& stage) {
  for (const auto& s : coco.at("suites")) {
    const std::string suite = s.at("suite").get<std::string>(), ref = s.at("reference").get<std::string>();
    doc.heading(2, "Against the field: " + suite + " and COCO's " + ref);
    doc.paragraph("ERT (evaluations over all runs until the target, divided by the successes; COCO's aRT) of every optimizer "
                  "over the instances and seeds of each function, next to COCO's reference algorithm '" + ref +
                  "' (per function and target the best ERT of that year's algorithms; cocopp's refalgs). Targets on " +
                  (suite == "bbob" ? std::string("f - f_opt") : std::string("the hypervolume indicator's difference to COCO's reference")) +
                  ". A ratio below 1 is better than the reference; '—': not reached within the budget.");
    std::vector<std::string> theader;
    for (const auto& t : s.at("table_targets")) theader.push_back("1e" + std::to_string(static_cast<int>(std::lround(std::log10(t.get<double>())))));
    for (const auto& d : s.at("dimensions")) {
      const std::string dim = cell(d.at("dimension"));
      const std::string png = "coco_" + suite + "_d" + dim + "_ecdf.png";
      doc.heading(3, suite + ", " + dim + "-D");
      doc.figure(stage / png, suite + " " + dim + "-D: runtime ECDFs per function group (" + cell(s.at("ecdf_targets")) + " targets; black: " + ref + ")", png);
      std::vector<std::string> h{"group", "optimizer"};
      h.insert(h.end(), theader.begin(), theader.end());
      auto g = report_table("geometric mean of ERT / ERT(" + ref + ") over the functions both solve (in brackets: functions the optimizer solves / the group's)", h);
      for (const auto& grp : d.at("groups"))
        for (const auto& r : grp.at("ratios")) {
          std::vector<std::string> row{grp.at("name").get<std::string>(), r.at("label").get<std::string>()};
          for (std::size_t i = 0; i < theader.size(); ++i)
            row.push_back(cell(r.at("geomean")[i], 3) + " " + of(r.at("solved")[i], grp.at("functions").size()));
          g.add_row(row);
        }
      doc.table(g);
      std::vector<std::string> fh{"function", "algorithm"};
      fh.insert(fh.end(), theader.begin(), theader.end());
      fh.push_back("successes at " + theader.back());
      auto t = report_table("ERT of " + ref + " per target, and each optimizer's ERT / ERT(" + ref + ")", fh);
      for (const auto& f : d.at("functions")) {
        const std::string fname = "f" + cell(f.at("function"));
        const auto& rf = f.at("reference");
        if (rf.at("available").get<bool>()) {
          std::vector<std::string> row{fname, ref + " (ERT)"};
          for (const auto& e : rf.at("ert")) row.push_back(cell(e, 3));
          row.push_back(cell(rf.at("successes").back()) + "/" + cell(rf.at("trials").back()));
          t.add_row(row);
        }
        for (const auto& o : f.at("optimizers")) {
          std::vector<std::string> row{fname, o.at("label").get<std::string>()};
          for (std::size_t i = 0; i < theader.size(); ++i)
            row.push_back(rf.at("available").get<bool>() || o.at("ert")[i].is_null() ? cell(o.at("ratio")[i], 3) : "ERT " + cell(o.at("ert")[i], 3));
          row.push_back(cell(o.at("successes").back()) + "/" + cell(o.at("runs")));
          t.add_row(row);
        }
      }
      doc.table(t);
    }
  }
}

}  // namespace

Document report_document(const json& report, const ReportSummary& summary, const fs::path& stage,
                         const std::vector<ProblemViews>& views) {
  const std::size_t skipped = summary.declared - summary.complete;
  Document doc;
  doc.heading(1, "Suite " + summary.suite_name);
  doc.paragraph(std::to_string(summary.complete) + " of the suite's " + std::to_string(summary.declared) + " runs complete" +
                (skipped ? " (" + std::to_string(skipped) + " missing or incomplete: this report covers the complete ones only; "
                           "continue the suite with 'gaintune run --resume')"
                         : std::string()) +
                ". Every number below is in report.json. Tests are two-sided at alpha = " + cell(report.at("alpha")) +
                ", Holm-corrected within each problem; P(row better) is 1 - A12 of the costs.");
  const auto& problems = report.at("problems");
  if (report.contains("coco")) coco_section(doc, report.at("coco"), stage);
  const auto brief = std::count_if(problems.begin(), problems.end(), [](const json& p) { return !p.value("figures", true); });
  if (brief)
    doc.paragraph(std::to_string(brief) + " problems on COCO's functions have no section of their own: the suite has more than " +
                  std::to_string(kMaxCocoSections) + " of them, and the comparison above summarises them (their numbers are in report.json).");
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    if (!p.value("figures", true)) continue;
    problem_heading(doc, p, i, stage);
    final_tables(doc, p);
    if (p.contains("objectives")) front_tables(doc, p);
    test_tables(doc, p);
    if (p.at("optimizers").front().at("best_run").contains("closed_loop")) closed_loop_tables(doc, p, views.at(i).closed_loop, stage);
  }
  for (std::size_t i = 0; i < problems.size(); ++i)
    if (problems[i].contains("decision")) decision_section(doc, problems[i], views.at(i).decision, stage);
  ranking_section(doc, report, stage);
  return doc;
}

}  // namespace gaintune::analysis
