#pragma once
// Every constant of the PVTOL closed loop as a named parameter with the specification's
// default (docs/pvtol.md, docs/design/pvtol-control.md). Section numbers "§n" refer to
// that specification; "eq. (n)" to the paper (Mousavi et al. 2021).
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "problems/closed_loop/parameters.hpp"
#include "problems/closed_loop/penalty.hpp"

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

/// The tiers of J (§12) are the closed-loop layer's (problems/closed_loop/penalty.hpp): for every
/// weight in [0, kMaxWeight], feasible < kFailureBase <= diverged < kInfeasibleBase <= infeasible.
using closed_loop::compress_cost;
using closed_loop::failure_cost;
using closed_loop::kFailureBase;
using closed_loop::kFailureSpan;
using closed_loop::kInfeasibleBase;
using closed_loop::kMaxPenalty;
using closed_loop::kMaxWeight;
using closed_loop::kNonFinitePenalty;
using closed_loop::kSoftCost;
using closed_loop::kStructuralUnit;
inline constexpr double kMaxSettleBand = 1e3;  // range of settle_band
inline constexpr int kMaxScenarios = 500;  // robust scenarios: each holds its signal grids (5.8 MB at 30 s, dt = 1 ms)

/// Weights of the tuning cost J (§12).
struct CostWeights {
  double w_e = 1.0, w_u = 1e-3, w_tv = 1e-4;
  double settle_band = 0.05;  // settling time: last t with ep > settle_band (§12)
};

/// One entry of the parameter catalogue (the layer's Parameter): used by the problem spec,
/// `gaintune list`, `simulate --point` and the cost's variable names and bounds.
using ParamInfo = closed_loop::Parameter;

/// All 12 gains, in the order of the cost's `gains = all` preset.
std::span<const ParamInfo> gain_catalogue();
/// All fixed constants.
std::span<const ParamInfo> constant_catalogue();
/// The cost weights w_e, w_u, w_tv and settle_band.
std::span<const ParamInfo> weight_catalogue();
/// The catalogue entry for a gain or constant; nullopt if unknown.
std::optional<ParamInfo> find_param(std::string_view name);

/// Pointer to the gain named `name`; InputError naming the allowed names if unknown.
double Gains::*gain_member(std::string_view name);
/// Read/write a gain by name; InputError naming the allowed names if unknown.
double& gain_ref(Gains& gains, std::string_view name);
double& constant_ref(Constants& constants, std::string_view name);
double& weight_ref(CostWeights& weights, std::string_view name);

}  // namespace gaintune::pvtol
