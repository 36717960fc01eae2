// The algorithms: registry round-trips, FA/FOFA (docs/design/optimizers.md §5), CMA-ES sanity figures,
// NLopt adapter, Ceres refinement, beating random search, and determinism across thread counts.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <thread>
#include <tuple>

#include "analysis/summary.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "optimizers/ceres_refine.hpp"
#include "optimizers/cmaes.hpp"
#include "optimizers/firefly.hpp"
#include "optimizers/pso.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/textbook.hpp"
#include "thread_recorder.hpp"

using namespace gaintune;
using benchmarks::Textbook;
using benchmarks::TextbookFunction;

namespace {

RunResult run(const Problem& p, const std::string& name, std::size_t budget, std::uint64_t seed,
              const std::vector<KeyValue>& opts = {}, int threads = 1, std::optional<double> target = std::nullopt) {
  auto opt = OptimizerRegistry::global().make(name, opts);
  RunOptions ro;
  ro.seed = seed;
  ro.threads = threads;
  return minimize(p, *opt, Budget{budget, target, std::nullopt}, ro);
}

bool same(const RunResult& a, const RunResult& b) {
  return a.best_x == b.best_x && a.best_f == b.best_f && a.evaluations == b.evaluations && a.trace == b.trace &&
         a.notes == b.notes;
}

// An identity-transparent wrapper that shifts a problem and its box by o (for equivariance).
class Shifted final : public Problem {
 public:
  Shifted(const Problem& p, double o) : p_(p), o_(o) {
    bounds_ = p.bounds();
    for (auto& v : bounds_.lower) v += o;
    for (auto& v : bounds_.upper) v += o;
  }
  std::string name() const override { return "shifted"; }
  const Bounds& bounds() const override { return bounds_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
    std::vector<double> y(x.begin(), x.end());
    for (auto& v : y) v -= o_;
    return p_.evaluate(y);
  }

 private:
  const Problem& p_;
  double o_;
  Bounds bounds_;
};

// Records every evaluated point (serial use only).
class Recorder final : public Problem {
 public:
  explicit Recorder(const Problem& p) : p_(p) {}
  std::string name() const override { return p_.name(); }
  const Bounds& bounds() const override { return p_.bounds(); }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
    points.emplace_back(x.begin(), x.end());
    return p_.evaluate(x);
  }
  mutable std::vector<std::vector<double>> points;

 private:
  const Problem& p_;
};

}  // namespace

TEST_CASE("registry: every optimizer's name round-trips and its schema defaults parse back", "[registry]") {
  auto& reg = OptimizerRegistry::global();
  std::vector<std::string> names;
  for (const auto* e : reg.entries()) names.push_back(e->name);
  for (const char* must : {"random", "fa", "fofa", "cmaes", "pso", "spso2011", "ceres", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH",
                           "nlopt:GN_DIRECT_L", "nlopt:G_MLSL_LDS", "nlopt:LN_BOBYQA", "nlopt:LN_NELDERMEAD",
                           "nlopt:LN_SBPLX", "nlopt:LN_COBYLA"}) {
    INFO(must);
    CHECK(std::find(names.begin(), names.end(), must) != names.end());
  }
  for (const auto* e : reg.entries()) {
    INFO(e->name);
    std::vector<KeyValue> defaults;
    for (const auto& s : e->options) defaults.push_back({s.name, s.default_value});
    const auto opt = reg.make(e->name, defaults);
    CHECK(opt->name() == e->name);
    for (const auto& s : e->options) CHECK(opt->options().at(s.name) == s.default_value);
  }
  CHECK(reg.make("fofa+ceres", {{"share", "0.5"}, {"ceres.max_iterations", "5"}, {"omega", "0.9"}})->name() == "fofa+ceres");
  CHECK_THROWS_AS(reg.make("nope"), InputError);
  CHECK_THROWS_AS(reg.make("fa", {{"omega", "0.5"}}), InputError);  // FOFA-only option
  CHECK_THROWS_AS(reg.make("fofa", {{"memory", "none"}}), InputError);
  CHECK_THROWS_AS(reg.make("nlopt:LD_MMA"), InputError);
  CHECK_THROWS_AS(reg.make("nlopt:G_MLSL_LDS", {{"local", "GN_ISRES"}}), InputError);
  CHECK_THROWS_AS(reg.make("cmaes+ceres", {{"share", "2"}}), InputError);
}

TEST_CASE("gl_coeffs: Grünwald-Letnikov coefficients are exact", "[fofa]") {
  const auto c = gl_coefficients(0.7);
  CHECK(c[0] == Approx(0.7).epsilon(1e-15));
  CHECK(c[1] == Approx(0.105).epsilon(1e-15));
  CHECK(c[2] == Approx(0.0455).epsilon(1e-15));
  CHECK(c[3] == Approx(0.0261625).epsilon(1e-15));
  CHECK(c[0] + c[1] + c[2] + c[3] == Approx(0.8766625).epsilon(1e-15));
  CHECK(gl_coefficients(1.0) == std::array<double, 4>{1.0, 0.0, 0.0, 0.0});
}

TEST_CASE("fofa with omega = 1 reproduces fa bit for bit (every memory variant that reduces to FA)", "[fofa]") {
  const TextbookFunction p(Textbook::rastrigin, 5, true, 4);
  const std::vector<KeyValue> common{{"population", "12"}, {"beta0", "1.8"}, {"gamma", "0.9"}};
  const auto fa = run(p, "fa", 600, 11, common);
  for (const char* memory : {"positions", "anchored"}) {
    for (const char* origin : {"raw", "lower", "centre", "upper"}) {
      INFO(memory << " " << origin);
      auto opts = common;
      opts.push_back({"omega", "1"});
      opts.push_back({"memory", memory});
      opts.push_back({"origin", origin});
      CHECK(same(run(p, "fofa", 600, 11, opts), fa));
    }
  }
  // Displacements is not FA at omega = 1: v(t+1) = v(t) + m keeps every past move (momentum).
  auto opts = common;
  opts.push_back({"omega", "1"});
  opts.push_back({"memory", "displacements"});
  CHECK_FALSE(same(run(p, "fofa", 600, 11, opts), fa));
}

