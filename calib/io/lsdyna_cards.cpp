// See lsdyna_cards.hpp. Field layouts are (V) from the OpenRadioss LS-DYNA cfg files cited in
// docs/theory.md section 8:
//   hm_cfg_files/config/CFG/Keyword971/MAT/mat_027.cfg       *MAT_MOONEY-RIVLIN_RUBBER
//   hm_cfg_files/config/CFG/Keyword971_R7.1/MAT/mat_071.cfg  *MAT_CABLE_DISCRETE_BEAM
//   hm_cfg_files/config/CFG/Keyword971/PROPERTY/SectBeam.cfg *SECTION_BEAM
//   hm_cfg_files/config/CFG/Keyword971/MAT/mat_024.cfg       *MAT_PIECEWISE_LINEAR_PLASTICITY
//   hm_cfg_files/config/CFG/Keyword971_R9.3/CURVE/define_curve.cfg  *DEFINE_CURVE
// and *MAT_HYPERELASTIC_RUBBER (MAT_077_H) from the LS-DYNA Keyword User's Manual.
#include "calib/io/lsdyna_cards.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "calib/io/deck_text.hpp"
#include "calib/io/rubber_cards.hpp"
#include "calib/io/text.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"
#include "models/units.hpp"

namespace calib::io {
namespace {

constexpr std::size_t kCardColumns = 80;  // LS-DYNA reads 80 columns of a fixed-format card

// Layouts (names as in the cfg COMMENT lines; integer = %d there or an ID in the manual).
constexpr FixedField mat027_card1[] = {{"MID", true, 10}, {"RHO", false, 10}, {"PR", false, 10},
                                       {"A", false, 10},  {"B", false, 10},   {"REF", false, 10}};
constexpr FixedField mat027_card2[] = {
    {"SGL", false, 10}, {"SW", false, 10}, {"ST", false, 10}, {"LCID", true, 10}};
constexpr FixedField mat077h_card1[] = {{"MID", true, 10},   {"RO", false, 10}, {"PR", false, 10},
                                        {"N", true, 10},     {"NV", true, 10},  {"G", false, 10},
                                        {"SIGF", false, 10}, {"REF", false, 10}};
constexpr FixedField mat077h_card2[] = {
    {"C10", false, 10}, {"C01", false, 10}, {"C11", false, 10},   {"C20", false, 10},
    {"C02", false, 10}, {"C30", false, 10}, {"THERML", false, 10}};
// The optional viscoelastic cards (mat_077_H.cfg: "%10lg%10lg%10lg%10lg" GI BETAi GJ SIGFJ;
// the manual adds VFLAG in columns 41-50 on the first one).
constexpr FixedField mat077h_visco[] = {{"GI", false, 10},
                                        {"BETAI", false, 10},
                                        {"GJ", false, 10},
                                        {"SIGFJ", false, 10},
                                        {"VFLAG", true, 10}};
// At most 12 viscoelastic cards (manual: "up to 12 cards"; NV's maximum).
constexpr std::size_t kMat077hMaxVisco = 12;
constexpr FixedField mat071_card1[] = {
    {"MID", true, 10}, {"RHO", false, 10},    {"E", false, 10},     {"LCID", true, 10},
    {"F0", false, 10}, {"TMAXF0", false, 10}, {"TRAMP", false, 10}, {"IREAD", true, 10}};
constexpr FixedField secbeam_card1[] = {
    {"SECID", true, 10}, {"ELFORM", true, 10}, {"SHRF", false, 10}, {"QR/IRID", false, 10},
    {"CST", false, 10},  {"SCOOR", false, 10}, {"NSM", false, 10}};
// SectBeam.cfg writes RRCON/SRCON/TRCON with %10d, the manual calls them reals (0.0/1.0): we
// write integers, which a real field also accepts, and read either.
constexpr FixedField secbeam_card2[] = {
    {"VOL", false, 10},    {"INER", false, 10},  {"CID", true, 10},    {"CA", false, 10},
    {"OFFSET", false, 10}, {"RRCON", false, 10}, {"SRCON", false, 10}, {"TRCON", false, 10}};
constexpr FixedField mat024_card1[] = {
    {"MID", true, 10},   {"RHO", false, 10},  {"E", false, 10},    {"PR", false, 10},
    {"SIGY", false, 10}, {"ETAN", false, 10}, {"FAIL", false, 10}, {"TDEL", false, 10}};
constexpr FixedField mat024_card2[] = {
    {"C", false, 10}, {"P", false, 10}, {"LCSS", true, 10}, {"LCSR", true, 10}, {"VP", false, 10}};
constexpr FixedField mat024_card3[] = {
    {"EPS1", false, 10}, {"EPS2", false, 10}, {"EPS3", false, 10}, {"EPS4", false, 10},
    {"EPS5", false, 10}, {"EPS6", false, 10}, {"EPS7", false, 10}, {"EPS8", false, 10}};
constexpr FixedField mat024_card4[] = {{"ES1", false, 10}, {"ES2", false, 10}, {"ES3", false, 10},
                                       {"ES4", false, 10}, {"ES5", false, 10}, {"ES6", false, 10},
                                       {"ES7", false, 10}, {"ES8", false, 10}};
constexpr FixedField curve_card1[] = {
    {"LCID", true, 10},  {"SIDR", true, 10},  {"SFA", false, 10},   {"SFO", false, 10},
    {"OFFA", false, 10}, {"OFFO", false, 10}, {"DATTYP", true, 10}, {"LCINT", true, 10}};
// *DEFINE_CURVE point fields are 20 wide (define_curve.cfg).
constexpr FixedField curve_point[] = {{"A1", false, 20}, {"O1", false, 20}};

// ---------------------------------------------------------------------------------------------
// Writing.

// The field-name comment line, then the card.
void card(DeckText& deck, FixedLayout layout, const std::vector<FieldValue>& values) {
  deck.line(names_line(layout, '$'));
  deck.line(layout_card(layout, values));
}

void write_mat027(DeckText& deck, const Mat027& m) {
  deck.line("*MAT_MOONEY-RIVLIN_RUBBER");
  card(deck, mat027_card1, {I(m.mid), R(m.ro), R(m.pr), R(m.a), R(m.b), R(m.ref)});
  card(deck, mat027_card2, {R(m.sgl), R(m.sw), R(m.st), I(m.lcid)});
}

void write_mat071(DeckText& deck, const Mat071& m) {
  if (m.iread != 0)
    throw std::invalid_argument(
        "write_lsdyna_keyword: IREAD > 0 (MAT_071 card 2) is not written by calib");
  deck.line("*MAT_CABLE_DISCRETE_BEAM");
  card(deck, mat071_card1,
       {I(m.mid), R(m.ro), R(m.e), I(m.lcid), R(m.f0), R(m.tmaxf0), R(m.tramp), I(m.iread)});
}

void write_section_beam(DeckText& deck, const SectionBeam& sb) {
  if (sb.elform != 6)
    throw std::invalid_argument("write_lsdyna_keyword: only ELFORM 6 sections are written");
  deck.line("*SECTION_BEAM");
  card(deck, secbeam_card1,
       {I(sb.secid), I(sb.elform), R(sb.shrf), R(sb.qr), R(sb.cst), R(sb.scoor), R(sb.nsm)});
  card(deck, secbeam_card2,
       {R(sb.vol), R(sb.iner), I(sb.cid), R(sb.ca), R(sb.offset), I(sb.rrcon), I(sb.srcon),
        I(sb.trcon)});
}

void write_mat024(DeckText& deck, const Mat024& m) {
  if (m.eps.size() != m.es.size() || m.eps.size() > 8)
    throw std::invalid_argument(
        "write_lsdyna_keyword: MAT_024 takes at most 8 EPS/ES pairs of equal count");
  deck.line("*MAT_PIECEWISE_LINEAR_PLASTICITY");
  card(deck, mat024_card1,
       {I(m.mid), R(m.ro), R(m.e), R(m.pr), R(m.sigy), R(m.etan), R(m.fail), R(m.tdel)});
  card(deck, mat024_card2, {R(m.c), R(m.p), I(m.lcss), I(m.lcsr), R(m.vp)});
  std::vector<FieldValue> e(8, Blank()), s(8, Blank());
  for (std::size_t i = 0; i < m.eps.size(); ++i) e[i] = R(m.eps[i]), s[i] = R(m.es[i]);
  // With LCSS > 0 cards 3-4 are still read, blank (LS-DYNA: EPS/ES ignored when LCSS given).
  card(deck, mat024_card3, e);
  card(deck, mat024_card4, s);
}

void write_define_curve(DeckText& deck, const DefineCurve& c) {
  deck.line("*DEFINE_CURVE");
  card(deck, curve_card1,
       {I(c.lcid), I(c.sidr), R(c.sfa), R(c.sfo), R(c.offa), R(c.offo), I(c.dattyp), Blank()});
  deck.line(names_line(curve_point, '$'));
  for (const auto& [x, y] : c.points) deck.line(layout_card(curve_point, {R(x), R(y)}));
}

// MAT_024 of the plate: up to 8 hardening points on the card itself, more through a curve.
void plate_cards(const CardSet& s, LsDynaDeck& d) {
  const auto& p = *s.plate;
  Mat024 m;
  m.mid = s.ids.plate_mid;
  m.ro = p.rho;
  m.e = p.E;
  m.pr = p.nu;
  m.sigy = p.hardening.stress.front();  // LS-DYNA ignores SIGY when a curve/table is given
  // No rate effects, no failure in [KM07] section 7.2: C = P = 0, FAIL/TDEL blank.
  const std::size_t n = p.hardening.stress.size();
  if (n <= 8) {
    m.eps = p.hardening.plastic_strain;
    m.es = p.hardening.stress;
  } else {
    m.lcss = s.ids.plate_lcss;
    DefineCurve c;
    c.lcid = s.ids.plate_lcss;
    for (std::size_t i = 0; i < n; ++i)
      c.points.emplace_back(p.hardening.plastic_strain[i], p.hardening.stress[i]);
    d.curves.push_back(std::move(c));
  }
  d.plate = m;
}

// The comment about VOL (the cord mass) in lsdyna_keyword().
std::string vol_note(const CardSet& s) {
  const bool same_mesh = s.volume_fraction && s.cord_length_source == s.volume_fraction_source;
  if (!s.cord_element_length)
    return "VOL = 0: cable element length unknown, cord mass NOT included; set VOL = CA * L0 "
           "(docs/theory.md 3.2)";
  return fmt::format(
      "VOL = CA * L0 = {:.6g} mm^3 with L0 = {:.6g} mm, the mean cable length of {}: mass "
      "RO*VOL "
      "per cable, so RO*(V_rubber + n*VOL) = rho0*V_rubber on that mesh (docs/theory.md 3.2); "
      "on another mesh set VOL = CA * L0 of its cables",
      s.tyre.cord_area * *s.cord_element_length, *s.cord_element_length,
      same_mesh                      ? std::string("the same mesh")
      : s.cord_length_source.empty() ? std::string("the caller's mesh")
                                     : s.cord_length_source);
}

// ---------------------------------------------------------------------------------------------
// Reading.

struct RawKeyword {
  std::string name;
  std::size_t line;
  std::vector<RawCard> cards;
};

constexpr std::string_view kKnownKeywords[] = {"MAT_MOONEY-RIVLIN_RUBBER",
                                               "MAT_CABLE_DISCRETE_BEAM",
                                               "SECTION_BEAM",
                                               "MAT_PIECEWISE_LINEAR_PLASTICITY",
                                               "DEFINE_CURVE",
                                               "MAT_HYPERELASTIC_RUBBER"};

struct Reader {
  const std::string& path;

