// Closed-loop behaviour of the three controllers, the cost and its failure modes.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <set>

#include "core/error.hpp"
#include "problems/pvtol/closed_loop.hpp"
#include "problems/pvtol/problem.hpp"

using namespace gaintune;
using namespace gaintune::pvtol;

namespace {

Metrics run(ControllerKind c, TrajectoryKind t, const Gains& g = {}, const Constants& k = {}) {
  ScenarioSpec spec;
  spec.trajectory.kind = t;
  spec.disturbance_scale = k.disturbance_scale;
  const Scenario sc(spec);
  LoopSetup setup;
  setup.controller = c;
  setup.gains = g;
  setup.constants = k;
  return simulate(sc, setup);
}

}  // namespace

TEST_CASE("HOB-DSMC with Table-1 gains: J on the reverse-spiral eight is 2.045 +- 0.005", "[pvtol][closed_loop]") {
  const Metrics m = run(ControllerKind::hob, TrajectoryKind::spiral_eight);
  CHECK_FALSE(m.failed);
  CHECK(m.cost == Approx(2.045).margin(0.005));
  // Spec §12: the effort term is ~97 % of J at these gains.
  const double effort_term = 1e-3 * m.effort_dev / 30.0;
  CHECK(effort_term / m.cost == Approx(0.97).margin(0.01));
  CHECK(m.samples == 30001u);
}

TEST_CASE("HOB-DSMC tracks all four trajectories: second-half RMS error < 0.01 (claim C1)", "[pvtol][closed_loop]") {
  for (auto t : kAllTrajectories) {
    INFO(to_string(t));
    const Metrics m = run(ControllerKind::hob, t);
    CHECK_FALSE(m.failed);
    CHECK(m.rms_error < 0.01);
    CHECK(m.max_error < 0.01);
    CHECK(m.settling_time < 7.0);  // measured 4.7 .. 6.3 s; the paper says "less than 5 s"
    CHECK(m.mode2_fraction > 0.5);  // the second control is active most of the time (C5)
  }
}

TEST_CASE("chattering claim C3 on the reverse-spiral eight, as measured", "[pvtol][closed_loop][claims]") {
  const Metrics hob = run(ControllerKind::hob, TrajectoryKind::spiral_eight);
  const Metrics smc = run(ControllerKind::smc, TrajectoryKind::spiral_eight);
  const Metrics ismc = run(ControllerKind::ismc, TrajectoryKind::spiral_eight);
  for (const Metrics* m : {&hob, &smc, &ismc}) REQUIRE_FALSE(m->failed);
  // Measured (docs/pvtol.md): TV(u2) 7.1e3 (HOB) vs 6.6e5 (SMC) and 5.5e5 (ISMC); the hard sgn
  // of the baselines makes u2 chatter at ~1e3 amplitude. Asserted with a wide margin.
  CHECK(smc.tv_u2 > 50.0 * hob.tv_u2);
  CHECK(ismc.tv_u2 > 50.0 * hob.tv_u2);
  CHECK(smc.tv_u1 > 10.0 * hob.tv_u1);
  CHECK(ismc.tv_u1 > 10.0 * hob.tv_u1);
  CHECK(smc.max_u2_half > 100.0 * hob.max_u2_half);
  // Claim C2: all track, HOB-DSMC with the lower position error (0.0033 vs 0.0063 / 0.0052).
  CHECK(hob.rms_error < 0.7 * smc.rms_error);
  CHECK(hob.rms_error < 0.8 * ismc.rms_error);
  CHECK(smc.rms_error < 0.01);
  CHECK(ismc.rms_error < 0.01);
}

