#include "problems/pvtol/trajectory.hpp"

#include <cmath>
#include <numbers>

namespace gaintune::pvtol {

TrajectoryShape shape_of(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::circle: return {1.0, 1.0, 10.0, false};
    case TrajectoryKind::spiral_circle: return {1.5, 0.5, 10.0, false};
    case TrajectoryKind::eight: return {1.5, 1.5, 15.0, true};
    case TrajectoryKind::spiral_eight: return {1.5, 0.5, 15.0, true};
  }
  return {1.0, 1.0, 10.0, false};
}

Reference reference(const TrajectoryParams& params, double t) {
  const TrajectoryShape s = shape_of(params.kind);
  const double w = 2.0 * std::numbers::pi / s.period;
  const double Ad = (s.A1 - s.A0) / params.ramp_time;  // A'
  const double A = s.A0 + Ad * t;
  double gx, gx1, gx2, gy, gy1, gy2;
  if (!s.gerono) {
    const double c = std::cos(w * t), sn = std::sin(w * t);
    gx = c, gx1 = -w * sn, gx2 = -w * w * c;
    gy = sn, gy1 = w * c, gy2 = -w * w * sn;
  } else {
    const double sn = std::sin(w * t), c = std::cos(w * t);
    const double s2 = std::sin(2.0 * w * t), c2 = std::cos(2.0 * w * t);
    gx = sn, gx1 = w * c, gx2 = -w * w * sn;
    gy = 0.5 * s2, gy1 = w * c2, gy2 = -2.0 * w * w * s2;
  }
  // xd' = A' gx + A gx';  xd'' = 2 A' gx' + A gx''  (A'' = 0)
  return {A * gx, Ad * gx + A * gx1, 2.0 * Ad * gx1 + A * gx2,
          A * gy, Ad * gy + A * gy1, 2.0 * Ad * gy1 + A * gy2};
}

}  // namespace gaintune::pvtol
