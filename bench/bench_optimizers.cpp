// Framework overhead and algorithm cost (docs/performance.md):
//  - random search through the evaluation context vs a hand-written loop drawing the same points,
//    on a trivial function and on the PVTOL cost;
//  - parallel batch evaluation of the PVTOL cost through the context vs a plain OpenMP loop;
//  - each algorithm's own time per generation (ask + tell, no evaluations).
// Single-thread cases: taskset -c 0 build/release/bench/bench_optimizers --benchmark_filter='Overhead|Step'
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "core/evaluation.hpp"
#include "core/optimizer.hpp"
#include "core/registry.hpp"
#include "optimizers/random_search.hpp"
#include "problems/pvtol/problem.hpp"

namespace {

using namespace gaintune;

class Trivial final : public Problem {
 public:
  explicit Trivial(std::size_t d) : b_{std::vector<double>(d, -1.0), std::vector<double>(d, 1.0)} {}
  std::string name() const override { return "trivial"; }
  const Bounds& bounds() const override { return b_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    double s = 0.0;
    for (double v : x) s += v;
    request.f[0] = s;
  }

 private:
  Bounds b_;
};

const pvtol::PvtolProblem& pvtol_cost() {
  static const pvtol::PvtolProblem cost([] {
    pvtol::PvtolSpec spec;
    spec.tuned = pvtol::preset_gains("all");
    return spec;
  }());
  return cost;
}

// Random search through minimize() (context, batches, trace, budget) ...
void context_random(benchmark::State& state, const Problem& p, std::size_t evals) {
  for (auto _ : state) {
    RandomSearch rs(RandomSearchOptions{50}, "random");
    RunOptions ro;
    ro.seed = 1;
    benchmark::DoNotOptimize(minimize(p, rs, Budget{evals, std::nullopt, std::nullopt}, ro).best_f);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(evals));
}

// ... vs the same points drawn and evaluated by hand, keeping only the best.
void hand_random(benchmark::State& state, const Problem& p, std::size_t evals) {
  const auto& b = p.bounds();
  std::vector<double> x(b.size());
  for (auto _ : state) {
    Rng rng(derive_seed(1, 0, Stream::optimizer));
    double best = 1e300;
    for (std::size_t e = 0; e < evals; ++e) {
      for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(b.lower[k], b.upper[k]);
      best = std::min(best, p.evaluate(x));
    }
    benchmark::DoNotOptimize(best);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(evals));
}

void BM_OverheadTrivialContext(benchmark::State& s) { context_random(s, Trivial(12), 100000); }
void BM_OverheadTrivialHand(benchmark::State& s) { hand_random(s, Trivial(12), 100000); }
void BM_OverheadPvtolContext(benchmark::State& s) { context_random(s, pvtol_cost(), 50); }
void BM_OverheadPvtolHand(benchmark::State& s) { hand_random(s, pvtol_cost(), 50); }
BENCHMARK(BM_OverheadTrivialContext)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverheadTrivialHand)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverheadPvtolContext)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverheadPvtolHand)->Unit(benchmark::kMillisecond);

// 32 distinct PVTOL gain vectors, evaluated as one batch.
Eigen::MatrixXd pvtol_batch() {
  const auto& cost = pvtol_cost();
  Rng rng(5);
  Eigen::MatrixXd X(static_cast<long>(cost.dimension()), 32);
  const auto base = cost.base_point();
  for (long i = 0; i < X.cols(); ++i)
    for (long k = 0; k < X.rows(); ++k) {
      const double lo = cost.bounds().lower[k], hi = cost.bounds().upper[k];
      X(k, i) = std::clamp(base[k] * (0.8 + 0.4 * rng.uniform()), lo, hi);
    }
  return X;
}

void BM_BatchContext(benchmark::State& state) {
  const auto X = pvtol_batch();
  std::vector<double> f(static_cast<std::size_t>(X.cols()));
  for (auto _ : state) {
    EvaluationContext ctx(pvtol_cost(), Budget{1000, std::nullopt, std::nullopt}, static_cast<int>(state.range(0)));
    ctx.evaluate_batch(X, f);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * X.cols());
}
void BM_BatchPlainOmp(benchmark::State& state) {
  const auto X = pvtol_batch();
  const auto& cost = pvtol_cost();
  const auto d = static_cast<std::size_t>(X.rows());
  std::vector<double> f(static_cast<std::size_t>(X.cols()));
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < X.cols(); ++i) f[static_cast<std::size_t>(i)] = cost.evaluate(std::span<const double>(X.col(i).data(), d));
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * X.cols());
}
BENCHMARK(BM_BatchContext)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchPlainOmp)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Algorithm time per generation: ask + tell with given values (no evaluation), 12-D, n = 50.
void algorithm_step(benchmark::State& state, const std::string& name, const std::vector<KeyValue>& opts) {
  const Trivial p(12);
  auto opt = OptimizerRegistry::global().make(name, opts);
  auto* at = dynamic_cast<AskTellOptimizer*>(opt.get());
  Rng rng(3);
  at->initialize(p.bounds(), 1000000, rng);
  std::vector<double> f;
  Eigen::MatrixXd X = at->ask();
  f.resize(static_cast<std::size_t>(X.cols()));
  const std::vector<double> v(f.size(), 0.0);  // unconstrained
  for (long i = 0; i < X.cols(); ++i) f[static_cast<std::size_t>(i)] = X.col(i).squaredNorm();
  at->tell(X, f, v);
  for (auto _ : state) {
    X = at->ask();
    for (long i = 0; i < X.cols(); ++i) f[static_cast<std::size_t>(i)] = X.col(i).squaredNorm();
    at->tell(X, f, v);
  }
  state.SetLabel(std::to_string(X.cols()) + " candidates per generation");
}
void BM_StepRandom(benchmark::State& s) { algorithm_step(s, "random", {}); }
void BM_StepFa(benchmark::State& s) { algorithm_step(s, "fa", {}); }
void BM_StepFofa(benchmark::State& s) { algorithm_step(s, "fofa", {}); }
void BM_StepCmaes(benchmark::State& s) { algorithm_step(s, "cmaes", {{"lambda", "50"}}); }
BENCHMARK(BM_StepRandom)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepFa)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepFofa)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepCmaes)->Unit(benchmark::kMicrosecond);

