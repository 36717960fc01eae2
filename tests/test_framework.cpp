// Core framework: RNG streams, evaluation context, options, registry.
#include <omp.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <cmath>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/optimizer.hpp"
#include "core/pooled_evaluation.hpp"
#include "core/options.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "problems/benchmarks/textbook.hpp"
#include "thread_recorder.hpp"

using namespace gaintune;

TEST_CASE("derive_seed separates runs and streams and is a pure function", "[core][rng]") {
  std::set<std::uint64_t> seen;
  for (std::uint64_t run = 0; run < 50; ++run)
    for (std::uint64_t stream = 1; stream < 6; ++stream) seen.insert(derive_seed(42, run, stream));
  CHECK(seen.size() == 250);
  // Pinned values (splitmix64 chain of core/rng.hpp, computed independently): a change of the
  // derivation changes every result file, so it must be deliberate.
  CHECK(derive_seed(42, 3, 1) == 13918070976583506588ull);
  CHECK(derive_seed(0, 0, 0) == 2558736989570252433ull);
  CHECK(derive_seed(42, 3, Stream::optimizer) != derive_seed(43, 3, Stream::optimizer));
  Rng a(7), b(7);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = a.uniform();
    CHECK((u >= 0.0 && u < 1.0));
    CHECK(u == b.uniform());
    const double z = a.normal();
    b.normal();
    sum += z, sum2 += z * z;
  }
  CHECK(sum / 1e5 == Approx(0.0).margin(0.02));
  CHECK(sum2 / 1e5 == Approx(1.0).margin(0.02));
  // below(7) is uniform on 0..6: chi-square with 6 degrees of freedom, 7000 draws, p = 0.001 bound 22.46.
  std::array<int, 7> counts{};
  for (int i = 0; i < 7000; ++i) ++counts.at(a.below(7));
  double chi2 = 0;
  for (int c : counts) chi2 += (c - 1000.0) * (c - 1000.0) / 1000.0;
  CHECK(chi2 < 22.46);
  // uniform(lo, hi) fills the interval: mean in the middle, extremes near both ends.
  double lo = 1e9, hi = -1e9, mean = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = a.uniform(-5.12, 5.12);
    lo = std::min(lo, u), hi = std::max(hi, u), mean += u / 10000;
  }
  CHECK(mean == Approx(0.0).margin(0.1));
  CHECK(lo < -5.1);
  CHECK(hi > 5.1);
}

namespace {

}  // namespace

TEST_CASE("evaluation context counts, keeps the best-so-far trace and never exceeds the budget", "[core][evaluation]") {
  const benchmarks::TextbookFunction sphere(benchmarks::Textbook::sphere, 2, false);
  Budget budget;
  budget.max_evals = 5;
  EvaluationContext ctx(sphere, budget);
  CHECK(ctx.evaluate(std::vector<double>{1, 1}) == 2.0);
  CHECK(ctx.evaluate(std::vector<double>{2, 2}) == 8.0);
  CHECK(ctx.evaluate(std::vector<double>{0.5, 0}) == 0.25);
  CHECK(ctx.trace() == std::vector<TracePoint>{{1, 2.0}, {3, 0.25}});
  Eigen::MatrixXd X(2, 4);
  X << 0, 1, 0.1, 0.2, 0, 1, 0.1, 0.2;
  std::vector<double> f(4);
  CHECK(ctx.evaluate_batch(X, f) == 2);  // only 2 evaluations left: the first two columns
  CHECK(f[0] == 0.0);
  CHECK(std::isinf(f[2]));
  CHECK(ctx.evaluations() == 5);
  CHECK(ctx.should_stop());
  CHECK(ctx.stop_reason() == StopReason::max_evals);
  CHECK_THROWS_AS(ctx.evaluate(std::vector<double>{0, 0}), BudgetExhausted);
  CHECK(ctx.evaluations() == 5);
  CHECK(ctx.best_f() == 0.0);
  CHECK(ctx.best_x() == std::vector<double>{0, 0});

  EvaluationContext ctx2(sphere, Budget{100, 1.0, std::nullopt});
  CHECK_THROWS_AS(ctx2.evaluate(std::vector<double>{6, 0}), std::logic_error);  // outside the box: a bug
  CHECK(ctx2.evaluations() == 0);  // a rejected point is not counted
  ctx2.evaluate(std::vector<double>{0.5, 0.5});
  CHECK(ctx2.stop_reason() == StopReason::target_reached);
  ctx2.set_limit(3);
  CHECK(ctx2.remaining() == 2);
  ctx2.clear_limit();
  CHECK(ctx2.remaining() == 99);
  CHECK_THROWS_AS(EvaluationContext(sphere, Budget{0, std::nullopt, std::nullopt}), InputError);
}

