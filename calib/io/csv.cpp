// Curve CSV reader (see csv.hpp for the accepted format). The reader is strict on purpose:
// a calibration silently fitted to a misread column (kPa taken as MPa, % as fraction, a
// swapped column) is worse than a refusal with a line number.
#include "calib/io/csv.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <system_error>

#include "calib/io/text.hpp"
#include "models/units.hpp"

namespace calib::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Length and time factors not in models/units.hpp (which lists only the non-trivial ones
// the rest of the code needs); value_internal = value_given * factor, internal mm and ms.
constexpr double kMmPerM = 1.0e3;
constexpr double kMsPerS = 1.0e3;

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return r;
}

// '"abc"'. Built with append(): GCC 12 warns falsely (-Wrestrict, PR105329) on "lit" + string.
std::string quoted(std::string_view s) {
  std::string r;
  r.reserve(s.size() + 2);
  return r.append(1, '"').append(s).append(1, '"');
}

// A cell with one pair of surrounding double quotes loses them (spreadsheets quote headers).
std::string_view unquote(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return s;
}

std::string read_text(const fs::path& file, const std::string& display) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw InputError(display, 0, "", InputRule::unreadable, "is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(display, 0, "", InputRule::unreadable,
                     std::error_code(errno, std::generic_category()).message());
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(display, 0, "", InputRule::unreadable, "read failed");
  return ss.str();
}

enum class Sep { comma, semicolon, whitespace };

const char* sep_name(Sep s) {
  switch (s) {
    case Sep::comma: return "','";
    case Sep::semicolon: return "';'";
    case Sep::whitespace: return "whitespace";
  }
  return "?";
}

Sep detect_separator(std::string_view header) {
  if (header.find(';') != std::string_view::npos) return Sep::semicolon;
  if (header.find(',') != std::string_view::npos) return Sep::comma;
  return Sep::whitespace;
}

std::vector<std::string> split(std::string_view line, Sep sep) {
  std::vector<std::string> cells;
  if (sep == Sep::whitespace) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      cells.emplace_back(line.substr(i, j - i));
      i = j;
    }
    return cells;
  }
  const char c = sep == Sep::comma ? ',' : ';';
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = line.find(c, start);
    cells.emplace_back(unquote(
        line.substr(start, k == std::string_view::npos ? std::string_view::npos : k - start)));
    if (k == std::string_view::npos) break;
    start = k + 1;
  }
  return cells;
}

// Whitespace-separated headers write units as separate tokens ("strain [%]  stress [MPa]"):
// glue a token that starts with '[' or '(' to the one before it.
std::vector<std::string> split_header(std::string_view line, Sep sep) {
  std::vector<std::string> raw = split(line, sep);
  if (sep != Sep::whitespace) return raw;
  std::vector<std::string> out;
  for (auto& t : raw) {
    if (!out.empty() && (t.front() == '[' || t.front() == '('))
      out.back() += " " + t;
    else
      out.emplace_back(unquote(t));
  }
  return out;
}

// Tokens of a column name: lower-case alphanumeric runs ("Nominal_Stress_MPa" -> nominal, stress,
// mpa).
std::vector<std::string> name_tokens(std::string_view name) {
  std::vector<std::string> t;
  std::string cur;
  for (char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (std::isalnum(u))
      cur += char(std::tolower(u));
    else if (!cur.empty())
      t.push_back(std::move(cur)), cur.clear();
  }
  if (!cur.empty()) t.push_back(std::move(cur));
  return t;
}

constexpr std::array<std::string_view, 8> kQuantities{
    "stretch", "strain", "true_strain", "stress", "true_stress", "force", "displacement", "time"};

bool is_dimensionless(std::string_view q) {
  return q == "stretch" || q == "strain" || q == "true_strain";
}

std::string known_units_text(std::string_view q) {
  if (q == "stretch") return "-, 1 (or none)";
  if (q == "strain" || q == "true_strain") return "-, 1, mm/mm, fraction, % (none = fraction)";
  if (q == "stress" || q == "true_stress") return "MPa, N/mm2, kPa, Pa, GPa, psi, ksi, kgf/cm2";
  if (q == "force") return "N, kN";
  if (q == "displacement") return "mm, m";
  if (q == "time") return "ms, s, us";
  return "";
}

