// End-to-end checks of `calib fit-curve`, `calib drucker` and `calib export` against
// independent references: a hand-written 2x2 normal-equation solve (Cramer's rule), the
// closed-form Drucker limits, and the exit-code / no-output contract for bad input.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "calib/io/cards.hpp"
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/yeoh.hpp"
#include "tests/test_files.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The whole text of a file ("" if it cannot be read).
using calib::test::slurp;

struct RunResult {
  int exit_code;
  std::string out, err;
};

// Runs calib with the given arguments from the source tree; captures stdout and stderr.
RunResult run_calib(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("calib_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path o = dir / "stdout", e = dir / "stderr";
  const std::string cmd = std::string("cd '") + CALIB_SOURCE_DIR + "' && '" + CALIB_EXE + "' " +
                          args + " > '" + o.string() + "' 2> '" + e.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
}

// A fresh scratch folder holding P.json, the Table 1 rubber (A1 0.5, A2 4.2), for the
// subcommands that need a --params file.
fs::path scratch_with_params(const std::string& tag) {
  const fs::path out =
      fs::temp_directory_path() / ("calib_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / "P.json") << "{\"A1\": 0.5, \"A2\": 4.2}\n";
  return out;
}

std::vector<std::array<double, 2>> read_two_columns(const std::string& path) {
  std::ifstream in(std::string(CALIB_SOURCE_DIR) + "/" + path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::array<double, 2>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    rows.push_back({std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1))});
  }
  return rows;
}

}  // namespace

TEST_CASE(
    "fit-curve --method lsdyna on Treloar uniaxial equals an independent linear least squares",
    "[cli]") {
  // Independent reference: normal equations of P = A phi1 + B phi2, phi1 = 2(l - l^-2),
  // phi2 = 2(1 - l^-3) (docs/theory.md 1.4), solved by Cramer's rule.
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (const auto& [l, p] : read_two_columns("experiments/treloar/uniaxial.csv")) {
    const double f1 = 2.0 * (l - 1.0 / (l * l)), f2 = 2.0 * (1.0 - 1.0 / (l * l * l));
    s11 += f1 * f1, s12 += f1 * f2, s22 += f2 * f2, b1 += f1 * p, b2 += f2 * p;
  }
  const double det = s11 * s22 - s12 * s12;
  const double A = (b1 * s22 - b2 * s12) / det, B = (s11 * b2 - s12 * b1) / det;

  for (const char* method : {"lsdyna", "ceres"}) {
    const RunResult r = run_calib(std::string("fit-curve --json --method ") + method +
                                  " experiments/treloar/uniaxial.csv");
    INFO(method << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    // 1e-6 relative: the QR solve and Ceres' converged trust region both reach the minimiser of
    // a well-conditioned 2-parameter linear problem to ~1e-12; 1e-6 is the issue's bar.
    CHECK(j["A1"].get<double>() == Approx(A).epsilon(1e-6));
    CHECK(j["A2"].get<double>() == Approx(B).epsilon(1e-6));
    CHECK(j["r2"]["uniaxial"].get<double>() > 0.0);
    CHECK(j["r2"]["uniaxial"].get<double>() < 1.0);
    CHECK(j.contains("drucker"));
  }
}

TEST_CASE("fit-curve joint three-mode fit reports R^2 per mode", "[cli]") {
  const RunResult r = run_calib(
      "fit-curve --json --mode uniaxial experiments/treloar/uniaxial.csv --mode equibiaxial "
      "experiments/treloar/equibiaxial.csv --mode planar experiments/treloar/pure_shear.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* mode : {"uniaxial", "equibiaxial", "planar"}) {
    INFO(mode);
    REQUIRE(j["r2"].contains(mode));
    CHECK(j["r2"][mode].get<double>() <= 1.0);
  }
  CHECK(j["converged"].get<bool>());
  // The joint optimum must cost no more than either single-mode optimum evaluated jointly:
  // refit each mode alone and evaluate the joint cost by hand at its constants.
  double joint_cost_at_uniaxial_optimum = 0.0;
  {
    const auto ju = nlohmann::json::parse(
        run_calib("fit-curve --json --mode uniaxial experiments/treloar/uniaxial.csv").out);
    const double c10 = ju["A1"], c01 = ju["A2"];
    auto add = [&](const char* file, int mode) {
      for (const auto& [l, p] : read_two_columns(file)) {
        double m = 0;
        if (mode == 0) m = 2 * (l - 1 / (l * l)) * (c10 + c01 / l);
        if (mode == 1) m = 2 * (l - std::pow(l, -5)) * (c10 + l * l * c01);
        if (mode == 2) m = 2 * (l - std::pow(l, -3)) * (c10 + c01);
        joint_cost_at_uniaxial_optimum += 0.5 * (m - p) * (m - p);
      }
    };
    add("experiments/treloar/uniaxial.csv", 0);
    add("experiments/treloar/equibiaxial.csv", 1);
    add("experiments/treloar/pure_shear.csv", 2);
  }
  CHECK(j["cost"].get<double>() <= joint_cost_at_uniaxial_optimum * (1 + 1e-9));
}

TEST_CASE("fit-curve --stable returns Drucker-stable constants", "[cli]") {
  const RunResult r = run_calib("fit-curve --json --stable experiments/treloar/uniaxial.csv");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["drucker"]["stable"].get<bool>());
}

TEST_CASE("drucker verdicts match the closed-form limits", "[cli]") {
  {
    const auto j = nlohmann::json::parse(run_calib("drucker --json --A1 0.5 --A2 4.2").out);
    CHECK(j["stable"].get<bool>());
    for (const char* k : {"uniaxial_tension", "uniaxial_compression", "equibiaxial_tension",
                          "equibiaxial_compression", "planar_tension", "planar_compression"})
      CHECK(j[k].is_null());
  }
  {
    // C10 = -0.3, C01 = 6.9 (docs/theory.md 2.2): equibiaxial tension fails where
    // C10 l^4 + C01 = 0, l = (6.9/0.3)^(1/4); uniaxial compression where C10 + C01 l^2 = 0.
    const auto r = run_calib("drucker --json --A1 -0.3 --A2 6.9");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK_FALSE(j["stable"].get<bool>());
    CHECK(j["equibiaxial_tension"].get<double>() ==
          Approx(std::pow(6.9 / 0.3, 0.25) - 1.0).margin(1e-5));
    CHECK(j["uniaxial_compression"].get<double>() ==
          Approx(std::sqrt(0.3 / 6.9) - 1.0).margin(1e-5));
    CHECK(j["uniaxial_tension"].is_null());  // the tension factor turns only at l ~ 11.5 > 10
  }
}

