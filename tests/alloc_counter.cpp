#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

// The replacement operator new/delete of this test executable: malloc/free underneath, and a
// per-thread count while counting is on. A translation unit of its own, so that no inlined
// standard-library allocation is compiled against these definitions.
namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
}  // namespace

namespace alloc_counter {
void start() {
  allocations = 0;
  counting = true;
}
long stop() {
  counting = false;
  return allocations;
}
}  // namespace alloc_counter

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
