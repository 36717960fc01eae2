#pragma once
// Closed-loop simulation of the PVTOL with one of the three controllers, and its metrics
// (§11, §12, §15 of the specification).
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <span>
#include <vector>

#include "core/point_report.hpp"
#include "core/problem.hpp"
#include "problems/closed_loop/simd.hpp"
#include "problems/pvtol/params.hpp"
#include "problems/pvtol/scenario.hpp"

namespace gaintune::pvtol {

/// Index of each of the 17 closed-loop states (§11).
enum StateIndex : int {
  kX = 0, kVX, kY, kVY, kTH, kOM,  // plant
  kZ1X, kZ2X, kZ3X, kZ1Y, kZ2Y, kZ3Y,  // observer (§6)
  kTHC, kTHC1, kTHC2,  // attitude command filter (§9)
  kI1, kI2,  // ISMC integrals (§10)
  kStateSize
};

/// Controller and cost configuration of one run.
struct LoopSetup {
  ControllerKind controller = ControllerKind::hob;
  Gains gains;
  Constants constants;
  CostWeights weights;
};

/// Everything §12 reports for one run.
struct Metrics {
  bool infeasible = false;   // structural penalty > 0: not simulated (§15)
  double penalty = 0.0;      // structural feasibility penalty (§12)
  bool failed = false;       // diverged (non-finite state, left the envelope, |th| > pi)
  double t_fail = 0.0;       // time of the state that failed (0 unless failed)
  std::size_t samples = 0;   // samples used for the metrics
  double rms_error = 0.0;    // RMS of ep over the second half
  double max_error = 0.0;    // max of ep over the second half
  double settling_time = 0.0;  // last t with ep > settle_band; +inf on failure
  double itae = 0.0;         // sum t ep dt
  double effort = 0.0;       // sum (u1^2 + u2^2) dt
  double effort_dev = 0.0;   // sum ((u1 - 1)^2 + u2^2) dt
  double tv_u1 = 0.0, tv_u2 = 0.0;            // total variation, whole run
  double tv_u1_half = 0.0, tv_u2_half = 0.0;  // total variation, second half
  double max_u2_half = 0.0;  // max |u2| over the second half
  double mode2_fraction = 0.0;  // fraction of samples in the second control (HOB only)
  double cost = 0.0;         // the tuning cost J (§12), always finite
  bool capped = false;       // stopped once J was known to exceed the cap: cost is a lower bound above it, the rest unset
};

/// Structural feasibility penalty of §12 (0 when feasible).
double structural_penalty(const Gains& gains);
/// Initial closed-loop state of §5 (for tests and logging).
std::vector<double> initial_state(const Scenario& scenario, const LoopSetup& setup);

/// Runs the closed loop; no heap allocation.
Metrics simulate(const Scenario& scenario, const LoopSetup& setup);
/// The same with exact capping: stops once J is known to exceed `cap` (checked every 64 steps)
/// and returns Metrics with capped = true and cost in (cap, J]; otherwise simulate()'s result.
Metrics simulate(const Scenario& scenario, const LoopSetup& setup, double cap);
/// Runs the closed loops of several gain sets (the rest of `setup` shared) on control.threads
/// threads: out[i] = simulate(scenario, setup with gains[i]), bit for bit, whatever the path and
/// thread count. path = scalar simulates one candidate at a time; the others W at a time in
/// SIMD lanes (closed_loop/lockstep.hpp), each lane refilled as soon as its run ends.
/// done[i] = 1 for every run started before control's deadline, 0 for the others.
/// With control.caps, candidate i is capped at caps[i] (as simulate(..., cap)).
void simulate_batch(const Scenario& scenario, const LoopSetup& setup, std::span<const Gains> gains,
                    std::span<Metrics> out, std::span<unsigned char> done, const BatchControl& control,
                    closed_loop::SimdPath path);
/// Runs the closed loop and also records every `every`-th sample (and the last one) into
/// `series`, whose channels are series_channels(): t, the 17 states, the reference and
/// disturbance, u1, u2, s1, s2, th_d, ep, mode.
Metrics simulate(const Scenario& scenario, const LoopSetup& setup, TimeSeries& series, std::size_t every = 1);
std::vector<std::string> series_channels();

/// Number of residuals of simulate_residuals: 3 per sample.
std::size_t residual_count(const Scenario& scenario);
/// Runs the closed loop and writes the least-squares surrogate of the cost into `r`
/// (3 (N+1) entries): per sample sqrt(w_e dt t_k) ep_k / TF and sqrt(w_u dt / TF) (u1 - 1, u2),
/// so |r|^2 = w_e sum t ep^2 dt / TF^2 + w_u effort_dev / TF (ITAE with ep squared; TV is not
/// smooth and left out). A diverged or infeasible run fills the rest of r with equal entries
/// whose squares add up to its cost J, so the surrogate keeps the penalty ordering.
Metrics simulate_residuals(const Scenario& scenario, const LoopSetup& setup, std::span<double> r);
/// simulate_residuals of several gain sets into residuals[i] (each residual_count() long), bit
/// for bit, on `threads` threads: path = scalar one at a time, the others in SIMD lanes as
/// simulate_batch (Ceres's Jacobian batches, problems/pvtol/dispatch.cpp).
void simulate_residuals_batch(const Scenario& scenario, const LoopSetup& setup, std::span<const Gains> gains,
                              std::span<const std::span<double>> residuals, int threads, closed_loop::SimdPath path);


/// Open-loop plant check of §11: plant only, psi = 0, the given inputs, RK4 with dt.
struct OpenLoopState {
  double x, vx, y, vy, th, om;
};
OpenLoopState open_loop_check(double tau, double horizon, double dt);
/// Plant derivative (§1) for given state, inputs and disturbance.
OpenLoopState plant_derivative(const OpenLoopState& s, double u1, double u2, double tau, double psi1, double psi2);

}  // namespace gaintune::pvtol
