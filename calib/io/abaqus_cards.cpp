// See abaqus_cards.hpp. Keywords and parameters as in the Abaqus Keywords Reference and the
// CalculiX manual (*MATERIAL, *DENSITY, *HYPERELASTIC, *VISCOELASTIC, *ELASTIC, *PLASTIC).
#include "calib/io/abaqus_cards.hpp"

#include <initializer_list>
#include <stdexcept>

#include <fmt/format.h>

#include "calib/io/deck_text.hpp"
#include "calib/io/inp_number.hpp"
#include "calib/io/text.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"
#include "models/units.hpp"
#include "models/yeoh.hpp"

namespace calib::io {
namespace {

constexpr std::size_t kAbaqusColumns = 256;  // Abaqus data-line limit
constexpr std::size_t kCommentColumns = 80;  // comments wrapped as on the LS-DYNA cards

// --- The Yeoh law (models/yeoh.hpp) on Abaqus / CalculiX cards. ------------------------------

// *HYPERELASTIC, YEOH: C10, C20, C30, D1, D2, D3 on one line (Abaqus Keywords Reference
// *HYPERELASTIC; CalculiX reads the same), D1 from nu as models::Yeoh::from_nu, D2 = D3 =
// kYeohNoHigherVolumetric (abaqus_cards.hpp: why not 0).
void yeoh_abaqus(const CardSet& s, AbaqusMaterial& m) {
  const auto y = models::Yeoh<double>::from_nu(s.tyre.A1, s.tyre.C20, s.tyre.C30, s.tyre.nu);
  m.yeoh = std::array<double, 4>{y.C10, y.C20, y.C30, y.D1};
  m.notes.push_back(
      fmt::format("{}: Yeoh C10 = A1, C20, C30, D1 = 3(1-2nu)/(mu0(1+nu)), mu0 = 2 C10, nu = {} "
                  "(docs/theory.md 1.8; Yeoh 1993)",
                  m.name, s.tyre.nu));
}

void write_abaqus_yeoh(DeckText& deck, const std::array<double, 4>& c) {
  deck.line("*HYPERELASTIC, YEOH");
  deck.line(inp_number(c[0]) + ", " + inp_number(c[1]) + ", " + inp_number(c[2]) + ", " +
            inp_number(c[3]) + ", " + inp_number(kYeohNoHigherVolumetric) + ", " +
            inp_number(kYeohNoHigherVolumetric));
}

// *VISCOELASTIC, TIME=PRONY: Abaqus' convention is calib's (models/prony.hpp): g_i relative to
// the instantaneous shear modulus of the *HYPERELASTIC constants, k_i = 0 (the volumetric
// response stays elastic), tau_i in the file's time unit, ms.
void prony_abaqus(const CardSet& s, AbaqusMaterial& m) {
  const auto p = models::prony_series(s.tyre);
  if (!p.active()) return;
  for (int i = 0; i < p.n; ++i) m.viscoelastic.push_back({p.g[i], 0.0, p.tau[i]});
  m.notes.push_back(fmt::format(
      "{}: {} Prony terms on the isochoric stress, *VISCOELASTIC, TIME=PRONY g_i, k_i = 0, "
      "tau_i in ms; the *HYPERELASTIC constants are the instantaneous response (models/prony.hpp)",
      m.name, p.n));
  // CalculiX 2.20 has no *VISCOELASTIC: it warns "card image cannot be interpreted" and runs
  // the instantaneous elastic law (docs/cards.md).
  m.notes.push_back(
      "CalculiX 2.20 does not read *VISCOELASTIC (it skips the block with a warning and runs the "
      "instantaneous elastic response); Abaqus does (docs/cards.md)");
}

AbaqusMaterial rubber_material(const CardSet& s) {
  AbaqusMaterial m;
  m.name = s.ids.rubber_name;
  m.density = s.rubber_density;
  if (is_yeoh(s)) {
    yeoh_abaqus(s, m);
    prony_abaqus(s, m);
    return m;
  }
  // Split form, D1 from nu: D1 = 3(1-2nu)/(mu0(1+nu)), mu0 = 2(C10+C01) (docs/theory.md 1.5).
  const auto mr = models::MooneyRivlinSplit<double>::from_nu(s.tyre.A1, s.tyre.A2, s.tyre.nu);
  m.mooney_rivlin = std::array<double, 3>{mr.C10, mr.C01, mr.D1};
  m.notes.push_back(
      fmt::format("{}: split Mooney-Rivlin C10 = A1, C01 = A2, D1 = 3(1-2nu)/(mu0(1+nu)), "
                  "mu0 = 2(C10+C01), nu = {} (docs/theory.md 1.5)",
                  m.name, s.tyre.nu));
  if (s.tyre.form == models::RubberForm::mat027)
    m.notes.push_back(
        "constants fitted with LS-DYNA's MAT_027 (coupled) form: same small-strain moduli, "
        "differs under finite volume change (docs/theory.md 1.2)");
  prony_abaqus(s, m);
  return m;
}

AbaqusMaterial cord_material(const CardSet& s) {
  AbaqusMaterial m;
  m.name = s.ids.cord_name;
  m.density = s.cord_density;
  m.elastic = std::pair{s.tyre.cord_E, s.tyre.cord_nu};
  m.notes.push_back(
      fmt::format("{}: T3D2 trusses, *SOLID SECTION area {} mm^2 (nu = {} has no role in MAT_071)",
                  m.name, s.tyre.cord_area, s.tyre.cord_nu));
  m.notes.push_back(
      "CalculiX has no *NO COMPRESSION: this linear elastic truss also carries compression, "
      "unlike "
      "LS-DYNA MAT_071 (docs/theory.md 8.1). Abaqus/Standard: add *NO COMPRESSION after "
      "*ELASTIC.");
  return m;
}

AbaqusMaterial plate_material(const CardSet& s) {
  AbaqusMaterial m;
  m.name = s.ids.plate_name;
  m.density = s.plate->rho;
  m.elastic = std::pair{s.plate->E, s.plate->nu};
  for (std::size_t i = 0; i < s.plate->hardening.stress.size(); ++i)
    m.plastic.emplace_back(s.plate->hardening.stress[i], s.plate->hardening.plastic_strain[i]);
  m.notes.push_back(fmt::format(
      "{}: Abaqus holds the last yield stress constant beyond plastic strain {}; LS-DYNA "
      "extrapolates the last segment (docs/theory.md 8.1): add a far point if parity is wanted",
      m.name, inp_number(s.plate->hardening.plastic_strain.back())));
  return m;
}

void write_material(DeckText& deck, const AbaqusMaterial& m) {
  if (m.name.empty() || m.name.find_first_of(", \t=\n") != std::string::npos)
    throw std::invalid_argument(
        "write_abaqus_inp: material name must be non-empty, without blanks, commas or '='");
  deck.line("**");
  for (const auto& n : m.notes) deck.comment(n);
  deck.line("*MATERIAL, NAME=" + m.name);
  if (m.density) {
    deck.line("*DENSITY");
    deck.line(inp_number(*m.density) + ",");
  }
  if (m.mooney_rivlin) {
    deck.line("*HYPERELASTIC, MOONEY-RIVLIN");
    const auto& c = *m.mooney_rivlin;
    deck.line(inp_number(c[0]) + ", " + inp_number(c[1]) + ", " + inp_number(c[2]));
  }
  if (m.yeoh) write_abaqus_yeoh(deck, *m.yeoh);
  if (!m.viscoelastic.empty()) {
    deck.line("*VISCOELASTIC, TIME=PRONY");
    for (const auto& v : m.viscoelastic)
      deck.line(inp_number(v[0]) + ", " + inp_number(v[1]) + ", " + inp_number(v[2]));
  }
  if (m.elastic) {
    deck.line("*ELASTIC");
    deck.line(inp_number(m.elastic->first) + ", " + inp_number(m.elastic->second));
  }
  if (!m.plastic.empty()) {
    deck.line("*PLASTIC");
    for (const auto& [sy, ep] : m.plastic) deck.line(inp_number(sy) + ", " + inp_number(ep));
  }
}

// ---------------------------------------------------------------------------------------------
// Reading.

// "*KEYWORD, PARAM=VALUE, FLAG" split at the commas, upper case and trimmed.
struct KeywordLine {
  std::vector<std::string> parts;  // parts[0] = the keyword without '*'

