// The PID problem on the Åström–Hägglund batch, checked independently: the sampled step
// response against the analytic ones, Ms against a brute-force dense grid, the Nyquist count
// against the roots of the characteristic polynomial, the constrained PI optimum against a
// dense grid search (which the optimizers must reach within 1 %), and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/Polynomials>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "problems/closed_loop/penalty.hpp"
#include "problems/pid/problem.hpp"

using namespace gaintune;
using namespace gaintune::pid;

namespace {

std::unique_ptr<PidProblem> make(const std::string& spec) {
  auto p = ProblemRegistry::global().make(spec);
  return std::unique_ptr<PidProblem>(static_cast<PidProblem*>(p.release()));
}

/// Brute force: max |1 / (1 + P C)| on `n` log-spaced points of the problem's frequency range.
double dense_ms(const PidProblem& p, const Controller& c, std::size_t n) {
  const double lo = 1e-3 / p.time_scale(), hi = 1e3 / p.time_scale();
  double ms = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = lo * std::pow(hi / lo, static_cast<double>(i) / static_cast<double>(n - 1));
    ms = std::max(ms, 1.0 / std::abs(1.0 + p.plant().response(w) * c.response(w)));
  }
  return ms;
}

/// Polynomial (ascending coefficients) product.
std::vector<double> mul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}
std::vector<double> add(std::vector<double> a, const std::vector<double>& b) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  return a;
}

/// Closed-loop RHP poles of a delay-free plant from the characteristic polynomial
/// s (1 + s Tf) D(s) + N(s) (kp s (1 + s Tf) + ki (1 + s Tf) + kd s^2).
int rhp_roots(const Plant& plant, const Controller& c) {
  std::vector<double> D{1.0};
  for (double tau : plant.lags()) D = mul(D, {1.0, tau});
  const std::vector<double> N{1.0, plant.zero()};
  const double tf = c.filter_time();
  const std::vector<double> filt = c.kd > 0.0 ? std::vector<double>{1.0, tf} : std::vector<double>{1.0};
  std::vector<double> ctrl = add(mul({0.0, c.kp}, filt), mul({c.ki}, filt));
  if (c.kd > 0.0) ctrl = add(ctrl, {0.0, 0.0, c.kd});
  const std::vector<double> chi = add(mul(mul({0.0, 1.0}, filt), D), mul(N, ctrl));
  Eigen::VectorXd coeffs(static_cast<long>(chi.size()));
  for (std::size_t i = 0; i < chi.size(); ++i) coeffs[static_cast<long>(i)] = chi[i];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(coeffs);
  int n = 0;
  for (const auto& r : solver.roots()) n += r.real() > 0.0;
  return n;
}

}  // namespace

