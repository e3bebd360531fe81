// Homogeneous responses (models/homogeneous.hpp, docs/theory.md 1.4 and 1.7).
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace calib::models;
using M3 = Mat3<double>;

namespace {
const Mode kModes[] = {Mode::uniaxial, Mode::equibiaxial, Mode::planar};

std::vector<double> stretches() {
  return {0.15, 0.3, 0.5, 0.8, 0.97, 1.03, 1.3, 2.0, 3.5, 6.0, 10.0};
}

Vec3<double> incompressible_path(Mode m, double l) {
  switch (m) {
    case Mode::uniaxial: return {l, 1.0 / std::sqrt(l), 1.0 / std::sqrt(l)};
    case Mode::equibiaxial: return {l, l, 1.0 / (l * l)};
    case Mode::planar: return {l, 1.0, 1.0 / l};
  }
  return {1, 1, 1};
}
double max_abs_diag(const M3& S) { return S.diagonal().cwiseAbs().maxCoeff(); }

// Round-off floor of a lateral PK2 residual for the MR laws at C = F^T F (paper constants
// 0.5, 4.2): the solved s is known to ~half an ulp, which moves S_33 by ~eps |s dS33/ds|; and
// S_33 is itself a cancellation of terms of size ~2 (C10 + C01 I1) (I1 = tr C, times J^-2/3 in
// the split form), which at large stretch far exceed the result.
double lateral_floor(const M3& S, const M3& C, double s, double slope) {
  const double J = std::sqrt(C.determinant());
  const double terms = 2.0 * (0.5 + 4.2 * C.trace() * std::max(1.0, std::pow(J, -2.0 / 3.0)));
  return 2.220446049250313e-16 * (max_abs_diag(S) + std::abs(s * slope) + terms);
}
}  // namespace

TEST_CASE("Mode names round-trip", "[models][homogeneous]") {
  for (Mode m : kModes) {
    Mode back = Mode::planar;
    REQUIRE(parse_mode(to_string(m), back));
    CHECK(back == m);
  }
  Mode x;
  CHECK_FALSE(parse_mode("torsion", x));
}

// Independent route: evaluate the laws' own Cauchy stress on the isochoric stretches (J = 1)
// and eliminate the undetermined pressure with the free lateral direction 3:
// t = sigma_11 - sigma_33, P = t / lambda. At J = 1 the MAT_027 volumetric terms and the split
// form's p are pure hydrostatic terms, so both laws must reproduce the incompressible MR
// formula. Round-off only (stresses up to ~1e3 at lambda = 10): 1e-12 relative to max(|P|, G).
TEST_CASE("Incompressible closed forms equal the laws with the pressure eliminated",
          "[models][homogeneous]") {
  const double c10 = 0.5, c01 = 4.2;
  const MooneyRivlin027<double> m027{c10, c01, 0.495};
  const auto split = MooneyRivlinSplit<double>::from_nu(c10, c01, 0.495);
  double worst = 0.0;
  for (Mode m : kModes)
    for (double l : stretches()) {
      const Vec3<double> s = incompressible_path(m, l);
      const M3 F = diag_stretch(s[0], s[1], s[2]);
      const double P = nominal_stress_incompressible(m, c10, c01, l);
      for (const M3& sig : {m027.cauchy(F), split.cauchy(F)}) {
        const double Pref = (sig(0, 0) - sig(2, 2)) / l;
        const double rel = std::abs(P - Pref) / std::max(std::abs(Pref), 9.4);
        worst = std::max(worst, rel);
        INFO(to_string(m) << " lambda " << l << " P " << P << " ref " << Pref);
        CHECK(rel < 1e-12);
      }
      // the linear basis is the same function, and the factored forms of 1.4 agree
      double phi1, phi2;
      incompressible_basis(m, l, phi1, phi2);
      CHECK(c10 * phi1 + c01 * phi2 == Approx(P).epsilon(1e-13).margin(1e-13));
    }
  // docs/theory.md 1.4 factored forms at one point, written out by hand: lambda = 2
  CHECK(nominal_stress_incompressible(Mode::uniaxial, c10, c01, 2.0) ==
        Approx(2 * (2 - 0.25) * (c10 + c01 / 2)));
  CHECK(nominal_stress_incompressible(Mode::equibiaxial, c10, c01, 2.0) ==
        Approx(2 * (2 - 1.0 / 32) * (c10 + 4 * c01)));
  CHECK(nominal_stress_incompressible(Mode::planar, c10, c01, 2.0) ==
        Approx(2 * (2 - 0.125) * (c10 + c01)));
  std::printf(
      "[homogeneous] incompressible closed form vs law, pressure eliminated: max rel err %.2e\n",
      worst);
}

