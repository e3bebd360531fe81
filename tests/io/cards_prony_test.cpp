// Prony terms on the material cards (calib/io/rubber_cards.hpp; the law of models/prony.hpp):
// Abaqus *VISCOELASTIC, TIME=PRONY, LS-DYNA MAT_077_H GI/BETAI cards and OpenRadioss LAW42 M
// terms written, read back to the fitted MaterialSet, their conversion checked against the
// small-strain relaxation modulus G(t) and bulk modulus each solver computes from its card, and
// the parameter file's prony_* keys.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "calib/io/atomic_file.hpp"
#include "calib/io/cards.hpp"
#include "calib/io/params.hpp"
#include "calib/io/rubber_cards.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

using calib::io::CardSet;
using calib::io::InputError;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

// Named (not anonymous): the unity build puts this file beside cards_test.cpp's helpers.
namespace prony_cards_test {

// A split Mooney-Rivlin set as a fit produces it (full double precision), three Prony terms
// spanning the drop-hammer (0.5 ms) to the quasi-static (1 s) time scales.
CardSet prony_set() {
  CardSet s;
  s.tyre.form = calib::models::RubberForm::split;
  s.tyre.A1 = 0.51234567891234;
  s.tyre.A2 = 4.18765432198765;
  s.tyre.nu = 0.49537;
  s.tyre.prony_terms = 3;
  s.tyre.prony_g1 = 0.25123456789;
  s.tyre.prony_g2 = 0.15;
  s.tyre.prony_g3 = 0.0712345678901;
  s.tyre.prony_tau1_ms = 0.5;
  s.tyre.prony_tau2_ms = 1000.0;
  s.tyre.prony_tau3_ms = 12.3456789012;
  s.rubber_density = 1.02e-3 / 1.567;
  s.cord_density = s.rubber_density;
  s.title = "Prony";
  s.cord_element_length = 2.5;
  return s;
}

CardSet yeoh_prony_set() {
  CardSet s = prony_set();
  s.tyre.form = *calib::models::parse_rubber_form("yeoh");
  s.tyre.A1 = 0.9123456789;
  s.tyre.C20 = -0.0512345678;
  s.tyre.C30 = 0.0101234567;
  s.tyre.prony_terms = 2;
  return s;
}

double prel(double a, double b) {
  return a == b ? 0.0 : std::fabs(a - b) / std::max(std::fabs(a), std::fabs(b));
}

// The law's constants and Prony terms of `back` equal those of `m` to a relative `tol`.
void check_same_law(const calib::models::MaterialSet& back, const calib::models::MaterialSet& m,
                    double tol) {
  CHECK(back.form == m.form);
  CHECK(prel(back.A1, m.A1) <= tol);
  if (m.form == calib::models::RubberForm::split) CHECK(prel(back.A2, m.A2) <= tol);
  CHECK(prel(back.C20, m.C20) <= tol);
  CHECK(prel(back.C30, m.C30) <= tol);
  CHECK(prel(back.nu, m.nu) <= tol);
  REQUIRE(back.prony_terms == m.prony_terms);
  const auto p = calib::models::prony_series(back), q = calib::models::prony_series(m);
  for (int i = 0; i < p.n; ++i) {
    CHECK(prel(p.g[i], q.g[i]) <= tol);
    CHECK(prel(p.tau[i], q.tau[i]) <= tol);
  }
}

double mu0_of(const calib::models::MaterialSet& m) {
  return calib::models::rubber_shear_modulus(m);
}

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "calib_prony_params_XXXXXX").string();
    path = mkdtemp(t.data());
  }
  ~TempDir() { fs::remove_all(path); }
  std::string put(const char* name, const std::string& text) const {
    const std::string p = (path / name).string();
    calib::io::write_file_atomically(p, text);
    return p;
  }
};

}  // namespace prony_cards_test

using namespace prony_cards_test;

