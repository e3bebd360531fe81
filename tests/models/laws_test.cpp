// Mooney-Rivlin laws (docs/theory.md 1.2, 1.3, 1.5) against independent references:
// finite differences of the energy and of the stress, push-forward identities, rotations,
// and the small-strain moduli stated in 1.2 / 1.5.
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/tangent.hpp"
#include "tests/models/models_test_util.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

using namespace calib::models;
using M3 = Mat3<double>;

namespace {

// Seeded deformation gradients: random F = I + 0.35 * U(-1,1) (kept if det F > 0.4, so both
// large distortion and up to ~+-60% volume change occur), plus a simple shear and a diagonal
// stretch so that pure shear and principal states are always covered.
std::vector<M3> sample_F() {
  std::vector<M3> out = models_test::random_deformations(20070647u, 8, 0.35, 0.4);
  M3 shear = M3::Identity();
  shear(0, 1) = 0.7;  // simple shear, J = 1
  out.push_back(shear);
  out.push_back(diag_stretch(1.6, 0.8, 0.85));
  return out;
}

using models_test::max_abs;

// S = 2 dW/dC by central differences on the symmetric C: perturbing C_kk by h changes W by
// S_kk h / 2; perturbing C_kl = C_lk together by h changes W by S_kl h.
template <class Law> M3 pk2_by_fd(const Law& law, const M3& C, double h) {
  M3 S;
  for (int k = 0; k < 3; ++k)
    for (int l = k; l < 3; ++l) {
      M3 Cp = C, Cm = C;
      Cp(k, l) += h;
      Cm(k, l) -= h;
      if (k != l) {
        Cp(l, k) += h;
        Cm(l, k) -= h;
      }
      const double dW = (law.energy(Cp) - law.energy(Cm)) / (2.0 * h);
      S(k, l) = S(l, k) = (k == l) ? 2.0 * dW : dW;
    }
  return S;
}

// D = dS/dE (Voigt, engineering shears) by central differences of pk2, same perturbation
// convention as tangent_by_jet: normal dC_kk = 2 dE, shear dC_kl = dC_lk = d gamma.
template <class Law> Mat6<double> tangent_by_fd(const Law& law, const M3& C, double h) {
  Mat6<double> D;
  for (int q = 0; q < 6; ++q) {
    const int k = kVoigtPairs[q][0], l = kVoigtPairs[q][1];
    M3 dC = M3::Zero();
    if (k == l)
      dC(k, k) = 2.0;
    else
      dC(k, l) = dC(l, k) = 1.0;
    const Vec6<double> Sp = to_voigt_stress(law.pk2(C + h * dC));
    const Vec6<double> Sm = to_voigt_stress(law.pk2(C - h * dC));
    D.col(q) = (Sp - Sm) / (2.0 * h);
  }
  return D;
}

struct Laws {
  MooneyRivlin027<double> m027_paper{0.5, 4.2, 0.495};
  MooneyRivlin027<double> m027_soft{-0.3, 6.9, 0.3};  // negative C10, low PR: D is small here
  MooneyRivlinSplit<double> split_paper = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  MooneyRivlinSplit<double> split_soft = MooneyRivlinSplit<double>::from_nu(1.1, -0.2, 0.3);
};

}  // namespace

// Tolerance 1e-6 relative (to max|S|): the central difference has truncation ~h^2 |W'''| and
// round-off ~eps |W| / h; with h = 1e-5 both are ~1e-9 relative here, so 1e-6 leaves three
// decades of margin yet catches any wrong term (a sign or factor error is O(1)).
TEST_CASE("PK2 equals 2 dW/dC by central differences, both MR forms", "[models][laws]") {
  const Laws L;
  double worst = 0.0;
  auto check = [&](const auto& law, const char* name) {
    for (const M3& F : sample_F()) {
      const M3 C = F.transpose() * F;
      const M3 S = law.pk2(C);
      const M3 Sfd = pk2_by_fd(law, C, 1e-5);
      const double rel = max_abs(S - Sfd) / max_abs(S);
      worst = std::max(worst, rel);
      INFO(name << " det F = " << F.determinant() << " rel err " << rel);
      CHECK(rel < 1e-6);
    }
  };
  check(L.m027_paper, "MAT_027 paper");
  check(L.m027_soft, "MAT_027 C10<0 nu=0.3");
  check(L.split_paper, "split paper");
  check(L.split_soft, "split C01<0 nu=0.3");
  std::printf("[laws] PK2 vs FD dW/dC: max rel err %.2e\n", worst);
}

