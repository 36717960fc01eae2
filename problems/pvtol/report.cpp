// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
// The PVTOL problem's point report: the §12 metrics, the time series of every state, signal
// and input, the gains, and the paper-style figures (core/point_report.hpp).
#include <algorithm>
#include <cmath>

#include "problems/pvtol/problem.hpp"

namespace gaintune::pvtol {

std::vector<Metric> metric_list(const Metrics& m) {
  return {
      {"cost", m.cost, "tuning cost J (docs/design/pvtol-control.md §12)"},
      {"rms_error", m.rms_error, "RMS position error, second half"},
      {"max_error", m.max_error, "max position error, second half"},
      {"settling_time", m.settling_time, "last t with error > settle_band"},
      {"itae", m.itae, "sum t ep dt"},
      {"effort", m.effort, "sum (u1^2 + u2^2) dt"},
      {"effort_dev", m.effort_dev, "sum ((u1-1)^2 + u2^2) dt"},
      {"tv_u1", m.tv_u1, "total variation of u1"},
      {"tv_u2", m.tv_u2, "total variation of u2"},
      {"tv_u1_half", m.tv_u1_half, "total variation of u1, second half"},
      {"tv_u2_half", m.tv_u2_half, "total variation of u2, second half"},
      {"max_u2_half", m.max_u2_half, "max |u2|, second half"},
      {"mode2_fraction", m.mode2_fraction, "fraction of samples in the second control"},
      {"t_fail", m.t_fail, "time of divergence (0 if none)"},
      {"penalty", m.penalty, "structural feasibility penalty"},
  };
}

std::vector<SeriesLayout> PvtolProblem::series_layout() const {
  std::vector<SeriesLayout> out{{"run", series_channels()}};
  if (!robust_.empty()) out.push_back({"scenarios", scenario_channels()});
  return out;
}

std::vector<std::string> PvtolProblem::metric_names() const {
  std::vector<std::string> names;
  for (const Metric& m : metric_list(Metrics{})) names.push_back(m.name);
  if (!robust_.empty()) {
    const auto extra = scenario_metric_names();
    names.insert(names.begin() + 1, extra.begin(), extra.end());
  }
  return names;
}

PointReport PvtolProblem::report(std::span<const double> x, std::size_t every, bool with_series) const {
  variables().check_size(x, "gain vector");
  PointReport rep;
  Metrics m;
  if (with_series && std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
    LoopSetup setup = spec_.setup;
    setup.gains = gains_at(x);
    TimeSeries series;
    m = simulate(*scenario_, setup, series, every);
    rep.series_names = {"run"};
    rep.series.push_back(std::move(series));
  } else {
    m = metrics(x);
  }
  rep.status = m.infeasible ? "infeasible" : (m.failed ? "diverged" : "ok");
  rep.metrics = metric_list(m);
  if (!robust_.empty()) add_scenario_report(x, m, with_series, rep);
  const Gains g = gains_at(x);
  for (const auto& info : gain_catalogue()) rep.parameters.push_back({std::string(info.name), g.*gain_member(info.name), std::string(info.help)});
  if (!rep.series.empty()) {
    rep.figures = {
        {"xy", "path and reference", "run", {{"x", "y"}, {"xd", "yd"}}, "x", "y", true},
        {"error", "position error", "run", {{"t", "ep"}}, "t [s]", "ep", false},
        {"inputs", "inputs", "run", {{"t", "u1"}, {"t", "u2"}}, "t [s]", "u", false},
        {"attitude", "attitude and its command", "run", {{"t", "th"}, {"t", "th_d"}}, "t [s]", "rad", false},
        {"sliding", "sliding variables", "run", {{"t", "s1"}, {"t", "s2"}}, "t [s]", "s", false},
        {"disturbance", "disturbances and observer estimates", "run",
         {{"t", "psi1"}, {"t", "z3x"}, {"t", "psi2"}, {"t", "z3y"}}, "t [s]", "psi", false},
    };
  }
  return rep;
}

}  // namespace gaintune::pvtol
