// See radioss_cards.hpp (the manual sections and the starter's cfg it cites).
#include "calib/io/radioss_cards.hpp"

#include <span>
#include <stdexcept>

#include <fmt/format.h>

#include "calib/io/deck_text.hpp"
#include "calib/io/fixed_format.hpp"
#include "calib/io/rubber_cards.hpp"
#include "calib/io/text.hpp"
#include "models/units.hpp"

namespace calib::io {
namespace {

constexpr std::size_t kRadiossColumns = 100;  // Radioss block-format data lines

constexpr FixedField rad_rho[] = {{"RHO_I", false, 20}};
// Columns 41-50 are read by the 2025 starter but not used (matl42_Ogden.cfg: "Jstrain").
constexpr FixedField rad_nu[] = {{"Nu", false, 20},         {"sigma_cut", false, 20},
                                 {"unused", true, 10},      {"fct_IDblk", true, 10},
                                 {"Fscale_blk", false, 20}, {"M", true, 10},
                                 {"Iform", true, 10}};
constexpr FixedField rad_mu[] = {{"mu_1", false, 20},
                                 {"mu_2", false, 20},
                                 {"mu_3", false, 20},
                                 {"mu_4", false, 20},
                                 {"mu_5", false, 20}};
constexpr FixedField rad_alpha[] = {{"alpha_1", false, 20},
                                    {"alpha_2", false, 20},
                                    {"alpha_3", false, 20},
                                    {"alpha_4", false, 20},
                                    {"alpha_5", false, 20}};

// The Prony cards: the cfg's CELL_LIST of 20-column cells, five to a 100-column card; calib
// writes at most 4 terms, so one card of G_i and one of tau_i.
constexpr FixedField rad_prony_g[] = {{"G_1", false, 20},
                                      {"G_2", false, 20},
                                      {"G_3", false, 20},
                                      {"G_4", false, 20},
                                      {"G_5", false, 20}};
constexpr FixedField rad_prony_tau[] = {{"tau_1", false, 20},
                                        {"tau_2", false, 20},
                                        {"tau_3", false, 20},
                                        {"tau_4", false, 20},
                                        {"tau_5", false, 20}};
constexpr std::size_t kRadiossMaxProny = 5;

constexpr FixedReadRules kRules{"tab character: block-format cards need spaces", nullptr};

// ---------------------------------------------------------------------------------------------
// Writing.

void write_unit(DeckText& deck, const RadiossUnit& u) {
  for (const auto* str : {&u.mass, &u.length, &u.time})
    if (str->empty() || str->size() > 20 || str->find(' ') != std::string::npos)
      throw std::invalid_argument(
          "write_radioss: unit names must be 1-20 characters without blanks");
  deck.line(fmt::format("/UNIT/{}", u.id));
  deck.line(u.title.substr(0, kRadiossColumns));
  deck.line("#              MUNIT               LUNIT               TUNIT");
  deck.line(fmt::format("{:>20}{:>20}{:>20}", u.mass, u.length, u.time));
}

FieldValue optional_real(double v) { return v == 0.0 ? Blank() : R(v); }
FieldValue optional_int(int v) { return v == 0 ? Blank() : I(v); }

// mu_1..mu_5 (or alpha_1..alpha_5) and the blank card of mu_6..mu_10 (alpha_6..alpha_10).
void write_ogden_terms(DeckText& deck, const std::array<double, 10>& v, FixedLayout layout,
                       const char* blank_note) {
  std::vector<FieldValue> first;
  for (std::size_t k = 0; k < 5; ++k) first.push_back(optional_real(v[k]));
  for (std::size_t k = 5; k < 10; ++k)
    if (v[k] != 0.0)
      throw std::invalid_argument("write_radioss: calib writes at most 5 Ogden terms");
  deck.line(names_line(layout, '#'));
  deck.line(layout_card(layout, first));
  // The manual's "Blank Format" card (mu_6..10 / alpha_6..10 in the 2025 starter).
  deck.line(blank_note);
  deck.line("");
}

// The G_i card and the tau_i card (M > 0).
void write_prony(DeckText& deck, const RadiossLaw42& m) {
  std::vector<FieldValue> g, tau;
  for (std::size_t i = 0; i < m.prony_g.size(); ++i)
    g.push_back(R(m.prony_g[i])), tau.push_back(R(m.prony_tau[i]));
  deck.line("#              G_i (MPa): shear moduli of the Prony terms");
  deck.line(layout_card(std::span(rad_prony_g).first(g.size()), g));
  deck.line("#             tau_i (ms): relaxation times");
  deck.line(layout_card(std::span(rad_prony_tau).first(tau.size()), tau));
}

void write_law42(DeckText& deck, const RadiossLaw42& m) {
  if (m.m < 0 || std::size_t(m.m) != m.prony_g.size() || m.prony_g.size() != m.prony_tau.size() ||
      m.prony_g.size() > kRadiossMaxProny)
    throw std::invalid_argument(
        "write_radioss: M must equal the number of Prony terms (G_i, tau_i pairs), at most 5");
  if (m.title.empty()) throw std::invalid_argument("write_radioss: LAW42 needs a material title");
  deck.line(m.unit_id > 0 ? fmt::format("/MAT/LAW42/{}/{}", m.mat_id, m.unit_id)
                          : fmt::format("/MAT/LAW42/{}", m.mat_id));
  deck.line(m.title);
  deck.line(names_line(rad_rho, '#'));
  deck.line(layout_card(rad_rho, {R(m.rho)}));
  deck.line(names_line(rad_nu, '#'));
  deck.line(layout_card(
      rad_nu, {optional_real(m.nu), optional_real(m.sigma_cut), Blank(), optional_int(m.fct_id_blk),
               optional_real(m.fscale_blk), optional_int(m.m), optional_int(m.iform)}));
  write_ogden_terms(deck, m.mu, rad_mu, "#               mu_6 .. mu_10: blank card");
  write_ogden_terms(deck, m.alpha, rad_alpha, "#            alpha_6 .. alpha_10: blank card");
  if (m.m > 0) write_prony(deck, m);
}

// The notes of radioss_inc(): how to include the file, the ids, the law, the density.
std::vector<std::string> inc_notes(const CardSet& s) {
  const int mid = s.ids.rubber_mid, uid = s.ids.radioss_unit;
  // The constants on the card: with Prony terms the long-term ones (rubber_cards.hpp).
  const models::MaterialSet c = s.tyre.prony_terms > 0 ? long_term_card(s.tyre).relaxed : s.tyre;
  std::vector<std::string> notes{
      "length mm, time ms, mass g; force N, stress MPa, density g/mm^3, energy mJ",
      "calib material cards: " + s.title,
      // Reference Guide "#include": an include file holds whole blocks and is read where the
      // line stands; a /BEGIN inside it is ignored, so this file has none.
      "Use: an OpenRadioss Starter input in block format (Runname_0000.rad) reads this file with "
      "the line "
      "\"#include <path of this file>\" anywhere after its /BEGIN; the file holds complete blocks "
      "only.",
      uid > 0 ? fmt::format("/UNIT/{0} states this file's units (g, mm, ms) and the material's "
                            "header line names unit_ID {0}, "
                            "so the starter converts the material to the deck's /BEGIN input "
                            "units, whatever they are. "
                            "Ids: calib export --rubber-id N --unit-id U (mat_ID {1}, unit_ID {0} "
                            "here); both must be free "
                            "in your deck (--unit-id 0: no /UNIT)",
                            uid, mid)
              : fmt::format("no /UNIT (calib export --unit-id 0): the numbers are in g, mm, ms, so "
                            "the deck's /BEGIN input "
                            "units must be g mm ms. Material id {}: calib export --rubber-id N",
                            mid),
      fmt::format("the rubber part's /PART points at mat_ID {}, with a solid (brick) /PROP", mid),
      fmt::format("rubber /MAT/LAW42/{}: Mooney-Rivlin C10 = A1 = {}, C01 = A2 = {} MPa as Ogden "
                  "terms mu_1 = 2 C10, "
                  "alpha_1 = 2, mu_2 = -2 C01, alpha_2 = -2 (OpenRadioss Reference Guide, "
                  "/MAT/LAW42 (OGDEN))",
                  mid, c.A1, c.A2),
      fmt::format(
          "bulk modulus from Nu = {} by the starter: K = (sum mu_p alpha_p)(1 + nu)/(3(1 - 2nu)) = "
          "{:.6g} MPa",
          c.nu, 4.0 * (c.A1 + c.A2) * (1.0 + c.nu) / (3.0 * (1.0 - 2.0 * c.nu))),
      "rubber only: the cords (tension-only cables) and the plate are not in this file; a "
      "block-format model needs its own "
      "cards for them. OpenRadioss also runs LS-DYNA keyword decks (starter -i model.k), but one "
      "deck is one format: for "
      "a keyword-format model use the LS-DYNA .k cards of calib export instead of this file, not "
      "beside it"};
  if (s.tyre.form == models::RubberForm::mat027)
    notes.push_back(
        "constants fitted with LS-DYNA's MAT_027 (coupled) form; LAW42 splits isochoric and "
        "volumetric parts: "
        "same small-strain moduli, differs under finite volume change (docs/theory.md 1.2 vs "
        "1.5)");
  if (s.tyre.prony_terms > 0) {
    const LongTermCard lt = long_term_card(s.tyre);
    notes.push_back(fmt::format(
        "{} Prony terms, M = {}: LAW42 adds its viscous stress to the Ogden one, calib (Abaqus) "
        "relaxes the instantaneous law, so mu_p and Nu above are calib's long-term constants "
        "(x g_inf = {:.6g}, same bulk modulus), G_i = g_i mu0 (mu0 = {:.6g} MPa), tau_i in ms. "
        "Same G(t) at small strain; at finite strain LAW42's viscous stress is linear in the "
        "isochoric left Cauchy-Green tensor, calib's follows the law's isochoric stress "
        "(docs/cards.md)",
        s.tyre.prony_terms, s.tyre.prony_terms, lt.mu_inf / lt.mu0, lt.mu0));
  }
  notes.push_back(density_note(s, "RHO_I"));
  return notes;
}

// ---------------------------------------------------------------------------------------------
// Reading.

// A keyword line ("/MAT/LAW42/1/1") and the cards up to the next one.
struct Block {
  std::string header;
  std::size_t line;
  std::vector<RawCard> cards;
};

// The blocks of `text`; '#' comments go to d.comments (the first "# units:" also to d.units).
std::vector<Block> split_blocks(std::string_view text, const std::string& path, RadiossDeck& d) {
  std::vector<Block> blocks;
  std::size_t line_no = 0, pos = 0;
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw InputError(path, line, "", InputRule::bad_card, what);
  };
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string l(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    while (!l.empty() && l.back() == ' ') l.pop_back();
    if (l.size() > kRadiossColumns) fail(line_no, "line longer than 100 columns");
    if (!l.empty() && l.front() == '#') {
      std::string c = l.substr(1);
      if (!c.empty() && c.front() == ' ') c.erase(0, 1);
      if (c.rfind("units:", 0) == 0 && d.units.empty()) {
        std::string_view u = trim(std::string_view(c).substr(6));
        d.units = std::string(u.substr(0, u.find(' ')));
      }
      d.comments.push_back(std::move(c));
      continue;
    }
    if (l.find_first_of("\v\f") != std::string::npos)
      fail(line_no, "vertical tab or form feed: cards hold printable text and blanks");
    if (!l.empty() && l.front() == '/') {
      blocks.push_back({l, line_no, {}});
      continue;
    }
    if (blocks.empty()) {
      if (l.empty()) continue;
      fail(line_no, "data line before the first keyword (/UNIT, /MAT/LAW42)");
    }
    blocks.back().cards.push_back({line_no, l});
  }
  return blocks;
}

// Reads one block: its header's parts ("MAT", "LAW42", ids) and cards, strictly.
class BlockReader {
 public:
  BlockReader(const Block& b, const std::string& path) : b_(b), path_(path) {
    for (std::size_t a = 1;;) {
      const std::size_t k = b.header.find('/', a);
      parts.push_back(b.header.substr(a, k == std::string::npos ? std::string::npos : k - a));
      if (k == std::string::npos) break;
      a = k + 1;
    }
  }
  std::vector<std::string> parts;

