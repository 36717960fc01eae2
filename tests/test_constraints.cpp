// Inequality constraints c(x) <= 0: the feasibility rules of the evaluation context, the
// CEC 2006 problems' published optima, and every algorithm class that handles constraints
// reaching the feasible optimum (metaheuristics, CMA-ES, NLopt's COBYLA, ISRES and AUGLAG).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "problems/benchmarks/constrained.hpp"

using namespace gaintune;
using benchmarks::Cec2006;
using benchmarks::Cec2006Problem;

namespace {

/// f(x) = x0 on [-1, 1]^1 subject to c(x) = 0.5 - x0 <= 0: the optimum is x = 0.5.
class HalfLine final : public Problem {
 public:
  std::string name() const override { return "halfline"; }
  const Bounds& bounds() const override { return b_; }
  HalfLine() { declare(Capabilities{.constraints = 1}); }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    if (!request.c.empty()) request.c[0] = 0.5 - x[0];
    if (!request.f.empty()) request.f[0] = x[0];
  }

 private:
  Bounds b_{{-1.0}, {1.0}};
};

RunResult run(const Problem& p, const std::string& name, std::size_t budget, std::uint64_t seed,
              const std::vector<KeyValue>& opts = {}) {
  auto opt = OptimizerRegistry::global().make(name, opts);
  RunOptions ro;
  ro.seed = seed;
  return minimize(p, *opt, Budget{budget, std::nullopt, std::nullopt}, ro);
}

}  // namespace

TEST_CASE("feasibility rules: feasible beats infeasible, then violation, then f") {
  CHECK(feasibility_better(10.0, 0.0, -10.0, 1e-9));  // feasible beats a better-f infeasible point
  CHECK(feasibility_better(5.0, 0.1, -5.0, 0.2));     // smaller violation
  CHECK(feasibility_better(-5.0, 0.1, 5.0, 0.1));     // equal violation: f
  CHECK_FALSE(feasibility_better(1.0, 0.0, 1.0, 0.0));

  HalfLine p;
  EvaluationContext ctx(p, Budget{10, -1.0, std::nullopt});
  double v = -1.0;
  CHECK(ctx.evaluate(std::vector<double>{-1.0}, v) == -1.0);
  CHECK(v == 1.5);  // infeasible: the first point is the best whatever its violation
  CHECK(ctx.best_violation() == 1.5);
  ctx.evaluate(std::vector<double>{0.0}, v);  // less violated, larger f: better
  CHECK(ctx.best_f() == 0.0);
  CHECK(ctx.best_violation() == 0.5);
  ctx.evaluate(std::vector<double>{0.9}, v);  // feasible
  ctx.evaluate(std::vector<double>{0.4}, v);  // smaller f, infeasible: not the best
  CHECK(ctx.best_f() == 0.9);
  CHECK(ctx.best_violation() == 0.0);
  CHECK(ctx.stop_reason() == StopReason::none);  // the target -1 is not reached by infeasible -1
  REQUIRE(ctx.trace().size() == 3);
  CHECK(ctx.trace()[0] == TracePoint{1, -1.0, 1.5});
  CHECK(ctx.trace()[2] == TracePoint{3, 0.9, 0.0});

  // A batch gives the same violations and the same best.
  EvaluationContext batch(p, Budget{10, std::nullopt, std::nullopt}, 2);
  Eigen::MatrixXd X(1, 4);
  X << -1.0, 0.0, 0.9, 0.4;
  std::vector<double> f(4), viol(4);
  REQUIRE(batch.evaluate_batch(X, f, viol) == 4);
  CHECK(viol == std::vector<double>{1.5, 0.5, 0.0, 0.5 - 0.4});
  CHECK(batch.best_f() == 0.9);
  CHECK(batch.trace() == ctx.trace());
}

TEST_CASE("violation: tolerance, NaN, unconstrained problems") {
  HalfLine p;
  CHECK(p.violation(std::vector<double>{-1.0, 0.0, 2.0, 0.5}) == 2.5);
  CHECK(p.violation(std::vector<double>{0.0, std::nan("")}) == std::numeric_limits<double>::max());
  auto sphere = ProblemRegistry::global().make("sphere:dim=2");
  EvaluationContext ctx(*sphere, Budget{4, std::nullopt, std::nullopt});
  double v = -1.0;
  ctx.evaluate(std::vector<double>{1.0, 1.0}, v);
  CHECK(v == 0.0);
  CHECK_FALSE(ctx.constrained());
}