TEST_CASE("batch evaluation really runs on several threads and writes result i to slot i", "[core][evaluation][parallel]") {
  const benchmarks::TextbookFunction sphere(benchmarks::Textbook::sphere, 3, false);
  ThreadRecorder p(sphere);
  EvaluationContext ctx(p, Budget{1000, std::nullopt, std::nullopt}, 2);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(3, 16);
  for (int i = 0; i < 16; ++i) X(0, i) = 0.1 * i;
  std::vector<double> f(16);
  REQUIRE(ctx.evaluate_batch(X, f) == 16);
  CHECK(p.distinct_threads() >= 2);
  for (int i = 0; i < 16; ++i) CHECK(f[i] == (0.1 * i) * (0.1 * i));
}

namespace {
struct Demo {
  double rate = 0.5;
  int count = 3;
  bool flag = false;
  std::string mode = "a";
  static const OptionTable<Demo>& table() {
    static const auto t = OptionTable<Demo>("optimizer demo")
                              .real("rate", &Demo::rate, 0.0, 1.0, "a rate")
                              .integer("count", &Demo::count, 1, 10, "a count")
                              .boolean("flag", &Demo::flag, "a flag")
                              .choice("mode", &Demo::mode, {"a", "b"}, "a mode");
    return t;
  }
};
std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("option tables parse, validate with clear messages, and round-trip", "[core][options]") {
  Demo d;
  Demo::table().set_all(d, {{"rate", "0.25"}, {"count", "7"}, {"flag", "true"}, {"mode", "b"}});
  CHECK(d.rate == 0.25);
  CHECK(d.count == 7);
  CHECK(d.flag);
  CHECK(d.mode == "b");
  CHECK(error_of([&] { Demo::table().set(d, "rate", "2"); }) ==
        "optimizer demo: option 'rate': 2 not allowed (allowed: [0, 1])");
  CHECK(error_of([&] { Demo::table().set(d, "count", "2.5"); }) == "optimizer demo: option 'count': '2.5' is not an integer (allowed: [1, 10])");
  CHECK(error_of([&] { Demo::table().set(d, "count", "99999999999999999999"); }) ==
        "optimizer demo: option 'count': '99999999999999999999' out of range (allowed: [1, 10])");
  CHECK(error_of([&] { Demo::table().set(d, "count", "1e400"); }) == "optimizer demo: option 'count': '1e400' out of range (allowed: [1, 10])");
  CHECK(error_of([&] { Demo::table().set(d, "mode", "c"); }) == "optimizer demo: option 'mode': 'c' not allowed (allowed: a | b)");
  CHECK(error_of([&] { Demo::table().set(d, "speed", "1"); }) ==
        "optimizer demo: unknown option 'speed' (allowed: rate, count, flag, mode)");
  CHECK(error_of([&] { Demo::table().set(d, "rate", "x"); }) == "optimizer demo: option 'rate': 'x' is not a finite number");
  // to_strings -> set_all gives the same struct.
  Demo e;
  std::vector<KeyValue> kvs;
  for (const auto& [k, v] : Demo::table().to_strings(d)) kvs.push_back({k, v});
  Demo::table().set_all(e, kvs);
  CHECK(Demo::table().to_strings(e) == Demo::table().to_strings(d));
  const auto schema = Demo::table().schema();
  CHECK(schema[0].default_value == "0.5");
  CHECK(schema[3].allowed() == "a | b");
  Demo bad;
  bad.count = 99;
  CHECK_THROWS_AS(Demo::table().validate(bad), InputError);
}

#include "core/toml_options.hpp"

TEST_CASE("options from TOML: scalars, dotted tables, errors naming the file and line", "[core][options][toml]") {
  const auto kvs = options_from_toml("population = 20\nomega = 0.7\nmemory = \"anchored\"\nipop = true\n[ceres]\nmax_iterations = 5\n",
                                     "opts.toml");
  REQUIRE(kvs.size() == 5);
  std::map<std::string, std::string> m;
  for (const auto& kv : kvs) m[kv.key] = kv.value;
  CHECK(m.at("population") == "20");
  CHECK(m.at("omega") == "0.7");
  CHECK(m.at("memory") == "anchored");
  CHECK(m.at("ipop") == "true");
  CHECK(m.at("ceres.max_iterations") == "5");
  // The values feed the same option tables as the command line.
  Demo d;
  Demo::table().set_all(d, options_from_toml("rate = 0.125\ncount = 4\nmode = \"b\"", "demo.toml"));
  CHECK(d.rate == 0.125);
  CHECK(d.count == 4);
  CHECK(error_of([] { options_from_toml("rate = [1, 2]", "bad.toml"); }) ==
        "bad.toml:1: key 'rate': expected a number, boolean or string");
  CHECK(error_of([] { options_from_toml("rate = \n", "bad.toml"); }).rfind("bad.toml:1:", 0) == 0);
  Demo e;
  CHECK(error_of([&] { Demo::table().set_all(e, options_from_toml("rate = 3.0", "t.toml")); }) ==
        "optimizer demo: option 'rate': 3 not allowed (allowed: [0, 1])");
}

namespace {
// An algorithm added by a source file of its own, without touching any core file: it registers
// itself when this test executable starts.
class CoordinateSearch final : public Optimizer {
 public:
  struct Options {
    double step = 0.5;
    static const OptionTable<Options>& table(const std::string&) {
      static const auto t = OptionTable<Options>("optimizer test_coordinate_search")
                                .real("step", &Options::step, 1e-9, 10.0, "initial step (fraction of the range)");
      return t;
    }
  };
  CoordinateSearch(Options o, std::string name) : o_(o), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void run(EvaluationContext& ctx, Rng&) override {
    const auto& b = ctx.bounds();
    std::vector<double> x(b.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * (b.lower[i] + b.upper[i]);
    double fx = ctx.evaluate(x), step = o_.step;
    while (!ctx.should_stop() && step > 1e-12) {
      bool improved = false;
      for (std::size_t i = 0; i < x.size() && !ctx.should_stop(); ++i) {
        for (double sgn : {1.0, -1.0}) {
          auto y = x;
          y[i] = std::clamp(y[i] + sgn * step * (b.upper[i] - b.lower[i]), b.lower[i], b.upper[i]);
          const double fy = ctx.evaluate(y);
          if (fy < fx) x = y, fx = fy, improved = true;
        }
      }
      if (!improved) step /= 2;
    }
  }

 private:
  Options o_;
  std::string name_;
};
const OptimizerRegistrar coordinate_search{
    make_entry<CoordinateSearch, CoordinateSearch::Options>("test_coordinate_search", "compass search (test)")};
}  // namespace

TEST_CASE("a self-registering source file adds an optimizer without touching the core", "[core][registry]") {
  const auto* e = OptimizerRegistry::global().find("test_coordinate_search");
  REQUIRE(e);
  CHECK(e->options.at(0).name == "step");
  const benchmarks::TextbookFunction sphere(benchmarks::Textbook::sphere, 3, true, 2);
  auto opt = OptimizerRegistry::global().make("test_coordinate_search", {{"step", "0.25"}});
  RunOptions ro;
  const auto r = minimize(sphere, *opt, Budget{3000, std::nullopt, std::nullopt}, ro);
  CHECK(r.best_f < 1e-6);
  CHECK(r.evaluations <= 3000);
  // A name can be registered once.
  CHECK_THROWS_AS(OptimizerRegistry::global().add(*e), InputError);
}

namespace {

/// Throws for chosen points (x0 equal to one of `bad`), sleeps `ms` per evaluation otherwise.
class Throwing final : public Problem {
 public:
  Throwing(std::vector<double> bad, int ms = 0) : bad_(std::move(bad)), ms_(ms) {
    b_ = {std::vector<double>(2, -100.0), std::vector<double>(2, 100.0)};
  }
  std::string name() const override { return "throwing"; }
  const Bounds& bounds() const override { return b_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
    if (ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms_));
    for (double v : bad_)
      if (x[0] == v) throw std::runtime_error("evaluation failed at x0 = " + std::to_string(static_cast<int>(v)));
    return x[0] * x[0] + x[1] * x[1];
  }

