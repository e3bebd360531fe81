// Test-machine curves to nominal stress-strain (calib/io/nominal.hpp) against values computed
// by hand from the formulas e = d/L0, P = F/A0, e = exp(eps) - 1, P = sigma/lambda, and the
// unit table (%, fraction, kN, ksi, N/mm2) on small files written here.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "calib/io/atomic_file.hpp"
#include "calib/io/nominal.hpp"
#include "calib/io/params.hpp"
#include "tests/test_files.hpp"

namespace fs = std::filesystem;
using calib::io::Curve;
using calib::io::InputError;
using calib::io::InputRule;
using calib::io::NominalSpec;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

struct NominalDir : calib::test::ScratchDir {
  // Writes name (and name's metadata JSON if meta is non-empty); returns the CSV path.
  std::string put(const std::string& name, std::string_view csv, std::string_view meta = {},
                  const char* meta_suffix = ".json") {
    const fs::path p = path / name;
    calib::io::write_file_atomically(p, csv);
    if (!meta.empty()) calib::io::write_file_atomically(p.string() + meta_suffix, meta);
    return p.string();
  }
};

// Expects InputError with this rule, file and message prefix "<file>[:line]: <after>".
template <class F>
void expect_error(F&& f, InputRule rule, const std::string& file, const std::string& after) {
  try {
    f();
    FAIL("no InputError");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.rule() == rule);
    CHECK(e.file() == file);
    CHECK_THAT(e.what(), StartsWith(file + after));
  }
}

}  // namespace

TEST_CASE("force-displacement with specimen geometry in the metadata JSON", "[nominal]") {
  NominalDir d;
  // L0 = 75 mm, A0 = 200 mm^2: d = 7.5, 15, 30 mm -> e = 0.1, 0.2, 0.4; F = 100, 250, 600 N
  // -> P = 0.5, 1.25, 3.0 MPa.
  const std::string csv =
      d.put("fd.csv", "displacement [mm],force [N]\n0,0\n7.5,100\n15,250\n30,600\n",
            R"({"specimen": {"gauge_length_mm": 75, "area_mm2": 200}, "mode": "uniaxial"})");
  const Curve c = calib::io::read_nominal_curve(csv);
  CHECK(c.x_quantity == "strain");
  CHECK(c.y_quantity == "stress");
  REQUIRE(c.x.size() == 4);
  CHECK(c.x[1] == Approx(0.1).epsilon(1e-15));
  CHECK(c.x[3] == Approx(0.4).epsilon(1e-15));
  CHECK(c.y[1] == Approx(0.5).epsilon(1e-15));
  CHECK(c.y[2] == Approx(1.25).epsilon(1e-15));
  CHECK(c.y[3] == Approx(3.0).epsilon(1e-15));
  CHECK(c.stretch()[3] == Approx(1.4).epsilon(1e-15));
  // The conversion is recorded, with the values and where they came from.
  const auto& conv = c.meta.at("conversion");
  REQUIRE(conv.size() == 2);
  CHECK(conv[0].at("rule") == "e = d / L0");
  CHECK(conv[0].at("L0_mm") == 75.0);
  CHECK(conv[0].at("source") == csv + ".json /specimen/gauge_length_mm");
  CHECK(conv[1].at("rule") == "P = F / A0");
  CHECK(conv[1].at("A0_mm2") == 200.0);
  CHECK(conv[1].at("column") == "force [N]");

  SECTION("options override the JSON") {
    NominalSpec s;
    s.gauge_length_mm = 150.0;
    s.area_mm2 = 100.0;
    const Curve o = calib::io::read_nominal_curve(csv, s);
    CHECK(o.x[1] == Approx(0.05).epsilon(1e-15));  // 7.5 / 150
    CHECK(o.y[1] == Approx(1.0).epsilon(1e-15));   // 100 / 100
    CHECK(o.meta.at("conversion")[1].at("source") == "--area");
  }
}

