#include "core/interrupt.hpp"

#include <atomic>

namespace gaintune {

namespace {
std::atomic<bool> g_interrupt{false};
}

void request_interrupt(bool on) { g_interrupt.store(on); }
bool interrupt_requested() { return g_interrupt.load(std::memory_order_relaxed); }

}  // namespace gaintune
