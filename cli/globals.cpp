// The options every command takes (cli/cli.hpp, GlobalOptions): plugins, the SIMD path, capping.
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/plugin.hpp"
#include "problems/closed_loop/simd.hpp"

namespace gaintune::cli {

void GlobalOptions::add(CLI::App& app) {
  // Plugins: --plugin FILE, --plugin-dir DIR (both repeatable) and $GAINTUNE_PLUGIN_PATH.
  app.add_option("--plugin", plugins, "Load an optimizer plugin (.so) before running the command")->type_name("FILE");
  app.add_option("--plugin-dir", plugin_dirs, "Load every *.so plugin in this directory")->type_name("DIR");
  // Lockstep batches: the instruction set (results are the same bits on every path).
  app.add_option("--simd", simd,
                 "SIMD path of closed-loop batches: auto, scalar, sse2, avx2, avx512 (default: $GAINTUNE_SIMD, else auto)")
      ->type_name("PATH");
  // Exact capping of incumbent comparisons (docs/optimizers.md, "Capping"): same results.
  app.add_option("--capping", capping,
                 "Exact capping for random search, PSO and DE: on, off (default: $GAINTUNE_CAPPING, else on; results are the same)")
      ->type_name("on|off");
}

void GlobalOptions::apply() const {
  if (!simd.empty()) closed_loop::set_simd_path(closed_loop::parse_simd_path(simd, "--simd"));
  if (!capping.empty() && capping != "on" && capping != "off")
    throw InputError("--capping: " + quote_text(capping) + " not allowed (allowed: on, off)");
  if (!capping.empty()) set_default_capping(capping == "on");
  if (const char* env = std::getenv("GAINTUNE_CAPPING"); capping.empty() && env && std::string(env) != "on" &&
                                                         std::string(env) != "off")
    throw InputError("GAINTUNE_CAPPING: " + quote_text(env) + " not allowed (allowed: on, off)");
  closed_loop::simd_path();  // a bad GAINTUNE_SIMD is an input error before anything runs
  for (const auto& dir : plugin_dirs_from_env()) load_plugin_dir(dir);
  for (const auto& dir : plugin_dirs) load_plugin_dir(dir);
  for (const auto& file : plugins) load_plugin(file);
}

std::string empty_value_flag(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  for (const CLI::App* scope : std::vector<const CLI::App*>{&app, subs.empty() ? nullptr : subs.front()})
    if (scope)
      for (const CLI::Option* opt : scope->get_options())
        if (opt->count() > 0 && opt->get_type_size_max() > 0)
          for (const auto& value : opt->results())
            if (value.empty()) return opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front();
  return "";
}

}  // namespace gaintune::cli