  [[noreturn]] void fail(std::size_t line, const std::string& field,
                         const std::string& what) const {
    throw InputError(path, line, field, InputRule::bad_card, what);
  }

  // The fields of card `card_no` of `kw`.
  std::vector<std::optional<double>> fields(const RawKeyword& kw, std::size_t card_no,
                                            FixedLayout layout) const {
    const RawCard& c = kw.cards.at(card_no);
    const std::string where = "*" + kw.name + " card " + std::to_string(card_no + 1);
    static constexpr FixedReadRules rules{
        "tab character: fixed-format cards need spaces",
        "free-format (comma) card: calib reads fixed 10-column fields only"};
    auto out = read_fixed_card(path, c.line, where, c.text, layout, rules);
    if (c.text.size() > kCardColumns) fail(c.line, where, "line longer than 80 columns");
    return out;
  }

  void expect_cards(const RawKeyword& kw, std::size_t n_min, std::size_t n_max) const {
    if (kw.cards.size() < n_min || kw.cards.size() > n_max)
      fail(kw.line, "*" + kw.name,
           n_min == n_max
               ? fmt::format("expected {} card(s), found {}", n_min, kw.cards.size())
               : fmt::format("expected {} to {} cards, found {}", n_min, n_max, kw.cards.size()));
  }

