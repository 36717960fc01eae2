#pragma once
// The optimizer interface. Every algorithm implements run(context, rng); population methods
// implement ask/tell and inherit run() as a thin loop over them (Nevergrad style), so a user can
// also step them from outside — still evaluating through the context.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evaluation.hpp"
#include "rng.hpp"

namespace gaintune {

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  /// The registry name of the configured algorithm, e.g. "fofa".
  virtual std::string name() const = 0;
  /// Option values as canonical strings (written into run metadata).
  virtual std::map<std::string, std::string> options() const { return {}; }
  /// "name:key=value,..." with every option: OptimizerRegistry::make_spec rebuilds the same
  /// configured algorithm from it.
  std::string spec() const;
  /// Minimises ctx.problem() until ctx.should_stop() or the algorithm's own stop. All random
  /// draws come from `rng`; the context evaluates (in parallel) and counts.
  virtual void run(EvaluationContext& ctx, Rng& rng) = 0;

  // Checked by minimize() before anything is allocated, so a run that cannot work fails with
  // a one-line InputError instead of running for minutes, exhausting memory or returning nothing.
  /// The smallest budget with which this algorithm evaluates at least one point usefully.
  virtual std::size_t min_budget(std::size_t /*dimension*/) const { return 1; }
  /// Estimated peak memory of a run in bytes (a documented upper estimate, not a measurement).
  virtual double memory_estimate(const Problem& /*problem*/, std::size_t /*budget*/) const { return 0.0; }
  /// InputError if the algorithm cannot run on this problem (e.g. NEWUOA needs dimension >= 2).
  virtual void check_problem(const Problem& /*problem*/) const {}
  /// True if the algorithm handles inequality constraints (ranks by feasibility_better or
  /// passes them to a solver that does). A constrained problem is refused otherwise.
  virtual bool supports_constraints() const { return false; }
  /// True for the algorithms that build fronts of a multi-objective problem (they evaluate
  /// through EvaluationContext::evaluate_objectives_batch). Such an algorithm runs only on
  /// problems of two or more objectives, the others only on problems of one.
  virtual bool supports_multiobjective() const { return false; }

  /// The warm start as written (`start=NAME`: a reference point of the problem, or
  /// `start=v0+v1+...`; docs/optimizers.md, "Warm starts"), "" for none. The registry takes it
  /// from any optimizer's options; spec() writes it back.
  const std::string& start() const { return start_; }
  void set_start(std::string text) { start_ = std::move(text); }
  /// True for the algorithms that take a warm start: they evaluate EvaluationContext::start()
  /// in their first batch (CMA-ES as its first mean and first candidate, populations as one
  /// individual, NLopt's local methods as x0). A start is refused for the others.
  virtual bool supports_start() const { return false; }

 private:
  std::string start_;
};

/// The point a warm start names on `problem` (a reference point's name, or the values joined
/// by '+'): InputError naming the option and what is allowed for a name the problem does not
/// have, a wrong count, a non-finite value or a point outside the box.
std::vector<double> resolve_start(const Problem& problem, const std::string& text, const std::string& owner);

/// Population methods: ask() proposes candidates, tell() receives their values.
class AskTellOptimizer : public Optimizer {
 public:
  /// Prepares a run on `bounds`; `rng` must outlive the run (the optimizer keeps a reference).
  virtual void initialize(const Bounds& bounds, std::size_t budget_evals, Rng& rng) = 0;
  /// Candidates as columns (dimension x n), inside the bounds.
  virtual Eigen::MatrixXd ask() = 0;
  /// Values and total violations of the columns of the last ask(), in order (v is all 0 on an
  /// unconstrained problem). Compare points with feasibility_better(f_a, v_a, f_b, v_b).
  virtual void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) = 0;
  /// Multi-objective methods (supports_multiobjective): the objectives of the last ask()'s
  /// columns (objectives x n, column i for column i) and their violations; the single-objective
  /// ones never get this call. set_objectives() gives the number of objectives before
  /// initialize (run() and the Python stepper set it from the problem).
  virtual void tell_objectives(const Eigen::MatrixXd& X, const Eigen::MatrixXd& F, std::span<const double> v);
  void set_objectives(std::size_t m) { objectives_ = m; }
  /// The warm start of the next initialize() (run() sets it from the context; empty: none).
  void set_start_point(std::vector<double> x) { start_point_ = std::move(x); }
  const std::vector<double>& start_point() const { return start_point_; }
  std::size_t objectives() const { return objectives_; }
  /// Exact capping (docs/optimizers.md, "Capping"): for each column of the last ask(), the
  /// incumbent value tell() compares it against — an algorithm may return them only if tell()
  /// uses f[i] for nothing but "does f[i] beat caps[i]" once f[i] > caps[i] (random search:
  /// -inf, only the best so far counts; PSO: the particle's best; DE: the target's value).
  /// A capped column's f[i] is then some value in (caps[i], f(x)]. Empty (the default): every
  /// value is used in full (rankings, means: CMA-ES, FA, FOFA).
  virtual std::vector<double> caps() const { return {}; }
  /// The algorithm's own termination (tolerances); false by default.
  virtual bool converged() const { return false; }
  /// Which criterion ended the run (the stop detail of the result); empty by default.
  virtual std::string convergence_detail() const { return ""; }
  /// ask -> evaluate_batch -> tell (evaluate_objectives_batch -> tell_objectives for fronts)
  /// until the context or the algorithm stops. A batch cut short by the budget is evaluated (the
  /// context keeps its best and its archive) but not told.
  void run(EvaluationContext& ctx, Rng& rng) override;

 private:
  std::size_t objectives_ = 1;
  std::vector<double> start_point_;
};

