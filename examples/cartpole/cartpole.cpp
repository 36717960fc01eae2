// A user's first closed-loop problem (docs/extending.md, "Your first problem"): the cart-pole
// under state feedback u = kp p + kv v + kt theta + kw omega, the pole starting 0.2 rad from
// upright. Nonlinear model (Barto, Sutton & Anderson 1983; l is the pole's half length), RK4,
// cost J = (integral of p^2 + theta^2 + w_u u^2) / TF, metrics for requirements, and a reference
// point from pole placement on the linearised model (Ackermann's formula). Built out of tree
// against the installed package:
//   cmake -S examples/cartpole -B build/cartpole -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/cartpole
//   gaintune --plugin build/cartpole/cartpole.so tune --problem cartpole --optimizer cmaes --budget 500 --out results/cp
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <gaintune/core/plugin.hpp>
#include <gaintune/core/registry.hpp>
#include <gaintune/problems/closed_loop/problem.hpp>

namespace cartpole {
namespace {

struct Spec {
  double horizon = 5.0, dt = 0.001, theta0 = 0.2, w_u = 0.01, band = 0.02, u_max = 50.0;
};
constexpr double kM = 1.0, km = 0.1, kl = 0.5, kg = 9.81;  // cart and pole mass (kg), half length (m), gravity

using State = Eigen::Vector4d;  // p, v, theta, omega

State derivative(const State& s, double u) {
  const double sin_t = std::sin(s[2]), cos_t = std::cos(s[2]), total = kM + km;
  const double temp = (u + km * kl * s[3] * s[3] * sin_t) / total;
  const double alpha = (kg * sin_t - cos_t * temp) / (kl * (4.0 / 3.0 - km * cos_t * cos_t / total));
  return {s[1], temp - km * kl * alpha * cos_t / total, s[3], alpha};
}

/// The gains that place the linearised loop's poles at -2, -2.5, -3, -3.5 (Ackermann).
std::vector<double> pole_placement() {
  const double den = kl * (4.0 / 3.0 - km / (kM + km));
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d B = Eigen::Vector4d::Zero();
  A(0, 1) = A(2, 3) = 1.0;
  A(3, 2) = kg / den;
  B[3] = -1.0 / ((kM + km) * den);
  A(1, 2) = -km * kl * A(3, 2) / (kM + km);
  B[1] = (1.0 - km * kl * B[3]) / (kM + km);
  Eigen::Matrix4d C;
  C << B, A * B, A * A * B, A * A * A * B;
  Eigen::Matrix4d phi = Eigen::Matrix4d::Identity();
  for (double p : {-2.0, -2.5, -3.0, -3.5}) phi = phi * (A - p * Eigen::Matrix4d::Identity());
  const Eigen::RowVector4d K = Eigen::RowVector4d(0, 0, 0, 1) * C.inverse() * phi;  // u = -K x
  return {-K[0], -K[1], -K[2], -K[3]};
}

struct Run {
  double cost = 0.0, settling = 0.0, u_peak = 0.0, effort = 0.0;
  bool fell = false;
};

class CartPole final : public gaintune::closed_loop::ClosedLoopProblem {
 public:
  explicit CartPole(Spec spec) : spec_(spec), steps_(static_cast<std::size_t>(std::lround(spec.horizon / spec.dt))) {
    set_variables(gaintune::closed_loop::DecisionVector({"kp", "kv", "kt", "kw"}, {0, 0, 0, 0}, {20, 30, 150, 40}));
    set_reference_points({{"poles", "pole placement on the linearised loop at -2, -2.5, -3, -3.5 (Ackermann)", pole_placement()}});
  }
  std::string name() const override { return "cartpole"; }
  void evaluate_point(std::span<const double> x, const gaintune::PointRequest& request) const override {
    refuse_unoffered(request);
    const Run r = simulate(x);
    if (!request.f.empty()) request.f[0] = r.cost;
    if (!request.metrics.empty()) metric_values(r, request.metrics);
  }
  std::vector<double> default_point() const override { return pole_placement(); }
  std::vector<gaintune::SeriesLayout> series_layout() const override { return {{"run", {"t", "p", "theta", "u"}}}; }
  std::vector<std::string> metric_names() const override { return {"J", "settling_time", "u_peak", "effort"}; }
  gaintune::PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    gaintune::TimeSeries series({"t", "p", "theta", "u"});
    const Run r = simulate(x, with_series ? &series : nullptr, every);
    gaintune::PointReport rep;
    rep.status = r.fell ? "diverged" : "ok";
    std::vector<double> m(4);
    metric_values(r, m);
    rep.metrics = {{"J", m[0], "(integral of p^2 + theta^2 + w_u u^2) / TF"},
                   {"settling_time", m[1], "s, after which |p| and |theta| stay within the band (inf: never)"},
                   {"u_peak", m[2], "largest |u|, N"},
                   {"effort", m[3], "integral of u^2 / TF, N^2"}};
    rep.parameters = {{"kp", x[0], "N/m"}, {"kv", x[1], "N s/m"}, {"kt", x[2], "N/rad"}, {"kw", x[3], "N s/rad"}};
    if (with_series) {
      rep.series_names = {"run"};
      rep.series.push_back(std::move(series));
      rep.figures = {{"states", "cart position and pole angle", "run", {{"t", "p"}, {"t", "theta"}}, "t", ""},
                     {"force", "the force on the cart", "run", {{"t", "u"}}, "t", "N"}};
    }
    return rep;
  }

