// A suite's report (`gaintune report DIR`, Python's gaintune.report) from its result files alone (it can run on another
// machine): report.json (every number), report.md and a self-contained report.html (images
// embedded), figures drawn by analysis/plot_report.py and, for problems with a point report
// (closed loops), the best point next to the reference point by analysis/plot_series.py.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "analysis/document.hpp"
#include "analysis/report.hpp"
#include "analysis/table.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/json_number.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "suites/report.hpp"
#include "suites/suite.hpp"
#include "suites/point_report_io.hpp"

namespace gaintune::suites {
namespace {

using nlohmann::json;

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
analysis::Table report_table(const std::string& caption, std::vector<std::string> header) {
  analysis::Table t(std::move(header));
  t.set_caption(caption);
  return t;
}

/// The suite as its output directory declares it (DIR/suite.toml, read by the suite module
/// without loading plugins or building anything), the report's settings from it, and the runs:
/// exactly the declared ones, each checked to be the run its folder is declared to hold.
struct DeclaredSuite {
  Suite suite;
  analysis::ReportConfig config;
  std::vector<analysis::RunRecord> runs;
  std::size_t declared = 0;
};

DeclaredSuite read_declared(const std::filesystem::path& dir) {
  DeclaredSuite d;
  const SuiteOutput output = read_suite_output(dir, "report");
  d.suite = output.suite;
  auto& cfg = d.config;
  cfg.suite_name = d.suite.name;
  cfg.paired = d.suite.paired;
  cfg.target_values = d.suite.targets.values;
  cfg.target_count = d.suite.targets.count;
  for (const auto& o : d.suite.optimizers) cfg.optimizer_order.push_back(o.label);
  for (const auto& p : d.suite.problems)
    if (!p.pick.empty() || !p.least.empty()) cfg.decisions[p.label] = {p.pick, p.least};
  d.declared = output.declared.size();
  for (std::size_t i = 0; i < output.complete.size(); ++i)
    d.runs.push_back(analysis::run_record(output.stored[i].decoded.run, output.stored[i].decoded.extra, dir / output.complete[i]->dir));
  if (d.runs.empty())
    throw InputError("report: " + quote_path(dir.string()) + ": none of the suite's " + std::to_string(d.declared) +
                     " runs is complete (run it, or continue it with --resume)");
  return d;
}

/// For a problem with a point report: the overall best run's point and the first reference
/// point, simulated again and drawn by the problem's own figure list.
std::vector<std::pair<std::string, std::filesystem::path>> closed_loop_figures(const json& problem, std::size_t index,
                                                                                const std::filesystem::path& out) {
  const auto built = ProblemRegistry::global().make(problem.at("spec").get<std::string>());
  const PointReporter* reporter = built->reporter();
  if (!reporter) return {};
  const json* best = nullptr;
  for (const auto& o : problem.at("optimizers"))
    if (!o.at("best_run").at("best_f").is_null() &&
        (!best || o.at("best_run").at("best_f").get<double>() < best->at("best_run").at("best_f").get<double>()))
      best = &o;
  if (!best) return {};
  std::vector<PointReport> reps{reporter->report(best->at("best_run").at("best_x").get<std::vector<double>>(), 10)};
  std::vector<std::string> labels{best->at("label").get<std::string>()};
  const auto refs = built->reference_points();
  if (!refs.empty()) {
    reps.push_back(reporter->report(refs.front().x, 10));
    labels.push_back(refs.front().name);
  }
  std::vector<const PointReport*> ptrs;
  for (const auto& r : reps) ptrs.push_back(&r);
  return draw_figures(out / ("closed_loop_p" + std::to_string(index)), labels, ptrs, "--out");
}

/// The decision view's points simulated again: the point of every optimizer that meets the
/// problem's picks with the least of `least` (report.json optimizers[].decision) and the first
/// reference point, their metrics, and their figures from the problem's own figure list.
struct DecisionView {
  std::vector<std::string> labels;
  std::vector<PointReport> reports;
  std::vector<std::pair<std::string, std::filesystem::path>> figures;
};
DecisionView decision_view(const json& problem, std::size_t index, const std::filesystem::path& out) {
  DecisionView v;
  const auto built = ProblemRegistry::global().make(problem.at("spec").get<std::string>());
  const PointReporter* reporter = built->reporter();
  if (!reporter) return v;
  for (const auto& o : problem.at("optimizers"))
    if (o.contains("decision") && !o.at("decision").at("point").is_null()) {
      v.reports.push_back(reporter->report(o.at("decision").at("point").at("x").get<std::vector<double>>(), 10));
      v.labels.push_back(o.at("label").get<std::string>());
    }
  if (v.reports.empty()) return v;
  const auto refs = built->reference_points();
  if (!refs.empty()) {
    v.reports.push_back(reporter->report(refs.front().x, 10));
    v.labels.push_back(refs.front().name);
  }
  std::vector<const PointReport*> ptrs;
  for (const auto& r : v.reports) ptrs.push_back(&r);
  v.figures = draw_figures(out / ("decision_p" + std::to_string(index)), v.labels, ptrs, "--out");
  return v;
}

}  // namespace

int run_report(const std::string& dir_text, const std::string& out_text, const std::string& ioh, bool quiet,
               std::ostream& out) {
  const auto dir = std::filesystem::absolute(dir_text);
  check_real_directory(dir, "report");
  DeclaredSuite declared = read_declared(dir);
  auto& cfg = declared.config;
  const auto& runs = declared.runs;
  const std::size_t skipped = declared.declared - runs.size();
  const auto report_dir = out_text.empty() ? dir / "report" : std::filesystem::absolute(out_text);
  ensure_directory(report_dir, "--out");
  if (!quiet)
    std::fprintf(stderr, "report: %zu of %zu declared runs complete, statistics...\n", runs.size(), declared.declared);
  // The target rule's baseline: the problem's first reference point, evaluated once (within
  // the default resource limits: the registry refuses a spec whose problem would not fit).
  cfg.baseline = [](const std::string& spec) -> std::optional<std::pair<std::string, double>> {
    const auto problem = ProblemRegistry::global().make(spec);
    const auto refs = problem->reference_points();
    if (refs.empty()) return std::nullopt;
    const double f = problem->evaluate(refs.front().x);
    if (!std::isfinite(f)) return std::nullopt;
    return std::make_pair(refs.front().name, f);
  };
  json report = analysis::compute_report(runs, cfg);
  report["declared_runs"] = declared.declared;
  report["incomplete_runs_skipped"] = skipped;
  // Every file the report writes, checked before any work: a symlink, FIFO or directory in a
  // file's place is refused and nothing is written.
  std::vector<std::string> names{"report.json", "report.md", "report.html", "ranking_cd.png"};
  for (std::size_t i = 0; i < report.at("problems").size(); ++i)
    for (const char* f : {"_convergence.png", "_ecdf.png", "_final.png", "_attainment.png", "_eafdiff.png", "_parallel.png"})
      names.push_back("p" + std::to_string(i) + f);
  for (const auto& n : names) check_output_file(report_dir / n, "--out");
  if (!ioh.empty()) ensure_directory(std::filesystem::absolute(ioh), "--ioh");
  remove_stale_staging(report_dir);
  // The report is built in a private staging directory and installed file by file at the end
  // (util/files.hpp, install_staged): the plot scripts never write into report_dir.
  const auto stage = make_staging_directory(report_dir, "--out");
  struct Cleanup {
    std::filesystem::path p;
    ~Cleanup() {
      std::error_code ec;
      if (!p.empty()) std::filesystem::remove_all(p, ec);
    }
  } cleanup{stage};
  const auto report_json = stage / "report.json";
  write_file_atomic(report_json, report.dump(1) + "\n", "--out");
  if (!quiet) std::fprintf(stderr, "report: figures...\n");
  run_python({analysis_dir() + "/plot_report.py", report_json.string(), stage.string()});

  analysis::Document doc;
  doc.heading(1, "Suite " + cfg.suite_name);
  doc.paragraph(std::to_string(runs.size()) + " of the suite's " + std::to_string(declared.declared) + " runs complete" +
                (skipped ? " (" + std::to_string(skipped) + " missing or incomplete: this report covers the complete ones only; "
                           "continue the suite with 'gaintune run --resume')"
                         : std::string()) +
                ". Every number below is in report.json. Tests are two-sided at alpha = " + cell(report.at("alpha")) +
                ", Holm-corrected within each problem; P(row better) is 1 - A12 of the costs.");
  const auto& problems = report.at("problems");
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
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
    auto pw = report_table(pl + ": pairwise tests of the final values", {"a", "b", "test", "p", "p (Holm)", "P(a better)", "effect"});
    for (const auto& pr : p.at("pairwise")) {
      std::vector<analysis::CellMark> marks(7);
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
    // Closed loops: each optimizer's best point next to the reference points, with every metric.
    if (p.at("optimizers").front().at("best_run").contains("closed_loop")) {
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
      for (const auto& [name, png] : closed_loop_figures(p, i, stage))
        doc.figure(png, pl + ": best point vs the first reference point (" + name + ")",
                   std::filesystem::relative(png, stage));
    }
  }
  // The decision view: per optimizer, the front point meeting the picks with the least of the
  // rest, its objectives and how many runs reach the picks; the points simulated again.
  for (std::size_t i = 0; i < report.at("problems").size(); ++i) {
    const auto& p = report.at("problems")[i];
    if (!p.contains("decision")) continue;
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
    const DecisionView view = decision_view(p, i, stage);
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
  write_file_atomic(stage / "report.md", doc.markdown(), "--out");
  write_file_atomic(stage / "report.html", doc.html("gaintune report: " + cfg.suite_name), "--out");
  install_staged(stage, report_dir, "--out");
  cleanup.p.clear();
  if (!ioh.empty()) {
    analysis::write_ioh(runs, std::filesystem::absolute(ioh));
    out << "IOHprofiler data: " << std::filesystem::absolute(ioh).string() << " (" << runs.size() << " runs)\n";
  }
  out << "report: " << (report_dir / "report.html").string() << " (" << doc.figures() << " figures, " << doc.tables()
      << " tables; numbers in report.json, text in report.md)\n";
  return 0;
}

}  // namespace gaintune::suites
