#pragma once
// The files of one run (docs/experiments.md, "The runner"): result.json (format gaintune-run/1,
// no timings: byte-comparable across thread counts), trace.csv (evaluations, best f) and
// manifest.json (timings, threads, the SIMD path), committed as one unit with a COMPLETE marker
// (resultstore/run_dir.hpp). The results module is the only code that writes or reads them.
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "resultstore/run_dir.hpp"

namespace gaintune::results {

/// The result as JSON (format "gaintune-run/1"); `extra` is merged in (e.g. closed-loop metrics).
nlohmann::json result_json(const RunResult& r, const nlohmann::json& extra = {});
std::string trace_csv(const RunResult& r);
/// The files of one run, in the order they are written.
inline const std::vector<std::string> kRunFiles = {"result.json", "trace.csv", "manifest.json"};
/// Writes result.json, trace.csv and manifest.json into `dir` as one unit.
void write_run(RunDirectory& dir, const RunResult& r, const nlohmann::json& extra, const nlohmann::json& manifest);

/// A complete run as its readers see it: result.json and manifest.json, each parsed once.
struct StoredRun {
  std::filesystem::path dir;
  nlohmann::json result, manifest;
};
/// InputError naming `what` and the entry when a run folder holds a symbolic link.
void check_no_links(const std::filesystem::path& dir, const std::string& what);
/// Reads a run that is_complete_run (its COMPLETE marker's checksums verified) — InputError
/// naming `what` and the folder if it is not, or a file that is not JSON.
StoredRun read_run(const std::filesystem::path& dir, const std::string& what);

/// One point of a front run's archive (docs/multiobjective.md).
struct ArchivePoint {
  std::size_t evaluation = 0;
  std::vector<double> x, f;  // f: +inf where the file holds null
  double violation = 0.0;    // 0 = feasible (and for unconstrained problems)
};
/// A front run's objectives and archive, decoded and checked.
struct StoredFront {
  std::vector<std::string> objectives;
  std::vector<ArchivePoint> archive;
};
/// The front of a run's result.json; nullopt when the run has one objective (neither
/// "objectives" nor "archive"). InputError naming `what`, the file and the field when either is
/// malformed (not an array, a point with the wrong number of objectives or variables...).
std::optional<StoredFront> decode_front(const StoredRun& run, const std::string& what);

/// A simulate study's cell (docs/experiments.md, "Studies"): cell.json (format
/// gaintune-study-cell/1) and manifest.json, one unit.
inline constexpr const char* kCellFile = "cell.json";
void write_cell(RunDirectory& dir, const nlohmann::json& cell, const nlohmann::json& manifest);
/// A complete cell's files: `result` holds cell.json (InputError as read_run).
StoredRun read_cell(const std::filesystem::path& dir, const std::string& what);

}  // namespace gaintune::results
