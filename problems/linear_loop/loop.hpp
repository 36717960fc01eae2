#pragma once
// The linear-loop layer (docs/lti.md, docs/pid.md), shared by the pid:, lti: and fmu: problems:
// the controller blocks (parallel PID with a derivative filter and set-point weighting, the
// actuator's limits, the channel's law and state: LoopShape, LoopGains, LoopState, control),
// the frequency response and robustness analysis (Ms, closed-loop stability by the Nyquist
// criterion), and the sampled closed-loop simulation (SampledLoop, its lanes in loop_batch.cpp).
// plant.hpp holds the plant families of the Åström–Hägglund batch, rules.hpp the tuning rules,
// loop_metrics.hpp the loop metrics; loop_step.hpp the per-sample steps every loop runs.
#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/problem.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/closed_loop/simd.hpp"
#include "problems/closed_loop/series.hpp"
#include "problems/closed_loop/time_grid.hpp"
#include "problems/linear_loop/plant.hpp"

namespace gaintune::linear_loop {

/// u = kp (b r - y) + ki/s (r - y) - kd s / (1 + s Tf) y, Tf = Td / N with Td = kd / kp
/// (derivative on the measurement, c = 0). kp = 0 leaves no derivative action (Tf -> inf).
struct Controller {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double N = 10.0;  // derivative filter
  double b = 1.0;   // set-point weight of the proportional part
  double c = 0.0;   // set-point weight of the derivative part: D acts on c r - y (0: on the measurement)
  /// The actuator, in the sampled loop only (the frequency analysis is of the linear loop):
  /// |u| <= u_max, |u(k) - u(k-1)| <= rate_max h (from u = 0 at rest), and back-calculation
  /// anti-windup I += (h / tt) (u - v) with v the controller's unlimited output (tt = 0: none).
  double u_max = HUGE_VAL, rate_max = HUGE_VAL, tt = 0.0;
  bool limited() const { return u_max < HUGE_VAL || rate_max < HUGE_VAL; }
  double filter_time() const;  // Tf (0 without derivative action, +inf for kp = 0)
  /// C(j w) of the feedback path (b does not enter the loop).
  std::complex<double> response(double w) const;

