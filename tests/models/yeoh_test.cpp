// Yeoh law (models/yeoh.hpp; docs/theory.md 1.5) against independent references: finite
// differences of its energy, the push-forward of its PK2, the incompressible uniaxial closed
// form written out here, the compressible homogeneous path solved here in principal stretches,
// its neo-Hookean reduction to the split Mooney-Rivlin form, its small-strain moduli and its
// Drucker report.
#include "models/homogeneous.hpp"
#include "models/rubber_drucker.hpp"
#include "models/tangent.hpp"
#include "models/yeoh.hpp"
#include "tests/models/models_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace calib::models;
using M3 = Mat3<double>;
using models_test::max_abs;

namespace {

std::vector<M3> yeoh_samples() {
  std::vector<M3> out = models_test::random_deformations(19930066u, 8, 0.35, 0.4);
  out.push_back(diag_stretch(1.6, 0.8, 0.85));
  return out;
}

// A filled-rubber set (C20 < 0 softens, C30 > 0 stiffens at large strain) and a low-PR one.
const Yeoh<double> kRubber = Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495);
const Yeoh<double> kLowPr = Yeoh<double>::from_nu(0.6, 0.08, -0.002, 0.3);

// Incompressible uniaxial nominal stress written out from W(I1) (Yeoh 1993, Eq. 5):
// P = 2 (l - l^-2) (C10 + 2 C20 (I1 - 3) + 3 C30 (I1 - 3)^2),  I1 = l^2 + 2/l.
double yeoh_uniaxial_incompressible(double c10, double c20, double c30, double l) {
  const double x = l * l + 2.0 / l - 3.0;
  return 2.0 * (l - 1.0 / (l * l)) * (c10 + 2.0 * c20 * x + 3.0 * c30 * x * x);
}

// Principal Cauchy stresses of the compressible split Yeoh law, from the energy in principal
// stretches: sigma_i = 2 (U'(J)/2 ... ) written as sigma_i = p + (2/J) W1 (bb_i - I1bar/3),
// bb_i = J^-2/3 l_i^2, p = 2 (J - 1)/D1 (docs/theory.md 1.5).
void principal_cauchy(const Yeoh<double>& y, double l1, double l2, double l3, double s[3]) {
  const double J = l1 * l2 * l3, t = std::pow(J, -2.0 / 3.0);
  const double b[3] = {t * l1 * l1, t * l2 * l2, t * l3 * l3};
  const double I1b = b[0] + b[1] + b[2], x = I1b - 3.0;
  const double W1 = y.C10 + 2.0 * y.C20 * x + 3.0 * y.C30 * x * x;
  const double p = 2.0 * (J - 1.0) / y.D1;
  for (int i = 0; i < 3; ++i) s[i] = p + 2.0 / J * W1 * (b[i] - I1b / 3.0);
}

}  // namespace

// Central differences with h = 1e-5: truncation and round-off ~1e-9 relative; 1e-6 catches any
// wrong term (a factor or sign error is O(1)).
TEST_CASE("Yeoh PK2 equals 2 dW/dC by central differences", "[models][yeoh]") {
  for (const auto* law : {&kRubber, &kLowPr})
    for (const M3& F : yeoh_samples()) {
      const M3 C = F.transpose() * F;
      M3 Sfd;
      const double h = 1e-5;
      for (int k = 0; k < 3; ++k)
        for (int l = k; l < 3; ++l) {
          M3 Cp = C, Cm = C;
          Cp(k, l) += h, Cm(k, l) -= h;
          if (k != l) Cp(l, k) += h, Cm(l, k) -= h;
          const double dW = (law->energy(Cp) - law->energy(Cm)) / (2.0 * h);
          Sfd(k, l) = Sfd(l, k) = (k == l) ? 2.0 * dW : dW;
        }
      const M3 S = law->pk2(C);
      INFO("det F = " << F.determinant());
      CHECK(max_abs(S - Sfd) / max_abs(S) < 1e-6);
      // Cauchy by its own b-based route equals the push-forward J^-1 F S F^T (round-off).
      const M3 push = F * S * F.transpose() / F.determinant();
      CHECK(max_abs(law->cauchy(F) - push) / max_abs(push) < 1e-12);
    }
}

// The incompressible limit is the closed form to round-off (1e-13 relative); the nearly
// incompressible law (nu = 0.4999, K = 2 mu0 (1+nu)/(3(1-2nu)) = 9000 MPa) approaches it: at
// stretch 3 the mean stress ~9 MPa gives J - 1 ~ 1e-3, which moves P by ~2e-3 (measured 1.8e-3,
// printed); 5e-3 bounds it and a wrong deviatoric term (O(1)) fails.
TEST_CASE("Yeoh uniaxial nominal stress: incompressible closed form", "[models][yeoh]") {
  const double c10 = 0.9, c20 = -0.05, c30 = 0.01;
  const auto inc = Yeoh<double>::from_nu(c10, c20, c30, 0.4999);
  double worst_limit = 0.0;
  for (double l : {0.5, 0.7, 0.9, 1.1, 1.5, 2.0, 3.0}) {
    const double P = yeoh_uniaxial_incompressible(c10, c20, c30, l);
    CHECK(inc.nominal_incompressible(Mode::uniaxial, l) == Approx(P).epsilon(1e-13));
    const double Pc = homogeneous_compressible(Mode::uniaxial, inc, l).P;
    worst_limit = std::max(worst_limit, std::abs(Pc / P - 1.0));
    CHECK(Pc == Approx(P).epsilon(5e-3));
  }
  std::printf("[yeoh] nu 0.4999 vs incompressible uniaxial: max rel diff %.2e\n", worst_limit);
}