  double required(const std::vector<std::optional<double>>& f, std::size_t k, const RawKeyword& kw,
                  std::size_t card, FixedLayout layout) const {
    if (!f[k])
      fail(kw.cards[card].line,
           fmt::format("*{} card {} field {} '{}'", kw.name, card + 1, k + 1, layout[k].name),
           "blank, but required");
    return *f[k];
  }

  void once(bool seen, const RawKeyword& kw) const {
    if (seen) fail(kw.line, "*" + kw.name, "second *" + kw.name + ": calib writes one");
  }
};

// A vertical tab or form feed in a card is no blank to trim: the card is rejected.
void reject_control_characters(const Reader& rd, std::size_t line_no, const std::string& l) {
  if (l.find_first_of("\v\f") != std::string::npos)
    rd.fail(line_no, "", "vertical tab or form feed: cards hold printable text and blanks");
}

// The deck's keywords with their cards, up to *END; '$' comments go to d.comments (the
// "$ units:" one also to d.units).
std::vector<RawKeyword> split_keywords(std::string_view text, const Reader& rd, LsDynaDeck& d) {
  std::vector<RawKeyword> kws;
  bool seen_keyword = false, seen_end = false;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size() && !seen_end) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string l(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    while (!l.empty() && l.back() == ' ') l.pop_back();
    if (!l.empty() && l.front() == '$') {
      std::string c = l.substr(1);
      if (!c.empty() && c.front() == ' ') c.erase(0, 1);
      if (c.rfind("units:", 0) == 0) {
        std::string_view u = trim(std::string_view(c).substr(6));
        d.units = std::string(u.substr(0, u.find(' ')));
      }
      d.comments.push_back(std::move(c));
      continue;
    }
    reject_control_characters(rd, line_no, l);
    if (!l.empty() && l.front() == '*') {
      std::string name = upper(trim(std::string_view(l).substr(1)));
      if (!seen_keyword) {
        if (name.rfind("KEYWORD", 0) != 0)
          rd.fail(line_no, "", "the deck must start with *KEYWORD");
        seen_keyword = true;
        continue;
      }
      if (name == "END") {
        seen_end = true;
        continue;
      }
      if (std::find(std::begin(kKnownKeywords), std::end(kKnownKeywords), name) ==
          std::end(kKnownKeywords))
        rd.fail(line_no, "*" + name,
                "keyword not read by calib (known: *MAT_MOONEY-RIVLIN_RUBBER, "
                "*MAT_CABLE_DISCRETE_BEAM, "
                "*SECTION_BEAM, *MAT_PIECEWISE_LINEAR_PLASTICITY, *DEFINE_CURVE, "
                "*MAT_HYPERELASTIC_RUBBER)");
      kws.push_back(RawKeyword{name, line_no, {}});
      continue;
    }
    if (!seen_keyword) {
      if (l.empty()) continue;
      rd.fail(line_no, "", "data before *KEYWORD");
    }
    if (kws.empty()) {
      if (l.empty()) continue;
      rd.fail(line_no, "", "data line outside any keyword");
    }
    // A blank line inside a keyword is a card of defaults in LS-DYNA, so it counts as a card.
    kws.back().cards.push_back(RawCard{line_no, l});
  }
  if (!seen_keyword) rd.fail(0, "", "no *KEYWORD line (empty deck?)");
  if (!seen_end) rd.fail(line_no, "", "no *END: truncated deck?");
  return kws;
}

Mat027 read_mat027(const Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 2, 2);
  const auto f1 = rd.fields(kw, 0, mat027_card1);
  const auto f2 = rd.fields(kw, 1, mat027_card2);
  Mat027 m;
  m.mid = int(rd.required(f1, 0, kw, 0, mat027_card1));
  m.ro = rd.required(f1, 1, kw, 0, mat027_card1);
  m.pr = value_or(f1[2], 0.0);
  m.a = value_or(f1[3], 0.0);
  m.b = value_or(f1[4], 0.0);
  m.ref = value_or(f1[5], 0.0);
  m.sgl = value_or(f2[0], 0.0);
  m.sw = value_or(f2[1], 0.0);
  m.st = value_or(f2[2], 0.0);
  m.lcid = int_or(f2[3], 0);
  return m;
}