struct Column {
  ColumnInfo info;
  std::size_t index = 0;     // 0-based
  std::string suffix_guess;  // "kpa" in "stress_kpa": for the missing-unit hint
  bool unit_from_meta = false;
  std::size_t unit_line = 0;  // the units row's line when the unit came from it
};

// Column names of Chinese test-machine exports (experiments/vhb4910: 时间 / 位移 / 力, time /
// displacement / force, in GBK, the Windows code page 936, or in UTF-8): each name in UTF-8, its
// GBK bytes, and its quantity. GBK is read only for these names (a header that is not UTF-8
// is matched name by name from its first byte); any other text must be UTF-8.
struct ForeignName {
  std::string_view utf8, gbk, quantity;
};
constexpr std::array<ForeignName, 9> kForeignNames{{
    {"\u8bd5\u9a8c\u529b", "\xCA\xD4\xD1\xE9\xC1\xA6", "force"},  // 试验力 test force
    {"\u65f6\u95f4", "\xCA\xB1\xBC\xE4", "time"},                 // 时间 time
    {"\u4f4d\u79fb", "\xCE\xBB\xD2\xC6", "displacement"},         // 位移 displacement
    {"\u53d8\u5f62", "\xB1\xE4\xD0\xCE", "displacement"},         // 变形 deformation
    {"\u8d1f\u8377", "\xB8\xBA\xBA\xC9", "force"},                // 负荷 load
    {"\u8f7d\u8377", "\xD4\xD8\xBA\xC9", "force"},                // 载荷 load
    {"\u5e94\u529b", "\xD3\xA6\xC1\xA6", "stress"},               // 应力 stress
    {"\u5e94\u53d8", "\xD3\xA6\xB1\xE4", "strain"},               // 应变 strain
    {"\u529b", "\xC1\xA6", "force"},                              // 力 force
}};

// Whether s is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, <= U+10FFFF).
bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;  // truncated sequence
    for (std::size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    constexpr std::uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

// A header cell in GBK made of ASCII and the names above, in UTF-8; nullopt for any other byte.
std::optional<std::string> gbk_names_to_utf8(std::string_view s) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (static_cast<unsigned char>(s[i]) < 0x80) {
      out += s[i++];
      continue;
    }
    const auto hit =
        std::find_if(kForeignNames.begin(), kForeignNames.end(),
                     [&](const ForeignName& f) { return s.substr(i).starts_with(f.gbk); });
    if (hit == kForeignNames.end()) return std::nullopt;
    out += hit->utf8;
    i += hit->gbk.size();
  }
  return out;
}

// Printable text of bytes that are not UTF-8: non-ASCII bytes as \xNN.
std::string escaped_bytes(std::string_view s) {
  std::string out;
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x80) {
      out += ch;
    } else {
      constexpr char kHex[] = "0123456789ABCDEF";
      out.append("\\x").append(1, kHex[u >> 4]).append(1, kHex[u & 15]);
    }
  }
  return out;
}