TEST_CASE("bad CSV files give exit code 2, a message naming the file, and write nothing", "[cli]") {
  const fs::path bad = fs::path(CALIB_SOURCE_DIR) / "tests/io/bad";
  REQUIRE(fs::exists(bad));
  const fs::path outdir =
      fs::temp_directory_path() / ("calib_cli_out_" + std::to_string(::getpid()));
  fs::remove_all(outdir);
  fs::create_directories(outdir);
  int n = 0;
  for (const auto& entry : fs::directory_iterator(bad)) {
    if (entry.path().extension() != ".csv") continue;
    ++n;
    const std::string rel = fs::relative(entry.path(), CALIB_SOURCE_DIR).string();
    const fs::path out = outdir / (entry.path().stem().string() + ".json");
    const RunResult r = run_calib("fit-curve --out '" + out.string() + "' '" + rel + "'");
    INFO(rel << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 2);
    // The message names the file at fault: the CSV, or its metadata JSON (same stem).
    CHECK(r.err.find("tests/io/bad/" + entry.path().stem().string() + ".") != std::string::npos);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(out));
  }
  CHECK(n >= 10);
  CHECK(fs::is_empty(outdir));  // no temporary files left behind either
  fs::remove_all(outdir);
}

TEST_CASE("bad options give exit code 2", "[cli]") {
  CHECK(run_calib("fit-curve --A1-bounds 1,0 experiments/treloar/uniaxial.csv").exit_code == 2);
  CHECK(run_calib("fit-curve --method lsdyna --mode planar experiments/treloar/pure_shear.csv")
            .exit_code == 2);
  CHECK(run_calib("fit-curve --mode sideways experiments/treloar/uniaxial.csv").exit_code == 2);
  CHECK(run_calib("drucker --A1 0.5").exit_code == 2);
  CHECK(run_calib("no-such-command").exit_code == 2);
}