  [[noreturn]] void fail(std::size_t line, const std::string& field,
                         const std::string& what) const {
    throw InputError(path_, line, field, InputRule::bad_card, what);
  }
  [[noreturn]] void fail_header(const std::string& what) const { fail(b_.line, b_.header, what); }

  // The id in header part i (0 if absent or empty).
  int id_at(std::size_t i, const char* what) const {
    if (i >= parts.size() || parts[i].empty()) return 0;
    const auto v = to_integer(parts[i]);
    if (!v || *v <= 0 || *v > 2147483647)
      fail_header(fmt::format("{} \"{}\" is not a positive integer", what, parts[i]));
    return int(*v);
  }
  const RawCard& card(std::size_t k) const {
    if (k >= b_.cards.size())
      fail_header(
          fmt::format("card {} missing: the block ends after {} card(s)", k + 1, b_.cards.size()));
    return b_.cards[k];
  }
  // Trailing blank lines after a block's last card are layout, not cards (LAW42's two blank
  // cards are inside the block, followed by its alpha card or by the next keyword).
  void trailing_blank_only(std::size_t from) const {
    for (std::size_t k = from; k < b_.cards.size(); ++k)
      if (!b_.cards[k].text.empty())
        fail(b_.cards[k].line, b_.header,
             fmt::format("unexpected card {} (calib writes {})", k + 1, from));
  }
  std::vector<std::optional<double>> fields(std::size_t k, FixedLayout layout) const {
    return read_fixed_card(path_, card(k).line, fmt::format("/MAT/LAW42 card {}", k + 1),
                           card(k).text, layout, kRules);
  }

