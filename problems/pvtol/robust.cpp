// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
// Robust scoring of the PVTOL problem (docs/pvtol.md, "Scenarios and robust tuning"): the
// sampled scenarios, the mean or CVaR of J over them, and their distribution in the point report.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/error.hpp"
#include "problems/pvtol/problem.hpp"

namespace gaintune::pvtol {

std::vector<PvtolProblem::RobustCase> PvtolProblem::robust_cases(const PvtolSpec& spec) {
  std::vector<RobustCase> cases;
  const RobustSpec& r = spec.robust;
  if (r.scenarios < 0 || r.scenarios > kMaxScenarios)
    throw InputError("scenarios: " + std::to_string(r.scenarios) + " outside [0, " + std::to_string(kMaxScenarios) + "]");
  if (r.score != "mean" && r.score != "cvar10") throw InputError("robust: " + quote_text(r.score) + " not allowed (allowed: mean | cvar10)");
  if (r.trajectories) {  // the four trajectories, nominal otherwise (grids on first use)
    for (const TrajectoryKind kind : kAllTrajectories) {
      ScenarioSpec s = spec.scenario;
      s.trajectory.kind = kind;
      cases.push_back({std::make_shared<const Scenario>(s, true), spec.setup});
    }
    return cases;
  }
  for (const ScenarioDraw& d : sample_scenarios(static_cast<std::size_t>(r.scenarios), r.seed, spec.setup.constants.tau)) {
    ScenarioSpec s = spec.scenario;
    s.shape = d.shape, s.offset_x = d.offset_x, s.offset_y = d.offset_y;
    LoopSetup setup = spec.setup;
    setup.constants.tau = d.tau;
    cases.push_back({std::make_shared<const Scenario>(s, true), setup});  // grids on first use
  }
  return cases;
}

double PvtolProblem::robust_score(std::vector<double> costs) const {
  if (spec_.robust.score == "cvar10") {  // the mean of the worst ceil(K / 10)
    const std::size_t worst = (costs.size() + 9) / 10;
    std::sort(costs.begin(), costs.end(), std::greater<>());
    costs.resize(worst);
  }
  double sum = 0.0;
  for (double c : costs) sum += c;
  return sum / static_cast<double>(costs.size());
}

double PvtolProblem::robust_lower_bound(std::vector<double> costs) const {
  // mean: the sum so far (non-negative costs, the same order) over all K; CVaR: the worst
  // min(m, k) so far, summed in descending order as robust_score sums the worst k of all K
  // (each of them is at most the same-rank value of all K), over k.
  const std::size_t k = spec_.robust.score == "cvar10" ? (robust_.size() + 9) / 10 : robust_.size();
  if (spec_.robust.score == "cvar10") {
    std::sort(costs.begin(), costs.end(), std::greater<>());
    if (costs.size() > k) costs.resize(k);
  }
  double sum = 0.0;
  for (double c : costs) sum += c;
  return sum / static_cast<double>(k);
}

namespace {
/// The nearest-rank p-quantile of v (sorted in place); inf for an empty v.
double quantile(std::vector<double>& v, double p) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}
}  // namespace

namespace {
/// The per-trajectory metrics of trajectory=all: name prefix, value, description.
struct TrajectoryMetric {
  const char* name;
  double Metrics::*value;
  const char* help;
};
constexpr TrajectoryMetric kTrajectoryMetrics[] = {
    {"cost", &Metrics::cost, "J"},
    {"rms_error", &Metrics::rms_error, "RMS position error, second half"},
    {"settling_time", &Metrics::settling_time, "settling time"},
    {"effort", &Metrics::effort, "effort"},
    {"tv_u2", &Metrics::tv_u2, "total variation of u2"},
};
}  // namespace

std::vector<std::string> PvtolProblem::scenario_metric_names() const {
  std::vector<std::string> names{"nominal_cost",         "failure_rate",      "rms_error_median", "rms_error_p90",
                                 "settling_time_median", "settling_time_p90", "tv_u2_median",     "tv_u2_p90"};
  if (spec_.robust.trajectories) {
    for (const char* n : {"rms_error_max", "settling_time_max", "effort_total"}) names.emplace_back(n);
    for (const TrajectoryKind kind : kAllTrajectories)
      for (const TrajectoryMetric& m : kTrajectoryMetrics) names.push_back(std::string(m.name) + "_" + std::string(to_string(kind)));
  }
  return names;
}

std::vector<std::string> PvtolProblem::scenario_channels() {
  return {"k", "tau", "offset_x", "offset_y", "gust_start", "cost", "failed", "rms_error", "max_error",
          "settling_time", "tv_u1", "tv_u2", "effort"};
}

