#include "core/evaluation.hpp"
#include "core/interrupt.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"

namespace gaintune {

std::string to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::max_evals: return "max_evals";
    case StopReason::target_reached: return "target_reached";
    case StopReason::time_limit: return "time_limit";
    case StopReason::converged: return "converged";
    case StopReason::failed: return "failed";
  }
  return "?";
}

namespace {
std::atomic<int> capping_default{-1};  // -1: not set (the environment, else on)
}

void set_default_capping(bool on) { capping_default.store(on ? 1 : 0); }

bool default_capping() {
  const int v = capping_default.load();
  if (v >= 0) return v == 1;
  const char* env = std::getenv("GAINTUNE_CAPPING");
  return !(env && std::string(env) == "off");
}

EvaluationContext::EvaluationContext(const Problem& problem, Budget budget, int threads)
    : problem_(problem), budget_(budget), threads_(std::max(1, threads)), limit_(budget.max_evals),
      constrained_(problem.constraint_count() > 0), objectives_(problem.objective_count()),
      reference_objectives_(objectives_ > 1 ? problem.reference_objectives() : std::vector<double>{}),
      start_(std::chrono::steady_clock::now()) {
  budget_.validate();
  problem_.bounds().validate("problem " + problem_.name());
  if (objectives_ > 1 && reference_objectives_.size() != objectives_)
    throw std::logic_error("problem " + problem_.name() + ": a multi-objective problem needs a reference point of " +
                           std::to_string(objectives_) + " objectives");
}

void EvaluationContext::check_inside(std::span<const double> x) const {
  if (x.size() != dimension())
    throw std::logic_error("evaluation of a point of dimension " + std::to_string(x.size()) + ", problem has " +
                           std::to_string(dimension()));
  if (!bounds().contains(x)) {
    std::string where;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!(x[i] >= bounds().lower[i] && x[i] <= bounds().upper[i])) where = "x" + std::to_string(i) + " = " + std::to_string(x[i]);
    throw std::logic_error("an optimizer evaluated a point outside the box (a bug): " + where);
  }
}

void EvaluationContext::record(std::span<const double> x, double f, double v) {
  // Problems promise finite values (docs/extending.md, "Values a problem returns"); one that
  // breaks it stops the run here, the one place every evaluation passes, before anything
  // unreadable (a null best_f, an inf in trace.csv) could be written. (A front's objective may
  // be +inf, a metric that does not exist at the point: its archive and hypervolume handle it.)
  if (!std::isfinite(f) && (std::isnan(f) || problem_.objective_count() == 1))
    throw InputError("problem " + quote_text<200>(problem_.spec()) + ": an evaluation returned " + format_exact(f) +
                     "; a problem returns finite values (a finite penalty for a failed evaluation: docs/extending.md)");
  ++evals_;
  if (!warm_start_f_ && !warm_start_.empty() && std::equal(x.begin(), x.end(), warm_start_.begin(), warm_start_.end())) warm_start_f_ = f;
  if (recording_) {
    recorded_f_.push_back(f);
    if (recording_x_) recorded_x_.insert(recorded_x_.end(), x.begin(), x.end());
  }
  // The first point is the best whatever its violation.
  if (!best_x_.empty() ? feasibility_better(f, v, best_f_, best_v_) : !std::isnan(f)) {
    best_f_ = f;
    best_v_ = v;
    best_x_.assign(x.begin(), x.end());
    trace_.push_back({evals_, f, v});
  }
}

double EvaluationContext::evaluate(std::span<const double> x) {
  double v;
  return evaluate(x, v);
}

double EvaluationContext::evaluate(std::span<const double> x, double& violation) {
  ConstraintBuffer c(problem_.constraint_count());
  return evaluate(x, c.span(), violation);
}

double EvaluationContext::evaluate(std::span<const double> x, std::span<double> c, double& violation) {
  if (remaining() == 0 || time_is_up()) throw BudgetExhausted();
  check_inside(x);
  double f;
  if (constrained_) {
    if (c.size() != problem_.constraint_count()) throw std::logic_error("evaluate: constraint span of the wrong size");
    f = problem_.evaluate_constrained(x, c);
    violation = problem_.violation(c);
  } else {
    f = problem_.evaluate(x);
    violation = 0.0;
  }
  record(x, f, violation);
  report_progress();
  return f;
}

std::size_t EvaluationContext::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f) {
  std::vector<double> v(static_cast<std::size_t>(X.cols()));
  return evaluate_batch(X, f, v);
}

double EvaluationContext::evaluate_capped(std::span<const double> x, double cap) {
  if (!capping()) return evaluate(x);
  if (remaining() == 0 || time_is_up()) throw BudgetExhausted();
  check_inside(x);
  const double f = problem_.evaluate_capped(x, std::max(cap, best_f_));
  record(x, f, 0.0);
  report_progress();
  return f;
}

