#include "suites/plugins.hpp"

#include <filesystem>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "util/files.hpp"

namespace gaintune::suites {

namespace {

/// A registry origin that is a plugin file (the loader records canonical absolute paths; the
/// others are "builtin" and "python", algorithms registered from Python).
bool is_plugin_file(const std::string& origin) { return !origin.empty() && origin.front() == '/'; }

/// SHA-256 of a plugin file, once per file and process (a run's plugin does not change under it).
const std::string& file_sha256(const std::string& file) {
  static std::map<std::string, std::string> cache;
  if (const auto it = cache.find(file); it != cache.end()) return it->second;
  return cache[file] = sha256_hex(read_text_file(file, "plugin", std::size_t{1} << 30, false));
}

/// Every plugin file the registries hold entries from.
std::set<std::string> loaded_plugin_files() {
  std::set<std::string> files;
  for (const auto* e : OptimizerRegistry::global().entries())
    if (is_plugin_file(e->origin)) files.insert(e->origin);
  for (const auto* e : ProblemRegistry::global().entries())
    if (is_plugin_file(e->origin)) files.insert(e->origin);
  return files;
}

}  // namespace

std::vector<results::PluginRecord> run_plugins(const std::string& problem_spec, const std::string& optimizer_spec) {
  std::map<std::string, std::vector<std::string>> provides;  // file -> what the run takes from it
  const std::string problem = ProblemRegistry::global().origin_of(problem_spec);
  const std::string optimizer = OptimizerRegistry::global().origin_of(optimizer_spec);
  if (is_plugin_file(problem)) provides[problem].push_back("problem:" + split_problem_spec(problem_spec).family);
  if (is_plugin_file(optimizer))
    provides[optimizer].push_back("optimizer:" + OptimizerRegistry::split_spec(optimizer_spec).first);
  std::vector<results::PluginRecord> out;
  for (const auto& [f, what] : provides) out.push_back({f, file_sha256(f), what});
  return out;
}

void ensure_plugins(const std::vector<results::PluginRecord>& plugins, const std::string& where) {
  for (const auto& p : plugins) {
    bool found = false;
    for (const auto& f : loaded_plugin_files()) found = found || file_sha256(f) == p.sha256;
    if (found) continue;
    std::error_code ec;
    const std::string recorded = "sha256 " + p.sha256;
    if (!std::filesystem::is_regular_file(p.file, ec))
      throw InputError(where + ": the run used the plugin " + quote_path(p.file) + " (" + recorded +
                       "), which does not exist (give that library with --plugin)");
    if (const std::string& now = file_sha256(p.file); now != p.sha256)
      throw InputError(where + ": the plugin " + quote_path(p.file) + " has changed since the run (sha256 " + now + " now, " +
                       recorded + " then; give the run's library with --plugin)");
    load_plugin(p.file);
  }
}

void ensure_problem_plugins(const std::vector<results::PluginRecord>& plugins, const std::string& where) {
  std::vector<results::PluginRecord> needed;
  for (const auto& p : plugins)
    if (p.provides_problem()) needed.push_back(p);
  ensure_plugins(needed, where);
}

}  // namespace gaintune::suites
