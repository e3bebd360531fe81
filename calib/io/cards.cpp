// Material-card writers and strict readers; see cards.hpp. Field layouts are (V) from the
// OpenRadioss LS-DYNA cfg files cited in docs/theory.md section 8:
//   hm_cfg_files/config/CFG/Keyword971/MAT/mat_027.cfg       *MAT_MOONEY-RIVLIN_RUBBER
//   hm_cfg_files/config/CFG/Keyword971_R7.1/MAT/mat_071.cfg  *MAT_CABLE_DISCRETE_BEAM
//   hm_cfg_files/config/CFG/Keyword971/PROPERTY/SectBeam.cfg *SECTION_BEAM
//   hm_cfg_files/config/CFG/Keyword971/MAT/mat_024.cfg       *MAT_PIECEWISE_LINEAR_PLASTICITY
//   hm_cfg_files/config/CFG/Keyword971_R9.3/CURVE/define_curve.cfg  *DEFINE_CURVE
#include "calib/io/cards.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include <fmt/format.h>

#include "models/mooney_rivlin.hpp"
#include "models/rubber_law.hpp"
#include "models/units.hpp"

namespace calib::io {
namespace {

constexpr std::size_t kCardColumns = 80;     // LS-DYNA reads 80 columns of a fixed-format card
constexpr std::size_t kAbaqusColumns = 256;  // Abaqus data-line limit
constexpr int kWidth = 10;
constexpr int kCurveWidth = 20;  // *DEFINE_CURVE point fields (define_curve.cfg)

std::optional<double> to_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] =
      std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> to_integer(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  long long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string upper(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return char(std::toupper(c)); });
  return r;
}

// --- format_real candidates ------------------------------------------------------------------

