#include "calib/fit/png.hpp"

#include <cairo.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace calib::fit {
namespace {

// Owning handles: cairo objects are reference counted C objects, released by their destroy().
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check(cairo_status_t st, const char* what) {
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("PNG plot: ") + what + ": " + cairo_status_to_string(st));
}

void colour(cairo_t* c, Rgb k) { cairo_set_source_rgb(c, k.r / 255.0, k.g / 255.0, k.b / 255.0); }

void text(cairo_t* c, const PlotText& t) {
  cairo_save(c);
  cairo_set_font_size(c, t.size);
  cairo_text_extents_t e;
  cairo_text_extents(c, t.text.c_str(), &e);
  // SVG's text-anchor is relative to the advance width of the string, and so is this.
  const double shift = t.anchor == Anchor::start    ? 0.0
                       : t.anchor == Anchor::middle ? -0.5 * e.x_advance
                                                    : -e.x_advance;
  cairo_translate(c, t.x, t.y);
  if (t.vertical) cairo_rotate(c, -M_PI / 2);
  cairo_move_to(c, shift, 0);
  cairo_show_text(c, t.text.c_str());
  cairo_restore(c);
}

void marker(cairo_t* c, double x, double y) {
  cairo_new_sub_path(c);
  cairo_arc(c, x, y, kMarkerRadius, 0, 2 * M_PI);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string png_bytes(const PlotLayout& L) {
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, L.width, L.height));
  check(cairo_surface_status(surface.get()), "image surface");
  Context ctx(cairo_create(surface.get()));
  cairo_t* c = ctx.get();
  check(cairo_status(c), "context");
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  // SVG's default stroke width is 1 user unit: the same here, centred on the path as in SVG.
  cairo_set_line_width(c, 1.0);
  colour(c, kGridColour);
  for (const auto& g : L.grid) cairo_move_to(c, g.x1, g.y1), cairo_line_to(c, g.x2, g.y2);
  cairo_stroke(c);
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_rectangle(c, L.left, L.top, L.plot_w, L.plot_h);
  cairo_stroke(c);
  cairo_select_font_face(c, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (const auto& t : L.texts) text(c, t);
  cairo_set_line_join(c, CAIRO_LINE_JOIN_ROUND);
  for (const auto& s : L.series) {
    colour(c, s.colour);
    if (s.markers) {
      cairo_set_line_width(c, 1.0);
      for (const auto& q : s.points) marker(c, q[0], q[1]);
    } else {
      cairo_set_line_width(c, kLineWidth);
      for (std::size_t i = 0; i < s.points.size(); ++i)
        i == 0 ? cairo_move_to(c, s.points[i][0], s.points[i][1])
               : cairo_line_to(c, s.points[i][0], s.points[i][1]);
    }
    cairo_stroke(c);
  }
  for (const auto& e : L.legend) {
    colour(c, e.colour);
    if (e.markers) {
      cairo_set_line_width(c, 1.0);
      marker(c, e.x, e.y);
    } else {
      cairo_set_line_width(c, kLineWidth);
      cairo_move_to(c, e.x - 8, e.y), cairo_line_to(c, e.x + 8, e.y);
    }
    cairo_stroke(c);
  }
  check(cairo_status(c), "drawing");
  cairo_surface_flush(surface.get());
  std::string out;
  check(cairo_surface_write_to_png_stream(surface.get(), append, &out), "PNG encoding");
  return out;
}

std::string png_plot(const SvgPlot& plot, const std::vector<SvgSeries>& series) {
  return png_bytes(layout_plot(plot, series));
}

}  // namespace calib::fit