TEST_CASE("pid: the sampled open-loop step response matches the analytic FOTD and 1/(s+1)^n responses", "[pid]") {
  const Controller none{0.0, 0.0, 0.0};  // u = 0: the load step is the plant's own step response
  {
    const auto p = make("pid:plant=fotd,T=2,L=1,controller=pi");
    closed_loop::SeriesRecorder rec(SampledLoop::channels(), 1, p->grid().steps());
    p->loop().load(none, &rec);
    const auto& s = rec.series;
    double worst = 0.0;
    for (std::size_t k = 0; k < s.rows(); ++k) {
      const double t = s.at(k, 0), y = s.at(k, 3);
      const double exact = t <= 1.0 ? 0.0 : 1.0 - std::exp(-(t - 1.0) / 2.0);
      // The delay is whole samples: the response starts one sample after t = L (ZOH).
      const double exact_zoh = t <= 1.0 + 1e-12 ? 0.0 : exact;
      worst = std::max(worst, std::abs(y - exact_zoh));
    }
    CHECK(worst < 1e-12);
  }
  for (int n : {3, 4, 8}) {
    const auto p = make("pid:plant=lag,n=" + std::to_string(n) + ",controller=pi");
    closed_loop::SeriesRecorder rec(SampledLoop::channels(), 1, p->grid().steps());
    p->loop().load(none, &rec);
    double worst = 0.0;
    for (std::size_t k = 0; k < rec.series.rows(); ++k) {
      const double t = rec.series.at(k, 0);
      double sum = 0.0, term = 1.0;
      for (int i = 0; i < n; ++i) sum += term, term *= t / (i + 1);
      worst = std::max(worst, std::abs(rec.series.at(k, 3) - (1.0 - std::exp(-t) * sum)));
    }
    INFO("n = " << n);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("pid: Ms on the refined grid agrees with a brute-force dense grid", "[pid]") {
  const std::vector<std::string> specs{"pid:plant=lag,n=4",          "pid:plant=fotd,T=0.1",
                                       "pid:plant=fotd,T=10,controller=pi", "pid:plant=sotd,T=1",
                                       "pid:plant=fourpole,alpha=0.2",      "pid:plant=rhpzero,alpha=2,controller=pi"};
  for (const auto& spec : specs) {
    const auto p = make(spec);
    for (const auto& ref : p->reference_points()) {
      const Controller c = p->controller(ref.x);
      const Robustness r = p->frequency().analyse(c);
      const double brute = dense_ms(*p, c, 400000);
      INFO(spec << " at " << ref.name << ": Ms " << r.ms << ", dense grid " << brute);
      CHECK(r.ms >= brute * (1.0 - 1e-9));  // the refined peak is never below the grid's
      CHECK(r.ms <= brute * (1.0 + 1e-6));
    }
  }
}

TEST_CASE("pid: the Nyquist count equals the RHP roots of the characteristic polynomial", "[pid]") {
  Rng rng(7);
  int unstable = 0, total = 0;
  for (const std::string spec : {"pid:plant=lag,n=4", "pid:plant=lag,n=8,controller=pi", "pid:plant=fourpole,alpha=0.5",
                                 "pid:plant=rhpzero,alpha=1", "pid:plant=lag,n=3"}) {
    const auto p = make(spec);
    for (int i = 0; i < 60; ++i) {
      std::vector<double> x(p->dimension());
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(p->bounds().lower[k], p->bounds().upper[k]);
      const Controller c = p->controller(x);
      const Robustness r = p->frequency().analyse(c);
      const int roots = rhp_roots(p->plant(), c);
      INFO(spec << " kp " << c.kp << " ki " << c.ki << " kd " << c.kd);
      REQUIRE(r.resolved);
      CHECK(r.rhp_poles == roots);
      unstable += roots > 0;
      ++total;
    }
  }
  CHECK(unstable > total / 10);  // the box holds unstable gains too: the check has teeth
  CHECK(unstable < total);
}

TEST_CASE("pid: unstable gains get the finite failure cost and violate the stability constraint", "[pid]") {
  const auto p = make("pid:plant=lag,n=4,controller=pi");
  const std::vector<double> x{p->bounds().upper[0], p->bounds().upper[1]};  // far too aggressive
  double c[2];
  const double f = p->evaluate_constrained(x, c);
  CHECK(std::isfinite(f));
  CHECK(f >= closed_loop::kFailureBase);
  CHECK(c[1] >= 1.0);
  CHECK(p->violation(c) > 0.0);
  const double nan = std::nan("");
  CHECK(std::isfinite(p->evaluate_constrained(std::vector<double>{nan, 0.1}, c)));
  CHECK(p->violation(c) > 0.0);
}

TEST_CASE("pid: a PI grid search finds the constrained optimum, the optimizers reach it within 1 %", "[pid][slow]") {
  for (const std::string spec : {"pid:plant=lag,n=4,controller=pi", "pid:plant=fotd,T=1,controller=pi"}) {
    const auto p = make(spec);
    // Dense grid, then a finer grid around the best feasible point.
    double best = HUGE_VAL, bkp = 0, bki = 0;
    double lo0 = p->bounds().lower[0], hi0 = p->bounds().upper[0], lo1 = p->bounds().lower[1], hi1 = p->bounds().upper[1];
    for (int pass = 0; pass < 3; ++pass) {
      const int n = 120;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const std::vector<double> x{lo0 + (hi0 - lo0) * i / n, lo1 + (hi1 - lo1) * j / n};
          double c[2];
          const double f = p->evaluate_constrained(x, c);
          if (p->violation(c) == 0.0 && f < best) best = f, bkp = x[0], bki = x[1];
        }
      const double w0 = 3.0 * (hi0 - lo0) / n, w1 = 3.0 * (hi1 - lo1) / n;
      lo0 = std::max(p->bounds().lower[0], bkp - w0), hi0 = std::min(p->bounds().upper[0], bkp + w0);
      lo1 = std::max(p->bounds().lower[1], bki - w1), hi1 = std::min(p->bounds().upper[1], bki + w1);
    }
    INFO(spec << ": grid optimum IAE " << best << " at kp " << bkp << ", ki " << bki);
    REQUIRE(std::isfinite(best));
    // CMA-ES with IPOP restarts: a single start can stall on the Ms boundary (condition).
    const std::vector<std::pair<std::string, std::vector<KeyValue>>> algs{
        {"cmaes", {{"ipop", "true"}}}, {"nlopt:LN_COBYLA", {}}, {"fa", {}}, {"nlopt:AUGLAG", {}}};
    for (const auto& [alg, opts] : algs) {
      auto opt = OptimizerRegistry::global().make(alg, opts);
      RunOptions ro;
      ro.seed = 2;
      const RunResult r = minimize(*p, *opt, Budget{3000, std::nullopt, std::nullopt}, ro);
      INFO(alg << ": " << r.brief());
      CHECK(r.best_violation == 0.0);
      CHECK(r.best_f <= best * 1.01);
      CHECK(r.best_f >= best * 0.99);  // the grid is a fair reference: nobody is far below it
    }
  }
}

TEST_CASE("pid: bad plant parameters and settings are refused with one line naming the key", "[pid]") {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"pid:plant=fotd,T=0", "option 'T': 0 not allowed (allowed: [0.001, 10000])"},
      {"pid:plant=fotd,L=0", "L: 0 outside (0, 1000]"},
      {"pid:plant=fotd,L=1,dt=0.3", "is not a whole number of steps"},
      {"pid:ms_max=1", "ms_max: 1 must lie in (1, 10]"},
      {"pid:ms_max=0.5", "option 'ms_max': 0.5 not allowed"},
      {"pid:horizon=3", "horizon: 3 is too short for the load response"},
      {"pid:plant=rhpzero,alpha=0", "alpha: 0 outside (0, 10]"},
      {"pid:plant=fourpole,alpha=2", "alpha: 2 outside (0, 1]"},
      {"pid:plant=lag,n=9", "option 'n': 9 not allowed"},
      {"pid:plant=fotd,L=1,dt=1e-4", "at most 8192 allowed"},
      {"pid:plant=bode", "option 'plant': 'bode' not allowed (allowed: fotd | sotd | lag | fourpole | rhpzero)"},
  };
  for (const auto& [spec, msg] : bad) {
    INFO(spec);
    CHECK_THROWS_AS(ProblemRegistry::global().make(spec), InputError);
    CHECK_THROWS_WITH(ProblemRegistry::global().make(spec), Catch::Contains(msg));
  }
}

