// The BBOB2009 pseudo-random machinery and each function's instance data, as COCO builds them
// (src/suite_bbob_legacy_code.c and the *_bbob_problem_allocate functions of src/f_*.c); the
// evaluations are in bbob_functions.cpp. docs/bbob.md.
#include "problems/benchmarks/bbob.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "core/error.hpp"

namespace gaintune::bbob {
namespace {

void lcg_step(long long& seed) {
  const long long tmp = seed / 127773;
  seed = 16807 * (seed - tmp * 127773) - 2836 * tmp;
  if (seed < 0) seed += 2147483647;
}

using Rows = std::vector<std::vector<double>>;

std::vector<double> flat(const Rows& m) {
  std::vector<double> out;
  for (const auto& row : m) out.insert(out.end(), row.begin(), row.end());
  return out;
}

/// rot1 diag(base^(k / (D - 1))) rot2, summed as COCO does (f6, f13, f15, f16, f23).
std::vector<double> sandwich(const Rows& rot1, const Rows& rot2, double base, std::size_t dim) {
  std::vector<double> M(dim * dim, 0.0);
  for (std::size_t i = 0; i < dim; ++i)
    for (std::size_t j = 0; j < dim; ++j)
      for (std::size_t k = 0; k < dim; ++k) {
        const double exponent = 1.0 * static_cast<double>(static_cast<int>(k)) / (static_cast<double>(dim) - 1.0);
        M[i * dim + j] += rot1[i][k] * std::pow(base, exponent) * rot2[k][j];
      }
  return M;
}

/// The order of 0..n-1 that sorts `values` ascending (COCO's qsort of value/index pairs; the
/// values are distinct draws).
std::vector<std::size_t> sorted_order(const std::vector<double>& values, std::size_t n) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  return idx;
}

}  // namespace

std::vector<double> unif(std::size_t n, long seed_in) {
  long long seed = std::abs(seed_in);
  if (seed < 1) seed = 1;
  long long rgrand[32];
  for (int i = 39; i >= 0; --i) {
    lcg_step(seed);
    if (i < 32) rgrand[i] = seed;
  }
  long long aktrand = rgrand[0];
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    lcg_step(seed);
    const auto j = static_cast<std::size_t>(aktrand / 67108865);
    aktrand = rgrand[j];
    rgrand[j] = seed;
    r[i] = static_cast<double>(aktrand) / 2.147483647e9;
    if (r[i] == 0.0) r[i] = 1e-99;
  }
  return r;
}

std::vector<double> gauss(std::size_t n, long seed) {
  const auto u = unif(2 * n, seed);
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    g[i] = std::sqrt(-2.0 * std::log(u[i])) * std::cos(2.0 * std::numbers::pi * u[n + i]);
    if (g[i] == 0.0) g[i] = 1e-99;
  }
  return g;
}

std::vector<std::vector<double>> rotation(long seed, std::size_t dim) {
  const auto g = gauss(dim * dim, seed);
  std::vector<std::vector<double>> B(dim, std::vector<double>(dim));
  for (std::size_t i = 0; i < dim; ++i)
    for (std::size_t j = 0; j < dim; ++j) B[i][j] = g[j * dim + i];
  for (std::size_t i = 0; i < dim; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      double prod = 0.0;
      for (std::size_t k = 0; k < dim; ++k) prod += B[k][i] * B[k][j];
      for (std::size_t k = 0; k < dim; ++k) B[k][i] -= prod * B[k][j];
    }
    double prod = 0.0;
    for (std::size_t k = 0; k < dim; ++k) prod += B[k][i] * B[k][i];
    for (std::size_t k = 0; k < dim; ++k) B[k][i] /= std::sqrt(prod);
  }
  return B;
}

std::vector<double> compute_xopt(long seed, std::size_t dim) {
  auto x = unif(dim, seed);
  for (double& v : x) {
    v = 8.0 * std::floor(1e4 * v) / 1e4 - 4.0;
    if (v == 0.0) v = -1e-5;
  }
  return x;
}

double compute_fopt(int function, int instance) {
  long rseed = function == 4 ? 3 : (function == 18 ? 17 : function);
  rseed += 10000L * instance;
  const double g1 = gauss(1, rseed)[0], g2 = gauss(1, rseed + 1)[0];
  return std::min(1000.0, std::max(-1000.0, std::floor(100.0 * 100.0 * g1 / g2 + 0.5) / 100.0));
}

