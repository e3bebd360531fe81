// The Prony series in the explicit engine (calib/fe/hex8_kernel.hpp stress_pieces_viscous;
// docs/theory.md 1.9) against the material point and the energy balance:
//   * a hex block under homogeneous uniaxial loading equals the compressible material point
//     (models/viscoelastic_point.hpp) driven by the block's own stretch history;
//   * the drop hammer's energy balance closes with the viscous work counted: the rubber's nodal
//     force work = the law's stored energy (Eigen path, independent of the kernel) + the Prony
//     overstress work summed at the Gauss points + the bulk-viscosity work;
//   * g_i = 0 gives the elastic curve bit for bit;
//   * the clock of a quasi-static test: a slow laboratory speed gives the long-term curve, a fast
//     one a stiffer curve.
#include "models/prony.hpp"
#include "models/viscoelastic_point.hpp"
#include "specimens/homogeneous_block.hpp"
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace calib;
using namespace calib::specimens;

namespace {

models::MaterialSet split_rubber(double g1, double tau1, double g2, double tau2) {
  models::MaterialSet m = table1_material();
  m.form = models::RubberForm::split;
  m.prony_terms = 2;
  m.prony_g1 = g1, m.prony_tau1_ms = tau1;
  m.prony_g2 = g2, m.prony_tau2_ms = tau2;
  return m;
}

}  // namespace

TEST_CASE("Prony hex block under homogeneous tension equals the material point",
          "[specimens][prony]") {
  // Run time of the block: 100 shear-wave transits of 1 mm, 1.04 ms; the taus sit inside it so
  // the curve is far from both the instantaneous and the long-term one.
  const auto m = split_rubber(0.3, 0.1, 0.2, 1.0);
  for (double stretch_end : {1.8, 0.6}) {
    BlockSetup s{.mode = models::Mode::uniaxial, .stretch_end = stretch_end, .cells = 2};
    s.output_points = 400;
    const auto r = simulate_homogeneous_block(m, s);
    const auto law = models::MooneyRivlinSplit<double>::from_material(m);
    // The block's (time, stretch) in time order drives the point.
    std::vector<std::size_t> idx(r.time.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return r.time[a] < r.time[b]; });
    std::vector<double> t, l, P;
    for (auto i : idx) t.push_back(r.time[i]), l.push_back(r.stretch[i]), P.push_back(r.stress[i]);
    const auto pt = models::viscoelastic_compressible(models::Mode::uniaxial, law,
                                                      models::prony_series(m), t, l, 8);
    const auto elastic =
        models::homogeneous_compressible(models::Mode::uniaxial, law, stretch_end).P;
    double worst = 0.0;
    for (std::size_t k = t.size() / 5; k < t.size(); ++k)
      worst = std::max(worst, std::abs(P[k] - pt.P[k]) / std::abs(pt.P[k]));
    INFO("stretch_end " << stretch_end << " worst relative difference " << worst);
    // 0.1 %: the block's inertia error after the ramp is ~1e-4 of the stress at 100 transits
    // (homogeneous_block.hpp) and the history is sampled at the 400 output points (the point
    // interpolates the stretch linearly between them, 8 substeps); measured 5.7e-5 (tension)
    // and 4.6e-5 (compression). A 1 % error in one update coefficient gives 3e-3.
    CHECK(worst < 1e-3);
    // The rate effect is there: the end stress differs from the elastic law's by > 10 %.
    CHECK(std::abs(P.back() - elastic) > 0.1 * std::abs(elastic));
  }
}

TEST_CASE("Prony drop hammer energy balance closes with the viscous work counted",
          "[specimens][prony]") {
  const auto m = split_rubber(0.3, 0.5, 0.2, 5.0);
  Setup s = Setup::paper(Test::drop_hammer);
  Built b = build(m, s);
  b.model.initialize();
  const double t_end = 1.5;  // ms: 10 mm of the 12 kg hammer at 7 m/s
  b.model.run(t_end);
  const auto& E = b.model.energies();
  const auto& nodes = b.model.nodes();
  const double work = E.internal_per_set.at(0);  // the rubber set first (specimen_build.cpp)
  // The long-term law's stored energy, by the Eigen path of models/ on the same mesh.
  const fe::HexSet relaxed("relaxed", nodes, b.rubber->connectivity(),
                           models::rubber_law(models::long_term_material(m)), 1.0);
  const double stored = relaxed.strain_energy(nodes);
  const double visc = b.rubber->viscous_work();
  const double bv = b.rubber->bulk_viscosity_work();
  INFO("work " << work << " long-term stored " << stored << " viscous " << visc
               << " bulk viscosity " << bv << " balance error " << E.relative_error());
  CHECK(E.relative_error() < 0.01);
  // 1 %: both sides are trapezoidal sums over the same steps, the difference is O(dt^2).
  CHECK(std::abs(work - (stored + visc + bv)) < 0.01 * work);
  CHECK(visc > 0.05 * work);  // the viscous work is not negligible: the check can fail
}