// "stress [MPa]" / "stress (MPa)" / "nominal_stress_MPa" / "stress".
void split_name_unit(Column& c) {
  std::string_view h = trim(c.info.header);
  for (auto [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    if (!h.empty() && h.back() == close) {
      const std::size_t k = h.rfind(open);
      if (k != std::string_view::npos) {
        c.info.name = std::string(trim(h.substr(0, k)));
        c.info.unit = std::string(trim(h.substr(k + 1, h.size() - k - 2)));
        c.info.quantity = infer_quantity(c.info.name);
        return;
      }
    }
  }
  c.info.name = std::string(h);
  c.info.quantity = infer_quantity(h);
  // Suffix form: only when the tail is a known unit of the quantity the rest of the name
  // names, so "time_s" splits but "true_strain" does not.
  const std::size_t us = h.rfind('_');
  if (us != std::string_view::npos && us + 1 < h.size()) {
    const std::string_view head = h.substr(0, us), tail = h.substr(us + 1);
    const std::string q = infer_quantity(head);
    if (!q.empty() && unit_factor(q, tail)) {
      c.info.name = std::string(head);
      c.info.unit = std::string(tail);
      c.info.quantity = q;
    } else if (!q.empty()) {
      c.suffix_guess = std::string(tail);
    }
  }
}

struct RowRef {
  std::size_t line;
  std::vector<std::string> cells;
};

double parse_number(const std::string& cell, const std::string& path, std::size_t line,
                    const Column& col, Sep sep) {
  const std::string field = column_field(col.info.name, col.index + 1);
  std::string_view s = unquote(cell);
  if (s.empty()) throw InputError(path, line, field, InputRule::not_a_number, "empty cell");
  std::string_view body = s;
  if (body.front() == '+') body.remove_prefix(1);
  double v = 0.0;
  const auto [p, ec] =
      std::from_chars(body.data(), body.data() + body.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range)
    throw InputError(path, line, field, InputRule::not_finite,
                     quoted(s).append(" is out of double range"));
  if (ec != std::errc() || p != body.data() + body.size() || body.empty()) {
    std::string d = quoted(s);
    if (sep != Sep::comma && s.find(',') != std::string_view::npos)
      d += " (decimal comma? write '.')";
    throw InputError(path, line, field, InputRule::not_a_number, d);
  }
  if (!std::isfinite(v)) throw InputError(path, line, field, InputRule::not_finite, quoted(s));
  return v;
}

// The cell in internal units. A finite file value can overflow in the unit conversion
// ("1e306" GPa is 1e309 MPa): that is as unusable as an "inf" cell, so the same rule.
double scaled(const std::string& cell, const std::string& path, std::size_t line, const Column& col,
              Sep sep) {
  const double v = parse_number(cell, path, line, col, sep) * col.info.factor;
  if (!std::isfinite(v))
    throw InputError(path, line, column_field(col.info.name, col.index + 1), InputRule::not_finite,
                     quoted(unquote(cell))
                         .append(" ")
                         .append(col.info.unit)
                         .append(" is out of double range in calib's units"));
  return v;
}

std::string column_list(const std::vector<Column>& cols) {
  std::string s;
  for (const auto& c : cols) s += (s.empty() ? "" : ", ") + c.info.header;
  return s;
}

// Applies {"columns": {...}} from the metadata to the parsed header.
void apply_metadata(std::vector<Column>& cols, const json& meta, const std::string& meta_path,
                    std::size_t header_line, const std::string& csv_path) {
  if (!meta.is_object())
    throw InputError(meta_path, 0, "", InputRule::bad_metadata, "top level must be an object");
  const auto it = meta.find("columns");
  if (it == meta.end()) return;
  if (!it->is_object())
    throw InputError(meta_path, 0, "/columns", InputRule::bad_metadata,
                     "must be an object of column name -> {quantity, unit}");
  for (const auto& item : it->items()) {
    // Named copies, not a structured binding: clang 14 (the sanitizer/fuzz build) cannot
    // capture structured bindings in the lambda below (P1091, clang 16).
    const std::string& key = item.key();
    const json& val = item.value();
    const std::string where = "/columns/" + key;
    // "#<n>" names the n-th column (1-based), for headers that are no usable text.
    const auto position =
        key.size() > 1 && key[0] == '#' ? to_integer(key.substr(1)) : std::nullopt;
    auto c = std::find_if(cols.begin(), cols.end(), [&](const Column& x) {
      if (position) return static_cast<long long>(x.index) + 1 == *position;
      return lower(x.info.name) == lower(key) || lower(x.info.header) == lower(key);
    });
    if (c == cols.end())
      throw InputError(meta_path, 0, where, InputRule::bad_metadata,
                       "names no column of " + csv_path + ":" + std::to_string(header_line) +
                           " (have: " + column_list(cols) + ")");
    if (!val.is_object())
      throw InputError(meta_path, 0, where, InputRule::bad_metadata,
                       "must be an object {quantity, unit}");
    if (auto q = val.find("quantity"); q != val.end()) {
      if (!q->is_string())
        throw InputError(meta_path, 0, where + "/quantity", InputRule::bad_metadata,
                         "must be a string");
      const std::string qs = q->get<std::string>();
      if (std::find(kQuantities.begin(), kQuantities.end(), qs) == kQuantities.end())
        throw InputError(meta_path, 0, where + "/quantity", InputRule::bad_metadata,
                         "unknown quantity \"" + qs +
                             "\" (stretch, strain, true_strain, stress, true_stress, force, "
                             "displacement, time)");
      c->info.quantity = qs;
    }
    if (auto u = val.find("unit"); u != val.end()) {
      if (!u->is_string())
        throw InputError(meta_path, 0, where + "/unit", InputRule::bad_metadata,
                         "must be a string");
      const std::string us = u->get<std::string>();
      if (!c->info.unit.empty() && c->info.unit != us)
        throw InputError(meta_path, 0, where + "/unit", InputRule::bad_metadata,
                         "\"" + us + "\" contradicts the header unit \"" + c->info.unit + "\" of " +
                             column_field(c->info.name, c->index + 1));
      c->info.unit = us;
      c->unit_from_meta = true;
    }
  }
}

// Resolves the unit factor of a column the caller asked for.
void resolve_unit(Column& c, const std::string& path, std::size_t header_line,
                  const std::string& meta_path) {
  const std::string field = column_field(c.info.name, c.index + 1);
  // A unit from the JSON is the JSON's mistake, so point there.
  const std::string& upath = c.unit_from_meta ? meta_path : path;
  const std::size_t uline = c.unit_from_meta ? 0 : (c.unit_line ? c.unit_line : header_line);
  if (c.info.quantity.empty())
    throw InputError(
        path, header_line, field, InputRule::wrong_quantity,
        "cannot tell what \"" + c.info.header +
            "\" measures; name it (stretch, strain, stress, force, displacement, time) "
            "or give \"quantity\" in the metadata JSON");
  if (c.info.unit.empty()) {
    if (is_dimensionless(c.info.quantity)) {
      c.info.factor = 1.0;
      return;
    }
    std::string d =
        c.info.quantity + " needs a unit, e.g. \"" + c.info.name + " [MPa]\" or the metadata JSON";
    if (!c.suffix_guess.empty())
      d += "; suffix \"" + c.suffix_guess + "\" is not a " + c.info.quantity + " unit (" +
           known_units_text(c.info.quantity) + ")";
    throw InputError(path, header_line, field, InputRule::missing_unit, d);
  }
  const auto f = unit_factor(c.info.quantity, c.info.unit);
  if (!f)
    throw InputError(upath, uline, field, InputRule::unknown_unit,
                     "\"" + c.info.unit + "\" for " + c.info.quantity +
                         " (known: " + known_units_text(c.info.quantity) + ")");
  c.info.factor = *f;
}

std::size_t select_column(std::vector<Column>& cols, const std::vector<std::string>& wanted,
                          const std::string& path, std::size_t header_line, const char* role) {
  for (const auto& w : wanted) {
    const std::string lw = lower(w);
    for (auto& c : cols)
      if (lower(c.info.name) == lw || lower(c.info.header) == lw) return c.index;
    std::vector<std::size_t> hits;
    for (auto& c : cols)
      if (c.info.quantity == w) hits.push_back(c.index);
    if (hits.size() == 1) return hits.front();
    if (hits.size() > 1) {
      std::string names;
      for (auto i : hits)
        names += (names.empty() ? "" : ", ") + column_field(cols[i].info.name, i + 1);
      throw InputError(
          path, header_line, "", InputRule::ambiguous_column,
          std::string(role) + ": several " + w + " columns (" + names + "); ask for one by name");
    }
  }
  std::string want;
  for (const auto& w : wanted) want += (want.empty() ? "" : " or ") + w;
  throw InputError(path, header_line, "", InputRule::missing_column,
                   std::string(role) + ": no column named or measuring " + want +
                       " (have: " + column_list(cols) + ")");
}

}  // namespace

