#include "problems/linear_loop/rules.hpp"

#include <algorithm>

namespace gaintune::linear_loop {

RuleGains ziegler_nichols(const Fotd& m, bool pid) {
  const double a = m.K * m.L / m.T;  // the tangent's intercept
  if (!pid) {
    const double kp = 0.9 / a;
    return {kp, kp / (3.0 * m.L), 0.0};
  }
  const double kp = 1.2 / a;
  return {kp, kp / (2.0 * m.L), kp * 0.5 * m.L};
}

RuleGains ziegler_nichols_ultimate(double ku, double tu, bool pid) {
  if (!pid) return {0.45 * ku, 0.54 * ku / tu, 0.0};
  return {0.6 * ku, 1.2 * ku / tu, 0.075 * ku * tu};
}

RuleGains amigo(const Fotd& m, bool pid) {
  const double K = m.K, L = m.L, T = m.T;
  if (!pid) {
    const double kp = 0.15 / K + (0.35 - L * T / ((L + T) * (L + T))) * T / (K * L);
    const double ti = 0.35 * L + 13.0 * L * T * T / (T * T + 12.0 * L * T + 7.0 * L * L);
    return {kp, kp / ti, 0.0};
  }
  const double kp = (0.2 + 0.45 * T / L) / K;
  const double ti = (0.4 * L + 0.8 * T) / (L + 0.1 * T) * L;
  const double td = 0.5 * L * T / (0.3 * L + T);
  return {kp, kp / ti, kp * td};
}

RuleGains simc(const Plant::HalfRule& m, bool pid) {
  // tau_c = theta ("tight control"): Kc = tau1 / (K (tau_c + theta)), tauI = min(tau1, 4 (tau_c + theta)).
  const double kc = m.tau1 / (m.K * 2.0 * m.theta);
  const double ti = std::min(m.tau1, 8.0 * m.theta);
  if (!pid || m.tau2 <= 0.0) return {kc, kc / ti, 0.0};
  // Series (cascade) form with tauD = tau2, converted to the parallel form.
  const double td = m.tau2;
  return {kc * (1.0 + td / ti), kc / ti, kc * td};
}

}  // namespace gaintune::linear_loop