std::size_t EvaluationContext::evaluate_batch_capped(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                                                     std::span<double> v, std::span<const double> caps) {
  const auto n = static_cast<std::size_t>(X.cols());
  if (caps.size() < n) throw std::logic_error("evaluate_batch_capped: fewer caps than columns");
  if (!capping()) return run_batch(X, f, v, {});
  // The caps as the problem sees them: never below the best so far (before this batch), so a
  // capped column can neither become the best nor enter the trace.
  std::vector<double> c(caps.begin(), caps.begin() + static_cast<long>(n));
  for (double& ci : c) ci = std::max(ci, best_f_);
  return run_batch(X, f, v, c);
}

std::size_t EvaluationContext::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                                              std::span<double> v) {
  return run_batch(X, f, v, {});
}


std::size_t EvaluationContext::run_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v,
                                         std::span<const double> caps) {
  const auto n = static_cast<std::size_t>(X.cols());
  if (f.size() < n || v.size() < n) throw std::logic_error("evaluate_batch: result span smaller than the batch");
  const std::size_t m = std::min(n, remaining());
  for (std::size_t i = 0; i < m; ++i) check_inside(std::span<const double>(X.col(static_cast<long>(i)).data(), dimension()));
  std::fill(f.begin(), f.end(), std::numeric_limits<double>::infinity());
  std::fill(v.begin(), v.end(), constrained_ ? std::numeric_limits<double>::infinity() : 0.0);
  std::vector<unsigned char> done(m, 0);
  std::size_t first = 0;
  if (m > 0 && evals_ == 0 && budget_.max_seconds) {  // a time limit never stops a run before its first evaluation
    problem_.evaluate_costs(X.leftCols(1), f.first(1), constrained_ ? v.first(1) : std::span<double>(),
                     std::span<unsigned char>(done).first(1), BatchControl{1, std::nullopt, caps.empty() ? caps : caps.first(1)});
    first = 1;
  }
  if (m > first) {
    BatchControl control{threads_, std::nullopt, caps.empty() ? caps : caps.subspan(first, m - first)};
    if (budget_.max_seconds)
      control.deadline = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(*budget_.max_seconds));
    problem_.evaluate_costs(X.middleCols(static_cast<long>(first), static_cast<long>(m - first)), f.subspan(first, m - first),
                     constrained_ ? v.subspan(first, m - first) : std::span<double>(), std::span<unsigned char>(done).subspan(first),
                     control);
  }
  std::size_t count = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!done[i]) {
      f[i] = std::numeric_limits<double>::infinity();
      v[i] = constrained_ ? std::numeric_limits<double>::infinity() : 0.0;
      continue;
    }
    record(std::span<const double>(X.col(static_cast<long>(i)).data(), dimension()), f[i], v[i]);
    ++count;
  }
  report_progress();
  return count;
}

std::size_t EvaluationContext::evaluate_objectives_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& F,
                                                         std::span<double> v) {
  const auto n = static_cast<std::size_t>(X.cols());
  const auto mo = static_cast<long>(objectives_);
  if (v.size() < n) throw std::logic_error("evaluate_objectives_batch: violation span smaller than the batch");
  const std::size_t m = std::min(n, remaining());
  for (std::size_t i = 0; i < m; ++i) check_inside(std::span<const double>(X.col(static_cast<long>(i)).data(), dimension()));
  F.setConstant(mo, X.cols(), std::numeric_limits<double>::infinity());
  std::fill(v.begin(), v.end(), constrained_ ? std::numeric_limits<double>::infinity() : 0.0);
  std::vector<unsigned char> done(m, 0);
  auto run = [&](std::size_t first, std::size_t count, const BatchControl& control) {
    // F is column-major with objective_count() rows: its columns are the request's f layout.
    problem_.evaluate_batch(BatchRequest{.X = X.middleCols(static_cast<long>(first), static_cast<long>(count)),
                                         .f = std::span<double>(F.col(static_cast<long>(first)).data(), count * objectives_),
                                         .violation = constrained_ ? v.subspan(first, count) : std::span<double>(),
                                         .done = std::span<unsigned char>(done).subspan(first, count),
                                         .control = control});
  };
  std::size_t first = 0;
  if (m > 0 && evals_ == 0 && budget_.max_seconds) {  // a time limit never stops a run before its first evaluation
    run(0, 1, BatchControl{1, std::nullopt, {}});
    first = 1;
  }
  if (m > first) {
    BatchControl control{threads_, std::nullopt, {}};
    if (budget_.max_seconds)
      control.deadline = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(*budget_.max_seconds));
    run(first, m - first, control);
  }
  std::size_t count = 0;
  bool grew = false;
  for (std::size_t i = 0; i < m; ++i) {
    const auto c = static_cast<long>(i);
    if (!done[i]) {
      F.col(c).setConstant(std::numeric_limits<double>::infinity());
      v[i] = constrained_ ? std::numeric_limits<double>::infinity() : 0.0;
      continue;
    }
    for (long k = 0; k < mo; ++k)  // NaN never enters the archive (a second line, as in record())
      if (std::isnan(F(k, c))) F(k, c) = std::numeric_limits<double>::infinity();
    ++evals_;
    ++count;
    if (recording_) {
      for (long k = 0; k < mo; ++k) recorded_f_.push_back(F(k, c));
      if (recording_x_) recorded_x_.insert(recorded_x_.end(), X.col(c).data(), X.col(c).data() + dimension());
    }
    grew = archive_.offer(std::span<const double>(X.col(c).data(), dimension()),
                          std::span<const double>(F.col(c).data(), objectives_), v[i], evals_) || grew;
  }
  // Once per batch (a front of thousands of points makes a hypervolume per evaluation costly):
  // the trace holds the value after the batch, at its last evaluation.
  if (grew) record_archive();
  report_progress();
  return count;
}

