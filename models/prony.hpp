// Finite-strain viscoelasticity by a Prony series on the isochoric stress (docs/theory.md 1.9):
// the form Abaqus uses for *HYPERELASTIC with *VISCOELASTIC, TIME=PRONY (Abaqus Theory Guide
// 4.8.2 "Finite-strain viscoelasticity"; Simo 1987, CMAME 60; Holzapfel 2000, 6.10), for any
// rubber law of the open material contract whose energy is split into isochoric and volumetric
// parts (split, yeoh).
//
// The law's constants are the instantaneous response (Abaqus' convention without LONG TERM).
// With the law's PK2 stress S0(C) and its isochoric part S_D = DEV S0 = S0 - (S0 : C)/3 C^-1,
// each term i carries a stress-like internal variable h_i (reference configuration, so the
// update is objective by construction) with
//     dh_i/dt = (g_i S_D - h_i) / tau_i,           h_i(0) = 0,
//     S = S0 - DEV[ sum_i h_i ],
// so that the shear relaxation modulus is G(t) = G0 [1 - sum_i g_i (1 - exp(-t / tau_i))]
// (Abaqus' g_R(t)), the volumetric response stays elastic, and the long-term (relaxed) response
// is the law with its isochoric stress scaled by g_inf = 1 - sum_i g_i.
// Time step (exact when S_D varies linearly over the step; Taylor, Pister & Goudreau 1970), with
// x = dt / tau_i, a = exp(-x), b = (1 - a) / x:
//     h_i(n+1) = a h_i(n) + g_i [(1 - b) S_D(n+1) + (b - a) S_D(n)].
// It is unconditionally stable and exact for any dt in a step-and-hold (relaxation) history.
//
// Units: tau in ms (calib::units), g_i dimensionless.
//
// Example:
//   calib::models::MaterialSet m;  m.form = calib::models::RubberForm::split;
//   m.prony_terms = 1;  m.prony_g1 = 0.3;  m.prony_tau1_ms = 2.0;
//   auto p = calib::models::prony_series(m);     // p.n == 1, p.g[0] == 0.3
//   auto c = calib::models::prony_step(p, 0.1);  // coefficients of one 0.1 ms step
#pragma once

#include "models/material_set.hpp"
#include "models/rubber_law.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace calib::models {

inline constexpr int kMaxPronyTerms = 4;

template <class T = double> struct PronySeries {
  int n = 0;                            // active terms
  std::array<T, kMaxPronyTerms> g{};    // relative moduli of the instantaneous shear modulus
  std::array<T, kMaxPronyTerms> tau{};  // ms
  bool active() const { return n > 0; }
  T g_sum() const {
    T s(0.0);
    for (int i = 0; i < n; ++i) s += g[i];
    return s;
  }
  T g_inf() const { return T(1.0) - g_sum(); }  // long-term fraction of the isochoric stress
  // Normalised shear relaxation modulus G(t) / G0 (Abaqus g_R(t)).
  T relaxation(const T& t) const {
    using std::exp;
    T r(1.0);
    for (int i = 0; i < n; ++i) r -= g[i] * (T(1.0) - exp(-t / tau[i]));
    return r;
  }
};

// The fit's parameter rows of the Prony terms (calib/fit/parameters.hpp): prony_g<i> and
// prony_tau<i>_ms for i = 1..kMaxPronyTerms. Bounds: g_i in [0, 0.99] (sum g_i < 1 is checked
// on the set, prony_error), tau_i > 0.
inline constexpr std::array<LawParameter, 2 * kMaxPronyTerms> kPronyParameters{{
    {"prony_g1", &MaterialSet::prony_g1, 0.0, 0.0, 0.99, 0.1, "-", false},
    {"prony_g2", &MaterialSet::prony_g2, 0.0, 0.0, 0.99, 0.1, "-", false},
    {"prony_g3", &MaterialSet::prony_g3, 0.0, 0.0, 0.99, 0.1, "-", false},
    {"prony_g4", &MaterialSet::prony_g4, 0.0, 0.0, 0.99, 0.1, "-", false},
    {"prony_tau1_ms", &MaterialSet::prony_tau1_ms, 1.0, 1e-6, 1e9, 1.0, "ms", false},
    {"prony_tau2_ms", &MaterialSet::prony_tau2_ms, 10.0, 1e-6, 1e9, 10.0, "ms", false},
    {"prony_tau3_ms", &MaterialSet::prony_tau3_ms, 100.0, 1e-6, 1e9, 100.0, "ms", false},
    {"prony_tau4_ms", &MaterialSet::prony_tau4_ms, 1000.0, 1e-6, 1e9, 1000.0, "ms", false},
}};

