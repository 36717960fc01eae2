// BBOB functions against COCO's values; textbook functions and their shifts.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/textbook.hpp"

using namespace gaintune;

TEST_CASE("BBOB instance machinery: fopt of instance 1 (docs/design/benchmarking.md §1.1)", "[bbob]") {
  CHECK(bbob::compute_fopt(1, 1) == 79.48);
  CHECK(bbob::compute_fopt(2, 1) == -209.88);
  CHECK(bbob::compute_fopt(3, 1) == -462.09);
  CHECK(bbob::compute_fopt(8, 1) == 149.15);
  CHECK(bbob::compute_fopt(9, 1) == 123.83);
  CHECK(bbob::compute_fopt(10, 1) == -54.94);
  CHECK(bbob::compute_fopt(15, 1) == 1000.0);
}

TEST_CASE("BBOB functions match the reference values to 1e-12 relative", "[bbob]") {
  std::ifstream in(GAINTUNE_TEST_DATA_DIR "/bbob_reference_values.json");
  REQUIRE(in);
  const auto data = nlohmann::json::parse(in);
  REQUIRE(data.size() == 42);
  for (const auto& c : data) {
    const int f = c.at("f"), D = c.at("D"), inst = c.at("inst");
    INFO("f" << f << " D" << D << " inst" << inst);
    const bbob::BbobFunction fn(f, static_cast<std::size_t>(D), inst);
    CHECK(*fn.known_optimum() == c.at("fopt").get<double>());
    const auto xopt = c.at("xopt").get<std::vector<double>>();
    const auto mine = *fn.known_minimizer();
    for (int i = 0; i < D; ++i) CHECK(mine[i] == Approx(xopt[i]).epsilon(1e-12).margin(1e-15));
    CHECK(fn.evaluate(xopt) == Approx(c.at("f_at_xopt").get<double>()).epsilon(1e-12));
    CHECK(fn.evaluate(std::vector<double>(D, 0.0)) == Approx(c.at("f_at_zeros").get<double>()).epsilon(1e-12));
    CHECK(fn.evaluate(std::vector<double>(D, 1.0)) == Approx(c.at("f_at_ones").get<double>()).epsilon(1e-12));
  }
}

TEST_CASE("BBOB functions reproduce COCO's regression data (docs/design/benchmarking.md §1.4)", "[bbob]") {
  struct Case {
    int f, D, inst;
    std::vector<double> x;
    double y;
  };
  const std::vector<Case> cases = {
      {1, 5, 1, {13.382317228473649, 10.13915864997532, -12.670622241727648, 21.616498180472121, 47.318782398113612}, 3409.8428938036641},
      {3, 5, 51, {0.14302702011918042, 0.039389115224825216, 0.11966099246159301, -0.14627496167066412, 0.067765670924453333}, 691.73690601654528},
      {2, 5, 56, {0.33927018774554368, 0.34366526822518917, 0.32676357281325358, -1.6827427258365095, 1.917220386547233}, 6581233.6378474887},
      {8, 2, 53, {0.28727599530113695, -0.10687418860968133}, 17166.10808277371},
      {8, 2, 58, {0.048176547213852693, -0.075422276120297949}, 148.64420689843777},
      {15, 2, 57, {-1.6543940325244937, -0.1928460387382675}, 156.13397105698766},
      {15, 10, 5, {-0.89319975499017157, 2.0030210815907084, -0.036003622572198496, -1.901876477691667, 2.9267201678314692,
                   1.6103760700854057, 0.66128554000190409, -2.9271907451121604, -5.4771273892496817, 2.5739082453831661},
       164.12629748459159},
      {9, 10, 4, {17.962934592339327, 16.466125612092078, 25.045604780029617, -1.1947316935096324, -39.713177213949557,
                  -2.1127661732928056, -14.571059867305484, -16.229058723030317, 10.806876839463685, 14.635546457078716},
       248120148.14311245},
  };
  for (const auto& c : cases) {
    INFO("f" << c.f << " D" << c.D << " inst" << c.inst);
    const bbob::BbobFunction fn(c.f, static_cast<std::size_t>(c.D), c.inst);
    CHECK(fn.evaluate_unbounded(c.x) == Approx(c.y).epsilon(1e-12));
  }
}

