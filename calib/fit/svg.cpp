#include "calib/fit/svg.hpp"

#include <sstream>

namespace calib::fit {
namespace {

// Text and attribute content: the labels come from user input (experiment names, titles).
std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

const char* anchor_name(Anchor a) {
  return a == Anchor::start ? "start" : a == Anchor::middle ? "middle" : "end";
}

void marker(std::ostream& os, double x, double y, const std::string& colour) {
  os << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << kMarkerRadius
     << "\" fill=\"none\" stroke=\"" << colour << "\"/>";
}

}  // namespace

std::string svg_markup(const PlotLayout& L) {
  std::ostringstream os;
  // viewBox: scales as a whole when a page sizes it (report.html's figures), pixels unchanged
  // otherwise.
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << L.width << "\" height=\""
     << L.height << "\" viewBox=\"0 0 " << L.width << " " << L.height
     << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const auto& g : L.grid)
    os << "<line x1=\"" << g.x1 << "\" y1=\"" << g.y1 << "\" x2=\"" << g.x2 << "\" y2=\"" << g.y2
       << "\" stroke=\"" << kGridColour.hex() << "\"/>\n";
  os << "<rect x=\"" << L.left << "\" y=\"" << L.top << "\" width=\"" << L.plot_w << "\" height=\""
     << L.plot_h << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (const auto& t : L.texts) {
    os << "<text x=\"" << t.x << "\" y=\"" << t.y << "\" text-anchor=\"" << anchor_name(t.anchor)
       << "\"";
    if (t.size != 12) os << " font-size=\"" << t.size << "\"";
    if (t.vertical) os << " transform=\"rotate(-90 " << t.x << " " << t.y << ")\"";
    os << ">" << esc(t.text) << "</text>\n";
  }
  for (const auto& s : L.series) {
    const std::string c = s.colour.hex();
    if (s.markers) {
      for (const auto& q : s.points) marker(os, q[0], q[1], c), os << "\n";
    } else {
      os << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"" << kLineWidth
         << "\" points=\"";
      for (const auto& q : s.points) os << q[0] << "," << q[1] << " ";
      os << "\"/>\n";
    }
  }
  for (const auto& e : L.legend) {
    if (e.markers)
      marker(os, e.x, e.y, e.colour.hex());
    else
      os << "<line x1=\"" << e.x - 8 << "\" y1=\"" << e.y << "\" x2=\"" << e.x + 8 << "\" y2=\""
         << e.y << "\" stroke=\"" << e.colour.hex() << "\" stroke-width=\"" << kLineWidth << "\"/>";
    os << "\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string svg_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series) {
  return svg_markup(layout_plot(plot, series));
}

}  // namespace calib::fit
