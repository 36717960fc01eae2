#pragma once
// Metric accumulators of a closed-loop run, sample by sample on the time grid (plain sums, in
// sample order, so a given run gives the same bits everywhere). Every closed-loop problem
// composes its metrics from these.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "lanes.hpp"

namespace gaintune::closed_loop {

/// Error metrics of a magnitude e >= 0 (e.g. |position error|, |y - r|).
struct ErrorMetrics {
  double iae = 0.0, ise = 0.0, itae = 0.0;  // sum e dt, sum e^2 dt, sum t e dt
  double max = 0.0;                           // whole run
  double rms_window = 0.0, max_window = 0.0;  // over the window (e.g. the second half); inf if empty
  double settling_time = 0.0;                 // last t with e > band; +inf on failure
  std::size_t samples = 0;
};

/// Where a sample lies on the time grid, as the accumulators need it: has_prev (k > 0: an input
/// pair (k-1, k) exists), in_window (k >= window start), pair_in_window (k - 1 >= window start,
/// k > 0). One bool each for one loop; a lane mask each for lanes (lanes.hpp).
template <class T>
struct SamplePosition {
  MaskOf<T> has_prev, in_window, pair_in_window;
};
inline SamplePosition<double> sample_position(std::size_t k, std::size_t window_start) {
  return {k > 0, k >= window_start, k > 0 && k - 1 >= window_start};
}

/// The accumulators are written once for T = double (one loop) and T = Lanes<W> (W loops in
/// lockstep, each lane its own run): the lanes' sums are the scalar sums lane by lane, so a
/// lane's metrics have the bits of the one-loop run. A sample outside the window adds +0.0 to
/// the window's sums, which leaves them unchanged (they are +0.0 or positive). Counts are held
/// as doubles (exact below 2^53). lane(i) / set_lane(i, a) move one lane's state in and out.
template <class T>
class BasicErrorAccumulator {
 public:
  /// window_start: first sample index of the window; band: the settling band.
  BasicErrorAccumulator(std::size_t window_start, double band) : window_(window_start), band_(band) {}
  /// Sample k (at pos) at time t with error e.
  void add(const SamplePosition<T>& pos, const T& t, const T& e) {
    const T e2 = e * e;
    iae_ = iae_ + e;
    ise_ = ise_ + e2;
    itae_ = itae_ + t * e;
    max_ = max_of(max_, e);
    window_sq_ = window_sq_ + select(pos.in_window, e2, T(0.0));
    window_max_ = select(pos.in_window, max_of(window_max_, e), window_max_);
    window_n_ = window_n_ + select(pos.in_window, T(1.0), T(0.0));
    last_out_ = select(e > band_, t, last_out_);
    n_ = n_ + 1.0;
  }
  void add(std::size_t k, double t, double e) requires std::is_same_v<T, double> {
    add(sample_position(k, window_), t, e);
  }
  std::size_t window_start() const { return window_; }
  /// The running sum of t e so far (finish's itae before the factor dt).
  const T& itae_sum() const { return itae_; }
  ErrorMetrics finish(double dt, bool failed) const requires std::is_same_v<T, double> {
    constexpr double inf = std::numeric_limits<double>::infinity();
    ErrorMetrics m;
    m.iae = iae_ * dt, m.ise = ise_ * dt, m.itae = itae_ * dt;
    m.max = max_;
    m.rms_window = window_n_ > 0.0 ? std::sqrt(window_sq_ / window_n_) : inf;
    m.max_window = window_n_ > 0.0 ? window_max_ : inf;
    m.settling_time = failed ? inf : last_out_;
    m.samples = static_cast<std::size_t>(n_);
    return m;
  }
  BasicErrorAccumulator<double> lane(int i) const {
    BasicErrorAccumulator<double> a(window_, band_);
    zip(a, *this, [i](double& x, const T& v) { x = closed_loop::lane(v, i); });
    return a;
  }
  void set_lane(int i, const BasicErrorAccumulator<double>& a) {
    zip(*this, a, [i](T& x, double v) { closed_loop::set_lane(x, i, v); });
  }

