// Verification of models/j2_plasticity.hpp (MAT_024, docs/theory.md 5.7).
//
// Every check is against something the return map does not compute itself: the [KM07] Table 2
// numbers, closed-form homogeneous states (uniaxial, equibiaxial, pure shear), the yield
// function written out here in principal-difference form, the table interpolated here with
// its own loop, central finite differences of the map, and the 3-D return with sigma33 = 0
// iterated (docs/theory.md 5.7: "simpler, also acceptable"), which solves the same discrete
// equations by a different algorithm.
//
// Why the Table 2 tolerances are tiny: on a proportional (radial) path the backward-Euler
// radial return keeps the flow direction fixed, so it is exact for ANY step size — the only
// step-size error is in reading the curve BETWEEN steps. Two versions are checked: (a) steps
// that land exactly on the table points (round-off tolerance), (b) uniform small steps with
// the table point read by linear interpolation between the two bracketing steps, whose error
// at a kink with slopes H- / H+ is at most |H+ - H-| h / 4 (h = plastic-strain spacing of
// the two steps), used as the tolerance.
#include "models/j2_plasticity.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace calib::models;
using V3 = Vec3<double>;
using V6 = Vec6<double>;
using M3 = Mat3<double>;
using M6 = Mat6<double>;

namespace {

constexpr double kE = 72.0e3;  // [KM07] 7.2
constexpr double kNu = 0.33;

// ---- independent references ------------------------------------------------------------

// Table interpolation with the last segment extrapolated, written without the law's code.
double ref_sigma_y(const HardeningTable& t, double ep) {
  const std::size_t n = t.plastic_strain.size();
  if (n == 1) return t.stress[0];  // perfectly plastic
  std::size_t i = 0;
  while (i + 2 < n && ep >= t.plastic_strain[i + 1]) ++i;
  const double slope =
      (t.stress[i + 1] - t.stress[i]) / (t.plastic_strain[i + 1] - t.plastic_strain[i]);
  return t.stress[i] + slope * (ep - t.plastic_strain[i]);
}

double ref_slope(const HardeningTable& t, std::size_t seg) {
  return (t.stress[seg + 1] - t.stress[seg]) / (t.plastic_strain[seg + 1] - t.plastic_strain[seg]);
}

// Von Mises in principal-difference form (a different expression from the law's).
double ref_q3(const V6& s) {
  const double a = s[0] - s[1], b = s[1] - s[2], c = s[2] - s[0];
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
}
double ref_qps(const V3& s) { return ref_q3(V6{s[0], s[1], 0.0, s[2], 0.0, 0.0}); }

M6 ref_C3(double E, double nu) {
  const double G = E / (2 * (1 + nu)), lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  M6 C = M6::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C(i, j) = lam + (i == j ? 2 * G : 0.0);
  for (int i = 3; i < 6; ++i) C(i, i) = G;
  return C;
}
M3 ref_Cps(double E, double nu) {
  M3 C;
  C << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
  return C * (E / (1 - nu * nu));
}

double max_abs(const auto& m) { return m.cwiseAbs().maxCoeff(); }

// ---- strain-driven homogeneous drivers ----------------------------------------------------

// Uniaxial stress in 3-D: prescribed de11, lateral de22 = de33 iterated (Newton on the tangent
// block) until |sigma22|, |sigma33| <= 1e-10 MPa; shears stay zero.
struct Uni3D {
  J2Result3D r;
  V6 deps;
};
Uni3D uniaxial_step_3d(const PiecewiseLinearJ2& law, const J2State& st, double d11,
                       double guess_lat) {
  V6 de = V6::Zero();
  de[0] = d11;
  de[1] = de[2] = guess_lat;
  for (int it = 0; it < 50; ++it) {
    const J2Result3D r = law.update_3d(st, de);
    const Eigen::Vector2d res{r.stress[1], r.stress[2]};
    if (res.cwiseAbs().maxCoeff() <= 1e-10) return {r, de};
    const Eigen::Matrix2d J = r.tangent.block<2, 2>(1, 1);
    de.segment<2>(1) -= J.lu().solve(res);
  }
  FAIL("uniaxial 3-D lateral iteration did not converge");
  return {};
}

// Uniaxial stress in plane stress: prescribed de11, de22 iterated so sigma22 = 0.
struct UniPS {
  PlaneStressResult r;
  V3 deps;
};
UniPS uniaxial_step_ps(const PiecewiseLinearJ2& law, const PlaneStressState& st, double d11,
                       double guess22) {
  V3 de{d11, guess22, 0.0};
  for (int it = 0; it < 50; ++it) {
    const PlaneStressResult r = law.update_plane_stress(st, de);
    if (std::abs(r.stress[1]) <= 1e-10) return {r, de};
    de[1] -= r.stress[1] / r.tangent(1, 1);
  }
  FAIL("uniaxial plane-stress lateral iteration did not converge");
  return {};
}

// A sample of a driven path: effective plastic strain, axial stress, total strains.
struct Sample {
  double ep, s11, e11, e22, e33;
  bool plastic;
};

std::vector<Sample> drive_uniaxial_3d(const PiecewiseLinearJ2& law,
                                      const std::vector<double>& e11_targets, int substeps,
                                      double* worst_f = nullptr) {
  const HardeningTable t{law.table_plastic_strain(), law.table_stress()};
  std::vector<Sample> out;
  J2State st;
  V6 eps = V6::Zero();
  double lat = -kNu;  // lateral/axial increment ratio, updated from the last step
  for (double target : e11_targets) {
    const double d = (target - eps[0]) / substeps;
    for (int k = 0; k < substeps; ++k) {
      const Uni3D u = uniaxial_step_3d(law, st, d, lat * d);
      lat = u.deps[1] / d;
      eps += u.deps;
      st = u.r.state();
      if (u.r.plastic && worst_f) {
        const double sy = ref_sigma_y(t, st.eps_p);
        *worst_f = std::max(*worst_f, std::abs(ref_q3(st.stress) - sy) / sy);
      }
      out.push_back({st.eps_p, st.stress[0], eps[0], eps[1], eps[2], u.r.plastic});
    }
  }
  return out;
}

std::vector<Sample> drive_uniaxial_ps(const PiecewiseLinearJ2& law,
                                      const std::vector<double>& e11_targets, int substeps,
                                      double* worst_f = nullptr) {
  const HardeningTable t{law.table_plastic_strain(), law.table_stress()};
  std::vector<Sample> out;
  PlaneStressState st;
  V3 eps = V3::Zero();
  double e33 = 0.0;
  double lat = -kNu;
  for (double target : e11_targets) {
    const double d = (target - eps[0]) / substeps;
    for (int k = 0; k < substeps; ++k) {
      const UniPS u = uniaxial_step_ps(law, st, d, lat * d);
      lat = u.deps[1] / d;
      eps += u.deps;
      e33 += u.r.deps33;
      st = u.r.state();
      if (u.r.plastic && worst_f) {
        const double sy = ref_sigma_y(t, st.eps_p);
        *worst_f = std::max(*worst_f, std::abs(ref_qps(st.stress) - sy) / sy);
      }
      out.push_back({st.eps_p, st.stress[0], eps[0], eps[1], e33, u.r.plastic});
    }
  }
  return out;
}

// Total axial strain at which uniaxial stress reaches table point k: e11 = sigma/E + eps_p
// (uniaxial J2: plastic strain (1, -1/2, -1/2) eps_p).
std::vector<double> uniaxial_targets(const HardeningTable& t, double E) {
  std::vector<double> e;
  for (std::size_t k = 0; k < t.stress.size(); ++k)
    e.push_back(t.stress[k] / E + t.plastic_strain[k]);
  return e;
}

// Read the (eps_p, sigma11) record at the table points: interpolate between the bracketing
// plastic samples; return the worst |error| / tolerance ratio and the worst absolute error.
struct ReadBack {
  double worst_ratio = 0.0, worst_err = 0.0;
};
ReadBack read_table_points(const std::vector<Sample>& s, const HardeningTable& t) {
  std::vector<Sample> p;
  for (const auto& x : s)
    if (x.plastic) p.push_back(x);
  REQUIRE(p.size() > 2);
  ReadBack rb;
  for (std::size_t k = 0; k < t.stress.size(); ++k) {
    const double ek = t.plastic_strain[k];
    std::size_t j = 0;  // p[j].ep <= ek < p[j+1].ep; k = 0 extrapolates back from segment 0
    while (j + 2 < p.size() && p[j + 1].ep <= ek) ++j;
    REQUIRE(p[j + 1].ep >= ek);
    const double h = p[j + 1].ep - p[j].ep;
    const double v = p[j].s11 + (p[j + 1].s11 - p[j].s11) * (ek - p[j].ep) / h;
    const double kink = (k == 0 || k + 1 == t.stress.size())
                            ? 0.0
                            : std::abs(ref_slope(t, k) - ref_slope(t, k - 1));
    const double tol = kink * h / 4.0 + 1e-7;  // + 1e-7 MPa: round-off of the interpolation
    const double err = std::abs(v - t.stress[k]);
    CHECK(err <= tol);
    rb.worst_ratio = std::max(rb.worst_ratio, err / tol);
    rb.worst_err = std::max(rb.worst_err, err);
  }
  return rb;
}

}  // namespace

