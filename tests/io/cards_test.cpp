// Material cards: the 10-character formatter, the layout of a known card (docs/theory.md 8's
// MAT_027 example), write -> read-back of every card, and the readers' strictness.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <random>
#include <string>

#include "calib/io/cards.hpp"
#include "models/material_set.hpp"
#include "models/units.hpp"

using calib::io::CardSet;
using calib::io::format_int;
using calib::io::format_real;
using calib::io::InputError;
using calib::io::InputRule;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// The paper's set ([KM07] Table 1 / section 7.2), rho = 0.67 * 1020 kg/m^3 as in the example
// of docs/theory.md 8.
CardSet paper_set() {
  CardSet s;
  s.tyre = calib::models::MaterialSet{};
  s.rubber_density = 6.834e-4;
  s.cord_density = 6.834e-4;
  s.plate = calib::models::paper_plate_material();
  s.title = "KM07 Table 1";
  s.cord_element_length = 2.5;
  return s;
}

// Values as a fit produces them: full double precision, nothing round.
CardSet fitted_set() {
  CardSet s = paper_set();
  s.tyre.A1 = 0.51234567891234;
  s.tyre.A2 = 4.18765432198765;
  s.tyre.nu = 0.49537;
  s.tyre.form = calib::models::RubberForm::split;
  s.rubber_density = 1.02e-3 / 1.567;  // reduced, r = 0.567 (docs/theory.md 3.5): 6.509253e-4
  s.cord_density = s.rubber_density;
  s.tyre.cord_E = 251.234567891;
  s.tyre.cord_area = 3.0 * 3.047;                 // coarse-mesh beta scaling (docs/theory.md 3.5)
  s.cord_element_length = 2.5 * std::sqrt(10.0);  // a mesh diagonal, 7.9057 mm
  // 12-point hardening table: more than the 8 EPS/ES pairs, so LCSS + *DEFINE_CURVE.
  calib::models::HardeningTable h;
  for (int i = 0; i < 12; ++i) {
    const double ep = i == 0 ? 0.0 : 0.001234567 * std::pow(1.5, i);
    h.plastic_strain.push_back(ep);
    h.stress.push_back(276.0 + 812.3456789 * std::sqrt(ep));
  }
  s.plate->hardening = h;
  s.plate->rho = 2.78e-3;
  return s;
}

double rel(double a, double b) {
  return a == b ? 0.0 : std::fabs(a - b) / std::max(std::fabs(a), std::fabs(b));
}

// The deck line of `text` that follows the line equal to `after` (0 = the next one).
std::string line_after(const std::string& text, const std::string& after, int skip = 0) {
  std::size_t k = text.find("\n" + after + "\n");
  REQUIRE(k != std::string::npos);
  k += after.size() + 2;
  for (int i = 0; i < skip; ++i) k = text.find('\n', k) + 1;
  return text.substr(k, text.find('\n', k) - k);
}

std::string replace_line(std::string text, const std::string& from, const std::string& to) {
  const std::size_t k = text.find(from);
  REQUIRE(k != std::string::npos);
  return text.replace(k, from.size(), to);
}

// The rule broken and the text of an InputError thrown by `f`.
template <class F> std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::bad_card);
    return e.what();
  }
  FAIL("no InputError");
  return "";
}

}  // namespace

