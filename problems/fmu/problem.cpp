// The problem family `fmu:` (docs/fmu.md): an FMI 2.0 FMU simulated by co-simulation (its own
// fmi2DoStep at the communication step) or model exchange (its derivatives integrated by
// gaintune's fixed-step RK4, time events hit exactly), with FMU parameters tuned, outputs scored
// (final, max, min, and against a target CSV), and optionally a PID block of the linear loop
// (problems/linear_loop/loop_step.hpp) closing a loop around the FMU from one output to one input.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/options.hpp"
#include "core/parse.hpp"
#include "core/registry.hpp"
#include "problems/closed_loop/metrics.hpp"
#include "problems/closed_loop/penalty.hpp"
#include "problems/closed_loop/problem.hpp"
#include "problems/fmu/fmu.hpp"
#include "problems/fmu/supervisor.hpp"
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/loop_metrics.hpp"
#include "problems/linear_loop/loop_step.hpp"

namespace gaintune::fmu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Said where a variable is not Real: the FMI 2.0 types gaintune reads.
constexpr const char* kRealOnly = " (gaintune reads Real variables only: Integer, Boolean, String and Enumeration ones are not supported)";

struct FmuSpec {
  std::string path, interface = "auto", start = "auto", stop = "auto", step = "auto";
  std::string tune, set, target, record, cost;
  std::string controller = "none", input, output;
  double setpoint = 1.0, load = 1.0, N = 10.0, b = 1.0;
  double kp_max = 0.0, ki_max = 0.0, kd_max = 0.0, u_max = 0.0, rate_max = 0.0, tt = -1.0, settle_band = 0.02, timeout = 0.0;

  static const OptionTable<FmuSpec>& table() {
    static const auto t = [] {
      auto t = OptionTable<FmuSpec>("problem fmu");
      t.path("path", &FmuSpec::path, "the FMU: an FMI 2.0 .fmu file (co-simulation or model exchange, a linux64 binary)")
            .choice("interface", &FmuSpec::interface, {"auto", "cs", "me"},
                    "cs: the FMU's own fmi2DoStep at each step; me: its derivatives by gaintune's RK4; auto: cs when offered")
            .text("start", &FmuSpec::start, "start time, s (auto: the DefaultExperiment's startTime, else 0)")
            .text("stop", &FmuSpec::stop, "stop time, s (auto: the DefaultExperiment's stopTime)")
            .text("step", &FmuSpec::step, "communication / integration step, s (auto: the DefaultExperiment's stepSize)")
            .text("tune", &FmuSpec::tune,
                  "FMU parameters to tune, NAME:LO:HI joined by + (NAME alone: the bounds from the XML's min and max)")
            .text("set", &FmuSpec::set, "FMU parameters (or inputs) given fixed values, NAME:VALUE joined by + (the rest keep their start values)")
            .path("target", &FmuSpec::target, "a CSV to fit: a time column, then columns named like the FMU's variables (calibration)")
            .text("record", &FmuSpec::record, "local variables to record and score too (outputs always are), joined by +")
            .text("cost", &FmuSpec::cost, "the metric minimised (default: mse with a target, iae_setpoint with a controller)")
            .choice("controller", &FmuSpec::controller, {"none", "pi", "pid"},
                    "a PI/PID block of the linear loop from output= to input= (docs/lti.md): its gains kp, ki (, kd) are tuned too")
            .text("input", &FmuSpec::input, "controller: the FMU input it drives (a Real input)")
            .text("output", &FmuSpec::output, "controller: the FMU output it measures")
            .real("setpoint", &FmuSpec::setpoint, -1e9, 1e9, "controller: the set-point step, from the initial output")
            .real("load", &FmuSpec::load, -1e9, 1e9, "controller: the load step added to the input (a second run)");
      linear_loop::add_law_options(t, &FmuSpec::N, &FmuSpec::b, "controller: ")
            .real("kp_max", &FmuSpec::kp_max, 0.0, 1e12, "controller: upper bound of kp (required)")
            .real("ki_max", &FmuSpec::ki_max, 0.0, 1e12, "controller: upper bound of ki (required)")
            .real("kd_max", &FmuSpec::kd_max, 0.0, 1e12, "controller=pid: upper bound of kd (required)");
      linear_loop::add_actuator_options(t, &FmuSpec::u_max, &FmuSpec::rate_max, &FmuSpec::tt, "controller: ")
            .real("settle_band", &FmuSpec::settle_band, 1e-6, 0.5, "controller: settling band, fraction of the set-point step")
            .real("timeout", &FmuSpec::timeout, 0.0, 1e6,
                  "seconds one evaluation may spend inside the FMU before gaintune stops with status 2 (0 = no limit; docs/fmu.md)");
      return t;
    }();
    return t;
  }
};

/// A metric name from a variable name: every character other than a letter, digit or _ becomes _.
std::string metric_safe(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return s;
}

/// The items of a '+'-joined spec list; none for an empty value.
std::vector<std::string> list_items(const std::string& text) { return text.empty() ? std::vector<std::string>{} : split_list(text); }

/// "auto" or a finite number.
std::optional<double> auto_or_number(const std::string& text, const std::string& key) {
  if (text == "auto") return std::nullopt;
  const double v = parse_double(text, "problem fmu: " + key);
  if (!std::isfinite(v)) throw InputError("problem fmu: " + key + ": " + quote_text(text) + " must be a finite number or auto");
  return v;
}