Mat071 read_mat071(const Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 1, 1);
  const auto f = rd.fields(kw, 0, mat071_card1);
  Mat071 m;
  m.mid = int(rd.required(f, 0, kw, 0, mat071_card1));
  m.ro = rd.required(f, 1, kw, 0, mat071_card1);
  m.e = value_or(f[2], 0.0);
  m.lcid = int_or(f[3], 0);
  m.f0 = value_or(f[4], 0.0);
  m.tmaxf0 = value_or(f[5], 0.0);
  m.tramp = value_or(f[6], 0.0);
  m.iread = int_or(f[7], 0);
  if (m.iread != 0)
    rd.fail(kw.cards[0].line, "*" + kw.name + " card 1 field 8 'IREAD'",
            "IREAD > 0 (card 2) is not read by calib");
  return m;
}

SectionBeam read_section_beam(const Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 2, 2);
  const auto f1 = rd.fields(kw, 0, secbeam_card1);
  SectionBeam sb;
  sb.secid = int(rd.required(f1, 0, kw, 0, secbeam_card1));
  sb.elform = int_or(f1[1], 1);
  if (sb.elform != 6)
    rd.fail(kw.cards[0].line, "*SECTION_BEAM card 1 field 2 'ELFORM'",
            "only ELFORM 6 (discrete beam/cable) is read by calib");
  const auto f2 = rd.fields(kw, 1, secbeam_card2);
  sb.shrf = value_or(f1[2], 1.0);
  sb.qr = value_or(f1[3], 2.0);
  sb.cst = value_or(f1[4], 0.0);
  sb.scoor = value_or(f1[5], 0.0);
  sb.nsm = value_or(f1[6], 0.0);
  sb.vol = value_or(f2[0], 0.0);
  sb.iner = value_or(f2[1], 0.0);
  sb.cid = int_or(f2[2], 0);
  sb.ca = value_or(f2[3], 0.0);
  sb.offset = value_or(f2[4], 0.0);
  sb.rrcon = int_or(f2[5], 0);
  sb.srcon = int_or(f2[6], 0);
  sb.trcon = int_or(f2[7], 0);
  return sb;
}

