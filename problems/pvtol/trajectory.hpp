#pragma once
// Reference trajectories of §3 with analytic first and second derivatives.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include "problems/pvtol/params.hpp"

namespace gaintune::pvtol {

/// Reference position and its derivatives at one time.
struct Reference {
  double xd, xd1, xd2;  // xd, xd', xd''
  double yd, yd1, yd2;
};

struct TrajectoryShape {
  double A0, A1, period;
  bool gerono;  // false: circle (cos, sin); true: Gerono lemniscate (sin, 0.5 sin 2wt)
};

/// The §3 table.
TrajectoryShape shape_of(TrajectoryKind kind);

/// xd = A(t) gx(t), A(t) = A0 + A' t (§3).
Reference reference(const TrajectoryParams& params, double t);

}  // namespace gaintune::pvtol
