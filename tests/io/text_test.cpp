// calib/io's text primitives (calib/io/text.hpp): the one white-space set of trim() and the
// whole-token number parsers the CSV and card readers share.
#include <catch2/catch.hpp>

#include <string>

#include "calib/io/text.hpp"

using calib::io::to_double;
using calib::io::to_integer;
using calib::io::trim;

TEST_CASE("trim drops the C locale's white space at both ends, nothing else", "[text]") {
  for (const char c : std::string(" \t\n\v\f\r")) {
    const std::string ws(1, c);
    INFO(int(c));
    CHECK(trim(ws + "a b" + ws) == "a b");
  }
  CHECK(trim("").empty());
  CHECK(trim(" \t\r\n").empty());
  CHECK(trim("\x01x\x01") == "\x01x\x01");  // a control character is no white space
  CHECK(trim("a\xa0") == "a\xa0");          // nor a byte of a UTF-8 no-break space
}

TEST_CASE("to_double and to_integer take the whole token or nothing", "[text]") {
  CHECK(*to_double("6.834e-4") == 6.834e-4);
  CHECK(*to_double("+1.5") == 1.5);
  CHECK(*to_double("1.e-05") == 1e-5);
  CHECK(!to_double("1.5x"));
  CHECK(!to_double(" 1.5"));
  CHECK(!to_double("inf"));
  CHECK(!to_double("nan"));
  CHECK(!to_double("1e999"));
  CHECK(!to_double(""));
  CHECK(!to_double("+"));
  CHECK(*to_integer("+12") == 12);
  CHECK(*to_integer("-3") == -3);
  CHECK(!to_integer("1.0"));
  CHECK(!to_integer("99999999999999999999"));
  CHECK(calib::io::upper("mat_rigid-1") == "MAT_RIGID-1");
}
