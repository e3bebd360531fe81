// PNG back-end of the plot layout (calib/fit/plot.hpp), drawn with cairo's image surface and its
// toy text API in "DejaVu Sans" (Debian fonts-dejavu-core), so the PNG shows the same plot as
// the SVG beside it: same frame, ticks, legend and pixel positions of every point.
//
// Example:
//   std::string bytes = calib::fit::png_plot({.title = "tension_y"}, {{"fitted", x, yf, false}});
//   calib::io::write_file_atomically("fit_tension_y.png", bytes);
#pragma once

#include "calib/fit/plot.hpp"

#include <string>
#include <vector>

namespace calib::fit {

// The encoded PNG file (8-bit RGB, layout.width x layout.height, white background).
// Throws std::runtime_error naming cairo's status if cairo fails (e.g. out of memory).
std::string png_bytes(const PlotLayout& layout);

std::string png_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series);

}  // namespace calib::fit
