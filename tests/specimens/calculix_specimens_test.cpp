// The Done-when cross-check on the specimens' own meshes (specimens/specimen.hpp), rubber only,
// split Mooney-Rivlin (A1 = C10 = 0.5, A2 = C01 = 4.2, nu = 0.495), vs ccx C3D8I on the same
// mesh and boundary conditions. Tagged [validation]: ccx needs tens of seconds per curve on 2
// cores (measured numbers in the printed lines), beyond the default suite's budget.
//   tension_y: 20 x 75 x 10 mm, 9 x 33 x 6 hexes, both grip faces moved +-U/2 in y with x, z
//     held (specimen.cpp, [KM07] §4), to 110 % nominal strain. The calib curve is
//     specimens::simulate() itself (Setup::fast, 10 m/s): the virtual test as the fit runs it.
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

TEST_CASE("tension_y rubber only: specimens::simulate vs ccx C3D8I within 2 % of peak stress to 110 %",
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
  CHECK(std::abs(sup.back().value[1] + r.reactions("LOAD").back().value[1]) < 1e-3 * std::abs(sup.back().value[1]));

  const sp::Result res = sp::simulate(mat, setup);
  Curve cal{res.curve.column("strain").values, res.curve.column("stress").values};
  const Comparison c = compare(ref, cal);
  print_curves("tension_y", ref, cal);
  std::printf("tension_y rubber only: calib vs ccx C3D8I: max |d sigma| = %.3f %% of peak %.4f MPa at strain %.3f "
              "(%d points); calib %ld steps %.1f s KE/IE %.2e; ccx %.1f s (%zu increments, %zu hexes)\n",
              100 * c.max_diff_of_peak, c.peak, c.at_u, c.points, res.stats.steps, res.stats.wall_seconds,
              res.stats.kinetic_internal_max, r.wall_seconds, r.reactions("LOAD").size(), p.hexes.size());
  CHECK(c.points >= 15);
  CHECK(cal.u.back() >= 0.99 * setup.max_strain);
  CHECK(res.stats.kinetic_internal_max < 0.01);
  CHECK(c.max_diff_of_peak < 0.02);
}
