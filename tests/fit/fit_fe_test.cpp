// The FE fit loop against the closed forms and the direct fits: the homogeneous FE block
// (specimens/homogeneous_block.hpp) reproduces models/homogeneous.hpp, a rubber-only fit through
// it recovers the constants that made the curves, and on Treloar's data it agrees with the
// direct fit of calib/fit/curve_fit.hpp (same modes, same stretch window).
#include "fit_test_util.hpp"

#include "calib/fit/curve_fit.hpp"
#include "calib/fit/definition.hpp"
#include "calib/io/csv.hpp"
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "specimens/curve_text.hpp"
#include "specimens/homogeneous_block.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace calib;
using fit_test::rel;
using nlohmann::json;

namespace {
double closed_form(models::Mode m, double A1, double A2, double nu, double l) {
  return models::homogeneous_compressible(m, models::MooneyRivlin027<double>{A1, A2, nu}, l).P;
}

// fits/<file> run as `calib fit` runs it, with its outputs in a temporary folder.
fit::FitResult run_committed_fit(const std::string& file, const std::string& tag) {
  auto def = fit::load_definition(std::filesystem::path(CALIB_SOURCE_DIR) / "fits" / file);
  def.output_dir = fit_test::temp_dir(tag) / "out";
  return fit::run_fit(def, fit::default_registry(), {});
}

// A parameter's 95 % interval in a stage's identifiability analysis; NaN, NaN if it has none.
std::pair<double, double> interval(const fit::StageResult& st, const std::string& name) {
  for (std::size_t i = 0; i < st.ident.names.size() && i < st.ident.ci_low.size(); ++i)
    if (st.ident.names[i] == name) return {st.ident.ci_low[i], st.ident.ci_high[i]};
  return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}
}  // namespace

