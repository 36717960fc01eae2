// The linear-loop problem (docs/lti.md) in closed form, under the sanitizers too: P control of
// 1/(s+1) (every margin and peak known exactly), the plant-file forms against each other, the
// blocks and the actuator exercised through the registry. The independent numerical reference
// of every metric is tests/python/test_lti_reference.py (scipy).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "problems/lti/model.hpp"

using namespace gaintune;

namespace {

std::map<std::string, double> metrics(const std::string& spec, std::vector<double> x) {
  const auto p = ProblemRegistry::global().make(spec);
  const auto names = p->reporter()->metric_names();
  std::vector<double> v(names.size()), f(1);
  p->evaluate_point(x, PointRequest{.f = f, .metrics = v});
  std::map<std::string, double> out;
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = v[i];
  REQUIRE(out.at("cost") == f[0]);
  return out;
}

}  // namespace

TEST_CASE("lti: P control of 1/(s+1) has its closed-form margins, peaks and step") {
  // L = 2/(s+1): |L| = 1 at w = sqrt(3), pm = 180 - atan(sqrt 3) = 120 deg, no phase crossover
  // (gm = +inf), T = 2/(s+3): Mt = T(0) = 2/3, bandwidth 3 (|T| = (2/3)/sqrt 2), the closed-loop
  // pole -3 (damping 1), the set-point step (2/3)(1 - e^(-3t)): no overshoot, rise ln 9 / 3.
  const auto m = metrics("lti:num=1,den=1+1,controller=pi,kp_max=5,ki_max=5,dt=0.001,horizon=10", {2.0, 0.0});
  CHECK(m.at("wc") == Approx(std::sqrt(3.0)).epsilon(1e-12));
  CHECK(m.at("pm") == Approx(120.0).epsilon(1e-12));
  CHECK(std::isinf(m.at("gm")));
  CHECK(m.at("mt") == Approx(2.0 / 3.0).epsilon(1e-9));
  CHECK(m.at("bandwidth") == Approx(3.0).epsilon(1e-12));
  CHECK(m.at("spectral_abscissa") == Approx(-3.0).epsilon(1e-12));
  CHECK(m.at("damping_min") == Approx(1.0).epsilon(1e-12));
  CHECK(m.at("rhp_poles") == 0.0);
  CHECK(m.at("overshoot") == 0.0);
  CHECK(m.at("rise_time") == Approx(std::log(9.0) / 3.0).margin(0.002));  // within a step or two of dt
  CHECK(m.at("ms") <= 1.0);  // |S| = |1 + jw| / |3 + jw| rises to 1 as w -> inf
  CHECK(m.at("ms") > 0.999);
  CHECK(m.at("cs_peak") == Approx(2.0));  // |C S| -> kp
}

TEST_CASE("lti: one plant in three plant-file forms and a named family is one loop") {
  const std::string dir = GAINTUNE_TEST_DATA_DIR "/lti/";
  const std::vector<double> x{2.4, 0.76, 1.9};
  const auto inline_ = metrics("lti:num=1,den=1+4+6+4+1", x);
  CHECK(metrics("lti:plant=" + dir + "lag4_tf.toml", x) == inline_);
  CHECK(metrics("lti:plant=" + dir + "lag4_zpk.toml", x) == inline_);
  CHECK(metrics("lti:family=lag,n=4", x) == inline_);
  const lti::TransferFunction ss = lti::read_plant_file(dir + "motor_ss.toml", "test");
  REQUIRE(ss.den.size() == 4);
  CHECK(ss.integrators() == 1);
  CHECK(ss.static_gain() == Approx(2.0 / 20.02));
}

TEST_CASE("lti: every block and the actuator evaluate to finite costs and sane metrics") {
  for (const auto& [spec, x] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"lti:controller=pid2", {2.4, 0.76, 1.9, 0.5, 0.3}},
           {"lti:controller=leadlag", {3.0, 2.0, 10.0}},
           {"lti:controller=tf2,delay=0.2", {0.2, 1.0, 0.4, 2.0, 0.0}},
           {"lti:controller=pi,u_max=0.5,rate_max=1", {1.0, 0.4}},
           {"lti:den=1+1-2,controller=pid,kp_max=20,ki_max=20,kd_max=10", {5.0, 2.0, 1.0}}}) {
    INFO(spec);
    const auto m = metrics(spec, x);
    CHECK(std::isfinite(m.at("cost")));
    CHECK(m.at("cost") < 1e5);  // stable: the cost is the load IAE
    CHECK(m.at("rhp_poles") == 0.0);
    CHECK(m.at("ms") >= 1.0 - 1e-3);
  }
  CHECK_THROWS_AS(ProblemRegistry::global().make("lti:num=1+1,den=1+1"), InputError);
}

TEST_CASE("lti: state feedback of a double integrator has its closed-form poles, margins and step") {
  // u = kr r - (4 x1 + 2 x2) on x'' = u: s^2 + 2 s + 4 (wn = 2, zeta = 0.5), kr = 4 for a unit
  // static gain; broken at the input L = (2 s + 4) / s^2: Ms = 2/sqrt 3 at w^2 = 8, pm at
  // w^2 = 2 + sqrt 20; the step overshoots exp(-pi zeta / sqrt(1 - zeta^2)) (16.3 %).
  const std::string dir = GAINTUNE_TEST_DATA_DIR "/lti/";
  const auto m = metrics("lti:plant=" + dir + "double_integrator_ss.toml,controller=sf,kp_max=10,dt=0.001,horizon=15", {4.0, 2.0});
  CHECK(m.at("spectral_abscissa") == Approx(-1.0).epsilon(1e-12));
  CHECK(m.at("damping_min") == Approx(0.5).epsilon(1e-12));
  CHECK(m.at("ms") == Approx(2.0 / std::sqrt(3.0)).epsilon(1e-9));
  const double wc = std::sqrt(2.0 + std::sqrt(20.0));
  CHECK(m.at("wc") == Approx(wc).epsilon(1e-12));
  CHECK(m.at("pm") == Approx(std::atan2(2.0 * wc, 4.0) * 180.0 / std::numbers::pi).epsilon(1e-12));
  CHECK(std::isinf(m.at("gm")));
  CHECK(m.at("overshoot") == Approx(100.0 * std::exp(-std::numbers::pi * 0.5 / std::sqrt(0.75))).epsilon(2e-3));  // dt = 1 ms
  CHECK(m.at("rhp_poles") == 0.0);
  // With the integrator: the loop has three poles; an unstable choice is found unstable.
  const auto unstable = metrics("lti:plant=" + dir + "double_integrator_ss.toml,controller=sf,integrator=true,kp_max=10,ki_max=50", {1.0, 0.1, 40.0});
  CHECK(unstable.at("spectral_abscissa") > 0.0);
  CHECK(unstable.at("rhp_poles") >= 1.0);
  CHECK(unstable.at("cost") >= 1e6);
  CHECK_THROWS_WITH(ProblemRegistry::global().make("lti:controller=sf,kp_max=1"),
                    Catch::Contains("controller=sf feeds back the plant's state: it needs a state-space plant"));
  CHECK_THROWS_WITH(ProblemRegistry::global().make("lti:plant=" + dir + "double_integrator_ss.toml,controller=sf"),
                    Catch::Contains("give the bound kp_max of the state gains"));
}
