#pragma once
// The hot inner loop: right-hand side of the 17-state closed loop and one RK4 step.
// Internal header of problems/pvtol. Everything here is inlined, allocation-free and free of
// virtual calls; the controller is a template parameter. The formulas follow the spec's
// operation order (§15) so that an independent implementation agrees to ~1e-9.
#include <Eigen/Core>
#include <cmath>

#include "core/fastmath.hpp"
#include "core/rk4.hpp"
#include "problems/pvtol/params.hpp"
#include "problems/pvtol/scenario.hpp"
#include "problems/pvtol/simulator.hpp"

namespace gaintune::pvtol::detail {

using State = Eigen::Matrix<double, kStateSize, 1>;

/// Parameters flattened and pre-multiplied once per run.
struct Model {
  Gains g;
  double tau, u1_max, u2_max;
  double om1, om2, om3;  // observer gains, same for both axes (§6: L = 2 for both)
  double e0, e_exit_e0, sigma1;
  double k2b2, kb3;      // kappa^2 b2, kappa b3 (first control and mode-2 reaching law)
  double wf3, wf2_3, wf_3;  // wf^3, 3 wf^2, 3 wf
  double fy_min, K1, K2;
  double ca1_sq, ca2_sq;  // (c a1)^2, (c a2)^2 of ISMC
  double inv_eps;
};

inline Model make_model(const LoopSetup& setup) {
  const Gains& g = setup.gains;
  const Constants& c = setup.constants;
  Model m{};
  m.g = g;
  m.tau = c.tau, m.u1_max = c.u1_max, m.u2_max = c.u2_max;
  // Levant's non-recursive differentiator gains (§6); pow is the reference form.
  m.om1 = c.om_c1 * std::pow(c.L, 1.0 / 3.0);
  m.om2 = c.om_c2 * std::pow(c.L, 2.0 / 3.0);
  m.om3 = c.om_c3 * c.L;
  m.e0 = c.e0, m.e_exit_e0 = c.e_exit * c.e0, m.sigma1 = c.sigma1;
  m.k2b2 = c.kappa * c.kappa * g.b2;
  m.kb3 = c.kappa * g.b3;
  m.wf3 = c.wf * c.wf * c.wf, m.wf2_3 = 3.0 * c.wf * c.wf, m.wf_3 = 3.0 * c.wf;
  m.fy_min = c.fy_min, m.K1 = c.K1, m.K2 = c.K2;
  m.ca1_sq = (c.c * g.a1) * (c.c * g.a1);
  m.ca2_sq = (c.c * g.a2) * (c.c * g.a2);
  m.inv_eps = 1.0 / g.eps;
  return m;
}

inline double sgn(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }  // sgn(0) = 0 (§6)
inline double sat(double v) { return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v); }

/// One axis of the higher-order sliding-mode observer, eq. (27): e = measured - z1,
/// ce = cbrt(e) (|e|^(1/3) sgn e), a_known = the modelled acceleration. The unknown psi of the
/// paper's z2' is replaced by the estimate z3 (§6).
struct ObserverRates {
  double dz1, dz2, dz3;
};
inline ObserverRates observer_axis(double om1, double om2, double om3, double e, double ce, double z2, double z3,
                                   double a_known) {
  return {z2 + om1 * (ce * std::abs(ce)), om2 * ce + a_known + z3, om3 * sgn(e)};
}

/// What the control law produced at one stage (logged at the first stage of a step).
struct StageOut {
  double u1, u2, s1, s2, th_d;
};

