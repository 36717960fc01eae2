#pragma once
// Every constant of the PVTOL closed loop as a named parameter with the specification's
// default (docs/pvtol.md, ../shared/design/pvtol-control.md). Section numbers "§n" refer to
// that specification; "eq. (n)" to the paper (Mousavi et al. 2021).
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gaintune::pvtol {

enum class ControllerKind { hob, smc, ismc };
enum class TrajectoryKind { circle, spiral_circle, eight, spiral_eight };

std::string_view to_string(ControllerKind kind);
std::string_view to_string(TrajectoryKind kind);
/// Throw InputError naming the allowed values.
ControllerKind parse_controller(std::string_view name);
TrajectoryKind parse_trajectory(std::string_view name);
inline constexpr std::array kAllControllers{ControllerKind::hob, ControllerKind::smc, ControllerKind::ismc};
inline constexpr std::array kAllTrajectories{TrajectoryKind::circle, TrajectoryKind::spiral_circle,
                                             TrajectoryKind::eight, TrajectoryKind::spiral_eight};

/// The 12 tunable gains (§13, Table 1 of the paper; eps is ours).
struct Gains {
  double w11 = 6.5, w12 = 0.5, w21 = 0.5, w22 = 6.5;  // W of eq. (31)
  double k01 = 1.5, k02 = 1.5;                        // switching gains of eq. (31)
  double a1 = 3.0, a2 = 4.0;                          // sliding surfaces, eq. (29)
  double b1 = 9.0, b2 = 6.8, b3 = 7.3;                // attitude laws, eq. (33)
  double eps = 0.2;                                   // boundary layer of sat_eps, eq. (25) [I]
};

/// Fixed, non-tuned constants (§13 "fixed non-paper defaults", §1, §6, §9, §10).
struct Constants {
  double tau = 0.01;             // §1, Table 1
  double u1_max = 1e9;           // §1: u1 in [0, u1_max]
  double u2_max = std::numeric_limits<double>::infinity();  // §1: optional |u2| limit, off
  double L = 2.0;                // §6: bound on |psi'| used by the observer gains
  double om_c1 = 2.0, om_c2 = 2.12, om_c3 = 1.1;  // §6: Levant's non-recursive gains
  double e0 = 0.05, e_exit = 2.0;  // §9: mode switching with hysteresis
  double sigma1 = 1.0;           // §9: eq. (33) threshold
  double kappa = 4.0;            // §9: first attitude control
  double wf = 50.0;              // §9: command filter pole
  double fy_min = 0.1;           // §8: minimum vertical thrust component
  double K1 = 0.6, K2 = 0.35;    // §10: SMC/ISMC switching gains
  double c = 0.5;                // §10: ISMC sliding-dynamics pole ratio
  double disturbance_scale = 1.0;  // §4: psi1, psi2 are multiplied by this (0 = none)
};

/// Reference trajectory of §3.
struct TrajectoryParams {
  TrajectoryKind kind = TrajectoryKind::spiral_eight;
  double ramp_time = 30.0;  // TF of §3: the amplitude ramps from A0 to A1 over this time
};

/// Time grid and termination (§11, §12).
struct SimOptions {
  double horizon = 30.0;  // TF
  double dt = 1e-3;
  double envelope = 100.0;  // divergence when |x| + |y| > envelope
};

/// The tiers of J (§12), named once and used by the code and the tests. For every weight in
/// [0, kMaxWeight]: a feasible run costs less than kSoftCost + 710 (see compress_cost), a
/// diverged run kFailureBase + kFailureSpan (TF - t_fail) / TF, a structurally infeasible point
/// kInfeasibleBase + its penalty (at most kMaxPenalty); so feasible < diverged < infeasible.
inline constexpr double kFailureBase = 1e6;
inline constexpr double kFailureSpan = 1e4;
inline constexpr double kInfeasibleBase = 2e6;
inline constexpr double kStructuralUnit = 1e5;     // per violated sign condition of §12
inline constexpr double kNonFinitePenalty = 1e6;   // a gain that is inf or NaN
inline constexpr double kMaxPenalty = 1e12;        // structural penalties are capped (finite J)
inline constexpr double kSoftCost = 1e5;           // feasible J above this is compressed
inline constexpr double kMaxWeight = 1e12;         // range of w_e, w_u, w_tv
inline constexpr double kMaxSettleBand = 1e3;      // range of settle_band

/// Feasible J as the optimizers see it: J itself up to kSoftCost (every value we have ever
/// tabulated), kSoftCost + log1p(J - kSoftCost) above, kSoftCost + log(DBL_MAX) for an
/// overflowed (inf) or NaN sum. Strictly increasing and finite, and always below kFailureBase,
/// however large the weights or the control effort (§12 leaves J unbounded; deviation: docs/pvtol.md).
double compress_cost(double j);

/// Weights of the tuning cost J (§12).
struct CostWeights {
  double w_e = 1.0, w_u = 1e-3, w_tv = 1e-4;
  double settle_band = 0.05;  // settling time: last t with ep > settle_band (§12)
};

/// One entry of the parameter catalogue: used by `gaintune list`, `--gains`/`--param` parsing
/// and the cost's variable names and bounds.
struct ParamInfo {
  std::string_view name;
  double default_value;
  double lower;  // box for tuning (gains) or validity range (constants)
  double upper;
  bool tunable;
  std::string_view help;
};

/// All 12 gains, in the order of the cost's `gains = all` preset.
std::span<const ParamInfo> gain_catalogue();
/// All fixed constants.
std::span<const ParamInfo> constant_catalogue();
/// The catalogue entry for a gain or constant; nullopt if unknown.
std::optional<ParamInfo> find_param(std::string_view name);

/// Pointer to the gain named `name`; InputError naming the allowed names if unknown.
double Gains::*gain_member(std::string_view name);
/// Read/write a gain by name; InputError naming the allowed names if unknown.
double& gain_ref(Gains& gains, std::string_view name);
double gain_value(const Gains& gains, std::string_view name);
double& constant_ref(Constants& constants, std::string_view name);

/// Sets a gain or constant from text (name=value); validates the value against the
/// catalogue range for constants (gains may leave the tuning box; the cost penalises
/// structurally infeasible ones). Throws InputError.
void set_param(Gains& gains, Constants& constants, std::string_view name, double value);

}  // namespace gaintune::pvtol
