#pragma once
// Which plugin files a run used, and loading them again for the commands that read runs
// (rerun, report, simulate --front): docs/extending.md, "Plugins in run files".
#include <string>
#include <vector>

#include "resultstore/run_files.hpp"

namespace gaintune::suites {

/// The plugins the problem spec's family and the optimizer spec's algorithm come from (their
/// registry origins that are not built in), each with the SHA-256 of its file.
std::vector<results::PluginRecord> run_plugins(const std::string& problem_spec, const std::string& optimizer_spec);

/// Makes every recorded plugin available: one already loaded with the same checksum (the same
/// file, or a copy given with --plugin) is enough; else the recorded file is loaded when its
/// checksum still matches. InputError naming `where`, the file and both checksums when it is
/// missing or has changed.
void ensure_plugins(const std::vector<results::PluginRecord>& plugins, const std::string& where);
/// ensure_plugins for the records a run's problem came from only (report, simulate --front
/// build the problem again; they do not need an optimizer's plugin).
void ensure_problem_plugins(const std::vector<results::PluginRecord>& plugins, const std::string& where);

}  // namespace gaintune::suites