  /// A one-degree-of-freedom controller u = C(s) (r - y) given as a proper transfer function
  /// num / den (highest power first; docs/lti.md: leadlag, tf2) instead of the PID form; its
  /// state space sampled by a zero-order hold of e (set by set_transfer_function).
  std::vector<double> num = {}, den = {};
  struct Sampled {
    std::array<double, 4> phi{}, gamma{}, c{};  // at most 2 states: phi row-major 2 x 2
    double d = 0.0;
    std::size_t states = 0;
  } sampled = {};
  bool general() const { return !den.empty(); }
  /// State feedback (docs/lti.md, sf): u = kr r - K x (+ ki int(r - y)), x the sampled plant's
  /// own state; the frequency analysis of such a loop is the caller's (broken at the input).
  std::vector<double> state_gain = {};
  double kr = 0.0;
  bool state_feedback() const { return !state_gain.empty(); }
  /// num / den checked (proper, den's leading coefficient non-zero, at most second order) and
  /// sampled with step h.
  void set_transfer_function(std::vector<double> n, std::vector<double> d, double h);
  /// Integrators of C (poles at 0), the gain of s^m C at 0, |C(inf)|, and C = 0.
  int integrators() const;
  double low_frequency_gain() const;
  double high_frequency_gain() const;
  /// C(inf) with its sign (kp + kd / Tf for the PID form; num[0] / den[0] of a biproper block).
  double high_frequency_value() const;
  bool is_zero() const;
};

/// Ms and stability of the continuous loop L = P C.
struct Robustness {
  double ms = 0.0;      // sup_w |1 / (1 + L(jw))|, the limit at w -> inf included
  double w_peak = 0.0;  // where (+inf when the limit is the supremum)
  int rhp_poles = 0;    // closed-loop poles in the right half plane (Nyquist: encirclements of -1)
  bool resolved = true; // false if |L| is still >= 0.5 at the top of the grid (treated as unstable)
  double crossing = 0.0; // leftmost crossing of the negative real axis by L (0 if none): an
                         // unstable loop encircles -1, so crossing < -1, and 1/|crossing| is the
                         // gain factor that would make the loop marginally stable there
  bool stable() const { return resolved && rhp_poles == 0; }
};

/// The root of g in [wa, wb] (g(wa), g(wb) of opposite signs) by bisection on log w: a
/// crossover frequency of a loop (docs/lti.md).
template <class G>
double bisect_log(G&& g, double wa, double wb) {
  double la = std::log(wa), lb = std::log(wb);
  const bool neg_a = g(wa) < 0.0;
  for (int i = 0; i < 100 && lb - la > 1e-15 * std::max(1.0, std::abs(la)); ++i) {
    const double lm = 0.5 * (la + lb);
    ((g(std::exp(lm)) < 0.0) == neg_a ? la : lb) = lm;
  }
  return std::exp(0.5 * (la + lb));
}

/// The largest value of g on [wa, wb] by Brent's method on log w (a peak of |S|, |T|, |C S| or a
/// singular value between the grid points around it): (its value, where).
template <class G>
std::pair<double, double> max_on_log(G&& g, double wa, double wb) {
  std::uintmax_t iters = 60;
  const auto [lw, v] = boost::math::tools::brent_find_minima([&](double x) { return -g(std::exp(x)); }, std::log(wa), std::log(wb), 40, iters);
  return {-v, std::exp(lw)};
}

/// The loop's margins and peaks (docs/lti.md), from the same refined curve as Robustness.
/// Without a crossover the margin is infinite (pm, dm, gm: +inf; wc, w_gm: 0); bandwidth is
/// +inf when |T| stays above |T(0)| / sqrt 2 on the grid.
struct Margins {
  double mt = 0.0, w_mt = 0.0;  // max_w |T(jw)|, T = L / (1 + L)
  double cs_peak = 0.0;         // max_w |C S| (noise to the control input)
  double gm = 0.0, w_gm = 0.0;  // gain margin (a ratio) at the phase crossover it is read at
  double pm = 0.0, wc = 0.0;    // phase margin (degrees) at the gain crossover wc
  double dm = 0.0;              // delay margin pm / wc (seconds), the least over the crossovers
  double bandwidth = 0.0;       // first w with |T| < |T(0)| / sqrt 2
};

/// The frequency grid of a plant, P(j w) precomputed on it: log-spaced w_lo..w_hi. analyse()
/// refines the grid where the Nyquist curve turns fast (intervals whose arg(1 + L) or, near the
/// critical point, arg L change by more than pi/8 are bisected, up to 2^12 times), counts the
/// encirclements on the refined curve, and refines the peak of |S| with Brent's method.
/// Allocation-free.
class FrequencyAnalysis {
 public:
  FrequencyAnalysis(const Plant& plant, double w_lo, double w_hi, std::size_t points);
  /// Any plant by its frequency response, with its integrators (poles at 0 less zeros at 0),
  /// the sign of its static gain (of s^m P(s) at 0) and its open-loop unstable poles: the
  /// Nyquist count is Z = P + m/2 - (change of arg(1 + L) from 0+ to inf) / pi, m the loop's
  /// integrators (the plant's and the controller's).
  /// `feedthrough` is P(inf) (a biproper plant's; 0 when strictly proper): the curve ends at
  /// L(inf) = P(inf) C(inf) instead of 0, the peaks' suprema include their limits there, and a
  /// loop with 1 + L(inf) <= 0 is not well posed (unresolved: treated as unstable).
  FrequencyAnalysis(std::function<std::complex<double>(double)> plant, double w_lo, double w_hi, std::size_t points,
                    int integrators, double static_gain, int unstable_poles, double feedthrough = 0.0);
  /// Ms and stability; with `margins`, also the margins and peaks, from the same curve.
  Robustness analyse(const Controller& c, Margins* margins = nullptr) const;
  /// The refined curve: (w, L(jw)) in order (for the report's Nyquist plot).
  std::vector<std::pair<double, std::complex<double>>> curve(const Controller& c) const;
  std::size_t points() const { return w_.size(); }