/// The target CSV: a time column, then columns named like variables.
struct Target {
  std::vector<std::string> columns;  // variable names
  std::vector<double> t;
  std::vector<std::vector<double>> values;  // values[column][row]
};
/// The most bytes a target CSV may have (docs/fmu.md, "Limits").
constexpr std::uintmax_t kMaxTargetBytes = std::uintmax_t{64} << 20;

Target read_target(const std::string& path) {
  const std::string file = quote_path(path);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError("problem fmu: target: " + file + ": no such file");
  if (std::filesystem::is_directory(status)) throw InputError("problem fmu: target: " + file + " is a directory, not a CSV file");
  if (!std::filesystem::is_regular_file(status))
    throw InputError("problem fmu: target: " + file + " is not a regular file (a FIFO, device or socket?); give a CSV file");
  if (std::filesystem::file_size(path, ec) > kMaxTargetBytes)
    throw InputError("problem fmu: target: " + file + " is larger than 64 MiB (the limit of a target CSV)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("problem fmu: target: " + file + " cannot be read");
  Target tg;
  std::string line;
  std::size_t n = 0;
  if (in.peek() == 0xEF) {  // a UTF-8 byte-order mark (spreadsheets write one)
    char bom[3] = {};
    in.read(bom, 3);
    if (std::string(bom, 3) != "\xEF\xBB\xBF") in.seekg(0);
  }
  auto cells = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) {
      c.erase(0, c.find_first_not_of(" \t\r"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      out.push_back(c);
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto c = cells(line);
    if (tg.columns.empty() && tg.t.empty() && !tg.values.size()) {
      if (c.size() < 2) throw InputError("problem fmu: target: " + file + ":" + std::to_string(n) + ": the header needs a time column and at least one variable");
      tg.columns.assign(c.begin() + 1, c.end());
      tg.values.assign(tg.columns.size(), {});
      continue;
    }
    if (c.size() != tg.columns.size() + 1)
      throw InputError("problem fmu: target: " + file + ":" + std::to_string(n) + ": " + std::to_string(c.size()) + " values, " +
                       std::to_string(tg.columns.size() + 1) + " expected");
    std::vector<double> row;
    for (const std::string& v : c) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(d))
        throw InputError("problem fmu: target: " + file + ":" + std::to_string(n) + ": " + quote_text(v) + " is not a finite number");
      row.push_back(d);
    }
    if (!tg.t.empty() && !(row[0] > tg.t.back()))
      throw InputError("problem fmu: target: " + file + ":" + std::to_string(n) + ": time " + format_exact(row[0]) +
                       " does not increase (the previous row has " + format_exact(tg.t.back()) + ")");
    tg.t.push_back(row[0]);
    for (std::size_t j = 0; j < tg.columns.size(); ++j) tg.values[j].push_back(row[j + 1]);
  }
  if (tg.columns.empty()) throw InputError("problem fmu: target: " + file + " is empty (a header: time, then variable names)");
  if (tg.t.empty()) throw InputError("problem fmu: target: " + file + " has a header but no rows");
  return tg;
}

/// An FMU status that ends a run: the failing function, the time and the FMU's message.
struct FmuFailure {
  std::string function;
  double t;
  std::string message;
};

