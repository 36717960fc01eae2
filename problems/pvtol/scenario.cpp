#include "problems/pvtol/scenario.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/rng.hpp"
#include "problems/pvtol/disturbance.hpp"
#include "problems/pvtol/trajectory.hpp"

namespace gaintune::pvtol {

// 10^7 steps at most: three grids of 64-byte samples are already ~2 GB.
Scenario::Scenario(const ScenarioSpec& spec, bool lazy)
    : spec_(spec), grid_t_(spec.sim.dt, spec.sim.horizon, 0.1, 1e4, 10000000) {
  if (!(spec.trajectory.ramp_time > 0.0)) throw InputError("ramp_time: must be > 0");
  if (!(spec.sim.envelope > 0.0)) throw InputError("envelope: must be > 0");
  if (!std::isfinite(spec.offset_x) || !std::isfinite(spec.offset_y)) throw InputError("initial offset: must be finite");
  if (!(spec.disturbance_scale >= 0.0) || !std::isfinite(spec.disturbance_scale))
    throw InputError("disturbance_scale: must be finite and >= 0");
  if (!lazy) prepare();
}

void Scenario::prepare() const { std::call_once(filled_, [this] { fill(); }); }

void Scenario::fill() const {
  const std::size_t n = steps();
  grid_.resize(n + 1);
  grid_mid_.resize(n);
  grid_end_.resize(n);
  const double h = dt();
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = time(k);
    grid_[k] = signals(t);
    if (k < n) {
      grid_mid_[k] = signals(t + h / 2);
      grid_end_[k] = signals(t + h);
    }
  }
}

Signals Scenario::signals(double t) const {
  const Reference r = reference(spec_.trajectory, t);
  const Disturbance d = disturbance(t, spec_.disturbance_scale, spec_.shape);
  return {r.xd, r.xd1, r.xd2, r.yd, r.yd1, r.yd2, d.psi1, d.psi2};
}

std::vector<ScenarioDraw> sample_scenarios(std::size_t count, std::uint64_t seed, double nominal_tau) {
  std::vector<ScenarioDraw> draws(count);
  const double pi = std::numbers::pi;
  for (std::size_t k = 0; k < count; ++k) {
    Rng rng(derive_seed(seed, k, Stream::scenario));
    ScenarioDraw& d = draws[k];
    DisturbanceShape& s = d.shape;
    for (double* a : {&s.a1, &s.a2, &s.a_gust, &s.b1, &s.b2, &s.b_gust}) *a *= rng.uniform(0.5, 1.5);
    for (double* p : {&s.p1, &s.p2, &s.q1, &s.q2}) *p += rng.uniform(-pi, pi);
    s.gust_start = rng.uniform(4.0, 20.0);
    d.tau = nominal_tau * std::exp2(rng.uniform(-1.0, 1.0));
    const double r = rng.uniform(0.0, 1.0), angle = rng.uniform(0.0, 2.0 * pi);
    d.offset_x = r * std::cos(angle);
    d.offset_y = r * std::sin(angle);
  }
  return draws;
}

double scenario_bytes(double horizon, double dt) {
  const double steps = dt > 0.0 ? std::round(horizon / dt) : 0.0;
  return 3.0 * (steps + 1.0) * static_cast<double>(sizeof(Signals));
}

}  // namespace gaintune::pvtol
