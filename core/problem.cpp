#include "core/problem.hpp"

#include <algorithm>
#include <cmath>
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
                             std::span<unsigned char> done, const BatchControl& control) const {
  const auto n = static_cast<long>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  std::fill(done.begin(), done.begin() + n, static_cast<unsigned char>(0));
  parallel_for_by_index(n, control.threads, [&](long i) {
    if (control.expired()) return;  // a time limit: the columns not yet started are skipped
    f[static_cast<std::size_t>(i)] = evaluate(std::span<const double>(X.col(i).data(), d));
    done[static_cast<std::size_t>(i)] = 1;
  });
}

void Problem::residuals(std::span<const double>, std::span<double>) const {
  throw std::logic_error("problem '" + name() + "' offers no residuals");
}

}  // namespace gaintune