// Fixed notation with `d` decimals, trailing zeros dropped but one decimal kept ("250.0").
std::string fixed_spelling(double v, int d, std::size_t width) {
  std::string s = fmt::format("{:.{}f}", v, d);
  if (d == 0) {
    for (const char* tail : {".0", "."})
      if (s.size() + std::char_traits<char>::length(tail) <= width) return s + tail;
    return s;
  }
  while (s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  // Dropping the leading zero ("0.123456789" -> ".123456789") buys a digit; only when needed.
  if (s.size() > width) {
    if (s.rfind("0.", 0) == 0)
      s.erase(0, 1);
    else if (s.rfind("-0.", 0) == 0)
      s.erase(1, 1);
  }
  return s;
}

// Scientific with `p` mantissa decimals, exponent without '+' or leading zeros ("6.834e-4").
std::string sci_spelling(double v, int p) {
  const std::string s = fmt::format("{:.{}e}", v, p);
  const std::size_t e = s.find('e');
  std::string mant = s.substr(0, e);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const int exp = std::stoi(s.substr(e + 1));
  return mant + "e" + std::to_string(exp);
}

// ---------------------------------------------------------------------------------------------
// Fixed-format LS-DYNA writing.

struct FieldSpec {
  const char* name;
  bool integer;
};
using CardSpec = std::span<const FieldSpec>;

// Layouts (names as in the cfg COMMENT lines; integer = %d there or an ID in the manual).
constexpr FieldSpec mat027_card1[] = {{"MID", true}, {"RHO", false}, {"PR", false},
                                      {"A", false},  {"B", false},   {"REF", false}};
constexpr FieldSpec mat027_card2[] = {{"SGL", false}, {"SW", false}, {"ST", false}, {"LCID", true}};
constexpr FieldSpec mat077h_card1[] = {{"MID", true},   {"RO", false}, {"PR", false},
                                       {"N", true},     {"NV", true},  {"G", false},
                                       {"SIGF", false}, {"REF", false}};
constexpr FieldSpec mat077h_card2[] = {{"C10", false},   {"C01", false}, {"C11", false},
                                       {"C20", false},   {"C02", false}, {"C30", false},
                                       {"THERML", false}};
constexpr FieldSpec mat071_card1[] = {{"MID", true},    {"RHO", false}, {"E", false},
                                      {"LCID", true},   {"F0", false},  {"TMAXF0", false},
                                      {"TRAMP", false}, {"IREAD", true}};
constexpr FieldSpec secbeam_card1[] = {{"SECID", true},    {"ELFORM", true}, {"SHRF", false},
                                       {"QR/IRID", false}, {"CST", false},   {"SCOOR", false},
                                       {"NSM", false}};
// SectBeam.cfg writes RRCON/SRCON/TRCON with %10d, the manual calls them reals (0.0/1.0): we
// write integers, which a real field also accepts, and read either.
constexpr FieldSpec secbeam_card2[] = {{"VOL", false},   {"INER", false},   {"CID", true},
                                       {"CA", false},    {"OFFSET", false}, {"RRCON", false},
                                       {"SRCON", false}, {"TRCON", false}};
constexpr FieldSpec mat024_card1[] = {{"MID", true},   {"RHO", false},  {"E", false},
                                      {"PR", false},   {"SIGY", false}, {"ETAN", false},
                                      {"FAIL", false}, {"TDEL", false}};
constexpr FieldSpec mat024_card2[] = {
    {"C", false}, {"P", false}, {"LCSS", true}, {"LCSR", true}, {"VP", false}};
constexpr FieldSpec mat024_card3[] = {{"EPS1", false}, {"EPS2", false}, {"EPS3", false},
                                      {"EPS4", false}, {"EPS5", false}, {"EPS6", false},
                                      {"EPS7", false}, {"EPS8", false}};
constexpr FieldSpec mat024_card4[] = {{"ES1", false}, {"ES2", false}, {"ES3", false},
                                      {"ES4", false}, {"ES5", false}, {"ES6", false},
                                      {"ES7", false}, {"ES8", false}};
constexpr FieldSpec curve_card1[] = {{"LCID", true},   {"SIDR", true},  {"SFA", false},
                                     {"SFO", false},   {"OFFA", false}, {"OFFO", false},
                                     {"DATTYP", true}, {"LCINT", true}};
constexpr FieldSpec curve_point[] = {{"A1", false}, {"O1", false}};

// "$      MID       RHO ..." : names right-justified in their fields, '$' in column 1.
std::string comment_line(const CardSpec& spec, int width) {
  std::string s;
  for (const auto& f : spec) s += fmt::format("{:>{}}", f.name, width);
  s[0] = '$';
  return s;
}

std::string rtrim(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// A field value to write: a real, an integer, or blank (LS-DYNA default).
struct Out {
  enum Kind { real, integer, blank } kind;
  double r = 0;
  long long i = 0;
};
Out R(double v) { return {Out::real, v, 0}; }
Out I(long long v) { return {Out::integer, 0, v}; }
Out Blank() { return {Out::blank, 0, 0}; }
Out R(const std::optional<double>& v) { return v ? R(*v) : Blank(); }

// One card. An integer may go into a real field (RRCON etc.: a real field reads "0"); a real
// into an integer field is a bug.
// One value right-aligned in a field of `width` columns (real, integer or blank); a real into an
// integer field is a programming error of the card layout. Shared by card_line and rad_line.
std::string field_text(const Out& v, bool integer_field, const char* name, int width,
                       const char* who) {
  if (v.kind == Out::real) {
    if (integer_field)
      throw std::logic_error(std::string(who) + ": real into integer field " + name);
    return format_real(v.r, width);
  }
  if (v.kind == Out::integer) return format_int(v.i, width);
  return std::string(std::size_t(width), ' ');
}

std::string card_line(const CardSpec& spec, const std::vector<Out>& vals, int width) {
  if (vals.size() != spec.size())
    throw std::logic_error("card_line: value count does not match the layout");
  std::string s;
  for (std::size_t k = 0; k < vals.size(); ++k)
    s += field_text(vals[k], spec[k].integer, spec[k].name, width, "card_line");
  return rtrim(s);
}

// ---------------------------------------------------------------------------------------------
// Fixed-format LS-DYNA reading.

struct RawCard {
  std::size_t line;
  std::string text;
};
struct RawKeyword {
  std::string name;
  std::size_t line;
  std::vector<RawCard> cards;
};

struct Reader {
  const std::string& path;

  [[noreturn]] void fail(std::size_t line, const std::string& field,
                         const std::string& what) const {
    throw InputError(path, line, field, InputRule::bad_card, what);
  }

  // Splits one card into `spec.size()` fields of `width` columns.
  std::vector<std::optional<double>> fields(const RawKeyword& kw, std::size_t card_no,
                                            const CardSpec& spec, int width) const {
    const RawCard& c = kw.cards.at(card_no);
    const std::string where = "*" + kw.name + " card " + std::to_string(card_no + 1);
    const std::string& t = c.text;
    if (t.find('\t') != std::string::npos)
      fail(c.line, where, "tab character: fixed-format cards need spaces");
    if (t.find(',') != std::string::npos)
      fail(c.line, where, "free-format (comma) card: calib reads fixed 10-column fields only");
    const std::size_t w = std::size_t(width);
    if (t.size() > spec.size() * w)
      fail(c.line, where,
           fmt::format("text beyond column {} (the last field, {}, ends there): \"{}\"",
                       spec.size() * w, spec.back().name, t.substr(spec.size() * w)));
    if (t.size() > kCardColumns) fail(c.line, where, "line longer than 80 columns");
    std::vector<std::optional<double>> out(spec.size());
    for (std::size_t k = 0; k < spec.size(); ++k) {
      const std::size_t a = k * w;
      if (a >= t.size()) break;
      const std::string slot = t.substr(a, w);
      const std::string_view v = trim(slot);
      if (v.empty()) continue;
      const std::string field =
          fmt::format("{} field {} '{}' (columns {}-{})", where, k + 1, spec[k].name, a + 1, a + w);
      if (slot.size() < w || slot.back() == ' ')
        fail(c.line, field,
             fmt::format("\"{}\" is not right-justified in its {}-column field (shifted card?)",
                         slot, w));
      if (v.find(' ') != std::string_view::npos)
        fail(c.line, field,
             fmt::format("embedded blank in \"{}\" (two numbers in one field: a shifted card?)",
                         slot));
      if (spec[k].integer) {
        const auto iv = to_integer(v);
        if (!iv) fail(c.line, field, fmt::format("\"{}\" is not an integer", v));
        out[k] = double(*iv);
      } else {
        const auto dv = to_double(v);
        if (!dv) fail(c.line, field, fmt::format("\"{}\" is not a finite number", v));
        out[k] = *dv;
      }
    }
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
                  std::size_t card, const CardSpec& spec) const {
    if (!f[k])
      fail(kw.cards[card].line,
           fmt::format("*{} card {} field {} '{}'", kw.name, card + 1, k + 1, spec[k].name),
           "blank, but required");
    return *f[k];
  }
};

double value_or(const std::optional<double>& v, double d) { return v ? *v : d; }
int int_or(const std::optional<double>& v, int d) { return v ? int(*v) : d; }

// ---------------------------------------------------------------------------------------------
// Validation of what the caller hands in (a programming error, not user input: invalid_argument).

void check_finite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(fmt::format("card export: {} is not finite", what));
}
void check_positive(double v, const char* what) {
  check_finite(v, what);
  if (!(v > 0))
    throw std::invalid_argument(fmt::format("card export: {} must be > 0 (got {})", what, v));
}

// The density note of every file: RO = rho0/(1+r) with r and its source, or "as given".
std::string density_note(const CardSet& s, const char* what) {
  if (!s.volume_fraction)
    return fmt::format(
        "{} as used by the model ({} g/mm^3; reduced rho0/(1+r) where the caller chose so, "
        "docs/theory.md 3.5)",
        what, s.rubber_density);
  return fmt::format(
      "{} = rho0/(1+r) = {} / (1 + {:.6f}) = {:.6g} g/mm^3 ([KM07] section 3: rubber and cords "
      "overlap, "
      "both at this density), r = V_cords/V_rubber of {}; on another mesh use rho0/(1+r) with its "
      "own r",
      what, s.tyre.rho0, *s.volume_fraction, s.rubber_density,
      s.volume_fraction_source.empty() ? std::string("the caller's mesh")
                                       : s.volume_fraction_source);
}

void validate_density(const CardSet& s) {
  check_positive(s.rubber_density, "rubber_density");
  if (s.volume_fraction) {
    check_finite(*s.volume_fraction, "volume_fraction");
    if (!(*s.volume_fraction >= 0.0))
      throw std::invalid_argument("card export: volume_fraction must be >= 0");
    const double rho = s.tyre.reduced_density(*s.volume_fraction);
    if (std::abs(s.rubber_density - rho) > 1e-12 * rho)
      throw std::invalid_argument(
          fmt::format("card export: rubber_density {} is not rho0/(1+r) = {} for the stated r = {}",
                      s.rubber_density, rho, *s.volume_fraction));
  }
}

bool is_yeoh(const CardSet& s) {
  return s.tyre.form == models::rubber_form_of<models::Yeoh<double>>();
}

void validate(const CardSet& s) {
  validate_density(s);
  if (s.cords) check_positive(s.cord_density, "cord_density");
  check_finite(s.tyre.A1, "A1");
  check_finite(s.tyre.A2, "A2");
  check_finite(s.tyre.nu, "nu");
  if (!(s.tyre.nu > -1.0 && s.tyre.nu < 0.5))
    throw std::invalid_argument("card export: rubber nu must be in (-1, 0.5)");
  if (is_yeoh(s)) {
    check_finite(s.tyre.C20, "C20");
    check_finite(s.tyre.C30, "C30");
    if (!(s.tyre.A1 > 0))
      throw std::invalid_argument("card export: Yeoh C10 must be > 0 (shear modulus 2 C10)");
  } else if (!(s.tyre.A1 + s.tyre.A2 > 0))
    throw std::invalid_argument("card export: A1 + A2 must be > 0 (shear modulus 2(A1+A2))");
  if (s.cords) {
    check_positive(s.tyre.cord_E, "cord_E");
    check_positive(s.tyre.cord_area, "cord_area");
    check_finite(s.tyre.cord_nu, "cord_nu");
    if (s.cord_element_length) check_positive(*s.cord_element_length, "cord_element_length");
  }
  if (s.plate) {
    const auto& p = *s.plate;
    check_positive(p.E, "plate E");
    check_positive(p.rho, "plate rho");
    check_finite(p.nu, "plate nu");
    const auto& h = p.hardening;
    if (h.stress.empty() || h.stress.size() != h.plastic_strain.size())
      throw std::invalid_argument(
          "card export: plate hardening table needs equal, non-empty stress and plastic-strain "
          "columns");
    if (h.plastic_strain.front() != 0.0)
      throw std::invalid_argument(
          "card export: plate hardening table must start at plastic strain 0 (initial yield)");
    for (std::size_t i = 0; i < h.stress.size(); ++i) {
      check_finite(h.stress[i], "hardening stress");
      check_finite(h.plastic_strain[i], "hardening plastic strain");
      if (i > 0 && !(h.plastic_strain[i] > h.plastic_strain[i - 1]))
        throw std::invalid_argument("card export: plate plastic strains must increase strictly");
    }
  }
}

// Splits a note into comment lines of at most `max` characters at blanks (cards read 80 columns).
std::vector<std::string> wrap(std::string s, std::size_t max) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  std::vector<std::string> out;
  std::string_view rest = trim(s);
  while (rest.size() > max) {
    std::size_t k = rest.rfind(' ', max);
    if (k == std::string_view::npos || k == 0) k = max;
    out.emplace_back(trim(rest.substr(0, k)));
    rest = trim(rest.substr(k));
  }
  if (!rest.empty()) out.emplace_back(rest);
  return out;
}