class FmuProblem final : public closed_loop::ClosedLoopProblem {
 public:
  explicit FmuProblem(const FmuSpec& spec) : spec_(spec), archive_(std::make_unique<Archive>(spec.path, "problem fmu")) {
    const ModelDescription& m = archive_->model();
    const std::string file = quote_path(archive_->file());
    // The interface.
    const bool cs = !m.cs_identifier.empty(), me = !m.me_identifier.empty();
    if (spec.interface == "cs" && !cs) throw InputError("problem fmu: interface=cs: " + file + " offers model exchange only (interface=me)");
    if (spec.interface == "me" && !me) throw InputError("problem fmu: interface=me: " + file + " offers co-simulation only (interface=cs)");
    type_ = spec.interface == "me" || (spec.interface == "auto" && !cs) ? fmi2::ModelExchange : fmi2::CoSimulation;
    if (type_ == fmi2::ModelExchange && m.event_indicators > 0)
      throw InputError("problem fmu: interface=me: " + file + " declares " + std::to_string(m.event_indicators) +
                       " event indicators (state events), which gaintune's integrator does not locate; use interface=cs if the FMU offers it");
    // The experiment.
    start_ = auto_or_number(spec.start, "start").value_or(m.start_time.value_or(0.0));
    const auto stop = auto_or_number(spec.stop, "stop");
    if (!stop && !m.stop_time) throw InputError("problem fmu: stop: " + file + " has no DefaultExperiment stopTime: give stop=");
    stop_ = stop.value_or(m.stop_time.value_or(0.0));
    const auto step = auto_or_number(spec.step, "step");
    if (!step && !m.step_size) throw InputError("problem fmu: step: " + file + " has no DefaultExperiment stepSize: give step=");
    step_ = step.value_or(m.step_size.value_or(0.0));
    if (!(stop_ > start_)) throw InputError("problem fmu: stop: " + format_exact(stop_) + " must be after start " + format_exact(start_));
    if (!(step_ > 0.0)) throw InputError("problem fmu: step: " + format_exact(step_) + " must be > 0");
    const double n = (stop_ - start_) / step_;
    steps_ = static_cast<std::size_t>(std::llround(n));
    if (steps_ < 1 || std::abs(n - static_cast<double>(steps_)) > 1e-9 * std::max(1.0, n))
      throw InputError("problem fmu: step: " + format_exact(step_) + " does not divide stop - start = " + format_exact(stop_ - start_) +
                       " into whole steps");
    if (steps_ > 10000000) throw InputError("problem fmu: step: " + std::to_string(steps_) + " steps; at most 10^7");
    // The variables: tuned parameters, observed outputs and locals, the controller's.
    parse_tune();
    parse_set();
    for (std::size_t i : m.outputs)
      if (m.variables[i].real) observe(m.variables[i].name);
    const std::vector<std::string> recorded = list_items(spec.record);
    for (std::size_t k = 0; k < recorded.size(); ++k) {
      const std::string& name = recorded[k];
      if (std::find(recorded.begin(), recorded.begin() + static_cast<long>(k), name) != recorded.begin() + static_cast<long>(k))
        throw InputError("problem fmu: record: " + quote_text(name) + " is given twice");
      const Variable* v = m.find(name);
      if (!v || !v->real)
        throw InputError("problem fmu: record: " + quote_text(name) + " is " + (v ? "not a Real variable" : "not a variable") + " of " + file +
                         (v ? kRealOnly : ""));
      observe(name);
    }
    if (observed_.empty() && spec.controller == "none")
      throw InputError("problem fmu: " + file + " has no Real outputs: name locals with record=" +
                       (std::any_of(m.variables.begin(), m.variables.end(), [](const Variable& v) { return !v.real && v.causality == "output"; })
                            ? std::string(kRealOnly) : ""));
    if (spec.controller != "none") setup_controller();
    if (!spec.target.empty()) setup_target();
    make_metric_names();
    cost_ = spec.cost.empty() ? (target_ ? std::string("mse") : spec.controller != "none" ? std::string("iae_setpoint") : std::string()) : spec.cost;
    // Without a cost the FMU can be simulated (its outputs shown), not tuned: evaluate refuses.
    const auto it = cost_.empty() ? metric_names_.begin() : std::find(metric_names_.begin(), metric_names_.end(), cost_);
    if (!cost_.empty() && (it == metric_names_.end() || it == metric_names_.begin()))
      throw InputError("problem fmu: cost: " + quote_text(cost_) + " is not a metric of this problem (allowed: " +
                       join(std::vector<std::string>(metric_names_.begin() + 1, metric_names_.end())) + ")");
    cost_index_ = static_cast<std::size_t>(it - metric_names_.begin());
    set_variables(closed_loop::DecisionVector(names_, lo_, hi_));
    set_reference_points(
        {{"start", "the FMU's start values of the tuned parameters (the box's middle where it has none, and for the gains)", default_point()}});
    library_ = std::make_unique<Library>(*archive_, type_, "problem fmu");
    pool_ = std::make_unique<InstancePool>(*library_, *archive_, "problem fmu");
    pool_->release(pool_->acquire());  // instantiation works (InputError now, not in a run)
  }

  std::string name() const override { return "fmu:" + archive_->model().model_name; }
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override {
    refuse_unoffered(request);
    if (!request.f.empty()) require_cost();
    linear_loop::answer_point(x, request, [this](std::span<const double> p, std::vector<double>* v) { return score(p, v, nullptr, nullptr); });
  }
  std::vector<double> default_point() const override {
    std::vector<double> x;
    for (std::size_t k = 0; k < names_.size(); ++k) {
      const double mid = 0.5 * (lo_[k] + hi_[k]);
      x.push_back(k < tuned_.size() && start_values_[k] && *start_values_[k] >= lo_[k] && *start_values_[k] <= hi_[k] ? *start_values_[k] : mid);
    }
    return x;
  }
  std::vector<SeriesLayout> series_layout() const override {
    std::vector<SeriesLayout> out;
    if (controller_) {
      out.push_back({"setpoint", {"t", "r", "d", "y", "u"}});
      out.push_back({"load", {"t", "r", "d", "y", "u"}});
    } else {
      std::vector<std::string> ch{"t"};
      for (const auto& o : observed_) ch.push_back(metric_safe(o.name));
      out.push_back({"run", ch});
    }
    if (target_) {
      std::vector<std::string> ch{"t"};
      for (const auto& c : target_->columns) ch.push_back(metric_safe(c)), ch.push_back(metric_safe(c) + "_target");
      out.push_back({"fit", ch});
    }
    return out;
  }
  std::vector<std::string> metric_names() const override { return metric_names_; }
  PointReport report(std::span<const double> x, std::size_t every, bool with_series) const override {
    std::vector<TimeSeries> series;
    std::vector<double> values;
    std::string status;
    score(x, &values, &status, with_series ? &series : nullptr, every);
    PointReport rep;
    rep.status = status;
    for (std::size_t k = 0; k < values.size(); ++k) rep.metrics.push_back({metric_names_[k], values[k], metric_help_[k]});
    for (std::size_t k = 0; k < names_.size(); ++k) rep.parameters.push_back({names_[k], x[k], k < tuned_.size() ? "FMU parameter" : "controller gain"});
    rep.parameters.push_back({"step", step_, "communication / integration step, s"});
    if (with_series && !series.empty()) {
      const auto layout = series_layout();
      for (const auto& l : layout) rep.series_names.push_back(l.name);
      rep.series = std::move(series);
      for (const auto& l : layout) {
        Figure f{l.name, l.name == "fit" ? "the outputs against the target" : "the FMU's run (" + l.name + ")", l.name, {}, "t", "", false};
        if (controller_ && l.name != "fit") f.lines = {{"t", "r"}, {"t", "y"}, {"t", "u", true}};
        else
          for (std::size_t c = 1; c < l.channels.size(); ++c) f.lines.push_back({"t", l.channels[c]});
        rep.figures.push_back(std::move(f));
      }
    }
    return rep;
  }

