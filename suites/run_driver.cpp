// The run driver of `tune` and `rerun` (and the Python package's `tune`): build, check, lock the
// output directory, run, report, write the unit.
#include "suites/run_driver.hpp"

#include <filesystem>
#include <ostream>
#include <tuple>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "resultstore/run_files.hpp"
#include "suites/inputs.hpp"
#include "suites/plugins.hpp"
#include "suites/run_io.hpp"
#include "util/files.hpp"
#include "util/json_file.hpp"

namespace gaintune::suites {

void check_new_run_directory(const std::filesystem::path& out_dir) {
  std::error_code ec;
  const std::string where = "--out " + quote_path(out_dir.string());
  // A directory whose COMPLETE marker is missing holds no finished run (a killed one, say): a
  // new run may take it over.
  if (std::filesystem::exists(out_dir / kCompleteMarker, ec))
    throw InputError(where + ": holds a finished run (COMPLETE); a finished run is never replaced (choose another --out, or remove it)");
  if (std::filesystem::exists(out_dir / "suite.toml", ec) || std::filesystem::exists(out_dir / "runs", ec) ||
      std::filesystem::exists(out_dir / "studies", ec))
    throw InputError(where + ": holds a suite's output; a suite is written by 'gaintune run' only (choose another --out)");
  for (auto p = out_dir.parent_path(); !p.empty() && p != p.parent_path(); p = p.parent_path())
    for (const char* part : {"runs", "studies"})
      if (std::filesystem::exists(p / "suite.toml", ec) && out_dir.string().starts_with((p / part).string() + "/"))
        throw InputError(where + ": lies inside the suite output " + quote_path(p.string()) +
                         "; its runs and study cells are written by 'gaintune run' only (choose another --out)");
}

RunResult execute_run_result(const RunRequest& req, std::ostream& out, const Problem* given_problem,
                             Optimizer* given_optimizer, results::RunExtras* extra_out) {
  const double max_memory = req.max_memory_bytes > 0.0 ? req.max_memory_bytes : kDefaultMaxMemoryBytes;
  std::unique_ptr<Problem> built_problem;
  std::unique_ptr<Optimizer> built_optimizer;
  if (!given_problem) built_problem = ProblemRegistry::global().make(req.problem, max_memory);  // refused before its allocation
  if (!given_optimizer) built_optimizer = OptimizerRegistry::global().make(req.optimizer, req.options);
  const Problem& problem = given_problem ? *given_problem : *built_problem;
  Optimizer& optimizer = given_optimizer ? *given_optimizer : *built_optimizer;
  if (req.out.empty()) throw InputError("--out: a directory for the result files is required");
  Budget budget{req.max_evals, req.target, req.max_seconds};
  RunOptions ro;
  ro.seed = req.seed;
  ro.run = req.run;
  ro.max_memory_bytes = max_memory;
  ro.record_evaluations = req.record_evaluations;
  check_run(problem, optimizer, budget, ro.max_memory_bytes);  // a refused run creates no directory
  const auto out_dir = std::filesystem::absolute(req.out).lexically_normal();
  check_new_run_directory(out_dir);
  RunDirectory unit(out_dir, "--out");  // created and locked before the run: fail fast, not after it
  check_new_run_directory(out_dir);     // again under the lock: another process may have finished one
  ro.threads = resolve_threads(static_cast<std::uint64_t>(req.threads));
  if (!req.quiet) ro.progress = stderr_progress(req.label + " " + optimizer.name());
  RunOrigin origin;
  origin.command = req.label;
  origin.suite = req.suite;  // a suite's run or a study's cell, repeated byte for byte
  origin.study = req.study;
  origin.recorded_plugins = req.plugins;
  RunResult r = drive_run(problem, nullptr, optimizer, budget, ro, origin, unit, out, extra_out);
  out << "results: " << (out_dir / "result.json").string() << ", " << (out_dir / "trace.csv").string() << "\n";
  return r;
}

int execute_run(const RunRequest& req, std::ostream& out) {
  execute_run_result(req, out);
  return 0;
}

RunRequest rerun_request(const std::string& result_file) {
  const std::string where = "rerun: " + quote_path(result_file);
  const results::StoredResult res = results::decode_result(read_json_file(result_file, "rerun", where), where);
  if (res.not_applicable) throw InputError(where + ": a study cell that did not apply (" + res.reason + "): nothing to repeat");
  const RunResult& r = res.run;
  RunRequest req;
  req.label = "rerun";
  req.problem = r.problem;
  std::tie(req.optimizer, req.options) = OptimizerRegistry::split_spec(r.optimizer_spec);
  req.seed = r.seed;
  req.run = r.run;
  req.max_evals = r.max_evals;
  req.target = r.target;
  req.max_seconds = r.max_seconds;
  // A suite's run or a study's tune cell: the identity block is part of the result repeated.
  ensure_plugins(res.extras.plugins, where);  // the problem and optimizer may come from plugins
  ensure_inputs(res.extras.inputs, where);    // and the problem may read files
  req.suite = res.extras.suite;
  req.study = res.extras.study;
  req.plugins = res.extras.plugins;
  // A run that recorded its evaluations (COCO's data format) records them again.
  std::error_code ec;
  req.record_evaluations = std::filesystem::exists(std::filesystem::path(result_file).parent_path() / results::kEvaluationsFile, ec);
  return req;
}

}  // namespace gaintune::suites
