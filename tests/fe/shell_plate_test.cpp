// Clamped square plate under uniform pressure, small deflection, against the classical
// Kirchhoff solution w_c = 0.00126 q a^4 / D (nu = 0.3; Timoshenko & Woinowsky-Krieger,
// Theory of Plates and Shells, 2nd ed., Table 35), by dynamic relaxation (mass-proportional
// damping on translations and rotations, slow smooth pressure ramp). Also: lumped mass and the
// shell stable step of docs/theory.md 6.3 (ISDO 0 / 1).
#include "calib/fe/model.hpp"
#include "calib/fe/shell.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace calib::fe;

namespace {

calib::models::J2Material elastic_aluminium(double nu = 0.3) {
  // One-point table far above any stress reached: elastic.
  return {72.0e3, nu, 2.7e-3, {{0.0}, {1.0e9}}};
}

}  // namespace

TEST_CASE("clamped square plate under uniform pressure matches 0.00126 q a^4 / D within 3 %",
          "[shell][plate]") {
  const double a = 100.0, t = 1.0, E = 72.0e3, nu = 0.3;
  const double D = E * t * t * t / (12.0 * (1.0 - nu * nu));
  const double w_ref = 0.01 * t;  // small deflection: w / t = 0.01
  const double q = w_ref * D / (0.00126 * a * a * a * a);
  const int n = 24;
  Model model;
  Plate plate = add_plate(model.nodes(), {.nx = n, .ny = n, .lx = a, .ly = a});
  Shells sh = add_shells(model, "plate", plate.quads, elastic_aluminium(nu), {.thickness = t});
  clamp(model, sh, plate.boundary());
  // Fundamental circular frequency of the clamped plate: 35.99 / a^2 sqrt(D / (rho t)).
  const double omega = 35.99 / (a * a) * std::sqrt(D / (2.7e-3 * t));
  const double c = 1.4 * omega;  // damping ratio 0.7 on the fundamental mode
  model.options().mass_damping = c;
  sh.rotations.set_damping(c);
  const double t_ramp = 2.0 * 2.0 * std::numbers::pi / omega;
  sh.set.set_pressure([=](double time) {
    if (time >= t_ramp) return q;
    return q * 0.5 * (1.0 - std::cos(std::numbers::pi * time / t_ramp));
  });
  const auto st = model.run(t_ramp + 6.0 * 2.0 * std::numbers::pi / omega);
  const double wc = model.nodes().x[2][plate.node(n / 2, n / 2)];
  INFO("w_c = " << wc << " mm, reference " << w_ref << " mm, steps " << st.steps << ", hourglass "
                << sh.set.hourglass_energy() << " mJ, internal " << sh.set.internal_energy()
                << " mJ");
  CHECK(std::abs(wc / w_ref - 1.0) < 0.03);
  // Symmetry of the solution (quarter points agree).
  const double w1 = model.nodes().x[2][plate.node(n / 4, n / 2)],
               w2 = model.nodes().x[2][plate.node(n / 2, n / 4)];
  CHECK(std::abs(w1 - w2) < 1e-3 * std::abs(wc));
  // Static equilibrium: the clamped edges carry the whole load q a^2.
  CHECK(model.reaction(plate.boundary())[2] == Approx(-q * a * a).epsilon(0.01));
  // Hourglass energy is a small part of the strain energy.
  CHECK(std::abs(sh.set.hourglass_energy()) < 0.05 * sh.set.internal_energy());
}

TEST_CASE("shell lumped mass and stable step (ISDO 0 and 1)", "[shell][timestep]") {
  const double E = 72.0e3, nu = 0.33, rho = 2.7e-3, t = 1.6;
  for (int isdo : {0, 1}) {
    Model model;
    Plate plate = add_plate(model.nodes(), {.nx = 4, .ny = 2, .lx = 26.0, .ly = 13.0});
    Shells sh = add_shells(model, "p", plate.quads, {E, nu, rho, {{0.0}, {276.0}}},
                           {.thickness = t, .isdo = isdo});
    model.initialize();
    CHECK(model.total_mass() == Approx(rho * t * 26.0 * 13.0).epsilon(1e-12));
    const double c = std::sqrt(E / (rho * (1 - nu * nu)));
    // 6.5 mm squares: L_s = A / side = 6.5 (ISDO 0), A / diagonal = 6.5 / sqrt 2 (ISDO 1).
    const double Ls = isdo == 0 ? 6.5 : 6.5 / std::sqrt(2.0);
    CHECK(sh.set.stable_dt(model.nodes()) == Approx(Ls / c).epsilon(1e-12));
    // docs/theory.md 6.3: 1.19 us (ISDO 0), 0.84 us (ISDO 1) for the paper's mesh.
    CHECK(sh.set.stable_dt(model.nodes()) * 1e3 == Approx(isdo == 0 ? 1.19 : 0.84).margin(0.01));
  }
}
