// The linear-loop problem (docs/lti.md) in closed form, under the sanitizers too: P control of
// 1/(s+1) (every margin and peak known exactly), the plant-file forms against each other, the
// blocks and the actuator exercised through the registry. The independent numerical reference
// of every metric is tests/python/test_lti_reference.py (scipy).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "problems/closed_loop/simd.hpp"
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
  CHECK_THROWS_AS(ProblemRegistry::global().make("lti:num=1+1+1,den=1+1"), InputError);  // improper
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

namespace {

/// evaluate_point column by column, then evaluate_batch on every SIMD path and 1 and 3
/// threads: the same bits (f alone, and f with every metric).
std::size_t check_batch_is_points(const std::string& spec, std::size_t columns) {
  INFO(spec);
  const auto p = ProblemRegistry::global().make(spec);
  const std::size_t d = p->dimension(), nm = p->metric_count();
  Eigen::MatrixXd X(static_cast<long>(d), static_cast<long>(columns));
  std::uint64_t z = 0x9e3779b97f4a7c15ull;  // a fixed sequence of points in the box (splitmix64)
  for (long j = 0; j < X.cols(); ++j)
    for (long i = 0; i < X.rows(); ++i) {
      z += 0x9e3779b97f4a7c15ull;
      std::uint64_t v = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      v = (v ^ (v >> 27)) * 0x94d049bb133111ebull;
      const double u = static_cast<double>((v ^ (v >> 31)) >> 11) * 0x1.0p-53;
      const auto k = static_cast<std::size_t>(i);
      X(i, j) = p->bounds().lower[k] + u * (p->bounds().upper[k] - p->bounds().lower[k]);
    }
  X(0, 0) = std::numeric_limits<double>::quiet_NaN();  // a non-finite column
  std::vector<double> f_ref(columns), m_ref(columns * nm);
  for (std::size_t j = 0; j < columns; ++j) {
    const std::span<const double> x(X.col(static_cast<long>(j)).data(), d);
    p->evaluate_point(x, PointRequest{.f = std::span<double>(&f_ref[j], 1)});
    double f = 0.0;
    p->evaluate_point(x, PointRequest{.f = std::span<double>(&f, 1), .metrics = std::span<double>(m_ref).subspan(j * nm, nm)});
    REQUIRE(std::memcmp(&f, &f_ref[j], sizeof f) == 0);
  }
  std::size_t diverged = 0;  // stable linear loops that run away (saturation): a lane ends early
  for (std::size_t j = 1; j < columns; ++j)
    diverged += p->reporter()->report(std::span<const double>(X.col(static_cast<long>(j)).data(), d), 1000000, false).status == "diverged";
  for (const closed_loop::SimdPath path : closed_loop::available_simd_paths()) {
    closed_loop::set_simd_path(path);
    for (const int threads : {1, 3}) {
      INFO(std::string(closed_loop::to_string(path)) << ", " << threads << " threads");
      std::vector<double> f(columns), m(columns * nm), f2(columns);
      std::vector<unsigned char> done(columns);
      p->evaluate_batch(BatchRequest{.X = X, .f = f, .done = done, .control = BatchControl{.threads = threads}});
      CHECK(std::all_of(done.begin(), done.end(), [](unsigned char v) { return v == 1; }));
      CHECK(std::memcmp(f.data(), f_ref.data(), columns * sizeof(double)) == 0);
      p->evaluate_batch(BatchRequest{.X = X, .f = f2, .metrics = m, .done = done, .control = BatchControl{.threads = threads}});
      CHECK(std::memcmp(f2.data(), f_ref.data(), columns * sizeof(double)) == 0);
      CHECK(std::memcmp(m.data(), m_ref.data(), m.size() * sizeof(double)) == 0);
    }
  }
  closed_loop::set_simd_path(std::nullopt);
  return diverged;
}

}  // namespace

