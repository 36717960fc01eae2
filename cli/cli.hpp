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
#include "suites/plugins.hpp"
#include "suites/run_driver.hpp"
#include "util/json_file.hpp"

namespace gaintune::cli {

// The commands are thin: the work is the suite library's (suites/).
using namespace gaintune::suites;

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
/// "gaintune ARGS..." of the command being run (for manifests).
const std::string& current_command_line();
/// A message on one line, cut to `max` characters (an argument can be 100 KB).
std::string one_line(std::string msg, std::size_t max = 300);
/// The first word of `args` that is neither an option nor the value of a global option: the
/// command the user meant ("" if there is none).
std::string command_word(const std::vector<std::string>& args);
/// Prints an input error's line on `err` (under MPI: once, from rank 0) and returns status 2.
int bad_input(std::ostream& err, const std::string& line);
/// Sets current_command_line() to "gaintune ARGS..." (run() does, before parsing).
void set_current_command_line(const std::vector<std::string>& args);

/// The options every command takes: --plugin, --plugin-dir, --simd, --capping (cli/globals.cpp).
struct GlobalOptions {
  std::vector<std::string> plugins, plugin_dirs;
  std::string simd, capping;
  void add(CLI::App& app);
  /// Checks and applies them (InputError for a bad value), then loads the plugins.
  void apply() const;
};
/// The first flag of `app` or its command given an empty value ("" if none).
std::string empty_value_flag(const CLI::App& app);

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
