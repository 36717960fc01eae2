// The Python package's native module (`gaintune._gaintune`; docs/python.md): a thin layer over
// the same C++ objects the CLI uses — the registries, the evaluation context, the run driver,
// the suite runner, the results module and the statistics. Nothing is implemented twice:
// tune() with an output directory goes through the CLI's run driver, so its files are the CLI's
// byte for byte; the results reader is suites/results.hpp's.
//
// The GIL: every call that simulates or runs releases it; Python callbacks (problems and
// algorithms defined in Python) take it back. Long calls run on a worker thread while the
// calling thread polls for Ctrl-C every 50 ms; on a signal it requests an interrupt
// (core/interrupt.hpp), which every evaluation context turns into an exception at its next batch
// boundary, and KeyboardInterrupt is raised once the work has stopped.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <omp.h>

#include "analysis/report.hpp"
#include "analysis/statistics.hpp"
#include "util/files.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/optimizer.hpp"
#include "core/parallel.hpp"
#include "core/parse.hpp"
#include "core/plugin.hpp"
#include "core/registry.hpp"
#include "core/rng.hpp"
#include "suites/report.hpp"
#include "suites/run_driver.hpp"
#include "suites/results.hpp"
#include "suites/run_io.hpp"
#include "suites/runner.hpp"
#include "suites/suite.hpp"
#include "problems/closed_loop/simd.hpp"
#include "python/convert.hpp"
#include "python/problem.hpp"

namespace py = pybind11;
using namespace gaintune;
using namespace gaintune::python;

namespace {

// ---------------------------------------------------------------------------------------------
// Interruptible work: the C++ call runs on a worker thread; this thread keeps the GIL released
// except to check for signals.
template <class F>
auto interruptible(F&& work) -> decltype(work()) {
  using R = decltype(work());
  std::optional<R> result;
  std::exception_ptr error;
  std::optional<py::error_already_set> signal;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  request_interrupt(false);
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m);
      done = true;
      cv.notify_all();
    });
    for (;;) {
      std::unique_lock<std::mutex> lock(m);
      if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      lock.unlock();
      if (signal) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        signal.emplace();  // fetches KeyboardInterrupt (or the handler's exception)
        request_interrupt(true);
      }
    }
    worker.join();
  }
  request_interrupt(false);
  if (signal) throw std::move(*signal);
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}
// ---------------------------------------------------------------------------------------------
// The random streams, for Python algorithms: the run's own generator while it runs (borrowed,
// invalid afterwards), or one made from a seed.
class PyRng {
 public:
  explicit PyRng(std::uint64_t seed) : owned_(std::make_shared<Rng>(seed)), rng_(owned_.get()), alive_(std::make_shared<bool>(true)) {}
  static PyRng from(const py::object& seed) { return PyRng(uint_arg(seed, "Rng: seed", 0, std::numeric_limits<std::uint64_t>::max())); }
  PyRng(Rng& borrowed, std::shared_ptr<bool> alive) : rng_(&borrowed), alive_(std::move(alive)) {}
  Rng& get() const {
    if (!*alive_) throw std::runtime_error("gaintune.Rng: this generator belonged to a run that has ended");
    return *rng_;
  }

 private:
  std::shared_ptr<Rng> owned_;
  Rng* rng_;
  std::shared_ptr<bool> alive_;
};

// ---------------------------------------------------------------------------------------------
// An algorithm defined in Python (ask/tell), registered by name: usable wherever a built-in is.
struct PythonAlgorithmClass {
  std::string name;
  py::object cls;  // never released: the registry lives until the process ends
  PythonDefaults defaults;
  bool constraints = false;
};

