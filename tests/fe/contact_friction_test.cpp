// Node-to-surface penalty contact with Coulomb friction (docs/theory.md 7.1-7.4).
//   1. Point masses sliding on a clamped shell plate under (scaled) gravity decelerate at mu g
//      (within 2 %), on the +z face at +t/2 (thickness offset) and, with gravity reversed, on the
//      -z face at -t/2; friction work = lost kinetic energy; the energy balance closes.
//   2. A node dropped on the 1.6 mm [KM07] plate at 135 m/s x sin 30 deg = 67.5 m/s: with the
//      master (plate) penalty the penetration stays below 5 % of the thickness; it rebounds and
//      it rebounds no faster than it came (TSSFAC 0.45, [KM07]'s halved step).
//   3. update_friction (7.3) in closed form: inside the cone the spring sticks (f = -k vt dt);
//      outside it slides on the cone (|f| = mu f_n, opposite to vt); the previous force is
//      rotated into the new tangent plane with its length kept; the work is the trapezoidal
//      1/2 (f_old + f_new) . vt dt.
#include "calib/fe/contact.hpp"
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"

#include "contact_harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <memory>

using namespace calib::fe;

TEST_CASE("point masses sliding on a shell plate decelerate at mu g", "[contact][friction]") {
  const double mu = 0.3, g = 0.981;  // 100 g (mm/ms^2) keeps the run short
  for (int face : {+1, -1}) {
    Model model;
    const double t = 2.0;
    Plate plate = add_plate(model.nodes(), {.nx = 12, .ny = 4, .lx = 120.0, .ly = 40.0});
    Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                           {.thickness = t});
    clamp(model, sh, plate.all_nodes());  // a rigid support: the test is about the contact
    // Four point masses, a "block" (not connected), on the chosen face, 0.1 g each.
    NodeSet block;
    for (double y : {15.0, 25.0})
      for (double x : {10.0, 14.0}) block.push_back(model.nodes().add(x, y, face * 0.5 * t));
    const double m = 0.1, v0 = 2.0;
    model.add_set(
        std::make_unique<test::PointMasses>(block, m, std::array<double, 3>{0, 0, -face * g}));
    auto& c = model.add_set(std::make_unique<NodeToSurfaceContact>(
        "contact", block, std::vector<double>{}, shell_master_surface(sh.set),
        ContactOptions{.side = PenaltySide::master, .fs = mu, .fd = mu, .vdc = 20.0}));
    model.set_initial_velocity(block, {v0, 0, 0});
    double v1 = 0, v2 = 0;
    const double t1 = 1.0, t2 = 5.0;  // stops at v0 / (mu g) = 6.8 ms
    model.run(t1);
    v1 = model.nodes().v[0][block[0]];
    const double ke1 = model.energies().kinetic, ef1 = c.friction_energy();
    model.run(t2);
    v2 = model.nodes().v[0][block[0]];
    const double decel = (v1 - v2) / (t2 - t1);
    const double ke2 = model.energies().kinetic, ef2 = c.friction_energy();
    INFO("face " << face << ": deceleration " << decel << " vs mu g " << mu * g << "; penetration "
                 << c.max_penetration() << " mm; friction work " << ef2 - ef1 << " vs KE loss "
                 << ke1 - ke2);
    CHECK(decel == Approx(mu * g).epsilon(0.02));
    CHECK(ef2 - ef1 == Approx(ke1 - ke2).epsilon(0.02));
    CHECK(c.active() == 4);
    CHECK(std::abs(model.nodes().x[2][block[0]] - face * 0.5 * t) <
          0.01 * t);  // rides on the offset surface
    CHECK(model.energies().relative_error() < 0.01);
  }
  SECTION("frictionless: no deceleration") {
    Model model;
    Plate plate = add_plate(model.nodes(), {.nx = 6, .ny = 2, .lx = 60.0, .ly = 20.0});
    Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                           {.thickness = 2.0});
    clamp(model, sh, plate.all_nodes());
    NodeSet block{model.nodes().add(5.0, 10.0, 1.0)};
    model.add_set(std::make_unique<test::PointMasses>(block, 0.1, std::array<double, 3>{0, 0, -g}));
    model.add_set(std::make_unique<NodeToSurfaceContact>(
        "contact", block, std::vector<double>{}, shell_master_surface(sh.set), ContactOptions{}));
    model.set_initial_velocity(block, {2.0, 0, 0});
    model.run(5.0);
    CHECK(model.nodes().v[0][block[0]] == Approx(2.0).epsilon(1e-6));
  }
}

