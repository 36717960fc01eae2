// Multi-objective tuning (docs/multiobjective.md): dominance and non-dominated sorting against
// brute force, the hypervolume against independent exact computations, IGD+ and epsilon on
// hand-computed cases, the benchmark problems' true fronts, the run's archive and hypervolume
// trace, NSGA-II converging to the true fronts, and results that do not depend on threads.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "problems/closed_loop/simd.hpp"
#include "analysis/attainment.hpp"
#include "analysis/report.hpp"
#include "resultstore/run_files.hpp"
#include "suites/report.hpp"

using namespace gaintune;

namespace {

Eigen::MatrixXd columns(const std::vector<std::vector<double>>& pts) {
  Eigen::MatrixXd F(static_cast<long>(pts.front().size()), static_cast<long>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t k = 0; k < pts[i].size(); ++k) F(static_cast<long>(k), static_cast<long>(i)) = pts[i][k];
  return F;
}

/// Random points on a coarse grid (ties and duplicates happen).
std::vector<std::vector<double>> random_points(Rng& rng, std::size_t n, std::size_t m, double grid) {
  std::vector<std::vector<double>> out(n, std::vector<double>(m));
  for (auto& p : out)
    for (double& v : p) v = std::floor(rng.uniform() * grid) / grid;
  return out;
}

/// Exact hypervolume by inclusion-exclusion over every subset (small sets only): the union of
/// the boxes [p, ref] is the alternating sum of their intersections' volumes.
double hv_inclusion_exclusion(const std::vector<std::vector<double>>& pts, const std::vector<double>& ref) {
  const std::size_t n = pts.size(), m = ref.size();
  double total = 0.0;
  for (std::size_t mask = 1; mask < (std::size_t{1} << n); ++mask) {
    std::vector<double> corner(m, -HUGE_VAL);
    int bits = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (mask >> i & 1u) {
        ++bits;
        for (std::size_t k = 0; k < m; ++k) corner[k] = std::max(corner[k], pts[i][k]);
      }
    double vol = 1.0;
    for (std::size_t k = 0; k < m; ++k) vol *= std::max(0.0, ref[k] - corner[k]);
    total += bits % 2 ? vol : -vol;
  }
  return total;
}

RunResult run(const std::string& problem, const std::string& optimizer, std::size_t budget, std::uint64_t seed,
              int threads = 1) {
  const auto p = ProblemRegistry::global().make(problem);
  const auto o = OptimizerRegistry::global().make_spec(optimizer);
  RunOptions ro;
  ro.seed = seed;
  ro.threads = threads;
  return minimize(*p, *o, Budget{budget, std::nullopt, std::nullopt}, ro);
}

}  // namespace

namespace {
/// A suite run's record as the report reads it: result.json decoded by the results module.
analysis::RunRecord run_record_of(const nlohmann::json& j) {
  return suites::suite_run_record(results::decode_result(j, "test"), ".");
}
}  // namespace

TEST_CASE("pareto: non-dominated sorting equals the brute-force definition, with ties and violations", "[pareto]") {
  Rng rng(7);
  for (int rep = 0; rep < 30; ++rep) {
    const std::size_t n = 1 + rng.below(60), m = 2 + rng.below(3);
    const auto pts = random_points(rng, n, m, 6.0);
    std::vector<double> v(n, 0.0);
    if (rep % 2)
      for (double& vi : v) vi = rng.uniform() < 0.3 ? std::floor(rng.uniform() * 3.0) : 0.0;
    const Eigen::MatrixXd F = columns(pts);
    const auto fronts = nondominated_fronts(F, v);
    // Brute force: peel the set of points no remaining point dominates.
    std::set<std::size_t> left;
    for (std::size_t i = 0; i < n; ++i) left.insert(i);
    std::size_t total = 0;
    for (const auto& front : fronts) {
      std::vector<std::size_t> expect;
      for (std::size_t i : left) {
        bool dominated = false;
        for (std::size_t j : left) dominated = dominated || constrained_dominates(pts[j], v[j], pts[i], v[i]);
        if (!dominated) expect.push_back(i);
      }
      CHECK(front == expect);
      for (std::size_t i : expect) left.erase(i);
      total += front.size();
    }
    CHECK(total == n);
  }
  CHECK(dominates(std::vector<double>{1, 2}, std::vector<double>{1, 3}));
  CHECK_FALSE(dominates(std::vector<double>{1, 2}, std::vector<double>{1, 2}));
  CHECK(constrained_dominates(std::vector<double>{9, 9}, 0.0, std::vector<double>{0, 0}, 0.5));
  CHECK(constrained_dominates(std::vector<double>{9, 9}, 0.1, std::vector<double>{0, 0}, 0.5));
}

