#include "suites/suite.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <toml++/toml.h>

#include "util/files.hpp"
#include "util/json_file.hpp"
#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/optimizer.hpp"
#include "core/parse.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "suites/suite_reader.hpp"

namespace gaintune::suites {
namespace {

bool label_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == '+'; }

}  // namespace

namespace suite_detail {
void check_label(const Reader& r, const toml::node* n, const std::string& key, const std::string& label) {
  if (label == "." || label == ".." ||
      !std::all_of(label.begin(), label.end(), label_char))
    r.fail(n, key, quote_text(label) + " is not a valid label (letters, digits, '.', '-', '_', '+')");
  if (label.size() > kMaxLabelLength)
    r.fail(n, key, "a label of " + std::to_string(label.size()) + " characters; at most " + std::to_string(kMaxLabelLength) +
                       " (labels are directory names)");
}

}  // namespace suite_detail

using suite_detail::check_label;
using suite_detail::Reader;

namespace {

/// The budgets (budget = N or budgets = [N, ...]), the seeds and the pairing.
void read_budgets_and_seeds(const toml::table& root, const Reader& r, Suite& suite) {
  // Budgets: budget = N or budgets = [N, ...].
  if (root.get("budget") && root.get("budgets")) r.fail(root.get("budgets"), "budgets", "give budget or budgets, not both");
  if (const auto* b = root.get("budget")) {
    suite.budgets.push_back(r.positive(b, "budget", 1000000000000));
  } else if (const auto* bs = root.get("budgets")) {
    const auto* arr = bs->as_array();
    if (!arr || arr->empty()) r.fail(bs, "budgets", "expected a non-empty list of integers");
    for (std::size_t i = 0; i < arr->size(); ++i) suite.budgets.push_back(r.positive(arr->get(i), "budgets", 1000000000000));
  } else {
    r.fail(&root, "budget", "missing (evaluations per run)");
  }
  std::set<std::uint64_t> unique_budgets(suite.budgets.begin(), suite.budgets.end());
  if (unique_budgets.size() != suite.budgets.size()) r.fail(root.get("budgets"), "budgets", "a budget is listed twice");

  // Seeds: a count (1..N) or a list.
  const toml::node* seeds = root.get("seeds");
  if (!seeds) r.fail(&root, "seeds", "missing (a count, or a list of seeds)");
  suite.seeds = r.seeds(seeds, "seeds");
  if (const auto* p = root.get("record_evaluations")) {
    if (!p->is_boolean()) r.fail(p, "record_evaluations", "expected true or false");
    suite.record_evaluations = p->as_boolean()->get();
  }
  if (const auto* p = root.get("paired")) {
    if (!p->is_boolean()) r.fail(p, "paired", "expected true or false");
    suite.paired = p->as_boolean()->get();
  }
}

/// The targets table (values, or the log rule with a count).
void read_targets(const toml::table& root, const Reader& r, Suite& suite) {
  // Targets.
  if (const auto* t = root.get("targets")) {
    const auto* tt = t->as_table();
    if (!tt) r.fail(t, "targets", "expected a table");
    r.only_keys(*tt, "targets.", {"values", "rule", "count"});
    if (tt->get("values") && tt->get("rule")) r.fail(tt->get("rule"), "targets.rule", "give values or rule, not both");
    if (const auto* v = tt->get("values")) {
      const auto* arr = v->as_array();
      if (!arr || arr->empty()) r.fail(v, "targets.values", "expected a non-empty list of numbers");
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const auto* x = arr->get(i);
        const auto d = x->value<double>();
        if (!d || !std::isfinite(*d)) r.fail(x, "targets.values", "expected finite numbers");
        suite.targets.values.push_back(*d);
      }
    }
    if (tt->get("rule")) {
      suite.targets.rule = r.string(*tt, "rule", "targets.rule", true);
      if (suite.targets.rule != "log") r.fail(tt->get("rule"), "targets.rule", quote_text(suite.targets.rule) + " not allowed (allowed: log)");
    }
    if (const auto* c = tt->get("count")) suite.targets.count = r.positive(c, "targets.count", kMaxTargetCount, 2);
  }
  if (suite.targets.values.empty() && suite.targets.rule.empty()) suite.targets.rule = "log";
}

