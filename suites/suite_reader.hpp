#pragma once
// The suite file's TOML reader (internal to the suite module: suites/suite.cpp and
// suites/study.cpp): every error names "FILE:LINE: key 'K'".
#include <algorithm>
#include <cstdint>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "suites/suite.hpp"

namespace gaintune::suites::suite_detail {

/// Error messages name "FILE:LINE: key 'K'".
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& what) const {
    const std::string line = node ? ":" + std::to_string(node->source().begin.line) : "";
    throw InputError(path_ + line + ": key '" + key + "': " + what);
  }
  void only_keys(const toml::table& t, const std::string& prefix, const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(&v, prefix + key, "unknown key (allowed: " + join(allowed) + ")");
    }
  }
  std::string string(const toml::table& t, const std::string& key, const std::string& full, bool required,
                     const std::string& fallback = "") const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(&t, full, "missing");
      return fallback;
    }
    const auto* s = n->as_string();
    if (!s) fail(n, full, "expected a string");
    if (s->get().empty()) fail(n, full, "must not be empty");
    return s->get();
  }
  std::uint64_t positive(const toml::node* n, const std::string& full, std::uint64_t max, std::uint64_t min = 1) const {
    const auto* i = n->as_integer();
    if (!i) fail(n, full, "expected an integer");
    if (i->get() < static_cast<std::int64_t>(min) || static_cast<std::uint64_t>(i->get()) > max)
      fail(n, full, std::to_string(i->get()) + " outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return static_cast<std::uint64_t>(i->get());
  }
  /// A scalar as option text (the registries parse and check it).
  std::string scalar(const toml::node& n, const std::string& full) const {
    if (const auto* v = n.as_integer()) return std::to_string(v->get());
    if (const auto* v = n.as_floating_point()) return format_exact(v->get());
    if (const auto* v = n.as_boolean()) return v->get() ? "true" : "false";
    if (const auto* v = n.as_string()) return v->get();
    fail(&n, full, "expected a number, boolean or string");
  }
  const std::string& path() const { return path_; }
  /// Seeds: a count n (the seeds 1..n) or a list of distinct non-negative integers.
  std::vector<std::uint64_t> seeds(const toml::node* n, const std::string& full) const {
    std::vector<std::uint64_t> out;
    if (n->is_integer()) {
      const auto count = positive(n, full, 100000);
      for (std::uint64_t s = 1; s <= count; ++s) out.push_back(s);
      return out;
    }
    const auto* arr = n->as_array();
    if (!arr) fail(n, full, "expected a count or a list of integers");
    if (arr->empty()) fail(n, full, "the seed list is empty");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const auto* v = arr->get(i)->as_integer();
      if (!v || v->get() < 0) fail(arr->get(i), full, "expected non-negative integers");
      const auto s = static_cast<std::uint64_t>(v->get());
      if (std::find(out.begin(), out.end(), s) != out.end()) fail(n, full, "a seed is listed twice");
      out.push_back(s);
    }
    return out;
  }
  /// A non-empty list of strings at `key` of `t` (`what`: what they are, e.g. "problem labels",
  /// for the messages), or empty if absent.
  std::vector<std::string> strings(const toml::table& t, const std::string& key, const std::string& full,
                                   const std::string& what) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    const auto* arr = n->as_array();
    if (!arr || arr->empty()) fail(n, full, "expected a non-empty list of " + what);
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const auto* v = arr->get(k)->as_string();
      if (!v) fail(arr->get(k), full, "expected " + what + " (strings)");
      out.push_back(v->get());
    }
    return out;
  }

 private:
  std::string path_;
};

/// Labels become directory names: letters, digits, '.', '-', '_' and '+', at most
/// kMaxLabelLength characters (a file name holds 255 bytes; exports add a prefix to a label).
void check_label(const Reader& r, const toml::node* n, const std::string& key, const std::string& label);

/// Reads the [[studies]] tables of the suite's root table into suite.studies (after its
/// problems and optimizers). With `build` every varied key and literal value is checked
/// against the built problems (suites/study.cpp).
void load_studies(const toml::table& root, const Reader& r, Suite& suite, bool build);

}  // namespace gaintune::suites::suite_detail