// The same with a solid block: 3 x 3 x 2 Mooney-Rivlin hexes (Table 1 rubber, 12 x 12 x 6 mm,
// 0.88 g) under gravity, its 16 bottom-face nodes the slaves, sliding on the clamped plate. The
// friction at the bottom face tips the block forward (the front nodes carry more of the weight),
// but as long as every bottom node slides the resultant friction is mu m g, so the centre of
// mass decelerates at mu g (Coulomb, either side of the shell). TSSFAC 0.45 as [KM07] §7.2.1 for
// its rubber-on-plate contact: at 0.9 the master (aluminium) penalty on these 0.01-0.03 g rubber
// nodes is not resolved and the energy balance fails within 0.25 ms even without friction
// (measured: 10.4 % frictionless, 6.1 % at mu 0.3). Measured at 0.45: deceleration +0.03 % /
// -0.26 % from mu g (upper / lower face); the block rocks, so only some bottom nodes touch at a
// given instant; friction work 1.121 mJ of the 1.158 mJ kinetic energy lost (the rest is the
// tipped block's strain energy and the normal damping).
TEST_CASE("a rubber block sliding on a shell plate decelerates at mu g", "[contact][friction]") {
  const double mu = 0.3, g = 0.981;
  for (int face : {+1, -1}) {
    Model model({.tssfac = 0.45});
    const double t = 2.0;
    Plate plate = add_plate(model.nodes(), {.nx = 12, .ny = 4, .lx = 120.0, .ly = 40.0});
    Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                           {.thickness = t});
    clamp(model, sh, plate.all_nodes());
    // The block: on top of the +z face, or hanging under the -z face (gravity reversed).
    const Index first = static_cast<Index>(model.nodes().size());
    Block blk =
        add_block(model.nodes(), {.nx = 3, .ny = 3, .nz = 2, .lx = 12.0, .ly = 12.0, .lz = 6.0});
    const Index last = static_cast<Index>(model.nodes().size());
    NodeSet all;
    for (Index i = first; i < last; ++i) {
      all.push_back(i);
      auto& X = model.nodes().X;
      auto& x = model.nodes().x;
      X[0][i] += 10.0, X[1][i] += 14.0;
      X[2][i] = face > 0 ? X[2][i] + 0.5 * t : -X[2][i] - 0.5 * t;  // below: mirrored in z
      for (int d = 0; d < 3; ++d) x[d][i] = X[d][i];
    }
    HexConnectivity hexes = blk.hexes;
    if (face < 0)  // mirroring z reverses the orientation: swap the bottom and top faces
      for (auto& h : hexes) std::swap_ranges(h.begin(), h.begin() + 4, h.begin() + 4);
    model.add_hexes("block", hexes, calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495},
                    1.02e-3);
    const NodeSet slaves = blk.face(Face::zmin);
    model.add_set(std::make_unique<test::Gravity>(all, std::array<double, 3>{0, 0, -face * g}));
    auto& c = model.add_set(std::make_unique<NodeToSurfaceContact>(
        "contact", slaves, std::vector<double>{}, shell_master_surface(sh.set),
        ContactOptions{.side = PenaltySide::master,
                       .fs = mu,
                       .fd = mu,
                       .vdc = 20.0,
                       .limit_time_step = true}));
    const double v0 = 2.0;
    model.set_initial_velocity(all, {v0, 0, 0});
    auto mean_vx = [&] {
      double p = 0, m = 0;
      for (Index i : all) p += model.nodes().m[i] * model.nodes().v[0][i], m += model.nodes().m[i];
      return p / m;
    };
    const double t1 = 1.0, t2 = 5.0;  // stops at v0 / (mu g) = 6.8 ms
    model.run(t1);
    const double v1 = mean_vx(), ke1 = model.energies().kinetic, ef1 = c.friction_energy();
    model.run(t2);
    const double v2 = mean_vx(), ke2 = model.energies().kinetic, ef2 = c.friction_energy();
    const double decel = (v1 - v2) / (t2 - t1);
    std::cout << "rubber block, face " << face << ": deceleration " << decel << " vs mu g "
              << mu * g << " (" << 100 * (decel / (mu * g) - 1) << " %), " << c.active() << " of "
              << slaves.size() << " slaves in contact, penetration " << c.max_penetration()
              << " mm, friction work " << ef2 - ef1 << " vs KE loss " << ke1 - ke2
              << ", energy error " << model.energies().relative_error() << "\n";
    CHECK(decel == Approx(mu * g).epsilon(0.02));
    CHECK(c.max_penetration() < 0.01 * t);
    CHECK(ef2 - ef1 > 0.9 * (ke1 - ke2));  // friction takes (nearly) all of the kinetic energy lost
    CHECK(ef2 - ef1 < ke1 - ke2);
    CHECK(model.energies().relative_error() < 0.01);
  }
}

