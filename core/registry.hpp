#pragma once
// Registries of optimizers and problems by stable lowercase names (Nevergrad style). Entries
// register themselves from their own source file (a static OptimizerRegistrar or
// ProblemRegistrar, below) or from a plugin loaded at run time (core/plugin.hpp); no core file
// lists them.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "optimizer.hpp"
#include "options.hpp"
#include "parse.hpp"
#include "problem.hpp"

namespace gaintune {

struct OptimizerEntry {
  std::string name;     // e.g. "fofa", "nlopt:LN_BOBYQA"
  std::string summary;  // one line
  std::vector<OptionSpec> options;
  std::function<std::unique_ptr<Optimizer>(const std::vector<KeyValue>& options)> make;
  std::string origin = "builtin";  // or the plugin's path
};

/// A composite suffix such as "+ceres": "A+ceres" builds A, then wraps it. Options whose key
/// starts with `option_prefix` (e.g. "ceres.") or is one of the composite's own go to the
/// wrapper (prefix stripped); the rest go to A.
struct CompositeEntry {
  std::string suffix;
  std::string option_prefix;
  std::string summary;
  std::vector<OptionSpec> options;  // the wrapper's own options (listed with the prefix or bare)
  std::function<std::unique_ptr<Optimizer>(std::unique_ptr<Optimizer> base, const std::vector<KeyValue>& options)> wrap;
};

class OptimizerRegistry {
 public:
  /// The process-wide registry (self-registration and plugins add to it).
  static OptimizerRegistry& global();

  /// InputError if the name is taken (naming both origins) or empty.
  void add(OptimizerEntry entry);
  void add_composite(CompositeEntry entry);
  const OptimizerEntry* find(const std::string& name) const;
  /// Entries sorted by name.
  std::vector<const OptimizerEntry*> entries() const;
  const std::vector<CompositeEntry>& composites() const { return composites_; }
  /// Builds "name" or "name+suffix" with options; InputError naming the allowed names. The
  /// option `start` (a warm start) is every optimizer's: it goes to Optimizer::set_start.
  std::unique_ptr<Optimizer> make(const std::string& name, const std::vector<KeyValue>& options = {}) const;
  /// Builds from a spec string "name[:key=value,...]" (Optimizer::spec). The options part is
  /// the text after the last ':' when it holds a '=' (NLopt names contain ':' themselves).
  std::unique_ptr<Optimizer> make_spec(const std::string& spec) const;
  /// The name and options of a spec string (see make_spec).
  static std::pair<std::string, std::vector<KeyValue>> split_spec(const std::string& spec);
  /// Moves every entry of `other` into this registry (duplicates: InputError, nothing moved).
  void merge(OptimizerRegistry& other, const std::string& origin);
  /// The origin ("builtin" or a plugin's path) of the optimizer a spec names (a composite:
  /// its base's); "" if none.
  std::string origin_of(const std::string& spec) const;

