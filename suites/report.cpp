// A suite's report (`gaintune report DIR`, Python's gaintune.report) from its result files alone (it can run on another
// machine): report.json (every number), report.md and a self-contained report.html (images
// embedded), figures drawn by analysis/plot_report.py and, for problems with a point report
// (closed loops), the best point next to the reference point by analysis/plot_series.py.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "analysis/coco.hpp"
#include "analysis/report_document.hpp"
#include "analysis/report.hpp"
#include "analysis/table.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/json_number.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "gaintune_version.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/bbob_biobj.hpp"
#include "resultstore/run_files.hpp"
#include "suites/report.hpp"
#include "suites/suite.hpp"
#include "suites/inputs.hpp"
#include "suites/plugins.hpp"
#include "suites/point_report_io.hpp"

namespace gaintune::suites {
namespace {

using nlohmann::json;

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
    d.runs.push_back(suite_run_record(output.stored[i].decoded, dir / output.complete[i]->dir));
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
analysis::PointsView decision_view(const json& problem, std::size_t index, const std::filesystem::path& out) {
  analysis::PointsView v;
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

namespace {
/// A bbob-biobj run in COCO's terms, from its problem and recorded evaluations.
analysis::CocoBiobjRun biobj_run(const bbob::BiobjFunction& b, std::uint64_t seed, results::RecordedEvaluations e) {
  const auto [f1, f2] = bbob::biobj_functions(b.function());
  analysis::CocoBiobjRun c;
  c.function = b.function();
  c.instance = b.instance();
  c.first = f1;
  c.second = f2;
  c.first_instance = b.first().instance();
  c.second_instance = b.second().instance();
  c.dimension = b.dimension();
  for (std::size_t k = 0; k < 2; ++k) {
    c.ideal[k] = b.ideal()[k];
    c.nadir[k] = b.nadir()[k];
  }
  c.reference_hv = b.reference_hypervolume().value_or(1.0);
  c.seed = seed;
  c.y = std::move(e.f);
  c.x = std::move(e.x);
  return c;
}

/// The problem of a run on COCO's functions, and which of its two suites it is (both null for
/// other problems; no problem is built for them).
struct CocoFunction {
  std::unique_ptr<Problem> problem;
  const bbob::BbobFunction* bbob = nullptr;
  const bbob::BiobjFunction* biobj = nullptr;
};
CocoFunction coco_function(const std::string& spec) {
  CocoFunction c;
  const std::string family = split_problem_spec(spec).family;
  if (family != "bbob" && family != "bbob-biobj") return c;
  c.problem = ProblemRegistry::global().make(spec);
  c.bbob = dynamic_cast<const bbob::BbobFunction*>(c.problem.get());
  c.biobj = dynamic_cast<const bbob::BiobjFunction*>(c.problem.get());
  return c;
}

/// A run's identity in COCO's suites, from its problem (none for other problems).
void set_coco(analysis::RunRecord& r) {
  const CocoFunction c = coco_function(r.problem_spec);
  if (c.bbob) r.coco = analysis::CocoProblem{"bbob", c.bbob->function(), c.bbob->dimension(), c.bbob->instance()};
  if (c.biobj) {
    const auto [f1, f2] = bbob::biobj_functions(c.biobj->function());
    r.coco = analysis::CocoProblem{"bbob-biobj", c.biobj->function(), c.biobj->dimension(), c.biobj->instance(), f1, f2};
  }
}
}  // namespace

analysis::RunRecord suite_run_record(const results::StoredResult& result, const std::filesystem::path& dir) {
  if (!result.extras.suite)
    throw InputError("report: " + quote_path((dir / "result.json").string()) + ": not a suite run's result file (no suite block)");
  // A problem from a plugin is built again for the closed-loop figures; an optimizer is not.
  ensure_problem_plugins(result.extras.plugins, "report: " + quote_path((dir / "result.json").string()));
  ensure_inputs(result.extras.inputs, "report: " + quote_path((dir / "result.json").string()));
  const auto& s = *result.extras.suite;
  std::optional<double> f_minus_fopt = result.extras.f_minus_fopt;  // null (a run with no finite f): none
  if (f_minus_fopt && std::isnan(*f_minus_fopt)) f_minus_fopt.reset();
  analysis::RunRecord r = analysis::run_record(result.run, {s.problem, s.optimizer, s.budget, s.seed, f_minus_fopt, result.closed_loop()}, dir);
  set_coco(r);
  return r;
}

namespace {

/// The suite's runs on COCO's functions in COCO's terms, by optimizer label.
struct CocoData {
  std::map<std::string, std::vector<analysis::CocoRun>> bbob;
  std::map<std::string, std::vector<analysis::CocoBiobjRun>> biobj;
};

/// coco_runs' recorded evaluations of one run, checked against its evaluations.
results::RecordedEvaluations coco_evaluations(const analysis::RunRecord& r, std::size_t objectives) {
  results::RecordedEvaluations e = results::read_evaluations(r.dir, "--coco: run");
  if (e.objectives != objectives || e.f.size() != r.trace.evaluations * objectives)
    throw InputError("--coco: run " + quote_path(r.dir.string()) + ": " + std::to_string(e.f.size() / std::max<std::size_t>(e.objectives, 1)) +
                     " recorded evaluations of " + std::to_string(r.trace.evaluations) + " (residual evaluations are not recorded: leave out +ceres)");
  return e;
}

/// The suite's runs on bbob and bbob-biobj problems in COCO's terms: checked (recorded
/// evaluations, COCO's reference hypervolume) before the report writes anything. Each
/// bbob-biobj run also gets COCO's indicator after every evaluation (its coco_trace), from the
/// evaluations read here once.
CocoData coco_runs(std::vector<analysis::RunRecord>& runs) {
  CocoData out;
  for (auto& r : runs) {
    const CocoFunction c = coco_function(r.problem_spec);
    if (c.bbob) {
      auto e = coco_evaluations(r, 1);
      out.bbob[r.optimizer_label].push_back({c.bbob->function(), c.bbob->instance(), c.bbob->dimension(), c.bbob->best_value(), r.seed, e.f, e.x});
    } else if (c.biobj) {
      if (!c.biobj->reference_hypervolume())
        throw InputError("--coco: run " + quote_path(r.dir.string()) + ": COCO has no reference hypervolume for bbob-biobj instance " +
                         std::to_string(c.biobj->instance()) + " (allowed: instances 1-10; docs/bbob.md)");
      analysis::CocoBiobjRun run = biobj_run(*c.biobj, r.seed, coco_evaluations(r, 2));
      r.coco_trace = analysis::coco_biobj_indicator_trace(run);
      out.biobj[r.optimizer_label].push_back(std::move(run));
    }
  }
  if (out.bbob.empty() && out.biobj.empty())
    throw InputError("--coco: the suite has no run on a bbob or bbob-biobj problem (allowed: suites of bbob:f=F,dim=D,instance=I and "
                     "bbob-biobj:f=F,dim=D,instance=I problems; docs/bbob.md)");
  return out;
}

/// Without --coco: COCO's indicator after every evaluation for each bbob-biobj run that recorded
/// its evaluations and has COCO's reference hypervolume (the report's COCO comparison reads its
/// runtimes from it; docs/bbob.md, "Against the field").
void attach_biobj_traces(std::vector<analysis::RunRecord>& runs) {
  for (auto& r : runs) {
    if (!r.coco || r.coco->suite != "bbob-biobj") continue;
    const CocoFunction c = coco_function(r.problem_spec);
    std::error_code ec;
    if (!c.biobj || !c.biobj->reference_hypervolume() || !std::filesystem::exists(r.dir / results::kEvaluationsFile, ec)) continue;
    auto e = results::read_evaluations(r.dir, "report: run");
    if (e.objectives == 2) r.coco_trace = analysis::coco_biobj_indicator_trace(biobj_run(*c.biobj, r.seed, std::move(e)));
  }
}

/// The COCO folders of coco_runs' runs under `coco`: one per optimizer label and suite (a label
/// with runs on both suites: LABEL for bbob, LABEL-biobj for bbob-biobj).
void write_coco(const CocoData& coco_data, const std::vector<analysis::RunRecord>& runs, const std::string& coco, std::ostream& out) {
  const auto folder = std::filesystem::absolute(coco).lexically_normal();
  ensure_directory(folder, "--coco");
  auto spec_of = [&](const std::string& label) {
    for (const auto& r : runs)
      if (r.optimizer_label == label) return r.optimizer_spec;
    return std::string();
  };
  const std::string version = std::string("gaintune-") + GAINTUNE_VERSION;
  for (const auto& [label, rs] : coco_data.bbob) analysis::write_coco_bbob(rs, label, "gaintune " + spec_of(label), version, folder / label);
  for (const auto& [label, rs] : coco_data.biobj)
    analysis::write_coco_biobj(rs, label, "gaintune " + spec_of(label), version, folder / (coco_data.bbob.count(label) ? label + "-biobj" : label));
  out << "COCO data (bbob-new2 and bbob-biobj, for cocopp): " << folder.string() << " (" << coco_data.bbob.size() + coco_data.biobj.size()
      << " algorithm folders)\n";
}

}  // namespace

int run_report(const std::string& dir_text, const std::string& out_text, const std::string& ioh, bool quiet,
               std::ostream& out, const std::string& coco, bool coco_only) {
  const auto dir = std::filesystem::absolute(dir_text).lexically_normal();
  check_real_directory(dir, "report");
  DeclaredSuite declared = read_declared(dir);
  auto& cfg = declared.config;
  const std::size_t skipped = declared.declared - declared.runs.size();
  const auto report_dir = out_text.empty() ? dir / "report" : std::filesystem::absolute(out_text).lexically_normal();
  // --coco's runs checked before anything is written (and their evaluations read once).
  const CocoData coco_data = coco.empty() ? CocoData{} : coco_runs(declared.runs);
  const auto& runs = declared.runs;
  if (coco_only) {
    write_coco(coco_data, runs, coco, out);
    return 0;
  }
  if (coco.empty()) attach_biobj_traces(declared.runs);
  ensure_directory(report_dir, "--out");
  if (!quiet)
    std::fprintf(stderr, "report: %zu of %zu declared runs complete, statistics...\n", runs.size(), declared.declared);
  // The target rule's baseline: the problem's first reference point, evaluated once (within
  // the default resource limits: the registry refuses a spec whose problem would not fit).
  cfg.baseline = [](const std::string& spec) -> std::optional<std::pair<std::string, double>> {
    const auto problem = ProblemRegistry::global().make(spec);
    const auto refs = problem->reference_points();
    if (refs.empty()) return std::nullopt;
    // A reference point that violates the problem's constraints (PID's rules above ms_max) is
    // no baseline: its value may lie below every feasible one.
    std::vector<double> c(problem->constraint_count());
    const double f = problem->evaluate_constrained(refs.front().x, c);
    if (!std::isfinite(f) || problem->violation(c) > 0.0) return std::nullopt;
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
  if (report.contains("coco"))
    for (const auto& s : report.at("coco").at("suites"))
      for (const auto& d : s.at("dimensions"))
        names.push_back("coco_" + s.at("suite").get<std::string>() + "_d" + std::to_string(d.at("dimension").get<std::size_t>()) + "_ecdf.png");
  for (const auto& n : names) check_output_file(report_dir / n, "--out");
  if (!ioh.empty()) ensure_directory(std::filesystem::absolute(ioh).lexically_normal(), "--ioh");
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

  // The points simulated again for the document, then the document itself.
  const auto& problems = report.at("problems");
  std::vector<analysis::ProblemViews> views(problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i)
    if (problems[i].at("optimizers").front().at("best_run").contains("closed_loop"))
      views[i].closed_loop = closed_loop_figures(problems[i], i, stage);
  for (std::size_t i = 0; i < problems.size(); ++i)
    if (problems[i].contains("decision")) views[i].decision = decision_view(problems[i], i, stage);
  const analysis::Document doc = analysis::report_document(report, {cfg.suite_name, runs.size(), declared.declared}, stage, views);
  write_file_atomic(stage / "report.md", doc.markdown(), "--out");
  write_file_atomic(stage / "report.html", doc.html("gaintune report: " + cfg.suite_name), "--out");
  install_staged(stage, report_dir, "--out");
  cleanup.p.clear();
  if (!ioh.empty()) {
    analysis::write_ioh(runs, std::filesystem::absolute(ioh).lexically_normal());
    out << "IOHprofiler data: " << std::filesystem::absolute(ioh).lexically_normal().string() << " (" << runs.size() << " runs)\n";
  }
  if (!coco.empty()) write_coco(coco_data, runs, coco, out);
  out << "report: " << (report_dir / "report.html").string() << " (" << doc.figures() << " figures, " << doc.tables()
      << " tables; numbers in report.json, text in report.md)\n";
  return 0;
}

}  // namespace gaintune::suites
