// Large rotation: a cantilever strip rolled up by a tip moment. Euler-Bernoulli (exact for
// inextensible pure bending): curvature M / (E I) uniform, so the tip of a strip of length L
// under M = f 2 pi E I / L lies at x = sin(phi) / k, z = (1 - cos(phi)) / k with phi = k L =
// 2 pi f, and M = 2 pi E I / L closes a full circle (the classical test of large-rotation shells,
// e.g. Sze, Liu & Lo, Finite Elem. Anal. Des. 40 (2004) 1551, "roll-up of a clamped plate").
// nu = 0 so that the strip's plate stiffness is E I. Tolerance 0.5 % of L on the tip position
// and on the tip rotation (the additive rotation vector is exact for this planar rotation).
// Quasi-static: load steps held with mass-proportional damping (translations and rotations).
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>

using namespace calib::fe;

TEST_CASE("tip moment rolls a cantilever strip into a quarter, half and full circle",
          "[shell][large_rotation]") {
  const double L = 100.0, b = 20.0, t = 1.0, E = 72.0e3, rho = 2.7e-3;
  const double EI = E * b * t * t * t / 12.0;
  const double M_full = 2.0 * std::numbers::pi * EI / L;
  Model model;
  Plate strip = add_plate(model.nodes(), {.nx = 20, .ny = 4, .lx = L, .ly = b});
  Shells sh =
      add_shells(model, "strip", strip.quads, {E, 0.0, rho, {{0.0}, {1.0e9}}}, {.thickness = t});
  clamp(model, sh, strip.edge(Edge::xmin));
  // Load steps: ramp 10 ms to each level, hold 20 ms.
  const double levels[3] = {0.25, 0.5, 1.0};
  const double t_ramp = 10.0, t_hold = 20.0, t_step = t_ramp + t_hold;
  auto scale = [=](double time) {
    const int k = std::min(2, static_cast<int>(time / t_step));
    const double from = k == 0 ? 0.0 : levels[k - 1], to = levels[k];
    const double tau = time - k * t_step;
    const double r = tau >= t_ramp ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * tau / t_ramp));
    return from + (to - from) * r;
  };
  // -M_y curls the strip toward +z. A uniform edge moment lumped consistently on the 5 tip
  // nodes (1/8, 1/4, 1/4, 1/4, 1/8 of M): a non-consistent split excites the rotational
  // hourglass pattern at the tip (the element sees it only through r_theta).
  const NodeSet tip_nodes = strip.edge(Edge::xmax);
  const NodeSet corners{tip_nodes.front(), tip_nodes.back()},
      inner(tip_nodes.begin() + 1, tip_nodes.end() - 1);
  model.add_set(std::make_unique<NodalLoads>(
      "tip moment corners", corners, std::array<double, 3>{0, 0, 0},
      std::array<double, 3>{0, -M_full / 8.0, 0}, scale, sh.set.rotations()));
  model.add_set(std::make_unique<NodalLoads>(
      "tip moment inner", inner, std::array<double, 3>{0, 0, 0},
      std::array<double, 3>{0, -M_full / 4.0, 0}, scale, sh.set.rotations()));
  const double omega1 = 3.516 / (L * L) * std::sqrt(EI / (rho * b * t));
  model.options().mass_damping = 1.4 * omega1;
  sh.rotations.set_damping(1.4 * omega1);
  const Index tip = strip.node(20, 2);
  for (int k = 0; k < 3; ++k) {
    model.run((k + 1) * t_step);
    const double phi = 2.0 * std::numbers::pi * levels[k], kap = phi / L;
    const double x_ref = std::sin(phi) / kap, z_ref = (1.0 - std::cos(phi)) / kap;
    const double x = model.nodes().x[0][tip], z = model.nodes().x[2][tip];
    const double err = std::hypot(x - x_ref, z - z_ref);
    const double theta = -sh.rotations.state().theta[1][tip];
    INFO("level " << levels[k] << ": tip (" << x << ", " << z << ") vs (" << x_ref << ", " << z_ref
                  << "), error " << err << " mm = " << 100 * err / L << " % of L; tip rotation "
                  << theta << " vs " << phi);
    CHECK(err < 0.005 * L);
    CHECK(theta == Approx(phi).epsilon(0.005));
    CHECK(std::abs(model.nodes().x[1][tip] - 10.0) < 1e-6 * L);  // stays in its plane
  }
}