class PythonAlgorithm final : public AskTellOptimizer {
 public:
  PythonAlgorithm(const PythonAlgorithmClass* klass, py::object obj, std::map<std::string, std::string> options)
      : klass_(klass), obj_(std::move(obj)), options_(std::move(options)) {}
  ~PythonAlgorithm() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }
  std::string name() const override { return klass_->name; }
  std::map<std::string, std::string> options() const override { return options_; }
  bool supports_constraints() const override { return klass_->constraints; }
  void run(EvaluationContext& ctx, Rng& rng) override {
    alive_ = std::make_shared<bool>(true);
    struct End {
      std::shared_ptr<bool>& alive;
      ~End() { *alive = false; }
    } end{alive_};
    AskTellOptimizer::run(ctx, rng);
  }
  void initialize(const Bounds& bounds, std::size_t budget, Rng& rng) override {
    dim_ = bounds.size();
    lower_ = bounds.lower;
    upper_ = bounds.upper;
    if (!alive_) alive_ = std::make_shared<bool>(true);
    py::gil_scoped_acquire gil;
    if (py::hasattr(obj_, "initialize"))
      obj_.attr("initialize")(array_of(bounds.lower), array_of(bounds.upper), budget, PyRng(rng, alive_));
  }
  Eigen::MatrixXd ask() override {
    py::gil_scoped_acquire gil;
    const std::string what = "algorithm " + klass_->name + ": ask()";
    const py::object r = obj_.attr("ask")();
    if (r.is_none()) throw InputError(what + " returned None (return an (N x " + std::to_string(dim_) + ") array of points, N >= 1)");
    const Eigen::MatrixXd X = to_columns(array_arg(r, what), what, dim_);
    if (X.cols() == 0) throw InputError(what + " returned no points (return at least one row; a run ends by its budget or converged())");
    for (long i = 0; i < X.cols(); ++i)
      for (long k = 0; k < X.rows(); ++k)
        if (!(X(k, i) >= lower_[static_cast<std::size_t>(k)] && X(k, i) <= upper_[static_cast<std::size_t>(k)]))
          throw InputError(what + ": row " + std::to_string(i) + ", column " + std::to_string(k) + " is " + format_exact(X(k, i)) +
                           ", outside the box [" + format_exact(lower_[static_cast<std::size_t>(k)]) + ", " +
                           format_exact(upper_[static_cast<std::size_t>(k)]) + "] (clip or repair the points)");
    return X;
  }
  void tell(const Eigen::MatrixXd& X, std::span<const double> f, std::span<const double> v) override {
    py::gil_scoped_acquire gil;
    obj_.attr("tell")(rows_of(X), py::array_t<double>(static_cast<py::ssize_t>(f.size()), f.data()),
                      py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()));
  }
  bool converged() const override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(obj_, "converged")) return false;
    const py::object r = obj_.attr("converged")();
    const std::string type = py::str(py::type::of(r).attr("__name__")).cast<std::string>();
    if (!py::isinstance<py::bool_>(r) && type != "bool_")  // Python's or NumPy's bool
      throw InputError("algorithm " + klass_->name + ": converged() returned " + repr_text(r) +
                       " (expected True or False)");
    return r.cast<bool>();
  }

 private:
  const PythonAlgorithmClass* klass_;
  py::object obj_;
  std::map<std::string, std::string> options_;
  std::size_t dim_ = 0;
  std::vector<double> lower_, upper_;
  std::shared_ptr<bool> alive_;
};


void register_algorithm(const std::string& name, py::object cls, const std::string& summary, py::dict defaults, bool constraints) {
  if (name.empty() || name.find_first_of(":,=+ ") != std::string::npos)
    throw InputError("register_algorithm: name " + quote_text(name) + " may not be empty or hold ':', ',', '=', '+' or spaces");
  // Lives as long as the registry once registered (released below); freed if the name is taken.
  auto owner = std::make_unique<PythonAlgorithmClass>(PythonAlgorithmClass{name, cls, {}, constraints});
  PythonAlgorithmClass* klass = owner.get();
  OptimizerEntry e;
  e.name = name;
  e.summary = summary.empty() ? "an algorithm defined in Python" : summary;
  e.origin = "python";
  for (auto item : defaults) {
    const std::string key = py::str(item.first);
    py::object def = py::reinterpret_borrow<py::object>(item.second);
    e.options.push_back(python_option_spec("register_algorithm: option", key, def, "Python option"));
    klass->defaults.emplace_back(key, def);
  }
  e.make = [klass](const std::vector<KeyValue>& kvs) -> std::unique_ptr<Optimizer> {
    py::gil_scoped_acquire gil;
    std::map<std::string, std::string> canonical;
    const py::dict kwargs = python_kwargs(klass->defaults, kvs, "optimizer " + klass->name, &canonical);
    py::object obj = klass->cls(**kwargs);
    return std::make_unique<PythonAlgorithm>(klass, std::move(obj), std::move(canonical));
  };
  OptimizerRegistry::global().add(std::move(e));
  owner.release();
}

// ---------------------------------------------------------------------------------------------
// Problems and optimizers by spec.
struct ProblemHandle {
  std::shared_ptr<Problem> p;
  bool python = false;
};

ProblemHandle make_problem(py::object spec_or_object) {
  if (py::isinstance<py::str>(spec_or_object)) {
    const std::string spec = py::cast<std::string>(spec_or_object);
    return {std::shared_ptr<Problem>(ProblemRegistry::global().make(spec)), false};
  }
  return {std::shared_ptr<Problem>(make_python_problem(spec_or_object)), true};
}

struct OptimizerHandle {
  std::string name;
  std::vector<KeyValue> options;
  std::unique_ptr<Optimizer> build() const { return OptimizerRegistry::global().make(name, options); }
};

OptimizerHandle make_optimizer(const std::string& spec, py::kwargs kwargs) {
  auto [name, kvs] = OptimizerRegistry::split_spec(spec);
  for (auto item : kwargs) {
    py::object v = py::reinterpret_borrow<py::object>(item.second);
    kvs.push_back({std::string(py::str(item.first)), option_text(v)});
  }
  OptimizerHandle h{name, kvs};
  h.build();  // an unknown name or option fails here
  return h;
}