TEST_CASE("positions variant decays toward the origin with zero attraction (the documented bias)", "[fofa]") {
  // n = 1, alpha = 0: no brighter firefly and no random walk, so only eq. (5)'s memory acts:
  // x(t+1) = sum_k c_k x(t+1-k), a filter with gain S = 0.877 < 1 whose fixed point is 0.
  const TextbookFunction p(Textbook::sphere, 3, true, 9);
  Recorder rec(p);
  const std::vector<KeyValue> opts{{"population", "1"}, {"alpha", "0"}, {"memory", "positions"}, {"omega", "0.7"}};
  run(rec, "fofa", 60, 5, opts);
  REQUIRE(rec.points.size() == 60);
  const double n0 = std::hypot(rec.points[0][0], rec.points[0][1], rec.points[0][2]);
  const double n30 = std::hypot(rec.points[30][0], rec.points[30][1], rec.points[30][2]);
  const double n59 = std::hypot(rec.points[59][0], rec.points[59][1], rec.points[59][2]);
  CHECK(n30 < 0.10 * n0);  // dominant root 0.906 per generation: ~5 % left after 30
  CHECK(n59 < n30);
  CHECK(n59 > 0.0);
  // The displacements variant does not move at all in the same setting (start at rest).
  Recorder still(p);
  run(still, "fofa", 20, 5, {{"population", "1"}, {"alpha", "0"}, {"memory", "displacements"}});
  CHECK(still.points.back() == still.points.front());
  // In the frame of origin o the same filter decays toward o (the shifted-bounds study of
  // docs/paper-reproduction.md moves o to the box's upper corner and centre).
  for (const char* origin : {"upper", "centre"}) {
    INFO(origin);
    Recorder toward(p);
    run(toward, "fofa", 60, 5, {{"population", "1"}, {"alpha", "0"}, {"memory", "positions"}, {"origin", origin}});
    const auto& b = p.bounds();
    auto dist = [&](const std::vector<double>& x) {
      double s = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double o = std::string(origin) == "upper" ? b.upper[k] : 0.5 * (b.lower[k] + b.upper[k]);
        s += (x[k] - o) * (x[k] - o);
      }
      return std::sqrt(s);
    };
    CHECK(dist(toward.points[59]) < 0.10 * dist(toward.points[0]));
  }
}

TEST_CASE("fa, cmaes, pso and spso2011 are shift-equivariant: moving the box and the function moves every point", "[fofa][shift]") {
  // Why the shifted-bounds study of docs/paper-reproduction.md reruns only FOFA: for these
  // algorithms the search coordinates' origin does not matter (up to rounding).
  const TextbookFunction p(Textbook::sphere, 4, false);
  const double o = 3.0;
  const Shifted q(p, o);
  for (const char* name : {"fa", "cmaes", "pso", "spso2011"}) {
    INFO(name);
    Recorder a(p), b(q);
    run(a, name, 300, 3, {});
    run(b, name, 300, 3, {});
    REQUIRE(a.points.size() == b.points.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i)
      for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, std::abs(b.points[i][k] - o - a.points[i][k]));
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("displacements and anchored variants are shift-equivariant, positions is not", "[fofa]") {
  const TextbookFunction p(Textbook::sphere, 4, false);
  const double o = 3.0;
  const Shifted q(p, o);
  for (const char* memory : {"displacements", "anchored", "positions"}) {
    INFO(memory);
    const std::vector<KeyValue> opts{{"population", "10"}, {"memory", memory}};
    Recorder a(p), b(q);
    run(a, "fofa", 300, 3, opts);
    run(b, "fofa", 300, 3, opts);
    REQUIRE(a.points.size() == b.points.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i)
      for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, std::abs(b.points[i][k] - o - a.points[i][k]));
    if (std::string(memory) == "positions") CHECK(worst > 0.1);  // the pull toward 0 moves with the frame
    else CHECK(worst < 1e-9);                                    // equal up to rounding
  }
}

TEST_CASE("history follows identity: permuted storage gives the same run", "[fofa]") {
  const TextbookFunction p(Textbook::rastrigin, 3, true, 2);
  for (const char* memory : {"positions", "displacements", "anchored"}) {
    INFO(memory);
    FireflyOptions o = FireflyOptions::fofa_defaults();
    o.population = 8;
    o.memory = memory;
    o.order = "brightest_first";
    Firefly plain(o, "fofa");
    Firefly permuted(o, "fofa", {7, 3, 5, 0, 6, 1, 4, 2});
    RunOptions ro;
    ro.seed = 21;
    const auto a = minimize(p, plain, Budget{400, std::nullopt, std::nullopt}, ro);
    const auto b = minimize(p, permuted, Budget{400, std::nullopt, std::nullopt}, ro);
    CHECK(same(a, b));
  }
}

TEST_CASE("firefly evaluation counts are exact, the archive is monotone, partial last generation", "[fa][fofa]") {
  const TextbookFunction p(Textbook::sphere, 5, true, 1);
  for (const char* name : {"fa", "fofa"}) {
    INFO(name);
    const auto r = run(p, name, 2500, 1);  // 50 generations of 50
    CHECK(r.evaluations == 2500);
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      CHECK(r.trace[i].best_f < r.trace[i - 1].best_f);
      CHECK(r.trace[i].evals > r.trace[i - 1].evals);
    }
    CHECK(r.trace.back().best_f == r.best_f);
    Recorder rec(p);
    run(rec, name, 130, 1, {{"population", "20"}});  // 6 generations + 10 of the 7th
    CHECK(rec.points.size() == 130);
  }
  // Yang's schedule: G generations in total, the first move already damped (D13).
  FireflyOptions o;
  Firefly fa(o, "fa");
  Rng rng(1);
  fa.initialize(p.bounds(), 2500, rng);
  // By hand: q = (0.005 / 0.9)^(1/50) = 0.9013522556..., alpha_1 = 0.25 q, and after all G = 50
  // generations alpha_G = 0.25 (0.005 / 0.9) exactly: the schedule ends where Yang's does.
  CHECK(fa.alpha_at(1) == Approx(0.22533806391146924).epsilon(1e-12));
  CHECK(fa.alpha_at(50) == Approx(0.001388888888888889).epsilon(1e-12));
}

