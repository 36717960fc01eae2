#include "core/problem.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "core/error.hpp"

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
                             std::span<unsigned char> done, const BatchControl& control) const {
  const auto n = static_cast<long>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  std::fill(done.begin(), done.begin() + n, static_cast<unsigned char>(0));
  if (control.threads <= 1 || n <= 1) {  // no OpenMP region at all: it costs ~1 us even when serial
    for (long i = 0; i < n; ++i) {
      if (control.expired()) return;
      f[static_cast<std::size_t>(i)] = evaluate(std::span<const double>(X.col(i).data(), d));
      done[static_cast<std::size_t>(i)] = 1;
    }
    return;
  }
  // After a failure at index k, only indices above k are skipped: every lower index is still
  // evaluated, so the exception rethrown is the one the serial loop would have met first.
  std::atomic<long> first_failure{n};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  // Dynamic schedule: diverging simulations end early, so evaluation times vary a lot.
#pragma omp parallel for schedule(dynamic, 1) num_threads(control.threads)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i > first_failure.load(std::memory_order_relaxed) || control.expired()) continue;
    try {
      f[k] = evaluate(std::span<const double>(X.col(i).data(), d));
      done[k] = 1;
    } catch (...) {
      errors[k] = std::current_exception();
      long seen = first_failure.load();
      while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
      }
    }
  }
  if (first_failure.load() < n) std::rethrow_exception(errors[static_cast<std::size_t>(first_failure.load())]);
}

void Problem::residuals(std::span<const double>, std::span<double>) const {
  throw std::logic_error("problem '" + name() + "' offers no residuals");
}

}  // namespace gaintune