// Nearly incompressible limit. The compressible state differs from the incompressible one
// through the volume change J - 1 ~ sigma_mean / K, and K = 2G(1+nu)/(3(1-2nu)), so the
// relative stress difference is O(|P| / K) = O((1 - 2 nu) |P| / G). Check both
// (a) err <= 5 |P| / K at PR 0.4999 (K ~ 4.7e4 MPa; the constant 5 bounds the measured ~1-3,
//     i.e. the ratio is O(1), not an accident of a loose bound), and
// (b) the rate: going from PR 0.4999 to 0.49999 (1 - 2 nu ten times smaller) divides the error
//     by 10 within [7, 13] (first order in 1 - 2 nu).
// Lateral stress: zero to round-off, |S_33| <= 8 x lateral_floor (a few ulps of the solved
// stretch and of the cancelling terms; measured ~1 in these units).
TEST_CASE("Compressible homogeneous states approach the incompressible formula as PR -> 1/2",
          "[models][homogeneous]") {
  const double c10 = 0.5, c01 = 4.2;
  double worst_ratio = 0.0, worst_lat = 0.0, min_rate = 1e9, max_rate = 0.0;
  auto run = [&](const auto& make_law) {
    for (Mode m : kModes)
      for (double l : {0.3, 0.6, 0.9, 1.1, 1.5, 2.5, 4.0}) {
        const auto law1 = make_law(0.4999), law2 = make_law(0.49999);
        const double Pi = nominal_stress_incompressible(m, c10, c01, l);
        const auto s1 = homogeneous_compressible(m, law1, l);
        const auto s2 = homogeneous_compressible(m, law2, l);
        const double K1 = bulk_modulus_from_nu(9.4, 0.4999);
        const double e1 = std::abs(s1.P - Pi), e2 = std::abs(s2.P - Pi);
        const double ratio = e1 / (std::abs(Pi) * std::abs(Pi) / K1);
        INFO(to_string(m) << " lambda " << l << " P " << s1.P << " inc " << Pi << " err " << e1
                          << " err(0.49999) " << e2);
        CHECK(e1 <= 5.0 * std::abs(Pi) * std::abs(Pi) / K1);
        const double rate = e1 / e2;
        CHECK(rate > 7.0);
        CHECK(rate < 13.0);
        worst_ratio = std::max(worst_ratio, ratio);
        min_rate = std::min(min_rate, rate);
        max_rate = std::max(max_rate, rate);
        // stretches of the path
        if (m == Mode::equibiaxial) CHECK(s1.l2 == l);
        if (m == Mode::planar) CHECK(s1.l2 == 1.0);
        if (m == Mode::uniaxial) CHECK(s1.l2 == s1.l3);
        for (const auto& pair : {std::pair{law1, s1}, std::pair{law2, s2}}) {
          // Named references, not a structured binding: clang 14 (the sanitizer build) cannot
          // capture structured bindings in the lambda below (P1091, clang 16).
          const auto& law = pair.first;
          const auto& st = pair.second;
          const M3 F = diag_stretch(st.l1, st.l2, st.l3);
          const M3 S = law.pk2(F.transpose() * F);
          auto lateral = [&](double x) {
            const M3 G = diag_stretch(st.l1, m == Mode::uniaxial ? x : st.l2, x);
            return law.pk2(G.transpose() * G)(2, 2);
          };
          const double h = 1e-6 * st.l3;
          const double slope = (lateral(st.l3 + h) - lateral(st.l3 - h)) / (2.0 * h);
          const double scale = lateral_floor(S, F.transpose() * F, st.l3, slope);
          const double lat = std::abs(S(2, 2)) / scale;
          worst_lat = std::max(worst_lat, lat);
          CHECK(lat < 8.0);
          if (m == Mode::uniaxial) CHECK(std::abs(S(1, 1)) < 8.0 * scale);
          CHECK(st.P == Approx(st.l1 * S(0, 0)).epsilon(1e-15));
        }
      }
  };
  run([&](double nu) { return MooneyRivlin027<double>{c10, c01, nu}; });
  run([&](double nu) { return MooneyRivlinSplit<double>::from_nu(c10, c01, nu); });
  std::printf(
      "[homogeneous] PR 0.4999: max err/(P^2/K) %.2f; error ratio 0.4999/0.49999 in [%.2f, %.2f]; "
      "max |S_lat| / round-off floor %.2f\n",
      worst_ratio, min_rate, max_rate, worst_lat);
}

