// PVTOL inner-loop benchmarks: one RK4 step, one 30-s closed-loop cost evaluation per
// controller, and cost evaluations per second on 1 and 2 threads (docs/performance.md).
// Run single-thread cases pinned: taskset -c 0 build/release/bench/bench_pvtol
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "problems/pvtol/closed_loop.hpp"
#include "core/rng.hpp"
#include "problems/pvtol/problem.hpp"

namespace {

using namespace gaintune::pvtol;

const Scenario& scenario() {
  static const Scenario sc([] {
    ScenarioSpec spec;
    spec.trajectory.kind = TrajectoryKind::spiral_eight;
    return spec;
  }());
  return sc;
}

void BM_Rk4Step(benchmark::State& state) {
  const Scenario& sc = scenario();
  LoopSetup setup;
  const auto model = detail::make_model(setup);
  const auto x0 = initial_state(sc, setup);
  detail::State X, Xn;
  std::copy(x0.begin(), x0.end(), X.begin());
  double sn, cs;
  ::sincos(X[kTH], &sn, &cs);
  detail::StageOut out;
  std::size_t k = 0;
  for (auto _ : state) {
    detail::rk4_step<ControllerKind::hob>(model, sc.at(k), sc.mid(k), sc.end(k), sc.dt(), false, sn, cs, 1u, X, Xn, &out);
    benchmark::DoNotOptimize(Xn);
    benchmark::ClobberMemory();
    k = (k + 1) % 1000;
  }
}
BENCHMARK(BM_Rk4Step);

void BM_ClosedLoop(benchmark::State& state) {
  const Scenario& sc = scenario();
  LoopSetup setup;
  setup.controller = static_cast<ControllerKind>(state.range(0));
  state.SetLabel(std::string(to_string(setup.controller)));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sc, setup).cost);
}
BENCHMARK(BM_ClosedLoop)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Throughput of the cost object on a batch of 32 distinct gain vectors, parallelised with a
// plain dynamic OpenMP loop; items/s = evaluations per second.
void BM_CostThroughput(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  PvtolSpec spec;
  spec.tuned = preset_gains("all");
  const PvtolProblem cost(spec);
  std::vector<std::vector<double>> xs;
  for (int i = 0; i < 32; ++i) {
    auto x = cost.base_point();
    x[8] += 0.05 * i;  // b1
    xs.push_back(x);
  }
  std::vector<double> f(xs.size());
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::size_t i = 0; i < xs.size(); ++i) f[i] = cost.evaluate(xs[i]);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(xs.size()));
}
BENCHMARK(BM_CostThroughput)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---- lockstep batches (simulate_batch, PvtolProblem::evaluate_batch) ------------------------------
// Arg = SimdPath (0 scalar, 1 sse2, 2 avx2, 3 avx512); items/s = evaluations per second, so the
// per-evaluation time is 1 / items_per_second. Single-thread cases: run pinned (taskset -c 0).
using gaintune::closed_loop::SimdPath;

std::vector<Gains> table1_gains(std::size_t n) { return std::vector<Gains>(n); }

// 200 gain vectors uniform in the tuning box of every gain (gains = all): many diverge early.
std::vector<Gains> random_gains(std::size_t n) {
  gaintune::Rng rng(gaintune::derive_seed(2026, 0, 0));
  std::vector<Gains> gains(n);
  for (auto& g : gains)
    for (const auto& info : gain_catalogue()) g.*gain_member(info.name) = rng.uniform(info.lower, info.upper);
  return gains;
}

void batch_case(benchmark::State& state, const std::vector<Gains>& gains, int threads) {
  const auto path = static_cast<SimdPath>(state.range(0));
  if (!gaintune::closed_loop::simd_available(path)) return state.SkipWithError("path not available on this CPU");
  state.SetLabel(std::string(gaintune::closed_loop::to_string(path)));
  LoopSetup setup;
  std::vector<Metrics> out(gains.size());
  std::vector<unsigned char> done(gains.size());
  for (auto _ : state) {
    simulate_batch(scenario(), setup, gains, out, done, gaintune::BatchControl{threads, std::nullopt}, path);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(gains.size()));
}
void BM_BatchTable1(benchmark::State& state) {
  static const auto gains = table1_gains(48);
  batch_case(state, gains, 1);
}
void BM_BatchRandom(benchmark::State& state) {
  static const auto gains = random_gains(200);
  batch_case(state, gains, 1);
}
BENCHMARK(BM_BatchTable1)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchRandom)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

// PvtolProblem::evaluate_batch (the path every optimizer uses) on the 200 random gain vectors,
// Arg = threads, on the widest path (GAINTUNE_SIMD or the CPU's); run unpinned.
void BM_EvaluateBatch(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  PvtolSpec spec;
  spec.tuned = preset_gains("all");
  const PvtolProblem cost(spec);
  static const auto gains = random_gains(200);
  Eigen::MatrixXd X(static_cast<long>(cost.dimension()), static_cast<long>(gains.size()));
  for (std::size_t j = 0; j < gains.size(); ++j)
    for (std::size_t i = 0; i < spec.tuned.size(); ++i)
      X(static_cast<long>(i), static_cast<long>(j)) = gains[j].*gain_member(spec.tuned[i]);
  std::vector<double> f(gains.size());
  std::vector<unsigned char> done(gains.size());
  state.SetLabel(std::string(gaintune::closed_loop::to_string(gaintune::closed_loop::simd_path())));
  for (auto _ : state) {
    cost.evaluate_costs(X, f, {}, done, gaintune::BatchControl{threads, std::nullopt});
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(gains.size()));
}
BENCHMARK(BM_EvaluateBatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Same-run baselines for the two libm replacements in the hot loop (4 stages x 2 axes per step).
std::vector<double> cbrt_inputs() {
  std::vector<double> v(1024);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1e-3 * (static_cast<double>(i) - 512.0) + 1e-9;
  return v;
}
template <class F>
void elementwise(benchmark::State& state, F f) {
  const auto v = cbrt_inputs();
  for (auto _ : state)
    for (double x : v) benchmark::DoNotOptimize(f(x));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(v.size()));
}
void BM_CbrtLibm(benchmark::State& s) { elementwise(s, [](double x) { return std::cbrt(x); }); }
void BM_CbrtFast(benchmark::State& s) { elementwise(s, [](double x) { return gaintune::cbrt_fast(x); }); }
void BM_Atan2(benchmark::State& s) { elementwise(s, [](double x) { return std::atan2(-x, 1.0 + x * x); }); }
void BM_AtanRatio(benchmark::State& s) { elementwise(s, [](double x) { return std::atan(-x / (1.0 + x * x)); }); }
BENCHMARK(BM_CbrtLibm);
BENCHMARK(BM_CbrtFast);
BENCHMARK(BM_Atan2);
BENCHMARK(BM_AtanRatio);

}  // namespace

BENCHMARK_MAIN();
