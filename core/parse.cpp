#include "core/parse.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/error.hpp"

namespace gaintune {

namespace {

/// from_chars for double; nullopt unless the whole text is a number (a leading '+' allowed).
std::optional<double> to_double(std::string_view text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // Overflow is a number too large to hold; underflow (1e-400) is below the smallest
    // subnormal: both are outside every range we allow, and must not become 0 or inf silently.
    return std::nullopt;
  }
  return value;
}

}  // namespace

double parse_double(std::string_view text, const std::string& what) {
  const auto v = to_double(text);
  if (!v || !std::isfinite(*v)) throw InputError(what + ": " + quote_text(text) + " is not a finite number");
  return *v;
}

double parse_double_in(std::string_view text, const std::string& what, double lo, double hi) {
  const std::string range = "[" + format_exact(lo) + ", " + format_exact(hi) + "]";
  const auto v = to_double(text);
  if (!v || std::isnan(*v) || (std::isinf(*v) && !(std::isinf(hi) && *v > 0)))
    throw InputError(what + ": " + quote_text(text) + " is not a number in " + range);
  if (!(*v >= lo && *v <= hi)) throw InputError(what + ": " + format_exact(*v) + " outside " + range);
  return *v;
}

std::uint64_t parse_uint(std::string_view text, const std::string& what) {
  return parse_uint_in(text, what, 0, std::numeric_limits<std::uint64_t>::max());
}

std::uint64_t parse_uint_in(std::string_view text, const std::string& what, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  std::uint64_t value = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range && ptr == end)
    throw InputError(what + ": " + quote_text(text) + " outside " + range);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw InputError(what + ": " + quote_text(text) + " is not an integer in " + range);
  if (value < lo || value > hi) throw InputError(what + ": " + std::to_string(value) + " outside " + range);
  return value;
}

void check_unique_keys(const std::vector<KeyValue>& kvs, const std::string& what) {
  for (std::size_t i = 0; i < kvs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (kvs[i].key == kvs[j].key)
        throw InputError(what + ": " + quote_text(kvs[i].key) + " given twice (" + quote_text(kvs[j].value) + " and " +
                         quote_text(kvs[i].value) + "); give each key once");
}

bool parse_bool(std::string_view text, const std::string& what) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw InputError(what + ": " + quote_text(text) +
                   " is not a boolean (allowed: true, false, 1, 0, yes, no, on, off)");
}

KeyValue parse_key_value(std::string_view text, const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || text.find('=', eq + 1) != std::string_view::npos) {
    const bool relation = text.find("<=") != std::string_view::npos || text.find(">=") != std::string_view::npos;
    throw InputError(what + ": " + quote_text(text) + " is not of the form key=value" +
                     (relation ? " (a requirement is written METRIC<BOUND or METRIC>BOUND: a value cannot hold '=')" : ""));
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

std::vector<std::string> split_list(std::string_view text) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != '+') continue;
    // "1e+05", "2.5E+3": the '+' follows an exponent mark that follows a mantissa's digit or point.
    const bool exponent = i < text.size() && i >= 2 && (text[i - 1] == 'e' || text[i - 1] == 'E') &&
                          (digit(text[i - 2]) || text[i - 2] == '.') && i + 1 < text.size() && digit(text[i + 1]);
    if (exponent) continue;
    out.emplace_back(text.substr(start, i - start));
    start = i + 1;
  }
  return out;
}

std::string format_exact(double value) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round-trip form
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

}  // namespace gaintune
