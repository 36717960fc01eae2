#include "experiments/runner.hpp"

#include <omp.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <boost/version.hpp>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "problems/closed_loop/simd.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/pooled_evaluation.hpp"
#include "git_revision.hpp"  // generated at build time (cmake/git_revision.cmake)
#include "core/registry.hpp"
#include "core/run_dir.hpp"
#include "experiments/cli.hpp"
#include "experiments/run_io.hpp"
#include "experiments/study.hpp"

#ifdef GAINTUNE_WITH_MPI
#include <mpi.h>
#endif


namespace gaintune::cli {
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
  v["compiler"] = __VERSION__;
  v["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
  v["boost"] = BOOST_LIB_VERSION;
  v["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  v["tomlplusplus"] = std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
                      std::to_string(TOML_LIB_PATCH);
  v["cli11"] = CLI11_VERSION;
  for (const auto& [name, version] : build_components()) v[name] = version;
  return v;
}

/// Progress on stderr: runs done / total, evaluations per second, ETA; at most once a second.
/// The runs report their evaluations while they run (pooled runs advance together and end in
/// bursts), and the ETA is the evaluation budget the unfinished runs have left over the rate so
/// far: an upper bound when runs stop early.
class SuiteProgress {
 public:
  SuiteProgress(std::string noun, std::size_t total, std::size_t skipped, std::uint64_t budget, bool quiet)
      : noun_(std::move(noun)), total_(total), done_(skipped), skipped_(skipped), budget_left_(budget), quiet_(quiet),
        start_(std::chrono::steady_clock::now()) {}
  /// `delta` more evaluations of a run that is still running.
  void evaluated(std::size_t delta) {
    std::lock_guard<std::mutex> lock(mutex_);
    evals_ += delta;
    print(false);
  }
  /// A run with `budget` is done after `evaluations`, `delta` of them not reported yet.
  void finished(std::uint64_t budget, std::size_t evaluations, std::size_t delta) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    evals_ += delta;
    finished_evals_ += evaluations;
    budget_left_ -= std::min<std::uint64_t>(budget, budget_left_);
    print(done_ == total_);
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  std::size_t evaluations() const { return evals_; }

 private:
  void print(bool last) {
    const double s = seconds();
    if (quiet_ || (!last && s - last_ < 1.0)) return;
    last_ = s;
    const double rate = s > 0 ? static_cast<double>(evals_) / s : 0.0;
    // Budget of the unfinished runs minus what they have used so far.
    const double running = static_cast<double>(evals_ - std::min(evals_, finished_evals_));
    const double outstanding = std::max(0.0, static_cast<double>(budget_left_) - running);
    const double eta = rate > 0 ? outstanding / rate : 0.0;
    std::fprintf(stderr, "run: %zu/%zu %s (%zu resumed), %.0f evaluations/s, %.1f s elapsed, ETA %.0f s\n", done_,
                 total_, noun_.c_str(), skipped_, rate, s, last ? 0.0 : eta);
  }

  std::mutex mutex_;
  std::string noun_;
  std::size_t total_, done_, skipped_, evals_ = 0, finished_evals_ = 0;
  std::uint64_t budget_left_;
  bool quiet_;
  double last_ = -1.0;
  std::chrono::steady_clock::time_point start_;
};

/// MPI when launched by mpirun (OpenMPI's or a PMI environment), a single process otherwise.
/// Runs are handed out by claiming their directories (flock), not by fixed shards: whichever
/// rank or thread is free takes the next unclaimed run, on one machine or on several sharing
/// the output directory.
class Ranks {
 public:
  Ranks() {
#ifdef GAINTUNE_WITH_MPI
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      active_ = true;
    }
#endif
  }
  ~Ranks() {
#ifdef GAINTUNE_WITH_MPI
    if (active_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  void barrier() const {
#ifdef GAINTUNE_WITH_MPI
    if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  /// Rank 0's value on every rank.
  int broadcast(int v) const {
#ifdef GAINTUNE_WITH_MPI
    if (active_) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return v;
  }
  [[noreturn]] void abort(const std::string& message) const {
    std::fprintf(stderr, "gaintune: error: rank %d: %s\n", rank_, message.c_str());
#ifdef GAINTUNE_WITH_MPI
    if (active_) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    std::exit(1);
  }

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

/// One thread's worth of runs under pooled evaluation (core/pooled_evaluation.hpp): up to
/// `width` runs at once, each in a thread of its own, sharing one gate per problem spec and one
/// compute mutex, so that the cohort computes on one core at a time.
/// At the end of a suite a cohort whose runs are done leaves its core idle: the others' rounds
/// then use it too (`idle`: the number of such cohorts).
class Cohort {
 public:
  explicit Cohort(const std::atomic<int>& idle) : idle_(idle) {}
  /// The run's problem with its evaluations going through the cohort's gate for its spec.
  std::unique_ptr<Problem> pooled(const Problem& own) {
    EvaluationGate* gate = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& g = gates_[own.spec()];
      if (!g) {
        g = std::make_unique<EvaluationGate>(ProblemRegistry::global().make(own.spec()), compute_);
        g->set_round_threads([this] { return 1 + idle_.load(); });
      }
      gate = g.get();
    }
    return std::make_unique<PooledProblem>(own, *gate);
  }

 private:
  const std::atomic<int>& idle_;
  std::mutex mutex_, compute_;
  std::map<std::string, std::unique_ptr<EvaluationGate>> gates_;
};

/// run_one(i, cohort) for i in [0, n): `cohorts` cohorts of `width` threads each take the next
/// index until none is left. After a failure no new index starts; the lowest failing index's
/// exception is rethrown once all threads are done.
void run_in_cohorts(std::size_t n, int cohorts, int width, const std::function<void(std::size_t, Cohort&)>& run_one) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::size_t first_failure = n;
  std::exception_ptr error;
  std::atomic<int> idle{0};
  auto cohort_main = [&] {
    Cohort cohort(idle);
    std::atomic<int> active{width};
    std::vector<std::thread> members;
    for (int w = 0; w < width; ++w)
      members.emplace_back([&] {
        struct Leaving {  // the cohort's last member to find no run left idles its core
          std::atomic<int>& active;
          std::atomic<int>& idle;
          ~Leaving() {
            if (active.fetch_sub(1) == 1) idle.fetch_add(1);
          }
        } leaving{active, idle};
        while (!failed.load()) {
          const std::size_t i = next.fetch_add(1);
          if (i >= n) return;
          try {
            run_one(i, cohort);
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            failed = true;
            if (i < first_failure) first_failure = i, error = std::current_exception();
          }
        }
      });
    for (auto& t : members) t.join();
  };
  std::vector<std::thread> all;
  for (int c = 0; c < cohorts; ++c) all.emplace_back(cohort_main);
  for (auto& t : all) t.join();
  if (error) std::rethrow_exception(error);
}

/// What a run unit computes: a suite's run, or a tune study's cell (its problem re-specified).
struct RunPlan {
  std::string spec;
  const SuiteOptimizer* optimizer;
  std::uint64_t budget, run, seed;  // `run`: the run index of the streams (with the seed)
  std::string block;                // "suite" or "study": the identity block result.json records
  nlohmann::json identity;
};

/// One run, written as a unit into its (claimed) directory; with a cohort, its evaluations are
/// pooled with the cohort's other runs.
void execute(const RunPlan& plan, RunDirectory& unit, int threads, int rank, SuiteProgress& progress, Cohort* cohort) {
  const auto problem = ProblemRegistry::global().make(plan.spec);
  const auto optimizer = OptimizerRegistry::global().make(plan.optimizer->name, plan.optimizer->options);
  unit.check_targets(kRunFiles);
  RunOptions ro;
  ro.seed = plan.seed;
  ro.run = plan.run;  // with the seed, the run's streams: independent of order and threads
  ro.threads = threads;
  std::size_t reported = 0;
  ro.progress = [&](std::size_t evals, std::size_t, double, double) {
    progress.evaluated(evals - std::min(evals, reported));
    reported = std::max(reported, evals);
  };
  std::unique_ptr<Problem> pooled = cohort ? cohort->pooled(*problem) : nullptr;
  const RunResult r =
      minimize(pooled ? *pooled : *problem, *optimizer, Budget{plan.budget, std::nullopt, std::nullopt}, ro);
  pooled.reset();  // leave the gate now: the cohort's other runs must not wait for this one's files
  std::ostringstream ignored;
  nlohmann::json extra = run_extra(*problem, r, ignored);
  extra[plan.block] = plan.identity;
  const nlohmann::json manifest = {{"format", "gaintune-manifest/1"},
                                   {"command", "run"},
                                   {"problem", r.problem},
                                   {"optimizer", r.optimizer_spec},
                                   {"threads", threads},
                                   {"mpi_rank", rank},
                                   // pooled: the run shared its thread with its cohort, so its
                                   // seconds are wall time in company, not its own cost
                                   {"pooled", cohort != nullptr},
                                   {"seconds", r.seconds},
                                   {"evaluations_per_second", r.seconds > 0 ? r.evaluations / r.seconds : 0.0}};
  write_run(unit, r, extra, manifest);
  progress.finished(plan.budget, r.evaluations, r.evaluations - std::min(r.evaluations, reported));
}

/// A tune cell whose spec the problem refuses (a value taken from a run, e.g. an Ms above
/// ms_max's range): result.json records why, and no run.
void write_not_applicable(const ResolvedCell& cell, const std::string& reason, RunDirectory& unit, SuiteProgress& progress,
                          std::uint64_t budget) {
  unit.check_targets({"result.json", "manifest.json"});
  const nlohmann::json result = {{"format", "gaintune-run/1"}, {"study", cell.identity}, {"status", "not_applicable"},
                                 {"reason", reason}};
  const nlohmann::json manifest = {{"format", "gaintune-manifest/1"}, {"command", "run"}, {"seconds", 0.0}};
  unit.commit({{"result.json", result.dump(1) + "\n"}, {"manifest.json", manifest.dump(1) + "\n"}});
  progress.finished(budget, 0, 0);
}

/// A unit of a stage: a run or a study cell, computed by `compute` into its claimed directory.
struct Unit {
  std::filesystem::path dir;  // absolute
  std::uint64_t budget;       // evaluations at most (progress)
  bool poolable;              // a minimize() run: may join a cohort
  std::function<void(RunDirectory&, int threads, Cohort*)> compute;
};

/// The units not complete yet, each computed by exactly one thread of one rank, whoever is
/// free: claim its directory, recheck, compute. Whole units in parallel when there are at
/// least as many as threads (pooled in cohorts with pool > 1), else one after the other with
/// every thread inside each.
void run_units(const std::vector<Unit>& units, int threads, int pool, const Ranks& ranks) {
  std::vector<const Unit*> pending;
  for (const auto& u : units)
    if (!is_complete_run(u.dir)) pending.push_back(&u);
  auto attempt = [&](const Unit& u, int run_threads, Cohort* cohort) {
    if (is_complete_run(u.dir)) return;
    const auto unit = RunDirectory::try_claim(u.dir, "run directory");
    if (!unit || is_complete_run(u.dir)) return;  // another thread or rank has it, or just finished it
    u.compute(*unit, run_threads, u.poolable ? cohort : nullptr);
  };
  const auto n = static_cast<long>(pending.size());
  if ((n >= threads || ranks.distributed()) && pool > 1) {
    // A cohort of runs per thread, their evaluations pooled into batches (a sequential
    // algorithm's points too): every core busy, the lanes full.
    // No wider than an equal share, or the first cohort takes all runs of a small suite and
    // the other threads stay idle.
    const auto share = static_cast<int>((pending.size() + static_cast<std::size_t>(threads) - 1) /
                                        static_cast<std::size_t>(threads));
    run_in_cohorts(pending.size(), threads, std::min(pool, share),
                   [&](std::size_t i, Cohort& cohort) { attempt(*pending[i], 1, &cohort); });
  } else if (n >= threads || ranks.distributed()) {
    // One thread per unit (the runs' own batches stay serial): every core busy on whole units.
    parallel_for_by_index(n, threads, [&](long i) { attempt(*pending[static_cast<std::size_t>(i)], 1, nullptr); });
  } else {
    for (const auto* u : pending) attempt(*u, threads, nullptr);
  }
}

std::size_t count_pending(const std::vector<Unit>& units, std::uint64_t& budget) {
  std::size_t n = 0;
  budget = 0;
  for (const auto& u : units)
    if (!is_complete_run(u.dir)) ++n, budget += u.budget;
  return n;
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

}  // namespace

int run_suite(const Suite& suite, const RunnerOptions& options, std::ostream& out) {
  const Ranks ranks;
  const auto out_dir = std::filesystem::absolute(options.out.empty() ? suite.output : options.out);
  const std::string hash = fnv1a_hex(suite.text);
  const auto stored = out_dir / "suite.toml";
  // Rank 0 checks and prepares the directory; the others wait for its verdict.
  std::unique_ptr<RunDirectory> top;
  std::string refused;
  if (ranks.rank() == 0) {
    try {
      std::error_code ec;
      if (std::filesystem::exists(stored, ec)) {
        if (!options.resume)
          throw InputError("--out " + quote_text(out_dir.string()) +
                           ": holds a suite already (continue it with --resume, or choose another --out)");
        const std::string old = fnv1a_hex(read_text_file(stored.string(), "--resume"));
        // A suite that declares the same runs may have gained or changed studies.
        if (old != hash && runs_signature(load_suite(stored.string(), false)) != runs_signature(suite))
          throw InputError("--resume: the suite changed since the runs in " + quote_text(out_dir.string()) +
                           " were started (hash " + old + ", now " + hash + "); use another --out");
      } else if (std::filesystem::is_directory(out_dir, ec) && !std::filesystem::is_empty(out_dir, ec)) {
        throw InputError("--out " + quote_text(out_dir.string()) + ": not empty and holds no suite (choose another --out)");
      }
      top = std::make_unique<RunDirectory>(out_dir, "--out");  // one runner (or one MPI job) per directory
      // --resume trusts nothing it did not declare: every complete folder must hold its
      // declared run (a copied, swapped or symlinked folder is refused, not skipped or redone).
      if (options.resume) check_declared_runs(out_dir, suite, expand(suite));
      write_file_atomic(stored, suite.text, "--out");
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
  const int threads = options.threads > 0 ? options.threads : ranks.distributed() ? 1 : omp_get_max_threads();
  const bool quiet = options.quiet || ranks.rank() != 0;

  // Stage 1: the runs.
  const auto runs = expand(suite);
  std::vector<RunPlan> plans;
  for (const auto& r : runs) {
    const nlohmann::json block = {{"problem", r.problem->label}, {"optimizer", r.optimizer->label}, {"budget", r.budget},
                                  {"seed", r.seed}};
    plans.push_back({r.problem->spec, r.optimizer, r.budget, r.budget_index, r.seed, "suite", block});
  }
  std::uint64_t budget = 0;
  std::vector<Unit> units;
  const std::size_t run_count = runs.size();
  std::unique_ptr<SuiteProgress> progress;
  for (std::size_t i = 0; i < runs.size(); ++i)
    units.push_back({out_dir / runs[i].dir, runs[i].budget, true, [&, i](RunDirectory& unit, int th, Cohort* cohort) {
                       execute(plans[i], unit, th, ranks.rank(), *progress, cohort);
                     }});
  const std::size_t runs_pending = count_pending(units, budget);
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
      throw;
    }
  };
  guarded([&] { run_units(units, threads, options.pool, ranks); });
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
    plans.push_back({rc.spec, c.optimizer, c.study->budget, 0, c.seed, "study", rc.identity});
    const std::size_t k = plans.size() - 1;
    tune_units.push_back({out_dir / c.dir, c.study->budget, rc.applicable,
                          [&, k, &rc = rc](RunDirectory& unit, int th, Cohort* cohort) {
                            nlohmann::json refusal;
                            if (rc.applicable && make_or_refusal(plans[k].spec, refusal))
                              return execute(plans[k], unit, th, ranks.rank(), *progress, cohort);
                            write_not_applicable(rc, refusal.value("reason", rc.reason), unit, *progress, plans[k].budget);
                          }});
  }
  std::uint64_t b1 = 0, b2 = 0;
  const std::size_t cells_pending = count_pending(simulate_units, b1) + count_pending(tune_units, b2);
  if (!stage.cells.empty()) {
    progress = std::make_unique<SuiteProgress>("study cells", stage.cells.size(), stage.cells.size() - cells_pending, b1 + b2, quiet);
    if (!quiet)
      std::fprintf(stderr, "run: %s: %zu study cells, %zu to do\n", suite.name.c_str(), stage.cells.size(), cells_pending);
    guarded([&] {
      run_units(simulate_units, threads, 1, ranks);
      run_units(tune_units, threads, options.pool, ranks);
    });
  }
  ranks.barrier();
  if (ranks.rank() != 0) return 0;
  incomplete = 0;
  for (const auto& c : stage.cells) incomplete += is_complete_run(out_dir / c.dir) ? 0 : 1;
  if (incomplete)
    throw std::runtime_error(std::to_string(incomplete) + " study cells are not complete (a process failed?); run it again with --resume");

  nlohmann::json manifest = {{"format", "gaintune-suite-manifest/1"},
                             {"suite", suite.name},
                             {"suite_file", std::filesystem::absolute(suite.path).string()},
                             {"suite_hash_fnv1a64", hash},
                             {"git_revision", GAINTUNE_GIT_REVISION},
                             {"versions", versions_json()},
                             {"machine", machine_json()},
                             {"command_line", options.command_line},
                             {"threads", threads},
                             {"pool", options.pool},
                             {"mpi_ranks", ranks.size()},
                             {"runs", runs.size()},
                             {"runs_resumed", runs.size() - runs_pending},
                             {"study_cells", stage.cells.size()},
                             {"study_cells_resumed", stage.cells.size() - cells_pending},
                             {"started_utc", started},
                             {"finished_utc", utc_now()},
                             {"seconds", run_seconds + (stage.cells.empty() ? 0.0 : progress->seconds())},
                             {"evaluations_on_rank0", run_evaluations}};
  top->commit({{"suite.toml", suite.text}, {"manifest.json", manifest.dump(1) + "\n"}});
  out << "suite " << suite.name << ": " << runs.size() << " runs (" << runs.size() - runs_pending
      << " already complete)";
  if (!stage.cells.empty())
    out << ", " << stage.cells.size() << " study cells (" << stage.cells.size() - cells_pending << " already complete)";
  out << " in " << out_dir.string() << "\n";
  return 0;
}

}  // namespace gaintune::cli
