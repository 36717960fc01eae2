// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/cost.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::pvtol {

std::vector<std::string> preset_gains(const std::string& preset) {
  if (preset == "all") {
    std::vector<std::string> names;
    for (const auto& info : gain_catalogue()) names.emplace_back(info.name);
    return names;
  }
  if (preset == "paper") return {"b1", "b2", "b3"};  // §13: the gains the paper tuned with FOFA
  throw InputError("gains: unknown preset " + quote_text(preset) + " (allowed: all, paper)");
}

namespace {
bool all_finite(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}
/// A non-finite gain is infeasible, never NaN downstream.
Metrics nonfinite_metrics() {
  Metrics m;
  m.infeasible = true;
  m.penalty = kNonFinitePenalty;
  m.cost = kInfeasibleBase + m.penalty;
  return m;
}
}  // namespace

PvtolCost::PvtolCost(CostSpec spec) : spec_(std::move(spec)) {
  if (spec_.tuned.empty()) throw InputError("gains: no gain selected for tuning");
  std::vector<double> lower, upper;
  for (std::size_t i = 0; i < spec_.tuned.size(); ++i) {
    const auto& name = spec_.tuned[i];
    members_.push_back(gain_member(name));
    if (std::count(spec_.tuned.begin(), spec_.tuned.end(), name) > 1)
      throw InputError("gains: " + quote_text(name) + " listed twice");
    const auto info = find_param(name);
    lower.push_back(info->lower);
    upper.push_back(info->upper);
  }
  set_variables(closed_loop::DecisionVector(spec_.tuned, lower, upper));
  const auto& w = spec_.setup.weights;
  for (double v : {w.w_e, w.w_u, w.w_tv})
    if (!(v >= 0.0 && v <= kMaxWeight))
      throw InputError("cost weights: w_e, w_u, w_tv must lie in [0, " + format_exact(kMaxWeight) + "]");
  spec_.scenario.disturbance_scale = spec_.setup.constants.disturbance_scale;
  scenario_ = std::make_shared<const Scenario>(spec_.scenario);
  const RobustSpec& r = spec_.robust;
  if (r.scenarios < 0 || r.scenarios > kMaxScenarios)
    throw InputError("scenarios: " + std::to_string(r.scenarios) + " outside [0, " + std::to_string(kMaxScenarios) + "]");
  if (r.score != "mean" && r.score != "cvar10") throw InputError("robust: " + quote_text(r.score) + " not allowed (allowed: mean | cvar10)");
  for (const ScenarioDraw& d : sample_scenarios(static_cast<std::size_t>(r.scenarios), r.seed, spec_.setup.constants.tau)) {
    ScenarioSpec s = spec_.scenario;
    s.shape = d.shape, s.offset_x = d.offset_x, s.offset_y = d.offset_y;
    LoopSetup setup = spec_.setup;
    setup.constants.tau = d.tau;
    robust_.push_back({std::make_shared<const Scenario>(s), setup});
  }
}

double PvtolCost::robust_score(std::vector<double> costs) const {
  if (spec_.robust.score == "cvar10") {  // the mean of the worst ceil(K / 10)
    const std::size_t worst = (costs.size() + 9) / 10;
    std::sort(costs.begin(), costs.end(), std::greater<>());
    costs.resize(worst);
  }
  double sum = 0.0;
  for (double c : costs) sum += c;
  return sum / static_cast<double>(costs.size());
}

double PvtolCost::evaluate(std::span<const double> x) const {
  if (robust_.empty()) return metrics(x).cost;
  const Gains g = gains_at(x);
  // Infeasible points are not simulated and keep their own tier, as in the nominal cost.
  if (!all_finite(x)) return nonfinite_metrics().cost;
  if (const double penalty = structural_penalty(g); penalty > 0.0) return closed_loop::infeasible_cost(penalty);
  std::vector<double> costs;
  for (const RobustCase& c : robust_) {
    LoopSetup setup = c.setup;
    setup.gains = g;
    costs.push_back(simulate(*c.scenario, setup).cost);
  }
  return robust_score(std::move(costs));
}

std::string PvtolCost::name() const {
  return "pvtol:controller=" + std::string(to_string(spec_.setup.controller)) +
         ",trajectory=" + std::string(to_string(spec_.scenario.trajectory.kind));
}

Gains PvtolCost::gains_at(std::span<const double> x) const {
  if (x.size() != members_.size()) {
    throw InputError("gain vector: " + std::to_string(x.size()) + " values given, " +
                     std::to_string(members_.size()) + " expected (" + join(spec_.tuned) + ")");
  }
  Gains g = spec_.setup.gains;
  for (std::size_t i = 0; i < x.size(); ++i) g.*members_[i] = x[i];
  return g;
}


Metrics PvtolCost::metrics(std::span<const double> x) const {
  LoopSetup setup = spec_.setup;
  setup.gains = gains_at(x);
  if (!all_finite(x)) return nonfinite_metrics();
  return simulate(*scenario_, setup);
}