TEST_CASE("divergent runs get the finite, survival-monotone penalty", "[pvtol][closed_loop][penalty]") {
  Constants slow_filter;
  slow_filter.wf = 1.0;  // the attitude loop cannot follow the command: diverges at ~7.7 s
  Constants less_slow;
  less_slow.wf = 3.0;  // diverges later, at ~12.3 s
  const Metrics early = run(ControllerKind::hob, TrajectoryKind::spiral_eight, {}, slow_filter);
  const Metrics late = run(ControllerKind::hob, TrajectoryKind::spiral_eight, {}, less_slow);
  REQUIRE(early.failed);
  REQUIRE(late.failed);
  CHECK(early.t_fail < late.t_fail);
  for (const Metrics* m : {&early, &late}) {
    CHECK(std::isfinite(m->cost));
    CHECK(m->cost > kFailureBase);
    CHECK(m->cost <= kFailureBase + kFailureSpan);
    CHECK(std::isinf(m->settling_time));
  }
  CHECK(late.cost < early.cost);  // diverged later ranks better
  // §12 by hand: 1e6 + 1e4 (TF - t_fail) / TF.
  CHECK(failure_cost(0.0, 30.0) == 1010000.0);
  CHECK(failure_cost(7.5, 30.0) == 1007500.0);
  CHECK(failure_cost(30.0, 30.0) == 1000000.0);
}

TEST_CASE("infeasible gains are not simulated and rank below every diverged run", "[pvtol][closed_loop][penalty]") {
  Gains g;
  g.w12 = 5.0, g.w21 = 5.0, g.w11 = 1.0, g.w22 = 1.0;  // sym(W) eigenvalues 6 and -4
  CHECK(structural_penalty(g) == Approx(500000.0));  // 1e5 (1 - (-4))
  const Metrics m = run(ControllerKind::hob, TrajectoryKind::spiral_eight, g);
  CHECK(m.infeasible);
  CHECK(m.samples == 0u);
  CHECK(m.cost == Approx(2500000.0));  // 2e6 + 5e5, by hand
  CHECK(m.cost > kFailureBase + kFailureSpan);
  Gains h;
  h.a1 = 0.0, h.eps = -1.0, h.k01 = -0.1;
  CHECK(structural_penalty(h) == 3e5);
  CHECK(structural_penalty(Gains{}) == 0.0);
}

TEST_CASE("cost object: names, bounds, presets and validation", "[pvtol][cost]") {
  PvtolSpec spec;
  spec.tuned = preset_gains("paper");
  const PvtolProblem paper(spec);
  CHECK(paper.dimension() == 3);
  CHECK(paper.variable_names() == std::vector<std::string>{"b1", "b2", "b3"});
  CHECK(paper.bounds().lower == std::vector<double>{0.5, 0.5, 0.5});
  CHECK(paper.bounds().upper == std::vector<double>{20, 30, 30});
  CHECK(paper.base_point() == std::vector<double>{9.0, 6.8, 7.3});
  CHECK(paper.evaluate(paper.base_point()) == Approx(2.045).margin(0.005));
  CHECK(paper.name() == "pvtol:controller=hob,trajectory=spiral_eight");
  spec.tuned = preset_gains("all");
  const PvtolProblem all(spec);
  CHECK(all.dimension() == 12);
  CHECK(all.evaluate(all.base_point()) == paper.evaluate(paper.base_point()));
  CHECK_THROWS_AS(preset_gains("some"), InputError);
  spec.tuned = {"b1", "b1"};
  CHECK_THROWS_AS(PvtolProblem(spec), InputError);
  spec.tuned = {"nope"};
  CHECK_THROWS_AS(PvtolProblem(spec), InputError);
  CHECK_THROWS_AS(paper.evaluate(std::vector<double>{1.0}), InputError);
  const double nan = std::nan("");
  CHECK(paper.evaluate(std::vector<double>{nan, 1.0, 1.0}) > 2e6);  // finite, never NaN
}