/// A path of a suite file: relative ones from `base`, the suite file's folder; normalised.
std::filesystem::path from_suite_folder(const std::string& text, const std::string& base) {
  const std::filesystem::path p(text);
  return (p.is_relative() ? std::filesystem::path(base) / p : p).lexically_normal();
}

/// Where the plugin `text` of a suite whose paths are taken from `base` (the suite file's folder,
/// docs/experiments.md "Paths in a suite") is, absolute and normalised; empty when missing.
std::string suite_plugin_file(const std::string& text, const std::string& base) {
  std::error_code ec;
  const std::filesystem::path p = from_suite_folder(text, base);
  return std::filesystem::exists(p, ec) ? p.string() : std::string();
}

/// Loads the plugin `text` of a suite whose paths are taken from `base` (suite_plugin_file);
/// returns its absolute path. A missing or refused plugin fails at `key`.
std::string load_suite_plugin(const Reader& r, const toml::node* node, const std::string& key, const std::string& text,
                              const std::string& base) {
  const std::string file = suite_plugin_file(text, base);
  if (file.empty()) r.fail(node, key, "no such file " + quote_text(text));
  try {
    load_plugin(file);
  } catch (const InputError& e) {
    r.fail(node, key, e.what());
  }
  return file;
}

/// The suite's plugins = [...] (problems and optimizers), loaded before anything is read that
/// may name them. Without `build` (a report, the copy in a suite's output) a plugin that is not
/// found is skipped: one already loaded (--plugin) may define its problems, and a problem spec
/// that stays unknown is refused by name.
void read_plugins(const toml::table& root, const Reader& r, const std::string& base, bool build, Suite& suite) {
  const std::vector<std::string> files = r.strings(root, "plugins", "plugins", "plugin files");
  if (files.empty()) return;
  const auto* list = root.get("plugins")->as_array();
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (build || !suite_plugin_file(files[i], base).empty())
      load_suite_plugin(r, list->get(i), "plugins[" + std::to_string(i) + "]", files[i], base);
    else
      suite.plugins_not_found.push_back(files[i]);
  }
}

/// The [[optimizers]]: names, labels, options, plugins (relative to the suite file, loaded before
/// anything is built) and problem lists.
const toml::node* read_optimizers(const toml::table& root, const Reader& r, Suite& suite, const std::string& base, bool build) {
  // Optimizers first: their plugins must be loaded before anything is built.
  const auto* opts = root.get("optimizers");
  if (!opts || !opts->is_array_of_tables() || opts->as_array()->empty())
    r.fail(opts ? opts : &root, "optimizers", "expected one or more [[optimizers]] tables");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < opts->as_array()->size(); ++i) {
    const auto& t = *opts->as_array()->get(i)->as_table();
    const std::string at = "optimizers[" + std::to_string(i) + "].";
    r.only_keys(t, at, {"label", "name", "options", "plugin", "problems"});
    SuiteOptimizer o;
    o.name = r.string(t, "name", at + "name", true);
    o.label = r.string(t, "label", at + "label", false, default_label(o.name));
    check_label(r, t.get("label") ? t.get("label") : &t, at + "label", o.label);
    if (!labels.insert(o.label).second) r.fail(t.get("label") ? t.get("label") : &t, at + "label", "duplicate label " + quote_text(o.label));
    o.problems = r.strings(t, "problems", at + "problems", "problem labels");
    o.plugin = r.string(t, "plugin", at + "plugin", false);
    if (!o.plugin.empty() && build) o.plugin = load_suite_plugin(r, t.get("plugin"), at + "plugin", o.plugin, base);
    if (const auto* on = t.get("options")) {
      const auto* ot = on->as_table();
      if (!ot) r.fail(on, at + "options", "expected a table of option = value");
      for (const auto& [k, v] : *ot) o.options.push_back({std::string(k.str()), r.scalar(v, at + "options." + std::string(k.str()))});
    }
    try {
      if (build) OptimizerRegistry::global().make(o.name, o.options);
    } catch (const InputError& e) {
      r.fail(t.get("options") ? t.get("options") : t.get("name"), at + (t.get("options") ? "options" : "name"), e.what());
    }
    suite.optimizers.push_back(std::move(o));
  }
  return opts;
}

