// PVTOL model components: plant, integrator, trajectories, disturbance, observer.
// Section numbers §n: the PVTOL control specification, docs/design/pvtol-control.md.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "problems/pvtol/closed_loop.hpp"
#include "problems/pvtol/disturbance.hpp"
#include "problems/pvtol/trajectory.hpp"

using namespace gaintune;
using namespace gaintune::pvtol;

TEST_CASE("plant derivative matches hand-computed values (eq. 6)", "[pvtol][plant]") {
  // th = pi/6: sin = 1/2, cos = sqrt(3)/2; u1 = 2, u2 = 3, tau = 0.01, psi = (0.1, -0.2).
  const OpenLoopState s{1.0, 0.25, -2.0, 0.5, std::numbers::pi / 6, -0.75};
  const auto d = plant_derivative(s, 2.0, 3.0, 0.01, 0.1, -0.2);
  CHECK(d.x == 0.25);
  CHECK(d.y == 0.5);
  CHECK(d.th == -0.75);
  CHECK(d.vx == Approx(-1.0 + 0.03 * std::sqrt(3.0) / 2 + 0.1).epsilon(1e-14));   // -0.874019238
  CHECK(d.vy == Approx(std::sqrt(3.0) + 0.015 - 1.0 - 0.2).epsilon(1e-14));       //  0.547050808
  CHECK(d.om == 3.0);
  CHECK(d.vx == Approx(-0.8740192378864668).epsilon(1e-12));
  CHECK(d.vy == Approx(0.5470508075688772).epsilon(1e-12));
}

TEST_CASE("open-loop plant check of spec §11 to 1e-9", "[pvtol][plant]") {
  const auto s = open_loop_check(0.01, 10.0, 1e-3);
  CHECK(s.x == Approx(-34.2952905421).epsilon(1e-9));
  CHECK(s.vx == Approx(-7.62383038829).epsilon(1e-9));
  CHECK(s.y == Approx(-35.0618414126).epsilon(1e-9));
  CHECK(s.vy == Approx(-10.1072926598).epsilon(1e-9));
  CHECK(s.th == Approx(2.38654152447).epsilon(1e-9));
  CHECK(s.om == Approx(0.556217423497).epsilon(1e-9));
}

TEST_CASE("trajectory derivatives agree with central differences", "[pvtol][trajectory]") {
  for (auto kind : kAllTrajectories) {
    TrajectoryParams p;
    p.kind = kind;
    for (double t : {0.0 + 1e-3, 3.7, 11.2, 29.9}) {
      INFO(to_string(kind) << " t=" << t);
      const double h = 1e-5;
      const auto r = reference(p, t), rp = reference(p, t + h), rm = reference(p, t - h);
      CHECK(r.xd1 == Approx((rp.xd - rm.xd) / (2 * h)).margin(1e-7));
      CHECK(r.yd1 == Approx((rp.yd - rm.yd) / (2 * h)).margin(1e-7));
      CHECK(r.xd2 == Approx((rp.xd1 - rm.xd1) / (2 * h)).margin(1e-7));
      CHECK(r.yd2 == Approx((rp.yd1 - rm.yd1) / (2 * h)).margin(1e-7));
    }
  }
  // Shapes of §3: spiral_eight starts at amplitude 1.5 and ends at 0.5; circle starts at (1, 0).
  TrajectoryParams p;
  p.kind = TrajectoryKind::circle;
  CHECK(reference(p, 0.0).xd == 1.0);
  CHECK(reference(p, 0.0).yd == 0.0);
  p.kind = TrajectoryKind::spiral_eight;
  CHECK(reference(p, 15.0 / 4).xd == Approx(1.5 - 1.0 / 30.0 * 15.0 / 4));
  CHECK(reference(p, 30.0 + 15.0 / 4).xd == Approx(0.5 - 1.0 / 30.0 * 15.0 / 4));
}

TEST_CASE("disturbance model respects the bounds of spec §4", "[pvtol][disturbance]") {
  CHECK(smooth_step(11.0, 12.0, 1.0) == 0.0);
  CHECK(smooth_step(12.5, 12.0, 1.0) == Approx(0.5));
  CHECK(smooth_step(13.0, 12.0, 1.0) == 1.0);
  double m1 = 0, m2 = 0, md1 = 0, md2 = 0;
  const double h = 1e-3;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * h;
    const auto d = disturbance(t, 1.0), dn = disturbance(t + h, 1.0);
    m1 = std::max(m1, std::abs(d.psi1)), m2 = std::max(m2, std::abs(d.psi2));
    md1 = std::max(md1, std::abs(dn.psi1 - d.psi1) / h), md2 = std::max(md2, std::abs(dn.psi2 - d.psi2) / h);
  }
  CHECK(m1 <= 0.55);
  CHECK(m2 <= 0.30);
  CHECK(md1 <= 0.66);
  CHECK(md2 <= 0.39);
  CHECK(m1 > 0.4);  // the gust is really there
  CHECK(disturbance(14.0, 0.0).psi1 == 0.0);
}

