// The Done-when cross-check on the specimens' own meshes (specimens/specimen.hpp), rubber only,
// split Mooney-Rivlin (A1 = C10 = 0.5, A2 = C01 = 4.2, nu = 0.495), vs ccx C3D8I on the same
// mesh and boundary conditions. The full-length runs are [validation]: ccx needs tens of seconds
// to minutes per curve on 2 cores (measured numbers in the printed lines), beyond the default
// suite's budget; the prism's expected failures also have [long] forms stopped at 30 % strain.
//   tension_y: 20 x 75 x 10 mm, 9 x 33 x 6 hexes, both grip faces moved +-U/2 in y with x, z
//     held (specimen.cpp, [KM07] §4), to 110 % nominal strain. The calib curve is
//     specimens::simulate() itself (Setup::fast, 10 m/s): the virtual test as the fit runs it.
//   compression_prism, frictional: the specimen's rigid walls with friction 0.778 as two rigid
//     platens in frictional penalty contact with the prism in ccx (calculix.hpp Platen,
//     Contact), against specimens::simulate() itself, over the strain range ccx converges; on
//     the paper mesh and on halved elements (the Done-when case, ccx on the quarter by symmetry).
//   compression_prism: 22.16 x 22.16 x 18 mm, 9 x 9 x 11 hexes. The specimen's rigid walls with
//     friction 0.778 become bonded (no-slip) faces with prescribed z displacement in ccx
//     (no contact pair needed), and calib is run on the same mesh with the same no-slip
//     conditions (harness run_explicit), so both solve the same problem.
#include "calculix_harness.hpp"

#include "specimens/specimen.hpp"

using namespace calib;
using namespace calib::test::ccx;
namespace sp = calib::specimens;

namespace {

models::MaterialSet rubber_only() {
  models::MaterialSet m;
  m.form = models::RubberForm::split;
  return m;
}

}  // namespace

TEST_CASE(
    "tension_y rubber only: specimens::simulate vs ccx C3D8I within 2 % of peak stress to 110 %",
    "[calculix][specimens][validation]") {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  sp::Setup setup = sp::Setup::fast(sp::Test::tension_y);
  setup.cords = sp::CordPlacement::none;
  setup.max_strain = 1.10;
  const models::MaterialSet mat = rubber_only();
  const sp::Built b = sp::build(mat, setup);
  REQUIRE(b.load_dof == 1);

  // ccx: same nodes and hexes; each grip face moves U/2 = 0.55 * 75 mm, lateral DOFs held.
  Problem p;
  p.nodes = b.model.nodes();
  p.hexes = b.rubber->connectivity();
  p.law = models::MooneyRivlinSplit<double>::from_nu(mat.A1, mat.A2, mat.nu);
  const double half = 0.5 * setup.max_strain * b.gauge_length;
  cx::Deck deck = to_deck(p, cx::Element::C3D8I, 0.05);  // generic parts; sets and BCs below
  deck.node_sets = {{"LOAD", b.load_nodes}, {"SUPPORT", b.support_nodes}};
  deck.fixed = {{"LOAD", 1, 1}, {"LOAD", 3, 3}, {"SUPPORT", 1, 1}, {"SUPPORT", 3, 3}};
  deck.prescribed = {{"LOAD", 2, half}, {"SUPPORT", 2, -half}};
  deck.reaction_output = {"LOAD", "SUPPORT"};
  const cx::RunResult r = cx::run(deck, {.ccx = *exe, .threads = 2});
  Curve ref;  // nominal strain, nominal stress
  for (const auto& s : r.reactions("LOAD")) {
    ref.u.push_back(setup.max_strain * s.time / r.final_time);
    ref.F.push_back(s.value[1] / b.area0);
  }
  // Equilibrium of the ccx solution: both grips carry the same force.
  const auto& sup = r.reactions("SUPPORT");
  CHECK(std::abs(sup.back().value[1] + r.reactions("LOAD").back().value[1]) <
        1e-3 * std::abs(sup.back().value[1]));

  const sp::Result res = sp::simulate(mat, setup);
  Curve cal{res.curve.column("strain").values, res.curve.column("stress").values};
  const Comparison c = compare(ref, cal);
  print_curves("tension_y", ref, cal);
  std::printf(
      "tension_y rubber only: calib vs ccx C3D8I: max |d sigma| = %.3f %% of peak %.4f MPa at "
      "strain %.3f "
      "(%d points); calib %ld steps %.1f s KE/IE %.2e; ccx %.1f s (%zu increments, %zu hexes)\n",
      100 * c.max_diff_of_peak, c.peak, c.at_u, c.points, res.stats.steps, res.stats.wall_seconds,
      res.stats.kinetic_internal_max, r.wall_seconds, r.reactions("LOAD").size(), p.hexes.size());
  CHECK(c.points >= 15);
  CHECK(cal.u.back() >= 0.99 * setup.max_strain);
  CHECK(res.stats.kinetic_internal_max < 0.01);
  CHECK(c.max_diff_of_peak < 0.02);
}

