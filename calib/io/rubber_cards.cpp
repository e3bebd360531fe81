// See rubber_cards.hpp.
#include "calib/io/rubber_cards.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

namespace calib::io {
namespace {

[[noreturn]] void bad(const std::string& path, const std::string& field, const std::string& what) {
  throw InputError(path, 0, field, InputRule::bad_card, what);
}

void set_prony(models::MaterialSet& m, const std::vector<double>& g,
               const std::vector<double>& tau) {
  m.prony_terms = int(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    m.*models::kPronyParameters[i].field = g[i];
    m.*models::kPronyParameters[models::kMaxPronyTerms + i].field = tau[i];
  }
}

void check_terms(std::size_t n, const std::string& path, const char* card) {
  if (n > std::size_t(models::kMaxPronyTerms))
    bad(path, card,
        fmt::format("{} Prony terms: calib's law holds at most {}", n, models::kMaxPronyTerms));
}

}  // namespace

LongTermCard long_term_card(const models::MaterialSet& m) {
  if (const auto e = models::prony_error(m)) throw std::invalid_argument("card export: " + *e);
  LongTermCard c;
  c.relaxed = models::long_term_material(m);
  c.mu0 = models::rubber_shear_modulus(m);
  const auto p = models::prony_series(m);
  c.mu_inf = p.g_inf() * c.mu0;
  for (int i = 0; i < p.n; ++i) c.terms.push_back({p.g[i] * c.mu0, p.tau[i]});
  return c;
}

models::MaterialSet instantaneous_material(const models::MaterialSet& relaxed,
                                           const std::vector<ShearTerm>& terms) {
  models::MaterialSet m = relaxed;
  if (terms.empty()) return m;
  const double mu_inf = models::rubber_shear_modulus(relaxed);
  double mu0 = mu_inf;
  for (const auto& t : terms) mu0 += t.G;
  const double s = mu0 / mu_inf;
  m.A1 *= s;
  m.A2 *= s;
  m.C20 *= s;
  m.C30 *= s;
  m.nu = models::nu_from_moduli(models::bulk_modulus_from_nu(mu_inf, relaxed.nu), mu0);
  std::vector<double> g, tau;
  for (const auto& t : terms) g.push_back(t.G / mu0), tau.push_back(t.tau_ms);
  set_prony(m, g, tau);
  return m;
}

models::MaterialSet rubber_material(const LsDynaDeck& d, const std::string& path) {
  models::MaterialSet m;
  if (d.rubber) {  // MAT_027: A = A1 = C10, B = A2 = C01 (docs/theory.md 1.2)
    m.form = models::RubberForm::mat027;
    m.A1 = d.rubber->a;
    m.A2 = d.rubber->b;
    m.nu = d.rubber->pr;
    return m;
  }
  if (!d.rubber_yeoh) bad(path, "", "no rubber card (*MAT_MOONEY-RIVLIN_RUBBER or MAT_077_H)");
  const Mat077H& h = *d.rubber_yeoh;
  if (h.c11 != 0.0 || h.c02 != 0.0)
    bad(path, "*MAT_HYPERELASTIC_RUBBER card 2",
        "C11 and C02 are not terms of calib's split Mooney-Rivlin or Yeoh law");
  // C01 with C20 = C30 = 0: split Mooney-Rivlin; otherwise Yeoh (C01 = 0). Both at once are no
  // law of calib's.
  const bool yeoh = h.c20 != 0.0 || h.c30 != 0.0;
  if (yeoh && h.c01 != 0.0)
    bad(path, "*MAT_HYPERELASTIC_RUBBER card 2",
        "C01 with C20/C30: neither calib's split Mooney-Rivlin nor its Yeoh law");
  m.form = yeoh ? models::rubber_form_of<models::Yeoh<double>>() : models::RubberForm::split;
  m.A1 = h.c10;
  if (!yeoh) m.A2 = h.c01;  // the Yeoh law has no A2 (models/yeoh.hpp): left as it was
  m.C20 = h.c20;
  m.C30 = h.c30;
  m.nu = h.pr;
  check_terms(h.visco.size(), path, "*MAT_HYPERELASTIC_RUBBER viscoelastic cards");
  std::vector<ShearTerm> terms;
  for (const auto& [gi, beta] : h.visco) terms.push_back({gi, 1.0 / beta});
  return instantaneous_material(m, terms);
}

models::MaterialSet rubber_material(const AbaqusMaterial& a, const std::string& path) {
  models::MaterialSet m;
  double mu0 = 0.0, d1 = 0.0;
  if (a.mooney_rivlin) {
    m.form = models::RubberForm::split;
    m.A1 = (*a.mooney_rivlin)[0];
    m.A2 = (*a.mooney_rivlin)[1];
    d1 = (*a.mooney_rivlin)[2];
    mu0 = 2.0 * (m.A1 + m.A2);
  } else if (a.yeoh) {
    m.form = models::rubber_form_of<models::Yeoh<double>>();
    m.A1 = (*a.yeoh)[0];
    m.C20 = (*a.yeoh)[1];
    m.C30 = (*a.yeoh)[2];
    d1 = (*a.yeoh)[3];
    mu0 = 2.0 * m.A1;
  } else {
    bad(path, "*MATERIAL, NAME=" + a.name, "no *HYPERELASTIC");
  }
  // D1 = 3 (1 - 2 nu) / (mu0 (1 + nu)) (docs/theory.md 1.5) solved for nu; K = 2 / D1.
  m.nu = models::nu_from_moduli(2.0 / d1, mu0);
  check_terms(a.viscoelastic.size(), path, "*VISCOELASTIC");
  std::vector<double> g, tau;
  for (const auto& row : a.viscoelastic) {
    if (row[1] != 0.0)
      bad(path, "*VISCOELASTIC",
          fmt::format("k = {}: calib relaxes the isochoric stress only (k_i = 0)", row[1]));
    g.push_back(row[0]);
    tau.push_back(row[2]);
  }
  set_prony(m, g, tau);
  return m;
}

models::MaterialSet rubber_material(const RadiossLaw42& r, const std::string& path) {
  // Mooney-Rivlin as Ogden terms mu_1 = 2 C10, alpha_1 = 2, mu_2 = -2 C01, alpha_2 = -2
  // (radioss_cards.hpp); the starter's K from Nu and sum mu_p alpha_p = 2 mu0.
  for (std::size_t k = 2; k < r.mu.size(); ++k)
    if (r.mu[k] != 0.0) bad(path, "/MAT/LAW42 mu", "calib reads two Mooney-Rivlin terms only");
  if (r.alpha[0] != 2.0 || (r.mu[1] != 0.0 && r.alpha[1] != -2.0))
    bad(path, "/MAT/LAW42 alpha", "calib reads alpha_1 = 2, alpha_2 = -2 (Mooney-Rivlin) only");
  models::MaterialSet m;
  m.form = models::RubberForm::split;
  m.A1 = r.mu[0] / 2.0;
  m.A2 = -r.mu[1] / 2.0;
  m.nu = r.nu;
  check_terms(r.prony_g.size(), path, "/MAT/LAW42 M");
  std::vector<ShearTerm> terms;
  for (std::size_t i = 0; i < r.prony_g.size(); ++i)
    terms.push_back({r.prony_g[i], r.prony_tau[i]});
  return instantaneous_material(m, terms);
}

}  // namespace calib::io
