#include "core/goals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune {

std::string Requirement::text() const { return metric + (at_most ? "<" : ">") + format_exact(bound); }

double Requirement::constraint(double value) const {
  // An infinite metric on the side the bound allows meets it (a gain margin without a phase
  // crossover is +inf, and gm>2 holds): -1, as a value twice the bound; on the other side,
  // and NaN, it is the largest violation.
  if (std::isinf(value) && (value > 0.0) != at_most) return -1.0;
  if (!std::isfinite(value)) return std::numeric_limits<double>::infinity();
  if (bound > 0.0) return at_most ? value / bound - 1.0 : 1.0 - value / bound;
  return at_most ? value - bound : bound - value;  // no relative scale at or below 0
}

void check_reference_volume(std::span<const double> reference, const std::string& what) {
  double volume = 1.0;
  for (double r : reference) volume *= 1.0 + std::fabs(r);
  if (!(volume <= kMaxReferenceVolume))
    throw InputError(what + ": the box of the reference point is too large for a finite hypervolume (the product of 1 + |r_k| "
                     "must be at most 1e300; scale the objectives or give a smaller reference)");
}

MetricGoals parse_metric_goals(const std::string& require, const std::string& objectives, const std::string& reference,
                               const std::string& what) {
  MetricGoals g;
  if (!require.empty())
    for (const std::string& item : split_list(require)) {
      const auto at = item.find_first_of("<>");
      if (item.find("<=") != std::string::npos || item.find(">=") != std::string::npos)
        throw InputError(what + ": require: " + quote_text(item) + ": write METRIC<BOUND (at most) or METRIC>BOUND (at least), "
                         "without '=' (e.g. rms_error<0.0033: a bound is met when equal)");
      if (at == std::string::npos || at == 0 || item.find_first_of("<>", at + 1) != std::string::npos)
        throw InputError(what + ": require: " + quote_text(item) + " is not METRIC<BOUND or METRIC>BOUND (e.g. rms_error<0.0033)");
      Requirement r{item.substr(0, at), item[at] == '<', parse_double(item.substr(at + 1), what + ": require: " + item.substr(0, at))};
      if (!std::isfinite(r.bound)) throw InputError(what + ": require: the bound of " + quote_text(r.metric) + " must be finite");
      if (r.bound != 0.0 && std::fabs(r.bound) < std::numeric_limits<double>::min())
        throw InputError(what + ": require: the bound of " + quote_text(r.metric) + " (" + format_exact(r.bound) +
                         ") is below the smallest normal double 2.2250738585072014e-308 in magnitude (metric / bound would overflow); "
                         "give 0 or a larger bound");
      for (const auto& other : g.require)
        if (other.metric == r.metric && other.at_most == r.at_most)
          throw InputError(what + ": require: " + quote_text(r.metric) + " is bounded twice in the same direction");
      g.require.push_back(std::move(r));
    }
  if (!objectives.empty()) {
    g.objectives = split_list(objectives);
    if (g.objectives.size() < 2) throw InputError(what + ": objectives: give two or more metrics joined by '+' (e.g. rms_error+effort)");
    for (std::size_t i = 0; i < g.objectives.size(); ++i)
      if (std::find(g.objectives.begin(), g.objectives.begin() + static_cast<long>(i), g.objectives[i]) != g.objectives.begin() + static_cast<long>(i))
        throw InputError(what + ": objectives: " + quote_text(g.objectives[i]) + " is listed twice");
  }
  if (!reference.empty()) {
    if (g.objectives.empty()) throw InputError(what + ": reference: needs objectives=...");
    for (const std::string& v : split_list(reference)) g.reference.push_back(parse_double(v, what + ": reference"));
    if (g.reference.size() != g.objectives.size())
      throw InputError(what + ": reference: " + std::to_string(g.reference.size()) + " values for " +
                       std::to_string(g.objectives.size()) + " objectives");
    for (double v : g.reference)
      if (!std::isfinite(v)) throw InputError(what + ": reference: values must be finite");
    check_reference_volume(g.reference, what + ": reference");
  }
  return g;
}

Decision parse_decision(const std::string& pick, const std::string& least, const std::vector<std::string>& objectives,
                        const std::string& what, const std::string& pick_key, const std::string& least_key) {
  Decision d;
  d.least_name = least.empty() ? (objectives.empty() ? "" : objectives.front()) : least;
  auto index = [&](const std::string& name, const std::string& key) {
    const auto it = std::find(objectives.begin(), objectives.end(), name);
    if (it == objectives.end())
      throw InputError(what + ": " + key + ": unknown objective " + quote_text(name) + " (allowed: " + join(objectives) + ")");
    return static_cast<std::size_t>(it - objectives.begin());
  };
  if (!pick.empty()) {
    d.pick = parse_metric_goals(pick, "", "", what + ": " + pick_key).require;
    for (const auto& r : d.pick) d.at.push_back(index(r.metric, pick_key));
  }
  d.least = index(d.least_name, least_key);
  return d;
}