TEST_CASE("gamma acts on normalised distances: scaling the box by 10 leaves FA unchanged", "[fa]") {
  const TextbookFunction p(Textbook::ellipsoid, 4, true, 5);
  class Scaled final : public Problem {
   public:
    explicit Scaled(const Problem& p) : p_(p) {
      b_ = p.bounds();
      for (auto& v : b_.lower) v *= 10;
      for (auto& v : b_.upper) v *= 10;
    }
    std::string name() const override { return "scaled"; }
    const Bounds& bounds() const override { return b_; }
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
      std::vector<double> y(x.begin(), x.end());
      for (auto& v : y) v /= 10;
      return p_.evaluate(y);
    }
    const Problem& p_;
    Bounds b_;
  } q(p);
  Recorder a(p), b(q);
  run(a, "fa", 400, 8, {{"population", "10"}});
  run(b, "fa", 400, 8, {{"population", "10"}});
  double worst = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, std::abs(b.points[i][k] / 10 - a.points[i][k]));
  CHECK(worst < 1e-9);
}

TEST_CASE("CMA-ES textbook figures on 10-D BBOB f1, f8, f10 (optimizers.md, CMA-ES section)", "[cmaes][slow]") {
  // lambda = 10, sigma0 = 2 raw, x0 ~ U[-4, 4]^10, instances 1-5, 15 runs, target f* + 1e-8.
  struct Ref {
    int f;
    double median;
  };
  // "No bound handling": the BBOB function is evaluated on a box so wide ([-100, 100]^10) that
  // the samples never reach it; x0_inner = 0.04 gives x0 ~ U[-4, 4]^10.
  class Unbounded final : public Problem {
   public:
    explicit Unbounded(const bbob::BbobFunction& f) : f_(f) {
      b_ = {std::vector<double>(f.dimension(), -100.0), std::vector<double>(f.dimension(), 100.0)};
    }
    std::string name() const override { return f_.name(); }
    const Bounds& bounds() const override { return b_; }
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const { return f_.evaluate_unbounded(x); }

   private:
    const bbob::BbobFunction& f_;
    Bounds b_;
  };
  // The reference figures are those of a textbook CMA-ES with positive weights: that variant
  // must match them within 10 % (their own spread is about +-8 %). Active CMA (the default) must
  // solve the sphere as fast and the rotated ellipsoid clearly faster (its point, Jastrebski &
  // Arnold 2006); on Rosenbrock it may stop in the local minimum now and then.
  std::map<std::pair<int, std::string>, double> medians;
  for (const std::string weights : {"positive", "active"}) {
    for (const Ref ref : {Ref{1, 1462}, Ref{8, 6241}, Ref{10, 6105}}) {
      std::vector<double> evals;
      int solved = 0;
      for (int r = 0; r < 15; ++r) {
        const bbob::BbobFunction bbob_fn(ref.f, 10, 1 + r % 5);
        const Unbounded fn(bbob_fn);
        const auto res = run(fn, "cmaes", 100000, 1000 + r,
                             {{"lambda", "10"}, {"sigma0", "2"}, {"normalize", "false"}, {"x0_inner", "0.04"},
                              {"weights", weights}},
                             1, *bbob_fn.known_optimum() + 1e-8);
        INFO(weights << " f" << ref.f << " run " << r << " best " << res.best_f - *bbob_fn.known_optimum() << " stop "
                     << res.stop_detail);
        if (weights == "positive" || ref.f != 8) CHECK(res.stop == StopReason::target_reached);
        if (res.stop == StopReason::target_reached) {
          ++solved;
          evals.push_back(static_cast<double>(res.trace.back().evals));
        }
      }
      const double med = analysis::median(evals);
      medians[{ref.f, weights}] = med;
      WARN("CMA-ES textbook (" << weights << "): BBOB f" << ref.f << " 10-D median evaluations " << med << " (reference "
                               << ref.median << "), range " << analysis::quantile(evals, 0) << "-"
                               << analysis::quantile(evals, 1) << ", " << solved << "/15");
      if (weights == "positive") CHECK(med == Approx(ref.median).epsilon(0.10));
      if (weights == "active" && ref.f == 8) CHECK(solved >= 12);
    }
  }
  CHECK(medians[{1, "active"}] == Approx(1462).epsilon(0.10));
  CHECK(medians[{10, "active"}] < 0.85 * medians[{10, "positive"}]);
}

TEST_CASE("CMA-ES with framework defaults solves 10-D sphere, ellipsoid and Rosenbrock", "[cmaes]") {
  // Framework defaults (normalised box, sigma0 = 0.3, x0 uniform in the box, clipping at the
  // bounds) plus IPOP, budgets about twice the textbook medians (1462, 6105, 6241). Rosenbrock
  // has a local minimum that a CMA-ES run without restarts reaches now and then: "k of n seeds".
  struct Case {
    Textbook kind;
    std::size_t budget;
    int need;
  };
  for (const Case c : {Case{Textbook::sphere, 3000, 20}, Case{Textbook::ellipsoid, 12000, 20},
                       Case{Textbook::rosenbrock, 15000, 16}}) {  // measured: 20, 20, 18 of 20
    const TextbookFunction fn(c.kind, 10, true, 3);
    int solved = 0;
    std::vector<double> evals;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const auto res = run(fn, "cmaes", c.budget, seed, {{"ipop", "true"}}, 1, 1e-8);
      if (res.best_f < 1e-8) {
        ++solved;
        evals.push_back(static_cast<double>(res.trace.back().evals));
      }
    }
    WARN("CMA-ES defaults: " << fn.name() << ": " << solved << "/20 reach 1e-8 within " << c.budget
                             << ", median evaluations " << (evals.empty() ? 0.0 : analysis::median(evals)));
    CHECK(solved >= c.need);
  }
}

TEST_CASE("CMA-ES IPOP doubles lambda at every restart", "[cmaes]") {
  const TextbookFunction fn(Textbook::rastrigin, 5, true, 2);
  const auto res = run(fn, "cmaes", 20000, 3, {{"ipop", "true"}, {"tol_fun", "1e-6"}, {"tol_x", "1e-7"}});
  const auto hist = res.notes.at("cmaes_lambda_history");
  INFO(hist);
  CHECK(hist.rfind("8,16,32", 0) == 0);
  CHECK(std::stoi(res.notes.at("cmaes_restarts")) >= 2);
  CHECK(res.evaluations <= 20000);
}

