#pragma once
// The tuning rules a control engineer tries first, computed from the plant:
//   Ziegler–Nichols step response (1942), from the tangent FOTD model;
//   Ziegler–Nichols frequency response (1942), from the ultimate gain Ku and period Tu
//     (PI: kp = 0.45 Ku, Ti = Tu / 1.2; PID: kp = 0.6 Ku, Ti = Tu / 2, Td = Tu / 8);
//   AMIGO (Åström & Hägglund 2004), from the same FOTD model;
//   SIMC (Skogestad 2003) with tau_c = theta, from the half-rule FOTD (PI) or SOTD (PID) model.
// All return parallel-form gains (kp, ki, kd).
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/plant.hpp"

namespace gaintune::linear_loop {

struct RuleGains {
  double kp, ki, kd;
};

RuleGains ziegler_nichols(const Fotd& m, bool pid);
RuleGains ziegler_nichols_ultimate(double ku, double tu, bool pid);
RuleGains amigo(const Fotd& m, bool pid);
RuleGains simc(const Plant::HalfRule& m, bool pid);

}  // namespace gaintune::linear_loop
