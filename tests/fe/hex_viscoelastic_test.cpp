// The Prony history in HexSet (calib/fe/hex8_kernel.hpp stress_pieces_viscous; docs/theory.md
// 1.9) on one hex moved through prescribed homogeneous deformations, no dynamics:
//   * the kernel's nodal forces equal the Eigen reference path (internal_forces), which reads
//     the committed history, at every step;
//   * the element Cauchy stress (element_cauchy) equals the material point's
//     (models/viscoelastic_point.hpp, same diagonal stretch history) at every step;
//   * objectivity: the same stretch history under a superposed rotation Q(t) gives Q sigma Q^T;
//   * a probe (Lanczos, output) does not advance the history.
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"
#include "fe_test_util.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/viscoelastic_point.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace calib;
using namespace calib::fe;

namespace {

const auto kLaw = models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);

models::PronySeries<double> two_terms() {
  models::PronySeries<double> p;
  p.n = 2;
  p.g = {0.3, 0.2, 0, 0};
  p.tau = {0.05, 1.0, 1, 1};  // ms
  return p;
}

// Stretches at time t (ms) of the prescribed history: a ramp to (1.6, 0.85, 0.75) in 0.2 ms,
// then a hold.
std::array<double, 3> stretches(double t) {
  const double r = std::min(t / 0.2, 1.0);
  return {1.0 + 0.6 * r, 1.0 - 0.15 * r, 1.0 - 0.25 * r};
}

// Rotation about (1, 2, 3) / |.| by angle 2 t (rad per ms).
models::Mat3<double> rotation(double t) {
  Eigen::Vector3d axis(1.0, 2.0, 3.0);
  return Eigen::AngleAxisd(2.0 * t, axis.normalized()).toRotationMatrix();
}

void place(Nodes& nodes, const models::Mat3<double>& F) {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::Vector3d X(nodes.X[0][i], nodes.X[1][i], nodes.X[2][i]);
    const Eigen::Vector3d x = F * X;
    for (int d = 0; d < 3; ++d) nodes.x[d][i] = x[d];
  }
}

void advance(HexSet& set, Nodes& nodes, double t) {
  test::zero_forces(nodes);
  EnergyIncrement de;
  set.add_forces(nodes, t, 0.0, de);
}

}  // namespace

TEST_CASE("Prony hex: kernel = reference path, Cauchy = material point, objective",
          "[fe][hex][prony]") {
  Nodes a, b;
  auto ba = add_block(a, {.nx = 1, .ny = 1, .nz = 1});
  auto bb = add_block(b, {.nx = 1, .ny = 1, .nz = 1});
  HexSet plain("plain", a, ba.hexes, kLaw, 1e-3), turned("turned", b, bb.hexes, kLaw, 1e-3);
  plain.set_prony(two_terms());
  turned.set_prony(two_terms());
  const auto p = two_terms();

  models::detail::DiagHistory<double> hist, next;
  double worst_force = 0.0, worst_point = 0.0, worst_objective = 0.0;
  const double dt = 0.002;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * dt;
    const auto l = stretches(t);
    const models::Mat3<double> U = models::diag_stretch(l[0], l[1], l[2]);
    place(a, U);
    place(b, rotation(t) * U);
    advance(plain, a, t);
    advance(turned, b, t);

    // Kernel vs the Eigen path with the committed history.
    std::array<std::vector<double>, 3> fk, fr;
    for (int d = 0; d < 3; ++d) {
      fk[d] = a.f[d];
      for (double& x : fk[d]) x = -x;
      fr[d].assign(a.size(), 0.0);
    }
    plain.internal_forces(a, fr);
    const double fmax = test::max_abs(fk);
    for (int d = 0; d < 3 && k > 0; ++d)  // k = 0: F = I, no stress, round-off only
      for (std::size_t i = 0; i < a.size(); ++i)
        worst_force = std::max(worst_force, std::abs(fk[d][i] - fr[d][i]) / fmax);

    // Cauchy stress vs the material point (same diagonal history, same update).
    const auto S = models::detail::viscous_state(
        kLaw, p, models::detail::Diag<double>{l[0], l[1], l[2]}, k == 0 ? 0.0 : dt, hist, next);
    hist = next;
    const double J = l[0] * l[1] * l[2];
    const auto sig = plain.element_cauchy(a)[0];
    double smax = 0.0;
    for (int i = 0; i < 3; ++i) smax = std::max(smax, std::abs(l[i] * l[i] * S[i] / J));
    for (int i = 0; i < 3; ++i)
      worst_point = std::max(worst_point, std::abs(sig[i] - l[i] * l[i] * S[i] / J) / smax);
    for (int i = 3; i < 6; ++i) worst_point = std::max(worst_point, std::abs(sig[i]) / smax);

    // Objectivity: sigma(Q F) = Q sigma(F) Q^T.
    const auto st = turned.element_cauchy(b)[0];
    models::Mat3<double> s0, s1;
    s0 << sig[0], sig[3], sig[5], sig[3], sig[1], sig[4], sig[5], sig[4], sig[2];
    s1 << st[0], st[3], st[5], st[3], st[1], st[4], st[5], st[4], st[2];
    const models::Mat3<double> Q = rotation(t);
    worst_objective =
        std::max(worst_objective, (Q * s0 * Q.transpose() - s1).cwiseAbs().maxCoeff() / smax);
  }
  INFO("kernel vs reference " << worst_force << ", element vs point " << worst_point
                              << ", objectivity " << worst_objective);
  // Round-off: both paths evaluate the same formulas (1e-10 of the largest value).
  CHECK(worst_force < 1e-10);
  CHECK(worst_point < 1e-10);
  CHECK(worst_objective < 1e-10);
  // The history did relax: at the end the deviatoric stress sigma_11 - sigma_22 is below the
  // instantaneous one by > 20 % (g_inf = 0.5; the pressure, elastic, is the same).
  const auto l = stretches(0.6);
  const auto S0 = models::detail::diag_pk2(kLaw, models::detail::Diag<double>{l[0], l[1], l[2]});
  const auto sig = plain.element_cauchy(a)[0];
  CHECK(sig[0] - sig[1] < 0.8 * (l[0] * l[0] * S0[0] - l[1] * l[1] * S0[1]) / (l[0] * l[1] * l[2]));
}

TEST_CASE("Prony hex: a probe does not advance the history", "[fe][hex][prony]") {
  Nodes a;
  auto blk = add_block(a, {.nx = 1, .ny = 1, .nz = 1});
  HexSet set("one", a, blk.hexes, kLaw, 1e-3);
  set.set_prony(two_terms());
  place(a, models::diag_stretch(1.3, 0.9, 0.9));
  advance(set, a, 0.0);
  advance(set, a, 0.1);
  const auto s1 = set.element_cauchy(a)[0];
  double e = 0.0;
  set.lanczos_critical_step(a, e);  // probes the kernel at perturbed states
  CHECK(set.element_cauchy(a)[0] == s1);
  advance(set, a, 0.2);  // a real step relaxes further
  CHECK(set.element_cauchy(a)[0][0] < s1[0]);
}
