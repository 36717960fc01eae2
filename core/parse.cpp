#include "core/parse.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace gaintune {

double parse_double(std::string_view text, const std::string& what) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw InputError(what + ": '" + std::string(text) + "' is not a finite number");
  }
  return value;
}

std::uint64_t parse_uint(std::string_view text, const std::string& what) {
  std::uint64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    throw InputError(what + ": '" + std::string(text) + "' is not a non-negative integer");
  }
  return value;
}

bool parse_bool(std::string_view text, const std::string& what) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw InputError(what + ": '" + std::string(text) +
                   "' is not a boolean (allowed: true, false, 1, 0, yes, no, on, off)");
}

KeyValue parse_key_value(std::string_view text, const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || text.find('=', eq + 1) != std::string_view::npos) {
    throw InputError(what + ": '" + std::string(text) + "' is not of the form key=value");
  }
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

std::vector<KeyValue> parse_key_value_list(std::string_view text, const std::string& what) {
  std::vector<KeyValue> out;
  if (text.empty()) return out;
  for (const auto& item : split(text, ',')) out.push_back(parse_key_value(item, what));
  return out;
}

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto pos = text.find(sep, start);
    out.emplace_back(text.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return out;
}

std::string format_exact(double value) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round-trip form
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

}  // namespace gaintune
