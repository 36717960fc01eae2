// FMUs as problems (docs/fmu.md, docs/performance.md): the evaluation overhead of `fmu:` over
// calling the same FMU directly (the same library, instance and fmi2 calls: reset, setup,
// initialisation, then per step the outputs read and fmi2DoStep — or, for model exchange, the
// same RK4 over fmi2SetTime / fmi2SetContinuousStates / fmi2GetDerivatives), and a batch of 64
// on 1 and 2 threads. The test FMUs come from the build (GAINTUNE_FMUS, default build/release/fmus).
//   taskset -c 0 build/release/bench/bench_fmu --benchmark_filter=Single --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   build/release/bench/bench_fmu --benchmark_filter=Batch --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "problems/fmu/fmu.hpp"

namespace {

std::string fmu_path(const std::string& name) {
  const char* dir = std::getenv("GAINTUNE_FMUS");
  return std::string(dir ? dir : "build/release/fmus") + "/" + name + ".fmu";
}

// The oscillator over its DefaultExperiment (10 s at 10 ms: 1000 steps), cost final_x, omega and
// zeta tuned.
std::string spec(const std::string& interface) {
  return "fmu:path=" + fmu_path("oscillator") + ",interface=" + interface + ",cost=final_x,tune=omega+zeta";
}

/// The direct loop: what any program calling the FMU for the same run does.
double direct(const gaintune::fmu::Library& L, gaintune::fmu::Instance& inst, const std::vector<double>& x, bool cs) {
  namespace fmi2 = gaintune::fmu::fmi2;
  const fmi2::Component c = inst.component();
  const fmi2::ValueReference tuned[2] = {2, 3}, out = 0;
  L.reset(c);
  L.setup_experiment(c, fmi2::False, 0.0, 0.0, fmi2::True, 10.0);
  L.set_real(c, tuned, 2, x.data());
  L.enter_initialization_mode(c);
  L.exit_initialization_mode(c);
  // The state count at run time, as a program reading it from the model description holds it (a
  // compile-time 2 lets GCC pair the stages' loads into 16-byte ones right after the FMU's 8-byte
  // stores: a store-forwarding stall per stage that is the baseline's, not the FMU's).
  const std::size_t n = x.size();  // 2: the oscillator's two states
  std::vector<double> sv(n), k1v(n), k2v(n), k3v(n), k4v(n), tmpv(n);
  double *s = sv.data(), *k1 = k1v.data(), *k2 = k2v.data(), *k3 = k3v.data(), *k4 = k4v.data(), *tmp = tmpv.data();
  double y = 0.0;
  fmi2::EventInfo ev{};
  if (!cs) {
    ev.new_discrete_states_needed = fmi2::True;
    while (ev.new_discrete_states_needed) L.new_discrete_states(c, &ev);
    L.enter_continuous_time_mode(c);
    L.get_continuous_states(c, s, n);
  }
  // The function pointers as locals, as a C program holds them.
  const auto set_time = L.set_time;
  const auto set_states = L.set_continuous_states;
  const auto get_der = L.get_derivatives;
  const auto get_real = L.get_real;
  const auto do_step = L.do_step;
  const auto completed = L.completed_integrator_step;
  const double h = 0.01;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * h;
    get_real(c, &out, 1, &y);
    if (k == 1000) break;
    if (cs) {
      do_step(c, t, h, fmi2::True);
      continue;
    }
    set_time(c, t), set_states(c, s, n), get_der(c, k1, n);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
    set_time(c, t + 0.5 * h), set_states(c, tmp, n), get_der(c, k2, n);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
    set_time(c, t + 0.5 * h), set_states(c, tmp, n), get_der(c, k3, n);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = s[i] + h * k3[i];
    set_time(c, t + h), set_states(c, tmp, n), get_der(c, k4, n);
    for (std::size_t i = 0; i < n; ++i) s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    set_time(c, t + h);
    set_states(c, s, n);
    fmi2::Boolean enter = 0, term = 0;
    completed(c, fmi2::True, &enter, &term);
  }
  return y;
}

void BM_FmuSingleDirect(benchmark::State& state) {
  const bool cs = state.range(0) == 0;
  const gaintune::fmu::Archive archive(fmu_path("oscillator"), "bench");
  const gaintune::fmu::Library lib(archive, cs ? gaintune::fmu::fmi2::CoSimulation : gaintune::fmu::fmi2::ModelExchange, "bench");
  gaintune::fmu::Instance inst(lib, archive, "bench");
  const std::vector<double> x{2.0, 0.3};
  for (auto _ : state) benchmark::DoNotOptimize(direct(lib, inst, x, cs));
  state.SetLabel(cs ? "co-simulation, direct calls" : "model exchange, direct calls");
}
BENCHMARK(BM_FmuSingleDirect)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_FmuSingleProblem(benchmark::State& state) {
  const bool cs = state.range(0) == 0;
  const auto p = gaintune::ProblemRegistry::global().make(spec(cs ? "cs" : "me"));
  const std::vector<double> x{2.0, 0.3};
  for (auto _ : state) benchmark::DoNotOptimize(p->evaluate(x));
  state.SetLabel(cs ? "co-simulation, fmu: evaluate" : "model exchange, fmu: evaluate");
}
BENCHMARK(BM_FmuSingleProblem)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// range(0): threads. 64 points, co-simulation.
void BM_FmuBatch(benchmark::State& state) {
  const auto p = gaintune::ProblemRegistry::global().make(spec("cs"));
  Eigen::MatrixXd X(2, 64);
  for (long j = 0; j < 64; ++j) X(0, j) = 1.0 + 0.05 * static_cast<double>(j), X(1, j) = 0.1 + 0.01 * static_cast<double>(j % 20);
  std::vector<double> f(64);
  std::vector<unsigned char> done(64);
  for (auto _ : state)
    p->evaluate_batch(gaintune::BatchRequest{.X = X, .f = f, .done = done, .control = gaintune::BatchControl{.threads = static_cast<int>(state.range(0))}});
  state.SetLabel(std::to_string(state.range(0)) + " thread(s)");
}
BENCHMARK(BM_FmuBatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
