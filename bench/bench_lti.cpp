// The linear-loop problem (docs/lti.md, docs/performance.md): one evaluation of a 4th-order PI
// loop — 1/(s+1)^4, dt = 0.01 over 40 s (a 4001-sample set-point step and a 4001-sample load
// step), the margins, Ms, Mt, |CS| on the refined 400-point curve and the closed-loop poles — as
// python-control's reference figure measures it (step_response on 4001 points + margin + |S| on
// 2000 frequencies: 30.8 ms). Also the cost alone (the load step and the stability check), and
// batches of 64 stable gains in SIMD lanes against the scalar path (one thread; the same bits,
// tests/test_lti.cpp), for the lti loop and the PID problem's.
//   taskset -c 0 build/release/bench/bench_lti --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "problems/closed_loop/simd.hpp"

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

/// 64 gains about g0 (x 0.8 .. 1.2), all stable loops.
Eigen::MatrixXd batch_about(const std::vector<double>& g0) {
  Eigen::MatrixXd X(static_cast<long>(g0.size()), 64);
  for (long j = 0; j < 64; ++j)
    for (long i = 0; i < X.rows(); ++i) X(i, j) = g0[static_cast<std::size_t>(i)] * (0.8 + 0.4 * static_cast<double>((j * 7 + i * 3) % 64) / 63.0);
  return X;
}

/// range(0): the SIMD path (0 scalar .. 3 avx512); range(1): 1 = every metric, 0 = the cost.
void run_batch(benchmark::State& state, const gaintune::Problem& p, const Eigen::MatrixXd& X) {
  const auto path = gaintune::closed_loop::kAllSimdPaths[state.range(0)];
  if (!gaintune::closed_loop::simd_available(path)) return state.SkipWithError("path not available");
  gaintune::closed_loop::set_simd_path(path);
  const auto n = static_cast<std::size_t>(X.cols());
  std::vector<double> f(n), m(state.range(1) ? n * p.metric_count() : 0);
  std::vector<unsigned char> done(n);
  for (auto _ : state) {
    p.evaluate_batch(gaintune::BatchRequest{.X = X, .f = f, .metrics = m, .done = done});
    benchmark::DoNotOptimize(f.data());
  }
  gaintune::closed_loop::set_simd_path(std::nullopt);
  state.SetLabel(std::string(gaintune::closed_loop::to_string(path)) + (state.range(1) ? ", every metric" : ", cost"));
}
void BM_LtiBatch(benchmark::State& state) { run_batch(state, problem(), batch_about(kGains)); }
BENCHMARK(BM_LtiBatch)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_PidBatch(benchmark::State& state) {
  static const auto p = gaintune::ProblemRegistry::global().make("pid:plant=lag,n=4,controller=pid");
  run_batch(state, *p, batch_about(p->reference_points().front().x));  // about AMIGO
}
BENCHMARK(BM_PidBatch)->ArgsProduct({{0, 1, 2, 3}, {0}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