 private:
  void require_cost() const {
    if (cost_.empty())
      throw InputError("problem fmu: cost: give the metric to minimise (cost=final_X, max_X, ...; allowed: " +
                       join(std::vector<std::string>(metric_names_.begin() + 1, metric_names_.end())) +
                       "), a target=FILE.csv, or a controller (without one, simulate shows the outputs)");
  }
  struct Observed {
    std::string name;
    fmi2::ValueReference vr;
  };
  /// Adds a Real variable to those read at every step (once); its index in observed_.
  std::size_t observe(const std::string& name) {
    for (std::size_t i = 0; i < observed_.size(); ++i)
      if (observed_[i].name == name) return i;
    observed_.push_back({name, archive_->model().find(name)->vr});
    observed_vr_.push_back(observed_.back().vr);
    return observed_.size() - 1;
  }
  void parse_tune() {
    const ModelDescription& m = archive_->model();
    const std::string file = quote_path(archive_->file());
    std::vector<std::string> tunable;
    for (const Variable& v : m.variables)
      if (v.real && v.causality == "parameter" && (v.variability == "fixed" || v.variability == "tunable")) tunable.push_back(v.name);
    for (const std::string& item : list_items(spec_.tune)) {
      std::vector<std::string> parts;
      std::stringstream ss(item);
      std::string p;
      while (std::getline(ss, p, ':')) parts.push_back(p);
      if (parts.size() != 1 && parts.size() != 3)
        throw InputError("problem fmu: tune: " + quote_text(item) + ": give NAME or NAME:LO:HI");
      const Variable* v = m.find(parts[0]);
      if (!v || !v->real || v->causality != "parameter" || (v->variability != "fixed" && v->variability != "tunable"))
        throw InputError("problem fmu: tune: " + quote_text(parts[0]) + " is not a Real parameter (causality parameter, variability fixed or tunable) of " +
                         file + " (allowed: " + (tunable.empty() ? std::string("none") : join(tunable)) + ")" + (v && !v->real ? kRealOnly : ""));
      double lo, hi;
      if (parts.size() == 3) {
        lo = parse_double(parts[1], "problem fmu: tune: " + parts[0] + " lower bound");
        hi = parse_double(parts[2], "problem fmu: tune: " + parts[0] + " upper bound");
      } else {
        if (!v->min || !v->max)
          throw InputError("problem fmu: tune: " + quote_text(parts[0]) + " has no min and max in the XML: give NAME:LO:HI");
        lo = *v->min, hi = *v->max;
      }
      if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
        throw InputError("problem fmu: tune: " + quote_text(parts[0]) + ": the bounds " + format_exact(lo) + ", " + format_exact(hi) + " must be finite with LO < HI");
      if (std::find(names_.begin(), names_.end(), parts[0]) != names_.end())
        throw InputError("problem fmu: tune: " + quote_text(parts[0]) + " is given twice");
      names_.push_back(parts[0]), lo_.push_back(lo), hi_.push_back(hi);
      tuned_.push_back(v->vr);
      start_values_.push_back(v->start);
    }
  }
  void parse_set() {
    const ModelDescription& m = archive_->model();
    for (const std::string& item : list_items(spec_.set)) {
      const auto colon = item.find(':');
      if (colon == std::string::npos) throw InputError("problem fmu: set: " + quote_text(item) + ": give NAME:VALUE");
      const std::string name = item.substr(0, colon);
      const Variable* v = m.find(name);
      if (!v || !v->real || (v->causality != "parameter" && v->causality != "input") || v->variability == "constant")
        throw InputError("problem fmu: set: " + quote_text(name) + " is not a Real parameter or input of " + quote_path(archive_->file()) +
                         (v && !v->real ? kRealOnly : ""));
      if (std::find(fixed_vr_.begin(), fixed_vr_.end(), v->vr) != fixed_vr_.end())
        throw InputError("problem fmu: set: " + quote_text(name) + " is given twice");
      if (std::find(names_.begin(), names_.end(), name) != names_.end())
        throw InputError("problem fmu: set: " + quote_text(name) + " is tuned too (tune=): give it once");
      const double value = parse_double(item.substr(colon + 1), "problem fmu: set: " + name);
      if (!std::isfinite(value)) throw InputError("problem fmu: set: " + name + ": the value must be finite");
      fixed_vr_.push_back(v->vr), fixed_value_.push_back(value);
    }
  }
  void setup_controller() {
    const ModelDescription& m = archive_->model();
    const std::string file = quote_path(archive_->file());
    const Variable* in = m.find(spec_.input);
    const Variable* out = m.find(spec_.output);
    if (!in || !in->real || in->causality != "input")
      throw InputError("problem fmu: input: " + quote_text(spec_.input) + " is not a Real input of " + file);
    if (!out || !out->real)
      throw InputError("problem fmu: output: " + quote_text(spec_.output) + " is not a Real variable of " + file + (out ? kRealOnly : ""));
    if (out->causality == "input")
      throw InputError("problem fmu: output: " + quote_text(spec_.output) + " is an input of " + file +
                       "; the controller measures an output or a local variable");
    const bool pid = spec_.controller == "pid";
    if (spec_.kp_max == 0.0 || spec_.ki_max == 0.0 || (pid && spec_.kd_max == 0.0))
      throw InputError(std::string("problem fmu: controller: give the bounds kp_max, ki_max") + (pid ? ", kd_max" : "") +
                       " (an FMU has no frequency response to derive them from)");
    for (const char* g : {"kp", "ki", "kd"})
      if (std::find(names_.begin(), names_.end(), g) != names_.end())
        throw InputError(std::string("problem fmu: tune: the FMU parameter '") + g +
                         "' has the name of a controller gain (kp, ki, kd): tune it without controller=, or the controller's gains without it");
    names_.insert(names_.end(), {"kp", "ki"}), lo_.insert(lo_.end(), {0.0, 0.0}), hi_.insert(hi_.end(), {spec_.kp_max, spec_.ki_max});
    if (pid) names_.push_back("kd"), lo_.push_back(0.0), hi_.push_back(spec_.kd_max);
    double u0 = in->start.value_or(0.0);  // the input's rest value: its start value, or set=
    for (std::size_t i = 0; i < fixed_vr_.size(); ++i)
      if (fixed_vr_[i] == in->vr) u0 = fixed_value_[i];
    controller_ = Loop{in->vr, observe(spec_.output), u0};
  }
  void setup_target() {
    const ModelDescription& m = archive_->model();
    Target tg = read_target(spec_.target);
    for (const std::string& c : tg.columns) {
      const Variable* v = m.find(c);
      if (!v || !v->real)
        throw InputError("problem fmu: target: " + quote_path(spec_.target) + ": column " + quote_text(c) + " is " +
                         (v ? "not a Real variable" : "not a variable") + " of " + quote_path(archive_->file()));
      target_column_.push_back(observe(c));
    }
    if (tg.t.front() < start_ - 1e-12 || tg.t.back() > stop_ + 1e-12)
      throw InputError("problem fmu: target: " + quote_path(spec_.target) + ": its times " + format_exact(tg.t.front()) + ".." +
                       format_exact(tg.t.back()) + " lie outside the run " + format_exact(start_) + ".." + format_exact(stop_));
    target_ = std::move(tg);
  }
  void make_metric_names() {
    auto add = [&](const std::string& n, const std::string& h) {
      if (std::find(metric_names_.begin(), metric_names_.end(), n) != metric_names_.end())
        throw InputError("problem fmu: two variables give the metric name " + quote_text(n) + " (names are made of letters, digits and _)");
      metric_names_.push_back(n), metric_help_.push_back(h);
    };
    add("cost", "the objective (cost=...; a finite penalty when the FMU fails, docs/fmu.md)");
    for (const auto& o : observed_) {
      const std::string s = metric_safe(o.name);
      const std::string run = controller_ ? " (set-point run)" : "";
      add("final_" + s, o.name + " at the stop time" + run);
      add("max_" + s, "max of " + o.name + run);
      add("min_" + s, "min of " + o.name + run);
    }
    if (target_) {
      add("mse", "mean over the target's columns of the mean squared error at the target's times");
      for (const auto& c : target_->columns) {
        add("rms_error_" + metric_safe(c), "RMS of " + c + " - its target at the target's times (linear interpolation)");
        add("max_error_" + metric_safe(c), "max |" + c + " - its target|");
      }
    }
    if (controller_)
      for (const auto& [n, h] : linear_loop::step_metric_help()) add(n, h);
  }