py::dict report_dict(const PointReport& r) {
  py::dict d;
  d["status"] = r.status;
  py::dict metrics, parameters, series;
  for (const auto& m : r.metrics) metrics[py::str(m.name)] = m.value;
  for (const auto& m : r.parameters) parameters[py::str(m.name)] = m.value;
  for (std::size_t s = 0; s < r.series.size(); ++s) {
    const TimeSeries& t = r.series[s];
    py::dict cols;
    for (std::size_t c = 0; c < t.channels().size(); ++c) {
      py::array_t<double> a(static_cast<py::ssize_t>(t.rows()));
      auto w = a.mutable_unchecked<1>();
      for (std::size_t i = 0; i < t.rows(); ++i) w(static_cast<py::ssize_t>(i)) = t.at(i, c);
      cols[py::str(t.channels()[c])] = a;
    }
    series[py::str(r.series_names[s])] = cols;
  }
  d["metrics"] = metrics;
  d["parameters"] = parameters;
  d["series"] = series;
  return d;
}

// ---------------------------------------------------------------------------------------------
// A run's outcome: the RunResult and, as the CLI writes them, its result.json and trace.csv.
struct PyResult {
  RunResult r;
  std::string result_json, trace_csv, directory, text;
};

PyResult tune(const ProblemHandle& problem, const OptimizerHandle& optimizer, const py::object& budget_arg, const py::object& seed_arg,
              const py::object& threads_arg_, std::optional<std::string> out, const py::object& run_arg, std::optional<double> target,
              std::optional<double> max_seconds, bool quiet) {
  // The CLI's bounds, checked before anything is made.
  const std::uint64_t budget = uint_arg(budget_arg, "budget", 1, kMaxBudget);
  const std::uint64_t seed = uint_arg(seed_arg, "seed", 0, std::numeric_limits<std::uint64_t>::max());
  const std::uint64_t run = uint_arg(run_arg, "run", 0, std::numeric_limits<std::uint64_t>::max());
  const int threads = static_cast<int>(uint_arg(threads_arg_, "threads", 0, kMaxThreads));
  if (out) check_path_text(*out, "out");
  return interruptible([&] {
    PyResult res;
    std::ostringstream text;
    const auto opt = optimizer.build();
    if (out) {
      suites::RunRequest req;
      req.problem = problem.p->spec();
      req.optimizer = optimizer.name;
      req.options = optimizer.options;
      req.max_evals = budget;
      req.target = target;
      req.max_seconds = max_seconds;
      req.seed = seed;
      req.run = run;
      req.threads = threads;
      req.out = *out;
      req.quiet = quiet;
      // A registry problem is rebuilt from its spec exactly as `gaintune tune` builds it.
      results::RunExtras extra;
      res.r = suites::execute_run_result(req, text, problem.python ? problem.p.get() : nullptr, opt.get(), &extra);
      res.directory = std::filesystem::absolute(*out).lexically_normal().string();
      res.result_json = results::result_json(res.r, extra).dump(1) + "\n";  // the bytes write_run wrote
      res.trace_csv = results::trace_csv(res.r);
    } else {
      RunOptions ro;
      ro.seed = seed;
      ro.run = run;
      ro.threads = resolve_threads(static_cast<std::uint64_t>(threads));
      if (!quiet) ro.progress = suites::stderr_progress("tune " + opt->name());
      res.r = minimize(*problem.p, *opt, Budget{budget, target, max_seconds}, ro);
      text << res.r.brief() << "\n";
    }
    if (!out) {  // the files the CLI would write
      const results::RunExtras extra = suites::run_extra(*problem.p, res.r, text);
      res.result_json = results::result_json(res.r, extra).dump(1) + "\n";
      res.trace_csv = results::trace_csv(res.r);
    }
    res.text = text.str();
    return res;
  });
}

// A built-in (or registered) algorithm stepped from Python.
class Stepper {
 public:
  Stepper(const ProblemHandle& problem, const OptimizerHandle& optimizer, std::uint64_t budget, std::uint64_t seed, std::uint64_t run)
      : problem_(problem), opt_(optimizer.build()), rng_(derive_seed(seed, run, Stream::optimizer)) {
    start(budget);
  }
  /// AskTell(problem, optimizer, budget, seed=1, run=0, **options): keywords past these are
  /// the optimizer's options (as Optimizer(spec, **options)); an unknown one is refused by it.
  static std::unique_ptr<Stepper> make(const py::object& problem, const py::object& optimizer, const py::object& budget,
                                       const py::object& seed, const py::object& run, const py::kwargs& options);