TEST_CASE("pid: the tuning rules on the FOTD they are defined for", "[pid]") {
  // FOTD K = 1, L = 1, T = 2 (tau = 1/3), by hand from the published formulas.
  const Fotd m{1.0, 1.0, 2.0};
  const RuleGains zn = ziegler_nichols(m, false);
  CHECK(zn.kp == Approx(0.9 * 2.0));
  CHECK(zn.ki == Approx(1.8 / 3.0));
  const RuleGains a = amigo(m, true);
  CHECK(a.kp == Approx(0.2 + 0.45 * 2.0));
  CHECK(a.ki == Approx(1.1 / ((0.4 + 1.6) / 1.2)));
  CHECK(a.kd == Approx(1.1 * 0.5 * 2.0 / 2.3));
  const RuleGains api = amigo(m, false);
  CHECK(api.kp == Approx(0.15 + (0.35 - 2.0 / 9.0) * 2.0));
  CHECK(api.ki == Approx(api.kp / (0.35 + 13.0 * 4.0 / (4.0 + 24.0 + 7.0))));
  const auto p = make("pid:plant=lag,n=4,controller=pi");
  const auto h = p->plant().half_rule(1);  // tau1 = 1 + 1/2, theta = 1/2 + 1 + 1
  CHECK(h.tau1 == Approx(1.5));
  CHECK(h.theta == Approx(2.5));
  const RuleGains s = simc(h, false);
  CHECK(s.kp == Approx(1.5 / 5.0));
  CHECK(s.ki == Approx(0.3 / 1.5));
  // The tangent FOTD of 1/(s+1)^4: the steepest point is at t = 3 (y'' = 0), y(3) and y'(3) exact.
  const Fotd t = p->plant().fotd_tangent();
  const double y3 = 1.0 - std::exp(-3.0) * (1.0 + 3.0 + 4.5 + 4.5), s3 = std::exp(-3.0) * 27.0 / 6.0;
  CHECK(t.L == Approx(3.0 - y3 / s3).epsilon(1e-3));
}

