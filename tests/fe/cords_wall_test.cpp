// RigidWall (calib/fe/rigid_wall.hpp, docs/theory.md 7.5): momentum exchange and friction on
// free nodes against hand-computed impulses; an elastic bar on a fixed wall (contact time 2L/c,
// energy); a moving wall with mass hitting a rubber block (momentum and energy).
#include "calib/fe/mesh.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/rigid_wall.hpp"
#include "cords_harness.hpp"
#include "models/homogeneous.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

using namespace calib::fe;

namespace {
Nodes particles(const std::vector<std::array<double, 3>>& x,
                const std::vector<std::array<double, 3>>& v, const std::vector<double>& m) {
  Nodes n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    n.add(x[i][0], x[i][1], x[i][2]);
    for (int d = 0; d < 3; ++d) n.v[d][i] = v[i][d];
  }
  n.m = m;
  return n;
}
std::vector<Index> all(const Nodes& n) {
  std::vector<Index> s(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) s[i] = static_cast<Index>(i);
  return s;
}
}  // namespace

TEST_CASE("moving wall with mass: common velocity (M V0 + sum m v)/(M + sum m), momentum exact",
          "[cords][wall]") {
  // Wall at z = 0 moving up (+z = its normal) at 5; three nodes resting on it moving at 1, -2, 0.5.
  auto n = particles({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 1}, {0, 0, -2}, {0, 0, 0.5}},
                     {2.0, 1.0, 3.0});
  RigidWall w(
      "w",
      {.normal = {0, 0, 1}, .motion = RigidWall::Motion::free_mass, .mass = 10.0, .velocity = 5.0},
      all(n));
  EnergyIncrement de;
  w.constrain_velocity(n, 0.0, 0.01, de);
  const double V = (10 * 5 + 2 * 1 + 1 * -2 + 3 * 0.5) / 16.0;
  CHECK(w.velocity() == Approx(V).epsilon(1e-15));
  for (int i = 0; i < 3; ++i) CHECK(n.v[2][i] == Approx(V).epsilon(1e-15));
  CHECK(w.contact_count() == 3);
  const double p = 10 * w.velocity() + 2 * n.v[2][0] + 1 * n.v[2][1] + 3 * n.v[2][2];
  CHECK(p == Approx(10 * 5 + 2 * 1 - 2 + 1.5).epsilon(1e-15));
  CHECK(w.force() == Approx(10 * (5 - V) / 0.01).epsilon(1e-12));  // M dV / dt
  CHECK(w.displacement() == Approx(V * 0.01).epsilon(1e-15));
  w.reset();
  CHECK(w.velocity() == 5.0);
  CHECK(w.displacement() == 0.0);
  CHECK(w.work_on_model() == 0.0);
  CHECK(w.kinetic_energy() == 0.5 * 10.0 * 25.0);
}

TEST_CASE("moving wall: the contacting set is made consistent with the final wall velocity",
          "[cords][wall]") {
  // Heavy node A on the wall at rest; light node B on the wall moving at 4.5 < V0 = 5, so B would
  // be hit by the wall at V0 but not by the slowed wall; C 0.3 above the wall, approaching at 3.
  const double M = 1.0, V0 = 5.0, dt = 0.1;
  auto n = particles({{0, 0, 0}, {1, 0, 0}, {2, 0, 0.3}}, {{0, 0, 0}, {0, 0, 4.5}, {0, 0, -3}},
                     {3.0, 0.01, 0.5});
  RigidWall w(
      "w", {.normal = {0, 0, 1}, .motion = RigidWall::Motion::free_mass, .mass = M, .velocity = V0},
      all(n));
  EnergyIncrement de;
  w.constrain_velocity(n, 0.0, dt, de);
  // C's threshold: v* = -3 + 0.3/dt = 0 < V; it lands on the wall at the step end: v = V - 3.
  const double V = (M * V0 + 3.0 * 0.0 + 0.5 * 0.0) / (M + 3.0 + 0.5);
  REQUIRE(V < 4.5);
  CHECK(w.velocity() == Approx(V).epsilon(1e-14));
  CHECK(n.v[2][0] == Approx(V).epsilon(1e-14));
  CHECK(n.v[2][1] == 4.5);  // B separates: untouched
  CHECK(n.v[2][2] == Approx(V - 0.3 / dt).epsilon(1e-14));
  CHECK(w.contact_count() == 2);
  CHECK(M * w.velocity() + 3 * n.v[2][0] + 0.01 * n.v[2][1] + 0.5 * n.v[2][2] ==
        Approx(M * V0 + 0.045 - 1.5).epsilon(1e-14));
  // C after the position update is exactly on the wall.
  CHECK(n.x[2][2] + n.v[2][2] * dt == Approx(w.displacement()).epsilon(1e-14));
}