TEST_CASE("format_real on extreme values", "[cards][format]") {
  CHECK(format_real(0.0) == "       0.0");
  CHECK(format_real(-0.0) == "       0.0");
  CHECK(format_real(1e-9) == "      1e-9");
  CHECK(format_real(123456789.0) == "123456789.");
  CHECK(format_real(1234567890.0) == "1234567890");  // exact beats "1.23457e9"
  CHECK(format_real(-1.5) == "      -1.5");
  CHECK(format_real(-1.234567891e-5) == "-1.2346e-5");
  CHECK(format_real(6.834e-4) == "  6.834e-4");
  CHECK(format_real(72000.0) == "   72000.0");
  CHECK(format_real(0.495) == "     0.495");
  CHECK(format_real(1e21) == "      1e21");
  CHECK(format_real(-1e-300) == "   -1e-300");
  CHECK(format_real(-1.2345678e-300) == "-1.23e-300");
  CHECK(format_real(DBL_MAX) == "1.7976e308");    // "1.7977e308" would overflow to inf
  CHECK(format_real(1.0 / 3.0) == ".333333333");  // dropping "0" keeps a 9th digit
  CHECK(format_real(-2.0 / 3.0) == "-.66666667");
  CHECK(format_real(1.0 / 3.0, 20) == "  0.3333333333333333");  // shortest exact spelling
  CHECK_THROWS_AS(format_real(-1.5e-300, 4), std::invalid_argument);
  CHECK_THROWS_AS(format_real(std::nan(""), 10), std::invalid_argument);
  CHECK_THROWS_AS(format_real(INFINITY, 10), std::invalid_argument);
  CHECK(format_int(0) == "         0");
  CHECK(format_int(-123456789) == "-123456789");
  CHECK_THROWS_AS(format_int(12345678901LL), std::invalid_argument);
}

// What 10 characters can hold (cards.hpp): positive values in [1e-3, 1e8) keep 7 significant
// digits (relative error <= 5e-7), positive values with a one-digit exponent 6 (<= 5e-6);
// negative values one digit fewer. Checked on 20 000 random values per range.
TEST_CASE("format_real precision bound by magnitude", "[cards][format]") {
  std::mt19937_64 rng(20070647);
  struct Range {
    double lo_exp, hi_exp, bound;
  };
  for (const Range r : {Range{-3, 8, 5e-7}, Range{-9, 9, 5e-6}}) {
    std::uniform_real_distribution<double> ex(r.lo_exp, r.hi_exp);
    double worst = 0, worst_neg = 0;
    for (int i = 0; i < 20000; ++i) {
      const double v = std::pow(10.0, ex(rng));
      for (const double x : {v, -v}) {
        const std::string s = format_real(x);
        REQUIRE(s.size() == 10);
        const double back = std::stod(s);
        (x > 0 ? worst : worst_neg) = std::max(x > 0 ? worst : worst_neg, rel(back, x));
      }
    }
    INFO("range 1e" << r.lo_exp << "..1e" << r.hi_exp);
    CHECK(worst <= r.bound);
    CHECK(worst_neg <= 10 * r.bound);
  }
}

// docs/theory.md 8, *MAT_MOONEY-RIVLIN_RUBBER example for the paper's set:
//            1 6.834e-04     0.495       0.5       4.2       0.0
//          0.0       0.0       0.0         0
// We write 6.834e-4 (one character shorter, same number); every field must end in the same
// column (10, 20, ...) and hold the same number.
TEST_CASE("MAT_027 card matches the docs/theory.md example layout", "[cards][layout]") {
  const std::string k = calib::io::lsdyna_keyword(paper_set());
  const std::string card1 = line_after(k, "*MAT_MOONEY-RIVLIN_RUBBER", 1);
  const std::string card2 = line_after(k, "*MAT_MOONEY-RIVLIN_RUBBER", 3);
  CHECK(line_after(k, "*MAT_MOONEY-RIVLIN_RUBBER", 0) ==
        "$      MID       RHO        PR         A         B       REF");
  CHECK(card1 == "         1  6.834e-4     0.495       0.5       4.2       0.0");
  CHECK(card2 == "       0.0       0.0       0.0         0");
  const std::string example1 = "         1 6.834e-04     0.495       0.5       4.2       0.0";
  REQUIRE(card1.size() == example1.size());
  for (std::size_t f = 0; f < 6; ++f) {
    const std::string a = card1.substr(10 * f, 10), b = example1.substr(10 * f, 10);
    INFO("field " << f + 1);
    CHECK(a.back() != ' ');  // right-justified: the field's last column is used
    CHECK(std::stod(a) == std::stod(b));
  }
  // The reader takes the example line itself.
  const std::string deck = "*KEYWORD\n*MAT_MOONEY-RIVLIN_RUBBER\n" + example1 +
                           "\n       0.0       0.0       0.0         0\n*END\n";
  const auto d = calib::io::parse_lsdyna_keyword(deck, "example.k");
  REQUIRE(d.rubber);
  CHECK(d.rubber->mid == 1);
  CHECK(d.rubber->ro == 6.834e-4);
  CHECK(d.rubber->pr == 0.495);
  CHECK(d.rubber->a == 0.5);
  CHECK(d.rubber->b == 4.2);
}

