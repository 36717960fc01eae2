#pragma once
// Run-time plugins: a shared library that adds optimizers and problems to the registries
// (docs/extending.md).
//
// Entry point (C linkage, so the symbol name is stable):
//     extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void);
// returning a pointer to a static struct. Version rule: `abi_version` is the first member of
// every version of the struct and must equal GAINTUNE_PLUGIN_ABI_VERSION of the loading
// gaintune. It is bumped whenever the struct, OptimizerRegistry, OptimizerEntry, Optimizer,
// EvaluationContext or Rng change incompatibly; a plugin built against another version is
// refused (rebuild it). The plugin links against libgaintune_core.so (the registry, context and
// RNG live there) and must be built with the same compiler and standard library.
//
// `register_optimizers` receives a gaintune::OptimizerRegistry* and `register_problems` a
// gaintune::ProblemRegistry* (as void*; either may be null) — staging registries: the loader
// merges them into the global ones afterwards and refuses duplicate names (nothing of the plugin
// is added then). A plugin registers through these functions only, never through static
// registrars (core/registry.hpp), which would bypass the checks.
#include <cstdint>
#include <string>
#include <vector>

#define GAINTUNE_PLUGIN_ABI_VERSION 11u  // 2: min_budget, memory_estimate, check_problem; 3: constraints (tell gets violations); 4: caps (exact capping); 5: AskTellOptimizer::tell_objectives and set_objectives (a vector tell for fronts); 6: the narrow Problem interface (Capabilities, PointRequest, BatchRequest); 7: problem plugins (register_problems, ProblemEntry::origin); 8: Line::right_axis, plugin problems behind the boundary (core/plugin_guard.hpp); 9: warm starts (Optimizer::start, supports_start, AskTellOptimizer::start_point); 10: PointReporter without metric_values_batch (3 virtuals); 11: one evaluation virtual (evaluate_point; evaluate non-virtual), reference points, reference objectives and the true front declared in Capabilities, ForwardingProblem without evaluate_batch (5 virtuals)

extern "C" {
struct gaintune_plugin_v1 {
  std::uint32_t abi_version;  // GAINTUNE_PLUGIN_ABI_VERSION; always the first member
  const char* name;           // the plugin's name
  const char* description;    // one line
  void (*register_optimizers)(void* registry);  // adds entries to a gaintune::OptimizerRegistry
  void (*register_problems)(void* registry);    // adds entries to a gaintune::ProblemRegistry
};
}

namespace gaintune {

class OptimizerRegistry;
class ProblemRegistry;

/// Loads one plugin into `optimizers` and `problems` (the global registries by default) and
/// returns the names it added (optimizers, then problems). InputError (one line, naming the
/// file) if it cannot be opened, lacks the entry point, has another ABI version, or registers a
/// name that already exists; nothing is added then. Loading the same file again is a no-op.
std::vector<std::string> load_plugin(const std::string& path, OptimizerRegistry* optimizers = nullptr,
                                     ProblemRegistry* problems = nullptr);
/// Loads every "*.so" in `dir`, in name order.
std::vector<std::string> load_plugin_dir(const std::string& dir, OptimizerRegistry* optimizers = nullptr,
                                         ProblemRegistry* problems = nullptr);
/// InputError naming `where` unless `file` is a whole ELF shared object for this machine (the
/// header, the program and section header tables and every loadable segment inside the file):
/// the check every library gaintune dlopens passes first (plugins, FMU binaries).
void check_shared_object(const std::string& file, const std::string& where);
/// Directories in the environment variable GAINTUNE_PLUGIN_PATH (colon-separated).
std::vector<std::string> plugin_dirs_from_env();

}  // namespace gaintune