// Rows of the first n terms: g_1..g_n then tau_1..tau_n.
inline std::vector<LawParameter> prony_parameters(int n) {
  std::vector<LawParameter> out;
  for (int i = 0; i < n && i < kMaxPronyTerms; ++i) out.push_back(kPronyParameters[i]);
  for (int i = 0; i < n && i < kMaxPronyTerms; ++i)
    out.push_back(kPronyParameters[kMaxPronyTerms + i]);
  return out;
}

inline PronySeries<double> prony_series(const MaterialSet& m) {
  PronySeries<double> p;
  p.n = m.prony_terms < 0 ? 0 : (m.prony_terms > kMaxPronyTerms ? kMaxPronyTerms : m.prony_terms);
  for (int i = 0; i < p.n; ++i) {
    p.g[i] = m.*kPronyParameters[i].field;
    p.tau[i] = m.*kPronyParameters[kMaxPronyTerms + i].field;
  }
  return p;
}

// Why a material set's Prony terms are not admissible (nullopt when they are): 0 <= n <= 4,
// g_i >= 0, sum g_i < 1, tau_i > 0 and finite, and a law with an isochoric/volumetric split
// (MAT_027 couples volume and shape in its C and D terms, so "the isochoric stress" is not one
// of its terms; LS-DYNA's viscoelastic rubber MAT_077_H is split as well).
inline std::optional<std::string> prony_error(const MaterialSet& m) {
  if (m.prony_terms < 0 || m.prony_terms > kMaxPronyTerms)
    return "prony_terms = " + std::to_string(m.prony_terms) + " must be 0.." +
           std::to_string(kMaxPronyTerms);
  if (m.prony_terms == 0) return std::nullopt;
  if (m.form == RubberForm::mat027)
    return "Prony terms relax the isochoric stress and need a split law (form \"split\" or "
           "\"yeoh\"); MAT_027 couples volume and shape";
  const auto p = prony_series(m);
  double s = 0.0;
  for (int i = 0; i < p.n; ++i) {
    const std::string k = std::to_string(i + 1);
    if (!(p.g[i] >= 0.0) || !std::isfinite(p.g[i]))
      return "prony_g" + k + " = " + std::to_string(p.g[i]) + " must be >= 0";
    if (!(p.tau[i] > 0.0) || !std::isfinite(p.tau[i]))
      return "prony_tau" + k + "_ms = " + std::to_string(p.tau[i]) + " must be > 0";
    s += p.g[i];
  }
  if (!(s < 1.0))
    return "sum of prony_g = " + std::to_string(s) + " must be < 1 (no long-term stiffness)";
  return std::nullopt;
}

// Coefficients of one step dt (ms) for term i: h(n+1) = a h(n) + c1 S_D(n+1) + c0 S_D(n).
template <class T> struct PronyStepCoefficients {
  int n = 0;
  std::array<T, kMaxPronyTerms> a{}, c1{}, c0{};
};

template <class T> PronyStepCoefficients<T> prony_step(const PronySeries<T>& p, double dt) {
  using std::exp;
  PronyStepCoefficients<T> c;
  c.n = p.n;
  for (int i = 0; i < p.n; ++i) {
    const T x = T(dt) / p.tau[i];
    const T a = exp(-x);
    // (1 - e^-x) / x, by its series where the subtraction would cancel.
    const T b = x < T(1e-5) ? T(1.0) - x * (T(0.5) - x / T(6.0)) : (T(1.0) - a) / x;
    c.a[i] = a;
    c.c1[i] = p.g[i] * (T(1.0) - b);
    c.c0[i] = p.g[i] * (b - a);
  }
  return c;
}

// The long-term (fully relaxed) material of a split law with Prony terms: the isochoric
// constants scaled by g_inf, the bulk modulus kept (nu re-solved from K and the relaxed mu0),
// no Prony terms. The static path uses it (calib/fe/static has no clock).
inline MaterialSet long_term_material(MaterialSet m) {
  const auto p = prony_series(m);
  if (!p.active()) return m;
  const double ginf = p.g_inf();
  // K from the instantaneous constants: both split laws take it from nu and mu0 (theory 1.5,
  // 1.8).
  const double mu0 = rubber_shear_modulus(m);
  const double K = bulk_modulus_from_nu(mu0, m.nu);
  m.A1 *= ginf;
  m.A2 *= ginf;
  m.C20 *= ginf;
  m.C30 *= ginf;
  m.nu = nu_from_moduli(K, ginf * mu0);
  m.prony_terms = 0;
  return m;
}

}  // namespace calib::models
