// calib's explicit engine (F-bar hex, split Mooney-Rivlin, calib/fe/hex8.hpp) against ccx on the
// same small inhomogeneous problems (default suite: a few seconds each):
//   * tension: 10 x 30 x 5 mm block, 4 x 12 x 3 hexes (2.5 x 2.5 x 1.67 mm, the specimens'
//     element size), one end clamped, the other pulled 30 mm (100 % strain) with x, z held
//     (grip ends, like tension_y) -- necking near the grips makes the field inhomogeneous;
//   * compression: 10 x 10 x 8 mm block, both faces bonded (no slip, the ccx model of the prism's
//     walls), pushed 2.4 mm (30 %) -- strongly barrelled, with a stress singularity along the
//     bonded edges, so the force converges slowly with the mesh and the element formulations
//     differ on a coarse mesh by far more than 2 % (measured at 30 %, 4x4x5 / 8x8x10 / 12x12x15
//     hexes: calib 2550 / 2378 / 2306 N, ccx C3D8R 2317 / 2244 / 2192 N; ccx C3D8I 2083 N on
//     4x4x5 but 1400 N on 8x8x10 (spurious plateau from 22 %, and no convergence to 40 %), so
//     C3D8I is no reference in bonded compression; a quadratic ccx C3D20R check, written by hand
//     outside this suite, gives 2466 / 2292 N on 4x4x5 / 8x8x10 quadratic hexes, converging
//     from above toward the linear elements). This test therefore checks what must hold
//     instead: calib and ccx C3D8R converge to the same answer (the gap shrinks at least like h^0.4
//     from h to h/2), and agree pointwise (relative to ccx's force at each increment) within 2 % up
//     to 10 % strain, where the singular edge zone is still small.
// Done-when metric (tension): max |F_calib - F_ccx| over the ccx increments within 2 % of peak.
// ccx element: C3D8I (incompatible modes). ccx 2.20 has no C3D8H, and its fully integrated C3D8
// locks at nu = 0.495 (CalculiX manual, "Eight-node brick element"); its difference is printed
// (measured 7 % stiff on tension_y), as is C3D8R's, not checked: those are properties of ccx.
#include "calculix_harness.hpp"

using namespace calib;
using namespace calib::test::ccx;

namespace {

Problem tension_block() {
  Problem p;
  const auto blk =
      fe::add_block(p.nodes, {.nx = 4, .ny = 12, .nz = 3, .lx = 10, .ly = 30, .lz = 5});
  p.hexes = blk.hexes;
  p.fixed = {{blk.face(fe::Face::ymin), fe::kDofAll}};
  p.loaded = blk.face(fe::Face::ymax);
  p.dof = 1;
  p.displacement = 30.0;
  p.loaded_fixed = fe::kDofX | fe::kDofZ;
  return p;
}

void check_block(const char* label, const Problem& p, double speed, double t_ramp) {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  const CcxCurve ref = run_ccx(p, *exe, specimens::calculix::Element::C3D8I, 0.05);
  const ExplicitCurve ex = run_explicit(p, speed, t_ramp);
  const Comparison c = compare(ref.curve, ex.curve);
  print_curves(label, ref.curve, ex.curve);
  std::printf(
      "%s: calib explicit vs ccx C3D8I: max |dF| = %.3f %% of peak %.2f N at u = %.2f mm (%d "
      "points); "
      "KE/IE max %.2e, calib %ld steps %.2f s, ccx %.2f s\n",
      label, 100 * c.max_diff_of_peak, c.peak, c.at_u, c.points, ex.max_ke_ratio, ex.steps,
      ex.wall_seconds, ref.wall_seconds);
  for (auto el : {specimens::calculix::Element::C3D8R, specimens::calculix::Element::C3D8}) {
    const CcxCurve other = run_ccx(p, *exe, el, 0.05);
    const Comparison o = compare(ref.curve, other.curve);
    std::printf(
        "%s: (info) ccx %s vs C3D8I: max |dF| = %.3f %% of peak, end force %+.2f N vs %+.2f N, ccx "
        "%.2f s\n",
        label, std::string(specimens::calculix::to_string(el)).c_str(), 100 * o.max_diff_of_peak,
        other.curve.F.back(), ref.curve.F.back(), other.wall_seconds);
  }
  CHECK(c.points >= 15);
  CHECK(std::abs(ref.curve.u.back() - p.displacement) < 1e-9);
  CHECK(std::abs(ex.curve.u.back()) >= 0.99 * std::abs(p.displacement));
  CHECK(ex.max_ke_ratio < 0.01);     // quasi-static
  CHECK(c.max_diff_of_peak < 0.02);  // the Done-when tolerance
}

}  // namespace