 private:
  Run simulate(std::span<const double> x, gaintune::TimeSeries* series = nullptr, std::size_t every = 1) const {
    variables().check_size(x, "gain vector");
    State s(0.0, 0.0, spec_.theta0, 0.0);
    Run r;
    const double h = spec_.dt;
    auto record = [&](std::size_t k, double u) {
      const double row[] = {static_cast<double>(k) * h, s[0], s[2], u};
      if (series && k % every == 0) series->add_row(row);
    };
    double last_outside = 0.0;
    for (std::size_t k = 0; k < steps_; ++k) {
      const double u = std::clamp(x[0] * s[0] + x[1] * s[1] + x[2] * s[2] + x[3] * s[3], -spec_.u_max, spec_.u_max);
      record(k, u);
      r.cost += h * (s[0] * s[0] + s[2] * s[2] + spec_.w_u * u * u);
      r.effort += h * u * u;
      r.u_peak = std::max(r.u_peak, std::abs(u));
      if (std::abs(s[0]) > spec_.band || std::abs(s[2]) > spec_.band) last_outside = static_cast<double>(k + 1) * h;
      // Classic RK4 with the force held over the step.
      const State k1 = derivative(s, u), k2 = derivative(s + 0.5 * h * k1, u), k3 = derivative(s + 0.5 * h * k2, u),
                  k4 = derivative(s + h * k3, u);
      s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      if (!s.allFinite() || std::abs(s[2]) > 1.5) {  // the pole fell (or the state blew up): a penalty
        r.fell = true;
        r.cost += 100.0 * (1.0 + static_cast<double>(steps_ - k) * h);
        break;
      }
    }
    r.cost /= spec_.horizon;
    r.effort /= spec_.horizon;
    r.settling = r.fell || last_outside >= spec_.horizon ? std::numeric_limits<double>::infinity() : last_outside;
    return r;
  }
  static void metric_values(const Run& r, std::span<double> m) { m[0] = r.cost, m[1] = r.settling, m[2] = r.u_peak, m[3] = r.effort; }

  Spec spec_;
  std::size_t steps_;
};

const gaintune::OptionTable<Spec>& table() {
  static const auto t = gaintune::OptionTable<Spec>("problem cartpole")
                            .real("horizon", &Spec::horizon, 0.1, 100.0, "simulated time TF, s")
                            .real("dt", &Spec::dt, 1e-5, 0.01, "RK4 step, s")
                            .real("theta0", &Spec::theta0, -1.0, 1.0, "the pole's initial angle from upright, rad")
                            .real("w_u", &Spec::w_u, 0.0, 1e6, "weight of u^2 in J")
                            .real("band", &Spec::band, 1e-6, 1.0, "settling band of |p| (m) and |theta| (rad)")
                            .real("u_max", &Spec::u_max, 0.1, 1e6, "force limit, N");
  return t;
}

void register_problems(void* registry) {
  gaintune::ProblemEntry e{"cartpole", "cart-pole under state feedback, RK4 (examples/cartpole)", table().schema(),
                           [](const std::vector<gaintune::KeyValue>& kvs) -> std::unique_ptr<gaintune::Problem> {
                             Spec s;
                             table().set_all(s, kvs);
                             return std::make_unique<CartPole>(s);
                           }};
  e.metric_goals = true;  // require=settling_time<3, objectives=J+u_peak, ...
  static_cast<gaintune::ProblemRegistry*>(registry)->add(std::move(e));
}

}  // namespace
}  // namespace cartpole

extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "cartpole", "a cart-pole under state feedback (examples/cartpole)",
                                       nullptr, &cartpole::register_problems};
  return &info;
}
