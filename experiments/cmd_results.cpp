// `gaintune results DIR [--format csv|json]`: a suite's complete runs as flat rows, one per run,
// for scripts and pandas — read through the suite module's declarations (read_suite_output), so
// a script never walks run directories itself. Columns: suite, problem, optimizer (labels),
// algorithm (the registry name), problem_spec, optimizer_spec, one column per problem parameter ("problem.KEY") and per
// optimizer option ("optimizer.KEY"), budget, seed, best_f, best_violation (constrained
// problems), evaluations, stop, seconds (from the run's manifest: the only timing), the best
// point ("x.VARIABLE", in the problem's order) and the problem's metrics there ("metric.NAME",
// closed loops).
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/json.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "experiments/cli.hpp"
#include "experiments/suite.hpp"

namespace gaintune::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

/// "name:k=v,..." -> {k: v} (the parameters of a canonical spec; values as text).
void spec_fields(const std::string& spec, const std::string& prefix, ordered_json& row) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || spec.find('=', colon) == std::string::npos) return;
  for (const auto& kv : split(spec.substr(colon + 1), ',')) {
    const auto eq = kv.find('=');
    if (eq != std::string::npos) row[prefix + kv.substr(0, eq)] = kv.substr(eq + 1);
  }
}

/// A value as CSV text: numbers in their shortest exact form, strings quoted when needed.
std::string csv_cell(const ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return format_exact(v.get<double>());
  if (v.is_number()) return v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

int run_results(const std::string& dir_text, const std::string& format, std::ostream& out) {
  if (format != "csv" && format != "json") throw InputError("--format: " + quote_text(format) + " not allowed (allowed: csv, json)");
  const auto dir = std::filesystem::absolute(dir_text);
  check_real_directory(dir, "results");
  const SuiteOutput output = read_suite_output(dir, "results");
  std::vector<ordered_json> rows;
  for (const SuiteRun* r : output.complete) {
    const auto run_dir = dir / r->dir;
    const std::string where = "results: " + quote_text((run_dir / "result.json").string());
    json res, man;
    try {
      res = json::parse(read_text_file((run_dir / "result.json").string(), "results"));
      man = json::parse(read_text_file((run_dir / "manifest.json").string(), "results"));
    } catch (const json::exception&) {
      throw InputError(where + ": a run file is not JSON");
    }
    ordered_json row;
    row["suite"] = output.suite.name;
    row["problem"] = r->problem->label;
    row["optimizer"] = r->optimizer->label;
    row["algorithm"] = res.value("algorithm", "");
    row["problem_spec"] = res.value("problem", "");
    row["optimizer_spec"] = res.value("optimizer", "");
    spec_fields(row["problem_spec"].get<std::string>(), "problem.", row);
    if (res.contains("options") && res.at("options").is_object())
      for (const auto& [k, v] : res.at("options").items())
        row["optimizer." + k] = v.is_string() ? v.get<std::string>() : v.dump();
    row["budget"] = r->budget;
    row["seed"] = r->seed;
    // (json and ordered_json convert through their text: numbers keep their exact form)
    const auto take = [](const json& v) { return ordered_json::parse(v.dump()); };
    row["best_f"] = res.contains("best_f") ? take(res.at("best_f")) : ordered_json(nullptr);
    if (res.contains("best_violation")) row["best_violation"] = take(res.at("best_violation"));
    row["evaluations"] = res.contains("evaluations") ? take(res.at("evaluations")) : ordered_json(nullptr);
    row["stop"] = res.value("stop", "");
    row["seconds"] = man.contains("seconds") ? take(man.at("seconds")) : ordered_json(nullptr);
    if (res.contains("variables") && res.contains("best_x") && res.at("variables").size() == res.at("best_x").size())
      for (std::size_t k = 0; k < res.at("variables").size(); ++k)
        row["x." + res.at("variables")[k].get<std::string>()] = take(res.at("best_x")[k]);
    if (res.contains("closed_loop") && res.at("closed_loop").contains("best")) {
      const json metrics = res.at("closed_loop").at("best").value("metrics", json::object());
      for (const auto& [k, v] : metrics.items()) row["metric." + k] = take(v);
    }
    rows.push_back(std::move(row));
  }
  if (format == "json") {
    ordered_json doc{{"format", "gaintune-results/1"}, {"suite", output.suite.name}, {"declared_runs", output.declared.size()},
                     {"complete_runs", rows.size()}, {"rows", rows}};
    out << doc.dump(1) << "\n";
    return 0;
  }
  // CSV: the union of the columns in first-seen order; a run without a column leaves it empty.
  std::vector<std::string> columns;
  std::map<std::string, bool> seen;
  for (const auto& row : rows)
    for (const auto& [k, v] : row.items())
      if (!seen[k]) seen[k] = true, columns.push_back(k);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << csv_cell(columns[c]);
  out << "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      out << (c ? "," : "") << (row.contains(columns[c]) ? csv_cell(row.at(columns[c])) : std::string());
    out << "\n";
  }
  return 0;
}

}  // namespace

Action add_results(CLI::App& app) {
  struct Args {
    std::string dir, format = "csv";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("results", "A suite's complete runs as flat rows (CSV or JSON) for scripts and pandas");
  cmd->add_option("dir", a->dir, "a suite's output directory (gaintune run ... --out DIR)")->required()->type_name("DIR");
  cmd->add_option("--format", a->format, "csv (default) or json")->type_name("FORMAT");
  return [a](std::ostream& out, std::ostream&) { return run_results(a->dir, a->format, out); };
}

}  // namespace gaintune::cli