 private:
  std::vector<double> bad_;
  int ms_;
  Bounds b_;
};

}  // namespace

TEST_CASE("an exception inside a batch: the lowest index's, rethrown the same with 1 and N threads", "[core][evaluation][parallel]") {
  // Columns 5, 9 and 13 throw: every thread count must report column 5's exception (serial order).
  const Throwing p({5.0, 9.0, 13.0});
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 16);
  for (int i = 0; i < 16; ++i) X(0, i) = i;
  for (int threads : {1, 2, 4}) {
    INFO(threads << " threads");
    EvaluationContext ctx(p, Budget{1000, std::nullopt, std::nullopt}, threads);
    std::vector<double> f(16);
    std::string message;
    try {
      ctx.evaluate_batch(X, f);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    CHECK(message == "evaluation failed at x0 = 5");
  }
  // Through minimize, the process does not terminate and the message is kept.
  auto opt = OptimizerRegistry::global().make("random", {{"batch", "16"}});
  class AllThrow final : public Problem {
   public:
    std::string name() const override { return "all-throw"; }
    const Bounds& bounds() const override { return b_; }
    void evaluate_point(std::span<const double>, const PointRequest&) const override { throw std::runtime_error("model error"); }
    Bounds b_{{0.0}, {1.0}};
  } all;
  for (int threads : {1, 2}) {
    RunOptions ro;
    ro.threads = threads;
    CHECK_THROWS_WITH(minimize(all, *opt, Budget{100, std::nullopt, std::nullopt}, ro), "model error");
  }
}

TEST_CASE("a problem returning NaN or inf stops the run with one line, whatever the optimizer", "[core][evaluation]") {
  // The evaluation context is the one place every evaluation passes (docs/extending.md, "Values
  // a problem returns"): no null best_f, no inf in a trace, however the optimizer evaluates.
  class NonFinite final : public Problem {
   public:
    explicit NonFinite(double v, int after) : v_(v), after_(after) {}
    std::string name() const override { return "non-finite"; }
    const Bounds& bounds() const override { return b_; }
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const { return count_++ < after_ ? x[0] : v_; }
    Bounds b_{{0.0, 0.0}, {1.0, 1.0}};
    double v_;
    int after_;
    mutable std::atomic<int> count_{0};
  };
  for (const char* name : {"random", "cmaes", "pso", "fofa", "nlopt:LN_BOBYQA"})
    for (double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
      for (int after : {0, 7}) {
        INFO(name << " " << v << " after " << after);
        const NonFinite p(v, after);
        auto opt = OptimizerRegistry::global().make(name);
        CHECK_THROWS_AS(minimize(p, *opt, Budget{60, std::nullopt, std::nullopt}, RunOptions{}), InputError);
      }
}

TEST_CASE("a time limit holds inside a batch of long evaluations", "[core][evaluation][time]") {
  // 40 evaluations of 50 ms each in one batch; a 0.2 s limit stops it after a handful, not 40.
  const Throwing slow({}, 50);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 40);
  for (int threads : {1, 2}) {
    EvaluationContext ctx(slow, Budget{1000, std::nullopt, 0.2}, threads);
    std::vector<double> f(40);
    const std::size_t done = ctx.evaluate_batch(X, f);
    INFO(threads << " threads: " << done << " evaluated");
    CHECK(done >= 1);   // never stopped before the first evaluation
    CHECK(done <= 16);  // 0.2 s / 50 ms = 4 per thread, with a wide margin for a loaded machine
    CHECK(ctx.evaluations() == done);
    CHECK(ctx.stop_reason() == StopReason::time_limit);
    CHECK(std::count_if(f.begin(), f.end(), [](double v) { return std::isinf(v); }) == static_cast<long>(40 - done));
  }
  // A limit that has passed already still lets the first evaluation happen.
  EvaluationContext late(slow, Budget{10, std::nullopt, 1e-9}, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::vector<double> f(40);
  CHECK(late.evaluate_batch(X, f) == 1);
}

TEST_CASE("every algorithm evaluates a point with its minimum budget and refuses less", "[core][budget]") {
  const benchmarks::TextbookFunction fn(benchmarks::Textbook::ellipsoid, 3, true, 1);  // offers residuals
  std::vector<std::string> names;
  for (const auto* e : OptimizerRegistry::global().entries())
    if (e->name != "reference") names.push_back(e->name);  // needs a problem with reference points (test_constraints)
  for (const char* c : {"fa+ceres", "fofa+ceres", "cmaes+ceres", "random+ceres", "nlopt:LN_BOBYQA+ceres"}) names.push_back(c);
  const auto front_problem = ProblemRegistry::global().make("zdt1:dim=3");  // for the algorithms that build fronts
  for (const auto& name : names) {
    INFO(name);
    auto opt = OptimizerRegistry::global().make(name);
    const Problem& p = opt->supports_multiobjective() ? *front_problem : static_cast<const Problem&>(fn);
    const std::size_t need = opt->min_budget(p.dimension());
    REQUIRE(need >= 1);
    const auto r = minimize(p, *opt, Budget{need, std::nullopt, std::nullopt}, RunOptions{});
    CHECK(r.evaluations >= 1);
    CHECK(r.evaluations <= need);
    CHECK(std::isfinite(r.best_f));
    CHECK(r.best_x.size() == 3);
    if (!opt->supports_multiobjective()) CHECK(r.best_f == fn.evaluate(r.best_x));
    if (need > 1) {
      CHECK_THROWS_AS(minimize(p, *opt, Budget{need - 1, std::nullopt, std::nullopt}, RunOptions{}), InputError);
    }
    // A budget of 1 evaluates exactly one point wherever it is allowed.
    if (need == 1) CHECK(minimize(p, *opt, Budget{1, std::nullopt, std::nullopt}, RunOptions{}).evaluations == 1);
  }
}

namespace {

/// x0^2 + x1^2 whose batch path records the size of every batch it is given; throws for
/// x0 = 13 (a problem's bug, for the error path).
class BatchSizes final : public Problem {
 public:
  std::string name() const override { return "batch-sizes"; }
  const Bounds& bounds() const override { return b_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const {
    if (x[0] == 13.0) throw std::runtime_error("evaluation failed at x0 = 13");
    return x[0] * x[0] + x[1] * x[1];
  }
  void evaluate_batch(const BatchRequest& request) const override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sizes_.push_back(request.size());
    }
    Problem::evaluate_batch(request);
  }
  std::vector<std::size_t> sizes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sizes_;
  }

 private:
  Bounds b_{{-100.0, -100.0}, {100.0, 100.0}};
  mutable std::mutex mutex_;
  mutable std::vector<std::size_t> sizes_;
};

}  // namespace