// EPS/ES of MAT_024 cards 3-4: a contiguous run from field 1, the same length on both cards.
void read_mat024_points(const Reader& rd, const RawKeyword& kw,
                        const std::vector<std::optional<double>>& f3,
                        const std::vector<std::optional<double>>& f4, Mat024& m) {
  for (std::size_t k = 0; k < 8; ++k) {
    if (bool(f3[k]) != bool(f4[k]))
      rd.fail(kw.cards[f3[k] ? 3 : 2].line,
              fmt::format("*{} card {} field {}", kw.name, f3[k] ? 4 : 3, k + 1),
              "EPS and ES must be given in pairs");
    if (f3[k]) {
      if (m.eps.size() != k)
        rd.fail(kw.cards[2].line, fmt::format("*{} card 3 field {}", kw.name, k + 1),
                "gap in EPS1..EPS8");
      m.eps.push_back(*f3[k]);
      m.es.push_back(*f4[k]);
    }
  }
}

Mat024 read_mat024(const Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 4, 4);
  const auto f1 = rd.fields(kw, 0, mat024_card1);
  const auto f2 = rd.fields(kw, 1, mat024_card2);
  const auto f3 = rd.fields(kw, 2, mat024_card3);
  const auto f4 = rd.fields(kw, 3, mat024_card4);
  Mat024 m;
  m.mid = int(rd.required(f1, 0, kw, 0, mat024_card1));
  m.ro = rd.required(f1, 1, kw, 0, mat024_card1);
  m.e = rd.required(f1, 2, kw, 0, mat024_card1);
  m.pr = value_or(f1[3], 0.0);
  m.sigy = value_or(f1[4], 0.0);
  m.etan = value_or(f1[5], 0.0);
  m.fail = f1[6];
  m.tdel = f1[7];
  m.c = value_or(f2[0], 0.0);
  m.p = value_or(f2[1], 0.0);
  m.lcss = int_or(f2[2], 0);
  m.lcsr = int_or(f2[3], 0);
  m.vp = value_or(f2[4], 0.0);
  read_mat024_points(rd, kw, f3, f4, m);
  return m;
}

