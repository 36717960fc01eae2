#pragma once
// Result files of one tuning run: result.json (no timings: byte-comparable across thread
// counts), trace.csv (evaluations, best f) and manifest.json (timings, threads, problem and
// optimizer as given), committed as one unit with a COMPLETE marker.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/json.hpp"
#include "core/optimizer.hpp"
#include "core/run_dir.hpp"

namespace gaintune::cli {

/// A double as JSON; non-finite values (JSON has none) become null.
using analysis::json_number;

/// The result as JSON (format "gaintune-run/1"); `extra` is merged in (e.g. PVTOL metrics).
nlohmann::json result_json(const RunResult& r, const nlohmann::json& extra = {});
std::string trace_csv(const RunResult& r);
/// The files of one run, in the order they are written.
inline const std::vector<std::string> kRunFiles = {"result.json", "trace.csv", "manifest.json"};
/// Writes result.json, trace.csv and manifest.json into `dir` as one unit (core/run_dir.hpp).
void write_run(RunDirectory& dir, const RunResult& r, const nlohmann::json& extra, const nlohmann::json& manifest);

/// Progress on stderr: evaluations done / budget, best f, ETA (the context calls it at most once a second).
ProgressFn stderr_progress(const std::string& label);

}  // namespace gaintune::cli