TEST_CASE("cost evaluations are thread-safe under OpenMP", "[pvtol][cost][parallel]") {
  PvtolSpec spec;
  spec.tuned = preset_gains("all");
  spec.scenario.sim.horizon = 10.0;
  const PvtolProblem cost(spec);
  std::vector<std::vector<double>> xs;
  for (int i = 0; i < 16; ++i) {
    auto x = cost.base_point();
    x[0] += 0.4 * i;   // w11
    x[9] -= 0.3 * i;   // b2
    x[11] += 0.02 * i;  // eps
    xs.push_back(x);
  }
  std::vector<double> serial(xs.size()), parallel(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) serial[i] = cost.evaluate(xs[i]);
  std::set<int> evaluated_by;  // threads that really evaluated, not the team size
#pragma omp parallel for schedule(dynamic, 1) num_threads(4)
  for (std::size_t i = 0; i < xs.size(); ++i) {
    parallel[i] = cost.evaluate(xs[i]);
#pragma omp critical
    evaluated_by.insert(omp_get_thread_num());
  }
  CHECK(evaluated_by.size() >= 2);
  CHECK(parallel == serial);  // bit for bit
  CHECK(serial[0] != serial[15]);
}

namespace {
void check_golden(const Metrics& m, const nlohmann::json& gm) {
  CHECK(m.cost == gm.at("cost").get<double>());
  CHECK(m.rms_error == gm.at("rms_error").get<double>());
  CHECK(m.max_error == gm.at("max_error").get<double>());
  CHECK(m.settling_time == gm.at("settling_time").get<double>());
  CHECK(m.itae == gm.at("itae").get<double>());
  CHECK(m.effort == gm.at("effort").get<double>());
  CHECK(m.effort_dev == gm.at("effort_dev").get<double>());
  CHECK(m.tv_u1 == gm.at("tv_u1").get<double>());
  CHECK(m.tv_u2 == gm.at("tv_u2").get<double>());
  CHECK(m.tv_u1_half == gm.at("tv_u1_half").get<double>());
  CHECK(m.tv_u2_half == gm.at("tv_u2_half").get<double>());
  CHECK(m.max_u2_half == gm.at("max_u2_half").get<double>());
  CHECK(m.mode2_fraction == gm.at("mode2_fraction").get<double>());
}

nlohmann::json golden_runs() {
  std::ifstream in(GAINTUNE_TEST_DATA_DIR "/pvtol_golden.json");
  REQUIRE(in);
  const auto golden = nlohmann::json::parse(in);
  REQUIRE(golden.at("runs").size() == 12);
  return golden.at("runs");
}
}  // namespace

TEST_CASE("golden file: metrics of all 12 (controller, trajectory) runs are bit-identical", "[pvtol][golden]") {
  for (const auto& g : golden_runs()) {
    const auto c = parse_controller(g.at("controller").get<std::string>());
    const auto t = parse_trajectory(g.at("trajectory").get<std::string>());
    const Metrics m = run(c, t);
    INFO(to_string(c) << " " << to_string(t) << " (regenerate with scripts/make-golden only for an intended change)");
    check_golden(m, g.at("metrics"));
  }
}

TEST_CASE("golden file: every SIMD path of the lockstep batch reproduces it", "[pvtol][golden][batch]") {
  // Each run W + 3 times in one batch, so that lanes are refilled and every lane is checked.
  for (const auto& g : golden_runs()) {
    ScenarioSpec spec;
    spec.trajectory.kind = parse_trajectory(g.at("trajectory").get<std::string>());
    const Scenario sc(spec);
    LoopSetup setup;
    setup.controller = parse_controller(g.at("controller").get<std::string>());
    for (const auto path : closed_loop::available_simd_paths()) {
      const std::vector<Gains> gains(static_cast<std::size_t>(closed_loop::lane_width(path) + 3));
      std::vector<Metrics> out(gains.size());
      std::vector<unsigned char> done(gains.size());
      simulate_batch(sc, setup, gains, out, done, BatchControl{1, std::nullopt}, path);
      INFO(g.at("controller").get<std::string>() << " " << g.at("trajectory").get<std::string>() << " path "
                                                 << closed_loop::to_string(path));
      for (std::size_t i = 0; i < gains.size(); ++i) {
        CHECK(done[i] == 1);
        check_golden(out[i], g.at("metrics"));
      }
    }
  }
}

