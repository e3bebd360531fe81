// Test-machine curves to nominal stress-strain; see nominal.hpp for the formulas and rules.
#include "calib/io/nominal.hpp"

#include <cmath>

#include <fmt/format.h>

namespace calib::io {
namespace {

using nlohmann::json;

// "x.csv.json" for messages about a JSON value; the CSV's own name + ".json" when the curve
// had no metadata (the message then says where the value should go).
std::string meta_name(const Curve& c) {
  return c.meta_path.empty() ? c.path + ".json" : c.meta_path;
}

std::string column_text(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : fmt::format("{} [{}]", name, unit);
}

// A positive length or area from the spec (CLI option) or /specimen/<key> in the metadata.
struct Value {
  double v = 0.0;
  std::string source;  // "x.csv.json /specimen/area_mm2" or "--area"
};

const json* specimen_object(const Curve& c) {
  const auto it = c.meta.find("specimen");
  if (it == c.meta.end()) return nullptr;
  if (!it->is_object())
    throw InputError(meta_name(c), 0, "/specimen", InputRule::bad_metadata,
                     "must be an object such as {\"gauge_length_mm\": 75, \"area_mm2\": 200}");
  return &*it;
}

std::optional<double> meta_number(const Curve& c, const char* key) {
  const json* s = specimen_object(c);
  if (!s) return std::nullopt;
  const auto it = s->find(key);
  if (it == s->end()) return std::nullopt;
  const std::string field = std::string("/specimen/") + key;
  if (!it->is_number())
    throw InputError(meta_name(c), 0, field, InputRule::bad_metadata,
                     "must be a number, got " + it->dump());
  return it->get<double>();
}

void require_positive(const Curve& c, double v, const std::string& field, bool from_meta,
                      const char* what) {
  if (std::isfinite(v) && v > 0.0) return;
  // A bad JSON value is the JSON's fault: name the JSON and its key. A bad override names the
  // option (and the CSV it was applied to).
  throw InputError(from_meta ? meta_name(c) : c.path, 0, field, InputRule::bad_conversion,
                   fmt::format("{} must be > 0, got {}", what, v));
}

std::optional<Value> gauge_length(const Curve& c, const NominalSpec& spec) {
  if (spec.gauge_length_mm) {
    require_positive(c, *spec.gauge_length_mm, spec.gauge_length_name, false,
                     "the gauge length L0 (mm)");
    return Value{*spec.gauge_length_mm, spec.gauge_length_name};
  }
  if (auto g = meta_number(c, "gauge_length_mm")) {
    require_positive(c, *g, "/specimen/gauge_length_mm", true, "the gauge length L0 (mm)");
    return Value{*g, meta_name(c) + " /specimen/gauge_length_mm"};
  }
  return std::nullopt;
}

std::optional<Value> area(const Curve& c, const NominalSpec& spec) {
  if (spec.area_mm2) {
    require_positive(c, *spec.area_mm2, spec.area_name, false,
                     "the initial cross-section A0 (mm^2)");
    return Value{*spec.area_mm2, spec.area_name};
  }
  const auto a = meta_number(c, "area_mm2");
  const auto w = meta_number(c, "width_mm");
  const auto t = meta_number(c, "thickness_mm");
  if (a) require_positive(c, *a, "/specimen/area_mm2", true, "the initial cross-section A0 (mm^2)");
  if (w || t) {
    if (!w || !t)
      throw InputError(
          meta_name(c), 0, w ? "/specimen/thickness_mm" : "/specimen/width_mm",
          InputRule::bad_conversion,
          "width_mm and thickness_mm go together (A0 = width * thickness); or give area_mm2");
    require_positive(c, *w, "/specimen/width_mm", true, "the specimen width (mm)");
    require_positive(c, *t, "/specimen/thickness_mm", true, "the specimen thickness (mm)");
    const double wt = *w * *t;
    // Both spellings present must describe the same specimen (relative 1e-6: the digits a
    // hand-typed area carries).
    if (a && std::fabs(*a - wt) > 1e-6 * *a)
      throw InputError(
          meta_name(c), 0, "/specimen/area_mm2", InputRule::bad_conversion,
          fmt::format("area_mm2 = {} contradicts width_mm * thickness_mm = {} * {} = {}", *a, *w,
                      *t, wt));
    if (!a) return Value{wt, meta_name(c) + " /specimen/width_mm * thickness_mm"};
  }
  if (a) return Value{*a, meta_name(c) + " /specimen/area_mm2"};
  return std::nullopt;
}

// The mode and where it came from (for the true-stress rule's message).
struct ModeInfo {
  std::string mode = "uniaxial";
  std::string file;  // "" = default
  std::string field;
};

ModeInfo mode_of(const Curve& c, const NominalSpec& spec) {
  if (spec.mode) return {*spec.mode, c.path, spec.mode_name};
  if (const auto it = c.meta.find("mode"); it != c.meta.end()) {
    if (!it->is_string())
      throw InputError(meta_name(c), 0, "/mode", InputRule::bad_metadata,
                       "must be a string (uniaxial, uniaxial_tension, uniaxial_compression, "
                       "equibiaxial, planar), got " +
                           it->dump());
    return {it->get<std::string>(), meta_name(c), "/mode"};
  }
  return {};
}

// A converted value must stay finite: e = d / L0 with a tiny L0, exp(eps) - 1 of a large true
// strain or F / A0 with a tiny A0 can overflow from finite inputs (found by tests/fuzz/fuzz_csv's
// finiteness check), and an inf would only surface later as a meaningless fit.
void require_finite(const Curve& c, const std::vector<double>& v, const std::string& field,
                    const char* rule) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw InputError(c.path, k < c.lines.size() ? c.lines[k] : 0, field,
                       InputRule::bad_conversion,
                       fmt::format("{} gives {}: out of double range", rule, v[k]));
}

}  // namespace