TEST_CASE("NLopt algorithms through the registry: budget, seeded reproducibility, concurrency", "[nlopt]") {
  const TextbookFunction fn(Textbook::rastrigin, 4, true, 6);
  for (const char* name : {"nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH", "nlopt:GN_DIRECT_L", "nlopt:G_MLSL_LDS",
                           "nlopt:LN_BOBYQA", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX", "nlopt:LN_COBYLA"}) {
    INFO(name);
    const auto a = run(fn, name, 400, 17);
    const auto b = run(fn, name, 400, 17);
    CHECK(a.evaluations <= 400);
    CHECK(a.evaluations > 10);
    CHECK(same(a, b));
    CHECK_FALSE(a.notes.at("nlopt_result").empty());
    // Two seeded runs in two threads at once equal the same runs alone (NLopt's RNG is per thread).
    const auto c = run(fn, name, 400, 18);
    RunResult ca, cc;
    std::thread t1([&] { ca = run(fn, name, 400, 17); });
    std::thread t2([&] { cc = run(fn, name, 400, 18); });
    t1.join();
    t2.join();
    CHECK(same(ca, a));
    CHECK(same(cc, c));
  }
  // Stochastic algorithms depend on the seed.
  CHECK(run(fn, "nlopt:GN_CRS2_LM", 400, 1).best_x != run(fn, "nlopt:GN_CRS2_LM", 400, 2).best_x);
}

TEST_CASE("NLopt local algorithms and Ceres converge on Rosenbrock", "[nlopt][ceres]") {
  // 3-D: the 4-D Rosenbrock function has a local minimum (f = 3.70) that traps local searches.
  const TextbookFunction fn(Textbook::rosenbrock, 3, true, 8);
  for (const char* name : {"nlopt:LN_BOBYQA", "nlopt:LN_SBPLX", "nlopt:LN_NELDERMEAD"}) {
    INFO(name);
    CHECK(run(fn, name, 20000, 1, {{"x0", "centre"}}).best_f < 1e-6);
  }
  CHECK(run(fn, "ceres", 5000, 1).best_f < 1e-10);
}

TEST_CASE("Ceres refinement: from a fixed start on Rosenbrock the value drops by >= 1e6", "[ceres]") {
  const TextbookFunction fn(Textbook::rosenbrock, 5, false);
  const std::vector<double> x0{-1.2, 1.0, -1.2, 1.0, -1.2};
  const double f0 = fn.evaluate(x0);
  EvaluationContext ctx(fn, Budget{2000, std::nullopt, std::nullopt});
  CeresRefiner refiner;
  refiner.refine(ctx, x0);
  INFO("f0 = " << f0 << ", refined " << ctx.best_f() << " after " << ctx.evaluations());
  CHECK(ctx.best_f() <= f0 / 1e6);
  CHECK(ctx.evaluations() <= 2000);
}

TEST_CASE("A+ceres never exceeds its budget and reports the true cost", "[ceres]") {
  const TextbookFunction fn(Textbook::ellipsoid, 6, true, 4);
  for (std::size_t budget : {50u, 100u, 333u, 1000u}) {
    for (const char* name : {"fa+ceres", "cmaes+ceres", "random+ceres", "nlopt:LN_BOBYQA+ceres"}) {
      INFO(name << " budget " << budget);
      const auto r = run(fn, name, budget, 2);
      CHECK(r.evaluations <= budget);
      CHECK(r.best_f == fn.evaluate(r.best_x));  // the true cost of an evaluated point
    }
  }
  // The refinement helps: fa+ceres beats fa on a smooth problem at the same budget, seed after seed.
  int wins = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) wins += run(fn, "fa+ceres", 2000, seed).best_f < run(fn, "fa", 2000, seed).best_f;
  CHECK(wins >= 7);
}

TEST_CASE("FA, CMA-ES and NLopt global algorithms beat random search on shifted sphere and ellipsoid", "[slow]") {
  for (auto kind : {Textbook::sphere, Textbook::ellipsoid}) {
    const TextbookFunction fn(kind, 10, true, 12);
    auto median_of = [&](const std::string& name, const std::vector<KeyValue>& opts = {}) {
      std::vector<double> best;
      for (std::uint64_t s = 1; s <= 10; ++s) best.push_back(run(fn, name, 2000, s, opts).best_f);
      return analysis::median(best);
    };
    const double random = median_of("random");
    for (const char* name : {"fa", "cmaes", "pso", "spso2011", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH",
                             "nlopt:GN_DIRECT_L", "nlopt:G_MLSL_LDS"}) {
      INFO(fn.name() << " " << name << " vs random " << random);
      CHECK(median_of(name) < random);
    }
  }
}

TEST_CASE("PSO (constriction, pagmo's defaults) on 10-D shifted textbook functions, SPSO 2011 converges in 2-D", "[pso]") {
  // Measured with 20000 evaluations, seeds 1-3 (docs/optimizers.md, "Particle swarms"):
  // sphere ~1e-13, ellipsoid ~4e-10, Ackley ~3e-6. Thresholds leave two to four decades.
  const std::pair<Textbook, double> cases[] = {{Textbook::sphere, 1e-9}, {Textbook::ellipsoid, 1e-6}, {Textbook::ackley, 1e-3}};
  for (const auto& [kind, threshold] : cases) {
    const TextbookFunction fn(kind, 10, true, 1);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto r = run(fn, "pso", 20000, seed);
      INFO(fn.name() << " seed " << seed << ": " << r.brief());
      CHECK(r.best_f < threshold);
      CHECK(r.evaluations == 20000);
    }
  }
  const TextbookFunction sphere2(Textbook::sphere, 2, false, 1);
  CHECK(run(sphere2, "spso2011", 20000, 1).best_f < 1e-30);
}