std::optional<double> unit_factor(std::string_view q, std::string_view u) {
  if (q == "stretch") {
    if (u.empty() || u == "-" || u == "1") return 1.0;
    return std::nullopt;
  }
  if (q == "strain" || q == "true_strain") {
    if (u.empty() || u == "-" || u == "1" || u == "mm/mm" || u == "m/m" || u == "fraction")
      return 1.0;
    if (u == "%" || u == "percent" || u == "pct") return 0.01;
    return std::nullopt;
  }
  if (q == "stress" || q == "true_stress") {
    if (u == "MPa" || u == "N/mm2" || u == "N/mm^2" || u == "N/mm\u00b2") return 1.0;
    if (u == "kPa") return units::kPa;
    if (u == "Pa" || u == "N/m2" || u == "N/m^2") return units::Pa;
    if (u == "GPa") return units::GPa;
    if (u == "psi") return units::psi;
    if (u == "ksi") return 1.0e3 * units::psi;
    // Treloar's tables say kg/cm^2 meaning kilogram-force (experiments/treloar/PROVENANCE.md).
    if (u == "kgf/cm2" || u == "kgf/cm^2" || u == "kgf/cm\u00b2" || u == "kg/cm2" ||
        u == "kg/cm^2" || u == "kg/cm\u00b2")
      return units::kgf_per_cm2;
    return std::nullopt;
  }
  if (q == "force") {
    if (u == "N") return 1.0;
    if (u == "kN") return units::kN;
    return std::nullopt;
  }
  if (q == "displacement") {
    if (u == "mm") return 1.0;
    if (u == "m") return kMmPerM;
    return std::nullopt;
  }
  if (q == "time") {
    if (u == "ms") return 1.0;
    if (u == "s") return kMsPerS;
    if (u == "us" || u == "\u00b5s" || u == "\u03bcs") return units::micro_s;
    return std::nullopt;
  }
  return std::nullopt;
}

