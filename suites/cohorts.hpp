#pragma once
// The cohort pool of the suite runner (core/pooled_evaluation.hpp; docs/experiments.md,
// "Parallelism"). Why std::thread and not the project's parallel loop (core/parallel.hpp): a
// cohort's members must all be alive at once — each blocks in its gate until the cohort's round
// is evaluated, and the round waits for every member — while an OpenMP loop guarantees no
// number of iterations in flight at once (a team may run them one after another on fewer
// threads), which would deadlock the gate. The members are threads that block, not work items.
#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "core/pooled_evaluation.hpp"
#include "core/problem.hpp"

namespace gaintune::suites {

/// One thread's worth of runs under pooled evaluation (core/pooled_evaluation.hpp): up to
/// `width` runs at once, each in a thread of its own, sharing one gate per problem spec and one
/// compute mutex, so that the cohort computes on one core at a time.
/// At the end of a suite a cohort whose runs are done leaves its core idle: the others' rounds
/// then use it too (`idle`: the number of such cohorts).
class Cohort {
 public:
  explicit Cohort(const std::atomic<int>& idle) : idle_(idle) {}
  /// The run's problem with its evaluations going through the cohort's gate for its spec.
  std::unique_ptr<Problem> pooled(const Problem& own);

 private:
  const std::atomic<int>& idle_;
  std::mutex mutex_, compute_;
  std::map<std::string, std::unique_ptr<EvaluationGate>> gates_;
};

/// run_one(i, cohort) for i in [0, n): `cohorts` cohorts of `width` threads each take the next
/// index until none is left. After a failure no new index starts; the lowest failing index's
/// exception is rethrown once all threads are done.
void run_in_cohorts(std::size_t n, int cohorts, int width, const std::function<void(std::size_t, Cohort&)>& run_one);

}  // namespace gaintune::suites
