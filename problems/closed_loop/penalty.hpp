#pragma once
// The tiers of a closed-loop cost, shared by every closed-loop problem: for any configuration a
// finite value, and always  feasible run < diverged run < structurally infeasible point.
//   feasible:    J itself up to kSoftCost, compressed above (compress_cost): < kSoftCost + 710
//   diverged:    kFailureBase + kFailureSpan (TF - t_fail) / TF: earlier failure costs more
//   infeasible:  kInfeasibleBase + penalty (penalty <= kMaxPenalty), not simulated
// PVTOL's specification (§12) defined these; they are the layer's now (docs/problems.md).
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <cmath>
#include <limits>

namespace gaintune::closed_loop {

inline constexpr double kFailureBase = 1e6;
inline constexpr double kFailureSpan = 1e4;
inline constexpr double kInfeasibleBase = 2e6;
inline constexpr double kStructuralUnit = 1e5;    // per violated structural condition
inline constexpr double kNonFinitePenalty = 1e6;  // a parameter that is inf or NaN
inline constexpr double kMaxPenalty = 1e12;       // structural penalties are capped (finite J)
inline constexpr double kSoftCost = 1e5;          // feasible J above this is compressed
inline constexpr double kMaxWeight = 1e12;        // range of cost weights

/// Feasible J as the optimizers see it: J itself up to kSoftCost, kSoftCost + log1p(J -
/// kSoftCost) above, kSoftCost + log(DBL_MAX) for an overflowed (inf) or NaN sum. Strictly
/// increasing, finite, and always below kFailureBase.
inline double compress_cost(double j) {
  if (!(j <= std::numeric_limits<double>::max())) return kSoftCost + std::log(std::numeric_limits<double>::max());
  return j <= kSoftCost ? j : kSoftCost + std::log1p(j - kSoftCost);
}

/// The cost of a run that diverged at t_fail of a horizon TF.
inline double failure_cost(double t_fail, double horizon) {
  return kFailureBase + kFailureSpan * (horizon - t_fail) / horizon;
}

/// The cost of a structurally infeasible point (not simulated): capped, NaN-safe.
inline double infeasible_cost(double penalty) {
  return kInfeasibleBase + (std::isnan(penalty) ? kMaxPenalty : std::min(penalty, kMaxPenalty));
}

}  // namespace gaintune::closed_loop
