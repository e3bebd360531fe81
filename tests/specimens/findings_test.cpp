// The paper's findings ([KM07] §4-5) as tests on the virtual laboratory, Table 1 material.
// Default set: fast smooth-ramp quasi-static runs and the two impacts. [validation]: the
// paper's 0.5 m/s and the mesh halving (minutes). Every measured number is printed.
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"
#include "tests/specimens/specimens_test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace calib::specimens;

namespace {

// Runs shared between test cases (one process): keyed by a label the caller chooses.
const Result& run(const std::string& key, const Setup& s,
                  calib::models::MaterialSet m = table1_material()) {
  static std::map<std::string, Result> cache;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Result r = simulate(m, s);
  std::printf(
      "[run] %-28s steps %7ld  wall %6.2f s  energy error %.2e  KE/IE excess %.2e (raw %.2e)  r "
      "%.4f  rho %.4f rho0\n",
      key.c_str(), r.stats.steps, r.stats.wall_seconds, r.stats.energy_error,
      r.stats.kinetic_internal_max, r.stats.kinetic_internal_raw_max, r.stats.volume_fraction,
      r.stats.reduced_density / m.rho0);
  return cache.emplace(key, std::move(r)).first->second;
}

using specimens_test::peak;

// max |a(x) - b(x)| over b's x values in (0, x_max], a interpolated.
double max_difference(const Curve& a, const Curve& b, const std::string& x, const std::string& y,
                      double x_max) {
  double d = 0;
  const auto& bx = b.column(x).values;
  const auto& by = b.column(y).values;
  for (std::size_t i = 0; i < bx.size(); ++i)
    if (bx[i] > 0 && bx[i] <= x_max) d = std::max(d, std::abs(a.interpolate(x, y, bx[i]) - by[i]));
  return d;
}

Setup without_cords(Setup s) {
  s.cords = CordPlacement::none;
  return s;
}

}  // namespace

TEST_CASE("tension_y: the cords carry no force up to 110 % strain (§4, Fig. 5)",
          "[specimens][findings][long]") {
  const Result& r = run("tension_y fast", Setup::fast(Test::tension_y));
  const auto& strain = r.curve.column("strain").values;
  const auto& F = r.curve.column("force").values;
  const auto& Fc = r.curve.column("cord_force").values;
  REQUIRE(strain.back() > 1.05);
  double worst = 0;
  for (std::size_t i = 1; i < F.size(); ++i) worst = std::max(worst, Fc[i] / F[i]);
  std::printf(
      "tension_y: cord share of the mid-section force, max over 0..%.0f %% strain: %.3g; largest "
      "single cable "
      "force anywhere %.3g N; stress at 110 %% %.3f MPa\n",
      100 * strain.back(), worst, r.stats.cord_force_max,
      r.curve.interpolate("strain", "stress", 1.10));
  CHECK(worst < 1e-3);
  CHECK(r.stats.kinetic_internal_max < 0.01);
}

TEST_CASE("tension_x is dominated by the cords (§4, Fig. 4, Fig. 6a)",
          "[specimens][findings][long]") {
  const Result& with = run("tension_x fast", Setup::fast(Test::tension_x));
  const Result& rubber =
      run("tension_x fast no cords", without_cords(Setup::fast(Test::tension_x)));
  const double s_with = with.curve.interpolate("strain", "stress", 0.35);
  const double s_rubber = rubber.curve.interpolate("strain", "stress", 0.35);
  std::printf(
      "tension_x at 35 %%: cord share of the mid-section force %.3f; stress %.3f MPa with cords, "
      "%.3f MPa rubber "
      "only; tension_y/tension_x stress at 35 %% %.3f\n",
      with.stats.cord_force_share, s_with, s_rubber,
      run("tension_y fast", Setup::fast(Test::tension_y))
              .curve.interpolate("strain", "stress", 0.35) /
          s_with);
  CHECK(with.stats.cord_force_share > 0.5);
  CHECK(s_rubber < 0.5 * s_with);
  CHECK(with.stats.kinetic_internal_max < 0.01);
}