// Two algebraically different routes (b-based closed form vs push-forward of S): agreement is
// round-off, 1e-12 relative.
TEST_CASE("Cauchy equals J^-1 F S F^T", "[models][laws]") {
  const Laws L;
  double worst = 0.0;
  auto check = [&](const auto& law) {
    for (const M3& F : sample_F()) {
      const M3 sig = law.cauchy(F);
      const M3 push = F * law.pk2(F.transpose() * F) * F.transpose() / F.determinant();
      const double rel = max_abs(sig - push) / max_abs(push);
      worst = std::max(worst, rel);
      CHECK(rel < 1e-12);
      CHECK(max_abs(sig - sig.transpose()) <= 1e-12 * max_abs(sig));
    }
  };
  check(L.m027_paper);
  check(L.m027_soft);
  check(L.split_paper);
  check(L.split_soft);
  std::printf("[laws] Cauchy vs push-forward: max rel err %.2e\n", worst);
}

// Jet tangent vs central differences of pk2: h = 1e-6 gives truncation ~h^2 |S'''| and
// round-off ~eps |S| / h, both <~1e-9 relative to max|D|; tolerance 1e-6 relative.
// MAT_027 closed form vs Jet: same function, two exact routes -> round-off, 1e-11 relative
// (the volumetric terms reach ~1e3 x the shear terms, hence not 1e-14).
TEST_CASE("Jet tangent equals FD tangent, MAT_027 closed-form tangent equals Jet tangent",
          "[models][laws]") {
  const Laws L;
  double worst_fd = 0.0, worst_cf = 0.0;
  auto check_fd = [&](const auto& law) {
    for (const M3& F : sample_F()) {
      const M3 C = F.transpose() * F;
      const Mat6<double> Dj = tangent_by_jet(law, C);
      const Mat6<double> Dfd = tangent_by_fd(law, C, 1e-6);
      const double rel = max_abs(Dj - Dfd) / max_abs(Dj);
      worst_fd = std::max(worst_fd, rel);
      CHECK(rel < 1e-6);
      CHECK(max_abs(Dj - Dj.transpose()) <= 1e-11 * max_abs(Dj));  // hyperelastic: major symmetry
    }
  };
  check_fd(L.m027_paper);
  check_fd(L.m027_soft);
  check_fd(L.split_paper);
  check_fd(L.split_soft);
  for (const auto* law : {&L.m027_paper, &L.m027_soft})
    for (const M3& F : sample_F()) {
      const M3 C = F.transpose() * F;
      const Mat6<double> Dj = tangent_by_jet(*law, C);
      const double rel = max_abs(law->tangent(C) - Dj) / max_abs(Dj);
      worst_cf = std::max(worst_cf, rel);
      CHECK(rel < 1e-11);
    }
  std::printf("[laws] Jet vs FD tangent: max rel err %.2e; MAT_027 closed form vs Jet: %.2e\n",
              worst_fd, worst_cf);
}

// W(RF) = W(F) and S(RF) = S(F) (C is unchanged in exact arithmetic); the only error is
// forming (RF)^T(RF), so round-off, 1e-12 relative.
TEST_CASE("Objectivity: energy and PK2 invariant under F -> R F", "[models][laws]") {
  const Laws L;
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  auto check = [&](const auto& law) {
    for (const M3& F : sample_F()) {
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const M3 R = Eigen::AngleAxisd(3.0 * u(rng), axis).toRotationMatrix();
      const M3 C = F.transpose() * F, Cr = (R * F).transpose() * (R * F);
      const double W = law.energy(C), Wr = law.energy(Cr);
      const M3 S = law.pk2(C), Sr = law.pk2(Cr);
      const double relW = std::abs(W - Wr) / std::max(std::abs(W), 1e-300);
      const double relS = max_abs(S - Sr) / max_abs(S);
      worst = std::max({worst, relW, relS});
      CHECK(relW < 1e-12);
      CHECK(relS < 1e-12);
      // and the spatial stress rotates with R
      const M3 sig = law.cauchy(F), sigr = law.cauchy(R * F);
      CHECK(max_abs(sigr - R * sig * R.transpose()) < 1e-12 * max_abs(sig));
    }
  };
  check(L.m027_paper);
  check(L.m027_soft);
  check(L.split_paper);
  check(L.split_soft);
  std::printf("[laws] objectivity: max rel change %.2e\n", worst);
}

