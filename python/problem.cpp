// Problems defined in Python (python/problem.hpp; docs/python.md, "Problems in Python").
//
// An object's interface is pygmo's where pygmo has one: bounds (an attribute or get_bounds()),
// fitness(x) returning [f_1, ..., f_nobj, c_1, ..., c_nic] (a float when both are 1 and 0),
// get_nobj() / get_nic(), batch_fitness(X) on an (N x d) block. Beyond pygmo: metrics(x), a
// dict of finite floats whose names stay the same at every point (metric_names, or the names
// of the first call, at the box's centre), batch_metrics(X) returning a dict of N-vectors,
// reference_points (a dict name -> x), reference_objectives (required with several
// objectives: the hypervolume's reference point), objective_names, variable_names.
// The metrics of a point are its objectives first ("cost" for one objective) and then the
// problem's own, in the order of its names: the report's rule (core/point_report.hpp), which
// require= and objectives= read (core/goals.hpp).
#include "python/problem.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "python/convert.hpp"

namespace gaintune::python {
namespace {

inline constexpr std::size_t kMaxObjectives = 100;

/// A value given as an attribute, a method of no arguments, or get_NAME(); nullopt if absent
/// (an attribute that is None is given: None).
std::optional<py::object> member(const py::object& obj, const std::string& name) {
  if (py::hasattr(obj, ("get_" + name).c_str())) return obj.attr(("get_" + name).c_str())();
  if (!py::hasattr(obj, name.c_str())) return std::nullopt;
  py::object v = obj.attr(name.c_str());
  if (PyCallable_Check(v.ptr()) && !py::isinstance<py::sequence>(v) && !py::isinstance<py::dict>(v)) v = v();
  return v;
}

/// A metric name require= and objectives= can name: letters, digits, '_' and '.', not
/// starting with a digit.
bool metric_name_ok(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; });
}

/// A Python number as a double for a metric: float, int (not bool) or a NumPy real scalar.
bool real_scalar(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return false;
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return true;
  if (!py::hasattr(v, "dtype") || !py::hasattr(v, "ndim") || py::cast<int>(v.attr("ndim")) != 0) return false;
  const std::string kind = py::str(v.attr("dtype").attr("kind"));
  return kind == "f" || kind == "i" || kind == "u";
}

std::vector<std::string> string_list(const py::object& v, const std::string& what) {
  try {
    if (py::isinstance<py::str>(v)) throw py::cast_error();
    return py::cast<std::vector<std::string>>(v);
  } catch (const py::cast_error&) {
    throw InputError(what + ": " + repr_text(v) + " is not a list of strings");
  }
}