 private:
  const Block& b_;
  const std::string& path_;
};

RadiossUnit read_unit(const BlockReader& r) {
  if (r.parts.size() != 2) r.fail_header("expected /UNIT/unit_ID");
  RadiossUnit u;
  u.id = r.id_at(1, "unit_ID");
  if (u.id == 0) r.fail_header("unit_ID missing");
  u.title = r.card(0).text;
  const RawCard& c = r.card(1);
  if (c.text.size() > 60)
    r.fail(c.line, "/UNIT card 2", "text beyond column 60 (MUNIT LUNIT TUNIT end there)");
  std::string* out[] = {&u.mass, &u.length, &u.time};
  const char* names[] = {"MUNIT", "LUNIT", "TUNIT"};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string slot = k * 20 < c.text.size() ? c.text.substr(k * 20, 20) : std::string();
    const std::string_view v = trim(slot);
    if (v.empty() || v.find(' ') != std::string_view::npos)
      r.fail(c.line,
             fmt::format("/UNIT card 2 field {} '{}' (columns {}-{})", k + 1, names[k], k * 20 + 1,
                         k * 20 + 20),
             fmt::format("expected one unit name, found \"{}\"", slot));
    *out[k] = std::string(v);
  }
  r.trailing_blank_only(2);
  return u;
}

