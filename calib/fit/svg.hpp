// SVG back-end of the plot layout (calib/fit/plot.hpp): a small line/marker plot writer with no
// plotting dependency. The layout (axes, ticks, legend, pixel positions) is shared with the PNG
// back-end (calib/fit/png.hpp).
//
// Example:
//   std::string s = calib::fit::svg_plot({.title = "tension_y", .xlabel = "strain", .ylabel =
//   "stress [MPa]"},
//                                        {{"measured", x, y, true}, {"fitted", x, yf, false}});
#pragma once

#include "calib/fit/plot.hpp"

#include <string>
#include <vector>

namespace calib::fit {

// Standalone SVG document (also valid inline in HTML5: no XML prolog, no ids).
std::string svg_markup(const PlotLayout& layout);

std::string svg_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series);

}  // namespace calib::fit
