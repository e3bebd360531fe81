// The fit's quasi-static guard (calib/fit/definition.hpp "quasi_static"): a tension_x experiment
// simulated at 20 m/s with a 0.02 ms ramp, whose run stops being quasi-static at a few % strain
// (specimens::RunStats::verdict, tests/specimens/quasi_static_guard_test.cpp). Independent
// reference: the same specimen run directly through specimens::simulate, whose verdict gives the
// strain of loss and so the points the fit must refuse or drop.
#include "calib/fit/calibrate.hpp"
#include "calib/fit/definition.hpp"
#include "calib/fit/report.hpp"
#include "specimens/specimen.hpp"

#include "fit_test_util.hpp"
#include "tests/test_files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace calib;
using nlohmann::json;

namespace {

using calib::test::slurp;

}  // namespace

TEST_CASE(
    "fit: a run that is not quasi-static over the data is refused, or fitted on its valid range "
    "only",
    "[fit][quasi_static]") {
  const auto dir = fit_test::temp_dir("quasi_static_guard");
  // 21 measured points to 20 % strain; the values do not matter to the guard (a linear curve).
  const auto x = fit_test::linspace(0.0, 0.2, 21);
  std::vector<double> y;
  for (double e : x) y.push_back(60.0 * e);
  fit_test::write_csv(dir / "tx.csv", x, y, "strain [-],stress [MPa]");
  json j{{"name", "guard"},
         {"experiments", json::array({{{"name", "tension_x_20ms"},
                                       {"csv", "tx.csv"},
                                       {"specimen", "tension_x"},
                                       {"settings", {{"speed", 20.0}, {"ramp_time", 0.02}}}}})},
         {"stages", json::array({{{"name", "guarded"}, {"free", json::array()}}})}};

  // The reference: the same set-up run directly (the registry's run: Setup::fast, speed 20 m/s,
  // ramp 0.02 ms, to the set-up's 40 %, 81 output points), Table 1 parameters of the fit's table.
  static const specimens::Result ref = [] {
    specimens::Setup s = specimens::Setup::fast(specimens::Test::tension_x);
    s.speed = 20.0, s.ramp_time = 0.02;
    return specimens::simulate(fit::ParameterTable::defaults().apply(models::MaterialSet{}), s);
  }();
  REQUIRE_FALSE(ref.stats.verdict.quasi_static);
  const double loss = ref.stats.verdict.lost_at_strain;
  const auto past = static_cast<std::size_t>(
      std::count_if(x.begin(), x.end(), [&](double e) { return e >= loss; }));
  std::printf(
      "guard reference: tension_x 20 m/s not quasi-static from strain %.4g (%s); %zu of %zu points "
      "at or past it\n",
      loss, ref.stats.verdict.detail.c_str(), past, x.size());
  REQUIRE(past > 0);
  REQUIRE(x.size() - past >= 2);

  fit::RunOptions no_checkpoint;
  no_checkpoint.checkpoint = false;

  SECTION("default: the fit stops naming the experiment, the stage and the strain") {
    const auto def = fit::parse_definition(j, dir);
    try {
      fit::run_fit(def, fit::default_registry(), no_checkpoint);
      FAIL("run_fit did not refuse");
    } catch (const fit::QuasiStaticError& e) {
      INFO(e.what());
      CHECK(e.stage() == "guarded");
      CHECK_FALSE(e.flag().at_solution);  // refused at the stage's start, before any fitting
      CHECK(e.flag().experiment == "tension_x_20ms");
      // Same run as the reference: the same output point.
      CHECK(e.flag().from == Approx(loss).margin(1e-12));
      CHECK(e.flag().points_dropped == past);
      const std::string w = e.what();
      CHECK(w.find("'tension_x_20ms'") != std::string::npos);
      CHECK(w.find("'guarded'") != std::string::npos);
      CHECK(w.find("strain") != std::string::npos);
    }
  }
  SECTION(
      "\"quasi_static\": \"valid_range\": the stage fits the points before the strain and flags "
      "the rest") {
    j["quasi_static"] = "valid_range";
    const auto def = fit::parse_definition(j, dir);
    REQUIRE(def.experiments[0].quasi_static == fit::ExperimentDef::QuasiStatic::valid_range);
    const auto r = fit::run_fit(def, fit::default_registry(), no_checkpoint);
    const auto& st = r.stages.at(0);
    REQUIRE(st.quasi_static.size() == 1);
    const auto& q = st.quasi_static[0];
    CHECK_FALSE(q.at_solution);
    CHECK(q.from == Approx(loss).margin(1e-12));
    CHECK(q.points_dropped == past);
    REQUIRE(st.fits.size() == 1);
    CHECK(st.fits[0].x.size() == x.size() - past);
    CHECK(*std::max_element(st.fits[0].x.begin(), st.fits[0].x.end()) < loss);
    const json rj = fit::result_json(r);
    REQUIRE(rj["stages"][0]["quasi_static_dropped"].size() == 1);
    CHECK(rj["stages"][0]["quasi_static_dropped"][0]["points_dropped"].get<std::size_t>() == past);
    bool flagged = false;
    for (const auto& f : rj["flags"])
      flagged |= f.get<std::string>().find("quasi-static guard") != std::string::npos;
    CHECK(flagged);
    const auto files = fit::write_outputs(r, def, dir / "out");
    const std::string md = slurp(dir / "out" / "report.md");
    CHECK(md.find("Quasi-static guard") != std::string::npos);
    CHECK(md.find(q.text()) != std::string::npos);
    std::printf("guard flag: %s\n", q.text().c_str());
  }
  SECTION("a per-experiment key overrides the definition's, and a bad value is rejected") {
    j["quasi_static"] = "valid_range";
    j["experiments"][0]["quasi_static"] = "stop";
    CHECK(fit::parse_definition(j, dir).experiments[0].quasi_static ==
          fit::ExperimentDef::QuasiStatic::stop);
    j["experiments"][0]["quasi_static"] = "ignore";
    CHECK_THROWS_AS(fit::parse_definition(j, dir), std::invalid_argument);
  }
}
