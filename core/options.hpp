#pragma once
// Algorithm options as plain structs with defaults beside each field, described once by an
// OptionTable (name, type, range, help). The table sets fields from `key=value` strings (CLI,
// TOML), validates them with messages naming the owner, the key and the allowed values, and
// turns them back into canonical strings for run metadata and the registry's schema.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "error.hpp"
#include "parse.hpp"

namespace gaintune {

/// `path`: a file the problem reads (canonical specs hold it absolute; runs record its SHA-256).
enum class OptionType { real, integer, boolean, choice, text, path };

/// One option as the registry lists it.
struct OptionSpec {
  std::string name;
  OptionType type = OptionType::real;
  std::string default_value;
  double lower = 0.0, upper = 0.0;   // real and integer
  std::vector<std::string> choices;  // choice
  std::string help;
  std::string type_name() const;
  /// "[lo, hi]" or "a | b | c".
  std::string allowed() const;
};

template <class T>
class OptionTable {
 public:
  explicit OptionTable(std::string owner) : owner_(std::move(owner)) {}

  OptionTable& real(const std::string& name, double T::*m, double lo, double hi, const std::string& help) {
    OptionSpec s{name, OptionType::real, "", lo, hi, {}, help};
    const std::string w = where(name);
    add(s, [=](T& t, const std::string& v) { t.*m = parse_real(v, w, hi); },
        [=](const T& t) { return format_exact(t.*m); },
        [=](const T& t) {
          if (!(t.*m >= lo && t.*m <= hi)) fail(w, format_exact(t.*m), s.allowed());
        });
    return *this;
  }
  /// A real field reached through an accessor `double& access(T&)` (e.g. a member of a nested
  /// struct, or one entry of a parameter list).
  template <class Access>
    requires std::is_invocable_r_v<double&, Access, T&>
  OptionTable& real(const std::string& name, Access access, double lo, double hi, const std::string& help) {
    OptionSpec s{name, OptionType::real, "", lo, hi, {}, help};
    const std::string w = where(name);
    add(s, [=](T& t, const std::string& v) { access(t) = parse_real(v, w, hi); },
        [=](const T& t) { return format_exact(access(const_cast<T&>(t))); },
        [=](const T& t) {
          const double v = access(const_cast<T&>(t));
          if (!(v >= lo && v <= hi)) fail(w, format_exact(v), s.allowed());
        });
    return *this;
  }
  OptionTable& integer(const std::string& name, int T::*m, int lo, int hi, const std::string& help) {
    OptionSpec s{name, OptionType::integer, "", double(lo), double(hi), {}, help};
    const std::string w = where(name);
    add(s,
        [=](T& t, const std::string& v) {
          const double d = parse_integer_text(v, w, lo, hi);
          t.*m = static_cast<int>(d);
        },
        [=](const T& t) { return std::to_string(t.*m); },
        [=](const T& t) {
          if (t.*m < lo || t.*m > hi) fail(w, std::to_string(t.*m), s.allowed());
        });
    return *this;
  }
  OptionTable& boolean(const std::string& name, bool T::*m, const std::string& help) {
    OptionSpec s{name, OptionType::boolean, "", 0, 1, {}, help};
    const std::string w = where(name);
    add(s, [=](T& t, const std::string& v) { t.*m = parse_bool(v, w); },
        [=](const T& t) { return std::string(t.*m ? "true" : "false"); }, [](const T&) {});
    return *this;
  }
  OptionTable& choice(const std::string& name, std::string T::*m, std::vector<std::string> allowed,
                      const std::string& help) {
    OptionSpec s{name, OptionType::choice, "", 0, 0, allowed, help};
    const std::string w = where(name);
    auto check = [=](const std::string& v) {
      if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) fail(w, quote_text(v), s.allowed());
    };
    add(s,
        [=](T& t, const std::string& v) {
          check(v);
          t.*m = v;
        },
        [=](const T& t) { return t.*m; }, [=](const T& t) { check(t.*m); });
    return *this;
  }

  /// Free text, checked by the owner (e.g. a list of names).
  OptionTable& text(const std::string& name, std::string T::*m, const std::string& help) {
    OptionSpec s{name, OptionType::text, "", 0, 0, {}, help};
    add(s, [=](T& t, const std::string& v) { t.*m = v; }, [=](const T& t) { return t.*m; }, [](const T&) {});
    return *this;
  }

