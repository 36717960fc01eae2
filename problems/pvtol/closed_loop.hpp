#pragma once
// The hot inner loop: right-hand side of the 17-state closed loop, one RK4 step, the initial
// state, the divergence test and the §12 metrics. Internal header of problems/pvtol.
// Everything here is inlined, allocation-free and free of virtual calls; the controller is a
// template parameter. The formulas follow the spec's operation order (§15) so that an
// independent implementation agrees to ~1e-9.
//
// The loop is written once for a number type T: double (one closed loop: the kernel at width 1,
// simulate()) or closed_loop::Lanes<W> (W closed loops with their own gains in lockstep,
// simulate_batch()); the time loop around it is the lane kernel of kernel.cpp.
// Branches of the control law are selects between computed values, so both give the same bits.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <numbers>

#include "core/rk4.hpp"
#include "problems/closed_loop/lanes.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/pvtol/params.hpp"
#include "problems/pvtol/scenario.hpp"
#include "problems/pvtol/simulator.hpp"

namespace gaintune::pvtol::detail {

using closed_loop::LaneBits;
using closed_loop::MaskOf;

template <class T>
using StateOf = std::array<T, kStateSize>;
using State = StateOf<double>;

/// The constants of a run, shared by every candidate of a problem.
struct ModelConstants {
  double tau, u1_max, u2_max;
  double om1, om2, om3;  // observer gains, same for both axes (§6: L = 2 for both)
  double e0, e_exit_e0, sigma1;
  double wf3, wf2_3, wf_3;  // wf^3, 3 wf^2, 3 wf
  double fy_min, K1, K2;
};

/// Parameters flattened and pre-multiplied once per run: the constants, and the gain-dependent
/// part in T (one value per lane).
template <class T>
struct ModelT : ModelConstants {
  T w11, w12, w21, w22, k01, k02, a1, a2, b1, b2, b3;  // the gains of eq. (29), (31), (33)
  T inv_eps;         // 1 / eps
  T k2b2, kb3;       // kappa^2 b2, kappa b3 (first control and mode-2 reaching law)
  T ca1_sq, ca2_sq;  // (c a1)^2, (c a2)^2 of ISMC
};
using Model = ModelT<double>;

/// f(a.field, b.field) for every gain-dependent field (the ones a lane kernel sets per lane).
template <class A, class B, class F>
inline void zip_gain_fields(A& a, B& b, F&& f) {
  f(a.w11, b.w11), f(a.w12, b.w12), f(a.w21, b.w21), f(a.w22, b.w22), f(a.k01, b.k01), f(a.k02, b.k02);
  f(a.a1, b.a1), f(a.a2, b.a2), f(a.b1, b.b1), f(a.b2, b.b2), f(a.b3, b.b3), f(a.inv_eps, b.inv_eps);
  f(a.k2b2, b.k2b2), f(a.kb3, b.kb3), f(a.ca1_sq, b.ca1_sq), f(a.ca2_sq, b.ca2_sq);
}

inline Model make_model(const LoopSetup& setup) {
  const Gains& g = setup.gains;
  const Constants& c = setup.constants;
  Model m{};
  m.w11 = g.w11, m.w12 = g.w12, m.w21 = g.w21, m.w22 = g.w22, m.k01 = g.k01, m.k02 = g.k02;
  m.a1 = g.a1, m.a2 = g.a2, m.b1 = g.b1, m.b2 = g.b2, m.b3 = g.b3;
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

using closed_loop::sat;
using closed_loop::sgn;

/// One axis of the higher-order sliding-mode observer, eq. (27): e = measured - z1,
/// ce = cbrt(e) (|e|^(1/3) sgn e), a_known = the modelled acceleration. The unknown psi of the
/// paper's z2' is replaced by the estimate z3 (§6).
template <class T>
struct ObserverRates {
  T dz1, dz2, dz3;
};
template <class T>
inline ObserverRates<T> observer_axis(double om1, double om2, double om3, const T& e, const T& ce, const T& z2,
                                      const T& z3, const T& a_known) {
  return {z2 + om1 * (ce * closed_loop::abs_of(ce)), om2 * ce + a_known + z3, om3 * sgn(e)};
}

/// What the control law produced at one stage (logged at the first stage of a step).
template <class T>
struct StageOutOf {
  T u1, u2, s1, s2, th_d;
};
using StageOut = StageOutOf<double>;

/// The plant's accelerations, eq. (6), for thrust u1 and moment u2 at attitude (sn, cs) = (sin,
/// cos) of theta, coupling tau and disturbance psi: the one copy of the plant equations (the
/// closed loop's rhs and plant_derivative, §1).
template <class T>
struct PlantAcceleration {
  T x, y;
};
template <class T>
inline PlantAcceleration<T> plant_acceleration(const T& u1, const T& u2, const T& sn, const T& cs, double tau, const T& psi1,
                                               const T& psi2) {
  return {-u1 * sn + tau * u2 * cs + psi1, u1 * cs + tau * u2 * sn - 1.0 + psi2};
}

/// dX = f(t, X) for controller K; mode2 = HOB's second control (eq. 33) is on. sn, cs are
/// sin and cos of X[kTH] (the caller computes them, so the first stage of a step reuses the
/// switching test's). The control is re-evaluated at every RK4 stage (§11). `active`: the lanes
/// that need the transcendental functions (inactive lanes get 0).
template <ControllerKind K, class T>
inline void rhs(const ModelT<T>& m, const SignalsOf<T>& r, const StateOf<T>& X, const MaskOf<T>& mode2, const T& sn,
                const T& cs, LaneBits active, StateOf<T>& dX, StageOutOf<T>* out) {
  using closed_loop::abs_of;
  using closed_loop::select;
  const T th1 = X[kOM];
  // Flat output (§2): removes u2 from the translational channel.
  const T xb = X[kX] - m.tau * sn;
  const T yb = X[kY] + m.tau * (cs - 1.0);
  const T ex = xb - X[kZ1X], ey = yb - X[kZ1Y];
  // |e|^(1/3) sgn e = cbrt(e); |e|^(2/3) sgn e = cbrt(e) |cbrt(e)|: one cbrt per axis.
  const T cx = closed_loop::lane_cbrt(ex, active), cy = closed_loop::lane_cbrt(ey, active);
  const T J1 = xb - r.xd, J2h = X[kZ2X] - r.xd1;
  const T J3 = yb - r.yd, J4h = X[kZ2Y] - r.yd1;

  T ax, ay, s1, s2;
  if constexpr (K == ControllerKind::hob) {
    s1 = m.a1 * J1 + J2h;  // eq. (29)
    s2 = m.a2 * J3 + J4h;
    const T r1 = -m.w11 * s1 - m.w12 * s2 - m.k01 * sat(s1 * m.inv_eps);  // eq. (31)
    const T r2 = -m.w21 * s1 - m.w22 * s2 - m.k02 * sat(s2 * m.inv_eps);
    // (31) solved for the required acceleration (§7), with the observer's injection and
    // disturbance estimate cancelled.
    ax = r.xd2 - m.a1 * J2h + r1 - m.om2 * cx - X[kZ3X];
    ay = r.yd2 - m.a2 * J4h + r2 - m.om2 * cy - X[kZ3Y];
  } else if constexpr (K == ControllerKind::smc) {
    s1 = m.a1 * J1 + J2h;  // §10
    s2 = m.a2 * J3 + J4h;
    ax = r.xd2 - m.a1 * J2h - m.w11 * s1 - m.K1 * sgn(s1);
    ay = r.yd2 - m.a2 * J4h - m.w22 * s2 - m.K2 * sgn(s2);
  } else {
    s1 = J2h + m.a1 * J1 + m.ca1_sq * X[kI1];  // §10 ISMC
    s2 = J4h + m.a2 * J3 + m.ca2_sq * X[kI2];
    ax = r.xd2 - m.a1 * J2h - m.ca1_sq * J1 - m.w11 * s1 - m.K1 * sgn(s1);
    ay = r.yd2 - m.a2 * J4h - m.ca2_sq * J3 - m.w22 * s2 - m.K2 * sgn(s2);
  }

  // Thrust vectoring (§8).
  const T Fx = ax;
  const T Fy = closed_loop::max_of(ay + 1.0, m.fy_min);
  // th_d = atan2(-Fx, Fy); Fy >= fy_min > 0, so atan(-Fx / Fy) is the same angle, cheaper.
  const T th_d = closed_loop::lane_atan(-Fx / Fy, active);
  const T tau_om2 = m.tau * th1 * th1;
  const T u1 = closed_loop::clamp_of(-Fx * sn + Fy * cs + tau_om2, 0.0, m.u1_max);
  const T ut = u1 - tau_om2;  // the applied value, used by the observer (§6)

  // Attitude loop (§9): the first control, and HOB's second (eq. 33, on the attitude-tracking
  // error) where mode2 is on.
  const T eta1 = X[kTH] - X[kTHC], eta2 = th1 - X[kTHC1];
  T u2 = X[kTHC2] - m.k2b2 * eta1 - m.kb3 * eta2;
  if constexpr (K == ControllerKind::hob) {
    const T far = X[kTHC2] - m.kb3 * (eta2 + m.b1 * sgn(eta1));
    const T near = X[kTHC2] - m.b2 * eta1 - m.b3 * eta2;
    u2 = select(mode2, select(abs_of(eta1) > m.sigma1, far, near), u2);
  }
  if (m.u2_max < HUGE_VAL) u2 = closed_loop::clamp_of(u2, -m.u2_max, m.u2_max);

  // Plant, eq. (6).
  const PlantAcceleration<T> a = plant_acceleration(u1, u2, sn, cs, m.tau, r.psi1, r.psi2);
  dX[kX] = X[kVX];
  dX[kVX] = a.x;
  dX[kY] = X[kVY];
  dX[kVY] = a.y;
  dX[kTH] = th1;
  dX[kOM] = u2;
  // Observer, eq. (27) with the estimate z3 in place of the unknown psi (§6).
  const ObserverRates<T> ox = observer_axis(m.om1, m.om2, m.om3, ex, cx, X[kZ2X], X[kZ3X], T(-ut * sn));
  const ObserverRates<T> oy = observer_axis(m.om1, m.om2, m.om3, ey, cy, X[kZ2Y], X[kZ3Y], T(ut * cs - 1.0));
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

/// The scalar right-hand side in `mode` (1 or 2), with its own sin and cos (tests, logging).
template <ControllerKind K>
inline void rhs(const Model& m, const Signals& r, const State& X, int mode, State& dX, StageOut* out) {
  double sn, cs;
  closed_loop::vecmath::sincos(X[kTH], sn, cs);
  rhs<K, double>(m, r, X, mode == 2, sn, cs, 1u, dX, out);
}

/// One RK4 step (§15), stages at t, t+h/2, t+h/2, t+h; the mode is held inside the step.
/// sn0, cs0: sin and cos of X[kTH]. `first` receives the control of the first stage (the one
/// logged at t_k).
template <ControllerKind K, class T>
inline void rk4_step(const ModelT<T>& m, const SignalsOf<T>& r0, const SignalsOf<T>& rm, const SignalsOf<T>& r1,
                     double h, const MaskOf<T>& mode2, const T& sn0, const T& cs0, LaneBits active,
                     const StateOf<T>& X, StateOf<T>& Xn, StageOutOf<T>* first) {
  gaintune::rk4_step(
      X, h,
      [&](int stage, const StateOf<T>& Xs, StateOf<T>& dX) {
        if (stage == 0) return rhs<K, T>(m, r0, Xs, mode2, sn0, cs0, active, dX, first);
        T sn, cs;
        closed_loop::lane_sincos(Xs[kTH], sn, cs, active);
        rhs<K, T>(m, stage == 3 ? r1 : rm, Xs, mode2, sn, cs, active, dX, nullptr);
      },
      Xn);
}

/// §9 switching quantity e = |xb - xd| + |z2x - xd'| + |yb - yd| + |z2y - yd'| (sn, cs of X[kTH]).
template <class T>
inline T switching_error(const ModelT<T>& m, const StateOf<T>& X, const SignalsOf<T>& r, const T& sn, const T& cs) {
  using closed_loop::abs_of;
  const T xb = X[kX] - m.tau * sn;
  const T yb = X[kY] + m.tau * (cs - 1.0);
  return abs_of(xb - r.xd) + abs_of(X[kZ2X] - r.xd1) + abs_of(yb - r.yd) + abs_of(X[kZ2Y] - r.yd1);
}

/// The mode logic after an accepted step (§9, §15): to the second control when e <= e0, back
/// to the first when e > e_exit e0.
template <class T>
inline MaskOf<T> next_mode(const ModelT<T>& m, const MaskOf<T>& mode2, const T& e) {
  return closed_loop::select(mode2, !(e > m.e_exit_e0), e <= m.e0);
}

/// Diverged: a non-finite state, |x| + |y| beyond the envelope, or |th| > pi.
template <class T>
inline MaskOf<T> diverged(const StateOf<T>& X, double envelope) {
  using closed_loop::abs_of;
  // x * 0 is +-0 for finite x and NaN for inf and NaN: the sum is 0 exactly when all are finite,
  // in any order (four independent partial sums; one test instead of 17 branches).
  static_assert(kStateSize == 17);
  std::array<T, 4> z;
  for (int j = 0; j < 4; ++j) z[j] = X[j] * 0.0;
  for (int i = 4; i < 16; i += 4)
    for (int j = 0; j < 4; ++j) z[j] = z[j] + X[i + j] * 0.0;
  const T zeros = (z[0] + z[1]) + (z[2] + z[3]) + X[16] * 0.0;
  const MaskOf<T> all_finite = abs_of(zeros) <= 0.0;
  return !all_finite || abs_of(X[kX]) + abs_of(X[kY]) > envelope || abs_of(X[kTH]) > std::numbers::pi;
}

/// Initial closed-loop state of §5 for controller K (scalar; a lane kernel copies it in).
template <ControllerKind K>
State initial(const Scenario& sc, const Model& m) {
  const Signals& r = sc.at(0);
  State X{};
  // §5: start off the reference (by -0.5 in x and y unless the scenario says otherwise), at
  // rest, level. (xd + (-0.5) is xd - 0.5 exactly.)
  X[kX] = r.xd + sc.spec().offset_x;
  X[kY] = r.yd + sc.spec().offset_y;
  const double xb = X[kX] - m.tau * std::sin(X[kTH]);
  const double yb = X[kY] + m.tau * (std::cos(X[kTH]) - 1.0);
  X[kZ1X] = xb;
  X[kZ1Y] = yb;
  if constexpr (K == ControllerKind::ismc) {
    // I(0) such that s(0) = 0: no reaching phase (§10).
    X[kI1] = -((X[kZ2X] - r.xd1) + m.a1 * (xb - r.xd)) / m.ca1_sq;
    X[kI2] = -((X[kZ2Y] - r.yd1) + m.a2 * (yb - r.yd)) / m.ca2_sq;
  }
  // The filter starts at the angle this controller commands at t = 0 in mode 1 (§15).
  State dX;
  StageOut out;
  rhs<K>(m, r, X, 1, dX, &out);
  X[kTHC] = out.th_d;
  return X;
}

/// The §12 metrics, sample by sample, from the closed-loop layer's accumulators: the position
/// error ep (ITAE, RMS and max over the second half, settling time), the inputs (u1, u2)
/// (effort, effort about hover (1, 0), total variation, peak |u2| over the second half), and
/// the fraction of samples in HOB's second control. One per closed loop (a lane kernel keeps
/// one per lane).
template <class T>
class BasicMetricsAccumulator {
 public:
  BasicMetricsAccumulator() : BasicMetricsAccumulator(0, 0.0) {}
  BasicMetricsAccumulator(const Scenario& sc, double settle_band)
      : BasicMetricsAccumulator(sc.second_half_start(), settle_band) {}

  /// A sample at pos, time t: position (x, y), reference position (xd, yd), inputs (u1, u2).
  T add(const closed_loop::SamplePosition<T>& pos, const T& t, const T& x, const T& y, const T& xd, const T& yd,
        const T& u1, const T& u2, const MaskOf<T>& mode2) {
    // sqrt(dx^2 + dy^2), not hypot: IEEE sqrt gives the same bits in scalar code and in lanes,
    // and hypot's guard against overflow is not needed inside the divergence envelope.
    const T dx = x - xd, dy = y - yd;
    const T ep = closed_loop::sqrt_of(dx * dx + dy * dy);
    error_.add(pos, t, ep);
    inputs_.add(pos, {u1, u2});
    n_mode2_ = n_mode2_ + closed_loop::select(mode2, T(1.0), T(0.0));
    return ep;
  }
  /// Sample k at time t of one loop (reference r); returns ep.
  double add(std::size_t k, double t, double x, double y, const Signals& r, double u1, double u2, bool mode2)
    requires std::is_same_v<T, double>
  {
    return add(closed_loop::sample_position(k, error_.window_start()), t, x, y, r.xd, r.yd, u1, u2, mode2);
  }

  Metrics finish(const Scenario& sc, const CostWeights& w, bool failed, double t_fail) const
    requires std::is_same_v<T, double>;

  /// Exact capping (docs/optimizers.md, "Capping"): true when the run's J is already known to
  /// exceed `cap` — the cost of the samples so far, computed as finish() computes J, is above
  /// it. J's terms are sums of non-negative samples, so the running value (in floating point
  /// too: rounding is monotone) never exceeds the final one; below kSoftCost J is that value,
  /// above it J >= kSoftCost > cap, and a later divergence costs >= kFailureBase > kSoftCost.
  bool exceeds(double cap, const CostWeights& w, double dt, double tf) const requires std::is_same_v<T, double> {
    return cap < closed_loop::kSoftCost && running_raw_cost(w, dt, tf) > cap;
  }
  /// The value a capped run reports: a lower bound of its J above the cap (exceeds() held).
  Metrics capped(const CostWeights& w, double dt, double tf) const requires std::is_same_v<T, double> {
    Metrics m;
    m.capped = true;
    m.cost = std::min(running_raw_cost(w, dt, tf), closed_loop::kSoftCost);
    return m;
  }

  /// One lane's accumulator (lanes), and a lane set from one.
  BasicMetricsAccumulator<double> lane(int i) const {
    BasicMetricsAccumulator<double> a;
    a.error_ = error_.lane(i), a.inputs_ = inputs_.lane(i), a.n_mode2_ = closed_loop::lane(n_mode2_, i);
    return a;
  }
  void set_lane(int i, const BasicMetricsAccumulator<double>& a) {
    error_.set_lane(i, a.error_), inputs_.set_lane(i, a.inputs_), closed_loop::set_lane(n_mode2_, i, a.n_mode2_);
  }

 private:
  template <class>
  friend class BasicMetricsAccumulator;
  BasicMetricsAccumulator(std::size_t window_start, double settle_band)
      : error_(window_start, settle_band), inputs_(window_start, {1.0, 0.0}) {}
  /// J before its compression (§12), from the run's ITAE, effort about hover and total
  /// variations: finish() and the capping test compute it with this one expression.
  /// A zero weight drops its term even if the term overflowed (0 * inf would be NaN).
  /// (Evaluated as (w v) / d, the order the golden file pins.)
  static double raw_cost(const CostWeights& w, double tf, double itae, double effort_dev, double tv1, double tv2) {
    auto term = [](double weight, double value, double d) { return weight == 0.0 ? 0.0 : weight * value / d; };
    return term(w.w_e, itae, tf * tf) + term(w.w_u, effort_dev, tf) + term(w.w_tv, tv1 + tv2, tf);
  }
  /// raw_cost of the samples so far (the capping test's running J).
  double running_raw_cost(const CostWeights& w, double dt, double tf) const requires std::is_same_v<T, double> {
    return raw_cost(w, tf, error_.itae_sum() * dt, inputs_.effort_dev_sum() * dt, inputs_.tv_sum(0), inputs_.tv_sum(1));
  }
  closed_loop::BasicErrorAccumulator<T> error_;
  closed_loop::BasicInputAccumulator<T, 2> inputs_;
  T n_mode2_ = 0.0;
};
using MetricsAccumulator = BasicMetricsAccumulator<double>;

template <class T>
inline Metrics BasicMetricsAccumulator<T>::finish(const Scenario& sc, const CostWeights& w, bool failed, double t_fail) const
  requires std::is_same_v<T, double>
{
  const double dt = sc.dt(), tf = sc.horizon();
  const closed_loop::ErrorMetrics e = error_.finish(dt, failed);
  const closed_loop::InputMetrics<2> u = inputs_.finish(dt);
  Metrics m;
  m.failed = failed;
  m.t_fail = failed ? t_fail : 0.0;
  m.samples = e.samples;
  m.rms_error = e.rms_window;
  m.max_error = e.max_window;
  m.max_u2_half = u.peak_window[1];
  m.settling_time = e.settling_time;
  m.itae = e.itae;
  m.effort = u.effort;
  m.effort_dev = u.effort_dev;
  m.tv_u1 = u.tv[0], m.tv_u2 = u.tv[1], m.tv_u1_half = u.tv_window[0], m.tv_u2_half = u.tv_window[1];
  m.mode2_fraction = e.samples ? n_mode2_ / static_cast<double>(e.samples) : 0.0;
  m.cost = failed ? failure_cost(t_fail, tf) : compress_cost(raw_cost(w, tf, m.itae, m.effort_dev, m.tv_u1, m.tv_u2));
  return m;
}

/// The metrics of a point that is not simulated: structurally infeasible (penalty > 0) or
/// with a non-finite gain.
Metrics infeasible_metrics(double penalty);

// The pieces of one run around the time loop (the lane kernel, kernel.cpp, at every width).

/// The controller switch: f.template operator()<K>() for the setup's controller K.
template <class F>
decltype(auto) with_controller(ControllerKind kind, F&& f) {
  switch (kind) {
    case ControllerKind::hob: return f.template operator()<ControllerKind::hob>();
    case ControllerKind::smc: return f.template operator()<ControllerKind::smc>();
    case ControllerKind::ismc: return f.template operator()<ControllerKind::ismc>();
  }
  throw std::logic_error("pvtol: an unknown controller kind");
}

/// The penalty check before a run: the metrics of a structurally infeasible gain set (§12, not
/// simulated: worse than any diverged run, §15), or nothing for a gain set to simulate.
inline std::optional<Metrics> structurally_infeasible(const Gains& g) {
  const double penalty = structural_penalty(g);
  if (penalty > 0.0) return infeasible_metrics(penalty);
  return std::nullopt;
}

/// The least-squares residuals of a run (simulate_residuals): three per sample k,
/// sqrt(w_e dt) / TF sqrt(t_k) e_p, sqrt(w_u dt / TF) (u1 - 1) and sqrt(w_u dt / TF) u2.
struct ResidualScale {
  double c_e = 0.0, c_u = 0.0;
  static ResidualScale of(const Scenario& sc, const CostWeights& w) {
    const double dt = sc.dt(), tf = sc.horizon();
    return {std::sqrt(w.w_e * dt) / tf, std::sqrt(w.w_u * dt / tf)};
  }
  void write(std::span<double> r, std::size_t k, double t, double ep, double u1, double u2) const {
    r[3 * k] = c_e * std::sqrt(t) * ep;
    r[3 * k + 1] = c_u * (u1 - 1.0);
    r[3 * k + 2] = c_u * u2;
  }
};

/// The final sample at t_N: the control evaluated once more, for the last sample's metrics and
/// log only (§15). Returns the accumulator's tracking error of the sample; `out` gets the control.
template <ControllerKind K>
double final_sample(const Model& m, const Scenario& sc, const State& X, bool mode2, MetricsAccumulator& acc, StageOut& out) {
  const std::size_t n = sc.steps();
  State dX;
  rhs<K>(m, sc.at(n), X, mode2 ? 2 : 1, dX, &out);
  return acc.add(n, sc.time(n), X[kX], X[kY], sc.at(n), out.u1, out.u2, mode2);
}

}  // namespace gaintune::pvtol::detail