TEST_CASE("BBOB rejects functions and dimensions it does not have", "[bbob]") {
  CHECK_THROWS_WITH(bbob::BbobFunction(25, 10, 1), "problem bbob: f=25 not allowed (allowed: 1..24)");
  CHECK_THROWS_AS(bbob::BbobFunction(0, 10, 1), InputError);
  CHECK_THROWS_AS(bbob::BbobFunction(1, 1, 1), InputError);
  CHECK_THROWS_AS(bbob::BbobFunction(1, 201, 1), InputError);
  CHECK_THROWS_AS(bbob::BbobFunction(1, 10, 0), InputError);
}

TEST_CASE("BBOB, all 24 functions: f(xopt) = f_opt, f >= f_opt everywhere (COCO's own assertion), deterministic",
          "[bbob]") {
  // COCO asserts y + 1e-13 >= best_value at every evaluation (src/f_*.c); its optimum is its
  // best_parameter. Checked here on every function, COCO's dimensions and both instance sets.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> box(-5.0, 5.0), wide(-8.0, 8.0);
  for (int f = 1; f <= 24; ++f)
    for (std::size_t d : {2u, 3u, 5u, 10u, 20u, 40u})
      for (int inst : {1, 2, 15, 101, 110}) {
        INFO("f" << f << " D" << d << " inst" << inst);
        const bbob::BbobFunction fn(f, d, inst);
        const double fopt = *fn.known_optimum();
        const auto& xopt = *fn.known_minimizer();
        REQUIRE(fn.reference_points().front().name == "xopt");
        CHECK(fn.reference_points().front().x == xopt);
        // f20's optimum is 420.96874633 in COCO's raw function and 420.96874637 in its xopt.
        CHECK(fn.evaluate(xopt) == Approx(fopt).margin(f == 20 ? 1e-9 : 1e-12 * std::max(1.0, std::fabs(fopt))));
        CHECK(fopt == (f == 20 ? fopt : bbob::compute_fopt(f, inst)));
        for (int k = 0; k < 20; ++k) {
          std::vector<double> x(d);
          for (double& v : x) v = k < 10 ? box(rng) : wide(rng);
          const double y = fn.evaluate_unbounded(x);
          CHECK(std::isfinite(y));
          CHECK(y + 1e-13 >= fopt - 1e-12 * std::fabs(fopt));
          CHECK(fn.evaluate_unbounded(x) == y);
        }
      }
}

TEST_CASE("BBOB closed forms: the linear slope at 0, the sphere at 0, penalties outside the box", "[bbob]") {
  for (std::size_t d : {2u, 5u, 10u}) {
    // f5 at 0: sum 5 |s_i|, s_i = 10^(i / (D - 1)) (Hansen et al. 2009, f5).
    const bbob::BbobFunction slope(5, d, 3);
    double expected = 0.0;
    for (std::size_t i = 0; i < d; ++i) expected += 5.0 * std::pow(10.0, static_cast<double>(i) / static_cast<double>(d - 1));
    CHECK(slope.evaluate(std::vector<double>(d, 0.0)) - *slope.known_optimum() == Approx(expected).epsilon(1e-14));
    // ... and constant beyond its optimum in each coordinate.
    std::vector<double> beyond = *slope.known_minimizer();
    for (double& v : beyond) v *= 1.2;
    CHECK(slope.evaluate_unbounded(beyond) == Approx(*slope.known_optimum()).epsilon(1e-15));
    const bbob::BbobFunction sphere(1, d, 7);
    double s = 0.0;
    for (double v : *sphere.known_minimizer()) s += v * v;
    CHECK(sphere.evaluate(std::vector<double>(d, 0.0)) == Approx(s + *sphere.known_optimum()).epsilon(1e-14));
    // Penalised functions (f4: 100, f16: 10/D, f17/18: 10, f23: 1 times the squared distance
    // outside [-5, 5]^D) grow outside the box; f7, f21, f22, f24 carry their own term.
    for (int f : {4, 7, 16, 17, 18, 21, 22, 23, 24}) {
      INFO("f" << f);
      const bbob::BbobFunction fn(f, d, 1);
      std::vector<double> far(d, 0.0);
      far[0] = 105.0;
      CHECK(fn.evaluate_unbounded(far) - *fn.known_optimum() > 1000.0 * (f == 16 ? 10.0 / static_cast<double>(d) : 1e-3));
    }
  }
  CHECK(std::string(bbob::function_group(12)) == "ill-conditioned");
  CHECK(std::string(bbob::function_name(24)) == "Lunacek bi-Rastrigin");
}