TEST_CASE("pooled evaluation: a round holds every member's points, results go back to their runs", "[core][evaluation][pooled]") {
  auto inner = std::make_shared<BatchSizes>();
  std::mutex compute;
  EvaluationGate gate(inner, compute);
  const BatchSizes own;
  // Member m evaluates m + 1 points one at a time (x0 = 10 m + j): 4 members, so the rounds hold
  // 4, 3, 2 and 1 points: a finished member leaves and the others go on without it.
  constexpr int members = 4;
  std::vector<std::vector<double>> got(members);
  {
    std::vector<std::unique_ptr<PooledProblem>> views;
    for (int m = 0; m < members; ++m) views.push_back(std::make_unique<PooledProblem>(own, gate));
    std::vector<std::thread> threads;
    for (int m = 0; m < members; ++m)
      threads.emplace_back([&, m] {
        for (int j = 0; j <= m; ++j) {
          const std::array<double, 2> x{10.0 * m + j, 1.0};
          got[static_cast<std::size_t>(m)].push_back(views[static_cast<std::size_t>(m)]->evaluate(x));
        }
        views[static_cast<std::size_t>(m)].reset();  // leave: the others must not wait for this member
      });
    for (auto& t : threads) t.join();
  }
  for (int m = 0; m < members; ++m)
    for (int j = 0; j <= m; ++j) CHECK(got[static_cast<std::size_t>(m)][static_cast<std::size_t>(j)] == (10.0 * m + j) * (10.0 * m + j) + 1.0);
  CHECK(inner->sizes() == std::vector<std::size_t>{4, 3, 2, 1});
  CHECK(gate.rounds() == 4);
  CHECK(gate.points() == 10);

  // A batch of a member is one request: its columns stay together and in order.
  {
    PooledProblem a(own, gate), b(own, gate);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 3);
    X.row(0) << 1.0, 2.0, 3.0;
    std::vector<double> fa(3), fb(1);
    std::vector<unsigned char> da(3);
    std::thread t([&] { a.evaluate_costs(X, fa, {}, da, BatchControl{}); });
    const std::array<double, 2> y{5.0, 0.0};
    fb[0] = b.evaluate(y);
    t.join();
    CHECK(fa == std::vector<double>{1.0, 4.0, 9.0});
    CHECK(fb[0] == 25.0);
    CHECK(inner->sizes().back() == 4);
  }
}

