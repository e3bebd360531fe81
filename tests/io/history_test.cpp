// Raw test-machine exports (experiments/vhb4910/PROVENANCE.md): Chinese column names in GBK and
// UTF-8, the units row "(s),(mm),(N)", quoted values, CRLF, leading blank lines; the measured
// history reader (calib/io/history.hpp) on them; and the rules around the new forms: a ragged
// or contradicting units row, an unknown unit there, a header that is no UTF-8 text and the
// metadata's "#<n>" column key that names it.
#include <catch2/catch.hpp>

#include <string>

#include "calib/io/csv.hpp"
#include "calib/io/history.hpp"
#include "models/units.hpp"

using calib::io::Curve;
using calib::io::CurveSpec;
using calib::io::InputError;
using calib::io::InputRule;

namespace {

const std::string kVhb = CALIB_VHB_DIR;
const std::string kGbk = kVhb + "/uniaxial_loading_unloading/0d01_1d5.csv";
const std::string kUtf8 = kVhb + "/single_step_relaxation/3d0.csv";

// The InputError of parsing `text` with `spec`; fails the test if there is none.
InputError parse_error(const std::string& text, const CurveSpec& spec,
                       const std::optional<nlohmann::json>& meta = std::nullopt) {
  try {
    calib::io::parse_curve(text, "x.csv", spec, meta);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError");
  throw;  // unreachable
}

}  // namespace

TEST_CASE("a GBK export with a units row reads as delivered", "[csv][history]") {
  // 0d01_1d5.csv: empty line 1, GBK names on line 2, units on line 3, quoted CRLF rows from 4.
  const Curve c = calib::io::read_curve(kGbk, {.x = {"time"}, .y = {"force"}});
  CHECK(c.x_name == "\u65f6\u95f4");  // 时间, now UTF-8
  CHECK(c.y_name == "\u529b");        // 力
  CHECK(c.x_unit == "s");
  CHECK(c.y_unit == "N");
  CHECK(c.header_line == 2);
  REQUIRE(c.x.size() == 5006);  // rows of the file (experiments/vhb4910/PROVENANCE.md)
  CHECK(c.lines.front() == 4);
  // Row 2: "0.0200","0.0001","0.0036"; the last: "100.0780","-0.0006","-0.0092".
  CHECK(c.x[1] == Approx(20.0));  // ms
  CHECK(c.y[1] == 0.0036);
  CHECK(c.x.back() == Approx(100078.0));
  CHECK(c.y.back() == -0.0092);
  const Curve d = calib::io::read_curve(
      kGbk, {.x = {"displacement"}, .y = {"force"}, .require_increasing_x = false});
  CHECK(d.x_name == "\u4f4d\u79fb");  // 位移
  CHECK(d.x_unit == "mm");
  CHECK(d.x.back() == -0.0006);
}

TEST_CASE("a UTF-8 export without quotes reads the same way", "[csv][history]") {
  const Curve c = calib::io::read_curve(kUtf8, {.x = {"time"}, .y = {"force"}});
  CHECK(c.x_name == "\u65f6\u95f4");
  CHECK(c.header_line == 1);
  REQUIRE(c.x.size() == 36164);
  CHECK(c.lines.front() == 3);
  // The last line has no line end: "1808.15,160.0001,0.6861".
  CHECK(c.x.back() == Approx(1808150.0));
  CHECK(c.y.back() == 0.6861);
}

TEST_CASE("read_stretch_history: stretch 1 + d / L0, stress F / A0, time in ms", "[csv][history]") {
  const calib::io::StretchHistory h = calib::io::read_stretch_history(
      kGbk, {.gauge_length_mm = 80.0, .area_mm2 = 22.0, .mode = {}});
  REQUIRE(h.time_ms.size() == 5006);
  CHECK(h.time_ms[1] == Approx(20.0));
  CHECK(h.stretch[1] == Approx(1.0 + 0.0001 / 80.0).epsilon(1e-15));
  CHECK(h.stress[1] == Approx(0.0036 / 22.0).epsilon(1e-15));  // N/mm^2 = MPa
  CHECK(h.stretch.back() == Approx(1.0 - 0.0006 / 80.0).epsilon(1e-15));
  CHECK(h.lines[1] == 5);
  CHECK(h.time_column == "\u65f6\u95f4 [s]");
  REQUIRE(h.conversion.size() == 2);
  CHECK(h.conversion[0]["rule"] == "e = d / L0");
  CHECK(h.conversion[1]["rule"] == "P = F / A0");
  // Without the geometry the conversion refuses, naming the displacement column.
  try {
    calib::io::read_stretch_history(kGbk);
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::bad_conversion);
    CHECK(e.line() == 2);
    CHECK(e.field() == "column '\u4f4d\u79fb' (2)");
  }
}

