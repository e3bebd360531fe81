// CSV curve reader: the Treloar files, unit and separator variants, and the corpus of bad
// files in tests/io/bad/ (one file per rule the reader enforces, plus bad metadata JSON).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "calib/io/atomic_file.hpp"
#include "calib/io/csv.hpp"
#include "models/units.hpp"
#include "tests/test_files.hpp"

namespace fs = std::filesystem;
using calib::io::Curve;
using calib::io::CurveSpec;
using calib::io::InputError;
using calib::io::InputRule;
using Catch::Matchers::StartsWith;

namespace {

const std::string kBad = CALIB_IO_BAD_DIR;
const std::string kTreloar = CALIB_TRELOAR_DIR;

// A scratch directory removed at the end of the test.
using calib::test::ScratchDir;

}  // namespace

TEST_CASE("Treloar CSVs read with stretch and MPa", "[csv]") {
  struct Expect {
    const char* file;
    std::size_t n;  // rows including the reference row lambda = 1
    double last_stretch;
  };
  // Point counts and ranges from experiments/treloar/PROVENANCE.md.
  for (const Expect e : {Expect{"uniaxial.csv", 25, 7.60}, Expect{"equibiaxial.csv", 17, 4.45},
                         Expect{"pure_shear.csv", 14, 4.97}}) {
    const Curve c = calib::io::read_curve(kTreloar + "/" + e.file);
    CHECK(c.x_name == "stretch");
    CHECK(c.x_quantity == "stretch");
    CHECK(c.y_name == "nominal_stress");  // "_MPa" suffix taken as the unit
    CHECK(c.y_quantity == "stress");
    REQUIRE(c.x.size() == e.n);
    CHECK(c.x.front() == 1.0);
    CHECK(c.y.front() == 0.0);
    CHECK(c.x.back() == Approx(e.last_stretch).epsilon(1e-12));
    CHECK(c.stretch() == c.x);
    CHECK(c.meta.is_object());
  }
  const Curve u = calib::io::read_curve(kTreloar + "/uniaxial.csv");
  CHECK(u.x[1] == 1.02);
  CHECK(u.y[1] == 0.0255);  // MPa factor is exactly 1: no rounding
}

TEST_CASE("unit and separator variants convert to internal units", "[csv]") {
  SECTION("percent strain, kPa stress, comma") {
    const Curve c =
        calib::io::parse_curve("strain [%],stress [kPa]\n0,0\n10,250\n20,400\n", "v.csv");
    CHECK(c.x_quantity == "strain");
    CHECK(c.x[1] == Approx(0.10).epsilon(1e-15));
    CHECK(c.y[2] == Approx(0.4).epsilon(1e-15));
    const auto s = c.stretch();
    CHECK(s[2] == Approx(1.2).epsilon(1e-15));
  }
  SECTION("whitespace, bracketed units as separate tokens, psi") {
    const Curve c = calib::io::parse_curve(
        "# Instron export\nstrain [%]\tstress [psi]\n0  0\n  5\t100\n10 200\n", "w.txt");
    CHECK(c.y[1] == Approx(100 * 6.894757293168361e-3).epsilon(1e-15));
    CHECK(c.x[2] == Approx(0.10).epsilon(1e-15));
  }
  SECTION("semicolon, parenthesised units, force-displacement in kN and m") {
    CurveSpec spec;
    spec.x = {"displacement"};
    spec.y = {"force"};
    const Curve c = calib::io::parse_curve(
        "time (s);displacement (m);force (kN)\n0;0;0\n0.001;0.0005;1.5\n0.002;0.001;2.5\n", "s.csv",
        spec);
    CHECK(c.x_name == "displacement");
    CHECK(c.x[1] == Approx(0.5).epsilon(1e-15));     // mm
    CHECK(c.y[2] == Approx(2500.0).epsilon(1e-15));  // N
    CHECK_THROWS_AS(c.stretch(), InputError);        // a displacement is not a stretch
  }
  SECTION("suffix units and time in microseconds; selection by name") {
    CurveSpec spec;
    spec.x = {"time"};
    spec.y = {"Force"};
    const Curve c = calib::io::parse_curve("time_us,force_N,stroke_mm\n0,0,0\n10,5,0.1\n20,9,0.2\n",
                                           "t.csv", spec);
    CHECK(c.x[1] == Approx(0.010).epsilon(1e-15));  // ms
    CHECK(c.y_name == "force");
  }
  SECTION("Treloar's own unit, kgf/cm2, and a quoted header") {
    const Curve c =
        calib::io::parse_curve("\"stretch\",\"stress [kgf/cm2]\"\n1,0\n2,10\n3,20\n", "k.csv");
    CHECK(c.y[1] == Approx(0.980665).epsilon(1e-15));
  }
  SECTION("true strain is not mistaken for nominal strain") {
    CurveSpec spec;
    spec.x = {"strain"};
    CHECK_THROWS_AS(
        calib::io::parse_curve("true_strain,stress [MPa]\n0,0\n0.1,1\n0.2,2\n", "ts.csv", spec),
        InputError);
    spec.x = {"true_strain"};
    const Curve c =
        calib::io::parse_curve("true_strain,stress [MPa]\n0,0\n0.1,1\n0.2,2\n", "ts.csv", spec);
    CHECK(c.stretch()[1] == Approx(std::exp(0.1)).epsilon(1e-15));
  }
  SECTION("CRLF line ends and a UTF-8 BOM") {
    const Curve c = calib::io::parse_curve(
        "\xEF\xBB\xBFstretch,stress [MPa]\r\n1,0\r\n1.5,1\r\n2,2\r\n", "crlf.csv");
    CHECK(c.x.size() == 3);
    CHECK(c.x_name == "stretch");
  }
}