TEST_CASE("node dropped on the 1.6 mm plate at 67.5 m/s penetrates < 5 % of the thickness",
          "[contact][penetration]") {
  // Slave node mass of a 2.5 mm rubber element of the ribbon: 1.02e-3 x 0.737 x 2.5^3 / ... ~ 0.012
  // g.
  const double t = 1.6, m = 0.012, v = 67.5;
  auto drop = [&](PenaltySide side, double k_slave, double tssfac) {
    Model model({.tssfac = tssfac});
    Plate plate = add_plate(model.nodes(), {.nx = 10, .ny = 10, .lx = 65.0, .ly = 65.0});
    Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                           {.thickness = t});
    clamp(model, sh, plate.boundary());
    NodeSet node{model.nodes().add(32.5 + 1.3, 32.5 - 2.1, 0.5 * t + 0.2)};
    model.add_set(std::make_unique<test::PointMasses>(node, m, std::array<double, 3>{0, 0, 0}));
    auto& c = model.add_set(std::make_unique<NodeToSurfaceContact>(
        "contact", node, std::vector<double>{k_slave}, shell_master_surface(sh.set),
        ContactOptions{.side = side}));
    model.set_initial_velocity(node, {0, 0, -v});
    double e_normal_max = 0;
    model.run(0.1, Output::every_steps(1),
              [&](Model&) { e_normal_max = std::max(e_normal_max, c.normal_energy()); });
    struct R {
      double pen, vz, e_normal_end, e_normal_max, err, ke0;
    };
    return R{c.max_penetration_ratio(),
             model.nodes().v[2][node[0]],
             c.normal_energy(),
             e_normal_max,
             model.energies().relative_error(),
             0.5 * m * v * v};
  };
  // Rubber slave stiffness of 7.2: K A^2 / V = 936.9 x 6.25^2 / 10.31 / ... -> 355 N/mm after
  // SLSFAC 0.1.
  const double k_rubber = 3550.0;
  const auto master = drop(PenaltySide::master, k_rubber, 0.45);
  const auto soft = drop(PenaltySide::min, k_rubber, 0.45);
  const auto master09 = drop(PenaltySide::master, k_rubber, 0.9);
  std::cout << "TSSFAC 0.9: pen/t " << master09.pen << ", rebound " << master09.vz
            << ", normal energy end " << master09.e_normal_end << "\n";
  std::cout << "node drop 67.5 m/s: penetration / t = " << master.pen << " (master penalty), "
            << soft.pen << " (min = rubber slave penalty)\n";
  INFO("master: pen/t " << master.pen << ", rebound vz " << master.vz << ", normal energy max "
                        << master.e_normal_max << " end " << master.e_normal_end << ", balance "
                        << master.err);
  CHECK(master.pen < 0.05);
  CHECK(master.vz > 0.0);                          // rebounded
  CHECK(master.e_normal_max > 0.05 * master.ke0);  // the spring really worked
  // No energy created at the paper's TSSFAC 0.45 (at 0.9 the spring, 2 sqrt(m/k) = 1.2 us vs a
  // 1.07 us step, is barely resolved and the node rebounds faster than it came: see the output).
  CHECK(master.vz <= v);
  CHECK(master.err < 0.01);
  // The softer rubber-side penalty penetrates much deeper (why the default matters, 10.3).
  CHECK(soft.pen > 3.0 * master.pen);
}

