// Lockstep SIMD batches (closed_loop/lanes.hpp, lockstep.hpp, pvtol/kernel.cpp): every lane
// operation and every path gives the bits of the one-at-a-time simulation (the kernel at width 1).
#include <catch2/catch.hpp>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "problems/closed_loop/lanes.hpp"
#include "problems/closed_loop/lockstep.hpp"
#include "problems/pvtol/problem.hpp"

using namespace gaintune;
using namespace gaintune::pvtol;
using closed_loop::Lanes;
using closed_loop::SimdPath;

namespace {

/// The same bits, or both NaN: a NaN's sign and payload are not part of the contract (SLEEF's
/// scalar and vector sincos of inf make different NaNs; no NaN reaches a result: a non-finite
/// state ends the run before its sine is taken).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) || (std::isnan(a) && std::isnan(b));
}

constexpr double inf = std::numeric_limits<double>::infinity();
const std::vector<double> kSpecial{0.0, -0.0, 1.0, -1.0, 0.5, -2.5, 1e-310, -1e-310, 1e300, -1e300, 0x1p-1000,
                                   0x1p1000, 3.7e-5, -8.0, 27.0, inf, -inf, std::nan(""), 0.999999, 1.000001};

/// f on lanes of width W, lane by lane, against f on doubles: same bits for every special value
/// in every lane position.
template <int W, class F>
void check_lanes(F f, const char* what) {
  const auto n = kSpecial.size();
  for (std::size_t shift = 0; shift < n; ++shift) {
    Lanes<W> a, b;
    for (int l = 0; l < W; ++l) {
      a.set(l, kSpecial[(shift + static_cast<std::size_t>(l)) % n]);
      b.set(l, kSpecial[(3 * shift + 7 * static_cast<std::size_t>(l) + 1) % n]);
    }
    const Lanes<W> r = f(a, b);
    for (int l = 0; l < W; ++l) {
      INFO(what << " width " << W << " a = " << a[l] << " b = " << b[l]);
      CHECK(same_bits(r[l], f(a[l], b[l])));
    }
  }
}

template <int W>
void check_all_lane_ops() {
  using namespace closed_loop;
  [[maybe_unused]] constexpr LaneBits all = (1u << W) - 1;
  check_lanes<W>([](auto a, auto b) { return a + b * 2.0 - a / b; }, "arithmetic");
  check_lanes<W>([](auto a, auto) { return -a; }, "negation");
  check_lanes<W>([](auto a, auto) { return abs_of(a); }, "abs");
  check_lanes<W>([](auto a, auto b) { return copysign_of(a, b); }, "copysign");
  check_lanes<W>([](auto a, auto b) { return max_of(a, b); }, "max");
  check_lanes<W>([](auto a, auto b) { return min_of(a, b); }, "min");
  check_lanes<W>([](auto a, auto b) { return clamp_of(a, -abs_of(b), 2.0); }, "clamp");
  check_lanes<W>([](auto a, auto) { return sgn(a); }, "sgn");
  check_lanes<W>([](auto a, auto) { return sat(a); }, "sat");
  check_lanes<W>([](auto a, auto b) { return select(a < b || b > 1.0, a, b); }, "select");
  check_lanes<W>([](auto a, auto) { return lane_cbrt(a, all); }, "cbrt");
  check_lanes<W>([](auto a, auto) { return lane_atan(a, all); }, "atan");
  check_lanes<W>(
      [](auto a, auto) {
        decltype(a) s, c;
        lane_sincos(a, s, c, all);
        return s + 2.0 * c;
      },
      "sincos");
  check_lanes<W>([](auto a, auto) { return select(finite(a), 1.0, -1.0); }, "finite");
}

/// n gain vectors: every other one uniform in the tuning box of every gain (inside it few runs
/// diverge, and many are structurally infeasible), the others in the box stretched 10 times
/// upward (many diverge, at all times); plus the Table-1 gains and two structurally infeasible
/// ones.
std::vector<Gains> test_gains(std::size_t n, std::uint64_t seed) {
  Rng rng(derive_seed(seed, 0, 0));
  std::vector<Gains> gains(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& info : gain_catalogue())
      gains[i].*gain_member(info.name) = rng.uniform(info.lower, i % 2 ? 10.0 * info.upper : info.upper);
  gains.emplace_back();
  Gains bad;
  bad.w11 = -1.0;
  gains.push_back(bad);
  bad = Gains{};
  bad.eps = 0.0;
  gains.push_back(bad);
  return gains;
}

