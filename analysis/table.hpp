#pragma once
// Plain-text and Markdown tables for terminal output and reports.
#include <string>
#include <vector>

namespace gaintune::analysis {

/// A cell's marks for HTML output (analysis/document.hpp): a CSS class and an exact value
/// (`data-value`, e.g. a p-value's shortest round-trip form for tests that read the page).
struct CellMark {
  std::string css_class, value;
};

/// The project's one table type: terminal text, Markdown, and through analysis::Document the
/// report's Markdown and HTML (with a caption and cell marks).
class Table {
 public:
  explicit Table(std::vector<std::string> header, std::vector<bool> right_align = {});
  /// Throws std::invalid_argument on a wrong width (of the row or of its marks, if given).
  void add_row(std::vector<std::string> row, std::vector<CellMark> marks = {});
  std::size_t rows() const { return rows_.size(); }
  /// Columns padded with spaces, a dashed rule under the header.
  std::string text() const;
  /// GitHub-flavoured Markdown.
  std::string markdown() const;

  void set_caption(std::string caption) { caption_ = std::move(caption); }
  const std::string& caption() const { return caption_; }
  const std::vector<std::string>& header() const { return header_; }
  /// Appends a column header (before any row).
  void add_column(std::string header, bool right_align = true);
  const std::vector<std::string>& row(std::size_t r) const { return rows_[r]; }
  /// The marks of cell (r, c); empty when none were given.
  CellMark mark(std::size_t r, std::size_t c) const;

 private:
  std::vector<std::string> header_;
  std::vector<bool> right_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::vector<CellMark>> marks_;  // per row: empty, or one per cell
  std::string caption_;
};

/// Fixed number of significant digits (%.{digits}g); "inf"/"nan" spelled out.
std::string format_number(double value, int digits = 6);

}  // namespace gaintune::analysis