class PythonProblem final : public Problem, public PointReporter {
 public:
  PythonProblem(py::object obj, const std::string& registered) : obj_(std::move(obj)) {
    read_bounds();
    read_name(registered);
    if (!py::hasattr(obj_, "fitness")) throw InputError(name_ + ": no fitness(x) method");
    has_batch_ = py::hasattr(obj_, "batch_fitness");
    // Inequality constraints c(x) <= 0 and objectives, pygmo style: fitness returns
    // [f_1, ..., f_nobj, c_1, ..., c_nic].
    if (const auto n = member(obj_, "nic")) nic_ = uint_arg(*n, name_ + ": nic", 0, kMaxConstraints);
    if (const auto n = member(obj_, "nobj")) nobj_ = uint_arg(*n, name_ + ": nobj", 1, kMaxObjectives);
    Capabilities caps{.variable_names = read_names("variable_names", dimension()), .objectives = nobj_, .constraints = nic_};
    if (nobj_ > 1) {
      caps.objective_names = read_names("objective_names", nobj_);
      read_reference_objectives();
    }
    read_reference_points();
    caps.reference_points = references_;
    caps.reference_objectives = reference_objectives_;
    declare(std::move(caps));
    read_metric_names();
  }
  ~PythonProblem() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }

  std::string name() const override { return name_; }
  const Bounds& bounds() const override { return bounds_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    refuse_unoffered(request);
    std::vector<double> f(nobj_);
    ConstraintBuffer own(request.c.empty() ? nic_ : 0);
    fitness(x, f, request.c.empty() ? own.span() : request.c);
    if (!request.f.empty()) std::copy(f.begin(), f.end(), request.f.begin());
    if (request.metrics.empty()) return;
    std::copy(f.begin(), f.end(), request.metrics.begin());
    py::gil_scoped_acquire gil;
    const py::object m = obj_.attr("metrics")(array_of(std::vector<double>(x.begin(), x.end())));
    own_metrics(m, request.metrics.subspan(nobj_), 0, "metrics(x)");
  }
  void evaluate_batch(const BatchRequest& request) const override;
  const PointReporter* reporter() const override { return names_.empty() ? nullptr : this; }

  // The point report: the metrics only (a Python problem has no time series).
  std::vector<SeriesLayout> series_layout() const override { return {}; }
  std::vector<std::string> metric_names() const override { return all_names_; }
  PointReport report(std::span<const double> x, std::size_t, bool) const override {
    if (x.size() != dimension())
      throw InputError(name_ + ": report: expected " + std::to_string(dimension()) + " numbers, got " + std::to_string(x.size()));
    std::vector<double> values(all_names_.size());
    evaluate_point(x, PointRequest{.metrics = values});
    PointReport r;
    r.status = "ok";
    for (std::size_t k = 0; k < values.size(); ++k)
      r.metrics.push_back({all_names_[k], values[k], k < nobj_ ? "objective (fitness)" : "metric (metrics(x))"});
    return r;
  }

 private:
  void read_bounds() {
    const auto given = member(obj_, "bounds");
    if (!given) throw InputError("python problem: no 'bounds' attribute or get_bounds() method (a pair: lower, upper)");
    const py::object& b = *given;
    if (!py::isinstance<py::sequence>(b) || py::isinstance<py::str>(b))
      throw InputError("python problem: bounds: " + repr_text(b) + " is not a pair (lower, upper)");
    py::sequence pair = py::reinterpret_borrow<py::sequence>(b);
    if (py::len(pair) != 2) throw InputError("python problem: bounds must be a pair (lower, upper)");
    const Array lo = array_arg(pair[0], "python problem: bounds: lower"), hi = array_arg(pair[1], "python problem: bounds: upper");
    if (lo.ndim() != 1) throw InputError("python problem: bounds: lower must be a vector");
    const auto d = static_cast<std::size_t>(lo.shape(0));
    if (d == 0) throw InputError("python problem: bounds: the dimension must be at least 1");
    bounds_.lower = to_vector(lo, "python problem: bounds: lower", d);
    bounds_.upper = to_vector(hi, "python problem: bounds: upper", d);
    bounds_.validate("python problem: bounds");
  }
  void read_name(const std::string& registered) {
    if (!registered.empty()) {
      name_ = registered;
      return;
    }
    const auto n = member(obj_, "name");
    name_ = !n ? py::str(obj_.get_type().attr("__name__")).cast<std::string>() : py::str(*n).cast<std::string>();
    // The name is the run's problem spec ("python:NAME"): no spec separators or control bytes.
    if (name_.empty() || std::any_of(name_.begin(), name_.end(), [](char c) {
          return c == ',' || c == '=' || c == ':' || static_cast<unsigned char>(c) < 0x20;
        }))
      throw InputError("python problem: name " + quote_text(name_) + " may not be empty or hold ',', '=', ':' or control characters");
    name_ = kPythonProblemPrefix + name_;
  }
  /// `count` names from an optional attribute (empty when absent).
  std::vector<std::string> read_names(const std::string& attr, std::size_t count) const {
    const auto v = member(obj_, attr);
    if (!v) return {};
    auto names = string_list(*v, name_ + ": " + attr);
    if (names.size() != count)
      throw InputError(name_ + ": " + attr + ": " + std::to_string(names.size()) + " names for " + std::to_string(count) + " entries");
    return names;
  }
  void read_reference_objectives() {
    const auto v = member(obj_, "reference_objectives");
    if (!v)
      throw InputError(name_ + ": " + std::to_string(nobj_) + " objectives need reference_objectives (the hypervolume's reference "
                       "point: one value per objective, every point of interest below it)");
    reference_objectives_ = to_vector(array_arg(*v, name_ + ": reference_objectives"), name_ + ": reference_objectives", nobj_);
  }
  void read_reference_points() {
    const auto v = member(obj_, "reference_points");
    if (!v) return;
    if (!py::isinstance<py::dict>(*v)) throw InputError(name_ + ": reference_points: " + repr_text(*v) + " is not a dict (name -> x)");
    for (auto item : py::reinterpret_borrow<py::dict>(*v)) {
      const std::string key = py::str(item.first);
      const std::string what = name_ + ": reference_points[" + quote_text(key) + "]";
      if (!metric_name_ok(key)) throw InputError(what + ": a name is letters, digits, '_' and '.'");
      auto x = to_vector(array_arg(item.second, what), what, dimension());
      if (!bounds_.contains(x)) throw InputError(what + ": the point is outside the bounds");
      references_.push_back({key, "a reference point of the Python problem", std::move(x)});
    }
  }
  /// The metrics' names: metric_names, or those of metrics() at the centre of the box.
  void read_metric_names() {
    if (!py::hasattr(obj_, "metrics")) return;
    const std::vector<std::string> objectives = nobj_ == 1 ? std::vector<std::string>{"cost"} : objective_names();
    if (const auto given = member(obj_, "metric_names")) {
      names_ = string_list(*given, name_ + ": metric_names");
    } else {
      std::vector<double> centre(dimension());
      for (std::size_t k = 0; k < centre.size(); ++k) centre[k] = 0.5 * (bounds_.lower[k] + bounds_.upper[k]);
      const py::object m = obj_.attr("metrics")(array_of(centre));
      if (!py::isinstance<py::dict>(m))
        throw InputError(name_ + ": metrics(x) returned " + repr_text(m) + " (expected a dict: metric name -> float)");
      for (auto item : py::reinterpret_borrow<py::dict>(m)) names_.push_back(py::str(item.first));
    }
    if (names_.empty()) throw InputError(name_ + ": metrics: no names (return a dict of at least one metric)");
    for (const auto& n : names_) {
      if (!metric_name_ok(n))
        throw InputError(name_ + ": metric name " + quote_text(n) + " is not letters, digits, '_' and '.' (not starting with a digit)");
      if (std::find(objectives.begin(), objectives.end(), n) != objectives.end())
        throw InputError(name_ + ": metric name " + quote_text(n) + " is taken by the objectives (" + join(objectives) + "); rename it");
      if (std::count(names_.begin(), names_.end(), n) > 1) throw InputError(name_ + ": metric name " + quote_text(n) + " is listed twice");
    }
    all_names_ = objectives;
    all_names_.insert(all_names_.end(), names_.begin(), names_.end());
    has_batch_metrics_ = py::hasattr(obj_, "batch_metrics");
    if (has_batch_metrics_ && !has_batch_)
      throw InputError(name_ + ": batch_metrics is defined without batch_fitness: define both batch forms, or neither (docs/python.md)");
  }

  /// fitness(x): the objectives f and the constraint values c.
  void fitness(std::span<const double> x, std::span<double> f, std::span<double> c) const {
    py::gil_scoped_acquire gil;
    const py::object r = obj_.attr("fitness")(array_of(std::vector<double>(x.begin(), x.end())));
    const std::size_t want = nobj_ + nic_;
    if (want == 1 && !py::isinstance<py::bool_>(r) && (py::isinstance<py::float_>(r) || py::isinstance<py::int_>(r))) {
      f[0] = checked(py::cast<double>(r), 0);
      return;
    }
    if (r.is_none() || py::isinstance<py::str>(r) || py::isinstance<py::bytes>(r))
      throw InputError(name_ + ": fitness returned " + repr_text(r) + " (expected " + fitness_shape() + ")");
    const Array v = array_arg(r, name_ + ": fitness");
    if (static_cast<std::size_t>(v.size()) != want)
      throw InputError(name_ + ": fitness returned " + std::to_string(v.size()) + " values (expected " +
                       (want == 1 && nic_ == 0 ? std::string("one number") : fitness_shape()) + ")");
    for (std::size_t k = 0; k < nobj_; ++k) f[k] = checked(v.data()[k], 0);
    for (std::size_t k = 0; k < nic_; ++k) c[k] = v.data()[nobj_ + k];  // NaN counts as the largest violation (Problem::violation)
  }
  std::string fitness_shape() const {
    if (nobj_ + nic_ == 1) return nic_ ? "[f, c_1]" : "a float";
    std::string s = nobj_ == 1 ? "[f" : "[f_1, ..., f_" + std::to_string(nobj_);
    if (nic_) s += ", c_1, ..., c_" + std::to_string(nic_);
    return s + "]";
  }
  double checked(double v, long index) const {
    if (!std::isfinite(v))
      throw InputError(name_ + ": fitness returned " + format_exact(v) + " (point " + std::to_string(index) +
                       "); return a finite penalty instead");
    return v;
  }
  /// The problem's own metrics from metrics(x)'s dict into out (names_ order); the GIL is held.
  void own_metrics(const py::object& m, std::span<double> out, long index, const char* call) const {
    if (!py::isinstance<py::dict>(m))
      throw InputError(name_ + ": " + call + " returned " + repr_text(m) + " (expected a dict: metric name -> float)");
    const auto d = py::reinterpret_borrow<py::dict>(m);
    if (static_cast<std::size_t>(py::len(d)) != names_.size() ||
        std::any_of(names_.begin(), names_.end(), [&](const std::string& n) { return !d.contains(n); })) {
      std::vector<std::string> got;
      for (auto item : d) got.push_back(py::str(item.first));
      throw InputError(name_ + ": " + call + " returned the metrics " + join(got) + " at point " + std::to_string(index) + ", not " +
                       join(names_) + " (a problem's metrics keep their names at every point)");
    }
    for (std::size_t k = 0; k < names_.size(); ++k) {
      const py::object v = d[py::str(names_[k])];
      if (!real_scalar(v))
        throw InputError(name_ + ": " + call + " returned " + names_[k] + " = " + repr_text(v) + " at point " + std::to_string(index) +
                         " (metrics are floats)");
      out[k] = py::float_(v).cast<double>();
      if (!std::isfinite(out[k]) && !(out[k] > 0.0))  // +inf: "does not exist" (a failed run), as in C++ problems
        throw InputError(name_ + ": " + call + " returned " + names_[k] + " = " + format_exact(out[k]) + " at point " +
                         std::to_string(index) + "; metrics must be finite, or +inf where they do not exist (docs/extending.md)");
    }
  }
  /// batch_metrics(X)'s dict of N-vectors, point by point into the request's metrics.
  void batch_own_metrics(const py::object& m, std::size_t n, std::span<double> metrics) const;

  py::object obj_;
  Bounds bounds_;
  bool has_batch_ = false, has_batch_metrics_ = false;
  std::size_t nic_ = 0, nobj_ = 1;
  std::string name_;
  std::vector<std::string> names_;      // the problem's own metrics
  std::vector<std::string> all_names_;  // the objectives', then names_
  std::vector<NamedPoint> references_;
  std::vector<double> reference_objectives_;
};

