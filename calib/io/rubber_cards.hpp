// The rubber law of the material cards both ways: calib's Prony terms (models/prony.hpp) as the
// solvers that add a viscous stress to a long-term hyperelastic one take them, and the
// MaterialSet read back from each writer's cards (calib/io/lsdyna_cards.hpp, abaqus_cards.hpp,
// radioss_cards.hpp), so a card's round trip is checked on the fitted constants themselves.
//
// Conventions (docs/cards.md "Rate-dependent rubber: the Prony terms on each card"):
//   calib, Abaqus, CalculiX  the hyperelastic constants are the instantaneous response, g_i are
//       fractions of it: G(t) = mu0 [1 - sum g_i (1 - exp(-t/tau_i))] (*VISCOELASTIC, TIME=PRONY).
//   LS-DYNA MAT_077_H (GI, BETAI rows), OpenRadioss /MAT/LAW42 (M terms G_i, tau_i): the
//       hyperelastic constants are the long-term response, the viscous terms add shear moduli:
//       G(t) = mu_inf + sum G_i exp(-t/tau_i).
// The same small-strain relaxation modulus therefore needs long-term constants on the card:
//   constants x g_inf (g_inf = 1 - sum g_i), G_i = g_i mu0, tau_i (BETA_i = 1/tau_i), and the
//   Poisson ratio re-solved so that the bulk modulus stays K (models::long_term_material).
//
// Example
//   auto c = calib::io::long_term_card(fitted);          // c.relaxed.A1 = g_inf * fitted.A1
//   auto back = calib::io::instantaneous_material(c.relaxed, c.terms);  // == fitted (round-off)
#pragma once

#include <vector>

#include "calib/io/abaqus_cards.hpp"
#include "calib/io/lsdyna_cards.hpp"
#include "calib/io/radioss_cards.hpp"
#include "models/material_set.hpp"

namespace calib::io {

struct ShearTerm {
  double G = 0;       // MPa, added shear modulus of the term
  double tau_ms = 0;  // ms
};

// A split law with Prony terms as the long-term constants plus absolute shear terms.
struct LongTermCard {
  models::MaterialSet relaxed;  // models::long_term_material(m): no Prony terms
  std::vector<ShearTerm> terms;
  double mu0 = 0;     // instantaneous small-strain shear modulus, MPa
  double mu_inf = 0;  // long-term one, g_inf mu0
};
// Throws std::invalid_argument("card export: ...") when models::prony_error(m) objects.
LongTermCard long_term_card(const models::MaterialSet& m);
// The inverse: calib's instantaneous set (form and constants of `relaxed` scaled by
// mu0 / mu_inf, mu0 = mu_inf + sum G_i, nu from the bulk modulus of `relaxed`, g_i = G_i / mu0).
models::MaterialSet instantaneous_material(const models::MaterialSet& relaxed,
                                           const std::vector<ShearTerm>& terms);

// The rubber of each writer's cards as calib's MaterialSet: form, A1, A2, C20, C30, nu and the
// Prony terms (density, cords and ids are not part of it). Throws InputError(bad_card, path)
// for cards calib's laws cannot hold (MAT_077_H with C11 or C02, LAW42 not of two
// Mooney-Rivlin terms, *VISCOELASTIC with k_i != 0, more than 4 terms).
models::MaterialSet rubber_material(const LsDynaDeck& d, const std::string& path);
models::MaterialSet rubber_material(const AbaqusMaterial& m, const std::string& path);
models::MaterialSet rubber_material(const RadiossLaw42& m, const std::string& path);

}  // namespace calib::io
