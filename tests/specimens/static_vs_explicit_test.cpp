// Static equilibrium (Setup::solver = static_equilibrium: calib/fe/static, Newton on the same
// model) vs the explicit runs of the virtual laboratory (issue "3/7 Virtual laboratory": "Explicit
// at 0.5 m/s and Newton static agree within 2 % of the peak stress on every quasi-static curve";
// "Record which is faster for each test"). Default set: static vs the fast smooth-ramp explicit
// run on tension_y and tension_x. [validation]: static vs the paper's 0.5 m/s ([KM07] §4) on
// tension_x, tension_y and the prism (minutes each), and the prism's wall friction (explicit
// Coulomb 0.778, [KM07] §5, vs the static path's stick contact). Default suite: the fast run's
// start-up ramp, relative to the static curve point by point from 3 % strain. Every measured
// number is printed.
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"
#include "tests/specimens/specimens_test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace calib::specimens;

namespace {

using specimens_test::peak;

struct Difference {
  double max = 0, at = 0;  // max |a(x) - b(x)| over b's points in (0, x_max], and its strain
};

// a interpolated at b's strains (the explicit curve's points are bin averages of time-paired
// strain and stress, the static curve's points are exact states).
Difference stress_difference(const Curve& a, const Curve& b, double x_max) {
  Difference d;
  const auto& bx = b.column("strain").values;
  const auto& by = b.column("stress").values;
  for (std::size_t i = 0; i < bx.size(); ++i)
    if (bx[i] > 0 && bx[i] <= x_max) {
      const double e = std::abs(a.interpolate("strain", "stress", bx[i]) - by[i]);
      if (e > d.max) d = {e, bx[i]};
    }
  return d;
}

Setup static_of(Setup s) {
  s.solver = Solver::static_equilibrium;
  return s;
}

Result run_static(Test t) {
  Result r = simulate(table1_material(), static_of(Setup::paper(t)));
  std::printf(
      "[static]   %-20s %4ld load steps, %3ld cut, %5ld Newton iterations, %4ld tangents, wall "
      "%7.2f s\n",
      to_string(t), r.stats.steps, r.stats.step_cuts, r.stats.newton_iterations,
      r.stats.tangent_assemblies, r.stats.wall_seconds);
  return r;
}

Result run_explicit(const std::string& label, const Setup& s) {
  Result r = simulate(table1_material(), s);
  std::printf(
      "[explicit] %-20s %-10s %8ld steps, wall %7.2f s, energy error %.2e, KE/IE excess %.2e\n",
      to_string(s.test), label.c_str(), r.stats.steps, r.stats.wall_seconds, r.stats.energy_error,
      r.stats.kinetic_internal_max);
  return r;
}

// |stat - expl| (first vs second curve) over expl's points, relative to expl's peak. Compared
// up to 97 % of max_strain: the explicit curve's last point is a partial bin (as in
// findings_test.cpp's fast vs 0.5 m/s comparison).
double compare(const char* what, Test t, const Result& stat, const Result& expl, double x_max) {
  const Difference d = stress_difference(stat.curve, expl.curve, x_max);
  const double rel = d.max / peak(expl.curve, "stress");
  std::printf(
      "%s %s: max difference %.3f MPa = %.2f %% of peak %.3f MPa (at strain %.3f, to %.2f); "
      "wall %.2f s vs %.2f s\n",
      to_string(t), what, d.max, 100 * rel, peak(expl.curve, "stress"), d.at, x_max,
      stat.stats.wall_seconds, expl.stats.wall_seconds);
  return rel;
}

}  // namespace

TEST_CASE("static path: same curve columns and statistics as the explicit run",
          "[specimens][static]") {
  Setup s = static_of(Setup::fast(Test::tension_y));
  s.max_strain = 0.2, s.output_points = 11;
  const Result r = simulate(table1_material(), s);
  REQUIRE(r.curve.size() == 11);
  for (const char* c :
       {"strain", "stress", "force", "displacement", "time", "cord_force", "kinetic_internal"})
    CHECK_NOTHROW(r.curve.column(c));
  CHECK(r.curve.column("strain").values.back() == Approx(0.2).epsilon(1e-9));
  CHECK(r.curve.column("stress").values.back() > 0);
  CHECK(r.stats.solver == Solver::static_equilibrium);
  CHECK(r.stats.steps >= 10);
  CHECK(r.stats.newton_iterations >= r.stats.steps);
  CHECK(r.stats.wall_seconds > 0);
  // Impacts are dynamic.
  CHECK_THROWS_AS(simulate(table1_material(), static_of(Setup::paper(Test::drop_hammer))),
                  std::invalid_argument);
}