  /// The loop around the FMU: the input it drives, the output it measures, the input's rest value.
  struct Loop {
    fmi2::ValueReference input;
    std::size_t output;  // index into observed_
    double u0;
  };
  /// What one simulation gives.
  struct Run {
    std::optional<FmuFailure> failure;
    std::vector<double> final_, max_, min_;
    std::vector<double> sq, err_max;  // per target column
    std::vector<std::size_t> count;
    linear_loop::SampledLoop::Result loop;  // controller runs
  };

  /// One instance's run: the fmi2 calls with their status checked (fmi2Error, fmi2Discard end the
  /// run as an FmuFailure; fmi2Fatal is an InputError), the model-exchange integrator.
  struct Stepper {
    Stepper(const FmuProblem& problem, Instance& instance, double t0)
        : p(problem), inst(instance), L(instance.library()), comp(instance.component()), t(t0) {}
    const FmuProblem& p;
    Instance& inst;
    const Library& L;
    fmi2::Component comp;
    double t;
    fmi2::EventInfo ev{};  // model exchange: the last event iteration's answer (the next time event)
    std::vector<double> xs, k1, k2, k3, k4, tmp;

    /// One FMI call: the supervisor is told which (a crash or hang names it), its status checked.
    template <class Fn, class... Args>
    void call(const char* fn, Fn f, Args... args) {
      Supervised::at(fn);
      check(f(args...), fn);
    }
    void check(fmi2::Status st, const char* fn) {
      if (st == fmi2::OK || st == fmi2::Warning) return;
      const std::string said = inst.take_message();
      if (st == fmi2::Fatal)
        throw InputError("problem fmu: " + quote_path(p.archive_->file()) + ": " + fn + " returned fmi2Fatal at t = " + format_exact(t) + ": " + said);
      throw FmuFailure{fn, t, std::string(st == fmi2::Discard ? "fmi2Discard" : st == fmi2::Pending ? "fmi2Pending" : "fmi2Error") +
                                  (said.empty() ? "" : ": " + said)};
    }
    /// Reset (after a run), experiment, parameters (set= then the tuned ones), initialisation; for
    /// model exchange the event iteration and the states.
    void initialise(std::span<const double> x) {
      if (inst.used) call("fmi2Reset", L.reset, comp);
      inst.used = true;
      call("fmi2SetupExperiment", L.setup_experiment, comp, fmi2::False, 0.0, p.start_, fmi2::True, p.stop_);
      if (!p.fixed_vr_.empty()) call("fmi2SetReal", L.set_real, comp, p.fixed_vr_.data(), p.fixed_vr_.size(), p.fixed_value_.data());
      if (!p.tuned_.empty()) call("fmi2SetReal", L.set_real, comp, p.tuned_.data(), p.tuned_.size(), x.data());
      call("fmi2EnterInitializationMode", L.enter_initialization_mode, comp);
      call("fmi2ExitInitializationMode", L.exit_initialization_mode, comp);
      if (p.type_ != fmi2::ModelExchange) return;
      const std::size_t n = p.archive_->model().states;
      xs.assign(n, 0.0), k1 = k2 = k3 = k4 = tmp = xs;
      event_iteration();
      call("fmi2EnterContinuousTimeMode", L.enter_continuous_time_mode, comp);
      if (n) call("fmi2GetContinuousStates", L.get_continuous_states, comp, xs.data(), n);
    }
    void event_iteration() {
      ev.new_discrete_states_needed = fmi2::True;
      while (ev.new_discrete_states_needed) {
        call("fmi2NewDiscreteStates", L.new_discrete_states, comp, &ev);
        if (ev.terminate_simulation) throw FmuFailure{"fmi2NewDiscreteStates", t, "the FMU asked to terminate the simulation"};
      }
    }
    void derivatives(double at, const std::vector<double>& xv, std::vector<double>& dx) {
      call("fmi2SetTime", L.set_time, comp, at);
      if (xv.empty()) return;
      call("fmi2SetContinuousStates", L.set_continuous_states, comp, xv.data(), xv.size());
      call("fmi2GetDerivatives", L.get_derivatives, comp, dx.data(), dx.size());
    }
    /// From t to t_next: fmi2DoStep, or RK4 steps that stop at a time event and at t_next (the
    /// event iteration at a time event or when fmi2CompletedIntegratorStep asks for one).
    void advance(double t_next) {
      if (p.type_ == fmi2::CoSimulation) {
        call("fmi2DoStep", L.do_step, comp, t, t_next - t, fmi2::True);
        return;
      }
      double tc = t;
      while (tc < t_next) {
        const bool event_ahead = ev.next_event_time_defined && ev.next_event_time > tc && ev.next_event_time <= t_next;
        const double te = event_ahead ? ev.next_event_time : t_next, h = te - tc;
        derivatives(tc, xs, k1);
        for (std::size_t i = 0; i < xs.size(); ++i) tmp[i] = xs[i] + 0.5 * h * k1[i];
        derivatives(tc + 0.5 * h, tmp, k2);
        for (std::size_t i = 0; i < xs.size(); ++i) tmp[i] = xs[i] + 0.5 * h * k2[i];
        derivatives(tc + 0.5 * h, tmp, k3);
        for (std::size_t i = 0; i < xs.size(); ++i) tmp[i] = xs[i] + h * k3[i];
        derivatives(te, tmp, k4);
        for (std::size_t i = 0; i < xs.size(); ++i) xs[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        t = tc = te;
        call("fmi2SetTime", L.set_time, comp, tc);
        if (!xs.empty()) call("fmi2SetContinuousStates", L.set_continuous_states, comp, xs.data(), xs.size());
        fmi2::Boolean enter = fmi2::False, terminate = fmi2::False;
        call("fmi2CompletedIntegratorStep", L.completed_integrator_step, comp, fmi2::True, &enter, &terminate);
        if (terminate) throw FmuFailure{"fmi2CompletedIntegratorStep", tc, "the FMU asked to terminate the simulation"};
        if (enter || event_ahead) {
          call("fmi2EnterEventMode", L.enter_event_mode, comp);
          event_iteration();
          call("fmi2EnterContinuousTimeMode", L.enter_continuous_time_mode, comp);
          if (ev.values_of_continuous_states_changed && !xs.empty()) call("fmi2GetContinuousStates", L.get_continuous_states, comp, xs.data(), xs.size());
        }
      }
    }
  };