TEST_CASE("pid: AMIGO against the optimum at its own Ms — PI close everywhere, PID conservative when lag-dominated",
          "[pid][slow]") {
  // docs/pid.md, measured over the batch with scripts/pid-table; here one lag-dominated
  // (tau = 0.09) and one delay-dominated (tau = 0.91) FOTD process.
  auto ratio = [](const std::string& base) {
    const auto p = make(base);
    const auto amigo = p->reference_points().front();
    REQUIRE(amigo.name == "amigo");
    const PointReport rep = p->report(amigo.x, 1, false);
    double iae = 0, ms = 0;
    for (const auto& m : rep.metrics) {
      if (m.name == "iae_load") iae = m.value;
      if (m.name == "ms") ms = m.value;
    }
    const auto at_ms = make(base + ",ms_max=" + format_exact(ms));
    double best = HUGE_VAL;  // the best of three CMA-ES (IPOP) seeds: a single one can stop in a local optimum
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      auto opt = OptimizerRegistry::global().make("cmaes", {{"ipop", "true"}});
      RunOptions ro;
      ro.seed = seed;
      const RunResult r = minimize(*at_ms, *opt, Budget{3000, std::nullopt, std::nullopt}, ro);
      if (r.best_violation == 0.0) best = std::min(best, r.best_f);
    }
    INFO(base << ": AMIGO IAE " << iae << " at Ms " << ms << ", optimum at that Ms " << best);
    CHECK(best <= iae * 1.001);  // the optimum at AMIGO's robustness is never worse than AMIGO
    return iae / best;
  };
  const double pi_lag = ratio("pid:plant=fotd,T=10,controller=pi"), pi_delay = ratio("pid:plant=fotd,T=0.1,controller=pi");
  const double pid_lag = ratio("pid:plant=fotd,T=10,controller=pid"), pid_delay = ratio("pid:plant=fotd,T=0.1,controller=pid");
  INFO("PI " << pi_lag << " / " << pi_delay << ", PID " << pid_lag << " / " << pid_delay);
  // Measured: PI 1.08 / 1.00, PID 1.32 / 1.06 (docs/pid.md has the whole batch).
  CHECK(pi_lag < 1.12);
  CHECK(pi_delay < 1.05);
  CHECK(pid_delay < 1.1);
  CHECK(pid_lag > 1.2);
  CHECK(pid_lag > pid_delay + 0.15);
}

TEST_CASE("reports: series_layout() and metric_names() name the series, channels and metrics report() returns", "[pid][pvtol]") {
  // Suite files are checked against series_layout() at load, without simulating: it must be
  // what report() writes, for every closed-loop problem and variant.
  for (const std::string spec : {"pid", "pid:plant=fotd,controller=pi", "pvtol:controller=hob,horizon=2",
                                 "pvtol:controller=smc,horizon=2,robust=mean,scenarios=3",
                                 "pvtol:controller=hob,horizon=2,robust=cvar10,scenarios=2",
                                 "pvtol:controller=hob,horizon=2,require=rms_error<0.01+settling_time<5",
                                 "pid:require=overshoot<0.2,objectives=iae_load+ms"}) {
    CAPTURE(spec);
    const auto problem = ProblemRegistry::global().make(spec);
    const PointReporter* reporter = problem->reporter();
    REQUIRE(reporter);
    const PointReport rep = reporter->report(problem->reference_points().front().x, 50, true);
    std::vector<SeriesLayout> from_report;
    for (std::size_t i = 0; i < rep.series.size(); ++i) from_report.push_back({rep.series_names[i], rep.series[i].channels()});
    CHECK(reporter->series_layout() == from_report);
    CHECK(!from_report.empty());
    std::vector<std::string> metrics;
    for (const auto& m : rep.metrics) metrics.push_back(m.name);
    CHECK(reporter->metric_names() == metrics);
  }
}
