// CableSet (calib/fe/cable.hpp): forces, mass, stable step, energy and the diagonal-grid builder
// against hand formulas (docs/theory.md 3.1-3.3) and a closed-form two-mass motion.
#include "calib/fe/cable.hpp"
#include "cords_harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace calib::fe;

namespace {
using cords_test::kA;
using cords_test::kE;
using cords_test::kRho;

// ni x nj square grid in the xy plane, spacing h; node (i, j) = j * ni + i.
Nodes grid(int ni, int nj, double h) {
  Nodes n;
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) n.add(i * h, j * h, 0.0);
  return n;
}

void stretch(Nodes& n, double lx, double ly) {
  for (std::size_t i = 0; i < n.size(); ++i) {
    n.x[0][i] = lx * n.X[0][i];
    n.x[1][i] = ly * n.X[1][i];
  }
}
}  // namespace

TEST_CASE("single cord: E A strain in tension along the cord, nothing in compression",
          "[cords][cable]") {
  const double th = 0.4, L0 = 7.0;
  Nodes n;
  n.add(1.0, 2.0, 3.0);
  n.add(1.0 + L0 * std::cos(th), 2.0 + L0 * std::sin(th), 3.0);
  CableSet c("c", {kE, kA}, kRho);
  c.add(n, 0, 1);
  for (double eps : {0.05, 0.3, -0.1}) {
    n.x[0][1] = 1.0 + (1 + eps) * L0 * std::cos(th);
    n.x[1][1] = 2.0 + (1 + eps) * L0 * std::sin(th);
    for (auto& f : n.f) std::fill(f.begin(), f.end(), 0.0);
    EnergyIncrement de;
    c.add_forces(n, 0.0, 1.0, de);
    const double F = eps > 0 ? kE * kA * eps : 0.0;
    CHECK(c.force(0) == Approx(F).epsilon(1e-12).margin(1e-300));
    CHECK(c.strain(0) == Approx(eps).epsilon(1e-12));
    CHECK(n.f[0][0] == Approx(F * std::cos(th)).epsilon(1e-12).margin(1e-300));
    CHECK(n.f[1][0] == Approx(F * std::sin(th)).epsilon(1e-12).margin(1e-300));
    CHECK(n.f[0][1] == Approx(-F * std::cos(th)).epsilon(1e-12).margin(1e-300));
    CHECK(n.f[1][1] == Approx(-F * std::sin(th)).epsilon(1e-12).margin(1e-300));
    CHECK(n.f[2][0] == 0.0);
  }
}

TEST_CASE(
    "cord grid: diagonal family at atan(1/3), E A strain under uniaxial stretch, zero in "
    "compression",
    "[cords][cable]") {
  const int ni = 31, nj = 9, k = 3;
  const double h = 2.5;
  Nodes n = grid(ni, nj, h);
  CableSet c("cords", {kE, kA}, kRho);
  const auto added = add_diagonal_cords(c, n, {.ni = ni, .nj = nj, .k = k},
                                        [&](int i, int j) { return j * ni + i; });
  CHECK(added == static_cast<std::size_t>((ni - k) * (nj - 1)));
  const double th = diagonal_cord_angle(h, h, k);
  CHECK(th * 180 / std::numbers::pi == Approx(18.4349488).epsilon(1e-8));
  for (std::size_t e = 0; e < c.size(); ++e)
    CHECK(c.reference_length(e) == Approx(std::sqrt(10.0) * h).epsilon(1e-14));

  std::vector<char> right(n.size(), 0);
  for (int j = 0; j < nj; ++j) right[j * ni + ni - 1] = 1;

  for (double lx : {1.1, 1.35, 0.9}) {
    stretch(n, lx, 1.0);
    for (auto& f : n.f) std::fill(f.begin(), f.end(), 0.0);
    EnergyIncrement de;
    c.add_forces(n, 0.0, 1.0, de);
    // A cord at th in a stretch (lx, 1) has L/L0 = sqrt(lx^2 cos^2 + sin^2).
    const double ratio =
        std::sqrt(lx * lx * std::cos(th) * std::cos(th) + std::sin(th) * std::sin(th));
    const double F = std::max(kE * kA * (ratio - 1.0), 0.0);
    for (std::size_t e = 0; e < c.size(); ++e)
      CHECK(c.force(e) == Approx(F).epsilon(1e-12).margin(1e-300));
    // nj-1 cords end on the right face; each pulls it back by F cos(th') (th' the stretched angle).
    const double cos_now = lx * std::cos(th) / ratio;
    CHECK(c.force_on_nodes(n, right, 0) ==
          Approx(-(nj - 1) * F * cos_now).epsilon(1e-12).margin(1e-300));
    double fsum = 0.0;
    for (int j = 0; j < nj; ++j) fsum += n.f[0][j * ni + ni - 1];
    CHECK(fsum == Approx(-(nj - 1) * F * cos_now).epsilon(1e-12).margin(1e-300));
    if (lx < 1.0) CHECK(F == 0.0);
  }

  // Mirror family and stride: same count mirrored; stride 2 keeps the lines with even label.
  CableSet m("m", {kE, kA}, kRho), s("s", {kE, kA}, kRho);
  CHECK(add_diagonal_cords(m, n, {.ni = ni, .nj = nj, .k = k, .mirror = true},
                           [&](int i, int j) { return j * ni + i; }) == added);
  const auto every2 = add_diagonal_cords(s, n, {.ni = ni, .nj = nj, .k = k, .stride = 2},
                                         [&](int i, int j) { return j * ni + i; });
  std::size_t expect = 0;
  for (int j = 0; j + 1 < nj; ++j)
    for (int i = 0; i + k < ni; ++i) expect += ((i - k * j) % 2 + 2) % 2 == 0;
  CHECK(every2 == expect);
}

