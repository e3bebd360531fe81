// How far the LS-DYNA and OpenRadioss viscous forms are from calib's Prony law (models/prony.hpp)
// on the specimens' histories, with the cards calib writes for them (calib/io/rubber_cards.hpp:
// long-term constants x g_inf, G_i = g_i mu0, tau_i). Incompressible homogeneous uniaxial
// stretch at a constant engineering strain rate, principal axes fixed (no rotation, so every
// objective rate is the plain time derivative); prints the peak nominal stress of each form and
// its difference from calib's (docs/cards.md "Rate-dependent rubber").
//
//   calib     Abaqus/Simo: S = S0 - DEV sum h_i, dh_i/dt = (g_i DEV S0 - h_i)/tau_i, on the
//             instantaneous constants (models::viscoelastic_incompressible).
//   MAT_077_H LS-DYNA Keyword Manual, *MAT_HYPERELASTIC_RUBBER remarks: a convolution of
//             g(t) = sum GI exp(-BETAI t) with the strain rate, added to the long-term
//             hyperelastic stress. Two readings of the manual's two forms:
//               cauchy  sigma_v = sum int 2 GI exp(-BETAI (t-s)) D'(s) ds (D' deviatoric rate of
//                       deformation, corotational);
//               pk2     S_v = sum int 2 GI exp(-BETAI (t-s)) dev E'(s) ds (Green strain rate,
//                       trace-free in the reference frame), sigma_v = F S_v F^T.
//   LAW42     OpenRadioss engine sigeps42.F (Prony branch, ISMSTR != 10): h_i(n+1) =
//             exp(-dt/tau_i) h_i(n) + exp(-dt/(2 tau_i)) [dev bbar(n+1) - dev bbar(n)], Kirchhoff
//             tau_v = sum G_i h_i (bbar = J^(-2/3) F F^T), added to the long-term Ogden stress.
// A small-strain history (stretch 1.0001 in 0.5 ms = tau_1) checks that the card conversion gives
// the same G(t): there all forms agree.
//
//   prony_forms [steps per ramp = 20000]
#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/viscoelastic_point.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using calib::models::PronySeries;

struct Material {
  const char* name;
  double c10, c01;  // instantaneous (calib's) split Mooney-Rivlin constants, MPa
};

struct History {
  const char* name;
  double lambda_end;  // final stretch
  double rate_per_s;  // engineering strain rate, 1/s
};

// Incompressible uniaxial Mooney-Rivlin: sigma_11 - sigma_33 (Cauchy) at stretch l.
double mr_cauchy(double c10, double c01, double l) {
  return 2.0 * (l * l - 1.0 / l) * (c10 + c01 / l);
}

struct Peaks {
  double calib = 0, dyna_cauchy = 0, dyna_pk2 = 0, law42 = 0, elastic0 = 0, elastic_inf = 0;
};

double peak_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v)
    if (std::fabs(x) > std::fabs(m)) m = x;
  return m;
}