// The prism between bonded platens. ccx's no-slip model stops converging at 30.7 % nominal
// strain on this mesh (C3D8I and C3D8R alike, "increment size smaller than minimum"): the
// free side faces fold onto the platen plane along the bonded edges, which needs side-face
// contact that neither no-slip model has (the specimen's rigid walls catch it, specimen.cpp).
// So the comparison runs to 30 %, not to the 70-75 % of the fit range.
// Reference element: C3D8R (one point + hourglass control). C3D8I is printed, not checked: in
// bonded compression it is not a reliable reference (bonded 10 x 10 x 8 block: 4x4x5 hexes
// 2083 N at 30 %, 8x8x10 hexes 1400 N at 28.5 % on a plateau from 22 %, i.e. it softens
// spuriously under refinement; at 30 % C3D8R 2317 / 2244 / 2192 N and calib 2550 / 2378 /
// 2306 N for 4x4x5 / 8x8x10 / 12x12x15 converge monotonically toward each other).
// EXPECTED TO FAIL ([!shouldfail], tests/README.md): turns red the day calib and C3D8R agree
// on this mesh. Measures the largest stress difference over the ccx increments to 30 % strain,
// of the peak and pointwise (calib / ccx - 1), against 2 %. Measured: 3.71 % of the 22.35 MPa
// peak and +4.05 % pointwise, both at 28.5 % strain (calib above; -0.45 % at 1.5 %, crossing at
// 10.5 %); ccx 39 s, calib 15 s on a loaded 2-core machine, so [long]. Why: not a
// deck error; the bonded edges make the force mesh-sensitive and calib's F-bar hex is the
// stiffer of the two on this coarse mesh (the bonded block above converges toward C3D8R under
// refinement). The Done-when 2 % for the prism needs a finer prism mesh, not a looser tolerance.
TEST_CASE(
    "expected to fail: prism rubber only with bonded platens: calib vs ccx C3D8R within 2 % of "
    "peak stress to 30 %",
    "[calculix][specimens][long][!shouldfail]") {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  sp::Setup setup = sp::Setup::fast(sp::Test::compression_prism);
  setup.cords = sp::CordPlacement::none;
  const models::MaterialSet mat = rubber_only();
  const sp::Built b = sp::build(mat, setup);
  REQUIRE(b.load_dof == 2);
  const double strain = 0.30;

  Problem p;
  p.nodes = b.model.nodes();
  p.hexes = b.rubber->connectivity();
  p.law = models::MooneyRivlinSplit<double>::from_nu(mat.A1, mat.A2, mat.nu);
  p.density = b.rubber->density();
  p.fixed = {{b.support_nodes, fe::kDofAll}};  // bonded to the support
  p.loaded = b.load_nodes;                     // bonded to the platen
  p.dof = 2;
  p.displacement = -strain * b.gauge_length;
  p.loaded_fixed = fe::kDofX | fe::kDofY;
  REQUIRE(b.gauge_length == Approx(18.0));

  // Platen speed 0.5 m/s (the paper's, [KM07] §4), ramp 0.5 ms (~ 5 transits of 18 mm); at
  // 1 m/s KE/IE reached 1.26 %.
  const ExplicitCurve ex = run_explicit(p, 0.5, 0.5);
  // C3D8I (24.5 % of peak below calib, measured) is no reference here (above); C3D8R only.
  for (auto el : {cx::Element::C3D8R}) {
    const bool checked = el == cx::Element::C3D8R;
    const CcxCurve ref = run_ccx(p, *exe, el, 0.05);
    Curve ref_s = ref.curve, cal_s = ex.curve;  // to nominal strain / stress (compression > 0)
    for (auto* c : {&ref_s, &cal_s})
      for (std::size_t i = 0; i < c->u.size(); ++i) c->u[i] /= -b.gauge_length, c->F[i] /= -b.area0;
    const Comparison c = compare(ref_s, cal_s);
    const Relative rel = compare_relative(ref_s, cal_s);
    print_curves("prism", ref_s, cal_s);
    std::printf(
        "prism bonded rubber only: %scalib vs ccx %s: max |d sigma| = %.3f %% of peak %.4f MPa at "
        "strain %.3f "
        "(%d points), pointwise %+.2f %% at strain %.3f; calib %ld steps %.1f s KE/IE %.2e; ccx "
        "%.1f s (%zu hexes)\n",
        checked ? "" : "(info) ", std::string(cx::to_string(el)).c_str(), 100 * c.max_diff_of_peak,
        c.peak, c.at_u, c.points, 100 * rel.max_rel, rel.at_u, ex.steps, ex.wall_seconds,
        ex.max_ke_ratio, ref.wall_seconds, p.hexes.size());
    if (!checked) continue;
    CHECK(c.points >= 15);
    CHECK(ex.max_ke_ratio < 0.01);
    CHECK(c.max_diff_of_peak < 0.02);  // the expected failure (the two above hold, printed)
    CHECK(rel.worst() < 0.02);
  }
}

