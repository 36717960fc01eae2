// Exact capping (docs/optimizers.md, "Capping"): a capped evaluation is f(x) when f(x) <= cap
// and a value in (cap, f(x)] otherwise — on PVTOL's scalar loop, every SIMD path of its lanes
// and its robust scores — and the algorithms that use it (random search, PSO, SPSO 2011, DE)
// give bit-identical results with capping on and off, on PVTOL (which caps) and PID (which
// does not: constrained).
#include <catch2/catch.hpp>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/evaluation.hpp"
#include "core/optimizer.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "problems/closed_loop/simd.hpp"

using namespace gaintune;

namespace {

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// Points of the problem's box: the reference point, then uniform draws.
std::vector<std::vector<double>> points(const Problem& p, std::size_t n, std::uint64_t seed) {
  Rng rng(derive_seed(seed, 0, 0));
  std::vector<std::vector<double>> xs{p.reference_points().front().x};
  while (xs.size() < n) {
    std::vector<double> x(p.dimension());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(p.bounds().lower[k], p.bounds().upper[k]);
    xs.push_back(x);
  }
  return xs;
}

/// evaluate_capped against evaluate at caps below, at and above f, scalar and in every lane
/// path; returns how many capped evaluations stopped early (v < f).
std::size_t check_capped(const Problem& p, std::size_t n) {
  const auto xs = points(p, n, 5);
  std::size_t early = 0;
  std::vector<double> caps, fs;
  Eigen::MatrixXd X(static_cast<long>(p.dimension()), 0);
  for (const auto& x : xs) {
    const double f = p.evaluate(x);
    // Feasible J is below kSoftCost = 1e5; a diverged or infeasible point is >= 1e6.
    for (const double cap : {0.0, 0.5 * f, std::nextafter(f, 0.0), f, 2.0 * f, 3.0, 1e6, HUGE_VAL}) {
      const double v = p.evaluate_capped(x, cap);
      INFO("f = " << f << " cap = " << cap << " v = " << v);
      if (f <= cap) {
        CHECK(same(v, f));
      } else {
        CHECK(v > cap);
        CHECK(v <= f);
        early += v < f;
      }
      caps.push_back(cap), fs.push_back(v);
      X.conservativeResize(Eigen::NoChange, X.cols() + 1);
      X.col(X.cols() - 1) = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size()));
    }
  }
  // The batch: every path gives evaluate_capped's bits, column by column.
  for (const auto path : closed_loop::available_simd_paths()) {
    closed_loop::set_simd_path(path);
    std::vector<double> f(caps.size());
    std::vector<unsigned char> done(caps.size());
    p.evaluate_costs(X, f, {}, done, BatchControl{2, std::nullopt, caps});
    for (std::size_t i = 0; i < f.size(); ++i) {
      INFO("path " << closed_loop::to_string(path) << " column " << i << " cap " << caps[i]);
      CHECK(done[i] == 1);
      CHECK(same(f[i], fs[i]));
    }
  }
  closed_loop::set_simd_path(std::nullopt);
  return early;
}

}  // namespace

TEST_CASE("capping: PVTOL's capped J is J up to the cap and a lower bound above it, on every path", "[capping]") {
  for (const char* spec : {"pvtol:controller=hob,gains=all,horizon=8", "pvtol:controller=smc,gains=a1+a2+w11+w22,horizon=8"}) {
    INFO(spec);
    const auto p = ProblemRegistry::global().make(spec);
    CHECK(p->supports_capping());
    CHECK(check_capped(*p, 12) > 10);  // it does stop runs early
  }
}

TEST_CASE("capping: robust scores (mean, CVaR) stop between scenarios, never below the cap", "[capping]") {
  for (const char* spec : {"pvtol:gains=all,horizon=5,scenarios=6,robust=mean", "pvtol:gains=all,horizon=5,scenarios=12,robust=cvar10"}) {
    INFO(spec);
    const auto p = ProblemRegistry::global().make(spec);
    CHECK(check_capped(*p, 6) > 3);
  }
}

TEST_CASE("capping: the evaluation context never caps below the best so far, and off evaluates in full", "[capping]") {
  const auto p = ProblemRegistry::global().make("pvtol:gains=all,horizon=5");
  const auto xs = points(*p, 3, 9);
  EvaluationContext ctx(*p, Budget{10, std::nullopt, std::nullopt});
  const double f0 = ctx.evaluate_capped(xs[0], -HUGE_VAL);  // the first point: nothing to cap at
  CHECK(same(f0, p->evaluate(xs[0])));
  // A cap below the best so far is raised to it: a point better than the best is exact.
  const double f1 = p->evaluate(xs[1]);
  const double v1 = ctx.evaluate_capped(xs[1], -HUGE_VAL);
  CHECK((f1 <= f0 ? same(v1, f1) : (v1 > f0 && v1 <= f1)));
  EvaluationContext off(*p, Budget{10, std::nullopt, std::nullopt});
  off.set_capping(false);
  CHECK_FALSE(off.capping());
  off.evaluate(xs[0]);
  CHECK(same(off.evaluate_capped(xs[2], 0.0), p->evaluate(xs[2])));
  // A constrained problem is never capped.
  const auto pid = ProblemRegistry::global().make("pid:plant=fotd,controller=pi");
  EvaluationContext c(*pid, Budget{10, std::nullopt, std::nullopt});
  CHECK_FALSE(c.capping());
}