  /// The controller's law and metrics during a run (the linear loop's PID, sampled at the step).
  struct Control {
    linear_loop::Channel channel;
    linear_loop::LoopAccumulators<double> acc;
    double y0 = 0.0;
  };

  /// Accumulates the target rows in (t - step, t] (t itself at k = 0), the simulated values
  /// linearly interpolated; with `fit`, each row's simulated and target values too.
  void score_target(Run& run, std::size_t k, double t, const std::vector<double>& y, const std::vector<double>& y_prev, std::size_t& row,
                    TimeSeries* fit) const {
    const double tp = k ? t - step_ : t;
    std::vector<double> out;
    while (row < target_->t.size() && target_->t[row] <= t + 1e-12 * std::max(1.0, std::abs(t))) {
      const double s = k && t > tp ? std::clamp((target_->t[row] - tp) / (t - tp), 0.0, 1.0) : 1.0;
      if (fit) out.assign(1, target_->t[row]);
      for (std::size_t j = 0; j < target_->columns.size(); ++j) {
        const std::size_t i = target_column_[j];
        const double sim = k ? y_prev[i] + s * (y[i] - y_prev[i]) : y[i], d = sim - target_->values[j][row];
        run.sq[j] += d * d, run.err_max[j] = std::max(run.err_max[j], std::abs(d)), ++run.count[j];
        if (!std::isfinite(run.sq[j]))  // a failure, never an inf mse: docs/fmu.md, "Failures"
          throw FmuFailure{"fit", t, "the squared error of " + target_->columns[j] + " overflows"};
        if (fit) out.insert(out.end(), {sim, target_->values[j][row]});
      }
      if (fit) fit->add_row(out);
      ++row;
    }
  }