TEST_CASE("textbook functions: optimum 0 at the (shifted) minimiser, shift inside the inner 80 %", "[benchmarks]") {
  using benchmarks::Textbook;
  for (auto kind : {Textbook::sphere, Textbook::ellipsoid, Textbook::rosenbrock, Textbook::rastrigin, Textbook::ackley,
                    Textbook::griewank}) {
    for (bool shift : {false, true}) {
      const benchmarks::TextbookFunction fn(kind, 7, shift, 3);
      INFO(fn.name());
      const auto xs = *fn.known_minimizer();
      CHECK(fn.evaluate(xs) == Approx(0.0).margin(1e-12));
      auto x = xs;
      x[2] += 0.1;
      CHECK(fn.evaluate(x) > 1e-6);
      const double half = fn.bounds().upper[0];
      for (double v : xs) CHECK(std::abs(v) <= 0.8 * half);
      if (shift) CHECK(xs != std::vector<double>(7, kind == Textbook::rosenbrock ? 1.0 : 0.0));
      if (fn.residual_count() > 0) {  // 1/2 |r|^2 = f / 2
        std::vector<double> r(fn.residual_count());
        fn.residuals(x, r);
        double s = 0;
        for (double v : r) s += v * v;
        CHECK(s == Approx(fn.evaluate(x)).epsilon(1e-12));
      }
    }
  }
  const benchmarks::TextbookFunction r(Textbook::rastrigin, 2, false);
  CHECK(r.evaluate(std::vector<double>{1.0, 0.0}) == Approx(1.0));
  // The shift moves the optimum: for 50 seeds the minimizer lies in the inner 80 % of the box,
  // f there is f* (and not at the centre), and no two seeds share a shift.
  std::set<std::vector<double>> shifts;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const benchmarks::TextbookFunction sh(Textbook::rastrigin, 5, true, seed);
    const auto xs = *sh.known_minimizer();
    for (double v : xs) CHECK(std::abs(v) <= 0.8 * 5.12);
    CHECK(sh.evaluate(xs) == Approx(*sh.known_optimum()).margin(1e-12));
    CHECK(sh.evaluate(std::vector<double>(5, 0.0)) > *sh.known_optimum() + 1.0);
    shifts.insert(xs);
  }
  CHECK(shifts.size() == 50);
}

TEST_CASE("problem registry builds NAME[:key=value,...] and rejects bad specs", "[benchmarks][registry]") {
  auto& reg = ProblemRegistry::global();
  CHECK(reg.make("bbob:f=8,dim=10,instance=1")->name() == "bbob:f=8,dim=10,instance=1");
  CHECK(reg.make("rastrigin:dim=10,shift=1")->dimension() == 10);
  CHECK(reg.make("sphere")->dimension() == 10);
  CHECK(reg.make("pvtol:controller=hob,trajectory=spiral_eight,gains=paper")->dimension() == 3);
  CHECK(reg.make("pvtol:gains=b1+b3")->variable_names() == std::vector<std::string>{"b1", "b3"});
  CHECK(reg.make("pvtol")->dimension() == 12);
  for (const char* bad : {"nope", "sphere:dim=0", "sphere:dims=3", "sphere:dim", "pvtol:controller=pid", "bbob:f=25",
                          "pvtol:gains=b9", "pvtol:horizon=-1"}) {
    INFO(bad);
    CHECK_THROWS_AS(reg.make(bad), InputError);
  }
}

