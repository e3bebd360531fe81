// report.html of a real (closed-form, homogeneous-specimen) fit: the same content as report.md,
// every user string escaped, nothing external, and - rendered by headless Chromium - a page
// that actually shows its tables and plots.
#include "calib/fit/definition.hpp"
#include "calib/fit/registry.hpp"
#include "calib/fit/report.hpp"
#include "calib/io/html.hpp"
#include "fit_test_util.hpp"
#include "models/homogeneous.hpp"
#include "png_decode.hpp"
#include "tests/test_files.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace calib::fit;
using nlohmann::json;

namespace {

using calib::test::slurp;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// A Treloar-like rubber fit: uniaxial and equibiaxial curves of A1 = 0.16, A2 = 0.007 MPa (the
// README's stretch-3 joint fit) with +-2 % deterministic scatter, so R^2 < 1 and the intervals
// are finite. The names carry HTML metacharacters, as a user's names may.
const char* kUni = "uniaxial <Treloar & co>";
const char* kFitName = "rubber \"A&B\" <fit>";

struct FitOutputs {
  FitResult result;
  FitDefinition def;
  std::filesystem::path out;
};

FitOutputs run_small_fit(const std::string& tag) {
  const auto dir = fit_test::temp_dir(tag);
  using calib::models::Mode;
  auto curve = [](Mode m, double lmax, int n, double phase) {
    std::vector<double> x = fit_test::linspace(1.05, lmax, n), y;
    for (std::size_t i = 0; i < x.size(); ++i)
      y.push_back(calib::models::nominal_stress_incompressible(m, 0.16, 0.007, x[i]) *
                  (1 + 0.02 * std::sin(1.7 * i + phase)));
    return std::pair{x, y};
  };
  const auto [xu, yu] = curve(Mode::uniaxial, 2.4, 12, 0.0);
  const auto [xb, yb] = curve(Mode::equibiaxial, 2.4, 10, 1.0);
  fit_test::write_csv(dir / "uni.csv", xu, yu);
  fit_test::write_csv(dir / "equi.csv", xb, yb);
  const json j{{"name", kFitName},
               {"description", "Homogeneous-block rubber fit for the report test <not markup>."},
               {"parameters",
                {{"A1", {{"value", 0.3}, {"free", true}, {"lower", 0.0}, {"upper", 5.0}}},
                 {"A2", {{"value", 0.05}, {"free", true}, {"lower", -1.0}, {"upper", 5.0}}}}},
               {"experiments",
                json::array({{{"name", kUni},
                              {"csv", "uni.csv"},
                              {"specimen", "homogeneous"},
                              {"settings", {{"mode", "uniaxial"}, {"compressible", false}}}},
                             {{"name", "equibiaxial"},
                              {"csv", "equi.csv"},
                              {"specimen", "homogeneous"},
                              {"settings", {{"mode", "equibiaxial"}, {"compressible", false}}}}})}};
  FitOutputs o{{}, parse_definition(j, dir), dir / "out"};
  o.result = run_fit(o.def, default_registry(), {});
  write_outputs(o.result, o.def, o.out);
  return o;
}

}  // namespace

TEST_CASE("report.html: report.md's content, escaped, figures inline, nothing external",
          "[fit][html]") {
  const auto o = run_small_fit("report_html");
  REQUIRE(o.result.converged);
  CHECK(o.result.parameters.at("A1").value == Approx(0.16).epsilon(0.05));
  const std::string html = slurp(o.out / "report.html"), md = slurp(o.out / "report.md");
  REQUIRE(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("</html>") != std::string::npos);
  // Every table cell and heading of report.md is in the HTML (escaped): the same content.
  std::istringstream lines(md);
  int cells = 0;
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("#", 0) == 0) {
      const auto text = l.substr(l.find_first_not_of("# "));
      CHECK(html.find(">" + calib::io::html_escape(text) + "</h") != std::string::npos);
    } else if (l.rfind("|", 0) == 0 && l.find("---") == std::string::npos) {
      std::istringstream row(l.substr(1));
      for (std::string c; std::getline(row, c, '|');) {
        const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
        if (a == std::string::npos) continue;
        const std::string cell = calib::io::html_escape(c.substr(a, b - a + 1));
        const bool found = html.find("<td>" + cell + "</td>") != std::string::npos ||
                           html.find("<th>" + cell + "</th>") != std::string::npos;
        if (!found) FAIL_CHECK("cell not in report.html: " << cell);
        ++cells;
      }
    }
  }
  CHECK(cells > 40);  // parameter table, per-experiment table, correlations
  // The A1 value in the parameter table, as report.md prints it (6 significant digits).
  std::ostringstream a1;
  a1.precision(6);
  a1 << o.result.parameters.at("A1").value;
  CHECK(html.find("<tr><td>A1</td><td>" + a1.str() + "</td><td>MPa</td>") != std::string::npos);
  // User strings escaped, never raw.
  CHECK(html.find("uniaxial &lt;Treloar &amp; co&gt;") != std::string::npos);
  CHECK(html.find(kUni) == std::string::npos);
  CHECK(html.find("<title>Calibration report: rubber &quot;A&amp;B&quot; &lt;fit&gt;</title>") !=
        std::string::npos);
  CHECK(html.find(kFitName) == std::string::npos);
  CHECK(html.find("&lt;not markup&gt;") != std::string::npos);
  // Figures inline: two fits and the convergence plot, the same markup as the .svg files.
  CHECK(count(html, "<svg ") == 3);
  CHECK(html.find(slurp(o.out / "convergence.svg")) != std::string::npos);
  CHECK(html.find(slurp(o.out / ("fit_" + std::string(kUni) + ".svg"))) != std::string::npos);
  // Self-contained: no scripts, no links or sources, no CSS imports or urls; the only URL is the
  // SVG namespace name (an identifier, never fetched).
  for (const char* bad :
       {"<script", "src=", "href=", "url(", "@import", "<link", "<iframe", "<object"})
    CHECK(html.find(bad) == std::string::npos);
  CHECK(count(html, "://") == count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  CHECK(html.find("Content-Security-Policy") != std::string::npos);
  // The PNGs beside the SVGs.
  for (const char* f : {"convergence.png", "fit_equibiaxial.png"})
    CHECK(std::filesystem::exists(o.out / f));
}