void check_same(const Metrics& a, const Metrics& b) {
  CHECK(a.infeasible == b.infeasible);
  CHECK(a.failed == b.failed);
  CHECK(a.samples == b.samples);
  const double av[] = {a.penalty, a.t_fail, a.rms_error, a.max_error, a.settling_time, a.itae, a.effort,
                       a.effort_dev, a.tv_u1, a.tv_u2, a.tv_u1_half, a.tv_u2_half, a.max_u2_half,
                       a.mode2_fraction, a.cost};
  const double bv[] = {b.penalty, b.t_fail, b.rms_error, b.max_error, b.settling_time, b.itae, b.effort,
                       b.effort_dev, b.tv_u1, b.tv_u2, b.tv_u1_half, b.tv_u2_half, b.max_u2_half,
                       b.mode2_fraction, b.cost};
  for (std::size_t i = 0; i < std::size(av); ++i) {
    INFO("metric " << i);
    CHECK(same_bits(av[i], bv[i]));
  }
}

Scenario short_scenario() {
  ScenarioSpec spec;  // the reverse-spiral figure-eight, with the gust from 12 s
  spec.sim.horizon = 15.0;
  return Scenario(spec);
}

}  // namespace

TEST_CASE("lane operations give the bits of their double counterparts on every width", "[closed_loop][lanes]") {
  // Widths 4 and 8 call SLEEF's AVX and AVX-512 functions: only where the CPU has them.
  check_all_lane_ops<2>();
  if (closed_loop::simd_available(SimdPath::avx2)) check_all_lane_ops<4>();
  if (closed_loop::simd_available(SimdPath::avx512)) check_all_lane_ops<8>();
}

TEST_CASE("the vector libm: every width gives the scalar function's bits on 200 000 arguments", "[closed_loop][lanes]") {
  using namespace closed_loop;
  Rng rng(derive_seed(12, 0, 0));
  std::vector<double> x(200000);
  for (std::size_t i = 0; i < x.size(); ++i)  // attitudes, ratios -Fx/Fy, and wide arguments
    x[i] = i % 3 == 0 ? rng.uniform(-4.0, 4.0) : i % 3 == 1 ? rng.uniform(-50.0, 50.0) : rng.uniform(-1e6, 1e6);
  auto check = [&]<int W>() {
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i + W <= x.size(); i += W) {
      Lanes<W> a, s, c;
      for (int l = 0; l < W; ++l) a.set(l, x[i + static_cast<std::size_t>(l)]);
      lane_sincos(a, s, c, (1u << W) - 1);
      const Lanes<W> t = lane_atan(a, (1u << W) - 1);
      for (int l = 0; l < W; ++l) {
        double s1, c1;
        vecmath::sincos(a[l], s1, c1);
        mismatches += !same_bits(s[l], s1) || !same_bits(c[l], c1) || !same_bits(t[l], vecmath::atan(a[l]));
      }
    }
    INFO("width " << W);
    CHECK(mismatches == 0);
  };
  check.template operator()<2>();
  if (simd_available(SimdPath::avx2)) check.template operator()<4>();
  if (simd_available(SimdPath::avx512)) check.template operator()<8>();
}

TEST_CASE("the lanes' division by 3 (cube-root seed) is exact below 2^63", "[closed_loop][lanes]") {
  using U = closed_loop::LaneVector<8>::U;
  Rng rng(derive_seed(11, 0, 0));
  const std::uint64_t edges[] = {0, 1, 2, 3, 0xFFFFFFFFull, 0x100000000ull, 0x2FFFFFFFFull, 0x7FFFFFFFFFFFFFFFull,
                                 0x7FF0000000000000ull, 0x7FF8000000000000ull, std::bit_cast<std::uint64_t>(1e-300)};
  for (int n = 0; n < 20000; ++n) {
    U u;
    for (int l = 0; l < 8; ++l) u[l] = n < 2 ? edges[(8 * n + l) % std::size(edges)] : (rng.next() >> (1 + rng.below(63)));
    const U q = closed_loop::div3_below_2p63(u);
    for (int l = 0; l < 8; ++l) {
      INFO(u[l]);
      REQUIRE(q[l] == u[l] / 3);
    }
  }
}