void PythonProblem::batch_own_metrics(const py::object& m, std::size_t n, std::span<double> metrics) const {
  if (!py::isinstance<py::dict>(m))
    throw InputError(name_ + ": batch_metrics(X) returned " + repr_text(m) + " (expected a dict: metric name -> N values)");
  const auto d = py::reinterpret_borrow<py::dict>(m);
  const std::size_t nm = all_names_.size();
  // Column by column into a dict per point, checked as metrics(x) is.
  std::vector<Array> columns;
  for (auto item : d) {
    const std::string key = py::str(item.first);
    const Array a = array_arg(item.second, name_ + ": batch_metrics(X)[" + quote_text(key) + "]");
    if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
      throw InputError(name_ + ": batch_metrics(X)[" + quote_text(key) + "] holds " + std::to_string(a.size()) + " values for " +
                       std::to_string(n) + " points");
    columns.push_back(a);
  }
  for (std::size_t i = 0; i < n; ++i) {
    py::dict point;
    std::size_t c = 0;
    for (auto item : d) point[item.first] = py::float_(columns[c++].data()[i]);
    own_metrics(point, metrics.subspan(i * nm + nobj_, names_.size()), static_cast<long>(i), "batch_metrics(X)");
  }
}

void PythonProblem::evaluate_batch(const BatchRequest& request) const {
  const bool metrics = !request.metrics.empty();
  if (!has_batch_ || (metrics && !has_batch_metrics_) || !request.r.empty()) return Problem::evaluate_batch(request);
  const std::size_t n = request.size(), nm = all_names_.size();
  if (request.control.expired()) {  // nothing started before the deadline
    std::fill_n(request.done.begin(), n, static_cast<unsigned char>(0));
    return;
  }
  const auto& X = request.X;
  py::gil_scoped_acquire gil;
  const py::array_t<double> block = rows_of(X);
  const Array out = array_arg(obj_.attr("batch_fitness")(block), name_ + ": batch_fitness");
  const std::size_t width = nobj_ + nic_;
  const bool ok = width == 1 ? (out.ndim() == 1 && static_cast<std::size_t>(out.shape(0)) == n)
                             : (out.ndim() == 2 && static_cast<std::size_t>(out.shape(0)) == n && static_cast<std::size_t>(out.shape(1)) == width);
  if (!ok) {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < out.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(out.shape(k));
    shape += out.ndim() == 1 ? ",)" : ")";
    throw InputError(name_ + ": batch_fitness returned shape " + shape + " for " + std::to_string(n) + " points (expected (" + std::to_string(n) +
                     (width > 1 ? ", " + std::to_string(width) + ")" : std::string(",)")) + ")");
  }
  ConstraintBuffer buffer(nic_);
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = out.data() + i * width;
    const std::span<double> c = request.c.empty() ? buffer.span() : request.c.subspan(i * nic_, nic_);
    for (std::size_t k = 0; k < nobj_; ++k) {
      const double f = checked(row[k], static_cast<long>(i));
      if (!request.f.empty()) request.f[i * nobj_ + k] = f;
      if (metrics) request.metrics[i * nm + k] = f;
    }
    for (std::size_t j = 0; j < nic_; ++j) c[j] = row[nobj_ + j];
    if (!request.violation.empty()) request.violation[i] = nic_ ? Problem::violation(c) : 0.0;
  }
  if (metrics) batch_own_metrics(obj_.attr("batch_metrics")(block), n, request.metrics);
  std::fill_n(request.done.begin(), n, static_cast<unsigned char>(1));
}