TEST_CASE("export writes cards that read back to the same numbers, and nothing on bad input",
          "[cli]") {
  const fs::path out =
      fs::temp_directory_path() / ("calib_cli_export_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const RunResult r =
      run_calib("export --json --A1 0.5 --A2 4.2 --nu 0.495 --plate --out '" + out.string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto k = calib::io::parse_lsdyna_keyword(slurp(out / "tyre.k"), "tyre.k");
  REQUIRE(k.rubber);
  CHECK(k.rubber->a == Approx(0.5).epsilon(1e-12));
  CHECK(k.rubber->b == Approx(4.2).epsilon(1e-12));
  CHECK(k.rubber->pr == Approx(0.495).epsilon(1e-12));
  // Reduced density rho0/(1+r) ([KM07] section 3), r of the tension_x specimen (the next test
  // derives it from that specimen's deck): the paper's 0.567 (section 4) to the 0.5 % of
  // specimens_test.cpp; the 10-column field keeps 6 digits of rho0/(1+r).
  const double r_cards = nlohmann::json::parse(r.out)["volume_fraction"].get<double>();
  CHECK(r_cards == Approx(0.567).epsilon(0.005));
  CHECK(k.rubber->ro == Approx(1.02e-3 / (1.0 + r_cards)).epsilon(1e-5));
  REQUIRE(k.plate);
  CHECK(k.plate->es.back() == Approx(495.0));
  const auto inp = calib::io::parse_abaqus_inp(slurp(out / "tyre_abaqus.inp"), "tyre_abaqus.inp");
  REQUIRE_FALSE(inp.materials.empty());
  REQUIRE(inp.materials[0].mooney_rivlin);
  // D1 = 3(1-2nu)/(mu0(1+nu)), mu0 = 2(A1+A2) = 9.4 MPa (docs/theory.md 1.5): 2.1348e-3 /MPa.
  CHECK((*inp.materials[0].mooney_rivlin)[2] == Approx(3.0 * 0.01 / (9.4 * 1.495)).epsilon(1e-9));

  const fs::path out2 = out / "bad";
  CHECK(run_calib("export --A1 0.5 --A2 4.2 --nu 0.7 --out '" + out2.string() + "'").exit_code ==
        2);
  CHECK_FALSE(fs::exists(out2 / "tyre.k"));
  fs::remove_all(out);
}

TEST_CASE("validate runs each case in its own orientation unless --plane is given", "[cli]") {
  // Regression: a --plane default of "width" would override PlateImpactSetup::full_scale()'s
  // depth (flat face down), so `calib validate full-scale` would run the fragment edge-on while the
  // [validation] test runs it flat face down (docs/validation-plate-impact.md, "Full-scale
  // case"). 0.001 ms: a model build and a few steps, enough to read the setup.
  const fs::path out = scratch_with_params("validate");
  auto plane = [&](const std::string& args) {
    const RunResult r =
        run_calib("validate " + args + " --params '" + (out / "P.json").string() +
                  "' --t-end 0.001 --no-vtu --json --out '" + (out / "run").string() + "'");
    INFO(args << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(r.out)["plane"].get<std::string>();
  };
  CHECK(plane("full-scale") == "depth");    // PlateImpactSetup::full_scale()
  CHECK(plane("plate-impact") == "width");  // PlateImpactSetup::paper()
  CHECK(plane("full-scale --plane width") == "width");
  CHECK(plane("plate-impact --plane depth") == "depth");
  fs::remove_all(out);
}

TEST_CASE(
    "validate --deck-only writes the run's LS-DYNA deck and nothing else, and refuses --study",
    "[cli]") {
  // The deck is the model of the run the options describe (decks/decks.hpp
  // lsdyna_plate_impact_deck, checked card by card in tests/decks/deck_export_test.cpp); here:
  // the options reach it, full-scale gets the cords scaled by Eq. 6, and --deck-only simulates
  // nothing (no report.md, result.json, csv or vtu beside the deck).
  const fs::path out = scratch_with_params("validate_deck");
  const std::string params = " --params '" + (out / "P.json").string() + "'";
  // The data line after a keyword's first card: fixed 10-column fields.
  auto card = [](const std::string& deck, const std::string& kw, int skip) {
    std::istringstream in(deck.substr(deck.find("*" + kw + "\n")));
    std::string line;
    std::getline(in, line);
    int n = 0;
    while (std::getline(in, line))
      if (line.empty() || line[0] != '$')
        if (n++ == skip) return line;
    return std::string();
  };
  auto field = [](const std::string& c, int i) {
    return std::stod(c.substr(std::size_t(10 * i), 10));
  };

  const fs::path run = out / "ribbon";
  const RunResult r =
      run_calib("validate plate-impact --deck-only --velocity 95 --friction 0.6 --json" + params +
                " --out '" + run.string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ok"] == true);
  REQUIRE(j["files"].size() == 1);
  CHECK(fs::path(j["files"][0].get<std::string>()) == run / "plate_impact.k");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(run)) ++files;
  CHECK(files == 1);
  const std::string deck = slurp(run / "plate_impact.k");
  const std::string fr = card(deck, "CONTACT_AUTOMATIC_NODES_TO_SURFACE", 1);
  CHECK(field(fr, 0) == Approx(0.6));
  CHECK(field(fr, 1) == Approx(0.6));
  const std::string v = card(deck, "INITIAL_VELOCITY", 1);
  CHECK(std::hypot(field(v, 0), field(v, 1), field(v, 2)) == Approx(95.0).epsilon(1e-6));

  // Full scale: cords scaled by beta = 28.572 / 9.365 (Eq. 6, as calib scale-cords), flat face
  // down.
  const fs::path fsr = out / "full";
  REQUIRE(run_calib("validate full-scale --deck-only --quiet" + params + " --out '" + fsr.string() +
                    "'")
              .exit_code == 0);
  const std::string full_deck = slurp(fsr / "full_scale.k");
  const auto cards =
      calib::io::parse_lsdyna_keyword(full_deck.substr(0, full_deck.find("*TITLE")) + "*END\n");
  REQUIRE(cards.cord_section);
  CHECK(cards.cord_section->ca == Approx(3.0 * 28.572 / 9.365).epsilon(1e-6));

  // export-deck points there instead of calling the case an unknown test.
  const RunResult e =
      run_calib("export-deck plate-impact" + params + " --out '" + (out / "e").string() + "'");
  CHECK(e.exit_code == 2);
  CHECK(e.err.find("validate plate-impact") != std::string::npos);
  CHECK(e.err.find("--deck-only") != std::string::npos);

  // Not with a study (several runs, several models): exit 2, nothing written.
  const fs::path bad = out / "study";
  const RunResult s = run_calib("validate plate-impact --deck-only --study all --json" + params +
                                " --out '" + bad.string() + "'");
  CHECK(s.exit_code == 2);
  CHECK(s.out.empty());
  CHECK(s.err.find("--deck-only") != std::string::npos);
  CHECK_FALSE(fs::exists(bad));
  fs::remove_all(out);
}

TEST_CASE(
    "validate --angle outside 0 to 90 deg gives exit code 2 naming the option, and writes nothing",
    "[cli]") {
  // --angle sets PlateImpactSetup::angle_deg (between the ribbon's long axis and the plate); the
  // rule is 0 < angle <= 90. The check comes before the parameter file is read and before any
  // output, so a bad value leaves the --out directory absent and stdout empty (--json).
  const fs::path out = scratch_with_params("validate_angle");
  const std::string common =
      " --params '" + (out / "P.json").string() + "' --t-end 0.001 --no-vtu --json --out '";
  for (const char* bad : {"0", "-30", "90.5", "180", "nan"}) {
    const fs::path run = out / ("bad_" + std::string(bad));
    const RunResult r = run_calib(std::string("validate plate-impact --angle ") + bad + common +
                                  run.string() + "'");
    INFO("--angle " << bad << " -> exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("--angle") != std::string::npos);
    CHECK(r.err.find("0 < angle <= 90") != std::string::npos);
    CHECK_FALSE(fs::exists(run));
  }
  CHECK(run_calib("validate full-scale --angle 0" + common + (out / "bad_fs").string() + "'")
            .exit_code == 2);
  // A good value reaches the setup and is reported (result.json / --json: angle_deg; report.md).
  for (const char* good : {"60", "90"}) {
    const fs::path run = out / ("good_" + std::string(good));
    const RunResult r = run_calib(std::string("validate plate-impact --angle ") + good + common +
                                  run.string() + "'");
    INFO("--angle " << good << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(r.out)["angle_deg"].get<double>() == std::stod(good));
    CHECK(slurp(run / "report.md").find(std::string("at ") + good + ".0 deg to the plate") !=
          std::string::npos);
  }
  // The default is 30 deg to the plate.
  const RunResult d =
      run_calib("validate plate-impact" + common + (out / "default").string() + "'");
  REQUIRE(d.exit_code == 0);
  CHECK(nlohmann::json::parse(d.out)["angle_deg"].get<double>() == 30.0);
  fs::remove_all(out);
}

TEST_CASE(
    "simulate --friction reaches the walls of a compression specimen and refuses a negative value",
    "[cli][long]") {
  // --friction sets Setup::friction (the rigid walls' Coulomb coefficient, [KM07] section 5's
  // 0.778 by default). The setup echoed in --json must carry it, and a frictionless prism must be
  // softer than the paper's at 30 % (the walls no longer hold the end faces: the Fig. 8 barrel
  // goes).
  const fs::path out = scratch_with_params("friction");
  const std::string common =
      "simulate compression_prism --cords none --points 21 --json --params '" +
      (out / "P.json").string() + "'";
  const RunResult bad = run_calib(common + " --friction -0.1");
  CHECK(bad.exit_code == 2);
  CHECK(bad.out.empty());
  CHECK(bad.err.find("--friction") != std::string::npos);
  auto stress_at_30 = [](const nlohmann::json& j) {
    auto column = [&](const char* name) {
      for (const auto& c : j["curve"]["columns"])
        if (c["name"] == name) return c["values"];
      return nlohmann::json::array();
    };
    const auto x = column("strain");
    const auto y = column("stress");
    for (std::size_t i = 1; i < x.size(); ++i)
      if (x[i].get<double>() >= 0.3) {
        const double t =
            (0.3 - x[i - 1].get<double>()) / (x[i].get<double>() - x[i - 1].get<double>());
        return y[i - 1].get<double>() + t * (y[i].get<double>() - y[i - 1].get<double>());
      }
    return std::nan("");
  };
  const RunResult paper = run_calib(common);
  const RunResult slip = run_calib(common + " --friction 0");
  REQUIRE(paper.exit_code == 0);
  REQUIRE(slip.exit_code == 0);
  const auto jp = nlohmann::json::parse(paper.out), js = nlohmann::json::parse(slip.out);
  CHECK(jp["setup"]["friction"].get<double>() == 0.778);
  CHECK(js["setup"]["friction"].get<double>() == 0.0);
  CHECK(stress_at_30(js) < 0.95 * stress_at_30(jp));
  fs::remove_all(out);
}

TEST_CASE("simulate --out writes the curve CSV and its metadata with the numbers of --json",
          "[cli]") {
  // calib simulate's success path (cmd_simulate.cpp: run, CSV, metadata, JSON) on the cheapest
  // full run, the rubber-only gas gun ([KM07] section 5: 0.385 kg at 50 m/s on the prism; ~0.6 s
  // in Release). Not labelled long, so the sanitizer phase reaches this path too (tests/README.md).
  const fs::path out = scratch_with_params("simulate_out");
  const std::string csv = (out / "gas_gun.csv").string();
  const RunResult r = run_calib("simulate gas_gun --cords none --points 41 --json --params '" +
                                (out / "P.json").string() + "' --out '" + csv + "'");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ok"] == true);
  CHECK(j["test"] == "gas_gun");
  // The CSV: a header "name [unit]" per column, then the rows, each value to 9 digits.
  std::ifstream in(csv);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) row.push_back(std::stod(line));
    rows.push_back(row);
  }
  const auto& cols = j["curve"]["columns"];
  REQUIRE(header.size() == cols.size());
  REQUIRE(rows.size() >= 41);
  for (std::size_t k = 0; k < cols.size(); ++k) {
    CHECK(header[k] ==
          cols[k]["name"].get<std::string>() + " [" + cols[k]["unit"].get<std::string>() + "]");
    REQUIRE(cols[k]["values"].size() == rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      REQUIRE(rows[i].size() == cols.size());
      CHECK(rows[i][k] == Approx(cols[k]["values"][i].get<double>()).epsilon(1e-8).margin(1e-12));
    }
  }
  // The impact's columns, by name, in the units the balance below uses.
  auto column_of = [&](const std::string& name, const std::string& unit) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k]["name"] == name) {
        CHECK(cols[k]["unit"] == unit);
        return k;
      }
    FAIL("no column " << name);
    return cols.size();
  };
  const std::size_t load = column_of("load", "kN"), disp = column_of("displacement", "mm"),
                    vel = column_of("velocity", "m/s");
  // The metadata beside it says what made it: a simulation, its setup and its parameters.
  std::ifstream min(csv + ".json");
  REQUIRE(min.good());
  const auto meta = nlohmann::json::parse(min);
  CHECK(meta["simulated"] == true);
  CHECK(meta["synthetic"] == true);
  CHECK(meta["parameters"]["A1"].get<double>() == 0.5);
  CHECK(meta["parameters"]["A2"].get<double>() == 4.2);
  CHECK(meta["specimen"] == j["setup"]);
  CHECK(meta["run"]["steps"] == j["stats"]["steps"]);
  // Work-energy of the rigid projectile, an independent check of the columns together: the work
  // of the load on the prism (trapezoids over the CSV rows, kN mm = J) equals what the projectile
  // lost, 0.5 x 0.385 kg x (50^2 - v_end^2). Measured -0.51 % at 41 points (-0.39 % at 101, +0.74 %
  // at 11: the bin averages' sampling error); 2 % bounds that, a wrong column or unit is >> 2 %.
  double work = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    work += 0.5 * (rows[i][load] + rows[i - 1][load]) * (rows[i][disp] - rows[i - 1][disp]);
  const double v_end = rows.back()[vel];
  CHECK(v_end < 0.5 * 50.0);  // the prism stopped most of it
  CHECK(work == Approx(0.5 * 0.385 * (50.0 * 50.0 - v_end * v_end)).epsilon(0.02));
  fs::remove_all(out);
}

