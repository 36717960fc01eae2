#pragma once
// Error types shared by every layer. InputError is the one kind of failure a user can fix:
// a bad name, value, file or flag. The CLI turns it into one line on stderr and exit status 2.
#include <stdexcept>
#include <string>

namespace gaintune {

/// Bad user input (option value, config key, gain vector, file). `what()` is one line that
/// names the offending item and the allowed values.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

/// Exit status for bad input, shared by all commands.
inline constexpr int kExitBadInput = 2;

/// Joins names for "allowed: a, b, c" messages.
std::string join(const auto& items, const std::string& sep = ", ") {
  std::string out;
  bool first = true;
  for (const auto& item : items) {
    if (!first) out += sep;
    out += item;
    first = false;
  }
  return out;
}

}  // namespace gaintune