TEST_CASE("SIMD paths: scalar and sse2 always available, parse errors name the allowed values", "[closed_loop][lanes]") {
  const auto paths = closed_loop::available_simd_paths();
  REQUIRE(paths.size() >= 2);
  CHECK(paths[0] == SimdPath::scalar);
  CHECK(paths[1] == SimdPath::sse2);
  CHECK(closed_loop::parse_simd_path("auto", "GAINTUNE_SIMD") == closed_loop::widest_simd_path());
  CHECK(closed_loop::parse_simd_path("scalar", "GAINTUNE_SIMD") == SimdPath::scalar);
  CHECK_THROWS_WITH(closed_loop::parse_simd_path("avx3", "GAINTUNE_SIMD"),
                    Catch::Contains("GAINTUNE_SIMD: unknown SIMD path 'avx3' (allowed: auto, scalar, sse2"));
  CHECK_THROWS_AS(closed_loop::parse_simd_path("", "GAINTUNE_SIMD"), InputError);
  for (const auto p : closed_loop::kAllSimdPaths)
    if (!closed_loop::simd_available(p))
      CHECK_THROWS_WITH(closed_loop::parse_simd_path(closed_loop::to_string(p), "GAINTUNE_SIMD"),
                        Catch::Contains("not available on this CPU"));
}

TEST_CASE("lockstep batches equal simulate() bit for bit: 203 gain vectors, 3 controllers, every path",
          "[pvtol][batch]") {
  const Scenario sc = short_scenario();
  const auto gains = test_gains(200, 9);
  for (const auto controller : kAllControllers) {
    LoopSetup setup;
    setup.controller = controller;
    std::vector<Metrics> expected;
    std::size_t diverged = 0, completed = 0, switched = 0;
    for (const auto& g : gains) {
      LoopSetup s = setup;
      s.gains = g;
      expected.push_back(simulate(sc, s));
      diverged += expected.back().failed;
      completed += !expected.back().failed && !expected.back().infeasible;
      switched += expected.back().mode2_fraction > 0.0;
    }
    INFO(to_string(controller) << ": " << diverged << " diverged, " << completed << " completed");
    CHECK(diverged >= 20);  // lanes end early and are refilled
    CHECK(completed >= 20);
    if (controller == ControllerKind::hob) CHECK(switched >= 20);  // both controls of HOB
    for (const auto path : closed_loop::available_simd_paths()) {
      for (int threads : {1, 2}) {
        if (threads == 2 && path != closed_loop::widest_simd_path()) continue;
        INFO("path " << closed_loop::to_string(path) << ", " << threads << " threads");
        std::vector<Metrics> out(gains.size());
        std::vector<unsigned char> done(gains.size());
        simulate_batch(sc, setup, gains, out, done, BatchControl{threads, std::nullopt}, path);
        for (std::size_t i = 0; i < gains.size(); ++i) {
          INFO("gain vector " << i);
          REQUIRE(done[i] == 1);
          check_same(out[i], expected[i]);
        }
      }
    }
  }
}

