#include "problems/pvtol/scenario.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "problems/pvtol/disturbance.hpp"
#include "problems/pvtol/trajectory.hpp"

namespace gaintune::pvtol {

Scenario::Scenario(const ScenarioSpec& spec) : spec_(spec) {
  const double dt = spec.sim.dt, tf = spec.sim.horizon;
  if (!(dt > 0.0) || !(dt <= 0.1)) throw InputError("dt: " + format_exact(dt) + " outside (0, 0.1]");
  if (!(tf > 0.0) || !(tf <= 1e4)) throw InputError("horizon: " + format_exact(tf) + " outside (0, 10000]");
  const double n = std::round(tf / dt);
  if (std::abs(n * dt - tf) > 1e-9 * tf) {
    throw InputError("horizon: " + format_exact(tf) + " is not a whole number of steps dt = " + format_exact(dt));
  }
  if (n > 1e7)  // three grids of 64-byte samples: 10^7 steps is already ~2 GB
    throw InputError("horizon/dt: " + std::to_string(static_cast<long long>(n)) + " steps, at most 10000000 allowed");
  if (!(spec.trajectory.ramp_time > 0.0)) throw InputError("ramp_time: must be > 0");
  if (!(spec.sim.envelope > 0.0)) throw InputError("envelope: must be > 0");
  if (!(spec.disturbance_scale >= 0.0) || !std::isfinite(spec.disturbance_scale))
    throw InputError("disturbance_scale: must be finite and >= 0");
  steps_ = static_cast<std::size_t>(n);
  grid_.resize(steps_ + 1);
  grid_mid_.resize(steps_);
  grid_end_.resize(steps_);
  const double h = dt;
  for (std::size_t k = 0; k <= steps_; ++k) {
    const double t = time(k);
    grid_[k] = signals(t);
    if (k < steps_) {
      grid_mid_[k] = signals(t + h / 2);
      grid_end_[k] = signals(t + h);
    }
  }
  second_half_ = steps_ + 1;
  for (std::size_t k = 0; k <= steps_; ++k) {
    if (time(k) >= tf / 2) {
      second_half_ = k;
      break;
    }
  }
}

Signals Scenario::signals(double t) const {
  const Reference r = reference(spec_.trajectory, t);
  const Disturbance d = disturbance(t, spec_.disturbance_scale);
  return {r.xd, r.xd1, r.xd2, r.yd, r.yd1, r.yd2, d.psi1, d.psi2};
}

}  // namespace gaintune::pvtol
