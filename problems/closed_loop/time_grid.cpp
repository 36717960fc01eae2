#include "problems/closed_loop/time_grid.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace gaintune::closed_loop {

TimeGrid::TimeGrid(double dt, double horizon, double max_dt, double max_horizon, std::size_t max_steps,
                   const std::string& dt_key, const std::string& horizon_key)
    : dt_(dt), horizon_(horizon) {
  if (!(dt > 0.0) || !(dt <= max_dt)) throw InputError(dt_key + ": " + format_exact(dt) + " outside (0, " + format_exact(max_dt) + "]");
  if (!(horizon > 0.0) || !(horizon <= max_horizon))
    throw InputError(horizon_key + ": " + format_exact(horizon) + " outside (0, " + format_exact(max_horizon) + "]");
  if (dt > horizon)
    throw InputError(dt_key + ": " + format_exact(dt) + " is longer than the horizon " + format_exact(horizon) + " (a step fits in it)");
  const double n = std::round(horizon / dt);
  if (!(n <= static_cast<double>(max_steps)))  // before the cast: 1e-300 would give 1e300 steps
    throw InputError(dt_key + ": " + format_exact(dt) + " gives " + format_exact(n) + " steps over the horizon " + format_exact(horizon) +
                     ", at most " + std::to_string(max_steps) + " allowed (a larger dt or a shorter horizon)");
  if (std::abs(n * dt - horizon) > 1e-9 * horizon)
    throw InputError(horizon_key + ": " + format_exact(horizon) + " is not a whole number of steps " + dt_key + " = " +
                     format_exact(dt));
  steps_ = static_cast<std::size_t>(n);
  second_half_ = steps_ + 1;
  for (std::size_t k = 0; k <= steps_; ++k) {
    if (time(k) >= horizon / 2) {
      second_half_ = k;
      break;
    }
  }
}

std::size_t TimeGrid::whole_steps(double duration, const std::string& key) const {
  const double n = std::round(duration / dt_);
  if (!(duration >= 0.0) || std::abs(n * dt_ - duration) > 1e-9 * std::max(duration, dt_))
    throw InputError(key + ": " + format_exact(duration) + " is not a whole number of steps dt = " + format_exact(dt_));
  return static_cast<std::size_t>(n);
}

}  // namespace gaintune::closed_loop
