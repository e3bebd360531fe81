// See fixed_format.hpp.
#include "calib/io/fixed_format.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "calib/io/error.hpp"
#include "calib/io/text.hpp"

namespace calib::io {
namespace {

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

// Every spelling of v worth trying: fixed with 0..width decimals (when the integer part fits at
// all, |v| < 10^width), scientific with 0..16 mantissa decimals.
std::vector<std::string> spellings(double v, int width) {
  const std::size_t w = std::size_t(width);
  std::vector<std::string> cand;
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
  return cand;
}

// The candidate that fits `w` and reads back closest to v; ties: the notation an engineer reads
// for that magnitude (fixed in [1e-3, 1e9), scientific outside), then the shorter. nullptr if
// none fits.
const std::string* closest_spelling(const std::vector<std::string>& cand, double v, std::size_t w) {
  const double a = std::fabs(v);
  const bool prefer_fixed = a >= 1e-3 && a < 1e9;
  const std::string* best = nullptr;
  double best_err = std::numeric_limits<double>::infinity();
  int best_rank = 0;
  for (const auto& c : cand) {
    if (c.size() > w) continue;
    const auto back = to_double(c);
    // A spelling must keep at least the sign and one digit: a nonzero value written as "0"
    // would be silently wrong (that is the "impossible" case, reported by the caller).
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
  return best;
}

// The card text without its trailing blank fields (blanks only: a card holds no other white
// space).
std::string without_trailing_blanks(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// One value right-aligned in its field (real, integer or blank); a real into an integer field
// is a programming error of the card layout.
std::string field_text(const FieldValue& v, const FixedField& f) {
  if (v.kind == FieldValue::real) {
    if (f.integer)
      throw std::logic_error(std::string("layout_card: real into integer field ") + f.name);
    return format_real(v.r, f.width);
  }
  if (v.kind == FieldValue::integer) return format_int(v.i, f.width);
  return std::string(std::size_t(f.width), ' ');
}

}  // namespace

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
  const std::vector<std::string> cand = spellings(v, width);
  const std::string* best = closest_spelling(cand, v, w);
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

FixedCard& FixedCard::i(long long v, int width) {
  text_ += format_int(v, width);
  return *this;
}
FixedCard& FixedCard::r(double v, int width) {
  text_ += format_real(v, width);
  return *this;
}
FixedCard& FixedCard::blank(int width) {
  text_ += std::string(std::size_t(width), ' ');
  return *this;
}
std::string FixedCard::str() const { return without_trailing_blanks(text_); }

std::string names_line(FixedLayout layout, char mark) {
  std::string s;
  for (const auto& f : layout) s += fmt::format("{:>{}}", f.name, f.width);
  s[0] = mark;
  return s;
}

std::string layout_card(FixedLayout layout, const std::vector<FieldValue>& values) {
  if (values.size() != layout.size())
    throw std::logic_error("layout_card: value count does not match the layout");
  std::string s;
  for (std::size_t k = 0; k < values.size(); ++k) s += field_text(values[k], layout[k]);
  return without_trailing_blanks(s);
}

std::vector<std::optional<double>> read_fixed_card(const std::string& path, std::size_t line,
                                                   const std::string& where, const std::string& t,
                                                   FixedLayout layout,
                                                   const FixedReadRules& rules) {
  const auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(path, line, field, InputRule::bad_card, what);
  };
  if (t.find('\t') != std::string::npos) fail(where, rules.tab_message);
  if (rules.comma_message && t.find(',') != std::string::npos) fail(where, rules.comma_message);
  std::size_t total = 0;
  for (const auto& f : layout) total += std::size_t(f.width);
  if (t.size() > total)
    fail(where, fmt::format("text beyond column {} (the last field, {}, ends there): \"{}\"", total,
                            layout.back().name, t.substr(total)));
  std::vector<std::optional<double>> out(layout.size());
  std::size_t a = 0;
  for (std::size_t k = 0; k < layout.size(); a += std::size_t(layout[k].width), ++k) {
    const std::size_t w = std::size_t(layout[k].width);
    if (a >= t.size()) break;
    const std::string slot = t.substr(a, w);
    const std::string_view v = trim(slot);
    if (v.empty()) continue;
    const std::string field =
        fmt::format("{} field {} '{}' (columns {}-{})", where, k + 1, layout[k].name, a + 1, a + w);
    if (slot.size() < w || slot.back() == ' ')
      fail(field,
           fmt::format("\"{}\" is not right-justified in its {}-column field (shifted card?)", slot,
                       w));
    if (v.find(' ') != std::string_view::npos)
      fail(field,
           fmt::format("embedded blank in \"{}\" (two numbers in one field: a shifted card?)",
                       slot));
    if (layout[k].integer) {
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

}  // namespace calib::io
