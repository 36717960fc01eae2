#include "problems/benchmarks/bbob.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"

namespace gaintune::bbob {
namespace {

void lcg_step(long long& seed) {
  const long long tmp = seed / 127773;
  seed = 16807 * (seed - tmp * 127773) - 2836 * tmp;
  if (seed < 0) seed += 2147483647;
}

// The transforms, written as COCO evaluates them (the order of operations matters at 1e-12).
void oscillate(std::vector<double>& x) {
  constexpr double alpha = 0.1;
  for (double& v : x) {
    if (v > 0.0) {
      const double t = std::log(v) / alpha;
      v = std::pow(std::exp(t + 0.49 * (std::sin(t) + std::sin(0.79 * t))), alpha);
    } else if (v < 0.0) {
      const double t = std::log(-v) / alpha;
      v = -std::pow(std::exp(t + 0.49 * (std::sin(0.55 * t) + std::sin(0.31 * t))), alpha);
    }
  }
}

void asymmetric(std::vector<double>& x, double beta) {
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] > 0.0) {
      const double exponent = 1.0 + ((beta * static_cast<double>(i)) / (n - 1.0)) * std::sqrt(x[i]);
      x[i] = std::pow(x[i], exponent);
    }
  }
}

void conditioning(std::vector<double>& x, double alpha) {
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] *= std::pow(alpha, 0.5 * static_cast<double>(i) / (n - 1.0));
}

std::vector<double> affine(const std::vector<std::vector<double>>& M, const std::vector<double>& x, double b) {
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = b;
    for (std::size_t j = 0; j < x.size(); ++j) y[i] += x[j] * M[i][j];
  }
  return y;
}

double ellipsoid_raw(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double r = x[0] * x[0];
  for (std::size_t i = 1; i < x.size(); ++i) r += std::pow(1.0e6, static_cast<double>(i) / (n - 1.0)) * x[i] * x[i];
  return r;
}

double rastrigin_raw(const std::vector<double>& x) {
  double s1 = 0.0, s2 = 0.0;
  for (double v : x) {
    s1 += std::cos(2.0 * std::numbers::pi * v);
    s2 += v * v;
  }
  return 10.0 * (static_cast<double>(x.size()) - s1) + s2;
}

double rosenbrock_raw(const std::vector<double>& x) {
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double c1 = x[i] * x[i] - x[i + 1], c2 = 1.0 - x[i];
    s1 += c1 * c1;
    s2 += c2 * c2;
  }
  return 100.0 * s1 + s2;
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

BbobFunction::BbobFunction(int function, std::size_t dim, int instance)
    : function_(function), instance_(instance), dim_(dim) {
  if (function != 1 && function != 2 && function != 3 && function != 8 && function != 9 && function != 10 &&
      function != 15)
    throw InputError("bbob: f=" + std::to_string(function) + " not implemented (allowed: 1, 2, 3, 8, 9, 10, 15)");
  if (dim < 2 || dim > 200) throw InputError("bbob: dim=" + std::to_string(dim) + " outside [2, 200]");
  if (instance < 1) throw InputError("bbob: instance must be >= 1");
  bounds_.lower.assign(dim, -5.0);
  bounds_.upper.assign(dim, 5.0);
  const long rseed = function + 10000L * instance;
  fopt_ = compute_fopt(function, instance);
  xopt_ = compute_xopt(rseed, dim);
  factor_ = std::max(1.0, std::sqrt(static_cast<double>(dim)) / 8.0);
  if (function == 8) {
    for (double& v : xopt_) v *= 0.75;
  } else if (function == 9) {
    R_ = rotation(rseed, dim);
    M_ = R_;
    for (auto& row : M_)
      for (double& v : row) v *= factor_;
    // z = M x + 0.5 = 1 at x = R^T 1 / (2 factor).
    for (std::size_t j = 0; j < dim; ++j) {
      xopt_[j] = 0.0;
      for (std::size_t i = 0; i < dim; ++i) xopt_[j] += R_[i][j] * 0.5 / factor_;
    }
  } else if (function == 10) {
    R_ = rotation(rseed + 1000000, dim);
  } else if (function == 15) {
    R_ = rotation(rseed + 1000000, dim);
    const auto Q = rotation(rseed, dim);
    M_.assign(dim, std::vector<double>(dim, 0.0));
    const double n = static_cast<double>(dim);
    for (std::size_t i = 0; i < dim; ++i)
      for (std::size_t j = 0; j < dim; ++j)
        for (std::size_t k = 0; k < dim; ++k)
          M_[i][j] += R_[i][k] * std::pow(std::sqrt(10.0), static_cast<double>(k) / (n - 1.0)) * Q[k][j];
  }
  Capabilities caps;
  caps.known_optimum = fopt_;
  caps.known_minimizer = xopt_;
  caps.residuals = residual_size();
  declare(std::move(caps));
}