TEST_CASE("LS-DYNA deck of the paper's set reads back exactly", "[cards][lsdyna]") {
  const CardSet s = paper_set();
  const std::string k = calib::io::lsdyna_keyword(s);
  CHECK_THAT(k, StartsWith("*KEYWORD\n$ units: mm-ms-g-N-MPa-mJ\n"));
  CHECK_THAT(k, Contains("\n*END\n"));
  for (std::size_t a = 0, b; (b = k.find('\n', a)) != std::string::npos; a = b + 1)
    CHECK(b - a <= 80);
  const auto d = calib::io::parse_lsdyna_keyword(k, "paper.k");
  CHECK(d.units == calib::units::kSystemName);
  // Every number of the paper's set has at most 6 significant digits: exact in 10 columns.
  REQUIRE(d.rubber);
  CHECK(d.rubber->mid == 1);
  CHECK(d.rubber->ro == s.rubber_density);
  CHECK(d.rubber->pr == s.tyre.nu);
  CHECK(d.rubber->a == s.tyre.A1);
  CHECK(d.rubber->b == s.tyre.A2);
  REQUIRE(d.cord);
  CHECK(d.cord->mid == 2);
  CHECK(d.cord->ro == s.cord_density);
  CHECK(d.cord->e == 250.0);
  CHECK(d.cord->lcid == 0);
  CHECK(d.cord->iread == 0);
  REQUIRE(d.cord_section);
  CHECK(d.cord_section->secid == 2);
  CHECK(d.cord_section->elform == 6);
  CHECK(d.cord_section->ca == 3.0);
  CHECK(d.cord_section->vol == 7.5);  // CA * L0 = 3 mm^2 * 2.5 mm (docs/theory.md 3.2)
  CHECK(d.cord_section->offset == 0.0);
  REQUIRE(d.plate);
  CHECK(d.plate->mid == 3);
  CHECK(d.plate->ro == 2.7e-3);
  CHECK(d.plate->e == 72.0e3);
  CHECK(d.plate->pr == 0.33);
  CHECK(d.plate->sigy == 276.0);
  CHECK_FALSE(d.plate->fail);
  CHECK(d.plate->lcss == 0);  // Table 2 has 7 points: the EPS/ES cards
  CHECK(d.plate->eps == calib::models::table2_aluminium().plastic_strain);
  CHECK(d.plate->es == calib::models::table2_aluminium().stress);
  CHECK(d.curves.empty());
  // The known MAT_071 and SECTION_BEAM lines, column by column.
  CHECK(line_after(k, "*MAT_CABLE_DISCRETE_BEAM", 1) ==
        "         2  6.834e-4     250.0         0       0.0       0.0       0.0         0");
  CHECK(line_after(k, "*SECTION_BEAM", 1) ==
        "         2         6       1.0       2.0       0.0       0.0       0.0");
  CHECK(line_after(k, "*SECTION_BEAM", 3) ==
        "       7.5       0.0         0       3.0       0.0         0         0         0");
  CHECK(line_after(k, "*MAT_PIECEWISE_LINEAR_PLASTICITY", 5) ==
        "       0.0  0.002405   0.00426   0.00752   0.01781   0.06635   0.08906");
}

