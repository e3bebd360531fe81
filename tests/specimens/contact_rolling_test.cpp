// Slip to rolling of a cylinder on the clamped shell plate: the friction of the node-to-surface
// contact (calib/fe/contact.hpp, docs/theory.md 7.3-7.4) through the transition from sliding to
// sticking, which the ribbon's contact patch goes through in the [KM07] section 7 impact and
// which the sliding-block tests (tests/fe/contact_friction_test.cpp) never reach.
//
// Closed form (rigid solid cylinder, radius R, I = m R^2 / 2, launched at v0 without spin on a
// plane with Coulomb friction mu under gravity g): while it slips, friction mu m g decelerates
// the centre, v = v0 - mu g t, and spins it up, omega R = 2 mu g t; the contact point sticks at
// t* = v0 / (3 mu g), after which it rolls at v* = 2 v0 / 3 and friction does no more work. The
// work friction has dissipated by then is mu m g times the slip distance v0 t* / 2, i.e.
// m v0^2 / 6, one third of the initial kinetic energy.
#include "specimens/meshes.hpp"

#include "calib/fe/contact.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"
#include "models/mooney_rivlin.hpp"

#include "../fe/contact_harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <array>
#include <memory>
#include <vector>

using namespace calib;
using namespace calib::fe;

TEST_CASE(
    "a cylinder launched without spin on the shell plate rolls at 2/3 v0 after friction took 1/3 "
    "of its energy",
    "[contact][friction][rolling]") {
  const double R = 10.0, H = 10.0, t = 2.0;
  const double mu = 0.3, g = 0.981, v0 = 2.0;  // mm, ms: g = 100 x gravity keeps the run short
  const double t_stick = v0 / (3.0 * mu * g);  // 2.27 ms
  Model model({.tssfac = 0.45});
  Nodes& nodes = model.nodes();
  Plate plate =
      add_plate(nodes, {.nx = 20, .ny = 5, .lx = 100.0, .ly = 25.0, .origin = {-20.0, -12.5, 0.0}});
  Shells sh =
      add_shells(model, "plate", plate.quads, models::paper_plate_material(), {.thickness = t});
  clamp(model, sh, plate.all_nodes());
  // The cylinder: O-grid of 64 cells around (5.6 deg facets), its axis turned from z to -y by a
  // proper rotation (x, y, z) -> (x, -z, y), resting on the plate's upper face (Z = t / 2).
  const specimens::CylinderMesh cyl = specimens::add_cylinder(nodes, R, H, 16, 2, 1);
  NodeSet rim;
  for (Index i : cyl.all)
    if (std::hypot(nodes.X[0][i], nodes.X[1][i]) > R * (1.0 - 1e-9)) rim.push_back(i);
  map_nodes(nodes, cyl.all, [&](std::array<double, 3> p) {
    return std::array<double, 3>{p[0], 0.5 * H - p[2], p[1] + R + 0.5 * t};
  });
  double zmin = 1e300;
  for (Index i : cyl.all) zmin = std::min(zmin, nodes.X[2][i]);
  REQUIRE(zmin ==
          Approx(0.5 * t).margin(1e-9));  // a rim node on the plate: the cylinder touches it
  model.add_hexes("cylinder", cyl.hexes, models::MooneyRivlin027<double>{0.5, 4.2, 0.45}, 1.02e-3);
  model.add_set(std::make_unique<test::Gravity>(cyl.all, std::array<double, 3>{0, 0, -g}));
  auto& c = model.add_set(std::make_unique<NodeToSurfaceContact>(
      "contact", rim, std::vector<double>{}, shell_master_surface(sh.set),
      ContactOptions{
          .side = PenaltySide::master, .fs = mu, .fd = mu, .vdc = 20.0, .limit_time_step = true}));
  model.set_initial_velocity(cyl.all, {v0, 0, 0});
  model.initialize();

  // Centre-of-mass velocity and spin about the axis (along Y after the rotation; positive spin
  // rolls towards +X), from the nodal momenta and the angular momentum about the centre of mass.
  struct Motion {
    double v, omega, mass;
  };
  auto motion = [&] {
    double m = 0, p = 0, xc[3] = {0, 0, 0};
    for (Index i : cyl.all) {
      m += nodes.m[i], p += nodes.m[i] * nodes.v[0][i];
      for (int d = 0; d < 3; ++d) xc[d] += nodes.m[i] * nodes.x[d][i];
    }
    for (double& x : xc) x /= m;
    double L = 0, Ip = 0;  // about +Y: L = sum m (r x v)_y = sum m (z vx - x vz)
    for (Index i : cyl.all) {
      const double rx = nodes.x[0][i] - xc[0], rz = nodes.x[2][i] - xc[2];
      L += nodes.m[i] * (rz * nodes.v[0][i] - rx * nodes.v[2][i]);
      Ip += nodes.m[i] * (rx * rx + rz * rz);
    }
    return Motion{p / m, L / Ip, m};
  };
  const double m = motion().mass;
  const double ke0 = 0.5 * m * v0 * v0;
  // Step by step: the normal and friction impulses on the cylinder while it slips (to 0.8 t*),
  // the share of the normal force carried by sticking slaves once it rolls (from t* + 0.5 ms),
  // and v, omega R every 0.1 ms (the 64-gon rocks from facet to facet and the rubber rim rings
  // on the plate, so both oscillate by ~1-2 % about the rigid values; means average that out).
  const double t_slip = 0.8 * t_stick, t_roll = t_stick + 0.5, t_end = 5.0;
  double i_n = 0, i_t = 0, stick = 0, normal = 0, w_roll0 = -1.0;
  std::vector<double> vs, wrs;
  double next_sample = 0.1;
  while (model.time() < t_end - 1e-12) {
    const double dt = model.step(std::max(1e-12, next_sample - model.time()));
    if (model.time() <= t_slip)
      i_n += c.normal_force()[2] * dt, i_t += c.tangential_force()[0] * dt;
    if (model.time() >= t_roll) {
      if (w_roll0 < 0) w_roll0 = c.friction_energy();
      stick += c.normal_sticking() * dt, normal += c.normal_total() * dt;
    }
    if (model.time() >= next_sample - 1e-12) {
      if (model.time() >= t_roll) {
        const Motion mo = motion();
        vs.push_back(mo.v), wrs.push_back(mo.omega * R);
      }
      next_sample += 0.1;
    }
  }
  auto mean = [](const std::vector<double>& y) {
    double sum = 0;
    for (double x : y) sum += x;
    return sum / double(y.size());
  };
  const double v_roll = mean(vs), wr_roll = mean(wrs), w_end = c.friction_energy();
  std::printf(
      "rolling cylinder (%.3f g, 64 facets): slipping to %.2f ms: friction / normal impulse %.5f / "
      "%.5f N ms = %.5f "
      "(mu %.3f); rolling from %.2f ms (%zu samples): mean v %.5f, omega R %.5f (rigid %.5f: %+.2f "
      "%%, %+.2f %%), sticking "
      "share of the normal impulse %.3f; friction work %.5f mJ (rigid m v0^2 / 6 = %.5f, %+.2f "
      "%%), %.3f %% of KE0 after "
      "%.2f ms; energy error %.2e\n",
      m, t_slip, -i_t, i_n, -i_t / i_n, mu, t_roll, vs.size(), v_roll, wr_roll, 2 * v0 / 3,
      100 * (v_roll / (2 * v0 / 3) - 1), 100 * (wr_roll / (2 * v0 / 3) - 1), stick / normal, w_end,
      m * v0 * v0 / 6, 100 * (w_end / (m * v0 * v0 / 6) - 1), 100 * (w_end - w_roll0) / ke0, t_roll,
      model.energies().relative_error());
  // Slipping: every contact force at the Coulomb limit, against the motion.
  CHECK(-i_t / i_n == Approx(mu).epsilon(0.01));
  // Rolling: v = omega R = 2 v0 / 3 whatever the normal force did (angular momentum about the
  // contact line), 1 %: the means over the rocking; the stuck contact carries the load.
  CHECK(v_roll == Approx(2 * v0 / 3).epsilon(0.01));
  CHECK(wr_roll == Approx(2 * v0 / 3).epsilon(0.01));
  CHECK(stick / normal > 0.8);  // measured 0.92: each rim node that rocks onto the plate slips
                                // until its tangential spring loads
  // Friction took a third of the energy (the kinetic energy lost to the rolling state), and no
  // more once it rolls: a stuck tangential spring gives back what it stores.
  CHECK(w_end == Approx(m * v0 * v0 / 6).epsilon(0.02));
  CHECK(w_end - w_roll0 < 0.01 * ke0);
  CHECK(model.energies().relative_error() < 0.01);
}
