#include "analysis/document.hpp"

#include <cstdio>

#include "util/files.hpp"

namespace gaintune::analysis {
namespace {

/// Control characters (a suite name is the user's text) as visible "\xNN", in both outputs:
/// raw, they would move the cursor or clear a terminal that shows report.md.
std::string visible(const std::string& s) {
  std::string o;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      o += buf;
    } else {
      o += c;
    }
  }
  return o;
}

std::string esc(const std::string& raw) {
  std::string o;
  for (char c : visible(raw)) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return o;
}

/// Markdown text: control characters made visible, table pipes escaped.
std::string md(const std::string& raw, bool cell = false) {
  std::string o;
  for (char c : visible(raw)) o += cell && c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

}  // namespace

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

void Document::heading(int level, const std::string& text) {
  md_ << std::string(static_cast<std::size_t>(level), '#') << " " << md(text) << "\n\n";
  html_ << "<h" << level << ">" << esc(text) << "</h" << level << ">\n";
}

void Document::paragraph(const std::string& text) {
  md_ << md(text) << "\n\n";
  html_ << "<p>" << esc(text) << "</p>\n";
}

void Document::figure(const std::filesystem::path& png, const std::string& alt, const std::filesystem::path& rel) {
  md_ << "![" << md(alt) << "](" << rel.string() << ")\n\n";
  html_ << "<figure><img class=\"figure\" alt=\"" << esc(alt) << "\" src=\"data:image/png;base64,"
        << base64(read_text_file(png.string(), "report figure")) << "\"><figcaption>" << esc(alt) << "</figcaption></figure>\n";
  ++figures_;
}

void Document::table(const Table& t) {
  const auto& header = t.header();
  md_ << "**" << md(t.caption()) << "**\n\n|";
  for (const auto& h : header) md_ << " " << md(h, true) << " |";
  md_ << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) md_ << (i == 0 ? "---|" : "---:|");
  md_ << "\n";
  html_ << "<table class=\"data\"><caption>" << esc(t.caption()) << "</caption><thead><tr>";
  for (const auto& h : header) html_ << "<th>" << esc(h) << "</th>";
  html_ << "</tr></thead><tbody>\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    md_ << "|";
    html_ << "<tr>";
    const auto& row = t.row(r);
    for (std::size_t c = 0; c < row.size(); ++c) {
      md_ << " " << md(row[c], true) << " |";
      const CellMark m = t.mark(r, c);
      html_ << "<td" << (m.css_class.empty() ? "" : " class=\"" + m.css_class + "\"")
            << (m.value.empty() ? "" : " data-value=\"" + m.value + "\"") << ">" << esc(row[c]) << "</td>";
    }
    md_ << "\n";
    html_ << "</tr>\n";
  }
  md_ << "\n";
  html_ << "</tbody></table>\n";
  ++tables_;
}

std::string Document::html(const std::string& title) const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << esc(title) << "</title>\n<style>"
    << "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    << "table.data{border-collapse:collapse;margin:1em 0;font-size:90%}"
    << "table.data td,table.data th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
    << "table.data td:first-child,table.data th:first-child{text-align:left}"
    << "caption{font-weight:bold;text-align:left;padding:4px 0}img.figure{max-width:100%}"
    << "figure{margin:1em 0}figcaption{font-size:85%;color:#555}"
    // Specs are long unbroken words (commas do not break a line): let them wrap anywhere, so
    // the page never scrolls sideways.
    << "p,li,td,th,caption,figcaption,code,pre{overflow-wrap:anywhere;word-break:break-word}pre{white-space:pre-wrap}"
    << "</style></head>\n<body data-figures=\"" << figures_
    << "\" data-tables=\"" << tables_ << "\">\n"
    << html_.str()
    // For a person nothing; for the browser test: which images really decoded.
    << "<script>window.addEventListener('load',function(){var i=Array.prototype.slice.call(document.images);"
       "document.body.setAttribute('data-images-total',i.length);"
       "document.body.setAttribute('data-images-loaded',i.filter(function(x){return x.complete&&x.naturalWidth>0;}).length);"
       "document.body.setAttribute('data-scroll-width',document.documentElement.scrollWidth);"
       "document.body.setAttribute('data-client-width',document.documentElement.clientWidth);"
       "});</script>\n</body></html>\n";
  return o.str();
}

}  // namespace gaintune::analysis
