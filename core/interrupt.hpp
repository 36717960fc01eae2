#pragma once
// A process-wide request to stop work early (the Python package's Ctrl-C: docs/python.md). Every
// evaluation context checks it after each evaluation or batch and then throws Interrupted, so a
// run stops at its next batch boundary and a suite's runner stops claiming runs; nothing of an
// unfinished run is committed (its directory is left without COMPLETE, as after a kill).
#include <stdexcept>

namespace gaintune {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// Defined in core/interrupt.cpp, not inline: a module built with hidden symbols (the Python
// package) would otherwise get a flag of its own.
void request_interrupt(bool on = true);
bool interrupt_requested();

}  // namespace gaintune