// Jets through the responses (what the curve fit relies on). Incompressible: P is linear in
// (C10, C01), so dP/dC10 = phi1 and dP/dC01 = phi2 exactly. Compressible: the Jet derivative of
// the Newton-solved state against central differences of the double-valued solve in C10, C01
// (Richardson, error ~1e-11, see below): 1e-9 relative to max(|dP|, 1). Also d/dlambda.
TEST_CASE("Jet derivatives of homogeneous responses", "[models][homogeneous]") {
  using J3 = ceres::Jet<double, 3>;
  const double c10 = 0.5, c01 = 4.2, nu = 0.495;
  double worst = 0.0;
  for (Mode m : kModes)
    for (double l : {0.4, 0.9, 1.7, 3.0}) {
      double phi1, phi2;
      incompressible_basis(m, l, phi1, phi2);
      const J3 Pj = nominal_stress_incompressible(m, J3(c10, 0), J3(c01, 1), J3(l, 2));
      CHECK(Pj.v[0] == Approx(phi1).epsilon(1e-14));
      CHECK(Pj.v[1] == Approx(phi2).epsilon(1e-14));

      auto check = [&](auto make_law) {
        const auto law_j = make_law(J3(c10, 0), J3(c01, 1), J3(nu));
        const auto st = homogeneous_compressible(m, law_j, J3(l, 2));
        auto P = [&](double a, double b, double lam) {
          return homogeneous_compressible(m, make_law(a, b, nu), lam).P;
        };
        // Richardson-extrapolated central differences, h = 1e-3: truncation O(h^4) ~ 1e-12,
        // noise ~ 3e-14 |P| / h ~ 3e-11 (the solved P carries ~3e-14 relative round-off).
        auto rich = [](auto&& f, double h) {
          const double d1 = (f(h) - f(-h)) / (2 * h), d2 = (f(h / 2) - f(-h / 2)) / h;
          return (4 * d2 - d1) / 3;
        };
        const double h = 1e-3;
        const double dA = rich([&](double d) { return P(c10 + d, c01, l); }, h);
        const double dB = rich([&](double d) { return P(c10, c01 + d, l); }, h);
        const double dl = rich([&](double d) { return P(c10, c01, l + d * l); }, h) / l;
        // same arithmetic up to operation order/FMA, amplified by the K (J - 1) cancellation
        CHECK(st.P.a == Approx(P(c10, c01, l)).epsilon(1e-12));
        for (const auto& [jet, fd] :
             {std::pair{st.P.v[0], dA}, std::pair{st.P.v[1], dB}, std::pair{st.P.v[2], dl}}) {
          const double rel = std::abs(jet - fd) / std::max(std::abs(fd), 1.0);
          worst = std::max(worst, rel);
          INFO(to_string(m) << " lambda " << l << " jet " << jet << " fd " << fd);
          CHECK(rel < 1e-9);
        }
      };
      check([](auto a, auto b, auto n) { return MooneyRivlin027<decltype(a)>{a, b, n}; });
      check(
          [](auto a, auto b, auto n) { return MooneyRivlinSplit<decltype(a)>::from_nu(a, b, n); });
    }
  std::printf("[homogeneous] Jet vs FD derivatives of the compressible state: max rel err %.2e\n",
              worst);
}

