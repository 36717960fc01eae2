#pragma once
// The metrics every problem on the linear loop reports under the same names, units and meaning
// (docs/lti.md, "Metrics"): pid: and lti: compose their metric lists from these.
#include <string>
#include <utility>
#include <vector>

#include "problems/pid/loop.hpp"

namespace gaintune::pid {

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

}  // namespace gaintune::pid