TEST_CASE(
    "fixed wall: far nodes untouched, Coulomb friction on the normal impulse, FRIC = 1 no slip",
    "[cords][wall]") {
  auto n =
      particles({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 2.0}},
                {{2, 0, -1}, {0.5, 0, -1}, {2, 1, -1}, {3, 0, 1}, {0, 0, -1}}, {1, 1, 1, 1, 1});
  std::vector<Index> s{0, 1, 4}, s2{2, 3};
  RigidWall w("w", {.normal = {0, 0, 1}, .friction = 0.3}, s);
  RigidWall nos("nos", {.normal = {0, 0, 1}, .friction = 1.0}, s2);
  EnergyIncrement de;
  w.constrain_velocity(n, 0.0, 1.0, de);
  nos.constrain_velocity(n, 0.0, 1.0, de);
  // Node 0: J = m * 1, slip: tangential 2 - 0.3 * 1 = 1.7.
  CHECK(n.v[2][0] == 0.0);
  CHECK(n.v[0][0] == Approx(1.7).epsilon(1e-15));
  // Node 1: 0.5 <= mu J / m = 0.3? no -> slip to 0.2.
  CHECK(n.v[0][1] == Approx(0.2).epsilon(1e-14));
  // Node 4: 2 above, moving 1 per step: no contact.
  CHECK(n.v[2][4] == -1.0);
  CHECK(w.contact_count() == 2);
  // FRIC = 1: node 2 sticks; node 3 leaves the wall, so no friction either.
  CHECK(n.v[0][2] == 0.0);
  CHECK(n.v[1][2] == 0.0);
  CHECK(n.v[0][3] == 3.0);
  CHECK(n.v[2][3] == 1.0);
  CHECK(w.force() == Approx(2.0).epsilon(1e-15));  // sum J / dt
  // Stick when mu J covers it: tangential 0.2 with mu = 0.3, J = 1.
  auto q = particles({{0, 0, 0}}, {{0.2, 0, -1}}, {1});
  RigidWall st("st", {.normal = {0, 0, 1}, .friction = 0.3}, {0});
  st.constrain_velocity(q, 0.0, 1.0, de);
  CHECK(q.v[0][0] == 0.0);
}

TEST_CASE("free particles hitting a moving wall: momentum exact, energy bookkeeping closes",
          "[cords][wall]") {
  // Particles above a wall of mass M moving up through them, with friction; after all impacts
  // (constant velocities again) the mean-velocity kinetic energies are exact, so
  // KE_nodes + KE_wall + dissipation = initial, and KE_wall + work_on_model = 1/2 M V0^2.
  std::vector<std::array<double, 3>> x, v;
  std::vector<double> m;
  for (int i = 0; i < 20; ++i) {
    x.push_back({0.1 * i, 0.0, 0.5 + 0.37 * i});
    v.push_back({0.3 * (i % 3) - 0.3, 0.1, -0.2 * (i % 4)});
    m.push_back(0.5 + 0.1 * i);
  }
  auto n = particles(x, v, m);
  const double M = 30.0, V0 = 2.0;
  RigidWall w("w",
              {.normal = {0, 0, 1},
               .friction = 0.4,
               .motion = RigidWall::Motion::free_mass,
               .mass = M,
               .velocity = V0},
              all(n));
  cords_test::Harness run{n, {}, {&w}};
  auto momentum = [&] {
    double p = M * w.velocity();
    for (std::size_t i = 0; i < n.size(); ++i) p += n.m[i] * n.v[2][i];
    return p;
  };
  const double p0 = momentum(), E0 = run.kinetic_energy() + 0.5 * M * V0 * V0;
  double worst_p = 0.0;
  for (int s = 0; s < 2000; ++s) {
    run.step(0.005);
    worst_p = std::max(worst_p, std::abs(momentum() - p0));
  }
  CHECK(worst_p < 1e-12 * std::abs(p0));
  // All particles now ride on or ahead of the wall; none behind it.
  for (std::size_t i = 0; i < n.size(); ++i) CHECK(w.gap(n, static_cast<Index>(i)) >= -1e-12);
  const double E1 = run.kinetic_energy() + w.kinetic_energy() + w.dissipation();
  CHECK(E1 == Approx(E0).epsilon(1e-12));
  CHECK(w.kinetic_energy() + w.work_on_model() == Approx(0.5 * M * V0 * V0).epsilon(1e-12));
  CHECK(w.dissipation() > 0.0);
  CHECK(w.friction_dissipation() > 0.0);
  CHECK(w.friction_dissipation() < w.dissipation());
  CHECK(run.total.contact == Approx(w.dissipation()).epsilon(1e-14));
  CHECK(run.total.external == Approx(w.work_on_model()).epsilon(1e-14));
}

