#include "calib/io/html.hpp"

#include <algorithm>
#include <sstream>

#include "calib/io/text.hpp"

namespace calib::io {
namespace {

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// **bold** and `code` spans; the text between and inside them is escaped. An unmatched marker
// stays as literal text.
std::string inline_html(std::string_view s) {
  std::string o;
  while (!s.empty()) {
    const auto b = s.find("**"), c = s.find('`');
    const bool bold = b != std::string_view::npos && (c == std::string_view::npos || b < c);
    const std::size_t at = bold ? b : c;
    const std::string_view marker = bold ? "**" : "`";
    const std::size_t end = at == std::string_view::npos ? at : s.find(marker, at + marker.size());
    if (end == std::string_view::npos) {
      o += html_escape(s);
      break;
    }
    o += html_escape(s.substr(0, at));
    const char* tag = bold ? "strong" : "code";
    o += std::string("<") + tag + ">" +
         html_escape(s.substr(at + marker.size(), end - at - marker.size())) + "</" + tag + ">";
    s.remove_prefix(end + marker.size());
  }
  return o;
}

std::vector<std::string_view> cells(std::string_view row) {
  row = trim(row);
  if (starts_with(row, "|")) row.remove_prefix(1);
  if (!row.empty() && row.back() == '|') row.remove_suffix(1);
  std::vector<std::string_view> c;
  for (std::size_t p = 0;;) {
    const auto q = row.find('|', p);
    c.push_back(trim(row.substr(p, q == std::string_view::npos ? q : q - p)));
    if (q == std::string_view::npos) break;
    p = q + 1;
  }
  return c;
}

bool separator_row(std::string_view row) {
  for (const auto c : cells(row))
    if (c.empty() || c.find_first_not_of("-: ") != std::string_view::npos) return false;
  return true;
}

// Kept short: readable tables and figures that scale down on a narrow window; system fonts only.
constexpr std::string_view kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;margin:2em auto;max-width:1100px;padding:0 "
    "1em;color:#111;line-height:1.4}"
    "table{border-collapse:collapse;margin:0.8em 0}th,td{border:1px solid #bbb;padding:0.25em "
    "0.6em;text-align:left}"
    "th{background:#eee}code{background:#f3f3f3;padding:0 0.2em}"
    // Two figures a row on a wide window (the plots are 640 px wide), one on a narrow one.
    "figure{display:inline-block;vertical-align:top;width:calc(50% - 1.5em);margin:0.5em 1em 1em 0}"
    "@media (max-width:800px){figure{width:100%}}"
    "figure svg{width:100%;height:auto;border:1px solid "
    "#ddd}figcaption{font-size:0.9em;color:#444}";

}  // namespace

std::string html_escape(std::string_view text) {
  std::string o;
  o.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string markdown_to_html(std::string_view md) {
  std::vector<std::string_view> lines;
  for (std::size_t p = 0; p <= md.size();) {
    const auto q = md.find('\n', p);
    lines.push_back(md.substr(p, q == std::string_view::npos ? std::string_view::npos : q - p));
    if (q == std::string_view::npos) break;
    p = q + 1;
  }
  std::ostringstream o;
  std::size_t i = 0;
  auto blank = [&](std::size_t k) { return trim(lines[k]).empty(); };
  auto block_start = [&](std::string_view l) {
    l = trim(l);
    return starts_with(l, "#") || starts_with(l, "|") || starts_with(l, "- ");
  };
  while (i < lines.size()) {
    const std::string_view l = trim(lines[i]);
    if (l.empty()) {
      ++i;
    } else if (starts_with(l, "#")) {
      std::size_t n = l.find_first_not_of('#');
      if (n == std::string_view::npos) n = l.size();
      const int level = static_cast<int>(std::min<std::size_t>(n, 4));
      o << "<h" << level << ">" << inline_html(trim(l.substr(n))) << "</h" << level << ">\n";
      ++i;
    } else if (starts_with(l, "|")) {
      std::vector<std::string_view> rows;
      while (i < lines.size() && starts_with(trim(lines[i]), "|")) rows.push_back(lines[i++]);
      const bool header = rows.size() >= 2 && separator_row(rows[1]);
      o << "<table>\n";
      for (std::size_t r = 0; r < rows.size(); ++r) {
        if (header && r == 1) continue;
        const char* tag = header && r == 0 ? "th" : "td";
        o << "<tr>";
        for (const auto c : cells(rows[r]))
          o << "<" << tag << ">" << inline_html(c) << "</" << tag << ">";
        o << "</tr>\n";
      }
      o << "</table>\n";
    } else if (starts_with(l, "- ")) {
      o << "<ul>\n";
      while (i < lines.size() && starts_with(trim(lines[i]), "- "))
        o << "<li>" << inline_html(trim(trim(lines[i++]).substr(2))) << "</li>\n";
      o << "</ul>\n";
    } else {
      o << "<p>";
      bool first = true;
      while (i < lines.size() && !blank(i) && (first || !block_start(lines[i]))) {
        const std::string_view raw = lines[i];
        const bool hard_break = raw.size() >= 2 && raw.substr(raw.size() - 2) == "  ";
        o << (first ? "" : "\n") << inline_html(trim(raw)) << (hard_break ? "<br>" : "");
        first = false;
        ++i;
      }
      o << "</p>\n";
    }
  }
  return o.str();
}

std::string html_report(std::string_view title, std::string_view markdown,
                        const std::vector<HtmlFigure>& figures) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       // Nothing may be fetched: the file is the whole report (inline style and SVG only).
       "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src "
       "'unsafe-inline'\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
    << html_escape(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
    << markdown_to_html(markdown);
  if (!figures.empty()) {
    o << "<h2>Figures</h2>\n";
    for (const auto& f : figures)
      o << "<figure>\n"
        << f.svg_markup << "<figcaption>" << html_escape(f.caption) << "</figcaption>\n</figure>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace calib::io