// ------------------------------------------------------------------------------------------

TEST_CASE("hardening: Table 2 interpolation, last segment extrapolated, bilinear Eh", "[j2]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  for (std::size_t k = 0; k < t.stress.size(); ++k)
    CHECK(law.yield_stress(t.plastic_strain[k]) == Approx(t.stress[k]).epsilon(1e-14));
  // Midpoint of segment 3 by hand: (351.1 + 380.7)/2.
  CHECK(law.yield_stress(0.5 * (0.00752 + 0.01781)) == Approx(365.9).epsilon(1e-14));
  // Beyond the last point: slope of the last segment, 32.8 / 0.02271 MPa.
  const double H_last = (495.0 - 462.2) / (0.08906 - 0.06635);
  CHECK(law.yield_stress(0.15) == Approx(495.0 + H_last * (0.15 - 0.08906)).epsilon(1e-14));
  CHECK(law.yield_stress(1.0) == Approx(495.0 + H_last * (1.0 - 0.08906)).epsilon(1e-14));
  CHECK(law.hardening_modulus(0.5) == Approx(H_last).epsilon(1e-14));
  // Right-hand slope at a kink, first segment at 0.
  CHECK(law.hardening_modulus(0.0) == Approx((315.4 - 276.0) / 0.002405).epsilon(1e-14));
  CHECK(law.hardening_modulus(0.00426) ==
        Approx((351.1 - 332.8) / (0.00752 - 0.00426)).epsilon(1e-14));

  // Bilinear SIGY/ETAN: Eh = E ETAN / (E - ETAN).
  const PiecewiseLinearJ2 bl(kE, kNu, BilinearHardening{276.0, 1000.0});
  const double Eh = kE * 1000.0 / (kE - 1000.0);
  CHECK(bl.hardening_modulus(0.3) == Approx(Eh).epsilon(1e-14));
  CHECK(bl.yield_stress(0.3) == Approx(276.0 + Eh * 0.3).epsilon(1e-14));
  const PiecewiseLinearJ2 pp(
      J2Material{kE, kNu, 2.7e-3, {{0.0}, {250.0}}});  // one point: perfectly plastic
  CHECK(pp.yield_stress(0.7) == 250.0);
  CHECK(pp.hardening_modulus(0.7) == 0.0);

  // Inputs the return map cannot honour are rejected.
  CHECK_THROWS(
      PiecewiseLinearJ2(J2Material{kE, kNu, 2.7e-3, {{0.0, 0.1}, {300.0, 290.0}}}));  // softening
  CHECK_THROWS(PiecewiseLinearJ2(
      J2Material{kE, kNu, 2.7e-3, {{0.0, 0.0}, {300.0, 310.0}}}));  // repeated eps_p
  CHECK_THROWS(
      PiecewiseLinearJ2(J2Material{kE, kNu, 2.7e-3, {{0.01, 0.1}, {300.0, 310.0}}}));  // not from 0
  CHECK_THROWS(PiecewiseLinearJ2(kE, kNu, BilinearHardening{276.0, kE}));
}

