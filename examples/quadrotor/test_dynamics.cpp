// Checks of the quadrotor's model that the CLI cannot see (run by ctest in this project):
//   1. the analytic derivatives: A', A'' and Rc' (through Wc), Wc' against central differences
//      of A, Rc and Wc along a simulated closed-loop trajectory (the state moves by the
//      dynamics, so d/dt of a function of (t, X) is its difference quotient);
//   2. the allocation: the rotor thrusts give back (f, M) through the paper's matrix.
// Exit status 0 when every check holds; each failure prints one line.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gaintune/core/rk4.hpp>

#include "dynamics.hpp"

namespace {

using namespace quadrotor;

Reference case1(double t) {  // the plugin's reference (quadrotor.cpp), written again independently
  const double w = std::numbers::pi, s = std::sin(w * t), c = std::cos(w * t);
  Reference r;
  r.x[0] = {0.4 * t, 0.4 * s, 0.6 * c};
  r.x[1] = {0.4, 0.4 * w * c, -0.6 * w * s};
  r.x[2] = {0.0, -0.4 * w * w * s, -0.6 * w * w * c};
  r.x[3] = {0.0, -0.4 * w * w * w * c, 0.6 * w * w * w * s};
  r.x[4] = {0.0, 0.4 * w * w * w * w * s, 0.6 * w * w * w * w * c};
  r.b1[0] = {c, s, 0.0};
  r.b1[1] = {-w * s, w * c, 0.0};
  r.b1[2] = {-w * w * c, -w * w * s, 0.0};
  return r;
}

int failures = 0;
void check(bool ok, const char* what, double got, double want, double tol) {
  if (ok) return;
  ++failures;
  std::printf("FAIL %s: %.12g vs %.12g (tolerance %.3g)\n", what, got, want, tol);
}
/// Every component within tol of the vector's size (at least 1).
void check_close(const char* what, const Vec3<double>& got, const Vec3<double>& want, double tol) {
  const double size = std::max(1.0, norm(want));
  for (int i = 0; i < 3; ++i) check(std::abs(got[i] - want[i]) <= tol * size, what, got[i], want[i], tol * size);
}

}  // namespace

int main() {
  const Params p;
  const Gains<double> k{16.0 * p.m, 5.6 * p.m, 8.81, 2.54};
  // The integration step; the difference quotient's half width (its truncation error, d^2/6 of
  // the third derivative, stays below 1e-6 of the values; roundoff below 1e-10).
  const double h = 1e-4, d = 2e-4;
  State<double> X{};
  X[6] = X[10] = X[14] = 1.0;
  auto rates = [&](double t, const State<double>& s, State<double>& dX) {
    const Control<double> c = control(p, k, broadcast<double>(case1(t)), s);
    plant_rates(p, s, c.f, c.M, dX);
  };
  auto advance = [&](double t, State<double>& s, double dt) {
    State<double> next;
    gaintune::rk4_step(s, dt, [&](int stage, const State<double>& xs, State<double>& dX) {
      rates(stage == 0 ? t : (stage == 3 ? t + dt : t + 0.5 * dt), xs, dX);
    }, next);
    s = next;
  };
  int checked = 0;
  double t = 0.0;
  for (int step = 0; step < 40000; ++step, t += h) {  // 4 s of the loop
    if (step % 5000 == 2500) {  // a point of the trajectory: differences over +-d
      State<double> before = X, after = X;
      // Integrate back and forth with small steps from the same state.
      for (int i = 0; i < 100; ++i) advance(t - i * (d / 100), before, -d / 100);
      for (int i = 0; i < 100; ++i) advance(t + i * (d / 100), after, d / 100);
      const auto c0 = command(p, k, broadcast<double>(case1(t)), X);
      const auto cm = command(p, k, broadcast<double>(case1(t - d)), before);
      const auto cp = command(p, k, broadcast<double>(case1(t + d)), after);
      auto diff = [&](const Vec3<double>& a, const Vec3<double>& b) { return scale(0.5 / d, b - a); };
      check_close("A' against (A(t+d) - A(t-d)) / 2d", c0.dA, diff(cm.A, cp.A), 1e-6);
      check_close("A'' against (A'(t+d) - A'(t-d)) / 2d", c0.ddA, diff(cm.dA, cp.dA), 1e-6);
      // hat(Wc) = Rc^T Rc': Wc against vee(Rc^T (Rc(t+d) - Rc(t-d)) / 2d).
      Mat3<double> dRc;
      for (int j = 0; j < 3; ++j) dRc.c[j] = diff(cm.Rc.c[j], cp.Rc.c[j]);
      check_close("Wc against the difference of Rc", c0.Wc, vee_skew_of_product(c0.Rc, dRc), 1e-6);
      check_close("Wc' against (Wc(t+d) - Wc(t-d)) / 2d", c0.dWc, diff(cm.Wc, cp.Wc), 1e-6);
      ++checked;
    }
    advance(t, X, h);
    orthonormalise(X);
  }
  check(checked == 8, "points checked", checked, 8, 0);
  // The allocation: rotor thrusts back through the matrix of (1).
  const Vec3<double> M{0.3, -0.7, 0.02};
  const double f = 45.0;
  const auto r = rotor_thrusts(p, f, M);
  check(std::abs(r[0] + r[1] + r[2] + r[3] - f) < 1e-12, "allocation: f", r[0] + r[1] + r[2] + r[3], f, 1e-12);
  check(std::abs(p.d * (r[3] - r[1]) - M[0]) < 1e-12, "allocation: M1", p.d * (r[3] - r[1]), M[0], 1e-12);
  check(std::abs(p.d * (r[0] - r[2]) - M[1]) < 1e-12, "allocation: M2", p.d * (r[0] - r[2]), M[1], 1e-12);
  check(std::abs(p.ctf * (-r[0] + r[1] - r[2] + r[3]) - M[2]) < 1e-12, "allocation: M3",
        p.ctf * (-r[0] + r[1] - r[2] + r[3]), M[2], 1e-12);
  std::printf("%d points of the trajectory checked, %d failures\n", checked, failures);
  return failures == 0 ? 0 : 1;
}
