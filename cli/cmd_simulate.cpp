// `gaintune simulate`: one point of a closed-loop problem — its metrics, its time series and
// figures — or, with --points, many points at once (one JSON line each, in parallel). Works for
// every problem that offers a point report (core/point_report.hpp).
#include <algorithm>
#include <filesystem>
#include <limits>
#include <omp.h>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/json.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "cli/cli.hpp"
#include "suites/point_report_io.hpp"
#include "suites/points.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::cli {
namespace {

struct SimulateArgs {
  std::string problem = "pvtol";
  std::vector<std::string> point;
  std::string reference;
  std::string out, series, figures;
  std::string points;  // JSON file: an array of objects {variable: value}
  std::uint64_t every = 1;
  std::uint64_t threads = 0;
  bool json = false;
  // The decision view (docs/multiobjective.md): a front run's point that meets --pick with the
  // least of --least.
  std::string front, pick, least;
  std::string run;  // a run's folder or result.json: its best point
  bool problem_given = false;
};

int run_simulate(const SimulateArgs& a, std::ostream& out) {
  FrontPick front{{}, a.problem, ""};
  if (!a.front.empty() && !a.run.empty()) throw InputError("--run, --front: give one run");
  if (!a.front.empty() || !a.run.empty()) {
    const std::string flag = a.front.empty() ? "--run " + quote_path(a.run) : "--front " + quote_path(a.front);
    if (a.problem_given || !a.point.empty() || !a.reference.empty() || !a.points.empty())
      throw InputError(flag + ": the problem and the point come from the run (leave out --problem, --point, --reference, --points)");
    if (!a.run.empty() && (!a.pick.empty() || !a.least.empty())) throw InputError("--pick, --least: with --front, not --run");
    front = a.run.empty() ? pick_from_front(a.front, a.pick, a.least) : best_of_run(a.run);
  } else if (!a.pick.empty() || !a.least.empty()) {
    throw InputError("--pick, --least: need --front RUN_DIR (a front run)");
  }
  const std::string& spec = front.spec;
  const std::string& chosen = front.description;
  const auto problem = ProblemRegistry::global().make(spec);
  const PointReporter* reporter = problem->reporter();
  if (!reporter) {  // a benchmark function: its value at the point
    if (!a.points.empty() || !a.out.empty() || !a.figures.empty() || !a.series.empty())
      throw InputError("--problem: " + quote_text(problem->name()) + " has no time series or figures (--points, --out, --series, --figures "
                       "need a closed loop, e.g. pvtol, pid, lti); its value is printed without them");
    const std::vector<double> x = a.front.empty() && a.run.empty() ? assign_point(*problem, reference_point(*problem, a.reference), a.point) : front.x;
    print_point_value(*problem, x, front.description, a.json, out);
    return 0;
  }
  if (!a.points.empty()) {
    if (!a.point.empty() || !a.out.empty() || !a.figures.empty())
      throw InputError("--points: cannot be combined with --point, --out or --figures (allowed with it: --reference, --series, --every, --threads)");
    const auto points = points_from_file(*problem, a.points, reference_point(*problem, a.reference));
    report_points(*problem, *reporter, points, a.every, a.series, resolve_threads(a.threads), out);
    return 0;
  }
  const std::vector<double> x = a.front.empty() && a.run.empty() ? assign_point(*problem, reference_point(*problem, a.reference), a.point) : front.x;
  if (!a.out.empty()) {  // before the run: a refused target fails fast
    ensure_directory(std::filesystem::absolute(a.out).parent_path(), "--out");
    check_output_file(a.out, "--out");
  }
  const bool with_series = !a.out.empty() || !a.figures.empty();
  const PointReport rep = reporter->report(x, a.every, with_series);
  const TimeSeries* series = nullptr;
  if (!a.out.empty()) {
    series = a.series.empty() ? (rep.series.empty() ? nullptr : &rep.series.front()) : rep.find_series(a.series);
    if (!series)
      throw InputError("--series: " + quote_text(a.series) + " is not a series of this problem (allowed: " +
                       (rep.series_names.empty() ? std::string("none") : join(rep.series_names)) + ")");
    write_file_atomic(a.out, [&](std::ostream& os) { series->write_csv(os); }, "--out");
  }
  std::vector<std::pair<std::string, std::filesystem::path>> figures;
  if (!a.figures.empty()) figures = draw_figures(std::filesystem::absolute(a.figures), {"point"}, {&rep}, "--figures");

  if (a.json) {
    nlohmann::json j = results::point_record_json(point_record(*problem, x, rep));
    j["problem"] = problem->spec();
    out << j.dump() << "\n";
    return 0;
  }
  if (!chosen.empty()) out << chosen << "\n";
  out << "problem " << problem->spec() << "\n" << variables_table(*problem, {"value"}, {x}).text() << "\n";
  out << metrics_table({"value"}, {&rep}).text();
  if (series) out << "time series: " << a.out << " (" << series->rows() << " samples)\n";
  for (const auto& [name, path] : figures) out << "figure: " << path.string() << "\n";
  return 0;
}

}  // namespace

Action add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Simulate one point of a closed-loop problem; print its metrics, write its time series and figures");
  auto* problem_opt =
      cmd->add_option("--problem", args->problem, "NAME[:key=value,...], e.g. pvtol:controller=smc,trajectory=circle (see 'gaintune list --problem NAME')")
          ->capture_default_str();
  cmd->add_option("--point", args->point, "Variable values name=value (the rest from the reference point)")->type_name("K=V ...");
  cmd->add_option("--reference", args->reference, "Start from this reference point (default: the problem's first, e.g. table1, amigo)")
      ->type_name("NAME");
  cmd->add_option("--out", args->out, "Write a time series as CSV to this file")->type_name("FILE");
  cmd->add_option("--series", args->series, "Which series --out writes (default: the first, e.g. run, load)")->type_name("NAME");
  add_uint_flag(cmd, "--every", args->every, 1, 1000000000, "Write every N-th sample (and the last)");
  cmd->add_option("--figures", args->figures, "Draw the problem's figures into this directory")->type_name("DIR");
  cmd->add_flag("--json", args->json, "Print the point, parameters and metrics as one JSON object");
  cmd->add_option("--points", args->points,
                  "Simulate every point of this JSON file (an array of objects {variable: value}, the rest from the "
                  "reference point); print one JSON object per line, in order (with --series NAME: that series too)")
      ->type_name("FILE");
  add_uint_flag(cmd, "--threads", args->threads, 0, 4096, "Threads for --points (0 = all)");
  cmd->add_option("--front", args->front,
                  "A front run's directory: simulate the point of its archive that meets --pick with the least of --least "
                  "(docs/multiobjective.md)")
      ->type_name("RUN_DIR");
  cmd->add_option("--run", args->run, "A complete run's directory (or its result.json): simulate its best point on its problem")
      ->type_name("RUN_DIR");
  cmd->add_option("--pick", args->pick, "Requirements on the front's objectives, e.g. rms_error<0.0033+tv_u2<2000")->type_name("REQS");
  cmd->add_option("--least", args->least, "The objective to minimise among the points that meet --pick (default: the first)")
      ->type_name("NAME");
  return [args, problem_opt](std::ostream& out, std::ostream&) {
    args->problem_given = problem_opt->count() > 0;
    return run_simulate(*args, out);
  };
}

}  // namespace gaintune::cli
