#pragma once
// The `gaintune` command line. Every command reports bad input as one line on stderr
// ("gaintune: error: ...") and exits with status 2; CLI11's own parse errors included.
#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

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

}  // namespace gaintune::cli
