// experiments/tyre_synthetic (and _embedded) must be what `calib make-synthetic` makes from the
// code as it is: the calibration tests recover Table 1 from these files, so a model change that
// is not followed by a regeneration would make them measure the model change, not the fit (a
// change of the cut cord ends moves the prism curves by 12 %). Same recipe as
// calib/cli/cmd_make_synthetic.cpp: Setup::fast, kSyntheticPoints (401) points, seed 20070201 +
// file index, 2 % multiplicative noise; compared with the committed CSV to 1e-6 of the curve's peak
// (the CSV keeps 10 significant digits; FMA contraction differs between CPUs at ~1e-12).
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace calib::specimens;

namespace {

// Columns 0 and 1 of a calib-written CSV (one header row, '#' comments).
std::pair<std::vector<double>, std::vector<double>> read_two_columns(
    const std::filesystem::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  std::string line;
  std::vector<double> x, y;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::stringstream ss(line);
    std::string a, b;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    x.push_back(std::stod(a));
    y.push_back(std::stod(b));
  }
  return {x, y};
}

void check_file(const std::filesystem::path& csv, const Setup& s, std::uint32_t seed,
                const calib::models::MaterialSet& m = table1_material()) {
  Result r = simulate(m, s);
  const std::string yc = measured_column(s.test);
  add_multiplicative_noise(r.curve, yc, 0.02, seed);
  const auto [x, y] = read_two_columns(csv);
  const auto& xs = r.curve.columns.front().values;  // strain or displacement: the first column
  const auto& ys = r.curve.column(yc).values;
  INFO(csv.string());
  REQUIRE(x.size() == xs.size());
  double peak = 0.0, worst = 0.0;
  for (double v : ys) peak = std::max(peak, std::abs(v));
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(x[i] == Approx(xs[i]).margin(1e-9 * std::max(1.0, std::abs(xs.back()))));
    worst = std::max(worst, std::abs(y[i] - ys[i]) / peak);
  }
  CHECK(worst < 1e-6);
}

}  // namespace

TEST_CASE("experiments/tyre_synthetic is what make-synthetic makes from the current code",
          "[specimens][synthetic][long]") {
  const std::filesystem::path dir =
      std::filesystem::path(CALIB_SOURCE_DIR) / "experiments/tyre_synthetic";
  std::uint32_t seed = 20070201;
  for (Test t : synthetic_tests()) {
    Setup s = Setup::fast(t);
    s.output_points = kSyntheticPoints;
    check_file(dir / (std::string(to_string(t)) + ".csv"), s, seed++);
  }
}

TEST_CASE("experiments/tyre_synthetic_embedded: embedded cords and the 45 deg specimen are current",
          "[specimens][synthetic][long]") {
  // `calib make-synthetic --cords embedded --angle-test 45`: tension_x is the 1st file (seed + 0),
  // tension_x_at_45 the 6th (seed + 5).
  const std::filesystem::path dir =
      std::filesystem::path(CALIB_SOURCE_DIR) / "experiments/tyre_synthetic_embedded";
  Setup s = Setup::fast(Test::tension_x);
  s.output_points = kSyntheticPoints;
  s.cords = CordPlacement::embedded;
  check_file(dir / "tension_x.csv", s, 20070201);
  s.specimen_angle_deg = 45.0;
  check_file(dir / "tension_x_at_45.csv", s, 20070201 + 5);
}

TEST_CASE("experiments/tyre_synthetic_rate: the impacts' and the fast tension's files are current",
          "[specimens][synthetic][long]") {
  // `calib make-synthetic --rate`: file k of rate_tests() has seed 20070201 + k. The gas gun (the
  // fast Prony term, 1 s) and tension_y_fast (the slow term through the laboratory clock, ~7 s).
  const std::filesystem::path dir =
      std::filesystem::path(CALIB_SOURCE_DIR) / "experiments/tyre_synthetic_rate";
  const auto tests = rate_tests();
  for (std::size_t k = 0; k < tests.size(); ++k) {
    if (tests[k].stem != "gas_gun" && tests[k].stem != "tension_y_fast") continue;
    Setup s = Setup::fast(tests[k].test);
    s.output_points = kSyntheticPoints;
    s.test_speed = tests[k].test_speed_mm_per_s * 1e-3;
    if (tests[k].run_speed > 0.0) s.speed = tests[k].run_speed;
    check_file(dir / (tests[k].stem + ".csv"), s, 20070201 + static_cast<std::uint32_t>(k),
               table1_rate_material());
  }
}