  explicit KeywordLine(std::string_view l) {
    std::size_t a = 1;
    for (;;) {
      const std::size_t k = l.find(',', a);
      parts.emplace_back(
          upper(trim(l.substr(a, k == std::string_view::npos ? std::string_view::npos : k - a))));
      if (k == std::string_view::npos) break;
      a = k + 1;
    }
  }
  const std::string& keyword() const { return parts[0]; }
  std::optional<std::string> param(const std::string& key) const {
    for (std::size_t i = 1; i < parts.size(); ++i)
      if (parts[i].rfind(key + "=", 0) == 0)
        return std::string(trim(std::string_view(parts[i]).substr(key.size() + 1)));
    return std::nullopt;
  }
  // The first parameter not among `allowed` (as FLAG or FLAG=...), or nullptr.
  const std::string* other_param(std::initializer_list<const char*> allowed) const {
    for (std::size_t i = 1; i < parts.size(); ++i) {
      bool ok = false;
      for (const char* p : allowed)
        ok = ok || parts[i] == p || parts[i].rfind(std::string(p) + "=", 0) == 0;
      if (!ok) return &parts[i];
    }
    return nullptr;
  }
};

// The reader's state: the deck so far and the material option whose data lines follow.
class InpReader {
 public:
  explicit InpReader(const std::string& path) : path_(path) {}