TEST_CASE("Reference state is stress free and the paper's derived constants (1.2)",
          "[models][laws]") {
  const Laws L;
  CHECK(max_abs(L.m027_paper.pk2(M3::Identity())) < 1e-13);
  CHECK(max_abs(L.split_paper.pk2(M3::Identity())) < 1e-13);
  // docs/theory.md 1.2 (sympy): G = 9.4, K = 936.9, E0 = 28.11, C = 4.45, D = 105.3 (4 digits)
  CHECK(L.m027_paper.shear_modulus() == Approx(9.4).epsilon(1e-14));
  CHECK(L.m027_paper.bulk_modulus() == Approx(936.9).epsilon(1e-4));
  CHECK(L.m027_paper.C() == Approx(4.45).epsilon(1e-14));
  CHECK(L.m027_paper.D() == Approx(105.3).epsilon(1e-3));
  CHECK(L.split_paper.D1 == Approx(2.135e-3).epsilon(1e-3));
}

// Simple shear F = I + g e1 (x) e2 has J = 1 and, for both MR forms, sigma_12 = 2 (C10 + C01) g
// exactly (b^2_12 = g (2 + g^2) cancels the I1 term), so G = 2 (A + B) to round-off; g = 1e-4
// is the small-strain statement. Tolerance 1e-9 relative: sigma_12 ~ 1e-3 formed from terms ~10.
TEST_CASE("Small-strain shear modulus G = 2(A+B)", "[models][laws]") {
  const Laws L;
  const double g = 1e-4;
  M3 F = M3::Identity();
  F(0, 1) = g;
  auto check = [&](const auto& law) {
    const double G = law.cauchy(F)(0, 1) / g;
    std::printf("[laws] G from simple shear %.12g (2(A+B) = %.12g)\n", G, law.shear_modulus());
    CHECK(G == Approx(law.shear_modulus()).epsilon(1e-9));
  };
  check(L.m027_paper);
  check(L.m027_soft);
  check(L.split_paper);
  check(L.split_soft);
}

// Effective Poisson ratio = PR: (a) exactly from the linearised law at C = I (Jet tangent,
// compliance -D^-1_21 / D^-1_11), round-off 1e-10; (b) from a tiny uniaxial strain eps = 1e-6
// with the lateral stress solved (homogeneous_compressible): nu_eff = -(l2 - 1)/eps differs from
// PR by O(eps) (the first nonlinear term), so 1e-5 relative; E0 = P/eps = 2G(1+nu) likewise.
TEST_CASE("Small-strain Poisson ratio equals PR, Young's modulus 2G(1+nu)", "[models][laws]") {
  for (double nu : {0.3, 0.45, 0.495}) {
    const MooneyRivlin027<double> m{0.5, 4.2, nu};
    const auto s = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, nu);
    auto check = [&](const auto& law) {
      const Mat6<double> Cmp = tangent_by_jet(law, M3::Identity()).inverse();
      const double nu_lin = -Cmp(1, 0) / Cmp(0, 0);
      CHECK(nu_lin == Approx(nu).epsilon(1e-10));
      CHECK(1.0 / Cmp(0, 0) == Approx(2.0 * 9.4 * (1.0 + nu)).epsilon(1e-10));
      const double eps = 1e-6;
      const auto st = homogeneous_compressible(Mode::uniaxial, law, 1.0 + eps);
      const double nu_eff = -(st.l2 - 1.0) / eps;
      const double E_eff = st.P / eps;
      std::printf("[laws] nu=%.3f: nu_lin %.12f  nu(eps=1e-6) %.9f  E %.6f (2G(1+nu) = %.6f)\n", nu,
                  nu_lin, nu_eff, E_eff, 2.0 * 9.4 * (1.0 + nu));
      CHECK(nu_eff == Approx(nu).epsilon(1e-5));
      CHECK(E_eff == Approx(2.0 * 9.4 * (1.0 + nu)).epsilon(1e-5));
    };
    check(m);
    check(s);
  }
}
