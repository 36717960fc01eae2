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
  bool problem_given = false;
};

/// The archive point of the front run in `a.front` that meets every requirement of a.pick (on
/// objective names) with the least value of a.least (default: the first objective); the first
/// to arrive wins ties. Sets `spec` to the run's problem.
std::vector<double> pick_from_front(const SimulateArgs& a, std::string& spec, std::string& chosen) {
  const std::string what = "--front " + quote_path(a.front);
  if (a.problem_given || !a.point.empty() || !a.reference.empty() || !a.points.empty())
    throw InputError(what + ": the problem and the point come from the run (leave out --problem, --point, --reference, --points)");
  const results::StoredRun run = results::read_run(a.front, "--front");
  const RunResult& stored = run.decoded.run;
  if (run.decoded.not_applicable || stored.objective_names.empty())
    throw InputError(what + ": not a front (its problem has one objective; see docs/multiobjective.md)");
  const auto& names = stored.objective_names;
  const Decision decision = parse_decision(a.pick, a.least, names, "simulate", "--pick", "--least");
  std::vector<const ParetoArchive::Entry*> entries;  // the feasible archive points, in arrival order
  std::vector<std::vector<double>> front;
  for (const auto& e : stored.archive) {
    if (e.violation > 0.0) continue;
    entries.push_back(&e);
    front.push_back(e.f);
  }
  const long at = decide(decision, front);
  if (at < 0)
    throw InputError(front.empty() ? what + ": no point of the front is feasible (0 of " + std::to_string(stored.archive.size()) +
                                         "; tune longer, or loosen the requirements)"
                                   : "--pick: no feasible point of the front (" + std::to_string(front.size()) + " of " +
                                         std::to_string(stored.archive.size()) + ") meets " + quote_text(a.pick));
  const ParetoArchive::Entry* best = entries[static_cast<std::size_t>(at)];
  spec = stored.problem;
  chosen = "front point: evaluation " + std::to_string(best->evaluation) + " of " + run.dir.string();
  for (std::size_t k = 0; k < names.size(); ++k) chosen += ", " + names[k] + " = " + format_exact(best->f[k]);
  return best->x;
}

/// The reference point of --reference (the problem's first by default; the box centre if it
/// has none).
std::vector<double> base_point(const Problem& problem, const SimulateArgs& a) {
  const auto refs = problem.reference_points();
  std::vector<double> x;
  if (a.reference.empty()) {
    if (!refs.empty()) x = refs.front().x;
    else for (std::size_t i = 0; i < problem.dimension(); ++i) x.push_back(0.5 * (problem.bounds().lower[i] + problem.bounds().upper[i]));
  } else {
    std::vector<std::string> names;
    for (const auto& r : refs) {
      names.push_back(r.name);
      if (r.name == a.reference) x = r.x;
    }
    if (x.empty())
      throw InputError("--reference: unknown " + quote_text(a.reference) + " (allowed: " + (names.empty() ? "none" : join(names)) + ")");
  }
  return x;
}

/// The point to simulate: the named reference point (the problem's first by default) with the
/// --point assignments applied. InputError naming the variables or the reference points.
std::vector<double> chosen_point(const Problem& problem, const SimulateArgs& a) {
  std::vector<double> x = base_point(problem, a);
  std::vector<KeyValue> kvs;
  for (const auto& text : a.point) kvs.push_back(parse_key_value(text, "--point"));
  check_unique_keys(kvs, "--point");
  const auto names = problem.variable_names();
  for (const auto& kv : kvs) {
    const auto it = std::find(names.begin(), names.end(), kv.key);
    if (it == names.end())
      throw InputError("--point: unknown variable " + quote_text(kv.key) + " (allowed: " + join(names) + ")");
    x[static_cast<std::size_t>(it - names.begin())] = parse_double(kv.value, "--point " + kv.key);
  }
  return x;
}