TEST_CASE("3-D uniaxial strain-driven test reproduces Table 2", "[j2][3d][table2]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  std::vector<double> targets = uniaxial_targets(t, kE);

  SECTION("steps landing on the table points: exact to round-off, for 1 or 200 steps per segment") {
    for (int sub : {1, 200}) {
      double worst_f = 0.0, worst = 0.0, worst_ep = 0.0;
      const auto s = drive_uniaxial_3d(law, targets, sub, &worst_f);
      for (std::size_t k = 0; k < t.stress.size(); ++k) {
        const Sample& x = s[(k + 1) * sub - 1];
        worst = std::max(worst, std::abs(x.s11 - t.stress[k]));
        worst_ep = std::max(worst_ep, std::abs(x.ep - t.plastic_strain[k]));
        // Lateral strains of uniaxial J2: -nu sigma/E - eps_p/2 (closed form).
        CHECK(x.e22 == Approx(-kNu * t.stress[k] / kE - 0.5 * t.plastic_strain[k]).margin(1e-13));
        CHECK(x.e33 == Approx(x.e22).margin(1e-13));
      }
      // 1e-8 MPa: lateral stresses are driven to 1e-10 MPa and the consistency equation to
      // 1e-13 relative; nothing in the path amplifies them.
      CHECK(worst <= 1e-8);
      CHECK(worst_ep <= 1e-13);
      CHECK(worst_f <= 1e-10);
      std::printf(
          "[j2] 3D uniaxial, %3d step(s)/segment: max |s11 - Table2| = %.3g MPa, max |ep - Table2| "
          "= %.3g, "
          "max yield residual = %.3g\n",
          sub, worst, worst_ep, worst_f);
    }
  }

  SECTION("uniform small steps (de11 = 2e-5), table points read between steps") {
    double worst_f = 0.0;
    const auto s = drive_uniaxial_3d(law, {0.13}, 6500, &worst_f);
    const ReadBack rb = read_table_points(s, t);
    CHECK(worst_f <= 1e-10);
    std::printf(
        "[j2] 3D uniaxial, de11 = 2e-5: max |s11 - Table2| = %.3g MPa (worst err/bound %.3g), "
        "max yield residual = %.3g\n",
        rb.worst_err, rb.worst_ratio, worst_f);
    // Elastic part: every step before first yield is elastic with s11 = E e11 (< 276).
    for (const auto& x : s) {
      if (x.plastic) break;
      CHECK(x.s11 == Approx(kE * x.e11).epsilon(1e-12));
      CHECK(x.s11 < 276.0);
    }
  }
}