TEST_CASE("PSO topologies: ring of neighbours/2 on each side, global, SPSO 2011's random informants", "[pso]") {
  const TextbookFunction fn(Textbook::sphere, 3, false, 1);
  Rng rng(1);
  std::vector<std::unique_ptr<Optimizer>> keep;
  auto swarm = [&](const std::string& name, const std::vector<KeyValue>& opts) -> ParticleSwarm& {
    keep.push_back(OptimizerRegistry::global().make(name, opts));
    auto* ps = dynamic_cast<ParticleSwarm*>(keep.back().get());
    REQUIRE(ps);
    ps->initialize(fn.bounds(), 1000, rng);
    return *ps;
  };
  const auto& ring = swarm("pso", {{"population", "10"}});
  CHECK(ring.informants(0) == std::vector<std::size_t>{8, 9, 0, 1, 2});
  CHECK(ring.informants(5) == std::vector<std::size_t>{3, 4, 5, 6, 7});
  CHECK(swarm("pso", {{"population", "10"}, {"neighbours", "6"}}).informants(9).size() == 7);
  CHECK(swarm("pso", {{"population", "10"}, {"topology", "global"}}).informants(3).size() == 10);
  const auto& spso = swarm("spso2011", {{"population", "40"}});
  std::size_t links = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    const auto& inf = spso.informants(i);
    CHECK(std::find(inf.begin(), inf.end(), i) != inf.end());  // every particle informs itself
    links += inf.size() - 1;
  }
  CHECK(links <= 40 * 3);  // K = 3 draws per particle (repeats and self-draws merged)
  CHECK(links >= 40 * 2);
  CHECK_THROWS_AS(OptimizerRegistry::global().make("pso", {{"topology", "random"}}), InputError);
  CHECK_THROWS_AS(OptimizerRegistry::global().make("spso2011", {{"max_vel", "0.3"}}), InputError);
}