TEST_CASE(
    "a node dropped exactly over a convex edge between two segments is caught, not let through",
    "[contact][penetration]") {
  // Regression (section 8 full-scale case, docs/validation-plate-impact.md): a slave over a convex
  // edge - here a ridge of 2 deg per side along the node row x = 32.5 mm, held rigid - projects
  // just outside both segments. Before the gap fallback it got no contact, sank into the shell
  // and was pushed out 0.76 mm deep in the fragment run; here it fell through the 1.6 mm plate.
  // Beyond the plate's free border (x < 0) there is no segment to fall back to: no contact.
  const double t = 1.6, m = 0.012, v = 67.5, xr = 32.5,
               rise = 6.5 * std::tan(2.0 * 3.14159265358979 / 180.0);
  auto drop = [&](double x0) {
    Model model({.tssfac = 0.45});
    Plate plate = add_plate(model.nodes(), {.nx = 10, .ny = 10, .lx = 65.0, .ly = 65.0});
    Nodes& n = model.nodes();
    for (Index i : plate.all_nodes())
      if (std::abs(n.X[0][i] - xr) < 1e-9) n.X[2][i] = n.x[2][i] = rise;
    Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                           {.thickness = t});
    clamp(model, sh, plate.all_nodes());  // a rigid support: the test is about the search
    const double z0 = (x0 == xr ? rise : 0.0) + 0.5 * t + 0.2;
    NodeSet node{n.add(x0, 32.5 - 2.1, z0)};
    model.add_set(std::make_unique<test::PointMasses>(node, m, std::array<double, 3>{0, 0, 0}));
    auto& c = model.add_set(std::make_unique<NodeToSurfaceContact>(
        "contact", node, std::vector<double>{}, shell_master_surface(sh.set),
        ContactOptions{.side = PenaltySide::master}));
    model.set_initial_velocity(node, {0, 0, -v});
    model.run(0.1);
    struct R {
      double pen, vz, z;
      long gaps;
    };
    return R{c.max_penetration_ratio(), model.nodes().v[2][node[0]], model.nodes().x[2][node[0]],
             c.gap_contacts()};
  };
  const auto ridge = drop(xr);
  INFO("over the ridge: pen/t " << ridge.pen << ", vz " << ridge.vz << ", z " << ridge.z
                                << ", gap contacts " << ridge.gaps);
  CHECK(ridge.gaps > 0);    // found through the fallback only
  CHECK(ridge.vz > 0.0);    // rebounded
  CHECK(ridge.z > rise);    // above the plate
  CHECK(ridge.pen < 0.05);  // as on a flat plate (test above)
  const auto outside = drop(-0.5);
  CHECK(outside.gaps == 0);
  CHECK(outside.vz == Approx(-v));  // fell past the free border untouched
}

TEST_CASE("friction update: stick inside the cone, slide on it, old force rotated",
          "[contact][friction]") {
  // Exact binary fractions except 0.1: 1e-15 relative covers the round-off of a few products.
  const double nn[3] = {0, 0, 1}, vt[3] = {1, 0, 0}, none[3] = {0, 0, 0};
  const double k = 2.0, dt = 0.1;
  const FrictionUpdate stick = update_friction(none, nn, vt, k, dt, 1.0);
  CHECK(stick.sticking);
  CHECK(stick.force[0] == Approx(-0.2).epsilon(1e-15));
  CHECK(stick.force[1] == 0.0);
  CHECK(stick.force[2] == 0.0);
  CHECK(stick.work == Approx(0.5 * -0.2 * 1.0 * dt).epsilon(1e-15));

  const FrictionUpdate slip = update_friction(none, nn, vt, k, dt, 0.05);
  CHECK_FALSE(slip.sticking);
  CHECK(slip.force[0] == Approx(-0.05).epsilon(1e-15));
  CHECK(slip.work == Approx(0.5 * -0.05 * 1.0 * dt).epsilon(1e-15));

  // |ft_old| = 0.5 with a normal part 0.4: rotated onto e_x, length 0.5; capped at 0.25.
  const double old[3] = {0.3, 0.0, 0.4};
  const FrictionUpdate turned = update_friction(old, nn, none, k, dt, 1.0);
  CHECK(turned.sticking);
  CHECK(turned.rotated[0] == Approx(0.5).epsilon(1e-15));
  CHECK(turned.rotated[2] == Approx(0.0).margin(1e-16));
  CHECK(turned.force[0] == Approx(0.5).epsilon(1e-15));
  const FrictionUpdate capped = update_friction(old, nn, none, k, dt, 0.25);
  CHECK_FALSE(capped.sticking);
  CHECK(capped.force[0] == Approx(0.25).epsilon(1e-15));
  CHECK(capped.work == 0.0);  // no relative motion
}
