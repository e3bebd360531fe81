// Reals on Abaqus / CalculiX data lines (calib/io/inp_number.hpp): the decimal point rule, the
// shortest exact spelling of the material cards, the 13 digits of the ccx decks. Expected
// strings by hand from printf's %g and the shortest round trip.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "calib/io/inp_number.hpp"
#include "calib/io/text.hpp"

using calib::io::inp_number;

TEST_CASE("inp_number always writes a decimal point, before the exponent", "[format]") {
  CHECK(inp_number(0.0) == "0.");
  CHECK(inp_number(-0.0) == "0.");
  CHECK(inp_number(3.0) == "3.");
  CHECK(inp_number(210000.0) == "210000.");
  CHECK(inp_number(0.5) == "0.5");
  CHECK(inp_number(1e-5) == "1.e-05");
  CHECK(inp_number(1.5e-5) == "1.5e-05");
  CHECK(inp_number(6.834e-4) == "0.0006834");
  CHECK(inp_number(1e15, 13) == "1.e+15");
  CHECK(inp_number(3.0, 13) == "3.");
  CHECK(inp_number(1.0 / 3.0, 13) == "0.3333333333333");
  CHECK(inp_number(-1.2345678901234e-100, 13) == "-1.234567890123e-100");
  CHECK_THROWS_AS(inp_number(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  CHECK_THROWS_AS(inp_number(std::numeric_limits<double>::infinity(), 13), std::invalid_argument);
}

TEST_CASE("inp_number without a digit count reads back to the same double", "[format]") {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> expo(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double x = mant(rng) * std::pow(10.0, expo(rng));
    const std::string s = inp_number(x);
    INFO(s);
    CHECK(s.find('.') != std::string::npos);
    const auto back = calib::io::to_double(s);
    REQUIRE(back);
    CHECK(*back == x);
  }
}
