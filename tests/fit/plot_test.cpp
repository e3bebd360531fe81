// The plot layout and its PNG back-end (calib/fit/plot.hpp, png.hpp): render a known plot, decode
// the PNG with cairo and find the curves where the axis mapping puts them. The expected pixel
// positions are worked out by hand below from the documented margins (70 px left, 20 right,
// 36 top, 50 bottom) and the 1-2-5 ticks, not taken from the code under test.
#include "calib/fit/plot.hpp"
#include "calib/fit/png.hpp"
#include "calib/fit/svg.hpp"
#include "fit_test_util.hpp"
#include "png_decode.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace calib::fit;
using png_test::Pixel;

namespace {

// 640 x 420: frame x 70 .. 620 (550 px), y 36 .. 370 (334 px). Data x 0..10 (ticks 0, 2, .. 10),
// y 0..4 (ticks 0, 1, .. 4): px(x) = 70 + 55 x, py(y) = 370 - 83.5 y.
const SvgPlot kPlot{.title = "known plot", .xlabel = "x", .ylabel = "y"};
const std::vector<SvgSeries> kSeries{
    {"flat y = 1", {0, 10}, {1, 1}, false},      // colour 0, #1f77b4
    {"ramp y = 0.4 x", {0, 10}, {0, 4}, false},  // colour 1, #d62728
    {"marker (5, 3)", {5}, {3}, true}};          // colour 2, #2ca02c

// "Mostly this colour": the antialiased edge of a line is the colour blended with white, so the
// hue (which channel dominates by how much) is tested, not the exact value.
bool bluish(Pixel p) { return p.b > p.r + 60 && p.b > p.g + 20; }
bool reddish(Pixel p) { return p.r > p.g + 60 && p.r > p.b + 60; }
bool greenish(Pixel p) { return p.g > p.r + 40 && p.g > p.b + 40; }
bool white(Pixel p) { return p.r == 255 && p.g == 255 && p.b == 255; }

// Mean pixel-centre row (y + 0.5) of the pixels in column x matching `pred`; -1 if none.
template <class Pred>
double mean_row(const png_test::Image& im, int x, Pred pred, int* count = nullptr) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    if (pred(im.at(x, y))) sum += y + 0.5, ++n;
  if (count) *count = n;
  return n ? sum / n : -1;
}

}  // namespace

TEST_CASE("plot layout: frame, ticks and the data-to-pixel mapping", "[fit][plot]") {
  const PlotLayout L = layout_plot(kPlot, kSeries);
  CHECK(L.left == 70);
  CHECK(L.top == 36);
  CHECK(L.plot_w == 550);
  CHECK(L.plot_h == 334);
  CHECK(L.x0 == 0);
  CHECK(L.x1 == 10);
  CHECK(L.y0 == 0);
  CHECK(L.y1 == 4);
  CHECK(L.px(7) == Approx(455));
  CHECK(L.py(1) == Approx(286.5));
  CHECK(L.py(2.8) == Approx(136.2));
  CHECK(L.grid.size() == 6 + 5);  // x ticks 0..10 step 2, y ticks 0..4 step 1
  REQUIRE(L.series.size() == 3);
  CHECK(L.series[0].colour.hex() == "#1f77b4");
  CHECK(L.series[2].points.at(0)[0] == Approx(345));
  CHECK(L.series[2].points.at(0)[1] == Approx(119.5));
  // Log y: one tick per decade; 1 .. 1000 spans three decades, so 10 sits a third of the way up.
  const PlotLayout G = layout_plot({.title = {}, .xlabel = {}, .ylabel = {}, .log_y = true},
                                   {{"p", {0, 1, 2, 3}, {1, 10, 100, 1000}, false}});
  CHECK(G.y0 == 0);
  CHECK(G.y1 == 3);
  CHECK(G.py(10) == Approx(370 - 334.0 / 3));
  CHECK(G.series[0].points.size() == 4);
  // Non-positive values cannot be drawn on log y: dropped, not mapped to -infinity.
  const PlotLayout D = layout_plot({.title = {}, .xlabel = {}, .ylabel = {}, .log_y = true},
                                   {{"p", {0, 1, 2}, {0.0, -1.0, 10.0}, false}});
  CHECK(D.series[0].points.size() == 1);
}

TEST_CASE("SVG of the known plot: the same pixel positions as the layout", "[fit][plot]") {
  const std::string svg = svg_plot(kPlot, kSeries);
  CHECK(svg.find("points=\"70,286.5 620,286.5 \"") != std::string::npos);  // the flat line at y = 1
  CHECK(svg.find("<circle cx=\"345\" cy=\"119.5\" r=\"3\"") != std::string::npos);
  CHECK(svg.find("stroke=\"#d62728\"") != std::string::npos);
  // Labels are user text: escaped.
  const std::string esc = svg_plot({.title = "a<b & \"c\"", .xlabel = {}, .ylabel = {}},
                                   {{"x<y>", {0, 1}, {0, 1}, false}});
  CHECK(esc.find("a&lt;b &amp; &quot;c&quot;") != std::string::npos);
  CHECK(esc.find("x&lt;y&gt;") != std::string::npos);
  CHECK(esc.find("a<b") == std::string::npos);
}

