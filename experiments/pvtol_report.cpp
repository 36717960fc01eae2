#include "experiments/pvtol_report.hpp"

#include <cmath>

#include "core/error.hpp"
#include "experiments/run_io.hpp"

namespace gaintune::cli {
namespace {

struct MetricField {
  const char* key;
  double pvtol::Metrics::*member;
  const char* help;
};
constexpr MetricField kFields[] = {
    {"cost", &pvtol::Metrics::cost, "tuning cost J (spec §12)"},
    {"rms_error", &pvtol::Metrics::rms_error, "RMS position error, second half"},
    {"max_error", &pvtol::Metrics::max_error, "max position error, second half"},
    {"settling_time", &pvtol::Metrics::settling_time, "last t with error > 0.05"},
    {"itae", &pvtol::Metrics::itae, "sum t ep dt"},
    {"effort", &pvtol::Metrics::effort, "sum (u1^2 + u2^2) dt"},
    {"effort_dev", &pvtol::Metrics::effort_dev, "sum ((u1-1)^2 + u2^2) dt"},
    {"tv_u1", &pvtol::Metrics::tv_u1, "total variation of u1"},
    {"tv_u2", &pvtol::Metrics::tv_u2, "total variation of u2"},
    {"tv_u1_half", &pvtol::Metrics::tv_u1_half, "total variation of u1, second half"},
    {"tv_u2_half", &pvtol::Metrics::tv_u2_half, "total variation of u2, second half"},
    {"max_u2_half", &pvtol::Metrics::max_u2_half, "max |u2|, second half"},
    {"mode2_fraction", &pvtol::Metrics::mode2_fraction, "fraction of samples in the second control"},
    {"t_fail", &pvtol::Metrics::t_fail, "time of divergence (0 if none)"},
    {"penalty", &pvtol::Metrics::penalty, "structural feasibility penalty"},
};

}  // namespace

void set_weight(pvtol::CostWeights& w, const KeyValue& kv) {
  if (kv.key != "w_e" && kv.key != "w_u" && kv.key != "w_tv" && kv.key != "settle_band")
    throw InputError("--weight: unknown " + quote_text(kv.key) + " (allowed: w_e, w_u, w_tv, settle_band)");
  const double v = kv.key == "settle_band" ? parse_double_in(kv.value, "--weight settle_band", 0.0, pvtol::kMaxSettleBand)
                                           : parse_double_in(kv.value, "--weight " + kv.key, 0.0, pvtol::kMaxWeight);
  if (kv.key == "w_e") w.w_e = v;
  else if (kv.key == "w_u") w.w_u = v;
  else if (kv.key == "w_tv") w.w_tv = v;
  else w.settle_band = v;
}

nlohmann::json metrics_json(const pvtol::Metrics& m) {
  nlohmann::json j;
  j["failed"] = m.failed;
  j["infeasible"] = m.infeasible;
  j["samples"] = m.samples;
  for (const auto& f : kFields) j[f.key] = json_number(m.*f.member);
  return j;
}

nlohmann::json gains_json(const pvtol::Gains& g) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& info : pvtol::gain_catalogue()) j[std::string(info.name)] = pvtol::gain_value(g, info.name);
  return j;
}

nlohmann::json run_json(const pvtol::ScenarioSpec& spec, const pvtol::LoopSetup& setup, const pvtol::Metrics& m) {
  nlohmann::json j;
  j["controller"] = std::string(pvtol::to_string(setup.controller));
  j["trajectory"] = std::string(pvtol::to_string(spec.trajectory.kind));
  j["horizon"] = spec.sim.horizon;
  j["dt"] = spec.sim.dt;
  j["disturbance_scale"] = spec.disturbance_scale;
  j["weights"] = {{"w_e", setup.weights.w_e}, {"w_u", setup.weights.w_u}, {"w_tv", setup.weights.w_tv},
                  {"settle_band", setup.weights.settle_band}};
  j["gains"] = gains_json(setup.gains);
  j["metrics"] = metrics_json(m);
  return j;
}

analysis::Table metrics_table(const pvtol::Metrics& m) {
  analysis::Table t({"metric", "value", "meaning"}, {false, true, false});
  t.add_row({"status", m.infeasible ? "infeasible" : (m.failed ? "diverged" : "ok"), "infeasible gains are not simulated"});
  for (const auto& f : kFields) t.add_row({f.key, analysis::format_number(m.*f.member, 10), f.help});
  return t;
}

}  // namespace gaintune::cli
