#pragma once
// The run driver: one optimisation run as `tune` and `rerun` perform it, and the Python
// package's `tune` (so its files are the CLI's byte for byte).
#include <nlohmann/json.hpp>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/parse.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::suites {

/// One optimisation run: build, check, lock the output directory, run, report, write the unit.
struct RunRequest {
  std::string problem;    // spec as given (canonicalised by the registry)
  std::string optimizer;  // registry name, e.g. "fofa+ceres"
  std::vector<KeyValue> options;
  std::uint64_t max_evals = 2500;
  std::optional<double> target, max_seconds;
  std::uint64_t seed = 1, run = 0;
  int threads = 1;  // 0 = all cores
  double max_memory_bytes = 0.0;
  std::string out;
  bool quiet = false;
  bool record_evaluations = false;  // evaluations.csv: every evaluation's f (docs/bbob.md)
  std::string label = "tune";  // progress and manifest
  // A rerun of a suite's run or of a study's tune cell: its identity, kept in result.json.
  std::optional<results::SuiteIdentity> suite;
  nlohmann::json study;  // null: not a study's cell
  std::vector<results::PluginRecord> plugins;  // the plugins it recorded (RunOrigin::recorded_plugins)
};
/// The request that repeats the run of a result.json (`gaintune rerun`, docs/experiments.md):
/// its canonical problem and optimizer specs, seed, run index, budget, the identity block of a
/// suite's run or a study's cell, its plugins and input files (checked: InputError when one is
/// missing or changed), and evaluations.csv again when the run recorded it. Threads, out and
/// quiet are the caller's.
RunRequest rerun_request(const std::string& result_file);
/// Runs the request; 0 (errors are exceptions: InputError for bad input).
int execute_run(const RunRequest& request, std::ostream& out);
/// The same run and files, returning the result. With `problem` the run minimises that object
/// (a problem defined in Python) instead of building request.problem; with `optimizer` that one.
RunResult execute_run_result(const RunRequest& request, std::ostream& out, const Problem* problem = nullptr,
                             Optimizer* optimizer = nullptr, results::RunExtras* extra_out = nullptr);
/// InputError unless `out_dir` may receive a new run of tune or rerun: it must not hold a
/// finished run (a COMPLETE marker), a suite's output, or lie inside a suite's runs/.
void check_new_run_directory(const std::filesystem::path& out_dir);

}  // namespace gaintune::suites