 private:
  template <class>
  friend class BasicErrorAccumulator;
  template <class A, class B, class F>
  static void zip(A& a, B& b, F&& f) {
    f(a.iae_, b.iae_), f(a.ise_, b.ise_), f(a.itae_, b.itae_), f(a.max_, b.max_), f(a.window_sq_, b.window_sq_);
    f(a.window_max_, b.window_max_), f(a.last_out_, b.last_out_), f(a.n_, b.n_), f(a.window_n_, b.window_n_);
  }
  std::size_t window_;
  double band_;
  T iae_ = 0.0, ise_ = 0.0, itae_ = 0.0, max_ = 0.0, window_sq_ = 0.0, window_max_ = 0.0, last_out_ = 0.0;
  T n_ = 0.0, window_n_ = 0.0;
};
using ErrorAccumulator = BasicErrorAccumulator<double>;

/// Input metrics of N control inputs: effort, effort about an operating point, total
/// variation and peaks, over the run and over the window.
template <std::size_t N>
struct InputMetrics {
  double effort = 0.0;      // sum_k sum_i u_i^2 dt
  double effort_dev = 0.0;  // sum_k sum_i (u_i - u0_i)^2 dt
  std::array<double, N> tv{}, tv_window{};      // sum |u_i(k) - u_i(k-1)|; a pair is in the window when its first sample is
  std::array<double, N> peak{}, peak_window{};  // max |u_i|; peak_window inf if the window is empty
};

template <class T, std::size_t N>
class BasicInputAccumulator {
 public:
  /// u0: the operating point of effort_dev (e.g. hover thrust).
  BasicInputAccumulator(std::size_t window_start, std::array<double, N> u0) : window_(window_start), u0_(u0) {}
  void add(const SamplePosition<T>& pos, const std::array<T, N>& u) {
    T s = u[0] * u[0], sd = (u[0] - u0_[0]) * (u[0] - u0_[0]);
    for (std::size_t i = 1; i < N; ++i) {
      s = s + u[i] * u[i];
      sd = sd + (u[i] - u0_[i]) * (u[i] - u0_[i]);
    }
    effort_ = effort_ + s;
    effort_dev_ = effort_dev_ + sd;
    for (std::size_t i = 0; i < N; ++i) {
      const T d = abs_of(u[i] - prev_[i]);
      tv_[i] = tv_[i] + select(pos.has_prev, d, T(0.0));
      tv_window_[i] = tv_window_[i] + select(pos.pair_in_window, d, T(0.0));
      prev_[i] = u[i];
      const T a = abs_of(u[i]);
      peak_[i] = max_of(peak_[i], a);
      peak_window_[i] = select(pos.in_window, max_of(peak_window_[i], a), peak_window_[i]);
    }
    window_n_ = window_n_ + select(pos.in_window, T(1.0), T(0.0));
  }
  void add(std::size_t k, const std::array<double, N>& u) requires std::is_same_v<T, double> {
    add(sample_position(k, window_), u);
  }
  /// The running sums so far (finish's effort_dev before the factor dt, and tv).
  const T& effort_dev_sum() const { return effort_dev_; }
  const T& tv_sum(std::size_t i) const { return tv_[i]; }
  InputMetrics<N> finish(double dt) const requires std::is_same_v<T, double> {
    InputMetrics<N> m;
    m.effort = effort_ * dt;
    m.effort_dev = effort_dev_ * dt;
    m.tv = tv_, m.tv_window = tv_window_, m.peak = peak_;
    for (std::size_t i = 0; i < N; ++i)
      m.peak_window[i] = window_n_ > 0.0 ? peak_window_[i] : std::numeric_limits<double>::infinity();
    return m;
  }
  BasicInputAccumulator<double, N> lane(int i) const {
    BasicInputAccumulator<double, N> a(window_, u0_);
    zip(a, *this, [i](double& x, const T& v) { x = closed_loop::lane(v, i); });
    return a;
  }
  void set_lane(int i, const BasicInputAccumulator<double, N>& a) {
    zip(*this, a, [i](T& x, double v) { closed_loop::set_lane(x, i, v); });
  }