#include "core/optimizer.hpp"
#include "problems/benchmarks/bbob_biobj.hpp"

TEST_CASE("bbob-biobj: COCO's 55 pairs, its instance mapping, ideal and nadir, reference hypervolumes", "[bbob][biobj]") {
  // The 55 functions are the pairs (a <= b) of {f1, f2, f6, f8, f13, f14, f15, f17, f20, f21} in
  // COCO's order (Brockhoff et al., "Using well-understood single-objective functions in
  // multiobjective black-box optimization test suites", 2022, Table 1).
  const int sel[] = {1, 2, 6, 8, 13, 14, 15, 17, 20, 21};
  int f = 1;
  for (int a = 0; a < 10; ++a)
    for (int b = a; b < 10; ++b, ++f) CHECK(bbob::biobj_functions(f) == std::make_pair(sel[a], sel[b]));
  CHECK(f == 56);
  CHECK(bbob::biobj_instances(1) == std::make_pair(2, 4));
  CHECK(bbob::biobj_instances(15) == std::make_pair(31, 34));
  CHECK(bbob::biobj_instances(16) == std::make_pair(33, 34));  // COCO: "Instance 16 created from instances 33 and 34"
  for (int fn : {1, 9, 28, 55})
    for (std::size_t d : {2u, 10u}) {
      INFO("f" << fn << " D" << d);
      const bbob::BiobjFunction p(fn, d, 3);
      CHECK(p.bounds().lower.front() == -100.0);
      const auto refs = p.reference_points();
      const auto& x1 = refs[0].x;
      const auto& x2 = refs[1].x;
      double y[2];
      p.evaluate_point(x1, PointRequest{.f = std::span<double>(y, 2)});
      CHECK(y[0] == Approx(p.ideal()[0]).margin(1e-9));
      CHECK(y[1] == p.nadir()[1]);
      p.evaluate_point(x2, PointRequest{.f = std::span<double>(y, 2)});
      CHECK(y[1] == Approx(p.ideal()[1]).margin(1e-9));
      CHECK(y[0] == p.nadir()[0]);
      CHECK(p.reference_objectives() == p.nadir());
      CHECK(p.capabilities().ideal_objectives == p.ideal());
      CHECK(p.reference_hypervolume().has_value());
    }
  CHECK(*bbob::biobj_reference_hypervolume(1, 2, 1) == 0.833332923849452);
  CHECK_FALSE(bbob::biobj_reference_hypervolume(1, 2, 11).has_value());
  CHECK_THROWS_WITH(bbob::BiobjFunction(56, 2, 1), "problem bbob-biobj: f=56 not allowed (allowed: 1..55)");
}

TEST_CASE("bbob-biobj: front algorithms run on it, the hypervolume normalised as COCO's (at most the reference)", "[bbob][biobj]") {
  auto& reg = ProblemRegistry::global();
  const auto p = reg.make("bbob-biobj:f=1,dim=3,instance=1");
  const double best = -*p->known_optimum();  // COCO's reference: 0.8333 for the double sphere
  for (const char* name : {"nsga2", "moead"}) {
    INFO(name);
    const auto opt = OptimizerRegistry::global().make(name);
    RunOptions ro;
    ro.seed = 3;
    const RunResult r = minimize(*p, *opt, Budget{1500, std::nullopt, std::nullopt}, ro);
    CHECK(r.hypervolume > 0.5);
    CHECK(r.hypervolume <= best + 1e-6);
    CHECK(r.best_f == -r.hypervolume);
  }
}
