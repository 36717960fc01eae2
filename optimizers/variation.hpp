#pragma once
// The operators the evolutionary front builders share (nsga2.cpp, moead.cpp, sweep.cpp): Deb's
// bounded SBX and polynomial mutation, DE/rand/1 with Zhang & Li's repair, and the Tchebycheff
// scalarisation. Each draws from the run's generator in a fixed order, so a run is the same
// for any thread count.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/rng.hpp"

namespace gaintune {

/// Deb's bounded polynomial mutation (Deb & Goyal 1996, the form of Deb's NSGA-II code) of y in
/// [lo, hi] (hi > lo) with distribution index eta and a uniform draw u in [0, 1).
inline double polynomial_mutation(double y, double lo, double hi, double eta, double u) {
  const double d1 = (y - lo) / (hi - lo), d2 = (hi - y) / (hi - lo);
  const double power = 1.0 / (eta + 1.0);
  double dq;
  if (u <= 0.5) {
    const double val = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - d1, eta + 1.0);
    dq = std::pow(val, power) - 1.0;
  } else {
    const double val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(1.0 - d2, eta + 1.0);
    dq = 1.0 - std::pow(val, power);
  }
  return std::clamp(y + dq * (hi - lo), lo, hi);
}

/// One variable's polynomial mutation with probability pm (no draw for a fixed variable).
inline double mutate_variable(double y, double lo, double hi, double eta, double pm, Rng& rng) {
  if (!(hi > lo) || !(rng.uniform() < pm)) return y;
  return polynomial_mutation(y, lo, hi, eta, rng.uniform());
}

/// One side of the bounded SBX spread factor (Deb's reference code): beta from the distance to
/// the nearer bound.
inline double sbx_betaq(double beta, double eta, double u) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  return u <= 1.0 / alpha ? std::pow(u * alpha, 1.0 / (eta + 1.0)) : std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

/// Simulated binary crossover (Deb & Agrawal 1995) of one variable of two parents a, c in
/// [lo, hi], in the bounded form of Deb's NSGA-II code: with probability 1/2 (and parents apart,
/// a free variable) the two children's values, else the parents' own.
inline std::pair<double, double> sbx_variable(double a, double c, double lo, double hi, double eta, Rng& rng) {
  if (!(rng.uniform() <= 0.5) || !(std::abs(a - c) > 1e-14) || !(hi > lo)) return {a, c};
  const double y1 = std::min(a, c), y2 = std::max(a, c), u = rng.uniform();
  double v1 = 0.5 * ((y1 + y2) - sbx_betaq(1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta, u) * (y2 - y1));
  double v2 = 0.5 * ((y1 + y2) + sbx_betaq(1.0 + 2.0 * (hi - y2) / (y2 - y1), eta, u) * (y2 - y1));
  v1 = std::clamp(v1, lo, hi), v2 = std::clamp(v2, lo, hi);
  if (rng.uniform() <= 0.5) std::swap(v1, v2);
  return {v1, v2};
}

/// DE/rand/1 with binomial crossover on one variable of x_i (Storn & Price 1997): x_i + f (a - b)
/// when `forced` (the j_rand variable) or with probability cr; a value outside [lo, hi] is put
/// uniformly between the bound and the parent (Zhang & Li's MOEA/D-DE code).
inline double de_variable(double xi, double a, double b, double lo, double hi, double f, double cr, bool forced, Rng& rng) {
  double y = xi;
  if (forced || rng.uniform() < cr) y = xi + f * (a - b);
  if (y < lo) y = lo + rng.uniform() * (xi - lo);
  if (y > hi) y = hi - rng.uniform() * (hi - xi);
  return y;
}

/// The weighted Tchebycheff scalarisation (Miettinen 1999; Zhang & Li 2007) of objectives f:
/// max_k w_k g_k + rho sum_k g_k, with g_k = (f_k - z_k), divided by scale_k - z_k when
/// `scale` is given (normalised by the span from the ideal point to a reference point).
struct Tchebycheff {
  std::vector<double> ideal;   // z
  std::vector<double> scale;   // empty: no normalisation; else the point that maps to 1 (e.g. the nadir)
  double rho = 0.0;            // augmentation (0: the plain max)
  double zero_weight = 0.0;    // a weight of 0 counts as this (Zhang & Li's code: 1e-6, so that no objective is ignored)
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& f, const std::vector<double>& w) const {
    double worst = -std::numeric_limits<double>::infinity(), sum = 0.0;
    for (std::size_t k = 0; k < w.size(); ++k) {
      const auto kk = static_cast<long>(k);
      const double g = scale.empty() ? f[kk] - ideal[k] : (f[kk] - ideal[k]) / (scale[k] - ideal[k]);
      const double wk = w[k] == 0.0 ? zero_weight : w[k];
      worst = std::max(worst, wk * g);
      sum += g;
    }
    return rho > 0.0 ? worst + rho * sum : worst;
  }
};

}  // namespace gaintune
