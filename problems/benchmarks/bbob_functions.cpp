// The 24 BBOB functions evaluated as COCO evaluates them: the variable transforms from the
// outermost in (src/transform_vars_*.c), the raw function (src/f_*.c), the objective transforms
// (src/transform_obj_*.c), with COCO's operations in COCO's order, so that the bits agree
// (docs/bbob.md). Scratch on the stack: nothing is allocated.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "problems/benchmarks/bbob.hpp"

namespace gaintune::bbob {
namespace {

constexpr double kPi = std::numbers::pi;  // COCO's coco_pi

double exponent_of(std::size_t i, std::size_t n) { return static_cast<double>(i) / (static_cast<double>(n) - 1.0); }

/// T_osz, COCO's tosz_uv with alpha = 0.1 (transform_vars_oscillate.c).
double tosz(double v) {
  constexpr double alpha = 0.1;
  if (v > 0.0) {
    const double t = std::log(v) / alpha;
    return std::pow(std::exp(t + 0.49 * (std::sin(t) + std::sin(0.79 * t))), alpha);
  }
  if (v < 0.0) {
    const double t = std::log(-v) / alpha;
    return -std::pow(std::exp(t + 0.49 * (std::sin(0.55 * t) + std::sin(0.31 * t))), alpha);
  }
  return 0.0;
}
void oscillate(double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) x[i] = tosz(x[i]);
}

/// T_osz on the objective (transform_obj_oscillate.c).
double oscillate_objective(double y) {
  if (y == 0) return y;
  const double log_y = std::log(std::fabs(y)) / 0.1;
  if (y > 0) return std::pow(std::exp(log_y + 0.49 * (std::sin(log_y) + std::sin(0.79 * log_y))), 0.1);
  return -std::pow(std::exp(log_y + 0.49 * (std::sin(0.55 * log_y) + std::sin(0.31 * log_y))), 0.1);
}

/// T_asy^beta (transform_vars_asymmetric.c's tasy_uv).
void asymmetric(double* x, std::size_t n, double beta) {
  for (std::size_t i = 0; i < n; ++i)
    if (x[i] > 0.0) {
      const double exponent = 1.0 + ((beta * static_cast<double>(i)) / (static_cast<double>(n) - 1.0)) * std::sqrt(x[i]);
      x[i] = std::pow(x[i], exponent);
    }
}

void conditioning(double* x, std::size_t n, double alpha) {
  for (std::size_t i = 0; i < n; ++i) x[i] *= std::pow(alpha, 0.5 * static_cast<double>(i) / (static_cast<double>(n) - 1.0));
}

/// transform_obj_penalize: the squared distance outside [-5, 5]^n.
double penalty(const double* x, std::size_t n) {
  double p = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c1 = x[i] - 5.0, c2 = -5.0 - x[i];
    if (c1 > 0.0) p += c1 * c1;
    else if (c2 > 0.0) p += c2 * c2;
  }
  return p;
}

/// The raw functions' own boundary term sum max(0, |x| - bound)^2 (f7, f20, f21, f22, f24).
double outside(const double* x, std::size_t n, double bound) {
  double p = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::fabs(x[i]) - bound;
    if (t > 0.0) p += t * t;
  }
  return p;
}

void minus(const double* x, const std::vector<double>& shift, double* y, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] = x[i] - shift[i];
}

double ellipsoid_raw(const double* x, std::size_t n) {
  double r = x[0] * x[0];
  for (std::size_t i = 1; i < n; ++i) r += std::pow(1.0e6, exponent_of(i, n)) * x[i] * x[i];
  return r;
}

double rastrigin_raw(const double* x, std::size_t n) {
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s1 += std::cos(2.0 * kPi * x[i]);
    s2 += x[i] * x[i];
  }
  return 10.0 * (static_cast<double>(n) - s1) + s2;
}

double rosenbrock_raw(const double* x, std::size_t n) {
  double s1 = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double c1 = x[i] * x[i] - x[i + 1], c2 = 1.0 - x[i];
    s1 += c1 * c1;
    s2 += c2 * c2;
  }
  return 100.0 * s1 + s2;
}