TEST_CASE("FE homogeneous block follows the closed-form responses", "[fit][block]") {
  models::MaterialSet m;  // A1 0.5, A2 4.2, nu 0.495
  struct Case {
    models::Mode mode;
    double end;
  };
  for (const Case c : {Case{models::Mode::uniaxial, 3.0}, Case{models::Mode::uniaxial, 0.5},
                       Case{models::Mode::equibiaxial, 2.0}, Case{models::Mode::planar, 2.5}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = specimens::simulate_homogeneous_block(m, {.mode = c.mode, .stretch_end = c.end});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // During the velocity ramp (first ~5.3 % of the displacement: smooth_ramp over 10 % of the
    // run) the lateral inertia of the accelerating block is a visible part of the still small
    // stress (measured 0.5-0.9 % there); after it the block is quasi-static. Checked after the
    // ramp, reported in it.
    double err = 0, err_ramp = 0;
    for (std::size_t i = 0; i < r.stretch.size(); ++i) {
      const double d = std::abs(r.stretch[i] - 1.0);
      if (d < 1e-3) continue;
      const double e =
          std::abs(r.stress[i] / closed_form(c.mode, m.A1, m.A2, m.nu, r.stretch[i]) - 1.0);
      (d < 0.06 * std::abs(c.end - 1.0) ? err_ramp : err) =
          std::max(d < 0.06 * std::abs(c.end - 1.0) ? err_ramp : err, e);
    }
    std::printf(
        "block %s to %.1f: %zu points, max |P/P_closed - 1| = %.2e after the ramp, %.2e in it, "
        "KE/IE %.1e, %ld steps, %.3f s\n",
        models::to_string(c.mode), c.end, r.stretch.size(), err, err_ramp, r.kinetic_internal_max,
        r.steps, wall);
    CHECK(err < 1e-3);
    CHECK(std::abs(r.stretch.back() - std::max(c.end, 1.0)) < 0.05);
    CHECK(std::abs(r.stretch.front() - std::min(c.end, 1.0)) < 0.05);
  }
  // Two cells per edge give the same curve (the deformation is homogeneous).
  const auto a = specimens::simulate_homogeneous_block(m, {.stretch_end = 2.0});
  const auto b = specimens::simulate_homogeneous_block(m, {.stretch_end = 2.0, .cells = 2});
  CHECK(rel(b.stress_at(1.8), a.stress_at(1.8)) < 1e-3);
}

TEST_CASE("rubber-only fit through the FE block returns the closed-form constants within 1 %",
          "[fit][block]") {
  const auto dir = fit_test::temp_dir("fe_fit");
  const double A1 = 0.5, A2 = 4.2, nu = 0.495;
  struct Curve {
    const char* name;
    models::Mode mode;
    double lo, hi;
  };
  const Curve curves[] = {{"uniaxial", models::Mode::uniaxial, 1.05, 3.0},
                          {"compression", models::Mode::uniaxial, 0.6, 0.97},
                          {"equibiaxial", models::Mode::equibiaxial, 1.05, 2.0},
                          {"planar", models::Mode::planar, 1.05, 2.5}};
  json ex = json::array();
  for (const auto& c : curves) {
    const auto x = fit_test::linspace(c.lo, c.hi, 15);
    std::vector<double> y;
    for (double l : x) y.push_back(closed_form(c.mode, A1, A2, nu, l));
    fit_test::write_csv(dir / (std::string(c.name) + ".csv"), x, y);
    ex.push_back({{"name", c.name},
                  {"csv", std::string(c.name) + ".csv"},
                  {"specimen", "fe_homogeneous_block"},
                  {"settings", {{"mode", models::to_string(c.mode)}}}});
  }
  // The paper's start for Model A: A1 0, A2 6.8 ([KM07] section 4).
  const json j{
      {"name", "fe_fit"},
      {"parameters",
       {{"A1", {{"value", 0.0}, {"free", true}}}, {"A2", {{"value", 6.8}, {"free", true}}}}},
      {"experiments", ex},
      {"optimizer", {{"max_iterations", 30}, {"fd_step", 1e-4}}}};
  const auto r = fit::run_fit(fit::parse_definition(j, dir), fit::default_registry(), {});
  const auto& s = r.stages[0];
  std::printf(
      "FE-block fit: A1 %.5f (rel %.2e) A2 %.5f (rel %.2e), %d iterations, %ld simulations, %.2f "
      "s; R2",
      r.parameters.at("A1").value, rel(r.parameters.at("A1").value, A1),
      r.parameters.at("A2").value, rel(r.parameters.at("A2").value, A2), r.iterations,
      s.simulations, r.wall_s);
  for (const auto& f : s.fits) std::printf(" %s %.6f", f.name.c_str(), f.r2);
  std::printf("\n");
  CHECK(r.converged);
  CHECK(rel(r.parameters.at("A1").value, A1) < 0.01);
  CHECK(rel(r.parameters.at("A2").value, A2) < 0.01);
  CHECK(r.failed_points == 0);
}

TEST_CASE("Treloar through the FE block agrees with the direct fit within 1 %",
          "[fit][block][treloar]") {
  const auto dir = fit_test::temp_dir("treloar");
  const std::string src = std::string(CALIB_SOURCE_DIR) + "/experiments/treloar/";
  const double nu = 0.495, max_stretch = 3.0;
  struct File {
    const char* name;
    models::Mode mode;
  };
  const File files[] = {{"uniaxial", models::Mode::uniaxial},
                        {"equibiaxial", models::Mode::equibiaxial},
                        {"pure_shear", models::Mode::planar}};
  std::vector<fit::CurveData> direct;
  json ex = json::array();
  for (const auto& f : files) {
    const auto c = io::read_curve(src + f.name + ".csv");
    fit::CurveData d{f.mode, f.name, {}, {}, 1.0};
    for (std::size_t i = 0; i < c.x.size(); ++i)
      if (c.x[i] > 1.0 && c.x[i] <= max_stretch)
        d.stretch.push_back(c.x[i]), d.stress.push_back(c.y[i]);
    direct.push_back(d);
    // Same points for the FE fit (the definition's range keeps (1, 3]).
    ex.push_back({{"name", f.name},
                  {"csv", src + f.name + ".csv"},
                  {"specimen", "fe_homogeneous_block"},
                  {"settings", {{"mode", models::to_string(f.mode)}}},
                  {"range", {1.0 + 1e-9, max_stretch}}});
  }
  fit::CurveFitOptions o;
  o.nu = nu;
  const auto d = fit::fit_mooney_rivlin(direct, o);
  const json j{{"name", "treloar_fe"},
               {"parameters",
                {{"A1", {{"value", 0.3}, {"free", true}, {"scale", 0.1}}},
                 {"A2", {{"value", 0.0}, {"free", true}, {"scale", 0.1}}}}},
               {"experiments", ex},
               {"optimizer", {{"max_iterations", 30}}}};
  const auto r = fit::run_fit(fit::parse_definition(j, "/"), fit::default_registry(), {});
  const double a1 = r.parameters.at("A1").value, a2 = r.parameters.at("A2").value;
  std::printf(
      "Treloar stretch <= %.1f, nu %.3f: direct A1 %.6f A2 %.6f (R2 %.4f %.4f %.4f); FE block A1 "
      "%.6f A2 %.6f; rel diff %.2e %.2e; "
      "%d iterations, %.2f s\n",
      max_stretch, nu, d.A1, d.A2, d.r2[0], d.r2[1], d.r2[2], a1, a2, rel(a1, d.A1), rel(a2, d.A2),
      r.iterations, r.wall_s);
  CHECK(r.converged);
  CHECK(rel(a1, d.A1) < 0.01);
  CHECK(rel(a2, d.A2) < 0.01);
}

// --- The main job itself, its procedure on curves without noise, and the angle fit ([validation])
// --- fits/table1.json as `calib fit` runs it, on the committed experiments/tyre_synthetic: the
// issue's line, A1, A2 and cord area within 3 % of Table 1 from the paper's start (A1 0, A2 6.8).
// With 401 points per curve (synthetic/synthetic.hpp: kSyntheticPoints) A1's standard error is
// ~1.3 %, so 3 % is ~2.4 standard errors of the data's noise; with 41 points it would be 3.8 %
// and the line a coin flip. The 95 % intervals are printed, not asserted: each misses the truth
// in one realisation of the noise in twenty, and on this set the cord area's does. `calib fit
// fits/table1.json`: A1 -0.95 %, A2 +0.16 %, area -0.60 % (2.2 standard errors). The
// cost at Table 1 exceeds the minimum by 2 dC / sigma^2 = 7.8, for 3 parameters the edge of the
// joint 95 % region; the noise of tension_x alone averages -0.21 %, 2 standard errors of its
// mean. ~95 s on 2 threads.
TEST_CASE("fits/table1.json on the committed synthetic set recovers A1 A2 and cord area within 3 %",
          "[validation][fit][table1]") {
  const auto res = run_committed_fit("table1.json", "table1_committed");
  const auto m = specimens::table1_material();
  REQUIRE(res.stages.size() == 4);
  const auto& st = res.stages[2];  // all_quasi_static: the stage that frees all three
  REQUIRE(st.name == "all_quasi_static");
  const std::pair<const char*, double> truth[] = {
      {"A1", m.A1}, {"A2", m.A2}, {"cord_area", m.cord_area}};
  for (const auto& [name, value] : truth) {
    const double v = res.parameters.at(name).value;
    const auto [lo, hi] = interval(st, name);
    std::printf("table1.json, committed set: %-9s %.5f (%+.2f %%), 95 %% [%.5f, %.5f]\n", name, v,
                100 * (v / value - 1), lo, hi);
    CHECK(rel(v, value) < 0.03);
  }
  std::printf("table1.json, committed set: %d iterations, %d rejected trial points, %.0f s\n",
              res.iterations, res.failed_points, res.wall_s);
  CHECK(res.converged);
}

// On the curves without noise:
// the same definition, stages and start must return the Table 1 values that made them; measured
// (401 points, the simulated curves binned as finely as the data): A1 -0.00 %, A2
// +0.01 %, cord area +0.01 % (41 points: -0.30, +0.05, -0.00 %; with 401 points but
// the 81 bins of before: -0.41, +0.12, +0.53 %). Bound 1 %: the FE objective's own noise floor
// (~2e-5 of the cost for a 1e-6 change of a parameter) and the forward-difference Jacobian leave
// the minimum found within a few tenths of a percent along the flat A1-A2 valley.
TEST_CASE("table1.json on noise-free synthetic curves returns Table 1 within 1 %",
          "[validation][fit][table1]") {
  const auto dir = fit_test::temp_dir("table1_noise_free");
  const auto m = specimens::table1_material();
  for (specimens::Test t : specimens::synthetic_tests()) {
    specimens::Setup s = specimens::Setup::fast(t);
    s.output_points = specimens::kSyntheticPoints;  // as calib make-synthetic
    const auto r = specimens::simulate(m, s);
    const auto cols = specimens::synthetic_columns(t);
    std::ofstream(dir / (std::string(specimens::to_string(t)) + ".csv"))
        << specimens::curve_csv(r.curve, cols);
  }
  const std::filesystem::path src =
      std::filesystem::path(CALIB_SOURCE_DIR) / "fits" / "table1.json";
  json j = json::parse(std::ifstream(src));
  for (auto& e : j["experiments"])
    e["csv"] = (dir / std::filesystem::path(e["csv"].get<std::string>()).filename()).string();
  j["output_dir"] = (dir / "out").string();
  const auto def = fit::parse_definition(j, dir);
  const auto res = fit::run_fit(def, fit::default_registry(), {});
  std::printf(
      "table1.json, noise-free curves: A1 %.5f (%+.2f %%), A2 %.5f (%+.2f %%), cord area %.5f "
      "(%+.2f %%), cost %.3g, %d iterations, %.0f s\n",
      res.parameters.at("A1").value, 100 * (res.parameters.at("A1").value / m.A1 - 1),
      res.parameters.at("A2").value, 100 * (res.parameters.at("A2").value / m.A2 - 1),
      res.parameters.at("cord_area").value,
      100 * (res.parameters.at("cord_area").value / m.cord_area - 1), res.cost, res.iterations,
      res.wall_s);
  CHECK(res.converged);
  CHECK(rel(res.parameters.at("A1").value, m.A1) < 0.01);
  CHECK(rel(res.parameters.at("A2").value, m.A2) < 0.01);
  CHECK(rel(res.parameters.at("cord_area").value, m.cord_area) < 0.01);
}

// fits/table1_angle_45.json: cord angle free with embedded cords and the 45 deg tension that
// separates angle from area (the identifiability report of fits/table1_angle.json): the issue's
// "a fits/ definition that adds that virtual test then recovers all of them", 3 % on each.
// Measured (401 points per curve, 2 threads, 258 s): angle +0.02 %, area -0.56 %, A2
// +0.15 %, A1 -1.05 % (95 % interval [0.481, 0.509]). With 41 points per curve A1's interval
// is about +-8 %, wide enough for the data's noise alone to move A1 past 3 %. A1 is also held
// to its own 95 % interval.
TEST_CASE("table1_angle_45.json recovers angle area A2 and A1 within 3 %",
          "[validation][fit][table1]") {
  const auto res = run_committed_fit("table1_angle_45.json", "table1_angle_45");
  const auto m = specimens::table1_material();
  const auto v = [&](const char* n) { return res.parameters.at(n).value; };
  const auto [a1_lo, a1_hi] = interval(res.stages.back(), "A1");
  std::printf(
      "table1_angle_45.json: angle %.4f (%+.2f %%), area %.4f (%+.2f %%), A2 %.4f (%+.2f %%), A1 "
      "%.4f (%+.2f %%, 95 %% [%.4f, %.4f]), "
      "%d failed points, %.0f s\n",
      v("cord_angle_deg"), 100 * (v("cord_angle_deg") / m.cord_angle_deg - 1), v("cord_area"),
      100 * (v("cord_area") / m.cord_area - 1), v("A2"), 100 * (v("A2") / m.A2 - 1), v("A1"),
      100 * (v("A1") / m.A1 - 1), a1_lo, a1_hi, res.failed_points, res.wall_s);
  CHECK(res.converged);
  CHECK(rel(v("cord_angle_deg"), m.cord_angle_deg) < 0.03);
  CHECK(rel(v("cord_area"), m.cord_area) < 0.03);
  CHECK(rel(v("A2"), m.A2) < 0.03);
  CHECK(rel(v("A1"), m.A1) < 0.03);
  CHECK(a1_lo < m.A1);
  CHECK(m.A1 < a1_hi);
}