// The prism with the specimen's own boundary conditions: Coulomb friction mu = 0.778 between the
// prism and two rigid platens in ccx too (calculix.hpp: C3D8 platens moved rigidly, node-to-
// surface penalty contact with every exterior face of the prism as slave, *FRICTION), against
// specimens::simulate() itself (rigid walls, friction 0.778, every solid node a slave).
// Penalty K = 1e5 N/mm^3, stick slope 1e4 N/mm^3: K = 1e6 / 1e5 changes the ccx curve by 0.03 %
// at 45 % strain (it then stops at 45.5 % instead of 61.8 %). The calib curve is quasi-static:
// Setup::paper's 0.5 m/s differs from Setup::fast's 2 m/s by <= 0.3 % to 65 % strain.
// ccx stops converging before the 75 % of the fit range ("increment size smaller than
// minimum" at 61.8 % on the paper mesh, with the side faces rolling onto the platens; C3D8I
// stops at 30.7 % and softens spuriously as in the bonded case, so it is no reference here
// either). The comparison covers the ccx increments it reached, relative to their peak.
// The Done-when comparison runs on Setup::refined(2) (18 x 18 x 22 hexes of 1.23 x 1.23 x 0.82 mm),
// calib on the whole prism, ccx on its quarter x >= lx/2, y >= ly/2 with symmetry planes on the
// cut faces (calculix.hpp SymmetryPlane; the reduction is exact for this symmetric rubber-only
// problem and is checked inside ccx by calculix_block_test's "quarter of a block" case, to
// 0.0000 % of peak). The whole refined prism took ccx ~40 min to 58.5 % and then crawled; the
// quarter takes ~11 min to 59.4 % (one thread). Measured:
//   halved elements: 0.714 % of the 159.8 MPa peak, largest at 36.6 % strain (calib above);
//     115 ccx increments to 59.4 %; calib 309 s (25 250 steps, KE/IE 1.5e-3), ccx 677 s;
//     over 0-30 % alone calib is 3.5 % of that range's 21.6 MPa peak above ccx.
//   paper mesh (9 x 9 x 11): 4.06 % of the 206.9 MPa peak at 61.8 % (ccx above calib; calib
//     4.6 % above ccx at 30 % and 7.0 % at 40 %), the bonded test's F-bar vs C3D8R coarse-mesh
//     gap (calib's fully integrated F-bar hex is the stiffer of the two in the barrel, and both
//     converge toward each other: calculix_block_test's bonded block).
// So on the paper's mesh the two element formulations differ by about 4 % of peak, and by 0.7 %
// once the elements are halved. The other ccx bricks on the paper mesh are further off, not
// closer (one thread each): C3D8I 24.7 % of its peak to 30 % strain and its Newton
// stops at 30.7 % (93 s); C3D8 22.8 % to 30 % (volumetric locking at nu 0.495), stopping at
// 50.8 % (111 s). C3D8R is the ccx element that follows calib's F-bar hex here. The paper-mesh case
// keeps the 2 % and is KNOWN TO FAIL (a statement about the paper mesh's discretisation error, not
// a deck error); the halved case is the Done-when check. Both are [validation]: ~16 min for the
// halved case on one core.
namespace {

struct FrictionalPrism {
  Comparison all, to30;
  Relative pointwise;        // calib / ccx - 1 where ccx's stress is >= kPointwiseFloor of its peak
  double ccx_reached = 0.0;  // nominal strain of ccx's last converged increment
};

// Floor of the pointwise comparison (MPa of ccx's nominal stress): below it the explicit curve
// still carries Setup::fast's start. Measured on the paper mesh to 30 % (ccx increments 0.6 %
// apart): calib / ccx - 1 is
// +23.7, +9.1, +3.0 % at the first three increments (0.23-0.70 MPa, 0.6-1.8 % strain), decaying
// about 3x per increment, then scatters by +-0.3 % about a smooth trend from 0.94 MPa (2.4 %)
// on. 0.9 MPa keeps every increment past the start.
constexpr double kPointwiseFloor = 0.9;

// quarter: ccx solves the quarter x >= lx/2, y >= ly/2 with symmetry planes on the two cut
// faces (calculix.hpp SymmetryPlane) and its platen force is multiplied by 4; calib solves the
// whole mesh. Needs an even number of hexes across (refine even).
// max_strain: the end of both runs (0: the specimen's 75 %, ccx stopping where it stops).
FrictionalPrism frictional_prism(int refine, bool quarter, double max_strain = 0.0) {
  FrictionalPrism out;
  const auto exe = ccx_or_skip();
  if (!exe) return out;
  sp::Setup setup = sp::Setup::fast(sp::Test::compression_prism).refined(refine);
  setup.cords = sp::CordPlacement::none;
  if (max_strain > 0) setup.max_strain = max_strain;
  const models::MaterialSet mat = rubber_only();
  const sp::Built b = sp::build(mat, setup);
  REQUIRE(b.load_dof == 2);
  REQUIRE(setup.friction == 0.778);
  const double d = setup.max_strain * b.gauge_length;
  const double xc = 0.5 * setup.lx, yc = 0.5 * setup.ly;

  cx::Deck deck;
  deck.coordinates = cx::coordinates_of(b.model.nodes());
  deck.hexes = b.rubber->connectivity();
  // Platens 10 mm wider than the prism on every side (the bulge at 60 % is ~5 mm per side); the
  // quarter's platens reach 2 mm past the symmetry planes, so that the slave nodes on the cut
  // faces are inside the master surface, not on its edge.
  const double m = 10.0;
  cx::Platen bottom{.name = "BOTTOM",
                    .z = 0.0,
                    .facing = +1,
                    .x0 = -m,
                    .x1 = setup.lx + m,
                    .y0 = -m,
                    .y1 = setup.ly + m};
  if (quarter) {
    const auto q = submesh(deck.coordinates, deck.hexes,
                           [&](const std::array<double, 3>& c) { return c[0] > xc && c[1] > yc; });
    REQUIRE(4 * q.hexes.size() == deck.hexes.size());  // the mid-planes are element faces
    deck.coordinates = q.coordinates;
    deck.hexes = q.hexes;
    deck.symmetry = {{.axis = 1, .coordinate = xc}, {.axis = 2, .coordinate = yc}};
    bottom.x0 = xc - 2.0, bottom.y0 = yc - 2.0;
    bottom.divisions = 8;
  }
  deck.element = cx::Element::C3D8R;
  deck.law = models::MooneyRivlinSplit<double>::from_nu(mat.A1, mat.A2, mat.nu);
  deck.density = b.rubber->density();
  cx::Platen top = bottom;
  top.name = "TOP", top.z = setup.lz, top.facing = -1, top.displacement = -d;
  deck.platens = {bottom, top};
  deck.contact =
      cx::Contact{.penalty = 1e5, .tension = 1e-2, .friction = setup.friction, .stick_slope = 1e4};
  deck.reaction_output = {"TOP", "BOTTOM"};
  // 0.02 of the step: 1.5 % strain to 75 %; a run stopped at max_strain takes 0.04 (1.2 % to 30 %).
  deck.increments.initial = deck.increments.maximum = max_strain > 0 ? 0.04 : 0.02;
  deck.increments.minimum = 1e-6;
  deck.increments.max_increments = 2000;
  const double timeout = refine > 1 && !quarter ? 7200.0 : 1800.0;
  const cx::RunResult r = cx::run(
      deck, {.ccx = *exe, .threads = 1, .timeout_seconds = timeout, .accept_incomplete = true});
  const double parts = quarter ? 4.0 : 1.0;
  Curve ref;  // nominal strain, nominal stress (compression > 0); u(t) = d t / period
  for (const auto& s : r.reactions("TOP")) {
    ref.u.push_back(setup.max_strain * s.time / deck.increments.period);
    ref.F.push_back(-parts * s.value[2] / b.area0);
  }
  REQUIRE(!ref.u.empty());
  const auto& sup = r.reactions("BOTTOM");
  CHECK(std::abs(sup.back().value[2] + r.reactions("TOP").back().value[2]) <
        1e-3 * std::abs(sup.back().value[2]));

  const sp::Result res = sp::simulate(mat, setup);
  Curve cal{res.curve.column("strain").values, res.curve.column("stress").values};
  out.all = compare(ref, cal);
  out.ccx_reached = ref.u.back();
  Curve to30;  // the same metric over the bonded test's range, for the record
  for (std::size_t i = 0; i < ref.u.size(); ++i)
    if (ref.u[i] <= 0.30 + 1e-9) to30.u.push_back(ref.u[i]), to30.F.push_back(ref.F[i]);
  out.to30 = compare(to30, cal);
  out.pointwise = compare_relative(ref, cal, kPointwiseFloor);
  print_curves("prism friction", ref, cal);
  const Comparison& c = out.all;
  std::printf(
      "prism frictional rubber only (refined %d%s): calib vs ccx C3D8R: max |d sigma| = %.3f %% of "
      "peak %.4f MPa at strain %.3f "
      "(%d points, ccx %s at strain %.3f); to 30 %%: %.3f %% of its peak %.4f MPa at %.3f; calib "
      "%ld steps %.1f s "
      "KE/IE %.2e; ccx %.1f s (%zu increments, %zu hexes)\n",
      refine, quarter ? ", ccx on the quarter by symmetry" : "", 100 * c.max_diff_of_peak, c.peak,
      c.at_u, c.points, r.completed ? "completed" : "stopped", ref.u.back(),
      100 * out.to30.max_diff_of_peak, out.to30.peak, out.to30.at_u, res.stats.steps,
      res.stats.wall_seconds, res.stats.kinetic_internal_max, r.wall_seconds,
      r.reactions("TOP").size(), deck.hexes.size());
  std::printf(
      "prism frictional rubber only (refined %d): pointwise calib / ccx - 1: %+.2f %% at strain "
      "%.3f (%d points "
      "above %.1f MPa)\n",
      refine, 100 * out.pointwise.max_rel, out.pointwise.at_u, out.pointwise.points,
      kPointwiseFloor);
  CHECK(c.points >= 15);
  CHECK(res.stats.kinetic_internal_max < 0.01);
  return out;
}

}  // namespace

