// The rate-dependent calibration (calib issue 20): the fit's laboratory-speed setting, the
// impacts' static / inertia / rate split (calib/fit/rate_split.hpp) and fits/table1_rate.json on
// the SYNTHETIC set experiments/tyre_synthetic_rate (synthetic/synthetic.hpp rate_tests).
#include "fit_test_util.hpp"

#include "calib/fit/definition.hpp"
#include "calib/fit/rate_split.hpp"
#include "models/prony.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <limits>

using namespace calib;
using fit_test::rel;

TEST_CASE(
    "test_speed_mm_per_s: quasi-static specimens take it, impacts and non-positive values refuse",
    "[fit]") {
  const auto reg = fit::default_registry();
  CHECK_NOTHROW(reg.at("tension_y").make({{"test_speed_mm_per_s", 0.1}}));
  CHECK_THROWS_AS(reg.at("tension_y").make({{"test_speed_mm_per_s", 0.0}}), std::invalid_argument);
  CHECK_THROWS_AS(reg.at("drop_hammer").make({{"test_speed_mm_per_s", 10.0}}),
                  std::invalid_argument);
}

// The setting reaches Setup::test_speed: the rate set's tension_y at 10 mm/s is stiffer than at
// 0.1 mm/s by g2 (1 - e^(-t/tau2)) of the instantaneous modulus, roughly: measured +31 % at 30 %
// strain (the pull lasts 4.1 s at 10 mm/s against tau2 = 3 s, 410 s at 0.1 mm/s). Bound 15 %:
// far above the FE noise (1e-5) and below any rate effect this set is made to show.
TEST_CASE("test_speed_mm_per_s makes the slow and the fast tension_y of the rate set differ",
          "[fit][long]") {
  const auto reg = fit::default_registry();
  const auto m = specimens::table1_rate_material();
  const std::vector<double> x{0.3};
  const auto slow = reg.at("tension_y").make({{"speed", 20.0}, {"test_speed_mm_per_s", 0.1}})(m, x);
  const auto fast =
      reg.at("tension_y").make({{"speed", 20.0}, {"test_speed_mm_per_s", 10.0}})(m, x);
  std::printf("tension_y at 30 %% strain: slow %.5g, fast %.5g MPa (%+.1f %%)\n", slow.y[0],
              fast.y[0], 100 * (fast.y[0] / slow.y[0] - 1));
  CHECK(fast.y[0] > 1.15 * slow.y[0]);
}

// The split of the rate set's material: the parts add up to the viscous impact load by
// construction, so the test checks what physics says of them. The Prony terms stiffen the
// impact over the long-term law (rate > 0: the overstress of a monotonic loading is positive);
// the drop hammer's inertia is small (|inertia| < 10 %: it loads for ~2 ms, many bar-wave
// transits of the 18 mm prism, so the prism is near equilibrium); and the split with the Prony
// terms switched off (g1 = g2 = 0) has no rate part (the viscous run adds -0.0 overstress; the
// long-term nu re-solved from K and mu0 agrees with nu to rounding: measured 1.1e-9 %, hence 1e-6 %
// rather than 0).
TEST_CASE("impact_rate_split: rate > 0, small drop-hammer inertia, no rate without terms",
          "[fit][long]") {
  const auto m = specimens::table1_rate_material();
  const auto s = fit::impact_rate_split(m, {6.0});
  REQUIRE(s.error.empty());
  REQUIRE(s.tests.size() == 2);
  const auto& dh = s.tests[0].rows[0];
  const auto& gg = s.tests[1].rows[0];
  std::printf("split at 6 mm: drop hammer inertia %.3g %% rate %.3g %%, gas gun %.3g %% %.3g %%\n",
              dh.inertia_pct, dh.rate_pct, gg.inertia_pct, gg.rate_pct);
  CHECK(dh.rate_pct > 0.0);
  CHECK(gg.rate_pct > 0.0);
  CHECK(std::abs(dh.inertia_pct) < 10.0);
  auto off = m;
  off.prony_g1 = off.prony_g2 = 0.0;
  const auto z = fit::impact_rate_split(off, {6.0});
  REQUIRE(z.error.empty());
  CHECK(std::abs(z.tests[0].rows[0].rate_pct) < 1e-6);
  CHECK(std::abs(z.tests[1].rows[0].rate_pct) < 1e-6);
}

// fits/table1_rate.json on the committed rate set: A1, A2 and the cord area within 3 %, every
// g_i and tau_i within 10 %, each inside its reported 95 % interval, converged (calib issue 20's
// target). It FAILS: the last stage descends the A1-tau1 valley slowly (after 950 s, A1 +12.8 %,
// cost 0.628 against 0.587 at the set's own values; docs/calibration.md, "The rate fit").
TEST_CASE("fits/table1_rate.json recovers the rubber, the cords and both Prony terms",
          "[validation][fit][table1_rate]") {
  auto def =
      fit::load_definition(std::filesystem::path(CALIB_SOURCE_DIR) / "fits" / "table1_rate.json");
  def.output_dir = fit_test::temp_dir("table1_rate") / "out";
  const auto res = fit::run_fit(def, fit::default_registry(), {});
  const auto m = specimens::table1_rate_material();
  const auto& st = res.stages.back();
  REQUIRE(st.name == "all_together");
  const struct {
    const char* name;
    double value, tolerance;
  } truth[] = {{"A1", m.A1, 0.03},
               {"A2", m.A2, 0.03},
               {"cord_area", m.cord_area, 0.03},
               {"prony_g1", m.prony_g1, 0.10},
               {"prony_tau1_ms", m.prony_tau1_ms, 0.10},
               {"prony_g2", m.prony_g2, 0.10},
               {"prony_tau2_ms", m.prony_tau2_ms, 0.10}};
  for (const auto& t : truth) {
    const double v = res.parameters.at(t.name).value;
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
    for (std::size_t i = 0; i < st.ident.names.size(); ++i)
      if (st.ident.names[i] == t.name) lo = st.ident.ci_low[i], hi = st.ident.ci_high[i];
    std::printf("table1_rate.json: %-14s %.6g (%+.2f %%), 95 %% [%.6g, %.6g]\n", t.name, v,
                100 * (v / t.value - 1), lo, hi);
    CHECK(rel(v, t.value) < t.tolerance);
    CHECK(lo <= t.value);
    CHECK(t.value <= hi);
  }
  std::printf("table1_rate.json: %d iterations, %d rejected trial points, %.0f s\n", res.iterations,
              res.failed_points, res.wall_s);
  CHECK(res.converged);
}