namespace {
using cords_test::kRho;
using cords_test::kRubber;

}  // namespace

TEST_CASE("laterally constrained elastic bar on a fixed wall: contact time 2L/c, energy",
          "[cords][wall][model]") {
  // Uniaxial strain (x, y fixed everywhere): the wave speed is c = sqrt((K + 4G/3)/rho) with
  // the small-strain moduli; the bar (L = 50 mm, 100 hexes) stays on the wall while the
  // compression wave runs up and back, t_c = 2L/c, then leaves with its energy. Run touching
  // the wall at t = 0 and starting `gap` above it (contact found by the approach test).
  const double L = 50.0, h = 0.5, v0 = 1.0;
  const double G = kRubber.shear_modulus(), K = kRubber.bulk_modulus();
  const double c = std::sqrt((K + 4 * G / 3) / kRho), t_c = 2 * L / c;
  for (double gap : {0.0, 0.02}) {
    Model model;
    const auto blk =
        add_block(model.nodes(),
                  {.nx = 1, .ny = 1, .nz = 100, .lx = h, .ly = h, .lz = L, .origin = {0, 0, gap}});
    model.add_hexes("bar", blk.hexes, kRubber, kRho, BulkViscosity{0.0, 0.0});
    model.bc().fix(blk.all_nodes(), kDofX | kDofY);
    auto& wall = model.add_constraint(std::make_unique<RigidWall>(
        "wall", RigidWall::Options{.normal = {0, 0, 1}}, blk.face(Face::zmin)));
    model.set_initial_velocity(blk.all_nodes(), {0, 0, -v0});
    double t_first = -1, t_last = -1, worst_err = 0.0;
    model.initialize();
    const double E0 = model.energies().initial;
    REQUIRE(E0 == Approx(0.5 * kRho * h * h * L * v0 * v0).epsilon(1e-12));
    model.run(gap / v0 + 1.5 * t_c, Output::every_steps(1), [&](Model& m) {
      if (wall.force() > 0) {
        if (t_first < 0) t_first = m.time() - m.dt();  // the impulse acted at t^n = time - dt
        t_last = m.time() - m.dt();
      }
      worst_err = std::max(worst_err, std::abs(m.energies().balance_error()) / E0);
    });
    const auto& e = model.energies();
    const double E_bar = e.kinetic + e.internal;
    CAPTURE(gap, c, t_c, t_first, t_last, (t_last - t_first) / t_c - 1, worst_err, E_bar / E0,
            e.contact / E0, model.dt());
    // First-contact time: see the expected failure below (a known defect, never loosened).
    CHECK(t_last - t_first == Approx(t_c).epsilon(0.02));
    CHECK(worst_err < 0.01);  // energy balance at every step
    CHECK(E_bar ==
          Approx(E0).epsilon(0.01));  // the bar leaves with its energy: the wall dissipated < 1 %
    // Touching at t = 0, what it dissipates is the one-step plastic stop of the end layer,
    // 1/2 (rho h^2 h/2) v0^2 = E0 h/(2L); landing from a gap spreads the stop over two steps.
    if (gap == 0.0) CHECK(e.contact == Approx(E0 * h / (2 * L)).epsilon(0.05));
    CHECK(e.contact > 0.0);
    CHECK(wall.contact_count() == 0);  // separated
    double pz = 0.0;
    for (std::size_t i = 0; i < model.nodes().size(); ++i)
      pz += model.nodes().m[i] * model.nodes().v[2][i];
    CHECK(pz == Approx(kRho * h * h * L * v0).epsilon(0.02));  // momentum reversed
  }
}

