// Points of a problem chosen by the user: a reference point with assignments, a JSON file of
// points, a front run's archive point (suites/points.hpp).
#include "suites/inputs.hpp"
#include "suites/plugins.hpp"
#include "suites/points.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/json.hpp"
#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"
#include "resultstore/run_files.hpp"
#include "suites/point_report_io.hpp"
#include "util/json_file.hpp"

namespace gaintune::suites {

FrontPick pick_from_front(const std::string& front_dir, const std::string& pick, const std::string& least) {
  const std::string what = "--front " + quote_path(front_dir);
  const results::StoredRun run = results::read_run(front_dir, "--front");
  ensure_problem_plugins(run.decoded.extras.plugins, what);  // its problem may come from a plugin
  ensure_inputs(run.decoded.extras.inputs, what);
  const RunResult& stored = run.decoded.run;
  if (run.decoded.not_applicable || stored.objective_names.empty())
    throw InputError(what + ": not a front (its problem has one objective; see docs/multiobjective.md)");
  const auto& names = stored.objective_names;
  const Decision decision = parse_decision(pick, least, names, "simulate", "--pick", "--least");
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
                                         std::to_string(stored.archive.size()) + ") meets " + quote_text(pick));
  const ParetoArchive::Entry* best = entries[static_cast<std::size_t>(at)];
  FrontPick out{best->x, stored.problem, "front point: evaluation " + std::to_string(best->evaluation) + " of " + run.dir.string()};
  for (std::size_t k = 0; k < names.size(); ++k) out.description += ", " + names[k] + " = " + format_exact(best->f[k]);
  return out;
}

/// A problem without a point report: its objectives (and f - f*, constraints) at x.
void print_point_value(const Problem& problem, const std::vector<double>& x, const std::string& chosen, bool json, std::ostream& out) {
  std::vector<double> f(problem.objective_count()), c(problem.constraint_count());
  problem.evaluate_objectives(x, f, c);
  const auto names = problem.objective_names();
  if (json) {
    nlohmann::json j{{"problem", problem.spec()}, {"x", nlohmann::json::array()}};
    for (double v : x) j["x"].push_back(analysis::json_number(v));
    for (std::size_t k = 0; k < f.size(); ++k) j[names[k]] = analysis::json_number(f[k]);
    if (problem.known_optimum() && f.size() == 1) j["f_minus_fopt"] = analysis::json_number(f[0] - *problem.known_optimum());
    if (!c.empty()) j["violation"] = analysis::json_number(problem.violation(c));
    out << j.dump() << "\n";
    return;
  }
  if (!chosen.empty()) out << chosen << "\n";
  out << "problem " << problem.spec() << "\n" << variables_table(problem, {"value"}, {x}).text() << "\n";
  for (std::size_t k = 0; k < f.size(); ++k) out << names[k] << " = " << format_exact(f[k]) << "\n";
  if (problem.known_optimum() && f.size() == 1) out << "f - f* = " << format_exact(f[0] - *problem.known_optimum()) << "\n";
  const auto cn = problem.constraint_names();
  for (std::size_t k = 0; k < c.size(); ++k) out << cn[k] << " = " << format_exact(c[k]) << (c[k] <= problem.constraint_tolerance() ? " (met)" : " (violated)") << "\n";
}

FrontPick best_of_run(const std::string& run_path) {
  // The run's folder, or its result.json.
  std::filesystem::path dir(run_path);
  if (dir.filename() == "result.json") dir = dir.parent_path();
  const std::string what = "--run " + quote_path(run_path);
  const results::StoredRun run = results::read_run(dir, "--run");
  ensure_problem_plugins(run.decoded.extras.plugins, what);
  ensure_inputs(run.decoded.extras.inputs, what);
  const RunResult& stored = run.decoded.run;
  if (run.decoded.not_applicable || stored.best_x.empty())
    throw InputError(what + ": the run has no best point (a study cell not applicable, or a front: use --front)");
  return {stored.best_x, stored.problem,
          "best point of " + run.dir.string() + ": " + stored.optimizer_spec + ", seed " + std::to_string(stored.seed) + ", f = " +
              format_exact(stored.best_f)};
}

std::vector<double> reference_point(const Problem& problem, const std::string& reference) {
  const auto refs = problem.reference_points();
  std::vector<double> x;
  if (reference.empty()) {
    if (!refs.empty()) x = refs.front().x;
    else for (std::size_t i = 0; i < problem.dimension(); ++i) x.push_back(0.5 * (problem.bounds().lower[i] + problem.bounds().upper[i]));
  } else {
    std::vector<std::string> names;
    for (const auto& r : refs) {
      names.push_back(r.name);
      if (r.name == reference) x = r.x;
    }
    if (x.empty())
      throw InputError("--reference: unknown " + quote_text(reference) + " (allowed: " + (names.empty() ? "none" : join(names)) + ")");
  }
  return x;
}

std::vector<double> assign_point(const Problem& problem, std::vector<double> x, const std::vector<std::string>& assignments) {
  std::vector<KeyValue> kvs;
  for (const auto& text : assignments) kvs.push_back(parse_key_value(text, "--point"));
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

std::vector<std::vector<double>> points_from_file(const Problem& problem, const std::string& file, const std::vector<double>& base) {
  const std::string what = "--points " + quote_text(file);
  const nlohmann::json doc = read_json_file(file, "--points", what);
  if (!doc.is_array()) throw InputError(what + ": expected an array of objects {variable: value}");
  const auto names = problem.variable_names();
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

void report_points(const Problem& problem, const PointReporter& reporter, const std::vector<std::vector<double>>& points,
                   std::size_t every, const std::string& series, int threads, std::ostream& out) {
  const bool with_series = !series.empty();
  // Streamed in blocks of a few lines per thread: the output (a series line can be megabytes)
  // is written as it is made, so memory does not grow with the number of points.
  const std::size_t block = with_series ? static_cast<std::size_t>(2 * threads) : 256;
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < points.size(); start += block) {
    const std::size_t count = std::min(block, points.size() - start);
    lines.assign(count, std::string());
    parallel_for_by_index(static_cast<long>(count), threads, [&](long i) {
      const auto& x = points[start + static_cast<std::size_t>(i)];
      const PointReport rep = reporter.report(x, every, with_series);
      nlohmann::json j = results::point_record_json(point_record(problem, x, rep));
      j["problem"] = problem.spec();
      if (with_series) {
        const TimeSeries* s = rep.find_series(series);
        if (!s)
          throw InputError("--series: " + quote_text(series) + " is not a series of this problem (allowed: " +
                           (rep.series_names.empty() ? std::string("none") : join(rep.series_names)) + ")");
        j["series"] = series_json(*s);
      }
      lines[static_cast<std::size_t>(i)] = j.dump();
    });
    for (const auto& l : lines) out << l << "\n";
    out.flush();
  }
}

}  // namespace gaintune::suites
