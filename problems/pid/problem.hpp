#pragma once
// PID tuning on the Åström–Hägglund benchmark batch as an optimisation problem (MIGO's
// problem): minimise the IAE of the response to a unit step load disturbance at the process
// input subject to Ms <= Ms_max (and closed-loop stability), over (kp, ki) for PI or
// (kp, ki, kd) for PID. docs/pid.md. Constraints: c0 = 1 - ms_max / Ms (< 1 for a stable loop,
// = 1 for an unstable one); c1 = 0 for a stable loop, else (RHP poles) + log(-leftmost crossing
// of the negative real axis) >= 1. So every unstable loop violates more than every stable one.
#include <memory>
#include <optional>
#include <string>

#include "problems/closed_loop/problem.hpp"
#include "problems/closed_loop/time_grid.hpp"
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/plant.hpp"
#include "problems/linear_loop/rules.hpp"

namespace gaintune::pid {

// MIGO's problem on the Åström–Hägglund batch: named plants (PlantSpec, Family) of the
// linear-loop layer under its PI/PID controller (docs/pid.md).
using linear_loop::Controller;
using linear_loop::Family;
using linear_loop::FrequencyAnalysis;
using linear_loop::Fotd;
using linear_loop::Plant;
using linear_loop::PlantSpec;
using linear_loop::Robustness;
using linear_loop::RuleGains;
using linear_loop::SampledLoop;

struct PidSpec {
  PlantSpec plant;
  bool pid = true;        // PID (kp, ki, kd) or PI (kp, ki)
  double ms_max = 1.4;    // robustness constraint
  double N = 10.0;        // derivative filter Tf = Td / N
  double b = 1.0;         // set-point weight (report only: the load response does not see it)
  double dt = 0.0;        // 0 = auto: about Theta / 100, the delay a whole number of steps
  double horizon = 0.0;   // 0 = auto: 20 Theta
  int frequencies = 400;  // log grid of the frequency analysis (1e-3 .. 1e3) / Theta
};

class PidProblem final : public closed_loop::ClosedLoopProblem {
 public:
  /// InputError (one line naming the key) for an unsupported plant or setting.
  explicit PidProblem(const PidSpec& spec);
  std::string name() const override;
  /// The cost, the constraints (1 - ms_max/ms and instability) and the metrics.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  /// The batch: the load responses of the stable loops in SIMD lanes (docs/lti.md, "Batches in
  /// lanes"); the values of evaluate_point.
  void evaluate_batch(const BatchRequest& request) const override;
  std::vector<double> default_point() const override;
  PointReport report(std::span<const double> x, std::size_t every = 1, bool with_series = true) const override;
  std::vector<SeriesLayout> series_layout() const override;
  std::vector<std::string> metric_names() const override;

  const Plant& plant() const { return plant_; }
  const PidSpec& spec() const { return spec_; }
  const closed_loop::TimeGrid& grid() const { return grid_; }
  /// The time scale Theta = theta + min(tau1, 8 theta) of the half-rule FOTD model: the grid,
  /// the horizon and the frequency range are in units of it.
  double time_scale() const { return theta_; }
  Controller controller(std::span<const double> x) const;
  const FrequencyAnalysis& frequency() const { return *freq_; }
  const SampledLoop& loop() const { return *loop_; }
  /// The tangent FOTD model the ZN and AMIGO rules use.
  const Fotd& fotd() const { return tangent_; }

 private:
  double constrained_cost(std::span<const double> x, std::span<double> c) const;  // c: 2 entries
  /// The cost and constraints from the frequency analysis and, for a stable loop, the load
  /// response (unused for an unstable one).
  double cost_of(const Robustness& rob, const SampledLoop::Result* load, std::span<double> c) const;

  PidSpec spec_;
  Plant plant_;
  double theta_ = 0.0;
  closed_loop::TimeGrid grid_;
  std::unique_ptr<FrequencyAnalysis> freq_;
  std::unique_ptr<SampledLoop> loop_;
  Fotd tangent_{};
  RuleGains zn_{}, amigo_{}, simc_{};
};

}  // namespace gaintune::pid
