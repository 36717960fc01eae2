#pragma once
// Error types shared by every layer. InputError is the one kind of failure a user can fix:
// a bad name, value, file or flag. The CLI turns it into one line on stderr and exit status 2.
#include <stdexcept>
#include <string>
#include <string_view>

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

/// User text for a message: in single quotes, control characters shown as '?', cut to `kMax`
/// characters ("'abc...' (100000 characters)") so a huge argument never floods the terminal.
template <std::size_t kMax = 80>
inline std::string quote_text(std::string_view text) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
  }
  if (text.size() > kMax) return out + "...' (" + std::to_string(text.size()) + " characters)";
  return out + "'";
}

/// A file's path for a message: as quote_text, but whole up to PATH_MAX (4096) characters — a
/// message that names a file names all of it.
inline std::string quote_path(std::string_view path) { return quote_text<4096>(path); }

}  // namespace gaintune