// Relative 1e-6: the fitted values here are moduli O(0.5..1e5) written in fixed notation with
// >= 8 significant digits (<= 5e-8) and densities O(1e-4..1e-3) in scientific notation with 6
// (6.50925e-4: 5.2e-7); the 20-column curve points are exact. A density whose mantissa is near
// 1 (e.g. 1.000004e-3) would only meet 5e-6 - see "format_real precision bound by magnitude".
TEST_CASE("LS-DYNA deck of a fitted set reads back to relative 1e-6, >8 points go to LCSS",
          "[cards][lsdyna]") {
  const CardSet s = fitted_set();
  const auto d = calib::io::parse_lsdyna_keyword(calib::io::lsdyna_keyword(s), "fit.k");
  const double tol = 1e-6;
  REQUIRE(d.rubber);
  CHECK(rel(d.rubber->ro, s.rubber_density) <= tol);
  CHECK(rel(d.rubber->pr, s.tyre.nu) <= tol);
  CHECK(rel(d.rubber->a, s.tyre.A1) <= tol);
  CHECK(rel(d.rubber->b, s.tyre.A2) <= tol);
  REQUIRE(d.cord);
  CHECK(rel(d.cord->ro, s.cord_density) <= tol);
  CHECK(rel(d.cord->e, s.tyre.cord_E) <= tol);
  REQUIRE(d.cord_section);
  CHECK(rel(d.cord_section->ca, s.tyre.cord_area) <= tol);
  CHECK(rel(d.cord_section->vol, s.tyre.cord_area * *s.cord_element_length) <= tol);
  REQUIRE(d.plate);
  CHECK(rel(d.plate->ro, s.plate->rho) <= tol);
  CHECK(d.plate->lcss == 3);
  CHECK(d.plate->eps.empty());
  REQUIRE(d.curves.size() == 1);
  const auto& c = d.curves[0];
  CHECK(c.lcid == 3);
  CHECK(c.sfa == 1.0);
  CHECK(c.sfo == 1.0);
  REQUIRE(c.points.size() == 12);
  for (std::size_t i = 0; i < 12; ++i) {
    CHECK(c.points[i].first == s.plate->hardening.plastic_strain[i]);  // 20 columns: exact
    CHECK(c.points[i].second == s.plate->hardening.stress[i]);
  }
  // The split-form warning is written, wrapped to 80 columns.
  CHECK_THAT(calib::io::lsdyna_keyword(s),
             Contains("$ constants fitted with the split (Abaqus) form"));
}

TEST_CASE("Abaqus/CalculiX deck reads back exactly, D1 from nu", "[cards][abaqus]") {
  for (const CardSet& s : {paper_set(), fitted_set()}) {
    const std::string inp = calib::io::abaqus_inp(s);
    CHECK_THAT(inp, StartsWith("** units: mm-ms-g-N-MPa-mJ\n"));
    CHECK_THAT(inp, Contains("CalculiX has no *NO COMPRESSION"));
    const auto d = calib::io::parse_abaqus_inp(inp, "tyre.inp");
    CHECK(d.units == calib::units::kSystemName);
    REQUIRE(d.materials.size() == 3);
    const auto& r = d.materials[0];
    CHECK(r.name == "RUBBER");
    CHECK(*r.density == s.rubber_density);  // shortest round-trip spelling: exact
    REQUIRE(r.mooney_rivlin);
    CHECK((*r.mooney_rivlin)[0] == s.tyre.A1);
    CHECK((*r.mooney_rivlin)[1] == s.tyre.A2);
    const double mu0 = 2.0 * (s.tyre.A1 + s.tyre.A2);
    CHECK((*r.mooney_rivlin)[2] ==
          Approx(3.0 * (1.0 - 2.0 * s.tyre.nu) / (mu0 * (1.0 + s.tyre.nu))).epsilon(1e-14));
    const auto& c = d.materials[1];
    CHECK(c.name == "CORD");
    CHECK(*c.density == s.cord_density);
    CHECK(c.elastic->first == s.tyre.cord_E);
    CHECK(c.elastic->second == s.tyre.cord_nu);
    const auto& p = d.materials[2];
    CHECK(p.name == "PLATE");
    CHECK(*p.density == s.plate->rho);
    CHECK(p.elastic->first == s.plate->E);
    CHECK(p.elastic->second == s.plate->nu);
    REQUIRE(p.plastic.size() == s.plate->hardening.stress.size());
    for (std::size_t i = 0; i < p.plastic.size(); ++i) {
      CHECK(p.plastic[i].first == s.plate->hardening.stress[i]);
      CHECK(p.plastic[i].second == s.plate->hardening.plastic_strain[i]);
    }
  }
  // docs/theory.md 1.5: paper values give D1 = 2.135e-3 1/MPa (printed to 4 digits).
  const auto d = calib::io::parse_abaqus_inp(calib::io::abaqus_inp(paper_set()));
  CHECK((*d.materials[0].mooney_rivlin)[2] == Approx(2.135e-3).epsilon(5e-4));
  CHECK_THAT(calib::io::abaqus_inp(paper_set()),
             Contains("*HYPERELASTIC, MOONEY-RIVLIN\n0.5, 4.2, 0.00213"));
  CHECK_THAT(calib::io::abaqus_inp(paper_set()), Contains("*PLASTIC\n276., 0.\n315.4, 0.002405\n"));
}