TEST_CASE("metadata JSON beside the file supplies units and is returned", "[csv]") {
  ScratchDir d;
  const fs::path csv = d.path / "x_tension.csv";
  calib::io::write_file_atomically(
      csv, std::string_view("strain\tstress\n0\t0\n10\t0.3\n20\t0.5\n35\t0.9\n"));
  calib::io::write_file_atomically(d.path / "x_tension.meta.json", std::string_view(R"({
    "columns": {"strain": {"quantity": "strain", "unit": "%"}, "stress": {"quantity": "stress", "unit": "MPa"}},
    "mode": "uniaxial", "specimen": {"name": "tension_x", "gauge_length_mm": 75}, "provenance": "synthetic"})"));
  const Curve c = calib::io::read_curve(csv);
  CHECK(c.x[3] == Approx(0.35).epsilon(1e-15));
  CHECK(c.meta.at("mode") == "uniaxial");
  CHECK(c.meta.at("specimen").at("gauge_length_mm") == 75);
  CHECK(c.path == csv.string());

  // <file>.json spelling too; quantity from JSON overrides a name that says nothing.
  const fs::path csv2 = d.path / "y.csv";
  calib::io::write_file_atomically(csv2, std::string_view("e,s\n0,0\n0.1,100\n0.2,200\n"));
  calib::io::write_file_atomically(d.path / "y.csv.json",
                                   std::string_view(R"({"columns": {"e": {"quantity": "strain"},
                                                           "s": {"quantity": "stress", "unit": "kPa"}}})"));
  const Curve c2 = calib::io::read_curve(csv2);
  CHECK(c2.x_quantity == "strain");
  CHECK(c2.y[2] == Approx(0.2).epsilon(1e-15));
}

TEST_CASE("minimum points and monotonicity are the caller's to set", "[csv]") {
  const char* two = "stretch,stress [MPa]\n1,0\n1.1,0.1\n";
  CurveSpec spec;
  spec.min_points = 2;
  CHECK(calib::io::parse_curve(two, "two.csv", spec).x.size() == 2);
  const char* back = "stretch,stress [MPa]\n1,0\n1.2,0.1\n1.1,0.2\n";
  spec.require_increasing_x = false;
  CHECK(calib::io::parse_curve(back, "back.csv", spec).x.size() == 3);
}