RadiossLaw42 read_law42(const BlockReader& r) {
  if (r.parts.size() > 4) r.fail_header("expected /MAT/LAW42/mat_ID[/unit_ID]");
  RadiossLaw42 m;
  m.mat_id = r.id_at(2, "mat_ID");
  if (m.mat_id == 0) r.fail_header("mat_ID missing");
  m.unit_id = r.id_at(3, "unit_ID");
  m.title = r.card(0).text;
  if (trim(m.title).empty()) r.fail(r.card(0).line, "/MAT/LAW42 card 1 'mat_title'", "blank title");
  const auto f_rho = r.fields(1, rad_rho);
  if (!f_rho[0]) r.fail(r.card(1).line, "/MAT/LAW42 card 2 field 1 'RHO_I'", "blank, but required");
  m.rho = *f_rho[0];
  const auto f_nu = r.fields(2, rad_nu);
  m.nu = value_or(f_nu[0], 0.0);
  m.sigma_cut = value_or(f_nu[1], 0.0);
  m.fct_id_blk = int_or(f_nu[3], 0);
  m.fscale_blk = value_or(f_nu[4], 0.0);
  m.m = int_or(f_nu[5], 0);
  m.iform = int_or(f_nu[6], 0);
  if (m.m < 0 || std::size_t(m.m) > kRadiossMaxProny)
    r.fail(r.card(2).line, "/MAT/LAW42 card 3 field 6 'M'",
           fmt::format("calib reads 0 to {} Prony terms (one card of G_i, one of tau_i)",
                       kRadiossMaxProny));
  const auto f_mu = r.fields(3, rad_mu);
  if (!r.card(4).text.empty())
    r.fail(r.card(4).line, "/MAT/LAW42 card 5 (mu_6..mu_10)",
           "must be the blank card; calib writes at most 5 Ogden terms (a missing blank card "
           "shifts alpha into mu)");
  const auto f_al = r.fields(5, rad_alpha);
  if (!r.card(6).text.empty())
    r.fail(r.card(6).line, "/MAT/LAW42 card 7 (alpha_6..alpha_10)",
           "must be the blank card; calib writes at most 5 Ogden terms");
  for (std::size_t k = 0; k < 5; ++k) {
    m.mu[k] = value_or(f_mu[k], 0.0);
    m.alpha[k] = value_or(f_al[k], 0.0);
  }
  if (m.m > 0) {
    const std::size_t n = std::size_t(m.m);
    const auto f_g = r.fields(7, std::span(rad_prony_g).first(n));
    const auto f_t = r.fields(8, std::span(rad_prony_tau).first(n));
    for (std::size_t k = 0; k < n; ++k) {
      if (!f_g[k] || !(*f_g[k] >= 0.0))
        r.fail(r.card(7).line, fmt::format("/MAT/LAW42 card 8 field {} 'G_{}'", k + 1, k + 1),
               "a Prony shear modulus >= 0 is required for each of the M terms");
      if (!f_t[k] || !(*f_t[k] > 0.0))
        r.fail(r.card(8).line, fmt::format("/MAT/LAW42 card 9 field {} 'tau_{}'", k + 1, k + 1),
               "a relaxation time > 0 is required for each of the M terms");
      m.prony_g.push_back(*f_g[k]);
      m.prony_tau.push_back(*f_t[k]);
    }
  }
  r.trailing_blank_only(m.m > 0 ? 9 : 7);
  return m;
}