TEST_CASE("PSO neighbourhood bests: the sliding window equals a scan of every informant list, ties included", "[pso]") {
  const TextbookFunction fn(Textbook::sphere, 2, false, 1);
  for (const auto& [population, neighbours, topology] :
       std::vector<std::tuple<int, int, std::string>>{{10, 4, "ring"}, {7, 6, "ring"}, {9, 100, "ring"}, {25, 2, "ring"},
                                                      {2, 4, "ring"}, {12, 4, "global"}, {40, 3, "random"}}) {
    INFO(population << " particles, " << neighbours << " neighbours, " << topology);
    Rng rng(7);
    auto opt = OptimizerRegistry::global().make(topology == "random" ? "spso2011" : "pso",
                                                topology == "random" ? std::vector<KeyValue>{{"population", std::to_string(population)}, {"neighbours", std::to_string(neighbours)}}
                                                                     : std::vector<KeyValue>{{"population", std::to_string(population)},
                                                                                             {"neighbours", std::to_string(neighbours)},
                                                                                             {"topology", topology}});
    auto& ps = dynamic_cast<ParticleSwarm&>(*opt);
    ps.initialize(fn.bounds(), 1000, rng);
    // Few distinct (violation, value) pairs: many ties, which the scan resolves by list order.
    std::vector<double> f(static_cast<std::size_t>(population)), v(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = static_cast<double>(rng.below(3)), v[i] = rng.below(4) == 0 ? 1.0 : 0.0;
    ps.tell(ps.ask(), f, v);  // first generation: every personal best is the point told
    const auto bests = ps.neighbourhood_bests();
    for (std::size_t i = 0; i < f.size(); ++i) {
      long b = static_cast<long>(i);
      for (std::size_t j : ps.informants(i))
        if (feasibility_better(f[j], v[j], f[static_cast<std::size_t>(b)], v[static_cast<std::size_t>(b)])) b = static_cast<long>(j);
      CHECK(bests[i] == b);
    }
  }
}

TEST_CASE("every algorithm gives identical results with 1 and 2 threads", "[parallel]") {
  const TextbookFunction rastrigin(Textbook::rastrigin, 6, true, 3);
  const TextbookFunction ellipsoid(Textbook::ellipsoid, 6, true, 3);  // offers residuals, for +ceres
  for (const char* name : {"random", "fa", "fofa", "cmaes", "pso", "spso2011", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES",
                           "nlopt:GN_ESCH", "nlopt:G_MLSL_LDS", "nlopt:LN_BOBYQA", "ceres", "fofa+ceres", "cmaes+ceres"}) {
    INFO(name);
    const bool least_squares = std::string(name).find("ceres") != std::string::npos;
    const Problem& base = least_squares ? static_cast<const Problem&>(ellipsoid) : rastrigin;
    ThreadRecorder fn(base);
    // Population methods evaluate batches of >= 4x the thread count (fa/fofa 50, random 50, cmaes 12 with lambda).
    const std::vector<KeyValue> opts = std::string(name).starts_with("cmaes") ? std::vector<KeyValue>{{"lambda", "12"}}
                                                                              : std::vector<KeyValue>{};
    const auto one = run(fn, name, 1500, 4, opts, 1);
    if (std::string(name).starts_with("nlopt:")) {
      // NLopt evaluates one point at a time: its threads are runs side by side (its generator
      // is per thread), so the second configuration runs this seed and another concurrently.
      RunResult two, other;
      std::thread a([&] { two = run(fn, name, 1500, 4, opts, 1); });
      std::thread b([&] { other = run(fn, name, 1500, 5, opts, 1); });
      a.join();
      b.join();
      CHECK(same(one, two));
      CHECK(same(other, run(fn, name, 1500, 5, opts, 1)));
    } else {
      const auto two = run(fn, name, 1500, 4, opts, 2);
      CHECK(same(one, two));
    }
    CHECK(fn.distinct_threads() >= 2);  // batches, Ceres's Jacobians or concurrent NLopt runs
  }
}

namespace {

/// A problem given by a function, on a box (for the CMA-ES termination tests).
class FunctionProblem final : public Problem {
 public:
  FunctionProblem(std::size_t n, double lo, double hi, std::function<double(std::span<const double>)> f)
      : b_{std::vector<double>(n, lo), std::vector<double>(n, hi)}, f_(std::move(f)) {}
  std::string name() const override { return "function"; }
  const Bounds& bounds() const override { return b_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const { return f_(x); }

 private:
  Bounds b_;
  std::function<double(std::span<const double>)> f_;
};

std::string cmaes_stop(const Problem& p, std::vector<KeyValue> opts, std::size_t budget = 200000) {
  opts.push_back({"normalize", "false"});
  const auto r = run(p, "cmaes", budget, 7, opts);
  INFO("evaluations " << r.evaluations << ", best " << r.best_f);
  CHECK(r.stop == StopReason::converged);
  return r.stop_detail;
}

}  // namespace

TEST_CASE("CMA-ES: each termination criterion of Hansen's tutorial fires on a problem built for it", "[cmaes]") {
  auto sphere = [](std::span<const double> x) {
    double s = 0;
    for (double v : x) s += v * v;
    return s;
  };
  const FunctionProblem sph(4, -5, 5, sphere);
  // TolFun: values and their recent history within tol_fun.
  CHECK(cmaes_stop(sph, {{"tol_fun", "1e-6"}}) == "cmaes tol_fun");
  // TolX (relative to sigma0): with tol_fun off, the step size reaches tol_x * sigma0.
  CHECK(cmaes_stop(sph, {{"tol_fun", "0"}, {"tol_x", "1e-6"}}) == "cmaes tol_x");
  // EqualFunValues: a flat function, no bounds in reach (flat fitness enlarges sigma: TolXUp off).
  const FunctionProblem flat(2, -1e9, 1e9, [](std::span<const double>) { return 1.0; });
  CHECK(cmaes_stop(flat, {{"sigma0", "1"}, {"x0_inner", "0"}, {"tol_x_up", "1e12"}}) == "cmaes equal_fun_values");
  // TolXUp: sigma0 far too small for a far-away optimum makes sigma grow by > 1e4.
  const FunctionProblem far(2, -1e9, 1e9, [](std::span<const double> x) { return std::abs(x[0] - 1e6) + std::abs(x[1]); });
  CHECK(cmaes_stop(far, {{"sigma0", "1e-3"}, {"x0_inner", "0"}}) == "cmaes tol_x_up");
  // ConditionCov: an ellipsoid of condition 1e10 against a limit of 1e6.
  const FunctionProblem ell(2, -5, 5, [](std::span<const double> x) { return x[0] * x[0] + 1e10 * x[1] * x[1]; });
  CHECK(cmaes_stop(ell, {{"max_condition", "1e6"}, {"tol_fun", "0"}, {"tol_x", "0"}}) == "cmaes condition");
  // NoEffectCoord: at 1e15 one ulp is 0.125; 0.2 sigma = 2e-4 cannot move the mean.
  const FunctionProblem huge(2, 1e15 - 1e3, 1e15 + 1e3, [](std::span<const double> x) { return x[0] - 1e15 + x[1] - 1e15; });
  CHECK(cmaes_stop(huge, {{"sigma0", "1e-3"}, {"x0_inner", "0"}}) == "cmaes no_effect_coord");
  // NoEffectAxis: a rotated ellipsoid (axis ratio 1e6): the short axis loses its effect on the
  // mean while every coordinate still has one (tolerances off, so nothing else stops first).
  const FunctionProblem rot(2, -10, 10, [](std::span<const double> x) {
    const double a = x[0] - x[1], b = x[0] + x[1] - 2.0;
    return 1e12 * a * a + b * b;
  });
  CHECK(cmaes_stop(rot, {{"sigma0", "1"}, {"x0_inner", "0.1"}, {"tol_fun", "0"}, {"tol_x", "0"}, {"max_condition", "1e300"}}) ==
        "cmaes no_effect_axis");
  // Stagnation: a function of pure noise (a hash of x): best and median never improve.
  const FunctionProblem noise(2, -1e9, 1e9, [](std::span<const double> x) {
    std::uint64_t h = std::bit_cast<std::uint64_t>(x[0]) * 0x9E3779B97F4A7C15ull ^ std::bit_cast<std::uint64_t>(x[1]);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  });
  CHECK(cmaes_stop(noise, {{"sigma0", "1"}, {"x0_inner", "0"}}) == "cmaes stagnation");
}

TEST_CASE("CMA-ES: h_sigma's bias correction counts generations per restart", "[cmaes]") {
  // h_sigma divides ||p_sigma|| by sqrt(1 - (1 - c_sigma)^(2 g)); g must count the generations
  // of the current (re)start, since p_sigma starts from zero at every restart.
  const TextbookFunction fn(Textbook::rastrigin, 3, true, 2);
  CmaesOptions o;
  o.ipop = true;
  o.tol_fun = 1e-2;
  Cmaes cma(o);
  Rng rng(11);
  cma.initialize(fn.bounds(), 100000, rng);
  int restarts_seen = 0;
  long generations = 0;
  for (int gen = 0; gen < 3000 && restarts_seen < 2; ++gen) {
    const int lambda = cma.lambda();
    const Eigen::MatrixXd X = cma.ask();
    std::vector<double> f(static_cast<std::size_t>(X.cols()));
    for (long i = 0; i < X.cols(); ++i) f[static_cast<std::size_t>(i)] = fn.evaluate(std::span<const double>(X.col(i).data(), 3));
    cma.tell(X, f, std::vector<double>(f.size(), 0.0));
    ++generations;
    if (cma.lambda() != lambda) {  // this tell restarted: the new start has seen no generation
      ++restarts_seen;
      CHECK(cma.generations_since_restart() == 0);
      generations = 0;
    } else {
      CHECK(cma.generations_since_restart() == generations);
    }
  }
  CHECK(restarts_seen == 2);
}

TEST_CASE("NLopt: every listed algorithm runs, result codes are stop details, the objective's message survives", "[nlopt]") {
  // Every algorithm on problems whose optima lie inside, near or (unshifted sphere of BBOB f1 at
  // 2-D) close to the bounds: none may evaluate outside the box (COBYLA did, before the
  // projection), none fails.
  const TextbookFunction fn(Textbook::sphere, 3, true, 5);
  const TextbookFunction sph5(Textbook::sphere, 5, true, 1);
  const bbob::BbobFunction f1(1, 2, 1);
  for (const auto* e : OptimizerRegistry::global().entries()) {
    if (!e->name.starts_with("nlopt:")) continue;
    INFO(e->name);
    for (const Problem* p : {static_cast<const Problem*>(&fn), static_cast<const Problem*>(&sph5), static_cast<const Problem*>(&f1)}) {
      INFO(p->name());
      for (std::uint64_t seed : {1u, 2u}) {
        const auto r = run(*p, e->name, 2000, seed);
        CHECK(r.evaluations >= 1);
        CHECK(r.evaluations <= 2000);
        CHECK(r.stop != StopReason::failed);
        CHECK(r.notes.count("nlopt_result") == 1);
      }
    }
  }
  CHECK(OptimizerRegistry::global().find("nlopt:GN_AGS") == nullptr);  // not built into Debian's NLopt
  // A local algorithm that converges says which criterion stopped it.
  const auto bob = run(fn, "nlopt:LN_BOBYQA", 5000, 1, {{"xtol_rel", "1e-6"}});
  CHECK(bob.stop == StopReason::converged);
  CHECK(bob.stop_detail == "nlopt XTOL_REACHED");
  // The budget is the context's stop reason, not NLopt's.
  CHECK(run(fn, "nlopt:GN_CRS2_LM", 100, 1).stop == StopReason::max_evals);
  // An exception thrown by the objective reaches the caller with its own type and message
  // (NLopt's C++ wrapper would turn it into "nlopt failure").
  class Failing final : public Problem {
   public:
    std::string name() const override { return "failing"; }
    const Bounds& bounds() const override { return b_; }
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
      if (++calls_ == 5) throw InputError("model: gain " + std::to_string(x[0]) + " is not supported");
      return x[0] * x[0];
    }
    Bounds b_{{-1.0, -1.0}, {1.0, 1.0}};
    mutable int calls_ = 0;
  };
  for (const char* name : {"nlopt:LN_BOBYQA", "nlopt:GN_CRS2_LM", "nlopt:LN_NELDERMEAD"}) {
    INFO(name);
    const Failing failing;
    try {
      run(failing, name, 100, 1);
      FAIL("no exception");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).rfind("model: gain ", 0) == 0);
    }
  }
}