// The cost of a front run's bookkeeping (issue 18: archive and hypervolume <= 5 % of a PVTOL
// front suite's time). NSGA-II's evaluations of a PVTOL front problem (3 objectives) are recorded
// once; BM_FrontBookkeeping replays them through an evaluation context (archive, hypervolume,
// trace) with a problem that only returns the recorded objectives, BM_FrontPvtolEvaluate
// evaluates the same points' objectives without a context. Their ratio is the share.
const char* kFrontSpec = "pvtol:controller=hob,trajectory=spiral_eight,gains=all,objectives=rms_error+effort+tv_u2";
constexpr std::size_t kFrontEvals = 2000;

class Recording final : public ForwardingProblem {
 public:
  explicit Recording(const Problem& p) : ForwardingProblem(p) {}
  void evaluate_batch(const BatchRequest& request) const override {
    forward_batch(request);
    const auto m = static_cast<long>(objective_count());
    for (long i = 0; i < request.X.cols(); ++i)
      xs.push_back(request.X.col(i)), fs.push_back(Eigen::Map<const Eigen::VectorXd>(request.f.data() + i * m, m));
  }
  mutable std::vector<Eigen::VectorXd> xs, fs;
};

class Replay final : public Problem {
 public:
  /// The fixed reference point of the suite's runs: the problem's.
  explicit Replay(const Recording& r, const Problem& p) : r_(r), p_(p) {
    declare(Capabilities{.objectives = p.objective_count(), .reference_objectives = p.reference_objectives()});
  }
  std::string name() const override { return "replay"; }
  const Bounds& bounds() const override { return p_.bounds(); }
  void evaluate_point(std::span<const double>, const PointRequest& request) const override { std::fill(request.f.begin(), request.f.end(), 0.0); }
  void evaluate_batch(const BatchRequest& request) const override {
    const auto m = static_cast<long>(objective_count());
    for (long i = 0; i < request.X.cols(); ++i, ++next)
      Eigen::Map<Eigen::VectorXd>(request.f.data() + i * m, m) = r_.fs[next], request.done[static_cast<std::size_t>(i)] = 1;
  }
  mutable std::size_t next = 0;

 private:
  const Recording& r_;
  const Problem& p_;
};

const Recording& front_recording() {
  static const auto problem = ProblemRegistry::global().make(kFrontSpec);
  static const Recording rec = [] {
    Recording r(*problem);
    auto opt = OptimizerRegistry::global().make("nsga2", {{"population", "100"}});
    RunOptions ro;
    ro.threads = omp_get_max_threads();
    minimize(r, *opt, Budget{kFrontEvals, std::nullopt, std::nullopt}, ro);
    return r;
  }();
  return rec;
}

void BM_FrontBookkeeping(benchmark::State& state) {
  const Recording& rec = front_recording();
  const auto problem = ProblemRegistry::global().make(kFrontSpec);
  for (auto _ : state) {
    Replay replay(rec, *problem);
    EvaluationContext ctx(replay, Budget{rec.fs.size(), std::nullopt, std::nullopt}, 1);
    Eigen::MatrixXd X(static_cast<long>(problem->dimension()), 100), F;
    std::vector<double> v(100);
    for (std::size_t k = 0; k < rec.xs.size(); k += 100) {
      for (long i = 0; i < 100; ++i) X.col(i) = rec.xs[k + static_cast<std::size_t>(i)];
      ctx.evaluate_objectives_batch(X, F, v);
    }
    benchmark::DoNotOptimize(ctx.hypervolume());
    state.counters["archive"] = static_cast<double>(ctx.archive().entries().size());
  }
  state.SetLabel(std::to_string(rec.fs.size()) + " evaluations of NSGA-II on " + kFrontSpec);
}
BENCHMARK(BM_FrontBookkeeping)->Unit(benchmark::kMillisecond);

void BM_FrontPvtolEvaluate(benchmark::State& state) {
  const Recording& rec = front_recording();
  const auto problem = ProblemRegistry::global().make(kFrontSpec);
  Eigen::MatrixXd X(static_cast<long>(problem->dimension()), 100), F(problem->objective_count(), 100);
  for (long i = 0; i < 100; ++i) X.col(i) = rec.xs[static_cast<std::size_t>(i)];
  std::vector<double> v(100);
  std::vector<unsigned char> done(100);
  BatchControl c;
  for (auto _ : state)
    problem->evaluate_batch(BatchRequest{.X = X, .f = std::span<double>(F.data(), static_cast<std::size_t>(F.size())), .violation = v,
                                         .done = done, .control = c});
  state.SetLabel("100 of the same points, 1 thread, no context (per evaluation: divide by 100)");
}
BENCHMARK(BM_FrontPvtolEvaluate)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