TEST_CASE("pareto: crowding distance on a hand-computed front", "[pareto]") {
  const Eigen::MatrixXd F = columns({{0, 4}, {1, 2}, {2, 1}, {4, 0}});
  const auto d = crowding_distance(F, {0, 1, 2, 3});
  CHECK(std::isinf(d[0]));
  CHECK(std::isinf(d[3]));
  CHECK(d[1] == Approx((2.0 - 0.0) / 4.0 + (4.0 - 1.0) / 4.0));
  CHECK(d[2] == Approx((4.0 - 1.0) / 4.0 + (2.0 - 0.0) / 4.0));
}

TEST_CASE("pareto: the hypervolume equals exact inclusion-exclusion on random fronts of 2-4 objectives", "[pareto]") {
  Rng rng(11);
  for (std::size_t m = 2; m <= 4; ++m)
    for (int rep = 0; rep < 20; ++rep) {
      const std::size_t n = 1 + rng.below(10);
      std::vector<std::vector<double>> pts(n, std::vector<double>(m));
      for (auto& p : pts)
        for (double& v : p) v = rng.uniform();
      const std::vector<double> ref(m, 1.2);
      const double expect = hv_inclusion_exclusion(pts, ref);
      CHECK(hypervolume(pts, ref) == Approx(expect).epsilon(1e-12).margin(1e-15));
      // Points outside the reference box add nothing.
      auto with_outside = pts;
      with_outside.push_back(std::vector<double>(m, 1.5));
      with_outside.push_back(std::vector<double>(m, 0.0));
      with_outside.back()[0] = 1.2;  // on the box's face: volume 0
      CHECK(hypervolume(with_outside, ref) == Approx(expect).epsilon(1e-12).margin(1e-15));
    }
  // 2-D by hand: staircase of (1, 3), (2, 2), (3, 1) up to (4, 4): 3 + 2 + 1 = 6.
  CHECK(hypervolume({{1, 3}, {2, 2}, {3, 1}}, std::vector<double>{4, 4}) == 6.0);
  CHECK(hypervolume({}, std::vector<double>{4, 4}) == 0.0);
}

TEST_CASE("pareto: IGD+ and the additive epsilon on hand-computed cases", "[pareto]") {
  const std::vector<std::vector<double>> truth{{0, 1}, {0.5, 0.5}, {1, 0}};
  CHECK(igd_plus(truth, truth) == 0.0);
  CHECK(additive_epsilon(truth, truth) == 0.0);
  // One point (1, 1): d+ to (0,1) = 1, to (0.5,0.5) = sqrt(0.5), to (1,0) = 1.
  const std::vector<std::vector<double>> one{{1, 1}};
  CHECK(igd_plus(one, truth) == Approx((2.0 + std::sqrt(0.5)) / 3.0));
  CHECK(additive_epsilon(one, truth) == Approx(1.0));
  // A point that dominates the whole truth: IGD+ 0, epsilon negative.
  const std::vector<std::vector<double>> better{{-0.25, -0.25}};
  CHECK(igd_plus(better, truth) == 0.0);
  CHECK(additive_epsilon(better, truth) == Approx(-0.25));  // max over z of max_i(a_i - z_i): z = (0, 1) gives -0.25
  CHECK(std::isinf(igd_plus({}, truth)));
}

TEST_CASE("pareto: the archive keeps the non-dominated set in arrival order, feasible first", "[pareto]") {
  ParetoArchive a;
  const double x[1] = {0};
  CHECK(a.offer(x, std::vector<double>{1, 1}, 0.5, 1));  // infeasible, alone
  CHECK(a.offer(x, std::vector<double>{9, 9}, 0.0, 2));  // a feasible point removes it
  CHECK(a.entries().size() == 1);
  CHECK_FALSE(a.offer(x, std::vector<double>{1, 1}, 0.2, 3));
  CHECK(a.offer(x, std::vector<double>{1, 10}, 0.0, 4));
  CHECK(a.offer(x, std::vector<double>{10, 1}, 0.0, 5));
  CHECK_FALSE(a.offer(x, std::vector<double>{10, 1}, 0.0, 6));  // a duplicate stays out
  CHECK(a.offer(x, std::vector<double>{5, 5}, 0.0, 7));          // dominates (9, 9)
  std::vector<std::size_t> order;
  for (const auto& e : a.entries()) order.push_back(e.evaluation);
  CHECK(order == std::vector<std::size_t>{4, 5, 7});
  // A diverged closed loop (RMS error +inf, effort 0) would be non-dominated: it never enters.
  ParetoArchive b;
  const std::vector<double> x0{0.0};
  CHECK_FALSE(b.offer(x0, std::vector<double>{HUGE_VAL, 0.0}, 0.0, 1));
  CHECK_FALSE(b.offer(x0, std::vector<double>{std::nan(""), 0.0}, 0.0, 2));
  CHECK(b.offer(x0, std::vector<double>{1.0, 2.0}, 0.0, 3));
  CHECK(b.entries().size() == 1);
}