TEST_CASE("pooled evaluation: an exception reaches only the run whose point raised it", "[core][evaluation][pooled]") {
  auto inner = std::make_shared<BatchSizes>();
  std::mutex compute;
  EvaluationGate gate(inner, compute);
  const BatchSizes own;
  PooledProblem good(own, gate), bad(own, gate);
  double f = 0.0;
  std::string message;
  std::thread t([&] {
    const std::array<double, 2> x{3.0, 4.0};
    f = good.evaluate(x);
  });
  try {
    const std::array<double, 2> x{13.0, 0.0};
    bad.evaluate(x);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  t.join();
  CHECK(f == 25.0);
  CHECK(message == "evaluation failed at x0 = 13");
}

TEST_CASE("pooled evaluation: concurrent runs give the results they give alone, bit for bit", "[core][evaluation][pooled]") {
  // A sequential algorithm (one point per call), a population method and a composite with a
  // least-squares stage (direct residual evaluations) share one gate: each run's result equals
  // its run alone.
  const auto problem = ProblemRegistry::global().make("rosenbrock:dim=4");
  const std::vector<std::string> names = {"nlopt:LN_BOBYQA", "nlopt:GN_CRS2_LM", "cmaes", "fofa", "fofa+ceres", "random"};
  const Budget budget{600, std::nullopt, std::nullopt};
  std::vector<RunResult> alone, pooled(names.size() * 2);
  for (std::size_t i = 0; i < names.size() * 2; ++i) {
    auto opt = OptimizerRegistry::global().make_spec(names[i % names.size()]);
    RunOptions ro;
    ro.seed = 7 + i;
    alone.push_back(minimize(*problem, *opt, budget, ro));
  }
  std::mutex compute;
  EvaluationGate gate(std::shared_ptr<const Problem>(ProblemRegistry::global().make("rosenbrock:dim=4")), compute);
  for (int round_threads : {1, 3}) {  // rounds on one thread, and on three (idle cores helping)
    INFO(round_threads << " threads per round");
    gate.set_round_threads([round_threads] { return round_threads; });
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < names.size() * 2; ++i)
      threads.emplace_back([&, i] {
        auto opt = OptimizerRegistry::global().make_spec(names[i % names.size()]);
        RunOptions ro;
        ro.seed = 7 + i;
        PooledProblem view(*problem, gate);
        pooled[i] = minimize(view, *opt, budget, ro);
      });
    for (auto& t : threads) t.join();
    for (std::size_t i = 0; i < alone.size(); ++i) {
      INFO(names[i % names.size()] << " seed " << 7 + i);
      CHECK(pooled[i].best_f == alone[i].best_f);
      CHECK(pooled[i].best_x == alone[i].best_x);
      CHECK(pooled[i].trace == alone[i].trace);
      CHECK(pooled[i].evaluations == alone[i].evaluations);
      CHECK(pooled[i].stop == alone[i].stop);
    }
  }
  CHECK(gate.rounds() < gate.points());  // points were pooled
  // A gate refuses a problem of another spec.
  const auto other = ProblemRegistry::global().make("sphere:dim=4");
  CHECK_THROWS_AS(PooledProblem(*other, gate), std::logic_error);
}

