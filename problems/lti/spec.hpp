#pragma once
// The parameters of the linear-loop family `lti:` (docs/lti.md), shared by its single-loop and
// two-by-two problems. Internal to the problems library.
#include <string>

#include "core/options.hpp"
#include "problems/linear_loop/loop_metrics.hpp"
#include "problems/linear_loop/plant.hpp"

namespace gaintune::lti {

/// family=: none (num/den) or a plant family of the Åström–Hägglund batch.
inline std::vector<std::string> families_or_none() {
  std::vector<std::string> out{"none"};
  const auto& names = linear_loop::family_names();
  out.insert(out.end(), names.begin(), names.end());
  return out;
}

struct LtiSpec {
  std::string plant, family = "none";
  double T = 1.0, L = 1.0, alpha = 0.5;
  int n = 4;
  std::string num = "1", den = "1+4+6+4+1";
  double delay = 0.0;
  std::string controller = "pid";
  std::string mimo = "diagonal";
  double N = 10.0, b = 1.0;
  double dt = 0.0, horizon = 0.0;
  std::string cost = "iae_load";
  double settle_band = 0.02;
  int frequencies = 400, pade = 6;
  double kp_max = 0.0, ki_max = 0.0, kd_max = 0.0;
  double u_max = 0.0, rate_max = 0.0, tt = -1.0;
  bool integrator = false;

  static const OptionTable<LtiSpec>& table() {
    static const auto t = [] {
      auto t = OptionTable<LtiSpec>("problem lti");
      t.path("plant", &LtiSpec::plant, "a plant file (TOML: num/den, zeros/poles/gain or A/B/C, and delay; docs/lti.md) instead of num, den, delay")
            .choice("family", &LtiSpec::family, families_or_none(),
                    "a plant of the PID problem's Astrom-Hagglund batch instead of num/den (docs/pid.md): fotd, sotd (T, L), lag (n), "
                    "fourpole, rhpzero (alpha)")
            .real("T", &LtiSpec::T, 1e-3, 1e4, "family fotd, sotd: lag time constant")
            .real("L", &LtiSpec::L, 0.0, 1e3, "family fotd, sotd: delay")
            .integer("n", &LtiSpec::n, 1, 8, "family lag: order of 1/(1+s)^n")
            .real("alpha", &LtiSpec::alpha, 0.0, 10.0, "family fourpole: ratio (0, 1]; rhpzero: zero time constant (0, 10]")
            .text("num", &LtiSpec::num, "plant numerator, coefficients highest power first joined by + (1, or -1+1 for 1 - s)")
            .text("den", &LtiSpec::den, "plant denominator, highest power first (1+4+6+4+1 = (s+1)^4); deg num < deg den")
            .real("delay", &LtiSpec::delay, 0.0, 1e4, "input delay L, s (a whole number of steps dt)")
            .choice("mimo", &LtiSpec::mimo, {"diagonal", "decoupled", "full"},
                    "a 2 x 2 plant file (docs/lti.md, MIMO): diagonal = one loop per channel (input i drives output i), decoupled = "
                    "the same behind the static decoupler G(0)^-1, full = u = Kp e + Ki int e with full 2 x 2 gain matrices (controller=pi)")
            .choice("controller", &LtiSpec::controller, {"pi", "pid", "pid2", "leadlag", "tf2", "sf"},
                    "PI (kp, ki), PID (kp, ki, kd): u = kp (b r - y) + ki int(r - y) + kd s/(1 + s Tf) (c r - y), Tf = kd/(kp N), c = 0; "
                    "pid2: also b, c tuned in [0, 1]; leadlag: u = k (1 + s T1)/(1 + s T2) (r - y); tf2: u = (b2 s^2 + b1 s + b0)/(s^2 + a1 s + a0) (r - y), "
                    "coefficients in units of Theta; sf: u = kr r - K x (+ ki int(r - y)), a state-space plant's state fed back (docs/lti.md)")
            .boolean("integrator", &LtiSpec::integrator, "sf: an integrator of r - y (gain ki) instead of the static pre-gain kr");
      linear_loop::add_law_options(t, &LtiSpec::N, &LtiSpec::b)
            .real("dt", &LtiSpec::dt, 0.0, 1e4, "sampling step, s (0 = auto: horizon / 2000, the delay whole steps)")
            .real("horizon", &LtiSpec::horizon, 0.0, 1e7, "simulated time, s (0 = auto: 20 Theta, docs/lti.md)")
            .choice("cost", &LtiSpec::cost, {"iae_load", "iae_setpoint", "itae_setpoint"},
                    "the objective: IAE of a unit load step at the plant input, or IAE / ITAE of a unit set-point step")
            .real("settle_band", &LtiSpec::settle_band, 1e-6, 0.5, "settling band, fraction of the final value")
            .integer("frequencies", &LtiSpec::frequencies, 50, 100000, "points of the log frequency grid")
            .integer("pade", &LtiSpec::pade, 1, 10, "Pade order of the delay in the closed-loop poles")
            .real("kp_max", &LtiSpec::kp_max, 0.0, 1e12, "upper bound of kp (0 = auto: 3 x Ziegler-Nichols)")
            .real("ki_max", &LtiSpec::ki_max, 0.0, 1e12, "upper bound of ki (0 = auto)")
            .real("kd_max", &LtiSpec::kd_max, 0.0, 1e12, "upper bound of kd (0 = auto)");
      linear_loop::add_actuator_options(t, &LtiSpec::u_max, &LtiSpec::rate_max, &LtiSpec::tt);
      return t;
    }();
    return t;
  }
};


}  // namespace gaintune::lti
