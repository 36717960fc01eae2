#pragma once
// The files of one run (docs/experiments.md, "The runner"): result.json (format gaintune-run/1,
// no timings: byte-comparable across thread counts), trace.csv (evaluations, best f) and
// manifest.json (timings, threads, the SIMD path), committed as one unit with a COMPLETE marker
// (resultstore/run_dir.hpp). The results module is the only code that writes or reads them.
#include <filesystem>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/optimizer.hpp"
#include "resultstore/run_dir.hpp"

namespace gaintune::results {

/// A suite run's identity (result.json's suite block): the problem's and optimizer's labels,
/// the budget and the seed.
struct SuiteIdentity {
  std::string problem, optimizer;
  std::uint64_t budget = 0, seed = 0;
  bool operator==(const SuiteIdentity&) const = default;
};
/// The suite block as result.json writes it.
nlohmann::json suite_json(const SuiteIdentity& s);
/// A point's report as result.json stores it (the closed_loop block's points; a study cell's
/// rows): its status and its variables, parameters and metrics by name, in the problem's order.
struct PointRecord {
  std::string status;
  std::vector<std::pair<std::string, double>> variables, parameters, metrics;
};
/// A point record as JSON (a non-finite value as null, docs/experiments.md "Numbers in files").
nlohmann::json point_record_json(const PointRecord& p);
/// The closed_loop block of a problem with a point report: the best point and the reference points.
struct ClosedLoopRecord {
  struct Reference {
    std::string name, description;
    PointRecord point;
  };
  PointRecord best;
  std::vector<Reference> references;
};
/// A plugin a run's problem or optimizer came from: its file (absolute), the SHA-256 of it and
/// what the run took from it ("problem:NAME", "optimizer:NAME").
struct PluginRecord {
  std::string file, sha256;
  std::vector<std::string> provides;
  bool operator==(const PluginRecord&) const = default;
  bool provides_problem() const {
    return std::any_of(provides.begin(), provides.end(), [](const std::string& p) { return p.starts_with("problem:"); });
  }
};
/// A file the run's problem read (a `path` parameter of its spec: a plant file, an FMU): the
/// absolute path and the SHA-256 of its bytes when the run began.
struct InputRecord {
  std::string file, sha256;
  bool operator==(const InputRecord&) const = default;
};
/// What result.json holds beyond the run: the plugins it used (none for built-ins), the problem's blocks (f - f* of a benchmark, the
/// closed_loop block) and the origin's identity (a suite's run, or a study's tune cell, whose
/// identity block suites/study.cpp builds and result.json keeps as given); at most one origin.
struct RunExtras {
  std::vector<PluginRecord> plugins;
  std::vector<InputRecord> inputs;  // none unless the problem reads files
  std::optional<double> f_minus_fopt;
  std::optional<ClosedLoopRecord> closed_loop;
  std::optional<SuiteIdentity> suite;
  nlohmann::json study;  // null: not a study's cell
};
/// The run's manifest.json (format gaintune-manifest/1): the run named as result.json names it
/// (canonical specs) and what may differ between repetitions — threads, the SIMD path, capping,
/// the MPI rank, pooling and the timings.
struct RunManifest {
  std::string command, problem, optimizer, simd;
  int threads = 1;
  bool capping = false;
  int mpi_rank = 0;
  bool pooled = false;  // its evaluations went through a cohort's gate: its seconds are shared
  double seconds = 0.0, evaluations = 0.0;
  std::vector<PluginRecord> plugins;  // as result.json's
  std::vector<InputRecord> inputs;    // as result.json's
};
nlohmann::json manifest_json(const RunManifest& m);

/// The result as JSON (format "gaintune-run/1") with its extras.
nlohmann::json result_json(const RunResult& r, const RunExtras& extras = {});
std::string trace_csv(const RunResult& r);
/// The files of one run, in the order they are written.
inline const std::vector<std::string> kRunFiles = {"result.json", "trace.csv", "manifest.json"};
/// The largest run or study-cell file the reader accepts, and so the writer writes (64 MiB).
inline constexpr std::size_t kMaxRunFileBytes = std::size_t{64} << 20;
/// A run's recorded evaluations (RunOptions::record_evaluations), docs/bbob.md: one row per
/// evaluation "evaluation,f[,x0,...]" (a front problem: "evaluation,f1,...,fm[,x0,...]"; x below
/// 7 variables), shortest round-trip numbers.
inline constexpr const char* kEvaluationsFile = "evaluations.csv";
/// Writes result.json, trace.csv and manifest.json into `dir` as one unit (and evaluations.csv
/// when the run recorded its evaluations).
void write_run(RunDirectory& dir, const RunResult& r, const RunExtras& extras, const RunManifest& manifest);
/// The recorded evaluations of the complete run in `dir`: f in order and, below 7 variables,
/// the points (row-major); InputError naming `what` when the run recorded none or the file is
/// malformed.
struct RecordedEvaluations {
  std::vector<double> f, x;   // f: `objectives` values per evaluation
  std::size_t objectives = 1;
  std::size_t dimension = 0;  // of the points (0 without them)
};
RecordedEvaluations read_evaluations(const std::filesystem::path& dir, const std::string& what);

/// A run's result.json decoded (format gaintune-run/1; docs/experiments.md): `run` and `extras`
/// are what result_json wrote — its exact inverse: result_json(run, extras) is the same document
/// (a null, a non-finite value, reads as NaN in a point record) — and `extra` holds the same
/// blocks as JSON (closed_loop, f_minus_fopt, suite or study; and any key an earlier version
/// added). A study's tune cell that did not apply (not_applicable_json) holds its block and the
/// reason only. The one decoder of result files: every reader goes through it.
struct StoredResult {
  RunResult run;
  RunExtras extras;
  nlohmann::json extra = nlohmann::json::object();
  bool not_applicable = false;
  std::string reason;
  /// The origin's identity block ("suite" or "study"), or nullptr.
  const nlohmann::json* block(const std::string& name) const {
    return extra.contains(name) ? &extra.at(name) : nullptr;
  }
  /// A study's tune cell's identity block, or nullptr.
  const nlohmann::json* study() const { return block("study"); }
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
/// Writes that cell's result.json and a manifest (command "run", no time) into `dir` as one unit.
void write_not_applicable(RunDirectory& dir, const nlohmann::json& identity, const std::string& reason);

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
