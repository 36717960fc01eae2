#include "problems/pvtol/cost.hpp"

#include <algorithm>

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

PvtolCost::PvtolCost(CostSpec spec) : spec_(std::move(spec)) {
  if (spec_.tuned.empty()) throw InputError("gains: no gain selected for tuning");
  for (std::size_t i = 0; i < spec_.tuned.size(); ++i) {
    const auto& name = spec_.tuned[i];
    members_.push_back(gain_member(name));
    if (std::count(spec_.tuned.begin(), spec_.tuned.end(), name) > 1)
      throw InputError("gains: " + quote_text(name) + " listed twice");
    const auto info = find_param(name);
    bounds_.lower.push_back(info->lower);
    bounds_.upper.push_back(info->upper);
  }
  const auto& w = spec_.setup.weights;
  for (double v : {w.w_e, w.w_u, w.w_tv})
    if (!(v >= 0.0 && v <= kMaxWeight))
      throw InputError("cost weights: w_e, w_u, w_tv must lie in [0, " + format_exact(kMaxWeight) + "]");
  spec_.scenario.disturbance_scale = spec_.setup.constants.disturbance_scale;
  scenario_ = std::make_shared<const Scenario>(spec_.scenario);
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
  for (double v : x) {
    if (!std::isfinite(v)) {  // a non-finite gain is infeasible, never NaN downstream
      Metrics m;
      m.infeasible = true;
      m.penalty = kNonFinitePenalty;
      m.cost = kInfeasibleBase + m.penalty;
      return m;
    }
  }
  return simulate(*scenario_, setup);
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