TEST_CASE("plane-stress uniaxial strain-driven test reproduces Table 2", "[j2][ps][table2]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  const std::vector<double> targets = uniaxial_targets(t, kE);

  SECTION("steps landing on the table points") {
    for (int sub : {1, 200}) {
      double worst_f = 0.0, worst = 0.0, worst_ep = 0.0, worst_e33 = 0.0;
      const auto s = drive_uniaxial_ps(law, targets, sub, &worst_f);
      const auto s3 = drive_uniaxial_3d(law, targets, sub);
      for (std::size_t k = 0; k < t.stress.size(); ++k) {
        const std::size_t i = (k + 1) * sub - 1;
        const Sample& x = s[i];
        worst = std::max(worst, std::abs(x.s11 - t.stress[k]));
        worst_ep = std::max(worst_ep, std::abs(x.ep - t.plastic_strain[k]));
        const double lat = -kNu * t.stress[k] / kE - 0.5 * t.plastic_strain[k];
        CHECK(x.e22 == Approx(lat).margin(1e-13));
        // Accumulated thickness strain increments vs the closed form and vs the 3-D run.
        CHECK(x.e33 == Approx(lat).margin(1e-13));
        CHECK(x.e33 == Approx(s3[i].e33).margin(1e-13));
        worst_e33 = std::max(worst_e33, std::abs(x.e33 - lat));
      }
      CHECK(worst <= 1e-8);
      CHECK(worst_ep <= 1e-13);
      CHECK(worst_f <= 1e-10);
      std::printf(
          "[j2] PS uniaxial, %3d step(s)/segment: max |s11 - Table2| = %.3g MPa, max |ep - Table2| "
          "= %.3g, "
          "max |e33 - closed form| = %.3g, max yield residual = %.3g\n",
          sub, worst, worst_ep, worst_e33, worst_f);
    }
  }

  SECTION("uniform small steps (de11 = 2e-5)") {
    double worst_f = 0.0;
    const auto s = drive_uniaxial_ps(law, {0.13}, 6500, &worst_f);
    const ReadBack rb = read_table_points(s, t);
    CHECK(worst_f <= 1e-10);
    std::printf(
        "[j2] PS uniaxial, de11 = 2e-5: max |s11 - Table2| = %.3g MPa (worst err/bound %.3g), "
        "max yield residual = %.3g\n",
        rb.worst_err, rb.worst_ratio, worst_f);
  }
}

TEST_CASE("beyond the last Table 2 point the uniaxial curve follows the last segment",
          "[j2][table2]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const double H_last = (495.0 - 462.2) / (0.08906 - 0.06635);
  for (double ep : {0.1, 0.15, 0.3}) {
    const double s_ref = 495.0 + H_last * (ep - 0.08906);
    const double e11 = s_ref / kE + ep;
    const auto s3 = drive_uniaxial_3d(law, {e11}, 100);
    const auto sp = drive_uniaxial_ps(law, {e11}, 100);
    CHECK(s3.back().s11 == Approx(s_ref).margin(1e-8));
    CHECK(sp.back().s11 == Approx(s_ref).margin(1e-8));
    CHECK(s3.back().ep == Approx(ep).margin(1e-13));
    CHECK(sp.back().ep == Approx(ep).margin(1e-13));
  }
}

