#pragma once
// The 24 BBOB noiseless functions as COCO defines them (numbbo/coco-experiment, src/f_*.c and
// suite_bbob.c; the legacy BBOB2009 pseudo-random machinery of suite_bbob_legacy_code.c), with
// COCO's instance-dependent xopt, fopt, rotations and penalties outside [-5, 5]^D
// (docs/bbob.md; docs/design/benchmarking.md §1). The transforms are applied in COCO's order
// and with COCO's operations, so values agree with COCO's C code to the last bit or nearly
// (docs/bbob.md, "Equal to COCO"). Evaluations allocate nothing.
#include <cstdint>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaintune::bbob {

/// The largest dimension a BBOB function is built in (the scratch of an evaluation is on the stack).
inline constexpr std::size_t kMaxDim = 200;

/// COCO's bbob2009_unif: Park-Miller LCG with a 32-slot Bays-Durham shuffle.
std::vector<double> unif(std::size_t n, long seed);
/// COCO's bbob2009_gauss: Box-Muller on unif(2n, seed).
std::vector<double> gauss(std::size_t n, long seed);
/// COCO's bbob2009_compute_rotation: Gram-Schmidt on a column-major Gaussian matrix; R[i][j].
std::vector<std::vector<double>> rotation(long seed, std::size_t dim);
/// xopt of an instance (COCO's bbob2009_compute_xopt) and fopt (bbob2009_compute_fopt).
std::vector<double> compute_xopt(long seed, std::size_t dim);
double compute_fopt(int function, int instance);

/// COCO's function groups (cocopp's): separable 1-5, moderate 6-9, ill-conditioned 10-14,
/// multimodal with adequate global structure 15-19, with weak global structure 20-24.
const char* function_group(int function);
/// The function's name as COCO's documentation gives it ("Sphere", "Bueche-Rastrigin", ...).
const char* function_name(int function);

class BbobFunction final : public Problem {
 public:
  /// function in 1..24, dim in [2, kMaxDim], instance >= 1; InputError otherwise.
  BbobFunction(int function, std::size_t dim, int instance);
  std::string name() const override;
  const Bounds& bounds() const override { return bounds_; }
  /// Also accepts points outside the domain (with COCO's penalties where it has them).
  double evaluate_unbounded(std::span<const double> x) const;
  /// f, and the residuals of the sums of squares (f1, f8, f9).
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  int function() const { return function_; }
  int instance() const { return instance_; }
  /// COCO's best_value: the f_opt of its targets and of f - f_opt (fopt itself for all but f20,
  /// whose raw function is not exactly 0 at its optimum).
  double best_value() const { return best_value_; }

 private:
  using Matrix = std::vector<double>;  // row-major dim x dim
  void set_up();
  void set_up_gallagher();
  std::size_t residual_size() const;
  void residual_vector(std::span<const double> x, std::span<double> r) const;
  double evaluate_legacy(const double* x, double* a, double* b) const;  // f1, f2, f3, f8, f9, f10, f15
  double evaluate_new(const double* x, double* a, double* b) const;     // f4-f7, f11-f14
  double evaluate_multimodal(const double* x, double* a, double* b) const;  // f16-f24
  double gallagher(const double* x, double* a) const;
  void affine(const Matrix& M, const double* x, double* y, double b = 0.0) const;

  int function_, instance_;
  std::size_t dim_;
  long rseed_;
  Bounds bounds_;
  std::vector<double> xopt_;     // the x shift of the definition (COCO's "xopt" of the function)
  std::vector<double> minimizer_;  // COCO's best_parameter
  double fopt_, best_value_;
  double factor_ = 1.0;           // f8, f9, f19: max(1, sqrt(D) / 8)
  Matrix R_, Q_, M_;              // rotations and affine matrices of the definition
  std::vector<double> signs_;     // f20: x_hat's signs; f5: s_i
  // f21, f22 (Gallagher): peak heights, per-peak scales (peaks x dim), local optima (dim x peaks)
  std::size_t peaks_ = 0;
  std::vector<double> peak_values_, arr_scales_, x_local_;
  std::vector<double> weierstrass_a_, weierstrass_b_;
  double weierstrass_f0_ = 0.0;
};

}  // namespace gaintune::bbob
