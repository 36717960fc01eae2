// `gaintune list`: controllers, trajectories, gains and constants with defaults and bounds.
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/table.hpp"
#include "experiments/cli.hpp"
#include "problems/pvtol/params.hpp"
#include "problems/pvtol/trajectory.hpp"

namespace gaintune::cli {
namespace {

int run_list(bool json, std::ostream& out) {
  using analysis::format_number;
  if (json) {
    nlohmann::json j;
    for (auto k : pvtol::kAllControllers) j["controllers"].push_back(std::string(pvtol::to_string(k)));
    for (auto k : pvtol::kAllTrajectories) j["trajectories"].push_back(std::string(pvtol::to_string(k)));
    auto params = [](std::span<const pvtol::ParamInfo> infos) {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& p : infos)
        arr.push_back({{"name", p.name}, {"default", format_number(p.default_value, 17)},
                       {"lower", format_number(p.lower, 17)}, {"upper", format_number(p.upper, 17)},
                       {"help", p.help}});
      return arr;
    };
    j["gains"] = params(pvtol::gain_catalogue());
    j["constants"] = params(pvtol::constant_catalogue());
    out << j.dump(1) << "\n";
    return 0;
  }
  out << "controllers:\n"
         "  hob   higher-order-observer-based dynamic sliding-mode control (the paper's HOB-DSMC)\n"
         "  smc   conventional sliding-mode control (baseline)\n"
         "  ismc  integral sliding-mode control (baseline)\n\n";
  analysis::Table traj({"trajectory", "shape", "A0", "A1", "period"}, {false, false, true, true, true});
  for (auto k : pvtol::kAllTrajectories) {
    const auto s = pvtol::shape_of(k);
    traj.add_row({std::string(pvtol::to_string(k)), s.gerono ? "Gerono eight" : "circle", format_number(s.A0),
                  format_number(s.A1), format_number(s.period)});
  }
  out << traj.text() << "\n";
  auto table = [&](std::span<const pvtol::ParamInfo> infos, const char* what, const char* lo, const char* hi) {
    analysis::Table t({what, "default", lo, hi, "meaning"}, {false, true, true, true, false});
    for (const auto& p : infos)
      t.add_row({std::string(p.name), format_number(p.default_value), format_number(p.lower), format_number(p.upper),
                 std::string(p.help)});
    out << t.text() << "\n";
  };
  table(pvtol::gain_catalogue(), "gain (--gains)", "tune lower", "tune upper");
  table(pvtol::constant_catalogue(), "constant (--param)", "min", "max");
  return 0;
}

}  // namespace

Action add_list(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("list", "List controllers, trajectories, gains and constants with defaults and bounds");
  cmd->add_flag("--json", *json, "Print as JSON");
  return [json](std::ostream& out, std::ostream&) { return run_list(*json, out); };
}

}  // namespace gaintune::cli
