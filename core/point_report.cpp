#include "core/point_report.hpp"

#include <ostream>
#include <stdexcept>

#include "core/parse.hpp"

namespace gaintune {

void TimeSeries::add_row(std::span<const double> row) {
  if (row.size() != channels_.size())
    throw std::logic_error("TimeSeries::add_row: " + std::to_string(row.size()) + " values for " +
                           std::to_string(channels_.size()) + " channels");
  values_.insert(values_.end(), row.begin(), row.end());
}

std::size_t TimeSeries::channel(const std::string& name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (channels_[i] == name) return i;
  throw std::out_of_range("time series has no channel '" + name + "'");
}

void TimeSeries::write_csv(std::ostream& out) const {
  for (std::size_t c = 0; c < channels_.size(); ++c) out << (c ? "," : "") << channels_[c];
  out << '\n';
  const std::size_t n = channels_.size();
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c) out << ',';
      out << format_exact(values_[r * n + c]);  // shortest round-trip form: integers print as such
    }
    out << '\n';
  }
}

const TimeSeries* PointReport::find_series(const std::string& name) const {
  for (std::size_t i = 0; i < series_names.size(); ++i)
    if (series_names[i] == name) return &series[i];
  return nullptr;
}

}  // namespace gaintune
