#pragma once
// Result files of one tuning run: result.json (no timings: byte-comparable across thread
// counts), trace.csv (evaluations, best f) and manifest.json (timings, threads, command line).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/optimizer.hpp"

namespace gaintune::cli {

/// A double as JSON; non-finite values (JSON has none) become null.
nlohmann::json json_number(double v);

/// The result as JSON (format "gaintune-run/1"); `extra` is merged in (e.g. PVTOL metrics).
nlohmann::json result_json(const RunResult& r, const nlohmann::json& extra = {});
std::string trace_csv(const RunResult& r);
/// Writes result.json, trace.csv and manifest.json atomically into `dir` (created if missing).
void write_run(const std::filesystem::path& dir, const RunResult& r, const nlohmann::json& extra,
               const nlohmann::json& manifest);

/// Progress on stderr: evaluations done / budget, best f, ETA; at most one line per `every` s.
ProgressFn stderr_progress(const std::string& label);

}  // namespace gaintune::cli