// EXPECTED TO FAIL ([!shouldfail], tests/README.md): turns red the day the two cord placements
// agree. Measures the largest stress difference to 40 % strain between embedded and
// shared-node cords on tension_x (Setup::fast, Table 1), relative to the shared-node peak,
// against the a-priori 5 %. Measured: 10.91 % of peak, embedded stiffer (cord share at 35 %
// 0.815 vs 0.779); 34 s for both runs on a loaded 2-core machine, so [long]. Why: the embedded
// cords are tied to the rubber every ~2.2 mm (one tie per host hex crossed), the shared-node cords
// only at mesh nodes every 3 cells (7.2 mm), so the rubber between shared-node ties stretches
// less than the embedded cords make it.
TEST_CASE(
    "expected to fail: tension_x: embedded cords give the shared-node curve within 5 % of peak",
    "[findings][long][!shouldfail]") {
  Setup s = Setup::fast(Test::tension_x);
  const Result& shared = run("tension_x fast", s);
  s.cords = CordPlacement::embedded;
  auto m = table1_material();
  m.cord_angle_deg = shared.stats.cord_angle_deg;
  const Result& emb = run("tension_x fast embedded", s, m);
  const double d = max_difference(emb.curve, shared.curve, "strain", "stress", 0.40) /
                   peak(shared.curve, "stress");
  std::printf(
      "tension_x embedded vs shared-node: max difference %.2f %% of peak; cord share %.3f vs "
      "%.3f\n",
      100 * d, emb.stats.cord_force_share, shared.stats.cord_force_share);
  CHECK(d < 0.05);
}

// The cords add 3.7 % at 50 % (they are stretched by the lateral bulge). Cut cord ends that pulled
// their full tension on single free-face nodes would make it 13.4 % (see the "cut cord ends"
// regression below): those point loads, not the F-bar element or compressed cords (the law is
// tension-only), would make the difference.
TEST_CASE("the cords change the compression stress little (§4: < 10 % at 50 %)",
          "[specimens][findings][long]") {
  const Result& with = run("prism fast", Setup::fast(Test::compression_prism));
  const Result& rubber =
      run("prism fast no cords", without_cords(Setup::fast(Test::compression_prism)));
  const double a = with.curve.interpolate("strain", "stress", 0.50);
  const double b = rubber.curve.interpolate("strain", "stress", 0.50);
  std::printf("prism at 50 %%: %.3f MPa with cords, %.3f MPa rubber only: cords add %.2f %%\n", a,
              b, 100 * (a / b - 1));
  CHECK(std::abs(a / b - 1) < 0.10);
}

