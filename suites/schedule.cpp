#include "suites/schedule.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace gaintune::suites {

void run_units(const std::vector<const Unit*>& pending, int threads, int pool, const Ranks& ranks) {
  auto attempt = [&](const Unit& u, int run_threads, Cohort* cohort) {
    if (is_complete_run(u.dir)) return;
    const auto unit = RunDirectory::try_claim(u.dir, "run directory");
    if (!unit || is_complete_run(u.dir)) return;  // another thread or rank has it, or just finished it
    u.compute(*unit, run_threads, u.poolable ? cohort : nullptr);
  };
  const auto n = static_cast<long>(pending.size());
  if ((n >= threads || ranks.distributed()) && pool > 1) {
    // A cohort of runs per thread, their evaluations pooled into batches (a sequential
    // algorithm's points too): every core busy, the lanes full.
    // No wider than an equal share, or the first cohort takes all runs of a small suite and
    // the other threads stay idle.
    const auto share = static_cast<int>((pending.size() + static_cast<std::size_t>(threads) - 1) /
                                        static_cast<std::size_t>(threads));
    run_in_cohorts(pending.size(), threads, std::min(pool, share),
                   [&](std::size_t i, Cohort& cohort) { attempt(*pending[i], 1, &cohort); });
  } else if (n >= threads || ranks.distributed()) {
    // One thread per unit (the runs' own batches stay serial): every core busy on whole units.
    parallel_for_by_index(n, threads, [&](long i) { attempt(*pending[static_cast<std::size_t>(i)], 1, nullptr); });
  } else {
    for (const auto* u : pending) attempt(*u, threads, nullptr);
  }
}

std::vector<const Unit*> pending_units(const std::vector<Unit>& units, std::uint64_t& budget) {
  std::vector<const Unit*> pending;
  budget = 0;
  for (const auto& u : units)
    if (!is_complete_run(u.dir)) pending.push_back(&u), budget += u.budget;
  return pending;
}

}  // namespace gaintune::suites
