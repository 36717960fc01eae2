#pragma once
// Counts the heap allocations (global operator new) of the calling thread between start() and
// stop(). Linked into the test executables that check "no allocation in the hot loop".
namespace alloc_counter {
void start();
long stop();  // allocations since start()
}  // namespace alloc_counter