// Fig. 8 is a statement about two shapes, so the comparison needs meshes whose own error is
// well below the 5 % asked. The paper's meshes are not: with friction 0.778 halving the prism's
// elements lowers its stress by 6.8 % at 41 % strain (43.57 -> 40.61 MPa; the cylinder's O-grid
// changes by 1.2 %, 40.21 -> 39.74), because the stuck corner nodes of the coarse square carry a
// too-stiff barrel. On the paper's meshes the prism is 8.3 % above the cylinder at 41 %; on the
// halved meshes the two agree within 3.6 % (5-70 %; cylinder below the prism to 50 %, above
// beyond). Measured with `calib simulate compression_{prism,cylinder} --cords none --refine 1|2`;
// the prism refined 3x (24 057 hexes, 592 s) moves a further 2.0 % at 41 % (40.61 -> 39.78 MPa;
// successive changes shrink by 2.4-4x, i.e. converging), and is within 2.4 % of the halved
// cylinder over 10-70 %.
// With frictionless walls (homogeneous compression) the coarse meshes agree within 0.7 %.
// Both halved runs together take ~2-4 minutes: [validation].
TEST_CASE("prism and cylinder agree within 5 % up to 70 % strain (Fig. 8), halved meshes",
          "[validation][findings]") {
  const Result& prism = run("prism fast no cords refined",
                            without_cords(Setup::fast(Test::compression_prism)).refined(2));
  const Result& cyl =
      run("cylinder fast refined", Setup::fast(Test::compression_cylinder).refined(2));
  double worst = 0, at = 0;
  const auto& x = cyl.curve.column("strain").values;
  const auto& y = cyl.curve.column("stress").values;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < 0.05 || x[i] > 0.70)
      continue;  // below 5 % both stresses are ~0 (relative error meaningless)
    const double p = prism.curve.interpolate("strain", "stress", x[i]);
    const double rel = std::abs(p - y[i]) / y[i];
    if (rel > worst) worst = rel, at = x[i];
  }
  std::printf(
      "prism vs cylinder (rubber only, halved meshes: %zu / %zu hexes), 5..70 %%: max relative "
      "difference %.2f %% "
      "at strain %.3f; at 70 %%: %.2f vs %.2f MPa\n",
      prism.stats.hexes, cyl.stats.hexes, 100 * worst, at,
      prism.curve.interpolate("strain", "stress", 0.70),
      cyl.curve.interpolate("strain", "stress", 0.70));
  CHECK(prism.curve.column("strain").values.back() > 0.70);
  CHECK(cyl.curve.column("strain").values.back() > 0.70);
  CHECK(worst < 0.05);
}

// KNOWN FAILURE (measured, and what the physics of this model predicts): at 7 m/s the load lies
// 0.2-2 % BELOW the static one (platen / support at 4, 8, 10 mm: static (2 m/s ramp) 7.05 /
// 26.88 / 53.82 kN, 0.5 m/s 7.05 / 26.84 / 53.78; 7 m/s platen 6.99 / 26.80 / 53.72, support
// 6.98 / 26.79 / 53.71; 50 m/s platen 4.14 / 25.72 / 54.16, support 7.92 / 28.48 / 54.24, the
// 50 m/s curves carrying the compression wave: +21 % early, then both sides of static).
// Why (measured with a scratch driver on specimens::build):
// - Inertia is the only rate effect of this rate-independent model, and it is small: the
//   platen driven at 7 m/s with a smooth start (Setup::fast, speed 7) is +0.06 to +0.10 % above
//   the 0.5 m/s curve at 4-7 mm, as Samanta's inertia terms of a compressed disc predict
//   (rho a^2 (eps'' / 8 + 3 eps'^2 / 16) ~ 5-12 N here).
// - The deficit is the impact's start. A sudden start slips the faces on the platens: mean
//   lateral slip of the original top / bottom face 0.069 / 0.042 mm and 15 / 5 mJ of friction
//   work, all within the first 1.5 mm, then they stick. The static compression never slips them
//   (0 mm and 0 J until the side faces roll onto the platens at ~8 mm). The slipped specimen is
//   less constrained, so softer: -70 to -150 N at equal displacement from 3 to 12 mm (-40 % at
//   1 mm, -12 % at 2, -3 % at 4, then -0.1 to -0.7 %).
// - The same happens with the platen at a constant 7 m/s started suddenly, or with a 1e9 g
//   hammer. A 0.05 ms ramp, or frictionless walls, oscillate about the static curve without this
//   mean deficit. With no slip (mu 1) the deficit is smaller: -0.55 % at 1-3 mm against -1.84 %.
// - Frictionless walls (mu 0) are 13-40 % ABOVE static at 7.5-10.5 mm, at 7 m/s whether started
//   smoothly or by the hammer. There the 0.5 m/s curve flattens (15.0 -> 21.0 kN from 7 to 9 mm):
//   homogeneous compression of the block loses stability at ~40 % strain in the slow run, and the
//   fast runs pass through it by inertia. With friction there is no such flattening.
// So this model cannot show Fig. 10's increase at 7 m/s: its inertia (+0.1 %) is smaller than
// the start's slip (-0.2 to -2 %). The paper attributes the increase to inertia without numbers.
// Both tests stay at the paper's claim and are EXPECTED TO FAIL ([!shouldfail],
// tests/README.md): this one over the whole 14 mm (minutes, [validation]); the next one at 4 mm
// only (the default suite's form, the impacts stopped at 4.5 mm).
TEST_CASE("expected to fail: impact loads exceed the static load at equal displacement (Fig. 10)",
          "[validation][findings][!shouldfail]") {
  const Result& stat = run("prism fast", Setup::fast(Test::compression_prism));
  const Result& hammer = run("drop_hammer", Setup::paper(Test::drop_hammer));
  const Result& gun = run("gas_gun", Setup::paper(Test::gas_gun));
  for (double d : {4.0, 8.0, 10.0}) {
    const double fs = stat.curve.interpolate("displacement", "force", d) / 1e3;
    const double fh = hammer.curve.interpolate("displacement", "load", d);
    const double fg = gun.curve.interpolate("displacement", "load", d);
    std::printf("load at %4.1f mm: static %.2f kN, 7 m/s %.2f kN, 50 m/s %.2f kN\n", d, fs, fh, fg);
    CHECK(fh > fs);
    CHECK(fg > fh);
  }
  std::printf(
      "impacts: hammer reached %.2f mm (peak %.1f kN), gas gun %.2f mm (peak %.1f kN); energy "
      "errors %.2e, %.2e\n",
      hammer.curve.column("displacement").values.back(), peak(hammer.curve, "load"),
      gun.curve.column("displacement").values.back(), peak(gun.curve, "load"),
      hammer.stats.energy_error, gun.stats.energy_error);
  CHECK(hammer.curve.column("displacement").values.back() > 10.0);
}