TEST_CASE("a wrapper that changes f changes every entry point (ForwardingProblem)", "[core][problem]") {
  // f + 1 over PVTOL (whose batches run in SIMD lanes) and over g06 (constrained): the one
  // override of evaluate_point is what evaluate, the capped, constrained and objective
  // conveniences and the batch paths (evaluate_batch, evaluate_costs) all answer.
  class PlusOne final : public ForwardingProblem {
   public:
    using ForwardingProblem::ForwardingProblem;
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
      inner().evaluate_point(x, request);
      if (!request.f.empty()) request.f[0] += 1.0;
    }
  };
  for (const std::string spec : {"pvtol:horizon=2,gains=paper", "g06"}) {
    INFO(spec);
    const auto p = ProblemRegistry::global().make(spec);
    const PlusOne q(*p);
    const auto x = p->reference_points().empty() ? std::vector<double>{14.5, 1.0} : p->reference_points().front().x;
    const double f = p->evaluate(x);
    CHECK(q.evaluate(x) == f + 1.0);
    CHECK(q.evaluate_capped(x, std::numeric_limits<double>::infinity()) == f + 1.0);
    std::vector<double> c(q.constraint_count()), fo(1);
    CHECK(q.evaluate_constrained(x, c) == f + 1.0);
    q.evaluate_objectives(x, fo, c);
    CHECK(fo[0] == f + 1.0);
    Eigen::MatrixXd X(static_cast<long>(x.size()), 3);
    for (long i = 0; i < 3; ++i) X.col(i) = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size()));
    std::vector<double> fb(3), v(3);
    std::vector<unsigned char> done(3);
    q.evaluate_batch(BatchRequest{.X = X, .f = fb, .violation = v, .done = done, .control = {.threads = 2}});
    CHECK(fb == std::vector<double>(3, f + 1.0));
    q.evaluate_costs(X, fb, v, done);
    CHECK(fb == std::vector<double>(3, f + 1.0));
    // And a run sees it: a run whose one evaluation is x (a warm start) ends at f + 1.
    std::string start;
    for (double xi : x) start += (start.empty() ? "" : "+") + format_exact(xi);
    auto opt = OptimizerRegistry::global().make("random", {{"start", start}});
    CHECK(minimize(q, *opt, Budget{1, std::nullopt, std::nullopt}, RunOptions{}).best_f == f + 1.0);
  }
}

