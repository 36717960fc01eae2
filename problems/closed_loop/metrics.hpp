#pragma once
// Metric accumulators of a closed-loop run, sample by sample on the time grid (plain sums, in
// sample order, so a given run gives the same bits everywhere). Every closed-loop problem
// composes its metrics from these.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace gaintune::closed_loop {

/// Error metrics of a magnitude e >= 0 (e.g. |position error|, |y - r|).
struct ErrorMetrics {
  double iae = 0.0, ise = 0.0, itae = 0.0;  // sum e dt, sum e^2 dt, sum t e dt
  double max = 0.0;                           // whole run
  double rms_window = 0.0, max_window = 0.0;  // over the window (e.g. the second half); inf if empty
  double settling_time = 0.0;                 // last t with e > band; +inf on failure
  std::size_t samples = 0;
};

class ErrorAccumulator {
 public:
  /// window_start: first sample index of the window; band: the settling band.
  ErrorAccumulator(std::size_t window_start, double band) : window_(window_start), band_(band) {}
  void add(std::size_t k, double t, double e) {
    iae_ += e;
    ise_ += e * e;
    itae_ += t * e;
    max_ = std::max(max_, e);
    if (k >= window_) {
      window_sq_ += e * e;
      window_max_ = std::max(window_max_, e);
      ++window_n_;
    }
    if (e > band_) last_out_ = t;
    ++n_;
  }
  /// The running sum of t e so far (finish's itae before the factor dt).
  double itae_sum() const { return itae_; }
  ErrorMetrics finish(double dt, bool failed) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    ErrorMetrics m;
    m.iae = iae_ * dt, m.ise = ise_ * dt, m.itae = itae_ * dt;
    m.max = max_;
    m.rms_window = window_n_ ? std::sqrt(window_sq_ / static_cast<double>(window_n_)) : inf;
    m.max_window = window_n_ ? window_max_ : inf;
    m.settling_time = failed ? inf : last_out_;
    m.samples = n_;
    return m;
  }

 private:
  std::size_t window_;
  double band_;
  double iae_ = 0, ise_ = 0, itae_ = 0, max_ = 0, window_sq_ = 0, window_max_ = 0, last_out_ = 0;
  std::size_t n_ = 0, window_n_ = 0;
};

/// Input metrics of N control inputs: effort, effort about an operating point, total
/// variation and peaks, over the run and over the window.
template <std::size_t N>
struct InputMetrics {
  double effort = 0.0;      // sum_k sum_i u_i^2 dt
  double effort_dev = 0.0;  // sum_k sum_i (u_i - u0_i)^2 dt
  std::array<double, N> tv{}, tv_window{};      // sum |u_i(k) - u_i(k-1)|; a pair is in the window when its first sample is
  std::array<double, N> peak{}, peak_window{};  // max |u_i|; peak_window inf if the window is empty
};

template <std::size_t N>
class InputAccumulator {
 public:
  /// u0: the operating point of effort_dev (e.g. hover thrust).
  InputAccumulator(std::size_t window_start, std::array<double, N> u0) : window_(window_start), u0_(u0) {}
  void add(std::size_t k, const std::array<double, N>& u) {
    double s = u[0] * u[0], sd = (u[0] - u0_[0]) * (u[0] - u0_[0]);
    for (std::size_t i = 1; i < N; ++i) {
      s += u[i] * u[i];
      sd += (u[i] - u0_[i]) * (u[i] - u0_[i]);
    }
    effort_ += s;
    effort_dev_ += sd;
    for (std::size_t i = 0; i < N; ++i) {
      if (k > 0) {
        const double d = std::abs(u[i] - prev_[i]);
        tv_[i] += d;
        if (k - 1 >= window_) tv_window_[i] += d;
      }
      prev_[i] = u[i];
      peak_[i] = std::max(peak_[i], std::abs(u[i]));
      if (k >= window_) peak_window_[i] = std::max(peak_window_[i], std::abs(u[i]));
    }
    if (k >= window_) ++window_n_;
  }
  /// The running sums so far (finish's effort_dev before the factor dt, and tv).
  double effort_dev_sum() const { return effort_dev_; }
  double tv_sum(std::size_t i) const { return tv_[i]; }
  InputMetrics<N> finish(double dt) const {
    InputMetrics<N> m;
    m.effort = effort_ * dt;
    m.effort_dev = effort_dev_ * dt;
    m.tv = tv_, m.tv_window = tv_window_, m.peak = peak_;
    for (std::size_t i = 0; i < N; ++i)
      m.peak_window[i] = window_n_ ? peak_window_[i] : std::numeric_limits<double>::infinity();
    return m;
  }

 private:
  std::size_t window_;
  std::array<double, N> u0_;
  double effort_ = 0, effort_dev_ = 0;
  std::array<double, N> tv_{}, tv_window_{}, peak_{}, peak_window_{}, prev_{};
  std::size_t window_n_ = 0;
};

/// Step-response metrics of y toward a constant target r != 0 (set-point responses).
struct StepMetrics {
  double overshoot = 0.0;      // max(y - r, 0) / |r|, as a fraction
  double rise_time = 0.0;      // from 10 % to 90 % of r; +inf if never reached
  double settling_time = 0.0;  // last t with |y - r| > band |r|
  double iae = 0.0;            // sum |y - r| dt
};

class StepAccumulator {
 public:
  StepAccumulator(double target, double band = 0.02) : r_(target), band_(band) {}
  void add(double t, double y) {
    const double e = std::abs(y - r_);
    iae_ += e;
    peak_ = std::max(peak_, (y - r_) / std::abs(r_));
    if (t10_ < 0 && y / r_ >= 0.1) t10_ = t;
    if (t90_ < 0 && y / r_ >= 0.9) t90_ = t;
    if (e > band_ * std::abs(r_)) last_out_ = t;
  }
  StepMetrics finish(double dt, bool failed) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    StepMetrics m;
    m.overshoot = std::max(0.0, peak_);
    m.rise_time = t10_ >= 0 && t90_ >= 0 ? t90_ - t10_ : inf;
    m.settling_time = failed ? inf : last_out_;
    m.iae = iae_ * dt;
    return m;
  }

 private:
  double r_, band_;
  double iae_ = 0, peak_ = -std::numeric_limits<double>::infinity(), t10_ = -1, t90_ = -1, last_out_ = 0;
};

}  // namespace gaintune::closed_loop