TEST_CASE("BIPOP-CMA-ES: large and small regimes under one budget and thread-independent and better than a single run on Rastrigin",
          "[cmaes][bipop]") {
  using namespace gaintune;
  CHECK_THROWS_WITH(OptimizerRegistry::global().make("cmaes", {{"ipop", "true"}, {"restarts", "bipop"}}),
                    Catch::Contains("give one restart strategy"));
  CHECK_THROWS_AS(OptimizerRegistry::global().make("cmaes", {{"restarts", "pop"}}), InputError);
  const bbob::BbobFunction rastrigin(15, 5, 1);
  auto run = [&](const std::string& restarts, std::uint64_t seed, int threads) {
    auto opt = OptimizerRegistry::global().make("cmaes", {{"restarts", restarts}, {"max_restarts", "20"}});
    RunOptions ro;
    ro.seed = seed;
    ro.threads = threads;
    return minimize(rastrigin, *opt, Budget{20000, std::nullopt, std::nullopt}, ro);
  };
  const RunResult a = run("bipop", 1, 1), b = run("bipop", 1, 2);
  CHECK(a.best_f == b.best_f);
  CHECK(a.trace == b.trace);
  CHECK(a.evaluations <= 20000);
  // The lambda history: 8 first (4 + floor(3 ln 5)), large runs doubling (16, 32, ...), small runs
  // in between (at most half the last large population, at least the default).
  std::vector<int> lambdas;
  for (const auto& item : split(a.notes.at("cmaes_lambda_history"), ',')) lambdas.push_back(std::stoi(item));
  REQUIRE(lambdas.size() >= 4);
  CHECK(lambdas.front() == 8);
  int large = 8, small_runs = 0, large_runs = 0;
  for (std::size_t i = 1; i < lambdas.size(); ++i) {
    if (lambdas[i] == 2 * large) {
      large = lambdas[i], ++large_runs;
    } else {
      CHECK(lambdas[i] >= 8);
      CHECK(lambdas[i] <= std::max(8, large / 2));
      ++small_runs;
    }
  }
  CHECK(large_runs >= 1);
  CHECK(small_runs >= 1);
  // Over 5 seeds, BIPOP's median final f - f* on Rastrigin is below a single run's.
  std::vector<double> bipop, single;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    bipop.push_back(run("bipop", s, 1).best_f - *rastrigin.known_optimum());
    single.push_back(run("none", s, 1).best_f - *rastrigin.known_optimum());
  }
  std::sort(bipop.begin(), bipop.end());
  std::sort(single.begin(), single.end());
  CHECK(bipop[2] < single[2]);
}

TEST_CASE("Warm starts: every optimizer that takes one evaluates it in its first batch and says whether it beat it", "[start]") {
  // bbob f10 in 5-D: the start is COCO's x_opt (nothing beats it) or a point of our choosing.
  const bbob::BbobFunction f(10, 5, 1);
  const auto xopt = f.reference_points().front().x;
  const std::vector<double> mine{1.0, -2.0, 0.5, 3.0, -4.0};
  const double f_mine = f.evaluate(mine);
  for (const std::string name : {"cmaes", "lqcmaes", "pso", "fa", "fofa", "random", "nlopt:LN_BOBYQA", "pagmo:sade"}) {
    INFO(name);
    const auto at_optimum = run(f, name, 300, 3, {{"start", "xopt"}});
    CHECK(at_optimum.notes.at("start") == "xopt");
    CHECK(at_optimum.notes.at("beat_start") == "false");
    CHECK(at_optimum.best_f == f.evaluate(xopt));
    const auto a = run(f, name, 300, 3, {{"start", "1+-2+0.5+3+-4"}});
    CHECK(a.notes.at("start_f") == format_exact(f_mine));
    CHECK(a.notes.at("beat_start") == (a.best_f < f_mine ? "true" : "false"));
    CHECK(a.best_f <= f_mine);
    if (name != "pagmo:sade") CHECK(a.trace.front().evals == 1);  // the first evaluation (pagmo: the population's last)
    // The spec holds the start and rebuilds the same run; threads change nothing.
    CHECK(a.optimizer_spec.ends_with(",start=1+-2+0.5+3+-4"));
    auto again = OptimizerRegistry::global().make_spec(a.optimizer_spec);
    RunOptions ro;
    ro.seed = 3;
    ro.threads = 2;
    const auto b = minimize(f, *again, Budget{300, std::nullopt, std::nullopt}, ro);
    CHECK(same(a, b));
  }
  // CMA-ES's first mean is the start: its first generation is centred there.
  CHECK(run(f, "cmaes", 300, 3, {{"start", "1+-2+0.5+3+-4"}}).best_f != run(f, "cmaes", 300, 3).best_f);
  // A composite starts its first stage there (f1 has the residuals Ceres refines).
  const bbob::BbobFunction sphere(1, 5, 1);
  const auto c = run(sphere, "cmaes+ceres", 300, 3, {{"start", "1+-2+0.5+3+-4"}});
  CHECK(c.notes.at("start_f") == format_exact(sphere.evaluate(mine)));
  CHECK(c.notes.at("beat_start") == "true");
}

