// The fixed-column card writer and reader shared by the LS-DYNA and OpenRadioss cards and the
// runnable decks (calib/io/fixed_format.hpp): field placement, trailing blanks, the names line,
// layout errors, and the reader's strictness. Expected strings are written out by hand from
// the rule "right-justified in its width".
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "calib/io/error.hpp"
#include "calib/io/fixed_format.hpp"

using calib::io::FixedCard;
using calib::io::FixedField;
using calib::io::FixedReadRules;
using calib::io::InputError;
using Catch::Matchers::Contains;

namespace {

constexpr FixedField layout[] = {{"MID", true, 10}, {"RO", false, 10}, {"X", false, 20}};
constexpr FixedReadRules rules{"tab!", "comma!"};

std::string read_error(const std::string& card, const FixedReadRules& r = rules) {
  try {
    calib::io::read_fixed_card("f.k", 7, "*CARD card 1", card, layout, r);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no InputError for \"" << card << "\"");
  return "";
}

}  // namespace

TEST_CASE("FixedCard right-justifies each field and drops trailing blanks", "[format]") {
  CHECK(FixedCard().i(1).r(6.834e-4).r(0.495).str() == "         1  6.834e-4     0.495");
  CHECK(FixedCard().i(12, 8).r(1.5, 16).str() == "      12             1.5");
  // Blank fields inside a card stay, blank fields at its end go.
  CHECK(FixedCard().blank().i(3).blank().blank().str() == "                   3");
  CHECK(FixedCard().str().empty());
  CHECK_THROWS_AS(FixedCard().i(12345678901LL), std::invalid_argument);
}

TEST_CASE("names_line and layout_card place names and values in the layout's columns", "[format]") {
  CHECK(calib::io::names_line(layout, '$') == "$      MID        RO                   X");
  CHECK(calib::io::names_line(layout, '#') == "#      MID        RO                   X");
  using calib::io::Blank;
  using calib::io::I;
  using calib::io::R;
  CHECK(calib::io::layout_card(layout, {I(2), R(250.0), R(-1.5)}) ==
        "         2     250.0                -1.5");
  CHECK(calib::io::layout_card(layout, {I(2), I(0), Blank()}) == "         2         0");
  CHECK_THROWS_AS(calib::io::layout_card(layout, {R(2.0), R(1.0), R(1.0)}), std::logic_error);
  CHECK_THROWS_AS(calib::io::layout_card(layout, {I(2), R(1.0)}), std::logic_error);
}

TEST_CASE("read_fixed_card reads what layout_card writes and rejects shifted fields", "[format]") {
  const auto f = calib::io::read_fixed_card(
      "f.k", 7, "*CARD card 1", "         2     250.0                -1.5", layout, rules);
  REQUIRE(f.size() == 3);
  CHECK(*f[0] == 2.0);
  CHECK(*f[1] == 250.0);
  CHECK(*f[2] == -1.5);
  const auto g = calib::io::read_fixed_card("f.k", 7, "*CARD card 1", "         2", layout, rules);
  CHECK(g[0]);
  CHECK(!g[1]);
  CHECK(!g[2]);

  CHECK_THAT(read_error("        2 "),
             Contains("f.k:7: *CARD card 1 field 1 'MID' (columns 1-10)"));
  CHECK_THAT(read_error("        2 "), Contains("is not right-justified"));
  CHECK_THAT(read_error("       2.5"), Contains("\"2.5\" is not an integer"));
  CHECK_THAT(read_error("         2   1.0 2.0"), Contains("embedded blank"));
  CHECK_THAT(read_error("         2       abc"), Contains("\"abc\" is not a finite number"));
  CHECK_THAT(read_error("         2\t"), Contains("tab!"));
  CHECK_THAT(read_error("         2,1"), Contains("comma!"));
  // Without a comma rule a comma is just a character that is not a number.
  CHECK_THAT(read_error("       2,1", {"tab!", nullptr}), Contains("\"2,1\" is not an integer"));
  CHECK_THAT(read_error(std::string(40, ' ') + "1"),
             Contains("text beyond column 40 (the last field, X, ends there): \"1\""));
}
