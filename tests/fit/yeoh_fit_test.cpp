// A Yeoh fit through the one parameter table (calib/fit/parameters.hpp rows from the law's
// registration, models/rubber_law.hpp): curves made by calib's own homogeneous specimen at known
// constants, fitted from a start 40-60 % off. The data are exact, so the fit must return the
// constants to the optimiser's tolerance.
#include "calib/fit/calibrate.hpp"
#include "calib/fit/definition.hpp"
#include "calib/fit/registry.hpp"
#include "fit_test_util.hpp"
#include "models/rubber_law.hpp"

#include <catch2/catch.hpp>

#include <cstdio>

using namespace calib::fit;
using nlohmann::json;

TEST_CASE("a Yeoh fit recovers C10, C20, C30 from calib's homogeneous curves", "[fit][yeoh]") {
  const auto dir = fit_test::temp_dir("yeoh");
  const SpecimenRegistry reg = default_registry();
  calib::models::MaterialSet truth;
  truth.form = *calib::models::parse_rubber_form("yeoh");
  truth.A1 = 0.9;  // C10
  truth.C20 = -0.05;
  truth.C30 = 0.01;
  // Uniaxial tension and compression and equibiaxial tension: the three terms need I1 - 3 up
  // to ~5 to be told apart (uniaxial stretch 2.5: I1 - 3 = 4.05).
  const std::vector<std::pair<std::string, std::vector<double>>> tests = {
      {"uniaxial", fit_test::linspace(0.6, 2.5, 24)},
      {"equibiaxial", fit_test::linspace(1.05, 1.8, 12)}};
  json experiments = json::array();
  for (const auto& [mode, x] : tests) {
    const auto sim = reg.at("homogeneous").make({{"mode", mode}});
    fit_test::write_csv(dir / (mode + ".csv"), x, sim(truth, x).y);
    experiments.push_back({{"name", mode},
                           {"csv", mode + ".csv"},
                           {"specimen", "homogeneous"},
                           {"settings", {{"mode", mode}}}});
  }
  const json j = {{"name", "yeoh"},
                  {"material", {{"form", "yeoh"}}},
                  {"parameters",
                   {{"C10", {{"value", 0.5}, {"free", true}}},
                    {"C20", {{"value", -0.02}, {"free", true}}},
                    {"C30", {{"value", 0.016}, {"free", true}}}}},
                  {"experiments", experiments},
                  {"optimizer",
                   {{"max_iterations", 100},
                    {"function_tolerance", 1e-14},
                    {"gradient_tolerance", 1e-16},
                    {"parameter_tolerance", 1e-14}}}};
  const FitDefinition def = parse_definition(j, dir);
  CHECK(def.parameters.names() == std::vector<std::string>{"C10", "C20", "C30", "nu", "cord_E",
                                                           "cord_area", "cord_angle_deg",
                                                           "density_factor"});
  const FitResult r = run_fit(def, reg, {});
  const double c10 = r.parameters.at("C10").value, c20 = r.parameters.at("C20").value,
               c30 = r.parameters.at("C30").value;
  std::printf("[yeoh fit] C10 %.9f C20 %.9f C30 %.9f (truth 0.9, -0.05, 0.01), cost %.3e\n", c10,
              c20, c30, r.cost);
  CHECK(r.converged);
  // Exact data: 1e-6 relative is far above the optimiser's tolerance (1e-14 on the cost) and far
  // below the 40-60 % the start is off.
  CHECK(fit_test::rel(c10, 0.9) < 1e-6);
  CHECK(fit_test::rel(c20, -0.05) < 1e-6);
  CHECK(fit_test::rel(c30, 0.01) < 1e-6);
  CHECK(r.drucker.stable);  // W1 = C10 + 2 C20 x + 3 C30 x^2 > 0 for all x: a stable set
  // The definition names the law's own rows only: a Mooney-Rivlin constant is unknown here, and
  // the Mooney-Rivlin Drucker constraint does not apply.
  json bad = j;
  bad["parameters"]["A2"] = {{"value", 1.0}};
  CHECK_THROWS_WITH(parse_definition(bad, dir),
                    Catch::Contains("unknown parameter (known: C10, C20, C30, nu"));
  bad = j;
  bad["drucker"] = {{"constrain", true}};
  CHECK_THROWS_WITH(parse_definition(bad, dir), Catch::Contains("form yeoh has no A1, A2"));
}
