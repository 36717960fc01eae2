#pragma once
// The PVTOL problem (`pvtol:...`, registered by problems/pvtol/problem.cpp): a gain vector
// (named, box-bounded) -> the tuning cost J. Its parts: problem.cpp (the class, its spec and
// registration), robust.cpp (robust scoring), dispatch.cpp (the SIMD batch path), report.cpp
// (the point report).
// This is the function every optimizer calls: evaluate() is thread-safe (the scenario is
// shared read-only, each call works on its own stack copy of the setup) and allocation-free.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "problems/closed_loop/problem.hpp"
#include "problems/pvtol/scenario.hpp"
#include "problems/pvtol/simulator.hpp"

namespace gaintune::pvtol {

/// Robust tuning: score a gain vector over `scenarios` fixed draws of sample_scenarios (common
/// random numbers: every candidate sees the same scenarios) instead of the nominal scenario.
/// trajectory=all: the set is instead the four reference trajectories of §3 (nominal
/// disturbances and offsets), and the report gives each trajectory's metrics and their worst.
struct RobustSpec {
  int scenarios = 0;              // 0 = the nominal scenario only
  std::uint64_t seed = 1;         // the scenario set
  std::string score = "mean";     // mean | cvar10 (the mean of the worst 10 %, at least one)
  bool trajectories = false;      // the set is the four trajectories (trajectory=all)
};

struct PvtolSpec {
  ScenarioSpec scenario;
  LoopSetup setup;                 // controller, fixed gains (Table 1 by default), constants, weights
  std::vector<std::string> tuned;  // gains in the decision vector, in order
  RobustSpec robust;
};

/// The §12 metrics as a named list (the keys of `simulate --json` and of result files).
std::vector<Metric> metric_list(const Metrics& m);

/// Names of the gains a preset tunes (§13): "all" (12 gains) or "paper" (b1, b2, b3).
std::vector<std::string> preset_gains(const std::string& preset);

/// On the closed-loop layer: the decision vector is the tuned gains (with their §13 box), the
/// default and reference point is Table 1 ("table1"), and report() gives the §12 metrics, the
/// time series of every state, signal and input, and the paper-style figures.
class PvtolProblem final : public closed_loop::ClosedLoopProblem {
 public:
  /// Validates the spec (InputError naming the field).
  explicit PvtolProblem(PvtolSpec spec);

  std::string name() const override;
  /// What a request wants: J at x (the nominal run's, or with robust scenarios their mean or
  /// CVaR) with exact capping (docs/optimizers.md, "Capping": the
  /// nominal run stops once its J exceeds the cap; robust scores stop after the scenario that
  /// proves the score exceeds it — the mean's and the CVaR's values over the scenarios so far
  /// are lower bounds of the final ones), the least-squares residuals for Ceres refinement
  /// (simulate_residuals; nominal scenario only, so not offered when the cost is robust) and
  /// report()'s metric values.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  /// The batch in lockstep SIMD lanes on closed_loop::simd_path() (problems/pvtol/dispatch.cpp):
  /// costs, residuals (simulate_residuals_batch) and metrics (the nominal run's and every robust
  /// scenario's, each as one batch), bit for bit evaluate_point's column by column.
  void evaluate_batch(const BatchRequest& request) const override;

  /// All metrics of the nominal run at x.
  Metrics metrics(std::span<const double> x) const;
  /// The robust score of the J values of the scenarios (mean or CVaR per the spec).
  double robust_score(std::vector<double> costs) const;
  std::size_t scenario_count() const { return robust_.size(); }
  /// The full gain set used at x (fixed gains plus the tuned ones).
  Gains gains_at(std::span<const double> x) const;
  /// The decision vector of the spec's base gains (Table 1 by default).
  std::vector<double> base_point() const;
  std::vector<double> default_point() const override { return base_point(); }
  PointReport report(std::span<const double> x, std::size_t every = 1, bool with_series = true) const override;
  std::vector<SeriesLayout> series_layout() const override;
  std::vector<std::string> metric_names() const override;

  const PvtolSpec& spec() const { return spec_; }
  const Scenario& scenario() const { return *scenario_; }

 private:
  PvtolSpec spec_;
  std::shared_ptr<const Scenario> scenario_;
  std::vector<double Gains::*> members_;
  struct RobustCase {  // one sampled scenario and the constants with its tau
    std::shared_ptr<const Scenario> scenario;
    LoopSetup setup;
  };
  std::vector<RobustCase> robust_;
  // problems/pvtol/robust.cpp
  static std::vector<RobustCase> robust_cases(const PvtolSpec& spec);  // InputError for a bad RobustSpec
  double cost(std::span<const double> x, double cap) const;  // the request's f, capped
  void cost_batch(const BatchRequest& request) const;          // the costs of the columns, in lanes
  void metric_batch(const BatchRequest& request) const;        // their metrics, in lanes
  void residual_batch(const BatchRequest& request) const;      // their residuals, in lanes
  /// The robust score of each gain set (f[j], done[j] as its scenarios ran), capped at caps[j]
  /// when given: one lockstep batch per scenario, for a batch and for one point alike.
  void robust_costs(std::span<const Gains> gains, std::span<const double> caps, const BatchControl& control,
                    closed_loop::SimdPath path, std::span<double> f, std::span<unsigned char> done) const;
  /// A lower bound of robust_score over all the scenarios from the costs of the first ones
  /// (the same sums in the same order: never above the final score in floating point).
  double robust_lower_bound(std::vector<double> costs) const;
  /// The channels of the series "scenarios" (one row per scenario of a robust cost).
  static std::vector<std::string> scenario_channels();
  /// The metrics a robust cost adds after "cost" (scenario statistics; with trajectory=all
  /// also each trajectory's), in report order.
  std::vector<std::string> scenario_metric_names() const;
  void add_scenario_report(std::span<const double> x, const Metrics& nominal, bool with_series, PointReport& rep) const;
  /// The report's metrics of a robust cost from the nominal run and every scenario's (none when
  /// the point is infeasible): the robust score as "cost", then the scenario statistics.
  std::vector<Metric> robust_metrics(const Metrics& nominal, const std::vector<Metrics>& cases) const;
  /// report()'s metrics: the nominal run's list and, with a robust cost, robust_metrics spliced
  /// in (the score as "cost", the statistics after it). report() and the batch path both.
  std::vector<Metric> report_metrics(const Metrics& nominal, const std::vector<Metrics>& cases) const;
  static bool all_finite(std::span<const double> x);
  static Metrics nonfinite_metrics();  // the metrics of a point with a non-finite gain
};

}  // namespace gaintune::pvtol
