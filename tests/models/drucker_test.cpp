// Drucker stability (models/drucker.hpp, docs/theory.md section 2) against hand derivations.
#include "models/drucker.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

using namespace calib::models;

namespace {
const DruckerCheck& find(const DruckerReport& r, Mode m, bool tension) {
  for (const auto& c : r.checks)
    if (c.mode == m && c.tension == tension) return c;
  throw std::logic_error("check missing");
}

// Root of a scalar function on [a, b] by plain bisection to 1e-13 (the test's own solver, so the
// expected strains do not come from the library's scan).
template <class F> double root(F f, double a, double b) {
  const bool fa = f(a) > 0.0;
  REQUIRE(fa != (f(b) > 0.0));
  for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0.0) == fa ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// The library returns the unstable end of a bracket of width <= 1e-6 around the first unstable
// point, so the reported strain lies in [exact, exact + 1e-6] (plus round-off).
void check_first(const DruckerReport& r, Mode m, bool tension, double exact_strain) {
  const auto& c = find(r, m, tension);
  INFO(to_string(m) << (tension ? " tension" : " compression") << " expected " << exact_strain);
  REQUIRE(c.first_unstable_strain.has_value());
  const double got = *c.first_unstable_strain;
  std::printf("[drucker]   %s %s first unstable strain %.7f (hand %.7f)\n", to_string(m),
              tension ? "tension" : "compression", got, exact_strain);
  if (tension) {
    CHECK(got >= exact_strain - 1e-12);
    CHECK(got <= exact_strain + 1e-6 + 1e-12);
  } else {  // compression: the scan moves to more negative strain
    CHECK(got <= exact_strain + 1e-12);
    CHECK(got >= exact_strain - 1e-6 - 1e-12);
  }
}
}  // namespace

TEST_CASE("Paper constants are Drucker stable in every mode (2.2)", "[models][drucker]") {
  for (auto [c10, c01] : {std::pair{0.5, 4.2}, std::pair{0.0, 6.8}}) {
    const DruckerReport r = drucker_mooney_rivlin(c10, c01);
    INFO("C10 " << c10 << " C01 " << c01);
    CHECK(r.stable);
    REQUIRE(r.checks.size() == 6);
    for (const auto& c : r.checks) CHECK_FALSE(c.first_unstable_strain.has_value());
    CHECK_FALSE(r.paper_criterion_first_unstable_strain_tension.has_value());
    CHECK_FALSE(r.paper_criterion_first_unstable_strain_compression.has_value());
  }
}