TEST_CASE("residual batches in lanes equal simulate_residuals() bit for bit: 203 gain vectors, 3 controllers, every path",
          "[pvtol][batch][residuals]") {
  ScenarioSpec spec;
  spec.sim.horizon = 6.0;  // short: the residual vectors are 3 (N + 1) long
  const Scenario sc(spec);
  const auto gains = test_gains(200, 11);
  const std::size_t m = residual_count(sc);
  for (const auto controller : kAllControllers) {
    LoopSetup setup;
    setup.controller = controller;
    std::vector<std::vector<double>> expected(gains.size(), std::vector<double>(m));
    std::size_t diverged = 0;
    for (std::size_t i = 0; i < gains.size(); ++i) {
      LoopSetup s = setup;
      s.gains = gains[i];
      diverged += simulate_residuals(sc, s, expected[i]).failed;
    }
    CHECK(diverged >= 20);  // penalty fills after divergence, and lanes refilled
    for (const auto path : closed_loop::available_simd_paths()) {
      for (int threads : {1, 2}) {
        if (threads == 2 && path != closed_loop::widest_simd_path()) continue;
        INFO(to_string(controller) << ", path " << closed_loop::to_string(path) << ", " << threads << " threads");
        std::vector<std::vector<double>> rs(gains.size(), std::vector<double>(m, -1.0));
        std::vector<std::span<double>> spans(rs.begin(), rs.end());
        simulate_residuals_batch(sc, setup, gains, spans, threads, path);
        std::size_t mismatches = 0;
        for (std::size_t i = 0; i < gains.size(); ++i)
          for (std::size_t k = 0; k < m; ++k) mismatches += !same_bits(rs[i][k], expected[i][k]);
        CHECK(mismatches == 0);
      }
    }
  }
  // Through the problem: a batch request for residuals against residuals() on the simd path in use.
  const auto p = ProblemRegistry::global().make("pvtol:controller=hob,horizon=4,gains=b1+b2+b3");
  Eigen::MatrixXd X(3, 4);
  X << 9, 0.5, 20, 12, 6.8, 0.5, 30, 3, 7.3, 0.5, 30, 25;
  const std::size_t nr = p->residual_count();
  std::vector<double> rs(4 * nr);
  std::vector<unsigned char> done(4);
  p->evaluate_batch(BatchRequest{.X = X, .r = rs, .done = done, .control = BatchControl{.threads = 2}});
  for (long i = 0; i < 4; ++i) {
    std::vector<double> r(nr);
    p->residuals(std::span<const double>(X.col(i).data(), 3), r);
    CHECK(done[static_cast<std::size_t>(i)] == 1);
    CHECK(std::equal(r.begin(), r.end(), rs.begin() + i * static_cast<long>(nr)));
  }
}

TEST_CASE("lockstep batch: a passed deadline starts nothing, results do not depend on batch order", "[pvtol][batch]") {
  const Scenario sc = short_scenario();
  auto gains = test_gains(24, 4);
  LoopSetup setup;
  const auto path = closed_loop::widest_simd_path();
  std::vector<Metrics> out(gains.size()), reversed(gains.size());
  std::vector<unsigned char> done(gains.size(), 1);
  simulate_batch(sc, setup, gains, out, done, BatchControl{1, std::chrono::steady_clock::now()}, path);
  for (auto d : done) CHECK(d == 0);
  simulate_batch(sc, setup, gains, out, done, BatchControl{1, std::nullopt}, path);
  std::reverse(gains.begin(), gains.end());
  simulate_batch(sc, setup, gains, reversed, done, BatchControl{2, std::nullopt}, path);
  for (std::size_t i = 0; i < gains.size(); ++i) check_same(out[i], reversed[gains.size() - 1 - i]);
}

TEST_CASE("PvtolProblem::evaluate_batch: every path gives evaluate()'s values, non-finite gains included", "[pvtol][batch]") {
  PvtolSpec spec;
  spec.scenario.sim.horizon = 10.0;
  spec.tuned = preset_gains("all");
  const PvtolProblem cost(spec);
  const auto& b = cost.bounds();
  Rng rng(derive_seed(5, 0, 0));
  Eigen::MatrixXd X(static_cast<long>(cost.dimension()), 30);
  for (long j = 0; j < X.cols(); ++j)
    for (long i = 0; i < X.rows(); ++i)
      X(i, j) = rng.uniform(b.lower[static_cast<std::size_t>(i)], b.upper[static_cast<std::size_t>(i)]);
  X(3, 4) = std::nan("");
  X(0, 7) = inf;
  std::vector<double> expected;
  for (long j = 0; j < X.cols(); ++j) expected.push_back(cost.evaluate(std::span<const double>(X.col(j).data(), cost.dimension())));
  for (const auto path : closed_loop::available_simd_paths()) {
    closed_loop::set_simd_path(path);
    std::vector<double> f(static_cast<std::size_t>(X.cols()));
    std::vector<unsigned char> done(f.size());
    cost.evaluate_costs(X, f, {}, done, BatchControl{2, std::nullopt});
    INFO("path " << closed_loop::to_string(path));
    for (std::size_t j = 0; j < f.size(); ++j) {
      CHECK(done[j] == 1);
      CHECK(same_bits(f[j], expected[j]));
    }
  }
  closed_loop::set_simd_path(std::nullopt);
  CHECK(expected[4] == kInfeasibleBase + kNonFinitePenalty);
}