TEST_CASE("multiobjective: the benchmark problems' true fronts lie on their Pareto sets", "[pareto][benchmarks]") {
  for (const std::string name : {"zdt1", "zdt2", "zdt4", "zdt6", "dtlz1", "dtlz2", "zdt3", "binh_korn"}) {
    CAPTURE(name);
    const auto p = ProblemRegistry::global().make(name);
    REQUIRE(p->objective_count() >= 2);
    const auto front = p->true_front(200);
    REQUIRE(front.size() >= 100);
    const auto ref = p->reference_objectives();
    for (const auto& z : front)
      for (std::size_t k = 0; k < z.size(); ++k) CHECK(z[k] < ref[k]);
    // Mutually non-dominated.
    CHECK(nondominated_fronts(columns(front)).size() == 1);
    // Random feasible points never dominate a front point.
    Rng rng(3);
    std::vector<double> x(p->dimension()), f(p->objective_count()), c(p->constraint_count());
    for (int i = 0; i < 2000; ++i) {
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(p->bounds().lower[k], p->bounds().upper[k]);
      p->evaluate_objectives(x, f, c);
      if (p->violation(c) > 0.0) continue;
      for (const auto& z : front) REQUIRE_FALSE(dominates(f, z));
    }
  }
  // ZDT1 with x2..xn = 0 and DTLZ2 with the distance variables at 0.5 evaluate onto the front.
  const auto z = ProblemRegistry::global().make("zdt1:dim=5");
  std::vector<double> x{0.25, 0, 0, 0, 0}, f(2), c;
  z->evaluate_objectives(x, f, c);
  CHECK(f[1] == Approx(0.5));
  const auto d = ProblemRegistry::global().make("dtlz2:objectives=3,k=4");
  std::vector<double> xd{0.3, 0.7, 0.5, 0.5, 0.5, 0.5}, fd(3);
  d->evaluate_objectives(xd, fd, c);
  CHECK(fd[0] * fd[0] + fd[1] * fd[1] + fd[2] * fd[2] == Approx(1.0));
}

TEST_CASE("nsga2: converges to the true fronts of ZDT1, ZDT2 and DTLZ2, the trace is the archive hypervolume",
          "[nsga2][slow]") {
  for (const auto& [problem, bound] : std::vector<std::pair<std::string, double>>{{"zdt1", 0.01}, {"zdt2", 0.01}, {"dtlz2", 0.03}}) {
    CAPTURE(problem);
    const RunResult r = run(problem, "nsga2", 25000, 1);
    REQUIRE(r.igd_plus);
    CHECK(*r.igd_plus < bound);
    CHECK(r.hypervolume > 0.0);
    CHECK(r.best_f == -r.hypervolume);
    CHECK(r.evaluations == 25000);
    // The trace only improves; its last value is the final hypervolume.
    for (std::size_t i = 1; i < r.trace.size(); ++i) CHECK(r.trace[i].best_f < r.trace[i - 1].best_f);
    CHECK(r.trace.back().best_f == r.best_f);
    // The archive is non-dominated and its hypervolume is the result's.
    std::vector<std::vector<double>> fs;
    for (const auto& e : r.archive) fs.push_back(e.f);
    CHECK(nondominated_fronts(columns(fs)).size() == 1);
    CHECK(hypervolume(fs, r.reference_objectives) == r.hypervolume);
  }
}

TEST_CASE("nsga2, moead: the constrained Binh-Korn front is reached with feasible points only", "[nsga2][moead]") {
  for (const auto& [optimizer, bound] : std::vector<std::pair<std::string, double>>{{"nsga2", 0.5}, {"moead", 1.0}}) {
    CAPTURE(optimizer);
    const RunResult r = run("binh_korn", optimizer + ":population=40", 4000, 2);
    REQUIRE(r.igd_plus);
    CHECK(*r.igd_plus < bound);  // objectives span [0, 136] x [4, 50]
    CHECK(r.best_violation == 0.0);
    for (const auto& e : r.archive) CHECK(e.violation == 0.0);
  }
}

TEST_CASE("nsga2, moead: result.json is identical for 1 and 2 threads and across reruns", "[nsga2][moead]") {
  for (const std::string optimizer : {"nsga2:population=24", "moead:population=24", "moead:population=24,batch=0"})
    for (const std::string problem : {"zdt3", "binh_korn", "dtlz1:objectives=3"}) {
      CAPTURE(optimizer, problem);
      const auto a = results::result_json(run(problem, optimizer, 1200, 5, 1)).dump();
      CHECK(a == results::result_json(run(problem, optimizer, 1200, 5, 2)).dump());
      CHECK(a != results::result_json(run(problem, optimizer, 1200, 6, 2)).dump());
    }
}

