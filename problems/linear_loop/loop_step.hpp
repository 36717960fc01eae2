#pragma once
// One time step of the sampled loop (SampledLoop, docs/lti.md "Simulation"), written once for
// one loop (T = double) and for SIMD lanes (T = Lanes<W>, problems/closed_loop/lanes.hpp): the
// scalar responses and the lane kernel (loop_batch.cpp) run these functions, so a response has
// the same bits on every path. Internal to the problems library.
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "problems/closed_loop/lanes.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/linear_loop/loop.hpp"

namespace gaintune::linear_loop {

using closed_loop::MaskOf;

inline constexpr std::size_t kMaxStates = SampledLoop::kMaxStates;

/// The control law's form, the same for every response of a batch.
enum class Law { pid, general, feedback };
struct LoopShape {
  Law law = Law::pid;
  bool limited = false;
  std::size_t controller_states = 0;  // general: the controller's states (at most 2)
  std::size_t state_gains = 0;        // feedback: the entries of K
  bool operator==(const LoopShape&) const = default;
};
inline LoopShape shape_of(const Controller& c) {
  return {c.state_feedback() ? Law::feedback : c.general() ? Law::general : Law::pid, c.limited(), c.general() ? c.sampled.states : 0,
          c.state_gain.size()};
}

/// A controller's numbers as the time loop uses them, one lane per response.
template <class T>
struct LoopGains {
  T kp = 0.0, ki = 0.0, b = 0.0, cw = 0.0, ad = 0.0, bd = 0.0, kr = 0.0, tt = 0.0, u_max = 0.0, rate_max = 0.0, zd = 0.0;
  std::array<T, kMaxStates> K{};
  std::array<T, 4> zphi{};
  std::array<T, 2> zgamma{}, zc{};
};
/// Lane `lane` of g from c with step h: D(k) = ad D(k-1) - bd (y(k) - y(k-1)), ad = Tf / (Tf + h),
/// bd = kd / (Tf + h) (Åström & Hägglund's backward difference).
template <class T>
void set_gains(LoopGains<T>& g, int lane, const Controller& c, double h) {
  using closed_loop::set_lane;
  const double tf = c.filter_time();
  set_lane(g.kp, lane, c.kp), set_lane(g.ki, lane, c.ki), set_lane(g.b, lane, c.b), set_lane(g.cw, lane, c.c);
  set_lane(g.ad, lane, c.kd > 0.0 ? (std::isfinite(tf) ? tf / (tf + h) : 1.0) : 0.0);
  set_lane(g.bd, lane, c.kd > 0.0 && std::isfinite(tf) ? c.kd / (tf + h) : 0.0);
  set_lane(g.kr, lane, c.kr), set_lane(g.tt, lane, c.tt), set_lane(g.u_max, lane, c.u_max), set_lane(g.rate_max, lane, c.rate_max);
  set_lane(g.zd, lane, c.sampled.d);
  for (std::size_t i = 0; i < kMaxStates; ++i) set_lane(g.K[i], lane, i < c.state_gain.size() ? c.state_gain[i] : 0.0);
  for (std::size_t i = 0; i < 4; ++i) set_lane(g.zphi[i], lane, c.sampled.phi[i]);
  for (std::size_t i = 0; i < 2; ++i) set_lane(g.zgamma[i], lane, c.sampled.gamma[i]), set_lane(g.zc[i], lane, c.sampled.c[i]);
}

/// A response's state: the plant's and the controller's.
template <class T>
struct LoopState {
  std::array<T, kMaxStates> x{}, xn{};
  T integral = 0.0, deriv = 0.0, y_prev = 0.0, u_prev = 0.0;
  std::array<T, 2> xc{};  // a general controller's state
};


/// y(k) from the state and the input delay samples ago.
template <class T, std::size_t N>
[[gnu::always_inline]] inline T plant_output(const SampledPlant& p, const LoopState<T>& s, const T& v_old) {
  T y = p.d * v_old;
  for (std::size_t i = 0; i < N; ++i) y = y + p.c[i] * s.x[i];
  return y;
}

/// x(k+1) from x(k) and the input v_now entering the plant now.
template <class T, std::size_t N>
[[gnu::always_inline]] inline void plant_advance(const SampledPlant& p, LoopState<T>& s, const T& v_now) {
  for (std::size_t i = 0; i < N; ++i) {
    T sum = p.gamma[i] * v_now;
    for (std::size_t j = 0; j < N; ++j) sum = sum + p.phi[i * kMaxStates + j] * s.x[j];
    s.xn[i] = sum;
  }
  for (std::size_t i = 0; i < N; ++i) s.x[i] = s.xn[i];  // the N states only
}

/// The control u(k) for set-point r, output y and error e = r - y (`first`: k = 0), the
/// actuator's limits applied; updates the controller's state.
template <class T, std::size_t N>
[[gnu::always_inline]] inline T control(const LoopShape& shape, const LoopGains<T>& g, LoopState<T>& s, const T& r, const T& y, const T& e,
                 const MaskOf<T>& first, double h) {
  using closed_loop::clamp_of;
  using closed_loop::select;
  T u;
  // Back-calculation: I += ki h e + (h / tt) (u - v), v the unlimited output (tt = 0: none).
  auto integrate = [&](const T& lim, const T& v) {
    s.integral = s.integral + (g.ki * h * e + select(g.tt > 0.0, h / g.tt * (lim - v), T(0.0)));
  };
  if (shape.law == Law::feedback) {  // u = kr r - K x + I, I += ki h e
    u = g.kr * r + s.integral;
    for (std::size_t i = 0; i < N && i < shape.state_gains; ++i) u = u - g.K[i] * s.x[i];
    if (shape.limited) {
      const T v = u;
      u = clamp_of(clamp_of(u, s.u_prev - g.rate_max * h, s.u_prev + g.rate_max * h), -g.u_max, g.u_max);
      integrate(u, v);
      s.u_prev = u;
    } else {
      s.integral = s.integral + g.ki * h * e;
    }
  } else if (shape.law == Law::general) {  // u = C(s) e: its sampled state space, e held over the step
    u = g.zd * e;
    for (std::size_t i = 0; i < shape.controller_states; ++i) u = u + g.zc[i] * s.xc[i];
    std::array<T, 2> next{};
    for (std::size_t i = 0; i < shape.controller_states; ++i) {
      next[i] = g.zgamma[i] * e;
      for (std::size_t j = 0; j < shape.controller_states; ++j) next[i] = next[i] + g.zphi[i * 2 + j] * s.xc[j];
    }
    s.xc = next;
    if (shape.limited) {  // the actuator (no integrator to correct)
      u = clamp_of(clamp_of(u, s.u_prev - g.rate_max * h, s.u_prev + g.rate_max * h), -g.u_max, g.u_max);
      s.u_prev = u;
    }
  } else {  // the PID form; c r - y steps from 0 at t = 0: the derivative's kick when c != 0
    if constexpr (std::is_same_v<T, double>) {  // one loop: a predicted branch keeps the select off the step's critical path
      if (!first) s.deriv = g.ad * s.deriv - g.bd * (y - s.y_prev);
      else if (g.cw != 0.0) s.deriv = g.bd * (g.cw * r - y);
    } else {
      s.deriv = select(first, select(g.cw < 0.0 || g.cw > 0.0, g.bd * (g.cw * r - y), s.deriv), g.ad * s.deriv - g.bd * (y - s.y_prev));
    }
    u = g.kp * (g.b * r - y) + s.integral + s.deriv;
    if (shape.limited) {  // the actuator: rate limit, saturation, and the back-calculation of I
      const T v = u;
      u = clamp_of(u, s.u_prev - g.rate_max * h, s.u_prev + g.rate_max * h);
      u = clamp_of(u, -g.u_max, g.u_max);
      integrate(u, v);
      s.u_prev = u;
    } else {
      s.integral = s.integral + g.ki * h * e;
    }
  }
  s.y_prev = y;
  return u;
}

/// y(k) of a plant with direct feedthrough and no delay: y = y0 + D u(k) with y0 = C x + D d (the
/// load) and u(k) the law's output, which depends on y(k): an algebraic loop. The law is affine
/// in y before the actuator, u = a + b y, so y = (y0 + D a) / (1 - D b) (1 - D b > 0 for a loop
/// the frequency analysis found well posed); when the actuator clamps that u, u is the bound and
/// y = y0 + D u (the unique fixed point: u(y) - u is decreasing in u). control() then computes u
/// from this y.
template <class T, std::size_t N>
inline T feedthrough_output(const LoopShape& shape, const LoopGains<T>& g, const LoopState<T>& s, double d, const T& r, const T& y0,
                            const MaskOf<T>& first, double h) {
  using closed_loop::clamp_of;
  using closed_loop::select;
  T a, b;
  if (shape.law == Law::feedback) {
    a = g.kr * r + s.integral;
    for (std::size_t i = 0; i < N && i < shape.state_gains; ++i) a = a - g.K[i] * s.x[i];
    b = 0.0;
  } else if (shape.law == Law::general) {
    a = g.zd * r;
    for (std::size_t i = 0; i < shape.controller_states; ++i) a = a + g.zc[i] * s.xc[i];
    b = -g.zd;
  } else {  // the derivative's part at y = 0 and its slope (control(): the kick at k = 0, then the filter)
    const auto kick = g.cw < 0.0 || g.cw > 0.0;
    const T d0 = select(first, select(kick, g.bd * g.cw * r, s.deriv), g.ad * s.deriv + g.bd * s.y_prev);
    const T db = select(first, select(kick, g.bd, T(0.0)), g.bd);
    a = g.kp * g.b * r + s.integral + d0;
    b = -(g.kp + db);
  }
  const T y = (y0 + d * a) / (1.0 - d * b);
  if (!shape.limited) return y;
  const T u = a + b * y;
  const T lim = clamp_of(clamp_of(u, s.u_prev - g.rate_max * h, s.u_prev + g.rate_max * h), -g.u_max, g.u_max);
  return select(lim < u || lim > u, y0 + d * lim, y);
}

/// The metrics of one response as it runs.
template <class T>
struct LoopAccumulators {
  closed_loop::BasicErrorAccumulator<T> err;     // of e = r - y
  closed_loop::BasicInputAccumulator<T, 1> inp;  // of u
  closed_loop::BasicStepAccumulator<T> step;     // of y toward the target
};
/// A fresh set for a response toward `target` (a load response: 1, unused).
inline LoopAccumulators<double> fresh_accumulators(std::size_t window_start, double r, double target, double band) {
  return {closed_loop::ErrorAccumulator(window_start, 0.02), closed_loop::InputAccumulator<1>(window_start, {0.0}),
          closed_loop::StepAccumulator(r == 0.0 ? 1.0 : target, band)};
}

/// One controller channel at run time — its law and actuator (shape, gains, state) — as the
/// loops around other plants step it: the FMU's loop (with the channel's metrics) and each
/// channel of the 2 x 2 loop (its law only: the actuator acts on the input vector there). The
/// same functions as the sampled loop's responses and lanes, so a law has the same bits in
/// every loop.
struct Channel {
  Channel() = default;
  Channel(const Controller& c, double h) : shape(shape_of(c)) { set_gains(gains, 0, c, h); }
  /// u(k) for set-point r, output y and error e (`first`: k = 0); the state advances. A law on
  /// the output (PID, general): no plant state is read.
  double step(double r, double y, double e, bool first, double h) { return control<double, 1>(shape, gains, state, r, y, e, first, h); }
  LoopShape shape;
  LoopGains<double> gains;
  LoopState<double> state;
};

}  // namespace gaintune::linear_loop
