#pragma once
// A scenario is everything of a closed-loop run that does not depend on the controller: the
// time grid and the reference and disturbance signals on it. It is computed once per cost
// object and shared read-only by every evaluation (and every thread), so the hot loop does no
// trigonometry for signals. Three grids, because RK4 evaluates at t_k, t_k + h/2 and t_k + h,
// and t_k + h is not always t_{k+1} = (k+1) h in the last bit.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <cstddef>
#include <mutex>
#include <vector>

#include "problems/closed_loop/time_grid.hpp"
#include "problems/pvtol/disturbance.hpp"
#include "problems/pvtol/params.hpp"

namespace gaintune::pvtol {

/// Reference and disturbance at one time; T = double, or SIMD lanes of several loops
/// (problems/closed_loop/lanes.hpp) that may each be at their own time.
template <class T>
struct SignalsOf {
  T xd, xd1, xd2;
  T yd, yd1, yd2;
  T psi1, psi2;
};
using Signals = SignalsOf<double>;

struct ScenarioSpec {
  TrajectoryParams trajectory;
  SimOptions sim;
  double disturbance_scale = 1.0;
  DisturbanceShape shape;                     // §4's signals by default
  double offset_x = -0.5, offset_y = -0.5;    // initial position minus the reference's (§5)
};

/// One scenario of the Monte-Carlo set: the disturbance shape, the coupling tau and the initial
/// offset (docs/pvtol.md, "Scenarios"). Distributions, around §4/§5 and the nominal tau:
///   a1, a2, a_gust, b1, b2, b_gust: nominal x U(0.5, 1.5);  p1, p2, q1, q2: nominal + U(-pi, pi);
///   gust_start: U(4, 20) s (the gust ends by 27 s);  tau: nominal x 2^U(-1, 1);
///   offset: radius U(0, 1), angle U(0, 2 pi)  (nominal: 0.71 at 225 degrees).
struct ScenarioDraw {
  DisturbanceShape shape;
  double tau = 0.01;
  double offset_x = -0.5, offset_y = -0.5;
};
/// Draws 0..count-1 of the set `seed`; draw k depends only on (seed, k), so a larger set
/// starts with the smaller one (common random numbers across candidates and set sizes).
std::vector<ScenarioDraw> sample_scenarios(std::size_t count, std::uint64_t seed, double nominal_tau);

/// Bytes the signal grids of one scenario hold (three grids of N + 1 samples): what a cost
/// object allocates per scenario, for the memory estimate made before it is built.
double scenario_bytes(double horizon, double dt);

class Scenario {
 public:
  /// Validates the spec (InputError naming the field) and fills the grids, or with
  /// `lazy` leaves them to the first prepare(): a Monte-Carlo cost object of hundreds of
  /// scenarios is built (and checked, e.g. when a suite file is loaded) without computing
  /// signals it may never use.
  explicit Scenario(const ScenarioSpec& spec, bool lazy = false);
  Scenario(const Scenario&) = delete;
  Scenario& operator=(const Scenario&) = delete;

  /// Fills the grids once (thread-safe; cheap after the first call). Every simulation entry
  /// point (simulator.hpp) calls it; at(), mid() and end() need it done.
  void prepare() const;

  const ScenarioSpec& spec() const { return spec_; }
  /// The time grid (the closed-loop layer's): N = TF / dt; samples are k = 0..N.
  const closed_loop::TimeGrid& grid() const { return grid_t_; }
  std::size_t steps() const { return grid_t_.steps(); }
  double dt() const { return grid_t_.dt(); }
  double horizon() const { return grid_t_.horizon(); }
  /// t_k = k dt (computed, never accumulated).
  double time(std::size_t k) const { return grid_t_.time(k); }
  /// First sample index with t_k >= TF/2 (§15 "second half").
  std::size_t second_half_start() const { return grid_t_.second_half_start(); }

  const Signals& at(std::size_t k) const { return grid_[k]; }        // t_k, k = 0..N
  const Signals& mid(std::size_t k) const { return grid_mid_[k]; }   // t_k + h/2, k = 0..N-1
  const Signals& end(std::size_t k) const { return grid_end_[k]; }   // t_k + h,   k = 0..N-1

  /// Signals at an arbitrary time (used for the grids and by tests).
  Signals signals(double t) const;

 private:
  void fill() const;
  ScenarioSpec spec_;
  closed_loop::TimeGrid grid_t_;
  mutable std::once_flag filled_;
  mutable std::vector<Signals> grid_, grid_mid_, grid_end_;
};

}  // namespace gaintune::pvtol
