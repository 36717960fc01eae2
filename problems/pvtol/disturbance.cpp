// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/disturbance.hpp"

#include <cmath>
#include <numbers>

namespace gaintune::pvtol {

double smooth_step(double t, double t0, double T) {
  if (t <= t0) return 0.0;
  if (t >= t0 + T) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / T);
}

Disturbance disturbance(double t, double scale, const DisturbanceShape& s) {
  if (scale == 0.0) return {0.0, 0.0};
  // (Phases are added even when 0: x + 0.0 == x for x >= 0, so §4's default signals keep their bits.)
  const double G = smooth_step(t, s.gust_start, 1.0) - smooth_step(t, s.gust_start + 6.0, 1.0);  // gust
  const double psi1 = s.a1 * std::sin(0.5 * t + s.p1) + s.a2 * std::sin(1.7 * t + s.p2) + s.a_gust * G;
  const double psi2 = s.b1 * std::cos(0.8 * t + s.q1) + s.b2 * std::sin(2.3 * t + s.q2) - s.b_gust * G;
  return {scale * psi1, scale * psi2};
}

}  // namespace gaintune::pvtol
