// `gaintune compare FILE`: the report's two-sample statistics on samples a study collected
// itself (e.g. a controller's RMS error over Monte-Carlo scenarios, or the tuned costs of two
// problems): per comparison the Wilcoxon signed-rank (paired) or Mann–Whitney U test, the
// effect size P(a < b) = 1 − A12 with its magnitude, medians, and Holm's correction within
// each family. The same code as `gaintune report`'s pairwise tables (analysis::compare_samples).
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/report.hpp"
#include "analysis/statistics.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "cli/cli.hpp"

namespace gaintune::cli {
namespace {

struct CompareArgs {
  std::string file;
  double alpha = 0.05;
};

/// A sample: numbers, null standing for +inf (a failed run: JSON has no infinity).
std::vector<double> sample(const nlohmann::json& v, const std::string& where) {
  if (!v.is_array() || v.empty()) throw InputError(where + ": expected a non-empty array of numbers (null = +inf)");
  std::vector<double> out;
  for (const auto& x : v) {
    if (x.is_null()) out.push_back(std::numeric_limits<double>::infinity());
    else if (x.is_number()) out.push_back(x.get<double>());
    else throw InputError(where + ": expected numbers or null (+inf), found " + quote_text(x.dump()));
  }
  return out;
}

int run_compare(const CompareArgs& a, std::ostream& out) {
  const std::string what = "compare: " + quote_path(a.file);
  const nlohmann::json doc = read_json_file(a.file, "compare", what);
  if (!doc.is_object() || !doc.contains("comparisons") || !doc.at("comparisons").is_array())
    throw InputError(what + ": expected an object with key 'comparisons' (an array)");
  for (const auto& [key, _] : doc.items())
    if (key != "comparisons") throw InputError(what + ": unknown key " + quote_text(key) + " (allowed: comparisons)");
  nlohmann::json results = nlohmann::json::array();
  std::map<std::string, std::vector<std::size_t>> families;
  const auto& list = doc.at("comparisons");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const auto& c = list[k];
    const std::string where = what + " comparisons[" + std::to_string(k) + "]";
    if (!c.is_object()) throw InputError(where + ": expected an object {name, a, b, paired, family}");
    for (const auto& [key, _] : c.items())
      if (key != "name" && key != "a" && key != "b" && key != "paired" && key != "family")
        throw InputError(where + ": unknown key " + quote_text(key) + " (allowed: name, a, b, paired, family)");
    for (const char* key : {"name", "a", "b"})
      if (!c.contains(key)) throw InputError(where + ": key '" + key + "' is missing");
    if (!c.at("name").is_string()) throw InputError(where + ".name: expected a string");
    if (c.contains("paired") && !c.at("paired").is_boolean()) throw InputError(where + ".paired: expected true or false");
    const bool paired = c.value("paired", false);
    if (c.contains("family") && !c.at("family").is_string()) throw InputError(where + ".family: expected a string");
    const auto sa = sample(c.at("a"), where + ".a");
    const auto sb = sample(c.at("b"), where + ".b");
    if (paired && sa.size() != sb.size())
      throw InputError(where + ": paired samples need equal sizes (a has " + std::to_string(sa.size()) + ", b " +
                       std::to_string(sb.size()) + ")");
    nlohmann::json r = analysis::compare_samples(sa, sb, paired);
    r["name"] = c.at("name");
    r["family"] = c.value("family", std::string());
    families[r["family"].get<std::string>()].push_back(k);
    results.push_back(std::move(r));
  }
  for (const auto& [family, members] : families) {
    std::vector<double> raw;
    for (auto k : members) raw.push_back(results[k]["p"].is_number() ? results[k]["p"].get<double>() : 1.0);
    const auto adj = analysis::holm_adjust(raw);
    for (std::size_t i = 0; i < members.size(); ++i) {
      results[members[i]]["p_holm"] = adj[i];
      results[members[i]]["significant"] = adj[i] < a.alpha;
    }
  }
  out << nlohmann::json{{"format", "gaintune-compare/1"}, {"alpha", a.alpha}, {"comparisons", results}}.dump(1) << "\n";
  return 0;
}

}  // namespace

Action add_compare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare",
                                 "Two-sample tests (Wilcoxon / Mann-Whitney, Holm, effect size) on samples from a JSON file");
  cmd->add_option("file", args->file,
                  "JSON {\"comparisons\": [{\"name\", \"a\": [...], \"b\": [...], \"paired\": bool, \"family\": str}]} "
                  "(smaller is better; null = +inf)")
      ->required()
      ->type_name("FILE");
  add_real_flag(cmd, "--alpha", args->alpha, 1e-12, 0.5, "Significance level after Holm's correction (within each family)");
  return [args](std::ostream& out, std::ostream&) { return run_compare(*args, out); };
}

}  // namespace gaintune::cli