 private:
  void start(std::uint64_t budget) {
    at_ = dynamic_cast<AskTellOptimizer*>(opt_.get());
    if (!at_)
      throw InputError("optimizer " + opt_->name() + ": drives its own loop (no ask/tell); use gaintune.tune, or one of the population methods");
    check_run(*problem_.p, *opt_, Budget{budget, std::nullopt, std::nullopt}, kDefaultMaxMemoryBytes);
    at_->set_objectives(problem_.p->objective_count());
    at_->initialize(problem_.p->bounds(), budget, rng_);
  }

 public:
  py::array_t<double> ask() {
    last_ = at_->ask();
    return rows_of(last_);
  }
  void tell(const py::object& X_arg, const py::object& f_arg, const py::object& v_arg) {
    const Array X = array_arg(X_arg, "tell: X"), f = array_arg(f_arg, "tell: f");
    const bool has_v = !v_arg.is_none();
    const Array v = has_v ? array_arg(v_arg, "tell: v") : Array(0);
    const Eigen::MatrixXd cols = to_columns(X, "tell: X", problem_.p->dimension());
    if (cols.cols() != last_.cols() || cols != last_) throw InputError("tell: X must be the points of the last ask(), in order");
    const auto n = static_cast<std::size_t>(cols.cols());
    std::vector<double> vv(n, 0.0);
    if (has_v) {
      if (v.ndim() != 1 || static_cast<std::size_t>(v.size()) != n) throw InputError("tell: v must hold one violation per point");
      std::copy(v.data(), v.data() + n, vv.begin());
    }
    const std::size_t m = problem_.p->objective_count();
    if (m > 1) {  // a front: f is (N x objectives), one row per point (as evaluate_objectives gives)
      if (f.ndim() != 2 || static_cast<std::size_t>(f.shape(0)) != n || static_cast<std::size_t>(f.shape(1)) != m)
        throw InputError("tell: f must be an (" + std::to_string(n) + " x " + std::to_string(m) + ") array: one row of objectives per point");
      Eigen::MatrixXd F(static_cast<long>(m), static_cast<long>(n));
      auto r = f.unchecked<2>();
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < m; ++k) {
          const double x = r(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k));
          F(static_cast<long>(k), static_cast<long>(i)) = std::isnan(x) ? std::numeric_limits<double>::infinity() : x;  // as the context does
        }
      at_->tell_objectives(cols, F, vv);
      return;
    }
    std::vector<double> fv(static_cast<std::size_t>(f.size()));
    if (f.ndim() != 1 || fv.size() != n) throw InputError("tell: f must hold one value per point (" + std::to_string(n) + ")");
    std::copy(f.data(), f.data() + n, fv.begin());
    for (double x : fv)
      if (std::isnan(x)) throw InputError("tell: f holds nan (use a finite penalty)");
    at_->tell(cols, fv, vv);
  }
  bool converged() const { return at_->converged(); }

 private:
  ProblemHandle problem_;
  std::unique_ptr<Optimizer> opt_;
  AskTellOptimizer* at_;
  Rng rng_;
  Eigen::MatrixXd last_;
};

std::unique_ptr<Stepper> Stepper::make(const py::object& problem_given, const py::object& optimizer, const py::object& budget,
                                       const py::object& seed, const py::object& run, const py::kwargs& options) {
  // A gaintune.Problem, a spec string or an object defining a problem, as tune() takes them.
  const ProblemHandle problem = py::isinstance<ProblemHandle>(problem_given) ? problem_given.cast<ProblemHandle>() : make_problem(problem_given);
  OptimizerHandle h = py::isinstance<OptimizerHandle>(optimizer) ? optimizer.cast<OptimizerHandle>()
                                                                  : make_optimizer(py::str(optimizer).cast<std::string>(), py::kwargs());
  if (!py::isinstance<py::str>(optimizer) && !py::isinstance<OptimizerHandle>(optimizer))
    throw InputError("AskTell: optimizer: expected a spec string or a gaintune.Optimizer");
  if (options.size() > 0) {
    for (auto item : options) h.options.push_back({std::string(py::str(item.first)), option_text(py::reinterpret_borrow<py::object>(item.second))});
    h.build();  // an unknown keyword is an unknown option of the optimizer: its one-line error
  }
  return std::make_unique<Stepper>(problem, h, uint_arg(budget, "AskTell: budget", 1, kMaxBudget),
                                   uint_arg(seed, "AskTell: seed", 0, std::numeric_limits<std::uint64_t>::max()),
                                   uint_arg(run, "AskTell: run", 0, std::numeric_limits<std::uint64_t>::max()));
}

std::string rows_json(const std::vector<nlohmann::ordered_json>& rows) {
  nlohmann::ordered_json doc = rows;
  return doc.dump();
}

analysis::Alternative parse_alternative(const std::string& a) {
  if (a == "two-sided") return analysis::Alternative::two_sided;
  if (a == "less") return analysis::Alternative::less;
  if (a == "greater") return analysis::Alternative::greater;
  throw InputError("alternative: " + quote_text(a) + " not allowed (allowed: two-sided, less, greater)");
}