DefineCurve read_define_curve(const Reader& rd, const RawKeyword& kw) {
  if (kw.cards.size() < 3)
    rd.fail(kw.line, "*DEFINE_CURVE",
            fmt::format("needs a header card and at least 2 points, found {} card(s)",
                        kw.cards.size()));
  const auto h = rd.fields(kw, 0, curve_card1);
  DefineCurve c;
  c.lcid = int(rd.required(h, 0, kw, 0, curve_card1));
  c.sidr = int_or(h[1], 0);
  c.sfa = value_or(h[2], 1.0);
  c.sfo = value_or(h[3], 1.0);
  c.offa = value_or(h[4], 0.0);
  c.offo = value_or(h[5], 0.0);
  c.dattyp = int_or(h[6], 0);
  for (std::size_t k = 1; k < kw.cards.size(); ++k) {
    const auto p = rd.fields(kw, k, curve_point);
    c.points.emplace_back(value_or(p[0], 0.0), value_or(p[1], 0.0));
  }
  return c;
}

// --- The Yeoh law (models/yeoh.hpp) on LS-DYNA cards. ----------------------------------------

// MAT_077_H with N = 0: C10 = A1, C20, C30 given, C01 = C11 = C02 = 0; PR sets K from
// G0 = 2 C10 as calib's D1 = 3(1-2nu)/(mu0(1+nu)) does (models/yeoh.hpp); NV = 0, G = SIGF = 0:
// no viscoelastic cards, no frequency-independent damping; REF = 0.
Mat077H yeoh_mat077h(const CardSet& s) {
  Mat077H m;
  m.mid = s.ids.rubber_mid;
  m.ro = s.rubber_density;
  m.pr = s.tyre.nu;
  m.c10 = s.tyre.A1;
  m.c20 = s.tyre.C20;
  m.c30 = s.tyre.C30;
  return m;
}

void write_mat077h(DeckText& deck, const Mat077H& m) {
  if (m.visco.size() > kMat077hMaxVisco)
    throw std::invalid_argument("write_lsdyna_keyword: MAT_077_H takes at most 12 GI/BETAI cards");
  deck.line("*MAT_HYPERELASTIC_RUBBER");
  card(deck, mat077h_card1,
       {I(m.mid), R(m.ro), R(m.pr), I(m.n), I(m.nv), R(m.g), R(m.sigf), R(m.ref)});
  card(deck, mat077h_card2,
       {R(m.c10), R(m.c01), R(m.c11), R(m.c20), R(m.c02), R(m.c30), R(m.therml)});
  if (m.visco.empty()) return;
  deck.line(names_line(mat077h_visco, '$'));
  for (const auto& [gi, beta] : m.visco)
    deck.line(layout_card(mat077h_visco, {R(gi), R(beta), Blank(), Blank(), Blank()}));
}

// A split law with Prony terms: MAT_077_H with the long-term constants and GI = g_i mu0,
// BETAI = 1/tau_i (calib/io/rubber_cards.hpp; the manual's Prony series is added to the
// hyperelastic stress, so the card's constants are the relaxed ones).
Mat077H prony_mat077h(const CardSet& s) {
  const LongTermCard c = long_term_card(s.tyre);
  Mat077H m;
  m.mid = s.ids.rubber_mid;
  m.ro = s.rubber_density;
  m.pr = c.relaxed.nu;
  m.c10 = c.relaxed.A1;
  if (is_yeoh(s)) {
    m.c20 = c.relaxed.C20;
    m.c30 = c.relaxed.C30;
  } else {
    m.c01 = c.relaxed.A2;
  }
  for (const auto& t : c.terms) m.visco.emplace_back(t.G, 1.0 / t.tau_ms);
  return m;
}

std::string prony_lsdyna_note(const CardSet& s) {
  const LongTermCard c = long_term_card(s.tyre);
  return fmt::format(
      "rubber MID {}: {} law with {} Prony terms as MAT_077_H (N = 0). LS-DYNA adds its Prony "
      "stress to the hyperelastic one, calib (Abaqus) relaxes the instantaneous law: the card "
      "holds calib's constants x g_inf = {:.6g} (long-term, mu_inf = {:.6g} MPa), GI = g_i mu0 "
      "(mu0 = {:.6g} MPa), BETAI = 1/tau_i (1/ms), PR for the same bulk modulus. Same G(t) at "
      "small strain; at finite strain LS-DYNA's viscous stress is linear in the strain rate, "
      "calib's follows the law's isochoric stress (docs/cards.md)",
      s.ids.rubber_mid, is_yeoh(s) ? "Yeoh" : "split Mooney-Rivlin", s.tyre.prony_terms,
      c.mu_inf / c.mu0, c.mu_inf, c.mu0);
}