TEST_CASE("scenario sampler: draw k depends on (seed, k) only, inside the documented ranges", "[pvtol][scenarios]") {
  const auto five = sample_scenarios(5, 7, 0.01), ten = sample_scenarios(10, 7, 0.01), other = sample_scenarios(5, 8, 0.01);
  const DisturbanceShape nominal;
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(five[k].tau == ten[k].tau);  // a larger set starts with the smaller one
    CHECK(five[k].shape.gust_start == ten[k].shape.gust_start);
    CHECK(five[k].offset_x == ten[k].offset_x);
    CHECK(five[k].tau != other[k].tau);
  }
  for (const auto& d : sample_scenarios(300, 1, 0.01)) {
    CHECK(d.tau >= 0.005);
    CHECK(d.tau <= 0.02);
    CHECK(std::hypot(d.offset_x, d.offset_y) <= 1.0 + 1e-15);
    CHECK(d.shape.gust_start >= 4.0);
    CHECK(d.shape.gust_start <= 20.0);
    CHECK(d.shape.a1 >= 0.5 * nominal.a1);
    CHECK(d.shape.b_gust <= 1.5 * nominal.b_gust);
    CHECK(std::abs(d.shape.p2 - nominal.p2) <= std::numbers::pi);
  }
}

TEST_CASE("robust cost: the mean or CVaR of J over the sampled scenarios, batches included", "[pvtol][scenarios]") {
  for (const char* score : {"mean", "cvar10"}) {
    PvtolSpec spec;
    spec.scenario.sim.horizon = 6.0;
    spec.tuned = preset_gains("paper");
    spec.robust = {12, 3, score};
    const PvtolProblem cost(spec);
    CHECK(cost.scenario_count() == 12);
    CHECK(cost.residual_count() == 0);  // the Ceres surrogate is nominal-only: not offered
    const std::vector<double> x{9.0, 6.8, 7.3};
    // By hand: simulate each draw with its tau, shape and offset.
    std::vector<double> j;
    for (const auto& d : sample_scenarios(12, 3, Constants{}.tau)) {
      ScenarioSpec s = spec.scenario;
      s.shape = d.shape, s.offset_x = d.offset_x, s.offset_y = d.offset_y;
      LoopSetup setup;
      setup.constants.tau = d.tau;
      j.push_back(simulate(Scenario(s), setup).cost);
    }
    std::vector<double> used = j;
    if (std::string(score) == "cvar10") {
      std::sort(used.begin(), used.end(), std::greater<>());
      used.resize(2);  // ceil(12 / 10)
    }
    double sum = 0.0;
    for (double v : used) sum += v;
    INFO(score);
    CHECK(cost.evaluate(x) == sum / static_cast<double>(used.size()));
    CHECK(cost.evaluate(x) != cost.metrics(x).cost);
    // Batches: every path gives evaluate()'s value; an infeasible column keeps its own tier.
    Eigen::MatrixXd X(3, 4);
    X << 9.0, 3.0, 15.0, 9.0, 6.8, 12.0, 2.0, -1.0, 7.3, 20.0, 1.0, 7.3;
    for (const auto path : closed_loop::available_simd_paths()) {
      closed_loop::set_simd_path(path);
      std::vector<double> f(4);
      std::vector<unsigned char> done(4);
      cost.evaluate_costs(X, f, {}, done, BatchControl{2, std::nullopt});
      for (long c = 0; c < 4; ++c) {
        INFO("path " << closed_loop::to_string(path) << " column " << c);
        CHECK(done[static_cast<std::size_t>(c)] == 1);
        CHECK(same_bits(f[static_cast<std::size_t>(c)], cost.evaluate(std::span<const double>(X.col(c).data(), 3))));
      }
      CHECK(f[3] >= kInfeasibleBase);  // b2 = -1: structurally infeasible
    }
    closed_loop::set_simd_path(std::nullopt);
  }
}

