#include "calib/fit/svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace calib::fit {
namespace {

double nice_number(double x, bool round) {
  const double e = std::floor(std::log10(x)), f = x / std::pow(10.0, e);
  double nf;
  if (round) nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << (std::abs(v) < 1e-12 ? 0.0 : v);
  return os.str();
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double range = nice_number(hi - lo, false);
  const double step = nice_number(range / std::max(target - 1, 1), true);
  std::vector<double> t;
  for (double v = std::floor(lo / step) * step; v <= std::ceil(hi / step) * step + 0.5 * step; v += step) t.push_back(v);
  return t;
}

std::string svg_plot(const SvgPlot& p, const std::vector<SvgSeries>& series) {
  static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  auto ty = [&](double y) { return p.log_y ? std::log10(std::max(y, 1e-300)) : y; };
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (p.log_y && s.y[i] <= 0)) continue;
      xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, ty(s.y[i])), ymax = std::max(ymax, ty(s.y[i]));
    }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  const auto xt = nice_ticks(xmin, xmax), yt = p.log_y ? [&] {
    std::vector<double> t;
    for (double e = std::floor(ymin); e <= std::ceil(ymax) + 1e-9; e += 1) t.push_back(e);
    if (t.size() < 2) t.push_back(t.back() + 1);
    return t;
  }()
                                                       : nice_ticks(ymin, ymax);
  const double x0 = xt.front(), x1 = xt.back(), y0 = yt.front(), y1 = yt.back();
  const double L = 70, R = 20, T = 36, B = 50, W = p.width - L - R, H = p.height - T - B;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * W; };
  auto Y = [&](double y) { return T + H - (ty(y) - y0) / (y1 - y0) * H; };
  auto Yt = [&](double t) { return T + H - (t - y0) / (y1 - y0) * H; };
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << p.width << "\" height=\"" << p.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"" << p.width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << esc(p.title) << "</text>\n";
  for (double t : xt)
    os << "<line x1=\"" << X(t) << "\" y1=\"" << T << "\" x2=\"" << X(t) << "\" y2=\"" << T + H << "\" stroke=\"#ddd\"/>"
       << "<text x=\"" << X(t) << "\" y=\"" << T + H + 16 << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  for (double t : yt)
    os << "<line x1=\"" << L << "\" y1=\"" << Yt(t) << "\" x2=\"" << L + W << "\" y2=\"" << Yt(t) << "\" stroke=\"#ddd\"/>"
       << "<text x=\"" << L - 6 << "\" y=\"" << Yt(t) + 4 << "\" text-anchor=\"end\">" << (p.log_y ? "1e" + num(t) : num(t)) << "</text>\n";
  os << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W << "\" height=\"" << H << "\" fill=\"none\" stroke=\"black\"/>\n";
  os << "<text x=\"" << L + W / 2 << "\" y=\"" << p.height - 12 << "\" text-anchor=\"middle\">" << esc(p.xlabel) << "</text>\n";
  os << "<text x=\"16\" y=\"" << T + H / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << T + H / 2 << ")\">" << esc(p.ylabel) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const char* c = colors[k % 8];
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]) && (!p.log_y || s.y[i] > 0))
          os << "<circle cx=\"" << X(s.x[i]) << "\" cy=\"" << Y(s.y[i]) << "\" r=\"3\" fill=\"none\" stroke=\"" << c << "\"/>\n";
    } else {
      os << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.8\" points=\"";
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]) && (!p.log_y || s.y[i] > 0)) os << X(s.x[i]) << "," << Y(s.y[i]) << " ";
      os << "\"/>\n";
    }
    const double ly = T + 14 + 16 * k;
    if (s.markers) os << "<circle cx=\"" << L + 14 << "\" cy=\"" << ly - 4 << "\" r=\"3\" fill=\"none\" stroke=\"" << c << "\"/>";
    else os << "<line x1=\"" << L + 6 << "\" y1=\"" << ly - 4 << "\" x2=\"" << L + 22 << "\" y2=\"" << ly - 4 << "\" stroke=\"" << c << "\" stroke-width=\"1.8\"/>";
    os << "<text x=\"" << L + 28 << "\" y=\"" << ly << "\">" << esc(s.label) << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace calib::fit