TEST_CASE("bilinear SIGY/ETAN: uniaxial plastic slope is ETAN", "[j2][bilinear]") {
  const double sigy = 276.0, etan = 1500.0;
  const PiecewiseLinearJ2 law(kE, kNu, BilinearHardening{sigy, etan});
  // Reference: the definition of ETAN, sigma = sigy + ETAN (e11 - sigy/E) for e11 > sigy/E.
  for (double e11 : {0.01, 0.05, 0.2}) {
    const auto s3 = drive_uniaxial_3d(law, {e11}, 50);
    const auto sp = drive_uniaxial_ps(law, {e11}, 50);
    const double ref = sigy + etan * (e11 - sigy / kE);
    CHECK(s3.back().s11 == Approx(ref).margin(1e-8));
    CHECK(sp.back().s11 == Approx(ref).margin(1e-8));
  }
}

TEST_CASE("equibiaxial plane stress reaches sigma = sigma_y", "[j2][ps]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  // Equibiaxial: plastic strain (1/2, 1/2, -1) eps_p, so e11 = (1 - nu) sigma/E + eps_p/2 and
  // e33 = -2 nu sigma/E - eps_p.
  PlaneStressState st;
  double e11 = 0.0, e33 = 0.0, worst = 0.0, worst_f = 0.0, worst_e33 = 0.0;
  bool seen_plastic = false;
  for (std::size_t k = 0; k < t.stress.size(); ++k) {
    const double target = (1 - kNu) * t.stress[k] / kE + 0.5 * t.plastic_strain[k];
    const int sub = 100;
    const double d = (target - e11) / sub;
    for (int i = 0; i < sub; ++i) {
      const PlaneStressResult r = law.update_plane_stress(st, V3{d, d, 0.0});
      e11 += d;
      e33 += r.deps33;
      st = r.state();
      CHECK(st.stress[0] == Approx(st.stress[1]).epsilon(1e-14));
      CHECK(st.stress[2] == 0.0);
      if (r.plastic) {
        seen_plastic = true;
        const double sy = ref_sigma_y(t, st.eps_p);
        worst_f = std::max(worst_f, std::abs(ref_qps(st.stress) - sy) / sy);
      } else {
        CHECK(st.stress[0] <= 276.0);  // elastic part stays inside
        CHECK(st.stress[0] == Approx(kE / (1 - kNu) * e11).epsilon(1e-12));
      }
    }
    worst = std::max(worst, std::abs(st.stress[0] - t.stress[k]));
    worst_e33 =
        std::max(worst_e33, std::abs(e33 - (-2 * kNu * t.stress[k] / kE - t.plastic_strain[k])));
    CHECK(st.eps_p == Approx(t.plastic_strain[k]).margin(1e-13));
  }
  CHECK(seen_plastic);
  CHECK(worst <= 1e-8);
  CHECK(worst_e33 <= 1e-13);
  CHECK(worst_f <= 1e-10);
  std::printf(
      "[j2] PS equibiaxial: max |s - Table2| = %.3g MPa, max |e33 - closed form| = %.3g, "
      "max yield residual = %.3g\n",
      worst, worst_e33, worst_f);
}