void EvaluationContext::record_archive() {
  const auto& ideal = problem_.capabilities().ideal_objectives;
  if (ideal.size() == objectives_) {  // COCO's normalisation: ideal -> 0, reference -> 1
    auto points = archive_.feasible_objectives();
    for (auto& p : points)
      for (std::size_t k = 0; k < objectives_; ++k) p[k] = (p[k] - ideal[k]) / (reference_objectives_[k] - ideal[k]);
    hypervolume_ = gaintune::hypervolume(points, std::vector<double>(objectives_, 1.0));
  } else {
    hypervolume_ = gaintune::hypervolume(archive_.feasible_objectives(), reference_objectives_);
  }
  double least = std::numeric_limits<double>::infinity();
  for (const auto& e : archive_.entries()) least = std::min(least, e.violation);
  const double f = hypervolume_ > 0.0 ? -hypervolume_ : 0.0;  // the hypervolume never shrinks
  if (best_x_.empty() || feasibility_better(f, least, best_f_, best_v_)) {
    best_f_ = f;
    best_v_ = least;
    trace_.push_back({evals_, f, least});
  }
  best_x_ = archive_.entries().front().x;
}

void EvaluationContext::evaluate_residuals(std::span<const double> x, std::span<double> r) {
  if (remaining() == 0 || time_is_up()) throw BudgetExhausted();
  check_inside(x);
  problem_.residuals(x, r);
  ++evals_;
  report_progress();
}

void EvaluationContext::evaluate_residuals_batch(const std::vector<std::vector<double>>& xs,
                                                 std::vector<std::vector<double>>& rs) {
  if (remaining() < xs.size() || time_is_up()) throw BudgetExhausted();
  for (const auto& x : xs) check_inside(x);
  const std::size_t nr = problem_.residual_count(), d = dimension();
  for (const auto& r : rs)
    if (r.size() != nr) throw std::logic_error("evaluate_residuals_batch: a residual vector of the wrong size");
  Eigen::MatrixXd X(static_cast<long>(d), static_cast<long>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) std::copy(xs[i].begin(), xs[i].end(), X.col(static_cast<long>(i)).data());
  std::vector<double> r(nr * xs.size());
  std::vector<unsigned char> done(xs.size());
  problem_.evaluate_batch(BatchRequest{.X = X, .r = r, .done = done, .control = BatchControl{.threads = threads_}});  // PVTOL: in SIMD lanes
  for (std::size_t i = 0; i < xs.size(); ++i) std::copy_n(r.begin() + static_cast<long>(i * nr), nr, rs[i].begin());
  evals_ += xs.size();
  report_progress();
}

std::size_t EvaluationContext::remaining() const { return evals_ >= limit_ ? 0 : limit_ - evals_; }

StopReason EvaluationContext::stop_reason() const {
  if (budget_.target && best_v_ == 0.0 && best_f_ <= *budget_.target) return StopReason::target_reached;
  if (evals_ >= budget_.max_evals) return StopReason::max_evals;
  if (time_is_up()) return StopReason::time_limit;
  if (failed_) return StopReason::failed;
  if (converged_) return StopReason::converged;
  return StopReason::none;
}

bool EvaluationContext::time_is_up() const {
  return budget_.max_seconds && evals_ > 0 && elapsed_seconds() >= *budget_.max_seconds;
}

bool EvaluationContext::should_stop() const { return remaining() == 0 || stop_reason() != StopReason::none; }

void EvaluationContext::set_limit(std::size_t max_evals) { limit_ = std::min(max_evals, budget_.max_evals); }

double EvaluationContext::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void EvaluationContext::set_progress(ProgressFn fn, double interval_seconds) {
  progress_ = std::move(fn);
  progress_interval_ = interval_seconds;
}

void EvaluationContext::report_progress(bool force) {
  if (!force && interrupt_requested()) throw Interrupted();
  if (!progress_) return;
  const double now = elapsed_seconds();
  if (!force && last_progress_ >= 0.0 && now - last_progress_ < progress_interval_) return;
  if (force && last_progress_evals_ == evals_) return;  // the final call repeats nothing
  last_progress_ = now;
  last_progress_evals_ = evals_;
  progress_(evals_, budget_.max_evals, best_f_, now);
}

}  // namespace gaintune
