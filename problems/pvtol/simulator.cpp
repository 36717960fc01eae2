// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/simulator.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "problems/closed_loop/metrics.hpp"
#include "problems/pvtol/closed_loop.hpp"

namespace gaintune::pvtol {

using detail::Model;
using detail::State;

Metrics detail::infeasible_metrics(double penalty) {
  Metrics m;
  m.infeasible = true;
  m.penalty = penalty;
  m.cost = closed_loop::infeasible_cost(penalty);
  constexpr double inf = std::numeric_limits<double>::infinity();
  m.rms_error = m.max_error = m.settling_time = m.max_u2_half = inf;
  return m;
}

double structural_penalty(const Gains& g) {
  double p = 0.0;
  // Symmetric part of W must be positive definite (§12). Halves first and hypot: no overflow
  // for any finite gains.
  const double b = 0.5 * g.w12 + 0.5 * g.w21;
  const double mean = 0.5 * g.w11 + 0.5 * g.w22, half_diff = 0.5 * g.w11 - 0.5 * g.w22;
  const double lam_min = mean - std::hypot(half_diff, b);
  if (!(lam_min > 0.0)) p += kStructuralUnit * (1.0 - lam_min);
  for (double v : {g.a1, g.a2, g.b2, g.b3, g.eps})
    if (!(v > 0.0)) p += kStructuralUnit;
  for (double v : {g.k01, g.k02})
    if (!(v >= 0.0)) p += kStructuralUnit;
  return std::isnan(p) ? kMaxPenalty : std::min(p, kMaxPenalty);
}

std::vector<double> initial_state(const Scenario& sc, const LoopSetup& setup) {
  sc.prepare();
  const Model m = detail::make_model(setup);
  const State X = detail::with_controller(setup.controller, [&]<ControllerKind K>() { return detail::initial<K>(sc, m); });
  return {X.begin(), X.end()};
}

std::size_t residual_count(const Scenario& sc) { return 3 * (sc.steps() + 1); }

OpenLoopState plant_derivative(const OpenLoopState& s, double u1, double u2, double tau, double psi1, double psi2) {
  const double sn = std::sin(s.th), cs = std::cos(s.th);
  const detail::PlantAcceleration<double> a = detail::plant_acceleration(u1, u2, sn, cs, tau, psi1, psi2);
  return {s.vx, a.x, s.vy, a.y, s.om, u2};
}

OpenLoopState open_loop_check(double tau, double horizon, double dt) {
  using V = Eigen::Matrix<double, 6, 1>;
  auto f = [tau](double t, const V& x) {
    const double u1 = 1.0 + 0.2 * std::sin(1.3 * t);
    const double u2 = 0.5 * std::sin(2.1 * t) + 0.2 * std::cos(0.7 * t);
    const auto d = plant_derivative({x[0], x[1], x[2], x[3], x[4], x[5]}, u1, u2, tau, 0.0, 0.0);
    return V(d.x, d.vx, d.y, d.vy, d.th, d.om);
  };
  V x = V::Zero();
  const auto n = static_cast<std::size_t>(std::llround(horizon / dt));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    x = rk4_step(x, dt, [&](int stage, const V& xs) { return f(stage == 0 ? t : (stage == 3 ? t + dt : t + dt / 2), xs); });
  }
  return {x[0], x[1], x[2], x[3], x[4], x[5]};
}

}  // namespace gaintune::pvtol
