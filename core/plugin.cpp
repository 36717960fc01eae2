#include "core/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"

namespace gaintune {

namespace {

/// Plugins already loaded, by (registry, canonical path): loading the same file again (say
/// through GAINTUNE_PLUGIN_PATH and --plugin) is a no-op that returns the same names.
std::map<std::pair<const OptimizerRegistry*, std::string>, std::vector<std::string>>& loaded() {
  static std::map<std::pair<const OptimizerRegistry*, std::string>, std::vector<std::string>> m;
  return m;
}

}  // namespace

std::vector<std::string> load_plugin(const std::string& path, OptimizerRegistry* registry) {
  OptimizerRegistry& target = registry ? *registry : OptimizerRegistry::global();
  const std::string where = "plugin " + quote_text(path);
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec)) throw InputError(where + ": no such file");
  // dlopen gets the absolute path that was checked: a bare name would make it search the
  // library path (LD_LIBRARY_PATH, the cache) and load some other file.
  const std::string file = std::filesystem::canonical(path, ec).string();
  if (ec) throw InputError(where + ": " + ec.message());
  const auto key = std::make_pair(static_cast<const OptimizerRegistry*>(&target), file);
  if (const auto it = loaded().find(key); it != loaded().end()) return it->second;
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    std::string msg = ::dlerror();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(where + ": cannot load: " + msg);
  }
  using Entry = const gaintune_plugin_v1* (*)();
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, "gaintune_plugin_entry"));
  if (!entry) {
    ::dlclose(handle);
    throw InputError(where + ": no symbol 'gaintune_plugin_entry' (not a gaintune plugin?)");
  }
  const gaintune_plugin_v1* info = entry();
  if (!info || info->abi_version != GAINTUNE_PLUGIN_ABI_VERSION) {
    const std::string got = info ? std::to_string(info->abi_version) : "none";
    ::dlclose(handle);
    throw InputError(where + ": plugin ABI version " + got + ", this gaintune supports " +
                     std::to_string(GAINTUNE_PLUGIN_ABI_VERSION) + " (rebuild the plugin against this gaintune)");
  }
  std::vector<std::string> added;
  {
    OptimizerRegistry staging;
    try {
      if (info->register_optimizers) info->register_optimizers(&staging);
      for (const auto* e : staging.entries()) added.push_back(e->name);
      target.merge(staging, file);
    } catch (const InputError&) {
      // `staging` holds functions from the library: destroy it before unloading.
      staging = OptimizerRegistry{};
      ::dlclose(handle);
      throw;
    }
  }
  // The handle stays open: the registered factories live in the library.
  loaded()[key] = added;
  return added;
}

std::vector<std::string> load_plugin_dir(const std::string& dir, OptimizerRegistry* registry) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError("plugin directory " + quote_text(dir) + ": not a directory");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> added;
  for (const auto& f : files) {
    const auto names = load_plugin(f, registry);
    added.insert(added.end(), names.begin(), names.end());
  }
  return added;
}

std::vector<std::string> plugin_dirs_from_env() {
  const char* env = std::getenv("GAINTUNE_PLUGIN_PATH");
  std::vector<std::string> dirs;
  if (!env) return dirs;
  for (const auto& d : split(env, ':'))
    if (!d.empty()) dirs.push_back(d);
  return dirs;
}

}  // namespace gaintune
