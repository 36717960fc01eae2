#pragma once
// One evaluation context per run (IOHexperimenter/COCO style): every evaluation passes through
// it. It counts, enforces the budget, keeps the best-so-far point and trace, and evaluates
// batches in parallel — so no algorithm re-implements these, and none counts or logs itself.
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "budget.hpp"
#include "pareto.hpp"
#include "problem.hpp"

namespace gaintune {

enum class StopReason {
  none,            // still running
  max_evals,       // the evaluation budget is used up
  target_reached,  // best f <= target
  time_limit,      // wall-clock limit
  converged,       // the algorithm's own criterion (tolerances, stagnation, NLopt's codes)
  failed,          // the algorithm gave up with an error of its own (e.g. NLopt's FAILURE)
};
std::string to_string(StopReason reason);

/// Best-so-far trace entry: after `evals` evaluations the best value was `best_f`.
/// On a constrained problem `violation` is the best point's total violation (0 = feasible); the
/// best follows the feasibility rules, so best_f may rise when the first feasible point arrives.
struct TracePoint {
  std::size_t evals;
  double best_f;
  double violation = 0.0;
  bool operator==(const TracePoint&) const = default;
};

/// Thrown by EvaluationContext::evaluate when nothing is left of the budget. Algorithms that
/// drive their own loop (NLopt, Ceres) catch it at their boundary; minimize() catches the rest.
struct BudgetExhausted : std::exception {
  const char* what() const noexcept override { return "evaluation budget exhausted"; }
};

/// Progress callback: (evaluations done, budget, best f, seconds elapsed).
using ProgressFn = std::function<void(std::size_t, std::size_t, double, double)>;

/// The process-wide default of EvaluationContext's capping switch (`gaintune --capping on|off`,
/// else $GAINTUNE_CAPPING, else on). Results do not depend on it; only the work does.
void set_default_capping(bool on);
bool default_capping();

class EvaluationContext {
 public:
  EvaluationContext(const Problem& problem, Budget budget, int threads = 1);

  const Problem& problem() const { return problem_; }
  const Bounds& bounds() const { return problem_.bounds(); }
  std::size_t dimension() const { return problem_.dimension(); }
  const Budget& budget() const { return budget_; }
  int threads() const { return threads_; }