const char* function_group(int f) {
  if (f <= 5) return "separable";
  if (f <= 9) return "moderate";
  if (f <= 14) return "ill-conditioned";
  if (f <= 19) return "multimodal";
  return "weakly structured";
}

const char* function_name(int f) {
  static const char* const names[] = {"Sphere",
                                      "Ellipsoid separable",
                                      "Rastrigin separable",
                                      "Bueche-Rastrigin",
                                      "Linear slope",
                                      "Attractive sector",
                                      "Step ellipsoid",
                                      "Rosenbrock original",
                                      "Rosenbrock rotated",
                                      "Ellipsoid",
                                      "Discus",
                                      "Bent cigar",
                                      "Sharp ridge",
                                      "Sum of different powers",
                                      "Rastrigin",
                                      "Weierstrass",
                                      "Schaffer F7, condition 10",
                                      "Schaffer F7, condition 1000",
                                      "Griewank-Rosenbrock F8F2",
                                      "Schwefel x*sin(x)",
                                      "Gallagher 101 peaks",
                                      "Gallagher 21 peaks",
                                      "Katsuura",
                                      "Lunacek bi-Rastrigin"};
  return f >= 1 && f <= 24 ? names[f - 1] : "?";
}

BbobFunction::BbobFunction(int function, std::size_t dim, int instance) : function_(function), instance_(instance), dim_(dim) {
  if (function < 1 || function > 24) throw InputError("problem bbob: f=" + std::to_string(function) + " not allowed (allowed: 1..24)");
  if (dim < 2 || dim > kMaxDim)
    throw InputError("problem bbob: dim=" + std::to_string(dim) + " not allowed (allowed: 2.." + std::to_string(kMaxDim) + ")");
  if (instance < 1) throw InputError("problem bbob: instance=" + std::to_string(instance) + " not allowed (allowed: >= 1)");
  bounds_.lower.assign(dim, -5.0);
  bounds_.upper.assign(dim, 5.0);
  // COCO's seeds: f4 and f18 share f3's and f17's (suite_bbob.c).
  rseed_ = (function == 4 ? 3 : function == 18 ? 17 : function) + 10000L * instance;
  fopt_ = compute_fopt(function, instance);
  set_up();
  if (minimizer_.empty()) minimizer_ = xopt_;
  best_value_ = fopt_;
  if (function == 20) {
    // COCO's best_value: the raw function at its own optimum 420.96874633 (not exactly 0).
    const double z = 420.96874633;
    double sum = 0.0;
    for (std::size_t i = 0; i < dim; ++i) sum += z * std::sin(std::sqrt(std::fabs(z)));
    best_value_ = 0.01 * (0.0 + 418.9828872724339 - sum / static_cast<double>(dim)) + fopt_;
  } else if (function == 21 || function == 22) {
    double a[kMaxDim];
    best_value_ = gallagher(minimizer_.data(), a) + fopt_;
  }
  Capabilities caps;
  caps.known_optimum = best_value_;
  caps.known_minimizer = minimizer_;
  caps.residuals = residual_size();
  caps.reference_points = {{"xopt", "COCO's optimum of this instance (f = f_opt)", minimizer_}};  // its best_parameter
  declare(std::move(caps));
}