TEST_CASE("pure shear yields at tau = sigma_y / sqrt(3)", "[j2][ps][3d]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  const double G = kE / (2 * (1 + kNu));
  const double tau_y = 276.0 / std::sqrt(3.0);
  // Onset: just below / above gamma_y = tau_y / G.
  const PlaneStressResult below = law.update_plane_stress({}, V3{0, 0, (1 - 1e-9) * tau_y / G});
  const PlaneStressResult above = law.update_plane_stress({}, V3{0, 0, (1 + 1e-6) * tau_y / G});
  CHECK_FALSE(below.plastic);
  CHECK(above.plastic);
  CHECK(above.stress[2] == Approx(tau_y).epsilon(1e-6));  // 1e-6: the overshoot, times H/(3G) < 1
  // Table points: plastic engineering shear sqrt(3) eps_p, so gamma = tau/G + sqrt(3) eps_p.
  PlaneStressState ps;
  J2State s3;
  double g = 0.0, worst_ps = 0.0, worst_3d = 0.0;
  for (std::size_t k = 0; k < t.stress.size(); ++k) {
    const double target = t.stress[k] / std::sqrt(3.0) / G + std::sqrt(3.0) * t.plastic_strain[k];
    const int sub = 50;
    const double d = (target - g) / sub;
    for (int i = 0; i < sub; ++i) {
      const PlaneStressResult r = law.update_plane_stress(ps, V3{0, 0, d});
      ps = r.state();
      CHECK(r.deps33 == 0.0);  // no in-plane dilatation, no plastic thinning in shear
      s3 = law.update_3d(s3, V6{0, 0, 0, d, 0, 0}).state();
    }
    g = target;
    CHECK(ps.stress[0] == 0.0);
    CHECK(ps.stress[1] == 0.0);
    worst_ps = std::max(worst_ps, std::abs(ps.stress[2] - t.stress[k] / std::sqrt(3.0)));
    worst_3d = std::max(worst_3d, std::abs(s3.stress[3] - t.stress[k] / std::sqrt(3.0)));
  }
  CHECK(worst_ps <= 1e-8);
  CHECK(worst_3d <= 1e-8);
  std::printf("[j2] pure shear: max |tau - sigma_y/sqrt3| PS = %.3g MPa, 3D = %.3g MPa\n", worst_ps,
              worst_3d);
}

// Random non-proportional paths: every plastic step lands on the yield surface, every step
// whose trial state is inside is purely elastic, and the plane-stress return equals the 3-D
// return with sigma33 = 0 iterated.
TEST_CASE("random paths: yield surface, elastic steps, plane stress == 3-D with sigma33 = 0",
          "[j2][random]") {
  std::mt19937 rng(20070101);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const HardeningTable convex{{0.0, 0.01, 0.02, 0.05},
                              {200.0, 210.0, 240.0, 400.0}};  // increasing slopes
  const HardeningTable perfect{{0.0}, {250.0}};
  double worst_f3 = 0.0, worst_fps = 0.0, worst_s = 0.0, worst_ep = 0.0, worst_e33 = 0.0;
  int max_it3 = 0, max_itps = 0, n_plastic = 0, n_elastic = 0;
  for (const HardeningTable& tab : {table2_aluminium(), convex, perfect}) {
    const PiecewiseLinearJ2 law(J2Material{kE, kNu, 2.7e-3, tab});
    const M6 C = ref_C3(kE, kNu);
    const M3 Cps = ref_Cps(kE, kNu);
    for (int path = 0; path < 20; ++path) {
      J2State s3;
      PlaneStressState ps;
      for (int step = 0; step < 60; ++step) {
        // Increments up to 3e-3 (several yield strains: crosses kinks), sometimes tiny.
        const double mag = (step % 7 == 3) ? 1e-5 : 3e-3;
        const V6 d6{mag * u(rng), mag * u(rng), mag * u(rng),
                    mag * u(rng), mag * u(rng), mag * u(rng)};

        // 3-D, general increment.
        const J2Result3D r = law.update_3d(s3, d6);
        const V6 trial = s3.stress + C * d6;
        const bool inside = ref_q3(trial) <= ref_sigma_y(tab, s3.eps_p);
        CHECK(r.plastic == !inside);
        if (r.plastic) {
          const double sy = ref_sigma_y(tab, r.eps_p);
          worst_f3 = std::max(worst_f3, std::abs(ref_q3(r.stress) - sy) / sy);
          CHECK(r.eps_p > s3.eps_p);
          max_it3 = std::max(max_it3, r.iterations);
        } else {
          CHECK(max_abs(r.stress - trial) <= 1e-12 * max_abs(trial));
          CHECK(r.eps_p == s3.eps_p);
        }
        s3 = r.state();

        // Plane stress, in-plane increment, vs 3-D with de33 iterated (secant-free Newton on
        // the 3-D tangent, |sigma33| <= 1e-10 MPa), transverse shear increments zero.
        const V3 d3{d6[0], d6[1], d6[3]};
        const PlaneStressResult q = law.update_plane_stress(ps, d3);
        const V3 trial_ps = ps.stress + Cps * d3;
        const bool inside_ps = ref_qps(trial_ps) <= ref_sigma_y(tab, ps.eps_p);
        CHECK(q.plastic == !inside_ps);
        if (q.plastic) {
          ++n_plastic;
          const double sy = ref_sigma_y(tab, q.eps_p);
          worst_fps = std::max(worst_fps, std::abs(ref_qps(q.stress) - sy) / sy);
          max_itps = std::max(max_itps, q.iterations);
        } else {
          ++n_elastic;
          CHECK(max_abs(q.stress - trial_ps) <= 1e-12 * max_abs(trial_ps));
          CHECK(q.eps_p == ps.eps_p);
        }
        const J2State ps_as_3d{V6{ps.stress[0], ps.stress[1], 0, ps.stress[2], 0, 0}, ps.eps_p};
        V6 de{d3[0], d3[1], -kNu / (1 - kNu) * (d3[0] + d3[1]), d3[2], 0, 0};
        J2Result3D r3;
        for (int it = 0; it < 50; ++it) {
          r3 = law.update_3d(ps_as_3d, de);
          if (std::abs(r3.stress[2]) <= 1e-10) break;
          de[2] -= r3.stress[2] / r3.tangent(2, 2);
        }
        REQUIRE(std::abs(r3.stress[2]) <= 1e-10);
        const double scale = ref_sigma_y(tab, q.eps_p);
        worst_s = std::max(
            worst_s, max_abs(V3{r3.stress[0], r3.stress[1], r3.stress[3]} - q.stress) / scale);
        worst_ep = std::max(worst_ep, std::abs(r3.eps_p - q.eps_p));
        worst_e33 = std::max(worst_e33, std::abs(de[2] - q.deps33));
        ps = q.state();
      }
    }
  }
  // Residual: solved to 1e-13 relative in the return map; 1e-10 is the brief's bar.
  CHECK(worst_f3 <= 1e-10);
  CHECK(worst_fps <= 1e-10);
  // PS vs 3-D per step from the same state: both solve one set of equations to 1e-13, the
  // 3-D side with |sigma33| <= 1e-10 MPa, so stresses agree to ~1e-12 sigma_y; 1e-10 allows
  // for the conditioning of the 3-D sigma33 iteration.
  CHECK(worst_s <= 1e-10);
  CHECK(worst_ep <= 1e-12);
  CHECK(worst_e33 <= 1e-12);
  CHECK(n_plastic > 1000);
  CHECK(n_elastic > 100);
  std::printf(
      "[j2] random paths (%d plastic / %d elastic PS steps): yield residual 3D %.3g, PS %.3g; "
      "PS vs 3D(s33=0): stress %.3g rel, ep %.3g, de33 %.3g; max iterations 3D %d, PS %d\n",
      n_plastic, n_elastic, worst_f3, worst_fps, worst_s, worst_ep, worst_e33, max_it3, max_itps);
}