// The Abaqus convention is calib's, and inp_number spells every real exactly (shortest
// round-trip text): the round trip is exact but for nu, which comes back through
// D1 = 3(1-2nu)/(mu0(1+nu)) and nu = (3K - 2mu0)/(2(3K + mu0)), K = 2/D1: a few ulps, 1e-12.
TEST_CASE("Prony cards: Abaqus *VISCOELASTIC, TIME=PRONY reads back to the fitted set",
          "[cards][prony]") {
  for (const CardSet& s : {prony_set(), yeoh_prony_set()}) {
    const std::string inp = calib::io::abaqus_inp(s);
    CHECK_THAT(inp,
               Contains("*VISCOELASTIC, TIME=PRONY\n0.25123456789, 0., 0.5\n0.15, 0., 1000.\n"));
    CHECK_THAT(inp, Contains("** units: mm-ms-g-N-MPa-mJ"));
    CHECK_THAT(inp, Contains("CalculiX 2.20 does not read *VISCOELASTIC"));
    const auto d = calib::io::parse_abaqus_inp(inp, "p.inp");
    REQUIRE(d.materials.at(0).viscoelastic.size() == std::size_t(s.tyre.prony_terms));
    check_same_law(calib::io::rubber_material(d.materials[0], "p.inp"), s.tyre, 1e-12);
  }
  // The reader's rules: TIME=PRONY only, three values a line, and k_i = 0 for calib's law.
  const std::string inp = calib::io::abaqus_inp(prony_set());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = inp;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  CHECK_THROWS_WITH(calib::io::parse_abaqus_inp(with("TIME=PRONY\n", "TIME=FREQUENCY\n"), "p.inp"),
                    Contains("p.inp") && Contains("only TIME=PRONY"));
  CHECK_THROWS_WITH(calib::io::parse_abaqus_inp(with("0.15, 0., 1000.", "0.15, 1000."), "p.inp"),
                    Contains("expected 3 value(s)"));
  const auto k = calib::io::parse_abaqus_inp(with("0.15, 0., 1000.", "0.15, 0.1, 1000."), "p.inp");
  CHECK_THROWS_WITH(calib::io::rubber_material(k.materials[0], "p.inp"),
                    Contains("p.inp") && Contains("k_i = 0"));
}

// LS-DYNA: MAT_077_H holds the long-term constants and absolute shear moduli. The 10-column
// fields keep moduli and rates in fixed notation to 5e-8 (calib/io/fixed_format.hpp); the
// inverse scales by mu0/mu_inf (sums and ratios of at most 5 such fields) and re-solves nu
// through K, whose 1/(1 - 2nu) = 108 amplification of the PR field's error is undone by
// dnu/dlnK ~ mu/(2K) = 0.003: 1e-6 bounds the read-back (measured: 6.1e-8, C20 of the Yeoh
// set, a negative field with one digit fewer).
TEST_CASE("Prony cards: LS-DYNA MAT_077_H GI/BETAI read back to the fitted set", "[cards][prony]") {
  for (const CardSet& s : {prony_set(), yeoh_prony_set()}) {
    const std::string k = calib::io::lsdyna_keyword(s);
    CHECK_THAT(k, Contains("*MAT_HYPERELASTIC_RUBBER"));
    CHECK(k.find("*MAT_MOONEY-RIVLIN_RUBBER") == std::string::npos);
    CHECK_THAT(k, Contains("$       GI     BETAI        GJ     SIGFJ     VFLAG\n"));
    CHECK_THAT(k, Contains("Prony terms as MAT_077_H (N = 0)"));
    const auto d = calib::io::parse_lsdyna_keyword(k, "p.k");
    REQUIRE(d.rubber_yeoh);
    REQUIRE(d.rubber_yeoh->visco.size() == std::size_t(s.tyre.prony_terms));
    check_same_law(calib::io::rubber_material(d, "p.k"), s.tyre, 1e-6);
  }
  // GJ/SIGFJ (frictional damping) and VFLAG = 1 are not calib's law.
  const std::string k = calib::io::lsdyna_keyword(prony_set());
  const std::size_t at = k.find("$       GI     BETAI") + 51;
  const std::string row = k.substr(at, k.find('\n', at) - at);
  std::string gj = k, vflag = k;
  REQUIRE(row.size() == 20);  // GI, BETAI; GJ, SIGFJ, VFLAG blank
  gj.replace(at, row.size(), row + "       1.0");
  vflag.replace(at, row.size(), row + std::string(20, ' ') + "         1");
  CHECK_THROWS_WITH(calib::io::parse_lsdyna_keyword(gj, "p.k"), Contains("GJ"));
  CHECK_THROWS_WITH(calib::io::parse_lsdyna_keyword(vflag, "p.k"), Contains("VFLAG"));
}

