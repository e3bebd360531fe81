// OpenRadioss /MAT/LAW42 export: the written card is parsed back and its Ogden terms must give
// the Mooney-Rivlin nominal stress of models/homogeneous.hpp in uniaxial (and equibiaxial and
// planar) incompressible deformation, the card layout follows the Reference Guide's field
// widths, and the reader is strict.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "calib/io/cards.hpp"
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"

using calib::io::CardSet;
using calib::io::InputError;
using calib::io::InputRule;
using calib::models::Mode;
using Catch::Matchers::Contains;

namespace {

CardSet fitted_rubber(double a1, double a2, double nu) {
  CardSet s;
  s.tyre.A1 = a1;
  s.tyre.A2 = a2;
  s.tyre.nu = nu;
  s.rubber_density = 1.02e-3 / 1.567;  // reduced density, r = 0.567 (docs/theory.md 3.5)
  s.cord_density = s.rubber_density;
  s.title = "radioss test";
  return s;
}

// Incompressible Ogden nominal stress for W = sum mu_p/alpha_p (l1^a + l2^a + l3^a - 3)
// (OpenRadioss LAW42): P = dW/dl with the lateral stretches of each mode eliminated.
double ogden_nominal(Mode m, const std::array<double, 10>& mu, const std::array<double, 10>& al,
                     double l) {
  double P = 0.0;
  for (std::size_t p = 0; p < 10; ++p) {
    if (mu[p] == 0.0) continue;
    const double a = al[p];
    switch (m) {
      case Mode::uniaxial:
        P += mu[p] * (std::pow(l, a - 1) - std::pow(l, -a / 2 - 1));
        break;  // (l, l^-1/2, l^-1/2)
      case Mode::equibiaxial:
        P += mu[p] * (std::pow(l, a - 1) - std::pow(l, -2 * a - 1));
        break;  // (l, l, l^-2)
      case Mode::planar:
        P += mu[p] * (std::pow(l, a - 1) - std::pow(l, -a - 1));
        break;  // (l, 1, 1/l)
    }
  }
  return P;
}

std::string line_of(const std::string& text, const std::string& starts) {
  std::size_t a = 0;
  while (a < text.size()) {
    const std::size_t nl = text.find('\n', a);
    const std::string l = text.substr(a, nl - a);
    if (l.rfind(starts, 0) == 0) return l;
    a = nl + 1;
  }
  return "";
}

}  // namespace

TEST_CASE("LAW42 card read back reproduces the Mooney-Rivlin nominal stress to 1e-10",
          "[cards][radioss]") {
  // Full-precision fitted constants, one Drucker-unstable pair (C10 < 0), Table 1.
  for (const auto& [a1, a2] :
       {std::pair{0.51234567891234, 4.18765432198765}, std::pair{-0.3, 6.9}, std::pair{0.5, 4.2}}) {
    INFO("A1 " << a1 << " A2 " << a2);
    const CardSet s = fitted_rubber(a1, a2, 0.49537);
    const std::string text = calib::io::radioss_inc(s);
    const auto d = calib::io::parse_radioss(text, "tyre_openradioss.inc");
    REQUIRE(d.rubber);
    const auto& m = *d.rubber;
    CHECK(m.mat_id == 1);
    CHECK(m.unit_id == 1);
    CHECK(m.alpha[0] == 2.0);
    CHECK(m.alpha[1] == -2.0);
    CHECK(m.nu == 0.49537);
    for (std::size_t p = 2; p < 10; ++p) CHECK(m.mu[p] == 0.0);
    for (double l : {0.3, 0.5, 0.8, 0.95, 1.0, 1.05, 1.5, 2.0, 3.5, 7.6}) {
      for (Mode mode : {Mode::uniaxial, Mode::equibiaxial, Mode::planar}) {
        const double ref = calib::models::nominal_stress_incompressible(mode, a1, a2, l);
        const double got = ogden_nominal(mode, m.mu, m.alpha, l);
        INFO("mode " << calib::models::to_string(mode) << " stretch " << l << ": MR " << ref
                     << ", Ogden " << got);
        CHECK(std::fabs(got - ref) <= 1e-10 * std::max(1.0, std::fabs(ref)));
      }
    }
    // Initial bulk modulus the starter computes from Nu equals the Abaqus split form's 2/D1
    // (docs/theory.md 1.5): K = (sum mu alpha)(1+nu)/(3(1-2nu)).
    double gs = 0.0;
    for (std::size_t p = 0; p < 10; ++p) gs += m.mu[p] * m.alpha[p];
    const double K = gs * (1.0 + m.nu) / (3.0 * (1.0 - 2.0 * m.nu));
    const auto split = calib::models::MooneyRivlinSplit<double>::from_nu(a1, a2, 0.49537);
    CHECK(K == Approx(2.0 / split.D1).epsilon(1e-12));
    CHECK(m.rho == Approx(1.02e-3 / 1.567).epsilon(1e-15));
  }
}