  /// A file the owner reads ("" = none): the spec's canonical form holds it as an absolute path,
  /// a run records its checksum (docs/experiments.md, "Input files").
  OptionTable& path(const std::string& name, std::string T::*m, const std::string& help) {
    OptionSpec s{name, OptionType::path, "", 0, 0, {}, help};
    add(s, [=](T& t, const std::string& v) { t.*m = v; }, [=](const T& t) { return t.*m; }, [](const T&) {});
    return *this;
  }

  /// The options with the defaults of `defaults`.
  std::vector<OptionSpec> schema(const T& defaults = T{}) const {
    std::vector<OptionSpec> out;
    for (const auto& f : fields_) {
      OptionSpec s = f.spec;
      s.default_value = f.get(defaults);
      out.push_back(s);
    }
    return out;
  }
  bool has(const std::string& key) const {
    return std::any_of(fields_.begin(), fields_.end(), [&](const auto& f) { return f.spec.name == key; });
  }
  /// Sets one field from text; InputError naming owner, key and allowed values.
  void set(T& t, const std::string& key, const std::string& value) const {
    for (const auto& f : fields_) {
      if (f.spec.name == key) {
        T candidate = t;  // a rejected value leaves `t` unchanged
        f.set(candidate, value);
        f.check(candidate);
        t = std::move(candidate);
        return;
      }
    }
    std::vector<std::string> names;
    for (const auto& f : fields_) names.push_back(f.spec.name);
    throw InputError(owner_ + ": unknown option " + quote_text(key) + " (allowed: " + (names.empty() ? "none" : join(names)) + ")");
  }
  /// Sets every pair; a key given twice is refused (the first value would be lost silently).
  void set_all(T& t, const std::vector<KeyValue>& kvs) const {
    check_unique_keys(kvs, owner_);
    for (const auto& kv : kvs) set(t, kv.key, kv.value);
  }
  /// Range checks of every field.
  void validate(const T& t) const {
    for (const auto& f : fields_) f.check(t);
  }
  std::map<std::string, std::string> to_strings(const T& t) const {
    std::map<std::string, std::string> out;
    for (const auto& f : fields_) out[f.spec.name] = f.get(t);
    return out;
  }
  const std::string& owner() const { return owner_; }

 private:
  struct Field {
    OptionSpec spec;
    std::function<void(T&, const std::string&)> set;
    std::function<std::string(const T&)> get;
    std::function<void(const T&)> check;
  };
  void add(OptionSpec s, std::function<void(T&, const std::string&)> set, std::function<std::string(const T&)> get,
           std::function<void(const T&)> check) {
    fields_.push_back({std::move(s), std::move(set), std::move(get), std::move(check)});
  }
  std::string where(const std::string& name) const { return owner_ + ": option '" + name + "'"; }
  /// An integer-valued number ("12", "1e3"); one too large for any integer option says "out
  /// of range" with the allowed range, a fraction "not an integer".
  static double parse_integer_text(const std::string& v, const std::string& where, int lo, int hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    double d = 0.0;
    try {
      d = parse_double(v, where);
    } catch (const InputError&) {
      // A number too large for a double (1e400) is out of range too, not "not an integer".
      char* end = nullptr;
      errno = 0;
      const double big = std::strtod(v.c_str(), &end);
      if (!v.empty() && end && *end == 0 && errno == ERANGE && std::abs(big) > 1.0)
        throw InputError(where + ": " + quote_text(v) + " out of range (allowed: " + range + ")");
      throw InputError(where + ": " + quote_text(v) + " is not an integer (allowed: " + range + ")");
    }
    if (d != std::floor(d)) throw InputError(where + ": " + quote_text(v) + " is not an integer (allowed: " + range + ")");
    if (d < -2e9 || d > 2e9) throw InputError(where + ": " + quote_text(v) + " out of range (allowed: " + range + ")");
    return d;
  }
  /// A finite number, or "inf" where the range is unbounded above (e.g. "no limit").
  static double parse_real(const std::string& v, const std::string& where, double hi) {
    return std::isinf(hi) && v == "inf" ? hi : parse_double(v, where);
  }
  // The setters outlive the table object they were added to (tables are built by chaining on
  // a temporary and copied), so they capture strings by value, never `this`.
  [[noreturn]] static void fail(const std::string& where, const std::string& value, const std::string& allowed) {
    throw InputError(where + ": " + value + " not allowed (allowed: " + allowed + ")");
  }

  std::string owner_;
  std::vector<Field> fields_;
};

}  // namespace gaintune
