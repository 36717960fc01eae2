// The linear-loop problem (docs/lti.md, docs/performance.md): one evaluation of a 4th-order PI
// loop — 1/(s+1)^4, dt = 0.01 over 40 s (a 4001-sample set-point step and a 4001-sample load
// step), the margins, Ms, Mt, |CS| on the refined 400-point curve and the closed-loop poles — as
// python-control's reference figure measures it (step_response on 4001 points + margin + |S| on
// 2000 frequencies: 30.8 ms). Also the cost alone (the load step and the stability check).
//   taskset -c 0 build/release/bench/bench_lti --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "core/registry.hpp"

namespace {

const gaintune::Problem& problem() {
  static const auto p = gaintune::ProblemRegistry::global().make("lti:num=1,den=1+4+6+4+1,controller=pi,dt=0.01,horizon=40");
  return *p;
}

const std::vector<double> kGains{0.8, 0.35};

void BM_LtiEveryMetric(benchmark::State& state) {
  const gaintune::Problem& p = problem();
  std::vector<double> f(1), m(p.metric_count());
  for (auto _ : state) {
    p.evaluate_point(kGains, gaintune::PointRequest{.f = f, .metrics = m});
    benchmark::DoNotOptimize(m.data());
  }
  state.SetLabel("ms = " + std::to_string(m[1]) + ", pm = " + std::to_string(m[5]));
}
BENCHMARK(BM_LtiEveryMetric)->Unit(benchmark::kMicrosecond);

void BM_LtiCost(benchmark::State& state) {
  const gaintune::Problem& p = problem();
  for (auto _ : state) benchmark::DoNotOptimize(p.evaluate(kGains));
}
BENCHMARK(BM_LtiCost)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