/// The [[problems]]: specs (built when `build`), labels and decision views, each checked with
/// every optimizer that runs on it and every budget.
void read_problems(const toml::table& root, const Reader& r, Suite& suite, const std::string& files_from, bool build) {
  std::set<std::string> labels;
  const auto* probs = root.get("problems");
  if (!probs || !probs->is_array_of_tables() || probs->as_array()->empty())
    r.fail(probs ? probs : &root, "problems", "expected one or more [[problems]] tables");
  labels.clear();
  for (std::size_t i = 0; i < probs->as_array()->size(); ++i) {
    const auto& t = *probs->as_array()->get(i)->as_table();
    const std::string at = "problems[" + std::to_string(i) + "].";
    r.only_keys(t, at, {"label", "spec", "pick", "least", "budget"});
    SuiteProblem p;
    if (const auto* b = t.get("budget")) p.budgets.push_back(r.positive(b, at + "budget", 1000000000000));
    p.spec = r.string(t, "spec", at + "spec", true);
    p.pick = r.string(t, "pick", at + "pick", false, "");
    p.least = r.string(t, "least", at + "least", false, "");
    std::unique_ptr<Problem> built;
    try {
      // A file a spec names (a plant, an FMU) is relative to the suite file (docs/experiments.md).
      if (ProblemRegistry::global().find(split_problem_spec(p.spec).family))
        p.spec = ProblemRegistry::global().with_paths_from(p.spec, files_from);
      if (build) built = ProblemRegistry::global().make(p.spec);
      else ProblemRegistry::global().canonical(p.spec);  // the name and keys at least
    } catch (const InputError& e) {
      std::string hint;  // a problem of a plugin the suite names but that is not here
      if (!suite.plugins_not_found.empty() && !ProblemRegistry::global().find(split_problem_spec(p.spec).family))
        hint = " (the suite's plugins " + join(suite.plugins_not_found) + " are not found from here: give them with --plugin)";
      r.fail(t.get("spec"), at + "spec", e.what() + hint);
    }
    p.label = r.string(t, "label", at + "label", false, default_label(split_problem_spec(p.spec).family));
    check_label(r, t.get("label") ? t.get("label") : &t, at + "label", p.label);
    if (!labels.insert(p.label).second) r.fail(t.get("label") ? t.get("label") : &t, at + "label", "duplicate label " + quote_text(p.label));
    // The report's decision view (docs/multiobjective.md): a front problem's point that meets
    // `pick` with the least of `least`, checked against the problem's objective names.
    if (build)
      for (const char* key : {"pick", "least"}) {  // each checked on its own, so the error names its key
        if (!t.get(key)) continue;
        if (built->objective_count() < 2) r.fail(t.get(key), at + key, "a decision needs a problem with objectives=... (a front)");
        try {
          parse_decision(key == std::string("pick") ? p.pick : "", key == std::string("least") ? p.least : "",
                         built->objective_names(), "decision", "pick", "least");
        } catch (const InputError& e) {
          r.fail(t.get(key), at + key, e.what());
        }
      }
    // Every optimizer that runs on it must accept this problem with every budget (minimum
    // budget, memory, residuals).
    for (std::size_t j = 0; j < suite.optimizers.size() && build; ++j) {
      const auto& o = suite.optimizers[j];
      if (!o.runs_on(p.label)) continue;
      const auto opt = OptimizerRegistry::global().make(o.name, o.options);
      for (const auto b : p.budgets_or(suite.budgets)) {
        try {
          check_run(*built, *opt, Budget{b, std::nullopt, std::nullopt}, kDefaultMaxMemoryBytes);
        } catch (const InputError& e) {
          r.fail(t.get("spec"), at + "spec", "with optimizer " + quote_text(o.label) + " and budget " + std::to_string(b) +
                                                 ": " + e.what());
        }
      }
    }
    suite.problems.push_back(std::move(p));
  }
}

}  // namespace