// --- The Yeoh law (models/yeoh.hpp): no OpenRadioss block-format card. -----------------------

// calib writes no OpenRadioss block-format card for the Yeoh law: OpenRadioss has one,
// /MAT/LAW94, but calib has neither its writer nor its strict reader, and a card it cannot read
// back is not written (docs/theory.md 1.8).
[[noreturn]] void refuse_radioss_yeoh() {
  throw std::invalid_argument(
      "card export: calib writes no OpenRadioss block-format card for the Yeoh law (OpenRadioss's "
      "/MAT/LAW94 has no writer and reader in calib); write --format lsdyna instead: OpenRadioss "
      "reads the keyword deck's *MAT_HYPERELASTIC_RUBBER (starter -i model.k)");
}

}  // namespace

RadiossDeck radioss_deck(const CardSet& s) {
  if (is_yeoh(s)) refuse_radioss_yeoh();
  // Only the rubber goes into this file: check what it needs (validate_card_set() also checks
  // cords and plate, which are not in it).
  validate_rubber_density(s);
  validate_rubber_constants(s);
  // The starter replaces Nu = 0 by 0.495 (manual: "Default = 0.495"): 0 cannot be written.
  if (s.tyre.nu == 0.0)
    throw std::invalid_argument(
        "card export: OpenRadioss LAW42 reads nu = 0 as its default 0.495; use a nonzero nu");
  validate_shear_modulus(s);
  RadiossDeck d;
  d.units = units::kSystemName;
  // The unit system by name: Radioss converts from the /UNIT the material points at (manual
  // "/UNIT": mass, length and time unit strings); g-mm-ms gives N, MPa, mJ as inside calib.
  // unit id 0: no /UNIT, the material then in the deck's /BEGIN input units.
  if (s.ids.radioss_unit < 0)
    throw std::invalid_argument("card export: the OpenRadioss unit id must be >= 0");
  if (s.ids.rubber_mid <= 0)
    throw std::invalid_argument("card export: the rubber material id must be > 0");
  if (s.ids.radioss_unit > 0)
    d.unit = RadiossUnit{s.ids.radioss_unit,
                         "calib units: mass g, length mm, time ms (force N, stress MPa)", "g", "mm",
                         "ms"};
  RadiossLaw42 m;
  m.mat_id = s.ids.rubber_mid;
  m.unit_id = s.ids.radioss_unit;
  m.title = (s.ids.rubber_name + " " + s.title).substr(0, kRadiossColumns);
  m.rho = s.rubber_density;
  // With Prony terms the long-term constants and G_i = g_i mu0, tau_i (rubber_cards.hpp: LAW42
  // adds its viscous stress to the Ogden one; sigeps42.F).
  models::MaterialSet c = s.tyre;
  if (s.tyre.prony_terms > 0) {
    const LongTermCard lt = long_term_card(s.tyre);
    c = lt.relaxed;
    for (const auto& t : lt.terms) m.prony_g.push_back(t.G), m.prony_tau.push_back(t.tau_ms);
    m.m = int(lt.terms.size());
  }
  m.nu = c.nu;
  // Mooney-Rivlin as two Ogden terms (radioss_cards.hpp): C10 = A1, C01 = A2.
  m.mu[0] = 2.0 * c.A1;
  m.alpha[0] = 2.0;
  m.mu[1] = -2.0 * c.A2;
  m.alpha[1] = -2.0;
  d.rubber = m;
  return d;
}

