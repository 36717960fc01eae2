#pragma once
// What gaintune does when an FMU misbehaves (docs/fmu.md, "An FMU that crashes, exits or
// hangs"). An FMU is another tool's binary, run in this process: it can crash, call exit() or
// never return. While an evaluation runs inside one (a Supervised object on that thread):
//   - a crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) prints one line naming the FMU and the
//     FMI function, then the signal takes its course (a non-zero status);
//   - exit() from the FMU prints one line and ends the process with status 2, not the FMU's;
//   - an evaluation past its time limit (fmu's timeout=) prints one line and ends it with 2.
// The unpacked copies are removed on those paths where it is safe (exit, a time limit), at a
// normal exit, and otherwise (a crash, SIGKILL) by the next process that unpacks an FMU.
#include <string>

namespace gaintune::fmu {

class Supervised {
 public:
  /// `fmu` names the file in messages (it must outlive the object); `timeout` in seconds, 0 = none.
  Supervised(const std::string& fmu, double timeout);
  ~Supervised();
  Supervised(const Supervised&) = delete;
  Supervised& operator=(const Supervised&) = delete;
  /// The FMI function this thread is about to call (for the message).
  static void at(const char* function);
};

/// An unpacked copy to remove at exit (and on the paths above); the folder's name holds the pid.
void register_unpacked(const std::string& dir);
void unregister_unpacked(const std::string& dir);
/// Removes the unpacked copies in `tmp` that processes no longer running left (a crash, SIGKILL).
void remove_stale_unpacked(const std::string& tmp);

}  // namespace gaintune::fmu