/// The outcome of one run. No timings: result files must compare byte for byte.
struct RunResult {
  std::string algorithm;
  std::string optimizer_spec;  // canonical: every option (Optimizer::spec)
  std::map<std::string, std::string> options;
  std::string problem;  // canonical spec (Problem::spec)
  std::vector<std::string> variable_names;
  std::uint64_t seed = 0;      // master seed
  std::uint64_t run = 0;       // run index (with seed, determines every stream)
  std::vector<double> best_x;
  double best_f = 0.0;
  bool constrained = false;     // the problem has inequality constraints
  double best_violation = 0.0;  // total violation of best_x (0 = feasible)
  std::size_t evaluations = 0;
  std::size_t max_evals = 0;
  std::optional<double> target, max_seconds;  // the rest of the budget
  StopReason stop = StopReason::none;
  std::string stop_detail;  // e.g. NLopt's result code, CMA-ES's termination criterion
  std::map<std::string, std::string> notes;
  std::vector<TracePoint> trace;
  // Multi-objective runs (objective_names.size() > 1; docs/multiobjective.md): best_f is
  // -hypervolume, the trace its history; the archive is the non-dominated set of every point
  // evaluated, and IGD+ and the additive epsilon are taken against the problem's true front.
  std::vector<std::string> objective_names;
  std::vector<double> reference_objectives;
  std::vector<ParetoArchive::Entry> archive;
  double hypervolume = 0.0;
  std::optional<double> igd_plus, epsilon;
  double seconds = 0.0;  // wall clock; goes to manifests and logs, never into result files
  /// With RunOptions::record_evaluations: every evaluation's f in order (a front problem: its
  /// objectives, objective_names.size() values each), and its x (row-major,
  /// dimension values each) when the dimension is below 7 (what COCO's logger writes).
  std::vector<double> evaluation_f, evaluation_x;
  /// One line: algorithm, problem, best f, evaluations, stop reason.
  std::string brief() const;
};

/// Memory a run may use by default (the CLI's --max-memory): runs estimated above it are refused.
inline constexpr double kDefaultMaxMemoryBytes = 4.0 * 1024 * 1024 * 1024;

struct RunOptions {
  std::uint64_t seed = 1;
  std::uint64_t run = 0;
  int threads = 1;
  ProgressFn progress;  // optional, e.g. a stderr reporter
  double max_memory_bytes = kDefaultMaxMemoryBytes;
  /// Keep every evaluation's f (and x below 7 variables) in RunResult (docs/bbob.md).
  bool record_evaluations = false;
};

/// InputError unless `optimizer` can run on `problem` with `budget` within `max_memory_bytes`
/// (check_problem, min_budget, memory_estimate plus the context's own trace).
void check_run(const Problem& problem, const Optimizer& optimizer, const Budget& budget, double max_memory_bytes);

/// Runs `optimizer` on `problem` within `budget`: checks the run (check_run), creates the
/// context and the run's generator (derive_seed(seed, run, Stream::optimizer)), runs, and
/// collects the result.
RunResult minimize(const Problem& problem, Optimizer& optimizer, const Budget& budget, const RunOptions& options);

}  // namespace gaintune
