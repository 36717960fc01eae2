// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/params.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::pvtol {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A catalogue entry with the field it sets: each parameter's name is written here once, and
/// the spec, the listing, the docs and the by-name accessors below all read this table.
template <class S>
struct Entry {
  ParamInfo info;
  double S::*member;
};

template <class S, std::size_t N>
constexpr std::array<ParamInfo, N> infos(const std::array<Entry<S>, N>& table) {
  std::array<ParamInfo, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = table[i].info;
  return out;
}


// Table 1 values and the §13 tuning box.
constexpr std::array<Entry<Gains>, 12> kGainsTable{{
    {{"w11", 6.5, 0.5, 20.0, true, "W of eq. (31), x row, diagonal"}, &Gains::w11},
    {{"w12", 0.5, -5.0, 5.0, true, "W of eq. (31), x row, coupling (sym(W) must be PD)"}, &Gains::w12},
    {{"w21", 0.5, -5.0, 5.0, true, "W of eq. (31), y row, coupling (sym(W) must be PD)"}, &Gains::w21},
    {{"w22", 6.5, 0.5, 20.0, true, "W of eq. (31), y row, diagonal"}, &Gains::w22},
    {{"k01", 1.5, 0.6, 5.0, true, "switching gain, x (eq. 31; should exceed sup|psi1|)"}, &Gains::k01},
    {{"k02", 1.5, 0.6, 5.0, true, "switching gain, y (eq. 31; should exceed sup|psi2|)"}, &Gains::k02},
    {{"a1", 3.0, 0.5, 10.0, true, "sliding surface slope, x (eq. 29)"}, &Gains::a1},
    {{"a2", 4.0, 0.5, 10.0, true, "sliding surface slope, y (eq. 29)"}, &Gains::a2},
    {{"b1", 9.0, 0.5, 20.0, true, "second attitude control, reaching gain (eq. 33)"}, &Gains::b1},
    {{"b2", 6.8, 0.5, 30.0, true, "attitude stiffness (eq. 33 and first control)"}, &Gains::b2},
    {{"b3", 7.3, 0.5, 30.0, true, "attitude damping (eq. 33 and first control)"}, &Gains::b3},
    {{"eps", 0.2, 0.01, 1.0, true, "boundary layer of sat_eps (eq. 25) [interpretation]"}, &Gains::eps},
}};
constexpr auto kGains = infos(kGainsTable);

constexpr std::array<Entry<Constants>, 17> kConstantsTable{{
    {{"tau", 0.01, 0.0, 1.0, false, "input coupling of the plant (eq. 6, Table 1)"}, &Constants::tau},
    {{"u1_max", 1e9, 0.0, kInf, false, "thrust limit: u1 in [0, u1_max]"}, &Constants::u1_max},
    {{"u2_max", kInf, 0.0, kInf, false, "torque limit |u2| <= u2_max (inf = off)"}, &Constants::u2_max},
    {{"L", 2.0, 0.0, kInf, false, "observer: bound on |psi'| (Levant gains)"}, &Constants::L},
    {{"om_c1", 2.0, 0.0, kInf, false, "observer gain Om1 = om_c1 L^(1/3)"}, &Constants::om_c1},
    {{"om_c2", 2.12, 0.0, kInf, false, "observer gain Om2 = om_c2 L^(2/3)"}, &Constants::om_c2},
    {{"om_c3", 1.1, 0.0, kInf, false, "observer gain Om3 = om_c3 L"}, &Constants::om_c3},
    {{"e0", 0.05, 0.0, kInf, false, "HOB: enter the second control when e <= e0"}, &Constants::e0},
    {{"e_exit", 2.0, 1.0, kInf, false, "HOB: leave it when e > e_exit e0 (hysteresis)"}, &Constants::e_exit},
    {{"sigma1", 1.0, 0.0, kInf, false, "HOB: eq. (33) threshold on |eta1|"}, &Constants::sigma1},
    {{"kappa", 4.0, 0.0, kInf, false, "first attitude control bandwidth factor"}, &Constants::kappa},
    {{"wf", 50.0, 0.0, kInf, false, "attitude command filter: triple pole at -wf"}, &Constants::wf},
    {{"fy_min", 0.1, 1e-6, kInf, false, "thrust vectoring: minimum vertical force (> 0)"}, &Constants::fy_min},
    {{"K1", 0.6, 0.0, kInf, false, "SMC/ISMC switching gain, x"}, &Constants::K1},
    {{"K2", 0.35, 0.0, kInf, false, "SMC/ISMC switching gain, y"}, &Constants::K2},
    {{"c", 0.5, 0.0, kInf, false, "ISMC: sliding dynamics double pole at -c a"}, &Constants::c},
    {{"disturbance", 1.0, 0.0, 100.0, false, "scale of the disturbances psi1, psi2 (0 = none)"}, &Constants::disturbance_scale},
}};
constexpr auto kConstants = infos(kConstantsTable);

// The §12 cost weights and the settling band.
constexpr std::array<Entry<CostWeights>, 4> kWeightsTable{{
    {{"w_e", 1.0, 0.0, kMaxWeight, false, "cost weight of ITAE / TF^2"}, &CostWeights::w_e},
    {{"w_u", 1e-3, 0.0, kMaxWeight, false, "cost weight of the effort about hover / TF"}, &CostWeights::w_u},
    {{"w_tv", 1e-4, 0.0, kMaxWeight, false, "cost weight of TV(u1) + TV(u2) / TF"}, &CostWeights::w_tv},
    {{"settle_band", 0.05, 0.0, kMaxSettleBand, false, "settling time: last t with ep > settle_band"}, &CostWeights::settle_band},
}};
constexpr auto kWeights = infos(kWeightsTable);

std::vector<std::string> names_of(std::span<const ParamInfo> infos) {
  std::vector<std::string> names;
  for (const auto& info : infos) names.emplace_back(info.name);
  return names;
}

/// The field of `name` in `table`; InputError naming `what` and the allowed names if unknown.
template <class S, std::size_t N>
double S::*member_of(const std::array<Entry<S>, N>& table, std::string_view name, const char* what) {
  for (const auto& e : table)
    if (e.info.name == name) return e.member;
  throw InputError(std::string(what) + ": unknown " + quote_text(name) + " (allowed: " + join(names_of(infos(table))) + ")");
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

double& weight_ref(CostWeights& w, std::string_view name) { return w.*member_of(kWeightsTable, name, "weight"); }

std::optional<ParamInfo> find_param(std::string_view name) {
  for (const auto& info : kGains)
    if (info.name == name) return info;
  for (const auto& info : kConstants)
    if (info.name == name) return info;
  return std::nullopt;
}

double Gains::*gain_member(std::string_view name) { return member_of(kGainsTable, name, "gain"); }

double& gain_ref(Gains& g, std::string_view name) { return g.*gain_member(name); }

double& constant_ref(Constants& c, std::string_view name) { return c.*member_of(kConstantsTable, name, "parameter"); }

}  // namespace gaintune::pvtol
