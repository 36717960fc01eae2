// The hot loop allocates nothing: a PVTOL cost evaluation is counted with a replacement operator
// new (tests/alloc_counter.cpp). Not built under the sanitizers, which own the allocator.
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"
#include "problems/pvtol/problem.hpp"

using namespace gaintune::pvtol;

TEST_CASE("a cost evaluation allocates nothing on the heap after set-up", "[pvtol][cost][alloc]") {
  PvtolSpec spec;
  spec.tuned = preset_gains("all");
  const PvtolProblem cost(spec);
  const std::vector<double> x = cost.base_point();
  cost.evaluate(x);  // warm-up
  alloc_counter::start();
  const double j = cost.evaluate(x);
  CHECK(alloc_counter::stop() == 0);
  CHECK(j == Approx(2.045).margin(0.005));
  // The logging path allocates (the series), which is where allocation belongs.
  gaintune::TimeSeries series;
  alloc_counter::start();
  simulate(cost.scenario(), LoopSetup{}, series, 100);
  CHECK(alloc_counter::stop() > 0);
}

#include "core/registry.hpp"
#include "problems/pid/problem.hpp"

TEST_CASE("a PID evaluation (simulation and Ms) allocates nothing on the heap", "[pid][alloc]") {
  gaintune::pid::PidSpec spec;  // 1/(s+1)^4, PID, 2000 steps, 400 frequencies
  const gaintune::pid::PidProblem p(spec);
  const std::vector<double> x = p.default_point();
  double c[2];
  p.evaluate_constrained(x, c);  // warm-up
  alloc_counter::start();
  const double f = p.evaluate_constrained(x, c);
  CHECK(alloc_counter::stop() == 0);
  CHECK(f > 0.0);
  CHECK(p.grid().steps() == 2000);
}