TEST_CASE("closed-loop right-hand side against hand-computed values", "[pvtol][closed_loop][rhs]") {
  // theta = 0, omega = 0, the observer on the flat output (e = 0), reference at rest in the
  // origin, no disturbance; Table-1 gains and constants. Every value below is worked out by
  // hand from §6-§10 (th_d = atan(3.525 / 7.525) and the filter rate with a calculator).
  LoopSetup setup;
  const detail::Model m = detail::make_model(setup);
  const Signals r{};  // xd = yd = 0 and their derivatives, psi = 0
  detail::State X{};
  X[kX] = 0.1, X[kY] = -0.2, X[kZ1X] = 0.1, X[kZ1Y] = -0.2, X[kZ2X] = 0.05, X[kTHC] = 0.1, X[kTHC1] = 0.2;
  detail::State dX;
  detail::StageOut out;
  detail::rhs<ControllerKind::hob>(m, r, X, 1, dX, &out);
  // s1 = 3 (0.1) + 0.05, s2 = 4 (-0.2); sat(s/eps) = +-1.
  CHECK(out.s1 == Approx(0.35));
  CHECK(out.s2 == Approx(-0.8));
  // r1 = -6.5 s1 - 0.5 s2 - 1.5 = -3.375, ax = -3 (0.05) + r1 = -3.525; r2 = 6.525 = ay; Fy = 7.525.
  CHECK(out.th_d == Approx(0.438081175510058).epsilon(1e-14));
  CHECK(out.u1 == Approx(7.525));
  // Mode 1: u2 = thc2 - kappa^2 b2 eta1 - kappa b3 eta2 = 0 + 108.8 (0.1) + 29.2 (0.2).
  CHECK(out.u2 == Approx(16.72));
  CHECK(dX[kX] == 0.0);
  CHECK(dX[kVX] == Approx(0.1672));  // tau u2 cos(0)
  CHECK(dX[kVY] == Approx(6.525));   // u1 - 1
  CHECK(dX[kTH] == 0.0);
  CHECK(dX[kOM] == Approx(16.72));
  CHECK(dX[kZ1X] == Approx(0.05));  // z2 + om1 |e|^(2/3) sgn e, e = 0
  CHECK(dX[kZ2X] == Approx(0.0).margin(1e-15));  // -u sin(0) + z3
  CHECK(dX[kZ2Y] == Approx(6.525));  // u cos(0) - 1
  CHECK(dX[kZ3X] == 0.0);           // om3 sgn(0)
  CHECK(dX[kTHC] == Approx(0.2));
  CHECK(dX[kTHC1] == Approx(0.0).margin(1e-15));
  CHECK(dX[kTHC2] == Approx(40760.14693875725).epsilon(1e-12));  // 50^3 (th_d - 0.1) - 3 (50^2) 0.2
  CHECK(dX[kI1] == 0.0);
  // Mode 2, |eta1| <= sigma1: u2 = thc2 - b2 eta1 - b3 eta2 = 0.68 + 1.46 (eq. 33).
  detail::rhs<ControllerKind::hob>(m, r, X, 2, dX, &out);
  CHECK(out.u2 == Approx(2.14));
  // Mode 2, |eta1| > sigma1: u2 = thc2 - kappa b3 (eta2 + b1 sgn(eta1)), eta1 = -1.9, eta2 = -0.2.
  detail::State X2 = X;
  X2[kTHC] = 2.0;
  detail::rhs<ControllerKind::hob>(m, r, X2, 2, dX, &out);
  CHECK(out.u2 == Approx(-29.2 * (-0.2 - 9.0)));
  // SMC: ax = -3 (0.05) - 6.5 s1 - 0.6 sgn(s1) = -3.025, ay = 6.5 (0.8) + 0.35 = 5.55.
  detail::rhs<ControllerKind::smc>(m, r, X, 1, dX, &out);
  CHECK(out.th_d == Approx(0.4326497891185718).epsilon(1e-14));
  CHECK(out.u1 == Approx(6.55));
  CHECK(dX[kI1] == 0.0);
  // ISMC integrates the flat-output errors: dI = (xb - xd, yb - yd).
  detail::rhs<ControllerKind::ismc>(m, r, X, 1, dX, &out);
  CHECK(dX[kI1] == Approx(0.1));
  CHECK(dX[kI2] == Approx(-0.2));
}

