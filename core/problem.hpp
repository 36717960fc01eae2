#pragma once
// The problem interface every optimizer sees (docs/problems.md, the public problem API). A user
// problem needs only a name, bounds and evaluate_point (the one evaluation: a point in, what the
// request wants out); everything else is optional, with correct defaults:
//   - what the problem is (objectives, constraints, residuals, capping, names, a known optimum,
//     its reference points and front) is data, declared once in one Capabilities value its
//     constructor sets (declare());
//   - one point's full evaluation is one request (PointRequest: what is wanted, and a cap);
//   - a batch is one request (BatchRequest: the points, what is wanted for each, per-point caps,
//     threads and a deadline); by default it goes point by point through evaluate_point, and a
//     problem with a faster path (SIMD lanes) overrides evaluate_batch, the kernel hook;
//   - everything else (evaluate, evaluate_constrained, residuals, ...) is a non-virtual
//     convenience on these, so a wrapper (ForwardingProblem) that changes evaluate_point changes
//     every entry point.
// Evaluations must be thread-safe: batches are evaluated in parallel by index.
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "point_report.hpp"

namespace gaintune {

/// The most inequality constraints a problem may declare (a bound for user-defined problems).
inline constexpr std::size_t kMaxConstraints = 100000;

/// Box bounds, lower[i] <= upper[i], all finite.
struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;
  std::size_t size() const { return lower.size(); }
  bool contains(std::span<const double> x) const;
  /// Throws InputError naming `what` if sizes differ, values are not finite or lower > upper.
  void validate(const std::string& what) const;
};

/// What a problem offers beyond f(x), declared once (Problem::declare) and fixed for its life.
/// The defaults describe pagmo's minimum: one objective, no constraints, nothing else.
struct Capabilities {
  /// Names of the decision variables (empty: x0, x1, ...).
  std::vector<std::string> variable_names = {};
  /// Objectives, all minimised (docs/multiobjective.md); > 1 needs reference_objectives().
  std::size_t objectives = 1;
  std::vector<std::string> objective_names = {};  // empty: "f" for one objective, f0, f1, ... else
  /// Inequality constraints c(x) <= 0 (pagmo's nic); c_i <= constraint_tolerance is satisfied.
  std::size_t constraints = 0;
  std::vector<std::string> constraint_names = {};  // empty: c0, c1, ...
  double constraint_tolerance = 0.0;
  /// A residual vector r(x) of this size whose 1/2 |r|^2 is the cost or a monotone surrogate of
  /// it (least-squares refinement); 0 = not offered.
  std::size_t residuals = 0;
  /// Exact capping (de Souza, Ritt & López-Ibáñez 2021; docs/optimizers.md, "Capping"): the
  /// problem can stop an evaluation once its cost exceeds the request's cap. Unconstrained
  /// single-objective problems only.
  bool capping = false;
  /// A front problem's ideal point (objectives entries; empty: none): with it, the hypervolume
  /// is that of the objectives normalised to (f - ideal) / (reference - ideal), reference point
  /// (1, ..., 1) — COCO's normalisation of bbob-biobj (docs/bbob.md).
  std::vector<double> ideal_objectives = {};
  /// The known optimal value f* and a minimiser (benchmark functions). For a front, f* is minus
  /// the best hypervolume known, so that f - f* is the hypervolume indicator's gap.
  std::optional<double> known_optimum = {};
  std::optional<std::vector<double>> known_minimizer = {};
  /// The memory the problem holds, in bytes (an estimate; the run's memory check adds it).
  double memory_bytes = 0.0;
  /// Named points every user would compare with (the paper's gains, tuning rules, bbob's xopt),
  /// each inside the box.
  std::vector<NamedPoint> reference_points = {};
  /// The hypervolume's fixed reference point in objective space (objectives entries; required
  /// when objectives > 1): every point of interest is below it in each objective.
  std::vector<double> reference_objectives = {};
  /// About n points of the true Pareto front (benchmarks with known fronts), for IGD+ and the
  /// additive epsilon indicator; empty (or returning none) if unknown.
  std::function<std::vector<std::vector<double>>(std::size_t n)> true_front = {};
};

/// One point's evaluation: what is wanted (non-empty spans) and where it goes. A problem writes
/// every span it is given and may compute more; an empty span is "not wanted". f is empty only
/// in a request for residuals or metrics alone, which reaches only a problem that declares
/// residuals or has a reporter: a problem without either may always write f.
struct PointRequest {
  /// The objectives (objectives entries). With a cap (capping problems), f[0] may be any value
  /// v with cap < v <= f(x) once f(x) > cap; f(x) itself when f(x) <= cap.
  std::span<double> f = {};
  std::span<double> c = {};        // the constraint values (constraints entries)
  std::span<double> r = {};        // the residuals (residuals entries)
  std::span<double> metrics = {};  // the report's metric values (reporter()->metric_names())
  double cap = std::numeric_limits<double>::infinity();
};