 private:
  std::unique_ptr<Optimizer> make_without_start(const std::string& name, const std::vector<KeyValue>& options) const;
  std::map<std::string, OptimizerEntry> entries_;
  std::vector<CompositeEntry> composites_;
};

struct ProblemEntry {
  std::string name;  // e.g. "pvtol", "bbob", "sphere"
  std::string summary;
  std::vector<OptionSpec> params;
  std::function<std::unique_ptr<Problem>(const std::vector<KeyValue>& params)> make;
  /// Optional: for a parameter that the other values make meaningless (PID's T when
  /// plant=lag), the variants it applies to ("plant=fotd, sotd"); "" when it applies. `values`
  /// holds every parameter's text (defaults filled in). Such a parameter is refused when given
  /// and left out of the canonical spec.
  std::function<std::string(const std::string& param, const std::map<std::string, std::string>& values)> applies_to = nullptr;
  /// Optional: the memory the problem will hold, in bytes, estimated from the parameters'
  /// texts before it is built (PVTOL: its signal grids, one set per scenario), so that a spec
  /// too large for the limit is refused before the allocation, not by the kernel's OOM killer.
  /// A text that does not parse may be ignored (the builder reports it).
  std::function<double(const std::map<std::string, std::string>& values)> memory_estimate = nullptr;
  /// True for problems whose report has metrics (closed loops): the registry adds the
  /// parameters require, objectives and reference (core/goals.hpp) and wraps what make builds.
  bool metric_goals = false;
  std::string origin = "builtin";  // or the plugin's path
};

class ProblemRegistry {
 public:
  static ProblemRegistry& global();
  void add(ProblemEntry entry);
  const ProblemEntry* find(const std::string& name) const;
  std::vector<const ProblemEntry*> entries() const;
  /// Builds "NAME[:key=value,...]"; InputError naming the allowed names, or when the entry's
  /// memory estimate exceeds `max_memory_bytes` (checked before building). The problem's
  /// spec() is set to canonical(spec).
  std::unique_ptr<Problem> make(const std::string& spec, double max_memory_bytes = kDefaultMaxMemoryBytes) const;
  /// "NAME:every=parameter,..." in schema order, defaults filled in and values in canonical
  /// form (reals shortest round-trip, booleans true/false): two specs that build the same
  /// problem have the same canonical string. InputError as make().
  std::string canonical(const std::string& spec) const;
  /// Moves every entry of `other` into this registry (duplicates: InputError naming both
  /// origins, nothing moved).
  void merge(ProblemRegistry& other, const std::string& origin);
  /// The files a spec names (its `path` parameters that are set), absolute, in schema order.
  std::vector<std::string> input_files(const std::string& spec) const;
  /// The spec with its relative `path` parameters taken relative to `base_dir` (a suite file's
  /// folder) instead of the working directory; other text unchanged.
  std::string with_paths_from(const std::string& spec, const std::string& base_dir) const;
  /// The origin ("builtin" or a plugin's path) of the family a spec names; "" if none.
  std::string origin_of(const std::string& spec) const;

 private:
  std::map<std::string, ProblemEntry> entries_;
};

/// The family a problem spec names and the text of its parameters ("" when none): the spec is
/// "FAMILY[:key=value,...]", where FAMILY is a registered name ("pvtol") or, for a problem
/// defined in Python and registered by gaintune.register_problem, "python:NAME" (docs/python.md).
/// `has_params` is set when a ':' follows the family.
struct ProblemSpecParts {
  std::string family;
  std::string params;
  bool has_params = false;
};
ProblemSpecParts split_problem_spec(const std::string& spec);
/// The prefix of the families of problems defined in Python ("python:").
inline constexpr const char* kPythonProblemPrefix = "python:";

/// Where two problem specs differ, for a message: "parameter 'require' is 'a<1' here, 'a<2'
/// there" (the first key, in the order of `here`, whose value differs or is missing), or the
/// names when they differ; "" when they are equal.
std::string spec_difference(const std::string& here, const std::string& there);

/// Static self-registration helpers (one object per source file).
struct OptimizerRegistrar {
  explicit OptimizerRegistrar(OptimizerEntry entry) { OptimizerRegistry::global().add(std::move(entry)); }
};
struct CompositeRegistrar {
  explicit CompositeRegistrar(CompositeEntry entry) { OptimizerRegistry::global().add_composite(std::move(entry)); }
};
struct ProblemRegistrar {
  explicit ProblemRegistrar(ProblemEntry entry) { ProblemRegistry::global().add(std::move(entry)); }
};

/// Convenience for entries whose optimizer is built from an options struct with a table:
/// T::table() is an OptionTable<T>, Opt(T) constructs the optimizer.
template <class Opt, class T>
OptimizerEntry make_entry(const std::string& name, const std::string& summary, T defaults = T{}) {
  OptimizerEntry e;
  e.name = name;
  e.summary = summary;
  e.options = T::table(name).schema(defaults);
  e.make = [name, defaults](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
    T options = defaults;
    T::table(name).set_all(options, kvs);
    return std::make_unique<Opt>(options, name);
  };
  return e;
}

}  // namespace gaintune
