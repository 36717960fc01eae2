#pragma once
// Disturbance model of §4 (the paper only assumes bounds, eq. (7)), with its amplitudes, phases
// and gust time as parameters so that scenarios can vary them (sample_scenarios); the defaults
// are §4's signals, bit for bit.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
namespace gaintune::pvtol {

struct Disturbance {
  double psi1, psi2;
};

/// psi1 = a1 sin(0.5 t + p1) + a2 sin(1.7 t + p2) + a_gust G(t)
/// psi2 = b1 cos(0.8 t + q1) + b2 sin(2.3 t + q2) - b_gust G(t)
/// G(t) = S(t; t0, 1) - S(t; t0 + 6, 1), the gust from t0 to t0 + 7 (§4: t0 = 12).
struct DisturbanceShape {
  double a1 = 0.20, a2 = 0.10, a_gust = 0.25;
  double b1 = 0.15, b2 = 0.05, b_gust = 0.10;
  double p1 = 0.0, p2 = 0.3, q1 = 0.0, q2 = 0.0;
  double gust_start = 12.0;
};

/// Smooth step S(t; t0, T) of §4.
double smooth_step(double t, double t0, double T);
/// psi1(t), psi2(t) of `shape` times `scale`.
Disturbance disturbance(double t, double scale, const DisturbanceShape& shape = {});

}  // namespace gaintune::pvtol