// EXPECTED TO FAIL ([!shouldfail], tests/README.md): Fig. 10 at 4 mm, the displacement where
// the start's slip deficit is largest (above). Measures the platen load of the 7 m/s drop
// hammer and the 50 m/s gas gun against the quasi-static prism (Setup::fast, 2 m/s ramp) at
// 4 mm, the claim being static < 7 m/s < 50 m/s. Measured: static 7.046 kN, 7 m/s 6.929 kN
// (-1.67 %), 50 m/s 3.541 kN (-49.75 %, the compression wave's start); 5 s in Release. Why: see
// the test above (the figures there are the 14 mm runs', whose output bins are 3x wider).
TEST_CASE(
    "expected to fail: at 4 mm the 7 m/s and 50 m/s impact loads exceed the static load (Fig. 10)",
    "[findings][!shouldfail]") {
  Setup st = Setup::fast(Test::compression_prism);
  st.max_strain = 4.5 / st.lz;  // 25 % of the 18 mm prism
  Setup hs = Setup::paper(Test::drop_hammer), gs = Setup::paper(Test::gas_gun);
  hs.max_displacement = gs.max_displacement = 4.5;
  const Result& stat = run("prism fast to 4.5 mm", st);
  const Result& hammer = run("drop_hammer to 4.5 mm", hs);
  const Result& gun = run("gas_gun to 4.5 mm", gs);
  const double fs = stat.curve.interpolate("displacement", "force", 4.0) / 1e3;
  const double fh = hammer.curve.interpolate("displacement", "load", 4.0);
  const double fg = gun.curve.interpolate("displacement", "load", 4.0);
  std::printf(
      "load at 4.0 mm: static %.3f kN, 7 m/s %.3f kN (%+.2f %%), 50 m/s %.3f kN (%+.2f %%)\n", fs,
      fh, 100 * (fh / fs - 1), fg, 100 * (fg / fs - 1));
  CHECK(fh > fs);
  CHECK(fg > fh);
}

