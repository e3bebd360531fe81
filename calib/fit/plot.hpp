// One plot description, one layout, two back-ends: the layout (axes, "nice" 1-2-5 ticks after
// Heckbert's Graphics Gems "nice numbers", labels, legend, series mapped to pixels) is computed
// here once; svg.cpp writes it as SVG markup and png.cpp draws it with cairo, so the SVG and the
// PNG of a plot cannot drift apart (same pixel positions, same colours).
//
// Example:
//   const calib::fit::SvgPlot p{.title = "tension_y", .xlabel = "strain", .ylabel = "stress
//   [MPa]"}; const std::vector<calib::fit::SvgSeries> s{{"measured", x, y, true}, {"fitted", x, yf,
//   false}}; calib::fit::write_plot_files("fits/out/table1/fit_tension_y", p, s);  // .svg and
//   .png, atomically
#pragma once

#include "calib/io/html.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace calib::fit {

struct SvgSeries {
  std::string label;  // legend text; an empty label has no legend row
  std::vector<double> x, y;
  bool markers = false;  // markers only (measured) vs polyline (model)
  int colour = -1;       // series_colour index; -1: the series' position (a measured curve and
                         // its model share one colour when both give the same index)
};

// The plot description, shared by the SVG and the PNG back-ends.
struct SvgPlot {
  std::string title, xlabel, ylabel;
  bool log_y = false;
  int width = 640, height = 420;
};

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  std::string hex() const;  // "#1f77b4"
};

// Series colours in order (matplotlib's "tab10", distinguishable in print and on screen).
Rgb series_colour(std::size_t k);

enum class Anchor { start, middle, end };

struct PlotText {
  double x = 0, y = 0;  // pixel position of the baseline's anchor point
  std::string text;     // plain text (each back-end escapes as its format needs)
  Anchor anchor = Anchor::start;
  double size = 12;       // font size, px
  bool vertical = false;  // rotated by -90 deg about (x, y)
};

struct PlotSegment {
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
};

struct SeriesGeometry {
  Rgb colour;
  bool markers = false;
  std::vector<std::array<double, 2>>
      points;  // pixels; non-finite (and, on log y, <= 0) values dropped
};

struct LegendEntry {
  Rgb colour;
  bool markers = false;
  double x = 0, y = 0;  // centre of the sample (marker, or the middle of a short line)
};

struct PlotLayout {
  int width = 0, height = 0;
  double left = 0, top = 0, plot_w = 0, plot_h = 0;  // the frame, pixels
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range of the frame (y in log10 on log_y)
  bool log_y = false;
  std::vector<PlotSegment> grid;  // light grey grid lines at the ticks
  std::vector<PlotText> texts;    // title, tick labels, axis labels, legend labels
  std::vector<SeriesGeometry> series;
  std::vector<LegendEntry> legend;  // one per labelled series, same order

  // The data -> pixel mapping the series were drawn with (tests use it to find the curves).
  double px(double x) const;
  double py(double y) const;
};

inline constexpr double kMarkerRadius = 3.0;  // px
inline constexpr double kLineWidth = 1.8;     // px, series polylines
inline constexpr Rgb kGridColour{0xdd, 0xdd, 0xdd};

// Ticks covering [lo, hi] with about `target` steps of 1, 2 or 5 x 10^k.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

PlotLayout layout_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series);

struct WrittenPlot {
  std::filesystem::path svg, png;
  std::string svg_markup;  // what went into the .svg, for embedding inline (report.html)
  std::string title;
};

// Writes <stem>.svg and <stem>.png (each atomically, calib/io/atomic_file.hpp) from one layout.
WrittenPlot write_plot_files(const std::filesystem::path& stem, const SvgPlot& plot,
                             const std::vector<SvgSeries>& series);

// The plot as a report.html figure: the SVG inline, captioned with its title and file names.
io::HtmlFigure html_figure(const WrittenPlot& plot);

}  // namespace calib::fit
