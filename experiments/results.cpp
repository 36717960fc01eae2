#include "experiments/results.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "experiments/study.hpp"

namespace gaintune::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

/// json and ordered_json convert through their text: numbers keep their exact form.
ordered_json take(const json& v) { return ordered_json::parse(v.dump()); }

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
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || spec.find('=', colon) == std::string::npos) return;
  for (const auto& kv : split(spec.substr(colon + 1), ',')) {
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

/// The columns of one run from its result.json and manifest.json.
void run_fields(const json& res, const json& man, std::uint64_t budget, std::uint64_t seed, ordered_json& row) {
  row["algorithm"] = res.value("algorithm", "");
  row["problem_spec"] = res.value("problem", "");
  row["optimizer_spec"] = res.value("optimizer", "");
  spec_fields(row["problem_spec"].get<std::string>(), "problem.", row);
  if (res.contains("options") && res.at("options").is_object())
    for (const auto& [k, v] : res.at("options").items()) row["optimizer." + k] = v.is_string() ? v.get<std::string>() : v.dump();
  row["budget"] = budget;
  row["seed"] = seed;
  row["best_f"] = res.contains("best_f") ? take(res.at("best_f")) : ordered_json(nullptr);
  if (res.contains("best_violation")) row["best_violation"] = take(res.at("best_violation"));
  if (res.contains("archive")) {  // a front (docs/multiobjective.md): best_f is -hypervolume
    for (const char* k : {"hypervolume", "igd_plus", "epsilon"})
      row[k] = res.contains(k) ? take(res.at(k)) : ordered_json(nullptr);
    row["front_size"] = res.at("archive").size();
  }
  row["evaluations"] = res.contains("evaluations") ? take(res.at("evaluations")) : ordered_json(nullptr);
  row["stop"] = res.value("stop", "");
  row["seconds"] = man.contains("seconds") ? take(man.at("seconds")) : ordered_json(nullptr);
  if (res.contains("variables") && res.contains("best_x") && res.at("variables").size() == res.at("best_x").size())
    for (std::size_t k = 0; k < res.at("variables").size(); ++k)
      row["x." + res.at("variables")[k].get<std::string>()] = take(res.at("best_x")[k]);
  if (res.contains("closed_loop") && res.at("closed_loop").contains("best")) {
    json best = res.at("closed_loop").at("best");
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
    run_fields(output.stored[i].result, output.stored[i].manifest, r->budget, r->seed, row);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ordered_json> trace_rows(const SuiteOutput& output) {
  std::vector<ordered_json> rows;
  for (std::size_t i = 0; i < output.complete.size(); ++i) {
    const SuiteRun* r = output.complete[i];
    for (const auto& t : output.stored[i].result.at("trace")) {
      ordered_json row;
      row["suite"] = output.suite.name;
      row["problem"] = r->problem->label;
      row["optimizer"] = r->optimizer->label;
      row["budget"] = r->budget;
      row["seed"] = r->seed;
      row["evals"] = take(t.at(0));
      row["best_f"] = take(t.at(1));
      if (t.size() > 2) row["violation"] = take(t.at(2));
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
      const json& res = stored.result;
      ordered_json row = head;
      row["optimizer"] = cell.optimizer->label;
      if (res.value("status", "") == "not_applicable") {
        row["problem_spec"] = rc.spec;
        row["budget"] = cell.study->budget;
        row["seed"] = cell.seed;
        row["status"] = "not_applicable";
        row["reason"] = res.value("reason", "");
      } else {
        run_fields(res, stored.manifest, cell.study->budget, cell.seed, row);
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

}  // namespace gaintune::cli
