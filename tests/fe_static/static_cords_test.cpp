// A cord-reinforced block in uniaxial tension on the static path: straight cords along the
// load axis keep the deformation homogeneous (they pull only along x; interior cord nodes are
// in equilibrium by symmetry), so the end reaction must be the rubber's closed form plus
// n_cords E A (lambda - 1) exactly; in compression the tension-only cords go slack and add
// nothing. Both cord placements: shared nodes (CableSet on mesh node lines) and embedded
// (EmbeddedCords, dependent nodes eliminated).
#include "static_test_util.hpp"

#include "calib/fe/cable.hpp"
#include "calib/fe/embedded.hpp"

#include <catch2/catch.hpp>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {

constexpr double kE = 250.0, kA = 0.05;  // MPa, mm^2

struct CordResult {
  double max_err = 0.0;
  double cord_share = 0.0;  // cord force / total at the end
  int ncords = 0;
  StaticStats stats;
};

CordResult run(bool embedded, double lam_end) {
  Model model;
  const BlockSpec spec{.nx = 4, .ny = 2, .nz = 2, .lx = 4.0, .ly = 2.0, .lz = 2.0};
  auto b = make_uniaxial(model, spec, [v = (lam_end - 1.0) * spec.lx](double) { return v; });
  auto cables =
      std::make_unique<CableSet>("cords", calib::models::CableLaw<double>{kE, kA}, 1.1e-3);
  CordResult r;
  if (!embedded) {
    // One cord along every x node line of the mid layer k = 1 (j = 0..ny): shared nodes.
    for (int j = 0; j <= spec.ny; ++j, ++r.ncords)
      for (int i = 0; i < spec.nx; ++i)
        cables->add(model.nodes(), b.blk.node(i, j, 1), b.blk.node(i + 1, j, 1));
    model.add_set(std::move(cables));
  } else {
    // Cords at y = 0.5, 1.5 and z = 0.7, 1.3 (inside elements), 3 segments each: embedded.
    StraightCordLayout lay{.lo = {0, 0, 0},
                           .hi = {spec.lx, spec.ly, spec.lz},
                           .angle = 0.0,
                           .spacing = 1.0,
                           .phase = 0.5,
                           .z = {0.7, 1.3},
                           .node_spacing = 1.4};
    auto cords = make_straight_cords(model.nodes(), *cables, lay);
    r.ncords = static_cast<int>(cords.cord_count);
    std::vector<Index> conn;
    for (const Hex& h : b.blk.hexes) conn.insert(conn.end(), h.begin(), h.end());
    auto tie = std::make_unique<EmbeddedCords>(model.nodes(), conn, cords.nodes);
    tie->couple(*cables);
    model.add_set(std::move(cables));
    model.add_constraint(std::move(tie));
  }
  StaticOptions opt;
  opt.t_end = 1.0;
  opt.output_dt = 0.25;
  const Index probe = b.blk.node(spec.nx, spec.ny, spec.nz);
  r.stats = solve_static_path(model, opt, [&](Model& m, const StaticState& s) {
    if (s.time() == 0.0) return;
    const double lam = m.nodes().x[0][probe] / b.L;
    const double F = s.reaction(b.end)[0];
    const double Fr = closed_form_P(lam) * b.W * b.H;
    const double Fc = r.ncords * kE * kA * std::max(lam - 1.0, 0.0);
    r.max_err = std::max(r.max_err, std::abs(F - Fr - Fc) / std::abs(Fr + Fc));
    r.cord_share = Fc / (Fr + Fc);
    if (verbose()) std::printf("lam %.3f F %.9f rubber %.9f cords %.9f\n", lam, F, Fr, Fc);
  });
  return r;
}

}  // namespace

TEST_CASE("cords' E A strain shows in the reaction of a reinforced block", "[fe_static][cords]") {
  for (bool embedded : {false, true}) {
    const CordResult t = run(embedded, 1.5);
    std::printf(
        "[cords %s] tension to 1.5: %d cords carry %.1f %% of the load; max rel err vs rubber + n "
        "E A eps: %.2e "
        "(%d steps, %d Newton, ldlt %d)\n",
        embedded ? "embedded" : "shared", t.ncords, 100 * t.cord_share, t.max_err, t.stats.steps,
        t.stats.newton_iterations, t.stats.used_ldlt_fallback);
    CHECK(t.ncords >= 3);
    CHECK(t.cord_share > 0.05);  // the cords must matter for the check to mean anything
    CHECK(t.max_err < 1e-6);
    const CordResult c = run(embedded, 0.7);
    std::printf(
        "[cords %s] compression to 0.7: slack cords, max rel err vs rubber alone: %.2e (ldlt %d)\n",
        embedded ? "embedded" : "shared", c.max_err, c.stats.used_ldlt_fallback);
    CHECK(c.max_err < 1e-6);
  }
}
