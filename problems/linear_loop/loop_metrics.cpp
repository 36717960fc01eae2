#include "problems/linear_loop/loop_metrics.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::linear_loop {

const MetricHelp& frequency_metric_help() {
  static const MetricHelp m = {
      {"ms", "max |S(jw)|, S = 1 / (1 + L)"},
      {"mt", "max |T(jw)|, T = L / (1 + L)"},
      {"gm", "gain margin, a ratio (no phase crossover: +inf, written as null)"},
      {"gm_db", "gain margin, dB"},
      {"pm", "phase margin, degrees (no gain crossover: +inf)"},
      {"dm", "delay margin pm / wc, s (the least over the gain crossovers)"},
      {"wc", "gain crossover frequency, rad/s (0 without one)"},
      {"bandwidth", "closed-loop bandwidth: first w with |T| < |T(0)| / sqrt 2, rad/s"},
      {"cs_peak", "max |C S|: noise to the control input"},
  };
  return m;
}

std::vector<double> frequency_metrics(double ms, const Margins& m) {
  return {ms, m.mt, m.gm, 20.0 * std::log10(m.gm), m.pm, m.dm, m.wc, m.bandwidth, m.cs_peak};
}

const MetricHelp& step_metric_help() {
  static const MetricHelp m = {
      {"overshoot", "set-point overshoot, % of the final value (step metrics: of the sampled loop, at t = k dt)"},
      {"rise_time", "set-point 10-90 % rise time, s (sampled loop)"},
      {"settling_time", "last t outside settle_band of the final value, set-point step, s (sampled loop)"},
      {"iae_setpoint", "sum |r - y| dt, unit set-point step (sampled loop)"},
      {"itae_setpoint", "sum t |r - y| dt, unit set-point step (sampled loop)"},
      {"peak_u", "max |u|, set-point step (sampled loop)"},
      {"iae_load", "sum |y| dt, unit load step at the plant input (sampled loop)"},
      {"peak_load", "max |y|, load step (sampled loop)"},
  };
  return m;
}

std::vector<double> step_metrics(const SampledLoop::Result& sp, const SampledLoop::Result& load) {
  const bool ok = !sp.diverged && !load.diverged;
  auto v = [&](double x) { return ok ? x : std::numeric_limits<double>::infinity(); };
  return {v(100.0 * sp.step.overshoot), v(sp.step.rise_time), v(sp.step.settling_time), v(sp.error.iae), v(sp.error.itae),
          v(sp.input.peak[0]), v(load.error.iae), v(load.error.max)};
}

std::vector<double> reference_or_middle(const closed_loop::ClosedLoopProblem& p) {
  const auto refs = p.reference_points();
  if (!refs.empty()) return refs.front().x;
  std::vector<double> mid;
  for (std::size_t k = 0; k < p.dimension(); ++k) mid.push_back(0.5 * (p.bounds().lower[k] + p.bounds().upper[k]));
  return mid;
}

void check_tracking_time(double tt, const std::string& what) {
  if (tt < 0.0 && tt != -1.0)
    throw InputError(what + ": tt: " + format_exact(tt) + " not allowed (allowed: -1 = auto, 0 = none, or a time > 0)");
}

void set_actuator(Controller& c, double u_max, double rate_max, double tt) {
  if (u_max > 0.0) c.u_max = u_max;
  if (rate_max > 0.0) c.rate_max = rate_max;
  if (c.limited() && tt < 0.0 && c.ki > 0.0) {
    const double ti = c.kp > 0.0 ? c.kp / c.ki : 1.0 / c.ki, td = c.kp > 0.0 ? c.kd / c.kp : 0.0;
    c.tt = td > 0.0 ? std::sqrt(ti * td) : ti;
  } else if (tt > 0.0) {
    c.tt = tt;
  }
}

}  // namespace gaintune::linear_loop