  AbaqusDeck read(std::string_view text) {
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string_view::npos) nl = text.size();
      std::string l(text.substr(pos, nl - pos));
      pos = nl + 1;
      ++line_no_;
      if (!l.empty() && l.back() == '\r') l.pop_back();
      if (l.size() > kAbaqusColumns) fail(line_no_, "", "line longer than 256 characters");
      if (l.rfind("**", 0) == 0) {
        comment(l);
        continue;
      }
      if (l.find_first_of("\v\f") != std::string::npos)
        fail(line_no_, "", "vertical tab or form feed: cards hold printable text and blanks");
      if (trim(l).empty()) continue;  // calib writes none; tolerated anywhere
      if (l.front() == '*')
        keyword(l);
      else
        data(l);
    }
    close_block();
    if (d_.materials.empty()) fail(0, "", "no *MATERIAL");
    return std::move(d_);
  }

 private:
  enum class Block { none, density, hyper, yeoh, viscoelastic, elastic, plastic };

  [[noreturn]] void fail(std::size_t line, const std::string& field,
                         const std::string& what) const {
    throw InputError(path_, line, field, InputRule::bad_card, what);
  }

  void comment(const std::string& l) {
    if (l.rfind("** units:", 0) == 0) {
      std::string_view u = trim(std::string_view(l).substr(9));
      d_.units = std::string(u.substr(0, u.find(' ')));
    }
  }

  void close_block() {
    if (block_ != Block::none && block_rows_ == 0)
      fail(block_line_, "", "keyword without a data line");
    block_ = Block::none;
    block_rows_ = 0;
  }

  void only_params(const KeywordLine& k, std::initializer_list<const char*> allowed) const {
    if (const std::string* p = k.other_param(allowed))
      fail(line_no_, "*" + k.keyword(), "parameter \"" + *p + "\" is not read by calib");
  }

  void keyword(const std::string& l) {
    close_block();
    const KeywordLine k(l);
    if (k.keyword() == "MATERIAL") {
      material(l, k);
      return;
    }
    if (d_.materials.empty())
      fail(line_no_, "*" + k.keyword(), "material option outside a *MATERIAL block");
    block_line_ = line_no_;
    block_ = option(k);
  }

