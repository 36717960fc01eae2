#pragma once
// Result files of one tuning run: result.json (no timings: byte-comparable across thread
// counts), trace.csv (evaluations, best f) and manifest.json (timings, threads, problem and
// optimizer as given), committed as one unit with a COMPLETE marker.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <memory>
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

/// What result.json and the manifest say about where a run comes from: the command, the
/// identity block of a suite's run ("suite": problem, optimizer, budget, seed) or of a study's
/// cell ("study": ...; docs/experiments.md), the MPI rank and whether it was pooled.
struct RunOrigin {
  std::string command = "tune";
  std::string block_name;  // "suite", "study" or empty
  nlohmann::json block;
  int mpi_rank = 0;
  bool pooled = false;  // its evaluations went through a cohort's gate: its seconds are shared
};

/// What result.json holds beyond the run itself (a problem with a point report: the best point
/// and the reference points with every metric; a benchmark: f - f*), and the same as text.
nlohmann::json run_extra(const Problem& problem, const RunResult& r, std::ostream& out);

/// The one run driver, used by tune, rerun, the runner's runs and its tune cells: minimises
/// `problem` with `optimizer` (through `pooled`, a cohort's proxy of it, when given; released
/// as soon as the run ends), then writes result.json, trace.csv and manifest.json (format
/// gaintune-manifest/1: command, problem, optimizer, threads, simd, mpi_rank, pooled, seconds,
/// evaluations_per_second) into `unit` as one unit. The run's summary and its point table go to
/// `text`.
RunResult drive_run(const Problem& problem, std::unique_ptr<Problem> pooled, Optimizer& optimizer, const Budget& budget,
                    const RunOptions& ro, const RunOrigin& origin, RunDirectory& unit, std::ostream& text);

/// Progress on stderr: evaluations done / budget, best f, ETA (the context calls it at most once a second).
ProgressFn stderr_progress(const std::string& label);

}  // namespace gaintune::cli
