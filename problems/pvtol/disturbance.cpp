#include "problems/pvtol/disturbance.hpp"

#include <cmath>
#include <numbers>

namespace gaintune::pvtol {

double smooth_step(double t, double t0, double T) {
  if (t <= t0) return 0.0;
  if (t >= t0 + T) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / T);
}

Disturbance disturbance(double t, double scale) {
  if (scale == 0.0) return {0.0, 0.0};
  const double G = smooth_step(t, 12.0, 1.0) - smooth_step(t, 18.0, 1.0);  // gust, 12..19 s
  const double psi1 = 0.20 * std::sin(0.5 * t) + 0.10 * std::sin(1.7 * t + 0.3) + 0.25 * G;
  const double psi2 = 0.15 * std::cos(0.8 * t) + 0.05 * std::sin(2.3 * t) - 0.10 * G;
  return {scale * psi1, scale * psi2};
}

}  // namespace gaintune::pvtol