// The text of a deck being written: lines no longer than the format allows (`limit`, checked
// as they are added; 0 = unchecked), and comments under the format's prefix ("$ ", "** ",
// "# ") wrapped to `comment_columns`. The three writers below share it.
class DeckText {
 public:
  // too_long: the std::invalid_argument message for a line over the limit.
  DeckText(std::string too_long, std::size_t limit, std::string prefix, std::size_t comment_columns)
      : too_long_(std::move(too_long)),
        limit_(limit),
        prefix_(std::move(prefix)),
        comment_columns_(comment_columns) {}
  void line(const std::string& s) {
    if (limit_ > 0 && s.size() > limit_) throw std::invalid_argument(too_long_);
    text_ += s + "\n";
  }
  void comment(const std::string& note) {
    for (const auto& w : wrap(note, comment_columns_ - prefix_.size())) line(prefix_ + w);
  }
  // "<prefix>units: ..." then the notes.
  void header(const std::string& units, const std::vector<std::string>& notes) {
    line(prefix_ + "units: " + (units.empty() ? std::string(units::kSystemName) : units));
    for (const auto& n : notes) comment(n);
  }
  std::string& text() { return text_; }

 private:
  std::string too_long_;
  std::size_t limit_;
  std::string prefix_;
  std::size_t comment_columns_;
  std::string text_;
};

// Shortest exact spelling for Abaqus free-format data lines (no width limit that matters).
std::string abaqus_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".";
  return s;
}

}  // namespace

// =============================================================================================

std::string format_real(double v, int width) {
  if (!std::isfinite(v)) throw std::invalid_argument("format_real: value is not finite");
  if (width < 1) throw std::invalid_argument("format_real: width must be positive");
  const std::size_t w = std::size_t(width);
  if (v == 0.0) v = 0.0;  // -0.0 -> 0.0: a sign on zero means nothing on a card
  if (v == 0.0) {
    for (const char* z : {"0.0", "0.", "0"})
      if (std::char_traits<char>::length(z) <= w)
        return std::string(w - std::char_traits<char>::length(z), ' ') + z;
  }
  std::vector<std::string> cand;
  {
    // Fixed only when the integer part fits at all (|v| < 10^width).
    if (std::fabs(v) < std::pow(10.0, width))
      for (int d = 0; d <= width; ++d) cand.push_back(fixed_spelling(v, d, w));
    for (int p = 0; p <= 16; ++p) {
      cand.push_back(sci_spelling(v, p));
      // Rounding up can overflow (DBL_MAX -> "1.7977e308"): offer the value one unit lower.
      std::string& c = cand.back();
      const std::size_t e = c.find('e');
      if (!to_double(c) && e > 0 && c[e - 1] >= '1' && c[e - 1] <= '9') {
        std::string lower_c = c;
        --lower_c[e - 1];
        cand.push_back(lower_c);
      }
    }
  }
  // Prefer fixed notation for magnitudes an engineer reads that way; tiny/huge in scientific.
  const double a = std::fabs(v);
  const bool prefer_fixed = a >= 1e-3 && a < 1e9;
  const std::string* best = nullptr;
  double best_err = std::numeric_limits<double>::infinity();
  int best_rank = 0;
  for (const auto& c : cand) {
    if (c.size() > w) continue;
    const auto back = to_double(c);
    // A spelling must keep at least the sign and one digit: a nonzero value written as "0"
    // would be silently wrong (that is the "impossible" case, reported below).
    if (!back || *back == 0.0 || std::signbit(*back) != std::signbit(v)) continue;
    const double err = std::fabs(*back - v);
    const bool is_sci = c.find('e') != std::string::npos;
    const int rank = (is_sci == !prefer_fixed) ? 0 : 1;
    if (!best || err < best_err ||
        (err == best_err && (rank < best_rank || (rank == best_rank && c.size() < best->size())))) {
      best = &c;
      best_err = err;
      best_rank = rank;
    }
  }
  if (!best)
    throw std::invalid_argument(
        fmt::format("format_real: {} cannot be written in {} characters", v, width));
  std::string out = std::string(w - best->size(), ' ') + *best;
  if (out.size() != w) throw std::logic_error("format_real: width check failed");
  return out;
}

std::string format_int(long long v, int width) {
  const std::string s = std::to_string(v);
  if (width < 1 || s.size() > std::size_t(width))
    throw std::invalid_argument(
        fmt::format("format_int: {} does not fit in {} characters", v, width));
  return std::string(std::size_t(width) - s.size(), ' ') + s;
}

// ---------------------------------------------------------------------------------------------

// --- The Yeoh law (models/yeoh.hpp) on LS-DYNA and OpenRadioss cards. -----------------------
namespace {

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

template <class Line> void write_mat077h(const Line& line, const Mat077H& m) {
  line("*MAT_HYPERELASTIC_RUBBER");
  line(comment_line(mat077h_card1, kWidth));
  line(card_line(mat077h_card1,
                 {I(m.mid), R(m.ro), R(m.pr), I(m.n), I(m.nv), R(m.g), R(m.sigf), R(m.ref)},
                 kWidth));
  line(comment_line(mat077h_card2, kWidth));
  line(card_line(mat077h_card2,
                 {R(m.c10), R(m.c01), R(m.c11), R(m.c20), R(m.c02), R(m.c30), R(m.therml)},
                 kWidth));
}

Mat077H read_mat077h(Reader& rd, const RawKeyword& kw) {
  rd.expect_cards(kw, 2, 2);
  const auto f1 = rd.fields(kw, 0, mat077h_card1, kWidth);
  const auto f2 = rd.fields(kw, 1, mat077h_card2, kWidth);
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
  return m;
}

std::string yeoh_lsdyna_note(const CardSet& s) {
  return fmt::format(
      "rubber MID {}: Yeoh C10 = {}, C20 = {}, C30 = {} MPa as MAT_077_H with N = 0 "
      "(C01 = C11 = C02 = 0), K from PR and G0 = 2 C10 (docs/theory.md 1.5; Yeoh 1993)",
      s.ids.rubber_mid, s.tyre.A1, s.tyre.C20, s.tyre.C30);
}

// OpenRadioss block format has no card whose law is exactly calib's Yeoh: LAW42 is Ogden (a
// sum of stretch powers, not a polynomial in I1bar) and LAW69 fits its own constants to a curve.
[[noreturn]] void refuse_radioss_yeoh() {
  throw std::invalid_argument(
      "card export: OpenRadioss block format has no law card that takes the Yeoh constants "
      "exactly (/MAT/LAW42 is Ogden, /MAT/LAW69 fits to a curve); write --format lsdyna "
      "instead: OpenRadioss reads the keyword deck's *MAT_HYPERELASTIC_RUBBER (starter -i "
      "model.k)");
}

}  // namespace