TEST_CASE("multiobjective: single- and multi-objective optimizers and problems do not mix, bad options are refused", "[nsga2]") {
  CHECK_THROWS_WITH(run("zdt1", "cmaes", 1000, 1), Catch::Contains("minimises one objective") && Catch::Contains("nsga2"));
  CHECK_THROWS_WITH(run("sphere", "nsga2", 1000, 1), Catch::Contains("builds fronts"));
  CHECK_THROWS_WITH(run("zdt1", "nsga2:population=50", 1000, 1), Catch::Contains("multiple of 4"));
  CHECK_THROWS_AS(ProblemRegistry::global().make("dtlz2:objectives=1"), InputError);
  CHECK_THROWS_AS(ProblemRegistry::global().make("binh_korn:dim=3"), InputError);
}

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

TEST_CASE("nsga2: median hypervolume within 1 % of pagmo's nsga2 on ZDT1-3 at Deb's budget, 31 seeds", "[nsga2][pagmo][slow]") {
  // Deb et al. 2002: population 100, 250 generations (25 000 evaluations); both with pagmo's
  // operator settings, so only the implementations differ.
  const std::string ours = "nsga2:population=100,cr=0.95,eta_c=10,pm=0.01,eta_m=50";
  const std::string anchor = "pagmo:nsga2:population=100,cr=0.95,eta_c=10,m=0.01,eta_m=50";
  for (const std::string problem : {"zdt1", "zdt2", "zdt3"}) {
    CAPTURE(problem);
    std::vector<double> a, b;
    for (std::uint64_t seed = 1; seed <= 31; ++seed) {
      a.push_back(run(problem, ours, 25000, seed).hypervolume);
      b.push_back(run(problem, anchor, 25000, seed).hypervolume);
    }
    CAPTURE(median(a), median(b));
    CHECK(std::abs(median(a) - median(b)) <= 0.01 * median(b));
  }
}

TEST_CASE("pagmo: the anchor's algorithms run through the context, reproducibly and independent of threads", "[pagmo]") {
  // Multi-objective: whole generations within the budget, the archive and indicators as ours.
  const RunResult mo = run("zdt1", "pagmo:nsga2:population=40", 2000, 3, 2);
  CHECK(mo.evaluations == 2000);  // 40 + 49 x 40
  REQUIRE(mo.igd_plus);
  CHECK(mo.hypervolume > 0.15);  // an early front (ZDT1 true front: 0.8767)
  for (const std::string spec : {"pagmo:nsga2:population=24", "pagmo:moead:population=24"}) {
    CAPTURE(spec);
    const auto a = results::result_json(run("dtlz2:objectives=2,k=5", spec, 1000, 4, 1)).dump();
    const auto b = results::result_json(run("dtlz2:objectives=2,k=5", spec, 1000, 4, 2)).dump();
    CHECK(a == b);
  }
  // Single-objective: each minimises the sphere, and a run repeats bit for bit.
  for (const std::string name : {"pagmo:de", "pagmo:de1220", "pagmo:sade", "pagmo:pso", "pagmo:cmaes", "pagmo:xnes", "pagmo:gwo",
                                 "pagmo:bee_colony", "pagmo:sea", "pagmo:sga", "pagmo:gaco", "pagmo:ihs"}) {
    CAPTURE(name);
    const RunResult r = run("sphere:dim=5", name + ":population=20", 3000, 1, 2);
    CHECK(r.best_f < (name == "pagmo:sga" ? 0.1 : 1e-2));  // a GA's polynomial mutation refines slowly (0.03 here)
    CHECK(r.evaluations <= 3000);
    CHECK(results::result_json(run("sphere:dim=5", name + ":population=20", 3000, 1, 1)).dump() == results::result_json(r).dump());
  }
  // pagmo's own refusals become one-line input errors.
  CHECK_THROWS_WITH(run("zdt1", "pagmo:nsga2:population=30", 1000, 1), Catch::Contains("multiple of 4"));
  CHECK_THROWS_AS(run("dtlz2", "pagmo:moead:population=20", 1000, 1), InputError);  // no 3-objective grid of 20 weights
  CHECK_THROWS_WITH(run("binh_korn", "pagmo:nsga2", 1000, 1), Catch::Contains("constraints"));
  // Constraints: gaco and ihs see the total violation as one inequality and end feasible on
  // g06 (two nonlinear constraints; f* = -6961.81); the others refuse a constrained problem.
  for (const std::string name : {"pagmo:gaco", "pagmo:ihs"}) {
    CAPTURE(name);
    const RunResult r = run("g06", name, 3000, 1, 2);
    CHECK(r.best_violation == 0.0);
    CHECK(r.best_f < -5000.0);
    CHECK(results::result_json(run("g06", name, 3000, 1, 1)).dump() == results::result_json(r).dump());
  }
  CHECK_THROWS_WITH(run("g06", "pagmo:gwo", 1000, 1), Catch::Contains("pagmo:gaco, pagmo:ihs"));
}