// ---------------------------------------------------------------------------------------------
// Cards usable as written: one density for a fit's cards and `calib export`, cords that carry
// their mass, one --format syntax, OpenRadioss ids.

namespace {

// The mesh of an LS-DYNA deck as decks/decks.cpp writes it: *NODE (i8, 3 x 16),
// *ELEMENT_SOLID (10 x i8: EID PID N1..N8), *ELEMENT_BEAM (4 x i8: EID PID N1 N2).
struct DeckMesh {
  std::map<long, std::array<double, 3>> nodes;
  std::vector<std::array<long, 8>> hexes;
  std::size_t beams = 0;
};

DeckMesh read_deck_mesh(const std::string& deck) {
  DeckMesh m;
  std::istringstream in(deck);
  std::string line, kw;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '$') continue;
    if (line[0] == '*') {
      kw = line;
      continue;
    }
    const auto i8 = [&](int k) { return std::stol(line.substr(std::size_t(8 * k), 8)); };
    if (kw == "*NODE") {
      m.nodes[i8(0)] = {std::stod(line.substr(8, 16)), std::stod(line.substr(24, 16)),
                        std::stod(line.substr(40, 16))};
    } else if (kw == "*ELEMENT_SOLID") {
      std::array<long, 8> h{};
      for (int k = 0; k < 8; ++k) h[std::size_t(k)] = i8(k + 2);
      m.hexes.push_back(h);
    } else if (kw == "*ELEMENT_BEAM") {
      ++m.beams;
    }
  }
  return m;
}

