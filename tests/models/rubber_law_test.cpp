// The open material contract (models/rubber_law.hpp), checked for every registered law: the
// names and the factory derived from the list, and each law's plain-double forms against its
// own Eigen/Jet members: the explicit kernel's S(C_bar) against pk2(), the static path's
// Kirchhoff stress and spatial tangent against F S F^T and the push-forward of the Jet
// material tangent (tangent.hpp). A law added to the list is tested here without a new test.
#include "models/rubber_law.hpp"
#include "models/tangent.hpp"
#include "tests/models/models_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace calib::models;
using M3 = Mat3<double>;
using models_test::max_abs;

namespace {

// Table 1 Mooney-Rivlin constants and a filled-rubber Yeoh set in one material.
MaterialSet material_of(std::size_t form) {
  MaterialSet m;
  m.form = RubberForm{form};
  m.A1 = 0.5;
  m.A2 = 4.2;
  m.nu = 0.495;
  m.C20 = -0.05;
  m.C30 = 0.01;
  return m;
}

std::vector<M3> law_list_samples() {
  std::vector<M3> out = models_test::random_deformations(2007u, 6, 0.3, 0.6, 1.6);
  out.push_back(diag_stretch(1.6, 0.8, 0.85));
  return out;
}

}  // namespace

TEST_CASE("rubber-law registration: names, parse, factory, parameters", "[models][contract]") {
  std::set<std::string> names;
  for_each_rubber_law([&](auto i) {
    using Law = RubberLawAt<i>;
    const std::string name(Law::kName);
    CHECK(names.insert(name).second);  // one name per law
    REQUIRE(parse_rubber_form(name));
    CHECK(parse_rubber_form(name)->index == i);
    CHECK(std::string(to_string(RubberForm{i})) == name);
    CHECK(rubber_law(material_of(i)).index() == i);
    // A law's parameter names are distinct and each sets a MaterialSet field that the factory
    // reads: doubling the field changes the law's stress at a finite stretch.
    std::set<std::string> own;
    for (const auto& p : Law::kParameters) {
      CHECK(own.insert(p.name).second);
      CHECK(p.lower <= p.value);
      CHECK(p.value <= p.upper);
      MaterialSet m = material_of(i);
      const M3 C = diag_stretch(1.3, 0.9, 0.88) * diag_stretch(1.3, 0.9, 0.88);
      const M3 S0 = std::get<Law>(rubber_law(m)).pk2(C);
      m.*p.field = m.*p.field * 0.5 + 0.001;
      INFO(name << " parameter " << p.name);
      CHECK(max_abs(std::get<Law>(rubber_law(m)).pk2(C) - S0) > 1e-6);
    }
  });
  CHECK(!parse_rubber_form("ogden"));
  CHECK(rubber_form_names() == "\"mat027\", \"split\" or \"yeoh\"");
  CHECK_THROWS_AS(rubber_law(material_of(kRubberLawCount)), std::invalid_argument);
  // Same name in two laws means the same field (the parameter table has one row per name).
  for (const auto& a : all_rubber_parameters())
    for_each_rubber_law([&](auto i) {
      for (const auto& p : RubberLawAt<i>::kParameters)
        if (std::string(p.name) == a.name) CHECK(p.field == a.field);
    });
}

// Kernel::pk2 at C_bar with the element constants of theta = sqrt(det C_bar) equals pk2(C_bar):
// two routes through the same formula (adjugate vs inverse, Voigt vs Eigen), 1e-12 relative.
TEST_CASE("every law's explicit-kernel stress equals its pk2", "[models][contract]") {
  for_each_rubber_law([&](auto i) {
    using Law = RubberLawAt<i>;
    const Law law = std::get<Law>(rubber_law(material_of(i)));
    const typename Law::Kernel k(law);
    CHECK(k.K == Approx(law.bulk_modulus()).epsilon(1e-15));
    CHECK(k.G == Approx(law.shear_modulus()).epsilon(1e-15));
    for (const M3& F : law_list_samples()) {
      const M3 C = F.transpose() * F;
      const double theta = F.determinant();
      double e[3] = {0.0, 0.0, 0.0};
      k.element(theta, e);
      if constexpr (Law::Kernel::kNeedsThetaM23) e[0] = std::pow(theta, -2.0 / 3.0);
      const double c[6] = {C(0, 0), C(1, 1), C(2, 2), C(0, 1), C(1, 2), C(0, 2)};
      double S[6];
      k.pk2(c, e, S);
      const Vec6<double> ref = to_voigt_stress<double>(law.pk2(C));
      double err = 0.0;
      for (int p = 0; p < 6; ++p) err = std::max(err, std::abs(S[p] - ref[p]));
      INFO(Law::kName << " det F " << theta);
      CHECK(err <= 1e-12 * ref.cwiseAbs().maxCoeff());
    }
  });
}

// Tangent::eval at F: tau = F S F^T (round-off, 1e-12), and c_ijkl = F_iI F_jJ F_kK F_lL
// C_IJKL with C = dS/dE from the Jet (exact to round-off; the volumetric part is ~1e3 x the
// shear part at nu = 0.495, hence 1e-10 relative to max |c|).
TEST_CASE("every law's static-path tangent is the push-forward of its material tangent",
          "[models][contract]") {
  for_each_rubber_law([&](auto i) {
    using Law = RubberLawAt<i>;
    const Law law = std::get<Law>(rubber_law(material_of(i)));
    const typename Law::Tangent t(law);
    for (const M3& F : law_list_samples()) {
      const M3 b = F * F.transpose();
      const double bv[6] = {b(0, 0), b(1, 1), b(2, 2), b(0, 1), b(1, 2), b(0, 2)};
      double tau[6];
      voigt::Tangent D;
      t.eval(bv, F.determinant(), tau, D);
      const M3 C = F.transpose() * F;
      const Vec6<double> tref = to_voigt_stress<double>(F * law.pk2(C) * F.transpose());
      const Mat6<double> Cm = tangent_by_jet(law, C);
      double terr = 0.0, derr = 0.0, dmax = 0.0;
      for (int p = 0; p < 6; ++p) terr = std::max(terr, std::abs(tau[p] - tref[p]));
      for (int p = 0; p < 6; ++p)
        for (int q = 0; q < 6; ++q) {
          const int a = kVoigtPairs[p][0], bb = kVoigtPairs[p][1];
          const int c = kVoigtPairs[q][0], d = kVoigtPairs[q][1];
          double push = 0.0;
          for (int I = 0; I < 3; ++I)
            for (int J = 0; J < 3; ++J)
              for (int K = 0; K < 3; ++K)
                for (int L = 0; L < 3; ++L) {
                  const int P = voigt::kIndex[I][J], Q = voigt::kIndex[K][L];
                  push += F(a, I) * F(bb, J) * F(c, K) * F(d, L) * Cm(P, Q);
                }
          derr = std::max(derr, std::abs(D[p][q] - push));
          dmax = std::max(dmax, std::abs(push));
        }
      INFO(Law::kName << " det F " << F.determinant());
      CHECK(terr <= 1e-12 * tref.cwiseAbs().maxCoeff());
      CHECK(derr <= 1e-10 * dmax);
    }
  });
}
