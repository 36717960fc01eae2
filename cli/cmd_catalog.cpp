// `gaintune optimizers` and `gaintune problems`: what the registries hold, with option schemas.
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "analysis/table.hpp"
#include "core/registry.hpp"
#include "cli/cli.hpp"

namespace gaintune::cli {
namespace {

}  // namespace

nlohmann::json schema_json(const std::vector<OptionSpec>& specs) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& s : specs)
    arr.push_back({{"name", s.name}, {"type", s.type_name()}, {"default", s.default_value}, {"allowed", s.allowed()},
                   {"help", s.help}});
  return arr;
}

void print_schema(std::ostream& out, const std::vector<OptionSpec>& specs) {
  if (specs.empty()) return;
  analysis::Table t({"option", "type", "default", "allowed", "meaning"});
  for (const auto& s : specs) t.add_row({s.name, s.type_name(), s.default_value, s.allowed(), s.help});
  std::istringstream lines(t.text());
  for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";  // indented under its entry
}

namespace {

int run_optimizers(bool json, bool all, std::ostream& out) {
  const auto& reg = OptimizerRegistry::global();
  if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto* e : reg.entries())
      j.push_back({{"name", e->name}, {"summary", e->summary}, {"origin", e->origin}, {"options", schema_json(e->options)}});
    for (const auto& c : reg.composites())
      j.push_back({{"name", "<name>" + c.suffix}, {"summary", c.summary}, {"origin", "builtin"}, {"options", schema_json(c.options)}});
    out << j.dump(1) << "\n";
    return 0;
  }
  bool nlopt_shown = false;
  std::vector<std::string> nlopt_names;
  for (const auto* e : reg.entries()) {
    if (e->name.starts_with("nlopt:")) {
      nlopt_names.push_back(e->name);
      if (nlopt_shown && !all) continue;
      nlopt_shown = true;
    }
    out << e->name << " — " << e->summary << (e->origin == "builtin" ? "" : " [plugin " + e->origin + "]") << "\n";
    print_schema(out, e->options);
    out << "\n";
  }
  if (!all && !nlopt_names.empty())
    out << "NLopt algorithms (same options as above): " << join(nlopt_names) << "\n\n";
  for (const auto& c : reg.composites()) {
    out << "<name>" << c.suffix << " — " << c.summary << "\n";
    print_schema(out, c.options);
    out << "\n";
  }
  return 0;
}

int run_problems(bool json, std::ostream& out) {
  const auto& reg = ProblemRegistry::global();
  if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto* e : reg.entries()) j.push_back({{"name", e->name}, {"summary", e->summary}, {"params", schema_json(e->params)}});
    out << j.dump(1) << "\n";
    return 0;
  }
  out << "syntax: NAME[:key=value,...], e.g. pvtol:controller=hob,trajectory=spiral_eight,gains=paper or bbob:f=8,dim=10,instance=1\n\n";
  for (const auto* e : reg.entries()) {
    out << e->name << " — " << e->summary << "\n";
    print_schema(out, e->params);
    out << "\n";
  }
  return 0;
}

}  // namespace

Action add_optimizers(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto all = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("optimizers", "List the registered optimizers with their options");
  cmd->add_flag("--json", *json, "Print as JSON");
  cmd->add_flag("--all", *all, "Show every NLopt algorithm in full");
  return [json, all](std::ostream& out, std::ostream&) { return run_optimizers(*json, *all, out); };
}

Action add_problems(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("problems", "List the registered problems with their parameters");
  cmd->add_flag("--json", *json, "Print as JSON");
  return [json](std::ostream& out, std::ostream&) { return run_problems(*json, out); };
}

}  // namespace gaintune::cli