TEST_CASE("cable mass rho CA L0 half/half and stable step 2 sqrt(m1 m2/((m1+m2)K))",
          "[cords][cable]") {
  Nodes n;
  n.add(0, 0, 0);
  n.add(3, 4, 0);   // L0 = 5
  n.add(3, 4, 12);  // L0 = 12 to node 1
  CableSet c("c", {kE, kA}, kRho);
  c.add(n, 0, 1);
  c.add(n, 1, 2);
  std::vector<double> m(3, 0.0);
  c.add_mass(m);
  CHECK(m[0] == Approx(0.5 * kRho * kA * 5).epsilon(1e-15));
  CHECK(m[1] == Approx(0.5 * kRho * kA * 17).epsilon(1e-15));
  CHECK(m[2] == Approx(0.5 * kRho * kA * 12).epsilon(1e-15));
  CHECK(c.total_mass() == Approx(kRho * kA * 17).epsilon(1e-15));
  // Total lumped mass (as if solids added to it): the step uses it, not the cable's own share.
  n.m = {7e-3, 2e-3, 5e-3};
  const double K1 = kE * kA / 5, K2 = kE * kA / 12;
  const double dt1 = 2 * std::sqrt(7e-3 * 2e-3 / (9e-3 * K1)),
               dt2 = 2 * std::sqrt(2e-3 * 5e-3 / (7e-3 * K2));
  CHECK(c.stable_dt(n) == Approx(std::min(dt1, dt2)).epsilon(1e-14));
  // The paper's cord (3.3): L0 = 7.906, K = 94.9 N/mm, nodal masses 7.0e-3 g -> about 12 us.
  Nodes p;
  p.add(0, 0, 0);
  p.add(7.5, 2.5, 0);
  CableSet q("q", {kE, kA}, kRho);
  q.add(p, 0, 1);
  p.m = {7.0e-3, 7.0e-3};
  CHECK(q.stable_dt(p) * 1e3 == Approx(12.15).epsilon(2e-3));  // microseconds
  // A zero-mass (embedded) end is left to EmbeddedCords.
  p.m = {7.0e-3, 0.0};
  CHECK(q.stable_dt(p) == 1e300);
}

TEST_CASE("two masses on a stretched cord: release time, separation speed, energy",
          "[cords][cable]") {
  // Closed form: relative stretch u(t) = u0 cos(w t), w^2 = K (1/m1 + 1/m2), while in tension;
  // slack at t = pi/(2w), after which the relative speed stays u0 w. Cord mass neglected: the
  // node masses below are 1e4 times the cord's.
  const double L0 = 10.0, u0 = 0.5, m1 = 2e-2, m2 = 3e-2;
  Nodes n;
  n.add(0, 0, 0);
  n.add(L0, 0, 0);
  n.x[0][1] = L0 + u0;
  CableSet c("c", {kE, kA}, 1e-12);
  c.add(n, 0, 1);
  cords_test::Harness run{n, {&c}, {}};
  run.init_mass();
  n.m[0] += m1, n.m[1] += m2;
  const double K = kE * kA / L0, w = std::sqrt(K * (1 / n.m[0] + 1 / n.m[1]));
  const double dt = 0.01 * c.stable_dt(n);
  const double E0 = 0.5 * K * u0 * u0;
  double t_slack = -1, max_err = 0, ke_prev = 0;
  for (int s = 0; s < 20000 && run.t < 2.0 * std::numbers::pi / w; ++s) {
    run.step(dt);
    if (t_slack < 0 && c.force(0) == 0.0) t_slack = run.t - dt;  // force evaluated at t - dt
    // Balance with the kinetic energy at the half step (central differences): O(dt^2).
    // The first add_forces books the initial stretch (trapezoid from L0, exact for a linear
    // cord), so KE + IE = E0 from then on.
    // KE at the integer step = mean of the half steps around it (O(dt^2), like IE).
    const double ke = run.kinetic_energy();
    if (s > 0)
      max_err = std::max(max_err, std::abs(0.5 * (ke_prev + ke) + c.internal_energy() - E0));
    ke_prev = ke;
  }
  CHECK(t_slack == Approx(std::numbers::pi / (2 * w)).epsilon(0.01));
  const double vrel = n.v[0][1] - n.v[0][0];
  CHECK(vrel == Approx(-u0 * w).epsilon(1e-3));  // approaching: the nodes were pulled together
  // Slack: the strain energy is returned up to the trapezoid's error in the step that crosses
  // the kink, at most 1/2 K (v dt)^2 with v = u0 w.
  CHECK(std::abs(c.internal_energy()) <= 0.5 * K * std::pow(u0 * w * dt, 2));
  CHECK(c.strain_energy() == 0.0);
  CHECK(run.kinetic_energy() == Approx(E0).epsilon(1e-3));
  c.reset_history();  // back to the reference state: the next step books the stretch from L0
  CHECK(c.internal_energy() == 0.0);
  CHECK(c.length(0) == L0);
  CHECK(max_err / E0 < 1e-3);
}