/// dX = f(t, X) for controller K in `mode` (1 or 2, HOB only). The control is re-evaluated
/// at every RK4 stage (§11).
template <ControllerKind K>
inline void rhs(const Model& m, const Signals& r, const State& X, int mode, State& dX, StageOut* out) {
  double sn, cs;
  ::sincos(X[kTH], &sn, &cs);
  const double th1 = X[kOM];
  // Flat output (§2): removes u2 from the translational channel.
  const double xb = X[kX] - m.tau * sn;
  const double yb = X[kY] + m.tau * (cs - 1.0);
  const double ex = xb - X[kZ1X], ey = yb - X[kZ1Y];
  // |e|^(1/3) sgn e = cbrt(e); |e|^(2/3) sgn e = cbrt(e) |cbrt(e)|: one cbrt per axis.
  const double cx = cbrt_fast(ex), cy = cbrt_fast(ey);
  const double J1 = xb - r.xd, J2h = X[kZ2X] - r.xd1;
  const double J3 = yb - r.yd, J4h = X[kZ2Y] - r.yd1;

  double ax, ay, s1, s2;
  if constexpr (K == ControllerKind::hob) {
    s1 = m.g.a1 * J1 + J2h;  // eq. (29)
    s2 = m.g.a2 * J3 + J4h;
    const double r1 = -m.g.w11 * s1 - m.g.w12 * s2 - m.g.k01 * sat(s1 * m.inv_eps);  // eq. (31)
    const double r2 = -m.g.w21 * s1 - m.g.w22 * s2 - m.g.k02 * sat(s2 * m.inv_eps);
    // (31) solved for the required acceleration (§7), with the observer's injection and
    // disturbance estimate cancelled.
    ax = r.xd2 - m.g.a1 * J2h + r1 - m.om2 * cx - X[kZ3X];
    ay = r.yd2 - m.g.a2 * J4h + r2 - m.om2 * cy - X[kZ3Y];
  } else if constexpr (K == ControllerKind::smc) {
    s1 = m.g.a1 * J1 + J2h;  // §10
    s2 = m.g.a2 * J3 + J4h;
    ax = r.xd2 - m.g.a1 * J2h - m.g.w11 * s1 - m.K1 * sgn(s1);
    ay = r.yd2 - m.g.a2 * J4h - m.g.w22 * s2 - m.K2 * sgn(s2);
  } else {
    s1 = J2h + m.g.a1 * J1 + m.ca1_sq * X[kI1];  // §10 ISMC
    s2 = J4h + m.g.a2 * J3 + m.ca2_sq * X[kI2];
    ax = r.xd2 - m.g.a1 * J2h - m.ca1_sq * J1 - m.g.w11 * s1 - m.K1 * sgn(s1);
    ay = r.yd2 - m.g.a2 * J4h - m.ca2_sq * J3 - m.g.w22 * s2 - m.K2 * sgn(s2);
  }

  // Thrust vectoring (§8).
  const double Fx = ax;
  const double Fy = std::max(ay + 1.0, m.fy_min);
  // th_d = atan2(-Fx, Fy); Fy >= fy_min > 0, so atan(-Fx / Fy) is the same angle, cheaper.
  const double th_d = std::atan(-Fx / Fy);
  const double tau_om2 = m.tau * th1 * th1;
  const double u1 = std::clamp(-Fx * sn + Fy * cs + tau_om2, 0.0, m.u1_max);
  const double ut = u1 - tau_om2;  // the applied value, used by the observer (§6)

  // Attitude loop (§9).
  const double eta1 = X[kTH] - X[kTHC], eta2 = th1 - X[kTHC1];
  double u2;
  if (K != ControllerKind::hob || mode == 1) {
    u2 = X[kTHC2] - m.k2b2 * eta1 - m.kb3 * eta2;
  } else if (std::abs(eta1) > m.sigma1) {  // eq. (33), on the attitude-tracking error
    u2 = X[kTHC2] - m.kb3 * (eta2 + m.g.b1 * sgn(eta1));
  } else {
    u2 = X[kTHC2] - m.g.b2 * eta1 - m.g.b3 * eta2;
  }
  if (m.u2_max < HUGE_VAL) u2 = std::clamp(u2, -m.u2_max, m.u2_max);

  // Plant, eq. (6).
  dX[kX] = X[kVX];
  dX[kVX] = -u1 * sn + m.tau * u2 * cs + r.psi1;
  dX[kY] = X[kVY];
  dX[kVY] = u1 * cs + m.tau * u2 * sn - 1.0 + r.psi2;
  dX[kTH] = th1;
  dX[kOM] = u2;
  // Observer, eq. (27) with the estimate z3 in place of the unknown psi (§6).
  const ObserverRates ox = observer_axis(m.om1, m.om2, m.om3, ex, cx, X[kZ2X], X[kZ3X], -ut * sn);
  const ObserverRates oy = observer_axis(m.om1, m.om2, m.om3, ey, cy, X[kZ2Y], X[kZ3Y], ut * cs - 1.0);
  dX[kZ1X] = ox.dz1, dX[kZ2X] = ox.dz2, dX[kZ3X] = ox.dz3;
  dX[kZ1Y] = oy.dz1, dX[kZ2Y] = oy.dz2, dX[kZ3Y] = oy.dz3;
  // Third-order command filter, triple pole at -wf (§9).
  dX[kTHC] = X[kTHC1];
  dX[kTHC1] = X[kTHC2];
  dX[kTHC2] = m.wf3 * (th_d - X[kTHC]) - m.wf2_3 * X[kTHC1] - m.wf_3 * X[kTHC2];
  if constexpr (K == ControllerKind::ismc) {
    dX[kI1] = J1;
    dX[kI2] = J3;
  } else {
    dX[kI1] = 0.0;
    dX[kI2] = 0.0;
  }
  if (out) *out = {u1, u2, s1, s2, th_d};
}

/// One RK4 step (§15), stages at t, t+h/2, t+h/2, t+h; the mode is held inside the step.
/// `first` receives the control of the first stage (the one logged at t_k).
template <ControllerKind K>
inline void rk4_step(const Model& m, const Signals& r0, const Signals& rm, const Signals& r1, double h, int mode,
                     const State& X, State& Xn, StageOut* first) {
  Xn = gaintune::rk4_step(X, h, [&](int stage, const State& Xs) {
    State dX;
    rhs<K>(m, stage == 0 ? r0 : (stage == 3 ? r1 : rm), Xs, mode, dX, stage == 0 ? first : nullptr);
    return dX;
  });
}

/// §9 switching quantity e = |xb - xd| + |z2x - xd'| + |yb - yd| + |z2y - yd'|.
inline double switching_error(const Model& m, const State& X, const Signals& r) {
  double sn, cs;
  ::sincos(X[kTH], &sn, &cs);
  const double xb = X[kX] - m.tau * sn;
  const double yb = X[kY] + m.tau * (cs - 1.0);
  return std::abs(xb - r.xd) + std::abs(X[kZ2X] - r.xd1) + std::abs(yb - r.yd) + std::abs(X[kZ2Y] - r.yd1);
}

}  // namespace gaintune::pvtol::detail