  /// One evaluation. Throws BudgetExhausted if the budget (or the current limit) is used up,
  /// std::logic_error if x is outside the box (an optimizer bug).
  double evaluate(std::span<const double> x);
  /// The same, also returning the total violation of x (0 on an unconstrained problem).
  double evaluate(std::span<const double> x, double& violation);
  /// The same, also writing the constraint values of x (problem().constraint_count() entries).
  double evaluate(std::span<const double> x, std::span<double> c, double& violation);
  /// Evaluates the first min(n, remaining()) columns of X (dimension x n) in parallel, writes
  /// f[i] for them (+inf for the rest) and returns how many were evaluated. The best-so-far
  /// and trace are updated in column order afterwards, so the result never depends on threads.
  /// With a time limit, columns not yet started when it passes are skipped (+inf, not counted).
  std::size_t evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f);
  /// The same, also writing each column's total violation into v (0 on an unconstrained
  /// problem; +inf for the columns not evaluated). Algorithms compare (f, v) with
  /// feasibility_better.
  std::size_t evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v);
  bool constrained() const { return constrained_; }
  /// Exact capping (docs/optimizers.md, "Capping") for algorithms whose only use of f(x) is
  /// whether it beats an incumbent's value `cap` (random search: the best so far; PSO: the
  /// particle's best; DE: the target's value): as evaluate / evaluate_batch, but the problem
  /// may stop a point as soon as it knows f(x) > cap and return a value in (cap, f(x)]. The
  /// cap used is max(cap, best so far), so the best point, the trace and every comparison
  /// against `cap` are those of the uncapped run, bit for bit. Unconstrained problems only (a
  /// constrained one, or capping switched off, evaluates in full).
  double evaluate_capped(std::span<const double> x, double cap);
  std::size_t evaluate_batch_capped(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v,
                                    std::span<const double> caps);
  /// Objectives of the problem (1, or more for a multi-objective one: docs/multiobjective.md).
  std::size_t objective_count() const { return objectives_; }
  /// Multi-objective batch: evaluates the first min(n, remaining()) columns of X in parallel
  /// into the columns of F (objective_count() x n, resized; +inf for the columns not
  /// evaluated) and their violations into v, offers them to the archive in column order and
  /// then takes the archive's hypervolume up to problem().reference_objectives(). The run's
  /// scalar is best_f() = -hypervolume (minimised like every other cost, so budgets, targets,
  /// traces and the report's statistics apply to fronts unchanged), best_violation() the
  /// archive's least violation, best_x() its first member. Never depends on the thread count.
  std::size_t evaluate_objectives_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& F, std::span<double> v);
  /// The non-dominated archive of every point evaluated so far (multi-objective runs).
  const ParetoArchive& archive() const { return archive_; }
  /// The archive's hypervolume (its feasible members; 0 before any is inside the reference box).
  double hypervolume() const { return hypervolume_; }
  /// Capping on (default) or off; results are the same, only the work differs.
  void set_capping(bool on) { capping_ = on; }
  bool capping() const { return capping_ && !constrained_ && problem_.supports_capping(); }
  /// One residual evaluation (for least-squares refinement): counts as one evaluation, but
  /// updates neither best nor trace, since it does not produce the true cost.
  void evaluate_residuals(std::span<const double> x, std::span<double> r);
  /// Residual vectors of several points (rs[i] sized by the caller), in parallel by index with
  /// threads() threads; each counts as one evaluation. BudgetExhausted (nothing evaluated) if
  /// fewer than xs.size() evaluations are left; an exception of an evaluation is rethrown after
  /// the loop (the lowest index's), as in Problem::evaluate_batch.
  void evaluate_residuals_batch(const std::vector<std::vector<double>>& xs, std::vector<std::vector<double>>& rs);

  std::size_t evaluations() const { return evals_; }
  /// Evaluations left before the budget or the current limit.
  std::size_t remaining() const;
  /// True once the budget, the limit, the target or the time limit is reached.
  bool should_stop() const;
  StopReason stop_reason() const;

  /// Lowers the evaluation limit for a stage of a composite run (e.g. A of A+ceres); clamps to
  /// the budget. clear_limit() restores the full budget.
  void set_limit(std::size_t max_evals);
  void clear_limit() { limit_ = budget_.max_evals; }

  double best_f() const { return best_f_; }
  /// Total violation of the best point (0 when it is feasible or the problem unconstrained).
  double best_violation() const { return best_v_; }
  const std::vector<double>& best_x() const { return best_x_; }
  bool has_best() const { return !best_x_.empty(); }
  const std::vector<TracePoint>& trace() const { return trace_; }

  /// Keeps every evaluation's f (a front problem: its objective_count() objectives), in order,
  /// and its x when `with_x`, for the loggers of other tools' formats (COCO's: docs/bbob.md);
  /// off by default.
  void record_evaluations(bool with_x) {
    recording_ = true;
    recording_x_ = with_x;
  }
  const std::vector<double>& evaluation_values() const { return recorded_f_; }
  /// The run's warm start (empty: none; minimize() sets it from Optimizer::start()), and f the
  /// first time that point was evaluated.
  void set_start(std::vector<double> x) { warm_start_ = std::move(x); }
  const std::vector<double>& start() const { return warm_start_; }
  const std::optional<double>& start_value() const { return warm_start_f_; }
  /// The recorded points, dimension() values each (with_x only).
  const std::vector<double>& evaluation_points() const { return recorded_x_; }

  /// Algorithm-specific facts for the result (e.g. NLopt's result code, restarts).
  void note(const std::string& key, const std::string& value) { notes_[key] = value; }
  const std::map<std::string, std::string>& notes() const { return notes_; }
  /// Lets an algorithm report that it stopped by its own criterion; `detail` names it (e.g.
  /// NLopt's result code, CMA-ES's termination criterion) and goes into the result.
  void mark_converged(const std::string& detail = "") {
    converged_ = true;
    stop_detail_ = detail;
  }
  /// The algorithm stopped with an error of its own (kept as the stop detail).
  void mark_failed(const std::string& detail) {
    failed_ = true;
    stop_detail_ = detail;
  }
  /// Clears those flags (a composite run starts its next stage).
  void reset_converged() {
    converged_ = failed_ = false;
    stop_detail_.clear();
  }
  const std::string& stop_detail() const { return stop_detail_; }
  /// True once the time limit has passed (never before the first evaluation).
  bool time_is_up() const;

  double elapsed_seconds() const;
  /// Called after every evaluate/evaluate_batch at most every `interval` seconds (and at the end).
  void set_progress(ProgressFn fn, double interval_seconds = 1.0);
  void report_progress(bool force = false);

 private:
  void check_inside(std::span<const double> x) const;
  std::size_t run_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v,
                        std::span<const double> caps);
  void record(std::span<const double> x, double f, double v);
  void record_archive();  // after a point entered the archive: hypervolume, best, trace

  const Problem& problem_;
  Budget budget_;
  int threads_;
  std::size_t evals_ = 0;
  std::size_t limit_;
  bool constrained_;
  std::size_t objectives_;
  std::vector<double> reference_objectives_;
  ParetoArchive archive_;
  double hypervolume_ = 0.0;
  double best_f_ = std::numeric_limits<double>::infinity();
  double best_v_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
  std::vector<TracePoint> trace_;
  bool recording_ = false, recording_x_ = false;
  std::vector<double> recorded_f_, recorded_x_;
  std::vector<double> warm_start_;
  std::optional<double> warm_start_f_;
  std::map<std::string, std::string> notes_;
  bool converged_ = false, failed_ = false;
  bool capping_ = default_capping();
  std::string stop_detail_;
  std::chrono::steady_clock::time_point start_;
  ProgressFn progress_;
  double progress_interval_ = 1.0;
  double last_progress_ = -1.0;
  std::size_t last_progress_evals_ = static_cast<std::size_t>(-1);
};

}  // namespace gaintune
