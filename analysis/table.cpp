#include "analysis/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaintune::analysis {

Table::Table(std::vector<std::string> header, std::vector<bool> right_align)
    : header_(std::move(header)), right_(std::move(right_align)) {
  right_.resize(header_.size(), false);
}

void Table::add_row(std::vector<std::string> row, std::vector<CellMark> marks) {
  if (row.size() != header_.size() || (!marks.empty() && marks.size() != row.size()))
    throw std::invalid_argument("table row has " + std::to_string(row.size()) + " cells (" + std::to_string(marks.size()) +
                                " marks), header has " + std::to_string(header_.size()));
  rows_.push_back(std::move(row));
  marks_.push_back(std::move(marks));
}

void Table::add_column(std::string header, bool right_align) {
  if (!rows_.empty()) throw std::invalid_argument("table: a column is added before the rows");
  header_.push_back(std::move(header));
  right_.push_back(right_align);
}

CellMark Table::mark(std::size_t r, std::size_t c) const {
  return r < marks_.size() && c < marks_[r].size() ? marks_[r][c] : CellMark{};
}

std::string Table::text() const {
  std::vector<std::size_t> width(header_.size());
  for (std::size_t c = 0; c < header_.size(); ++c) {
    width[c] = header_[c].size();
    for (const auto& row : rows_) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string pad(width[c] - cells[c].size(), ' ');
      if (c) out += "  ";
      out += right_[c] ? pad + cells[c] : cells[c] + (c + 1 < cells.size() ? pad : "");
    }
    return out + "\n";
  };
  std::string out = line(header_);
  std::vector<std::string> rule;
  for (auto w : width) rule.emplace_back(w, '-');
  out += line(rule);
  for (const auto& row : rows_) out += line(row);
  return out;
}

std::string Table::markdown() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const auto& cell : cells) out += " " + cell + " |";
    return out + "\n";
  };
  std::string out = line(header_) + "|";
  for (std::size_t c = 0; c < header_.size(); ++c) out += right_[c] ? "---:|" : "---|";
  out += "\n";
  for (const auto& row : rows_) out += line(row);
  return out;
}

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

}  // namespace gaintune::analysis
