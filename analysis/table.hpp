#pragma once
// Plain-text and Markdown tables for terminal output and reports.
#include <string>
#include <vector>

namespace gaintune::analysis {

class Table {
 public:
  explicit Table(std::vector<std::string> header, std::vector<bool> right_align = {});
  void add_row(std::vector<std::string> row);  // throws std::invalid_argument on a wrong width
  std::size_t rows() const { return rows_.size(); }
  /// Columns padded with spaces, a dashed rule under the header.
  std::string text() const;
  /// GitHub-flavoured Markdown.
  std::string markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<bool> right_;
  std::vector<std::vector<std::string>> rows_;
};

/// Fixed number of significant digits (%.{digits}g); "inf"/"nan" spelled out.
std::string format_number(double value, int digits = 6);

}  // namespace gaintune::analysis