TEST_CASE("wrappers forward every capability they do not change (ForwardingProblem)", "[core][problem]") {
  // A pool's view of each registered kind of problem answers every query as the problem does:
  // none is dropped (the pool once lost capping this way).
  for (const std::string spec : {"pvtol:horizon=2,gains=paper", "pid", "zdt1:dim=3", "rosenbrock:dim=3", "g06"}) {
    INFO(spec);
    const auto p = ProblemRegistry::global().make(spec);
    std::mutex compute;
    EvaluationGate gate(std::shared_ptr<const Problem>(ProblemRegistry::global().make(spec)), compute);
    const PooledProblem view(*p, gate);
    CHECK(view.spec() == p->spec());
    CHECK(view.name() == p->name());
    CHECK(view.variable_names() == p->variable_names());
    CHECK(view.supports_capping() == p->supports_capping());
    CHECK(view.constraint_count() == p->constraint_count());
    CHECK(view.constraint_names() == p->constraint_names());
    CHECK(view.constraint_tolerance() == p->constraint_tolerance());
    CHECK(view.objective_count() == p->objective_count());
    CHECK(view.objective_names() == p->objective_names());
    CHECK(view.reference_objectives() == p->reference_objectives());
    CHECK(view.true_front(5) == p->true_front(5));
    CHECK(view.residual_count() == p->residual_count());
    CHECK(view.reporter() == p->reporter());
    CHECK(view.reference_points().size() == p->reference_points().size());
    CHECK(view.memory_bytes() == p->memory_bytes());
    CHECK(view.known_optimum() == p->known_optimum());
    CHECK(view.known_minimizer() == p->known_minimizer());
  }
  // The requirement decorator changes f: what depends on f is its own, the rest forwarded.
  const auto goal = ProblemRegistry::global().make("pvtol:horizon=2,gains=paper,require=rms_error<0.5");
  const auto plain = ProblemRegistry::global().make("pvtol:horizon=2,gains=paper");
  CHECK(plain->supports_capping());
  CHECK_FALSE(goal->supports_capping());
  CHECK(plain->residual_count() > 0);
  CHECK(goal->residual_count() == 0);
  CHECK(goal->memory_bytes() == plain->memory_bytes());
  CHECK(goal->reference_points().size() == plain->reference_points().size());
  CHECK(goal->constraint_count() == 1);
}

