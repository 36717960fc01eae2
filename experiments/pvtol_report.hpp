#pragma once
// Shared reporting of PVTOL runs: metrics as a table and as JSON (keys documented in
// docs/pvtol.md), cost-weight parsing.
#include <nlohmann/json.hpp>

#include "analysis/table.hpp"
#include "core/parse.hpp"
#include "problems/pvtol/scenario.hpp"
#include "problems/pvtol/simulator.hpp"

namespace gaintune::cli {

/// Sets w_e, w_u, w_tv or settle_band; InputError naming the allowed keys otherwise.
void set_weight(pvtol::CostWeights& weights, const KeyValue& kv);

/// Metrics as a JSON object (non-finite values become null).
nlohmann::json metrics_json(const pvtol::Metrics& m);
/// Gains as a JSON object name -> value.
nlohmann::json gains_json(const pvtol::Gains& g);
/// One run: configuration, gains and metrics.
nlohmann::json run_json(const pvtol::ScenarioSpec& spec, const pvtol::LoopSetup& setup, const pvtol::Metrics& m);
/// Metrics as a two-column table.
analysis::Table metrics_table(const pvtol::Metrics& m);

}  // namespace gaintune::cli