TEST_CASE("CEC 2006 g06, g08, g24: the published minimisers are feasible with the published f*") {
  for (auto kind : {Cec2006::g06, Cec2006::g08, Cec2006::g24}) {
    const Cec2006Problem p(kind);
    const auto x = *p.known_minimizer();
    double c[2];
    const double f = p.evaluate_constrained(x, c);
    INFO(p.name());
    CHECK(f == Approx(*p.known_optimum()).epsilon(1e-12));
    CHECK(std::max(c[0], c[1]) <= 1e-6);                  // feasible
    if (kind != Cec2006::g08) CHECK(std::max(c[0], c[1]) >= -1e-6);  // an active constraint (g08's optimum is interior)
    CHECK(ProblemRegistry::global().make(p.name())->constraint_count() == 2);
  }
  CHECK_THROWS_WITH(ProblemRegistry::global().make("g06:dim=3"), Catch::Contains("unknown parameter 'dim' (allowed: none)"));
}

TEST_CASE("an optimizer without constraint handling refuses a constrained problem") {
  const Cec2006Problem p(Cec2006::g06);
  for (const char* name : {"nlopt:LN_BOBYQA", "nlopt:GN_CRS2_LM", "fa+ceres"}) {
    INFO(name);
    CHECK_THROWS_AS(run(p, name, 1000, 1), InputError);
    CHECK_THROWS_WITH(run(p, name, 1000, 1), Catch::Contains("does not handle constraints"));
  }
}

TEST_CASE("every constraint-handling algorithm class reaches the feasible optimum of CEC 2006 problems") {
  struct Case {
    const char* algorithm;
    Cec2006 problem;
    std::size_t budget;
    double rel;  // the best of 3 seeds within this relative distance of f*
  };
  const Case cases[] = {
      {"fa", Cec2006::g08, 20000, 1e-4},        {"fa", Cec2006::g24, 20000, 1e-3},
      {"cmaes", Cec2006::g06, 20000, 1e-6},     {"cmaes", Cec2006::g24, 20000, 1e-6},
      {"random", Cec2006::g24, 20000, 2e-2},    {"nlopt:LN_COBYLA", Cec2006::g06, 5000, 1e-6},
      {"nlopt:LN_COBYLA", Cec2006::g24, 5000, 1e-6}, {"nlopt:GN_ISRES", Cec2006::g08, 20000, 1e-6},
      {"nlopt:GN_ISRES", Cec2006::g24, 20000, 1e-5}, {"nlopt:AUGLAG", Cec2006::g06, 20000, 1e-4},
      {"nlopt:AUGLAG", Cec2006::g08, 20000, 1e-6},
      {"pso", Cec2006::g08, 20000, 1e-6},           {"pso", Cec2006::g24, 20000, 1e-6},
      {"spso2011", Cec2006::g08, 20000, 1e-6},      {"spso2011", Cec2006::g24, 20000, 1e-6},
  };
  for (const auto& c : cases) {
    const Cec2006Problem p(c.problem);
    const double fstar = *p.known_optimum();
    double best = HUGE_VAL;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const RunResult r = run(p, c.algorithm, c.budget, seed);
      INFO(c.algorithm << " on " << p.name() << " seed " << seed << ": " << r.brief());
      CHECK(r.constrained);
      CHECK(r.best_violation == 0.0);  // every run ends feasible
      best = std::min(best, r.best_f);
    }
    INFO(c.algorithm << " on " << p.name() << ": best " << best << ", f* " << fstar);
    CHECK(best >= fstar - 1e-6 * std::abs(fstar));  // feasible points cannot beat f*
    CHECK(std::abs(best - fstar) <= c.rel * std::abs(fstar));
  }
}

TEST_CASE("the reference optimizer evaluates the problem's named reference point once", "[reference]") {
  auto pid = ProblemRegistry::global().make("pid:plant=lag,n=4,controller=pi");
  const auto refs = pid->reference_points();
  REQUIRE(refs.size() == 3);
  for (const auto& ref : refs) {
    INFO(ref.name);
    const RunResult r = run(*pid, "reference", 100, 1, {{"point", ref.name}});
    CHECK(r.evaluations == 1);
    CHECK(r.best_x == ref.x);
    double c[2];
    CHECK(r.best_f == pid->evaluate_constrained(ref.x, c));
    CHECK(r.best_violation == pid->violation(c));
    CHECK(r.stop_detail == "reference point " + ref.name);
  }
  CHECK(run(*pid, "reference", 1, 1).best_x == refs.front().x);  // default: the first
  CHECK_THROWS_WITH(run(*pid, "reference", 1, 1, {{"point", "table1"}}), Catch::Contains("(allowed: amigo, simc, zn)"));
  auto pvtol = ProblemRegistry::global().make("pvtol:horizon=1");
  CHECK(run(*pvtol, "reference", 5, 1).best_x == pvtol->reference_points().front().x);
  auto sphere = ProblemRegistry::global().make("sphere:dim=2");
  CHECK_THROWS_WITH(run(*sphere, "reference", 1, 1), Catch::Contains("has none"));
}