TEST_CASE("capping: random search, PSO, SPSO 2011 and DE give the same results with capping on and off", "[capping]") {
  load_plugin(GAINTUNE_TEST_PLUGIN);
  struct Case {
    const char* problem;
    const char* optimizer;
    std::size_t budget;
  };
  const Case cases[] = {
      {"pvtol:gains=all,horizon=6", "random", 240},     {"pvtol:gains=all,horizon=6", "pso", 240},
      {"pvtol:gains=all,horizon=6", "spso2011", 240},   {"pvtol:gains=all,horizon=6", "de", 240},
      {"pvtol:gains=all,horizon=4,scenarios=4,robust=cvar10", "de", 120},
      {"pid:plant=fotd,controller=pi", "pso", 300},    {"pid:plant=fotd,controller=pi", "de", 300},
      {"pid:plant=fotd,controller=pi", "random", 300},
  };
  for (const auto& c : cases) {
    INFO(c.problem << " " << c.optimizer);
    const auto p = ProblemRegistry::global().make(c.problem);
    RunResult r[2];
    for (int on = 0; on < 2; ++on) {
      set_default_capping(on == 1);
      const auto opt = OptimizerRegistry::global().make(c.optimizer);
      RunOptions o;
      o.seed = 3;
      o.threads = 2;
      r[on] = minimize(*p, *opt, Budget{c.budget, std::nullopt, std::nullopt}, o);
    }
    set_default_capping(true);
    CHECK(r[0].best_x == r[1].best_x);
    CHECK(same(r[0].best_f, r[1].best_f));
    CHECK(r[0].evaluations == r[1].evaluations);
    CHECK(r[0].trace == r[1].trace);
    CHECK(r[0].stop == r[1].stop);
  }
}

#include <memory>
#include <mutex>
#include <thread>

#include "core/pooled_evaluation.hpp"

TEST_CASE("capping: pooled runs cap through the gate, bit for bit the runs alone, capped or not", "[capping][pooled]") {
  // Random search, PSO and DE on PVTOL (which caps), several runs sharing one gate (the suite
  // runner's pools): the gate carries each run's caps with its columns, so capping saves
  // simulation in the pool too, and every run's result equals its run alone with capping on
  // and off.
  load_plugin(GAINTUNE_TEST_PLUGIN);
  const std::string spec = "pvtol:gains=all,horizon=6";
  const auto problem = ProblemRegistry::global().make(spec);
  const std::vector<std::string> names = {"random", "pso", "de", "random"};
  const Budget budget{200, std::nullopt, std::nullopt};
  auto options = [](std::size_t i) {
    RunOptions ro;
    ro.seed = 11 + i;
    return ro;
  };
  std::vector<RunResult> alone;
  set_default_capping(false);
  for (std::size_t i = 0; i < names.size(); ++i) alone.push_back(minimize(*problem, *OptimizerRegistry::global().make(names[i]), budget, options(i)));
  for (const bool capping : {true, false}) {
    set_default_capping(capping);
    std::mutex compute;
    // The gate's problem counts, through a thin view, the capped columns it is given.
    struct Counting final : Problem {
      explicit Counting(std::shared_ptr<const Problem> p) : p_(std::move(p)) {
        set_spec(p_->spec());
        declare(p_->capabilities());
      }
      std::string name() const override { return p_->name(); }
      const Bounds& bounds() const override { return p_->bounds(); }
      void evaluate_point(std::span<const double> x, const PointRequest& request) const override { p_->evaluate_point(x, request); }
      void evaluate_batch(const BatchRequest& request) const override {
        for (double c : request.control.caps) capped += std::isfinite(c) ? 1 : 0;
        p_->evaluate_batch(request);
      }
      std::shared_ptr<const Problem> p_;
      mutable std::atomic<std::size_t> capped{0};
    };
    auto counting = std::make_shared<Counting>(std::shared_ptr<const Problem>(ProblemRegistry::global().make(spec)));
    EvaluationGate gate(counting, compute);
    std::vector<RunResult> pooled(names.size());
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < names.size(); ++i)
      threads.emplace_back([&, i] {
        PooledProblem view(*problem, gate);
        CHECK(view.supports_capping());
        pooled[i] = minimize(view, *OptimizerRegistry::global().make(names[i]), budget, options(i));
      });
    for (auto& t : threads) t.join();
    INFO("capping " << (capping ? "on" : "off"));
    for (std::size_t i = 0; i < names.size(); ++i) {
      INFO(names[i] << " seed " << 11 + i);
      CHECK(same(pooled[i].best_f, alone[i].best_f));
      CHECK(pooled[i].best_x == alone[i].best_x);
      CHECK(pooled[i].trace == alone[i].trace);
      CHECK(pooled[i].evaluations == alone[i].evaluations);
    }
    CHECK(gate.rounds() < gate.points());            // pooled
    CHECK((counting->capped.load() > 0) == capping);  // and capped exactly when capping is on
  }
  set_default_capping(true);
}
