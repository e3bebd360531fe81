// Yeoh cards (calib/io/lsdyna_cards.cpp, abaqus_cards.cpp, radioss_cards.cpp; the law of
// models/yeoh.hpp): LS-DYNA *MAT_HYPERELASTIC_RUBBER (MAT_077_H, N = 0) and Abaqus/CalculiX
// *HYPERELASTIC, YEOH written and read back, D1 from nu as the law computes it; OpenRadioss
// block format refused with the way out in the message.
#include <catch2/catch.hpp>

#include <string>

#include "calib/io/cards.hpp"
#include "models/rubber_law.hpp"

using calib::io::CardSet;
using Catch::Matchers::Contains;

namespace {

CardSet yeoh_set() {
  CardSet s;
  s.tyre.form = *calib::models::parse_rubber_form("yeoh");
  s.tyre.A1 = 0.9;  // C10
  s.tyre.C20 = -0.05;
  s.tyre.C30 = 0.01;
  s.tyre.nu = 0.495;
  s.rubber_density = 6.834e-4;
  s.cord_density = 6.834e-4;
  s.title = "Yeoh";
  s.cord_element_length = 2.5;
  return s;
}

}  // namespace

// The constants are short decimals, so the 10-column fields and the Abaqus
// numbers keep them exactly; D1 is compared with models::Yeoh::from_nu to
// round-off of the shortest spelling.
TEST_CASE("Yeoh cards read back: MAT_077_H and *HYPERELASTIC, YEOH", "[cards][yeoh]") {
  const CardSet s = yeoh_set();
  const std::string k = calib::io::lsdyna_keyword(s);
  CHECK_THAT(k, Contains("*MAT_HYPERELASTIC_RUBBER"));
  CHECK(k.find("*MAT_MOONEY-RIVLIN_RUBBER") == std::string::npos);
  const auto d = calib::io::parse_lsdyna_keyword(k, "yeoh.k");
  REQUIRE(d.rubber_yeoh);
  CHECK(!d.rubber);
  CHECK(d.rubber_yeoh->mid == s.ids.rubber_mid);
  CHECK(d.rubber_yeoh->n == 0);
  CHECK(d.rubber_yeoh->pr == 0.495);
  CHECK(d.rubber_yeoh->c10 == 0.9);
  CHECK(d.rubber_yeoh->c20 == -0.05);
  CHECK(d.rubber_yeoh->c30 == 0.01);
  CHECK(d.rubber_yeoh->c01 == 0.0);
  CHECK(d.rubber_yeoh->ro == 6.834e-4);

  const std::string inp = calib::io::abaqus_inp(s);
  CHECK_THAT(inp, Contains("*HYPERELASTIC, YEOH"));
  const auto a = calib::io::parse_abaqus_inp(inp, "yeoh.inp");
  REQUIRE(a.materials.size() >= 1);
  REQUIRE(a.materials[0].yeoh);
  CHECK(!a.materials[0].mooney_rivlin);
  const auto y = calib::models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495);
  const auto& c = *a.materials[0].yeoh;
  CHECK(c[0] == 0.9);
  CHECK(c[1] == -0.05);
  CHECK(c[2] == 0.01);
  CHECK(c[3] == Approx(y.D1).epsilon(1e-15));

  // D2, D3 are written as kYeohNoHigherVolumetric (CalculiX replaces a zero D by its own value);
  // the reader takes that or Abaqus's 0 and refuses a finite higher term it could not honour.
  CHECK_THAT(inp, Contains("0.011148272017837245, 1.e+30, 1.e+30\n"));
  auto with_d2 = [&](const std::string& d2) {
    const std::string line = "*HYPERELASTIC, YEOH\n";
    std::string t = inp;
    const auto at = t.find(line) + line.size();
    const auto end = t.find('\n', at);
    t.replace(at, end - at, "0.9, -0.05, 0.01, 0.003, " + d2 + ", 0");
    return t;
  };
  CHECK(calib::io::parse_abaqus_inp(with_d2("0"), "yeoh.inp").materials[0].yeoh);
  CHECK_THROWS_WITH(calib::io::parse_abaqus_inp(with_d2("0.5"), "yeoh.inp"),
                    Contains("yeoh.inp") && Contains("field 5") && Contains("D2, D3"));

  CHECK_THROWS_WITH(calib::io::radioss_inc(s), Contains("--format lsdyna"));
}
