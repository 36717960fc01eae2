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



/// A run's result.json decoded (format gaintune-run/1; docs/experiments.md): `run` is the
/// RunResult result_json wrote — its exact inverse: result_json(run, extra) is the same document
/// — and `extra` holds the problem's and the origin's blocks (closed_loop, f_minus_fopt, suite or
/// study). A study's tune cell that did not apply (not_applicable_json) holds its block and the
/// reason only. The one decoder of result files: every reader goes through it.
struct StoredResult {
  RunResult run;
  nlohmann::json extra = nlohmann::json::object();
  bool not_applicable = false;
  std::string reason;
  /// The origin's identity block ("suite" or "study"), or nullptr.
  const nlohmann::json* block(const std::string& name) const {
    return extra.contains(name) ? &extra.at(name) : nullptr;
  }
  /// A suite run's identity (its suite block): the problem's and optimizer's labels, the budget
  /// and the seed; empty for a run of tune, rerun or a study.
  struct SuiteIdentity {
    std::string problem, optimizer;
    std::uint64_t budget = 0, seed = 0;
  };
  std::optional<SuiteIdentity> suite;
  /// f - f* of a problem whose optimum is known (benchmarks); empty otherwise.
  std::optional<double> f_minus_fopt;
  /// The closed-loop block — the best point's report and the reference points' (written for
  /// problems with a point report, suites/point_report_io.hpp) — or nullptr; closed_loop_best()
  /// is its best point's report ({status, metrics, parameters, variables}).
  const nlohmann::json* closed_loop() const { return block("closed_loop"); }
  const nlohmann::json* closed_loop_best() const {
    const nlohmann::json* c = closed_loop();
    return c && c->is_object() && c->contains("best") ? &c->at("best") : nullptr;
  }
};
/// InputError naming `where` (e.g. "rerun: 'DIR/result.json'") and the key at fault when `j` is
/// not a result document of this schema (a missing key, a value of the wrong type).
StoredResult decode_result(const nlohmann::json& j, const std::string& where);
/// The result.json of a study's tune cell whose spec its problem refuses: its identity block and
/// why (docs/experiments.md, "Studies").
nlohmann::json not_applicable_json(const nlohmann::json& identity, const std::string& reason);

/// A complete run as its readers see it: result.json and manifest.json, each parsed once.
struct StoredRun {
  std::filesystem::path dir;
  nlohmann::json result, manifest;
  StoredResult decoded;  // result.json decoded (read_run; empty for a cell)
  /// The run's wall-clock seconds as manifest.json records them, or nullptr.
  const nlohmann::json* seconds() const { return manifest.contains("seconds") ? &manifest.at("seconds") : nullptr; }
};
/// InputError naming `what` and the entry when a run folder holds a symbolic link.
void check_no_links(const std::filesystem::path& dir, const std::string& what);
/// Reads a run that is_complete_run (its COMPLETE marker's checksums verified) — InputError
/// naming `what` and the folder if it is not, a file that is not JSON, or a result.json that is
/// not of the schema (decode_result).
StoredRun read_run(const std::filesystem::path& dir, const std::string& what);

/// A simulate study's cell (docs/experiments.md, "Studies"): cell.json (format
/// gaintune-study-cell/1) and manifest.json, one unit.
inline constexpr const char* kCellFile = "cell.json";
void write_cell(RunDirectory& dir, const nlohmann::json& cell, const nlohmann::json& manifest);
/// A complete cell's files: `result` holds cell.json (InputError as read_run).
StoredRun read_cell(const std::filesystem::path& dir, const std::string& what);

}  // namespace gaintune::results
