// How the CLI reports bad input (cli/cli.hpp): one line, exit status 2, one rank under MPI.
#include <chrono>
#include <cstdlib>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli.hpp"
#include "core/error.hpp"

namespace gaintune::cli {

/// CLI11's message on one line, cut to a readable length (an argument can be 100 KB).
std::string one_line(std::string msg, std::size_t max) {
  for (auto& ch : msg)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (msg.size() > max) msg = msg.substr(0, max) + "... (" + std::to_string(msg.size()) + " characters)";
  return msg;
}

/// The first word that is neither an option nor the value of a global option: the command the
/// user meant ("" if there is none).
std::string command_word(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--plugin" || a == "--plugin-dir") {
      ++i;
      continue;
    }
    if (!a.starts_with("-")) return a;
  }
  return "";
}

/// True in an MPI rank other than 0 (mpirun's environment): every rank validates the same
/// input, and rank 0 says what is wrong, so an error is one line, not one per rank.
static bool silent_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* v = std::getenv(var); v && *v && std::string(v) != "0") return true;
  return false;
}

/// Prints an input error's line and returns the bad-input status. Rank 0 (or a process outside
/// MPI) prints at once. Another rank prints only if it is still alive 3 s later: when rank 0
/// failed too (the same input), mpirun has ended the job by then, so the user reads one line;
/// when only this rank failed (a file another machine lacks), its line is the only one.
int bad_input(std::ostream& err, const std::string& line) {
  if (silent_rank()) {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    err << "gaintune: error: rank " << (rank ? rank : "?") << ": " << line.substr(std::string("gaintune: error: ").size());
  } else {
    err << line;
  }
  err.flush();
  return kExitBadInput;
}

namespace {
std::string& command_line_storage() {
  static std::string s;
  return s;
}
}  // namespace

void set_current_command_line(const std::vector<std::string>& args) {
  command_line_storage() = "gaintune";
  for (const auto& a : args) command_line_storage() += " " + a;
}

const std::string& current_command_line() { return command_line_storage(); }

}  // namespace gaintune::cli
