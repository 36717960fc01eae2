// PVTOL inner-loop benchmarks: one RK4 step, one 30-s closed-loop cost evaluation per
// controller, and cost evaluations per second on 1 and 2 threads (docs/performance.md).
// Run single-thread cases pinned: taskset -c 0 build/release/bench/bench_pvtol
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "problems/pvtol/closed_loop.hpp"
#include "problems/pvtol/cost.hpp"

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
  detail::State X = detail::State::Map(initial_state(sc, setup).data()), Xn;
  detail::StageOut out;
  std::size_t k = 0;
  for (auto _ : state) {
    detail::rk4_step<ControllerKind::hob>(model, sc.at(k), sc.mid(k), sc.end(k), sc.dt(), 1, X, Xn, &out);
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
  CostSpec spec;
  spec.tuned = preset_gains("all");
  const PvtolCost cost(spec);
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