TEST_CASE("calib explicit vs ccx: clamped block pulled to 100 % strain, within 2 % of peak",
          "[calculix][block]") {
  // Bar-wave transit 30 mm / 166 mm/ms = 0.18 ms; loading 15 ms.
  check_block("tension block", tension_block(), 2.0, 0.5);
}

TEST_CASE(
    "calib explicit vs ccx C3D8R: bonded block compressed 30 %, the two converge to one answer",
    "[calculix][block][long]") {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  double gap[2] = {0, 0};
  for (int r = 1; r <= 2; ++r) {
    Problem p;
    const auto blk = fe::add_block(
        p.nodes, {.nx = 4 * r, .ny = 4 * r, .nz = 5 * r, .lx = 10, .ly = 10, .lz = 8});
    p.hexes = blk.hexes;
    p.fixed = {{blk.face(fe::Face::zmin), fe::kDofAll}};
    p.loaded = blk.face(fe::Face::zmax);
    p.dof = 2;
    p.displacement = -2.4;
    p.loaded_fixed = fe::kDofX | fe::kDofY;
    const CcxCurve ref = run_ccx(p, *exe, specimens::calculix::Element::C3D8R, 0.05);
    // Transit 8 mm / 166 mm/ms = 0.05 ms; loading 4.8 ms.
    const ExplicitCurve ex = run_explicit(p, 0.5, 0.5);
    const Comparison all = compare(ref.curve, ex.curve);
    // Pointwise to 10 % strain: calib / ccx - 1 at every ccx increment (0.12 mm apart) up to
    // 0.8 mm. The force spans 1.6 decades there (60 N at the first increment, 1.5 % strain, to
    // ~550 N; 2317 N at 30 %), so a difference "of peak" would hide the early part: measured
    // pointwise 1.41 % (4x4x5, calib below ccx at 1.5 % strain) and 0.49 % (8x8x10), against
    // 0.12 % and 0.04 % of peak. No floor: the relative difference varies smoothly from
    // increment to increment (second differences < 0.12 %, measured), i.e. the explicit run's
    // dynamic noise is far below the 2 %. The check bites: calib's rubber 5 % stiffer or softer
    // (A1 and A2 scaled by 1.05 / 0.95 in calib's run only) gives +4.42 / -6.34 % on 4x4x5 and
    // +4.91 / -5.47 % on 8x8x10 (the gap ratio below still passes then: 0.701 / 0.095).
    Curve early;  // ccx samples up to 10 % strain
    for (std::size_t i = 0; i < ref.curve.u.size(); ++i)
      if (ref.curve.u[i] >= -0.8 - 1e-9)
        early.u.push_back(ref.curve.u[i]), early.F.push_back(ref.curve.F[i]);
    const Relative small = compare_relative(early, ex.curve);
    gap[r - 1] = std::abs(*interpolate(ex.curve, p.displacement * 0.99) -
                          *interpolate(ref.curve, p.displacement * 0.99));
    print_curves("compression block", ref.curve, ex.curve);
    std::printf(
        "compression block %dx%dx%d: calib vs ccx C3D8R: max |dF| = %.2f %% of peak %.1f N (at u = "
        "%.2f mm), "
        "to 10 %% strain pointwise %+.2f %% (at u = %.2f mm, %d points); gap at 29.7 %% %.1f N; "
        "KE/IE %.2e; "
        "calib %ld steps %.1f s, ccx %.1f s\n",
        4 * r, 4 * r, 5 * r, 100 * all.max_diff_of_peak, all.peak, all.at_u, 100 * small.max_rel,
        small.at_u, small.points, gap[r - 1], ex.max_ke_ratio, ex.steps, ex.wall_seconds,
        ref.wall_seconds);
    CHECK(small.points >= 6);
    CHECK(ex.max_ke_ratio < 0.01);
    CHECK(small.worst() < 0.02);
  }
  std::printf("compression block: gap ratio (h/2 vs h) %.3f (first-order convergence 0.5)\n",
              gap[1] / gap[0]);
  CHECK(gap[1] < 0.75 * gap[0]);  // 2^-0.4 = 0.76
}

