// `gaintune list [--problem SPEC]`: one problem in full — its parameters (the spec's keys with
// defaults and ranges), its decision variables with their box and help, and its reference
// points. All of it comes from the problem's own description; nothing is repeated here.
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/json.hpp"
#include "analysis/table.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "cli/cli.hpp"

namespace gaintune::cli {
namespace {

int run_list(const std::string& name, bool json, std::ostream& out) {
  using analysis::format_number;
  using analysis::json_number;
  const auto& reg = ProblemRegistry::global();
  const std::string family = split_problem_spec(name).family;
  const ProblemEntry* entry = reg.find(family);
  if (!entry) {
    std::vector<std::string> names;
    for (const auto* e : reg.entries()) names.push_back(e->name);
    throw InputError("--problem: unknown problem " + quote_text(family) + " (allowed: " + join(names) + ")");
  }
  const auto problem = reg.make(name);  // a family alone: its default configuration
  const auto refs = problem->reference_points();
  const auto names = problem->variable_names();
  // The help of each variable, where the problem's report names it.
  std::vector<std::string> help(names.size());
  if (const auto* rep = problem->reporter(); rep && !refs.empty()) {
    for (const auto& p : rep->report(refs.front().x, 1, false).parameters)
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == p.name) help[i] = p.help;
  }
  if (json) {
    nlohmann::json j;
    j["name"] = entry->name;
    j["summary"] = entry->summary;
    j["spec"] = problem->spec();
    j["parameters"] = schema_json(entry->params);
    j["variables"] = nlohmann::json::array();
    for (std::size_t i = 0; i < names.size(); ++i)
      j["variables"].push_back({{"name", names[i]}, {"lower", json_number(problem->bounds().lower[i])},
                                {"upper", json_number(problem->bounds().upper[i])}, {"help", help[i]}});
    j["constraints"] = problem->constraint_names();
    j["reference_points"] = nlohmann::json::array();
    for (const auto& r : refs) j["reference_points"].push_back({{"name", r.name}, {"description", r.description}, {"x", r.x}});
    j["point_report"] = problem->reporter() != nullptr;
    out << j.dump(1) << "\n";
    return 0;
  }
  out << entry->name << " — " << entry->summary << "\n\nparameters (" << entry->name << ":key=value,...):\n";
  print_schema(out, entry->params);
  out << "\ndecision variables of " << problem->spec() << ":\n";
  std::vector<std::string> header{"variable"};
  for (const auto& r : refs) header.push_back(r.name);
  header.insert(header.end(), {"lower", "upper", "meaning"});
  std::vector<bool> right(header.size(), true);
  right.front() = right.back() = false;
  analysis::Table t(header, right);
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<std::string> row{names[i]};
    for (const auto& r : refs) row.push_back(format_number(r.x[i], 8));
    row.insert(row.end(), {format_number(problem->bounds().lower[i]), format_number(problem->bounds().upper[i]), help[i]});
    t.add_row(row);
  }
  out << t.text();
  if (problem->constraint_count() > 0) out << "\nconstraints (c <= 0): " << join(problem->constraint_names()) << "\n";
  if (!refs.empty()) {
    out << "\nreference points (simulate --reference NAME):\n";
    for (const auto& r : refs) out << "  " << r.name << " — " << r.description << "\n";
  }
  return 0;
}

}  // namespace

Action add_list(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto name = std::make_shared<std::string>("pvtol");
  auto* cmd = app.add_subcommand("list", "One problem in full: parameters, decision variables with their box, reference points");
  cmd->add_option("--problem", *name, "problem name or a whole spec (NAME:key=value,...; see 'gaintune problems')")->capture_default_str();
  cmd->add_flag("--json", *json, "Print as JSON");
  return [json, name](std::ostream& out, std::ostream&) { return run_list(*name, *json, out); };
}

}  // namespace gaintune::cli