namespace {

// Integrates one observer axis (eq. 27) against a known signal xb(t) with xb'' = a_known + psi.
struct ObserverRun {
  double max_e1 = 0, max_e2 = 0, max_e3 = 0;  // after t_settle
};
template <class Xb, class Xb1, class Psi, class Ak>
ObserverRun run_observer(Xb xb, Xb1 xb1, Psi psi, Ak a_known, double t_settle) {
  LoopSetup setup;
  const auto m = detail::make_model(setup);
  using V = Eigen::Vector3d;
  V z(xb(0.0), 0.0, 0.0);
  const double h = 1e-3;
  ObserverRun out;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    z = rk4_step(z, h, [&](int stage, const V& zs) {
      const double ts = stage == 0 ? t : (stage == 3 ? t + h : t + h / 2);
      const double e = xb(ts) - zs[0];
      const auto r = detail::observer_axis(m.om1, m.om2, m.om3, e, std::cbrt(e), zs[1], zs[2], a_known(ts));
      return V(r.dz1, r.dz2, r.dz3);
    });
    const double tn = (k + 1) * h;
    if (tn >= t_settle) {
      out.max_e1 = std::max(out.max_e1, std::abs(z[0] - xb(tn)));
      out.max_e2 = std::max(out.max_e2, std::abs(z[1] - xb1(tn)));
      out.max_e3 = std::max(out.max_e3, std::abs(z[2] - psi(tn)));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("observer estimates converge to a constant disturbance", "[pvtol][observer]") {
  const double p = 0.3;
  const auto r = run_observer([&](double t) { return 1.0 + 0.5 * t + 0.5 * p * t * t; },
                              [&](double t) { return 0.5 + p * t; }, [&](double) { return p; },
                              [](double) { return 0.0; }, 5.0);
  CHECK(r.max_e1 < 1e-6);
  CHECK(r.max_e2 < 1e-4);
  CHECK(r.max_e3 < 5e-3);
}

TEST_CASE("observer tracks a sinusoidal disturbance with a known acceleration", "[pvtol][observer]") {
  // xb'' = -1 + 0.4 sin(1.5 t): |psi'| = 0.6 <= L = 2.
  const auto r = run_observer([](double t) { return -0.5 * t * t - 0.4 / 2.25 * std::sin(1.5 * t); },
                              [](double t) { return -t - 0.4 / 1.5 * std::cos(1.5 * t); },
                              [](double t) { return 0.4 * std::sin(1.5 * t); }, [](double) { return -1.0; }, 5.0);
  CHECK(r.max_e1 < 1e-6);
  CHECK(r.max_e2 < 1e-3);
  CHECK(r.max_e3 < 2e-2);
}

TEST_CASE("initial state follows spec §5", "[pvtol][init]") {
  const Scenario sc(ScenarioSpec{});
  for (auto c : kAllControllers) {
    LoopSetup setup;
    setup.controller = c;
    const auto x = initial_state(sc, setup);
    const auto& r = sc.at(0);
    INFO(to_string(c));
    CHECK(x[kX] == r.xd - 0.5);
    CHECK(x[kY] == r.yd - 0.5);
    CHECK(x[kVX] == 0.0);
    CHECK(x[kTH] == 0.0);
    CHECK(x[kZ1X] == x[kX]);
    CHECK(x[kZ2X] == 0.0);
    CHECK(std::abs(x[kTHC]) > 0.0);  // the commanded angle at t = 0, not zero
    if (c == ControllerKind::ismc) {
      // s(0) = J2h + a1 J1 + (c a1)^2 I1 = 0
      const double s1 = (0.0 - r.xd1) + 3.0 * (x[kX] - r.xd) + (0.5 * 3.0) * (0.5 * 3.0) * x[kI1];
      CHECK(s1 == Approx(0.0).margin(1e-12));
    } else {
      CHECK(x[kI1] == 0.0);
    }
  }
}

TEST_CASE("scenario validates its time grid", "[pvtol][scenario]") {
  ScenarioSpec spec;
  spec.sim.dt = 0.0;
  CHECK_THROWS_AS(Scenario(spec), InputError);
  spec.sim.dt = 1e-3;
  spec.sim.horizon = 1.00005;
  CHECK_THROWS_AS(Scenario(spec), InputError);
  spec.sim.horizon = 1e4;
  spec.sim.dt = 1e-5;  // 10^9 steps: refused instead of allocating 190 GB
  CHECK_THROWS_AS(Scenario(spec), InputError);
  spec.sim.dt = 1e-3;
  spec.sim.horizon = 2.0;
  const Scenario sc(spec);
  CHECK(sc.steps() == 2000);
  CHECK(sc.second_half_start() == 1000);
  // The three grids hold the signals at t_k, t_k + h/2, t_k + h.
  CHECK(sc.mid(10).xd == sc.signals(10 * 1e-3 + 0.5e-3).xd);
  CHECK(sc.end(10).psi1 == sc.signals(10 * 1e-3 + 1e-3).psi1);
}