TEST_CASE("moead: pagmo's MOEA/D converges to the fronts of ZDT1 and DTLZ2", "[pagmo][slow]") {
  const RunResult z = run("zdt1", "pagmo:moead:population=100", 50000, 1);
  REQUIRE(z.igd_plus);
  CHECK(*z.igd_plus < 0.02);
  const RunResult d = run("dtlz2", "pagmo:moead:population=105", 30000, 1);  // 105 = C(14 + 2, 2): the grid for H = 13
  REQUIRE(d.igd_plus);
  CHECK(*d.igd_plus < 0.03);
}

TEST_CASE("moead: ours converges to the fronts of ZDT1 and DTLZ2, beside pagmo's at the same budget", "[moead][slow]") {
  const RunResult z = run("zdt1", "moead", 25000, 1);
  REQUIRE(z.igd_plus);
  CHECK(*z.igd_plus < 0.02);
  CHECK(z.evaluations == 25000);
  const RunResult d = run("dtlz2", "moead:population=105", 30000, 1);
  REQUIRE(d.igd_plus);
  CHECK(*d.igd_plus < 0.03);
  // ZDT2 (concave): batches of 16 children converge as the steady-state original does; one
  // batch per generation (batch=0) does not (docs/multiobjective.md).
  const RunResult z2 = run("zdt2", "moead", 25000, 1);
  REQUIRE(z2.igd_plus);
  CHECK(*z2.igd_plus < 0.03);
  // The anchor at the same budget and population (its defaults are Li & Zhang's, as ours).
  const RunResult pz = run("zdt1", "pagmo:moead:population=100", 25000, 1);
  CAPTURE(z.hypervolume, pz.hypervolume);
  CHECK(z.hypervolume > 0.98 * pz.hypervolume);
}

TEST_CASE("moead: the lattice's size, the budget's end inside a generation, bad options", "[moead]") {
  // Three objectives: the lattice for at least 20 subproblems has 21 (H = 5); the budget runs out
  // inside a generation and every evaluation is counted.
  const RunResult d = run("dtlz2", "moead:population=20", 1000, 3);
  CHECK(d.evaluations == 1000);
  CHECK_THROWS_WITH(run("zdt1", "moead:neighbours=1", 1000, 1), Catch::Contains("neighbours"));
  CHECK_THROWS_WITH(run("sphere", "moead", 1000, 1), Catch::Contains("builds fronts"));
}

TEST_CASE("goals: requirements are normalised constraints on the report's metrics, with margins", "[goals]") {
  const auto p = ProblemRegistry::global().make("pvtol:controller=hob,horizon=8,require=rms_error<0.01+settling_time>1");
  CHECK(p->spec().find(",require=rms_error<0.01+settling_time>1") != std::string::npos);
  REQUIRE(p->constraint_count() == 2);
  CHECK(p->constraint_names() == std::vector<std::string>{"rms_error<0.01", "settling_time>1"});
  const auto x = p->reference_points().front().x;
  std::vector<double> c(2);
  const double f = p->evaluate_constrained(x, c);
  const auto plain = ProblemRegistry::global().make("pvtol:controller=hob,horizon=8");
  const PointReport rep = plain->reporter()->report(x, 1000000, false);
  auto metric = [&](const std::string& name) {
    for (const auto& m : rep.metrics)
      if (m.name == name) return m.value;
    FAIL("no metric " << name);
    return 0.0;
  };
  CHECK(f == plain->evaluate(x));  // the cost stays the problem's own
  CHECK(c[0] == metric("rms_error") / 0.01 - 1.0);
  CHECK(c[1] == 1.0 - metric("settling_time") / 1.0);
  const PointReport with = p->reporter()->report(x, 1000000, false);
  CHECK(with.metrics.back().name == "margin:settling_time>1");
  CHECK(with.metrics.back().value == -c[1]);
  // The same spec rebuilt from its canonical form is the same problem.
  CHECK(ProblemRegistry::global().make(p->spec())->spec() == p->spec());
}