Suite load_suite(const std::string& path, bool build, const std::string& files_from) {
  Suite suite;
  suite.path = path;
  suite.text = read_text_file(path, "suite");
  const Reader r(path);
  toml::table root;
  try {
    root = toml::parse(suite.text, path);
  } catch (const toml::parse_error& e) {
    std::string msg(e.description());
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + msg);
  }
  r.only_keys(root, "", {"name", "output", "budget", "budgets", "seeds", "paired", "record_evaluations", "targets", "plugins", "problems", "optimizers", "studies"});
  suite.name = r.string(root, "name", "name", false, std::filesystem::path(path).stem().string());
  // Every path in a suite is taken from the suite file's folder (a stored copy: the original's).
  const std::string base = files_from.empty() ? std::filesystem::absolute(path).parent_path().lexically_normal().string() : files_from;
  suite.output = from_suite_folder(r.string(root, "output", "output", false, "results/" + suite.name), base).string();

  read_budgets_and_seeds(root, r, suite);
  read_targets(root, r, suite);
  read_plugins(root, r, base, build, suite);
  const toml::node* opts = read_optimizers(root, r, suite, base, build);
  read_problems(root, r, suite, base, build);
  // The run count, before anything expands or runs: a documented cap, so a typo such as
  // seeds = 100000 on a large grid is refused here, not after minutes and gigabytes.
  {
    std::uint64_t total = 0;
    for (const auto& p : suite.problems)
      for (const auto& o : suite.optimizers)
        if (o.runs_on(p.label)) total += static_cast<std::uint64_t>(p.budgets_or(suite.budgets).size()) * suite.seeds.size();
    if (total > kMaxSuiteRuns)
      r.fail(&root, "seeds", "the suite has " + std::to_string(total) + " runs (problems x optimizers x budgets x seeds); at most " +
                                 std::to_string(kMaxSuiteRuns) + " allowed (split it into several suites)");
  }
  // An optimizer's problem list must name problems of the suite.
  for (std::size_t i = 0; i < suite.optimizers.size(); ++i)
    for (const auto& label : suite.optimizers[i].problems)
      if (std::none_of(suite.problems.begin(), suite.problems.end(), [&](const SuiteProblem& p) { return p.label == label; }))
        r.fail(opts->as_array()->get(i)->as_table()->get("problems"), "optimizers[" + std::to_string(i) + "].problems",
               "unknown problem label " + quote_text(label));
  suite_detail::load_studies(root, r, suite, build);
  return suite;
}

std::string runs_signature(const Suite& suite) {
  nlohmann::json j;
  for (const auto& p : suite.problems) {
    j["problems"].push_back({p.label, ProblemRegistry::global().canonical(p.spec)});
    if (!p.budgets.empty()) j["problems"].back().push_back(p.budgets);  // (absent: signatures of earlier suites unchanged)
  }
  for (const auto& o : suite.optimizers) {
    nlohmann::json options = nlohmann::json::array();
    for (const auto& kv : o.options) options.push_back({kv.key, kv.value});
    j["optimizers"].push_back({o.label, o.name, options, o.problems});  // (a plugin path may move)
  }
  j["budgets"] = suite.budgets;
  j["seeds"] = suite.seeds;
  j["paired"] = suite.paired;
  j["targets"] = {suite.targets.values, suite.targets.rule, suite.targets.count};
  return j.dump();
}

std::string default_label(std::string name) {
  for (auto& c : name)
    if (!label_char(c)) c = '-';
  return name;
}

std::vector<SuiteRun> expand(const Suite& suite) {
  std::vector<SuiteRun> runs;
  for (const auto& p : suite.problems)
    for (const auto& o : suite.optimizers) {
      if (!o.runs_on(p.label)) continue;
      const auto& budgets = p.budgets_or(suite.budgets);
      for (std::size_t b = 0; b < budgets.size(); ++b)
        for (const auto s : suite.seeds) {
          SuiteRun r{runs.size(), &p, &o, budgets[b], b, s, {}};
          r.dir = std::filesystem::path("runs") / p.label / o.label / ("b" + std::to_string(budgets[b])) /
                  ("s" + std::to_string(s));
          runs.push_back(r);
        }
    }
  return runs;
}

}  // namespace gaintune::suites