std::vector<double> sample(const Array& a, const std::string& what) {
  if (a.ndim() != 1 || a.size() < 1) throw InputError(what + ": expected a non-empty vector of numbers");
  return to_vector(a, what, static_cast<std::size_t>(a.size()));
}

/// Errors as Python exceptions, the random streams.
void bind_basics(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Interrupted&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "interrupted");
    }
  });

  py::class_<PyRng>(m, "Rng", "A random stream (mt19937_64 with the project's portable transforms; core/rng.hpp)")
      .def(py::init(&PyRng::from), py::arg("seed"))
      .def("uniform", [](PyRng& r) { return r.get().uniform(); }, "uniform in [0, 1)")
      .def("uniform", [](PyRng& r, double lo, double hi) { return r.get().uniform(lo, hi); }, py::arg("lo"), py::arg("hi"))
      .def(
          "uniform_rows",
          [](PyRng& r, const Array& lo, const Array& hi, const py::object& n_given) {
            const auto d = static_cast<std::size_t>(lo.size());
            // At most 10^8 numbers (800 MB): a larger request is a mistake, not a MemoryError.
            const auto n = static_cast<std::size_t>(uint_arg(n_given, "uniform_rows: n", 0, 100000000 / std::max<std::size_t>(d, 1)));
            const auto l = to_vector(lo, "uniform_rows: lower", d), u = to_vector(hi, "uniform_rows: upper", d);
            py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(d)});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < n; ++i)
              for (std::size_t k = 0; k < d; ++k) w(i, k) = r.get().uniform(l[k], u[k]);
            return out;
          },
          py::arg("lower"), py::arg("upper"), py::arg("n"), "n points uniform in the box, drawn row by row (as the random search draws)")
      .def("normal", [](PyRng& r) { return r.get().normal(); })
      .def("below", [](PyRng& r, const py::object& n_given) {
        const std::uint64_t n = uint_arg(n_given, "below: n", 1, std::numeric_limits<std::uint64_t>::max());
        return r.get().below(n);
      })
      .def("next", [](PyRng& r) { return r.get().next(); });
  m.def("derive_seed", [](const py::object& master, const py::object& run, const py::object& stream) {
          const auto u = [](const py::object& v, const char* what) { return uint_arg(v, what, 0, std::numeric_limits<std::uint64_t>::max()); };
          return derive_seed(u(master, "derive_seed: master"), u(run, "derive_seed: run"), u(stream, "derive_seed: stream"));
        },
        py::arg("master"), py::arg("run"), py::arg("stream"));
  m.attr("STREAM_OPTIMIZER") = static_cast<std::uint64_t>(Stream::optimizer);

}

