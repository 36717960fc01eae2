#pragma once
// A process-wide request to stop work early (the Python package's Ctrl-C: docs/python.md). Every
// evaluation context checks it after each evaluation or batch and then throws Interrupted, so a
// run stops at its next batch boundary and a suite's runner stops claiming runs; nothing of an
// unfinished run is committed (its directory is left without COMPLETE, as after a kill).
#include <atomic>
#include <stdexcept>

namespace gaintune {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void request_interrupt(bool on = true) { interrupt_flag().store(on); }
inline bool interrupt_requested() { return interrupt_flag().load(std::memory_order_relaxed); }

}  // namespace gaintune
