// The viscoelastic material point (models/viscoelastic_point.hpp, models/prony.hpp) against
// independent references: the relaxation function after a step (G(t) = G0 g_R(t), Abaqus
// Theory Guide 4.8.2), the Boltzmann integral of linear viscoelasticity under a constant strain
// rate at small strain, the hereditary integral of a large-strain cycle evaluated by fine
// quadrature for neo-Hookean rubber (S_D written out here), the Jet derivatives against
// central differences, and the compressible point against the incompressible one.
#include "models/mooney_rivlin.hpp"
#include "models/viscoelastic_point.hpp"
#include "models/yeoh.hpp"

#include <catch2/catch.hpp>
#include <ceres/jet.h>

#include <cmath>
#include <vector>

using namespace calib::models;

namespace {

PronySeries<double> two_terms() {
  PronySeries<double> p;
  p.n = 2;
  p.g = {0.3, 0.2, 0.0, 0.0};
  p.tau = {0.5, 5.0, 1.0, 1.0};  // ms
  return p;
}

// Piecewise-linear stretch at time t through the knots (tk, lk).
double knot_stretch(const std::vector<double>& tk, const std::vector<double>& lk, double t) {
  for (std::size_t i = 1; i < tk.size(); ++i)
    if (t <= tk[i]) return lk[i - 1] + (lk[i] - lk[i - 1]) * (t - tk[i - 1]) / (tk[i] - tk[i - 1]);
  return lk.back();
}

// Uniaxial incompressible neo-Hookean (mu = 2 C10) under the Prony series by the hereditary
// integral h_i(t) = int_0^t g_i / tau_i exp(-(t - s) / tau_i) S_D(s) ds, S_D = 2 C10 (I -
// I1/3 C^-1): S_D11 = 2 C10 (1 - I1 / (3 l^2)), S_D33 = 2 C10 (1 - I1 l / 3), I1 = l^2 + 2 / l;
// P = mu (l - l^-2) - (l^2 H11 - l^-1 H33) / l (the C^-1 part of DEV cancels with the
// pressure). The integrals by the trapezoid rule on n steps, marched as exponential sums.
std::vector<double> hereditary_neo_hookean(double c10, const PronySeries<double>& p,
                                           const std::vector<double>& tk,
                                           const std::vector<double>& lk,
                                           const std::vector<double>& at, int n) {
  auto sd = [&](double l) {
    const double I1 = l * l + 2.0 / l;
    return std::array<double, 2>{2 * c10 * (1 - I1 / (3 * l * l)), 2 * c10 * (1 - I1 * l / 3)};
  };
  std::vector<double> out;
  std::array<std::array<double, 2>, kMaxPronyTerms> h{};
  double t = at.front();
  std::array<double, 2> sd_prev = sd(knot_stretch(tk, lk, t));
  for (double target : at) {
    const double dt = (target - t) / n;
    for (int s = 0; s < n && dt > 0; ++s) {
      const double t1 = t + dt;
      const auto sd1 = sd(knot_stretch(tk, lk, t1));
      for (int i = 0; i < p.n; ++i) {
        const double a = std::exp(-dt / p.tau[i]), w = p.g[i] / p.tau[i] * dt / 2;
        for (int c = 0; c < 2; ++c) h[i][c] = a * h[i][c] + w * (a * sd_prev[c] + sd1[c]);
      }
      sd_prev = sd1;
      t = t1;
    }
    const double l = knot_stretch(tk, lk, target);
    double H11 = 0, H33 = 0;
    for (int i = 0; i < p.n; ++i) H11 += h[i][0], H33 += h[i][1];
    out.push_back(2 * c10 * (l - 1 / (l * l)) - (l * l * H11 - H33 / l) / l);
  }
  return out;
}

}  // namespace

