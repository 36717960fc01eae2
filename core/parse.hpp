#pragma once
// Strict text-to-value parsing for CLI flags and `key=value` lists. "1.5x", "" and "nan"
// are rejected instead of silently truncated; every error names what was being parsed.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gaintune {

/// Parses a finite double; `what` names the item in the error message.
double parse_double(std::string_view text, const std::string& what);
/// Parses a double in [lo, hi]; "inf" is accepted only when hi is +inf (e.g. "no limit").
double parse_double_in(std::string_view text, const std::string& what, double lo, double hi);
/// Parses a non-negative integer.
std::uint64_t parse_uint(std::string_view text, const std::string& what);
/// Parses an integer in [lo, hi]: "-1", "1.5" and values past 2^64 are refused, never wrapped.
std::uint64_t parse_uint_in(std::string_view text, const std::string& what, std::uint64_t lo, std::uint64_t hi);
/// Parses true/false/1/0/yes/no/on/off.
bool parse_bool(std::string_view text, const std::string& what);

/// One `key=value` pair; the value may be empty only if the text had "key=".
struct KeyValue {
  std::string key;
  std::string value;
};
/// Splits "k=v" (exactly one '='; key non-empty).
KeyValue parse_key_value(std::string_view text, const std::string& what);
/// Splits "a=1,b=2" into pairs; an empty string gives no pairs.
std::vector<KeyValue> parse_key_value_list(std::string_view text, const std::string& what);
/// InputError naming `what` and the key if a key occurs twice (a later value would silently win).
void check_unique_keys(const std::vector<KeyValue>& kvs, const std::string& what);
/// Splits on a separator, keeping empty fields.
std::vector<std::string> split(std::string_view text, char sep);
/// Splits a spec's '+'-joined list ("rms_error<1e+05+effort<2", "1e+05+3"): a '+' that is a
/// number's exponent sign (after a mantissa's 'e' or 'E', before a digit) stays in its item, so
/// every number format_exact writes ("1e+05") reads back inside a list.
std::vector<std::string> split_list(std::string_view text);
/// Formats a double in the shortest form that parses back to the same bits ("0.1", "inf").
std::string format_exact(double value);

}  // namespace gaintune