 private:
  template <class Emit>
  void walk(const Controller& c, Emit&& emit) const;
  std::function<std::complex<double>(double)> plant_;
  int integrators_ = 0, unstable_ = 0;
  double static_gain_ = 1.0, feedthrough_ = 0.0;
  std::vector<double> w_;
  std::vector<std::complex<double>> p_;
};

/// The sampled plant: x(k+1) = Phi x(k) + Gamma v(k - delay), y = C x + D v(k - delay).
struct SampledPlant {
  static constexpr std::size_t kMaxStates = 8;
  std::size_t n = 0, delay = 0;
  std::array<double, kMaxStates * kMaxStates> phi{};
  std::array<double, kMaxStates> gamma{}, c{};
  double d = 0.0;
};

/// The sampled loop: exact ZOH plant with the delay as a sample shift, the controller
/// discretised as in Åström & Hägglund (forward integral, backward-difference filter).
class SampledLoop {
 public:
  static constexpr std::size_t kMaxStates = SampledPlant::kMaxStates;
  static constexpr std::size_t kMaxDelaySteps = 8192;
  SampledLoop(const Plant& plant, const closed_loop::TimeGrid& grid);
  /// Any discretised plant (at most kMaxStates states, kMaxDelaySteps of delay; with direct
  /// feedthrough and no delay, each step solves the algebraic loop). `what` names the problem in errors.
  SampledLoop(const DiscretePlant& plant, const closed_loop::TimeGrid& grid, const std::string& what);

  struct Result {
    closed_loop::ErrorMetrics error;   // of e = r - y
    closed_loop::InputMetrics<1> input;
    closed_loop::StepMetrics step;     // set-point responses only
    bool diverged = false;
    double t_fail = 0.0;
  };
  /// Response to a unit step load disturbance at the process input (r = 0) or to a unit
  /// set-point step (no load). Allocation-free without a recorder (channels t, r, d, y, u).
  Result load(const Controller& c, closed_loop::SeriesRecorder* rec = nullptr) const { return run(c, 0.0, 1.0, rec); }
  /// The step metrics are relative to `target`, the response's final value (1 with integral
  /// action; T(0) without), settled within `band` of it.
  Result setpoint(const Controller& c, closed_loop::SeriesRecorder* rec = nullptr, double target = 1.0, double band = 0.02) const {
    return run(c, 1.0, 0.0, rec, target, band);
  }
  /// Both responses in one time loop (the same results as setpoint() and load(); about twice
  /// the speed of the two: the two chains overlap).
  std::pair<Result, Result> setpoint_and_load(const Controller& c, closed_loop::SeriesRecorder* sp_rec, closed_loop::SeriesRecorder* load_rec,
                                              double target = 1.0, double band = 0.02) const;
  static std::vector<std::string> channels() { return {"t", "r", "d", "y", "u", "e"}; }
  std::size_t delay_steps() const { return p_.delay; }

  /// One response of a batch: a controller (all of a batch's with the same form: law, actuator
  /// limits), set-point and load steps, and the target of the step metrics.
  struct Job {
    const Controller* controller;
    double r = 1.0, dist = 0.0, target = 1.0;
  };
  /// The responses of `jobs` in SIMD lanes on `path` (scalar: one at a time), one group per
  /// thread of `control` (its deadline: jobs not started get done = 0): out[i] has the bits of
  /// setpoint() / load() for job i. Recorders are the scalar functions' only.
  void run_batch(std::span<const Job> jobs, std::span<Result> out, std::span<unsigned char> done, const BatchControl& control,
                 closed_loop::SimdPath path, double band = 0.02) const;

 private:
  Result run(const Controller& c, double r, double d, closed_loop::SeriesRecorder* rec, double target = 1.0, double band = 0.02) const;
  struct Input {
    double r, dist, target;
    closed_loop::SeriesRecorder* rec;
  };
  template <std::size_t M>
  void dispatch(const Controller& c, const std::array<Input, M>& in, std::array<Result, M>& out, double band) const;
  template <std::size_t N, std::size_t M>
  void run_states(const Controller& c, const std::array<Input, M>& in, std::array<Result, M>& out, double band) const;
  void set_plant(const DiscretePlant& d, const std::string& what);
  const closed_loop::TimeGrid* grid_;
  SampledPlant p_;
};

}  // namespace gaintune::linear_loop