TEST_CASE("Zwick-style export: semicolons, kN, travel column, width x thickness", "[nominal]") {
  NominalDir d;
  // A0 = 20 mm * 10 mm = 200 mm^2, L0 = 50 mm. 0.2 kN = 200 N -> 1.0 MPa; 10 mm travel -> 0.2.
  const std::string path = d.put("zwick_run3.csv",
                                 "# testXpert II export, specimen 3\n"
                                 "Test time [s];Standard travel [mm];Standard force [kN]\n"
                                 "0;0;0\n1.5;5;0.1\n3.0;10;0.2\n4.5;20;0.5\n");
  // <stem>.meta.json spelling (csv.hpp).
  calib::io::write_file_atomically(
      d.path / "zwick_run3.meta.json",
      std::string_view(R"({"specimen": {"gauge_length_mm": 50, "width_mm": 20, "thickness_mm": 10},
                                                        "provenance": "Zwick Z010, 100 mm/min"})"));
  const Curve c = calib::io::read_nominal_curve(path);
  CHECK(c.x_name == "Standard travel");
  CHECK(c.x[2] == Approx(0.2).epsilon(1e-15));
  CHECK(c.y[2] == Approx(1.0).epsilon(1e-15));
  CHECK(c.y[3] == Approx(2.5).epsilon(1e-15));
  CHECK(c.meta.at("conversion")[1].at("A0_mm2") == 200.0);
}

TEST_CASE("a file with both machine and nominal columns is read from the nominal ones",
          "[nominal]") {
  NominalDir d;
  // Instron Bluehill style: Time, Extension, Load, Tensile strain (%), Tensile stress (MPa).
  const std::string csv =
      d.put("instron.csv",
            "Time (s),Extension (mm),Load (N),Tensile strain (%),Tensile stress (MPa)\n"
            "0,0,0,0,0\n1,7.5,100,10,0.5\n2,15,250,20,1.25\n");
  const Curve c = calib::io::read_nominal_curve(csv);  // no geometry needed: nothing to convert
  CHECK(c.x_name == "Tensile strain");
  CHECK(c.x[2] == Approx(0.2).epsilon(1e-15));
  CHECK(c.y[2] == 1.25);
  CHECK_FALSE(c.meta.contains("conversion"));
}

TEST_CASE("true strain and true stress to nominal under incompressibility", "[nominal]") {
  NominalDir d;
  SECTION("tension: lambda = exp(eps), P = sigma / lambda") {
    // eps = 0.1, ln 1.5; sigma = exp(0.1) * 1 MPa, 1.5 * 2 MPa -> P = 1, 2 MPa; e = exp(0.1) - 1,
    // 0.5.
    const double e1 = std::exp(0.1);
    const std::string csv = d.put("true.csv", "true_strain,true_stress [MPa]\n0,0\n0.1," +
                                                  std::to_string(e1) + "\n0.4054651081081644,3\n");
    const Curve c = calib::io::read_nominal_curve(csv);
    CHECK(c.x_quantity == "strain");
    CHECK(c.x[1] == Approx(std::expm1(0.1)).epsilon(1e-15));
    CHECK(c.x[2] == Approx(0.5).epsilon(1e-14));
    CHECK(c.y[1] == Approx(1.0).epsilon(1e-6));  // std::to_string keeps 6 decimals of exp(0.1)
    CHECK(c.y[2] == Approx(2.0).epsilon(1e-14));
    const auto& conv = c.meta.at("conversion");
    REQUIRE(conv.size() == 2);
    CHECK(conv[0].at("rule") == "e = exp(eps) - 1");
    CHECK(conv[1].at("rule") == "P = sigma / lambda (incompressible uniaxial)");
    CHECK(conv[1].at("mode") == "uniaxial");
  }
  SECTION("compression: lambda = 0.8, sigma = -1.6 MPa -> P = -2 MPa") {
    const std::string csv = d.put(
        "tc.csv", "log strain,cauchy stress [kPa]\n-0.2231435513142097,-1600\n-0.1,-500\n0,0\n",
        R"({"mode": "uniaxial_compression"})");
    const Curve c = calib::io::read_nominal_curve(csv);
    CHECK(c.x[0] == Approx(-0.2).epsilon(1e-14));
    CHECK(c.y[0] == Approx(-2.0).epsilon(1e-14));
    CHECK(c.y[1] == Approx(-0.5 / std::exp(-0.1)).epsilon(1e-14));
  }
  SECTION("true stress over a nominal strain column in percent") {
    // e = 50 % -> lambda = 1.5; sigma = 3 MPa -> P = 2 MPa.
    const std::string csv = d.put("tp.csv", "strain [%],true stress [MPa]\n0,0\n25,1.25\n50,3\n");
    const Curve c = calib::io::read_nominal_curve(csv);
    CHECK(c.x[2] == Approx(0.5).epsilon(1e-15));
    CHECK(c.y[1] == Approx(1.0).epsilon(1e-15));
    CHECK(c.y[2] == Approx(2.0).epsilon(1e-15));
  }
}