TEST_CASE("report.html renders in headless Chromium: tables and plots on screen",
          "[fit][html][chromium]") {
  std::filesystem::path chromium;
  if (const char* path = std::getenv("PATH"))
    for (std::string_view rest = path; !rest.empty();) {
      const auto c = rest.find(':');
      const std::filesystem::path cand =
          std::filesystem::path(std::string(rest.substr(0, c))) / "chromium";
      if (chromium.empty() && std::filesystem::exists(cand)) chromium = cand;
      rest = c == std::string_view::npos ? std::string_view{} : rest.substr(c + 1);
    }
  const char* require = std::getenv("CALIB_REQUIRE_CHROMIUM");
  if (chromium.empty()) {
    if (require && std::string(require) == "1")
      FAIL("chromium not found on PATH and CALIB_REQUIRE_CHROMIUM=1");
    std::printf(
        "SKIPPED: chromium not found on PATH (set CALIB_REQUIRE_CHROMIUM=1 to make this a "
        "failure)\n");
    return;
  }
  const auto o = run_small_fit("report_chromium");
  const auto profile = o.out.parent_path() / "chromium_profile",
             shot = o.out.parent_path() / "report_screenshot.png";
  const auto log = o.out.parent_path() / "chromium.log";
  std::filesystem::create_directories(profile);
  // Headless, no sandbox (test jobs run as root in a container), no GPU, and nothing that would
  // reach the network; a fresh profile so no state leaks between runs. coreutils timeout bounds it.
  const std::string cmd =
      "timeout 60 '" + chromium.string() +
      "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking"
      " --disable-component-update --disable-sync --hide-scrollbars --user-data-dir='" +
      profile.string() + "' --screenshot='" + shot.string() + "' --window-size=1200,2000 'file://" +
      (o.out / "report.html").string() + "' > '" + log.string() + "' 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system(cmd.c_str());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("chromium: %.1f s, exit %d, screenshot %s\n", secs, rc, shot.string().c_str());
  INFO("command: " << cmd << "\nlog:\n" << slurp(log));
  REQUIRE(rc == 0);
  REQUIRE(std::filesystem::exists(shot));
  const auto im = png_test::read_png(shot);
  CHECK(im.width == 1200);
  CHECK(im.height == 2000);
  long ink = 0, red = 0, blue = 0;
  int red_top = im.height, red_bottom = -1;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto p = im.at(x, y);
      ink += p.r < 200 || p.g < 200 || p.b < 200;
      // Series colours 0 (#1f77b4, measured) and 1 (#d62728, fitted): only the figures have them.
      if (p.r > p.g + 60 && p.r > p.b + 60)
        ++red, red_top = std::min(red_top, y), red_bottom = std::max(red_bottom, y);
      if (p.b > p.r + 60 && p.b > p.g + 20) ++blue;
    }
  const double ink_fraction =
      static_cast<double>(ink) / (static_cast<double>(im.width) * im.height);
  std::printf(
      "chromium screenshot: %.2f %% non-white, %ld red and %ld blue pixels, red rows %d..%d\n",
      100 * ink_fraction, red, blue, red_top, red_bottom);
  CHECK(ink_fraction > 0.02);         // text and table rules of a whole report, not a blank page
  CHECK(ink_fraction < 0.6);          // nor an error page painted dark
  CHECK(red > 200);                   // a fitted curve drawn on screen
  CHECK(blue > 200);                  // measured markers drawn on screen
  CHECK(red_bottom - red_top > 100);  // spread over a plot, not one stray glyph
}