double schaffers_raw(const double* x, std::size_t n) {
  double result = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double tmp = x[i] * x[i] + x[i + 1] * x[i + 1];
    if (std::isinf(tmp) && std::isnan(std::sin(50.0 * std::pow(tmp, 0.1)))) return tmp;
    result += std::pow(tmp, 0.25) * (1.0 + std::pow(std::sin(50.0 * std::pow(tmp, 0.1)), 2.0));
  }
  return std::pow(result / (static_cast<double>(n) - 1.0), 2.0);
}

double katsuura_raw(const double* x, std::size_t n) {
  double result = 1.0;
  const double exponent = 10. / std::pow(static_cast<double>(n), 1.2);
  for (std::size_t i = 0; i < n; ++i) {
    double tmp = 0;
    for (int j = 1; j < 33; ++j) {
      const double tmp2 = std::pow(2., static_cast<double>(j));
      tmp += std::fabs(tmp2 * x[i] - std::floor(tmp2 * x[i] + 0.5)) / tmp2;
    }
    tmp = 1.0 + (static_cast<double>(i) + 1) * tmp;
    result *= std::pow(tmp, exponent);
  }
  return 10. / static_cast<double>(n) / static_cast<double>(n) * (-1. + result);
}

}  // namespace

void BbobFunction::affine(const Matrix& M, const double* x, double* y, double b) const {
  for (std::size_t i = 0; i < dim_; ++i) {
    const double* row = M.data() + i * dim_;
    y[i] = b;
    for (std::size_t j = 0; j < dim_; ++j) y[i] += x[j] * row[j];
  }
}


double BbobFunction::evaluate_unbounded(std::span<const double> x) const {
  double a[kMaxDim], b[kMaxDim];
  switch (function_) {
    case 1: case 2: case 3: case 8: case 9: case 10: case 15: return evaluate_legacy(x.data(), a, b);
    default: return evaluate_new(x.data(), a, b);
  }
}

double BbobFunction::evaluate_legacy(const double* x, double* z, double* w) const {
  const std::size_t n = dim_;
  switch (function_) {
    case 1: {
      double r = 0.0;
      for (std::size_t i = 0; i < n; ++i) r += (x[i] - xopt_[i]) * (x[i] - xopt_[i]);
      return r + fopt_;
    }
    case 2:
      minus(x, xopt_, z, n);
      oscillate(z, n);
      return ellipsoid_raw(z, n) + fopt_;
    case 3:
      minus(x, xopt_, z, n);
      oscillate(z, n);
      asymmetric(z, n, 0.2);
      conditioning(z, n, 10.0);
      return rastrigin_raw(z, n) + fopt_;
    case 8:
      for (std::size_t i = 0; i < n; ++i) z[i] = factor_ * (x[i] - xopt_[i]) + 1.0;
      return rosenbrock_raw(z, n) + fopt_;
    case 9:
      affine(M_, x, z, 0.5);
      return rosenbrock_raw(z, n) + fopt_;
    case 10:
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      oscillate(z, n);
      return ellipsoid_raw(z, n) + fopt_;
    default:  // 15
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      oscillate(z, n);
      asymmetric(z, n, 0.2);
      affine(M_, z, w, 0.0);
      return rastrigin_raw(w, n) + fopt_;
  }
}