/// The points of a --points file: each entry an object of variable values, the rest from the
/// reference point. InputError naming the file, the entry and the variables.
std::vector<std::vector<double>> points_from_file(const Problem& problem, const SimulateArgs& a) {
  const std::string what = "--points " + quote_text(a.points);
  const nlohmann::json doc = read_json_file(a.points, "--points", what);
  if (!doc.is_array()) throw InputError(what + ": expected an array of objects {variable: value}");
  const auto names = problem.variable_names();
  const std::vector<double> base = base_point(problem, a);
  std::vector<std::vector<double>> points;
  for (std::size_t k = 0; k < doc.size(); ++k) {
    const auto& entry = doc[k];
    const std::string where = what + " entry " + std::to_string(k);
    if (!entry.is_object()) throw InputError(where + ": expected an object {variable: value}");
    std::vector<double> x = base;
    for (const auto& [key, value] : entry.items()) {
      const auto it = std::find(names.begin(), names.end(), key);
      if (it == names.end()) throw InputError(where + ": unknown variable " + quote_text(key) + " (allowed: " + join(names) + ")");
      if (!value.is_number()) throw InputError(where + ": " + quote_text(key) + " must be a number");
      x[static_cast<std::size_t>(it - names.begin())] = value.get<double>();
    }
    points.push_back(std::move(x));
  }
  return points;
}

/// --points: every point's report as one JSON line, in the file's order (evaluated in parallel;
/// each line depends on its point only).
int run_points(const Problem& problem, const PointReporter& reporter, const SimulateArgs& a, std::ostream& out) {
  if (!a.point.empty() || !a.out.empty() || !a.figures.empty())
    throw InputError("--points: cannot be combined with --point, --out or --figures (allowed with it: --reference, --series, --every, --threads)");
  const auto points = points_from_file(problem, a);
  const int threads = resolve_threads(a.threads);
  const bool with_series = !a.series.empty();
  // Streamed in blocks of a few lines per thread: the output (a series line can be megabytes)
  // is written as it is made, so memory does not grow with the number of points.
  const std::size_t block = with_series ? static_cast<std::size_t>(2 * threads) : 256;
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < points.size(); start += block) {
    const std::size_t count = std::min(block, points.size() - start);
    lines.assign(count, std::string());
    parallel_for_by_index(static_cast<long>(count), threads, [&](long i) {
      const auto& x = points[start + static_cast<std::size_t>(i)];
      const PointReport rep = reporter.report(x, a.every, with_series);
      nlohmann::json j = report_json(problem, x, rep);
      j["problem"] = problem.spec();
      if (with_series) {
        const TimeSeries* s = rep.find_series(a.series);
        if (!s)
          throw InputError("--series: " + quote_text(a.series) + " is not a series of this problem (allowed: " +
                           (rep.series_names.empty() ? std::string("none") : join(rep.series_names)) + ")");
        j["series"] = series_json(*s);
      }
      lines[static_cast<std::size_t>(i)] = j.dump();
    });
    for (const auto& l : lines) out << l << "\n";
    out.flush();
  }
  return 0;
}

int run_simulate(const SimulateArgs& a, std::ostream& out) {
  std::string spec = a.problem, chosen;
  std::vector<double> picked;
  if (!a.front.empty()) picked = pick_from_front(a, spec, chosen);
  else if (!a.pick.empty() || !a.least.empty()) throw InputError("--pick, --least: need --front RUN_DIR (a front run)");
  const auto problem = ProblemRegistry::global().make(spec);
  const PointReporter* reporter = problem->reporter();
  if (!reporter)
    throw InputError("--problem: " + quote_text(problem->name()) +
                     " offers no point report (simulate runs closed-loop problems, e.g. pvtol, pid)");
  if (!a.points.empty()) return run_points(*problem, *reporter, a, out);
  const std::vector<double> x = a.front.empty() ? chosen_point(*problem, a) : picked;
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
    nlohmann::json j = report_json(*problem, x, rep);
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
  cmd->add_option("--pick", args->pick, "Requirements on the front's objectives, e.g. rms_error<0.0033+tv_u2<2000")->type_name("REQS");
  cmd->add_option("--least", args->least, "The objective to minimise among the points that meet --pick (default: the first)")
      ->type_name("NAME");
  return [args, problem_opt](std::ostream& out, std::ostream&) {
    args->problem_given = problem_opt->count() > 0;
    return run_simulate(*args, out);
  };
}

}  // namespace gaintune::cli