TEST_CASE("percent vs fraction and stress / force units on the nominal path", "[nominal]") {
  NominalDir d;
  SECTION("fraction, mm/mm and '-' are the same as no unit; % is 1/100") {
    for (const char* u : {" [fraction]", " [mm/mm]", " [-]", ""}) {
      INFO(u);
      const Curve c = calib::io::read_nominal_curve(
          d.put("f.csv", std::string("strain") + u + ",stress [MPa]\n0,0\n0.25,1\n0.5,2\n"));
      CHECK(c.x[1] == 0.25);
    }
    const Curve p = calib::io::read_nominal_curve(
        d.put("p.csv", "strain [%],stress [N/mm2]\n0,0\n25,1\n50,2\n"));
    CHECK(p.x[1] == Approx(0.25).epsilon(1e-15));
    CHECK(p.y[1] == 1.0);
  }
  SECTION("ksi and psi: 1 psi = 6.894757293168361e-3 MPa (NIST SP 811)") {
    const Curve c =
        calib::io::read_nominal_curve(d.put("k.csv", "strain,stress [ksi]\n0,0\n0.1,0.5\n0.2,1\n"));
    CHECK(c.y[2] == Approx(6.894757293168361).epsilon(1e-15));
  }
  SECTION("force in kN over an area from the options") {
    NominalSpec s;
    s.area_mm2 = 50.0;
    const Curve c = calib::io::read_nominal_curve(
        d.put("kn.csv", "strain [%],load [kN]\n0,0\n10,0.1\n20,0.25\n"), s);
    CHECK(c.y[1] == Approx(2.0).epsilon(1e-15));  // 100 N / 50 mm^2
    CHECK(c.y[2] == Approx(5.0).epsilon(1e-15));
  }
}