double BbobFunction::evaluate_new(const double* x, double* z, double* w) const {
  const std::size_t n = dim_;
  const double nd = static_cast<double>(n);
  switch (function_) {
    case 4: {  // Bueche-Rastrigin: T_brs(T_osz(x - xopt)), penalised outside the box
      const double pen = penalty(x, n);
      minus(x, xopt_, z, n);
      oscillate(z, n);
      for (std::size_t i = 0; i < n; ++i) {
        double factor = std::pow(std::sqrt(10.0), exponent_of(i, n));
        if (z[i] > 0.0 && i % 2 == 0) factor *= 10.0;
        z[i] = factor * z[i];
      }
      double tmp = 0., tmp2 = 0.;
      for (std::size_t i = 0; i < n; ++i) {
        tmp += std::cos(2 * kPi * z[i]);
        tmp2 += z[i] * z[i];
      }
      return 10.0 * (nd - tmp) + tmp2 + 0 + fopt_ + 100.0 * pen;
    }
    case 5: {  // linear slope, flat beyond its boundary optimum
      double result = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double si = signs_[i];
        if (x[i] * minimizer_[i] < 25.0) result += 5.0 * std::fabs(si) - si * x[i];
        else result += 5.0 * std::fabs(si) - si * minimizer_[i];
      }
      return result + fopt_;
    }
    case 6: {  // attractive sector
      minus(x, xopt_, w, n);
      affine(M_, w, z, 0.0);
      double result = 0.0;
      for (std::size_t i = 0; i < n; ++i) result += xopt_[i] * z[i] > 0.0 ? 100.0 * 100.0 * z[i] * z[i] : z[i] * z[i];
      return std::pow(oscillate_objective(result), 0.9) + fopt_;
    }
    case 7: {  // step ellipsoid
      const double pen = outside(x, n, 5.0) * 1.0;
      for (std::size_t i = 0; i < n; ++i) {
        z[i] = 0.0;
        const double c1 = std::sqrt(std::pow(100.0 / 10., static_cast<double>(i) / static_cast<double>(n - 1)));
        for (std::size_t j = 0; j < n; ++j) z[i] += c1 * Q_[i * n + j] * (x[j] - xopt_[j]);
      }
      const double x1 = z[0];
      for (std::size_t i = 0; i < n; ++i) z[i] = std::fabs(z[i]) > 0.5 ? std::floor(z[i] + 0.5) : std::floor(10.0 * z[i] + 0.5) / 10.0;
      for (std::size_t i = 0; i < n; ++i) {
        w[i] = 0.0;
        for (std::size_t j = 0; j < n; ++j) w[i] += R_[i * n + j] * z[j];
      }
      double result = 0.0;
      for (std::size_t i = 0; i < n; ++i) result += std::pow(100.0, exponent_of(i, n)) * w[i] * w[i];
      const double m = std::fabs(x1) * 1.0e-4;
      return 0.1 * (m >= result ? m : result) + pen + fopt_;
    }
    case 11: {  // discus
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      oscillate(z, n);
      double result = 1.0e6 * z[0] * z[0];
      for (std::size_t i = 1; i < n; ++i) result += z[i] * z[i];
      return result + fopt_;
    }
    case 12: {  // bent cigar
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      asymmetric(z, n, 0.5);
      affine(R_, z, w, 0.0);
      double result = w[0] * w[0];
      for (std::size_t i = 1; i < n; ++i) result += 1.0e6 * w[i] * w[i];
      return result + fopt_;
    }
    case 13: {  // sharp ridge
      minus(x, xopt_, w, n);
      affine(M_, w, z, 0.0);
      double result = 0.0;
      for (std::size_t i = 1; i < n; ++i) result += z[i] * z[i];
      result = 100.0 * std::sqrt(result / 1.0);
      result += z[0] * z[0] / 1.0;
      return result + fopt_;
    }
    case 14: {  // sum of different powers
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) sum += std::pow(std::fabs(z[i]), 2.0 + (4.0 * static_cast<double>(i)) / (nd - 1.0));
      return std::sqrt(sum) + fopt_;
    }
    default: return evaluate_multimodal(x, z, w);
  }
}

