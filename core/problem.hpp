#pragma once
// The problem interface every optimizer sees (pagmo-style: a user problem needs little more
// than bounds and `evaluate`; the rest are optional capabilities). `evaluate` must be
// thread-safe: batches are evaluated in parallel by index.
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/point_report.hpp"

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

/// How a batch is evaluated: threads, and an optional deadline checked before each evaluation
/// (a wall-clock limit must hold inside a batch of long evaluations too).
struct BatchControl {
  int threads = 1;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Optional exact capping (Problem::evaluate_capped): caps[i] for column i, or empty.
  std::span<const double> caps = {};
  bool expired() const { return deadline && std::chrono::steady_clock::now() >= *deadline; }
};

/// The feasibility rules (Deb 2000) every algorithm and the evaluation context compare points
/// by: with v the total violation (0 for a feasible point, see Problem::violation), a is better
/// than b if it violates less, or equally and has the smaller f. So a feasible point beats an
/// infeasible one, infeasible points are ordered by violation, feasible ones by f; on an
/// unconstrained problem (v = 0 everywhere) this is f_a < f_b.
inline bool feasibility_better(double fa, double va, double fb, double vb) {
  return va < vb || (va == vb && fa < fb);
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
  /// Stable identifier, e.g. "pvtol:controller=hob,trajectory=spiral_eight".
  virtual std::string name() const = 0;
  /// The canonical spec string that rebuilds this problem through the registry: every
  /// parameter with its value ("pvtol:controller=hob,...,w_tv=0.0001"). Set by
  /// ProblemRegistry::make; name() for a problem built by hand.
  std::string spec() const { return spec_.empty() ? name() : spec_; }
  void set_spec(std::string spec) { spec_ = std::move(spec); }
  virtual const Bounds& bounds() const = 0;
  std::size_t dimension() const { return bounds().size(); }
  /// Names of the decision variables, in order (default x0, x1, ...).
  virtual std::vector<std::string> variable_names() const;
  /// Objective to minimise. Thread-safe; finite for every x inside the bounds.
  virtual double evaluate(std::span<const double> x) const = 0;
  /// Exact capping (de Souza, Ritt & López-Ibáñez 2021; docs/optimizers.md, "Capping"): f(x)
  /// when f(x) <= cap; otherwise f(x) or any value v with cap < v <= f(x) — a problem whose
  /// cost only grows while it is computed (a closed loop's J over simulated time) may stop as
  /// soon as it exceeds cap. Unconstrained problems only. The default ignores the cap.
  virtual double evaluate_capped(std::span<const double> x, double cap) const {
    (void)cap;
    return evaluate(x);
  }
  /// True when evaluate_capped can stop early (else capping saves nothing).
  virtual bool supports_capping() const { return false; }

  /// Batch evaluation: column i of X (dimension x n) -> f[i], done[i] = 1; a column skipped
  /// because the deadline passed gets done[i] = 0. The default evaluates the columns in
  /// parallel with OpenMP (dynamic schedule, control.threads threads). If evaluations throw,
  /// the exception of the lowest column index is rethrown after the loop, so 1 and N threads
  /// behave the same (an exception never crosses the OpenMP region). A problem with a faster
  /// batch path may override it, but must keep "result i in slot i" and these rules.
  /// For a constrained problem `violation` (same size as f) receives violation(c(x)) of each
  /// column; for an unconstrained one it may be empty. With control.caps (unconstrained
  /// problems), f[i] is evaluate_capped(column i, caps[i]); ignoring the caps is always allowed.
  virtual void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                              std::span<double> violation, std::span<unsigned char> done,
                              const BatchControl& control) const;

  /// Optional: inequality constraints c(x) <= 0 (pagmo's `nic`). constraint_count() == 0 (the
  /// default) means unconstrained. A constrained problem implements evaluate_constrained, which
  /// returns f and writes c (constraint_count() entries); evaluate() returns the same f.
  virtual std::size_t constraint_count() const { return 0; }
  /// Names of the constraints, in order (default c0, c1, ...).
  virtual std::vector<std::string> constraint_names() const;
  virtual double evaluate_constrained(std::span<const double> x, std::span<double> c) const;
  /// c_i <= tolerance counts as satisfied (default 0, pagmo's c_tol).
  virtual double constraint_tolerance() const { return 0.0; }
  /// Total violation of constraint values c: the sum of the c_i above the tolerance (0 when
  /// feasible); a NaN constraint counts as the largest finite violation.
  double violation(std::span<const double> c) const;

  /// Optional: several objectives, all minimised (docs/multiobjective.md). With
  /// objective_count() > 1, evaluate_objectives writes them (objective_count() entries of f)
  /// and the constraint values (constraint_count() entries of c); evaluate() and
  /// evaluate_constrained() return the first objective (what single-objective code sees; the
  /// optimizers refuse such a problem unless they build fronts). The default (one objective)
  /// writes evaluate_constrained's value.
  virtual std::size_t objective_count() const { return 1; }
  /// Names of the objectives, in order (default f0, f1, ...; "f" for one objective).
  virtual std::vector<std::string> objective_names() const;
  virtual void evaluate_objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const;
  /// The hypervolume's fixed reference point in objective space (objective_count() entries;
  /// required when objective_count() > 1): every point of interest is below it in each
  /// objective, and runs are compared by the volume they dominate up to it.
  virtual std::vector<double> reference_objectives() const { return {}; }
  /// Optional: about n points of the true Pareto front (benchmarks with known fronts), for
  /// IGD+ and the additive epsilon indicator; empty if unknown.
  virtual std::vector<std::vector<double>> true_front(std::size_t /*n*/) const { return {}; }
  /// Batch of objective vectors: column i of X -> column i of F (objective_count() x n),
  /// violation[i] (constrained problems; else may be empty), done[i] = 1; the rules of
  /// evaluate_batch (parallel by index, lowest index's exception, deadline).
  virtual void evaluate_objectives_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> F,
                                         std::span<double> violation, std::span<unsigned char> done,
                                         const BatchControl& control) const;

  /// Optional: a residual vector r(x) whose 1/2 |r|^2 is the cost or a monotone surrogate of
  /// it (for least-squares refinement). residual_count() == 0 means "not offered".
  virtual std::size_t residual_count() const { return 0; }
  virtual void residuals(std::span<const double> x, std::span<double> r) const;
  /// The residual vectors of many points (rs[i] sized residual_count()), `threads` at most;
  /// the same values as residuals() point by point. Default: residuals() in parallel by index
  /// (the lowest index's exception is rethrown).
  virtual void residuals_batch(const std::vector<std::vector<double>>& xs, std::vector<std::vector<double>>& rs,
                               int threads) const;

  /// Optional: a report of a point (metrics, time series, figures); nullptr = not offered.
  /// Closed-loop problems return themselves.
  virtual const PointReporter* reporter() const { return nullptr; }
  /// Optional: named points every user would compare with (the paper's gains, tuning rules).
  /// Each lies inside the box.
  virtual std::vector<NamedPoint> reference_points() const { return {}; }

  /// Optional: the memory this object holds, in bytes (an estimate; the run's memory check adds
  /// it to the optimizer's).
  virtual double memory_bytes() const { return 0.0; }

  /// Optional: the known optimal value f* and a minimiser (benchmark functions).
  virtual std::optional<double> known_optimum() const { return std::nullopt; }
  virtual std::optional<std::vector<double>> known_minimizer() const { return std::nullopt; }

 private:
  std::string spec_;
};

