#include "suites/runner.hpp"

#include <omp.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <boost/version.hpp>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "core/parallel.hpp"
#include "util/files.hpp"
#include "core/build_info.hpp"
#include "gaintune_version.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "resultstore/run_dir.hpp"
#include "suites/cohorts.hpp"
#include "suites/inputs.hpp"
#include "suites/plugins.hpp"
#include "suites/ranks.hpp"
#include "suites/run_io.hpp"
#include "suites/schedule.hpp"
#include "suites/study.hpp"
#include "suites/suite_progress.hpp"
#include "git_revision.hpp"  // generated at build time (cmake/git_revision.cmake)
#include "problems/closed_loop/simd.hpp"

namespace gaintune::suites {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

nlohmann::json machine_json() {
  nlohmann::json m;
  struct utsname u {};
  if (::uname(&u) == 0) m["system"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0) m["hostname"] = host;
  m["hardware_threads"] = std::thread::hardware_concurrency();
  m["simd"] = closed_loop::to_string(closed_loop::simd_path());  // of closed-loop batches
  m["capping"] = default_capping();                              // exact capping (same results)
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      m["cpu"] = line.substr(line.find(':') + 2);
      break;
    }
  return m;
}

nlohmann::json versions_json() {
  nlohmann::json v;
  v["gaintune"] = GAINTUNE_VERSION;
  v["compiler"] = __VERSION__;
  v["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
  v["boost"] = BOOST_LIB_VERSION;
  v["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  v["tomlplusplus"] = std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
                      std::to_string(TOML_LIB_PATCH);
  for (const auto& [name, version] : build_components()) v[name] = version;
  return v;
}

/// What a run unit computes: a suite's run, or a tune study's cell (its problem re-specified).
struct RunPlan {
  std::string spec;
  const SuiteOptimizer* optimizer;
  std::uint64_t budget, run, seed;  // `run`: the run index of the streams (with the seed)
  // The identity result.json records: a suite's run's, or a study's tune cell's block.
  std::optional<results::SuiteIdentity> suite;
  nlohmann::json study;
  bool record_evaluations = false;  // evaluations.csv (the suite's record_evaluations)
};

/// One run, written as a unit into its (claimed) directory; with a cohort, its evaluations are
/// pooled with the cohort's other runs. `problem`: the plan's problem if already built.
void execute(const RunPlan& plan, RunDirectory& unit, int threads, int rank, SuiteProgress& progress, Cohort* cohort,
             std::unique_ptr<Problem> problem = nullptr) {
  if (!problem) problem = ProblemRegistry::global().make(plan.spec);
  const auto optimizer = OptimizerRegistry::global().make(plan.optimizer->name, plan.optimizer->options);
  RunOptions ro;
  ro.seed = plan.seed;
  ro.run = plan.run;  // with the seed, the run's streams: independent of order and threads
  ro.record_evaluations = plan.record_evaluations;
  ro.threads = threads;
  std::size_t reported = 0;
  ro.progress = [&](std::size_t evals, std::size_t, double, double) {
    progress.evaluated(evals - std::min(evals, reported));
    reported = std::max(reported, evals);
  };
  RunOrigin origin{"run", plan.suite, plan.study, rank, cohort != nullptr, {}};
  std::ostringstream ignored;
  const RunResult r = drive_run(*problem, cohort ? cohort->pooled(*problem) : nullptr, *optimizer,
                                Budget{plan.budget, std::nullopt, std::nullopt}, ro, origin, unit, ignored);
  progress.finished(plan.budget, r.evaluations, r.evaluations - std::min(r.evaluations, reported));
}

/// A tune cell whose spec the problem refuses (a value taken from a run, e.g. an Ms above
/// ms_max's range): result.json records why, and no run.
void write_not_applicable(const ResolvedCell& cell, const std::string& reason, RunDirectory& unit, SuiteProgress& progress,
                          std::uint64_t budget) {
  results::write_not_applicable(unit, cell.identity, reason);
  progress.finished(budget, 0, 0);
}

/// The studies' cells as units, resolved against the (complete) runs; on `check`, each
/// complete cell is checked to be its declared one (InputError otherwise).
struct StudyStage {
  std::vector<StudyCell> cells;
  std::vector<ResolvedCell> resolved;
};
StudyStage plan_studies(const std::filesystem::path& out_dir, const Suite& suite) {
  StudyStage stage;
  stage.cells = expand_studies(suite);
  if (stage.cells.empty()) return stage;
  const StudyInputs inputs(out_dir, suite);
  for (const auto& c : stage.cells) {
    stage.resolved.push_back(inputs.resolve(c));
    check_declared_cell(out_dir, c, stage.resolved.back());
  }
  return stage;
}

/// The suite's stored copy, OUT/suite.toml, and beside it the suite file's path (suite.origin):
/// the copy's relative paths keep their meaning before the manifest records it.
void write_stored_suite(const std::filesystem::path& out_dir, const Suite& suite) {
  write_file_atomic(out_dir / kSuiteOriginFile, std::filesystem::absolute(suite.path).lexically_normal().string() + "\n", "--out");
  write_file_atomic(out_dir / "suite.toml", suite.text, "--out");
}

/// Rank 0's claim of the suite's output directory: a new one, or (with --resume) the same
/// suite's, every complete folder holding its declared run; suite.toml written for a new one.
std::unique_ptr<RunDirectory> claim_output(const std::filesystem::path& out_dir, const Suite& suite, const RunnerOptions& options,
                                           const std::string& hash) {
  const auto stored = out_dir / "suite.toml";
  std::error_code ec;
  if (std::filesystem::exists(stored, ec)) {
    if (!options.resume)
      throw InputError("--out " + quote_path(out_dir.string()) +
                       ": holds a suite already (continue it with --resume, or choose another --out)");
    const std::string old = fnv1a_hex(read_text_file(stored.string(), "--resume"));
    // A suite that declares the same runs may have gained or changed studies.
    if (old != hash && runs_signature(load_suite(stored.string(), false, stored_suite_origin(out_dir))) != runs_signature(suite))
      throw InputError("--resume: the suite changed since the runs in " + quote_path(out_dir.string()) +
                       " were started (hash " + old + ", now " + hash + "); use another --out");
  } else if (std::filesystem::is_directory(out_dir, ec) && !std::filesystem::is_empty(out_dir, ec)) {
    throw InputError("--out " + quote_path(out_dir.string()) + ": not empty and holds no suite (choose another --out)");
  }
  auto top = std::make_unique<RunDirectory>(out_dir, "--out");  // one runner (or one MPI job) per directory
  // --resume trusts nothing it did not declare: every complete folder must hold its
  // declared run (a copied, swapped or symlinked folder is refused, not skipped or redone).
  if (options.resume) {
    // ... and read what it read: a plant file, FMU, target or plugin changed since would mix
    // runs of two problems in one suite.
    const auto runs = expand(suite);
    std::vector<results::StoredRun> stored;
    const auto states = check_declared_runs(out_dir, suite, runs, &stored);
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (states[i] != DeclaredRun::complete) continue;
      const std::string where = "--resume: run folder " + quote_path((out_dir / runs[i].dir).string());
      ensure_plugins(stored[i].decoded.extras.plugins, where);
      ensure_inputs(stored[i].decoded.extras.inputs, where);
    }
  }
  // A resumed suite whose studies changed keeps its old suite.toml until its studies are
  // planned (run_suite): a refused study leaves the finished suite as it was.
  if (!std::filesystem::exists(stored, ec)) write_stored_suite(out_dir, suite);
  return top;
}

/// What a suite did, for its manifest.
struct SuiteCounts {
  std::size_t runs, runs_resumed, cells, cells_resumed;
  double seconds;
  std::size_t evaluations;
};

nlohmann::json suite_manifest(const Suite& suite, const RunnerOptions& options, const std::string& hash, int threads, int rank_count,
                              const SuiteCounts& counts, const std::string& started) {
  return {{"format", "gaintune-suite-manifest/1"},
                             {"suite", suite.name},
                             {"suite_file", std::filesystem::absolute(suite.path).lexically_normal().string()},
                             {"suite_hash_fnv1a64", hash},
                             {"git_revision", GAINTUNE_GIT_REVISION},
                             {"versions", versions_json()},
                             {"machine", machine_json()},
                             {"command_line", options.command_line},
                             {"threads", threads},
                             {"pool", options.pool},
                             {"mpi_ranks", rank_count},
                             {"runs", counts.runs},
                             {"runs_resumed", counts.runs_resumed},
                             {"study_cells", counts.cells},
                             {"study_cells_resumed", counts.cells_resumed},
                             {"started_utc", started},
                             {"finished_utc", utc_now()},
                             {"seconds", counts.seconds},
                             {"evaluations_on_rank0", counts.evaluations}};
}

}  // namespace

