#pragma once
// The one parallel loop of the framework: body(i) for i in [0, n) on OpenMP threads, with
// exceptions that never cross the parallel region. If bodies throw, indices above the lowest
// failing one are skipped (lower ones still run), and the lowest index's exception is rethrown
// after the loop: the exception a serial loop would have met first, whatever the thread count.
#include <omp.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <vector>

namespace gaintune {

/// The most threads any command or binding accepts (the CLI's --threads bound).
inline constexpr int kMaxThreads = 1024;

/// A requested thread count (already within [0, kMaxThreads]) resolved: 0 = all cores, the one
/// place that rule lives. Results never depend on it.
inline int resolve_threads(std::uint64_t requested) {
  return requested > 0 ? static_cast<int>(requested) : omp_get_max_threads();
}

template <class Body>
void parallel_for_by_index(long n, int threads, Body&& body) {
  if (threads <= 1 || n <= 1) {  // no OpenMP region at all: it costs ~1 us even when serial
    for (long i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<long> first_failure{n};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  // Dynamic schedule: evaluation times vary a lot (diverging simulations end early).
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    if (i > first_failure.load(std::memory_order_relaxed)) continue;
    try {
      body(i);
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
      long seen = first_failure.load();
      while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
      }
    }
  }
  if (first_failure.load() < n) std::rethrow_exception(errors[static_cast<std::size_t>(first_failure.load())]);
}

}  // namespace gaintune
