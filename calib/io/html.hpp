// Self-contained HTML reports (report.html beside report.md): the markdown the reports already
// write, converted here to HTML, plus the figures as inline SVG, in one file with its style
// inline and a Content-Security-Policy that forbids every external load (no scripts, fonts,
// images or network), so it opens the same in any browser, mail client or archive. One place
// for the fit report (calib/fit/report.cpp) and the validation reports
// (calib/cli/cmd_validate.cpp): calib/io is below both in the dependency direction
// (docs/design.md).
//
// Markdown understood (what calib's reports use): "#".."####" headings, paragraphs (a line
// ending in two spaces breaks the line), "- " lists, pipe tables with a "|---|" row under the
// header, **bold** and `code`. Everything else is text, HTML-escaped.
//
// Example:
//   calib::io::write_file_atomically(dir / "report.html",
//       calib::io::html_report("Calibration report: table1", markdown, {{"tension_y",
//       svg_markup}}));
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace calib::io {

// &, <, >, " and ' as entities: safe in element content and in quoted attribute values.
std::string html_escape(std::string_view text);

// The markdown subset above as an HTML fragment; all text is escaped.
std::string markdown_to_html(std::string_view markdown);

struct HtmlFigure {
  std::string caption;     // plain text, escaped on output
  std::string svg_markup;  // an <svg> element as calib/fit/svg.hpp writes it, embedded verbatim:
                           // its text is already escaped there (never pass user markup here)
};

// A complete HTML5 document: <title> from `title`, the converted markdown, then the figures.
std::string html_report(std::string_view title, std::string_view markdown,
                        const std::vector<HtmlFigure>& figures);

}  // namespace calib::io