std::string infer_quantity(std::string_view column_name) {
  for (const auto& f : kForeignNames)
    if (trim(column_name) == f.utf8) return std::string(f.quantity);
  const auto t = name_tokens(column_name);
  const auto has = [&](std::initializer_list<const char*> words) {
    for (const auto& tok : t)
      for (const char* w : words)
        if (tok == w) return true;
    return false;
  };
  // True/log measures are named so that they are never read as the nominal ones.
  const bool is_true = has({"true", "log", "logarithmic", "hencky", "cauchy"});
  if (has({"stretch", "lambda"})) return "stretch";
  if (has({"strain", "eps", "epsilon"})) return is_true ? "true_strain" : "strain";
  if (has({"stress", "sigma"})) return is_true ? "true_stress" : "stress";
  if (has({"force", "load"})) return "force";
  // "travel": Zwick testXpert's "Standard travel" / "Crosshead travel" columns.
  if (has({"displacement", "disp", "extension", "elongation", "deflection", "stroke", "travel"}))
    return "displacement";
  if (has({"time", "t"})) return "time";
  return "";
}

std::vector<double> Curve::stretch() const {
  std::vector<double> s(x.size());
  if (x_quantity == "stretch") return x;
  if (x_quantity == "strain") {
    std::transform(x.begin(), x.end(), s.begin(), stretch_from_strain);
    return s;
  }
  if (x_quantity == "true_strain") {
    std::transform(x.begin(), x.end(), s.begin(), [](double e) { return std::exp(e); });
    return s;
  }
  throw InputError(path, 0, "column '" + x_name + "'", InputRule::wrong_quantity,
                   "abscissa is " + (x_quantity.empty() ? std::string("unknown") : x_quantity) +
                       ", not stretch or strain");
}

std::optional<fs::path> find_metadata(const fs::path& csv) {
  const fs::path a = fs::path(csv.string() + ".json");
  const fs::path b = csv.parent_path() / (csv.stem().string() + ".meta.json");
  std::error_code ec;
  const bool ha = fs::is_regular_file(a, ec), hb = fs::is_regular_file(b, ec);
  if (ha && hb)
    throw InputError(csv.string(), 0, "", InputRule::bad_metadata,
                     "both " + a.string() + " and " + b.string() + " exist; keep one");
  if (ha) return a;
  if (hb) return b;
  return std::nullopt;
}

