#pragma once
// Variation operators shared by the evolutionary front builders (nsga2.cpp, moead.cpp).
#include <algorithm>
#include <cmath>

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

}  // namespace gaintune