TEST_CASE("PNG of the known plot: size, background, and each series where the mapping puts it",
          "[fit][plot]") {
  const png_test::Image im = png_test::decode_png(png_plot(kPlot, kSeries));
  REQUIRE(im.width == 640);
  REQUIRE(im.height == 420);
  // Empty corners (outside the frame, away from title and labels) are the white background.
  CHECK(white(im.at(3, 3)));
  CHECK(white(im.at(636, 416)));
  CHECK(white(im.at(636, 3)));
  // The frame's left edge x = 70 (1 px black centred on it: pixels 69 and 70 half covered).
  CHECK(std::min(im.at(69, 200).r, im.at(70, 200).r) < 160);
  // Flat blue line y = 1 -> row centre 286.5, in the column of x = 7 (px 455), 1.8 px thick.
  int n = 0;
  const double blue = mean_row(im, 455, bluish, &n);
  CHECK(std::abs(blue - 286.5) <= 1.0);
  CHECK(n >= 1);
  CHECK(n <= 4);
  // The same row further along (x = 9, px 565): a horizontal line is horizontal.
  CHECK(std::abs(mean_row(im, 565, bluish) - 286.5) <= 1.0);
  // Red ramp y = 0.4 x at x = 7: y = 2.8 -> row 136.2 (sloped, so a few px thick vertically).
  CHECK(std::abs(mean_row(im, 455, reddish) - 136.2) <= 1.5);
  // And at x = 5 (px 345): y = 2 -> row 203.
  CHECK(std::abs(mean_row(im, 345, reddish) - 203.0) <= 1.5);
  // Green marker: a hollow circle of radius 3 around (345, 119.5): ring on the right and left,
  // white in the middle (drawn as a marker, not a dot).
  CHECK((greenish(im.at(347, 119)) || greenish(im.at(348, 119))));
  CHECK((greenish(im.at(341, 119)) || greenish(im.at(342, 119))));
  CHECK_FALSE(greenish(im.at(345, 119)));
  // No green anywhere far from the marker and the legend (the legend's rows are at the top left).
  int stray = 0;
  for (int y = 150; y < 370; ++y)
    for (int x = 100; x < 620; ++x) stray += greenish(im.at(x, y));
  CHECK(stray == 0);
  // Text is drawn: the title (centred at x 320, baseline 20) darkens some pixels of its box.
  int dark = 0;
  for (int y = 6; y < 24; ++y)
    for (int x = 270; x < 370; ++x) dark += im.at(x, y).r < 128;
  CHECK(dark > 30);
}

TEST_CASE("write_plot_files: .svg and .png from one layout, the PNG decodes", "[fit][plot]") {
  const auto dir = fit_test::temp_dir("plot_files");
  const WrittenPlot w = write_plot_files(dir / "known", kPlot, kSeries);
  CHECK(w.svg == dir / "known.svg");
  CHECK(w.png == dir / "known.png");
  std::ifstream in(w.svg);
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str() == svg_plot(kPlot, kSeries));
  CHECK(s.str() == w.svg_markup);
  const auto im = png_test::read_png(w.png);
  CHECK(im.width == 640);
  CHECK(std::abs(mean_row(im, 455, bluish) - 286.5) <= 1.0);
  // Nothing else left behind (the atomic writer's temporaries are renamed or removed).
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 2);
}

TEST_CASE("a series may take another's colour, and an empty label has no legend row",
          "[fit][plot]") {
  // A measured curve and its model share a colour (calib/fit/history_report.cpp's loops).
  const std::vector<double> x{1.0, 2.0}, y{0.0, 1.0};
  const calib::fit::PlotLayout L =
      calib::fit::layout_plot({.title = "t", .xlabel = "x", .ylabel = "y"},
                              {{"a", x, y, true, 3}, {"", x, y, false, 3}, {"b", x, y, true}});
  REQUIRE(L.series.size() == 3);
  CHECK(L.series[0].colour.hex() == calib::fit::series_colour(3).hex());
  CHECK(L.series[1].colour.hex() == calib::fit::series_colour(3).hex());
  CHECK(L.series[2].colour.hex() == calib::fit::series_colour(2).hex());  // its position
  REQUIRE(L.legend.size() == 2);
  CHECK(L.legend[1].colour.hex() == calib::fit::series_colour(2).hex());
  CHECK(L.legend[1].y - L.legend[0].y == Approx(16.0));  // rows close up over the gap
}