// Hand derivation for C10 = -0.3, C01 = 6.9 (docs/theory.md 2.2 factors; tr > 0 on all these
// points because its C01 terms dominate, so the determinant factors decide):
//   equibiaxial tension:  C10 l^4 + C01 = 0          -> l = (C01/|C10|)^(1/4) = 23^(1/4) = 2.18993
//   uniaxial compression: C10 + C01 l^2 = 0          -> l = sqrt(|C10|/C01) = 0.208514
//   uniaxial tension:     C10 (2l^4 + l) + C01 (l^3 + 2) = 0 at l = l_u ~ 11.5 > 10 -> stable in
//   window equibiaxial compression (l, l, l^-2) is uniaxial tension at stretch l^-2 -> l =
//   l_u^(-1/2) planar tension: (C10^2 + C01^2)(l^6 + l^4 + l^2) + C10 C01 (l^8 + 2l^6 + 2l^2 + 1) =
//   0 at l_p planar compression (l, 1, 1/l) is planar tension at 1/l with axes 1, 3 swapped -> l =
//   1/l_p paper criterion (2.3), tension: C10 (l^4 + 2l) + 3 C01 = 0; compression: 3 C01 > 0 wins.
TEST_CASE("C10 < 0 is flagged at the hand-derived strains (C10 = -0.3, C01 = 6.9)",
          "[models][drucker]") {
  const double c10 = -0.3, c01 = 6.9;
  const DruckerReport r = drucker_mooney_rivlin(c10, c01);
  CHECK_FALSE(r.stable);

  const double l_eb = std::pow(c01 / std::abs(c10), 0.25);
  const double l_uc = std::sqrt(std::abs(c10) / c01);
  const double l_u = root(
      [&](double l) { return c10 * (2 * std::pow(l, 4) + l) + c01 * (l * l * l + 2); }, 2.0, 50.0);
  const double l_p = root(
      [&](double l) {
        const double l2 = l * l, l4 = l2 * l2, l6 = l4 * l2, l8 = l4 * l4;
        return (c10 * c10 + c01 * c01) * (l6 + l4 + l2) + c10 * c01 * (l8 + 2 * l6 + 2 * l2 + 1);
      },
      1.0, 10.0);
  const double l_paper =
      root([&](double l) { return c10 * (std::pow(l, 4) + 2 * l) + 3 * c01; }, 1.0, 10.0);
  std::printf(
      "[drucker] (-0.3, 6.9): hand roots l_eb %.6f  l_uc %.6f  l_u %.4f  l_p %.6f  l_paper %.6f\n",
      l_eb, l_uc, l_u, l_p, l_paper);
  CHECK(l_eb == Approx(2.19).margin(0.005));
  CHECK(l_uc == Approx(0.2085).margin(0.0005));
  CHECK(l_u == Approx(11.5).margin(0.05));
  REQUIRE(l_u > 10.0);

  CHECK_FALSE(find(r, Mode::uniaxial, true).first_unstable_strain.has_value());
  check_first(r, Mode::uniaxial, false, l_uc - 1.0);
  check_first(r, Mode::equibiaxial, true, l_eb - 1.0);
  check_first(r, Mode::equibiaxial, false, 1.0 / std::sqrt(l_u) - 1.0);
  check_first(r, Mode::planar, true, l_p - 1.0);
  check_first(r, Mode::planar, false, 1.0 / l_p - 1.0);
  // the two views of one state agree (2.1 note): uniaxial compression = equibiaxial tension at
  // l^-1/2
  CHECK(1.0 / std::sqrt(l_uc) == Approx(l_eb).epsilon(1e-12));

  REQUIRE(r.paper_criterion_first_unstable_strain_tension.has_value());
  CHECK(*r.paper_criterion_first_unstable_strain_tension >= l_paper - 1.0 - 1e-12);
  CHECK(*r.paper_criterion_first_unstable_strain_tension <= l_paper - 1.0 + 1e-6 + 1e-12);
  CHECK_FALSE(r.paper_criterion_first_unstable_strain_compression.has_value());
  // the paper's criterion is weaker: it misses equibiaxial tension at 1.19 and sees uniaxial
  // tension instability only at 1.82
  CHECK(*r.paper_criterion_first_unstable_strain_tension >
        *find(r, Mode::equibiaxial, true).first_unstable_strain);
}

TEST_CASE("C01 < 0 is flagged (C10 = 1, C01 = -0.2)", "[models][drucker]") {
  // docs/theory.md 2.2: uniaxial tension lateral factor C10 + C01 l^2 < 0 beyond sqrt(C10/|C01|)
  // = sqrt(5) = 2.236; the other uniaxial factor C10(2l^4 + l) + C01(l^3 + 2) stays positive
  // there (l = 2.236: 1*(50+2.236) - 0.2*(11.18+2) = 49.6 > 0), so the lateral factor decides
  // unless trace or the other factor fails first: scan says 1.23607 = sqrt(5) - 1.
  const DruckerReport r = drucker_mooney_rivlin(1.0, -0.2);
  CHECK_FALSE(r.stable);
  check_first(r, Mode::uniaxial, true, std::sqrt(5.0) - 1.0);
}

