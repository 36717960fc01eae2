#pragma once
// The `gaintune` command line. Every command reports bad input as one line on stderr
// ("gaintune: error: ...") and exits with status 2; CLI11's own parse errors included.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "core/options.hpp"
#include "core/parse.hpp"

namespace gaintune::cli {

/// Runs the CLI; returns the process exit status.
int run(int argc, char** argv);
/// Same with explicit streams (tests).
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Each command registers its options on `app` and returns the action to run after parsing.
using Action = std::function<int(std::ostream& out, std::ostream& err)>;
Action add_simulate(CLI::App& app);
Action add_list(CLI::App& app);
Action add_tune(CLI::App& app);
Action add_optimizers(CLI::App& app);
Action add_problems(CLI::App& app);
Action add_rerun(CLI::App& app);
Action add_run(CLI::App& app);
Action add_report(CLI::App& app);
Action add_compare(CLI::App& app);
Action add_results(CLI::App& app);
/// An option schema as JSON / as an indented table (the registries' listings, `list`).
nlohmann::json schema_json(const std::vector<OptionSpec>& specs);
void print_schema(std::ostream& out, const std::vector<OptionSpec>& specs);
/// The JSON document in the file `path` (read_text_file names `flag` if it cannot be read);
/// InputError "WHERE: not JSON (...)" if it does not parse.
nlohmann::json read_json_file(const std::string& path, const std::string& flag, const std::string& where);
/// "gaintune ARGS..." of the command being run (for manifests).
const std::string& current_command_line();
/// The directory of the plot scripts ($GAINTUNE_ANALYSIS_DIR or the source tree's analysis/).
std::string analysis_dir();
/// Runs Debian's python3 with `args` (a plot script and its arguments), stdout discarded;
/// std::runtime_error naming the script and its exit status if it fails.
void run_python(const std::vector<std::string>& args);

/// One optimisation run as `tune` and `rerun` perform it: build, check, lock the output
/// directory, run, report, write the unit.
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
  std::string label = "tune";  // progress and manifest
  std::string block_name;      // rerun of a suite's run or a study's cell: "suite" or "study",
  nlohmann::json block;        // and its identity block, kept in result.json
};
int execute_run(const RunRequest& request, std::ostream& out);
/// The same run and files, returning the result (the Python package's `tune`, so its files are
/// the CLI's byte for byte). With `problem` the run minimises that object (a problem defined
/// in Python) instead of building request.problem.
RunResult execute_run_result(const RunRequest& request, std::ostream& out, const Problem* problem = nullptr,
                             Optimizer* optimizer = nullptr, nlohmann::json* extra_out = nullptr);
/// `gaintune report DIR [--out REPORT_DIR] [--ioh IOH_DIR] [--quiet]`; returns the exit status.
int run_report(const std::string& dir_text, const std::string& out_text, const std::string& ioh, bool quiet,
               std::ostream& out);
/// InputError unless `out_dir` may receive a new run of tune or rerun: it must not hold a
/// finished run (a COMPLETE marker), a suite's output, or lie inside a suite's runs/.
void check_new_run_directory(const std::filesystem::path& out_dir);

// Numeric flags are parsed by us, not by CLI11: CLI11 wraps "-1" into 2^64 - 1 for an
// unsigned target, clamps 2^64, says "not in range" for "abc" and prints range bounds as
// 309-digit numbers. These give one message style ("--seed: '-1' is not an integer in [0, ...]").
CLI::Option* add_uint_flag(CLI::App* cmd, const std::string& flag, std::uint64_t& target, std::uint64_t lo,
                           std::uint64_t hi, const std::string& help);
CLI::Option* add_real_flag(CLI::App* cmd, const std::string& flag, double& target, double lo, double hi,
                           const std::string& help);
CLI::Option* add_real_flag(CLI::App* cmd, const std::string& flag, std::optional<double>& target, double lo, double hi,
                           const std::string& help);

}  // namespace gaintune::cli