void PvtolCost::evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f,
                               std::span<double> violation, std::span<unsigned char> done,
                               const BatchControl& control) const {
  const closed_loop::SimdPath path = closed_loop::simd_path();
  if (path == closed_loop::SimdPath::scalar) return ClosedLoopProblem::evaluate_batch(X, f, violation, done, control);
  const auto n = static_cast<std::size_t>(X.cols());
  const auto d = static_cast<std::size_t>(X.rows());
  // The columns with finite gains go to the lanes; the others are infeasible at once.
  std::vector<std::size_t> column;
  std::vector<Gains> gains;
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const double> x(X.col(static_cast<long>(i)).data(), d);
    const Gains g = gains_at(x);
    if (all_finite(x)) {
      column.push_back(i);
      gains.push_back(g);
    } else {
      f[i] = nonfinite_metrics().cost;
      done[i] = 1;
    }
  }
  std::vector<Metrics> out(gains.size());
  std::vector<unsigned char> ran(gains.size());
  if (robust_.empty()) {
    simulate_batch(*scenario_, spec_.setup, gains, out, ran, control, path);
    for (std::size_t j = 0; j < gains.size(); ++j) {
      done[column[j]] = ran[j];
      if (ran[j]) f[column[j]] = out[j].cost;
    }
    return;
  }
  // Robust: one lockstep batch per scenario (all candidates share it); a candidate is done when
  // every scenario ran. Structurally infeasible candidates keep their own tier, as in evaluate().
  std::vector<std::vector<double>> costs(gains.size());
  std::vector<unsigned char> all(gains.size(), 1);
  for (const RobustCase& c : robust_) {
    simulate_batch(*c.scenario, c.setup, gains, out, ran, control, path);
    for (std::size_t j = 0; j < gains.size(); ++j) {
      all[j] = all[j] && ran[j];
      if (ran[j]) costs[j].push_back(out[j].cost);
    }
  }
  for (std::size_t j = 0; j < gains.size(); ++j) {
    done[column[j]] = all[j];
    if (!all[j]) continue;
    // Infeasibility does not depend on the scenario: the last batch's answer (not simulated, its
    // own cost) stands for all of them.
    f[column[j]] = out[j].infeasible ? out[j].cost : robust_score(std::move(costs[j]));
  }
}

void PvtolCost::residuals(std::span<const double> x, std::span<double> r) const {
  LoopSetup setup = spec_.setup;
  setup.gains = gains_at(x);
  simulate_residuals(*scenario_, setup, r);
}

std::vector<double> PvtolCost::base_point() const {
  std::vector<double> x;
  for (auto member : members_) x.push_back(spec_.setup.gains.*member);
  return x;
}

}  // namespace gaintune::pvtol

namespace gaintune::pvtol {

std::vector<Metric> metric_list(const Metrics& m) {
  return {
      {"cost", m.cost, "tuning cost J (spec §12)"},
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

namespace {
/// The nearest-rank p-quantile of v (sorted in place); inf for an empty v.
double quantile(std::vector<double>& v, double p) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}
}  // namespace

void PvtolCost::add_scenario_report(std::span<const double> x, const Metrics& nominal, bool with_series,
                                    PointReport& rep) const {
  // The tuning cost is the robust score; the figures stay the nominal run's. Every scenario's
  // metrics go into the series "scenarios" (one row per draw) and their distribution into the
  // metrics: failure rate, median and 90th percentile (nearest rank) over the scenarios that
  // did not fail.
  TimeSeries table({"k", "tau", "offset_x", "offset_y", "gust_start", "cost", "failed", "rms_error", "max_error",
                    "settling_time", "tv_u1", "tv_u2", "effort"});
  std::vector<double> costs, rms, settle, tv2;
  std::size_t failures = 0;
  const Gains g = gains_at(x);
  for (std::size_t k = 0; k < robust_.size() && !nominal.infeasible; ++k) {
    const RobustCase& c = robust_[k];
    LoopSetup setup = c.setup;
    setup.gains = g;
    const Metrics mk = simulate(*c.scenario, setup);
    costs.push_back(mk.cost);
    if (mk.failed) {
      ++failures;
    } else {
      rms.push_back(mk.rms_error), settle.push_back(mk.settling_time), tv2.push_back(mk.tv_u2);
    }
    const ScenarioSpec& sp = c.scenario->spec();
    const double row[] = {static_cast<double>(k), setup.constants.tau, sp.offset_x, sp.offset_y, sp.shape.gust_start,
                          mk.cost, mk.failed ? 1.0 : 0.0, mk.rms_error, mk.max_error, mk.settling_time, mk.tv_u1,
                          mk.tv_u2, mk.effort};
    table.add_row(row);
  }
  const std::string over = " over " + std::to_string(robust_.size()) + " sampled scenarios";
  rep.metrics[0] = {"cost", nominal.infeasible ? nominal.cost : robust_score(costs),
                    "tuning cost: " + spec_.robust.score + " of J" + over + " (docs/pvtol.md)"};
  const double n = static_cast<double>(robust_.size());
  const std::vector<Metric> extra{
      {"nominal_cost", nominal.cost, "J of the nominal scenario (spec §12)"},
      {"failure_rate", nominal.infeasible ? 1.0 : static_cast<double>(failures) / n, "fraction of the scenarios that diverged"},
      {"rms_error_median", quantile(rms, 0.5), "median RMS position error" + over + " (not failed)"},
      {"rms_error_p90", quantile(rms, 0.9), "90th percentile of the RMS position error"},
      {"settling_time_median", quantile(settle, 0.5), "median settling time (not failed)"},
      {"settling_time_p90", quantile(settle, 0.9), "90th percentile of the settling time"},
      {"tv_u2_median", quantile(tv2, 0.5), "median total variation of u2 (not failed)"},
      {"tv_u2_p90", quantile(tv2, 0.9), "90th percentile of the total variation of u2"},
  };
  rep.metrics.insert(rep.metrics.begin() + 1, extra.begin(), extra.end());
  if (with_series) {
    rep.series_names.push_back("scenarios");
    rep.series.push_back(std::move(table));
  }
}

std::vector<NamedPoint> PvtolCost::reference_points() const {
  return {{"table1", "the paper's Table 1 gains (the spec's base gains)", base_point()}};
}

PointReport PvtolCost::report(std::span<const double> x, std::size_t every, bool with_series) const {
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
