// bench_bbob: one evaluation of each BBOB function at D = 10 and 40 (docs/performance.md,
// "BBOB"), and of each bbob-biobj function's pair. COCO's own C code is timed by hand from a
// fetched snapshot (never built here): docs/performance.md gives the commands and figures.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "problems/benchmarks/bbob.hpp"
#include "problems/benchmarks/bbob_biobj.hpp"

namespace {

std::vector<std::vector<double>> points(std::size_t d, std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<std::vector<double>> xs(n, std::vector<double>(d));
  for (auto& x : xs)
    for (double& v : x) v = u(rng);
  return xs;
}

void BM_Bbob(benchmark::State& state) {
  const int f = static_cast<int>(state.range(0));
  const auto d = static_cast<std::size_t>(state.range(1));
  const gaintune::bbob::BbobFunction fn(f, d, 1);
  const auto xs = points(d, 64);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fn.evaluate(xs[i++ % xs.size()]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Bbob)->ArgsProduct({benchmark::CreateDenseRange(1, 24, 1), {10, 40}});

void BM_Biobj(benchmark::State& state) {
  const int f = static_cast<int>(state.range(0));
  const auto d = static_cast<std::size_t>(state.range(1));
  const gaintune::bbob::BiobjFunction fn(f, d, 1);
  const auto xs = points(d, 64);
  double y[2];
  std::size_t i = 0;
  for (auto _ : state) {
    fn.evaluate_point(xs[i++ % xs.size()], gaintune::PointRequest{.f = std::span<double>(y, 2)});
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_Biobj)->ArgsProduct({{1, 10, 28, 55}, {10, 40}});

}  // namespace

BENCHMARK_MAIN();
