// PID benchmark problem: one evaluation of 1/(s+1)^4 with a PID (2000 steps of the sampled
// loop plus the frequency analysis on 400 points), and its two parts (docs/performance.md).
// Run pinned: taskset -c 0 build/release/bench/bench_pid
#include <benchmark/benchmark.h>

#include "problems/pid/problem.hpp"

namespace {

using namespace gaintune::pid;

const PidProblem& problem() {
  static const PidProblem p{PidSpec{}};  // plant=lag, n=4, PID, auto grid: 2000 steps, 400 frequencies
  return p;
}

void BM_PidEvaluation(benchmark::State& state) {
  const PidProblem& p = problem();
  const std::vector<double> x = p.default_point();  // AMIGO
  double c[2];
  for (auto _ : state) benchmark::DoNotOptimize(p.evaluate_constrained(x, c));
  state.SetLabel(std::to_string(p.grid().steps()) + " steps, " + std::to_string(p.frequency().points()) + " frequencies");
}
BENCHMARK(BM_PidEvaluation)->Unit(benchmark::kMicrosecond);

void BM_PidFrequencyAnalysis(benchmark::State& state) {
  const PidProblem& p = problem();
  const Controller c = p.controller(p.default_point());
  for (auto _ : state) benchmark::DoNotOptimize(p.frequency().analyse(c).ms);
}
BENCHMARK(BM_PidFrequencyAnalysis)->Unit(benchmark::kMicrosecond);

void BM_PidLoadSimulation(benchmark::State& state) {
  const PidProblem& p = problem();
  const Controller c = p.controller(p.default_point());
  for (auto _ : state) benchmark::DoNotOptimize(p.loop().load(c).error.iae);
}
BENCHMARK(BM_PidLoadSimulation)->Unit(benchmark::kMicrosecond);

// Both responses one after the other, and in one time loop (SampledLoop::setpoint_and_load).
void BM_PidTwoResponses(benchmark::State& state) {
  const PidProblem& p = problem();
  const Controller c = p.controller(p.default_point());
  for (auto _ : state) {
    if (state.range(0) == 0) {
      benchmark::DoNotOptimize(p.loop().setpoint(c).error.iae);
      benchmark::DoNotOptimize(p.loop().load(c).error.iae);
    } else {
      benchmark::DoNotOptimize(p.loop().setpoint_and_load(c, nullptr, nullptr).first.error.iae);
    }
  }
}
BENCHMARK(BM_PidTwoResponses)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
