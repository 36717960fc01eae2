#include "core/plugin_guard.hpp"

#include <cctype>
#include <cmath>
#include <exception>

#include "core/error.hpp"

namespace gaintune {

namespace {
/// A plugin's message on one line, at most `max` characters.
std::string flat(std::string text, std::size_t max = 300) {
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (text.size() > max) text = text.substr(0, max) + "...";
  return text;
}
}  // namespace

void guard_call(const std::string& where, const char* what, const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError& e) {
    throw InputError(where + ": " + flat(e.what(), 4096));
  } catch (const std::bad_alloc&) {
    throw InputError(where + ": " + what + " ran out of memory");
  } catch (const std::exception& e) {
    throw InputError(where + ": " + what + " failed: " + flat(e.what()));
  } catch (...) {
    throw InputError(where + ": " + what + " threw something that is not a std::exception");
  }
}

namespace {

/// The first values of x, for a message ("x = 0.5, 1, 2, ...").
std::string point_text(std::span<const double> x) {
  std::string out;
  for (std::size_t i = 0; i < x.size() && i < 8; ++i) out += (i ? ", " : "") + format_exact(x[i]);
  if (x.size() > 8) out += ", ...";
  return out;
}

/// The rule for values a user problem returns (docs/extending.md, "Values a problem returns"):
/// objectives and residuals are finite (a failed evaluation returns a finite penalty); a metric
/// is finite or +inf (the closed-loop layer's "does not exist": a failed run, a response that
/// never settles; written as null, it violates every requirement); a NaN constraint is the
/// largest violation (Problem::violation), so constraints are not checked.
bool allowed(double v, bool metric) { return std::isfinite(v) || (metric && v > 0.0 && std::isinf(v)); }

void check_finite(const std::string& where, const char* what, std::span<const double> values, std::span<const double> x,
                  bool metrics = false) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!allowed(values[k], metrics))
      throw InputError(where + ": " + what + " returned " + format_exact(values[k]) + " (value " + std::to_string(k) + ") at x = " +
                       point_text(x) + "; a problem returns finite values (a finite penalty for a failed evaluation: docs/extending.md)");
}

class GuardedReporter final : public PointReporter {
 public:
  GuardedReporter(const PointReporter& inner, std::string where) : inner_(inner), where_(std::move(where)) {}
  std::vector<SeriesLayout> series_layout() const override {
    std::vector<SeriesLayout> out;
    guard_call(where_, "series_layout", [&] { out = inner_.series_layout(); });
    return out;
  }
  std::vector<std::string> metric_names() const override {
    std::vector<std::string> out;
    guard_call(where_, "metric_names", [&] { out = inner_.metric_names(); });
    return out;
  }
  PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    PointReport out;
    guard_call(where_, "report", [&] { out = inner_.report(x, every, with_series); });
    for (const auto& m : out.metrics)
      if (!allowed(m.value, true))
        throw InputError(where_ + ": report returned the metric " + m.name + " = " + format_exact(m.value) + " at x = " + point_text(x) +
                         "; a metric is finite, or +inf where it does not exist (docs/extending.md)");
    return out;
  }

 private:
  const PointReporter& inner_;
  std::string where_;
};

struct Owned {
  std::unique_ptr<Problem> problem;
};

/// A plugin's problem behind the boundary: every virtual call guarded, every value checked.
class GuardedProblem final : private Owned, public ForwardingProblem {
 public:
  GuardedProblem(std::unique_ptr<Problem> inner, std::string where)
      : Owned{std::move(inner)}, ForwardingProblem(*problem), where_(std::move(where)) {
    guard_call(where_, "name", [&] { name_ = problem->name(); });
    guard_call(where_, "bounds", [&] { bounds_ = problem->bounds(); });
    bounds_.validate(where_ + ": bounds");
    const PointReporter* rep = nullptr;
    guard_call(where_, "reporter", [&] { rep = problem->reporter(); });
    if (rep) reporter_ = std::make_unique<GuardedReporter>(*rep, where_);
    // The declared front is the plugin's code too: its calls are guarded.
    Capabilities caps = capabilities();
    if (caps.true_front)
      caps.true_front = [front = caps.true_front, where = where_](std::size_t n) {
        std::vector<std::vector<double>> out;
        guard_call(where, "true_front", [&] { out = front(n); });
        return out;
      };
    declare(std::move(caps));
  }

  std::string name() const override { return name_; }
  const Bounds& bounds() const override { return bounds_; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    guard_call(where_, "evaluate_point", [&] { problem->evaluate_point(x, request); });
    check_finite(where_, "evaluate_point", request.f, x);
    check_finite(where_, "evaluate_point (residuals)", request.r, x);
    check_finite(where_, "evaluate_point (metrics)", request.metrics, x, true);
  }
  void evaluate_batch(const BatchRequest& request) const override {
    guard_call(where_, "evaluate_batch", [&] { problem->evaluate_batch(request); });
    const std::size_t n = request.size(), d = static_cast<std::size_t>(request.X.rows());
    const std::size_t m = objective_count(), nr = residual_count();
    const std::size_t nm = request.metrics.empty() || n == 0 ? 0 : request.metrics.size() / n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!request.done.empty() && !request.done[i]) continue;
      const std::span<const double> x(request.X.col(static_cast<Eigen::Index>(i)).data(), d);
      const PointRequest p = request.point(i, m, constraint_count(), nr, nm);
      check_finite(where_, "evaluate_batch", p.f, x);
      check_finite(where_, "evaluate_batch (residuals)", p.r, x);
      check_finite(where_, "evaluate_batch (metrics)", p.metrics, x, true);
    }
  }
  const PointReporter* reporter() const override { return reporter_.get(); }

 private:
  std::string where_, name_;
  Bounds bounds_;
  std::unique_ptr<GuardedReporter> reporter_;
};

}  // namespace

void check_plugin_problem_name(const std::string& name, const std::string& origin) {
  const std::string where = "plugin " + quote_path(origin) + ": problem name " + quote_text(name);
  if (name.empty()) throw InputError("plugin " + quote_path(origin) + ": a problem with an empty name");
  if (name == "." || name == "..") throw InputError(where + " is not allowed");
  if (name == "python") throw InputError(where + " is reserved (python:NAME names problems defined in Python)");
  for (char c : name)
    if (c == ',' || c == '=' || c == ':' || c == '+' || c == '/' || c == '\\' || std::isspace(static_cast<unsigned char>(c)) ||
        static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InputError(where + ": a name holds no ',', '=', ':', '+', '/', '\\', spaces or control characters (it starts a spec NAME:key=value)");
}

ProblemFactory guard_plugin_factory(ProblemFactory make, const std::string& plugin_file, const std::string& family) {
  const std::string where = "plugin " + quote_path(plugin_file) + ": problem " + quote_text(family);
  return [make = std::move(make), where](const std::vector<KeyValue>& params) -> std::unique_ptr<Problem> {
    std::unique_ptr<Problem> p;
    guard_call(where, "its factory", [&] { p = make(params); });
    if (!p) throw InputError(where + ": its factory returned no problem (a null pointer)");
    try {
      return std::make_unique<GuardedProblem>(std::move(p), where);
    } catch (const InputError&) {
      throw;  // the constructor's own, named already
    } catch (...) {  // from the inner's spec() or capabilities() (ForwardingProblem)
      const auto error = std::current_exception();
      guard_call(where, "its problem", [&] { std::rethrow_exception(error); });
      throw;
    }
  };
}

}  // namespace gaintune
