#pragma once
// Lockstep batch evaluation for closed-loop problems: a problem writes its simulation once as a
// template on the number type T (double or Lanes<W>, lanes.hpp) and a lane kernel around it; the
// layer runs the batch in groups of W lanes, one group per OpenMP thread, every lane taking the
// next waiting candidate as soon as its own run ends (a diverged loop stops early and its lane
// is refilled, so lanes do not idle while their group finishes). The instruction set is chosen
// at run time (SimdPath): the code of a group is compiled once per path with GCC's target
// attribute, so the default build stays portable (SSE2) and AVX2 / AVX-512 are used where the
// CPU has them. Every lane computes the bits of the one-at-a-time (scalar) simulation, so a
// candidate's result depends neither on the path, nor on its lane, group or thread.
//
// The scalar path is the same kernel at width 1 (number type double, LaneNumber<1>): a problem's
// one-at-a-time simulation and its lanes run one time loop.
// A lane kernel K has `static constexpr int width` and
//   bool start(int lane, std::size_t i)  candidate i into a free lane; false if it needed no
//                                        simulation (its result is written already)
//   LaneBits step(LaneBits busy)         one time step of the busy lanes; returns those whose run
//                                        ended (diverged or reached the horizon)
//   void finish(int lane)                writes the result of the run that ended in `lane`
// Kernels do not throw (their inputs are checked before the batch).
#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "../../core/problem.hpp"
#include "lanes.hpp"
#include "simd.hpp"

namespace gaintune::closed_loop {

/// Whether all busy lanes are at one time index (a group that started together and has not
/// been refilled: one load of the signals for all), and that index (0 for no busy lane).
/// `k[l]` is lane l's index. (No early exit: the loop stays branch-free for the compiler.)
struct CommonIndex {
  bool aligned;
  std::size_t k;
};
template <std::size_t W>
inline CommonIndex common_index(const std::array<std::size_t, W>& k, LaneBits busy) {
  bool aligned = true;
  std::size_t k0 = 0;
  for (std::size_t l = 0, first = 1; l < W; ++l) {
    if (!(busy >> l & 1u)) continue;
    if (first) k0 = k[l], first = 0;
    aligned = aligned && k[l] == k0;
  }
  return {aligned, k0};
}

/// The candidates of one batch, handed out in index order to whichever lane frees first; none
/// once the batch's deadline has passed (a run already started always completes).
class LaneQueue {
 public:
  LaneQueue(std::size_t n, const BatchControl& control) : n_(n), control_(control) {}
  std::optional<std::size_t> next() {
    if (control_.expired()) return std::nullopt;
    const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= n_) return std::nullopt;
    return i;
  }

 private:
  std::atomic<std::size_t> next_{0};
  std::size_t n_;
  const BatchControl& control_;
};

/// One group: fill every lane, step, refill each lane whose run ended, until the queue is empty
/// and every lane is done.
template <class Kernel>
inline void run_lane_group(Kernel& kernel, LaneQueue& queue) {
  LaneBits busy = 0;
  auto fill = [&](int lane) {
    while (const auto i = queue.next()) {
      if (kernel.start(lane, *i)) {
        busy |= 1u << lane;
        return;
      }
    }
  };
  for (int lane = 0; lane < Kernel::width; ++lane) fill(lane);
  while (busy) {
    const LaneBits ended = kernel.step(busy) & busy;
    if (!ended) continue;
    for (int lane = 0; lane < Kernel::width; ++lane) {
      if (!(ended >> lane & 1u)) continue;
      kernel.finish(lane);
      busy &= ~(1u << lane);
      fill(lane);
    }
  }
}

// The group loop compiled for each instruction set: flatten inlines the kernel (and the lane
// arithmetic) into these functions, so it is generated with their target's vector registers.
template <class Kernel>
[[gnu::flatten]] void run_lane_group_sse2(Kernel& kernel, LaneQueue& queue) { run_lane_group(kernel, queue); }
template <class Kernel>
[[gnu::target("avx2"), gnu::flatten]] void run_lane_group_avx2(Kernel& kernel, LaneQueue& queue) { run_lane_group(kernel, queue); }
template <class Kernel>
[[gnu::target("avx512f"), gnu::flatten]] void run_lane_group_avx512(Kernel& kernel, LaneQueue& queue) { run_lane_group(kernel, queue); }

namespace detail {
template <int W, class Factory, class Run>
void run_groups(std::size_t n, const BatchControl& control, const Factory& factory, Run run) {
  LaneQueue queue(n, control);
  std::exception_ptr error;
  std::mutex error_mutex;
  auto group = [&] {
    try {
      auto kernel = factory.template operator()<W>();
      run(kernel, queue);
    } catch (...) {
      const std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  // One group per thread, no more threads than candidates; no OpenMP region for one.
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(control.threads, 1)), n));
  if (threads <= 1) {
    group();
  } else {
#pragma omp parallel num_threads(threads)
    group();
  }
  if (error) std::rethrow_exception(error);
}
}  // namespace detail

/// Runs candidates 0..n-1 through lane kernels of `path` (scalar: width 1, one candidate at a
/// time per thread), one group per thread (control.threads). `factory` is a lambda
/// `[&]<int W>() { return Kernel<W>(...); }` building one thread's kernel, which writes its
/// results (slot i for candidate i, with its done flag).
template <class Factory>
void lockstep_batch(SimdPath path, std::size_t n, const BatchControl& control, const Factory& factory) {
  if (n == 0) return;
  switch (path) {
    case SimdPath::scalar:
      detail::run_groups<1>(n, control, factory, [](auto& kernel, LaneQueue& q) { run_lane_group_sse2(kernel, q); });
      return;
    case SimdPath::sse2:
      detail::run_groups<2>(n, control, factory, [](auto& kernel, LaneQueue& q) { run_lane_group_sse2(kernel, q); });
      return;
    case SimdPath::avx2:
      detail::run_groups<4>(n, control, factory, [](auto& kernel, LaneQueue& q) { run_lane_group_avx2(kernel, q); });
      return;
    case SimdPath::avx512:
      detail::run_groups<8>(n, control, factory, [](auto& kernel, LaneQueue& q) { run_lane_group_avx512(kernel, q); });
      return;
  }
  throw std::logic_error("lockstep_batch: an unknown SIMD path");
}

}  // namespace gaintune::closed_loop
