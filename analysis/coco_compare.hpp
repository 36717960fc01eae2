#pragma once
// The report against the field (docs/bbob.md, "Against the field"): a suite's runs on COCO's
// bbob and bbob-biobj functions next to COCO's reference algorithms "best 2009" (bbob) and
// "best 2016" (bbob-biobj), as COCO's post-processing (cocopp) compares them: per function and
// dimension the ERT of every optimizer at cocopp's table targets and its ratio to the
// reference's, per function group the geometric mean of those ratios, and the runtime ECDFs of
// each group with the reference drawn beside the optimizers. The reference data is COCO's own
// (analysis/data/coco_reference.inc, made by scripts/coco-reference from cocopp's refalgs).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/report.hpp"

namespace gaintune::analysis {

/// COCO's reference ERT of (suite, function, dimension) at `target` (on f - f_opt, or on the
/// hypervolume indicator's difference for bbob-biobj): the evaluations at which the reference
/// algorithm first reached a value at or below the target, with its successes and trials; ert
/// is +inf where it never did. `available` is false where COCO has no data for (function,
/// dimension): dimensions 2, 3, 5, 10, 20, 40 only.
struct ReferenceErt {
  bool available = false;
  double ert = 0.0;
  int successes = 0, trials = 0;
};
ReferenceErt reference_ert(const std::string& suite, int function, std::size_t dimension, double target);

/// The name of the reference algorithm of a suite ("best 2009", "best 2016").
std::string reference_name(const std::string& suite);

/// The comparison of every run with a `coco` identity and a known optimum, by suite and
/// dimension (the JSON block "coco" of report.json; docs/bbob.md). `optimizer_order` orders
/// the optimizers. Empty when no run qualifies.
nlohmann::json coco_comparison(const std::vector<RunRecord>& runs, const std::vector<std::string>& optimizer_order);

}  // namespace gaintune::analysis
