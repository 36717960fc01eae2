#pragma once
// The metrics every problem on the linear loop reports under the same names, units and meaning
// (docs/lti.md, "Metrics"): pid: and lti: compose their metric lists from these.
#include <string>
#include <utility>
#include <vector>

#include "core/options.hpp"
#include "problems/closed_loop/problem.hpp"
#include "problems/linear_loop/loop.hpp"

namespace gaintune::linear_loop {

using MetricHelp = std::vector<std::pair<std::string, std::string>>;

/// ms, mt, gm, gm_db, pm, dm, wc, bandwidth, cs_peak: (name, meaning).
const MetricHelp& frequency_metric_help();
/// Their values: `ms` (the problem's Ms) and the margins of the same curve.
std::vector<double> frequency_metrics(double ms, const Margins& m);

/// overshoot (% of the final value), rise_time, settling_time, iae_setpoint, itae_setpoint,
/// peak_u, iae_load, peak_load: (name, meaning).
const MetricHelp& step_metric_help();
/// Their values from a set-point and a load response; +inf for each when either diverged.
std::vector<double> step_metrics(const SampledLoop::Result& setpoint, const SampledLoop::Result& load);

/// evaluate_point of a problem whose `score(x, values)` returns the cost and, given a vector,
/// fills every metric: the cost alone when no metric is wanted.
template <class Score>
void answer_point(std::span<const double> x, const PointRequest& request, Score&& score) {
  if (request.metrics.empty()) {
    if (!request.f.empty()) request.f[0] = score(x, nullptr);
    return;
  }
  std::vector<double> values;
  const double f = score(x, &values);
  if (!request.f.empty()) request.f[0] = f;
  std::copy(values.begin(), values.end(), request.metrics.begin());
}

/// The first reference point, or the middle of the box when there is none.
std::vector<double> reference_or_middle(const closed_loop::ClosedLoopProblem& p);

/// The actuator of the spec (u_max, rate_max: 0 = none) and the back-calculation time: `tt` when
/// > 0, none when 0, and for -1 (auto) Åström & Hägglund's rule with a limit: sqrt(Ti Td) with
/// derivative action, Ti without (docs/lti.md).
void set_actuator(Controller& c, double u_max, double rate_max, double tt);

/// The controller's parameters every spec of a loop on this layer takes (lti:, fmu:), declared
/// once: the law's N and b, and the actuator's u_max, rate_max and tt as set_actuator reads
/// them. `prefix` starts each help text (fmu: "controller: ").
template <class S>
OptionTable<S>& add_law_options(OptionTable<S>& t, double S::*N, double S::*b, const std::string& prefix = "") {
  return t.real("N", N, 1.0, 1000.0, prefix + "derivative filter Tf = kd / (kp N) (PID)").real("b", b, 0.0, 1.0, prefix + "set-point weight");
}
template <class S>
OptionTable<S>& add_actuator_options(OptionTable<S>& t, double S::*u_max, double S::*rate_max, double S::*tt, const std::string& prefix = "") {
  return t.real("u_max", u_max, 0.0, 1e12, prefix + "actuator saturation |u - u0| <= u_max, u0 the input's rest value (0 = none)")
      .real("rate_max", rate_max, 0.0, 1e12, prefix + "actuator rate limit |du/dt| <= rate_max (0 = none)")
      .real("tt", tt, -1.0, 1e6, prefix + "back-calculation anti-windup time (-1 = auto: sqrt(Ti Td) with derivative action, Ti without; 0 = none)");
}
/// InputError "`what`: tt: ..." unless tt is -1 (auto), 0 (none) or positive: a value in (-1, 0)
/// would silently mean auto.
void check_tracking_time(double tt, const std::string& what);

}  // namespace gaintune::linear_loop