  void material(const std::string& l, const KeywordLine& k) {
    only_params(k, {"NAME"});
    const auto name = k.param("NAME");
    if (!name || name->empty()) fail(line_no_, "*MATERIAL", "NAME= is required");
    // Abaqus names are case-insensitive; keep the writer's spelling from the raw line.
    const std::size_t at = upper(l).find("NAME=");
    AbaqusMaterial m;
    m.name = std::string(trim(std::string_view(l).substr(at + 5)));
    m.name = m.name.substr(0, m.name.find(','));
    d_.materials.push_back(std::move(m));
  }

  // The material option a keyword line opens (its data lines follow).
  Block option(const KeywordLine& k) const {
    const std::string& kw = k.keyword();
    const auto& parts = k.parts;
    if (kw == "DENSITY") {
      only_params(k, {});
      if (d_.materials.back().density)
        fail(line_no_, "*DENSITY", "given twice in material " + d_.materials.back().name);
      return Block::density;
    }
    if (kw == "HYPERELASTIC") {
      const bool mr = parts.size() == 2 && parts[1] == "MOONEY-RIVLIN";
      const bool poly = parts.size() == 3 && parts[1] == "POLYNOMIAL" && parts[2] == "N=1";
      const bool yeoh = parts.size() == 2 && parts[1] == "YEOH";
      if (!mr && !poly && !yeoh)
        fail(line_no_, "*HYPERELASTIC",
             "only MOONEY-RIVLIN (or POLYNOMIAL, N=1) or YEOH is read by calib");
      return yeoh ? Block::yeoh : Block::hyper;
    }
    if (kw == "VISCOELASTIC") {
      only_params(k, {"TIME"});
      if (k.param("TIME") != std::optional<std::string>("PRONY"))
        fail(line_no_, "*VISCOELASTIC", "only TIME=PRONY is read by calib");
      if (!d_.materials.back().viscoelastic.empty())
        fail(line_no_, "*VISCOELASTIC", "given twice in material " + d_.materials.back().name);
      return Block::viscoelastic;
    }
    if (kw == "ELASTIC") {
      only_params(k, {"TYPE"});
      if (auto t = k.param("TYPE"); t && *t != "ISOTROPIC")
        fail(line_no_, "*ELASTIC", "only TYPE=ISOTROPIC is read by calib");
      return Block::elastic;
    }
    if (kw == "PLASTIC") {
      only_params(k, {"HARDENING"});
      if (auto h = k.param("HARDENING"); h && *h != "ISOTROPIC")
        fail(line_no_, "*PLASTIC", "only HARDENING=ISOTROPIC is read by calib");
      return Block::plastic;
    }
    fail(line_no_, "*" + kw,
         "keyword not read by calib (known: *MATERIAL, *DENSITY, *HYPERELASTIC, *VISCOELASTIC, "
         "*ELASTIC, *PLASTIC)");
  }

  // A data line: comma-separated numbers; one trailing comma allowed ("6.834e-4,").
  std::vector<double> values(std::string_view rest) const {
    std::vector<double> v;
    std::size_t field = 0;
    for (;;) {
      const std::size_t k = rest.find(',');
      const std::string_view cell = trim(rest.substr(0, k));
      ++field;
      const bool last = k == std::string_view::npos;
      if (cell.empty()) {
        if (last && field > 1) break;  // trailing comma
        fail(line_no_, fmt::format("field {}", field),
             "empty field (Abaqus would read 0; calib writes every value)");
      }
      const auto x = to_double(cell);
      if (!x)
        fail(line_no_, fmt::format("field {}", field),
             fmt::format("\"{}\" is not a finite number", cell));
      v.push_back(*x);
      if (last) break;
      rest.remove_prefix(k + 1);
    }
    return v;
  }

  void need(const std::vector<double>& v, std::size_t n, const char* what) const {
    if (v.size() != n)
      fail(line_no_, "", fmt::format("{}: expected {} value(s), found {}", what, n, v.size()));
  }
  void once(const char* what) const {
    if (block_rows_ > 0)
      fail(line_no_, "",
           fmt::format("{}: one data line expected (temperature tables are not read)", what));
  }