std::string write_radioss(const RadiossDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("write_radioss: line longer than 100 columns", kRadiossColumns, "# ",
                kRadiossColumns);
  deck.header(d.units, notes);
  deck.line(
      "#---1----|----2----|----3----|----4----|----5----|----6----|----7----|----8----|----9----|--"
      "-10----|");
  if (d.unit) write_unit(deck, *d.unit);
  if (d.rubber) write_law42(deck, *d.rubber);
  return std::move(deck.text());
}

std::string radioss_inc(const CardSet& s) { return write_radioss(radioss_deck(s), inc_notes(s)); }

RadiossDeck parse_radioss(std::string_view text, const std::string& path) {
  RadiossDeck d;
  for (const Block& b : split_blocks(text, path, d)) {
    const BlockReader r(b, path);
    const auto& parts = r.parts;
    if (parts.size() >= 1 && parts[0] == "UNIT") {
      if (d.unit) r.fail_header("second /UNIT: calib writes one");
      d.unit = read_unit(r);
    } else if (parts.size() >= 2 && parts[0] == "MAT" &&
               (parts[1] == "LAW42" || parts[1] == "OGDEN")) {
      if (d.rubber) r.fail_header("second /MAT/LAW42: calib writes one");
      d.rubber = read_law42(r);
    } else {
      r.fail_header("keyword not read by calib (known: /UNIT, /MAT/LAW42)");
    }
  }
  if (!d.rubber && !d.unit)
    throw InputError(path, 0, "", InputRule::bad_card, "no /UNIT or /MAT/LAW42 block");
  return d;
}

}  // namespace calib::io