 private:
  template <class, std::size_t>
  friend class BasicInputAccumulator;
  template <class A, class B, class F>
  static void zip(A& a, B& b, F&& f) {
    f(a.effort_, b.effort_), f(a.effort_dev_, b.effort_dev_), f(a.window_n_, b.window_n_);
    for (std::size_t i = 0; i < N; ++i) {
      f(a.tv_[i], b.tv_[i]), f(a.tv_window_[i], b.tv_window_[i]), f(a.peak_[i], b.peak_[i]);
      f(a.peak_window_[i], b.peak_window_[i]), f(a.prev_[i], b.prev_[i]);
    }
  }
  std::size_t window_;
  std::array<double, N> u0_;
  T effort_ = 0.0, effort_dev_ = 0.0;
  std::array<T, N> tv_{}, tv_window_{}, peak_{}, peak_window_{}, prev_{};  // value-initialised: zeros
  T window_n_ = 0.0;
};
template <std::size_t N>
using InputAccumulator = BasicInputAccumulator<double, N>;

/// Step-response metrics of y toward a constant target r != 0 (set-point responses).
struct StepMetrics {
  double overshoot = 0.0;      // max(y - r, 0) / |r|, as a fraction
  double rise_time = 0.0;      // from 10 % to 90 % of r; +inf if never reached
  double settling_time = 0.0;  // last t with |y - r| > band |r|
  double iae = 0.0;            // sum |y - r| dt
};

/// Written once for one loop and for lanes, as the accumulators above (target and band per
/// lane: lane(i) / set_lane(i, a) move a lane's state).
template <class T>
class BasicStepAccumulator {
 public:
  BasicStepAccumulator(const T& target, double band = 0.02) : r_(target), band_(band) {}
  void add(const T& t, const T& y) {
    const T e = abs_of(y - r_);
    iae_ = iae_ + e;
    peak_ = max_of(peak_, (y - r_) / abs_of(r_));
    if constexpr (std::is_same_v<T, double>) {  // one loop: branches (rarely taken), the same values
      if (t10_ < 0 && y / r_ >= 0.1) t10_ = t;
      if (t90_ < 0 && y / r_ >= 0.9) t90_ = t;
      if (e > band_ * std::abs(r_)) last_out_ = t;
    } else {
      t10_ = select(t10_ < 0.0 && y / r_ >= 0.1, t, t10_);
      t90_ = select(t90_ < 0.0 && y / r_ >= 0.9, t, t90_);
      last_out_ = select(e > band_ * abs_of(r_), t, last_out_);
    }
  }
  StepMetrics finish(double dt, bool failed) const requires std::is_same_v<T, double> {
    constexpr double inf = std::numeric_limits<double>::infinity();
    StepMetrics m;
    m.overshoot = std::max(0.0, peak_);
    m.rise_time = t10_ >= 0 && t90_ >= 0 ? t90_ - t10_ : inf;
    m.settling_time = failed ? inf : last_out_;
    m.iae = iae_ * dt;
    return m;
  }
  BasicStepAccumulator<double> lane(int i) const {
    BasicStepAccumulator<double> a(closed_loop::lane(r_, i), band_);
    zip(a, *this, [i](double& x, const T& v) { x = closed_loop::lane(v, i); });
    return a;
  }
  void set_lane(int i, const BasicStepAccumulator<double>& a) {
    closed_loop::set_lane(r_, i, a.r_);
    zip(*this, a, [i](T& x, double v) { closed_loop::set_lane(x, i, v); });
  }

 private:
  template <class>
  friend class BasicStepAccumulator;
  template <class A, class B, class F>
  static void zip(A& a, B& b, F&& f) {
    f(a.iae_, b.iae_), f(a.peak_, b.peak_), f(a.t10_, b.t10_), f(a.t90_, b.t90_), f(a.last_out_, b.last_out_);
  }
  T r_;
  double band_;
  T iae_ = 0.0, peak_ = -std::numeric_limits<double>::infinity(), t10_ = -1.0, t90_ = -1.0, last_out_ = 0.0;
};
using StepAccumulator = BasicStepAccumulator<double>;

}  // namespace gaintune::closed_loop