TEST_CASE("goals: the PID optimum with require=ms<1.4 is the built-in Ms-constrained optimum", "[goals]") {
  // The built-in constraint ms <= ms_max, and the same as a requirement with the built-in one
  // relaxed (ms_max = 10): one feasible set, so one optimum.
  const RunResult a = run("pid:plant=fotd,controller=pi,ms_max=1.4", "nlopt:LN_COBYLA", 400, 1);
  const RunResult b = run("pid:plant=fotd,controller=pi,ms_max=10,require=ms<1.4", "nlopt:LN_COBYLA", 400, 1);
  REQUIRE(a.best_violation == 0.0);
  REQUIRE(b.best_violation == 0.0);
  CHECK(b.best_f == Approx(a.best_f).epsilon(1e-4));
  for (std::size_t i = 0; i < a.best_x.size(); ++i) CHECK(b.best_x[i] == Approx(a.best_x[i]).epsilon(1e-3));
}

TEST_CASE("goals: objectives make a closed loop a front problem whose reference is 1.1 x the reference points worst",
          "[goals][nsga2]") {
  const std::string spec = "pid:plant=fotd,controller=pi,objectives=iae_load+ms";
  const auto p = ProblemRegistry::global().make(spec);
  REQUIRE(p->objective_count() == 2);
  CHECK(p->objective_names() == std::vector<std::string>{"iae_load", "ms"});
  std::vector<double> worst(2, -HUGE_VAL), f(2), c(p->constraint_count());
  for (const auto& r : p->reference_points()) {
    p->evaluate_objectives(r.x, f, c);
    for (std::size_t k = 0; k < 2; ++k) worst[k] = std::max(worst[k], f[k]);
  }
  CHECK(p->reference_objectives() == std::vector<double>{1.1 * worst[0], 1.1 * worst[1]});
  const auto a = results::result_json(run(spec, "nsga2:population=16", 320, 2, 1)).dump();
  CHECK(a == results::result_json(run(spec, "nsga2:population=16", 320, 2, 2)).dump());
  const RunResult r = run(spec, "nsga2:population=16", 320, 2, 2);
  CHECK(r.hypervolume > 0.0);
  CHECK(r.archive.size() >= 3);  // a trade-off, not one point
  CHECK(ProblemRegistry::global().make(spec + ",reference=10+2")->reference_objectives() == std::vector<double>{10, 2});
}

TEST_CASE("goals: a batch of PVTOL objectives and requirements in the SIMD lanes equals the points one by one",
          "[goals]") {
  // 12 gains in [0.6, 1.4] x Table 1, plus a non-finite point and a structurally infeasible one.
  for (const std::string spec : {"pvtol:controller=hob,trajectory=spiral_eight,gains=all,objectives=rms_error+effort+tv_u2",
                                 "pvtol:controller=smc,gains=a1+a2,require=rms_error<0.01+settling_time<20",
                                 "pvtol:controller=ismc,horizon=5,objectives=itae+effort,require=max_error<1",
                                 "pvtol:controller=hob,horizon=6,scenarios=3,objectives=rms_error_p90+tv_u2_p90",
                                 "pvtol:controller=hob,horizon=8,trajectory=all,gains=b1+b2+b3+a1,w_e=0,w_tv=0,"
                                 "require=settling_time_max<5+rms_error_eight<0.01"}) {
    const auto p = ProblemRegistry::global().make(spec);
    const std::size_t d = p->dimension(), m = p->objective_count(), nc = p->constraint_count();
    const auto t1 = p->reference_points().front().x;
    Rng rng(5);
    Eigen::MatrixXd X(static_cast<long>(d), 11);
    for (long i = 0; i < X.cols(); ++i)
      for (std::size_t k = 0; k < d; ++k)
        X(static_cast<long>(k), i) = std::clamp(t1[k] * rng.uniform(0.6, 1.4), p->bounds().lower[k], p->bounds().upper[k]);
    X(0, 9) = p->bounds().lower[0];  // the box's corner: fails or is penalised, still finite
    X(0, 10) = std::nan("");
    for (const auto path : {closed_loop::SimdPath::scalar, closed_loop::SimdPath::avx2}) {
      closed_loop::set_simd_path(path);
      Eigen::MatrixXd F(static_cast<long>(m), X.cols());
      std::vector<double> v(static_cast<std::size_t>(X.cols())), fb(v.size()), vb(v.size());
      std::vector<unsigned char> done(v.size());
      BatchControl control;
      control.threads = 2;
      p->evaluate_batch(BatchRequest{.X = X, .f = std::span<double>(F.data(), static_cast<std::size_t>(F.size())), .violation = v,
                                     .done = done, .control = control});
      p->evaluate_costs(X, fb, vb, done, control);
      for (long i = 0; i < X.cols(); ++i) {
        const std::span<const double> x(X.col(i).data(), d);
        std::vector<double> f(m), c(nc);
        p->evaluate_objectives(x, f, c);
        INFO(spec << " column " << i);
        CHECK(done[static_cast<std::size_t>(i)] == 1);
        for (std::size_t k = 0; k < m; ++k) CHECK(F(static_cast<long>(k), i) == f[k]);
        CHECK(fb[static_cast<std::size_t>(i)] == f[0]);
        if (nc) CHECK(v[static_cast<std::size_t>(i)] == p->violation(c));
        if (nc) CHECK(vb[static_cast<std::size_t>(i)] == p->violation(c));
      }
    }
    closed_loop::set_simd_path(std::nullopt);
  }
}