int run_suite(const Suite& suite, const RunnerOptions& options, std::ostream& out) {
  const Ranks ranks;
  const auto out_dir = std::filesystem::absolute(options.out.empty() ? suite.output : options.out).lexically_normal();
  const std::string hash = fnv1a_hex(suite.text);
  const auto stored = out_dir / "suite.toml";
  // Rank 0 checks and prepares the directory; the others wait for its verdict.
  std::unique_ptr<RunDirectory> top;
  std::string refused;
  std::error_code exists_ec;
  const bool fresh = !std::filesystem::exists(stored, exists_ec);  // this call writes suite.toml
  if (ranks.rank() == 0) {
    try {
      top = claim_output(out_dir, suite, options, hash);
    } catch (const InputError& e) {
      refused = e.what();
    }
  }
  if (ranks.broadcast(refused.empty() ? 0 : 1) != 0) {
    if (ranks.rank() == 0) throw InputError(refused);
    return kExitBadInput;  // rank 0 says why
  }
  const std::string started = utc_now();
  // Under MPI each rank takes one run at a time by default (one thread per rank).
  const int threads = ranks.distributed() && options.threads == 0 ? 1 : resolve_threads(static_cast<std::uint64_t>(options.threads));
  const bool quiet = options.quiet || ranks.rank() != 0;

  // Stage 1: the runs.
  const auto runs = expand(suite);
  std::vector<RunPlan> plans;
  for (const auto& r : runs) {
    const results::SuiteIdentity identity{r.problem->label, r.optimizer->label, r.budget, r.seed};
    plans.push_back({r.problem->spec, r.optimizer, r.budget, r.budget_index, r.seed, identity, nullptr, suite.record_evaluations});
  }
  std::uint64_t budget = 0;
  std::vector<Unit> units;
  const std::size_t run_count = runs.size();
  std::unique_ptr<SuiteProgress> progress;
  for (std::size_t i = 0; i < runs.size(); ++i)
    units.push_back({out_dir / runs[i].dir, runs[i].budget, true, [&, i](RunDirectory& unit, int th, Cohort* cohort) {
                       execute(plans[i], unit, th, ranks.rank(), *progress, cohort);
                     }});
  const std::vector<const Unit*> pending_runs = pending_units(units, budget);
  const std::size_t runs_pending = pending_runs.size();
  progress = std::make_unique<SuiteProgress>("runs", run_count, run_count - runs_pending, budget, quiet);
  if (!quiet)
    std::fprintf(stderr, "run: %s: %zu runs, %zu to do, %d thread%s (pool %d)%s\n", suite.name.c_str(), runs.size(),
                 runs_pending, threads, threads == 1 ? "" : "s", options.pool,
                 ranks.distributed() ? (" on each of " + std::to_string(ranks.size()) + " MPI ranks").c_str() : "");
  auto guarded = [&](const std::function<void()>& body) {
    try {
      body();
    } catch (const std::exception& e) {
      if (ranks.distributed()) ranks.abort(e.what());  // the other ranks must not wait for this one
      // A new suite whose first runs failed on bad input leaves nothing: no suite.toml, no folder
      // (an interrupted one stays, to be resumed).
      if (fresh && ranks.rank() == 0 && dynamic_cast<const InputError*>(&e) &&
          std::none_of(runs.begin(), runs.end(), [&](const SuiteRun& r) { return is_complete_run(out_dir / r.dir); })) {
        std::error_code ec;
        std::filesystem::remove(stored, ec);
        std::filesystem::remove(out_dir / kSuiteOriginFile, ec);
      }
      throw;
    }
  };
  guarded([&] { run_units(pending_runs, threads, options.pool, ranks); });
  ranks.barrier();
  std::size_t incomplete = 0;
  for (const auto& r : runs) incomplete += is_complete_run(out_dir / r.dir) ? 0 : 1;
  if (incomplete) {
    if (ranks.rank() != 0) return 1;
    throw std::runtime_error(std::to_string(incomplete) + " runs of the suite are not complete (a process failed?); run it again with --resume");
  }
  const double run_seconds = progress->seconds();
  const std::size_t run_evaluations = progress->evaluations();

  // Stage 2: the studies, from the complete runs. Every rank plans them (the same files give
  // the same plan); rank 0's verdict decides, as for the directory.
  StudyStage stage;
  refused.clear();
  try {
    stage = plan_studies(out_dir, suite);
  } catch (const InputError& e) {
    refused = e.what();
  }
  if (ranks.broadcast(refused.empty() ? 0 : 1) != 0) {
    if (ranks.rank() == 0) throw InputError(refused);
    return kExitBadInput;
  }
  if (!refused.empty()) ranks.abort(refused);  // this rank alone disagrees with rank 0: its files differ
  if (ranks.rank() == 0 && read_text_file(stored.string(), "--resume") != suite.text) write_stored_suite(out_dir, suite);
  std::vector<Unit> simulate_units, tune_units;
  for (std::size_t i = 0; i < stage.cells.size(); ++i) {
    const StudyCell& c = stage.cells[i];
    const ResolvedCell& rc = stage.resolved[i];
    if (c.study->kind == "simulate") {
      simulate_units.push_back({out_dir / c.dir, rc.sources.size(), false, [&rc, &progress](RunDirectory& unit, int th, Cohort*) {
                                  execute_simulate_cell(rc, unit, th);
                                  progress->finished(rc.sources.size(), rc.sources.size(), rc.sources.size());
                                }});
      continue;
    }
    plans.push_back({rc.spec, c.optimizer, c.study->budget, 0, c.seed, std::nullopt, rc.identity});
    const std::size_t k = plans.size() - 1;
    tune_units.push_back({out_dir / c.dir, c.study->budget, rc.applicable,
                          [&, k, &rc = rc](RunDirectory& unit, int th, Cohort* cohort) {
                            nlohmann::json refusal;
                            if (rc.applicable)
                              if (auto problem = make_or_refusal(plans[k].spec, refusal))
                                return execute(plans[k], unit, th, ranks.rank(), *progress, cohort, std::move(problem));
                            write_not_applicable(rc, refusal.value("reason", rc.reason), unit, *progress, plans[k].budget);
                          }});
  }
  std::uint64_t b1 = 0, b2 = 0;
  const std::vector<const Unit*> pending_simulate = pending_units(simulate_units, b1),
                                 pending_tune = pending_units(tune_units, b2);
  const std::size_t cells_pending = pending_simulate.size() + pending_tune.size();
  if (!stage.cells.empty()) {
    progress = std::make_unique<SuiteProgress>("study cells", stage.cells.size(), stage.cells.size() - cells_pending, b1 + b2, quiet);
    if (!quiet)
      std::fprintf(stderr, "run: %s: %zu study cells, %zu to do\n", suite.name.c_str(), stage.cells.size(), cells_pending);
    guarded([&] {
      run_units(pending_simulate, threads, 1, ranks);
      run_units(pending_tune, threads, options.pool, ranks);
    });
  }
  ranks.barrier();
  if (ranks.rank() != 0) return 0;
  incomplete = 0;
  for (const auto& c : stage.cells) incomplete += is_complete_run(out_dir / c.dir) ? 0 : 1;
  if (incomplete)
    throw std::runtime_error(std::to_string(incomplete) + " study cells are not complete (a process failed?); run it again with --resume");

  SuiteCounts counts{runs.size(), runs.size() - runs_pending, stage.cells.size(), stage.cells.size() - cells_pending,
                     run_seconds + (stage.cells.empty() ? 0.0 : progress->seconds()), run_evaluations};
  const nlohmann::json manifest = suite_manifest(suite, options, hash, threads, ranks.size(), counts, started);
  top->commit({{"suite.toml", suite.text}, {"manifest.json", manifest.dump(1) + "\n"}});
  out << "suite " << suite.name << ": " << runs.size() << " runs (" << runs.size() - runs_pending
      << " already complete)";
  if (!stage.cells.empty())
    out << ", " << stage.cells.size() << " study cells (" << stage.cells.size() - cells_pending << " already complete)";
  out << " in " << out_dir.string() << "\n";
  return 0;
}

}  // namespace gaintune::suites