// The viscoelastic cards after card 2: GI, BETAI given, GJ = SIGFJ = 0 (no frictional
// damping), VFLAG = 0 (the standard formulation calib converts to).
void read_mat077h_visco(const Reader& rd, const RawKeyword& kw, Mat077H& m) {
  for (std::size_t k = 2; k < kw.cards.size(); ++k) {
    const auto f = rd.fields(kw, k, mat077h_visco);
    const auto where = [&](int field) {
      return fmt::format("*{} card {} field {} '{}'", kw.name, k + 1, field + 1,
                         mat077h_visco[field].name);
    };
    const double gi = rd.required(f, 0, kw, k, mat077h_visco);
    const double beta = rd.required(f, 1, kw, k, mat077h_visco);
    if (!(gi >= 0.0)) rd.fail(kw.cards[k].line, where(0), "GI must be >= 0");
    if (!(beta > 0.0)) rd.fail(kw.cards[k].line, where(1), "BETAI must be > 0");
    for (int j : {2, 3})
      if (value_or(f[j], 0.0) != 0.0)
        rd.fail(kw.cards[k].line, where(j), "frictional damping (GJ, SIGFJ) is not read by calib");
    if (int_or(f[4], 0) != 0)
      rd.fail(kw.cards[k].line, where(4), "calib reads VFLAG = 0 (standard formulation) only");
    m.visco.emplace_back(gi, beta);
  }
}

Mat077H read_mat077h(const Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 2, 2 + kMat077hMaxVisco);
  const auto f1 = rd.fields(kw, 0, mat077h_card1);
  const auto f2 = rd.fields(kw, 1, mat077h_card2);
  Mat077H m;
  m.mid = int(rd.required(f1, 0, kw, 0, mat077h_card1));
  m.ro = rd.required(f1, 1, kw, 0, mat077h_card1);
  m.pr = value_or(f1[2], 0.0);
  m.n = int_or(f1[3], 0);
  if (m.n != 0)
    rd.fail(kw.cards[0].line, "*" + kw.name + " card 1 field 4 'N'",
            "calib reads N = 0 only (constants given, no curve fit)");
  m.nv = int_or(f1[4], 0);
  m.g = value_or(f1[5], 0.0);
  m.sigf = value_or(f1[6], 0.0);
  m.ref = value_or(f1[7], 0.0);
  m.c10 = value_or(f2[0], 0.0);
  m.c01 = value_or(f2[1], 0.0);
  m.c11 = value_or(f2[2], 0.0);
  m.c20 = value_or(f2[3], 0.0);
  m.c02 = value_or(f2[4], 0.0);
  m.c30 = value_or(f2[5], 0.0);
  m.therml = value_or(f2[6], 0.0);
  if (m.pr < 0.0)
    rd.fail(kw.cards[0].line, "*" + kw.name + " card 1 field 3 'PR'",
            "PR < 0 (an extra card for hysteresis) is not read by calib");
  read_mat077h_visco(rd, kw, m);
  return m;
}

std::string yeoh_lsdyna_note(const CardSet& s) {
  return fmt::format(
      "rubber MID {}: Yeoh C10 = {}, C20 = {}, C30 = {} MPa as MAT_077_H with N = 0 "
      "(C01 = C11 = C02 = 0), K from PR and G0 = 2 C10 (docs/theory.md 1.8; Yeoh 1993)",
      s.ids.rubber_mid, s.tyre.A1, s.tyre.C20, s.tyre.C30);
}

}  // namespace

// =============================================================================================

LsDynaDeck lsdyna_deck(const CardSet& s) {
  validate_card_set(s);
  LsDynaDeck d;
  d.units = units::kSystemName;
  // MAT_027: A = A1 = C10, B = A2 = C01, PR = small-strain Poisson ratio (docs/theory.md 1.2).
  // REF = 0 (no *INITIAL_FOAM_REFERENCE_GEOMETRY); card 2 all zero: A, B given, no curve fit.
  if (s.tyre.prony_terms > 0)
    d.rubber_yeoh = prony_mat077h(s);
  else if (is_yeoh(s))
    d.rubber_yeoh = yeoh_mat077h(s);
  else
    d.rubber = Mat027{
        s.ids.rubber_mid, s.rubber_density, s.tyre.nu, s.tyre.A1, s.tyre.A2, 0.0, 0.0, 0.0, 0.0, 0};
  // MAT_071 with E > 0 (a modulus, K = E*CA/L0), no curve, no preload (docs/theory.md 3.1).
  if (s.cords) {
    d.cord = Mat071{s.ids.cord_mid, s.cord_density, s.tyre.cord_E, 0, 0.0, 0.0, 0.0, 0};
    SectionBeam sb;
    sb.secid = s.ids.cord_secid;
    sb.elform = 6;
    sb.ca = s.tyre.cord_area;
    sb.vol = s.cord_element_length ? s.tyre.cord_area * *s.cord_element_length : 0.0;
    d.cord_section = sb;
  }
  if (s.plate) plate_cards(s, d);
  return d;
}