json parse_json_text(const std::string& text, const std::string& display, const std::string& what) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the offending character; turn it into line and char.
    const std::size_t upto = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < upto; ++i) {
      if (text[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    std::string msg = e.what();
    if (const auto k = msg.find("] "); k != std::string::npos) msg = msg.substr(k + 2);
    throw InputError(display, line, "char " + std::to_string(col), InputRule::bad_metadata,
                     what.empty() ? msg : what + ": " + msg);
  } catch (const json::out_of_range& e) {
    // The parser's other exception: a number outside double range ("1e400", error 406). It
    // carries no position, so no line; the message quotes the number.
    std::string msg = e.what();
    if (const auto k = msg.find("] "); k != std::string::npos) msg = msg.substr(k + 2);
    throw InputError(display, 0, "", InputRule::bad_metadata,
                     what.empty() ? msg : what + ": " + msg);
  }
}

json read_json_file(const fs::path& file, const std::string& what) {
  const std::string display = file.string();
  return parse_json_text(read_text(file, display), display, what);
}

json read_metadata(const fs::path& file) {
  const std::string display = file.string();
  json j = parse_json_text(read_text(file, display), display, "");
  if (!j.is_object())
    throw InputError(display, 0, "", InputRule::bad_metadata, "top level must be an object");
  return j;
}

namespace {

// The header row and the data rows of `text`, 1-based line numbers kept, comments ('#') and
// blank lines dropped; the separator is the header's.
struct Rows {
  std::optional<RowRef> header;
  std::optional<RowRef> units;  // a units row under the header: "(s),(mm),(N)"
  std::vector<RowRef> rows;
  Sep sep = Sep::comma;
};

// A row whose every cell is a unit in brackets, "(mm)" or "[N]" (quotes stripped): the units
// row that test-machine exports write under the column names.
bool is_units_row(const std::vector<std::string>& cells) {
  if (cells.empty()) return false;
  for (const auto& cell : cells) {
    const std::string_view c = unquote(cell);
    if (c.size() < 2 ||
        !((c.front() == '(' && c.back() == ')') || (c.front() == '[' && c.back() == ']')))
      return false;
  }
  return true;
}

Rows read_rows(std::string_view text) {
  Rows r;
  std::size_t line_no = 0, pos = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 BOM from spreadsheet exports
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    ++line_no;
    pos = nl + 1;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') {
      if (nl == text.size()) break;
      continue;
    }
    if (!r.header) {
      r.sep = detect_separator(t);
      r.header = RowRef{line_no, split_header(t, r.sep)};
    } else if (auto cells = split(t, r.sep); r.rows.empty() && !r.units && is_units_row(cells)) {
      r.units = RowRef{line_no, std::move(cells)};
    } else {
      r.rows.push_back(RowRef{line_no, std::move(cells)});
    }
    if (nl == text.size()) break;
  }
  return r;
}

// The header's columns with their names and units; empty and duplicate names are errors.
std::vector<Column> header_columns(const RowRef& header, const std::string& path) {
  std::vector<Column> cols;
  for (std::size_t i = 0; i < header.cells.size(); ++i) {
    Column c;
    c.info.header = header.cells[i];
    c.index = i;
    // A GBK export's names become UTF-8 (kForeignNames); other bytes that are not UTF-8 are
    // shown escaped, so that messages stay text (the metadata can name the column as "#<n>").
    if (!valid_utf8(c.info.header)) {
      const auto utf8 = gbk_names_to_utf8(c.info.header);
      c.info.header = utf8 ? *utf8 : escaped_bytes(c.info.header);
    }
    if (trim(c.info.header).empty())
      throw InputError(path, header.line, "column " + std::to_string(i + 1),
                       InputRule::missing_column, "empty header cell");
    split_name_unit(c);
    for (const auto& prev : cols)
      if (lower(prev.info.name) == lower(c.info.name))
        throw InputError(path, header.line, column_field(c.info.name, i + 1),
                         InputRule::duplicate_column,
                         "same name as column " + std::to_string(prev.index + 1));
    cols.push_back(std::move(c));
  }
  return cols;
}

// The units row's units on the columns: one cell per column; a header that gives a unit too
// must give the same one.
void apply_units_row(std::vector<Column>& cols, const RowRef& units, const std::string& path,
                     Sep sep) {
  if (units.cells.size() != cols.size())
    throw InputError(path, units.line, "units row", InputRule::ragged_row,
                     std::to_string(units.cells.size()) + " cells, header has " +
                         std::to_string(cols.size()) + " (separator " + sep_name(sep) + ")");
  for (auto& c : cols) {
    const std::string_view cell = unquote(units.cells[c.index]);
    const std::string u(trim(cell.substr(1, cell.size() - 2)));
    if (u.empty()) continue;
    if (!c.info.unit.empty() && c.info.unit != u)
      throw InputError(path, units.line, column_field(c.info.name, c.index + 1),
                       InputRule::unknown_unit,
                       quoted(std::string_view(u))
                           .append(" in the units row contradicts the header unit ")
                           .append(quoted(std::string_view(c.info.unit))));
    c.info.unit = u;
    c.unit_line = units.line;
  }
}