TEST_CASE("bad combinations name the file, the line or JSON key, and the rule", "[nominal][bad]") {
  NominalDir d;
  const std::string fd = "displacement [mm],force [N]\n0,0\n7.5,100\n15,250\n";
  SECTION("force column but no area") {
    const std::string csv = d.put("noarea.csv", fd, R"({"specimen": {"gauge_length_mm": 75}})");
    expect_error([&] { calib::io::read_nominal_curve(csv); }, InputRule::bad_conversion, csv,
                 ":1: column 'force' (2): cannot convert to nominal stress-strain: force needs the "
                 "initial cross-section A0 "
                 "for nominal stress P = F / A0: give {\"specimen\": {\"area_mm2\": ...}} in " +
                     csv + ".json or --area");
  }
  SECTION("area <= 0 in the JSON") {
    const std::string csv =
        d.put("neg.csv", fd, R"({"specimen": {"gauge_length_mm": 75, "area_mm2": -200}})");
    expect_error([&] { calib::io::read_nominal_curve(csv); }, InputRule::bad_conversion,
                 csv + ".json",
                 ": /specimen/area_mm2: cannot convert to nominal stress-strain: the initial "
                 "cross-section A0 (mm^2) must be > 0, got -200");
  }
  SECTION("area 0 from the options") {
    const std::string csv = d.put("zero.csv", fd, R"({"specimen": {"gauge_length_mm": 75}})");
    NominalSpec s;
    s.area_mm2 = 0.0;
    expect_error([&] { calib::io::read_nominal_curve(csv, s); }, InputRule::bad_conversion, csv,
                 ": --area: ");
  }
  SECTION("area not a number") {
    const std::string csv =
        d.put("str.csv", fd, R"({"specimen": {"gauge_length_mm": 75, "area_mm2": "200"}})");
    expect_error([&] { calib::io::read_nominal_curve(csv); }, InputRule::bad_metadata,
                 csv + ".json",
                 ": /specimen/area_mm2: malformed metadata JSON: must be a number, got \"200\"");
  }
  SECTION("displacement but no gauge length") {
    const std::string csv = d.put("nogauge.csv", fd, R"({"specimen": {"area_mm2": 200}})");
    expect_error([&] { calib::io::read_nominal_curve(csv); }, InputRule::bad_conversion, csv,
                 ":1: column 'displacement' (1): cannot convert to nominal stress-strain: "
                 "displacement needs the gauge length L0");
  }
  SECTION("width without thickness; area contradicting width x thickness") {
    const std::string a =
        d.put("w.csv", fd, R"({"specimen": {"gauge_length_mm": 75, "width_mm": 20}})");
    expect_error([&] { calib::io::read_nominal_curve(a); }, InputRule::bad_conversion, a + ".json",
                 ": /specimen/thickness_mm: ");
    const std::string b = d.put(
        "wt.csv", fd,
        R"({"specimen": {"gauge_length_mm": 75, "width_mm": 20, "thickness_mm": 9, "area_mm2": 200}})");
    expect_error([&] { calib::io::read_nominal_curve(b); }, InputRule::bad_conversion, b + ".json",
                 ": /specimen/area_mm2: cannot convert to nominal stress-strain: area_mm2 = 200 "
                 "contradicts width_mm * thickness_mm = 20 * 9 = 180");
  }
  SECTION("true stress in a mode that is not uniaxial") {
    const std::string ts = "true strain,true stress [MPa]\n0,0\n0.1,1\n0.2,2\n";
    const std::string a = d.put("eb.csv", ts, R"({"mode": "equibiaxial"})");
    expect_error([&] { calib::io::read_nominal_curve(a); }, InputRule::bad_conversion, a + ".json",
                 ": /mode: cannot convert to nominal stress-strain: true stress -> nominal stress "
                 "P = sigma / lambda assumes a "
                 "uniaxial incompressible specimen");
    const std::string b = d.put("comp.csv", ts);
    NominalSpec s;
    s.mode = "compression";
    expect_error([&] { calib::io::read_nominal_curve(b, s); }, InputRule::bad_conversion, b,
                 ":1: column 'true stress' (2) with --mode compression: cannot convert");
  }
  SECTION("mode not a string") {
    const std::string a =
        d.put("m.csv", "true strain,true stress [MPa]\n0,0\n0.1,1\n0.2,2\n", R"({"mode": 3})");
    expect_error([&] { calib::io::read_nominal_curve(a); }, InputRule::bad_metadata, a + ".json",
                 ": /mode: ");
  }
  SECTION("true stress at a stretch <= 0 names the data line") {
    const std::string a = d.put("s0.csv", "strain,true stress [MPa]\n-1.5,-1\n-1,0\n0,0\n");
    expect_error([&] { calib::io::read_nominal_curve(a); }, InputRule::bad_conversion, a,
                 ":2: column 'strain' (1): ");
  }
}