TEST_CASE("Prony terms with g = 0 give the elastic curve bit for bit", "[specimens][prony]") {
  models::MaterialSet elastic = table1_material();
  elastic.form = models::RubberForm::split;
  auto visco = split_rubber(0.0, 0.5, 0.0, 5.0);
  for (Test test : {Test::tension_y, Test::drop_hammer}) {
    Setup s = Setup::fast(test);
    if (test == Test::tension_y) s.max_strain = 0.3;
    if (is_impact(test)) s.max_displacement = 4.0;
    const auto a = simulate(elastic, s).curve;
    const auto c = simulate(visco, s).curve;
    REQUIRE(a.columns.size() == c.columns.size());
    for (std::size_t i = 0; i < a.columns.size(); ++i)
      CHECK(a.columns[i].values == c.columns[i].values);
  }
}

TEST_CASE("Prony clock of a quasi-static test follows the laboratory speed", "[specimens][prony]") {
  // tau 1 s and 100 s: a test at 0.05 mm/ms (0.07 % strain per ms) runs 10 ms of laboratory time
  // per 0.7 % strain.
  const auto m = split_rubber(0.3, 1000.0, 0.2, 1e5);
  Setup s = Setup::fast(Test::tension_y);
  s.cords = CordPlacement::none;
  s.max_strain = 0.5;
  auto at = [&](double test_speed) {
    Setup x = s;
    x.test_speed = test_speed;
    return simulate(m, x).curve.interpolate("strain", "stress", 0.45);
  };
  const double slow = at(1e-9);     // far slower than every tau: long-term
  const double lab = at(1e-3);      // 1 mm/s: 56 s of loading
  const double fast = at(s.speed);  // the run's own speed: 11 ms, the glassy side
  const double long_term =
      simulate(models::long_term_material(m), s).curve.interpolate("strain", "stress", 0.45);
  const double instantaneous = [&] {
    auto e = m;
    e.prony_terms = 0;
    return simulate(e, s).curve.interpolate("strain", "stress", 0.45);
  }();
  INFO("slow " << slow << " lab " << lab << " fast " << fast << " long-term " << long_term
               << " instantaneous " << instantaneous);
  // 1.5 %: the fast set-up's curve carries a dynamic ripple of about 1 % (KE / IE 0.4-0.6 %), and
  // the two runs take different steps (the history's run steps on the instantaneous moduli):
  // measured 3.406 vs 3.396 MPa here, and -0.5 % .. +1.2 % between 5 % and 45 % strain. The
  // effects checked are 30-100 times larger (slow vs instantaneous: a factor 2).
  CHECK(slow == Approx(long_term).epsilon(0.015));
  CHECK(fast == Approx(instantaneous).epsilon(0.015));
  CHECK(instantaneous > 1.5 * long_term);
  CHECK(lab > slow * 1.05);
  CHECK(lab < fast * 0.95);
}

TEST_CASE("Prony frictionless prism is judged against the viscoelastic homogeneous path",
          "[specimens][prony]") {
  // Rubber only, frictionless walls: the fundamental state is homogeneous compression of the
  // viscoelastic point. tau 1 s at a laboratory speed of 1 mm/s (loading 10 s): the curve lies
  // between the long-term and the instantaneous ones, 10-40 % off both.
  const auto m = split_rubber(0.3, 1000.0, 0.2, 1e4);
  Setup s = Setup::fast(Test::compression_prism);
  s.cords = CordPlacement::none;
  s.friction = 0.0;
  s.max_strain = 0.4;
  s.test_speed = 1e-3;
  const auto r = simulate(m, s);
  INFO(r.stats.verdict.detail);
  CHECK(r.stats.verdict.quasi_static);
  // The same curve judged against the elastic closed form leaves it: the judgement uses the clock.
  QuasiStaticVerdict elastic;
  auto e = m;
  e.prony_terms = 0;
  judge_homogeneous_path(e, s.max_strain, r.curve.column("strain").values,
                         r.curve.column("stress").values, elastic);
  CHECK(!elastic.quasi_static);
  CHECK(elastic.reason == QuasiStaticLoss::left_homogeneous_path);
}