/// gaintune.Problem: specs and Python problems.
void bind_problem(py::module_& m) {
  py::class_<ProblemHandle>(m, "Problem")
      .def(py::init(&make_problem), py::arg("spec"))
      .def_property_readonly("spec", [](const ProblemHandle& h) { return h.p->spec(); })
      .def_property_readonly("name", [](const ProblemHandle& h) { return h.p->name(); })
      .def_property_readonly("dimension", [](const ProblemHandle& h) { return h.p->dimension(); })
      .def_property_readonly("bounds", [](const ProblemHandle& h) { return py::make_tuple(array_of(h.p->bounds().lower), array_of(h.p->bounds().upper)); })
      .def_property_readonly("variable_names", [](const ProblemHandle& h) { return h.p->variable_names(); })
      .def_property_readonly("constraint_count", [](const ProblemHandle& h) { return h.p->constraint_count(); })
      .def_property_readonly("constraint_names", [](const ProblemHandle& h) { return h.p->constraint_names(); })
      .def_property_readonly("objective_count", [](const ProblemHandle& h) { return h.p->objective_count(); })
      .def_property_readonly("objective_names", [](const ProblemHandle& h) { return h.p->objective_names(); })
      .def_property_readonly("reference_objectives", [](const ProblemHandle& h) { return h.p->reference_objectives(); })
      .def_property_readonly("has_report", [](const ProblemHandle& h) { return h.p->reporter() != nullptr; })
      .def_property_readonly("metric_names", [](const ProblemHandle& h) {
        return h.p->reporter() ? h.p->reporter()->metric_names() : std::vector<std::string>{};
      })
      .def_property_readonly("reference_points", [](const ProblemHandle& h) {
        py::dict d;
        for (const auto& r : h.p->reference_points()) d[py::str(r.name)] = array_of(r.x);
        return d;
      })
      .def("evaluate", [](const ProblemHandle& h, const py::object& x) {
        const auto v = to_vector(array_arg(x, "evaluate: x"), "evaluate: x", h.p->dimension());
        py::gil_scoped_release release;
        return h.p->evaluate(v);
      }, py::arg("x"))
      .def("constraints", [](const ProblemHandle& h, const py::object& x) {
        const auto v = to_vector(array_arg(x, "constraints: x"), "constraints: x", h.p->dimension());
        std::vector<double> c(h.p->constraint_count());
        {
          py::gil_scoped_release release;
          if (!c.empty()) h.p->evaluate_constrained(v, c);
        }
        return array_of(c);
      }, py::arg("x"))
      .def("evaluate_objectives", [](const ProblemHandle& h, const py::object& x) {
        const auto v = to_vector(array_arg(x, "evaluate_objectives: x"), "evaluate_objectives: x", h.p->dimension());
        std::vector<double> f(h.p->objective_count()), c(h.p->constraint_count());
        {
          py::gil_scoped_release release;
          h.p->evaluate_objectives(v, f, c);
        }
        return array_of(f);
      }, py::arg("x"))
      .def("evaluate_batch", [](const ProblemHandle& h, const py::object& X, const py::object& threads_given) {
        const int threads = threads_arg(threads_given, "evaluate_batch: threads");
        const Eigen::MatrixXd cols = to_columns(array_arg(X, "evaluate_batch: X"), "evaluate_batch: X", h.p->dimension());
        const auto n = static_cast<std::size_t>(cols.cols());
        std::vector<double> f(n), v(h.p->constraint_count() ? n : 0);
        std::vector<unsigned char> done(n, 0);
        BatchControl control;
        control.threads = threads;
        {
          py::gil_scoped_release release;
          h.p->evaluate_costs(cols, f, v, done, control);
        }
        return array_of(f);
      }, py::arg("X"), py::arg("threads") = 1)
      .def("report", [](const ProblemHandle& h, const py::object& x, const py::object& every_given, bool series) {
        if (!h.p->reporter()) throw InputError("report: problem " + h.p->name() + " has no point report (closed loops do)");
        const auto every = static_cast<std::size_t>(uint_arg(every_given, "report: every", 1, 1000000000));  // simulate's --every
        const auto v = to_vector(array_arg(x, "report: x"), "report: x", h.p->dimension());
        PointReport r;
        {
          py::gil_scoped_release release;
          r = h.p->reporter()->report(v, every, series);
        }
        return report_dict(r);
      }, py::arg("x"), py::arg("every") = 1, py::arg("series") = true);

}

/// Optimizers, ask/tell, run results and tune.
void bind_runs(py::module_& m) {
  py::class_<OptimizerHandle>(m, "Optimizer")
      .def(py::init(&make_optimizer), py::arg("spec"))
      .def_property_readonly("name", [](const OptimizerHandle& h) { return h.name; })
      .def_property_readonly("spec", [](const OptimizerHandle& h) { return h.build()->spec(); })
      .def_property_readonly("options", [](const OptimizerHandle& h) { return h.build()->options(); });

  py::class_<Stepper>(m, "AskTell")
      .def(py::init(&Stepper::make), py::arg("problem"), py::arg("optimizer"), py::arg("budget"), py::arg("seed") = 1,
           py::arg("run") = 0)
      .def("ask", &Stepper::ask)
      .def("tell", &Stepper::tell, py::arg("X"), py::arg("f"), py::arg("v") = py::none())
      .def_property_readonly("converged", &Stepper::converged);

  py::class_<PyResult>(m, "RunResult")
      .def_property_readonly("algorithm", [](const PyResult& r) { return r.r.algorithm; })
      .def_property_readonly("optimizer", [](const PyResult& r) { return r.r.optimizer_spec; })
      .def_property_readonly("problem", [](const PyResult& r) { return r.r.problem; })
      .def_property_readonly("variable_names", [](const PyResult& r) { return r.r.variable_names; })
      .def_property_readonly("seed", [](const PyResult& r) { return r.r.seed; })
      .def_property_readonly("run", [](const PyResult& r) { return r.r.run; })
      .def_property_readonly("best_x", [](const PyResult& r) { return array_of(r.r.best_x); })
      .def_property_readonly("best_f", [](const PyResult& r) { return r.r.best_f; })
      .def_property_readonly("best_violation", [](const PyResult& r) { return r.r.best_violation; })
      .def_property_readonly("evaluations", [](const PyResult& r) { return r.r.evaluations; })
      .def_property_readonly("stop", [](const PyResult& r) { return to_string(r.r.stop); })
      .def_property_readonly("stop_detail", [](const PyResult& r) { return r.r.stop_detail; })
      .def_property_readonly("notes", [](const PyResult& r) { return r.r.notes; })
      .def_property_readonly("seconds", [](const PyResult& r) { return r.r.seconds; })
      .def_property_readonly("hypervolume", [](const PyResult& r) { return r.r.hypervolume; })
      .def_property_readonly("trace_evals", [](const PyResult& r) {
        py::array_t<std::uint64_t> a(static_cast<py::ssize_t>(r.r.trace.size()));
        for (std::size_t i = 0; i < r.r.trace.size(); ++i) a.mutable_at(i) = r.r.trace[i].evals;
        return a;
      })
      .def_property_readonly("trace_best_f", [](const PyResult& r) {
        std::vector<double> v;
        for (const auto& t : r.r.trace) v.push_back(t.best_f);
        return array_of(v);
      })
      .def_property_readonly("trace_violation", [](const PyResult& r) {
        std::vector<double> v;
        for (const auto& t : r.r.trace) v.push_back(t.violation);
        return array_of(v);
      })
      .def_property_readonly("archive_f", [](const PyResult& r) {
        std::vector<std::vector<double>> f;
        for (const auto& e : r.r.archive) f.push_back(e.f);
        return f;
      })
      .def_property_readonly("archive_x", [](const PyResult& r) {
        std::vector<std::vector<double>> x;
        for (const auto& e : r.r.archive) x.push_back(e.x);
        return x;
      })
      .def_property_readonly("directory", [](const PyResult& r) { return r.directory.empty() ? py::object(py::none()) : py::object(py::str(r.directory)); })
      .def_property_readonly("text", [](const PyResult& r) { return r.text; })
      .def("_result_json", [](const PyResult& r) { return r.result_json; })
      .def("_trace_csv", [](const PyResult& r) { return r.trace_csv; })
      .def("__repr__", [](const PyResult& r) { return "<gaintune.RunResult " + r.r.brief() + ">"; });

  m.def("tune", &tune, py::arg("problem"), py::arg("optimizer"), py::arg("budget"), py::arg("seed") = 1, py::arg("threads") = 1,
        py::arg("out") = py::none(), py::arg("run") = 0, py::arg("target") = py::none(), py::arg("max_seconds") = py::none(),
        py::arg("quiet") = false);

  m.def("register_problem", &gaintune::python::register_problem, py::arg("name"), py::arg("factory"), py::arg("summary") = "",
        py::arg("params") = py::dict());
  m.def("register_algorithm", &register_algorithm, py::arg("name"), py::arg("cls"), py::arg("summary") = "",
        py::arg("options") = py::dict(), py::arg("constraints") = false);
}

