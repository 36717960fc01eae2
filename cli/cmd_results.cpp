// `gaintune results DIR [--format csv|json] [--study LABEL]`: a suite's complete runs, or one
// of its studies, as flat rows for scripts and pandas (the columns: suites/results.hpp).
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/json.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "cli/cli.hpp"
#include "suites/results.hpp"
#include "suites/suite.hpp"

namespace gaintune::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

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

int run_results(const std::string& dir_text, const std::string& format, const std::string& study, bool traces,
                std::ostream& out) {
  if (format != "csv" && format != "json") throw InputError("--format: " + quote_text(format) + " not allowed (allowed: csv, json)");
  const auto dir = std::filesystem::absolute(dir_text).lexically_normal();
  check_real_directory(dir, "results");
  const SuiteOutput output = read_suite_output(dir, "results");
  if (traces && !study.empty()) throw InputError("--traces: not with --study (a study's rows are its cells)");
  const std::vector<ordered_json> rows =
      traces ? trace_rows(output) : study.empty() ? run_rows(output) : study_rows(dir, output, study);
  if (format == "json") {
    ordered_json doc{{"format", "gaintune-results/1"}, {"suite", output.suite.name}, {"declared_runs", output.declared.size()},
                     {"complete_runs", output.complete.size()}};
    if (!study.empty()) doc["study"] = study;
    if (traces) doc["traces"] = true;
    doc["rows"] = rows;
    out << doc.dump(1) << "\n";
    return 0;
  }
  // CSV: the union of the columns in first-seen order; a run without a column leaves it empty.
  // A study's series (a table per point) is not a flat value: JSON rows only.
  std::vector<std::string> columns;
  std::map<std::string, bool> seen{{"series", true}};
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
    std::string dir, format = "csv", study;
    bool traces = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("results", "A suite's complete runs as flat rows (CSV or JSON) for scripts and pandas");
  cmd->add_option("dir", a->dir, "a suite's output directory (gaintune run ... --out DIR)")->required()->type_name("DIR");
  cmd->add_option("--format", a->format, "csv (default) or json")->type_name("FORMAT");
  cmd->add_option("--study", a->study, "the rows of a study of the suite (one per simulated point or tuned cell; a study's series in JSON only)")->type_name("LABEL");
  cmd->add_flag("--traces", a->traces, "the runs' best-so-far traces, one row per trace point (long form)");
  return [a](std::ostream& out, std::ostream&) { return run_results(a->dir, a->format, a->study, a->traces, out); };
}

}  // namespace gaintune::cli