TEST_CASE("robust report: every scenario's metrics as a series, their distribution as metrics", "[pvtol][scenarios]") {
  PvtolSpec spec;
  spec.scenario.sim.horizon = 8.0;
  spec.tuned = {"b2", "b3"};
  spec.robust = {10, 2, "mean"};
  const PvtolProblem cost(spec);
  auto metric = [](const PointReport& r, const std::string& name) {
    for (const auto& m : r.metrics)
      if (m.name == name) return m.value;
    FAIL("no metric " << name);
    return 0.0;
  };
  for (const std::vector<double>& x : {std::vector<double>{6.8, 7.3}, std::vector<double>{200.0, 0.1}}) {
    const PointReport rep = cost.report(x, 100, true);
    const TimeSeries* table = rep.find_series("scenarios");
    REQUIRE(table);
    REQUIRE(table->rows() == 10);
    CHECK(metric(rep, "cost") == cost.evaluate(x));
    CHECK(metric(rep, "nominal_cost") == cost.metrics(x).cost);
    double failed = 0.0;
    for (std::size_t k = 0; k < 10; ++k) failed += table->at(k, table->channel("failed"));
    CHECK(metric(rep, "failure_rate") == failed / 10.0);
    if (x[0] == 200.0) CHECK(failed >= 1.0);  // b2 = 200 with b3 = 0.1: the attitude loop diverges
    else CHECK(failed == 0.0);
    CHECK(rep.find_series("run"));  // the nominal run for the figures
  }
}

TEST_CASE("trajectory=all: J over the four trajectories, each one's metrics and their worst, refused with scenarios=",
          "[pvtol][scenarios]") {
  const auto p = ProblemRegistry::global().make("pvtol:controller=hob,trajectory=all,horizon=8,gains=b1+b2+b3");
  CHECK(p->name() == "pvtol:controller=hob,trajectory=all");
  const auto x = p->reference_points().front().x;
  const PointReport rep = p->reporter()->report(x, 100, false);
  std::map<std::string, double> m;
  for (const auto& metric : rep.metrics) m[metric.name] = metric.value;
  CHECK(rep.metrics.size() == p->reporter()->metric_names().size());
  // Each trajectory's metrics are those of the one-trajectory problem; J is their mean.
  double sum = 0.0, settle = 0.0, rms = 0.0, effort = 0.0;
  for (const std::string t : {"circle", "spiral_circle", "eight", "spiral_eight"}) {
    CAPTURE(t);
    const auto one = ProblemRegistry::global().make("pvtol:controller=hob,trajectory=" + t + ",horizon=8,gains=b1+b2+b3");
    std::map<std::string, double> o;
    for (const auto& metric : one->reporter()->report(x, 100, false).metrics) o[metric.name] = metric.value;
    CHECK(m.at("cost_" + t) == o.at("cost"));
    CHECK(m.at("rms_error_" + t) == o.at("rms_error"));
    CHECK(m.at("settling_time_" + t) == o.at("settling_time"));
    CHECK(m.at("effort_" + t) == o.at("effort"));
    CHECK(m.at("tv_u2_" + t) == o.at("tv_u2"));
    sum += o.at("cost"), settle = std::max(settle, o.at("settling_time")), rms = std::max(rms, o.at("rms_error"));
    effort += o.at("effort");
  }
  CHECK(m.at("cost") == p->evaluate(x));
  CHECK(m.at("cost") == sum / 4.0);
  CHECK(m.at("settling_time_max") == settle);
  CHECK(m.at("rms_error_max") == rms);
  CHECK(m.at("effort_total") == effort);
  CHECK(m.at("nominal_cost") == m.at("cost_circle"));  // the nominal run is the circle's
  // robust=cvar10 of four: the worst trajectory's J.
  const auto worst = ProblemRegistry::global().make("pvtol:controller=hob,trajectory=all,horizon=8,gains=b1+b2+b3,robust=cvar10");
  CHECK(worst->evaluate(x) == std::max({m.at("cost_circle"), m.at("cost_spiral_circle"), m.at("cost_eight"), m.at("cost_spiral_eight")}));
  CHECK_THROWS_WITH(ProblemRegistry::global().make("pvtol:trajectory=all,scenarios=3"), Catch::Contains("exclude each other"));
  CHECK_THROWS_WITH(ProblemRegistry::global().make("pvtol:trajectory=moon"), Catch::Contains("all"));
}