  /// One simulation: set-point (r) and load (d) steps when there is a controller.
  Run simulate(Instance& inst, std::span<const double> x, const linear_loop::Controller* c, double r_step, double d_step, TimeSeries* series,
               TimeSeries* fit, std::size_t every) const {
    Run run;
    const std::size_t no = observed_.size();
    run.final_.assign(no, 0.0), run.max_.assign(no, -kInf), run.min_.assign(no, kInf);
    if (target_) run.sq.assign(target_->columns.size(), 0.0), run.err_max.assign(target_->columns.size(), 0.0), run.count.assign(target_->columns.size(), 0);
    std::vector<double> y(no), y_prev(no);
    Stepper st(*this, inst, start_);
    std::optional<Control> ctl;
    if (c) {
      const std::size_t half = steps_ / 2;
      ctl.emplace(Control{linear_loop::Channel(*c, step_), linear_loop::fresh_accumulators(half, r_step, r_step, spec_.settle_band)});
    }
    try {
      st.initialise(x);
      std::size_t row = 0;  // the next target row
      for (std::size_t k = 0; k <= steps_; ++k) {
        const double t = start_ + static_cast<double>(k) * step_;
        st.t = t;
        if (no) st.call("fmi2GetReal", st.L.get_real, st.comp, observed_vr_.data(), no, y.data());
        for (std::size_t i = 0; i < no; ++i) {
          if (!std::isfinite(y[i])) throw FmuFailure{"fmi2GetReal", t, observed_[i].name + " is not finite"};
          run.final_[i] = y[i], run.max_[i] = std::max(run.max_[i], y[i]), run.min_[i] = std::min(run.min_[i], y[i]);
        }
        double u = 0.0;
        if (ctl) {  // the law at this sample, held to the next: deviations from the initial output and the input's rest value
          if (k == 0) ctl->y0 = y[controller_->output];
          const double yv = y[controller_->output] - ctl->y0, e = r_step - yv;
          u = ctl->channel.step(r_step, yv, e, k == 0, step_);
          const closed_loop::SamplePosition<double> pos = closed_loop::sample_position(k, steps_ / 2);
          ctl->acc.err.add(pos, t - start_, std::abs(e));
          ctl->acc.inp.add(pos, {u});
          ctl->acc.step.add(t - start_, yv);
          const double in_value = controller_->u0 + u + d_step;
          st.call("fmi2SetReal", st.L.set_real, st.comp, &controller_->input, 1, &in_value);
        }
        if (target_) score_target(run, k, t, y, y_prev, row, fit);
        if (series && (k % std::max<std::size_t>(every, 1) == 0 || k == steps_)) {
          std::vector<double> r{t};
          if (ctl) r.insert(r.end(), {r_step, d_step, y[controller_->output] - ctl->y0, u});
          else r.insert(r.end(), y.begin(), y.end());
          series->add_row(r);
        }
        y_prev = y;
        if (k < steps_) st.advance(start_ + static_cast<double>(k + 1) * step_);
      }
      if (ctl) run.loop.error = ctl->acc.err.finish(step_, false), run.loop.input = ctl->acc.inp.finish(step_), run.loop.step = ctl->acc.step.finish(step_, false);
    } catch (FmuFailure& f) {
      run.failure = std::move(f);
    }
    return run;
  }

  linear_loop::Controller controller(std::span<const double> x) const {
    linear_loop::Controller c;
    const std::size_t k = tuned_.size();
    c.kp = x[k], c.ki = x[k + 1], c.kd = spec_.controller == "pid" ? x[k + 2] : 0.0;
    c.N = spec_.N, c.b = spec_.b;
    linear_loop::set_actuator(c, spec_.u_max, spec_.rate_max, spec_.tt);
    return c;
  }

