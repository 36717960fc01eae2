// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/params.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::pvtol {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Table 1 values and the §13 tuning box.
constexpr std::array<ParamInfo, 12> kGains{{
    {"w11", 6.5, 0.5, 20.0, true, "W of eq. (31), x row, diagonal"},
    {"w12", 0.5, -5.0, 5.0, true, "W of eq. (31), x row, coupling (sym(W) must be PD)"},
    {"w21", 0.5, -5.0, 5.0, true, "W of eq. (31), y row, coupling (sym(W) must be PD)"},
    {"w22", 6.5, 0.5, 20.0, true, "W of eq. (31), y row, diagonal"},
    {"k01", 1.5, 0.6, 5.0, true, "switching gain, x (eq. 31; should exceed sup|psi1|)"},
    {"k02", 1.5, 0.6, 5.0, true, "switching gain, y (eq. 31; should exceed sup|psi2|)"},
    {"a1", 3.0, 0.5, 10.0, true, "sliding surface slope, x (eq. 29)"},
    {"a2", 4.0, 0.5, 10.0, true, "sliding surface slope, y (eq. 29)"},
    {"b1", 9.0, 0.5, 20.0, true, "second attitude control, reaching gain (eq. 33)"},
    {"b2", 6.8, 0.5, 30.0, true, "attitude stiffness (eq. 33 and first control)"},
    {"b3", 7.3, 0.5, 30.0, true, "attitude damping (eq. 33 and first control)"},
    {"eps", 0.2, 0.01, 1.0, true, "boundary layer of sat_eps (eq. 25) [interpretation]"},
}};

constexpr std::array<ParamInfo, 17> kConstants{{
    {"tau", 0.01, 0.0, 1.0, false, "input coupling of the plant (eq. 6, Table 1)"},
    {"u1_max", 1e9, 0.0, kInf, false, "thrust limit: u1 in [0, u1_max]"},
    {"u2_max", kInf, 0.0, kInf, false, "torque limit |u2| <= u2_max (inf = off)"},
    {"L", 2.0, 0.0, kInf, false, "observer: bound on |psi'| (Levant gains)"},
    {"om_c1", 2.0, 0.0, kInf, false, "observer gain Om1 = om_c1 L^(1/3)"},
    {"om_c2", 2.12, 0.0, kInf, false, "observer gain Om2 = om_c2 L^(2/3)"},
    {"om_c3", 1.1, 0.0, kInf, false, "observer gain Om3 = om_c3 L"},
    {"e0", 0.05, 0.0, kInf, false, "HOB: enter the second control when e <= e0"},
    {"e_exit", 2.0, 1.0, kInf, false, "HOB: leave it when e > e_exit e0 (hysteresis)"},
    {"sigma1", 1.0, 0.0, kInf, false, "eq. (33) threshold on |eta1|"},
    {"kappa", 4.0, 0.0, kInf, false, "first attitude control bandwidth factor"},
    {"wf", 50.0, 0.0, kInf, false, "attitude command filter: triple pole at -wf"},
    {"fy_min", 0.1, 1e-6, kInf, false, "thrust vectoring: minimum vertical force (> 0)"},
    {"K1", 0.6, 0.0, kInf, false, "SMC/ISMC switching gain, x"},
    {"K2", 0.35, 0.0, kInf, false, "SMC/ISMC switching gain, y"},
    {"c", 0.5, 0.0, kInf, false, "ISMC: sliding dynamics double pole at -c a"},
    {"disturbance", 1.0, 0.0, 100.0, false, "scale of the disturbances psi1, psi2 (0 = none)"},
}};

// The §12 cost weights and the settling band.
constexpr std::array<ParamInfo, 4> kWeights{{
    {"w_e", 1.0, 0.0, kMaxWeight, false, "cost weight of ITAE / TF^2"},
    {"w_u", 1e-3, 0.0, kMaxWeight, false, "cost weight of the effort about hover / TF"},
    {"w_tv", 1e-4, 0.0, kMaxWeight, false, "cost weight of TV(u1) + TV(u2) / TF"},
    {"settle_band", 0.05, 0.0, kMaxSettleBand, false, "settling time: last t with ep > settle_band"},
}};