// EXPECTED TO FAIL ([!shouldfail], tests/README.md): it turns red the day RigidWall's
// approach test is right. Measures the time of the first non-zero wall force of a bar landing
// from a 0.02 mm gap at 1 m/s against gap / v0 = 0.02 ms, to within one step. Measured: force
// first at t = 0.019838 ms, 0.162 us early = 1.57 steps of dt = 0.1027 us (default element
// step bound); touching at t = 0 is exact. Why: not diagnosed. The wall's approach test
// (rigid_wall.cpp constrain_velocity: contact iff the wall velocity exceeds v* = v_n + gap / dt)
// should first act in the step whose end crosses the plane; it acts more than a step before.
// The duration and energy checks of the test above pass.
TEST_CASE(
    "expected to fail: elastic bar landing on a fixed wall from a gap: first contact within one "
    "step of gap/v0",
    "[cords][wall][model][!shouldfail]") {
  const double L = 50.0, h = 0.5, v0 = 1.0, gap = 0.02;
  Model model;
  const auto blk =
      add_block(model.nodes(),
                {.nx = 1, .ny = 1, .nz = 100, .lx = h, .ly = h, .lz = L, .origin = {0, 0, gap}});
  model.add_hexes("bar", blk.hexes, kRubber, kRho, BulkViscosity{0.0, 0.0});
  model.bc().fix(blk.all_nodes(), kDofX | kDofY);
  auto& wall = model.add_constraint(std::make_unique<RigidWall>(
      "wall", RigidWall::Options{.normal = {0, 0, 1}}, blk.face(Face::zmin)));
  model.set_initial_velocity(blk.all_nodes(), {0, 0, -v0});
  double t_first = -1;
  model.run(2.0 * gap / v0, Output::every_steps(1), [&](Model& m) {
    if (wall.force() > 0 && t_first < 0) t_first = m.time() - m.dt();
  });
  CAPTURE(t_first, model.dt());
  std::printf(
      "bar landing from %.3f mm at %.1f m/s: first wall force at t = %.6f ms, %.3f us before "
      "gap/v0 (%.2f steps of %.4f us)\n",
      gap, v0, t_first, 1e3 * (gap / v0 - t_first), (gap / v0 - t_first) / model.dt(),
      1e3 * model.dt());
  CHECK(std::abs(t_first - gap / v0) <= 1.01 * model.dt());
}

TEST_CASE("moving wall with mass hits a free rubber block: momentum and energy conserved",
          "[cords][wall][model]") {
  // A 10 mm cube (5^3 hexes), free in space, hit from below by a wall of mass M at V0 with
  // friction 0.778 ([KM07] §5). Nothing else acts, so the wall + block momentum is M V0 and
  // KE_block + IE_block + KE_wall + wall dissipation stays 1/2 M V0^2.
  Model model;
  const auto blk =
      add_block(model.nodes(), {.nx = 5, .ny = 5, .nz = 5, .lx = 10, .ly = 10, .lz = 10});
  model.add_hexes("block", blk.hexes, kRubber, kRho, BulkViscosity{0.0, 0.0});
  const double M = 1.0, V0 = 10.0;
  auto& wall = model.add_constraint(
      std::make_unique<RigidWall>("hammer",
                                  RigidWall::Options{.normal = {0, 0, 1},
                                                     .friction = 0.778,
                                                     .motion = RigidWall::Motion::free_mass,
                                                     .mass = M,
                                                     .velocity = V0},
                                  blk.face(Face::zmin)));
  model.initialize();
  const double E0 = 0.5 * M * V0 * V0, p0 = M * V0;
  double worst_p = 0.0, worst_e = 0.0, worst_balance = 0.0;
  auto pz = [&](const Model& m) {
    double p = M * wall.velocity();
    for (std::size_t i = 0; i < m.nodes().size(); ++i) p += m.nodes().m[i] * m.nodes().v[2][i];
    return p;
  };
  const double transit =
      10.0 / std::sqrt((kRubber.bulk_modulus() + 4 * kRubber.shear_modulus() / 3) / kRho);
  // The wall strikes the whole bottom layer in the first cycle: its nodes jump from 0 to ~V0 in
  // one step, and a kinetic energy taken from the mean of the half-step velocities (the
  // integrator's and this wall's measure, energy.hpp) counts only a quarter of that layer's
  // energy at t^0. The energies are therefore compared from the second cycle on; the first
  // cycle is only bounded by that quarter (plus the O(dt^2) rest).
  double first_cycle = 0.0, face_ke = 0.0;
  model.run(20 * transit, Output::every_steps(1), [&](Model& m) {
    const auto& e = m.energies();
    worst_p = std::max(worst_p, std::abs(pz(m) - p0) / p0);
    const double err =
        std::abs(e.kinetic + e.internal + wall.kinetic_energy() + e.contact - E0) / E0;
    if (m.steps() == 1) {
      first_cycle = err;
      for (Index i : blk.face(Face::zmin))
        face_ke += 0.5 * m.nodes().m[i] * std::pow(m.nodes().v[2][i], 2);
    }
    if (m.steps() < 2) return;
    worst_e = std::max(worst_e, err);
    worst_balance = std::max(worst_balance, std::abs(e.balance_error()) / E0);
  });
  const auto& e = model.energies();
  const double final_e =
      std::abs(e.kinetic + e.internal + wall.kinetic_energy() + e.contact - E0) / E0;
  CAPTURE(worst_p, worst_e, worst_balance, first_cycle, face_ke / E0, final_e, e.kinetic / E0,
          e.internal / E0, wall.kinetic_energy() / E0, e.contact / E0,
          wall.friction_dissipation() / E0, wall.velocity(), model.steps());
  CHECK(worst_p < 1e-12);
  CHECK(first_cycle < 0.3 * face_ke / E0);
  CHECK(worst_e < 0.01);
  CHECK(worst_balance < 0.01);
  CHECK(final_e < 0.005);
  CHECK(wall.friction_dissipation() > 0.0);
  CHECK(e.kinetic + e.internal > 0.5 * E0);  // the block took most of the energy
  CHECK(wall.kinetic_energy() + wall.work_on_model() == Approx(E0).epsilon(0.01));
}

