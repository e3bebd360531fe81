// Energy balance of a vibrating clamped plate (docs/theory.md 6.5): no damping, initial
// velocity field, translational + rotational kinetic, internal and hourglass energies must
// balance the initial kinetic energy within 1 % over several periods, elastic and
// elastic-plastic; the run uses the default TSSFAC 0.9 with the membrane step (the scaled
// rotary inertia must not destabilise it). Also times the kernel per element-cycle (label bench).
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

using namespace calib::fe;

namespace {

struct Run {
  double max_error = 0.0, max_energy = 0.0, ke0 = 0.0, min_ke = 1e300, rot_ke_max = 0.0, hg = 0.0,
         internal = 0.0, ep = 0.0;
};

Run vibrate(double v0, double t_end) {
  const double a = 100.0;
  const int n = 20;
  Model model;
  Plate plate = add_plate(model.nodes(), {.nx = n, .ny = n, .lx = a, .ly = a});
  Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                         {.thickness = 1.6});
  clamp(model, sh, plate.boundary());
  auto& nd = model.nodes();
  for (Index i : plate.all_nodes()) {
    const double X = nd.X[0][i], Y = nd.X[1][i];
    nd.v[2][i] = v0 * std::sin(std::numbers::pi * X / a) * std::sin(std::numbers::pi * Y / a);
    nd.v[0][i] = 0.1 * v0 * std::sin(2 * std::numbers::pi * X / a) *
                 std::sin(std::numbers::pi * Y / a);  // some membrane too
  }
  for (Index i : plate.boundary())
    for (int d = 0; d < 3; ++d) nd.v[d][i] = 0.0;
  Run r;
  model.run(t_end, Output::every_steps(1), [&](Model& m) {
    const auto& E = m.energies();
    if (m.steps() == 0) r.ke0 = E.kinetic;
    r.max_energy = std::max(r.max_energy, std::max(E.kinetic, std::abs(E.initial)));
    if (m.steps() > 0) {
      r.max_error = std::max(r.max_error, std::abs(E.balance_error()));
      r.min_ke = std::min(r.min_ke, E.kinetic);
    }
    r.rot_ke_max = std::max(r.rot_ke_max, sh.rotations.kinetic_energy());
  });
  r.hg = sh.set.hourglass_energy();
  r.internal = sh.set.internal_energy();
  for (std::size_t e = 0; e < sh.set.size(); ++e)
    r.ep = std::max(r.ep, sh.set.surface_plastic_strain(static_cast<Index>(e), 1));
  return r;
}

}  // namespace

TEST_CASE("vibrating clamped plate: energy balance within 1 %", "[shell][energy]") {
  SECTION("elastic") {
    const Run r = vibrate(0.5, 3.0);  // 0.5 m/s, ~ 2 periods of the fundamental mode
    INFO("max |balance error| " << r.max_error << " of " << r.ke0 << " mJ; min KE " << r.min_ke
                                << "; rotary KE max " << r.rot_ke_max << "; hourglass " << r.hg);
    CHECK(r.ep == 0.0);
    CHECK(r.min_ke < 0.2 * r.ke0);  // energy really went into strain and back
    CHECK(r.max_error < 0.01 * r.ke0);
    CHECK(r.rot_ke_max > 0.0);
    CHECK(std::abs(r.hg) < 0.05 * r.ke0);
  }
  SECTION("elastic-plastic (Table 2)") {
    const Run r = vibrate(25.0, 2.0);
    INFO("max |balance error| " << r.max_error << " of " << r.ke0 << " mJ; plastic strain " << r.ep
                                << "; hourglass " << r.hg);
    CHECK(r.ep > 0.005);
    CHECK(r.max_error < 0.01 * r.ke0);
    CHECK(std::abs(r.hg) < 0.05 * r.internal);
  }
}

TEST_CASE("shell kernel cost per element-cycle", "[shell][bench]") {
  Model model;
  Plate plate = add_plate(model.nodes(), {.nx = 40, .ny = 40, .lx = 260, .ly = 260});
  Shells sh = add_shells(model, "plate", plate.quads, calib::models::paper_plate_material(),
                         {.thickness = 1.6});
  auto& nd = model.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i)
    nd.v[2][i] = 1.0 * std::sin(0.05 * static_cast<double>(i));
  model.initialize();
  const int reps = 200;
  EnergyIncrement de;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < reps; ++k) sh.set.add_forces(nd, 0.0, 1e-4, de);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double us = 1e6 * s / (reps * static_cast<double>(sh.set.size()));
  std::cout << "shell kernel: " << us
            << " us per element-cycle (1600 elements, 5 points, elastic)\n";
  // A timing is printed, not asserted (ctest label bench, tests/fe/CMakeLists.txt). What is
  // asserted is what the timed calls must have computed: internal forces of a free plate are
  // self-equilibrated, so each translational component sums to zero over the nodes (to the
  // round-off of the 200 accumulated cycles). The velocity field is transverse, so the forces
  // are too (z; the flat plate's in-plane forces are second order and here exactly zero).
  for (int d = 0; d < 3; ++d) {
    double sum = 0.0, size = 0.0;
    for (std::size_t i = 0; i < nd.size(); ++i) sum += nd.f[d][i], size += std::abs(nd.f[d][i]);
    CAPTURE(d, sum, size);
    if (d == 2) CHECK(size > 0.0);
    CHECK(std::abs(sum) <= 1e-10 * size);
  }
}
