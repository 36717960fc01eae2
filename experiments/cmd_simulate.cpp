// `gaintune simulate`: one closed-loop run, its time series and its metrics.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/table.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "experiments/cli.hpp"
#include "experiments/pvtol_report.hpp"
#include "problems/pvtol/cost.hpp"

namespace gaintune::cli {
namespace {

struct SimulateArgs {
  std::string controller = "hob";
  std::string trajectory = "spiral_eight";
  std::vector<std::string> gains, params, weights;
  double horizon = 30.0, dt = 1e-3;
  bool no_disturbance = false, json = false;
  std::string out;
  std::uint64_t every = 1;
};

/// Parses a list of k=v flags; a key given twice is refused.
std::vector<KeyValue> parse_list(const std::vector<std::string>& texts, const std::string& flag) {
  std::vector<KeyValue> kvs;
  for (const auto& text : texts) kvs.push_back(parse_key_value(text, flag));
  check_unique_keys(kvs, flag);
  return kvs;
}

pvtol::LoopSetup build_setup(const SimulateArgs& a) {
  pvtol::LoopSetup setup;
  setup.controller = pvtol::parse_controller(a.controller);
  for (const auto& kv : parse_list(a.gains, "--gains")) {
    pvtol::gain_member(kv.key);  // InputError naming the 12 gains if kv.key is not one
    pvtol::set_param(setup.gains, setup.constants, kv.key, parse_double(kv.value, "--gains " + kv.key));
  }
  for (const auto& kv : parse_list(a.params, "--param")) {
    const auto info = pvtol::find_param(kv.key);
    if (!info) pvtol::set_param(setup.gains, setup.constants, kv.key, 0.0);  // InputError naming the parameters
    if (info->tunable) throw InputError("--param " + kv.key + ": is a gain, set it with --gains");
    // The validity range of the constant; "inf" where the range is unbounded (u2_max = inf is "no limit").
    pvtol::set_param(setup.gains, setup.constants, kv.key,
                     parse_double_in(kv.value, "--param " + kv.key, info->lower, info->upper));
  }
  for (const auto& kv : parse_list(a.weights, "--weight")) set_weight(setup.weights, kv);
  if (a.no_disturbance) setup.constants.disturbance_scale = 0.0;
  return setup;
}

int run_simulate(const SimulateArgs& a, std::ostream& out) {
  pvtol::ScenarioSpec spec;
  spec.trajectory.kind = pvtol::parse_trajectory(a.trajectory);
  spec.sim.horizon = a.horizon;
  spec.sim.dt = a.dt;
  const pvtol::LoopSetup setup = build_setup(a);
  spec.disturbance_scale = setup.constants.disturbance_scale;
  if (!a.out.empty()) {  // before the run: a refused target fails fast
    ensure_directory(std::filesystem::absolute(a.out).parent_path(), "--out");
    check_output_file(a.out, "--out");
  }
  const pvtol::Scenario scenario(spec);
  std::vector<pvtol::Sample> series;
  const pvtol::Metrics m = a.out.empty() ? pvtol::simulate(scenario, setup)
                                         : pvtol::simulate(scenario, setup, series, a.every);
  if (!a.out.empty())
    write_file_atomic(a.out, [&](std::ostream& os) { pvtol::write_series_csv(os, series); }, "--out");

  if (a.json) {
    out << run_json(spec, setup, m).dump() << "\n";
    return 0;
  }
  out << "controller " << a.controller << ", trajectory " << a.trajectory << ", horizon " << a.horizon
      << " s, dt " << a.dt << ", disturbance " << (spec.disturbance_scale == 0.0 ? "off" : "on") << "\n";
  out << metrics_table(m).text();
  if (!a.out.empty()) out << "time series: " << a.out << " (" << series.size() << " samples)\n";
  return 0;
}

}  // namespace

Action add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Simulate one PVTOL closed loop; print its metrics, write its time series");
  cmd->add_option("--controller", args->controller, "hob | smc | ismc")->capture_default_str();
  cmd->add_option("--trajectory", args->trajectory, "circle | spiral_circle | eight | spiral_eight")
      ->capture_default_str();
  cmd->add_option("--gains", args->gains, "Gain overrides, name=value (see 'gaintune list'); Table 1 otherwise")
      ->type_name("K=V ...");
  cmd->add_option("--param", args->params, "Constant overrides, name=value (see 'gaintune list')")
      ->type_name("K=V ...");
  cmd->add_option("--weight", args->weights, "Cost weights w_e, w_u, w_tv, settle_band as name=value")
      ->type_name("K=V ...");
  add_real_flag(cmd, "--horizon", args->horizon, 1e-3, 1e4, "Simulated time TF in seconds");
  add_real_flag(cmd, "--dt", args->dt, 1e-5, 0.1, "RK4 step in seconds");
  cmd->add_flag("--no-disturbance", args->no_disturbance, "Set psi1 = psi2 = 0");
  cmd->add_option("--out", args->out, "Write the time series as CSV to this file")->type_name("FILE");
  add_uint_flag(cmd, "--every", args->every, 1, 1000000000, "Write every N-th sample (and the last)");
  cmd->add_flag("--json", args->json, "Print the metrics as one JSON object instead of a table");
  return [args](std::ostream& out, std::ostream&) { return run_simulate(*args, out); };
}

}  // namespace gaintune::cli