TEST_CASE("explicit at the paper's 0.5 m/s and the fast ramp agree within 2 % of peak",
          "[validation]") {
  for (Test t : {Test::tension_x, Test::tension_y, Test::compression_prism}) {
    const Result& fast = run(std::string(to_string(t)) + " fast", Setup::fast(t));
    const Result& paper = run(std::string(to_string(t)) + " 0.5 m/s", Setup::paper(t));
    const double xmax = Setup::paper(t).max_strain * 0.97;
    const double d = max_difference(fast.curve, paper.curve, "strain", "stress", xmax) /
                     peak(paper.curve, "stress");
    std::printf("%s: fast (%.1f m/s, %.2f s) vs 0.5 m/s (%.2f s): max difference %.2f %% of peak\n",
                to_string(t), Setup::fast(t).speed, fast.stats.wall_seconds,
                paper.stats.wall_seconds, 100 * d);
    CHECK(d < 0.02);
  }
}

TEST_CASE("halving the element size changes tension_y and the prism by < 2 %", "[validation]") {
  for (Test t : {Test::tension_y, Test::compression_prism}) {
    const Result& coarse = run(std::string(to_string(t)) + " fast", Setup::fast(t));
    const Result& fine =
        run(std::string(to_string(t)) + " fast refined", Setup::fast(t).refined(2));
    const double xmax = Setup::fast(t).max_strain * 0.97;
    const double d = max_difference(fine.curve, coarse.curve, "strain", "stress", xmax) /
                     peak(fine.curve, "stress");
    // Pointwise too, where the stress is not small: the relative change.
    double rel = 0;
    const auto& x = coarse.curve.column("strain").values;
    const auto& y = coarse.curve.column("stress").values;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] > 0.1 && x[i] <= xmax)
        rel = std::max(rel, std::abs(fine.curve.interpolate("strain", "stress", x[i]) / y[i] - 1));
    std::printf(
        "%s: halved elements (%zu hexes, %.1f s): max change %.2f %% of peak, %.2f %% pointwise "
        "above 10 %% strain\n",
        to_string(t), fine.stats.hexes, fine.stats.wall_seconds, 100 * d, 100 * rel);
    CHECK(d < 0.02);
  }
}

// Regression (energy event of the cord-reinforced prism at 60-65 % strain): the shared-node
// cords are cut at the prism's four lateral faces, where their tension must vanish; a segment
// ending there that carried its full E A eps (~400 N) as a point load on one free-face node
// would wrinkle the face between the cord layers until the folds snap (KE/IE excess 3 % at 64 %,
// the halved mesh aborting on the energy balance at 61 %). Such segments keep their mass only.
TEST_CASE("prism: cut cord ends carry no force, keep their mass, no energy event to 75 %",
          "[specimens][findings][long]") {
  const auto m = table1_material();
  const Setup s = Setup::fast(Test::compression_prism);
  const Built b = build(m, s);
  REQUIRE(b.cords != nullptr);
  const auto& X = b.model.nodes().X;
  auto lateral = [&](calib::fe::Index q) {
    return X[0][q] < 1e-9 || X[1][q] < 1e-9 || X[0][q] > s.lx - 1e-9 || X[1][q] > s.ly - 1e-9;
  };
  for (std::size_t e = 0; e < b.cords->size(); ++e) {
    CHECK_FALSE(lateral(b.cords->node1(e)));
    CHECK_FALSE(lateral(b.cords->node2(e)));
  }
  // All the cord mass is there: rubber + every cable = rho0 V_rubber (3.5).
  double mass = 0;
  for (double mi : b.model.nodes().m) mass += mi;
  if (mass == 0) {  // masses are lumped by initialize(); sum the sets instead
    for (const auto& set : b.model.sets())
      if (const auto* c = dynamic_cast<const calib::fe::CableSet*>(set.get()))
        mass += c->total_mass();
    mass += b.reduced_density * b.rubber_volume;
  }
  CHECK(mass == Approx(m.rho0 * b.rubber_volume).epsilon(1e-9));
  CHECK(b.reduced_density / m.rho0 == Approx(0.737).margin(0.002));

  const Result& r = run("prism fast", s);
  std::printf(
      "prism with cords to 75 %%: KE/IE excess max %.3g (raw %.3g), energy error %.2e, %zu "
      "load-carrying cables\n",
      r.stats.kinetic_internal_max, r.stats.kinetic_internal_raw_max, r.stats.energy_error,
      r.stats.cables);
  CHECK(r.curve.column("strain").values.back() > 0.74);
  CHECK(r.stats.kinetic_internal_max < 0.01);
}