// EXPECTED TO FAIL ([!shouldfail], tests/README.md), both paper-mesh tests: they turn red the
// day calib's F-bar hex and C3D8R agree on the paper's 9 x 9 x 11 mesh. Why: the coarse-mesh
// element gap above, a statement about the paper mesh's discretisation error. The full run to
// 61.8 % takes minutes ([validation]): 4.06 % of the 206.9 MPa peak at 61.8 % (ccx above calib).
// The default suite's form stops both runs at 30 % strain (ccx increments 1.2 % apart), where
// calib is above ccx: 3.92 % of the 22.39 MPa peak and +4.21 % pointwise, both at 28.8 %
// (ccx 75 s, calib 5 s on a loaded 2-core machine: [long]); with 0.6 % increments +4.48 % at
// 29.4 %; the pointwise difference passes 2 % between 22.2 % (+1.91 %) and 22.8 % (+2.08 %).
TEST_CASE(
    "expected to fail: prism rubber only with friction 0.778 on the paper mesh: simulate vs ccx "
    "C3D8R within 2 % of peak",
    "[calculix][specimens][validation][!shouldfail]") {
  const FrictionalPrism p = frictional_prism(1, false);
  CHECK(p.ccx_reached >= 0.5);
  CHECK(p.all.max_diff_of_peak < 0.02);
  CHECK(p.pointwise.worst() < 0.02);
}