CurveSpec nominal_columns(const NominalSpec& spec) {
  CurveSpec s;
  s.x = {"stretch", "strain", "true_strain", "displacement"};
  s.y = {"stress", "true_stress", "force"};
  s.min_points = spec.min_points;
  s.require_increasing_x = spec.require_increasing_x;
  return s;
}

bool is_uniaxial_mode(std::string_view m) {
  return m == "uniaxial" || m == "uniaxial_tension" || m == "uniaxial_compression";
}

namespace {

// The abscissa as stretch or nominal strain (from displacement or true strain), with a note of
// the conversion in `notes`.
void nominal_abscissa(Curve& c, const NominalSpec& spec, json& notes) {
  const std::string xcol = column_text(c.x_name, c.x_unit);
  const std::string xfield = column_field(c.x_name, c.x_column);
  if (c.x_quantity == "displacement") {
    const auto L0 = gauge_length(c, spec);
    if (!L0)
      throw InputError(
          c.path, c.header_line, xfield, InputRule::bad_conversion,
          fmt::format("displacement needs the gauge length L0 for nominal strain e = d / L0: give "
                      "{{\"specimen\": {{\"gauge_length_mm\": ...}}}} in {} or {}",
                      meta_name(c), spec.gauge_length_name));
    for (double& v : c.x) v /= L0->v;
    require_finite(c, c.x, xfield, "e = d / L0");
    notes.push_back({{"column", xcol},
                     {"from", "displacement"},
                     {"to", "nominal strain"},
                     {"rule", "e = d / L0"},
                     {"L0_mm", L0->v},
                     {"source", L0->source}});
    c.x_quantity = "strain";
  } else if (c.x_quantity == "true_strain") {
    // expm1: exp(eps) - 1 without cancellation at small strains.
    for (double& v : c.x) v = std::expm1(v);
    require_finite(c, c.x, xfield, "e = exp(eps) - 1");
    notes.push_back({{"column", xcol},
                     {"from", "true strain"},
                     {"to", "nominal strain"},
                     {"rule", "e = exp(eps) - 1"}});
    c.x_quantity = "strain";
  } else if (c.x_quantity != "strain" && c.x_quantity != "stretch") {
    throw InputError(c.path, c.header_line, xfield, InputRule::wrong_quantity,
                     "abscissa is " +
                         (c.x_quantity.empty() ? std::string("unknown") : c.x_quantity) +
                         ", not stretch, strain, true strain or displacement");
  }
}

// The ordinate as nominal stress (from force or uniaxial true stress), with a note of the
// conversion in `notes`; needs the abscissa already converted.
void nominal_ordinate(Curve& c, const NominalSpec& spec, json& notes) {
  const std::string ycol = column_text(c.y_name, c.y_unit);
  const std::string xfield = column_field(c.x_name, c.x_column),
                    yfield = column_field(c.y_name, c.y_column);
  if (c.y_quantity == "force") {
    const auto A0 = area(c, spec);
    if (!A0)
      throw InputError(
          c.path, c.header_line, yfield, InputRule::bad_conversion,
          fmt::format(
              "force needs the initial cross-section A0 for nominal stress P = F / A0: give "
              "{{\"specimen\": {{\"area_mm2\": ...}}}} in {} or {}",
              meta_name(c), spec.area_name));
    for (double& v : c.y) v /= A0->v;  // N / mm^2 = MPa (models/units.hpp)
    require_finite(c, c.y, yfield, "P = F / A0");
    notes.push_back({{"column", ycol},
                     {"from", "force"},
                     {"to", "nominal stress"},
                     {"rule", "P = F / A0"},
                     {"A0_mm2", A0->v},
                     {"source", A0->source}});
    c.y_quantity = "stress";
  } else if (c.y_quantity == "true_stress") {
    const ModeInfo m = mode_of(c, spec);
    if (!is_uniaxial_mode(m.mode)) {
      const std::string d = fmt::format(
          "true stress -> nominal stress P = sigma / lambda assumes a uniaxial incompressible "
          "specimen (A = A0 / lambda); "
          "mode \"{}\" is not uniaxial{}: give nominal stress for this test",
          m.mode,
          m.mode == "compression" ? " (say \"uniaxial_compression\" if the specimen was lubricated "
                                    "and deformed uniaxially)"
                                  : "");
      if (m.field == "/mode") throw InputError(m.file, 0, "/mode", InputRule::bad_conversion, d);
      throw InputError(c.path, c.header_line, yfield + " with " + m.field + " " + m.mode,
                       InputRule::bad_conversion, d);
    }
    for (std::size_t k = 0; k < c.y.size(); ++k) {
      const double lambda = c.x_quantity == "stretch" ? c.x[k] : 1.0 + c.x[k];
      if (!(lambda > 0.0))
        throw InputError(
            c.path, k < c.lines.size() ? c.lines[k] : 0, xfield, InputRule::bad_conversion,
            fmt::format("stretch {} <= 0 (nominal strain <= -100 %): no specimen length", lambda));
      c.y[k] /= lambda;
    }
    require_finite(c, c.y, yfield, "P = sigma / lambda");
    notes.push_back({{"column", ycol},
                     {"from", "true stress"},
                     {"to", "nominal stress"},
                     {"rule", "P = sigma / lambda (incompressible uniaxial)"},
                     {"mode", m.mode}});
    c.y_quantity = "stress";
  } else if (c.y_quantity != "stress") {
    throw InputError(c.path, c.header_line, yfield, InputRule::wrong_quantity,
                     "ordinate is " +
                         (c.y_quantity.empty() ? std::string("unknown") : c.y_quantity) +
                         ", not stress, true stress or force");
  }
}

}  // namespace

Curve to_nominal(Curve c, const NominalSpec& spec) {
  json notes = json::array();
  // Abscissa first: the true-stress conversion needs the stretch.
  nominal_abscissa(c, spec, notes);
  nominal_ordinate(c, spec, notes);
  if (!notes.empty()) {
    if (!c.meta.is_object()) c.meta = json::object();
    c.meta["conversion"] = notes;
  }
  return c;
}

Curve read_nominal_curve(const std::filesystem::path& file, const NominalSpec& spec) {
  return to_nominal(read_curve(file, nominal_columns(spec)), spec);
}

}  // namespace calib::io
