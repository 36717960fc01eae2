// A plugin's lane kernel against the same kernel built into the tree (issue 30 item 6;
// docs/performance.md, "A plugin's kernel against the same kernel in the tree").
//
// The quadrotor problem (examples/quadrotor/quadrotor.cpp) is compiled into this executable with
// the tree's flags and registered into a registry of its own ("in tree"); the plugin built out of
// tree by examples/quadrotor's CMake project against the installed package is loaded from
// GAINTUNE_BENCH_PLUGIN into the global registry ("plugin"). Both evaluate the same batch of
// gains — 64 points about the paper's, 10-s case 1 — through Problem::evaluate_costs (SIMD lanes
// and threads as chosen at run time; GAINTUNE_SIMD picks the path), in the same run:
//   GAINTUNE_BENCH_PLUGIN=BUILD/quadrotor/quadrotor.so taskset -c 0 build/release/bench/bench_plugin_kernel
//     --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one command line)
// Without GAINTUNE_BENCH_PLUGIN only the in-tree case runs.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"

extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void);  // the in-tree copy (quadrotor.cpp)

namespace {

using gaintune::Problem;

constexpr std::size_t kPoints = 64;

/// kPoints gains: the reference point lee2010 scaled by factors in [0.7, 1.3], fixed stream.
Eigen::MatrixXd gains(const Problem& p) {
  const auto refs = p.reference_points();
  const std::vector<double>& x0 = refs.at(0).x;
  gaintune::Rng rng(20261224);
  Eigen::MatrixXd X(static_cast<long>(x0.size()), static_cast<long>(kPoints));
  for (std::size_t i = 0; i < kPoints; ++i)
    for (std::size_t k = 0; k < x0.size(); ++k) {
      const double v = x0[k] * rng.uniform(0.7, 1.3);
      X(static_cast<long>(k), static_cast<long>(i)) = std::clamp(v, p.bounds().lower[k], p.bounds().upper[k]);
    }
  return X;
}

void run(benchmark::State& state, const Problem& p) {
  const Eigen::MatrixXd X = gains(p);
  std::vector<double> f(kPoints), v;
  std::vector<unsigned char> done(kPoints);
  double checksum = 0.0;
  for (auto _ : state) {
    p.evaluate_costs(X, f, v, done, gaintune::BatchControl{.threads = 1});
    checksum += f[0];
    benchmark::DoNotOptimize(f.data());
  }
  // The time is per batch of kPoints evaluations; the label is the first cost (both cases agree).
  state.SetLabel("f[0] = " + std::to_string(checksum / static_cast<double>(state.iterations())));
}

std::unique_ptr<Problem> in_tree_problem() {
  static gaintune::ProblemRegistry registry;
  static const bool registered = [] {
    gaintune_plugin_entry()->register_problems(&registry);
    return true;
  }();
  (void)registered;
  return registry.make("quadrotor");
}

void BM_QuadrotorInTree(benchmark::State& state) {
  static const auto p = in_tree_problem();
  run(state, *p);
}
BENCHMARK(BM_QuadrotorInTree)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_QuadrotorPlugin(benchmark::State& state) {
  static const std::unique_ptr<Problem> p = [] {
    const char* path = std::getenv("GAINTUNE_BENCH_PLUGIN");
    if (!path) return std::unique_ptr<Problem>();
    gaintune::load_plugin(path);
    return gaintune::ProblemRegistry::global().make("quadrotor");
  }();
  if (!p) {
    state.SkipWithError("set GAINTUNE_BENCH_PLUGIN to examples/quadrotor's quadrotor.so, built against the installed package");
    return;
  }
  run(state, *p);
}
BENCHMARK(BM_QuadrotorPlugin)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