// Measured: tension_y 0.30 % of peak at 4.9 % strain (inside the fast run's velocity ramp, whose
// inertia the recorded force excludes, specimen.cpp: what is left is the ramp's free wave; the
// same static curve is within 0.07 % of the 0.5 m/s run), tension_x 0.11 % at 2.4 %. ~2 min
// (the static runs: 40-80 s each on a loaded machine).
TEST_CASE(
    "static and the fast-ramp explicit run agree within 2 % of peak on tension_y and tension_x",
    "[specimens][static][verify]") {
  for (Test t : {Test::tension_y, Test::tension_x}) {
    const Result stat = run_static(t);
    const Result fast = run_explicit("fast", Setup::fast(t));
    CHECK(compare("fast", t, stat, fast, 0.97 * Setup::fast(t).max_strain) < 0.02);
  }
}

TEST_CASE("static and the explicit run at the paper's 0.5 m/s agree within 2 % of peak",
          "[validation][static]") {
  for (Test t : {Test::tension_x, Test::tension_y, Test::compression_prism}) {
    const Result stat = run_static(t);
    const Result paper = run_explicit("0.5 m/s", Setup::paper(t));
    CHECK(compare("0.5 m/s", t, stat, paper, 0.97 * Setup::paper(t).max_strain) < 0.02);
    // The prism below the explicit run's energy event near 60-65 % strain (being investigated
    // in specimens/ and calib/fe/rigid_wall.*): printed, the 2 % check is the full range above.
    if (t == Test::compression_prism) compare("0.5 m/s", t, stat, paper, 0.60);
  }
}

// The static path's stick walls against the explicit walls: Coulomb 0.778 ([KM07] §5) and no
// slip (mu = 1), at the paper's 0.5 m/s (checked) and on the fast ramp (printed). Measured
// (0.5 m/s): static vs mu 0.778 0.36 % of peak (0.32 % to 60 %); static vs mu 1 0.19 % to 60 %
// but 2.37 % at 72.7 % strain, where explicit mu 1 also leaves explicit mu 0.778 (2.12 %; 0.67 %
// at 2 m/s): past 60 % the no-slip explicit run diverges from both, in the range of the known
// prism energy event (60-65 %, being investigated in specimens/ and calib/fe/rigid_wall.*), so
// the no-slip check stops at 60 %. The static stick solution is path dependent at ~2 % near
// 75 % (modified Newton, 10 cuts: 254.4 kN at the end; full Newton, 1 cut: 248.7 kN).
TEST_CASE("prism: stick walls (static) vs Coulomb 0.778 and no-slip explicit walls",
          "[validation][static]") {
  const Test t = Test::compression_prism;
  const Result stat = run_static(t);
  const double x_max = 0.97 * Setup::paper(t).max_strain;
  for (bool paper : {true, false}) {
    const Setup base = paper ? Setup::paper(t) : Setup::fast(t);
    const char* speed = paper ? "0.5 m/s" : "fast";
    const Result coulomb = run_explicit(speed, base);
    Setup noslip = base;
    noslip.friction =
        1.0;  // RigidWall: mu >= 1 is no slip (LS-DYNA FRIC = 1), the static path's stick
    const Result stick = run_explicit(std::string(speed) + " mu=1", noslip);
    std::printf("-- explicit at %s --\n", speed);
    compare("mu 0.778", t, stat, coulomb, x_max);
    compare("mu 0.778", t, stat, coulomb, 0.60);
    compare("mu 1 (no slip)", t, stat, stick, x_max);
    const double d = compare("mu 1 (no slip)", t, stat, stick, 0.60);
    compare("explicit mu 1 vs explicit mu 0.778", t, stick, coulomb, x_max);
    if (paper) CHECK(d < 0.02);
  }
}