// Volume of a trilinear hex (LS-DYNA node order): the integral of det J over [-1,1]^3 by 2x2x2
// Gauss points, exact because det J of a trilinear map has degree <= 2 in each coordinate.
double hex_volume(const DeckMesh& m, const std::array<long, 8>& h) {
  static constexpr int s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                  {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double g = 1.0 / std::sqrt(3.0);
  double v = 0.0;
  for (int q = 0; q < 8; ++q) {
    const double xi[3] = {g * s[q][0], g * s[q][1], g * s[q][2]};
    double J[3][3] = {};
    for (int a = 0; a < 8; ++a) {
      const auto& X = m.nodes.at(h[std::size_t(a)]);
      for (int d = 0; d < 3; ++d) {
        double dN = 0.125 * s[a][d];
        for (int e = 0; e < 3; ++e)
          if (e != d) dN *= 1.0 + s[a][e] * xi[e];
        for (int c = 0; c < 3; ++c) J[c][d] += X[std::size_t(c)] * dN;
      }
    }
    v += J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
         J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  }
  return v;
}

double rubber_volume(const DeckMesh& m) {
  double v = 0.0;
  for (const auto& h : m.hexes) v += hex_volume(m, h);
  return v;
}

// The mass LS-DYNA gives the mesh with these cards: RO x hex volumes (MAT_027) plus, per
// cable, RO x VOL (MAT_071 on SECTION_BEAM ELFORM 6, docs/theory.md 3.2).
double card_mass(const calib::io::LsDynaDeck& cards, const DeckMesh& m) {
  return cards.rubber->ro * rubber_volume(m) +
         cards.cord->ro * cards.cord_section->vol * double(m.beams);
}

// A two-parameter fit on the closed-form homogeneous specimen (no FE: about a second), with
// the cord area fixed at 2.5 mm^2 and rho0 = 1.1e-3 g/mm^3 in the definition, none of them
// calib's defaults: its cards must carry them into `calib export --params params.json`.
fs::path small_fit(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream csv(dir / "u.csv");
  csv.precision(17);
  csv << "stretch,nominal_stress_MPa\n";
  for (int k = 0; k <= 20; ++k) {
    const double l = 1.0 + 0.05 * k;
    csv << l << "," << 2.0 * (l - 1.0 / (l * l)) * (0.5 + 4.2 / l)
        << "\n";  // incompressible MR, docs/theory.md 1.4
  }
  const nlohmann::json def{
      {"name", "cards_fit"},
      {"material", {{"form", "split"}, {"rho0", 1.1e-3}}},
      {"parameters",
       {{"A1", {{"value", 0.3}, {"free", true}}},
        {"A2", {{"value", 4.0}, {"free", true}}},
        {"cord_area", {{"value", 2.5}, {"free", false}}}}},
      {"experiments",
       nlohmann::json::array({{{"name", "u"},
                               {"csv", "u.csv"},
                               {"specimen", "homogeneous"},
                               {"settings", {{"mode", "uniaxial"}, {"compressible", false}}}}})}};
  std::ofstream(dir / "def.json") << def.dump(2);
  return dir / "def.json";
}

}  // namespace

TEST_CASE(
    "fit and export --params params.json write the same cards, whose mass on tension_x is rho0 V",
    "[cli][cards]") {
  // The cards' r and VOL are those of the tension_x specimen with the fitted material
  // (calib/fit/report.hpp card_cords), in `calib fit` and in `calib export` alike. Checked
  // against the tension_x deck of `calib export-deck` with the same params.json: its mesh gives
  // V_rubber (hex volumes) and n cables, and the cards on that mesh must weigh rho0 V_rubber
  // ([KM07] section 3: the reduced density makes the overlapping rubber and cords weigh what
  // the tyre material does). The homogeneous fit ran no cords: r of "the last specimen run"
  // would be 0 there (RO = rho0), 1/(1 + r) = 0.68 of what export wrote.
  const fs::path out = scratch_with_params("cards_fit");
  const fs::path def = small_fit(out / "def");
  const RunResult f =
      run_calib("fit '" + def.string() + "' --quiet --out '" + (out / "fit").string() + "'");
  INFO(f.err);
  REQUIRE(f.exit_code == 0);
  const fs::path params = out / "fit" / "params.json";
  const RunResult e = run_calib("export --params '" + params.string() + "' --json --out '" +
                                (out / "export").string() + "'");
  INFO(e.err);
  REQUIRE(e.exit_code == 0);
  const RunResult d = run_calib("export-deck tension_x --format lsdyna --quiet --params '" +
                                params.string() + "' --out '" + (out / "deck").string() + "'");
  INFO(d.err);
  REQUIRE(d.exit_code == 0);

  const auto fit_k = calib::io::parse_lsdyna_keyword(slurp(out / "fit" / "tyre.k"), "fit/tyre.k");
  const auto exp_k =
      calib::io::parse_lsdyna_keyword(slurp(out / "export" / "tyre.k"), "export/tyre.k");
  REQUIRE(fit_k.rubber);
  REQUIRE(fit_k.cord);
  REQUIRE(fit_k.cord_section);
  REQUIRE(exp_k.rubber);
  REQUIRE(exp_k.cord_section);
  // The same numbers to the last written digit (the same text), for both files.
  CHECK(fit_k.rubber->ro == exp_k.rubber->ro);
  CHECK(fit_k.cord->ro == fit_k.rubber->ro);
  CHECK(fit_k.cord_section->vol == exp_k.cord_section->vol);
  CHECK(fit_k.cord_section->ca == Approx(2.5).epsilon(1e-12));
  const auto fit_inp =
      calib::io::parse_abaqus_inp(slurp(out / "fit" / "tyre_abaqus.inp"), "fit/tyre_abaqus.inp");
  const auto exp_inp = calib::io::parse_abaqus_inp(slurp(out / "export" / "tyre_abaqus.inp"),
                                                   "export/tyre_abaqus.inp");
  REQUIRE(fit_inp.materials.size() == exp_inp.materials.size());
  for (std::size_t k = 0; k < fit_inp.materials.size(); ++k)
    CHECK(*fit_inp.materials[k].density == *exp_inp.materials[k].density);
  CHECK(*fit_inp.materials[0].density ==
        Approx(fit_k.rubber->ro).epsilon(1e-5));  // .k keeps 6 digits, .inp all
  // The comments state r and where it comes from.
  const std::string ktext = slurp(out / "fit" / "tyre.k");
  CHECK(ktext.find("RO = rho0/(1+r)") != std::string::npos);
  CHECK(ktext.find("the tension_x specimen") != std::string::npos);

  const std::string deck = slurp(out / "deck" / "tension_x.k");
  const DeckMesh mesh = read_deck_mesh(deck);
  const auto deck_cards = calib::io::parse_lsdyna_keyword(
      deck.substr(0, deck.find("*TITLE")) + "*END\n", "tension_x.k");
  REQUIRE(mesh.hexes.size() > 0);
  REQUIRE(mesh.beams > 0);
  const double V = rubber_volume(mesh);
  const double rho0 = 1.1e-3;
  // r of the mesh, independently: sum of cable lengths x CA / V_rubber (docs/theory.md 3.5).
  const double r = double(mesh.beams) * deck_cards.cord_section->vol / V;
  const double r_json = nlohmann::json::parse(e.out)["volume_fraction"].get<double>();
  CHECK(r_json == Approx(r).epsilon(1e-6));
  CHECK(r == Approx(0.567 * 2.5 / 3.0)
                 .epsilon(0.005));  // [KM07] section 4's 0.567 at CA = 3 mm^2, scaled by CA
  // 1e-6: RO is written with 6 significant digits (cards.hpp format_real), 7.46e-4 here, so
  // it is within 0.5e-9 / 7.46e-4 = 6.7e-7 of rho0/(1+r); VOL (fixed notation) within 5e-8.
  // A massless cord (VOL = 0) is 1/(1 + r) = 0.68 of it, a density of another r >= 1 %.
  CHECK(card_mass(deck_cards, mesh) == Approx(rho0 * V).epsilon(1e-6));
  CHECK(card_mass(fit_k, mesh) == Approx(rho0 * V).epsilon(1e-6));
  CHECK(card_mass(exp_k, mesh) == Approx(rho0 * V).epsilon(1e-6));
  fs::remove_all(out);
}