TEST_CASE(
    "expected to fail: prism rubber only with friction 0.778 on the paper mesh to 30 %: simulate "
    "vs ccx C3D8R within 2 % pointwise",
    "[calculix][specimens][long][!shouldfail]") {
  const FrictionalPrism p = frictional_prism(1, false, 0.30);
  CHECK(p.ccx_reached >= 0.29);
  CHECK(p.all.max_diff_of_peak < 0.02);
  CHECK(p.pointwise.worst() < 0.02);
}

// EXPECTED TO FAIL ([!shouldfail], tests/README.md) since it also compares pointwise (above
// kPointwiseFloor): 0.714 % of the 159.8 MPa peak hides a larger difference early in the curve.
// Measured (the comment above the helper): over 0-30 % calib is 3.5 % of that range's 21.6 MPa
// peak above ccx, so at least 3.5 % pointwise there (the stress there is below that peak),
// against 2 %. ~16 min on one core, no cheaper form that still shows it: [validation].
TEST_CASE(
    "expected to fail: prism rubber only with friction 0.778 on halved elements: simulate vs ccx "
    "C3D8R (quarter) within 2 % of peak and pointwise",
    "[calculix][specimens][validation][!shouldfail]") {
  const FrictionalPrism p = frictional_prism(2, true);
  if (p.all.points == 0) return;  // ccx not installed (skipped, see ccx_or_skip)
  CHECK(p.ccx_reached >= 0.5);
  CHECK(p.all.max_diff_of_peak < 0.02);
  CHECK(p.pointwise.worst() < 0.02);
}