TEST_CASE("a user problem needs only name, bounds and evaluate_point (pagmo's minimum)", "[core][problem]") {
  class Minimal final : public Problem {
   public:
    std::string name() const override { return "minimal"; }
    const Bounds& bounds() const override { return box_; }
    void evaluate_point(std::span<const double> x, const PointRequest& request) const override { request.f[0] = value(x); }
  double value(std::span<const double> x) const { return (x[0] - 1.0) * (x[0] - 1.0) + x[1] * x[1]; }

   private:
    Bounds box_{{-5.0, -5.0}, {5.0, 5.0}};
  };
  const Minimal p;
  CHECK(p.variable_names() == std::vector<std::string>{"x0", "x1"});
  CHECK(p.objective_names() == std::vector<std::string>{"f"});
  CHECK(p.constraint_count() == 0);
  CHECK(p.residual_count() == 0);
  CHECK_FALSE(p.supports_capping());
  CHECK(p.metric_count() == 0);
  // The defaults: a capped evaluation is the full one, a batch is the points one by one, and a
  // request for what the problem does not offer is refused, not answered wrongly.
  const std::vector<double> x{2.0, 3.0};
  CHECK(p.evaluate_capped(x, 0.5) == 10.0);
  Eigen::MatrixXd X(2, 3);
  X << 1, 2, 0, 0, 3, 1;
  std::vector<double> f(3), v(3, -1.0);
  std::vector<unsigned char> done(3);
  p.evaluate_batch(BatchRequest{.X = X, .f = f, .violation = v, .done = done, .control = {.threads = 2}});
  CHECK(f == std::vector<double>{0.0, 10.0, 2.0});
  CHECK(v == std::vector<double>{0.0, 0.0, 0.0});
  CHECK(done == std::vector<unsigned char>{1, 1, 1});
  CHECK(p.evaluate(x) == 10.0);
  std::vector<double> r(2);
  CHECK_THROWS_AS(p.residuals(x, r), std::logic_error);
  CHECK_THROWS_AS(p.evaluate_batch(BatchRequest{.X = X, .metrics = r, .done = done}), std::logic_error);
  CHECK_THROWS_AS(p.evaluate_batch(BatchRequest{.X = X, .r = r, .done = done}), std::logic_error);
  // Tuned like any registered problem.
  const RunResult result = minimize(p, *OptimizerRegistry::global().make("cmaes"), Budget{2000, std::nullopt, std::nullopt}, RunOptions{});
  CHECK(result.best_f < 1e-8);
}

TEST_CASE("a batch request wants any mix of objectives, constraints, residuals and metrics", "[core][problem]") {
  // Each want of a column equals the point request's, on problems of every capability.
  for (const std::string spec : {"pvtol:horizon=2,gains=paper", "pid", "binh_korn", "rosenbrock:dim=3", "g06",
                                 "pvtol:horizon=2,gains=paper,require=rms_error<0.5"}) {
    INFO(spec);
    const auto p = ProblemRegistry::global().make(spec);
    const std::size_t d = p->dimension(), m = p->objective_count(), nc = p->constraint_count(), nr = p->residual_count(),
                      nm = p->metric_count();
    Eigen::MatrixXd X(static_cast<long>(d), 3);
    Rng rng(3);
    for (long i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < d; ++k) X(static_cast<long>(k), i) = rng.uniform(p->bounds().lower[k], p->bounds().upper[k]);
    std::vector<double> f(3 * m), c(3 * nc), r(3 * nr), metrics(3 * nm), v(3);
    std::vector<unsigned char> done(3);
    p->evaluate_batch(BatchRequest{.X = X, .f = f, .violation = v, .c = c, .r = r, .metrics = metrics, .done = done,
                                   .control = {.threads = 2}});
    for (long i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      std::vector<double> pf(m), pc(nc), pr(nr), pm(nm);
      p->evaluate_point(std::span<const double>(X.col(i).data(), d), PointRequest{.f = pf, .c = pc, .r = pr, .metrics = pm});
      CHECK(done[k] == 1);
      CHECK(std::equal(pf.begin(), pf.end(), f.begin() + static_cast<long>(k * m)));
      CHECK(std::equal(pc.begin(), pc.end(), c.begin() + static_cast<long>(k * nc)));
      CHECK(std::equal(pr.begin(), pr.end(), r.begin() + static_cast<long>(k * nr)));
      CHECK(std::equal(pm.begin(), pm.end(), metrics.begin() + static_cast<long>(k * nm)));
      CHECK(v[k] == (nc ? p->violation(pc) : 0.0));
      CHECK(pf[0] == p->evaluate(std::span<const double>(X.col(i).data(), d)));
    }
  }
}
