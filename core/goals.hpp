#pragma once
// Requirements and objectives on a problem's own metrics (docs/multiobjective.md): the spec keys
//   require=METRIC<BOUND+METRIC>BOUND...   hard requirements (metric at most / at least bound)
//   objectives=METRIC+METRIC...            a vector of objectives (all minimised)
//   reference=V+V...                       the hypervolume's reference point (objectives)
// on every problem whose report has metrics (the closed loops: pvtol, pid). A requirement
// becomes the inequality constraint normalised as MATLAB's systune normalises its hard goals,
// metric / bound - 1 <= 0 (1 - metric / bound for "at least"; metric - bound when bound <= 0),
// handled by the feasibility rules and NLopt's native constraints like any other. The problem's
// own constraints come first. Without objectives the cost stays the problem's own.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaintune {

struct Requirement {
  std::string metric;
  bool at_most = true;  // metric <= bound; else metric >= bound
  double bound = 0.0;
  /// "rms_error<0.0033" (the spec's text, bound in shortest round-trip form).
  std::string text() const;
  /// The normalised constraint value (<= 0 when met); for an infinite metric -1 when it is on
  /// the bound's side (+inf and "at least", -inf and "at most"), else +inf; +inf for NaN.
  double constraint(double value) const;
};

struct MetricGoals {
  std::vector<Requirement> require;
  std::vector<std::string> objectives;
  std::vector<double> reference;  // empty: from the problem's reference points
  bool empty() const { return require.empty() && objectives.empty() && reference.empty(); }
};

/// The largest product of (1 + |r_k|) a hypervolume reference point may have: fronts inside its
/// box then have a finite hypervolume (a reference of 1e155 per objective would overflow it).
inline constexpr double kMaxReferenceVolume = 1e300;
/// InputError naming `what` when the reference point's box is past kMaxReferenceVolume.
void check_reference_volume(std::span<const double> reference, const std::string& what);

/// The spec keys' texts ("" = not given) -> goals; InputError naming `what` and the key.
MetricGoals parse_metric_goals(const std::string& require, const std::string& objectives, const std::string& reference,
                               const std::string& what);
/// The canonical texts of the three keys (empty when not set), for the problem's spec.
std::vector<std::pair<std::string, std::string>> canonical_goal_keys(const MetricGoals& goals);

/// The decision view (docs/multiobjective.md): among the points of a front, the one that meets
/// every requirement `pick` (the require= syntax, on the objective names) with the least value
/// of the objective `least` (empty: the first); the first listed wins ties.
struct Decision {
  std::vector<Requirement> pick;
  std::vector<std::size_t> at;  // the objective index of each pick
  std::size_t least = 0;        // index of the objective minimised
  std::string least_name;        // its name
};
/// Parses and checks a decision against the objective names; InputError naming `what`,
/// `pick_key` / `least_key` and the allowed names.
Decision parse_decision(const std::string& pick, const std::string& least, const std::vector<std::string>& objectives,
                        const std::string& what, const std::string& pick_key, const std::string& least_key);
/// Whether objective vector f meets every pick.
bool meets(const Decision& d, const std::vector<double>& f);
/// The index in `front` (objective vectors) of the decision's point; -1 when none meets it.
long decide(const Decision& d, const std::vector<std::vector<double>>& front);

/// `inner` with requirements and objectives on its report's metrics. InputError if it has no
/// report, names a metric it does not have (listing those it has), or gives a reference of the
/// wrong size or without objectives.
std::unique_ptr<Problem> with_metric_goals(std::unique_ptr<Problem> inner, MetricGoals goals);

}  // namespace gaintune