// Generic route (2.4) vs closed forms (2.2). The generic D is a central difference (h = 1e-5)
// of an exact Jet gradient: truncation ~h^2 |d4W/deps4| / 6 and round-off ~eps |tau| / h, each
// ~1e-10 of the size of the terms. That size is the closed form evaluated with |C10|, |C01|
// (it bounds |tr|; its square bounds |det|), which keeps sign-cancelling constants honest.
// Tolerance 1e-7 of that scale: three decades above the expected error (measured 1.2e-10),
// while any wrong term in either route is O(1).
TEST_CASE("Generic numeric Drucker check agrees with the MR closed forms", "[models][drucker]") {
  std::mt19937 rng(42u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const double c10 = u(rng), c01 = u(rng);
    const MooneyRivlinDeviatoric W{c10, c01};
    for (Mode m : {Mode::uniaxial, Mode::equibiaxial, Mode::planar})
      for (double l = 0.1; l <= 10.0; l *= 1.13) {
        const DruckerMatrix D = drucker_matrix(W, m, l);
        const TraceDet cf = mooney_rivlin_trace_det(m, c10, c01, l);
        // size of the terms: the closed forms with |C10|, |C01| bound |tr|, and tr^2 bounds |det|
        const double tr_scale = mooney_rivlin_trace_det(m, std::abs(c10), std::abs(c01), l).trace;
        const double e_tr = std::abs(D.trace() - cf.trace) / tr_scale;
        const double e_det = std::abs(D.det() - cf.det) / (tr_scale * tr_scale);
        worst = std::max({worst, e_tr, e_det});
        INFO(to_string(m) << " l " << l << " C10 " << c10 << " C01 " << c01);
        CHECK(e_tr < 1e-7);
        CHECK(e_det < 1e-7);
      }
  }
  std::printf("[drucker] generic vs closed form tr/det: max scaled err %.2e\n", worst);

  // and the full reports agree (first unstable strains to the 1e-6 bisection width)
  for (auto [c10, c01] : {std::pair{0.5, 4.2}, std::pair{0.0, 6.8}, std::pair{-0.3, 6.9},
                          std::pair{1.0, -0.2}, std::pair{0.8, -0.05}, std::pair{-0.01, 1.0}}) {
    const DruckerReport a = drucker_mooney_rivlin(c10, c01);
    const DruckerReport b = drucker_report(MooneyRivlinDeviatoric{c10, c01});
    CHECK(a.stable == b.stable);
    for (std::size_t i = 0; i < a.checks.size(); ++i) {
      INFO("C10 " << c10 << " C01 " << c01 << " check " << i);
      REQUIRE(a.checks[i].first_unstable_strain.has_value() ==
              b.checks[i].first_unstable_strain.has_value());
      if (a.checks[i].first_unstable_strain)
        CHECK(*a.checks[i].first_unstable_strain ==
              Approx(*b.checks[i].first_unstable_strain).margin(2e-6));
    }
  }
}

// Stable cone over the Abaqus window. Hand derivation of the boundary rays:
//   C10 < 0 side: equibiaxial tension to l = 10 needs C10 l^4 + C01 > 0 -> C10/C01 > -1e-4
//     (binding: uniaxial compression to l = 0.1 is only equibiaxial tension to 10^(1/2));
//   C01 < 0 side: equibiaxial compression to l = 0.1 reaches stretch l^-2 = 100 in direction 3,
//     which is uniaxial tension at 100: lateral factor C10 + C01 100^2 > 0 -> C01/C10 > -1e-4.
// So theta_hi = pi/2 + atan(1e-4), theta_lo = -atan(1e-4). Boundary rays must be marginal:
// stable on the ray, unstable 1e-9 rad outside.
TEST_CASE("Stable (C10, C01) cone: contains the positive quadrant, marginal boundary rays",
          "[models][drucker]") {
  const StableCone cone = stable_cone();
  const auto [lo, hi] = stable_cone_angles();
  CHECK(lo == cone.theta_lo);
  CHECK(hi == cone.theta_hi);
  std::printf("[drucker] stable cone theta_lo %.12f  theta_hi %.12f rad (hand %.12f, %.12f)\n", lo,
              hi, -std::atan(1e-4), std::numbers::pi / 2 + std::atan(1e-4));
  CHECK(lo < 0.0);
  CHECK(hi > std::numbers::pi / 2);
  CHECK(lo == Approx(-std::atan(1e-4)).margin(1e-10));
  CHECK(hi == Approx(std::numbers::pi / 2 + std::atan(1e-4)).margin(1e-10));
  for (double t = 0.0; t <= std::numbers::pi / 2 + 1e-15; t += std::numbers::pi / 40)
    CHECK(drucker_mooney_rivlin(std::cos(t), std::sin(t)).stable);
  CHECK(drucker_mooney_rivlin(std::cos(lo), std::sin(lo)).stable);
  CHECK(drucker_mooney_rivlin(std::cos(hi), std::sin(hi)).stable);
  CHECK_FALSE(drucker_mooney_rivlin(std::cos(lo - 1e-9), std::sin(lo - 1e-9)).stable);
  CHECK_FALSE(drucker_mooney_rivlin(std::cos(hi + 1e-9), std::sin(hi + 1e-9)).stable);
  CHECK(cone.contains(0.5, 4.2));
  CHECK(cone.contains(0.0, 6.8));
  CHECK_FALSE(cone.contains(-0.3, 6.9));
  CHECK_FALSE(cone.contains(0.0, 0.0));
  // contains() agrees with the full report on random constants (the cone is convex, so one
  // interval of angles describes it)
  std::mt19937 rng(3u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double c10 = u(rng), c01 = u(rng) + 1e-3 * u(rng);
    CHECK(cone.contains(c10, c01) == drucker_mooney_rivlin(c10, c01).stable);
  }
}
