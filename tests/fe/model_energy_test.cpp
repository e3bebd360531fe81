// Energy balance of a free vibration (docs/theory.md 6.5): a cantilever block released with a
// bending velocity field. Checked two ways: the model's own bookkeeping (balance error), and
// independently kinetic energy + stored energy from the law's energy() (models/) against the
// initial kinetic energy, with bulk viscosity off (then nothing may dissipate).
#include "calib/fe/model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace calib::fe;

namespace {

struct VibrationResult {
  double max_balance = 0, max_independent = 0, min_kinetic_fraction = 1, e0 = 0, final_int = 0,
         bv_work = 0;
};

VibrationResult vibrate(const RubberLaw& law, BulkViscosity bv, double damping = 0.0) {
  ModelOptions opt;
  opt.mass_damping = damping;
  Model model(opt);
  auto blk = add_block(model.nodes(), {.nx = 8, .ny = 2, .nz = 2, .lx = 8, .ly = 2, .lz = 2});
  distort(model.nodes(), blk.interior_nodes(), 0.1, 5);
  HexSet& set = model.add_hexes("rubber", blk.hexes, law, 1.02e-3, bv);
  model.bc().fix(blk.face(Face::xmin), kDofAll);
  for (Index n : blk.all_nodes()) {
    const double s = model.nodes().X[0][n] / 8.0;
    model.nodes().v[2][n] = 5.0 * s * s;  // ~first bending mode shape, tip 5 mm/ms
    model.nodes().v[1][n] = 1.0 * s;
  }
  VibrationResult r;
  // First bending period ~1.2 ms: run about 2.5 periods.
  model.run(3.0, Output::every_steps(10), [&](Model& m) {
    const auto& e = m.energies();
    if (m.steps() == 0) {
      r.e0 = e.initial;
      return;
    }
    r.max_balance = std::max(r.max_balance, std::abs(e.balance_error()) / e.initial);
    // Independent: kinetic (mean of the half-step velocities) + law energy at x^n.
    Nodes at_n = m.nodes();
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < at_n.size(); ++i)
        at_n.x[d][i] = m.position_at_output(static_cast<Index>(i), d);
    const double W = set.strain_energy(at_n);
    if (bv.q1 == 0 && bv.q2 == 0 && damping == 0)
      r.max_independent =
          std::max(r.max_independent, std::abs(e.kinetic + W - e.initial) / e.initial);
    r.min_kinetic_fraction = std::min(r.min_kinetic_fraction, e.kinetic / e.initial);
    r.final_int = e.internal;
  });
  r.bv_work = set.bulk_viscosity_work();
  return r;
}

}  // namespace

TEST_CASE("free vibration conserves energy within 1 %", "[model][energy]") {
  const RubberLaw laws[] = {calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495},
                            calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495)};
  for (const RubberLaw& law : laws) {
    const VibrationResult off = vibrate(law, {0, 0});
    std::printf(
        "free vibration law %zu, no bulk viscosity: E0 %.4e mJ, max balance error %.2e, "
        "max |E_kin + W_law - E0| / E0 %.2e, min E_kin/E0 %.3f\n",
        law.index(), off.e0, off.max_balance, off.max_independent, off.min_kinetic_fraction);
    CHECK(off.min_kinetic_fraction < 0.2);  // the energy really went into strain and back
    CHECK(off.max_balance < 0.01);
    CHECK(off.max_independent < 0.01);
    const VibrationResult on = vibrate(law, {});
    std::printf(
        "free vibration law %zu, bulk viscosity on: max balance error %.2e, bulk-viscosity work "
        "%.3e mJ\n",
        law.index(), on.max_balance, on.bv_work);
    CHECK(on.max_balance < 0.01);
    CHECK(on.bv_work > 0.0);
  }
}

TEST_CASE("mass damping dissipates and its work closes the balance", "[model][energy]") {
  const VibrationResult r =
      vibrate(calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495}, {0, 0}, 0.5);
  std::printf("damped vibration: max balance error %.2e\n", r.max_balance);
  CHECK(r.max_balance < 0.01);
}