/// A registered family: the factory and its parameters' defaults (never released: the
/// registry lives until the process ends).
struct PythonProblemClass {
  std::string family;
  py::object factory;
  PythonDefaults defaults;
};

}  // namespace

std::unique_ptr<Problem> make_python_problem(py::object obj, const std::string& registered) {
  return std::make_unique<PythonProblem>(std::move(obj), registered);
}

void register_problem(const std::string& name, py::object factory, const std::string& summary, py::dict params) {
  if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; }))
    throw InputError("register_problem: name " + quote_text(name) + " must be letters, digits, '_', '-' and '.' (it is the spec python:NAME)");
  auto owner = std::make_unique<PythonProblemClass>(PythonProblemClass{kPythonProblemPrefix + name, factory, {}});
  PythonProblemClass* klass = owner.get();
  ProblemEntry e;
  e.name = klass->family;
  e.summary = summary.empty() ? "a problem defined in Python" : summary;
  e.origin = "python";
  e.metric_goals = true;
  for (auto item : params) {
    const std::string key = py::str(item.first);
    py::object def = py::reinterpret_borrow<py::object>(item.second);
    if (key == "require" || key == "objectives" || key == "reference")
      throw InputError("register_problem: parameter name " + quote_text(key) + " is reserved (require, objectives, reference: docs/multiobjective.md)");
    e.params.push_back(python_option_spec("register_problem: parameter", key, def, "Python parameter"));
    klass->defaults.emplace_back(key, def);
  }
  e.make = [klass](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Problem> {
    py::gil_scoped_acquire gil;
    const py::dict kwargs = python_kwargs(klass->defaults, kvs, "problem " + klass->family);  // the registry refused unknown keys
    return make_python_problem(klass->factory(**kwargs), klass->family);
  };
  ProblemRegistry::global().add(std::move(e));
  owner.release();
}

}  // namespace gaintune::python