/// How a batch is evaluated: threads, an optional deadline checked before each evaluation (a
/// wall-clock limit must hold inside a batch of long evaluations too) and per-point caps.
struct BatchControl {
  int threads = 1;
  std::optional<std::chrono::steady_clock::time_point> deadline = {};
  /// Exact caps (PointRequest::cap) of the columns: caps[i] for column i, or empty (none).
  std::span<const double> caps = {};
  bool expired() const { return deadline && std::chrono::steady_clock::now() >= *deadline; }
};

/// A batch: the columns of X (dimension x n), and for each column what is wanted, as in
/// PointRequest, column-major (column i's objectives at f[i*m .. i*m+m), m = objectives; its
/// constraints at c[i*nc ..], residuals at r[i*nr ..], metrics at metrics[i*nm ..]). violation[i]
/// gets the column's total violation (Problem::violation; 0 unconstrained); done[i] = 1 for
/// every column evaluated, 0 for one skipped because the deadline passed.
struct BatchRequest {
  const Eigen::Ref<const Eigen::MatrixXd>& X;
  std::span<double> f = {};
  std::span<double> violation = {};
  std::span<double> c = {};
  std::span<double> r = {};
  std::span<double> metrics = {};
  std::span<unsigned char> done = {};
  BatchControl control = {};
  std::size_t size() const { return static_cast<std::size_t>(X.cols()); }
  /// Column i's share of the request (the deadline and threads are the batch's).
  PointRequest point(std::size_t i, std::size_t objectives, std::size_t constraints, std::size_t residuals,
                     std::size_t metric_count) const;
};

/// The feasibility rules (Deb 2000) every algorithm and the evaluation context compare points
/// by: with v the total violation (0 for a feasible point, see Problem::violation), a is better
/// than b if it violates less, or equally and has the smaller f. So a feasible point beats an
/// infeasible one, infeasible points are ordered by violation, feasible ones by f; on an
/// unconstrained problem (v = 0 everywhere) this is f_a < f_b. With `ties_win`, an equal f
/// counts as better too (MOEA/D's replacement of a subproblem's solution, g(child) <= g(x)).
inline bool feasibility_better(double fa, double va, double fb, double vb, bool ties_win = false) {
  return va < vb || (va == vb && (fa < fb || (ties_win && fa == fb)));
}

/// Scratch space for constraint values: on the stack up to 16 constraints, so a constrained
/// evaluation allocates nothing.
class ConstraintBuffer {
 public:
  explicit ConstraintBuffer(std::size_t n) : n_(n) {
    if (n > kInline) heap_.resize(n);
  }
  std::span<double> span() { return n_ > kInline ? std::span<double>(heap_) : std::span<double>(inline_.data(), n_); }

 private:
  static constexpr std::size_t kInline = 16;
  std::size_t n_;
  std::array<double, kInline> inline_{};
  std::vector<double> heap_;
};

class Problem {
 public:
  virtual ~Problem() = default;

  // ---- the virtual functions (5): the minimum is name, bounds and evaluate_point ----

  /// Stable identifier, e.g. "pvtol:controller=hob,trajectory=spiral_eight".
  virtual std::string name() const = 0;
  virtual const Bounds& bounds() const = 0;
  /// The one evaluation: one point, everything the request wants (the objectives, and the
  /// constraint values, residuals and metrics the problem declares when asked). Thread-safe;
  /// finite for every x inside the bounds.
  virtual void evaluate_point(std::span<const double> x, const PointRequest& request) const = 0;
  /// The batch kernel hook (BatchRequest). The default evaluates the columns in parallel with
  /// OpenMP (dynamic schedule, control.threads threads) through evaluate_point. If evaluations
  /// throw, the exception of the lowest column index is rethrown after the loop, so 1 and N
  /// threads behave the same. A problem with a faster batch path (SIMD lanes) may override it,
  /// but must keep "result i in slot i, independent of the batch", evaluate_point's values and
  /// these rules.
  virtual void evaluate_batch(const BatchRequest& request) const;
  /// Optional: a report of a point (metrics, time series, figures); nullptr = not offered.
  virtual const PointReporter* reporter() const { return nullptr; }

  // ---- declared once ----