TEST_CASE(
    "export and export-deck read --format the same way: a comma list, repeated, a bad entry is "
    "exit 2",
    "[cli][cards]") {
  const fs::path out = scratch_with_params("cards_format");
  const std::string params = " --params '" + (out / "P.json").string() + "'";
  auto files_of = [](const RunResult& r) {
    std::vector<std::string> names;
    const auto j = nlohmann::json::parse(r.out);
    for (const auto& f : j["files"])
      names.push_back(fs::path(f.get<std::string>()).filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  for (const char* spelling : {"lsdyna,abaqus", "lsdyna --format abaqus", "abaqus,lsdyna,abaqus"}) {
    INFO("export --format " << spelling);
    const RunResult r = run_calib(std::string("export --json --format ") + spelling + params +
                                  " --out '" + (out / "e").string() + "'");
    REQUIRE(r.exit_code == 0);
    CHECK(files_of(r) == std::vector<std::string>{"tyre.k", "tyre_abaqus.inp"});
    fs::remove_all(out / "e");
  }
  for (const char* spelling : {"lsdyna,calculix", "lsdyna --format calculix", "calculix,lsdyna"}) {
    INFO("export-deck --format " << spelling);
    const RunResult r = run_calib(std::string("export-deck tension_y --json --format ") + spelling +
                                  params + " --out '" + (out / "d").string() + "'");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(files_of(r) == std::vector<std::string>{"tension_y.inp", "tension_y.k"});
    fs::remove_all(out / "d");
  }
  // The positional test name after --format is not taken for a format.
  const RunResult pos = run_calib("export-deck --format calculix tension_y --json" + params +
                                  " --out '" + (out / "p").string() + "'");
  INFO(pos.err);
  REQUIRE(pos.exit_code == 0);
  CHECK(files_of(pos) == std::vector<std::string>{"tension_y.inp"});
  // A bad entry: exit 2, the message names the option and the entry, nothing written.
  for (const std::string cmd : {"export --json --format lsdyna,nastran",
                                "export-deck tension_y --json --format lsdyna,nastran"}) {
    INFO(cmd);
    const RunResult r = run_calib(cmd + params + " --out '" + (out / "bad").string() + "'");
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("--format") != std::string::npos);
    CHECK(r.err.find("nastran") != std::string::npos);
    CHECK_FALSE(fs::exists(out / "bad"));
  }
  // Impacts: the default is LS-DYNA only; calculix asked for explicitly is refused.
  const RunResult imp =
      run_calib("export-deck gas_gun --json" + params + " --out '" + (out / "i").string() + "'");
  REQUIRE(imp.exit_code == 0);
  CHECK(files_of(imp) == std::vector<std::string>{"gas_gun.k"});
  CHECK(run_calib("export-deck gas_gun --format lsdyna,calculix" + params + " --out '" +
                  (out / "i2").string() + "'")
            .exit_code == 2);
  fs::remove_all(out);
}

TEST_CASE(
    "export --rubber-id and --unit-id reach the OpenRadioss include, which says how to include it",
    "[cli][cards]") {
  const fs::path out = scratch_with_params("cards_radioss");
  const std::string params = " --params '" + (out / "P.json").string() + "'";
  const RunResult r = run_calib("export --quiet --rubber-id 7 --cord-id 8 --unit-id 12" + params +
                                " --out '" + (out / "a").string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string inc = slurp(out / "a" / "tyre_openradioss.inc");
  const auto rad = calib::io::parse_radioss(inc, "tyre_openradioss.inc");
  REQUIRE(rad.rubber);
  REQUIRE(rad.unit);
  CHECK(rad.rubber->mat_id == 7);
  CHECK(rad.rubber->unit_id == 12);
  CHECK(rad.unit->id == 12);
  CHECK(inc.find("\n/MAT/LAW42/7/12\n") != std::string::npos);
  CHECK(inc.find("#include <path of this file>") != std::string::npos);
  CHECK(inc.find("reads the LS-DYNA .k") == std::string::npos);
  // Radioss reads "#include" and "#enddata" lines as instructions: no comment may start so.
  std::istringstream lines(inc);
  for (std::string l; std::getline(lines, l);) {
    CHECK(l.rfind("#include", 0) != 0);
    CHECK(l.rfind("#enddata", 0) != 0);
  }
  const auto k = calib::io::parse_lsdyna_keyword(slurp(out / "a" / "tyre.k"), "tyre.k");
  CHECK(k.rubber->mid == 7);
  CHECK(k.cord->mid == 8);

  // --unit-id 0: no /UNIT; the material header has no unit id.
  REQUIRE(run_calib("export --quiet --format openradioss --unit-id 0" + params + " --out '" +
                    (out / "b").string() + "'")
              .exit_code == 0);
  const std::string inc0 = slurp(out / "b" / "tyre_openradioss.inc");
  const auto rad0 = calib::io::parse_radioss(inc0, "tyre_openradioss.inc");
  CHECK_FALSE(rad0.unit);
  REQUIRE(rad0.rubber);
  CHECK(rad0.rubber->mat_id == 1);
  CHECK(rad0.rubber->unit_id == 0);
  std::string said;
  for (const auto& c : rad0.comments) said += c + " ";
  CHECK(said.find("/BEGIN input units must be g mm ms") != std::string::npos);

  // Clashing material ids: exit 2 naming the options, nothing written.
  const RunResult bad =
      run_calib("export --rubber-id 2" + params + " --out '" + (out / "c").string() + "'");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("--cord-id") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "c"));
  CHECK(run_calib("export --unit-id -1" + params + " --out '" + (out / "c").string() + "'")
            .exit_code == 2);
  fs::remove_all(out);
}

