#pragma once
// Constrained test problems with published optima: g06, g08 and g24 of the CEC 2006 suite
// (Liang et al., "Problem definitions and evaluation criteria for the CEC 2006 special session
// on constrained real-parameter optimization", 2006). Inequality constraints c(x) <= 0, exactly
// as published; f* and x* are the report's best known values.
#include <string>

#include "core/problem.hpp"

namespace gaintune::benchmarks {

enum class Cec2006 { g06, g08, g24 };

class Cec2006Problem final : public Problem {
 public:
  explicit Cec2006Problem(Cec2006 kind);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  /// f and the two constraints.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;

 private:
  double constrained_cost(std::span<const double> x, std::span<double> c) const;
  std::optional<double> optimum() const;
  std::optional<std::vector<double>> minimizer() const;
  Cec2006 kind_;
  Bounds bounds_;
};

}  // namespace gaintune::benchmarks