TEST_CASE("LS-DYNA reader is strict on field widths and structure", "[cards][strict]") {
  const std::string good = calib::io::lsdyna_keyword(paper_set());
  const std::string card1 = "         1  6.834e-4     0.495       0.5       4.2       0.0";
  const auto bad = [&](const std::string& to) { return replace_line(good, card1, to); };
  // The line number of card 1 in the deck, for the expected messages.
  REQUIRE(good.find(card1) != std::string::npos);
  const std::size_t card1_line = [&] {
    std::size_t n = 1;
    for (std::size_t i = 0; i < good.find(card1); ++i) n += good[i] == '\n';
    return n;
  }();
  const std::string at = "k.k:" + std::to_string(card1_line) + ": *MAT_MOONEY-RIVLIN_RUBBER card 1";

  // PR shifted one column left: it no longer ends in column 30.
  CHECK_THAT(
      input_error([&] {
        calib::io::parse_lsdyna_keyword(
            bad("         1  6.834e-4    0.495        0.5       4.2       0.0"), "k.k");
      }),
      StartsWith(at +
                 " field 3 'PR' (columns 21-30): bad card: \"    0.495 \" is not right-justified"));
  // Two numbers run together across a field boundary.
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(
                   bad("         1  6.834e-4     0.495  0.5  4.2       0.0"), "k.k");
             }),
             StartsWith(at + " field 4 'A' (columns 31-40): bad card: embedded blank"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(
                   bad("       1.0  6.834e-4     0.495       0.5       4.2       0.0"), "k.k");
             }),
             StartsWith(at + " field 1 'MID' (columns 1-10): bad card: \"1.0\" is not an integer"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(bad("1,6.834e-4,0.495,0.5,4.2,0.0"), "k.k");
             }),
             StartsWith(at + ": bad card: free-format (comma) card"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(
                   bad("         1\t6.834e-4     0.495       0.5       4.2       0.0"), "k.k");
             }),
             StartsWith(at + ": bad card: tab character"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(bad(card1 + "         1         2         3"),
                                               "k.k");
             }),
             StartsWith(at + ": bad card: text beyond column 60"));
  CHECK_THAT(
      input_error([&] {
        calib::io::parse_lsdyna_keyword(
            bad("         1  6.834e-4     0.495       abc       4.2       0.0"), "k.k");
      }),
      StartsWith(at + " field 4 'A' (columns 31-40): bad card: \"abc\" is not a finite number"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(bad("         1          "
                                                   "     0.495       0.5       4.2       0.0"),
                                               "k.k");
             }),
             StartsWith(at + " field 2 'RHO': bad card: blank, but required"));
  // Structure.
  CHECK_THAT(input_error(
                 [&] { calib::io::parse_lsdyna_keyword(replace_line(good, "*END\n", ""), "k.k"); }),
             Contains(": bad card: no *END: truncated deck?"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(
                   replace_line(good, "*SECTION_BEAM", "*SECTION_SHELL"), "k.k");
             }),
             Contains("*SECTION_SHELL: bad card: keyword not read by calib"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(
                   replace_line(good, "       0.0       0.0       0.0         0\n", ""), "k.k");
             }),
             Contains("*MAT_MOONEY-RIVLIN_RUBBER: bad card: expected 2 card(s), found 1"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword(replace_line(good, "       0.0  0.002405   0.00426",
                                                            "       0.0  0.002405          "),
                                               "k.k");
             }),
             Contains("card 3 field 3: bad card: EPS and ES must be given in pairs"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_lsdyna_keyword("*MAT_CABLE_DISCRETE_BEAM\n*END\n", "k.k");
             }),
             StartsWith("k.k:1: bad card: the deck must start with *KEYWORD"));
}