TEST_CASE("a stretch step relaxes as P0(lambda) g_R(t) in every mode", "[viscoelastic]") {
  // A step (two samples at t = 0) and a hold: S_D is constant, so the update is exact and the
  // nominal stress is the instantaneous closed form times the relaxation function.
  const auto p = two_terms();
  const std::vector<double> t{0.0, 0.0, 0.1, 0.5, 2.0, 7.0, 40.0};
  const double lam = 1.8;
  const std::vector<double> l{1.0, lam, lam, lam, lam, lam, lam};
  const auto yeoh = Yeoh<double>::from_nu(0.4, -0.02, 0.003, 0.495);
  const auto mr = MooneyRivlinSplit<double>::from_nu(0.3, 0.1, 0.495);
  for (Mode m : {Mode::uniaxial, Mode::equibiaxial, Mode::planar}) {
    const auto Py = viscoelastic_incompressible(m, yeoh, p, t, l);
    const auto Pm = viscoelastic_incompressible(m, mr, p, t, l);
    for (std::size_t k = 1; k < t.size(); ++k) {
      // Round-off of a few operations on O(1) numbers.
      CHECK(Py[k] ==
            Approx(yeoh.nominal_incompressible(m, lam) * p.relaxation(t[k])).epsilon(1e-12));
      CHECK(Pm[k] == Approx(mr.nominal_incompressible(m, lam) * p.relaxation(t[k])).epsilon(1e-12));
    }
    CHECK(Py.front() == Approx(0.0).margin(1e-15));
  }
  // The long-term limit is the relaxed law of long_term_material.
  CHECK(p.relaxation(1e9) == Approx(0.5).epsilon(1e-12));
}

TEST_CASE("small strain at constant rate follows the Boltzmann integral", "[viscoelastic]") {
  // Linear viscoelasticity, uniaxial, incompressible (E0 = 3 mu0): at constant strain rate r,
  // P(t) = E0 r [t - sum g_i (t - tau_i (1 - exp(-t / tau_i)))].
  const auto p = two_terms();
  const auto law = MooneyRivlinSplit<double>::from_nu(0.3, 0.1, 0.495);
  const double E0 = 3.0 * law.shear_modulus(), rate = 1e-5;  // 1/ms: 1e-4 strain at 10 ms
  std::vector<double> t, l;
  for (int k = 0; k <= 20; ++k) t.push_back(0.5 * k), l.push_back(1.0 + rate * 0.5 * k);
  const auto P = viscoelastic_incompressible(Mode::uniaxial, law, p, t, l);
  for (std::size_t k = 1; k < t.size(); ++k) {
    double ref = t[k];
    for (int i = 0; i < p.n; ++i)
      ref -= p.g[i] * (t[k] - p.tau[i] * (1 - std::exp(-t[k] / p.tau[i])));
    ref *= E0 * rate;
    // Finite-strain terms are O(strain) = 1e-4 relative; the steps (dt = tau_1) are exact for
    // a linear driver, which S_D is to the same order.
    CHECK(P[k] == Approx(ref).epsilon(3e-4));
  }
}

TEST_CASE("a large-strain cycle matches the hereditary integral", "[viscoelastic]") {
  // Load to stretch 2.5 in 10 ms, unload to 1.2 by 20 ms, hold to 40 ms; neo-Hookean (Yeoh
  // with C20 = C30 = 0). The reference integrates the hereditary integral by the trapezoid rule
  // with 4000 steps per output interval (error ~1e-9 of the peak).
  const auto p = two_terms();
  const double c10 = 0.25;
  const auto law = Yeoh<double>::from_nu(c10, 0.0, 0.0, 0.495);
  const std::vector<double> tk{0.0, 10.0, 20.0, 40.0}, lk{1.0, 2.5, 1.2, 1.2};
  std::vector<double> t, l;
  for (int k = 0; k <= 80; ++k) t.push_back(0.5 * k), l.push_back(knot_stretch(tk, lk, 0.5 * k));
  const auto ref = hereditary_neo_hookean(c10, p, tk, lk, t, 4000);
  double peak = 0.0;
  for (double v : ref) peak = std::max(peak, std::abs(v));
  auto max_error = [&](int substeps) {
    const auto P = viscoelastic_incompressible(Mode::uniaxial, law, p, t, l, substeps);
    double e = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) e = std::max(e, std::abs(P[k] - ref[k]));
    return e / peak;
  };
  const double e1 = max_error(1), e2 = max_error(2), e8 = max_error(8);
  // dt = tau_1 with S_D curved in time: 4.4e-4 of the peak at 1 substep, 6.9e-6 at 8, falling
  // as dt^2 (the update is exact for S_D linear over a step, so its error is the curvature's).
  CHECK(e1 < 1e-3);
  CHECK(e8 < 2e-5);
  CHECK(e1 / e2 == Approx(4.0).epsilon(0.25));
}