// Every bad file raises InputError with the right rule and a message that starts with
// "<path>[:line]: [field: ]rule". The expected text is written out in full: the message is the
// user interface.
TEST_CASE("bad CSV corpus: each rule raises InputError naming file, line and column",
          "[csv][bad]") {
  struct Bad {
    const char* file;
    InputRule rule;
    std::size_t line;
    std::string message_after_path;  // what() = <path> + this (prefix)
  };
  const std::vector<Bad> corpus{
      {"empty.csv", InputRule::empty, 0, ": empty file: no header row"},
      {"comments_only.csv", InputRule::empty, 0, ": empty file: no header row"},
      {"not_a_number.csv", InputRule::not_a_number, 4,
       ":4: column 'stress' (2): not a number: \"abc\""},
      {"nan.csv", InputRule::not_finite, 5,
       ":5: column 'stress' (2): not a finite number: \"nan\""},
      {"inf.csv", InputRule::not_finite, 3,
       ":3: column 'stress' (2): not a finite number: \"-inf\""},
      {"missing_column.csv", InputRule::missing_column, 1,
       ":1: missing column: ordinate: no column named or measuring stress (have: stretch, force "
       "[N])"},
      {"ragged_extra.csv", InputRule::ragged_row, 3,
       ":3: column 3 (extra): ragged row: 3 cells, header has 2 (separator ',')"},
      {"ragged_missing.csv", InputRule::ragged_row, 4,
       ":4: column 'stress' (2) (missing): ragged row: 1 cells, header has 2 (separator "
       "whitespace)"},
      {"too_few_points.csv", InputRule::too_few_points, 0,
       ": too few points: 2 data rows, at least 3 needed"},
      {"not_increasing.csv", InputRule::not_increasing, 5,
       ":5: column 'stretch' (1): abscissa not strictly increasing: 1.3 after 1.3 (line 4)"},
      {"unknown_unit.csv", InputRule::unknown_unit, 1,
       ":1: column 'stress' (2): unknown unit: \"bar\" for stress"},
      {"missing_unit.csv", InputRule::missing_unit, 1,
       ":1: column 'stress' (2): missing unit: stress needs a unit"},
      {"duplicate_column.csv", InputRule::duplicate_column, 1,
       ":1: column 'Stress' (3): duplicate column name: same name as column 2"},
      {"ambiguous_column.csv", InputRule::ambiguous_column, 1,
       ":1: ambiguous column: ordinate: several stress columns (column 'nominal_stress' (2), "
       "column 'engineering stress' (4))"},
      {"decimal_comma.csv", InputRule::not_a_number, 3,
       ":3: column 'strain' (1): not a number: \"0,1\" (decimal comma? write '.')"},
      {"both_meta.csv", InputRule::bad_metadata, 0, ": malformed metadata JSON: both "},
  };
  for (const auto& b : corpus) {
    const std::string path = kBad + "/" + b.file;
    INFO(b.file);
    try {
      calib::io::read_curve(path);
      FAIL("no InputError for " << b.file);
    } catch (const InputError& e) {
      CHECK(e.rule() == b.rule);
      CHECK(e.line() == b.line);
      CHECK(e.file() == path);
      CHECK_THAT(e.what(), StartsWith(path + b.message_after_path));
    }
  }
}

