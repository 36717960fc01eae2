// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/problem.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "problems/closed_loop/parameters.hpp"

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

PvtolProblem::PvtolProblem(PvtolSpec spec) : spec_(std::move(spec)) {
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
  robust_ = robust_cases(spec_);  // problems/pvtol/robust.cpp
  Capabilities caps = capabilities();
  caps.capping = true;
  caps.residuals = robust_.empty() ? pvtol::residual_count(*scenario_) : 0;
  // The signal grids of the nominal scenario and of every robust one.
  caps.memory_bytes = static_cast<double>(1 + robust_.size()) * scenario_bytes(scenario_->horizon(), scenario_->dt());
  caps.reference_points = {{"table1", "the paper's Table 1 gains (the spec's base gains)", base_point()}};
  declare(std::move(caps));
}

bool PvtolProblem::all_finite(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

Metrics PvtolProblem::nonfinite_metrics() {  // a non-finite gain is infeasible, never NaN downstream
  Metrics m;
  m.infeasible = true;
  m.penalty = kNonFinitePenalty;
  m.cost = kInfeasibleBase + m.penalty;
  return m;
}

void PvtolProblem::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!request.f.empty()) request.f[0] = cost(x, request.cap);
  if (!request.r.empty()) {
    if (residual_count() == 0) throw std::logic_error("problem '" + name() + "' offers no residuals with robust scenarios");
    LoopSetup setup = spec_.setup;
    setup.gains = gains_at(x);
    simulate_residuals(*scenario_, setup, request.r);
  }
  if (!request.metrics.empty()) metrics_from_report(x, request.metrics);
}

double PvtolProblem::cost(std::span<const double> x, double cap) const {
  const Gains g = gains_at(x);
  // Infeasible points are not simulated and keep their own tier, as in the nominal cost.
  if (!all_finite(x)) return nonfinite_metrics().cost;
  if (robust_.empty()) {
    LoopSetup setup = spec_.setup;
    setup.gains = g;
    return simulate(*scenario_, setup, cap).cost;
  }
  // The robust batch (robust_costs) of this one point, at width 1.
  double f = 0.0;
  unsigned char done = 0;
  const double caps[] = {cap};
  robust_costs(std::span(&g, 1), cap < HUGE_VAL ? std::span<const double>(caps) : std::span<const double>(), BatchControl{},
               closed_loop::SimdPath::scalar, std::span(&f, 1), std::span(&done, 1));
  return f;
}

std::string PvtolProblem::name() const {
  return "pvtol:controller=" + std::string(to_string(spec_.setup.controller)) +
         ",trajectory=" + (spec_.robust.trajectories ? std::string("all") : std::string(to_string(spec_.scenario.trajectory.kind)));
}

Gains PvtolProblem::gains_at(std::span<const double> x) const {
  if (x.size() != members_.size()) {
    throw InputError("gain vector: " + std::to_string(x.size()) + " values given, " +
                     std::to_string(members_.size()) + " expected (" + join(spec_.tuned) + ")");
  }
  Gains g = spec_.setup.gains;
  for (std::size_t i = 0; i < x.size(); ++i) g.*members_[i] = x[i];
  return g;
}


Metrics PvtolProblem::metrics(std::span<const double> x) const {
  LoopSetup setup = spec_.setup;
  setup.gains = gains_at(x);
  if (!all_finite(x)) return nonfinite_metrics();
  return simulate(*scenario_, setup);
}

std::vector<double> PvtolProblem::base_point() const {
  std::vector<double> x;
  for (auto member : members_) x.push_back(spec_.setup.gains.*member);
  return x;
}