/// The registries, plugins and process-wide switches.
void bind_registry(py::module_& m) {
  m.def("load_plugin", [](const std::string& path) { return load_plugin(path); }, py::arg("path"));
  m.def("optimizers", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto* e : OptimizerRegistry::global().entries()) out.emplace_back(e->name, e->summary);
    return out;
  });
  m.def("problems", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto* e : ProblemRegistry::global().entries()) out.emplace_back(e->name, e->summary);
    return out;
  });
  m.def("canonical_problem", [](const std::string& spec) { return ProblemRegistry::global().canonical(spec); });
  m.def("set_simd", [](const std::string& path) {
    closed_loop::set_simd_path(path.empty() ? std::nullopt : std::optional(closed_loop::parse_simd_path(path, "set_simd")));
  }, py::arg("path"));
  m.def("simd", [] { return closed_loop::to_string(closed_loop::simd_path()); });
  m.def("set_capping", [](bool on) { set_default_capping(on); }, py::arg("on"));

}

/// Suites, reports and result rows (the suite library).
void bind_suites(py::module_& m) {
  m.def("run_suite", [](const std::string& path, std::optional<std::string> out, bool resume, const py::object& threads_given,
                        const py::object& pool_given, bool quiet) {
    // The CLI's bounds (gaintune run --threads, --pool), before anything is made.
    const int threads = static_cast<int>(uint_arg(threads_given, "run_suite: threads", 0, kMaxThreads));
    const int pool = static_cast<int>(uint_arg(pool_given, "run_suite: pool", 1, 256));
    if (out) check_path_text(*out, "run_suite: out");
    return interruptible([&] {
      const suites::Suite suite = suites::load_suite(path);
      suites::RunnerOptions o;
      o.out = out.value_or("");
      o.threads = threads;
      o.pool = pool;
      o.resume = resume;
      o.quiet = quiet;
      o.command_line = "python: gaintune.run_suite(" + path + ")";
      std::ostringstream text;
      const int status = suites::run_suite(suite, o, text);
      if (status != 0) throw std::runtime_error("run_suite: the runner exited with status " + std::to_string(status));
      return std::filesystem::absolute(o.out.empty() ? suite.output : o.out).lexically_normal().string();
    });
  }, py::arg("path"), py::arg("out") = py::none(), py::arg("resume") = true, py::arg("threads") = 0, py::arg("pool") = 16,
     py::arg("quiet") = false);
  m.def("report", [](const std::string& dir, std::optional<std::string> out, bool quiet) {
    return interruptible([&] {
      std::ostringstream text;
      suites::run_report(dir, out.value_or(""), "", quiet, text);
      return text.str();
    });
  }, py::arg("dir"), py::arg("out") = py::none(), py::arg("quiet") = true);
  m.def("_rows", [](const std::string& dir, const std::string& study, bool traces) {
    std::string text;
    {
      py::gil_scoped_release release;
      const auto abs = std::filesystem::absolute(dir).lexically_normal();
      check_real_directory(abs, "results");
      const suites::SuiteOutput output = suites::read_suite_output(abs, "results");
      if (traces) text = rows_json(suites::trace_rows(output));
      else text = rows_json(study.empty() ? suites::run_rows(output) : suites::study_rows(abs, output, study));
    }
    return text;
  }, py::arg("dir"), py::arg("study") = "", py::arg("traces") = false);

}

