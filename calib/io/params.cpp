#include "calib/io/params.hpp"

#include "calib/io/csv.hpp"
#include "calib/io/error.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace calib::io {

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
  num("A1", m.A1, require_rubber);
  num("A2", m.A2, require_rubber);
  num("nu", m.nu, false);
  num("cord_E", m.cord_E, false);
  num("cord_area", m.cord_area, false);
  num("cord_angle_deg", m.cord_angle_deg, false);
  num("rho0", m.rho0, false);
  if (p.contains("form")) {
    const std::string f = p["form"].is_string() ? p["form"].get<std::string>() : "";
    if (f == "mat027")
      m.form = models::RubberForm::mat027;
    else if (f == "split")
      m.form = models::RubberForm::split;
    else
      throw InputError(file, 0, prefix + "form", InputRule::bad_metadata,
                       "must be \"mat027\" or \"split\", got " + p["form"].dump());
  }
  const auto bad = [&](const char* key, const std::string& rule) {
    throw InputError(file, 0, prefix + key, InputRule::bad_parameter, rule);
  };
  // docs/theory.md 1.2: mu0 = 2(A1 + A2) is the small-strain shear modulus of both forms.
  if (!(m.A1 + m.A2 > 0.0))
    bad("A2", fmt::format("A1 + A2 = {} must be > 0 (shear modulus 2(A1 + A2))", m.A1 + m.A2));
  if (!(m.nu > -1.0 && m.nu < 0.5)) bad("nu", fmt::format("{} is outside (-1, 0.5)", m.nu));
  if (!(m.cord_E >= 0.0)) bad("cord_E", fmt::format("{} MPa must be >= 0", m.cord_E));
  if (!(m.cord_area >= 0.0)) bad("cord_area", fmt::format("{} mm^2 must be >= 0", m.cord_area));
  if (!(m.rho0 > 0.0)) bad("rho0", fmt::format("{} g/mm^3 must be > 0", m.rho0));
  if (!(std::fabs(m.cord_angle_deg) <= 90.0))
    bad("cord_angle_deg", fmt::format("{} deg is outside [-90, 90]", m.cord_angle_deg));
  return m;
}

}  // namespace calib::io