  const Capabilities& capabilities() const { return capabilities_; }
  /// The canonical spec string that rebuilds this problem through the registry: every
  /// parameter with its value ("pvtol:controller=hob,...,w_tv=0.0001"). Set by
  /// ProblemRegistry::make; name() for a problem built by hand.
  std::string spec() const { return spec_.empty() ? name() : spec_; }
  void set_spec(std::string spec) { spec_ = std::move(spec); }
  std::size_t dimension() const { return bounds().size(); }
  std::vector<std::string> variable_names() const;
  std::size_t objective_count() const { return capabilities_.objectives; }
  std::vector<std::string> objective_names() const;
  std::size_t constraint_count() const { return capabilities_.constraints; }
  std::vector<std::string> constraint_names() const;
  double constraint_tolerance() const { return capabilities_.constraint_tolerance; }
  std::size_t residual_count() const { return capabilities_.residuals; }
  bool supports_capping() const { return capabilities_.capping; }
  const std::optional<double>& known_optimum() const { return capabilities_.known_optimum; }
  const std::optional<std::vector<double>>& known_minimizer() const { return capabilities_.known_minimizer; }
  double memory_bytes() const { return capabilities_.memory_bytes; }
  /// Capabilities::reference_points, reference_objectives and true_front (empty if not given).
  const std::vector<NamedPoint>& reference_points() const { return capabilities_.reference_points; }
  const std::vector<double>& reference_objectives() const { return capabilities_.reference_objectives; }
  std::vector<std::vector<double>> true_front(std::size_t n) const;
  /// The number of metrics a request may want (reporter()'s metric names; 0 without a reporter).
  std::size_t metric_count() const;

  // ---- conveniences over evaluate_point / evaluate_batch ----

  /// The (first) objective at x.
  double evaluate(std::span<const double> x) const;
  /// Total violation of constraint values c: the sum of the c_i above the tolerance (0 when
  /// feasible); a NaN constraint counts as the largest finite violation.
  double violation(std::span<const double> c) const;
  /// f(x) with the exact cap (PointRequest::cap).
  double evaluate_capped(std::span<const double> x, double cap) const;
  /// The first objective, writing the constraint values c (constraint_count() entries).
  double evaluate_constrained(std::span<const double> x, std::span<double> c) const;
  /// Every objective (objective_count() entries of f) and the constraint values.
  void evaluate_objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const;
  void residuals(std::span<const double> x, std::span<double> r) const;
  /// The batch entry for the first objective of each column: f[i], violation[i] (may be empty
  /// when unconstrained), done[i]; a multi-objective problem's other objectives are dropped.
  void evaluate_costs(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> violation,
                      std::span<unsigned char> done, const BatchControl& control = {}) const;

 protected:
  /// Sets what the problem offers (constructors; a wrapper adjusts the inner's).
  void declare(Capabilities capabilities) { capabilities_ = std::move(capabilities); }
  /// For evaluate_point overrides: std::logic_error if the request wants residuals the problem
  /// does not declare, or metrics without a reporter (a caller's bug, never answered wrongly).
  void refuse_unoffered(const PointRequest& request) const;
  /// The metric values of x from reporter()'s report (the default's metrics; closed loops call it
  /// for a request's metrics).
  void metrics_from_report(std::span<const double> x, std::span<double> metrics) const;

 private:
  std::string spec_;
  Capabilities capabilities_;
};

/// A problem seen through a wrapper (a pool's gate, a decorator, a scalarisation): it declares
/// the inner's capabilities (reference points and front included) and forwards name, bounds,
/// evaluate_point and reporter to `inner`, so a wrapper overrides only what it changes and cannot
/// drop a capability by forgetting it (pagmo's rule; docs/problems.md). Batches are not forwarded:
/// they go through the wrapper's own evaluate_point (the default), so a wrapper that changes f
/// changes every entry point; one that keeps f may pass batches to the inner's kernel by
/// overriding evaluate_batch with forward_batch. The spec is the inner's.
class ForwardingProblem : public Problem {
 public:
  explicit ForwardingProblem(const Problem& inner) : inner_(inner) {
    set_spec(inner.spec());
    declare(inner.capabilities());
  }
  const Problem& inner() const { return inner_; }

  std::string name() const override { return inner_.name(); }
  const Bounds& bounds() const override { return inner_.bounds(); }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { inner_.evaluate_point(x, request); }
  const PointReporter* reporter() const override { return inner_.reporter(); }

 protected:
  /// The inner's batch path (its SIMD lanes), for wrappers whose values are the inner's.
  void forward_batch(const BatchRequest& request) const { inner_.evaluate_batch(request); }

 private:
  const Problem& inner_;
};

}  // namespace gaintune
