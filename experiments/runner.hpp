#pragma once
// The suite runner: expands a suite into runs, executes the pending ones (in parallel across
// runs, or with parallel batches inside each run when there are fewer runs than threads), and
// writes each run as a unit (core/run_dir.hpp) under OUT/runs/PROBLEM/OPTIMIZER/bBUDGET/sSEED/.
// OUT/suite.toml (a copy of the suite) is written first; OUT/manifest.json (hash of the suite,
// git revision, compiler and library versions, machine, command line, start and end times)
// last. Results never depend on the thread count or the completion order: each run's streams
// come from its seed and budget index only.
#include <iosfwd>
#include <string>

#include "experiments/suite.hpp"

namespace gaintune::cli {

struct RunnerOptions {
  std::string out;  // empty: the suite's `output`
  int threads = 0;  // 0: all cores
  bool resume = false;
  bool quiet = false;
  std::string command_line;
};

/// Runs the suite; returns the exit status. InputError (exit 2) before any run for a refused
/// output directory (not a suite's, or a suite that changed since, with --resume).
int run_suite(const Suite& suite, const RunnerOptions& options, std::ostream& out);

}  // namespace gaintune::cli