TEST_CASE("Jet derivatives of the point match central differences", "[viscoelastic]") {
  using J = ceres::Jet<double, 3>;
  const std::vector<double> t{0.0, 2.0, 4.0, 6.0, 12.0}, l{1.0, 1.6, 2.2, 1.7, 1.7};
  auto stress = [&](double c10, double g1, double tau1) {
    PronySeries<double> p = two_terms();
    p.g[0] = g1, p.tau[0] = tau1;
    return viscoelastic_incompressible(Mode::uniaxial,
                                       Yeoh<double>::from_nu(c10, -0.01, 0.002, 0.495), p, t, l);
  };
  const double c10 = 0.3, g1 = 0.3, tau1 = 0.5;
  PronySeries<J> pj;
  pj.n = 2;
  pj.g = {J(g1, 1), J(0.2), J(0.0), J(0.0)};
  pj.tau = {J(tau1, 2), J(5.0), J(1.0), J(1.0)};
  const auto law = Yeoh<J>::from_nu(J(c10, 0), J(-0.01), J(0.002), J(0.495));
  const auto P = viscoelastic_incompressible(Mode::uniaxial, law, pj, t, l);
  const double h = 1e-6;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double d0 = (stress(c10 + h, g1, tau1)[k] - stress(c10 - h, g1, tau1)[k]) / (2 * h);
    const double d1 = (stress(c10, g1 + h, tau1)[k] - stress(c10, g1 - h, tau1)[k]) / (2 * h);
    const double d2 = (stress(c10, g1, tau1 + h)[k] - stress(c10, g1, tau1 - h)[k]) / (2 * h);
    // Central differences at h = 1e-6: truncation ~h^2, round-off ~1e-16 / h = 1e-10.
    // round-off ~1e-16 P / h ~ 1e-10 absolute (the tau derivative is ~5e-6).
    CHECK(P[k].v[0] == Approx(d0).epsilon(1e-7).margin(1e-9));
    CHECK(P[k].v[1] == Approx(d1).epsilon(1e-7).margin(1e-9));
    CHECK(P[k].v[2] == Approx(d2).epsilon(1e-7).margin(1e-9));
  }
}

TEST_CASE("the compressible point approaches the incompressible one", "[viscoelastic]") {
  // nu = 0.4999: K / mu0 = 2 (1 + nu) / (3 (1 - 2 nu)) = 5000, so the volume change and the
  // stress difference it makes are ~1e-4 of the stress; 1e-3 of the peak leaves a margin.
  const auto p = two_terms();
  const auto law = Yeoh<double>::from_nu(0.3, -0.01, 0.002, 0.4999);
  std::vector<double> t, l;
  for (int k = 0; k <= 40; ++k)
    t.push_back(0.5 * k), l.push_back(k <= 20 ? 1 + 0.06 * k : 2.2 - 0.03 * (k - 20));
  const auto inc = viscoelastic_incompressible(Mode::uniaxial, law, p, t, l);
  const auto cmp = viscoelastic_compressible(Mode::uniaxial, law, p, t, l);
  double peak = 0.0;
  for (double v : inc) peak = std::max(peak, std::abs(v));
  for (std::size_t k = 0; k < t.size(); ++k) {
    CHECK(cmp.P[k] == Approx(inc[k]).margin(1e-3 * peak));
    // The free stretch stays near the incompressible l^-1/2.
    CHECK(cmp.s[k] == Approx(1.0 / std::sqrt(l[k])).epsilon(1e-3));
  }
}