namespace gaintune::suites {

bool real_folder_chain(const std::filesystem::path& out_dir, const std::filesystem::path& rel, const std::string& what) {
  std::filesystem::path at = out_dir;
  for (const auto& part : rel) {
    at /= part;
    struct stat st {};
    if (::lstat(at.c_str(), &st) != 0) return false;
    if (S_ISLNK(st.st_mode))
      throw InputError(what + " " + quote_path(at.string()) + ": is a symbolic link; a suite's folders are real directories (remove it)");
    if (!S_ISDIR(st.st_mode)) throw InputError(what + " " + quote_path(at.string()) + ": not a directory (remove it)");
  }
  results::check_no_links(at, what);  // and the unit's own files are no links either
  return true;
}

DeclaredRun check_declared_run(const std::filesystem::path& out_dir, const SuiteRun& run, const std::string& canonical_spec,
                               results::StoredRun* stored) {
  const auto at = out_dir / run.dir;
  if (!real_folder_chain(out_dir, run.dir, "run folder") || !is_complete_run(at)) return DeclaredRun::absent;
  const std::string where = "run folder " + quote_path(at.string());
  results::StoredRun files = results::read_run(at, "run folder");
  const results::SuiteIdentity declared{run.problem->label, run.optimizer->label, run.budget, run.seed};
  const std::optional<results::SuiteIdentity>& found = files.decoded.extras.suite;
  if (found != declared)
    throw InputError(where + ": holds the run " + (found ? results::suite_json(*found).dump() : std::string("of no suite")) +
                     ", not the one the suite declares there " + results::suite_json(declared).dump() +
                     " (a copied or moved folder? remove it)");
  // The recorded spec in today's canonical form (a spec recorded by an earlier version may
  // list parameters the canonical form now leaves out).
  std::string recorded;
  try {
    recorded = ProblemRegistry::global().canonical(files.decoded.run.problem);
  } catch (const std::exception&) {
    recorded = files.decoded.run.problem;
  }
  if (recorded != canonical_spec)
    throw InputError(where + ": its problem is not the suite's (" + spec_difference(recorded, canonical_spec) +
                     "; here = the run's result.json, there = the suite; a run of another suite? remove it)");
  if (stored) *stored = std::move(files);
  return DeclaredRun::complete;
}

std::string stored_suite_origin(const std::filesystem::path& dir) {
  std::error_code ec;
  const auto manifest = dir / "manifest.json";
  if (!std::filesystem::is_regular_file(manifest, ec)) {
    // A suite not finished yet has no manifest: the origin its runner wrote beside suite.toml.
    const auto origin = dir / kSuiteOriginFile;
    if (!std::filesystem::is_regular_file(origin, ec)) return "";
    std::string text = read_text_file(origin.string(), "suite", 8192, false);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return std::filesystem::path(text).parent_path().string();
  }
  const nlohmann::json m = read_json_file(manifest.string(), "suite", "manifest.json");
  if (!m.is_object() || !m.contains("suite_file") || !m.at("suite_file").is_string()) return "";
  return std::filesystem::path(m.at("suite_file").get<std::string>()).parent_path().string();
}

SuiteOutput read_suite_output(const std::filesystem::path& dir, const std::string& what) {
  const auto file = dir / "suite.toml";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(what + ": " + quote_path(dir.string()) + ": no suite.toml (not a suite's output directory?)");
  SuiteOutput out;
  out.dir = dir;
  out.suite = load_suite(file.string(), false, stored_suite_origin(dir));
  out.declared = expand(out.suite);
  std::vector<results::StoredRun> stored;
  const auto states = check_declared_runs(dir, out.suite, out.declared, &stored);
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i] == DeclaredRun::complete) {
      out.complete.push_back(&out.declared[i]);
      out.stored.push_back(std::move(stored[i]));
    }
  return out;
}

std::vector<DeclaredRun> check_declared_runs(const std::filesystem::path& out_dir, const Suite& suite,
                                             const std::vector<SuiteRun>& runs, std::vector<results::StoredRun>* stored) {
  std::map<std::string, std::string> canonical;  // by problem label
  for (const auto& p : suite.problems) canonical[p.label] = ProblemRegistry::global().canonical(p.spec);
  std::vector<DeclaredRun> states;
  if (stored) stored->assign(runs.size(), {});
  for (std::size_t i = 0; i < runs.size(); ++i)
    states.push_back(check_declared_run(out_dir, runs[i], canonical.at(runs[i].problem->label), stored ? &(*stored)[i] : nullptr));
  return states;
}

}  // namespace gaintune::suites