TEST_CASE("Warm starts: a name the problem does not have, a wrong count, a point outside the box are refused", "[start]") {
  const bbob::BbobFunction f(1, 3, 1);
  auto refused = [&](const std::string& optimizer, const std::string& start, const std::string& part) {
    INFO(optimizer << " start=" << start);
    try {
      run(f, optimizer, 50, 1, {{"start", start}});
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(part));
      CHECK_THAT(e.what(), Catch::Contains("option 'start'"));
    }
  };
  refused("cmaes", "table1", "neither a reference point nor a list of numbers (allowed: a reference point of the problem (xopt) or 3 values");
  refused("cmaes", "1+2", "2 values, the problem has 3 variables");
  refused("pso", "1+2+9", "x2 = 9 is outside the box [-5, 5]");
  refused("random", "1+nan+2", "neither a reference point");
  refused("nlopt:GN_DIRECT", "xopt", "this algorithm takes no warm start");
  CHECK_THROWS_WITH(OptimizerRegistry::global().make("cmaes", {{"start", ""}}), Catch::Contains("option 'start': empty"));
}

#include <Eigen/LU>

#include "optimizers/lqcmaes.hpp"

TEST_CASE("lq-CMA-ES model: linear, then with squares, then full as data accrue, exact on a quadratic", "[lqcmaes]") {
  // f = 3 (x0 - 0.1)^2 + (x1 + 0.2)^2 + 2 (x2 - 0.3)^2 + x0 x1 in 3-D: coefficients 4 (linear),
  // 7 (squares) and 10 (full); a type once size x 0.75 >= 1.1 x its coefficients.
  auto f = [](const Eigen::VectorXd& x) {
    return 3 * std::pow(x[0] - 0.1, 2) + std::pow(x[1] + 0.2, 2) + 2 * std::pow(x[2] - 0.3, 2) + x[0] * x[1];
  };
  LqModel model(LqCmaesOptions{});
  Rng rng(7);
  std::vector<std::size_t> coefficients;
  for (int i = 0; i < 30; ++i) {
    Eigen::VectorXd x(3);
    for (int k = 0; k < 3; ++k) x[k] = rng.uniform(-1, 1);
    model.add(x, f(x));
    coefficients.push_back(model.coefficients());
  }
  CHECK(coefficients[9] == 4);   // 10 data
  CHECK(coefficients[10] == 7);  // 11: 8.25 >= 7.7
  CHECK(coefficients[13] == 7);
  CHECK(coefficients[14] == 10);  // 15: 11.25 >= 11
  Eigen::VectorXd x(3);
  x << 0.4, -0.5, 0.9;
  CHECK(model.eval(x) == Approx(f(x)).margin(1e-9));
  // The stationary point: grad = 0 solves [6 1 0; 1 2 0; 0 0 4] x = [0.6, -0.4, 1.2].
  const auto xo = model.minimiser();
  REQUIRE(xo.size() == 3);
  const Eigen::Vector3d expected = (Eigen::Matrix3d() << 6, 1, 0, 1, 2, 0, 0, 0, 4).finished().inverse() * Eigen::Vector3d(0.6, -0.4, 1.2);
  for (int k = 0; k < 3; ++k) CHECK(xo[static_cast<std::size_t>(k)] == Approx(expected[k]).margin(1e-9));
  CHECK(model.kendall(20) == Approx(1.0));
  model.reset();
  CHECK(model.size() == 0);
  CHECK(model.minimiser().empty());
}

TEST_CASE("lq-CMA-ES needs fewer evaluations than CMA-ES on smooth functions, deterministically", "[lqcmaes]") {
  auto runtime = [](const RunResult& r, double fopt) -> std::size_t {
    for (const auto& p : r.trace)
      if (p.best_f - fopt <= 1e-8) return p.evals;
    return 0;
  };
  for (int fn : {1, 10}) {
    const bbob::BbobFunction f(fn, 5, 1);
    INFO("f" << fn);
    const auto c = run(f, "cmaes", 20000, 1);
    const auto l = run(f, "lqcmaes", 20000, 1);
    const std::size_t rc = runtime(c, f.best_value()), rl = runtime(l, f.best_value());
    REQUIRE(rc > 0);
    REQUIRE(rl > 0);
    CHECK(3 * rl < rc);  // measured: f1 5-D 33 vs 800, f10 ~ 10x fewer
    CHECK(same(l, run(f, "lqcmaes", 20000, 1, {}, 2)));  // 2 threads: the same run
  }
  const bbob::BbobFunction f(8, 5, 2);
  const auto a = run(f, "lqcmaes", 3000, 4, {{"restarts", "bipop"}});
  CHECK(a.evaluations <= 3000);
  CHECK(same(a, run(f, "lqcmaes", 3000, 4, {{"restarts", "bipop"}}, 2)));
  CHECK_THROWS_WITH(OptimizerRegistry::global().make("lqcmaes", {{"tau", "2"}}), Catch::Contains("option 'tau'"));
  CHECK_THROWS_WITH(OptimizerRegistry::global().make("lqcmaes", {{"truncation", "0.5"}}),
                    Catch::Contains("min_relative_size / truncation (2.2) exceeds max_relative_size"));
  CHECK_THROWS_WITH(OptimizerRegistry::global().make("lqcmaes", {{"ipop", "true"}, {"restarts", "bipop"}}), Catch::Contains("one restart strategy"));
}