TEST_CASE("Abaqus reader is strict on value counts and keywords", "[cards][strict]") {
  const std::string good = calib::io::abaqus_inp(paper_set());
  CHECK_THAT(
      input_error(
          [&] { calib::io::parse_abaqus_inp(replace_line(good, "0.5, 4.2, ", "0.5, "), "t.inp"); }),
      Contains(
          ": bad card: *HYPERELASTIC, MOONEY-RIVLIN (C10, C01, D1): expected 3 value(s), found 2"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp(replace_line(good, "0.5, 4.2, ", "0.5, x, "), "t.inp");
             }),
             Contains(": field 2: bad card: \"x\" is not a finite number"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp(
                   replace_line(good, "*HYPERELASTIC, MOONEY-RIVLIN", "*HYPERELASTIC, NEO HOOKE"),
                   "t.inp");
             }),
             Contains("*HYPERELASTIC: bad card: only MOONEY-RIVLIN"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp(replace_line(good, "*PLASTIC", "*PLASTIC, RATE=1"),
                                           "t.inp");
             }),
             Contains("*PLASTIC: bad card: parameter \"RATE=1\" is not read by calib"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp(replace_line(good, "276., 0.\n", "276., 0.001\n"),
                                           "t.inp");
             }),
             Contains("field 2: bad card: the first *PLASTIC point must be at plastic strain 0"));
  CHECK_THAT(input_error([&] { calib::io::parse_abaqus_inp("*DENSITY\n1e-3\n", "t.inp"); }),
             StartsWith("t.inp:1: *DENSITY: bad card: material option outside a *MATERIAL block"));
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp("*MATERIAL, NAME=X\n*DENSITY\n*ELASTIC\n1, 2\n",
                                           "t.inp");
             }),
             StartsWith("t.inp:2: bad card: keyword without a data line"));
}

TEST_CASE("export rejects values that cannot be a valid card", "[cards]") {
  CardSet s = paper_set();
  s.rubber_density = 0.0;
  CHECK_THROWS_AS(calib::io::lsdyna_keyword(s), std::invalid_argument);
  s = paper_set();
  s.tyre.A1 = std::nan("");
  CHECK_THROWS_AS(calib::io::abaqus_inp(s), std::invalid_argument);
  s = paper_set();
  s.plate->hardening.plastic_strain[0] = 0.001;
  CHECK_THROWS_AS(calib::io::lsdyna_keyword(s), std::invalid_argument);
  // No cable length known: VOL is 0 and the deck says why.
  s = paper_set();
  s.cord_element_length.reset();
  const std::string k = calib::io::lsdyna_keyword(s);
  CHECK_THAT(k, Contains("$ VOL = 0: cable element length unknown, cord mass NOT included"));
  CHECK(calib::io::parse_lsdyna_keyword(k).cord_section->vol == 0.0);
}

TEST_CASE("card readers reject a vertical tab or form feed in a card line", "[cards][strict]") {
  const std::string k = calib::io::lsdyna_keyword(paper_set());
  const std::string card1 = "         1  6.834e-4     0.495       0.5       4.2       0.0";
  // A form feed where a blank was: not white space to trim, but an error naming the line.
  for (const char* c : {"\f", "\v"}) {
    INFO(int(c[0]));
    std::string shifted = card1;
    shifted[0] = c[0];
    CHECK_THAT(input_error([&] {
                 calib::io::parse_lsdyna_keyword(replace_line(k, card1, shifted), "k.k");
               }),
               Contains("vertical tab or form feed"));
    CHECK_THAT(input_error([&] {
                 calib::io::parse_lsdyna_keyword(replace_line(k, "*END", std::string("*END") + c),
                                                 "k.k");
               }),
               Contains("vertical tab or form feed"));
  }
  const std::string inp = calib::io::abaqus_inp(paper_set());
  CHECK_THAT(input_error([&] {
               calib::io::parse_abaqus_inp(replace_line(inp, "\n*DENSITY\n", "\n*DENSITY\f\n"),
                                           "t.inp");
             }),
             Contains("vertical tab or form feed"));
  // In a comment it is only text.
  CHECK_NOTHROW(
      calib::io::parse_abaqus_inp(replace_line(inp, "** units:", "**\f units:"), "t.inp"));
}