TEST_CASE("LAW42 layout: field widths of the Reference Guide, units block, blank cards",
          "[cards][radioss][layout]") {
  const std::string text = calib::io::radioss_inc(fitted_rubber(0.5, 4.2, 0.495));
  INFO(text);
  CHECK(text.rfind("# units: mm-ms-g-N-MPa-mJ\n", 0) == 0);
  CHECK_THAT(text, Contains("\n/UNIT/1\n"));
  CHECK(line_of(text, "                   g") ==
        "                   g                  mm                  ms");
  CHECK_THAT(text, Contains("\n/MAT/LAW42/1/1\nRUBBER radioss test\n"));
  // mu_1 = 2 C10 = 1 in columns 1-20, mu_2 = -2 C01 = -8.4 in 21-40; alpha likewise.
  CHECK(line_of(text, "                 1.0") == "                 1.0                -8.4");
  CHECK(line_of(text, "                 2.0") == "                 2.0                -2.0");
  CHECK(line_of(text, "               0.495") ==
        "               0.495");  // Nu in columns 1-20, the rest blank
  for (std::size_t a = 0; a < text.size();) {
    const std::size_t nl = text.find('\n', a);
    CHECK(nl - a <= 100);
    a = nl + 1;
  }
  // The two blank cards (mu_6..10, alpha_6..10) are there: 7 cards after the header.
  const auto d = calib::io::parse_radioss(text);
  REQUIRE(d.unit);
  CHECK(d.unit->mass == "g");
  CHECK(d.unit->length == "mm");
  CHECK(d.unit->time == "ms");
  CHECK(d.units == "mm-ms-g-N-MPa-mJ");
}

TEST_CASE("LAW42 reader is strict and export refuses what LAW42 cannot hold",
          "[cards][radioss][strict]") {
  const std::string good = calib::io::radioss_inc(fitted_rubber(0.5, 4.2, 0.495));
  const auto expect_bad = [](const std::string& text, const std::string& needle) {
    try {
      calib::io::parse_radioss(text, "x.inc");
      FAIL("no InputError; expected " << needle);
    } catch (const InputError& e) {
      CHECK(e.rule() == InputRule::bad_card);
      CHECK_THAT(e.what(), Contains(needle));
    }
  };
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto k = t.find(from);
    REQUIRE(k != std::string::npos);
    return t.replace(k, from.size(), to);
  };
  expect_bad(replace("                 1.0                -8.4",
                     "                1.0                 -8.4"),
             "not right-justified");
  expect_bad(replace("                 1.0                -8.4",
                     "                 1.0                -8.4" + std::string(60, ' ') + "x"),
             "line longer than 100 columns");
  expect_bad(replace("                 1.0                -8.4", "\t1.0"), "tab character");
  // A lost blank card shifts alpha into mu_6..10.
  expect_bad(replace("#               mu_6 .. mu_10: blank card\n\n", ""),
             "must be the blank card");
  expect_bad(replace("/MAT/LAW42/1/1", "/MAT/LAW42/x/1"), "mat_ID \"x\" is not a positive integer");
  expect_bad(good + "/PROP/SOLID/1\nsolid\n", "keyword not read by calib");
  expect_bad("# nothing\n", "no /UNIT or /MAT/LAW42 block");

  CHECK_THROWS_AS(calib::io::radioss_inc(fitted_rubber(0.5, 4.2, 0.0)),
                  std::invalid_argument);  // Nu 0 reads as 0.495
  CHECK_THROWS_AS(calib::io::radioss_inc(fitted_rubber(-4.2, 4.2, 0.495)),
                  std::invalid_argument);  // sum mu alpha = 0
}

TEST_CASE("LAW42 reader rejects a vertical tab or form feed in a card line",
          "[cards][radioss][strict]") {
  std::string t = calib::io::radioss_inc(fitted_rubber(0.5, 4.2, 0.495));
  const auto k = t.find("/MAT/LAW42/1/1");
  REQUIRE(k != std::string::npos);
  t.insert(k + 14, "\f");
  try {
    calib::io::parse_radioss(t, "x.inc");
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::bad_card);
    CHECK_THAT(e.what(), Contains("vertical tab or form feed"));
  }
}