// LAW42: 20-column fields keep 15 significant digits, so the read-back is round-off of the
// scaling and the nu re-solve (amplified by 1/(1 - 2nu) ~ 1e2): 1e-12.
TEST_CASE("Prony cards: OpenRadioss LAW42 M terms read back to the fitted set", "[cards][prony]") {
  const CardSet s = prony_set();
  const std::string inc = calib::io::radioss_inc(s);
  CHECK_THAT(inc, Contains("LAW42 adds its viscous stress"));
  const auto d = calib::io::parse_radioss(inc, "p.inc");
  REQUIRE(d.rubber);
  CHECK(d.rubber->m == 3);
  check_same_law(calib::io::rubber_material(*d.rubber, "p.inc"), s.tyre, 1e-12);
  // M beyond what one card of each holds is refused, naming the field.
  std::string six = inc;
  const std::string m3 = "         3";
  const std::size_t at = six.find(m3 + "\n");  // M is the last non-blank field of card 3
  REQUIRE(at != std::string::npos);
  six.replace(at, m3.size(), "         6");
  CHECK_THROWS_WITH(calib::io::parse_radioss(six, "p.inc"), Contains("field 6 'M'"));
  CHECK_THROWS_WITH(calib::io::radioss_inc(yeoh_prony_set()), Contains("--format lsdyna"));
}

// What each solver computes from its card (the manuals' definitions, docs/cards.md), against
// calib's law: the small-strain shear relaxation modulus G(t) = mu0 g_R(t) (prony.hpp) and the
// bulk modulus K = 2 mu0 (1 + nu)/(3(1 - 2nu)) must be equal.
//   LS-DYNA MAT_077_H: G(t) = 2 (C10 + C01) + sum GI exp(-BETAI t), K from PR and 2(C10 + C01).
//   LAW42:             G(t) = (sum mu_p alpha_p)/2 + sum G_i exp(-t/tau_i), K from Nu and
//                      sum mu_p alpha_p (hm_read_mat42.F).
// Tolerance: the 10-column fields (5e-8, fixed_format.hpp) for LS-DYNA, and for K the PR
// field's error amplified by 1/(1 - 2 nu) ~ 1e2: 1e-5; LAW42's 20-column fields: 1e-12.
TEST_CASE("Prony cards: the solvers' G(t) and K from the cards are calib's", "[cards][prony]") {
  const CardSet s = prony_set();
  const auto p = calib::models::prony_series(s.tyre);
  const double mu0 = mu0_of(s.tyre);
  const double K = calib::models::bulk_modulus_from_nu(mu0, s.tyre.nu);
  const auto dyna = *calib::io::parse_lsdyna_keyword(calib::io::lsdyna_keyword(s)).rubber_yeoh;
  const auto law42 = *calib::io::parse_radioss(calib::io::radioss_inc(s)).rubber;
  const double mu_dyna = 2.0 * (dyna.c10 + dyna.c01);
  const double mu_law42 = (law42.mu[0] * law42.alpha[0] + law42.mu[1] * law42.alpha[1]) / 2.0;
  for (double t : {0.0, 0.1, 0.5, 2.0, 12.0, 100.0, 1000.0, 1e4, 1e6}) {
    const double G = mu0 * p.relaxation(t);
    double gd = mu_dyna, gr = mu_law42;
    for (const auto& [gi, beta] : dyna.visco) gd += gi * std::exp(-beta * t);
    for (std::size_t i = 0; i < law42.prony_g.size(); ++i)
      gr += law42.prony_g[i] * std::exp(-t / law42.prony_tau[i]);
    CHECK(prel(gd, G) <= 1e-6);
    CHECK(prel(gr, G) <= 1e-12);
  }
  CHECK(prel(calib::models::bulk_modulus_from_nu(mu_dyna, dyna.pr), K) <= 1e-5);
  CHECK(prel(calib::models::bulk_modulus_from_nu(mu_law42, law42.nu), K) <= 1e-12);
  // The long-term constants: calib's scaled by g_inf.
  CHECK(prel(dyna.c10, p.g_inf() * s.tyre.A1) <= 1e-7);
  CHECK(prel(law42.mu[0], 2.0 * p.g_inf() * s.tyre.A1) <= 1e-14);
}

