#pragma once
// BBOB noiseless functions f1, f2, f3, f8, f9, f10, f15 exactly as COCO defines them (legacy
// BBOB2009 pseudo-random machinery, instance-dependent xopt, fopt and rotations), see
// docs/design/benchmarking.md §1. Domain [-5, 5]^D.
#include <cstdint>
#include <vector>

#include "core/problem.hpp"

namespace gaintune::bbob {

/// COCO's bbob2009_unif: Park-Miller LCG with a 32-slot Bays-Durham shuffle.
std::vector<double> unif(std::size_t n, long seed);
/// COCO's bbob2009_gauss: Box-Muller on unif(2n, seed).
std::vector<double> gauss(std::size_t n, long seed);
/// COCO's bbob2009_compute_rotation: Gram-Schmidt on a column-major Gaussian matrix; R[i][j].
std::vector<std::vector<double>> rotation(long seed, std::size_t dim);
/// xopt of an instance (before the f8 factor 0.75) and fopt.
std::vector<double> compute_xopt(long seed, std::size_t dim);
double compute_fopt(int function, int instance);

class BbobFunction final : public Problem {
 public:
  /// function in {1, 2, 3, 8, 9, 10, 15}, dim >= 2, instance >= 1; InputError otherwise.
  BbobFunction(int function, std::size_t dim, int instance);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  double evaluate(std::span<const double> x) const override;
  /// Also accepts points outside the domain (COCO's regression data does).
  double evaluate_unbounded(std::span<const double> x) const;
  /// f, and the residuals of the sums of squares (f1, f8, f9).
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  int function() const { return function_; }

 private:
  std::size_t residual_size() const;
  void residual_vector(std::span<const double> x, std::span<double> r) const;
  int function_, instance_;
  std::size_t dim_;
  Bounds bounds_;
  std::vector<double> xopt_;
  double fopt_;
  double factor_ = 1.0;                // f8, f9
  std::vector<std::vector<double>> R_, M_;  // rotations / affine matrix
};

}  // namespace gaintune::bbob