TEST_CASE("J stays finite and feasible < diverged < infeasible at every weight extreme", "[pvtol][cost][penalty]") {
  // A feasible run (Table 1), a diverging one (a command filter too slow to follow) and a
  // structurally infeasible one, at the extremes of each weight's range [0, kMaxWeight].
  Constants slow_filter;
  slow_filter.wf = 1.0;
  Gains infeasible;
  infeasible.a1 = -1.0;
  ScenarioSpec spec;
  spec.sim.horizon = 10.0;
  const Scenario sc(spec);
  auto cost = [&](const CostWeights& w, const Gains& g, const Constants& k) {
    LoopSetup s;
    s.gains = g, s.constants = k, s.weights = w;
    return simulate(sc, s).cost;
  };
  ScenarioSpec long_spec;  // the slow filter diverges at ~7.7 s: simulate 30 s
  const Scenario long_sc(long_spec);
  for (double CostWeights::*member : {&CostWeights::w_e, &CostWeights::w_u, &CostWeights::w_tv}) {
    for (double value : {0.0, 1e-300, 1.0, 1e6, kMaxWeight}) {
      CostWeights w;
      w.*member = value;
      INFO("weight " << value);
      const double feasible = cost(w, Gains{}, Constants{});
      LoopSetup s;
      s.constants = slow_filter, s.weights = w;
      const Metrics diverged = simulate(long_sc, s);
      const double bad = cost(w, infeasible, Constants{});
      REQUIRE(diverged.failed);
      CHECK(std::isfinite(feasible));
      CHECK(feasible >= 0.0);
      CHECK(feasible < kFailureBase);
      CHECK(feasible < diverged.cost);
      CHECK(diverged.cost < bad);
      CHECK(std::isfinite(bad));
    }
  }
  // All weights at their maximum at once, and effort that overflows: still finite and ordered.
  CostWeights all{kMaxWeight, kMaxWeight, kMaxWeight, 0.05};
  Gains wild;
  wild.w11 = wild.w22 = 20.0, wild.k01 = wild.k02 = 5.0, wild.b2 = wild.b3 = 30.0;
  const double j = cost(all, wild, Constants{});
  CHECK(std::isfinite(j));
  CHECK(j < kFailureBase);
  // The compression is the identity up to kSoftCost and strictly increasing above it.
  CHECK(compress_cost(2.045) == 2.045);
  CHECK(compress_cost(kSoftCost) == kSoftCost);
  CHECK(compress_cost(1e6) < compress_cost(1e9));
  CHECK(compress_cost(1e9) < compress_cost(1e300));
  CHECK(compress_cost(std::numeric_limits<double>::infinity()) < kFailureBase);
  CHECK(compress_cost(std::nan("")) < kFailureBase);
  // Gains far outside the box: a finite penalty, never NaN or inf.
  Gains extreme;
  extreme.w11 = 1e308, extreme.w22 = -1e308, extreme.w12 = 1e308;
  CHECK(std::isfinite(structural_penalty(extreme)));
  CHECK(structural_penalty(extreme) <= kMaxPenalty);
}