std::string write_lsdyna_keyword(const LsDynaDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("", 0, "$ ", kCardColumns);
  deck.line("*KEYWORD");
  deck.header(d.units, notes);
  if (d.rubber) write_mat027(deck, *d.rubber);
  if (d.rubber_yeoh) write_mat077h(deck, *d.rubber_yeoh);
  if (d.cord) write_mat071(deck, *d.cord);
  if (d.cord_section) write_section_beam(deck, *d.cord_section);
  if (d.plate) write_mat024(deck, *d.plate);
  for (const auto& c : d.curves) write_define_curve(deck, c);
  deck.line("*END");
  return std::move(deck.text());
}

std::string lsdyna_keyword(const CardSet& s) {
  const LsDynaDeck d = lsdyna_deck(s);
  std::vector<std::string> notes;
  notes.push_back("length mm, time ms, mass g; force N, stress MPa, density g/mm^3, energy mJ");
  notes.push_back("calib material cards: " + s.title);
  if (s.tyre.prony_terms > 0)
    notes.push_back(prony_lsdyna_note(s));
  else if (is_yeoh(s))
    notes.push_back(yeoh_lsdyna_note(s));
  else
    notes.push_back(
        fmt::format("rubber MID {}: Mooney-Rivlin A = A1 = C10, B = A2 = C01 [KM07 Table 1]",
                    s.ids.rubber_mid));
  if (s.tyre.form == models::RubberForm::split && s.tyre.prony_terms == 0)
    notes.push_back(
        "constants fitted with the split (Abaqus) form; MAT_027 is the coupled form: same "
        "small-strain "
        "moduli, differs under finite volume change (docs/theory.md 1.2 vs 1.5)");
  if (!s.cords) {
    notes.push_back("rubber only: no cord cards (calib export --no-cords)");
  } else {
    notes.push_back(
        fmt::format("cords MID {} SECID {}: tension-only cable, CA = {} mm^2, {} layers at {} deg",
                    s.ids.cord_mid, s.ids.cord_secid, s.tyre.cord_area, s.tyre.cord_layers,
                    s.tyre.cord_angle_deg));
  }
  notes.push_back(density_note(s, "RO"));
  if (s.cords) notes.push_back(vol_note(s));
  if (s.plate)
    notes.push_back(
        fmt::format("plate MID {}: J2, isotropic hardening; LS-DYNA extrapolates the last segment",
                    s.ids.plate_mid));
  return write_lsdyna_keyword(d, notes);
}

LsDynaDeck parse_lsdyna_keyword(std::string_view text, const std::string& path) {
  const Reader rd{path};
  LsDynaDeck d;
  for (const auto& kw : split_keywords(text, rd, d)) {
    if (kw.name == "MAT_MOONEY-RIVLIN_RUBBER") {
      rd.once(d.rubber.has_value(), kw);
      d.rubber = read_mat027(rd, kw);
    } else if (kw.name == "MAT_HYPERELASTIC_RUBBER") {
      rd.once(d.rubber_yeoh.has_value(), kw);
      d.rubber_yeoh = read_mat077h(rd, kw);
    } else if (kw.name == "MAT_CABLE_DISCRETE_BEAM") {
      rd.once(d.cord.has_value(), kw);
      d.cord = read_mat071(rd, kw);
    } else if (kw.name == "SECTION_BEAM") {
      rd.once(d.cord_section.has_value(), kw);
      d.cord_section = read_section_beam(rd, kw);
    } else if (kw.name == "MAT_PIECEWISE_LINEAR_PLASTICITY") {
      rd.once(d.plate.has_value(), kw);
      d.plate = read_mat024(rd, kw);
    } else if (kw.name == "DEFINE_CURVE") {
      d.curves.push_back(read_define_curve(rd, kw));
    }
  }
  return d;
}

}  // namespace calib::io