  double score(std::span<const double> x, std::vector<double>* values, std::string* status, std::vector<TimeSeries>* series,
               std::size_t every = 1) const {
    variables().check_size(x, "gain vector");
    if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); })) {
      if (values) values->assign(metric_names_.size(), kInf);
      if (status) *status = "infeasible";
      return closed_loop::infeasible_cost(closed_loop::kNonFinitePenalty);
    }
    const Supervised supervised(archive_->file(), spec_.timeout);  // a crash, exit() or hang inside names the FMU
    std::unique_ptr<Instance> inst = pool_->acquire();
    std::vector<TimeSeries> out;  // the report's series (series_layout's order), only when asked for
    if (series)
      for (const auto& l : series_layout()) out.emplace_back(l.channels);
    TimeSeries* fit = series && target_ ? &out.back() : nullptr;
    std::optional<linear_loop::Controller> c;
    if (controller_) c = controller(x);
    Run a, b;
    try {
      a = simulate(*inst, x, c ? &*c : nullptr, c ? spec_.setpoint : 0.0, 0.0, series ? &out[0] : nullptr, fit, every);
      if (c && !a.failure) b = simulate(*inst, x, &*c, 0.0, spec_.load, series ? &out[1] : nullptr, nullptr, every);
    } catch (...) {
      inst.reset();  // fmi2Fatal: the instance is not used again
      throw;
    }
    const std::optional<FmuFailure>& fail = a.failure ? a.failure : b.failure;
    if (fail) inst.reset();  // after an error the instance is freed, a fresh one instantiated next time
    else pool_->release(std::move(inst));
    if (fail) {
      if (status) *status = "fmu error: " + fail->function + " at t = " + format_exact(fail->t) + (fail->message.empty() ? "" : " (" + fail->message + ")");
      if (values) values->assign(metric_names_.size(), kInf);
      const double cost = closed_loop::failure_cost(fail->t - start_, stop_ - start_);
      if (values) (*values)[0] = cost;
      return cost;
    }
    std::vector<double> v{0.0};
    for (std::size_t i = 0; i < observed_.size(); ++i) v.insert(v.end(), {a.final_[i], a.max_[i], a.min_[i]});
    if (target_) {
      double mse = 0.0;
      std::vector<double> per;
      for (std::size_t j = 0; j < target_->columns.size(); ++j) {
        const double mean = a.count[j] ? a.sq[j] / static_cast<double>(a.count[j]) : 0.0;
        mse += mean / static_cast<double>(target_->columns.size());
        per.insert(per.end(), {std::sqrt(mean), a.err_max[j]});
      }
      v.push_back(mse);
      v.insert(v.end(), per.begin(), per.end());
    }
    if (controller_) {
      for (double m : linear_loop::step_metrics(a.loop, b.loop)) v.push_back(m);
    }
    const double cost = closed_loop::compress_cost(v[cost_index_]);
    v[0] = cost;
    if (status) *status = "ok";
    if (series) *series = std::move(out);
    if (values) *values = std::move(v);
    return cost;
  }


  FmuSpec spec_;
  std::unique_ptr<Archive> archive_;
  fmi2::Type type_ = fmi2::CoSimulation;
  double start_ = 0.0, stop_ = 0.0, step_ = 0.0;
  std::size_t steps_ = 0;
  std::vector<std::string> names_;
  std::vector<double> lo_, hi_;
  std::vector<fmi2::ValueReference> tuned_;
  std::vector<std::optional<double>> start_values_;
  std::vector<fmi2::ValueReference> fixed_vr_;  // set=
  std::vector<double> fixed_value_;
  std::vector<Observed> observed_;
  std::vector<fmi2::ValueReference> observed_vr_;  // their value references, read with one fmi2GetReal
  std::optional<Loop> controller_;
  std::optional<Target> target_;
  std::vector<std::size_t> target_column_;
  std::vector<std::string> metric_names_, metric_help_;
  std::string cost_;
  std::size_t cost_index_ = 0;
  std::unique_ptr<Library> library_;
  std::unique_ptr<InstancePool> pool_;
};

std::unique_ptr<Problem> make_fmu(const std::vector<KeyValue>& kvs) {
  FmuSpec s;
  FmuSpec::table().set_all(s, kvs);
  linear_loop::check_tracking_time(s.tt, "problem fmu");
  return std::make_unique<FmuProblem>(s);
}

std::string fmu_applies_to(const std::string& param, const std::map<std::string, std::string>& v) {
  const bool ctl = v.at("controller") != "none";
  static const std::vector<std::string> loop{"input", "output", "setpoint", "load", "b", "kp_max", "ki_max", "u_max", "rate_max", "tt", "settle_band"};
  if (!ctl && std::find(loop.begin(), loop.end(), param) != loop.end()) return "controller=pi, pid";
  if ((param == "N" || param == "kd_max") && v.at("controller") != "pid") return "controller=pid";
  const auto zero = [](const std::string& text) { return text.empty() || std::strtod(text.c_str(), nullptr) == 0.0; };
  if (param == "tt" && zero(v.at("u_max")) && zero(v.at("rate_max"))) return "u_max > 0 or rate_max > 0";
  return "";
}

ProblemEntry fmu_entry() {
  ProblemEntry e{"fmu", "an FMI 2.0 FMU (co-simulation or model exchange): its parameters and a PID around it tuned (docs/fmu.md)",
                 FmuSpec::table().schema(), make_fmu};
  e.applies_to = fmu_applies_to;
  e.metric_goals = true;
  return e;
}
const ProblemRegistrar fmu_registrar{fmu_entry()};

}  // namespace
}  // namespace gaintune::fmu
