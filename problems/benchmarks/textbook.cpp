#include "problems/benchmarks/textbook.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaintune::benchmarks {

std::string to_string(Textbook kind) {
  switch (kind) {
    case Textbook::sphere: return "sphere";
    case Textbook::ellipsoid: return "ellipsoid";
    case Textbook::rosenbrock: return "rosenbrock";
    case Textbook::rastrigin: return "rastrigin";
    case Textbook::ackley: return "ackley";
    case Textbook::griewank: return "griewank";
  }
  return "?";
}

TextbookFunction::TextbookFunction(Textbook kind, std::size_t dim, bool shift, std::uint64_t seed)
    : kind_(kind), dim_(dim), shift_(shift), seed_(seed), home_(kind == Textbook::rosenbrock ? 1.0 : 0.0) {
  if (dim < 1 || dim > 10000) throw InputError(to_string(kind) + ": dim=" + std::to_string(dim) + " outside [1, 10000]");
  if (kind == Textbook::rosenbrock && dim < 2) throw InputError("rosenbrock: dim must be >= 2");
  double half = 5.0;  // the customary boxes
  if (kind == Textbook::rastrigin) half = 5.12;
  if (kind == Textbook::ackley) half = 32.768;
  if (kind == Textbook::griewank) half = 600.0;
  bounds_.lower.assign(dim, -half);
  bounds_.upper.assign(dim, half);
  minimizer_.assign(dim, home_);
  if (shift) {
    Rng rng(derive_seed(seed, 0, Stream::problem));
    for (auto& v : minimizer_) v = rng.uniform(-0.8 * half, 0.8 * half);
  }
  Capabilities caps;
  caps.known_optimum = 0.0;
  caps.known_minimizer = minimizer_;
  caps.residuals = residual_size();
  declare(std::move(caps));
}

std::string TextbookFunction::name() const {
  return to_string(kind_) + ":dim=" + std::to_string(dim_) + (shift_ ? ",shift=1,seed=" + std::to_string(seed_) : "");
}

double TextbookFunction::value(std::span<const double> x) const {
  const double n = static_cast<double>(dim_);
  double s = 0.0;
  switch (kind_) {
    case Textbook::sphere:
      for (std::size_t i = 0; i < dim_; ++i) s += z(x, i) * z(x, i);
      return s;
    case Textbook::ellipsoid:  // condition 1e6
      for (std::size_t i = 0; i < dim_; ++i)
        s += std::pow(1e6, dim_ > 1 ? static_cast<double>(i) / (n - 1.0) : 0.0) * z(x, i) * z(x, i);
      return s;
    case Textbook::rosenbrock:
      for (std::size_t i = 0; i + 1 < dim_; ++i) {
        const double a = z(x, i) * z(x, i) - z(x, i + 1), b = 1.0 - z(x, i);
        s += 100.0 * a * a + b * b;
      }
      return s;
    case Textbook::rastrigin:
      for (std::size_t i = 0; i < dim_; ++i) s += z(x, i) * z(x, i) - 10.0 * std::cos(2.0 * std::numbers::pi * z(x, i));
      return 10.0 * n + s;
    case Textbook::ackley: {
      double c = 0.0;
      for (std::size_t i = 0; i < dim_; ++i) {
        s += z(x, i) * z(x, i);
        c += std::cos(2.0 * std::numbers::pi * z(x, i));
      }
      const double v = -20.0 * std::exp(-0.2 * std::sqrt(s / n)) - std::exp(c / n) + 20.0 + std::numbers::e;
      return std::max(v, 0.0);  // exact 0 at the optimum despite rounding
    }
    case Textbook::griewank: {
      double p = 1.0;
      for (std::size_t i = 0; i < dim_; ++i) {
        s += z(x, i) * z(x, i) / 4000.0;
        p *= std::cos(z(x, i) / std::sqrt(static_cast<double>(i + 1)));
      }
      return s - p + 1.0;
    }
  }
  return 0.0;
}

std::size_t TextbookFunction::residual_size() const {
  switch (kind_) {
    case Textbook::sphere:
    case Textbook::ellipsoid: return dim_;
    case Textbook::rosenbrock: return 2 * (dim_ - 1);
    default: return 0;
  }
}

void TextbookFunction::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!request.f.empty()) request.f[0] = value(x);
  if (!request.r.empty()) residual_vector(x, request.r);
}

void TextbookFunction::residual_vector(std::span<const double> x, std::span<double> r) const {
  // 1/2 |r|^2 = f / 2.
  const double n = static_cast<double>(dim_);
  switch (kind_) {
    case Textbook::sphere:
      for (std::size_t i = 0; i < dim_; ++i) r[i] = z(x, i);
      return;
    case Textbook::ellipsoid:
      for (std::size_t i = 0; i < dim_; ++i)
        r[i] = std::sqrt(std::pow(1e6, dim_ > 1 ? static_cast<double>(i) / (n - 1.0) : 0.0)) * z(x, i);
      return;
    case Textbook::rosenbrock:
      for (std::size_t i = 0; i + 1 < dim_; ++i) {
        r[2 * i] = 10.0 * (z(x, i) * z(x, i) - z(x, i + 1));
        r[2 * i + 1] = 1.0 - z(x, i);
      }
      return;
    default: throw std::logic_error("problem '" + name() + "' offers no residuals");
  }
}

}  // namespace gaintune::benchmarks
