#pragma once
// Disturbance model of §4 (the paper only assumes bounds, eq. (7)).
namespace gaintune::pvtol {

struct Disturbance {
  double psi1, psi2;
};

/// Smooth step S(t; t0, T) of §4.
double smooth_step(double t, double t0, double T);
/// psi1(t), psi2(t) of §4 times `scale`.
Disturbance disturbance(double t, double scale);

}  // namespace gaintune::pvtol