std::vector<std::string> names_of(std::span<const ParamInfo> infos) {
  std::vector<std::string> names;
  for (const auto& info : infos) names.emplace_back(info.name);
  return names;
}

}  // namespace

std::string_view to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::hob: return "hob";
    case ControllerKind::smc: return "smc";
    case ControllerKind::ismc: return "ismc";
  }
  return "?";
}

std::string_view to_string(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::circle: return "circle";
    case TrajectoryKind::spiral_circle: return "spiral_circle";
    case TrajectoryKind::eight: return "eight";
    case TrajectoryKind::spiral_eight: return "spiral_eight";
  }
  return "?";
}

ControllerKind parse_controller(std::string_view name) {
  for (auto kind : kAllControllers)
    if (to_string(kind) == name) return kind;
  throw InputError("controller: unknown " + quote_text(name) + " (allowed: hob, smc, ismc)");
}

TrajectoryKind parse_trajectory(std::string_view name) {
  for (auto kind : kAllTrajectories)
    if (to_string(kind) == name) return kind;
  throw InputError("trajectory: unknown " + quote_text(name) +
                   " (allowed: circle, spiral_circle, eight, spiral_eight)");
}

std::span<const ParamInfo> gain_catalogue() { return kGains; }
std::span<const ParamInfo> constant_catalogue() { return kConstants; }
std::span<const ParamInfo> weight_catalogue() { return kWeights; }

double& weight_ref(CostWeights& w, std::string_view name) {
  if (name == "w_e") return w.w_e;
  if (name == "w_u") return w.w_u;
  if (name == "w_tv") return w.w_tv;
  if (name == "settle_band") return w.settle_band;
  throw InputError("weight: unknown " + quote_text(name) + " (allowed: " + join(names_of(kWeights)) + ")");
}

std::optional<ParamInfo> find_param(std::string_view name) {
  for (const auto& info : kGains)
    if (info.name == name) return info;
  for (const auto& info : kConstants)
    if (info.name == name) return info;
  return std::nullopt;
}

double Gains::*gain_member(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, double Gains::*>, 12> kMembers{{
      {"w11", &Gains::w11}, {"w12", &Gains::w12}, {"w21", &Gains::w21}, {"w22", &Gains::w22},
      {"k01", &Gains::k01}, {"k02", &Gains::k02}, {"a1", &Gains::a1},   {"a2", &Gains::a2},
      {"b1", &Gains::b1},   {"b2", &Gains::b2},   {"b3", &Gains::b3},   {"eps", &Gains::eps},
  }};
  for (const auto& [n, member] : kMembers)
    if (n == name) return member;
  throw InputError("gain: unknown " + quote_text(name) + " (allowed: " + join(names_of(kGains)) + ")");
}

double& gain_ref(Gains& g, std::string_view name) { return g.*gain_member(name); }


double& constant_ref(Constants& c, std::string_view name) {
  if (name == "tau") return c.tau;
  if (name == "u1_max") return c.u1_max;
  if (name == "u2_max") return c.u2_max;
  if (name == "L") return c.L;
  if (name == "om_c1") return c.om_c1;
  if (name == "om_c2") return c.om_c2;
  if (name == "om_c3") return c.om_c3;
  if (name == "e0") return c.e0;
  if (name == "e_exit") return c.e_exit;
  if (name == "sigma1") return c.sigma1;
  if (name == "kappa") return c.kappa;
  if (name == "wf") return c.wf;
  if (name == "fy_min") return c.fy_min;
  if (name == "K1") return c.K1;
  if (name == "K2") return c.K2;
  if (name == "c") return c.c;
  if (name == "disturbance") return c.disturbance_scale;
  throw InputError("parameter: unknown " + quote_text(name) + " (allowed: " + join(names_of(kConstants)) + ")");
}

}  // namespace gaintune::pvtol