TEST_CASE("Prony cards: no Prony terms, no change, and bad terms refused", "[cards][prony]") {
  CardSet s = prony_set();
  s.tyre.prony_terms = 0;
  const std::string k = calib::io::lsdyna_keyword(s);
  CHECK_THAT(k, Contains("*MAT_MOONEY-RIVLIN_RUBBER"));
  CHECK(k.find("BETAI") == std::string::npos);
  CHECK(calib::io::abaqus_inp(s).find("*VISCOELASTIC") == std::string::npos);
  CHECK(calib::io::parse_radioss(calib::io::radioss_inc(s)).rubber->m == 0);
  s.tyre.prony_terms = 2;
  s.tyre.prony_g2 = 0.8;  // sum g = 1.05
  CHECK_THROWS_WITH(calib::io::lsdyna_keyword(s), Contains("card export: sum of prony_g"));
  s = prony_set();
  s.tyre.form = calib::models::RubberForm::mat027;
  CHECK_THROWS_WITH(calib::io::abaqus_inp(s), Contains("MAT_027"));
}

TEST_CASE("parameter files: prony_terms and the active prony_g<i>, prony_tau<i>_ms",
          "[params][prony]") {
  TempDir d;
  const std::string ok = d.put("ok.json", R"({"form": "split", "A1": 0.5, "A2": 4.2,
    "prony_terms": 2, "prony_g1": 0.25, "prony_tau1_ms": 0.5, "prony_g2": {"value": 0.15},
    "prony_tau2_ms": 1000, "prony_g3": 0.9})");
  const auto m = calib::io::read_material_params(ok);
  CHECK(m.prony_terms == 2);
  CHECK(m.prony_g1 == 0.25);
  CHECK(m.prony_g2 == 0.15);
  CHECK(m.prony_tau1_ms == 0.5);
  CHECK(m.prony_tau2_ms == 1000.0);
  CHECK(m.prony_g3 == 0.0);  // beyond prony_terms: ignored
  const auto field_of = [&](const std::string& text) -> std::string {
    const std::string p = d.put("bad.json", text);
    try {
      calib::io::read_material_params(p);
    } catch (const InputError& e) {
      return e.field();
    }
    return "(no error)";
  };
  const std::string head = R"({"form": "split", "A1": 0.5, "A2": 4.2, )";
  CHECK(field_of(head + R"("prony_terms": 5})") == "/prony_terms");
  CHECK(field_of(head + R"("prony_terms": 1.5})") == "/prony_terms");
  CHECK(field_of(head + R"("prony_terms": 1, "prony_g1": 0.2})") == "/prony_tau1_ms");
  CHECK(field_of(head + R"("prony_terms": 2, "prony_g1": 0.5, "prony_tau1_ms": 1,
                   "prony_g2": 0.6, "prony_tau2_ms": 2})") == "/prony_g1");
  CHECK(field_of(head + R"("prony_terms": 2, "prony_g1": 0.5, "prony_tau1_ms": 1,
                   "prony_g2": 0.1, "prony_tau2_ms": -2})") == "/prony_tau2_ms");
  CHECK(field_of(head + R"("prony_terms": 1, "prony_g1": -0.1, "prony_tau1_ms": 1})") ==
        "/prony_g1");
  CHECK(field_of(R"({"form": "mat027", "A1": 0.5, "A2": 4.2, "prony_terms": 1,
                   "prony_g1": 0.1, "prony_tau1_ms": 1})") == "/form");
  CHECK(field_of(R"({"parameters": {"form": "split", "A1": 0.5, "A2": 4.2, "prony_terms": 1,
                   "prony_g1": 0.1, "prony_tau1_ms": 0}})") == "/parameters/prony_tau1_ms");
  // The message is models::prony_error's.
  const std::string bad = d.put("tau.json", head + R"("prony_terms": 1, "prony_g1": 0.1,
                                 "prony_tau1_ms": 0})");
  CHECK_THROWS_WITH(calib::io::read_material_params(bad),
                    Contains("tau.json") && Contains("prony_tau1_ms = 0.000000 must be > 0"));
}