TEST_CASE("elastic unloading from a plastic state is elastic, with the elastic tangent", "[j2]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const auto s = drive_uniaxial_3d(law, {0.02}, 40);
  J2State st{V6{s.back().s11, 0, 0, 0, 0, 0}, s.back().ep};
  const J2Result3D r = law.update_3d(st, V6{-1e-4, 0.33e-4, 0.33e-4, 0, 0, 0});
  CHECK_FALSE(r.plastic);
  CHECK(r.eps_p == st.eps_p);
  CHECK(max_abs(r.tangent - ref_C3(kE, kNu)) <= 1e-12 * kE);
  PlaneStressState p{V3{s.back().s11, 0, 0}, s.back().ep};
  const PlaneStressResult q = law.update_plane_stress(p, V3{-1e-4, 0.33e-4, 0});
  CHECK_FALSE(q.plastic);
  CHECK(max_abs(q.tangent - ref_Cps(kE, kNu)) <= 1e-12 * kE);
  CHECK(q.deps33 == Approx(-kNu / (1 - kNu) * (-1e-4 + 0.33e-4)).epsilon(1e-14));
}

// Central differences, h = 1e-8 in strain: truncation ~ h^2 |d3 sigma/d eps3| / 6 with the
// stress varying on a strain scale >= 1e-3 gives <= 1e-10 of E; the stress itself is known to
// the Newton tolerance, 1e-13 sigma_y ~ 5e-11 MPa, which gives 5e-11 / (2h) = 2.5e-3 MPa, i.e.
// 4e-8 of E. Both inside 1e-6. Steps whose end state (or a perturbed
// one) sits in a different hardening segment are skipped: there the map is only one-sided
// differentiable.
TEST_CASE("consistent tangents equal central finite differences of the return maps",
          "[j2][tangent]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-8;
  double worst3 = 0.0, worstps = 0.0, worst_sym3 = 0.0, worst_symps = 0.0;
  int n3 = 0, nps = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Start state: a random plastic preload, then a random increment (plastic most times).
    const double pre = 0.002 + 0.06 * (0.5 + 0.5 * u(rng));
    V6 dir{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    dir /= dir.norm();
    const J2State s0 = law.update_3d(J2State{}, pre * dir, false).state();
    const V6 d6 = 2e-3 * V6{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const J2Result3D r = law.update_3d(s0, d6);
    if (r.plastic) {
      M6 fd;
      bool same_seg = true;
      for (int j = 0; j < 6; ++j) {
        V6 dp = d6, dm = d6;
        dp[j] += h;
        dm[j] -= h;
        const J2Result3D rp = law.update_3d(s0, dp, false), rm = law.update_3d(s0, dm, false);
        same_seg = same_seg && rp.plastic && rm.plastic &&
                   law.segment(rp.eps_p) == law.segment(r.eps_p) &&
                   law.segment(rm.eps_p) == law.segment(r.eps_p);
        fd.col(j) = (rp.stress - rm.stress) / (2 * h);
      }
      if (same_seg) {
        ++n3;
        worst3 = std::max(worst3, max_abs(r.tangent - fd) / max_abs(r.tangent));
        worst_sym3 =
            std::max(worst_sym3, max_abs(r.tangent - r.tangent.transpose()) / max_abs(r.tangent));
      }
    }

    const V3 dir3 = V3{dir[0], dir[1], dir[3]}.normalized();
    const PlaneStressState p0 =
        law.update_plane_stress(PlaneStressState{}, pre * dir3, false).state();
    const V3 d3 = 2e-3 * V3{u(rng), u(rng), u(rng)};
    const PlaneStressResult q = law.update_plane_stress(p0, d3);
    if (q.plastic) {
      M3 fd;
      bool same_seg = true;
      for (int j = 0; j < 3; ++j) {
        V3 dp = d3, dm = d3;
        dp[j] += h;
        dm[j] -= h;
        const PlaneStressResult qp = law.update_plane_stress(p0, dp, false),
                                qm = law.update_plane_stress(p0, dm, false);
        same_seg = same_seg && qp.plastic && qm.plastic &&
                   law.segment(qp.eps_p) == law.segment(q.eps_p) &&
                   law.segment(qm.eps_p) == law.segment(q.eps_p);
        fd.col(j) = (qp.stress - qm.stress) / (2 * h);
      }
      if (same_seg) {
        ++nps;
        worstps = std::max(worstps, max_abs(q.tangent - fd) / max_abs(q.tangent));
        worst_symps =
            std::max(worst_symps, max_abs(q.tangent - q.tangent.transpose()) / max_abs(q.tangent));
      }
    }
  }
  CHECK(n3 > 100);
  CHECK(nps > 100);
  CHECK(worst3 <= 1e-6);
  CHECK(worstps <= 1e-6);
  // Associative flow: the consistent tangents are symmetric (to round-off).
  CHECK(worst_sym3 <= 1e-13);
  CHECK(worst_symps <= 1e-13);
  std::printf(
      "[j2] tangent vs central FD (h = 1e-8): 3D %.3g over %d states, PS %.3g over %d states; "
      "asymmetry 3D %.3g, PS %.3g\n",
      worst3, n3, worstps, nps, worst_sym3, worst_symps);
}

TEST_CASE("one huge step across every Table 2 kink converges onto the surface", "[j2][robust]") {
  const PiecewiseLinearJ2 law(paper_plate_material());
  const HardeningTable t = table2_aluminium();
  for (double e : {0.01, 0.1, 0.5}) {
    const PlaneStressResult q = law.update_plane_stress({}, V3{e, -0.4 * e, 0.3 * e});
    const double sy = ref_sigma_y(t, q.eps_p);
    CHECK(std::abs(ref_qps(q.stress) - sy) / sy <= 1e-10);
    CHECK(q.iterations <= 30);
    const J2Result3D r = law.update_3d({}, V6{e, -0.2 * e, -0.3 * e, 0.3 * e, 0.1 * e, 0});
    const double sy3 = ref_sigma_y(t, r.eps_p);
    CHECK(std::abs(ref_q3(r.stress) - sy3) / sy3 <= 1e-10);
    CHECK(r.iterations <= 30);
    std::printf("[j2] one step to |e| = %g: iterations PS %d (ep %.4f), 3D %d (ep %.4f)\n", e,
                q.iterations, q.eps_p, r.iterations, r.eps_p);
  }
}