void BbobFunction::set_up() {
  const std::size_t dim = dim_;
  const double n = static_cast<double>(dim);
  const long rseed = rseed_;
  factor_ = std::max(1.0, std::sqrt(n) / 8.0);
  switch (function_) {
    case 1: case 2: case 3: case 5: case 11: case 14: xopt_ = compute_xopt(rseed, dim); break;
    default: break;
  }
  switch (function_) {
    case 4:
      xopt_ = compute_xopt(rseed, dim);
      for (std::size_t i = 0; i < dim; i += 2) xopt_[i] = std::fabs(xopt_[i]);
      break;
    case 5:  // the optimum on the boundary, on xopt's side; s_i its slope
      minimizer_.resize(dim);
      signs_.resize(dim);
      for (std::size_t i = 0; i < dim; ++i) {
        minimizer_[i] = xopt_[i] < 0.0 ? -5.0 : 5.0;
        const double exponent = static_cast<double>(i) / (n - 1.0);
        signs_[i] = minimizer_[i] > 0.0 ? std::pow(std::sqrt(100.0), exponent) : -std::pow(std::sqrt(100.0), exponent);
      }
      break;
    case 6:
      xopt_ = compute_xopt(rseed, dim);
      M_ = sandwich(rotation(rseed + 1000000, dim), rotation(rseed, dim), std::sqrt(10.0), dim);
      break;
    case 7:
      xopt_ = compute_xopt(rseed, dim);
      R_ = flat(rotation(rseed + 1000000, dim));
      Q_ = flat(rotation(rseed, dim));
      break;
    case 8:
      xopt_ = compute_xopt(rseed, dim);
      for (double& v : xopt_) v *= 0.75;
      break;
    case 9: {
      const auto R = rotation(rseed, dim);
      R_ = flat(R);
      M_ = R_;
      for (double& v : M_) v *= factor_;
      // z = M x + 0.5 = 1 at x = R^T 1 / (2 factor).
      xopt_.assign(dim, 0.0);
      for (std::size_t j = 0; j < dim; ++j)
        for (std::size_t i = 0; i < dim; ++i) xopt_[j] += R[i][j] * 0.5 / factor_;
      break;
    }
    case 10: case 11: case 14:
      if (xopt_.empty()) xopt_ = compute_xopt(rseed, dim);
      R_ = flat(rotation(rseed + 1000000, dim));
      break;
    case 12:  // its xopt from the rotation's seed (COCO's f_bent_cigar.c)
      xopt_ = compute_xopt(rseed + 1000000, dim);
      R_ = flat(rotation(rseed + 1000000, dim));
      break;
    case 13: case 23:
      xopt_ = compute_xopt(rseed, dim);
      M_ = sandwich(rotation(rseed + 1000000, dim), rotation(rseed, dim), function_ == 13 ? std::sqrt(10.0) : std::sqrt(100.0), dim);
      break;
    case 15: {
      xopt_ = compute_xopt(rseed, dim);
      const auto R = rotation(rseed + 1000000, dim);
      R_ = flat(R);
      M_ = sandwich(R, rotation(rseed, dim), std::sqrt(10.0), dim);
      break;
    }
    case 16: {
      xopt_ = compute_xopt(rseed, dim);
      const auto R = rotation(rseed + 1000000, dim);
      R_ = flat(R);
      M_ = sandwich(R, rotation(rseed, dim), 1.0 / std::sqrt(100.0), dim);
      weierstrass_a_.resize(12);
      weierstrass_b_.resize(12);
      for (std::size_t i = 0; i < 12; ++i) {
        weierstrass_a_[i] = std::pow(0.5, static_cast<double>(i));
        weierstrass_b_[i] = std::pow(3., static_cast<double>(i));
        weierstrass_f0_ += weierstrass_a_[i] * std::cos(2 * std::numbers::pi * weierstrass_b_[i] * 0.5);
      }
      break;
    }
    case 17: case 18: {
      xopt_ = compute_xopt(rseed, dim);
      R_ = flat(rotation(rseed + 1000000, dim));
      const auto Q = rotation(rseed, dim);
      const double conditioning = function_ == 17 ? 10.0 : 1000.0;
      M_.resize(dim * dim);
      for (std::size_t i = 0; i < dim; ++i)
        for (std::size_t j = 0; j < dim; ++j) {
          const double exponent = 1.0 * static_cast<double>(static_cast<int>(i)) / (n - 1.0);
          M_[i * dim + j] = Q[i][j] * std::pow(std::sqrt(conditioning), exponent);
        }
      break;
    }
    case 19: {
      auto R = rotation(rseed, dim);
      for (auto& row : R)
        for (double& v : row) v *= factor_;
      M_ = flat(R);
      minimizer_.assign(dim, 0.0);
      for (std::size_t j = 0; j < dim; ++j) {
        double tmp = 0.0;
        for (std::size_t i = 0; i < dim; ++i) tmp += R[i][j];
        minimizer_[j] = tmp / (2. * factor_);
      }
      xopt_ = minimizer_;
      break;
    }
    case 20: {
      const auto u = unif(dim, rseed);
      xopt_.resize(dim);
      signs_.resize(dim);
      minimizer_.resize(dim);
      for (std::size_t i = 0; i < dim; ++i) {
        xopt_[i] = (u[i] < 0.5 ? -1 : 1) * 0.5 * 4.2096874637;
        signs_[i] = u[i] < 0.5 ? -1.0 : 1.0;  // x_hat (transform_vars_x_hat draws the same numbers)
        // COCO's best_parameter: the raw optimum 420.96874633 carried back through the
        // transforms that update it (scale 100, the two shifts, scale 2, x_hat's signs).
        double b = 420.96874633;
        b /= 100;
        b += -2 * std::fabs(xopt_[i]);
        b += 2 * std::fabs(xopt_[i]);
        b /= 2;
        minimizer_[i] = u[i] < 0.5 ? b * -1 : b;
      }
      break;
    }
    case 21: case 22: set_up_gallagher(); break;
    case 24: {
      const auto g = gauss(dim, rseed);
      xopt_.resize(dim);
      for (std::size_t i = 0; i < dim; ++i) xopt_[i] = g[i] < 0.0 ? -0.5 * 2.5 : 0.5 * 2.5;
      R_ = flat(rotation(rseed + 1000000, dim));
      Q_ = flat(rotation(rseed, dim));
      break;
    }
    default: break;
  }
}

