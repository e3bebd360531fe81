// calib's explicit engine (F-bar hex, split Mooney-Rivlin, calib/fe/hex8.hpp) against ccx on the
// same small inhomogeneous problems (default suite: a few seconds each):
//   * tension: 10 x 30 x 5 mm block, 4 x 12 x 3 hexes (2.5 x 2.5 x 1.67 mm, the specimens'
//     element size), one end clamped, the other pulled 30 mm (100 % strain) with x, z held
//     (grip ends, like tension_y) -- necking near the grips makes the field inhomogeneous;
//   * compression: 10 x 10 x 8 mm block, 4 x 4 x 5 hexes, both faces bonded (no slip, the ccx
//     model of the prism's walls), pushed 3.2 mm (40 %) -- strongly barrelled.
// Done-when metric: max |F_calib - F_ccx| over the ccx increments within 2 % of the peak force.
// ccx element: C3D8I (incompatible modes). ccx 2.20 has no C3D8H, and its fully integrated C3D8
// locks at nu = 0.495 (CalculiX manual, "Eight-node brick element"); its difference is printed
// (measured 7 % stiff on tension_y), as is C3D8R's, not checked: those are properties of ccx.
#include "calculix_harness.hpp"

using namespace calib;
using namespace calib::test::ccx;

namespace {

Problem tension_block() {
  Problem p;
  const auto blk = fe::add_block(p.nodes, {.nx = 4, .ny = 12, .nz = 3, .lx = 10, .ly = 30, .lz = 5});
  p.hexes = blk.hexes;
  p.fixed = {{blk.face(fe::Face::ymin), fe::kDofAll}};
  p.loaded = blk.face(fe::Face::ymax);
  p.dof = 1;
  p.displacement = 30.0;
  p.loaded_fixed = fe::kDofX | fe::kDofZ;
  return p;
}

Problem compression_block() {
  Problem p;
  const auto blk = fe::add_block(p.nodes, {.nx = 4, .ny = 4, .nz = 5, .lx = 10, .ly = 10, .lz = 8});
  p.hexes = blk.hexes;
  p.fixed = {{blk.face(fe::Face::zmin), fe::kDofAll}};
  p.loaded = blk.face(fe::Face::zmax);
  p.dof = 2;
  p.displacement = -3.2;
  p.loaded_fixed = fe::kDofX | fe::kDofY;
  return p;
}

void check_block(const char* label, const Problem& p, double speed, double t_ramp) {
  const auto exe = ccx_or_skip();
  if (!exe) return;
  const CcxCurve ref = run_ccx(p, *exe, specimens::calculix::Element::C3D8I, 0.05);
  const ExplicitCurve ex = run_explicit(p, speed, t_ramp);
  const Comparison c = compare(ref.curve, ex.curve);
  print_curves(label, ref.curve, ex.curve);
  std::printf("%s: calib explicit vs ccx C3D8I: max |dF| = %.3f %% of peak %.2f N at u = %.2f mm (%d points); "
              "KE/IE max %.2e, calib %ld steps %.2f s, ccx %.2f s\n",
              label, 100 * c.max_diff_of_peak, c.peak, c.at_u, c.points, ex.max_ke_ratio, ex.steps, ex.wall_seconds,
              ref.wall_seconds);
  for (auto el : {specimens::calculix::Element::C3D8R, specimens::calculix::Element::C3D8}) {
    const CcxCurve other = run_ccx(p, *exe, el, 0.05);
    const Comparison o = compare(ref.curve, other.curve);
    std::printf("%s: (info) ccx %s vs C3D8I: max |dF| = %.3f %% of peak, end force %+.2f N vs %+.2f N, ccx %.2f s\n",
                label, std::string(specimens::calculix::to_string(el)).c_str(), 100 * o.max_diff_of_peak,
                other.curve.F.back(), ref.curve.F.back(), other.wall_seconds);
  }
  CHECK(c.points >= 15);
  CHECK(std::abs(ref.curve.u.back() - p.displacement) < 1e-9);
  CHECK(std::abs(ex.curve.u.back()) >= 0.99 * std::abs(p.displacement));
  CHECK(ex.max_ke_ratio < 0.01);      // quasi-static
  CHECK(c.max_diff_of_peak < 0.02);   // the Done-when tolerance
}

}  // namespace

TEST_CASE("calib explicit vs ccx: clamped block pulled to 100 % strain, within 2 % of peak", "[calculix][block]") {
  // Bar-wave transit 30 mm / 166 mm/ms = 0.18 ms; loading 6 ms.
  check_block("tension block", tension_block(), 5.0, 0.5);
}

TEST_CASE("calib explicit vs ccx: bonded block compressed 40 %, within 2 % of peak", "[calculix][block]") {
  // Transit 8 mm / 166 mm/ms = 0.05 ms; loading 3.2 ms.
  check_block("compression block", compression_block(), 1.0, 0.5);
}