// The rubber-only cylinder (Fig. 8's). Every load step of the static path converges in 2-14 full
// Newton iterations except the one where a contact pass ties side nodes that have rolled onto a
// wall; there each full step raises the residual ~60x and the line search keeps a few per cent
// of it, so the pass needs 37 iterations at 34 % and 82 at 37 %, and cutting the step does not
// help (the difficulty is the tie, not the increment). Hence the compression cap of 200
// iterations (static_simulate.cpp; with a cap of 30 the path stalls at 35.5 %): 80 steps, none
// cut, 426 iterations to 75 %. Measured: 0.73 % of the 508.7 MPa peak at 72.6 %
// against the no-slip explicit run; static 611 s, explicit 34.8 s (loaded machine). [validation]:
// the static run takes ~10 min, the 0.5 m/s one ~4.
TEST_CASE("cylinder: the static path reaches 75 % and agrees with the explicit runs",
          "[validation][static]") {
  const Test t = Test::compression_cylinder;
  const Result stat = run_static(t);
  CHECK(stat.curve.column("strain").values.back() == Approx(Setup::paper(t).max_strain));
  Setup noslip = Setup::fast(t);
  noslip.friction = 1.0;
  const Result stick = run_explicit("fast mu=1", noslip);
  CHECK(compare("fast (mu 1, no slip)", t, stat, stick, 0.97 * noslip.max_strain) < 0.02);
  // The Done-when pair: the paper's 0.5 m/s with its Coulomb 0.778 walls ([KM07] sections 4-5).
  // Measured with the CLI: 0.37 % of the 507.5 MPa peak at 72.7 %, 0.10 % to 60 %;
  // explicit 228 s, static 689 s (loaded machine).
  const Result paper = run_explicit("0.5 m/s", Setup::paper(t));
  CHECK(compare("0.5 m/s (mu 0.778)", t, stat, paper, 0.97 * Setup::paper(t).max_strain) < 0.02);
}

namespace {
// Largest |explicit - static| / |static| at the static curve's strains in [from, to].
double max_relative(const Curve& expl, const Curve& stat, double from, double to,
                    double* at = nullptr) {
  double worst = 0;
  const auto& x = stat.column("strain").values;
  const auto& y = stat.column("stress").values;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= from && x[i] <= to && y[i] != 0) {
      const double e = std::abs(expl.interpolate("strain", "stress", x[i]) - y[i]) / std::abs(y[i]);
      if (e > worst) {
        worst = e;
        if (at) *at = x[i];
      }
    }
  return worst;
}
}  // namespace

// The start-up ramp's inertia (specimen.cpp, affine_effective_mass): at Setup::fast loading
// (10 m/s on tension_y, ramp of 4 transits ending near 24 % strain) the end reaction carries the
// force that accelerates the specimen, +8.7 % on the static curve at 5 % strain, +14 % at 3 %
// uncorrected; the recorded force is the quasi-static one. Rubber only (the split form: the
// CalculiX-parity law), to 30 % (past the ramp; t_end and the curve's cost scale with it).
// Tolerance 3 %: what remains after the correction is the ramp's free wave (the first-order
// effective mass is exact only for the affine field), measured 2.1 % at 3.2 % strain and 0.65 %
// from 5 %; the uncorrected curve is 14.4 % off at 3.2 %. Compared from 3 % strain, below
// which the wave of the first transits dominates.
TEST_CASE("fast tension_y: the ramp's inertia is not in the recorded stress (static path from 3 %)",
          "[specimens][static][long]") {
  calib::models::MaterialSet m = table1_material();
  m.form = calib::models::RubberForm::split;
  Setup fast = Setup::fast(Test::tension_y);
  fast.cords = CordPlacement::none, fast.max_strain = 0.3;
  const Result expl = simulate(m, fast);
  const Result stat = simulate(m, static_of(fast));
  double at = 0;
  const double rel = max_relative(expl.curve, stat.curve, 0.03, 0.29, &at);
  std::printf(
      "tension_y fast vs static, rubber only: max relative difference %.2f %% at strain %.3f (from "
      "3 %%)\n",
      100 * rel, at);
  CHECK(rel < 0.03);
  // Past the ramp (from 25 %) the correction is zero and the curves agree to the bin averaging.
  CHECK(max_relative(expl.curve, stat.curve, 0.25, 0.29) < 0.005);
}
