#pragma once
// Scheduling a suite's stage: its units (runs or study cells) claimed by whichever thread or
// MPI rank is free (resultstore/run_dir.hpp's locks), whole units in parallel or cohorts of pooled runs.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "resultstore/run_dir.hpp"
#include "suites/cohorts.hpp"
#include "suites/ranks.hpp"

namespace gaintune::suites {

/// A unit of a stage: a run or a study cell, computed by `compute` into its claimed directory.
struct Unit {
  std::filesystem::path dir;  // absolute
  std::uint64_t budget;       // evaluations at most (progress)
  bool poolable;              // a minimize() run: may join a cohort
  std::function<void(RunDirectory&, int threads, Cohort*)> compute;
};

/// The `pending` units (pending_units), each computed by exactly one thread of one rank,
/// whoever is free: claim its directory, recheck, compute. Whole units in parallel when there are at
/// least as many as threads (pooled in cohorts with pool > 1), else one after the other with
/// every thread inside each.
void run_units(const std::vector<const Unit*>& pending, int threads, int pool, const Ranks& ranks);

/// The units not complete yet (each COMPLETE marker's checksums verified once, here), and their
/// evaluation budget in `budget`.
std::vector<const Unit*> pending_units(const std::vector<Unit>& units, std::uint64_t& budget);

}  // namespace gaintune::suites