namespace {

// Column `name` of a curve in calib simulate's --json.
std::vector<double> json_column(const nlohmann::json& j, const std::string& name) {
  for (const auto& c : j["curve"]["columns"])
    if (c["name"] == name) return c["values"].get<std::vector<double>>();
  return {};
}

}  // namespace

TEST_CASE(
    "simulate flags a deliberately dynamic run as not quasi-static, with the strain, in --json and "
    "in text",
    "[cli][quasi_static]") {
  // tension_x at 20 m/s with a 0.02 ms ramp (Setup::fast: 5 m/s over 4 bar-wave transits):
  // specimens::RunStats::verdict trips on kinetic / internal energy at the first output point of
  // its window (10 % of the 20 % run, tests/specimens/quasi_static_guard_test.cpp).
  const fs::path out = scratch_with_params("quasi_static");
  const std::string args = "simulate tension_x --speed 20 --ramp-time 0.02 --points 41 --params '" +
                           (out / "P.json").string() + "'";
  const RunResult r = run_calib(args + " --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ok"] == true);
  REQUIRE(j.contains("quasi_static"));
  CHECK(j["quasi_static"] == false);
  REQUIRE(j.contains("quasi_static_lost"));
  const double at = j["quasi_static_lost"]["strain"].get<double>();
  CHECK(j["quasi_static_lost"]["reason"] == "kinetic_energy");
  // The strain is an output point of the curve, inside the judged window (>= 10 % of 40 %).
  const auto strain = json_column(j, "strain");
  CHECK(std::find(strain.begin(), strain.end(), at) != strain.end());
  CHECK(at >= 0.04);
  const RunResult text = run_calib(args);
  CHECK(text.exit_code == 0);
  CHECK(text.err.find("quasi-static: NO from strain") != std::string::npos);
  // The same test at Setup::fast's own loading is quasi-static (no false alarm).
  const RunResult fast = run_calib("simulate tension_x --points 41 --json --params '" +
                                   (out / "P.json").string() + "'");
  REQUIRE(fast.exit_code == 0);
  const auto jf = nlohmann::json::parse(fast.out);
  CHECK(jf["quasi_static"] == true);
  CHECK_FALSE(jf.contains("quasi_static_lost"));
  fs::remove_all(out);
}

