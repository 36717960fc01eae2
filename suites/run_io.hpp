#pragma once
// The one run driver and what it adds to a run's files (the files themselves:
// resultstore/run_files.hpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>
#include <string>

#include "analysis/json.hpp"
#include "core/optimizer.hpp"
#include "resultstore/run_dir.hpp"
#include "resultstore/run_files.hpp"

namespace gaintune::suites {

using analysis::json_number;
using results::kRunFiles;
using results::result_json;
using results::trace_csv;
using results::write_run;

/// What result.json and the manifest say about where a run comes from: the command, the
/// identity of a suite's run or of a study's tune cell (docs/experiments.md; at most one), the
/// MPI rank and whether it was pooled.
struct RunOrigin {
  std::string command = "tune";
  std::optional<results::SuiteIdentity> suite;
  nlohmann::json study;  // a study cell's identity block (suites/study.cpp), or null
  int mpi_rank = 0;
  bool pooled = false;  // its evaluations went through a cohort's gate: its seconds are shared
  // A rerun: the plugins as the run recorded them; one loaded from elsewhere with the same
  // checksum is recorded as the original was, so the rerun's result.json is the same bytes.
  std::vector<results::PluginRecord> recorded_plugins;
};

/// What result.json holds beyond the run itself (a problem with a point report: the best point
/// and the reference points with every metric; a benchmark: f - f*), and the same as text.
results::RunExtras run_extra(const Problem& problem, const RunResult& r, std::ostream& out);

/// The one run driver, used by tune, rerun, the runner's runs and its tune cells: minimises
/// `problem` with `optimizer` (through `pooled`, a cohort's proxy of it, when given; released
/// as soon as the run ends), then writes result.json, trace.csv and manifest.json (format
/// gaintune-manifest/1: command, problem, optimizer, threads, simd, mpi_rank, pooled, seconds,
/// evaluations_per_second) into `unit` as one unit. The run's summary and its point table go to
/// `text`.
RunResult drive_run(const Problem& problem, std::unique_ptr<Problem> pooled, Optimizer& optimizer, const Budget& budget,
                    const RunOptions& ro, const RunOrigin& origin, RunDirectory& unit, std::ostream& text,
                    results::RunExtras* extra_out = nullptr);  // receives what result.json holds beyond the run

/// Progress on stderr: evaluations done / budget, best f, ETA (the context calls it at most once a second).
ProgressFn stderr_progress(const std::string& label);

}  // namespace gaintune::suites