LsDynaDeck lsdyna_deck(const CardSet& s) {
  validate(s);
  LsDynaDeck d;
  d.units = units::kSystemName;
  // MAT_027: A = A1 = C10, B = A2 = C01, PR = small-strain Poisson ratio (docs/theory.md 1.2).
  // REF = 0 (no *INITIAL_FOAM_REFERENCE_GEOMETRY); card 2 all zero: A, B given, no curve fit.
  if (is_yeoh(s))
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
  if (s.plate) {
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
  return d;
}

std::string write_lsdyna_keyword(const LsDynaDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("", 0, "$ ", kCardColumns);
  const auto line = [&](const std::string& s) { deck.line(s); };
  line("*KEYWORD");
  deck.header(d.units, notes);
  if (d.rubber) {
    const auto& m = *d.rubber;
    line("*MAT_MOONEY-RIVLIN_RUBBER");
    line(comment_line(mat027_card1, kWidth));
    line(card_line(mat027_card1, {I(m.mid), R(m.ro), R(m.pr), R(m.a), R(m.b), R(m.ref)}, kWidth));
    line(comment_line(mat027_card2, kWidth));
    line(card_line(mat027_card2, {R(m.sgl), R(m.sw), R(m.st), I(m.lcid)}, kWidth));
  }
  if (d.rubber_yeoh) write_mat077h(line, *d.rubber_yeoh);
  if (d.cord) {
    const auto& m = *d.cord;
    if (m.iread != 0)
      throw std::invalid_argument(
          "write_lsdyna_keyword: IREAD > 0 (MAT_071 card 2) is not written by calib");
    line("*MAT_CABLE_DISCRETE_BEAM");
    line(comment_line(mat071_card1, kWidth));
    line(card_line(
        mat071_card1,
        {I(m.mid), R(m.ro), R(m.e), I(m.lcid), R(m.f0), R(m.tmaxf0), R(m.tramp), I(m.iread)},
        kWidth));
  }
  if (d.cord_section) {
    const auto& sb = *d.cord_section;
    if (sb.elform != 6)
      throw std::invalid_argument("write_lsdyna_keyword: only ELFORM 6 sections are written");
    line("*SECTION_BEAM");
    line(comment_line(secbeam_card1, kWidth));
    line(card_line(
        secbeam_card1,
        {I(sb.secid), I(sb.elform), R(sb.shrf), R(sb.qr), R(sb.cst), R(sb.scoor), R(sb.nsm)},
        kWidth));
    line(comment_line(secbeam_card2, kWidth));
    line(card_line(secbeam_card2,
                   {R(sb.vol), R(sb.iner), I(sb.cid), R(sb.ca), R(sb.offset), I(sb.rrcon),
                    I(sb.srcon), I(sb.trcon)},
                   kWidth));
  }
  if (d.plate) {
    const auto& m = *d.plate;
    if (m.eps.size() != m.es.size() || m.eps.size() > 8)
      throw std::invalid_argument(
          "write_lsdyna_keyword: MAT_024 takes at most 8 EPS/ES pairs of equal count");
    line("*MAT_PIECEWISE_LINEAR_PLASTICITY");
    line(comment_line(mat024_card1, kWidth));
    line(card_line(mat024_card1,
                   {I(m.mid), R(m.ro), R(m.e), R(m.pr), R(m.sigy), R(m.etan), R(m.fail), R(m.tdel)},
                   kWidth));
    line(comment_line(mat024_card2, kWidth));
    line(card_line(mat024_card2, {R(m.c), R(m.p), I(m.lcss), I(m.lcsr), R(m.vp)}, kWidth));
    std::vector<Out> e(8, Blank()), s(8, Blank());
    for (std::size_t i = 0; i < m.eps.size(); ++i) e[i] = R(m.eps[i]), s[i] = R(m.es[i]);
    // With LCSS > 0 cards 3-4 are still read, blank (LS-DYNA: EPS/ES ignored when LCSS given).
    line(comment_line(mat024_card3, kWidth));
    line(card_line(mat024_card3, e, kWidth));
    line(comment_line(mat024_card4, kWidth));
    line(card_line(mat024_card4, s, kWidth));
  }
  for (const auto& c : d.curves) {
    line("*DEFINE_CURVE");
    line(comment_line(curve_card1, kWidth));
    line(card_line(
        curve_card1,
        {I(c.lcid), I(c.sidr), R(c.sfa), R(c.sfo), R(c.offa), R(c.offo), I(c.dattyp), Blank()},
        kWidth));
    line(comment_line(curve_point, kCurveWidth));
    for (const auto& [x, y] : c.points) line(card_line(curve_point, {R(x), R(y)}, kCurveWidth));
  }
  line("*END");
  return std::move(deck.text());
}

std::string lsdyna_keyword(const CardSet& s) {
  const LsDynaDeck d = lsdyna_deck(s);
  std::vector<std::string> notes;
  notes.push_back("length mm, time ms, mass g; force N, stress MPa, density g/mm^3, energy mJ");
  notes.push_back("calib material cards: " + s.title);
  if (is_yeoh(s))
    notes.push_back(yeoh_lsdyna_note(s));
  else
    notes.push_back(
        fmt::format("rubber MID {}: Mooney-Rivlin A = A1 = C10, B = A2 = C01 [KM07 Table 1]",
                    s.ids.rubber_mid));
  if (s.tyre.form == models::RubberForm::split)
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
  if (s.cords) {
    const bool same_mesh = s.volume_fraction && s.cord_length_source == s.volume_fraction_source;
    if (s.cord_element_length)
      notes.push_back(fmt::format(
          "VOL = CA * L0 = {:.6g} mm^3 with L0 = {:.6g} mm, the mean cable length of {}: mass "
          "RO*VOL "
          "per cable, so RO*(V_rubber + n*VOL) = rho0*V_rubber on that mesh (docs/theory.md 3.2); "
          "on another mesh set VOL = CA * L0 of its cables",
          s.tyre.cord_area * *s.cord_element_length, *s.cord_element_length,
          same_mesh                      ? std::string("the same mesh")
          : s.cord_length_source.empty() ? std::string("the caller's mesh")
                                         : s.cord_length_source));
    else
      notes.push_back(
          "VOL = 0: cable element length unknown, cord mass NOT included; set VOL = CA * L0 "
          "(docs/theory.md 3.2)");
  }
  if (s.plate)
    notes.push_back(
        fmt::format("plate MID {}: J2, isotropic hardening; LS-DYNA extrapolates the last segment",
                    s.ids.plate_mid));
  return write_lsdyna_keyword(d, notes);
}

LsDynaDeck parse_lsdyna_keyword(std::string_view text, const std::string& path) {
  Reader rd{path};
  LsDynaDeck d;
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
      static constexpr std::string_view known[] = {"MAT_MOONEY-RIVLIN_RUBBER",
                                                   "MAT_CABLE_DISCRETE_BEAM",
                                                   "SECTION_BEAM",
                                                   "MAT_PIECEWISE_LINEAR_PLASTICITY",
                                                   "DEFINE_CURVE",
                                                   "MAT_HYPERELASTIC_RUBBER"};
      if (std::find(std::begin(known), std::end(known), name) == std::end(known))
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

  for (const auto& kw : kws) {
    if (kw.name == "MAT_MOONEY-RIVLIN_RUBBER") {
      if (d.rubber)
        rd.fail(kw.line, "*" + kw.name, "second *MAT_MOONEY-RIVLIN_RUBBER: calib writes one");
      rd.expect_cards(kw, 2, 2);
      const auto f1 = rd.fields(kw, 0, mat027_card1, kWidth);
      const auto f2 = rd.fields(kw, 1, mat027_card2, kWidth);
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
      d.rubber = m;
    } else if (kw.name == "MAT_HYPERELASTIC_RUBBER") {
      if (d.rubber_yeoh)
        rd.fail(kw.line, "*" + kw.name, "second *MAT_HYPERELASTIC_RUBBER: calib writes one");
      d.rubber_yeoh = read_mat077h(rd, kw);
    } else if (kw.name == "MAT_CABLE_DISCRETE_BEAM") {
      if (d.cord)
        rd.fail(kw.line, "*" + kw.name, "second *MAT_CABLE_DISCRETE_BEAM: calib writes one");
      rd.expect_cards(kw, 1, 1);
      const auto f = rd.fields(kw, 0, mat071_card1, kWidth);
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
      d.cord = m;
    } else if (kw.name == "SECTION_BEAM") {
      if (d.cord_section) rd.fail(kw.line, "*" + kw.name, "second *SECTION_BEAM: calib writes one");
      rd.expect_cards(kw, 2, 2);
      const auto f1 = rd.fields(kw, 0, secbeam_card1, kWidth);
      SectionBeam sb;
      sb.secid = int(rd.required(f1, 0, kw, 0, secbeam_card1));
      sb.elform = int_or(f1[1], 1);
      if (sb.elform != 6)
        rd.fail(kw.cards[0].line, "*SECTION_BEAM card 1 field 2 'ELFORM'",
                "only ELFORM 6 (discrete beam/cable) is read by calib");
      const auto f2 = rd.fields(kw, 1, secbeam_card2, kWidth);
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
      d.cord_section = sb;
    } else if (kw.name == "MAT_PIECEWISE_LINEAR_PLASTICITY") {
      if (d.plate)
        rd.fail(kw.line, "*" + kw.name,
                "second *MAT_PIECEWISE_LINEAR_PLASTICITY: calib writes one");
      rd.expect_cards(kw, 4, 4);
      const auto f1 = rd.fields(kw, 0, mat024_card1, kWidth);
      const auto f2 = rd.fields(kw, 1, mat024_card2, kWidth);
      const auto f3 = rd.fields(kw, 2, mat024_card3, kWidth);
      const auto f4 = rd.fields(kw, 3, mat024_card4, kWidth);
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
      // EPS/ES: a contiguous run from field 1, the same length on both cards.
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
      d.plate = m;
    } else if (kw.name == "DEFINE_CURVE") {
      if (kw.cards.size() < 3)
        rd.fail(kw.line, "*DEFINE_CURVE",
                fmt::format("needs a header card and at least 2 points, found {} card(s)",
                            kw.cards.size()));
      const auto h = rd.fields(kw, 0, curve_card1, kWidth);
      DefineCurve c;
      c.lcid = int(rd.required(h, 0, kw, 0, curve_card1));
      c.sidr = int_or(h[1], 0);
      c.sfa = value_or(h[2], 1.0);
      c.sfo = value_or(h[3], 1.0);
      c.offa = value_or(h[4], 0.0);
      c.offo = value_or(h[5], 0.0);
      c.dattyp = int_or(h[6], 0);
      for (std::size_t k = 1; k < kw.cards.size(); ++k) {
        const auto p = rd.fields(kw, k, curve_point, kCurveWidth);
        c.points.emplace_back(value_or(p[0], 0.0), value_or(p[1], 0.0));
      }
      d.curves.push_back(std::move(c));
    }
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Abaqus / CalculiX.

// --- The Yeoh law (models/yeoh.hpp) on Abaqus / CalculiX cards. ------------------------------
namespace {

// *HYPERELASTIC, YEOH: C10, C20, C30, D1, D2, D3 on one line (Abaqus Keywords Reference
// *HYPERELASTIC; CalculiX reads the same), D1 from nu as models::Yeoh::from_nu, D2 = D3 = 0.
void yeoh_abaqus(const CardSet& s, AbaqusMaterial& m) {
  const auto y = models::Yeoh<double>::from_nu(s.tyre.A1, s.tyre.C20, s.tyre.C30, s.tyre.nu);
  m.yeoh = std::array<double, 4>{y.C10, y.C20, y.C30, y.D1};
  m.notes.push_back(
      fmt::format("{}: Yeoh C10 = A1, C20, C30, D1 = 3(1-2nu)/(mu0(1+nu)), mu0 = 2 C10, nu = {} "
                  "(docs/theory.md 1.5; Yeoh 1993)",
                  m.name, s.tyre.nu));
}

template <class Line> void write_abaqus_yeoh(const Line& line, const std::array<double, 4>& c) {
  line("*HYPERELASTIC, YEOH");
  line(abaqus_number(c[0]) + ", " + abaqus_number(c[1]) + ", " + abaqus_number(c[2]) + ", " +
       abaqus_number(c[3]) + ", 0, 0");
}

}  // namespace

AbaqusDeck abaqus_deck(const CardSet& s) {
  validate(s);
  AbaqusDeck d;
  d.units = units::kSystemName;
  {
    AbaqusMaterial m;
    m.name = s.ids.rubber_name;
    m.density = s.rubber_density;
    if (is_yeoh(s)) {
      yeoh_abaqus(s, m);
    } else {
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
    }
    d.materials.push_back(std::move(m));
  }
  if (s.cords) {
    AbaqusMaterial m;
    m.name = s.ids.cord_name;
    m.density = s.cord_density;
    m.elastic = std::pair{s.tyre.cord_E, s.tyre.cord_nu};
    m.notes.push_back(fmt::format(
        "{}: T3D2 trusses, *SOLID SECTION area {} mm^2 (nu = {} has no role in MAT_071)", m.name,
        s.tyre.cord_area, s.tyre.cord_nu));
    m.notes.push_back(
        "CalculiX has no *NO COMPRESSION: this linear elastic truss also carries compression, "
        "unlike "
        "LS-DYNA MAT_071 (docs/theory.md 8.1). Abaqus/Standard: add *NO COMPRESSION after "
        "*ELASTIC.");
    d.materials.push_back(std::move(m));
  }
  if (s.plate) {
    AbaqusMaterial m;
    m.name = s.ids.plate_name;
    m.density = s.plate->rho;
    m.elastic = std::pair{s.plate->E, s.plate->nu};
    for (std::size_t i = 0; i < s.plate->hardening.stress.size(); ++i)
      m.plastic.emplace_back(s.plate->hardening.stress[i], s.plate->hardening.plastic_strain[i]);
    m.notes.push_back(fmt::format(
        "{}: Abaqus holds the last yield stress constant beyond plastic strain {}; LS-DYNA "
        "extrapolates the last segment (docs/theory.md 8.1): add a far point if parity is wanted",
        m.name, abaqus_number(s.plate->hardening.plastic_strain.back())));
    d.materials.push_back(std::move(m));
  }
  return d;
}

std::string write_abaqus_inp(const AbaqusDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("write_abaqus_inp: line longer than 256 characters", kAbaqusColumns, "** ",
                kCardColumns);
  const auto line = [&](const std::string& s) { deck.line(s); };
  deck.header(d.units, notes);
  for (const auto& m : d.materials) {
    if (m.name.empty() || m.name.find_first_of(", \t=\n") != std::string::npos)
      throw std::invalid_argument(
          "write_abaqus_inp: material name must be non-empty, without blanks, commas or '='");
    line("**");
    for (const auto& n : m.notes) deck.comment(n);
    line("*MATERIAL, NAME=" + m.name);
    if (m.density) {
      line("*DENSITY");
      line(abaqus_number(*m.density) + ",");
    }
    if (m.mooney_rivlin) {
      line("*HYPERELASTIC, MOONEY-RIVLIN");
      const auto& c = *m.mooney_rivlin;
      line(abaqus_number(c[0]) + ", " + abaqus_number(c[1]) + ", " + abaqus_number(c[2]));
    }
    if (m.yeoh) write_abaqus_yeoh(line, *m.yeoh);
    if (m.elastic) {
      line("*ELASTIC");
      line(abaqus_number(m.elastic->first) + ", " + abaqus_number(m.elastic->second));
    }
    if (!m.plastic.empty()) {
      line("*PLASTIC");
      for (const auto& [sy, ep] : m.plastic) line(abaqus_number(sy) + ", " + abaqus_number(ep));
    }
  }
  return std::move(deck.text());
}

std::string abaqus_inp(const CardSet& s) {
  return write_abaqus_inp(
      abaqus_deck(s), {"length mm, time ms, mass g; force N, stress MPa, density g/mm^3, energy mJ",
                       "calib material cards: " + s.title, density_note(s, "*DENSITY")});
}

AbaqusDeck parse_abaqus_inp(std::string_view text, const std::string& path) {
  Reader rd{path};
  AbaqusDeck d;
  enum class Block { none, density, hyper, yeoh, elastic, plastic };
  Block block = Block::none;
  std::size_t block_line = 0, block_rows = 0;
  std::size_t line_no = 0, pos = 0;

  const auto close_block = [&]() {
    if (block != Block::none && block_rows == 0)
      rd.fail(block_line, "", "keyword without a data line");
    block = Block::none;
    block_rows = 0;
  };

  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string l(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (l.size() > kAbaqusColumns) rd.fail(line_no, "", "line longer than 256 characters");
    if (l.rfind("**", 0) == 0) {
      if (l.rfind("** units:", 0) == 0) {
        std::string_view u = trim(std::string_view(l).substr(9));
        d.units = std::string(u.substr(0, u.find(' ')));
      }
      continue;
    }
    if (trim(l).empty()) continue;  // calib writes none; tolerated anywhere
    if (l.front() == '*') {
      close_block();
      // "*KEYWORD, PARAM=VALUE, FLAG"
      std::vector<std::string> parts;
      std::size_t a = 1;
      for (;;) {
        const std::size_t k = l.find(',', a);
        parts.emplace_back(upper(trim(
            std::string_view(l).substr(a, k == std::string::npos ? std::string::npos : k - a))));
        if (k == std::string::npos) break;
        a = k + 1;
      }
      const std::string& kw = parts[0];
      const auto param = [&](const std::string& key) -> std::optional<std::string> {
        for (std::size_t i = 1; i < parts.size(); ++i)
          if (parts[i].rfind(key + "=", 0) == 0)
            return std::string(trim(std::string_view(parts[i]).substr(key.size() + 1)));
        return std::nullopt;
      };
      const auto only_params = [&](std::initializer_list<const char*> allowed) {
        for (std::size_t i = 1; i < parts.size(); ++i) {
          bool ok = false;
          for (const char* p : allowed)
            ok = ok || parts[i] == p || parts[i].rfind(std::string(p) + "=", 0) == 0;
          if (!ok)
            rd.fail(line_no, "*" + kw, "parameter \"" + parts[i] + "\" is not read by calib");
        }
      };
      if (kw == "MATERIAL") {
        only_params({"NAME"});
        const auto name = param("NAME");
        if (!name || name->empty()) rd.fail(line_no, "*MATERIAL", "NAME= is required");
        // Abaqus names are case-insensitive; keep the writer's spelling from the raw line.
        const std::size_t k = upper(l).find("NAME=");
        AbaqusMaterial m;
        m.name = std::string(trim(std::string_view(l).substr(k + 5)));
        m.name = m.name.substr(0, m.name.find(','));
        d.materials.push_back(std::move(m));
        continue;
      }
      if (d.materials.empty())
        rd.fail(line_no, "*" + kw, "material option outside a *MATERIAL block");
      block_line = line_no;
      if (kw == "DENSITY") {
        only_params({});
        if (d.materials.back().density)
          rd.fail(line_no, "*DENSITY", "given twice in material " + d.materials.back().name);
        block = Block::density;
      } else if (kw == "HYPERELASTIC") {
        const bool mr = parts.size() == 2 && parts[1] == "MOONEY-RIVLIN";
        const bool poly = parts.size() == 3 && parts[1] == "POLYNOMIAL" && parts[2] == "N=1";
        const bool yeoh = parts.size() == 2 && parts[1] == "YEOH";
        if (!mr && !poly && !yeoh)
          rd.fail(line_no, "*HYPERELASTIC",
                  "only MOONEY-RIVLIN (or POLYNOMIAL, N=1) or YEOH is read by calib");
        block = yeoh ? Block::yeoh : Block::hyper;
      } else if (kw == "ELASTIC") {
        only_params({"TYPE"});
        if (auto t = param("TYPE"); t && *t != "ISOTROPIC")
          rd.fail(line_no, "*ELASTIC", "only TYPE=ISOTROPIC is read by calib");
        block = Block::elastic;
      } else if (kw == "PLASTIC") {
        only_params({"HARDENING"});
        if (auto h = param("HARDENING"); h && *h != "ISOTROPIC")
          rd.fail(line_no, "*PLASTIC", "only HARDENING=ISOTROPIC is read by calib");
        block = Block::plastic;
      } else {
        rd.fail(line_no, "*" + kw,
                "keyword not read by calib (known: *MATERIAL, *DENSITY, *HYPERELASTIC, *ELASTIC, "
                "*PLASTIC)");
      }
      continue;
    }
    // Data line: comma-separated numbers; one trailing comma allowed ("6.834e-4,").
    if (block == Block::none) rd.fail(line_no, "", "data line outside a material option");
    std::vector<double> v;
    {
      std::string_view rest = l;
      std::size_t field = 0;
      for (;;) {
        const std::size_t k = rest.find(',');
        const std::string_view cell = trim(rest.substr(0, k));
        ++field;
        const bool last = k == std::string_view::npos;
        if (cell.empty()) {
          if (last && field > 1) break;  // trailing comma
          rd.fail(line_no, fmt::format("field {}", field),
                  "empty field (Abaqus would read 0; calib writes every value)");
        }
        const auto x = to_double(cell);
        if (!x)
          rd.fail(line_no, fmt::format("field {}", field),
                  fmt::format("\"{}\" is not a finite number", cell));
        v.push_back(*x);
        if (last) break;
        rest.remove_prefix(k + 1);
      }
    }
    AbaqusMaterial& m = d.materials.back();
    const auto need = [&](std::size_t n, const char* what) {
      if (v.size() != n)
        rd.fail(line_no, "", fmt::format("{}: expected {} value(s), found {}", what, n, v.size()));
    };
    const auto once = [&](const char* what) {
      if (block_rows > 0)
        rd.fail(line_no, "",
                fmt::format("{}: one data line expected (temperature tables are not read)", what));
    };
    switch (block) {
      case Block::density:
        once("*DENSITY");
        need(1, "*DENSITY");
        m.density = v[0];
        break;
      case Block::hyper:
        once("*HYPERELASTIC");
        need(3, "*HYPERELASTIC, MOONEY-RIVLIN (C10, C01, D1)");
        m.mooney_rivlin = std::array<double, 3>{v[0], v[1], v[2]};
        break;
      case Block::yeoh:
        once("*HYPERELASTIC");
        need(6, "*HYPERELASTIC, YEOH (C10, C20, C30, D1, D2, D3)");
        if (v[4] != 0.0 || v[5] != 0.0)
          rd.fail(line_no, "", "*HYPERELASTIC, YEOH: calib reads D2 = D3 = 0 only");
        m.yeoh = std::array<double, 4>{v[0], v[1], v[2], v[3]};
        break;
      case Block::elastic:
        once("*ELASTIC");
        need(2, "*ELASTIC (E, nu)");
        m.elastic = std::pair{v[0], v[1]};
        break;
      case Block::plastic:
        need(2, "*PLASTIC (yield stress, plastic strain)");
        if (block_rows == 0 && v[1] != 0.0)
          rd.fail(line_no, "field 2", "the first *PLASTIC point must be at plastic strain 0");
        if (block_rows > 0 && !(v[1] > m.plastic.back().second))
          rd.fail(line_no, "field 2", "plastic strain must increase");
        m.plastic.emplace_back(v[0], v[1]);
        break;
      case Block::none: break;
    }
    ++block_rows;
  }
  close_block();
  if (d.materials.empty()) rd.fail(0, "", "no *MATERIAL");
  return d;
}

// ---------------------------------------------------------------------------------------------
// OpenRadioss block format (cards.hpp cites the manual sections and the starter's cfg).

namespace {

constexpr std::size_t kRadiossColumns = 100;  // Radioss block-format data lines

struct RadField {
  const char* name;
  bool integer;
  int width;
};
using RadCard = std::span<const RadField>;

constexpr RadField rad_rho[] = {{"RHO_I", false, 20}};
// Columns 41-50 are read by the 2025 starter but not used (matl42_Ogden.cfg: "Jstrain").
constexpr RadField rad_nu[] = {{"Nu", false, 20},         {"sigma_cut", false, 20},
                               {"unused", true, 10},      {"fct_IDblk", true, 10},
                               {"Fscale_blk", false, 20}, {"M", true, 10},
                               {"Iform", true, 10}};
constexpr RadField rad_mu[] = {{"mu_1", false, 20},
                               {"mu_2", false, 20},
                               {"mu_3", false, 20},
                               {"mu_4", false, 20},
                               {"mu_5", false, 20}};
constexpr RadField rad_alpha[] = {{"alpha_1", false, 20},
                                  {"alpha_2", false, 20},
                                  {"alpha_3", false, 20},
                                  {"alpha_4", false, 20},
                                  {"alpha_5", false, 20}};

std::string rad_comment(const RadCard& spec) {
  std::string s;
  for (const auto& f : spec) s += fmt::format("{:>{}}", f.name, f.width);
  s[0] = '#';
  return s;
}

std::string rad_line(const RadCard& spec, const std::vector<Out>& vals) {
  if (vals.size() != spec.size())
    throw std::logic_error("rad_line: value count does not match the layout");
  std::string s;
  for (std::size_t k = 0; k < vals.size(); ++k)
    s += field_text(vals[k], spec[k].integer, spec[k].name, spec[k].width, "rad_line");
  return rtrim(s);
}

// Fields of one Radioss card; blank = nullopt. Same strictness as the LS-DYNA reader.
std::vector<std::optional<double>> rad_fields(const std::string& path, std::size_t line,
                                              const std::string& where, const std::string& t,
                                              const RadCard& spec) {
  const auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(path, line, field, InputRule::bad_card, what);
  };
  if (t.find('\t') != std::string::npos)
    fail(where, "tab character: block-format cards need spaces");
  std::size_t total = 0;
  for (const auto& f : spec) total += std::size_t(f.width);
  if (t.size() > total)
    fail(where, fmt::format("text beyond column {} (the last field, {}, ends there): \"{}\"", total,
                            spec.back().name, t.substr(total)));
  std::vector<std::optional<double>> out(spec.size());
  std::size_t a = 0;
  for (std::size_t k = 0; k < spec.size(); a += std::size_t(spec[k].width), ++k) {
    const std::size_t w = std::size_t(spec[k].width);
    if (a >= t.size()) break;
    const std::string slot = t.substr(a, w);
    const std::string_view v = trim(slot);
    if (v.empty()) continue;
    const std::string field =
        fmt::format("{} field {} '{}' (columns {}-{})", where, k + 1, spec[k].name, a + 1, a + w);
    if (slot.size() < w || slot.back() == ' ')
      fail(field,
           fmt::format("\"{}\" is not right-justified in its {}-column field (shifted card?)", slot,
                       w));
    if (v.find(' ') != std::string_view::npos)
      fail(field,
           fmt::format("embedded blank in \"{}\" (two numbers in one field: a shifted card?)",
                       slot));
    if (spec[k].integer) {
      const auto iv = to_integer(v);
      if (!iv) fail(field, fmt::format("\"{}\" is not an integer", v));
      out[k] = double(*iv);
    } else {
      const auto dv = to_double(v);
      if (!dv) fail(field, fmt::format("\"{}\" is not a finite number", v));
      out[k] = *dv;
    }
  }
  return out;
}

}  // namespace

RadiossDeck radioss_deck(const CardSet& s) {
  if (is_yeoh(s)) refuse_radioss_yeoh();
  // Only the rubber goes into this file: check what it needs (validate() also checks cords
  // and plate, which are not in it).
  validate_density(s);
  check_finite(s.tyre.A1, "A1");
  check_finite(s.tyre.A2, "A2");
  check_finite(s.tyre.nu, "nu");
  if (!(s.tyre.nu > -1.0 && s.tyre.nu < 0.5))
    throw std::invalid_argument("card export: rubber nu must be in (-1, 0.5)");
  // The starter replaces Nu = 0 by 0.495 (manual: "Default = 0.495"): 0 cannot be written.
  if (s.tyre.nu == 0.0)
    throw std::invalid_argument(
        "card export: OpenRadioss LAW42 reads nu = 0 as its default 0.495; use a nonzero nu");
  if (!(s.tyre.A1 + s.tyre.A2 > 0))
    throw std::invalid_argument("card export: A1 + A2 must be > 0 (shear modulus 2(A1+A2))");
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
  m.nu = s.tyre.nu;
  // Mooney-Rivlin as two Ogden terms (cards.hpp): C10 = A1, C01 = A2.
  m.mu[0] = 2.0 * s.tyre.A1;
  m.alpha[0] = 2.0;
  m.mu[1] = -2.0 * s.tyre.A2;
  m.alpha[1] = -2.0;
  d.rubber = m;
  return d;
}

std::string write_radioss(const RadiossDeck& d, const std::vector<std::string>& notes) {
  DeckText deck("write_radioss: line longer than 100 columns", kRadiossColumns, "# ",
                kRadiossColumns);
  const auto line = [&](const std::string& s) { deck.line(s); };
  deck.header(d.units, notes);
  line(
      "#---1----|----2----|----3----|----4----|----5----|----6----|----7----|----8----|----9----|--"
      "-10----|");
  if (d.unit) {
    const auto& u = *d.unit;
    for (const auto* str : {&u.mass, &u.length, &u.time})
      if (str->empty() || str->size() > 20 || str->find(' ') != std::string::npos)
        throw std::invalid_argument(
            "write_radioss: unit names must be 1-20 characters without blanks");
    line(fmt::format("/UNIT/{}", u.id));
    line(u.title.substr(0, kRadiossColumns));
    line("#              MUNIT               LUNIT               TUNIT");
    line(fmt::format("{:>20}{:>20}{:>20}", u.mass, u.length, u.time));
  }
  if (d.rubber) {
    const auto& m = *d.rubber;
    if (m.m != 0)
      throw std::invalid_argument("write_radioss: Prony terms (M > 0) are not written by calib");
    if (m.title.empty()) throw std::invalid_argument("write_radioss: LAW42 needs a material title");
    line(m.unit_id > 0 ? fmt::format("/MAT/LAW42/{}/{}", m.mat_id, m.unit_id)
                       : fmt::format("/MAT/LAW42/{}", m.mat_id));
    line(m.title);
    const auto opt = [](double v) { return v == 0.0 ? Blank() : R(v); };
    const auto opt_i = [](int v) { return v == 0 ? Blank() : I(v); };
    line(rad_comment(rad_rho));
    line(rad_line(rad_rho, {R(m.rho)}));
    line(rad_comment(rad_nu));
    line(rad_line(rad_nu, {opt(m.nu), opt(m.sigma_cut), Blank(), opt_i(m.fct_id_blk),
                           opt(m.fscale_blk), opt_i(m.m), opt_i(m.iform)}));
    for (std::size_t half = 0; half < 2; ++half) {
      const std::span<const double> v(half == 0 ? m.mu.data() : m.alpha.data(), 10);
      const RadCard spec = half == 0 ? RadCard(rad_mu) : RadCard(rad_alpha);
      std::vector<Out> first;
      for (std::size_t k = 0; k < 5; ++k) first.push_back(opt(v[k]));
      for (std::size_t k = 5; k < 10; ++k)
        if (v[k] != 0.0)
          throw std::invalid_argument("write_radioss: calib writes at most 5 Ogden terms");
      line(rad_comment(spec));
      line(rad_line(spec, first));
      // The manual's "Blank Format" card (mu_6..10 / alpha_6..10 in the 2025 starter).
      line(half == 0 ? "#               mu_6 .. mu_10: blank card"
                     : "#            alpha_6 .. alpha_10: blank card");
      line("");
    }
  }
  return std::move(deck.text());
}

std::string radioss_inc(const CardSet& s) {
  const int mid = s.ids.rubber_mid, uid = s.ids.radioss_unit;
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
                  mid, s.tyre.A1, s.tyre.A2),
      fmt::format(
          "bulk modulus from Nu = {} by the starter: K = (sum mu_p alpha_p)(1 + nu)/(3(1 - 2nu)) = "
          "{:.6g} MPa",
          s.tyre.nu,
          4.0 * (s.tyre.A1 + s.tyre.A2) * (1.0 + s.tyre.nu) / (3.0 * (1.0 - 2.0 * s.tyre.nu))),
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
  notes.push_back(density_note(s, "RHO_I"));
  return write_radioss(radioss_deck(s), notes);
}

RadiossDeck parse_radioss(std::string_view text, const std::string& path) {
  RadiossDeck d;
  struct Block {
    std::string header;
    std::size_t line;
    std::vector<RawCard> cards;
  };
  std::vector<Block> blocks;
  std::size_t line_no = 0, pos = 0;
  const auto fail = [&](std::size_t line, const std::string& field, const std::string& what) {
    throw InputError(path, line, field, InputRule::bad_card, what);
  };
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string l(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    while (!l.empty() && l.back() == ' ') l.pop_back();
    if (l.size() > kRadiossColumns) fail(line_no, "", "line longer than 100 columns");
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
    if (!l.empty() && l.front() == '/') {
      blocks.push_back({l, line_no, {}});
      continue;
    }
    if (blocks.empty()) {
      if (l.empty()) continue;
      fail(line_no, "", "data line before the first keyword (/UNIT, /MAT/LAW42)");
    }
    blocks.back().cards.push_back({line_no, l});
  }
  for (auto& b : blocks) {
    // Trailing blank lines after a block's last card are layout, not cards (LAW42's two blank
    // cards are inside the block, followed by its alpha card or by the next keyword).
    std::vector<std::string> parts;
    for (std::size_t a = 1;;) {
      const std::size_t k = b.header.find('/', a);
      parts.push_back(b.header.substr(a, k == std::string::npos ? std::string::npos : k - a));
      if (k == std::string::npos) break;
      a = k + 1;
    }
    const auto id_at = [&](std::size_t i, const char* what) -> int {
      if (i >= parts.size() || parts[i].empty()) return 0;
      const auto v = to_integer(parts[i]);
      if (!v || *v <= 0 || *v > 2147483647)
        fail(b.line, b.header, fmt::format("{} \"{}\" is not a positive integer", what, parts[i]));
      return int(*v);
    };
    const auto card = [&](std::size_t k) -> const RawCard& {
      if (k >= b.cards.size())
        fail(
            b.line, b.header,
            fmt::format("card {} missing: the block ends after {} card(s)", k + 1, b.cards.size()));
      return b.cards[k];
    };
    const auto trailing_blank_only = [&](std::size_t from) {
      for (std::size_t k = from; k < b.cards.size(); ++k)
        if (!b.cards[k].text.empty())
          fail(b.cards[k].line, b.header,
               fmt::format("unexpected card {} (calib writes {})", k + 1, from));
    };
    if (parts.size() >= 1 && parts[0] == "UNIT") {
      if (d.unit) fail(b.line, b.header, "second /UNIT: calib writes one");
      if (parts.size() != 2) fail(b.line, b.header, "expected /UNIT/unit_ID");
      RadiossUnit u;
      u.id = id_at(1, "unit_ID");
      if (u.id == 0) fail(b.line, b.header, "unit_ID missing");
      u.title = card(0).text;
      const RawCard& c = card(1);
      if (c.text.size() > 60)
        fail(c.line, "/UNIT card 2", "text beyond column 60 (MUNIT LUNIT TUNIT end there)");
      std::string* out[] = {&u.mass, &u.length, &u.time};
      const char* names[] = {"MUNIT", "LUNIT", "TUNIT"};
      for (std::size_t k = 0; k < 3; ++k) {
        const std::string slot = k * 20 < c.text.size() ? c.text.substr(k * 20, 20) : std::string();
        const std::string_view v = trim(slot);
        if (v.empty() || v.find(' ') != std::string_view::npos)
          fail(c.line,
               fmt::format("/UNIT card 2 field {} '{}' (columns {}-{})", k + 1, names[k],
                           k * 20 + 1, k * 20 + 20),
               fmt::format("expected one unit name, found \"{}\"", slot));
        *out[k] = std::string(v);
      }
      trailing_blank_only(2);
      d.unit = u;
    } else if (parts.size() >= 2 && parts[0] == "MAT" &&
               (parts[1] == "LAW42" || parts[1] == "OGDEN")) {
      if (d.rubber) fail(b.line, b.header, "second /MAT/LAW42: calib writes one");
      if (parts.size() > 4) fail(b.line, b.header, "expected /MAT/LAW42/mat_ID[/unit_ID]");
      RadiossLaw42 m;
      m.mat_id = id_at(2, "mat_ID");
      if (m.mat_id == 0) fail(b.line, b.header, "mat_ID missing");
      m.unit_id = id_at(3, "unit_ID");
      m.title = card(0).text;
      if (trim(m.title).empty()) fail(card(0).line, "/MAT/LAW42 card 1 'mat_title'", "blank title");
      const auto f_rho = rad_fields(path, card(1).line, "/MAT/LAW42 card 2", card(1).text, rad_rho);
      if (!f_rho[0]) fail(card(1).line, "/MAT/LAW42 card 2 field 1 'RHO_I'", "blank, but required");
      m.rho = *f_rho[0];
      const auto f_nu = rad_fields(path, card(2).line, "/MAT/LAW42 card 3", card(2).text, rad_nu);
      m.nu = value_or(f_nu[0], 0.0);
      m.sigma_cut = value_or(f_nu[1], 0.0);
      m.fct_id_blk = int_or(f_nu[3], 0);
      m.fscale_blk = value_or(f_nu[4], 0.0);
      m.m = int_or(f_nu[5], 0);
      m.iform = int_or(f_nu[6], 0);
      if (m.m != 0)
        fail(card(2).line, "/MAT/LAW42 card 3 field 6 'M'",
             "Prony terms (M > 0) are not read by calib");
      const auto f_mu = rad_fields(path, card(3).line, "/MAT/LAW42 card 4", card(3).text, rad_mu);
      if (!card(4).text.empty())
        fail(card(4).line, "/MAT/LAW42 card 5 (mu_6..mu_10)",
             "must be the blank card; calib writes at most 5 Ogden terms (a missing blank card "
             "shifts alpha into mu)");
      const auto f_al =
          rad_fields(path, card(5).line, "/MAT/LAW42 card 6", card(5).text, rad_alpha);
      if (!card(6).text.empty())
        fail(card(6).line, "/MAT/LAW42 card 7 (alpha_6..alpha_10)",
             "must be the blank card; calib writes at most 5 Ogden terms");
      for (std::size_t k = 0; k < 5; ++k) {
        m.mu[k] = value_or(f_mu[k], 0.0);
        m.alpha[k] = value_or(f_al[k], 0.0);
      }
      trailing_blank_only(7);
      d.rubber = m;
    } else {
      fail(b.line, b.header, "keyword not read by calib (known: /UNIT, /MAT/LAW42)");
    }
  }
  if (!d.rubber && !d.unit) fail(0, "", "no /UNIT or /MAT/LAW42 block");
  return d;
}

}  // namespace calib::io