double BbobFunction::evaluate_multimodal(const double* x, double* z, double* w) const {
  const std::size_t n = dim_;
  const double nd = static_cast<double>(n);
  switch (function_) {
    case 16: {  // Weierstrass
      const double pen = penalty(x, n);
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      oscillate(z, n);
      affine(M_, z, w, 0.0);
      double result = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < weierstrass_a_.size(); ++j) result += std::cos(2 * kPi * (w[i] + 0.5) * weierstrass_b_[j]) * weierstrass_a_[j];
      result = 10.0 * std::pow(result / nd - weierstrass_f0_, 3.0);
      return result + fopt_ + 10.0 / nd * pen;
    }
    case 17: case 18: {  // Schaffers F7
      const double pen = penalty(x, n);
      minus(x, xopt_, w, n);
      affine(R_, w, z, 0.0);
      asymmetric(z, n, 0.5);
      affine(M_, z, w, 0.0);
      return schaffers_raw(w, n) + fopt_ + 10.0 * pen;
    }
    case 19: {  // Griewank-Rosenbrock F8F2
      affine(M_, x, w, 0.0);
      for (std::size_t i = 0; i < n; ++i) z[i] = w[i] - -0.5;
      double result = 0.0;
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const double c1 = z[i] * z[i] - z[i + 1], c2 = 1.0 - z[i];
        const double tmp = 100.0 * c1 * c1 + c2 * c2;
        result += tmp / 4000. - std::cos(tmp);
      }
      return 10.0 + 10.0 * result / static_cast<double>(n - 1) + fopt_;
    }
    case 20: {  // Schwefel x sin(x)
      for (std::size_t i = 0; i < n; ++i) w[i] = 2 * (signs_[i] < 0.0 ? -x[i] : x[i]);
      z[0] = w[0];
      for (std::size_t i = 1; i < n; ++i) z[i] = w[i] + 0.25 * (w[i - 1] - 2.0 * std::fabs(xopt_[i - 1]));
      for (std::size_t i = 0; i < n; ++i) z[i] = z[i] - 2 * std::fabs(xopt_[i]);
      for (std::size_t i = 0; i < n; ++i) z[i] = std::pow(10., 0.5 * static_cast<double>(i) / (nd - 1.0)) * z[i];
      for (std::size_t i = 0; i < n; ++i) z[i] = 100 * (z[i] - -2 * std::fabs(xopt_[i]));
      const double pen = outside(z, n, 500.0);
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) sum += z[i] * std::sin(std::sqrt(std::fabs(z[i])));
      return 0.01 * (pen + 418.9828872724339 - sum / nd) + fopt_;
    }
    case 21: case 22: return gallagher(x, z) + fopt_;
    case 23: {  // Katsuura
      const double pen = penalty(x, n);
      minus(x, xopt_, w, n);
      affine(M_, w, z, 0.0);
      return katsuura_raw(z, n) + fopt_ + 1.0 * pen;
    }
    default: {  // 24, Lunacek bi-Rastrigin
      constexpr double mu0 = 2.5, d = 1.;
      const double s = 1. - 0.5 / (std::sqrt(static_cast<double>(n + 20)) - 4.1);
      const double mu1 = -std::sqrt((mu0 * mu0 - d) / s);
      const double pen = outside(x, n, 5.0);
      double xh[kMaxDim];
      for (std::size_t i = 0; i < n; ++i) xh[i] = xopt_[i] < 0. ? -(2. * x[i]) : 2. * x[i];
      for (std::size_t i = 0; i < n; ++i) {
        w[i] = 0.0;
        const double c1 = std::pow(std::sqrt(100.), static_cast<double>(i) / static_cast<double>(n - 1));
        for (std::size_t j = 0; j < n; ++j) w[i] += c1 * Q_[i * n + j] * (xh[j] - mu0);
      }
      for (std::size_t i = 0; i < n; ++i) {
        z[i] = 0;
        for (std::size_t j = 0; j < n; ++j) z[i] += R_[i * n + j] * w[j];
      }
      double sum1 = 0., sum2 = 0., sum3 = 0.;
      for (std::size_t i = 0; i < n; ++i) {
        sum1 += (xh[i] - mu0) * (xh[i] - mu0);
        sum2 += (xh[i] - mu1) * (xh[i] - mu1);
        sum3 += std::cos(2 * kPi * z[i]);
      }
      return std::min(sum1, d * nd + s * sum2) + 10. * (nd - sum3) + 1e4 * pen + fopt_;
    }
  }
}

double BbobFunction::gallagher(const double* x, double* t) const {
  const std::size_t n = dim_;
  const double fac = -0.5 / static_cast<double>(n);
  const double f_add = outside(x, n, 5.) * 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0;
    for (std::size_t j = 0; j < n; ++j) t[i] += R_[i * n + j] * x[j];
  }
  double f = 0.;
  for (std::size_t i = 0; i < peaks_; ++i) {
    double tmp2 = 0.;
    for (std::size_t j = 0; j < n; ++j) {
      const double tmp = t[j] - x_local_[j * peaks_ + i];
      tmp2 += arr_scales_[i * n + j] * tmp * tmp;
    }
    tmp2 = peak_values_[i] * std::exp(fac * tmp2);
    f = f >= tmp2 ? f : tmp2;
  }
  f = 10. - f;
  double f_true;
  if (f > 0) {
    f_true = std::log(f) / 0.1;
    f_true = std::pow(std::exp(f_true + 0.49 * (std::sin(f_true) + std::sin(0.79 * f_true))), 0.1);
  } else if (f < 0) {
    f_true = std::log(-f) / 0.1;
    f_true = -std::pow(std::exp(f_true + 0.49 * (std::sin(0.55 * f_true) + std::sin(0.31 * f_true))), 0.1);
  } else {
    f_true = f;
  }
  f_true *= f_true;
  return f_true + f_add;
}

}  // namespace gaintune::bbob