Peaks run(const Material& mat, const PronySeries<double>& p, const History& h, int steps) {
  const double T = std::fabs(h.lambda_end - 1.0) / (h.rate_per_s * 1e-3);  // ms
  const double dt = T / steps;
  std::vector<double> t(steps + 1), l(steps + 1);
  for (int k = 0; k <= steps; ++k) {
    t[k] = k * dt;
    l[k] = 1.0 + (h.lambda_end - 1.0) * k / steps;
  }
  Peaks out;
  // calib: the instantaneous law relaxed (models/viscoelastic_point.hpp).
  const auto law = calib::models::MooneyRivlinSplit<double>::from_nu(mat.c10, mat.c01, 0.495);
  out.calib = peak_abs(
      calib::models::viscoelastic_incompressible(calib::models::Mode::uniaxial, law, p, t, l));

  // The card's constants (rubber_cards.hpp): long-term C10, C01 and absolute G_i.
  const double mu0 = 2.0 * (mat.c10 + mat.c01), ginf = p.g_inf();
  const double c10i = ginf * mat.c10, c01i = ginf * mat.c01;
  std::vector<double> G(p.n), tau(p.n);
  for (int i = 0; i < p.n; ++i) G[i] = p.g[i] * mu0, tau[i] = p.tau[i];

  std::vector<double> q_cauchy(p.n, 0.0);  // s_11 - s_33 per term
  std::vector<std::array<double, 2>> q_pk2(std::size_t(p.n),
                                           std::array<double, 2>{});  // S_11, S_33
  std::vector<double> h42(p.n, 0.0);                                  // (h_11 - h_33) per term
  std::vector<double> Pd, Pk, Pr, P0, Pinf;
  for (int k = 0; k <= steps; ++k) {
    const double lk = l[k];
    if (k > 0) {
      const double lp = l[k - 1];
      for (int i = 0; i < p.n; ++i) {
        const double x = dt / tau[i], a = std::exp(-x), b = (1.0 - a) / x;
        // Cauchy reading: s_11 - s_33 = 2 G (3/2) int exp(..) d ln(l); exact for a constant
        // log-strain rate over the step.
        q_cauchy[i] = a * q_cauchy[i] + 3.0 * G[i] * b * std::log(lk / lp);
        // PK2 reading: dev E' in the reference frame, E = diag(l^2 - 1, 1/l - 1, 1/l - 1)/2.
        const double dE1 = 0.5 * (lk * lk - lp * lp), dE3 = 0.5 * (1.0 / lk - 1.0 / lp);
        const double tr = (dE1 + 2.0 * dE3) / 3.0;
        q_pk2[i][0] = a * q_pk2[i][0] + 2.0 * G[i] * b * (dE1 - tr);
        q_pk2[i][1] = a * q_pk2[i][1] + 2.0 * G[i] * b * (dE3 - tr);
        // LAW42 (sigeps42.F): the increment of dev bbar, bbar = diag(l^2, 1/l, 1/l) at J = 1.
        h42[i] = a * h42[i] + std::exp(-0.5 * x) * ((lk * lk - 1.0 / lk) - (lp * lp - 1.0 / lp));
      }
    }
    const double s_inf = mr_cauchy(c10i, c01i, lk);
    double vd = 0.0, vk = 0.0, vr = 0.0;
    for (int i = 0; i < p.n; ++i) {
      vd += q_cauchy[i];
      vk += lk * lk * q_pk2[i][0] - q_pk2[i][1] / lk;  // (F S F^T)_11 - _33
      vr += G[i] * h42[i];
    }
    Pd.push_back((s_inf + vd) / lk);
    Pk.push_back((s_inf + vk) / lk);
    Pr.push_back((s_inf + vr) / lk);
    P0.push_back(mr_cauchy(mat.c10, mat.c01, lk) / lk);
    Pinf.push_back(s_inf / lk);
  }
  out.dyna_cauchy = peak_abs(Pd);
  out.dyna_pk2 = peak_abs(Pk);
  out.law42 = peak_abs(Pr);
  out.elastic0 = peak_abs(P0);
  out.elastic_inf = peak_abs(Pinf);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 20000;
  if (steps < 10) {
    std::fprintf(stderr, "usage: prony_forms [steps per ramp >= 10]\n");
    return 2;
  }
  const PronySeries<double> p{2, {0.25, 0.15}, {0.5, 1000.0}};
  const Material mats[] = {{"C10 0.5, C01 4.2 ([KM07] Table 1)", 0.5, 4.2},
                           {"C10 4.2, C01 0.5", 4.2, 0.5}};
  const History hist[] = {{"small strain 1.0001, 0.2/s", 1.0001, 0.2},
                          {"tension 1.4, 0.01/s", 1.4, 0.01},
                          {"tension 1.4, 1/s", 1.4, 1.0},
                          {"compression 0.3, 400/s", 0.3, 400.0},
                          {"compression 0.3, 2800/s", 0.3, 2800.0}};
  std::printf(
      "Prony g = (0.25, 0.15), tau = (0.5, 1000) ms; incompressible uniaxial, %d steps a "
      "ramp.\nPeak nominal stress (MPa): instantaneous and long-term elastic, calib's law; "
      "the others' peak |P| minus calib's (%% of calib's).\n",
      steps);
  for (const auto& m : mats) {
    std::printf("\n%s\n", m.name);
    std::printf("%-28s %11s %11s %11s | %9s %9s %9s\n", "history", "P elast0", "P long", "P calib",
                "077H cau", "077H pk2", "LAW42");
    for (const auto& h : hist) {
      const Peaks r = run(m, p, h, steps);
      // Difference of the peak magnitudes: negative = the form is softer than calib's law.
      const auto d = [&](double x) {
        return 100.0 * (std::fabs(x) - std::fabs(r.calib)) / std::fabs(r.calib);
      };
      std::printf("%-28s %11.5g %11.5g %11.5g | %+9.3f %+9.3f %+9.3f\n", h.name, r.elastic0,
                  r.elastic_inf, r.calib, d(r.dyna_cauchy), d(r.dyna_pk2), d(r.law42));
    }
  }
  return 0;
}
