#pragma once
// Optional capability of a problem: a report of one point — its metrics, its time series with
// named channels, and the figures to draw from them. `tune`, `simulate` and `report` use it for
// every problem that offers it (closed loops do), instead of knowing the problem's type.
#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace gaintune {

/// A table of samples: one row per sample, one named column (channel) each.
class TimeSeries {
 public:
  TimeSeries() = default;
  explicit TimeSeries(std::vector<std::string> channels) : channels_(std::move(channels)) {}
  const std::vector<std::string>& channels() const { return channels_; }
  std::size_t rows() const { return channels_.empty() ? 0 : values_.size() / channels_.size(); }
  void reserve(std::size_t rows) { values_.reserve(rows * channels_.size()); }
  /// Appends one sample (row.size() == channels().size(), else std::logic_error).
  void add_row(std::span<const double> row);
  double at(std::size_t row, std::size_t channel) const { return values_[row * channels_.size() + channel]; }
  /// Index of a channel; std::out_of_range naming it if absent.
  std::size_t channel(const std::string& name) const;
  /// CSV: the header, then one row per sample, each value in its shortest round-trip form.
  void write_csv(std::ostream& out) const;

 private:
  std::vector<std::string> channels_;
  std::vector<double> values_;
};

/// One figure: lines of series `series`, each channel `y` over channel `x` (a time axis, or
/// a phase plane such as y over x when `equal_axes`).
struct Line {
  std::string x, y;
  bool right_axis = false;  // on a second y axis of its own (a control input next to outputs)
};
struct Figure {
  std::string name;    // file stem, e.g. "xy"
  std::string title;
  std::string series;  // a name of PointReport::series_names
  std::vector<Line> lines;
  std::string xlabel, ylabel;
  bool equal_axes = false;
  bool log_x = false;  // logarithmic x axis (frequency responses)
};

struct Metric {
  std::string name;
  double value;
  std::string help;
};

/// A named point of the decision space, e.g. the paper's Table 1 gains or a PID tuning rule.
struct NamedPoint {
  std::string name;
  std::string description;
  std::vector<double> x;
};

struct PointReport {
  std::string status;                 // "ok", "diverged", "infeasible", "unstable", ...
  std::vector<Metric> metrics;        // the cost first
  std::vector<Metric> parameters;     // every parameter the point sets (tuned and fixed)
  std::vector<std::string> series_names;
  std::vector<TimeSeries> series;     // series[i] is named series_names[i]
  std::vector<Figure> figures;
  const TimeSeries* find_series(const std::string& name) const;
};

/// A series' name and channels, as report() returns it.
struct SeriesLayout {
  std::string name;
  std::vector<std::string> channels;
  bool operator==(const SeriesLayout&) const = default;
};

class PointReporter {
 public:
  virtual ~PointReporter() = default;
  /// The series report(x, every, true) returns for a finite x, in order, known without
  /// simulating (suite files naming a series or channels are checked against it at load).
  virtual std::vector<SeriesLayout> series_layout() const = 0;
  /// The names of report()'s metrics, in order, known without simulating (requirements and
  /// objectives on metrics are checked against them: core/goals.hpp).
  virtual std::vector<std::string> metric_names() const = 0;
  /// The report of x (inside or outside the box; InputError for a wrong size). Time series are
  /// sampled every `every`-th step (and the last); with_series = false skips them.
  virtual PointReport report(std::span<const double> x, std::size_t every = 1, bool with_series = true) const = 0;
};

}  // namespace gaintune
