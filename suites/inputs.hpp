#pragma once
// The files a run's problem read (its spec's `path` parameters: a plant file, an FMU), recorded
// with their SHA-256 in result.json and manifest.json, and checked by the commands that build
// the problem again (rerun, report, simulate --front): docs/experiments.md, "Input files".
#include <string>
#include <vector>

#include "resultstore/run_files.hpp"

namespace gaintune::suites {

/// The input files of a canonical problem spec, each with the SHA-256 of its bytes now.
std::vector<results::InputRecord> run_inputs(const std::string& problem_spec);

/// InputError naming `where`, the file and both checksums when a recorded input file is missing
/// or its bytes have changed since the run (the problem it builds would not be the run's).
void ensure_inputs(const std::vector<results::InputRecord>& inputs, const std::string& where);

}  // namespace gaintune::suites
