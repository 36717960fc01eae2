#include "suites/results.hpp"

#include <cmath>

#include "util/files.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "suites/study.hpp"

namespace gaintune::suites {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

/// json and ordered_json convert through their text: numbers keep their exact form.
ordered_json take(const json& v) { return ordered_json::parse(v.dump()); }
/// A decoded number as the file wrote it (null where it was not finite).
ordered_json json_value(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

/// A varied key's value: a number when its text is one (a resolved metric is its exact text).
ordered_json value_cell(const std::string& text) {
  try {
    return parse_double(text, "vary");
  } catch (const InputError&) {
    return text;
  }
}

/// "name:k=v,..." -> {prefix + k: v} (the parameters of a canonical spec; values as text).
void spec_fields(const std::string& spec, const std::string& prefix, ordered_json& row) {
  const auto parts = split_problem_spec(spec);
  if (!parts.has_params || parts.params.find('=') == std::string::npos) return;
  for (const auto& kv : split(parts.params, ',')) {
    const auto eq = kv.find('=');
    if (eq != std::string::npos) row[prefix + kv.substr(0, eq)] = kv.substr(eq + 1);
  }
}

/// A point report's columns: status, x.VARIABLE, metric.NAME, parameter.NAME.
void point_fields(const json& report, ordered_json& row) {
  if (report.contains("status")) row["status"] = take(report.at("status"));
  for (const char* part : {"variables", "metrics", "parameters"}) {
    if (!report.contains(part)) continue;
    const std::string prefix = std::string(part) == "variables" ? "x." : std::string(part) == "metrics" ? "metric." : "parameter.";
    for (const auto& [k, v] : report.at(part).items()) row[prefix + k] = take(v);
  }
}

/// The columns of one run from its decoded result.json and its manifest.json.
void run_fields(const results::StoredRun& stored, std::uint64_t budget, std::uint64_t seed, ordered_json& row) {
  const results::StoredResult& res = stored.decoded;
  const RunResult& r = res.run;
  row["algorithm"] = r.algorithm;
  row["problem_spec"] = r.problem;
  row["optimizer_spec"] = r.optimizer_spec;
  spec_fields(r.problem, "problem.", row);
  for (const auto& [k, v] : r.options) row["optimizer." + k] = v;
  row["budget"] = budget;
  row["seed"] = seed;
  row["best_f"] = json_value(r.best_f);
  if (r.constrained) row["best_violation"] = json_value(r.best_violation);
  if (!r.objective_names.empty()) {  // a front (docs/multiobjective.md): best_f is -hypervolume
    row["hypervolume"] = json_value(r.hypervolume);
    row["igd_plus"] = r.igd_plus ? json_value(*r.igd_plus) : ordered_json(nullptr);
    row["epsilon"] = r.epsilon ? json_value(*r.epsilon) : ordered_json(nullptr);
    row["front_size"] = r.archive.size();
  }
  row["evaluations"] = r.evaluations;
  row["stop"] = to_string(r.stop);
  row["seconds"] = stored.seconds() ? take(*stored.seconds()) : ordered_json(nullptr);
  for (std::size_t k = 0; k < r.variable_names.size(); ++k) row["x." + r.variable_names[k]] = json_value(r.best_x[k]);
  if (const json* point = res.closed_loop_best()) {
    json best = *point;
    best.erase("variables");  // best_x's, above
    point_fields(best, row);
  }
}

}  // namespace

std::vector<ordered_json> run_rows(const SuiteOutput& output) {
  std::vector<ordered_json> rows;
  for (std::size_t i = 0; i < output.complete.size(); ++i) {
    const SuiteRun* r = output.complete[i];
    ordered_json row;
    row["suite"] = output.suite.name;
    row["problem"] = r->problem->label;
    row["optimizer"] = r->optimizer->label;
    run_fields(output.stored[i], r->budget, r->seed, row);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ordered_json> trace_rows(const SuiteOutput& output) {
  std::vector<ordered_json> rows;
  for (std::size_t i = 0; i < output.complete.size(); ++i) {
    const SuiteRun* r = output.complete[i];
    const RunResult& res = output.stored[i].decoded.run;
    for (const auto& t : res.trace) {
      ordered_json row;
      row["suite"] = output.suite.name;
      row["problem"] = r->problem->label;
      row["optimizer"] = r->optimizer->label;
      row["budget"] = r->budget;
      row["seed"] = r->seed;
      row["evals"] = t.evals;
      row["best_f"] = json_value(t.best_f);
      if (res.constrained) row["violation"] = json_value(t.violation);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::vector<ordered_json> study_rows(const std::filesystem::path& dir, const SuiteOutput& output, const std::string& label) {
  const Suite& suite = output.suite;
  std::vector<std::string> labels;
  for (const auto& s : suite.studies) labels.push_back(s.label);
  if (std::find(labels.begin(), labels.end(), label) == labels.end())
    throw InputError("--study: " + quote_text(label) + " is not a study of the suite (allowed: " +
                     (labels.empty() ? std::string("none") : join(labels)) + ")");
  const StudyInputs inputs(output);  // the runs as read_suite_output checked and parsed them
  std::vector<ordered_json> rows;
  for (const auto& cell : expand_studies(suite)) {
    if (cell.study->label != label) continue;
    const ResolvedCell rc = inputs.resolve(cell);
    results::StoredRun stored;  // the cell's files, as the check read them
    if (check_declared_cell(dir, cell, rc, &stored) != DeclaredRun::complete)
      throw InputError("results: study cell " + quote_path((dir / cell.dir).string()) +
                       " is not complete (continue the suite with 'gaintune run SUITE --resume')");
    ordered_json head;
    head["suite"] = suite.name;
    head["study"] = label;
    head["kind"] = cell.study->kind;
    head["problem"] = cell.problem->label;
    head["cell"] = cell.combination;
    for (const auto& [k, v] : rc.identity.at("vary").items()) head["vary." + k] = value_cell(v.get<std::string>());
    if (cell.study->kind == "tune") {
      const results::StoredResult& res = stored.decoded;
      ordered_json row = head;
      row["optimizer"] = cell.optimizer->label;
      if (res.not_applicable) {
        row["problem_spec"] = rc.spec;
        row["budget"] = cell.study->budget;
        row["seed"] = cell.seed;
        row["status"] = "not_applicable";
        row["reason"] = res.reason;
      } else {
        run_fields(stored, cell.study->budget, cell.seed, row);
      }
      rows.push_back(std::move(row));
      continue;
    }
    const json& doc = stored.result;
    head["problem_spec"] = rc.spec;
    if (doc.value("status", "") == "not_applicable") {
      ordered_json row = head;
      row["status"] = "not_applicable";
      row["reason"] = doc.value("reason", "");
      rows.push_back(std::move(row));
      continue;
    }
    for (const auto& point : doc.at("points")) {
      ordered_json row = head;
      for (const char* k : {"source", "optimizer", "budget", "seed", "reference"})
        if (point.contains(k)) row[k] = take(point.at(k));
      point_fields(point, row);
      for (const char* k : {"f", "violation", "series"})
        if (point.contains(k)) row[k] = take(point.at(k));
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace gaintune::suites
