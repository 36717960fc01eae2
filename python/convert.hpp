#pragma once
// Conversions between Python values and the C++ types of the native module (python/module.cpp,
// python/problem.cpp): numbers, arrays and option values, each checked with a one-line error
// (InputError, raised in Python as ValueError) that names what was wrong.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/options.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"

namespace gaintune::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A Python value as its repr, for a message (cut at 80 characters).
inline std::string repr_text(const py::handle& v) {
  std::string r = py::str(py::repr(v)).cast<std::string>();
  for (auto& c : r)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return r.size() > 80 ? r.substr(0, 80) + "..." : r;
}

/// An integer argument checked as the CLI checks its flag (parse_uint_in's one-line text): a
/// Python int, a NumPy integer or an integral float; anything else is a ValueError naming it.
inline std::uint64_t uint_arg(const py::handle& v, const std::string& what, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!py::isinstance<py::bool_>(v) && PyIndex_Check(v.ptr()))
    return parse_uint_in(py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()))).cast<std::string>(), what, lo, hi);
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isfinite(d) && d == std::floor(d)) return parse_uint_in(py::str(py::int_(py::reinterpret_borrow<py::object>(v))).cast<std::string>(), what, lo, hi);
  }
  throw InputError(what + ": " + repr_text(v) + " is not an integer in " + range);
}

/// The thread count as the CLI bounds it (0 = all cores), resolved.
inline int threads_arg(const py::handle& v, const std::string& what) {
  return resolve_threads(uint_arg(v, what, 0, kMaxThreads));
}

/// Numbers as a float array: a ragged list, None or strings are a ValueError naming `what`.
inline Array array_arg(const py::handle& v, const std::string& what) {
  Array a = Array::ensure(v);
  if (!a) {
    PyErr_Clear();
    throw InputError(what + ": expected numbers (an array, or a list of equal-length lists of numbers), got " +
                     quote_text(py::str(py::type::of(v).attr("__name__")).cast<std::string>()));
  }
  return a;
}

inline std::vector<double> to_vector(const Array& a, const std::string& what, std::size_t n) {
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
    throw InputError(what + ": expected a vector of " + std::to_string(n) + " numbers, got shape " +
                     (a.ndim() == 1 ? "(" + std::to_string(a.shape(0)) + ",)" : std::to_string(a.ndim()) + "-D"));
  std::vector<double> v(a.data(), a.data() + n);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) throw InputError(what + ": entry " + std::to_string(i) + " is " + format_exact(v[i]) + " (finite numbers only)");
  return v;
}

/// Columns of the (n x d) row-major block as a d x n matrix (one point per column).
inline Eigen::MatrixXd to_columns(const Array& a, const std::string& what, std::size_t d) {
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != d)
    throw InputError(what + ": expected an (N x " + std::to_string(d) + ") array, one point per row, got " +
                     (a.ndim() == 2 ? "(" + std::to_string(a.shape(0)) + " x " + std::to_string(a.shape(1)) + ")"
                                    : std::to_string(a.ndim()) + "-D"));
  const auto n = a.shape(0);
  Eigen::MatrixXd X(static_cast<long>(d), n);
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < d; ++k) {
      const double v = r(i, static_cast<py::ssize_t>(k));
      if (!std::isfinite(v))
        throw InputError(what + ": row " + std::to_string(i) + ", column " + std::to_string(k) + " is " + format_exact(v) +
                         " (finite numbers only)");
      X(static_cast<long>(k), i) = v;
    }
  return X;
}

inline py::array_t<double> rows_of(const Eigen::MatrixXd& X) {  // d x n columns -> (n x d) array
  py::array_t<double> out({static_cast<py::ssize_t>(X.cols()), static_cast<py::ssize_t>(X.rows())});
  auto w = out.mutable_unchecked<2>();
  for (long i = 0; i < X.cols(); ++i)
    for (long k = 0; k < X.rows(); ++k) w(i, k) = X(k, i);
  return out;
}

inline py::array_t<double> array_of(const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); }