TEST_CASE("goals: bad requirements and objectives are refused with one line naming the key", "[goals]") {
  auto refused = [](const std::string& spec, const std::string& part) {
    CAPTURE(spec);
    CHECK_THROWS_WITH(ProblemRegistry::global().make(spec), Catch::Contains(part));
  };
  refused("pvtol:require=rms<0.01", "unknown metric 'rms' (allowed: cost, rms_error");
  refused("pvtol:require=rms_error<=0.01", "METRIC<BOUND");
  refused("pvtol:require=rms_error", "is not METRIC<BOUND or METRIC>BOUND");
  refused("pvtol:require=rms_error<x", "require: rms_error");
  refused("pvtol:require=rms_error<0.1+rms_error<0.2", "bounded twice");
  refused("pvtol:objectives=rms_error", "two or more metrics");
  refused("pvtol:objectives=rms_error+effort+rms_error", "listed twice");
  refused("pvtol:reference=1+2", "needs objectives");
  refused("pvtol:objectives=rms_error+effort,reference=1", "1 values for 2 objectives");
  refused("sphere:require=f<1", "unknown parameter 'require'");
}

TEST_CASE("sweep: single-objective algorithms build fronts by Chebyshev and epsilon-constraint sweeps", "[sweep]") {
  // CMA-ES on 10 Chebyshev subproblems of ZDT1 (n = 5): points near the true front, spread.
  const RunResult c = run("zdt1:dim=5", "cmaes+sweep:sweep.points=10", 6000, 1, 2);
  REQUIRE(c.igd_plus);
  CHECK(*c.igd_plus < 0.05);
  CHECK(c.archive.size() >= 10);
  CHECK(c.evaluations <= 6000);
  // The epsilon-constraint sweep with a constrained algorithm (COBYLA) on Binh-Korn (its own
  // constraints join each subproblem's): feasible points along the front.
  const RunResult e = run("binh_korn", "nlopt:LN_COBYLA+sweep:sweep.method=epsilon,sweep.points=8", 2400, 1);
  REQUIRE(e.igd_plus);
  CHECK(*e.igd_plus < 1.0);
  CHECK(e.best_violation == 0.0);
  // Reproducible and independent of threads; the spec rebuilds the same driver.
  CHECK(results::result_json(run("zdt2:dim=4", "pso+sweep:sweep.points=4", 1600, 3, 1)).dump() ==
        results::result_json(run("zdt2:dim=4", "pso+sweep:sweep.points=4", 1600, 3, 2)).dump());
  const auto o = OptimizerRegistry::global().make_spec("cmaes+sweep:sweep.points=7,sweep.method=epsilon");
  CHECK(OptimizerRegistry::global().make_spec(o->spec())->spec() == o->spec());
  // Refusals: epsilon with three objectives, a base without constraints, a front builder as base.
  CHECK_THROWS_WITH(run("dtlz2", "cmaes+sweep:sweep.method=epsilon", 5000, 1), Catch::Contains("two objectives"));
  CHECK_THROWS_WITH(run("zdt1", "nlopt:LN_BOBYQA+sweep:sweep.method=epsilon", 5000, 1), Catch::Contains("constraints"));
  CHECK_THROWS_WITH(run("zdt1", "nsga2+sweep", 5000, 1), Catch::Contains("builds fronts itself"));
  CHECK_THROWS_WITH(run("zdt1", "cmaes+ceres+sweep", 5000, 1), Catch::Contains("residual"));
}