/// The report's statistics on user samples.
void bind_statistics(py::module_& m) {
  // Statistics (analysis/statistics.hpp): the report's tests on user samples.
  m.def("mann_whitney_u", [](const Array& x, const Array& y, const std::string& alternative) {
    const auto r = analysis::mann_whitney_u(sample(x, "x"), sample(y, "y"), parse_alternative(alternative));
    return py::make_tuple(r.statistic, r.pvalue, r.exact);
  }, py::arg("x"), py::arg("y"), py::arg("alternative") = "two-sided");
  m.def("wilcoxon", [](const Array& d, const std::string& alternative) {
    const auto r = analysis::wilcoxon_signed_rank(sample(d, "d"), parse_alternative(alternative));
    return py::make_tuple(r.statistic, r.pvalue, r.exact);
  }, py::arg("d"), py::arg("alternative") = "two-sided");
  m.def("_compare_samples", [](const py::object& x, const py::object& y, bool paired) {
    // The report's comparison itself (analysis/report.hpp): +inf stands for a run without a
    // feasible point (it ranks worst), NaN is refused.
    auto costs = [](const py::object& v, const std::string& what) {
      const Array a = array_arg(v, what);
      if (a.ndim() != 1 || a.size() < 1) throw InputError(what + ": expected a non-empty vector of costs");
      std::vector<double> out(a.data(), a.data() + a.size());
      for (std::size_t i = 0; i < out.size(); ++i)
        if (std::isnan(out[i]) || out[i] == -std::numeric_limits<double>::infinity())
          throw InputError(what + ": entry " + std::to_string(i) + " is " + format_exact(out[i]) + " (finite costs, or +inf for a failed run)");
      return out;
    };
    const auto a = costs(x, "compare: x"), b = costs(y, "compare: y");
    if (paired && a.size() != b.size())
      throw InputError("compare: paired samples must have the same length (x: " + std::to_string(a.size()) + ", y: " +
                       std::to_string(b.size()) + ")");
    return analysis::compare_samples(a, b, paired).dump();
  }, py::arg("x"), py::arg("y"), py::arg("paired") = false);
  m.def("a12", [](const Array& x, const Array& y) { return analysis::vargha_delaney_a12(sample(x, "x"), sample(y, "y")); },
        py::arg("x"), py::arg("y"));
  m.def("a12_magnitude", &analysis::a12_magnitude, py::arg("a12"));
  m.def("holm", [](const Array& p) { return analysis::holm_adjust(sample(p, "p")); }, py::arg("p"));
  m.def("bootstrap_median_interval", [](const Array& x, const py::object& seed_given, double level, const py::object& resamples_given) {
    if (!(level > 0.0 && level < 1.0)) throw InputError("level: must be in (0, 1)");
    const std::uint64_t seed = uint_arg(seed_given, "seed", 0, std::numeric_limits<std::uint64_t>::max());
    const auto resamples = static_cast<std::size_t>(uint_arg(resamples_given, "resamples", 1, 10000000));
    const auto r = analysis::bootstrap_median_interval(sample(x, "x"), seed, level, resamples);
    return py::make_tuple(r.low, r.high);
  }, py::arg("x"), py::arg("seed") = 1, py::arg("level") = 0.95, py::arg("resamples") = 2000);
  m.def("friedman", [](const std::vector<std::vector<double>>& table) {
    try {
      const auto r = analysis::friedman(table);
      py::dict d;
      d["chi2"] = r.chi2;
      d["pvalue"] = r.pvalue;
      d["iman_davenport_f"] = r.iman_davenport_f;
      d["f_pvalue"] = r.f_pvalue;
      d["mean_ranks"] = r.mean_ranks;
      return d;
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("friedman: ") + e.what());
    }
  }, py::arg("table"));
}

}  // namespace

PYBIND11_MODULE(_gaintune, m) {
  m.doc() = "gaintune's native module (use the package: import gaintune)";
  bind_basics(m);
  bind_problem(m);
  bind_runs(m);
  bind_registry(m);
  bind_suites(m);
  bind_statistics(m);
}
