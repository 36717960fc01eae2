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
