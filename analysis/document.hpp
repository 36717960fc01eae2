#pragma once
// One document writer for the suite report (`gaintune report`): headings, paragraphs, figures
// and tables written at once as Markdown (report.md) and as a self-contained HTML page
// (report.html, figures embedded as data URIs). Every text is the user's data as far as the
// writer knows: HTML-escaped, control characters made visible ("\x1b"), table pipes escaped in
// Markdown. Tables are analysis::Table (analysis/table.hpp), the project's one table type.
#include <filesystem>
#include <sstream>
#include <string>

#include "analysis/table.hpp"

namespace gaintune::analysis {

class Document {
 public:
  void heading(int level, const std::string& text);
  void paragraph(const std::string& text);
  /// A PNG read from `png`, linked as `rel` in Markdown and embedded in HTML.
  void figure(const std::filesystem::path& png, const std::string& alt, const std::filesystem::path& rel);
  /// The table with its caption; the first column left-aligned, the others right-aligned.
  void table(const Table& t);
  std::string markdown() const { return md_.str(); }
  std::string html(const std::string& title) const;
  int figures() const { return figures_; }
  int tables() const { return tables_; }

 private:
  std::ostringstream md_, html_;
  int figures_ = 0, tables_ = 0;
};

/// Standard base64 (RFC 4648) of bytes, for data URIs.
std::string base64(const std::string& bytes);

}  // namespace gaintune::analysis
