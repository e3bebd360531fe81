// Elastic-plastic membrane: uniaxial in-plane stretch of a plate strip made of the [KM07]
// Table 2 aluminium (MAT_024, docs/theory.md 5.7). The x velocity of every node is prescribed,
// v_x = edot X (homogeneous stretch, no waves), y is free except on one edge, so the strip is in
// uniaxial plane stress; every through-thickness point must follow Table 2: sigma_xx(eps_p)
// through the table points, sigma_yy ~ 0, uniform through the thickness.
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace calib::fe;

TEST_CASE("uniaxial stretch of a shell strip reproduces Table 2", "[shell][membrane][plasticity]") {
  const auto mat = calib::models::paper_plate_material();
  const auto table = calib::models::table2_aluminium();
  Model model;
  Plate strip = add_plate(model.nodes(), {.nx = 4, .ny = 1, .lx = 40.0, .ly = 10.0});
  Shells sh = add_shells(model, "strip", strip.quads, mat, {.thickness = 1.6});
  // 1/ms: 10 % in 22 ms (the transit across the width is 2e-3 ms). The lateral contraction is
  // dynamic: light mass damping (it acts on y only, x and z are prescribed) removes the ringing
  // that the change of the contraction ratio at yield starts.
  const double edot = 0.005, t_ramp = 0.5;
  model.options().mass_damping = 200.0;
  for (Index i : strip.all_nodes()) {
    const double X = model.nodes().X[0][i];
    model.bc().prescribe_velocity({i}, 0, [=](double t) {
      const double r = t >= t_ramp ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * t / t_ramp));
      return edot * X * r;
    });
  }
  model.bc().fix(strip.edge(Edge::ymin), kDofY);
  model.bc().fix(strip.all_nodes(), kDofZ);
  sh.rotations.fix(strip.all_nodes());
  std::vector<double> ep, sxx;
  double worst_syy = 0.0, worst_spread = 0.0;
  model.run(22.0, Output::every_steps(20), [&](Model&) {
    const auto s = sh.set.stress(2, 2);
    ep.push_back(sh.set.plastic_strain(2, 2));
    sxx.push_back(s[0]);
    worst_syy = std::max(worst_syy, std::abs(s[1]) / std::max(1.0, std::abs(s[0])));
    for (int g = 0; g < sh.set.nip(); ++g)
      worst_spread = std::max(
          worst_spread, std::abs(sh.set.stress(2, g)[0] - s[0]) / std::max(1.0, std::abs(s[0])));
  });
  REQUIRE(ep.back() > table.plastic_strain.back());
  // sigma at each table plastic strain, interpolated in the simulated (eps_p, sigma) history.
  for (std::size_t k = 1; k < table.plastic_strain.size(); ++k) {
    const double e = table.plastic_strain[k];
    std::size_t j = 1;
    while (j < ep.size() && ep[j] < e) ++j;
    REQUIRE(j < ep.size());
    const double s = sxx[j - 1] + (sxx[j] - sxx[j - 1]) * (e - ep[j - 1]) / (ep[j] - ep[j - 1]);
    INFO("eps_p " << e << ": sigma " << s << " MPa, Table 2 " << table.stress[k] << " MPa");
    CHECK(s == Approx(table.stress[k]).epsilon(0.005));
  }
  // Initial yield at 276 MPa: the first plastic sample sits on it.
  std::size_t j0 = 0;
  while (j0 < ep.size() && ep[j0] <= 0.0) ++j0;
  REQUIRE(j0 < ep.size());
  CHECK(
      sxx[j0] ==
      Approx(276.0 + (table.stress[1] - 276.0) * ep[j0] / table.plastic_strain[1]).epsilon(0.005));
  CHECK(worst_syy < 0.01);
  CHECK(worst_spread < 1e-6);
  // The same surface strains on both faces (no bending), global x strain ~ log(1 + 0.1).
  const auto top = sh.set.surface_strain(2, 1), bot = sh.set.surface_strain(2, -1);
  CHECK(top[0] == Approx(bot[0]).epsilon(1e-6));
  CHECK(top[0] > 0.09);
}