// The x and y values of every row, in the curve's units; ragged rows, too few points and (if
// required) a non-increasing abscissa are errors.
void read_values(Curve& c, const Rows& r, const std::vector<Column>& cols, std::size_t ix,
                 std::size_t iy, const CurveSpec& spec, const std::string& path) {
  const std::size_t n = cols.size();
  for (const auto& row : r.rows) {
    if (row.cells.size() != n) {
      const std::string d = std::to_string(row.cells.size()) + " cells, header has " +
                            std::to_string(n) + " (separator " + sep_name(r.sep) + ")";
      const std::string field =
          row.cells.size() > n
              ? "column " + std::to_string(n + 1) + " (extra)"
              : column_field(cols[row.cells.size()].info.name, row.cells.size() + 1) + " (missing)";
      throw InputError(path, row.line, field, InputRule::ragged_row, d);
    }
    c.x.push_back(scaled(row.cells[ix], path, row.line, cols[ix], r.sep));
    c.y.push_back(scaled(row.cells[iy], path, row.line, cols[iy], r.sep));
    c.lines.push_back(row.line);
  }
  if (c.x.size() < spec.min_points)
    throw InputError(path, 0, "", InputRule::too_few_points,
                     std::to_string(c.x.size()) + " data rows, at least " +
                         std::to_string(spec.min_points) + " needed");
  if (spec.require_increasing_x)
    for (std::size_t i = 1; i < c.x.size(); ++i)
      if (!(c.x[i] > c.x[i - 1]))
        throw InputError(path, r.rows[i].line, column_field(cols[ix].info.name, ix + 1),
                         InputRule::not_increasing,
                         r.rows[i].cells[ix] + " after " + r.rows[i - 1].cells[ix] + " (line " +
                             std::to_string(r.rows[i - 1].line) + ")");
}

}  // namespace

Curve parse_curve(std::string_view text, const std::string& path, const CurveSpec& spec,
                  const std::optional<json>& meta, const std::string& meta_path) {
  const Rows r = read_rows(text);
  if (!r.header)
    throw InputError(path, 0, "", InputRule::empty, "no header row (only blank or '#' lines)");
  const RowRef& header = *r.header;
  std::vector<Column> cols = header_columns(header, path);
  if (r.units) apply_units_row(cols, *r.units, path, r.sep);
  if (meta)
    apply_metadata(cols, *meta, meta_path.empty() ? path + ".json" : meta_path, header.line, path);

  const std::size_t ix = select_column(cols, spec.x, path, header.line, "abscissa");
  const std::size_t iy = select_column(cols, spec.y, path, header.line, "ordinate");
  if (ix == iy)
    throw InputError(path, header.line, column_field(cols[ix].info.name, ix + 1),
                     InputRule::ambiguous_column,
                     "the same column would be both abscissa and ordinate");
  const std::string mp = meta_path.empty() ? path + ".json" : meta_path;
  resolve_unit(cols[ix], path, header.line, mp);
  resolve_unit(cols[iy], path, header.line, mp);

  Curve c;
  c.path = path;
  c.x_name = cols[ix].info.name;
  c.y_name = cols[iy].info.name;
  c.x_quantity = cols[ix].info.quantity;
  c.y_quantity = cols[iy].info.quantity;
  c.meta = meta ? *meta : json::object();
  c.header_line = header.line;
  c.x_column = ix + 1;
  c.y_column = iy + 1;
  c.x_unit = cols[ix].info.unit;
  c.y_unit = cols[iy].info.unit;
  c.meta_path = meta ? mp : std::string();
  read_values(c, r, cols, ix, iy, spec, path);
  return c;
}

Curve read_curve(const fs::path& file, const CurveSpec& spec) {
  const std::string display = file.string();
  const std::string text = read_text(file, display);
  std::optional<json> meta;
  std::string meta_path;
  if (auto m = find_metadata(file)) {
    meta_path = m->string();
    meta = read_metadata(*m);
  }
  return parse_curve(text, display, spec, meta, meta_path);
}

}  // namespace calib::io