std::vector<Metric> PvtolProblem::robust_metrics(const Metrics& nominal, const std::vector<Metrics>& cases) const {
  std::vector<double> costs, rms, settle, tv2;
  std::size_t failures = 0;
  for (const Metrics& mk : cases) {
    costs.push_back(mk.cost);
    if (mk.failed) {
      ++failures;
    } else {
      rms.push_back(mk.rms_error), settle.push_back(mk.settling_time), tv2.push_back(mk.tv_u2);
    }
  }
  const std::string over = " over " + std::to_string(robust_.size()) +
                           (spec_.robust.trajectories ? " trajectories" : " sampled scenarios");
  const double n = static_cast<double>(robust_.size());
  std::vector<Metric> out{
      {"cost", nominal.infeasible ? nominal.cost : robust_score(costs),
       "tuning cost: " + spec_.robust.score + " of J" + over + " (docs/pvtol.md)"},
      {"nominal_cost", nominal.cost, "J of the nominal scenario (docs/design/pvtol-control.md §12)"},
      {"failure_rate", nominal.infeasible ? 1.0 : static_cast<double>(failures) / n, "fraction of the scenarios that diverged"},
      {"rms_error_median", quantile(rms, 0.5), "median RMS position error" + over + " (not failed)"},
      {"rms_error_p90", quantile(rms, 0.9), "90th percentile of the RMS position error"},
      {"settling_time_median", quantile(settle, 0.5), "median settling time (not failed)"},
      {"settling_time_p90", quantile(settle, 0.9), "90th percentile of the settling time"},
      {"tv_u2_median", quantile(tv2, 0.5), "median total variation of u2 (not failed)"},
      {"tv_u2_p90", quantile(tv2, 0.9), "90th percentile of the total variation of u2"},
  };
  if (spec_.robust.trajectories) {
    // Worst and total over the four (inf when the point is infeasible or a trajectory diverged:
    // a requirement on them then fails), and each trajectory's own.
    constexpr double inf = std::numeric_limits<double>::infinity();
    const bool all_ran = cases.size() == robust_.size();
    double rms_max = all_ran ? 0.0 : inf, settle_max = all_ran ? 0.0 : inf, effort = all_ran ? 0.0 : inf;
    for (const Metrics& mk : cases) {
      rms_max = mk.failed ? inf : std::max(rms_max, mk.rms_error);
      settle_max = std::max(settle_max, mk.settling_time);
      effort += mk.effort;
    }
    out.push_back({"rms_error_max", rms_max, "largest RMS position error" + over});
    out.push_back({"settling_time_max", settle_max, "largest settling time" + over});
    out.push_back({"effort_total", effort, "effort summed" + over});
    for (std::size_t k = 0; k < robust_.size(); ++k) {
      const std::string traj(to_string(kAllTrajectories[k]));
      for (const TrajectoryMetric& m : kTrajectoryMetrics)
        out.push_back({std::string(m.name) + "_" + traj, k < cases.size() ? cases[k].*m.value : inf,
                       std::string(m.help) + " on " + traj});
    }
  }
  return out;
}

std::vector<Metric> PvtolProblem::report_metrics(const Metrics& nominal, const std::vector<Metrics>& cases) const {
  std::vector<Metric> out = metric_list(nominal);
  if (robust_.empty()) return out;
  const std::vector<Metric> robust = robust_metrics(nominal, cases);
  out[0] = robust.front();  // the robust score is the cost
  out.insert(out.begin() + 1, robust.begin() + 1, robust.end());
  return out;
}

void PvtolProblem::add_scenario_report(std::span<const double> x, const Metrics& nominal, bool with_series,
                                    PointReport& rep) const {
  // The tuning cost is the robust score; the figures stay the nominal run's. Every scenario's
  // metrics go into the series "scenarios" (one row per draw) and their distribution into the
  // metrics: failure rate, median and 90th percentile (nearest rank) over the scenarios that
  // did not fail.
  TimeSeries table(scenario_channels());
  std::vector<Metrics> cases;
  const Gains g = gains_at(x);
  for (std::size_t k = 0; k < robust_.size() && !nominal.infeasible; ++k) {
    const RobustCase& c = robust_[k];
    LoopSetup setup = c.setup;
    setup.gains = g;
    // trajectory=all: the first case is the nominal scenario itself (the circle), not run twice.
    const Metrics mk = spec_.robust.trajectories && k == 0 ? nominal : simulate(*c.scenario, setup);
    cases.push_back(mk);
    const ScenarioSpec& sp = c.scenario->spec();
    const double row[] = {static_cast<double>(k), setup.constants.tau, sp.offset_x, sp.offset_y, sp.shape.gust_start,
                          mk.cost, mk.failed ? 1.0 : 0.0, mk.rms_error, mk.max_error, mk.settling_time, mk.tv_u1,
                          mk.tv_u2, mk.effort};
    table.add_row(row);
  }
  rep.metrics = report_metrics(nominal, cases);
  if (with_series) {
    rep.series_names.push_back("scenarios");
    rep.series.push_back(std::move(table));
  }
}

}  // namespace gaintune::pvtol
