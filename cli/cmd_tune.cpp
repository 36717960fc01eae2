// `gaintune tune`: one optimisation run of a registered optimizer on a registered problem.
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <ostream>

#include "core/parallel.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "core/toml_options.hpp"
#include "cli/cli.hpp"
#include "suites/run_io.hpp"

namespace gaintune::cli {
namespace {

struct TuneArgs {
  std::string problem = "pvtol";
  std::string optimizer = "fofa";
  std::vector<std::string> opts;
  std::optional<std::string> opt_file;
  std::uint64_t budget = 2500;
  std::uint64_t seed = 1, run = 0;
  std::uint64_t threads = 1;
  std::optional<double> target, max_seconds;
  double max_memory_mib = kDefaultMaxMemoryBytes / (1024.0 * 1024.0);
  std::string out;
  bool quiet = false, record = false;
};

int run_tune(const TuneArgs& a, std::ostream& out) {
  // Options from a TOML file first, then --opt: --opt overrides the file (a layer on top of it,
  // like a command line over a config file); a key twice within one of them is refused.
  std::vector<KeyValue> opts = a.opt_file ? options_from_toml(read_text_file(*a.opt_file, "options file"), *a.opt_file) : std::vector<KeyValue>{};
  std::vector<KeyValue> flags;
  for (const auto& o : a.opts) flags.push_back(parse_key_value(o, "--opt"));
  check_unique_keys(flags, "--opt");
  for (const auto& kv : flags) {
    const auto it = std::find_if(opts.begin(), opts.end(), [&](const KeyValue& o) { return o.key == kv.key; });
    if (it != opts.end()) it->value = kv.value;
    else opts.push_back(kv);
  }
  RunRequest req;
  req.problem = a.problem;
  req.optimizer = a.optimizer;
  req.options = opts;
  req.max_evals = a.budget;
  req.target = a.target;
  req.max_seconds = a.max_seconds;
  req.seed = a.seed;
  req.run = a.run;
  req.threads = static_cast<int>(a.threads);
  req.max_memory_bytes = a.max_memory_mib * 1024.0 * 1024.0;
  req.out = a.out;
  req.quiet = a.quiet;
  req.record_evaluations = a.record;
  return execute_run(req, out);
}

}  // namespace

Action add_tune(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  auto* cmd = app.add_subcommand("tune", "Minimise a problem with an optimizer; write result.json and trace.csv");
  cmd->add_option("--problem", a->problem, "NAME[:key=value,...], e.g. pvtol:controller=hob,gains=paper (see 'gaintune problems')")
      ->capture_default_str();
  cmd->add_option("--optimizer", a->optimizer, "registry name, e.g. fofa, cmaes, nlopt:LN_BOBYQA, fa+ceres (see 'gaintune optimizers')")
      ->capture_default_str();
  cmd->add_option("--opt", a->opts, "optimizer option key=value")->type_name("K=V ...");
  cmd->add_option("--opt-file", a->opt_file, "optimizer options from a TOML file (tables give dotted keys, e.g. [ceres])")
      ->type_name("FILE");
  constexpr auto kMaxU64 = std::numeric_limits<std::uint64_t>::max();
  constexpr double kMaxReal = std::numeric_limits<double>::max();
  add_uint_flag(cmd, "--budget", a->budget, 1, 1000000000000, "objective evaluations");
  add_uint_flag(cmd, "--seed", a->seed, 0, kMaxU64, "master seed");
  add_uint_flag(cmd, "--run", a->run, 0, kMaxU64, "run index (with the seed, determines every random stream)");
  add_uint_flag(cmd, "--threads", a->threads, 0, 1024, "evaluation threads (0 = all cores); results do not depend on it");
  add_real_flag(cmd, "--target", a->target, -kMaxReal, kMaxReal, "stop once best f <= target");
  add_real_flag(cmd, "--max-seconds", a->max_seconds, 1e-6, kMaxReal,
                "wall-clock limit, checked between evaluations (makes results machine-dependent)");
  add_real_flag(cmd, "--max-memory", a->max_memory_mib, 1.0, 1e9,
                "refuse runs whose estimated memory exceeds this many MiB");
  cmd->add_option("--out", a->out, "directory for result.json, trace.csv, manifest.json")->required();
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->add_flag("--record-evaluations", a->record, "also write evaluations.csv, every evaluation's f (COCO's data format: docs/bbob.md)");
  return [a](std::ostream& out, std::ostream&) { return run_tune(*a, out); };
}

}  // namespace gaintune::cli
