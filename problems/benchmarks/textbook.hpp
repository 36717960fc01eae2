#pragma once
// Textbook test functions in any dimension, with an optional seeded shift of the optimum
// (uniform in the inner 80 % of the box). The shift is mandatory for any FOFA claim: FOFA's
// memory term pulls toward the coordinate origin (docs/design/optimizers.md §2.3).
#include <cstdint>
#include <string>

#include "core/problem.hpp"

namespace gaintune::benchmarks {

enum class Textbook { sphere, ellipsoid, rosenbrock, rastrigin, ackley, griewank };

class TextbookFunction final : public Problem {
 public:
  /// dim >= 1 (rosenbrock >= 2); with `shift`, the optimum moves to a point drawn from
  /// derive_seed(seed, 0, Stream::problem).
  TextbookFunction(Textbook kind, std::size_t dim, bool shift, std::uint64_t seed = 1);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  /// f, and the residuals of the sums of squares.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;

 private:
  double value(std::span<const double> x) const;
  std::size_t residual_size() const;
  void residual_vector(std::span<const double> x, std::span<double> r) const;
  double z(std::span<const double> x, std::size_t i) const { return x[i] - minimizer_[i] + home_; }
  Textbook kind_;
  std::size_t dim_;
  bool shift_;
  std::uint64_t seed_;
  double home_;  // the textbook minimiser's coordinate (1 for Rosenbrock, else 0)
  Bounds bounds_;
  std::vector<double> minimizer_;
};
std::string to_string(Textbook kind);

}  // namespace gaintune::benchmarks
