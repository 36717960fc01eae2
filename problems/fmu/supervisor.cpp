#include "problems/fmu/supervisor.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

namespace gaintune::fmu {
namespace {

/// One thread's evaluation inside an FMU; start_ns == 0 when it is in none.
struct Slot {
  std::atomic<std::int64_t> start_ns{0};
  std::atomic<double> timeout{0.0};
  std::atomic<const char*> fmu{nullptr};
  std::atomic<const char*> function{"fmi2Instantiate"};
};
constexpr int kSlots = 1024;  // the most threads a command accepts (core/parallel.hpp)
Slot g_slots[kSlots];
std::atomic<int> g_used_slots{0};
std::atomic<int> g_active{0};
thread_local int t_slot = -1;
thread_local int t_depth = 0;

int my_slot() {
  if (t_slot < 0) t_slot = g_used_slots.fetch_add(1) % kSlots;
  return t_slot;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count() + 1;
}

std::mutex g_dirs_mutex;
std::set<std::string>& dirs() {
  static auto* d = new std::set<std::string>;  // never destroyed: used from the exit paths
  return *d;
}

void remove_registered() {
  std::set<std::string> copy;
  {
    const std::lock_guard lock(g_dirs_mutex);
    copy = dirs();
  }
  std::error_code ec;
  for (const auto& d : copy) std::filesystem::remove_all(d, ec);
}

/// Async-signal-safe: write(2) only.
void say(const char* text) {
  std::size_t n = std::strlen(text);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, text, n);
    if (w <= 0) return;
    text += w, n -= static_cast<std::size_t>(w);
  }
}

const Slot* active_slot() {
  const int used = std::min(g_used_slots.load(), kSlots);
  for (int i = 0; i < used; ++i)
    if (g_slots[i].start_ns.load() != 0) return &g_slots[i];
  return nullptr;
}

void say_fmu(const Slot& s, const char* what) {
  say("gaintune: error: the FMU '");
  say(s.fmu.load() ? s.fmu.load() : "?");
  say("' ");
  say(what);
  say(" in ");
  say(s.function.load());
}

constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
struct sigaction g_previous[NSIG];

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "crashed (SIGSEGV)";
    case SIGBUS: return "crashed (SIGBUS)";
    case SIGFPE: return "crashed (SIGFPE)";
    case SIGILL: return "crashed (SIGILL)";
    default: return "aborted (SIGABRT)";
  }
}

void on_crash(int sig, siginfo_t*, void*) {
  if (t_slot >= 0 && g_slots[t_slot].start_ns.load() != 0) {
    say_fmu(g_slots[t_slot], signal_name(sig));
    say("; the run is lost (its unpacked copy is removed by the next gaintune that unpacks an FMU)\n");
  }
  // The previous action (the default, or a sanitizer's) takes over: a fault repeats on return.
  ::sigaction(sig, &g_previous[sig], nullptr);
  if (sig == SIGABRT) ::raise(sig);
}

void on_exit() {
  if (g_active.load() == 0) return;
  if (const Slot* s = active_slot()) say_fmu(*s, "called exit()");
  say("; gaintune stops with status 2 (the run is lost)\n");
  remove_registered();
  ::_exit(2);
}

[[noreturn]] void watchdog() {
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::int64_t now = now_ns();
    const int used = std::min(g_used_slots.load(), kSlots);
    for (int i = 0; i < used; ++i) {
      const Slot& s = g_slots[i];
      const std::int64_t start = s.start_ns.load();
      const double limit = s.timeout.load();
      if (start == 0 || limit <= 0.0 || static_cast<double>(now - start) <= limit * 1e9) continue;
      char text[96];
      std::snprintf(text, sizeof text, "did not return within timeout=%g s", limit);
      say_fmu(s, text);
      say("; gaintune stops with status 2 (the run is lost)\n");
      remove_registered();
      ::_exit(2);
    }
  }
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_sigaction = on_crash;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&sa.sa_mask);
    for (int sig : kCrashSignals) ::sigaction(sig, &sa, &g_previous[sig]);
    std::atexit(on_exit);
  });
}

}  // namespace

Supervised::Supervised(const std::string& fmu, double timeout) {
  install_once();
  if (timeout > 0.0) {
    static std::once_flag once;
    std::call_once(once, [] { std::thread(watchdog).detach(); });
  }
  if (t_depth++ > 0) return;
  Slot& s = g_slots[my_slot()];
  s.fmu.store(fmu.c_str());
  s.timeout.store(timeout);
  s.function.store("fmi2Instantiate");
  s.start_ns.store(now_ns());
  g_active.fetch_add(1);
}

Supervised::~Supervised() {
  if (--t_depth > 0) return;
  g_slots[t_slot].start_ns.store(0);
  g_active.fetch_sub(1);
}

void Supervised::at(const char* function) {
  if (t_slot >= 0) g_slots[t_slot].function.store(function, std::memory_order_relaxed);
}

void register_unpacked(const std::string& dir) {
  install_once();
  const std::lock_guard lock(g_dirs_mutex);
  dirs().insert(dir);
}

void unregister_unpacked(const std::string& dir) {
  const std::lock_guard lock(g_dirs_mutex);
  dirs().erase(dir);
}

void remove_stale_unpacked(const std::string& tmp) {
  std::error_code ec;
  const std::string prefix = "gaintune-fmu-";
  for (const auto& e : std::filesystem::directory_iterator(tmp, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() + dash || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running (or not ours to ask)
    std::filesystem::remove_all(e.path(), ec);
  }
}

}  // namespace gaintune::fmu