/// A problem seen through a wrapper (a pool's gate, a decorator, a scalarisation): every
/// virtual function forwards to `inner`, so a wrapper overrides only what it changes and cannot
/// drop a capability by forgetting it (pagmo's rule; docs/problems.md). The spec is the inner's.
class ForwardingProblem : public Problem {
 public:
  explicit ForwardingProblem(const Problem& inner) : inner_(inner) { set_spec(inner.spec()); }
  const Problem& inner() const { return inner_; }

  std::string name() const override { return inner_.name(); }
  const Bounds& bounds() const override { return inner_.bounds(); }
  std::vector<std::string> variable_names() const override { return inner_.variable_names(); }
  double evaluate(std::span<const double> x) const override { return inner_.evaluate(x); }
  double evaluate_capped(std::span<const double> x, double cap) const override { return inner_.evaluate_capped(x, cap); }
  bool supports_capping() const override { return inner_.supports_capping(); }
  void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> violation,
                      std::span<unsigned char> done, const BatchControl& control) const override {
    inner_.evaluate_batch(X, f, violation, done, control);
  }
  std::size_t constraint_count() const override { return inner_.constraint_count(); }
  std::vector<std::string> constraint_names() const override { return inner_.constraint_names(); }
  double evaluate_constrained(std::span<const double> x, std::span<double> c) const override { return inner_.evaluate_constrained(x, c); }
  double constraint_tolerance() const override { return inner_.constraint_tolerance(); }
  std::size_t objective_count() const override { return inner_.objective_count(); }
  std::vector<std::string> objective_names() const override { return inner_.objective_names(); }
  void evaluate_objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const override {
    inner_.evaluate_objectives(x, f, c);
  }
  std::vector<double> reference_objectives() const override { return inner_.reference_objectives(); }
  std::vector<std::vector<double>> true_front(std::size_t n) const override { return inner_.true_front(n); }
  void evaluate_objectives_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> F,
                                 std::span<double> violation, std::span<unsigned char> done,
                                 const BatchControl& control) const override {
    inner_.evaluate_objectives_batch(X, F, violation, done, control);
  }
  std::size_t residual_count() const override { return inner_.residual_count(); }
  void residuals(std::span<const double> x, std::span<double> r) const override { inner_.residuals(x, r); }
  void residuals_batch(const std::vector<std::vector<double>>& xs, std::vector<std::vector<double>>& rs,
                       int threads) const override {
    inner_.residuals_batch(xs, rs, threads);
  }
  const PointReporter* reporter() const override { return inner_.reporter(); }
  std::vector<NamedPoint> reference_points() const override { return inner_.reference_points(); }
  double memory_bytes() const override { return inner_.memory_bytes(); }
  std::optional<double> known_optimum() const override { return inner_.known_optimum(); }
  std::optional<std::vector<double>> known_minimizer() const override { return inner_.known_minimizer(); }

 private:
  const Problem& inner_;
};

}  // namespace gaintune
