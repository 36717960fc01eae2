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

std::vector<std::string> Problem::variable_names() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < dimension(); ++i) names.push_back("x" + std::to_string(i));
  return names;
}

void Problem::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                             std::span<double> violation, std::span<unsigned char> done,
                             const BatchControl& control) const {
  const auto n = static_cast<long>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  const std::size_t nc = constraint_count();
  std::fill(done.begin(), done.begin() + n, static_cast<unsigned char>(0));
  parallel_for_by_index(n, control.threads, [&](long i) {
    if (control.expired()) return;  // a time limit: the columns not yet started are skipped
    const auto k = static_cast<std::size_t>(i);
    const std::span<const double> x(X.col(i).data(), d);
    if (nc == 0) {
      f[k] = control.caps.empty() ? evaluate(x) : evaluate_capped(x, control.caps[k]);
    } else {
      ConstraintBuffer c(nc);
      f[k] = evaluate_constrained(x, c.span());
      violation[k] = this->violation(c.span());
    }
    done[k] = 1;
  });
}

void Problem::evaluate_objectives_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> F,
                                        std::span<double> violation, std::span<unsigned char> done,
                                        const BatchControl& control) const {
  const auto n = static_cast<long>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  const std::size_t nc = constraint_count(), m = objective_count();
  std::fill(done.begin(), done.begin() + n, static_cast<unsigned char>(0));
  parallel_for_by_index(n, control.threads, [&](long i) {
    if (control.expired()) return;
    const auto k = static_cast<std::size_t>(i);
    ConstraintBuffer c(nc);
    evaluate_objectives(std::span<const double>(X.col(i).data(), d), std::span<double>(F.col(i).data(), m), c.span());
    if (nc > 0) violation[k] = this->violation(c.span());
    done[k] = 1;
  });
}

std::vector<std::string> Problem::objective_names() const {
  if (objective_count() == 1) return {"f"};
  std::vector<std::string> names;
  for (std::size_t i = 0; i < objective_count(); ++i) names.push_back("f" + std::to_string(i));
  return names;
}

void Problem::evaluate_objectives(std::span<const double> x, std::span<double> f, std::span<double> c) const {
  f[0] = constraint_count() == 0 ? evaluate(x) : evaluate_constrained(x, c);
}

std::vector<std::string> Problem::constraint_names() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < constraint_count(); ++i) names.push_back("c" + std::to_string(i));
  return names;
}

double Problem::evaluate_constrained(std::span<const double> x, std::span<double>) const { return evaluate(x); }

double Problem::violation(std::span<const double> c) const {
  const double tol = constraint_tolerance();
  double v = 0.0;
  for (double ci : c) {
    if (std::isnan(ci)) return std::numeric_limits<double>::max();
    if (ci > tol) v += ci;
  }
  return std::min(v, std::numeric_limits<double>::max());
}

void Problem::residuals(std::span<const double>, std::span<double>) const {
  throw std::logic_error("problem '" + name() + "' offers no residuals");
}

void Problem::residuals_batch(const std::vector<std::vector<double>>& xs, std::vector<std::vector<double>>& rs,
                              int threads) const {
  parallel_for_by_index(static_cast<long>(xs.size()), threads,
                        [&](long i) { residuals(xs[static_cast<std::size_t>(i)], rs[static_cast<std::size_t>(i)]); });
}

}  // namespace gaintune
