#include "calib/fit/plot.hpp"

#include "calib/fit/png.hpp"
#include "calib/fit/svg.hpp"
#include "calib/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace calib::fit {
namespace {

double nice_number(double x, bool round) {
  const double e = std::floor(std::log10(x)), f = x / std::pow(10.0, e);
  double nf;
  if (round)
    nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else
    nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << (std::abs(v) < 1e-12 ? 0.0 : v);
  return os.str();
}

// Margins around the frame, px: room for the y tick labels and label (left), the title (top)
// and the x tick labels and label (bottom).
constexpr double kLeft = 70, kRight = 20, kTop = 36, kBottom = 50;

}  // namespace

std::string Rgb::hex() const {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", r, g, b);
  return s;
}

Rgb series_colour(std::size_t k) {
  static constexpr Rgb colours[] = {{0x1f, 0x77, 0xb4}, {0xd6, 0x27, 0x28}, {0x2c, 0xa0, 0x2c},
                                    {0xff, 0x7f, 0x0e}, {0x94, 0x67, 0xbd}, {0x8c, 0x56, 0x4b},
                                    {0xe3, 0x77, 0xc2}, {0x7f, 0x7f, 0x7f}};
  return colours[k % std::size(colours)];
}

double PlotLayout::px(double x) const { return left + (x - x0) / (x1 - x0) * plot_w; }
double PlotLayout::py(double y) const {
  const double t = log_y ? std::log10(std::max(y, 1e-300)) : y;
  return top + plot_h - (t - y0) / (y1 - y0) * plot_h;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double range = nice_number(hi - lo, false);
  const double step = nice_number(range / std::max(target - 1, 1), true);
  std::vector<double> t;
  for (double v = std::floor(lo / step) * step; v <= std::ceil(hi / step) * step + 0.5 * step;
       v += step)
    t.push_back(v);
  return t;
}

PlotLayout layout_plot(const SvgPlot& p, const std::vector<SvgSeries>& series) {
  PlotLayout L;
  L.width = p.width, L.height = p.height, L.log_y = p.log_y;
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!p.log_y || y > 0);
  };
  auto ty = [&](double y) { return p.log_y ? std::log10(y) : y; };
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, ty(s.y[i])), ymax = std::max(ymax, ty(s.y[i]));
    }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  const auto xt = nice_ticks(xmin, xmax);
  std::vector<double> yt;
  if (p.log_y) {  // one tick per decade
    for (double e = std::floor(ymin); e <= std::ceil(ymax) + 1e-9; e += 1) yt.push_back(e);
    if (yt.size() < 2) yt.push_back(yt.back() + 1);
  } else {
    yt = nice_ticks(ymin, ymax);
  }
  L.x0 = xt.front(), L.x1 = xt.back(), L.y0 = yt.front(), L.y1 = yt.back();
  L.left = kLeft, L.top = kTop, L.plot_w = p.width - kLeft - kRight,
  L.plot_h = p.height - kTop - kBottom;
  const double bottom = L.top + L.plot_h;
  auto yt_px = [&](double t) { return bottom - (t - L.y0) / (L.y1 - L.y0) * L.plot_h; };

  L.texts.push_back({p.width / 2.0, 20, p.title, Anchor::middle, 14});
  for (double t : xt) {
    L.grid.push_back({L.px(t), L.top, L.px(t), bottom});
    L.texts.push_back({L.px(t), bottom + 16, num(t), Anchor::middle});
  }
  for (double t : yt) {
    L.grid.push_back({L.left, yt_px(t), L.left + L.plot_w, yt_px(t)});
    L.texts.push_back({L.left - 6, yt_px(t) + 4, p.log_y ? "1e" + num(t) : num(t), Anchor::end});
  }
  L.texts.push_back({L.left + L.plot_w / 2, p.height - 12.0, p.xlabel, Anchor::middle});
  L.texts.push_back({16, L.top + L.plot_h / 2, p.ylabel, Anchor::middle, 12, true});
  std::size_t rows = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const Rgb colour = series_colour(s.colour >= 0 ? static_cast<std::size_t>(s.colour) : k);
    SeriesGeometry g{colour, s.markers, {}};
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (usable(s.x[i], s.y[i])) g.points.push_back({L.px(s.x[i]), L.py(s.y[i])});
    L.series.push_back(std::move(g));
    if (s.label.empty()) continue;
    // Legend rows 16 px apart inside the frame's top-left corner; the sample sits left of the
    // label.
    const double baseline = L.top + 14 + 16.0 * static_cast<double>(rows++);
    L.legend.push_back({colour, s.markers, L.left + 14, baseline - 4});
    L.texts.push_back({L.left + 28, baseline, s.label, Anchor::start});
  }
  return L;
}

WrittenPlot write_plot_files(const std::filesystem::path& stem, const SvgPlot& plot,
                             const std::vector<SvgSeries>& series) {
  const PlotLayout layout = layout_plot(plot, series);
  WrittenPlot w{stem, stem, svg_markup(layout), plot.title};
  w.svg += ".svg";
  w.png += ".png";
  io::write_file_atomically(w.svg, w.svg_markup);
  io::write_file_atomically(w.png, png_bytes(layout));
  return w;
}

io::HtmlFigure html_figure(const WrittenPlot& w) {
  return {w.title + " - " + w.svg.filename().string() + ", " + w.png.filename().string(),
          w.svg_markup};
}

}  // namespace calib::fit