// Robustness of the lateral solve over the whole Abaqus stretch window and a range of PR (the
// fit may visit any of them): it converges; the solved s is the root to ~16 ulp (sign change of
// S_33 across s +- 16 ulp, or S_33 at the noise floor of the previous test where the slope is
// small); nominal stress has the sign of the strain; the lateral stretch moves against the
// axial one where the volume change is small. MAT_027 is only swept where D >= 0 (see the note
// in homogeneous.hpp); below that a tensile state does not exist and the solver must say so.
TEST_CASE("Compressible lateral solve is robust over stretch 0.1-10 and PR 0.2-0.49999",
          "[models][homogeneous]") {
  double worst_lat = 0.0;
  int n = 0;
  auto run = [&](const auto& law, double nu) {
    for (Mode m : kModes)
      for (double l = 0.1; l <= 10.0 + 1e-9; l *= 1.07) {
        const auto st = homogeneous_compressible(m, law, l);
        ++n;
        const M3 F = diag_stretch(st.l1, st.l2, st.l3);
        const M3 S = law.pk2(F.transpose() * F);
        auto lateral = [&](double x) {
          const M3 G = diag_stretch(st.l1, m == Mode::uniaxial ? x : st.l2, x);
          return law.pk2(G.transpose() * G)(2, 2);
        };
        const double h = 1e-6 * st.l3;
        const double slope = (lateral(st.l3 + h) - lateral(st.l3 - h)) / (2.0 * h);
        // Converged to round-off, stated without a model of the cancelling terms (at stretch
        // ~10 the split form's DEV term cancels ~C01 I1^2 / C33 ~ 1e6 MPa): the lateral stress
        // changes sign within +-16 ulp of the solved s, i.e. s is the root to ~16 ulp.
        const double d = 16.0 * 2.220446049250313e-16 * st.l3;
        const double lo = lateral(st.l3 - d), hi = lateral(st.l3 + d);
        INFO(to_string(m) << " lambda " << l << " nu " << nu << " S33(s-16ulp) " << lo << " S33(s) "
                          << S(2, 2) << " S33(s+16ulp) " << hi);
        // Where the slope is small the residual is pure evaluation noise (~1e-14 MPa) and the
        // sign test is meaningless; there the floor measure of the previous test applies.
        const double lat = std::abs(S(2, 2)) / lateral_floor(S, F.transpose() * F, st.l3, slope);
        worst_lat = std::max(worst_lat, lat);
        CHECK(((lo <= 0.0 && hi >= 0.0) || lat < 8.0));
        CHECK(slope > 0.0);
        CHECK((st.P > 0.0) == (l > 1.0));
        // Only in the nearly incompressible regime |P_incompressible| < K/10 (volume change
        // small): beyond it, e.g. PR 0.46 uniaxial or PR 0.495 equibiaxial at lambda = 0.1
        // (P_inc ~ 1e5 MPa >> K), the split form's only lateral-stress root is s ~ lambda
        // (near-isotropic collapse, measured), a property of that energy, not of the solver.
        if (std::abs(nominal_stress_incompressible(m, 0.5, 4.2, l)) < 0.1 * law.bulk_modulus())
          CHECK((st.l3 < 1.0) == (l > 1.0));
      }
  };
  for (double nu : {0.2, 0.3, 0.46, 0.495, 0.49999}) {
    run(MooneyRivlinSplit<double>::from_nu(0.5, 4.2, nu), nu);
    const MooneyRivlin027<double> m027{0.5, 4.2, nu};
    if (m027.D() >= 0.0) run(m027, nu);
  }
  CHECK(MooneyRivlin027<double>{0.5, 4.2, 0.0}.D() < 0.0);
  CHECK_THROWS(
      homogeneous_compressible(Mode::uniaxial, MooneyRivlin027<double>{0.5, 4.2, 0.0}, 1.5));
  std::printf("[homogeneous] robustness: %d states, max |S_lat| / round-off floor %.2f\n", n,
              worst_lat);
}