TEST_CASE("lti and pid: a batch in SIMD lanes has the bits of one point at a time, every block and path") {
  const std::string dir = GAINTUNE_TEST_DATA_DIR "/lti/";
  // Unstable, diverging (saturated, sampled) and stable points among the columns; a delay (per-lane
  // delay lines), the actuator, every controller form.
  for (const std::string& spec : std::vector<std::string>{"lti:controller=pi", "lti:controller=pid,delay=0.7,u_max=0.8,rate_max=2",
                                 "lti:controller=pid2,cost=itae_setpoint", "lti:controller=leadlag,cost=iae_setpoint",
                                 "lti:controller=tf2,delay=0.2,u_max=2", "lti:den=1+1-2,controller=pid,kp_max=20,ki_max=20,kd_max=10",
                                 "lti:num=1+2,den=1+1,controller=pid,kp_max=5,ki_max=5,kd_max=1,u_max=0.8,rate_max=5",  // feedthrough
                                 "lti:plant=" + dir + "pendulum_ss.toml,controller=sf,integrator=true,kp_max=60,ki_max=60,u_max=20"})
    check_batch_is_points(spec, 21);
  // An unstable plant with a saturating actuator: loops stable for small signals run away, and
  // their lanes take the next columns at other time indices.
  CHECK(check_batch_is_points("lti:den=1+1-2,controller=pid,kp_max=20,ki_max=20,kd_max=10,u_max=1.5,tt=0", 40) > 3);
  // The PID problem: cost and constraints (metrics go one point at a time).
  const auto p = ProblemRegistry::global().make("pid:plant=fotd,L=0.5");
  Eigen::MatrixXd X(3, 9);
  for (long j = 0; j < 9; ++j)
    for (long i = 0; i < 3; ++i) X(i, j) = p->bounds().upper[static_cast<std::size_t>(i)] * (0.1 + 0.11 * static_cast<double>((j * 3 + i) % 9));
  X(1, 8) = std::numeric_limits<double>::quiet_NaN();  // a non-finite column
  std::vector<double> f_ref(9), c_ref(18);
  for (long j = 0; j < 9; ++j)
    p->evaluate_point(std::span<const double>(X.col(j).data(), 3),
                      PointRequest{.f = std::span<double>(&f_ref[static_cast<std::size_t>(j)], 1),
                                   .c = std::span<double>(c_ref).subspan(static_cast<std::size_t>(j) * 2, 2)});
  CHECK(std::count_if(f_ref.begin(), f_ref.end(), [](double v) { return v >= 1e6; }) > 0);  // unstable columns among them
  for (const closed_loop::SimdPath path : closed_loop::available_simd_paths()) {
    closed_loop::set_simd_path(path);
    std::vector<double> f(9), c(18), v(9);
    std::vector<unsigned char> done(9);
    p->evaluate_batch(BatchRequest{.X = X, .f = f, .violation = v, .c = c, .done = done, .control = BatchControl{.threads = 2}});
    CHECK(std::memcmp(f.data(), f_ref.data(), sizeof(double) * 9) == 0);
    CHECK(std::memcmp(c.data(), c_ref.data(), sizeof(double) * 18) == 0);
  }
  closed_loop::set_simd_path(std::nullopt);
}

TEST_CASE("lti: a 2 x 2 plant of two uncoupled lags is two single loops") {
  // 1/(s+1) from u1 to y1, 2/(s+2) from u2 to y2: every 2 x 2 metric is the worse (or the sum) of
  // the two single loops' (S, T, K S diagonal: their singular values are the channels' |S|, |T|,
  // |C S|; the loop broken at input i with the other closed is channel i's own loop).
  const std::string dir = GAINTUNE_TEST_DATA_DIR "/lti/";
  const std::string grid = ",dt=0.005,horizon=20,kp_max=10,ki_max=10,kd_max=10";
  const auto m = metrics("lti:plant=" + dir + "two_lags_diagonal_ss.toml,controller=pid" + grid, {2.0, 1.5, 0.3, 1.0, 2.0, 0.2});
  const auto a = metrics("lti:num=1,den=1+1,controller=pid" + grid, {2.0, 1.5, 0.3});
  const auto b = metrics("lti:num=2,den=1+2,controller=pid" + grid, {1.0, 2.0, 0.2});
  for (const char* k : {"ms", "mt", "cs_peak", "spectral_abscissa", "overshoot", "rise_time", "settling_time", "peak_u", "peak_load"}) {
    INFO(k);
    CHECK(m.at(k) == Approx(std::max(a.at(k), b.at(k))).epsilon(1e-6));
  }
  for (const char* k : {"pm", "dm", "damping_min"}) {
    INFO(k);
    CHECK(m.at(k) == Approx(std::min(a.at(k), b.at(k))).epsilon(1e-6));
  }
  for (const char* k : {"iae_setpoint", "itae_setpoint", "iae_load"}) {
    INFO(k);
    CHECK(m.at(k) == Approx(a.at(k) + b.at(k)).epsilon(1e-12));
  }
  CHECK(m.at("cost") == Approx(a.at("iae_load") + b.at("iae_load")).epsilon(1e-12));
  CHECK(m.at("interaction") == 0.0);
  CHECK(m.at("rhp_poles") == 0.0);
  CHECK(std::isinf(m.at("gm")));
  // The blocks a 2 x 2 loop cannot take, and settings only a 2 x 2 plant can: one line each.
  for (const std::string& bad : {std::string("controller=sf"), std::string("controller=pid2"), std::string("controller=leadlag"),
                                 std::string("mimo=full,controller=pid"), std::string("mimo=full,controller=pi")}) {
    INFO(bad);
    CHECK_THROWS_AS(ProblemRegistry::global().make("lti:plant=" + dir + "two_lags_diagonal_ss.toml," + bad), InputError);
  }
  CHECK_THROWS_AS(ProblemRegistry::global().make("lti:plant=" + dir + "lag4_tf.toml,mimo=full"), InputError);
  CHECK_THROWS_AS(ProblemRegistry::global().make("lti:num=1,den=1+1,mimo=decoupled"), InputError);
}