namespace {

/// The PVTOL problem's parameters: the choices below plus the cost weights and every constant
/// of the specification, each from its catalogue entry (problems/pvtol/params.cpp).
struct PvtolParams {
  // Defaults from the model's own structs (params.hpp): no second copy here.
  std::string controller{pvtol::to_string(pvtol::LoopSetup{}.controller)};
  std::string trajectory{pvtol::to_string(pvtol::TrajectoryParams{}.kind)};
  std::string gains = "all";
  pvtol::SimOptions sim;
  pvtol::CostWeights weights;
  pvtol::Constants constants;
  int scenarios = 0, scenario_seed = 1;
  std::string robust = "mean";
  static const OptionTable<PvtolParams>& table() {
    static const auto t = [] {
      auto t = OptionTable<PvtolParams>("problem pvtol")
                   .choice("controller", &PvtolParams::controller, {"hob", "smc", "ismc"}, "controller")
                   .choice("trajectory", &PvtolParams::trajectory, {"circle", "spiral_circle", "eight", "spiral_eight", "all"},
                           "reference trajectory (all: J over the four, each one's metrics; docs/pvtol.md)")
                   .text("gains", &PvtolParams::gains, "tuned gains: all (12), paper (b1+b2+b3) or names joined by '+'")
                   .real("horizon", [](PvtolParams& p) -> double& { return p.sim.horizon; }, 1e-3, 1e4, "simulated time TF [s]")
                   .real("dt", [](PvtolParams& p) -> double& { return p.sim.dt; }, 1e-5, 0.1, "RK4 step [s]");
      closed_loop::add_parameters(t, pvtol::weight_catalogue(),
                                  [](PvtolParams& p, const std::string& n) -> double& { return pvtol::weight_ref(p.weights, n); });
      closed_loop::add_parameters(t, pvtol::constant_catalogue(), [](PvtolParams& p, const std::string& n) -> double& {
        return pvtol::constant_ref(p.constants, n);
      });
      t.integer("scenarios", &PvtolParams::scenarios, 0, pvtol::kMaxScenarios,
                "robust cost over this many sampled scenarios (0 = the nominal one; 5.8 MB each at 30 s; docs/pvtol.md)")
          .integer("scenario_seed", &PvtolParams::scenario_seed, 0, 2000000000, "seed of the scenario set")
          .choice("robust", &PvtolParams::robust, {"mean", "cvar10"}, "robust score: mean of J, or mean of the worst 10 %");
      return t;
    }();
    return t;
  }
};

std::unique_ptr<Problem> make_pvtol(const std::vector<KeyValue>& kvs) {
  PvtolParams p;
  PvtolParams::table().set_all(p, kvs);
  pvtol::PvtolSpec spec;
  spec.setup.controller = pvtol::parse_controller(p.controller);
  const bool all = p.trajectory == "all";
  if (all && p.scenarios > 0)
    throw InputError("problem pvtol: trajectory=all and scenarios=" + std::to_string(p.scenarios) +
                     " exclude each other (the set is the four trajectories or sampled scenarios)");
  spec.scenario.trajectory.kind = all ? pvtol::TrajectoryKind::circle : pvtol::parse_trajectory(p.trajectory);
  spec.scenario.sim = p.sim;
  spec.setup.constants = p.constants;
  spec.setup.weights = p.weights;
  spec.robust = {p.scenarios, static_cast<std::uint64_t>(p.scenario_seed), p.robust, all};
  if (p.gains == "all" || p.gains == "paper") {
    spec.tuned = pvtol::preset_gains(p.gains);
  } else {
    spec.tuned = split(p.gains, '+');
    for (const auto& g : spec.tuned) pvtol::gain_member(g);  // InputError naming the gains
  }
  return std::make_unique<pvtol::PvtolProblem>(spec);
}

/// The signal grids a PVTOL problem will hold: (1 + scenarios) x three grids of horizon / dt
/// samples (5.8 MB per scenario at 30 s and dt = 1 ms).
double pvtol_memory(const std::map<std::string, std::string>& v) {
  // Only values inside their allowed ranges are estimated: a bad one is the builder's to name.
  const auto value = [&](const std::string& name) -> std::optional<double> {
    try {
      const double x = parse_double(v.at(name), name);
      for (const auto& s : PvtolParams::table().schema())
        if (s.name == name && !(x >= s.lower && x <= s.upper)) return std::nullopt;
      return x;
    } catch (const InputError&) {
      return std::nullopt;
    }
  };
  const auto horizon = value("horizon"), dt = value("dt");
  auto scenarios = value("scenarios");
  if (!horizon || !dt || !scenarios) return 0.0;
  if (v.count("trajectory") && v.at("trajectory") == "all") scenarios = static_cast<double>(pvtol::kAllTrajectories.size());
  return (1.0 + *scenarios) * pvtol::scenario_bytes(*horizon, *dt);
}

/// The constants one controller ignores: refused when given (unless at their default, as
/// earlier canonical specs list them) and left out of the canonical spec (docs/pvtol.md).
std::string pvtol_applies_to(const std::string& param, const std::map<std::string, std::string>& v) {
  const std::string& c = v.at("controller");
  if ((param == "e0" || param == "e_exit" || param == "sigma1") && c != "hob") return "controller=hob";
  if ((param == "K1" || param == "K2") && c == "hob") return "controller=smc, ismc";
  if (param == "c" && c != "ismc") return "controller=ismc";
  return "";
}

ProblemEntry pvtol_problem_entry() {
  ProblemEntry e{"pvtol", "PVTOL closed loop, gains -> tuning cost J (docs/pvtol.md)", PvtolParams::table().schema(), make_pvtol};
  e.memory_estimate = pvtol_memory;
  e.applies_to = pvtol_applies_to;
  e.metric_goals = true;  // require=, objectives=, reference= (core/goals.hpp)
  return e;
}
const ProblemRegistrar pvtol_entry{pvtol_problem_entry()};

}  // namespace
}  // namespace gaintune::pvtol
