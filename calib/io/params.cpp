#include "calib/io/params.hpp"

#include "calib/io/csv.hpp"
#include "calib/io/error.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace calib::io {
namespace {

// The field a models::prony_error() message is about: it starts with the key it names
// ("prony_g2 = ...", "prony_terms = ..."); the sum of the g_i is reported at prony_g1, the law
// without an isochoric split at "form".
std::string prony_field(const std::string& message) {
  if (message.rfind("prony_", 0) == 0) return message.substr(0, message.find(' '));
  if (message.rfind("sum of prony_g", 0) == 0) return "prony_g1";
  return "form";
}

// prony_terms (an integer 0..4) and the active prony_g<i>, prony_tau<i>_ms (models/prony.hpp),
// checked by models::prony_error: an InputError(bad_parameter) naming the field.
template <class Num>
void read_prony(const nlohmann::json& p, const std::string& prefix, const std::string& file,
                models::MaterialSet& m, Num& num) {
  if (!p.contains("prony_terms")) return;
  const nlohmann::json& v = p["prony_terms"].is_object() && p["prony_terms"].contains("value")
                                ? p["prony_terms"]["value"]
                                : p["prony_terms"];
  if (!v.is_number_integer())
    throw InputError(
        file, 0, prefix + "prony_terms", InputRule::bad_metadata,
        "must be an integer 0.." + std::to_string(models::kMaxPronyTerms) + ", got " + v.dump());
  m.prony_terms = v.get<int>();
  if (m.prony_terms >= 0 && m.prony_terms <= models::kMaxPronyTerms)
    for (const auto& lp : models::prony_parameters(m.prony_terms)) {
      if (!p.contains(lp.name))
        throw InputError(file, 0, prefix + lp.name, InputRule::bad_metadata,
                         fmt::format("missing: prony_terms = {} needs {} ({})", m.prony_terms,
                                     lp.name, lp.unit));
      num(lp.name, m.*lp.field, true);
    }
  if (const auto e = models::prony_error(m))
    throw InputError(file, 0, prefix + prony_field(*e), InputRule::bad_parameter, *e);
}

}  // namespace

models::MaterialSet read_material_params(const std::string& file, bool require_rubber) {
  const nlohmann::json j = read_json_file(file, "parameter file");
  if (!j.is_object())
    throw InputError(file, 0, "", InputRule::bad_metadata,
                     "parameter file must be a JSON object {\"A1\": .., \"A2\": ..}");
  const bool nested = j.contains("parameters") && j["parameters"].is_object();
  const nlohmann::json& p = nested ? j["parameters"] : j;
  const std::string prefix = nested ? "/parameters/" : "/";
  models::MaterialSet m;
  auto num = [&](const char* key, double& out, bool required) {
    const std::string field = prefix + key;
    if (!p.contains(key)) {
      if (required)
        throw InputError(
            file, 0, field, InputRule::bad_metadata,
            std::string("missing: ") + key + " (MPa) is required, e.g. \"" + key + "\": 0.5");
      return;
    }
    const nlohmann::json& v =
        p[key].is_object() && p[key].contains("value") ? p[key]["value"] : p[key];
    if (!v.is_number())
      throw InputError(file, 0, p[key].is_object() ? field + "/value" : field,
                       InputRule::bad_metadata,
                       "must be a number or {\"value\": number}, got " + v.dump());
    out = v.get<double>();
    if (!std::isfinite(out))
      throw InputError(file, 0, field, InputRule::bad_parameter, "not a finite number");
  };
  if (p.contains("form")) {
    const std::string f = p["form"].is_string() ? p["form"].get<std::string>() : "";
    const auto form = models::parse_rubber_form(f);
    if (!form)
      throw InputError(file, 0, prefix + "form", InputRule::bad_metadata,
                       "must be " + models::rubber_form_names() + ", got " + p["form"].dump());
    m.form = *form;
  }
  // The form's own constants (models/rubber_law.hpp), then the cords and the density.
  for (const auto& lp : models::rubber_parameters(m.form))
    num(lp.name, m.*lp.field, require_rubber && lp.required);
  read_prony(p, prefix, file, m, num);
  num("cord_E", m.cord_E, false);
  num("cord_area", m.cord_area, false);
  num("cord_angle_deg", m.cord_angle_deg, false);
  num("rho0", m.rho0, false);
  const auto bad = [&](const char* key, const std::string& rule) {
    throw InputError(file, 0, prefix + key, InputRule::bad_parameter, rule);
  };
  // docs/theory.md 1.2: mu0 = 2(A1 + A2) is the small-strain shear modulus of both
  // Mooney-Rivlin forms; any other law states its own (models/rubber_law.hpp).
  if (m.form == models::RubberForm::mat027 || m.form == models::RubberForm::split) {
    if (!(m.A1 + m.A2 > 0.0))
      bad("A2", fmt::format("A1 + A2 = {} must be > 0 (shear modulus 2(A1 + A2))", m.A1 + m.A2));
  } else {
    const double mu0 =
        std::visit([](const auto& l) { return l.shear_modulus(); }, models::rubber_law(m));
    if (!(mu0 > 0.0))
      bad(models::rubber_parameters(m.form).front().name,
          fmt::format("small-strain shear modulus {} MPa of the {} law must be > 0", mu0,
                      models::to_string(m.form)));
  }
  if (!(m.nu > -1.0 && m.nu < 0.5)) bad("nu", fmt::format("{} is outside (-1, 0.5)", m.nu));
  if (!(m.cord_E >= 0.0)) bad("cord_E", fmt::format("{} MPa must be >= 0", m.cord_E));
  if (!(m.cord_area >= 0.0)) bad("cord_area", fmt::format("{} mm^2 must be >= 0", m.cord_area));
  if (!(m.rho0 > 0.0)) bad("rho0", fmt::format("{} g/mm^3 must be > 0", m.rho0));
  if (!(std::fabs(m.cord_angle_deg) <= 90.0))
    bad("cord_angle_deg", fmt::format("{} deg is outside [-90, 90]", m.cord_angle_deg));
  return m;
}

}  // namespace calib::io