TEST_CASE("attainment: surfaces of two-objective fronts on a hand-computed case and in the report", "[attainment]") {
  using analysis::Point2;
  // Run A: (1, 3), (3, 1); run B: (2, 2); run C: (4, 4).
  const std::vector<std::vector<Point2>> fronts{{{1, 3}, {3, 1}}, {{2, 2}}, {{4, 4}}};
  CHECK(analysis::attainment_surface(fronts, 1) == std::vector<Point2>{{1, 3}, {2, 2}, {3, 1}});  // the union's front
  CHECK(analysis::attainment_surface(fronts, 2) == std::vector<Point2>{{2, 3}, {3, 2}});          // by two of three
  CHECK(analysis::attainment_surface(fronts, 3) == std::vector<Point2>{{4, 4}});                  // by all
  CHECK_THROWS(analysis::attainment_surface(fronts, 0));
  // The k-surface is attained by k fronts at each of its corners, and by fewer just below it.
  Rng rng(5);
  std::vector<std::vector<Point2>> many(7);
  for (auto& f : many)
    for (int i = 0; i < 6; ++i) f.push_back({rng.uniform(), rng.uniform()});
  auto attained = [&](const Point2& z) {
    std::size_t count = 0;
    for (const auto& f : many)
      count += std::any_of(f.begin(), f.end(), [&](const Point2& p) { return p[0] <= z[0] && p[1] <= z[1]; });
    return count;
  };
  for (std::size_t k = 1; k <= many.size(); ++k)
    for (const auto& z : analysis::attainment_surface(many, k)) {
      CHECK(attained(z) >= k);
      CHECK(attained({z[0], std::nextafter(z[1], -1.0)}) < k);
    }
  // In the report: each optimizer's surfaces, from the runs' archives.
  std::vector<analysis::RunRecord> records;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto j = results::result_json(run("zdt1:dim=5", "nsga2:population=20", 600, seed));
    j["suite"] = {{"problem", "zdt1"}, {"optimizer", "NSGA-II"}, {"budget", 600}, {"seed", seed}};
    records.push_back(run_record_of(j));
  }
  analysis::ReportConfig cfg;
  const auto report = analysis::compute_report(records, cfg);
  const auto& p = report.at("problems").at(0);
  CHECK(p.at("quality") == "-hypervolume");
  CHECK(p.at("objectives") == nlohmann::json{"f0", "f1"});
  const auto& fr = p.at("optimizers").at(0).at("front");
  CHECK(fr.at("hypervolume").at("median").get<double>() > 0.0);
  CHECK(fr.at("igd_plus").at("median").get<double>() > 0.0);
  const auto& med = p.at("optimizers").at(0).at("attainment").at("median");
  REQUIRE(med.size() >= 2);
  for (std::size_t i = 1; i < med.size(); ++i) {
    CHECK(med[i][0].get<double>() > med[i - 1][0].get<double>());
    CHECK(med[i][1].get<double>() < med[i - 1][1].get<double>());
  }
  CHECK(fr.at("hypervolume").at("ci95_low").get<double>() <= fr.at("hypervolume").at("median").get<double>());
  CHECK(p.at("optimizers").at(0).at("median_front").at("points").size() > 0);
}

TEST_CASE("attainment: differences of two optimizers' attainment functions, by hand and in the report", "[attainment]") {
  using analysis::Point2;
  // A: runs {(1, 3)} and {(2, 2)}; B: one run {(3, 1)}.
  const std::vector<std::vector<Point2>> a{{{1, 3}}, {{2, 2}}}, b{{{3, 1}}};
  CHECK(analysis::attainment_fraction(a, {2, 3}) == 1.0);
  CHECK(analysis::attainment_fraction(a, {3, 2}) == 0.5);
  CHECK(analysis::attainment_fraction(a, {1.5, 2.5}) == 0.0);
  const auto d = analysis::attainment_difference(a, b, {1, 1}, {3, 3}, 3);
  CHECK(d.x == std::vector<double>{1, 2, 3});
  CHECK(d.diff == std::vector<std::vector<double>>{{0, 0, 0.5}, {0, 0.5, 1}, {-1, -0.5, 0}});
  CHECK(d.a_better == 3.0 / 9.0);
  CHECK(d.b_better == 2.0 / 9.0);
  CHECK_THROWS(analysis::attainment_difference(a, b, {1, 1}, {3, 3}, 1));
  // In the report: ours against the anchor on ZDT1, one pair.
  std::vector<analysis::RunRecord> records;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (const auto& [label, opt] : std::vector<std::pair<std::string, std::string>>{{"NSGA-II", "nsga2:population=20"},
                                                                                     {"pagmo", "pagmo:nsga2:population=20"}}) {
      auto j = results::result_json(run("zdt1:dim=5", opt, 600, seed));
      j["suite"] = {{"problem", "zdt1"}, {"optimizer", label}, {"budget", 600}, {"seed", seed}};
      records.push_back(run_record_of(j));
    }
  const auto report = analysis::compute_report(records, analysis::ReportConfig{});
  const auto& diffs = report.at("problems").at(0).at("attainment_differences");
  REQUIRE(diffs.size() == 1);
  CHECK(diffs[0].at("diff").size() == 41);
  const double ab = diffs[0].at("a_better").get<double>(), bb = diffs[0].at("b_better").get<double>();
  CHECK((ab >= 0.0 && bb >= 0.0 && ab + bb <= 1.0));
}