// The quarter-symmetry reduction of the prism cross-check (calculix.hpp SymmetryPlane), checked
// inside ccx, independently of calib: a 12 x 12 x 8 mm block of 6 x 6 x 4 C3D8R hexes between
// two rigid platens with Coulomb friction 0.778 (the prism's walls), pushed 2.4 mm (30 %),
// against its quarter x >= 6, y >= 6 (3 x 3 x 4 hexes) with the planes x = 6 and y = 6 held in
// their normal DOF and no slaves on them. By symmetry the quarter carries a quarter of the
// whole's platen force at every state. Tolerance 0.5 % of peak: ccx's own equilibrium test
// accepts a residual of 0.5 % of the mean force (*CONTROLS default R_n = 0.005).
TEST_CASE(
    "ccx: a quarter of a block between frictional platens carries a quarter of the whole block's "
    "force",
    "[calculix][block]") {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  namespace cx = specimens::calculix;
  fe::Nodes nodes;
  const auto blk = fe::add_block(nodes, {.nx = 6, .ny = 6, .nz = 4, .lx = 12, .ly = 12, .lz = 8});
  auto platen_force = [&](bool quarter) {
    cx::Deck d;
    d.coordinates = cx::coordinates_of(nodes);
    d.hexes = blk.hexes;
    cx::Platen bottom{.name = "BOTTOM",
                      .z = 0.0,
                      .facing = +1,
                      .x0 = -4,
                      .x1 = 16,
                      .y0 = -4,
                      .y1 = 16,
                      .divisions = 10};
    if (quarter) {
      const auto q = submesh(d.coordinates, d.hexes,
                             [](const std::array<double, 3>& c) { return c[0] > 6 && c[1] > 6; });
      d.coordinates = q.coordinates, d.hexes = q.hexes;
      d.symmetry = {{.axis = 1, .coordinate = 6.0}, {.axis = 2, .coordinate = 6.0}};
      bottom.x0 = bottom.y0 = 4.0, bottom.divisions = 6;
    }
    d.element = cx::Element::C3D8R;
    d.law = models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
    cx::Platen top = bottom;
    top.name = "TOP", top.z = 8.0, top.facing = -1, top.displacement = -2.4;
    d.platens = {bottom, top};
    d.contact = cx::Contact{.penalty = 1e5, .tension = 1e-2, .friction = 0.778, .stick_slope = 1e4};
    d.reaction_output = {"TOP"};
    d.increments.initial = d.increments.maximum = 0.05;
    const cx::RunResult r = cx::run(d, {.ccx = *exe, .threads = 1});
    Curve c;  // step time, compressive platen force of the whole block
    for (const auto& s : r.reactions("TOP"))
      c.u.push_back(s.time), c.F.push_back(-(quarter ? 4.0 : 1.0) * s.value[2]);
    std::printf(
        "symmetry block (%s): %zu hexes, %zu increments, ccx %.1f s, force at the end %.2f N\n",
        quarter ? "quarter" : "whole", d.hexes.size(), c.u.size(), r.wall_seconds, c.F.back());
    return c;
  };
  const Curve whole = platen_force(false), quarter = platen_force(true);
  const Comparison c = compare(whole, quarter);
  // Pointwise as well (the force spans decades from the first increment): ccx's residual test
  // is relative to the increment's mean force, so 0.5 % applies at every increment.
  const Relative rel = compare_relative(whole, quarter);
  std::printf(
      "symmetry block: 4 x quarter vs whole: pointwise max %+.4f %% at t = %.2f (%d points)\n",
      100 * rel.max_rel, rel.at_u, rel.points);
  CHECK(rel.points >= 15);
  CHECK(rel.worst() < 0.005);
  std::printf(
      "symmetry block: 4 x quarter vs whole: max |dF| = %.4f %% of peak %.1f N at t = %.2f (%d "
      "points)\n",
      100 * c.max_diff_of_peak, c.peak, c.at_u, c.points);
  CHECK(whole.u.back() == Approx(1.0));
  CHECK(quarter.u.back() == Approx(1.0));
  CHECK(c.points >= 15);
  CHECK(c.max_diff_of_peak < 0.005);
}