bool meets(const Decision& d, const std::vector<double>& f) {
  for (std::size_t r = 0; r < d.pick.size(); ++r)
    if (!(d.pick[r].constraint(f.at(d.at[r])) <= 0.0)) return false;
  return true;
}

long decide(const Decision& d, const std::vector<std::vector<double>>& front) {
  long best = -1;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const double v = front[i].at(d.least);
    if (meets(d, front[i]) && (best < 0 || v < front[static_cast<std::size_t>(best)][d.least])) best = static_cast<long>(i);
  }
  return best;
}

std::vector<std::pair<std::string, std::string>> canonical_goal_keys(const MetricGoals& goals) {
  std::vector<std::pair<std::string, std::string>> out;
  auto joined = [](const auto& items, auto text) {
    std::string s;
    for (const auto& i : items) s += (s.empty() ? "" : "+") + text(i);
    return s;
  };
  if (!goals.require.empty()) out.push_back({"require", joined(goals.require, [](const Requirement& r) { return r.text(); })});
  if (!goals.objectives.empty()) out.push_back({"objectives", joined(goals.objectives, [](const std::string& o) { return o; })});
  if (!goals.reference.empty()) out.push_back({"reference", joined(goals.reference, [](double v) { return format_exact(v); })});
  return out;
}

namespace {

/// The decorator: the inner problem's box, names and reference points (forwarded); its cost (or
/// the named objectives) and constraints plus one per requirement, all from one report of the
/// point. What depends on f is its own: no residuals (Ceres would refine the inner cost and miss
/// the requirements), no capping, no known optimum or front.
class GoalProblem final : public ForwardingProblem, public PointReporter {
 public:
  GoalProblem(std::unique_ptr<Problem> inner, MetricGoals goals)
      : ForwardingProblem(*inner), inner_(std::move(inner)), goals_(std::move(goals)) {
    reporter_ = inner_->reporter();
    const std::string what = "problem " + inner_->name();
    if (!reporter_) throw InputError(what + ": require/objectives need a problem with a point report (a closed loop)");
    const auto names = reporter_->metric_names();
    metric_count_ = names.size();
    auto index = [&](const std::string& metric, const std::string& key) {
      const auto it = std::find(names.begin(), names.end(), metric);
      if (it == names.end()) throw InputError(what + ": " + key + ": unknown metric " + quote_text(metric) + " (allowed: " + join(names) + ")");
      return static_cast<std::size_t>(it - names.begin());
    };
    for (const auto& r : goals_.require) require_at_.push_back(index(r.metric, "require"));
    for (const auto& o : goals_.objectives) objective_at_.push_back(index(o, "objectives"));
    if (inner_->objective_count() > 1) throw InputError(what + ": already has several objectives");
    // What depends on f is this problem's own: no residuals, capping, known optimum or front.
    Capabilities caps = inner_->capabilities();
    caps.constraints = inner_->constraint_count() + goals_.require.size();
    caps.constraint_names = inner_->constraint_count() ? inner_->constraint_names() : std::vector<std::string>{};
    for (const auto& r : goals_.require) caps.constraint_names.push_back(r.text());
    caps.constraint_tolerance = 0.0;
    caps.objectives = goals_.objectives.empty() ? 1 : goals_.objectives.size();
    caps.objective_names = goals_.objectives.empty() ? std::vector<std::string>{"f"} : goals_.objectives;
    caps.residuals = 0;
    caps.capping = false;
    caps.known_optimum.reset();
    caps.known_minimizer.reset();
    caps.true_front = {};
    caps.reference_objectives.clear();
    declare(caps);
    if (!goals_.objectives.empty()) {  // evaluates the reference points: this problem's own f, declared above
      caps.reference_objectives = default_reference();
      declare(std::move(caps));
    }
  }

  const PointReporter* reporter() const override { return this; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    refuse_unoffered(request);
    const std::size_t own = inner_->constraint_count();
    ConstraintBuffer buffer(request.c.empty() ? constraint_count() : 0);
    const std::span<double> c = request.c.empty() ? buffer.span() : request.c;
    if (own > 0) inner_->evaluate_constrained(x, c.first(own));  // the problem's own constraints (e.g. PID's Ms)
    std::vector<double> values(metric_count_);
    inner_->evaluate_point(x, PointRequest{.metrics = values});
    std::vector<double> f(request.f.empty() ? objective_count() : 0);
    from_metrics(values, request.f.empty() ? std::span<double>(f) : request.f, c);
    if (!request.metrics.empty()) with_margins(values, request.metrics);
  }
  // Batches: the metrics of all columns from the inner problem's batch path (PVTOL: the SIMD
  // lanes), the same values as evaluate_point column by column. A problem with constraints of
  // its own (PID's Ms) keeps the column-by-column default.
  void evaluate_batch(const BatchRequest& request) const override {
    if (inner_->constraint_count() > 0 || !request.r.empty()) return Problem::evaluate_batch(request);
    const std::size_t n = request.size(), m = objective_count(), nc = constraint_count();
    if (request.control.expired()) {  // nothing started before the deadline
      std::fill_n(request.done.begin(), n, static_cast<unsigned char>(0));
      return;
    }
    std::vector<double> values(n * metric_count_);
    std::vector<unsigned char> done(n);
    inner_->evaluate_batch(BatchRequest{.X = request.X, .metrics = values, .done = done,
                                        .control = BatchControl{.threads = request.control.threads}});
    ConstraintBuffer buffer(nc);
    std::vector<double> f(m);
    for (std::size_t i = 0; i < n; ++i) {
      const std::span<const double> v(values.data() + i * metric_count_, metric_count_);
      const std::span<double> c = request.c.empty() ? buffer.span() : request.c.subspan(i * nc, nc);
      from_metrics(v, request.f.empty() ? std::span<double>(f) : request.f.subspan(i * m, m), c);
      if (!request.violation.empty()) request.violation[i] = nc ? Problem::violation(c) : 0.0;
      if (!request.metrics.empty()) with_margins(v, request.metrics.subspan(i * (metric_count_ + goals_.require.size()),
                                                                           metric_count_ + goals_.require.size()));
      request.done[i] = 1;
    }
  }