// Finite file values whose conversion overflows (the finiteness check of tests/fuzz/fuzz_csv):
// the result would be inf, so the conversion refuses, naming the line of the point.
TEST_CASE("a conversion that overflows double range is an InputError", "[nominal][bad]") {
  NominalDir d;
  const std::string disp = d.put("tiny_l0.csv", "displacement [mm],force [N]\n0,0\n1,2\n2,3\n",
                                 R"({"specimen": {"gauge_length_mm": 1e-310, "area_mm2": 1}})");
  expect_error([&] { calib::io::read_nominal_curve(disp); }, InputRule::bad_conversion, disp,
               ":3: column 'displacement' (1): cannot convert to nominal stress-strain: e = d / L0 "
               "gives inf");
  const std::string area = d.put("tiny_a0.csv", "strain,force [N]\n0,0\n0.1,2\n0.2,3\n",
                                 R"({"specimen": {"area_mm2": 1e-310}})");
  expect_error(
      [&] { calib::io::read_nominal_curve(area); }, InputRule::bad_conversion, area,
      ":3: column 'force' (2): cannot convert to nominal stress-strain: P = F / A0 gives inf");
  const std::string eps = d.put("true_strain.csv", "true strain,stress [MPa]\n0,1\n800,2\n900,3\n");
  expect_error([&] { calib::io::read_nominal_curve(eps); }, InputRule::bad_conversion, eps,
               ":3: column 'true strain' (1): cannot convert to nominal stress-strain: e = "
               "exp(eps) - 1 gives inf");
}

TEST_CASE("parameter files: required rubber constants, types, ranges, syntax position",
          "[params][bad]") {
  NominalDir d;
  const auto put = [&](const char* name, std::string_view text) {
    const std::string p = (d.path / name).string();
    calib::io::write_file_atomically(p, text);
    return p;
  };
  {
    const auto m = calib::io::read_material_params(
        put("ok.json", R"({"parameters": {"A1": {"value": 0.4}, "A2": 4.0}, "cost": 1})"));
    CHECK(m.A1 == 0.4);
    CHECK(m.A2 == 4.0);
    CHECK(m.cord_area == 3.0);  // Table 1 default
  }
  const auto p1 = put("noA1.json", R"({"A2": 4.2})");
  expect_error([&] { calib::io::read_material_params(p1); }, InputRule::bad_metadata, p1,
               ": /A1: malformed metadata JSON: missing");
  CHECK(calib::io::read_material_params(p1, false).A2 == 4.2);  // A1 from elsewhere (export --A1)
  const auto p2 = put("strA1.json", R"({"parameters": {"A1": "0.5", "A2": 4.2}})");
  expect_error([&] { calib::io::read_material_params(p2); }, InputRule::bad_metadata, p2,
               ": /parameters/A1: malformed metadata JSON: must be a number or {\"value\": "
               "number}, got \"0.5\"");
  const auto p3 = put("negarea.json", R"({"A1": 0.5, "A2": 4.2, "cord_area": -3})");
  expect_error([&] { calib::io::read_material_params(p3); }, InputRule::bad_parameter, p3,
               ": /cord_area: bad material parameter: -3 mm^2 must be >= 0");
  const auto p4 = put("syntax.json", "{\"A1\": 0.5,\n \"A2\": 4.2,,\n}");
  expect_error(
      [&] { calib::io::read_material_params(p4); }, InputRule::bad_metadata, p4,
      ":2: char 12: malformed metadata JSON: parameter file: parse error at line 2, column 12");
  const auto p5 = put("nu.json", R"({"A1": 0.5, "A2": 4.2, "nu": 0.5})");
  expect_error([&] { calib::io::read_material_params(p5); }, InputRule::bad_parameter, p5,
               ": /nu: ");
}