  void data(const std::string& l) {
    if (block_ == Block::none) fail(line_no_, "", "data line outside a material option");
    const std::vector<double> v = values(l);
    AbaqusMaterial& m = d_.materials.back();
    switch (block_) {
      case Block::density:
        once("*DENSITY");
        need(v, 1, "*DENSITY");
        m.density = v[0];
        break;
      case Block::hyper:
        once("*HYPERELASTIC");
        need(v, 3, "*HYPERELASTIC, MOONEY-RIVLIN (C10, C01, D1)");
        m.mooney_rivlin = std::array<double, 3>{v[0], v[1], v[2]};
        break;
      case Block::yeoh:
        once("*HYPERELASTIC");
        need(v, 6, "*HYPERELASTIC, YEOH (C10, C20, C30, D1, D2, D3)");
        // D2, D3: 0 (Abaqus: no term) or >= kYeohNoHigherVolumetric (no term in both codes).
        for (int i : {4, 5})
          if (v[i] != 0.0 && !(v[i] >= kYeohNoHigherVolumetric))
            fail(line_no_, fmt::format("field {}", i + 1),
                 fmt::format("*HYPERELASTIC, YEOH: calib reads D2, D3 = 0 or >= {:g} (no "
                             "(J-1)^4, (J-1)^6 terms) only",
                             kYeohNoHigherVolumetric));
        m.yeoh = std::array<double, 4>{v[0], v[1], v[2], v[3]};
        break;
      case Block::viscoelastic:
        need(v, 3, "*VISCOELASTIC, TIME=PRONY (g_i, k_i, tau_i)");
        if (!(v[0] >= 0.0 && v[1] >= 0.0 && v[2] > 0.0))
          fail(line_no_, "", "*VISCOELASTIC: g_i, k_i must be >= 0 and tau_i > 0");
        m.viscoelastic.push_back({v[0], v[1], v[2]});
        break;
      case Block::elastic:
        once("*ELASTIC");
        need(v, 2, "*ELASTIC (E, nu)");
        m.elastic = std::pair{v[0], v[1]};
        break;
      case Block::plastic:
        need(v, 2, "*PLASTIC (yield stress, plastic strain)");
        if (block_rows_ == 0 && v[1] != 0.0)
          fail(line_no_, "field 2", "the first *PLASTIC point must be at plastic strain 0");
        if (block_rows_ > 0 && !(v[1] > m.plastic.back().second))
          fail(line_no_, "field 2", "plastic strain must increase");
        m.plastic.emplace_back(v[0], v[1]);
        break;
      case Block::none: break;
    }
    ++block_rows_;
  }

  const std::string& path_;
  AbaqusDeck d_;
  Block block_ = Block::none;
  std::size_t block_line_ = 0, block_rows_ = 0, line_no_ = 0;
};

}  // namespace

AbaqusDeck abaqus_deck(const CardSet& s) {
  validate_card_set(s);
  AbaqusDeck d;
  d.units = units::kSystemName;
  d.materials.push_back(rubber_material(s));
  if (s.cords) d.materials.push_back(cord_material(s));
  if (s.plate) d.materials.push_back(plate_material(s));
  return d;
}

std::string write_abaqus_inp(const AbaqusDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("write_abaqus_inp: line longer than 256 characters", kAbaqusColumns, "** ",
                kCommentColumns);
  deck.header(d.units, notes);
  for (const auto& m : d.materials) write_material(deck, m);
  return std::move(deck.text());
}

std::string abaqus_inp(const CardSet& s) {
  return write_abaqus_inp(
      abaqus_deck(s), {"length mm, time ms, mass g; force N, stress MPa, density g/mm^3, energy mJ",
                       "calib material cards: " + s.title, density_note(s, "*DENSITY")});
}

AbaqusDeck parse_abaqus_inp(std::string_view text, const std::string& path) {
  return InpReader(path).read(text);
}

}  // namespace calib::io