TEST_CASE("units row and foreign names: the rules", "[csv][history][bad]") {
  const CurveSpec time_force{.x = {"time"}, .y = {"force"}};
  SECTION("a units row with a cell too few is ragged, at its line") {
    const auto e = parse_error("time,force\n(s)\n0,1\n1,2\n2,3\n", time_force);
    // "(s)" alone is a units row of one cell under a two-column header.
    CHECK(e.rule() == InputRule::ragged_row);
    CHECK(e.line() == 2);
    CHECK(std::string(e.what()) ==
          "x.csv:2: units row: ragged row: 1 cells, header has 2 (separator ',')");
  }
  SECTION("a header unit that the units row contradicts") {
    const auto e = parse_error("time [ms],force\n(s),(N)\n0,1\n1,2\n2,3\n", time_force);
    CHECK(e.rule() == InputRule::unknown_unit);
    CHECK(e.line() == 2);
    CHECK(e.field() == "column 'time' (1)");
  }
  SECTION("an unknown unit in the units row points at that row") {
    const auto e = parse_error("time,force\n(s),(lbf)\n0,1\n1,2\n2,3\n", time_force);
    CHECK(e.rule() == InputRule::unknown_unit);
    CHECK(e.line() == 2);
    CHECK(e.field() == "column 'force' (2)");
  }
  SECTION("the units row is the first row under the header only") {
    const auto e = parse_error("time,force\n(s),(N)\n0,1\n(s),(N)\n2,3\n", time_force);
    CHECK(e.rule() == InputRule::not_a_number);
    CHECK(e.line() == 4);
  }
  SECTION("GBK 应力 is stress, not 应 + 力 force") {
    const Curve c = calib::io::parse_curve(
        "\xCA\xB1\xBC\xE4,\xD3\xA6\xC1\xA6\r\n(s),(kPa)\r\n0,1\r\n1,2\r\n2,3\r\n", "x.csv",
        {.x = {"time"}, .y = {"stress"}});
    CHECK(c.y_name == "\u5e94\u529b");
    CHECK(c.y_quantity == "stress");
    CHECK(c.y[2] == Approx(3.0 * calib::units::kPa));
  }
  SECTION("a header that is no UTF-8 text is shown escaped and named by position") {
    // GBK 测量 ("measurement"): not among the known names.
    const std::string text = "\xB2\xE2\xC1\xBF,\xC1\xA6\n(s),(N)\n0,1\n1,2\n2,3\n";
    const auto e = parse_error(text, time_force);
    CHECK(e.rule() == InputRule::missing_column);
    CHECK_THAT(e.what(), Catch::Matchers::Contains("\\xB2\\xE2\\xC1\\xBF"));
    const Curve c = calib::io::parse_curve(
        text, "x.csv", time_force, nlohmann::json{{"columns", {{"#1", {{"quantity", "time"}}}}}},
        "x.csv.json");
    CHECK(c.x_quantity == "time");
    CHECK(c.x_unit == "s");
    CHECK(c.x[2] == Approx(2000.0));
  }
}