/// An option value's canonical text and its Python value, by the default's type.
inline py::object parse_option(const std::string& owner, const std::string& key, const std::string& text, const py::object& def,
                        std::string& canonical) {
  const std::string where = owner + ": option '" + key + "'";
  if (py::isinstance<py::bool_>(def)) {
    if (text != "true" && text != "false") throw InputError(where + ": " + quote_text(text) + " not allowed (allowed: true, false)");
    canonical = text;
    return py::bool_(text == "true");
  }
  if (py::isinstance<py::int_>(def)) {
    const double v = parse_double(text, where);
    if (v != std::floor(v) || std::fabs(v) > 9007199254740992.0) throw InputError(where + ": " + quote_text(text) + " is not an integer");
    canonical = std::to_string(static_cast<long long>(v));
    return py::int_(static_cast<long long>(v));
  }
  if (py::isinstance<py::float_>(def)) {
    const double v = parse_double(text, where);
    canonical = format_exact(v);
    return py::float_(v);
  }
  if (text.find_first_of(",=") != std::string::npos)
    throw InputError(where + ": " + quote_text(text) + " may not hold ',' or '=' (it is written into the run's spec)");
  canonical = text;
  return py::str(text);
}

inline std::string option_text(const py::object& v) {
  if (py::isinstance<py::bool_>(v)) return py::cast<bool>(v) ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return std::to_string(py::cast<long long>(v));
  if (py::isinstance<py::float_>(v)) return format_exact(py::cast<double>(v));
  return py::str(v);
}

/// The schema entry of an option (or problem parameter) `key` of an entry defined in Python,
/// typed by its default `def` (bool, int, float; anything else is text). `what` names it in
/// errors ("register_algorithm: option"): the key and the default are written into the run's
/// spec, so they may not hold its separators.
inline OptionSpec python_option_spec(const std::string& what, const std::string& key, const py::object& def, const std::string& help) {
  if (key.empty() || key.find_first_of(":,=+ ") != std::string::npos)
    throw InputError(what + " name " + quote_text(key) + " may not be empty or hold ':', ',', '=', '+' or spaces");
  if (option_text(def).find_first_of(",=:") != std::string::npos)
    throw InputError(what + " " + quote_text(key) + ": default " + quote_text(option_text(def)) +
                     " may not hold ',', ':' or '=' (it is written into the run's spec)");
  OptionSpec s;
  s.name = key;
  s.type = py::isinstance<py::bool_>(def) ? OptionType::boolean
           : py::isinstance<py::int_>(def) ? OptionType::integer
           : py::isinstance<py::float_>(def) ? OptionType::real
                                             : OptionType::text;
  if (s.type == OptionType::integer) s.lower = -9007199254740992.0, s.upper = 9007199254740992.0;
  if (s.type == OptionType::real) s.lower = -std::numeric_limits<double>::max(), s.upper = std::numeric_limits<double>::max();
  s.default_value = option_text(def);
  s.help = help;
  return s;
}

/// The keyword defaults of a class or factory defined in Python, in signature order.
using PythonDefaults = std::vector<std::pair<std::string, py::object>>;

/// The keyword arguments of one build: the defaults with the spec's values parsed over them
/// (parse_option, by each default's type), and their canonical texts into `canonical` when given.
/// InputError naming `owner`, the key and the allowed ones for a key without a default.
inline py::dict python_kwargs(const PythonDefaults& defaults, const std::vector<KeyValue>& kvs, const std::string& owner,
                              std::map<std::string, std::string>* canonical = nullptr) {
  py::dict kwargs;
  for (const auto& [k, def] : defaults) {
    kwargs[py::str(k)] = def;
    if (canonical) (*canonical)[k] = option_text(def);
  }
  for (const auto& kv : kvs) {
    const auto it = std::find_if(defaults.begin(), defaults.end(), [&](const auto& d) { return d.first == kv.key; });
    if (it == defaults.end()) {
      std::vector<std::string> allowed;
      for (const auto& d : defaults) allowed.push_back(d.first);
      throw InputError(owner + ": unknown option " + quote_text(kv.key) + " (allowed: " + (allowed.empty() ? std::string("none") : join(allowed)) + ")");
    }
    std::string text;
    kwargs[py::str(kv.key)] = parse_option(owner, kv.key, kv.value, it->second, text);
    if (canonical) (*canonical)[kv.key] = text;
  }
  return kwargs;
}

}  // namespace gaintune::python