// History: before the cut-end fix the halved mesh aborted on the energy balance at 5.87 ms (61 %,
// 24.7 %, 85 J kinetic); with only the segment ending on a face force-free it stopped at 6.47 ms
// (~70 %) on a non-positive Gauss-point Jacobian in element 3333, next to node (3, 5, 11), where
// the first load-carrying segment of a cut cord is anchored: halving the mesh halved the force-free
// length (7.79 -> 3.89 mm), so the cords pulled on nodes closer to the free face. Embedded cords
// (<= 2.5 mm force-free) inverted element 4028 at 6.16 ms, [KM07] Eq. 6's refinement of
// shared-node cords (2x the layers, half the spacing, a quarter of the area) element 4013 at
// 6.11 ms. Since Setup::cord_cut_length (the force-free length fixed at the paper mesh's 7.79 mm,
// about the cords' shear-lag length) the halved prism runs to 75 %.
TEST_CASE("prism with cords, halved mesh: runs to 75 % without an energy event",
          "[validation][findings]") {
  const Result& r = run("prism fast refined", Setup::fast(Test::compression_prism).refined(2));
  std::printf("refined prism with cords: KE/IE excess max %.3g, energy error %.2e\n",
              r.stats.kinetic_internal_max, r.stats.energy_error);
  CHECK(r.curve.column("strain").values.back() > 0.74);
  CHECK(r.stats.kinetic_internal_max < 0.01);
}

// SimulateOptions::threads: one run's hex batches on two threads give the one-thread curve to
// the last bit (forces are gathered per node in a fixed order, hex8.cpp gather_forces), and the
// caller's OpenMP team size is restored. The compression run also checks the support column:
// quasi-statically the support carries the platen's force (to the inertia of a 2 m/s ramp).
TEST_CASE("one run on two threads: the same curve, support force = platen force quasi-statically",
          "[specimens][long]") {
#ifdef _OPENMP
  const int before = omp_get_max_threads();
#endif
  for (Test t : {Test::tension_y, Test::compression_prism}) {
    Setup s = Setup::fast(t);
    s.max_strain = 0.15, s.output_points = 16;
    const Result one = simulate(table1_material(), s);
    SimulateOptions two_threads;
    two_threads.threads = 2;
    const Result two = simulate(table1_material(), s, two_threads);
    REQUIRE(one.curve.columns.size() == two.curve.columns.size());
    for (std::size_t c = 0; c < one.curve.columns.size(); ++c)
      CHECK(one.curve.columns[c].values == two.curve.columns[c].values);
    CHECK(one.stats.steps == two.stats.steps);
    if (t == Test::compression_prism) {
      const auto& F = one.curve.column("force").values;
      const auto& S = one.curve.column("support_force").values;
      REQUIRE(F.size() == S.size());
      double worst = 0;
      for (std::size_t i = F.size() / 2; i < F.size(); ++i)
        worst = std::max(worst, std::abs(S[i] - F[i]) / F[i]);
      std::printf(
          "prism to 15 %%: support vs platen force, 7.5-15 %%: max relative difference %.2e\n",
          worst);
      CHECK(worst < 0.01);
    }
  }
#ifdef _OPENMP
  CHECK(omp_get_max_threads() == before);
#endif
  SimulateOptions bad;
  bad.threads = -1;
  CHECK_THROWS_AS(simulate(table1_material(), Setup::fast(Test::tension_y), bad),
                  std::invalid_argument);
}