  /// The hypervolume's reference: given, or 1.1 x the worst value of each objective over the
  /// problem's reference points (the designs every front is compared with).
  std::vector<double> default_reference() const {
    if (!goals_.reference.empty()) return goals_.reference;
    const auto& refs = inner_->reference_points();
    if (refs.empty())
      throw InputError("problem " + inner_->name() + ": no reference points to place the hypervolume's reference; give reference=...");
    std::vector<double> worst(objective_count(), -std::numeric_limits<double>::infinity());
    std::vector<double> f(objective_count());
    ConstraintBuffer c(constraint_count());
    for (const auto& r : refs) {
      evaluate_objectives(r.x, f, c.span());
      for (std::size_t k = 0; k < f.size(); ++k) {
        if (!std::isfinite(f[k]))
          throw InputError("problem " + inner_->name() + ": objective " + quote_text(goals_.objectives[k]) +
                           " is not finite at reference point " + quote_text(r.name) + "; give reference=...");
        worst[k] = std::max(worst[k], f[k]);
      }
    }
    // 1.1 x a positive worst, 0.9 x a negative one (both slightly worse), 1 for a worst of 0
    // (docs/multiobjective.md).
    for (double& w : worst) w = w > 0.0 ? 1.1 * w : (w < 0.0 ? 0.9 * w : 1.0);
    check_reference_volume(worst, "problem " + inner_->name() + ": the default reference point");
    return worst;
  }

  std::vector<SeriesLayout> series_layout() const override { return reporter_->series_layout(); }
  std::vector<std::string> metric_names() const override {
    auto names = reporter_->metric_names();
    for (const auto& r : goals_.require) names.push_back("margin:" + r.text());
    return names;
  }
  /// The inner report, plus each requirement's margin: -constraint, > 0 when met (relative to
  /// the bound when it is > 0).
  PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    PointReport rep = reporter_->report(x, every, with_series);
    for (std::size_t j = 0; j < goals_.require.size(); ++j) {
      const auto& r = goals_.require[j];
      rep.metrics.push_back({"margin:" + r.text(), margin(j, rep.metrics[require_at_[j]].value),
                             "requirement " + r.text() + ": margin (> 0 met; relative to the bound when it is > 0)"});
    }
    return rep;
  }

 private:
  /// Objectives (or the cost) and the requirements' constraints from the metric values.
  void from_metrics(std::span<const double> values, std::span<double> f, std::span<double> c) const {
    const std::size_t own = inner_->constraint_count();
    for (std::size_t j = 0; j < goals_.require.size(); ++j) c[own + j] = goals_.require[j].constraint(values[require_at_[j]]);
    if (goals_.objectives.empty()) {
      f[0] = values[0];  // the problem's own cost (the report's first metric)
      return;
    }
    for (std::size_t k = 0; k < objective_at_.size(); ++k) {
      const double v = values[objective_at_[k]];
      f[k] = std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
    }
  }
  /// This problem's metric values: the inner's, then each requirement's margin (report()).
  void with_margins(std::span<const double> values, std::span<double> out) const {
    std::copy(values.begin(), values.end(), out.begin());
    for (std::size_t j = 0; j < goals_.require.size(); ++j) out[values.size() + j] = margin(j, values[require_at_[j]]);
  }
  double margin(std::size_t j, double value) const {
    const double c = goals_.require[j].constraint(value);
    return c == 0.0 ? 0.0 : -c;  // a bound met exactly: margin 0, never -0
  }

  std::unique_ptr<Problem> inner_;
  MetricGoals goals_;
  const PointReporter* reporter_ = nullptr;
  std::size_t metric_count_ = 0;  // the inner's metrics
  std::vector<std::size_t> require_at_, objective_at_;
};

}  // namespace

std::unique_ptr<Problem> with_metric_goals(std::unique_ptr<Problem> inner, MetricGoals goals) {
  if (goals.empty()) return inner;
  return std::make_unique<GoalProblem>(std::move(inner), std::move(goals));
}

}  // namespace gaintune