std::string BbobFunction::name() const {
  return "bbob:f=" + std::to_string(function_) + ",dim=" + std::to_string(dim_) + ",instance=" + std::to_string(instance_);
}

double BbobFunction::evaluate(std::span<const double> x) const { return evaluate_unbounded(x); }

double BbobFunction::evaluate_unbounded(std::span<const double> xin) const {
  std::vector<double> z(xin.begin(), xin.end());
  switch (function_) {
    case 1: {
      double r = 0.0;
      for (std::size_t i = 0; i < dim_; ++i) r += (z[i] - xopt_[i]) * (z[i] - xopt_[i]);
      return r + fopt_;
    }
    case 2:
      for (std::size_t i = 0; i < dim_; ++i) z[i] -= xopt_[i];
      oscillate(z);
      return ellipsoid_raw(z) + fopt_;
    case 3:
      for (std::size_t i = 0; i < dim_; ++i) z[i] -= xopt_[i];
      oscillate(z);
      asymmetric(z, 0.2);
      conditioning(z, 10.0);
      return rastrigin_raw(z) + fopt_;
    case 8:
      for (std::size_t i = 0; i < dim_; ++i) z[i] = factor_ * (z[i] - xopt_[i]) + 1.0;
      return rosenbrock_raw(z) + fopt_;
    case 9:
      return rosenbrock_raw(affine(M_, z, 0.5)) + fopt_;
    case 10:
      for (std::size_t i = 0; i < dim_; ++i) z[i] -= xopt_[i];
      z = affine(R_, z, 0.0);
      oscillate(z);
      return ellipsoid_raw(z) + fopt_;
    case 15:
      for (std::size_t i = 0; i < dim_; ++i) z[i] -= xopt_[i];
      z = affine(R_, z, 0.0);
      oscillate(z);
      asymmetric(z, 0.2);
      return rastrigin_raw(affine(M_, z, 0.0)) + fopt_;
  }
  return 0.0;
}

std::size_t BbobFunction::residual_size() const {
  // Least-squares forms exist for the sums of squares: f1 (z), f8/f9 (Rosenbrock terms).
  if (function_ == 1) return dim_;
  if (function_ == 8 || function_ == 9) return 2 * (dim_ - 1);
  return 0;
}

void BbobFunction::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!request.f.empty()) request.f[0] = evaluate(x);
  if (!request.r.empty()) residual_vector(x, request.r);
}

void BbobFunction::residual_vector(std::span<const double> x, std::span<double> r) const {
  // 1/2 |r|^2 = (f - fopt) / 2: a monotone surrogate of f.
  std::vector<double> z(x.begin(), x.end());
  if (function_ == 1) {
    for (std::size_t i = 0; i < dim_; ++i) r[i] = z[i] - xopt_[i];
    return;
  }
  if (function_ == 8)
    for (std::size_t i = 0; i < dim_; ++i) z[i] = factor_ * (z[i] - xopt_[i]) + 1.0;
  else if (function_ == 9)
    z = affine(M_, z, 0.5);
  else
    throw std::logic_error("problem '" + name() + "' offers no residuals");
  for (std::size_t i = 0; i + 1 < dim_; ++i) {
    r[2 * i] = 10.0 * (z[i] * z[i] - z[i + 1]);
    r[2 * i + 1] = 1.0 - z[i];
  }
}

}  // namespace gaintune::bbob