/// Gallagher's peaks (f21: 101, f22: 21) as COCO draws them (src/f_gallagher.c).
void BbobFunction::set_up_gallagher() {
  const std::size_t dim = dim_;
  const long rseed = rseed_;
  peaks_ = function_ == 21 ? 101 : 21;
  const double b = function_ == 21 ? 10. : 9.8, c = function_ == 21 ? 5. : 4.9;
  const double maxcondition = 1000., maxcondition1 = function_ == 21 ? std::sqrt(1000.) : 1000.;
  const double fit0 = 1.1, fit1 = 9.1;
  const auto R = rotation(rseed, dim);
  R_ = flat(R);
  const auto perm = sorted_order(unif(peaks_ - 1, rseed), peaks_ - 1);
  std::vector<double> condition(peaks_);
  peak_values_.assign(peaks_, 0.0);
  condition[0] = maxcondition1;
  peak_values_[0] = 10;
  for (std::size_t i = 1; i < peaks_; ++i) {
    condition[i] = std::pow(maxcondition, static_cast<double>(perm[i - 1]) / static_cast<double>(peaks_ - 2));
    peak_values_[i] = static_cast<double>(i - 1) / static_cast<double>(peaks_ - 2) * (fit1 - fit0) + fit0;
  }
  arr_scales_.assign(peaks_ * dim, 0.0);
  for (std::size_t i = 0; i < peaks_; ++i) {
    const auto order = sorted_order(unif(dim, rseed + static_cast<long>(1000 * i)), dim);
    for (std::size_t j = 0; j < dim; ++j)
      arr_scales_[i * dim + j] = std::pow(condition[i], static_cast<double>(order[j]) / static_cast<double>(dim - 1) - 0.5);
  }
  const auto r = unif(dim * peaks_, rseed);
  constexpr double scale = 0.8;  // optima in [-4, 4] (bbob; the boxed suite's 1.0 is not ours)
  xopt_.resize(dim);
  x_local_.assign(dim * peaks_, 0.0);
  for (std::size_t i = 0; i < dim; ++i) {
    xopt_[i] = scale * (b * r[i] - c);
    for (std::size_t j = 0; j < peaks_; ++j) {
      double v = 0.0;
      for (std::size_t k = 0; k < dim; ++k) v += R[i][k] * (b * r[j * dim + k] - c);
      x_local_[i * peaks_ + j] = j == 0 ? v * scale : v;
    }
  }
}

std::string BbobFunction::name() const {
  return "bbob:f=" + std::to_string(function_) + ",dim=" + std::to_string(dim_) + ",instance=" + std::to_string(instance_);
}

std::size_t BbobFunction::residual_size() const {
  // Least-squares forms exist for the sums of squares: f1 (z), f8/f9 (Rosenbrock terms).
  if (function_ == 1) return dim_;
  if (function_ == 8 || function_ == 9) return 2 * (dim_ - 1);
  return 0;
}

void BbobFunction::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!request.f.empty()) request.f[0] = evaluate_unbounded(x);
  if (!request.r.empty()) residual_vector(x, request.r);
}

void BbobFunction::residual_vector(std::span<const double> x, std::span<double> r) const {
  // 1/2 |r|^2 = (f - fopt) / 2: a monotone surrogate of f.
  double z[kMaxDim];
  if (function_ == 1) {
    for (std::size_t i = 0; i < dim_; ++i) r[i] = x[i] - xopt_[i];
    return;
  }
  if (function_ == 8)
    for (std::size_t i = 0; i < dim_; ++i) z[i] = factor_ * (x[i] - xopt_[i]) + 1.0;
  else if (function_ == 9)
    affine(M_, x.data(), z, 0.5);
  else
    throw std::logic_error("problem '" + name() + "' offers no residuals");
  for (std::size_t i = 0; i + 1 < dim_; ++i) {
    r[2 * i] = 10.0 * (z[i] * z[i] - z[i + 1]);
    r[2 * i + 1] = 1.0 - z[i];
  }
}

}  // namespace gaintune::bbob