TEST_CASE(
    "fit refuses a non-quasi-static experiment with exit 1, or fits its valid range with a flag",
    "[cli][quasi_static]") {
  const fs::path out = scratch_with_params("fit_guard");
  {
    std::ofstream csv(out / "tx.csv");
    csv << "strain [-],stress [MPa]\n";
    for (int i = 0; i <= 20; ++i) csv << 0.01 * i << "," << 0.6 * i << "\n";
  }
  auto definition = [&](const std::string& extra) {
    std::ofstream(out / "def.json") << "{\"name\": \"guard\", " << extra
                                    << "\"experiments\": [{\"name\": \"fast_pull\", \"csv\": "
                                       "\"tx.csv\", \"specimen\": \"tension_x\", "
                                       "\"settings\": {\"speed\": 20, \"ramp_time\": 0.02}}], "
                                       "\"stages\": [{\"name\": \"rubber\", \"free\": []}]}\n";
  };
  definition("");
  const std::string fit =
      "fit '" + (out / "def.json").string() + "' --out '" + (out / "res").string() + "' --json";
  const RunResult refused = run_calib(fit);
  INFO(refused.out << refused.err);
  CHECK(refused.exit_code == 1);
  const auto jr = nlohmann::json::parse(refused.out);
  CHECK(jr["ok"] == false);
  CHECK(jr["experiment"] == "fast_pull");
  CHECK(jr["stage"] == "rubber");
  const double from = jr["strain"].get<double>();
  CHECK(from > 0.0);
  CHECK(from < 0.2);
  CHECK(jr["error"].get<std::string>().find("'fast_pull'") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "res" / "report.md"));  // nothing written
  const RunResult text =
      run_calib("fit '" + (out / "def.json").string() + "' --out '" + (out / "res").string() + "'");
  CHECK(text.exit_code == 1);
  CHECK(text.err.find("stage 'rubber'") != std::string::npos);

  definition("\"quasi_static\": \"valid_range\", ");
  const RunResult ok = run_calib(fit);
  INFO(ok.out << ok.err);
  REQUIRE(ok.exit_code == 0);
  const auto j = nlohmann::json::parse(ok.out);
  const auto& dropped = j["stages"][0]["quasi_static_dropped"];
  REQUIRE(dropped.size() == 1);
  CHECK(dropped[0]["experiment"] == "fast_pull");
  CHECK(dropped[0]["from"].get<double>() == from);
  // Points at 0, 0.01, ..., 0.2: those at or past the strain of loss are dropped.
  int past = 0;
  for (int i = 0; i <= 20; ++i) past += 0.01 * i >= from;
  CHECK(dropped[0]["points_dropped"].get<int>() == past);
  bool flagged = false;
  for (const auto& f : j["flags"])
    flagged |= f.get<std::string>().find("quasi-static guard") != std::string::npos;
  CHECK(flagged);
  const std::string md = slurp(out / "res" / "report.md");
  CHECK(md.find("Quasi-static guard") != std::string::npos);
  CHECK(slurp(out / "res" / "report.html").find("Quasi-static guard") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE(
    "simulate: the frictionless prism at 0.5 m/s either follows the homogeneous closed form or "
    "says from where it does not",
    "[cli][quasi_static][long]") {
  // A user's CalculiX fit (C10 0.8, C01 3.1, nu 0.495, split form) on the rubber-only prism
  // between frictionless walls: the deformation is homogeneous uniaxial compression, so the
  // nominal stress must be the compressible closed form (models/homogeneous.hpp). Measured: it is,
  // to 2e-4, up to 47 % strain; the next output point (48.2 %) falls 26 % below it and the verdict
  // says quasi_static false from there (kinetic / internal 0.021 and a 21 % load drop), at 50 %
  // the curve is 30.9 against 48.6 MPa. The contract: at 50 % either within 2 % of the closed
  // form or quasi_static false at a strain <= 50 %; and every point before the verdict's strain
  // within 2 % of the closed form (a guard that trips too late fails here).
  const fs::path out = scratch_with_params("prism_frictionless");
  std::ofstream(out / "ccx.json")
      << "{\"A1\": 0.8, \"A2\": 3.1, \"nu\": 0.495, \"form\": \"split\"}\n";
  const RunResult r = run_calib(
      "simulate compression_prism --friction 0 --cords none --loading paper --json --params '" +
      (out / "ccx.json").string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto strain = json_column(j, "strain"), stress = json_column(j, "stress");
  const auto law = calib::models::MooneyRivlinSplit<double>::from_nu(0.8, 3.1, 0.495);
  auto closed = [&](double e) {
    return -calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, law, 1.0 - e).P;
  };
  double s50 = 0;
  for (std::size_t i = 1; i < strain.size(); ++i)
    if (strain[i] >= 0.5) {
      const double t = (0.5 - strain[i - 1]) / (strain[i] - strain[i - 1]);
      s50 = stress[i - 1] + t * (stress[i] - stress[i - 1]);
      break;
    }
  const bool matches = std::abs(s50 / closed(0.5) - 1.0) < 0.02;
  const bool qs = j["quasi_static"].get<bool>();
  const double lost = qs ? 1.0 : j["quasi_static_lost"]["strain"].get<double>();
  std::printf(
      "frictionless prism, 0.5 m/s: %.4g MPa at 50 %% against %.4g closed form; quasi_static "
      "%s%s\n",
      s50, closed(0.5), qs ? "true" : "false",
      qs ? "" : (" from strain " + std::to_string(lost)).c_str());
  CHECK((matches || (!qs && lost <= 0.5)));
  double worst = 0;
  for (std::size_t i = 1; i < strain.size() && strain[i] < lost; ++i)
    if (strain[i] > 0.05) worst = std::max(worst, std::abs(stress[i] / closed(strain[i]) - 1.0));
  std::printf("  largest deviation from the closed form before that strain: %.3g\n", worst);
  CHECK(worst < 0.02);
  fs::remove_all(out);
}

TEST_CASE(
    "simulate: a Yeoh rubber reaches the FE specimen through the material contract and follows "
    "its homogeneous closed form",
    "[cli][yeoh]") {
  // The rubber-only prism between frictionless walls (fast loading) is in homogeneous uniaxial
  // compression, so its nominal stress is the Yeoh law's compressible closed form
  // (models/homogeneous.hpp): within 2 % from 5 % to 30 % strain, the window and tolerance of
  // the prism test above (below 5 % the loading ramp's start transient dominates: the first
  // output point, at 0.58 % strain, is 11 % above the closed form). With C20 = C30 = 0 the Yeoh
  // kernel performs the split kernel's operations with C01 = 0 (k1 = 2 C10 + 0, k2 = -0), so the
  // curve equals the split form's bit for bit.
  const fs::path out = scratch_with_params("yeoh_prism");
  std::ofstream(out / "yeoh.json")
      << "{\"form\": \"yeoh\", \"C10\": 0.9, \"C20\": -0.05, \"C30\": 0.01, \"nu\": 0.495}\n";
  std::ofstream(out / "neo.json") << "{\"form\": \"yeoh\", \"C10\": 0.9, \"nu\": 0.495}\n";
  std::ofstream(out / "split.json")
      << "{\"form\": \"split\", \"A1\": 0.9, \"A2\": 0.0, \"nu\": 0.495}\n";
  const std::string cmd =
      "simulate compression_prism --friction 0 --cords none --points 12 --json --quiet --params '";
  const RunResult r = run_calib(cmd + (out / "yeoh.json").string() + "'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto strain = json_column(j, "strain"), stress = json_column(j, "stress");
  REQUIRE(strain.size() == 12);
  const auto law = calib::models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495);
  double worst = 0.0;
  for (std::size_t i = 1; i < strain.size(); ++i) {
    if (strain[i] > 0.3) break;
    if (strain[i] <= 0.05) continue;
    const double closed = -calib::models::homogeneous_compressible(calib::models::Mode::uniaxial,
                                                                   law, 1.0 - strain[i])
                               .P;
    worst = std::max(worst, std::abs(stress[i] / closed - 1.0));
  }
  std::printf("[yeoh] frictionless prism vs closed form up to 30 %% strain: max rel dev %.3g\n",
              worst);
  CHECK(worst < 0.02);
  const RunResult neo = run_calib(cmd + (out / "neo.json").string() + "'");
  const RunResult split = run_calib(cmd + (out / "split.json").string() + "'");
  REQUIRE(neo.exit_code == 0);
  REQUIRE(split.exit_code == 0);
  CHECK(json_column(nlohmann::json::parse(neo.out), "stress") ==
        json_column(nlohmann::json::parse(split.out), "stress"));
  fs::remove_all(out);
}

TEST_CASE("fit-curve --definition fits the VHB 4910 histories and writes its report", "[cli]") {
  // The full definition (24 raw exports, 591047 rows read): about 2 s in Release.
  const fs::path out = fs::temp_directory_path() / ("calib_cli_vhb_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const RunResult r = run_calib("fit-curve --definition fits/vhb4910.json --out-dir '" +
                                out.string() + "' --json --quiet");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["termination"] == "CONVERGENCE");
  CHECK(j["curves"].size() == 24);
  for (const auto& c : j["curves"]) CHECK(c["r2"].get<double>() > 0.9);
  CHECK(j["parameters"].contains("prony_tau4_ms"));
  for (const char* f : {"report.md", "result.json", "loops_0d01_s.svg", "loops_0d05_s.svg",
                        "relaxation_ramp.svg", "relaxation_hold.svg"})
    CHECK(fs::exists(out / f));
  fs::remove_all(out);
}

TEST_CASE("fit-curve --definition with a bad CSV: exit 2, file and line, nothing written",
          "[cli]") {
  const fs::path dir =
      fs::temp_directory_path() / ("calib_cli_vhbbad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string csv = std::string(CALIB_SOURCE_DIR) + "/tests/io/bad/not_a_number.csv";
  std::ofstream(dir / "d.json")
      << R"({"name": "bad", "material": {"form": "yeoh", "prony_terms": 1},
    "parameters": {"C10": {"free": true}},
    "specimen": {"gauge_length_mm": 80, "area_mm2": 22},
    "curves": [{"csv": ")"
      << csv << R"(", "kind": "relaxation"}]})";
  const RunResult r = run_calib("fit-curve --definition '" + (dir / "d.json").string() + "'");
  CHECK(r.exit_code == 2);
  // The reader asks for a time column first: the file has none (stretch, stress).
  CHECK(r.err.find(csv + ":1: missing column: abscissa: no column named or measuring time") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(run_calib("fit-curve --definition fits/vhb4910.json experiments/treloar/uniaxial.csv")
            .exit_code == 2);
  fs::remove_all(dir);
}
