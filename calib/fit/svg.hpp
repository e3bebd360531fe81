// A small SVG line/marker plot writer (no plotting dependency): axes, "nice" ticks
// (1-2-5 steps, Heckbert's Graphics Gems "nice numbers"), labels, legend, optional log y.
//
// Example:
//   std::string s = calib::fit::svg_plot({.title = "tension_y", .xlabel = "strain", .ylabel = "stress [MPa]"},
//                                        {{"measured", x, y, true}, {"fitted", x, yf, false}});
#pragma once

#include <string>
#include <vector>

namespace calib::fit {

struct SvgSeries {
  std::string label;
  std::vector<double> x, y;
  bool markers = false;  // markers only (measured) vs polyline (model)
};

struct SvgPlot {
  std::string title, xlabel, ylabel;
  bool log_y = false;
  int width = 640, height = 420;
};

// Ticks covering [lo, hi] with about `target` steps of 1, 2 or 5 x 10^k.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

std::string svg_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series);

}  // namespace calib::fit