TEST_CASE("bad metadata JSON: parse position, unknown unit, unknown column, contradiction",
          "[csv][bad]") {
  struct Bad {
    const char* csv;
    const char* meta;
    InputRule rule;
    std::size_t line;
    std::string message_after_meta_path;
  };
  const std::vector<Bad> corpus{
      // Line 3 is `    "stress": {"quantity": "stress" "unit": "MPa"}` (missing ','); the
      // unexpected token "unit" occupies chars 37-42 and nlohmann points at its last char, 42.
      {"bad_json.csv", "bad_json.csv.json", InputRule::bad_metadata, 3,
       ":3: char 42: malformed metadata JSON: parse error at line 3, column 42: syntax error while "
       "parsing object"},
      {"meta_unknown_unit.csv", "meta_unknown_unit.meta.json", InputRule::unknown_unit, 0,
       ": column 'stress' (2): unknown unit: \"furlong\" for stress"},
      {"meta_no_such_column.csv", "meta_no_such_column.meta.json", InputRule::bad_metadata, 0,
       ": /columns/strian: malformed metadata JSON: names no column of "},
      {"meta_contradicts_header.csv", "meta_contradicts_header.meta.json", InputRule::bad_metadata,
       0,
       ": /columns/stress/unit: malformed metadata JSON: \"kPa\" contradicts the header unit "
       "\"MPa\" of column 'stress' (2)"},
      {"meta_not_object.csv", "meta_not_object.csv.json", InputRule::bad_metadata, 0,
       ": malformed metadata JSON: top level must be an object"},
  };
  for (const auto& b : corpus) {
    const std::string meta = kBad + "/" + b.meta;
    INFO(b.csv);
    try {
      calib::io::read_curve(kBad + "/" + b.csv);
      FAIL("no InputError for " << b.csv);
    } catch (const InputError& e) {
      CHECK(e.rule() == b.rule);
      CHECK(e.line() == b.line);
      CHECK(e.file() == meta);
      CHECK_THAT(e.what(), StartsWith(meta + b.message_after_meta_path));
    }
  }
}

// Found by tests/fuzz/fuzz_csv: a metadata number outside double range made nlohmann throw
// out_of_range (406), not parse_error, which escaped as an internal failure (exit 1).
TEST_CASE("metadata JSON with a number outside double range is an InputError", "[csv][bad]") {
  for (const std::string text : {"{\"mode\": 1e400}", "[-1e999]"}) {
    INFO(text);
    try {
      calib::io::parse_json_text(text, "x.csv.json", "");
      FAIL("no InputError");
    } catch (const InputError& e) {
      CHECK(e.rule() == InputRule::bad_metadata);
      CHECK(e.file() == "x.csv.json");
      CHECK_THAT(e.what(),
                 StartsWith("x.csv.json: malformed metadata JSON: number overflow parsing '"));
    }
  }
}

// A finite cell that overflows in the unit conversion (1e306 GPa = 1e309 MPa) is as unusable
// as an "inf" cell (the finiteness check of tests/fuzz/fuzz_csv).
TEST_CASE("a value out of double range after unit conversion is not_finite", "[csv][bad]") {
  try {
    calib::io::parse_curve("strain,stress [GPa]\n0,0\n0.1,1e306\n0.2,3\n", "x.csv");
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::not_finite);
    CHECK(e.line() == 3);
    CHECK_THAT(e.what(), StartsWith("x.csv:3: column 'stress' (2): not a finite number: \"1e306\" "
                                    "GPa is out of double range"));
  }
}

TEST_CASE("unreadable file", "[csv][bad]") {
  const std::string path = kBad + "/does_not_exist.csv";
  try {
    calib::io::read_curve(path);
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::unreadable);
    CHECK_THAT(e.what(), StartsWith(path + ": cannot read file: No such file or directory"));
  }
  try {
    calib::io::read_curve(kBad);  // a directory
    FAIL("no InputError");
  } catch (const InputError& e) {
    CHECK(e.rule() == InputRule::unreadable);
  }
}

TEST_CASE("unit table", "[csv]") {
  using calib::io::unit_factor;
  CHECK(*unit_factor("stress", "N/mm2") == 1.0);
  CHECK(*unit_factor("stress", "GPa") == 1.0e3);
  CHECK(*unit_factor("stress", "Pa") == 1.0e-6);
  CHECK(*unit_factor("stress", "psi") == calib::units::psi);
  CHECK(*unit_factor("strain", "%") == 0.01);
  CHECK(*unit_factor("time", "s") == 1.0e3);
  CHECK(*unit_factor("time", "us") == 1.0e-3);
  CHECK(*unit_factor("displacement", "m") == 1.0e3);
  CHECK(*unit_factor("force", "kN") == 1.0e3);
  CHECK_FALSE(unit_factor("stress", "mpa"));  // case matters: mPa would be millipascal
  CHECK_FALSE(unit_factor("stretch", "%"));
  CHECK(calib::io::infer_quantity("Nominal Stress") == "stress");
  CHECK(calib::io::infer_quantity("log_strain") == "true_strain");
  CHECK(calib::io::infer_quantity("temperature") == "");
}