TEST_CASE(
    "compression between a fixed and a moving wall: homogeneous when frictionless, both forces "
    "agree",
    "[cords][wall][model]") {
  // 10 mm cube between a fixed bottom wall (normal +z) and a top platen driven down at a smooth
  // 2 m/s ramp (prescribed velocity, normal -z): 8 % nominal strain over ~50 wave transits, so
  // the frictionless response is the homogeneous uniaxial state of MAT_027 with free lateral
  // stretch (models/homogeneous.hpp), an independent reference; with friction 0.778 the faces
  // cannot spread and the block barrels, so it is stiffer.
  const double H = 10.0, v = 2.0, t_ramp = 0.1, d_end = 0.8;
  const double t_end =
      t_ramp + (d_end - v * t_ramp / 2) / v;  // smooth_ramp covers v t_ramp / 2 while ramping
  auto run = [&](double mu) {
    Model model;
    model.options().mass_damping = 5.0;  // 1/ms: quasi-static, damps the platen-start ringing
    const auto blk =
        add_block(model.nodes(), {.nx = 4, .ny = 4, .nz = 4, .lx = H, .ly = H, .lz = H});
    model.add_hexes("block", blk.hexes, kRubber, kRho);
    auto& bottom = model.add_constraint(std::make_unique<RigidWall>(
        "anvil", RigidWall::Options{.normal = {0, 0, 1}, .friction = mu}, blk.face(Face::zmin)));
    auto& top = model.add_constraint(std::make_unique<RigidWall>(
        "platen",
        RigidWall::Options{.point = {0, 0, H},
                           .normal = {0, 0, -1},
                           .friction = mu,
                           .motion = RigidWall::Motion::prescribed_velocity,
                           .velocity_of_time = smooth_ramp(v, t_ramp)},
        blk.face(Face::zmax)));
    // Lateral rigid-body drift has no stiffness with frictionless walls: hold one bottom node.
    model.bc().fix(NodeSet{blk.node(2, 2, 0)}, kDofX | kDofY);
    model.run(t_end);
    return std::array<double, 3>{top.force(), bottom.force(), top.displacement()};
  };
  const auto free = run(0.0);
  const double lambda = 1.0 - free[2] / H;
  const auto ref =
      calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, kRubber, lambda);
  const double F_ref = -ref.P * H * H;  // compressive nominal stress x A0
  CAPTURE(free[0], free[1], free[2], lambda, F_ref);
  CHECK(free[2] == Approx(d_end).epsilon(1e-3));
  CHECK(free[0] == Approx(F_ref).epsilon(0.03));
  CHECK(free[1] == Approx(free[0]).epsilon(0.03));
  const auto stuck = run(0.778);
  CAPTURE(stuck[0], stuck[1]);
  CHECK(stuck[1] == Approx(stuck[0]).epsilon(0.03));
  CHECK(stuck[0] > 1.02 * free[0]);
}