// The compressible path (tensor pk2 + Newton in homogeneous_compressible) against the
// principal-stretch stresses above with the lateral stretch found by bisection to 1e-15:
// independent routes to the same state, agreement ~1e-12 relative (the volumetric terms are
// ~100 x the result at nu = 0.495).
TEST_CASE("Yeoh compressible homogeneous path equals the principal-stretch solution",
          "[models][yeoh]") {
  for (const auto* law : {&kRubber, &kLowPr})
    for (double l : {0.6, 0.8, 1.2, 1.8, 2.5}) {
      double a = 0.3, b = 2.0, s[3];
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        principal_cauchy(*law, l, m, m, s);
        (s[1] < 0.0 ? a : b) = m;
      }
      const double lat = 0.5 * (a + b);
      principal_cauchy(*law, l, lat, lat, s);
      const double P = s[0] * lat * lat;  // nominal = J sigma_1 / l1
      const auto st = homogeneous_compressible(Mode::uniaxial, *law, l);
      INFO("stretch " << l);
      CHECK(st.l2 == Approx(lat).epsilon(1e-12));
      CHECK(st.P == Approx(P).epsilon(1e-10).margin(1e-12));
    }
}

// C20 = C30 = 0 is neo-Hookean: the split Mooney-Rivlin form with C01 = 0 (same D1 from nu),
// equal to round-off in energy and stress.
TEST_CASE("Yeoh with C20 = C30 = 0 is the split form with C01 = 0", "[models][yeoh]") {
  const auto y = Yeoh<double>::from_nu(0.7, 0.0, 0.0, 0.45);
  const auto s = MooneyRivlinSplit<double>::from_nu(0.7, 0.0, 0.45);
  CHECK(y.D1 == Approx(s.D1).epsilon(1e-15));
  for (const M3& F : yeoh_samples()) {
    const M3 C = F.transpose() * F;
    CHECK(y.energy(C) == Approx(s.energy(C)).epsilon(1e-13).margin(1e-14));
    CHECK(max_abs(y.pk2(C) - s.pk2(C)) <= 1e-13 * max_abs(s.pk2(C)));
  }
}

// Small strain: simple shear sigma_12 = 2 W1 g with I1bar - 3 = g^2, so G = 2 C10 to O(g^2)
// (1e-7 relative at g = 1e-4); the linearised Poisson ratio from the Jet tangent's compliance
// is PR to round-off (1e-10), i.e. D1 = 3(1-2nu)/(mu0(1+nu)) as stated.
TEST_CASE("Yeoh small-strain moduli: G = 2 C10, Poisson ratio = PR", "[models][yeoh]") {
  for (const auto* law : {&kRubber, &kLowPr}) {
    const double g = 1e-4;
    M3 F = M3::Identity();
    F(0, 1) = g;
    CHECK(law->cauchy(F)(0, 1) / g == Approx(2.0 * law->C10).epsilon(1e-7));
    const Mat6<double> Cmp = tangent_by_jet(*law, M3::Identity()).inverse();
    const double nu = (3.0 * law->bulk_modulus() - 2.0 * law->shear_modulus()) /
                      (2.0 * (3.0 * law->bulk_modulus() + law->shear_modulus()));
    CHECK(-Cmp(1, 0) / Cmp(0, 0) == Approx(nu).epsilon(1e-10));
  }
  CHECK((3.0 * kLowPr.bulk_modulus() - 2.0 * kLowPr.shear_modulus()) /
            (2.0 * (3.0 * kLowPr.bulk_modulus() + kLowPr.shear_modulus())) ==
        Approx(0.3).epsilon(1e-14));
}

// Drucker (docs/theory.md 2.4, generic route): neo-Hookean Yeoh is stable everywhere in the
// window, as the MR closed form says for C10 > 0, C01 = 0; with C20 < 0 and no C30 the slope
// W1 = C10 + 2 C20 (I1 - 3) turns negative (uniaxial: I1 - 3 = 0.5 at stretch 1.58 for
// C10 = 0.5, C20 = -0.5), so uniaxial tension must be unstable before nominal strain 0.58.
TEST_CASE("Yeoh Drucker report through the rubber-law registration", "[models][yeoh]") {
  MaterialSet m;
  m.form = *parse_rubber_form("yeoh");
  m.A1 = 0.5;
  m.C20 = m.C30 = 0.0;
  CHECK(drucker_report(rubber_law(m)).stable);
  CHECK(drucker_mooney_rivlin(0.5, 0.0).stable);
  m.C20 = -0.5;
  const DruckerReport r = drucker_report(rubber_law(m));
  CHECK_FALSE(r.stable);
  REQUIRE(r.checks[0].mode == Mode::uniaxial);
  REQUIRE(r.checks[0].tension);
  REQUIRE(r.checks[0].first_unstable_strain);
  std::printf("[yeoh] C10 0.5, C20 -0.5: uniaxial tension unstable from nominal strain %.5f\n",
              *r.checks[0].first_unstable_strain);
  CHECK(*r.checks[0].first_unstable_strain < 0.58);
  CHECK(*r.checks[0].first_unstable_strain > 0.0);
}
