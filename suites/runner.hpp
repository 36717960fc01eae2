#pragma once
// The suite runner: expands a suite into runs, executes the pending ones (in parallel across
// runs, or with parallel batches inside each run when there are fewer runs than threads), and
// writes each run as a unit (resultstore/run_dir.hpp) under OUT/runs/PROBLEM/OPTIMIZER/bBUDGET/sSEED/.
// OUT/suite.toml (a copy of the suite) is written first; OUT/manifest.json (hash of the suite,
// git revision, compiler and library versions, machine, command line, start and end times)
// last. Results never depend on the thread count, the pool width or the completion order: each
// run's streams come from its seed and budget index only, and each evaluation from its point.
#include <iosfwd>
#include <string>

#include "suites/suite.hpp"

namespace gaintune::suites {

struct RunnerOptions {
  std::string out;  // empty: the suite's `output`
  int threads = 0;  // 0: all cores
  // Runs evaluated together on each thread (pooled evaluation, core/pooled_evaluation.hpp):
  // that many runs of a thread's share execute at once and their pending points of one
  // problem are evaluated as one batch. 1: each run alone. Results do not depend on it.
  int pool = 16;
  bool resume = false;
  bool quiet = false;
  std::string command_line;
};

/// Runs the suite; returns the exit status. InputError (exit 2) before any run for a refused
/// output directory (not a suite's, or a suite that changed since, with --resume).
int run_suite(const Suite& suite, const RunnerOptions& options, std::ostream& out);

}  // namespace gaintune::suites
