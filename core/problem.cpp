#include "core/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace gaintune {

bool Bounds::contains(std::span<const double> x) const {
  if (x.size() != size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= lower[i] && x[i] <= upper[i])) return false;
  return true;
}

void Bounds::validate(const std::string& what) const {
  if (lower.size() != upper.size()) throw InputError(what + ": lower and upper bounds differ in size");
  if (lower.empty()) throw InputError(what + ": dimension must be >= 1");
  for (std::size_t i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] <= upper[i]))
      throw InputError(what + ": bounds of variable " + std::to_string(i) + " must be finite with lower <= upper");
  }
}

namespace {
std::vector<std::string> numbered(const std::vector<std::string>& given, std::size_t n, const char* stem) {
  if (!given.empty()) return given;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) names.push_back(stem + std::to_string(i));
  return names;
}
}  // namespace

PointRequest BatchRequest::point(std::size_t i, std::size_t m, std::size_t nc, std::size_t nr, std::size_t nm) const {
  PointRequest p;
  if (!f.empty()) p.f = f.subspan(i * m, m);
  if (!c.empty()) p.c = c.subspan(i * nc, nc);
  if (!r.empty()) p.r = r.subspan(i * nr, nr);
  if (!metrics.empty()) p.metrics = metrics.subspan(i * nm, nm);
  if (!control.caps.empty()) p.cap = control.caps[i];
  return p;
}

std::vector<std::string> Problem::variable_names() const { return numbered(capabilities_.variable_names, dimension(), "x"); }

std::vector<std::string> Problem::objective_names() const {
  if (objective_count() == 1 && capabilities_.objective_names.empty()) return {"f"};
  return numbered(capabilities_.objective_names, objective_count(), "f");
}

std::vector<std::string> Problem::constraint_names() const {
  return numbered(capabilities_.constraint_names, constraint_count(), "c");
}

std::size_t Problem::metric_count() const {
  const PointReporter* rep = reporter();
  return rep ? rep->metric_names().size() : 0;
}

double Problem::evaluate(std::span<const double> x) const { return evaluate_constrained(x, {}); }

std::vector<std::vector<double>> Problem::true_front(std::size_t n) const {
  return capabilities_.true_front ? capabilities_.true_front(n) : std::vector<std::vector<double>>{};
}

void Problem::refuse_unoffered(const PointRequest& request) const {
  if (!request.r.empty() && residual_count() == 0) throw std::logic_error("problem '" + name() + "' offers no residuals");
  if (!request.metrics.empty() && !reporter()) throw std::logic_error("problem '" + name() + "' offers no metrics");
}

void Problem::metrics_from_report(std::span<const double> x, std::span<double> metrics) const {
  const PointReporter* rep = reporter();
  if (!rep) throw std::logic_error("problem '" + name() + "' offers no metrics");
  const PointReport report = rep->report(x, std::numeric_limits<std::size_t>::max(), false);
  if (report.metrics.size() != metrics.size()) throw std::logic_error("problem '" + name() + "': metric count differs from metric_names()");
  for (std::size_t k = 0; k < report.metrics.size(); ++k) metrics[k] = report.metrics[k].value;
}

void Problem::evaluate_batch(const BatchRequest& request) const {
  const auto n = static_cast<long>(request.size());
  const auto d = static_cast<std::size_t>(request.X.rows());
  const std::size_t nc = constraint_count(), m = objective_count(), nr = residual_count();
  const std::size_t nm = request.metrics.empty() ? 0 : request.metrics.size() / request.size();
  const bool want_violation = !request.violation.empty() && nc > 0;
  if (!request.r.empty() && nr == 0) throw std::logic_error("problem '" + name() + "' offers no residuals");
  if (!request.metrics.empty() && !reporter()) throw std::logic_error("problem '" + name() + "' offers no metrics");
  // f is given to every column unless residuals or metrics alone are wanted (PointRequest).
  const bool own_f = request.f.empty() && request.r.empty() && request.metrics.empty();
  std::fill(request.done.begin(), request.done.begin() + n, static_cast<unsigned char>(0));
  parallel_for_by_index(n, request.control.threads, [&](long i) {
    if (request.control.expired()) return;  // a time limit: the columns not yet started are skipped
    const auto k = static_cast<std::size_t>(i);
    PointRequest p = request.point(k, m, nc, nr, nm);
    ConstraintBuffer own(want_violation && p.c.empty() ? nc : 0);
    if (want_violation && p.c.empty()) p.c = own.span();
    std::vector<double> f(own_f ? m : 0);
    if (own_f) p.f = f;
    evaluate_point(std::span<const double>(request.X.col(i).data(), d), p);
    if (!request.violation.empty()) request.violation[k] = nc > 0 ? violation(p.c) : 0.0;
    request.done[k] = 1;
  });
}

double Problem::violation(std::span<const double> c) const {
  const double tol = constraint_tolerance();
  double v = 0.0;
  for (double ci : c) {
    if (std::isnan(ci)) return std::numeric_limits<double>::max();
    if (ci > tol) v += ci;
  }
  return std::min(v, std::numeric_limits<double>::max());
}

double Problem::evaluate_capped(std::span<const double> x, double cap) const {
  double f = 0.0;
  evaluate_point(x, PointRequest{.f = std::span<double>(&f, 1), .cap = cap});
  return f;
}

double Problem::evaluate_constrained(std::span<const double> x, std::span<double> c) const {
  if (objective_count() == 1) {
    double f = 0.0;
    evaluate_point(x, PointRequest{.f = std::span<double>(&f, 1), .c = c});
    return f;
  }
  std::vector<double> f(objective_count());
  evaluate_point(x, PointRequest{.f = f, .c = constraint_count() ? c : std::span<double>()});
  return f[0];
}

void Problem::evaluate_objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const {
  evaluate_point(x, PointRequest{.f = f, .c = constraint_count() ? c : std::span<double>()});
}

void Problem::evaluate_costs(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> violation,
                             std::span<unsigned char> done, const BatchControl& control) const {
  const std::size_t m = objective_count(), n = static_cast<std::size_t>(X.cols());
  if (f.size() < n || done.size() < n || (!violation.empty() && violation.size() < n))
    throw std::logic_error("evaluate_costs: result span smaller than the batch");
  if (m == 1) {
    evaluate_batch(BatchRequest{.X = X, .f = f.first(n), .violation = violation.empty() ? violation : violation.first(n),
                                .done = done.first(n), .control = control});
    return;
  }
  std::vector<double> all(m * n);
  evaluate_batch(BatchRequest{.X = X, .f = all, .violation = violation.empty() ? violation : violation.first(n),
                              .done = done.first(n), .control = control});
  for (std::size_t i = 0; i < n; ++i) f[i] = all[i * m];
}

void Problem::residuals(std::span<const double> x, std::span<double> r) const {
  if (residual_count() == 0) throw std::logic_error("problem '" + name() + "' offers no residuals");
  evaluate_point(x, PointRequest{.r = r});
}

}  // namespace gaintune
